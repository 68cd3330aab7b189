"""MODE_ITER_SIMULT, MODE_ITER_INV, NORM_MODE, EXTR_MODE: real modes of K φ = ω² M φ.

The blocked dofs are eliminated (the reference dualises them with Lagrange multipliers:
same finite eigenpairs, same physical components, elements.md §6.2). Every METHODE
(SORENSEN, JACOBI, TRI_DIAG, QZ) runs the same solver (``eigen``): dense LAPACK on small
models, sparse shift-invert Lanczos on large ones.

Modal parameters (§8.4): MASS_GENE = φᵀMφ, RIGI_GENE = φᵀKφ (blocked components are
0), FACT_PARTICI_D = φᵀ M e_D / MASS_GENE and MASS_EFFE_D = (φᵀ M e_D)² / MASS_GENE with
e_D = 1 on every D equation (free and blocked) and the full mass matrix; NUME_MODE = the
rank of the eigenvalue in the constrained spectrum (1..n for the sparse solver, which
counts no Sturm sequence, when the search is not from the lowest).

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

import sys
from typing import Any

import numpy as np

from engine.commands import eigen, implements
from engine.commands.selection import as_floats, require_choice
from engine.concepts import AssembledMatrix, ModalBasis
from engine.runtime import RunContext

CMD = "MODE_ITER_SIMULT"
OPTIONS = ("PLUS_PETITE", "PLUS_GRANDE", "CENTRE", "BANDE", "TOUT")
RIGID = 1e-12
GROUP = 1e-8
BAND = 1e-10


@implements("MODE_ITER_SIMULT")
def mode_iter_simult(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    stiffness, mass = _matrices(args, ctx, CMD)
    require_choice(ctx, args.get("METHODE", "SORENSEN"), ("SORENSEN", "JACOBI", "TRI_DIAG",
                   "QZ"), f"{CMD} / METHODE", "METHODE")
    require_choice(ctx, args.get("TYPE_RESU", "DYNAMIQUE"), ("DYNAMIQUE",),
                   f"{CMD} / TYPE_RESU", "TYPE_RESU")
    settings = (args.get("CALC_FREQ") or [{}])[0]
    k_free, m_free, free = free_matrices(stiffness, mass, ctx, CMD)
    where = f"{CMD} / CALC_FREQ"
    option = require_choice(ctx, settings.get("OPTION", "PLUS_PETITE"), OPTIONS,
                            f"{where} / OPTION", "OPTION")
    spectrum = _spectrum(k_free, m_free, option, settings, ctx, CMD)
    chosen = _select(spectrum.omega2, settings, args, ctx, spectrum.available)
    ranks = chosen + 1 if spectrum.complete or option == "PLUS_PETITE" else \
        np.arange(1, len(chosen) + 1)
    return build_basis(stiffness, mass, free, spectrum.omega2[chosen],
                       spectrum.vectors[:, chosen], ranks, ctx, CMD)


def free_matrices(stiffness: AssembledMatrix, mass: AssembledMatrix, ctx: RunContext,
                  command: str) -> tuple[Any, Any, np.ndarray]:
    free = np.flatnonzero(stiffness.numbering.free)
    if free.size == 0:
        ctx.error("E-MODES-NO-FREE-DOF", "every dof is blocked: there is no mode to compute",
                  path=command)
    return (stiffness.sparse[free][:, free], mass.sparse[free][:, free], free)


def _spectrum(k: Any, m: Any, option: str, settings: dict[str, Any], ctx: RunContext,
              command: str) -> eigen.Spectrum:
    """All eigenpairs (small problems) or the candidates the option needs (large ones)."""
    if k.shape[0] <= eigen.DENSE_LIMIT:
        return eigen.dense_spectrum(k.toarray(), m.toarray(), ctx, command)
    where = f"{command} / CALC_FREQ / OPTION"
    if option in ("TOUT", "PLUS_GRANDE"):
        ctx.error("E-NOT-SUPPORTED", f"OPTION='{option}' on a model of {k.shape[0]} free dofs "
                  f"(above {eigen.DENSE_LIMIT}) is not supported", path=where,
                  hint="ask for the lowest modes (PLUS_PETITE), a CENTRE or a BANDE")
    wanted = int(settings.get("NMAX_FREQ", 10))
    if option == "PLUS_PETITE":
        return eigen.shifted_spectrum(k, m, 0.0, wanted + 2, ctx, command)
    frequencies = as_floats(settings.get("FREQ"))
    if option == "CENTRE":
        shift = np.sign(frequencies[0]) * (2.0 * np.pi * frequencies[0]) ** 2
        return eigen.shifted_spectrum(k, m, shift, wanted + 2, ctx, command)
    low, high = ((2.0 * np.pi * f) ** 2 * np.sign(f) for f in frequencies[:2])
    count = 12
    while True:
        spectrum = eigen.shifted_spectrum(k, m, 0.5 * (low + high), count, ctx, command)
        if count >= k.shape[0] - 1 or (spectrum.omega2.min() < low
                                       and spectrum.omega2.max() > high):
            return spectrum
        count *= 2


def build_basis(stiffness: AssembledMatrix, mass: AssembledMatrix, free: np.ndarray,
                omega2: np.ndarray, vectors: np.ndarray, ranks: np.ndarray, ctx: RunContext,
                command: str) -> ModalBasis:
    """Normalised modes on the full numbering with their modal parameters (§8.3, §8.4)."""
    shapes = np.zeros((stiffness.sparse.shape[0], len(omega2)))
    shapes[free] = vectors
    shapes = _normalise(shapes)
    frequencies = np.sign(omega2) * np.sqrt(np.abs(omega2)) / (2.0 * np.pi)
    if len(omega2):
        ctx.info(f"{command}: {len(omega2)} mode(s), from {frequencies.min():.6g} to "
                 f"{frequencies.max():.6g} Hz", code="I-MODES")
    return ModalBasis(
        numbering=stiffness.numbering, frequencies=frequencies, omega2=omega2, shapes=shapes,
        mass_gene=np.einsum("ij,ij->j", shapes, mass.sparse @ shapes),
        stiffness_gene=np.einsum("ij,ij->j", shapes, stiffness.sparse @ shapes),
        normalisation="SANS_CMP: LAGR", stiffness=stiffness, mass=mass,
        extra=participation(shapes, mass, np.asarray(ranks, dtype=np.int64)))


def participation(shapes: np.ndarray, mass: AssembledMatrix,
                  ranks: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """FACT_PARTICI_D* and MASS_EFFE_D* with the full mass (blocked dofs included)."""
    weighted = mass.sparse @ shapes
    mass_gene = np.einsum("ij,ij->j", shapes, weighted)
    components = np.array([c for _, c in mass.numbering.dofs])
    out: dict[str, np.ndarray] = {}
    if ranks is not None:
        out["NUME_MODE"] = ranks.astype(np.float64)
    tiny = 100.0 * sys.float_info.min
    for component in ("DX", "DY", "DZ"):
        projected = (components == component).astype(np.float64) @ weighted
        ok = np.abs(mass_gene) >= tiny
        safe = np.where(ok, mass_gene, 1.0)
        out[f"FACT_PARTICI_{component}"] = np.where(ok, projected / safe,
                                                    0.01 * sys.float_info.max)
        out[f"MASS_EFFE_{component}"] = np.where(ok, projected ** 2 / safe,
                                                 0.01 * sys.float_info.max)
    return out


def _matrices(args: dict[str, Any], ctx: RunContext,
              command: str) -> tuple[AssembledMatrix, AssembledMatrix]:
    if args.get("MATR_AMOR") is not None:
        ctx.error("E-NOT-SUPPORTED", "quadratic (damped) modes are not supported",
                  path=f"{command} / MATR_AMOR")
    stiffness, mass = args.get("MATR_RIGI"), args.get("MATR_MASS")
    for what, matrix in (("MATR_RIGI", stiffness), ("MATR_MASS", mass)):
        if not isinstance(matrix, AssembledMatrix):
            ctx.error("E-NOT-SUPPORTED", f"{what} must be an assembled matrix on physical "
                      "dofs (ASSE_MATRICE / ASSEMBLAGE)", path=f"{command} / {what}")
        scale = abs(matrix.sparse).max() if matrix.sparse.nnz else 0.0
        asymmetry = matrix.sparse - matrix.sparse.T
        if asymmetry.nnz and abs(asymmetry).max() > 1e-12 * scale:
            ctx.error("E-NOT-SUPPORTED", f"{what} is not symmetric: only symmetric "
                      "problems are supported", path=f"{command} / {what}")
    same = stiffness.numbering is mass.numbering
    if not same and stiffness.numbering.dofs != mass.numbering.dofs:
        ctx.error("E-MODES-NUMBERING", "MATR_RIGI and MATR_MASS have different numberings",
                  path=command, hint="assemble both with the same NUME_DDL")
    return stiffness, mass


def _select(omega2: np.ndarray, settings: dict[str, Any], args: dict[str, Any],
            ctx: RunContext, available: int) -> np.ndarray:
    """Indices of the requested modes, ω² ascending."""
    where = f"{CMD} / CALC_FREQ"
    option = settings.get("OPTION", "PLUS_PETITE")
    count = len(omega2)
    if option == "TOUT":
        return np.arange(count)
    if option == "BANDE":
        return _band(omega2, as_floats(settings.get("FREQ")), args, ctx, where)
    wanted = int(settings.get("NMAX_FREQ", 1 if option == "PLUS_GRANDE" else 10))
    if wanted < 1:
        ctx.error("E-MODES-NMAX", "NMAX_FREQ must be at least 1", path=f"{where} / NMAX_FREQ")
    if wanted > available:
        ctx.warn("W-MODES-NMAX", f"NMAX_FREQ={wanted} but the free dofs have only {available} "
                 "mode(s): all are kept", path=f"{where} / NMAX_FREQ")
        return np.arange(count)
    wanted = min(wanted, count)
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
