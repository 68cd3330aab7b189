"""MODE_ITER_SIMULT: real modes of K φ = ω² M φ on the free dofs (dense, scipy).

Every METHODE (SORENSEN, JACOBI, TRI_DIAG, QZ) runs the same accurate dense generalized
symmetric eigensolver: the method only chooses an algorithm in the reference code.

Reference facts reproduced (read in its sources, v10–11):

- Normalisation: each mode is divided by its component of largest magnitude (sign
  included), so that component is +1; Lagrange dofs are excluded (we have none; blocked
  dofs are 0). Label ``SANS_CMP: LAGR``. MASS_GENE = φᵀMφ and RIGI_GENE = φᵀKφ follow.
  Among components equal in magnitude to 1e-10 relative, the first in dof order is
  taken (the reference takes the first strictly larger one: the same on exact ties,
  deterministic on rounding-level ties).
- FREQ = sign(ω²) √|ω²| / 2π (a negative ω² gives a negative frequency).
- CENTRE searches around the spectral shift σ = (2π FREQ)²: the modes nearest in ω².

Decisions where the reference leaves it to its iterative solver:

- Rigid-body modes: |ω²| ≤ 1e-12 × (spectrum scale) is set to exactly 0 (info message).
- BANDE: f1 − tol ≤ f ≤ f2 + tol with tol = 1e-10 max(|f1|, |f2|), so a mode on a bound
  is kept whatever the last-digit rounding.
- A cut (NMAX_FREQ) that would split a group of equal candidates — a repeated
  eigenvalue, or two modes equally distant from the CENTRE shift, within 1e-8 relative —
  keeps the whole group (more than NMAX_FREQ modes) with a warning: half of a degenerate
  eigenspace is an arbitrary basis-dependent choice.
- NMAX_FREQ above the number of modes the free dofs have: warning, all of them.
- A singular mass on the free dofs (massless dofs) is handled through the pencil
  (M, K + sM): its infinite eigenvalues are dropped.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg

from engine.commands import implements
from engine.commands.selection import as_floats, require_choice
from engine.concepts import AssembledMatrix, ModalBasis
from engine.numerics import stoppable
from engine.runtime import RunContext

CMD = "MODE_ITER_SIMULT"
OPTIONS = ("PLUS_PETITE", "PLUS_GRANDE", "CENTRE", "BANDE", "TOUT")
RIGID = 1e-12
GROUP = 1e-8
BAND = 1e-10


@implements("MODE_ITER_SIMULT")
def mode_iter_simult(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    stiffness, mass = _matrices(args, ctx)
    require_choice(ctx, args.get("METHODE", "SORENSEN"), ("SORENSEN", "JACOBI", "TRI_DIAG",
                   "QZ"), f"{CMD} / METHODE", "METHODE")
    require_choice(ctx, args.get("TYPE_RESU", "DYNAMIQUE"), ("DYNAMIQUE",),
                   f"{CMD} / TYPE_RESU", "TYPE_RESU")
    free = np.flatnonzero(stiffness.numbering.free)
    if free.size == 0:
        ctx.error("E-MODES-NO-FREE-DOF", "every dof is blocked: there is no mode to compute",
                  path=CMD)
    k_free = stiffness.values[np.ix_(free, free)]
    m_free = mass.values[np.ix_(free, free)]
    omega2, vectors = _eigenpairs(k_free, m_free, ctx)
    settings = (args.get("CALC_FREQ") or [{}])[0]
    chosen = _select(omega2, settings, args, ctx)
    omega2, vectors = omega2[chosen], vectors[:, chosen]
    shapes = np.zeros((stiffness.values.shape[0], len(chosen)))
    shapes[free] = vectors
    shapes = _normalise(shapes)
    frequencies = np.sign(omega2) * np.sqrt(np.abs(omega2)) / (2.0 * np.pi)
    if len(chosen):
        ctx.info(f"{CMD}: {len(chosen)} mode(s), from {frequencies.min():.6g} to "
                 f"{frequencies.max():.6g} Hz", code="I-MODES")
    return ModalBasis(
        numbering=stiffness.numbering,
        frequencies=frequencies,
        omega2=omega2,
        shapes=shapes,
        mass_gene=np.einsum("ij,ik,kj->j", shapes, mass.values, shapes),
        stiffness_gene=np.einsum("ij,ik,kj->j", shapes, stiffness.values, shapes),
        normalisation="SANS_CMP: LAGR",
        stiffness=stiffness,
        mass=mass,
    )


def _matrices(args: dict[str, Any], ctx: RunContext) -> tuple[AssembledMatrix, AssembledMatrix]:
    if args.get("MATR_AMOR") is not None:
        ctx.error("E-NOT-SUPPORTED", "quadratic (damped) modes are not supported",
                  path=f"{CMD} / MATR_AMOR")
    stiffness, mass = args.get("MATR_RIGI"), args.get("MATR_MASS")
    for what, matrix in (("MATR_RIGI", stiffness), ("MATR_MASS", mass)):
        if not isinstance(matrix, AssembledMatrix):
            ctx.error("E-NOT-SUPPORTED", f"{what} must be an assembled matrix on physical "
                      "dofs (ASSE_MATRICE / ASSEMBLAGE)", path=f"{CMD} / {what}")
        scale = np.abs(matrix.values).max(initial=0.0)
        if np.abs(matrix.values - matrix.values.T).max(initial=0.0) > 1e-12 * scale:
            ctx.error("E-NOT-SUPPORTED", f"{what} is not symmetric: only symmetric "
                      "problems are supported", path=f"{CMD} / {what}")
    same = stiffness.numbering is mass.numbering
    if not same and stiffness.numbering.dofs != mass.numbering.dofs:
        ctx.error("E-MODES-NUMBERING", "MATR_RIGI and MATR_MASS have different numberings",
                  path=CMD, hint="assemble both with the same NUME_DDL")
    return stiffness, mass


def _eigenpairs(k: np.ndarray, m: np.ndarray, ctx: RunContext) -> tuple[np.ndarray, np.ndarray]:
    """All finite eigenpairs, ω² ascending, M-orthonormal vectors, rigid ω² set to 0."""
    try:
        omega2, vectors = _solve(k, m, ctx)
    except np.linalg.LinAlgError:
        omega2, vectors = _singular_mass(k, m, ctx)
    norm_m = np.linalg.norm(m, 1)
    scale = max(np.abs(omega2).max(initial=0.0),
                np.linalg.norm(k, 1) / norm_m if norm_m > 0 else 0.0)
    rigid = np.abs(omega2) <= RIGID * scale
    if rigid.any():
        omega2 = np.where(rigid, 0.0, omega2)
        ctx.info(f"{CMD}: {int(rigid.sum())} rigid-body mode(s) (frequency 0)", code="I-MODES")
    return omega2, vectors


def _solve(a: np.ndarray, b: np.ndarray, ctx: RunContext) -> tuple[np.ndarray, np.ndarray]:
    """``eigh(a, b)``, cut short by a stop signal or the time limit (large problems run
    in a child process, see engine/numerics/stoppable.py)."""
    try:
        return stoppable.call(scipy.linalg.eigh, a, b, size=a.shape[0],
                              should_stop=ctx.should_stop)
    except stoppable.Stopped:
        ctx.stop_if_interrupted()
        raise


def _singular_mass(k: np.ndarray, m: np.ndarray,
                   ctx: RunContext) -> tuple[np.ndarray, np.ndarray]:
    """Massless dofs: solve M φ = μ (K + sM) φ, drop μ = 0 (infinite ω²), ω² = 1/μ − s."""
    norm_m = np.linalg.norm(m, 1)
    if norm_m == 0.0:
        ctx.error("E-MODES-NO-MASS", "the mass matrix is zero on the free dofs", path=CMD,
                  hint="give masses with AFFE_CARA_ELEM / DISCRET (M_T_D_N ...)")
    scale = np.linalg.norm(k, 1) / norm_m
    for shift in (0.0, 1e-2 * scale, scale):
        try:
            mu, vectors = _solve(m, k + shift * m, ctx)
        except np.linalg.LinAlgError:
            continue
        keep = mu > RIGID * mu.max(initial=0.0)
        omega2 = 1.0 / mu[keep] - shift
        vectors = vectors[:, keep] / np.sqrt(mu[keep])  # (K + sM)-normed → M-normed
        order = np.argsort(omega2, kind="stable")
        ctx.info(f"{CMD}: the mass is singular on the free dofs; "
                 f"{int((~keep).sum())} infinite eigenvalue(s) dropped", code="I-MODES")
        return omega2[order], vectors[:, order]
    ctx.error("E-MODES-SINGULAR", "some free dofs have neither stiffness nor mass: the "
              "eigenproblem is undetermined", path=CMD,
              hint="block those dofs (DDL_IMPO) or give them a mass or a stiffness")


def _select(omega2: np.ndarray, settings: dict[str, Any], args: dict[str, Any],
            ctx: RunContext) -> np.ndarray:
    """Indices of the requested modes, ω² ascending."""
    where = f"{CMD} / CALC_FREQ"
    option = require_choice(ctx, settings.get("OPTION", "PLUS_PETITE"), OPTIONS,
                            f"{where} / OPTION", "OPTION")
    count = len(omega2)
    if option == "TOUT":
        return np.arange(count)
    if option == "BANDE":
        return _band(omega2, as_floats(settings.get("FREQ")), args, ctx, where)
    wanted = int(settings.get("NMAX_FREQ", 1 if option == "PLUS_GRANDE" else 10))
    if wanted < 1:
        ctx.error("E-MODES-NMAX", "NMAX_FREQ must be at least 1", path=f"{where} / NMAX_FREQ")
    if wanted > count:
        ctx.warn("W-MODES-NMAX", f"NMAX_FREQ={wanted} but the free dofs have only {count} "
                 "mode(s): all are kept", path=f"{where} / NMAX_FREQ")
        return np.arange(count)
    if option == "PLUS_PETITE":
        key = np.abs(omega2)
    elif option == "PLUS_GRANDE":
        key = -omega2
    else:
        centre = as_floats(settings.get("FREQ"))
        if len(centre) != 1:
            ctx.error("E-MODES-FREQ", "CENTRE needs one FREQ", path=f"{where} / FREQ")
        shift = np.sign(centre[0]) * (2.0 * np.pi * centre[0]) ** 2
        key = np.abs(omega2 - shift)
    order = np.argsort(key, kind="stable")
    cut = key[order[wanted - 1]]
    magnitude = np.abs(omega2).max()
    tolerance = GROUP * max(abs(cut), np.abs(omega2[order[:wanted]]).max()) + RIGID * magnitude
    chosen = order[key[order] <= cut + tolerance]
    if len(chosen) > wanted:
        ctx.warn("W-MODES-CLUSTER", f"NMAX_FREQ={wanted} would split a group of equal "
                 f"eigenvalues (or of modes equally near FREQ): {len(chosen)} modes are kept",
                 path=f"{where} / NMAX_FREQ",
                 hint="a part of a repeated eigenvalue's modes is an arbitrary choice")
    return np.sort(chosen)


def _band(omega2: np.ndarray, bounds: tuple[float, ...], args: dict[str, Any],
          ctx: RunContext, where: str) -> np.ndarray:
    if len(bounds) != 2 or bounds[0] > bounds[1]:
        ctx.error("E-MODES-FREQ", "BANDE needs FREQ=(f1, f2) with f1 <= f2",
                  path=f"{where} / FREQ")
    low, high = bounds
    tolerance = BAND * max(abs(low), abs(high))
    frequency = np.sign(omega2) * np.sqrt(np.abs(omega2)) / (2.0 * np.pi)
    chosen = np.flatnonzero((frequency >= low - tolerance) & (frequency <= high + tolerance))
    if chosen.size == 0:
        stop = args.get("STOP_BANDE_VIDE", args.get("STOP_FREQ_VIDE", "OUI"))
        message = f"no mode between {low!r} and {high!r} Hz"
        if stop == "OUI":
            ctx.error("E-MODES-EMPTY-BAND", message, path=f"{where} / FREQ",
                      hint="widen the band, or STOP_BANDE_VIDE='NON' to go on with no mode")
        ctx.warn("W-MODES-EMPTY-BAND", message, path=f"{where} / FREQ")
    return chosen


def _normalise(shapes: np.ndarray) -> np.ndarray:
    """Divide each mode by its (first) component of largest magnitude."""
    out = shapes.copy()
    for j in range(out.shape[1]):
        magnitude = np.abs(out[:, j])
        largest = magnitude.max(initial=0.0)
        if largest > 0.0:
            pivot = int(np.flatnonzero(magnitude >= largest * (1.0 - 1e-10))[0])
            out[:, j] /= out[pivot, j]
    return out
