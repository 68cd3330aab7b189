"""Evaluation of tabulated functions (``fonction`` concepts), vectorised with numpy.

A tabulated function is a strictly increasing list of abscissae with one ordinate each,
an interpolation rule per axis (``LIN`` or ``LOG``; ``NON`` allows only the tabulated
points) and an extrapolation rule per side: ``CONSTANT`` (the end value), ``LINEAIRE``
(the end segment continued) or ``EXCLU`` (evaluating outside is an error).

Kept apart from the command modules so that every user of a function (TEST_FONCTION,
CALC_FONC_INTERP, the dynamics when it is not in its compiled kernel) computes the same
numbers. Errors are ``FunctionDomainError`` — a ``DeckError`` without location, so it
reaches the user cleanly even when nobody catches it; commands re-raise it at their span.
"""

from __future__ import annotations

import numpy as np

from ressort.base.concepts import Function
from ressort.base.diagnostics import DeckError, Diagnostic

EXTRAPOLATIONS = ("CONSTANT", "LINEAIRE", "EXCLU")
INTERPOLATIONS = ("LIN", "LOG", "NON")

# Points this close to an end (relative to the function's extent) count as inside: they
# are rounding noise of a computed abscissa (e.g. the last instant of a time loop), not
# a request to extrapolate.
END_TOLERANCE = 1e-12


class FunctionDomainError(DeckError):
    """A tabulated function was evaluated where it is not defined."""

    def __init__(self, message: str, hint: str | None = None):
        super().__init__(Diagnostic("E-FUNCTION-DOMAIN", message, None, hint=hint))
        self.message = message
        self.hint = hint


def normalise_interpolation(value: str | tuple[str, ...] | list[str]) -> tuple[str, str]:
    """INTERPOL takes one value for both axes or a pair (abscissa, ordinate)."""
    values = (value,) if isinstance(value, str) else tuple(value)
    if len(values) == 1:
        values = (values[0], values[0])
    if len(values) != 2:
        raise ValueError(f"INTERPOL takes 1 or 2 values, not {len(values)}")
    return values[0], values[1]


def evaluate_function(function: Function, x: float | np.ndarray) -> float | np.ndarray:
    """Values of ``function`` at ``x`` (a scalar gives a float, an array an array)."""
    return evaluate_tabulated(
        x, function.abscissae, function.ordinates, interpolation=function.interpolation,
        left=function.left, right=function.right, name=function.name,
        parameter=function.parameter,
    )


def evaluate_tabulated(x: float | np.ndarray, abscissae: np.ndarray, ordinates: np.ndarray,
                       interpolation: tuple[str, str] = ("LIN", "LIN"),
                       left: str = "EXCLU", right: str = "EXCLU", name: str = "",
                       parameter: str = "") -> float | np.ndarray:
    """Interpolate/extrapolate the table (abscissae strictly increasing) at ``x``."""
    scalar = np.ndim(x) == 0
    points = np.atleast_1d(np.asarray(x, dtype=np.float64))
    xs = np.asarray(abscissae, dtype=np.float64)
    ys = np.asarray(ordinates, dtype=np.float64)
    label = f"function {name}" if name else "the function"
    axis = f"{parameter} = " if parameter else ""
    if xs.size == 0:
        raise FunctionDomainError(f"{label} has no values")
    if np.isnan(points).any():
        raise FunctionDomainError(f"{label} evaluated at NaN")
    low, high = xs[0], xs[-1]
    slack = END_TOLERANCE * max(1.0, abs(low), abs(high), high - low)
    _check_side(points, low, slack, left, "left", label, axis, xs)
    _check_side(points, high, slack, right, "right", label, axis, xs)
    points = np.where(np.abs(points - low) <= slack, low, points)
    points = np.where(np.abs(points - high) <= slack, high, points)

    interp_x, interp_y = normalise_interpolation(interpolation)
    if "NON" in (interp_x, interp_y):
        result = _exact_points(points, xs, ys, label, axis)
    else:
        result = _piecewise_linear(points, xs, ys, interp_x, interp_y, left, right, label)
    return float(result[0]) if scalar else result


def _check_side(points: np.ndarray, bound: float, slack: float, rule: str, side: str,
                label: str, axis: str, xs: np.ndarray) -> None:
    if rule != "EXCLU":
        return
    outside = points < bound - slack if side == "left" else points > bound + slack
    if outside.any():
        worst = points[outside].min() if side == "left" else points[outside].max()
        keyword = "PROL_GAUCHE" if side == "left" else "PROL_DROITE"
        raise FunctionDomainError(
            f"{label} evaluated at {axis}{worst:.10g}, outside its definition range "
            f"[{xs[0]:.10g}, {xs[-1]:.10g}] ({keyword}='EXCLU')",
            hint=f"extend the function's abscissae, or give {keyword}='CONSTANT' or "
                 f"'LINEAIRE' to extrapolate",
        )


def _exact_points(points: np.ndarray, xs: np.ndarray, ys: np.ndarray, label: str,
                  axis: str) -> np.ndarray:
    """INTERPOL='NON': only the tabulated abscissae have a value."""
    index = np.clip(np.searchsorted(xs, points), 0, xs.size - 1)
    hit = xs[index] == points
    if not hit.all():
        missing = points[~hit][0]
        raise FunctionDomainError(
            f"{label} has INTERPOL='NON' and {axis}{missing:.10g} is not one of its abscissae",
            hint="use INTERPOL='LIN' to interpolate between the tabulated points")
    return ys[index].copy()


def _piecewise_linear(points: np.ndarray, xs: np.ndarray, ys: np.ndarray, interp_x: str,
                      interp_y: str, left: str, right: str, label: str) -> np.ndarray:
    """Linear interpolation in the (possibly logarithmic) axes, with extrapolation."""
    tx = _to_axis(xs, interp_x, label, "abscissae")
    ty = _to_axis(ys, interp_y, label, "ordinates")
    if interp_x == "LOG" and (points <= 0).any():
        raise FunctionDomainError(f"{label} has a logarithmic abscissa and cannot be evaluated "
                                  f"at {points[points <= 0][0]:.10g} <= 0")
    tp = np.log(points) if interp_x == "LOG" else points
    values = np.interp(tp, tx, ty)
    if tx.size >= 2:
        if left == "LINEAIRE":
            below = tp < tx[0]
            slope = (ty[1] - ty[0]) / (tx[1] - tx[0])
            values[below] = ty[0] + slope * (tp[below] - tx[0])
        if right == "LINEAIRE":
            above = tp > tx[-1]
            slope = (ty[-1] - ty[-2]) / (tx[-1] - tx[-2])
            values[above] = ty[-1] + slope * (tp[above] - tx[-1])
    # np.interp already holds the end values outside: that is CONSTANT (and EXCLU points
    # were rejected before).
    return np.exp(values) if interp_y == "LOG" else values


def _to_axis(values: np.ndarray, rule: str, label: str, what: str) -> np.ndarray:
    if rule != "LOG":
        return values
    if (values <= 0).any():
        raise FunctionDomainError(f"{label} has a logarithmic scale but non-positive {what}")
    return np.log(values)


def check_function_table(abscissae: np.ndarray, ordinates: np.ndarray,
                         interpolation: tuple[str, str]) -> str | None:
    """Why the table cannot define a function (None when it can)."""
    if abscissae.size != ordinates.size:
        return (f"{abscissae.size} abscissae but {ordinates.size} ordinates: "
                "they must be as many")
    if abscissae.size == 0:
        return "the function has no points"
    if not (np.isfinite(abscissae).all() and np.isfinite(ordinates).all()):
        return "the function's values must be finite numbers"
    steps = np.diff(abscissae)
    if (steps <= 0).any():
        i = int(np.argmax(steps <= 0))
        return (f"abscissae must be strictly increasing: point {i + 2} "
                f"({abscissae[i + 1]:.10g}) does not follow point {i + 1} ({abscissae[i]:.10g})")
    interp_x, interp_y = interpolation
    if interp_x == "LOG" and (abscissae <= 0).any():
        return "INTERPOL='LOG' on the abscissa needs positive abscissae"
    if interp_y == "LOG" and (ordinates <= 0).any():
        return "INTERPOL='LOG' on the ordinate needs positive ordinates"
    return None
