"""The eigensolver behind MODE_ITER_SIMULT and MODE_ITER_INV: K φ = ω² M φ on free dofs.

Two paths, one answer:

- small problems (at most ``DENSE_LIMIT`` free dofs): every eigenpair with LAPACK. When
  K is positive definite the inverse pencil (M, K) is solved (μ = 1/ω², largest μ
  kept): the low frequencies then carry an error relative to themselves, not to the
  largest eigenvalue (elements.md §12 C1); otherwise (rigid-body modes) the direct
  pencil, or (M, K + sM) when the mass is singular.
- large problems: ``scipy.sparse.linalg.eigsh`` in shift-invert mode about σ (what the
  reference's Sorensen solver does): memory stays linear in the model size. The
  number of modes available is the number of free dofs (no Sturm count is made).
  The Lanczos vectors are thin (n × ~2k): BLAS threads only slow their products
  down (by 10× on a loaded 2-core machine), so the solve runs on one BLAS thread.

Vectors come out M-orthonormal; rigid-body ω² (|ω²| ≤ 1e-12 × spectrum scale) are set
to exactly 0.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg
import threadpoolctl

from ressort.commands.context import RunContext
from ressort.numerics import stoppable

DENSE_LIMIT = 2500
RIGID = 1e-12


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


def _zero_rigid(omega2: np.ndarray, scale: float, ctx: RunContext, command: str) -> np.ndarray:
    rigid = np.abs(omega2) <= RIGID * max(scale, np.abs(omega2).max(initial=0.0))
    if rigid.any():
        ctx.info(f"{command}: {int(rigid.sum())} rigid-body mode(s) (frequency 0)",
                 code="I-MODES")
    return np.where(rigid, 0.0, omega2)


def dense_spectrum(k: np.ndarray, m: np.ndarray, ctx: RunContext, command: str) -> Spectrum:
    """Every finite eigenpair of a small problem."""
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
        if (~keep).any():
            ctx.info(f"{command}: the mass is singular on the free dofs; "
                     f"{int((~keep).sum())} infinite eigenvalue(s) dropped", code="I-MODES")
        mu, vectors = mu[keep][::-1], vectors[:, keep][:, ::-1]
        omega2, vectors = 1.0 / mu, vectors / np.sqrt(mu)  # K-normed → M-normed
    else:
        omega2, vectors = _indefinite(k, m, ctx, command)
    omega2 = _zero_rigid(omega2, np.linalg.norm(k, 1) / norm_m, ctx, command)
    return Spectrum(omega2, vectors, len(omega2), complete=True)


def _indefinite(k: np.ndarray, m: np.ndarray, ctx: RunContext,
                command: str) -> tuple[np.ndarray, np.ndarray]:
    try:
        return _eigh(k, m, ctx)
    except np.linalg.LinAlgError:
        pass
    scale = np.linalg.norm(k, 1) / np.linalg.norm(m, 1)
    for shift in (1e-2 * scale, scale):
        try:
            mu, vectors = _eigh(m, k + shift * m, ctx)
        except np.linalg.LinAlgError:
            continue
        keep = mu > RIGID * mu.max(initial=0.0)
        omega2 = 1.0 / mu[keep] - shift
        vectors = vectors[:, keep] / np.sqrt(mu[keep])
        order = np.argsort(omega2, kind="stable")
        ctx.info(f"{command}: the mass is singular on the free dofs; "
                 f"{int((~keep).sum())} infinite eigenvalue(s) dropped", code="I-MODES")
        return omega2[order], vectors[:, order]
    ctx.error("E-MODES-SINGULAR", "some free dofs have neither stiffness nor mass: the "
              "eigenproblem is undetermined", path=command,
              hint="block those dofs (DDL_IMPO) or give them a mass or a stiffness")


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
                     count: int, ctx: RunContext, command: str) -> Spectrum:
    """The ``count`` eigenpairs nearest ``shift`` (in ω²) of a large problem."""
    size = k.shape[0]
    count = min(count, size - 1)
    _check_lanczos_memory(size, count, ctx, command)
    scale = _scale(k, m)
    if scale == 0.0:
        ctx.error("E-MODES-NO-MASS", "the mass matrix is zero on the free dofs", path=command)
    sigma = shift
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
        return Spectrum(_zero_rigid(omega2, scale, ctx, command), vectors, size,
                        complete=False)
    ctx.error("E-MODES-SINGULAR", "K − σM stays singular around the shift: some free dofs "
              "have neither stiffness nor mass", path=command,
              hint="block those dofs (DDL_IMPO) or give them a mass or a stiffness")
