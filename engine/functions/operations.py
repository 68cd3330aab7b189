"""The function model of the post-processing commands (shared/spec/postpro.md §1, §3).

CALC_FONCTION, INFO_FONCTION, TEST_FONCTION and IMPR_FONCTION read functions the way
the reference code's Python layer does, and this module is that layer, restated:

- ``value_at``: §1.2 evaluation — relative tolerance 1e-6 at the tabulated points (so a
  function with INTERPOL='NON' is defined at its own abscissae only, up to 1e-6), the
  one-sided test of a one-point function (correction C1), extrapolation by each side's
  PROL, LOG rules on either axis; complex ordinates interpolate linearly.
- ``nappe_value``: §3.10, the same rule applied on the parameter axis then on the members.
- ``combine``: §3.2 binary + and × on the homogenised support; ``homogenise_nappes``: C2.
- ``integrate`` (TRAPEZE, SIMPSON with the reference's weights — they sum to 4 when
  consecutive steps differ: quirk §3.7, reproduced), ``derive``, ``nigam_spectrum``,
  ``fft_real``/``fft_complex`` (§3.11).

Functions are ``ressort.base.concepts.Function`` values; these helpers return new ones and
raise ``FunctionDomainError`` (a located-by-the-caller DeckError) when a value does not
exist.
"""

from __future__ import annotations

import dataclasses
import math
from bisect import bisect_left

import numpy as np

from ressort.base.concepts import ComplexFunction, Function, Nappe
from ressort.functions.evaluate import FunctionDomainError

TOLERANCE = 1e-6


def _label(function: Function) -> str:
    return f"function {function.name}" if function.name else "the function"


# ----------------------------------------------------------------------------- §1.2


def _interpolate(x1: float, x2: float, y1, y2, v: float, rule: tuple[str, str],
                 label: str):
    """The value on [x1, x2] (or its extension) at v, §1.2 step 5."""
    if abs(v - x1) < TOLERANCE * abs(x1):
        return y1
    if abs(v - x2) < TOLERANCE * abs(x2):
        return y2
    rx, ry = rule
    if rx == "NON" or ry == "NON":
        raise FunctionDomainError(
            f"{label} has INTERPOL='NON' and {v:.10g} is not one of its abscissae",
            hint="give INTERPOL='LIN' (RECU_FONCTION and CALC_FONCTION accept it) to "
                 "interpolate between the points")
    if rx == "LOG" and (x1 <= 0 or x2 <= 0 or v <= 0):
        raise FunctionDomainError(f"{label}: logarithmic abscissae need positive values "
                                  f"(at {v:.10g})")
    if ry == "LOG" and (np.real(y1) <= 0 or np.real(y2) <= 0):
        raise FunctionDomainError(f"{label}: logarithmic ordinates need positive values "
                                  f"(near {v:.10g})")
    if rx == "LIN" and ry == "LIN":
        return y1 + (y2 - y1) * (v - x1) / (x2 - x1)
    if rx == "LIN" and ry == "LOG":
        return math.exp(math.log(y1) + (v - x1) * (math.log(y2) - math.log(y1)) / (x2 - x1))
    if rx == "LOG" and ry == "LOG":
        return math.exp(math.log(y1) + (math.log(v) - math.log(x1))
                        * (math.log(y2) - math.log(y1)) / (math.log(x2) - math.log(x1)))
    return y1 + (math.log(v) - math.log(x1)) * (y2 - y1) / (math.log(x2) - math.log(x1))


def _outside(function: Function, v: float, side: str) -> FunctionDomainError:
    keyword = "PROL_GAUCHE" if side == "left" else "PROL_DROITE"
    xs = function.abscissae
    return FunctionDomainError(
        f"{_label(function)} evaluated at {function.parameter} = {v:.10g}, outside its "
        f"definition range [{xs[0]:.10g}, {xs[-1]:.10g}] ({keyword}='EXCLU')",
        hint=f"extend the function, or give {keyword}='CONSTANT' or 'LINEAIRE'")


def value_at(function: Function, v: float):
    """The value of ``function`` at ``v`` (§1.2 with correction C1)."""
    xs, ys = function.abscissae, function.ordinates
    n = len(xs)
    if n == 0:
        raise FunctionDomainError(f"{_label(function)} has no points")
    x1 = float(xs[0])
    if n == 1:
        if v - x1 <= TOLERANCE * abs(x1) or function.right != "EXCLU":
            return ys[0]
        raise _outside(function, v, "right")
    i = bisect_left(xs.tolist() if isinstance(xs, np.ndarray) and n < 64 else xs, v)
    rule = function.interpolation
    label = _label(function)
    if i == 0:
        x2 = float(xs[1])
        if abs(v - x1) / (x2 - x1) <= TOLERANCE:
            return ys[0]
        if function.left == "EXCLU":
            raise _outside(function, v, "left")
        if function.left == "CONSTANT":
            return ys[0]
        return _interpolate(x1, x2, ys[0], ys[1], v, rule, label)
    if i == n:
        xn, xm = float(xs[-1]), float(xs[-2])
        if abs(v - xn) / (xn - xm) <= TOLERANCE:
            return ys[-1]
        if function.right == "EXCLU":
            raise _outside(function, v, "right")
        if function.right == "CONSTANT":
            return ys[-1]
        return _interpolate(xm, xn, ys[-2], ys[-1], v, rule, label)
    return _interpolate(float(xs[i - 1]), float(xs[i]), ys[i - 1], ys[i], v, rule, label)


def values_at(function: Function, points: np.ndarray) -> np.ndarray:
    """``value_at`` at every point (vectorised for LIN/LIN and NON interiors)."""
    points = np.asarray(points, dtype=np.float64)
    xs = np.asarray(function.abscissae, dtype=np.float64)
    ys = np.asarray(function.ordinates)
    complex_values = np.iscomplexobj(ys)
    out = np.empty(points.size, dtype=np.complex128 if complex_values else np.float64)
    n = xs.size
    if n < 2 or function.interpolation not in (("LIN", "LIN"), ("NON", "NON")):
        for k, v in enumerate(points.tolist()):
            out[k] = value_at(function, v)
        return out
    i = np.searchsorted(xs, points, side="left")
    inner = (i > 0) & (i < n)
    rest = np.flatnonzero(~inner)
    for k in rest.tolist():
        out[k] = value_at(function, float(points[k]))
    k = np.flatnonzero(inner)
    if k.size:
        lo, hi = i[k] - 1, i[k]
        x1, x2, y1, y2, v = xs[lo], xs[hi], ys[lo], ys[hi], points[k]
        at1 = np.abs(v - x1) < TOLERANCE * np.abs(x1)
        at2 = ~at1 & (np.abs(v - x2) < TOLERANCE * np.abs(x2))
        between = ~(at1 | at2)
        if function.interpolation == ("NON", "NON") and between.any():
            bad = float(v[between][0])
            raise FunctionDomainError(
                f"{_label(function)} has INTERPOL='NON' and {bad:.10g} is not one of its "
                "abscissae", hint="give INTERPOL='LIN' to interpolate between the points")
        with np.errstate(invalid="ignore", divide="ignore"):
            linear = y1 + (y2 - y1) * (v - x1) / (x2 - x1)
        out[k] = np.where(at1, y1, np.where(at2, y2, linear))
    return out


# ----------------------------------------------------------------------------- nappes


def nappe_value(nappe: Nappe, p: float, x: float) -> float:
    """The nappe at parameter ``p``, abscissa ``x`` (§3.10: §1.2 on both axes)."""
    values = np.asarray(nappe.values, dtype=np.float64)
    n = values.size
    members = nappe.members
    label = f"nappe {nappe.name}" if nappe.name else "the nappe"
    p1 = float(values[0])
    if n == 1:
        if p - p1 <= TOLERANCE * abs(p1) or nappe.right != "EXCLU":
            return value_at(members[0], x)
        raise FunctionDomainError(f"{label} evaluated at {nappe.parameter} = {p:.10g}, "
                                  f"beyond its only value {p1:.10g}")
    i = bisect_left(values.tolist(), p)
    if i == 0:
        if abs(p - p1) / (float(values[1]) - p1) <= TOLERANCE:
            return value_at(members[0], x)
        if nappe.left == "EXCLU":
            raise FunctionDomainError(f"{label} evaluated at {nappe.parameter} = {p:.10g}, "
                                      f"below its first value {p1:.10g} (PROL_GAUCHE='EXCLU')")
        if nappe.left == "CONSTANT":
            return value_at(members[0], x)
        lo, hi = 0, 1
    elif i == n:
        pn, pm = float(values[-1]), float(values[-2])
        if abs(p - pn) / (pn - pm) <= TOLERANCE:
            return value_at(members[-1], x)
        if nappe.right == "EXCLU":
            raise FunctionDomainError(f"{label} evaluated at {nappe.parameter} = {p:.10g}, "
                                      f"beyond its last value {pn:.10g} (PROL_DROITE='EXCLU')")
        if nappe.right == "CONSTANT":
            return value_at(members[-1], x)
        lo, hi = n - 2, n - 1
    else:
        lo, hi = i - 1, i
    y1 = value_at(members[lo], x)
    y2 = value_at(members[hi], x)
    return _interpolate(float(values[lo]), float(values[hi]), y1, y2, p, nappe.interpolation,
                        label)


# ----------------------------------------------------------------------------- §3.2


def _support(f: Function, g: Function) -> tuple[np.ndarray, str, str]:
    """Homogenised support of f ⊕ g and its PROL_GAUCHE / PROL_DROITE (§3.2)."""
    fx, gx = f.abscissae, g.abscissae
    if gx[0] > fx[0]:
        reference = f if g.left != "EXCLU" else g
    else:
        reference = g if f.left != "EXCLU" else f
    xmin, left = float(reference.abscissae[0]), reference.left
    if fx[-1] > gx[-1]:
        reference = f if g.right != "EXCLU" else g
    else:
        reference = g if f.right != "EXCLU" else f
    xmax, right = float(reference.abscissae[-1]), reference.right
    union = np.clip(np.concatenate([fx, gx]), xmin, xmax)
    return np.unique(union), left, right


def _like(function: Function, xs: np.ndarray, ys: np.ndarray, **changes) -> Function:
    """A function with ``function``'s attributes on new points (complex if ys is)."""
    cls = ComplexFunction if np.iscomplexobj(ys) else Function
    fields = {f.name: getattr(function, f.name) for f in dataclasses.fields(Function)}
    fields.update(abscissae=np.asarray(xs, dtype=np.float64), ordinates=np.asarray(ys))
    fields.update(changes)
    result = cls(**fields)
    result.name = ""
    return result


def combine(f: Function, g: Function | float, operation: str) -> Function:
    """f + g or f × g (operation '+' / '*'), §3.2; g may be a number."""
    if not isinstance(g, Function):
        ys = f.ordinates + g if operation == "+" else f.ordinates * g
        return _like(f, f.abscissae, ys)
    xs, left, right = _support(f, g)
    a, b = values_at(f, xs), values_at(g, xs)
    return _like(f, xs, a + b if operation == "+" else a * b, left=left, right=right)


def scale(f: Function, coefficient: float | complex) -> Function:
    return _like(f, f.abscissae, f.ordinates * coefficient)


def linear_combination(functions: list[Function], coefficients: list) -> Function:
    """Σ c_k f_k evaluated left to right as (c_k f_k) + R_{k−1} (§3.3), then the first
    function's attributes."""
    result = scale(functions[0], coefficients[0])
    for function, coefficient in zip(functions[1:], coefficients[1:], strict=True):
        result = combine(scale(function, coefficient), result, "+")
    first = functions[0]
    return _like(result, result.abscissae, result.ordinates,
                 interpolation=first.interpolation, parameter=first.parameter,
                 result=first.result, left=first.left, right=first.right)


def power(f: Function, exponent: int) -> Function:
    result = f
    for _ in range(exponent - 1):
        result = combine(result, f, "*")
    return _like(result, result.abscissae, result.ordinates, interpolation=f.interpolation,
                 parameter=f.parameter, result=f.result, left=f.left, right=f.right)


def envelope(functions: list[Function], criterion: str) -> Function:
    """SUP / INF of functions on the union of their abscissae (§3.5)."""
    xs = np.unique(np.concatenate([f.abscissae for f in functions]))
    stack = np.vstack([values_at(f, xs) for f in functions])
    ys = stack.max(axis=0) if criterion == "SUP" else stack.min(axis=0)
    return _like(functions[0], xs, ys)


def resample(f: Function, points: np.ndarray) -> Function:
    return _like(f, points, values_at(f, points))


# ----------------------------------------------------------------------------- nappes §3.1


def homogenise_nappes(nappes: list[Nappe]) -> list[Nappe]:
    """Bring nappes to a common parameter support (correction C2)."""
    result = []
    for nappe in nappes:
        current = nappe
        for other in nappes:
            if other is nappe:
                continue
            values = list(np.asarray(current.values, dtype=np.float64))
            members = list(current.members)
            for p, member in zip(np.asarray(other.values).tolist(), other.members,
                                 strict=True):
                if any(p == v for v in values):
                    continue
                ys = np.array([nappe_value(current, p, x) for x in member.abscissae.tolist()])
                added = _like(member, member.abscissae, ys)
                position = bisect_left(values, p)
                values.insert(position, p)
                members.insert(position, added)
            current = dataclasses.replace(current, values=np.asarray(values), members=members)
            current.name = nappe.name
        result.append(current)
    return result


# ----------------------------------------------------------------------------- §3.7–3.9


def integrate(f: Function, method: str = "TRAPEZE", constant: float = 0.0) -> np.ndarray:
    """The primitive's values on the function's own abscissae (§3.7)."""
    x = np.asarray(f.abscissae, dtype=np.float64)
    y = np.asarray(f.ordinates)
    n = x.size
    out = np.empty(n, dtype=y.dtype if np.iscomplexobj(y) else np.float64)
    if n == 0:
        return out
    if method == "TRAPEZE":
        out[0] = constant
        if n > 1:
            out[1:] = constant + np.cumsum((y[1:] + y[:-1]) / 2.0 * (x[1:] - x[:-1]))
        return out
    out[0] = constant
    if n > 1:
        out[1] = constant + (y[0] + y[1]) * (x[1] - x[0]) / 2.0
    for i in range(2, n):
        h1 = x[i - 1] - x[i - 2]
        h2 = x[i] - x[i - 1]
        delta = h2 - h1
        if h1 == 0.0 or h2 == 0.0 or abs(delta / h1) <= 1e-4:
            wa, wm, wb = 1.0, 4.0, 1.0
        else:
            e = delta / (h1 * h2)
            wa, wm, wb = 1.0 - e * h2, 2.0 + e * delta, 1.0 + e * h1
        out[i] = out[i - 2] + (h1 + h2) / 6.0 * (wa * y[i - 2] + wm * y[i - 1] + wb * y[i])
    return out


def derive(f: Function) -> np.ndarray:
    """Slopes: one-sided at the ends, step-weighted average of adjacent slopes inside."""
    x = np.asarray(f.abscissae, dtype=np.float64)
    y = np.asarray(f.ordinates)
    if x.size < 2:
        raise FunctionDomainError(f"{_label(f)} has fewer than two points: no derivative")
    h = np.diff(x)
    p = np.diff(y) / h
    out = np.empty(x.size, dtype=p.dtype)
    out[0], out[-1] = p[0], p[-1]
    out[1:-1] = (p[1:] * h[1:] + p[:-1] * h[:-1]) / (h[:-1] + h[1:])
    return out


def renamed_after_integration(name: str) -> str:
    if name.startswith("VITE"):
        return "DEPL"
    if name.startswith("ACCE"):
        return "VITE"
    return name


def renamed_after_derivation(name: str) -> str:
    if name.startswith("DEPL"):
        return "VITE"
    if name.startswith("VITE"):
        return "ACCE"
    return name


# ----------------------------------------------------------------------------- §3.10


DEFAULT_FREQUENCIES = np.concatenate([
    0.2 + 0.05 * np.arange(56), 3.0 + 0.075 * np.arange(8), 3.6 + 0.1 * np.arange(14),
    5.0 + 0.125 * np.arange(24), 8.0 + 0.25 * np.arange(28), 15.0 + 0.5 * np.arange(6),
    18.0 + 1.0 * np.arange(4), 22.0 + 1.5 * np.arange(10)])


def nigam_peaks(t: np.ndarray, a: np.ndarray, frequencies: np.ndarray,
                damping: float) -> np.ndarray:
    """Peak |x| of x'' + 2ξωx' + ω²x = a(t) (a linear between samples), x(t1)=x'(t1)=0,
    sampled at t_2..t_N, for every frequency at once (exact piecewise-linear
    integration, Nigam & Jennings; the recurrence of §3.10)."""
    w = 2.0 * math.pi * np.asarray(frequencies, dtype=np.float64)
    wd = w * math.sqrt(1.0 - damping * damping)
    w2 = w * w
    x = np.zeros_like(w)
    v = np.zeros_like(w)
    peak = np.zeros_like(w)
    t = np.asarray(t, dtype=np.float64)
    a = np.asarray(a, dtype=np.float64)
    for i in range(t.size - 1):
        h = t[i + 1] - t[i]
        k = (a[i + 1] - a[i]) / h
        big_a = x - (a[i] - 2.0 * damping * k / w) / w2
        big_b = (v - k / w2 + damping * w * big_a) / wd
        c, s, e = np.cos(wd * h), np.sin(wd * h), np.exp(-damping * w * h)
        harmonic = big_a * c + big_b * s
        x = e * harmonic + (a[i + 1] - 2.0 * damping * k / w) / w2
        v = e * (-damping * w * harmonic + wd * (-big_a * s + big_b * c)) + k / w2
        np.maximum(peak, np.abs(x), out=peak)
    return peak


# ----------------------------------------------------------------------------- §3.11


def padded_length(n: int, method: str) -> int:
    p = int(math.log(n) / math.log(2))
    if method == "TRONCATURE":
        return 2 ** p
    if method == "PROL_ZERO":
        return 2 ** (p + 1) if n > 2 ** p else n
    return n


def fft_real(x: np.ndarray, y: np.ndarray, method: str) -> tuple[np.ndarray, np.ndarray]:
    """Unnormalised DFT of a constant-step real signal: (frequencies, complex values)."""
    h = float(x[1] - x[0])
    length = padded_length(y.size, method)
    samples = np.zeros(length, dtype=np.float64)
    count = min(length, y.size)
    samples[:count] = y[:count]
    values = np.fft.fft(samples)
    frequencies = np.arange(length) * (1.0 / (h * length))
    return frequencies, values


def fft_complex(x: np.ndarray, y: np.ndarray, method: str, symmetric: bool
                ) -> tuple[np.ndarray, np.ndarray]:
    """Inverse DFT of a spectrum (SYME='OUI' as given; 'NON': mirrored first), §3.11."""
    df = float(x[1] - x[0])
    if symmetric:
        values = np.asarray(y, dtype=np.complex128)
    else:
        length = padded_length(y.size, method)
        p = np.zeros(length, dtype=np.complex128)
        count = min(length, y.size)
        p[:count] = y[:count]
        m = p.size
        if m % 2 == 0:
            tail = np.concatenate([[complex((4.0 * p[-1].real - p[-2].real) / 3.0)],
                                   np.conj(p[1:][::-1])])
            values = np.concatenate([p, tail])
        else:
            last = p[-1]
            if abs(last.imag) < 1e-6 * abs(last.real):
                last = complex(last.real)
            else:
                last = complex((4.0 * p[-2].real - p[-3].real) / 3.0)
            values = np.concatenate([p[:-1], [last], np.conj(p[1:-1][::-1])])
    length = values.size
    signal = np.fft.ifft(values).real
    instants = np.arange(length) / (df * length)
    return instants, signal
