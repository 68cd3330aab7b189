"""Sturm counts: how many eigenvalues of K φ = ω² M φ lie below a shift, and the
reference's moves of a shift whose factorisation is singular (longtail_commands.md §12.2,
§19.3).

The count is the number of negative pivots of an LDLᵀ factorisation of K − σM on the free
dofs (Sylvester's law of inertia; we eliminate blocked dofs, so there are no Lagrange
pivots to cancel). The factorisation is symmetric, diagonal pivots only, as the
reference's direct solvers do; a pivot that has lost more than NPREC decimal digits
against the matrix's diagonal term declares the factorisation singular.

A singular bound is moved (§12.2, vpfopr): if |σ| < ω_c² (ω_c = 2π SEUIL_FREQ) it becomes
−ω_c² for a lower bound, +ω_c² for an upper one, with no further move; otherwise it moves
away by max(ω_c², p|σ|), p = PREC_SHIFT doubling at each retry, at most NMAX_ITER_SHIFT
retries, then the last count is used with a warning. So a band starting just above 0 on a
structure with rigid-body modes counts (and returns) them (T10).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from ressort.commands.context import RunContext

DENSE_COUNT = 4000


@dataclass(frozen=True)
class Inertia:
    """The factorisation's verdict at one shift: negative pivots, and whether a pivot was
    declared zero (``negative`` is then still the count the pivots give)."""

    negative: int
    singular: bool


@dataclass(frozen=True)
class ShiftRules:
    """COMPTAGE / CALC_FREQ settings of the count: SEUIL_FREQ (Hz), PREC_SHIFT,
    NMAX_ITER_SHIFT, and the solver's NPREC."""

    seuil_freq: float = 1.0e-2
    prec_shift: float = 5.0e-2
    nmax_iter_shift: int = 3
    nprec: int = 8

    @staticmethod
    def of(settings: dict, solver: dict | None) -> ShiftRules:
        nprec = (solver or {}).get("NPREC", 8)
        return ShiftRules(float(settings.get("SEUIL_FREQ", 1.0e-2)),
                          float(settings.get("PREC_SHIFT", 5.0e-2)),
                          int(settings.get("NMAX_ITER_SHIFT", 3)),
                          int(nprec) if isinstance(nprec, int | float) else 8)


def inertia(k, m, sigma: float, nprec: int = 8) -> Inertia:
    """Negative pivots of LDLᵀ(K − σM) and whether one lost more than ``nprec`` digits."""
    shifted = scipy.sparse.csc_matrix(k - sigma * m) if sigma else scipy.sparse.csc_matrix(k)
    diagonal = shifted.diagonal()
    try:
        lu = scipy.sparse.linalg.splu(shifted, permc_spec="MMD_AT_PLUS_A",
                                      diag_pivot_thresh=0.0,
                                      options={"SymmetricMode": True})
    except RuntimeError:  # an exactly zero pivot
        return Inertia(_eigen_count(shifted), True)
    if not np.array_equal(lu.perm_r, lu.perm_c):  # a zero diagonal pivot was swapped out
        return Inertia(_eigen_count(shifted), True)
    pivots = lu.U.diagonal()
    before = np.abs(diagonal[np.argsort(lu.perm_c)])  # pivot j is dof perm_c⁻¹[j]
    lost = np.abs(pivots) < 10.0 ** (-nprec) * np.where(before > 0.0, before,
                                                         np.abs(pivots).max(initial=1.0))
    return Inertia(int((pivots < 0.0).sum()), bool(lost.any()))


def _eigen_count(matrix) -> int:
    """The inertia by eigenvalues, when the factorisation cannot give it; −1 (unknown)
    on models too large for a dense solve."""
    if matrix.shape[0] > DENSE_COUNT:
        return -1
    values = np.linalg.eigvalsh(matrix.toarray())
    return int((values < -1e-12 * np.abs(values).max(initial=0.0)).sum())


def corrected_bound(k, m, sigma: float, direction: int, rules: ShiftRules,
                    ctx: RunContext, where: str) -> tuple[float, Inertia]:
    """The bound the count uses, moved as the reference moves a singular one
    (``direction`` −1 for a lower bound, +1 for an upper one)."""
    found = inertia(k, m, sigma, rules.nprec)
    if not found.singular:
        return sigma, found
    corner = (2.0 * np.pi * rules.seuil_freq) ** 2
    if abs(sigma) < corner:
        sigma = direction * corner
        return sigma, inertia(k, m, sigma, rules.nprec)
    step = rules.prec_shift
    for _ in range(max(rules.nmax_iter_shift, 0)):
        sigma += direction * max(corner, step * abs(sigma))
        step *= 2.0
        found = inertia(k, m, sigma, rules.nprec)
        if not found.singular:
            return sigma, found
    ctx.warn("W-MODES-SHIFT", f"K − σM stays singular at σ = {sigma:.6g} after "
             f"{rules.nmax_iter_shift} moves: its count is used as it is", path=where,
             hint="raise NMAX_ITER_SHIFT or PREC_SHIFT")
    return sigma, found


def frequency(omega2: float) -> float:
    """sign(ω²) √|ω²| / 2π, the reference's frequency of a shift."""
    return float(np.sign(omega2) * np.sqrt(abs(omega2)) / (2.0 * np.pi))


def omega2_of(frequency_hz: float) -> float:
    return float(np.sign(frequency_hz) * (2.0 * np.pi * frequency_hz) ** 2)
