"""MODE_ITER_INV (AJUSTE): the eigenvectors as the reference's inverse iteration leaves them.

Ressort's eigenvectors are exact. The reference's are those of an inverse iteration started
from a pseudo-random vector and stopped by a loose test, and they are exact too — to round-off —
whenever its shift is close to the eigenvalue, which is the rule. One path is an exception, and
a deck sees it (sdld103a, docs/seismic.md): when a trial shift of the AJUSTE secant search makes
the factorisation lose NPREC (8) decimals or more (the trial lies very close to an eigenvalue),
the search stops and the inverse iteration starts from 1.01 × that trial. Four
iterations later the stopping test is met and the mode still holds (σ − λ)⁴ / (λ_k − σ)⁴ of its
neighbours, weighted by the start vector: a 1e-7 contamination that a modal transient under
DIAG storage carries into every displacement. This module re-runs that chain (facts read in the
reference's vpdich, vpinte, vp1pro, vp1ite, ggubs, op0024 numbering conventions) and hands back
the vectors; frequencies stay the exact ones (the reference's differ by the square of the
contamination).

What is reproduced, per interval of the band [FREQ first, FREQ last] (ω² bounds):

- bisection (vpdich): while an interval holds two eigenvalues or more (Sturm counts) and is wider
  than PREC_SEPARE × its midpoint, split it at the midpoint; at most NMAX_ITER_SEPARE passes;
- secant (vpinte, AJUSTE): on det(K − σM) with the reference's weights 2^((p−1)(p−2)/2) for a
  bound kept p times, the first three trials kept (f2 − f1)/20 inside the bracket, a bisection
  when the determinant grows; stop when |σ_prev − σ| ≤ PREC_AJUSTE σ_prev (the shift is then the
  secant point of the last bracket) or when the trial matrix is singular (shift 1.01 × trial);
- inverse iteration (vp1ite, CALC_MODE OPTION='DIRECT'): x₀ = ggubs(seed 526815) over the
  reference's equations, M x₀ on the free dofs, then x ← (K − σM)⁻¹ M x̂ with the reference's
  normalisations and its stopping test |1 − |x̂ₙ₋₁ᵀ M xₙ / xₙᵀ M xₙ|| < CALC_MODE PREC, at most
  NMAX_ITER iterations.

Decisions where the reference's data are out of reach:

- Determinants and Sturm counts come from the exact spectrum of the free dofs (det ∝ Π(λᵢ − σ):
  the reference's Lagrange blocks only scale it, which the secant does not see).
- "Loses NPREC decimals": the reference reads it from its pivots (the ratio of a diagonal term
  to its pivot, worst over every equation, Lagrange multipliers included), which depends on its
  elimination order. Ressort reads it from the trial's relative distance to the nearest
  eigenvalue, log10(|σ| / min |λᵢ − σ|), and flags the trial when that reaches NPREC + 2
  (``MARGIN``): within 1e-10 relative by default. The margin is calibrated on the decks that see
  it, the only data there are: on sdld103a a trial 4e-12 from λ₂ is flagged (its 10-digit
  displacements of 2012 are met to 1e-11 only so); on sdld22a (and sdld21b, sdld22b, sdld29a,
  the same 8-mass chain) trials 5.8e-9 and 5.8e-10 from λ₆ and λ₇ are not (flagged, they move
  a generalized amplitude of mode 7 by 1e-5, which the deck, met at 1e-6 with exact modes,
  refuses). A conditioning over the whole spectrum (max gap / min gap) would flag nearly every
  trial of a beam, whose spectrum spans many decades.
- The reference's equation numbering: nodes in mesh order; for each node, one Lagrange
  multiplier per blocked dof before its dofs and one after (DDL_IMPO dualised twice), its dofs in
  component order. With LIAISON_DDL relations (other multipliers) the chain is not re-run.
- Only the modes whose secant stopped on a singular trial are re-run: from a shift the secant
  converged on (|σ − λ| ≤ 1e-4 λ or far less) the inverse iteration meets its test with the
  neighbours below round-off (checked on sdld103a's modes 1 and 3: 1e-16). A secant that ran
  out of iterations (NMAX_ITER_AJUSTE) is not re-run either.
- Only dense problems (up to eigen.DENSE_LIMIT free dofs) whose every interval isolates one
  eigenvalue are re-run; anything else keeps the exact vectors.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

SEED = 526815.0
SINGULAR = 1.01  # the factor vpinte applies to a singular trial shift
MARGIN = 2  # decimals beyond NPREC before a trial counts as singular (module docstring)


@dataclass(frozen=True)
class Shift:
    """The shift the inverse iteration of one mode starts from; ``singular``: the secant
    stopped on a singular trial (the shift is 1.01 × the trial)."""

    value: float
    singular: bool


@dataclass(frozen=True)
class Settings:
    """The keywords of CALC_FREQ, CALC_MODE and SOLVEUR the chain reads."""

    prec_separe: float = 1.0e-4
    nmax_iter_separe: int = 30
    prec_ajuste: float = 1.0e-4
    nmax_iter_ajuste: int = 15
    nmax_freq: int = 0
    prec: float = 1.0e-5
    nmax_iter: int = 30
    nprec: int = 8


def ggubs(count: int, seed: float = SEED) -> np.ndarray:
    """The reference's uniform generator (multiplicative congruential, 16807 mod 2³¹ − 1),
    in its floating-point form: the same numbers bit for bit."""
    out = np.empty(count)
    for i in range(count):
        whole = int(16807.0 * seed / 2147483647.0)
        seed = 16807.0 * seed - whole * 2147483647.0
        out[i] = seed / 2147483648.0
    return out


def reference_positions(dofs: list[tuple[int, str]], blocked: np.ndarray) -> tuple[int, np.ndarray]:
    """(number of equations, equation of each dof) in the reference's numbering: per node in
    order, a Lagrange multiplier per blocked dof, the node's dofs, a multiplier per blocked dof."""
    positions = np.empty(len(dofs), dtype=np.int64)
    equation = 0
    i = 0
    while i < len(dofs):
        node = dofs[i][0]
        j = i
        while j < len(dofs) and dofs[j][0] == node:
            j += 1
        multipliers = int(np.count_nonzero(blocked[i:j]))
        equation += multipliers
        positions[i:j] = np.arange(equation, equation + (j - i))
        equation += (j - i) + multipliers
        i = j
    return equation, positions


class _Pencil:
    """det(K − σM) and Sturm counts from the exact spectrum of the free dofs."""

    def __init__(self, omega2: np.ndarray, nprec: int):
        self.omega2 = np.sort(np.asarray(omega2, dtype=float))
        self.nprec = nprec

    def sturm(self, sigma: float) -> int:
        return int(np.count_nonzero(self.omega2 < sigma))

    def det(self, sigma: float) -> tuple[float, int]:
        """(mantissa, exponent): det ∝ Π(λᵢ − σ) = mantissa · 10^exponent."""
        gaps = self.omega2 - sigma
        if np.any(gaps == 0.0):
            return 0.0, 0
        log = float(np.sum(np.log10(np.abs(gaps))))
        exponent = math.floor(log)
        sign = -1.0 if np.count_nonzero(gaps < 0) % 2 else 1.0
        return sign * 10.0 ** (log - exponent), exponent

    def singular(self, sigma: float) -> bool:
        """The reference's factorisation of K − σM would lose NPREC decimals or more: σ lies
        within 10^-(NPREC + MARGIN) relative of an eigenvalue (module docstring)."""
        gap = float(np.abs(self.omega2 - sigma).min())
        if gap == 0.0:
            return True
        return sigma != 0.0 and int(math.log10(abs(sigma) / gap)) >= self.nprec + MARGIN


def _bisect(pencil: _Pencil, valp: list[float], ieme: list[int], dets: list[tuple[float, int]],
            settings: Settings, wanted: int) -> None:
    """vpdich: split the intervals holding several eigenvalues, in place."""
    for _ in range(2, settings.nmax_iter_separe + 1):
        again = truncated = False
        intervals = len(valp) - 1
        low = 0
        for _ip in range(intervals):
            high = low + 1
            before = ieme[max(low - 1, 0)]
            after = ieme[min(high + 1, len(valp) - 1)]
            if abs(ieme[low] - ieme[0]) > wanted:
                del valp[low + 1:], ieme[low + 1:], dets[low + 1:]
                truncated = True
                break
            if abs(ieme[high] - ieme[low]) > 1:
                middle = (valp[low] + valp[high]) * 0.5
                if abs(valp[high] - valp[low]) >= settings.prec_separe * middle:
                    again = True
                    count = pencil.sturm(middle)
                    if count == before:
                        place = low
                    elif count == after:
                        place = high
                    else:
                        valp.insert(high, middle)
                        ieme.insert(high, count)
                        dets.insert(high, pencil.det(middle))
                        low += 1
                        place = high
                    valp[place], ieme[place], dets[place] = middle, count, pencil.det(middle)
            low += 1
        if not again and not truncated:
            return


def _secant(pencil: _Pencil, f1: float, f2: float, det1: tuple[float, int],
            det2: tuple[float, int], settings: Settings) -> Shift:
    """vpinte, AJUSTE, one interval holding one eigenvalue: the shift it hands on."""
    scale = det2[1]
    d1, d2 = det1[0] * 10.0 ** (det1[1] - scale), det2[0]
    previous = f1
    kept1 = kept2 = 1
    w1 = w2 = 1.0
    for niter in range(1, settings.nmax_iter_ajuste + 1):
        trial = (w1 * f2 * d1 - w2 * f1 * d2) / (w1 * d1 - w2 * d2)
        if niter <= 3:
            margin = (f2 - f1) / 20.0
            trial = min(max(trial, f1 + margin), f2 - margin)
        bisected = False
        while True:
            mantissa, exponent = pencil.det(trial)
            if pencil.singular(trial):
                return Shift(SINGULAR * trial, True)
            if abs(previous - trial) / previous <= settings.prec_ajuste:
                return Shift((w1 * f2 * d1 - w2 * f1 * d2) / (w1 * d1 - w2 * d2), False)
            previous = trial
            value = mantissa * 10.0 ** (exponent - scale)
            if mantissa * d1 >= 0.0:
                if abs(value) > abs(d1) and not bisected:
                    trial, bisected = (f1 + f2) * 0.5, True
                    continue
                d1, f1 = value, trial
                kept1, kept2 = kept1 + 1, 1
            else:
                if abs(value) > abs(d2) and not bisected:
                    trial, bisected = (f1 + f2) * 0.5, True
                    continue
                d2, f2 = value, trial
                kept2, kept1 = kept2 + 1, 1
            break
        w1 = float(2 ** (((kept1 - 1) * (kept1 - 2)) // 2))
        w2 = float(2 ** (((kept2 - 1) * (kept2 - 2)) // 2))
    return Shift((w1 * f2 * d1 - w2 * f1 * d2) / (w1 * d1 - w2 * d2), False)


def ajuste_shifts(omega2: np.ndarray, bounds: list[float],
                  settings: Settings) -> dict[int, Shift] | None:
    """{rank of the eigenvalue (0-based, in the sorted spectrum): shift of its inverse
    iteration} for the FREQ bounds given as ω² (every one is a bound, as in the reference), or
    None when an interval keeps several eigenvalues (tied modes: not re-run)."""
    pencil = _Pencil(omega2, settings.nprec)
    valp = [float(b) for b in bounds]
    ieme = [pencil.sturm(b) for b in valp]
    dets = [pencil.det(b) for b in valp]
    wanted = settings.nmax_freq or (ieme[-1] - ieme[0])
    _bisect(pencil, valp, ieme, dets, settings, wanted)
    shifts: dict[int, Shift] = {}
    for j in range(len(valp) - 1):
        holds = ieme[j + 1] - ieme[j]
        if holds == 0:
            continue
        if holds > 1 or valp[j] == 0.0:
            return None
        shifts[ieme[j + 1] - 1] = _secant(pencil, valp[j], valp[j + 1], dets[j], dets[j + 1],
                                          settings)
    return shifts


def inverse_iteration(k: np.ndarray, m: np.ndarray, shift: float, x0: np.ndarray,
                      mx0: np.ndarray, settings: Settings) -> np.ndarray:
    """vp1ite (OPTION='DIRECT'): the vector on the free dofs, unnormalised.

    ``x0`` is the start vector on the free dofs and ``mx0`` = M x₀ there (the blocked dofs'
    share of x₀ included); ``k``, ``m`` the dense free-dof matrices. Each pass solves with the
    normalised M xₙ₋₁ and stops when the old iterate, scaled by 1/‖xₙ‖_M, and M x̂ₙ have a
    product within PREC of ±1 — the reference's normalisations, step for step."""
    factors = scipy.linalg.lu_factor(k - shift * m)
    product = float(x0 @ mx0)
    coef = 1.0 / math.sqrt(abs(product))
    old = coef * np.asarray(x0, dtype=float)
    rhs = math.copysign(coef, product) * np.asarray(mx0, dtype=float)
    x = rhs
    for _ in range(settings.nmax_iter):
        x = scipy.linalg.lu_solve(factors, rhs)
        mx = m @ x
        norm2 = float(x @ mx)
        coef = 1.0 / math.sqrt(abs(norm2))
        old = coef * old
        rhs = math.copysign(coef, norm2) * mx
        if abs(abs(float(old @ rhs)) - 1.0) < settings.prec:
            break
        old = x
    return x


def reference_vectors(dofs: list[tuple[int, str]], blocked: np.ndarray, mass: object,
                      k_free: np.ndarray, m_free: np.ndarray, omega2: np.ndarray,
                      vectors: np.ndarray, chosen: np.ndarray, bounds: list[float],
                      settings: Settings) -> np.ndarray:
    """The columns ``chosen`` of ``vectors`` (exact, M-normed, free dofs) as the reference's
    AJUSTE chain leaves them, each with its exact vector's sign and M-norm; a column whose
    rank the chain does not re-run keeps its exact vector.

    ``mass`` is the full-numbering mass (sparse), ``bounds`` the FREQ bounds as ω²,
    ``omega2`` the complete sorted spectrum of the free dofs."""
    out = vectors[:, chosen].copy()
    shifts = ajuste_shifts(omega2, bounds, settings)
    if not shifts:
        return out
    count, positions = reference_positions(dofs, blocked)
    x0_full = ggubs(count)[positions]
    free = ~blocked
    mx0 = np.asarray(mass @ x0_full).ravel()[free]  # type: ignore[operator]
    x0 = x0_full[free]
    for column, rank in enumerate(chosen):
        shift = shifts.get(int(rank))
        if shift is None or not shift.singular:  # a shift that close gives the exact vector
            continue
        x = inverse_iteration(k_free, m_free, shift.value, x0, mx0, settings)
        exact = vectors[:, rank]
        overlap = float(x @ (m_free @ exact))
        if overlap == 0.0:
            continue
        norm = math.sqrt(float(exact @ (m_free @ exact)) / float(x @ (m_free @ x)))
        out[:, column] = math.copysign(norm, overlap) * x
    return out
