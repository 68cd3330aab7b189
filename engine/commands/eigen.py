"""The eigensolver behind MODE_ITER_SIMULT and MODE_ITER_INV: K φ = ω² M φ on free dofs.

Two paths, one answer:

- small problems (at most ``DENSE_LIMIT`` free dofs): every eigenpair with LAPACK, always
  on an inverse pencil (elements.md §12 C1): (M, K) giving μ = 1/ω² when K is positive
  definite, so the low frequencies carry an error relative to themselves, not to the
  largest eigenvalue; (M, K + sM), a shift-invert about σ = −s, when K is singular
  (rigid-body modes) — never the direct pencil (K, M), whose low modes are only good to
  ε·ω²_max (sdnl132a: a rocking mode off by 2e-6 and rigid modes that are not rigid).
  s is the lowest flexible ω², found by a first solve (see ``_singular``).
- large problems: ``scipy.sparse.linalg.eigsh`` in shift-invert mode about σ (what the
  reference's Sorensen solver does): memory stays linear in the model size. A shift
  whose factorisation is singular (at a rigid-body mode: a pivot loses more than 8
  digits, sturm.py) is moved below it. The number of modes available is the number of
  free dofs. The Lanczos vectors are thin (n × ~2k): BLAS threads only slow their
  products down (by 10× on a loaded 2-core machine), so the solve runs on one BLAS
  thread.

Vectors come out M-orthonormal, tied groups in the reference's basis (tied_modes.py);
rigid-body ω² (|ω²| ≤ 1e-12 × spectrum scale) are set to exactly 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
import threadpoolctl

from ressort.commands import sturm, tied_modes
from ressort.commands.context import RunContext
from ressort.numerics import stoppable

DENSE_LIMIT = 2500
RIGID = 1e-12
#: digits a pivot of K loses at a rigid-body mode (the shift-invert then starts below 0):
#: a zero eigenvalue loses them all, where a long slender beam, definite but ill
#: conditioned, loses 8 to 10 (flagged at the Sturm count's NPREC of 8, it moved the
#: Lanczos shift to −1e-8 × scale and tripled the solves of 20 modes at 10⁵ dofs)
RIGID_DIGITS = 12
SHIFT = 1e-8


@dataclass
class Spectrum:
    """Candidate eigenpairs (ω² ascending) and how many the free dofs have in all."""

    omega2: np.ndarray
    vectors: np.ndarray  # (n_free, n_candidates), M-orthonormal
    available: int
    complete: bool  # the whole spectrum (dense path): ranks are known


def _scale(k: scipy.sparse.spmatrix, m: scipy.sparse.spmatrix) -> float:
    norm_m = scipy.sparse.linalg.norm(m, 1)
    return float(scipy.sparse.linalg.norm(k, 1) / norm_m) if norm_m > 0 else 0.0


def _rigid_level(omega2: np.ndarray, scale: float) -> float:
    """|ω²| at or below which a mode is a rigid-body mode."""
    return RIGID * max(scale, np.abs(omega2).max(initial=0.0))


def _zero_rigid(omega2: np.ndarray, scale: float, ctx: RunContext, command: str) -> np.ndarray:
    rigid = np.abs(omega2) <= _rigid_level(omega2, scale)
    if rigid.any():
        ctx.info(f"{command}: {int(rigid.sum())} rigid-body mode(s) (frequency 0)",
                 code="I-MODES")
    return np.where(rigid, 0.0, omega2)


def _definite(matrix: np.ndarray) -> bool:
    try:
        scipy.linalg.cholesky(matrix, lower=True)
    except np.linalg.LinAlgError:
        return False
    return True


def dense_spectrum(k: np.ndarray, m: np.ndarray, ctx: RunContext, command: str,
                   start: np.ndarray | None = None) -> Spectrum:
    """Every finite eigenpair of a small problem; ``start`` (M times the start vector,
    see tied_modes.py) orients the tied groups."""
    norm_m = np.linalg.norm(m, 1)
    if norm_m == 0.0:
        ctx.error("E-MODES-NO-MASS", "the mass matrix is zero on the free dofs", path=command,
                  hint="give masses (AFFE_CARA_ELEM / DISCRET M_..., or RHO in the material)")
    try:
        scipy.linalg.cholesky(k, lower=True)
        definite = True
    except np.linalg.LinAlgError:
        definite = False
    if definite:
        mu, vectors = _eigh(m, k, ctx)
        keep = mu > RIGID * mu.max(initial=0.0)
        if not keep.all() and _definite(m):
            # a definite mass has no infinite eigenvalue: a tiny μ comes from a nearly
            # singular K (a 1e-12 N/m spring beside 1e3 N/m ones, sdnd125a of 2020)
            keep[:] = True
        if (~keep).any():
            ctx.info(f"{command}: the mass is singular on the free dofs; "
                     f"{int((~keep).sum())} infinite eigenvalue(s) dropped", code="I-MODES")
        mu, vectors = mu[keep][::-1], vectors[:, keep][:, ::-1]
        omega2, vectors, sigma = 1.0 / mu, vectors / np.sqrt(mu), 0.0  # K-normed → M-normed
    else:
        omega2, vectors, sigma = _singular(k, m, ctx, command)
    scale = np.linalg.norm(k, 1) / norm_m or 1.0  # K = 0: every mode is rigid
    if start is not None:
        vectors = tied_modes.orient(omega2, vectors, m, start, sigma,
                                    _rigid_level(omega2, scale))
    omega2 = _zero_rigid(omega2, scale, ctx, command)
    return Spectrum(omega2, vectors, len(omega2), complete=True)


def _singular(k: np.ndarray, m: np.ndarray, ctx: RunContext,
              command: str) -> tuple[np.ndarray, np.ndarray, float | None]:
    """A singular K (rigid-body modes): shift-invert about σ = −s, the pencil (M, K + sM).

    A mode's error is about ε (ω² + s)²/s, so s should not be far below the modes wanted.
    A first solve with s = ``SHIFT`` × ‖K‖₁/‖M‖₁ (K + sM factorises robustly) finds the
    lowest flexible ω²; if that is larger, a second solve uses it as s. (Below ≈ ε‖K‖ the
    low ω² of a singular K is set by the round-off of K's entries, whatever the solver.)
    An indefinite K (a negative stiffness, which the reference accepts and prints as a
    negative frequency) falls back on the direct pencil (σ None); a K + sM that stays
    singular (massless dofs) on larger shifts."""
    scale = np.linalg.norm(k, 1) / np.linalg.norm(m, 1) or 1.0  # K = 0: all rigid
    try:
        omega2, vectors = _shifted_pencil(k, m, SHIFT * scale, ctx, command)
    except np.linalg.LinAlgError:
        pass  # K + sM indefinite (a negative stiffness) or singular (a dof with neither)
    else:
        flexible = omega2[np.abs(omega2) > _rigid_level(omega2, scale)]
        better = float(np.abs(flexible).min(initial=np.inf))
        if np.isfinite(better) and better > SHIFT * scale:
            try:
                return (*_shifted_pencil(k, m, better, ctx, None), -better)
            except np.linalg.LinAlgError:
                pass
        return omega2, vectors, -SHIFT * scale
    try:  # K indefinite, M definite: the direct pencil (no inverse is definite)
        omega2, vectors = _eigh(k, m, ctx)
        return omega2, vectors, None
    except np.linalg.LinAlgError:
        pass
    for shift in (1e-2 * scale, scale):
        try:
            return (*_shifted_pencil(k, m, shift, ctx, command), -shift)
        except np.linalg.LinAlgError:
            continue
    ctx.error("E-MODES-SINGULAR", "some free dofs have neither stiffness nor mass: the "
              "eigenproblem is undetermined", path=command,
              hint="block those dofs (DDL_IMPO) or give them a mass or a stiffness")


def _shifted_pencil(k: np.ndarray, m: np.ndarray, shift: float, ctx: RunContext,
                    command: str | None) -> tuple[np.ndarray, np.ndarray]:
    """ω² ascending and M-normed vectors from (M, K + sM); infinite ones dropped (and
    said, when ``command`` is given)."""
    mu, vectors = _eigh(m, k + shift * m, ctx)
    keep = mu > RIGID * mu.max(initial=0.0)
    omega2 = 1.0 / mu[keep] - shift
    vectors = vectors[:, keep] / np.sqrt(mu[keep])
    order = np.argsort(omega2, kind="stable")
    if command is not None and (~keep).any():
        ctx.info(f"{command}: the mass is singular on the free dofs; "
                 f"{int((~keep).sum())} infinite eigenvalue(s) dropped", code="I-MODES")
    return omega2[order], vectors[:, order]


def _stoppable(function, ctx: RunContext, *args, size: int):
    """``function(*args)``, cut short by a stop signal or the time limit (large solves
    run in a child process, see engine/numerics/stoppable.py)."""
    try:
        return stoppable.call(function, *args, size=size, should_stop=ctx.should_stop)
    except stoppable.Stopped:
        ctx.stop_if_interrupted()
        raise


def _eigh(a: np.ndarray, b: np.ndarray, ctx: RunContext) -> tuple[np.ndarray, np.ndarray]:
    return _stoppable(scipy.linalg.eigh, ctx, a, b, size=a.shape[0])


def _lanczos(k, count, m, sigma, inverse):
    with threadpoolctl.threadpool_limits(limits=1, user_api="blas"):
        return scipy.sparse.linalg.eigsh(k, k=count, M=m, sigma=sigma, which="LM",
                                         OPinv=inverse, tol=0.0)


def _check_lanczos_memory(size: int, count: int, ctx: RunContext, command: str) -> None:
    """The Lanczos basis (ARPACK's ``ncv`` vectors of ``size`` doubles, and as much again
    for the work arrays and the eigenvectors) must fit the run's memory budget: refused
    up front, at NMAX_FREQ, rather than failing after minutes or swapping the machine."""
    from ressort.host.memory import budget, describe

    vectors = min(size, max(2 * count + 1, 20))
    needed = 2 * 8 * size * vectors + 8 * size * count
    if needed > budget():
        ctx.error("E-MODES-TOO-MANY", f"{count:,} modes of a model of {size:,} free dofs "
                  f"need about {describe(needed)} of memory; the run's budget is "
                  f"{describe(budget())}", path=f"{command} / CALC_FREQ / NMAX_FREQ",
                  hint="ask for fewer modes (NMAX_FREQ), a BANDE, or raise --max-memory")


def shifted_spectrum(k: scipy.sparse.spmatrix, m: scipy.sparse.spmatrix, shift: float,
                     count: int, ctx: RunContext, command: str,
                     start: np.ndarray | None = None) -> Spectrum:
    """The ``count`` eigenpairs nearest ``shift`` (in ω²) of a large problem."""
    size = k.shape[0]
    count = min(count, size - 1)
    _check_lanczos_memory(size, count, ctx, command)
    scale = _scale(k, m)
    if scale == 0.0:
        ctx.error("E-MODES-NO-MASS", "the mass matrix is zero on the free dofs", path=command)
    sigma = shift
    if abs(shift) <= RIGID * scale and sturm.inertia(k, m, shift, RIGID_DIGITS).singular:
        sigma = shift - SHIFT * scale  # at a rigid-body mode: shift-invert from below
    for attempt in range(4):
        try:
            operator = scipy.sparse.linalg.splu((k - sigma * m).tocsc())
        except RuntimeError:  # exactly singular at σ: move it (rigid modes, or on a mode)
            sigma = shift - (10.0 ** (attempt - 6)) * scale
            continue
        inverse = scipy.sparse.linalg.LinearOperator(
            (size, size), matvec=operator.solve, dtype=np.float64)
        omega2, vectors = _stoppable(_lanczos, ctx, k, count, m, sigma, inverse, size=size)
        order = np.argsort(omega2, kind="stable")
        omega2, vectors = omega2[order], vectors[:, order]
        vectors = vectors / np.sqrt(np.einsum("ij,ij->j", vectors, m @ vectors))
        if start is not None:
            vectors = tied_modes.orient(omega2, vectors, m, start, sigma,
                                        _rigid_level(omega2, scale))
        return Spectrum(_zero_rigid(omega2, scale, ctx, command), vectors, size,
                        complete=False)
    ctx.error("E-MODES-SINGULAR", "K − σM stays singular around the shift: some free dofs "
              "have neither stiffness nor mass", path=command,
              hint="block those dofs (DDL_IMPO) or give them a mass or a stiffness")
