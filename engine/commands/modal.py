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

from ressort.base.concepts import (
    AssembledMatrix,
    ComplexAssembledMatrix,
    GeneralizedMatrix,
    ModalBasis,
)
from ressort.commands import (
    eigen,
    implements,
    inverse_iteration,
    quadratic_modes,
    static_modes,
    sturm,
)
from ressort.commands import info_mode as _info_mode  # noqa: F401  (registers INFO_MODE)
from ressort.commands.context import RunContext
from ressort.commands.free_dofs import free_matrices
from ressort.commands.selection import (
    as_floats,
    as_names,
    node_groups,
    nodes_named,
    require_choice,
)

CMD = "MODE_ITER_SIMULT"
OPTIONS = ("PLUS_PETITE", "PLUS_GRANDE", "CENTRE", "BANDE", "TOUT")
RIGID = 1e-12
GROUP = 1e-8
BAND = 1e-10


@implements("MODE_ITER_SIMULT")
def mode_iter_simult(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    if args.get("TYPE_RESU") == "GENERAL":
        from ressort.commands.general_modes import general_modes

        return general_modes(args, ctx)
    if _on_generalized_model(args):
        from ressort.commands.substructuring.gene_modes import generalized_modes

        return generalized_modes(args, ctx, select=_select, pivots=largest_components)
    if isinstance(args.get("MATR_RIGI"), GeneralizedMatrix):
        from ressort.commands.substructuring.gene_modes import projected_modes

        return projected_modes(args, ctx, select=_select, pivots=largest_components)
    if quadratic_modes.is_quadratic(args):  # MATR_AMOR or a complex K: damped modes
        return quadratic_modes.damped_modes(args, ctx)
    stiffness, mass = _matrices(args, ctx, CMD)
    method = require_choice(ctx, args.get("METHODE", "SORENSEN"), ("SORENSEN", "JACOBI",
                            "TRI_DIAG", "QZ"), f"{CMD} / METHODE", "METHODE")
    require_choice(ctx, args.get("TYPE_RESU", "DYNAMIQUE"), ("DYNAMIQUE",),
                   f"{CMD} / TYPE_RESU", "TYPE_RESU")
    if args.get("OPTION", "SANS") == "MODE_RIGIDE" and method != "TRI_DIAG":
        ctx.error("E-MODES-RIGIDE", f"OPTION='MODE_RIGIDE' needs METHODE='TRI_DIAG', not "
                  f"'{method}'", path=f"{CMD} / OPTION",
                  hint="METHODE='TRI_DIAG', or OPTION='SANS' (the same modes)")
    settings = (args.get("CALC_FREQ") or [{}])[0]
    k_free, m_free, free, transform = free_matrices(stiffness, mass, ctx, CMD)
    where = f"{CMD} / CALC_FREQ"
    option = require_choice(ctx, settings.get("OPTION", "PLUS_PETITE"), OPTIONS,
                            f"{where} / OPTION", "OPTION")
    if option == "BANDE":
        settings = dict(settings, FREQ=_effective_band(k_free, m_free, settings, args, ctx))
    start = start_dual(mass, free, transform)
    spectrum = _spectrum(k_free, m_free, option, settings, ctx, CMD, start)
    chosen = _select(spectrum.omega2, settings, args, ctx, spectrum.available)
    veri = (args.get("VERI_MODE") or [{}])[0]
    _verify(k_free, m_free, spectrum.omega2[chosen], spectrum.vectors[:, chosen], veri, ctx)
    if veri.get("STURM", "OUI") == "OUI" and spectrum.complete:
        _verify_sturm(k_free, m_free, spectrum.omega2, chosen, veri, ctx,
                      float(settings.get("SEUIL_FREQ", 1.0e-2)))
    ranks = chosen + 1 if spectrum.complete or option == "PLUS_PETITE" else \
        np.arange(1, len(chosen) + 1)
    return build_basis(stiffness, mass, free, spectrum.omega2[chosen],
                       _expand(transform, spectrum.vectors[:, chosen]), ranks, ctx, CMD)


def _on_generalized_model(args: dict[str, Any]) -> bool:
    """MATR_RIGI assembled on a generalized model (ASSE_MATR_GENE): its own solver."""
    from ressort.base.substructures import SubstructuredMatrix

    return isinstance(args.get("MATR_RIGI"), SubstructuredMatrix)


def start_dual(mass: AssembledMatrix, free: np.ndarray,
               transform: np.ndarray | None) -> np.ndarray:
    """M times the reference's first start vector, diag(M) on the free dofs, in the
    solver's coordinates: what decides the basis of a tied eigenvalue (tied_modes.py)."""
    m_free = mass.sparse[free][:, free]
    dual = np.asarray(m_free @ m_free.diagonal()).ravel()
    return dual if transform is None else transform.T @ dual


def _effective_band(k: Any, m: Any, settings: dict[str, Any], args: dict[str, Any],
                    ctx: RunContext) -> tuple[float, float]:
    """BANDE's FREQ = (f1, f2) with the bounds the reference's Sturm count uses: a bound
    whose K − σM is singular moves (sturm.py; longtail_commands.md §19.3, T10)."""
    where = f"{CMD} / CALC_FREQ / FREQ"
    bounds = as_floats(settings.get("FREQ"))
    if len(bounds) != 2 or bounds[0] > bounds[1]:
        ctx.error("E-MODES-FREQ", "BANDE needs FREQ=(f1, f2) with f1 <= f2", path=where)
    rules = sturm.ShiftRules.of(settings, (args.get("SOLVEUR") or [{}])[0])
    effective = []
    for bound, direction in zip(bounds, (-1, 1), strict=True):
        sigma, _ = sturm.corrected_bound(k, m, sturm.omega2_of(bound), direction, rules,
                                         ctx, where)
        if sigma == sturm.omega2_of(bound):
            effective.append(bound)
            continue
        effective.append(sturm.frequency(sigma))
        ctx.info(f"{CMD}: K − σM is singular at {bound:g} Hz; the band's "
                 f"{'lower' if direction < 0 else 'upper'} bound moves to "
                 f"{effective[-1]:.6g} Hz", code="I-MODES")
    return effective[0], effective[1]


def _verify_sturm(k: Any, m: Any, omega2: np.ndarray, chosen: np.ndarray,
                  settings: dict[str, Any], ctx: RunContext, seuil_freq: float = 1.0e-2
                  ) -> None:
    """VERI_MODE STURM='OUI': the Sturm count between the lowest and highest mode found,
    widened by PREC_SHIFT, is the number of eigenvalues the solver found there. A bound
    within ω_c² = (2π SEUIL_FREQ)² of 0 becomes ∓ω_c², as the reference's check does (a
    count at a shift of almost 0 on a nearly singular K decides nothing: a mode of 1e-8 Hz
    from a 1e-12 N/m spring, sdnd125a of 2020)."""
    if chosen.size == 0:
        return
    widen = float(settings.get("PREC_SHIFT", 5.0e-3))
    low, high = omega2[chosen].min(), omega2[chosen].max()
    floor = 1e-12 * max(abs(low), abs(high), 1.0)
    low, high = low - widen * max(abs(low), floor), high + widen * max(abs(high), floor)
    corner = sturm.omega2_of(seuil_freq)
    low = -corner if abs(low) <= corner else low
    high = corner if abs(high) <= corner else high
    below, above = (sturm.inertia(k, m, sigma) for sigma in (low, high))
    if below.singular or above.singular or min(below.negative, above.negative) < 0:
        return  # an eigenvalue on the widened bound: the count would not be decisive
    found = int(((omega2 >= low) & (omega2 < high)).sum())
    counted = above.negative - below.negative
    if counted != found:
        message = (f"the Sturm count finds {counted} mode(s) between {sturm.frequency(low):.6g}"
                   f" and {sturm.frequency(high):.6g} Hz, the solver {found}")
        if settings.get("STOP_ERREUR", "OUI") == "OUI":
            ctx.error("E-MODES-STURM", message, path=f"{CMD} / VERI_MODE",
                      hint="STOP_ERREUR='NON' or STURM='NON' goes on")
        ctx.warn("W-MODES-STURM", message, path=f"{CMD} / VERI_MODE")


def _verify(k: Any, m: Any, omega2: np.ndarray, vectors: np.ndarray,
            settings: dict[str, Any], ctx: RunContext) -> None:
    """VERI_MODE: ‖Kφ − ω²Mφ‖ / ‖Kφ‖ below SEUIL for every mode (rigid modes skipped);
    a failure stops the run when STOP_ERREUR='OUI', else it is a warning."""
    if vectors.shape[1] == 0:
        return
    stiff, heavy = k @ vectors, m @ vectors
    scale = np.maximum(np.linalg.norm(stiff, axis=0),
                       np.abs(omega2) * np.linalg.norm(heavy, axis=0))
    residual = np.linalg.norm(stiff - heavy * omega2, axis=0)
    checked = (omega2 != 0.0) & (scale > 0.0)
    errors = np.where(checked, residual / np.where(scale > 0.0, scale, 1.0), 0.0)
    worst = int(np.argmax(errors))
    limit = float(settings.get("SEUIL", 1.0e-6))
    if errors[worst] > limit:
        message = (f"mode {worst + 1} has an a-posteriori error {errors[worst]:.3g} above "
                   f"SEUIL = {limit:g}")
        if settings.get("STOP_ERREUR", "OUI") == "OUI":
            ctx.error("E-MODES-VERIF", message, path=f"{CMD} / VERI_MODE",
                      hint="the matrices are badly conditioned; STOP_ERREUR='NON' goes on")
        ctx.warn("W-MODES-VERIF", message, path=f"{CMD} / VERI_MODE")


def _expand(transform: np.ndarray | None, vectors: np.ndarray) -> np.ndarray:
    return vectors if transform is None else transform @ vectors


def _spectrum(k: Any, m: Any, option: str, settings: dict[str, Any], ctx: RunContext,
              command: str, start: np.ndarray | None = None) -> eigen.Spectrum:
    """All eigenpairs (small problems) or the candidates the option needs (large ones);
    ``start`` orients tied groups (tied_modes.py)."""
    if k.shape[0] <= eigen.DENSE_LIMIT:
        return eigen.dense_spectrum(k.toarray(), m.toarray(), ctx, command, start)
    where = f"{command} / CALC_FREQ / OPTION"
    if option in ("TOUT", "PLUS_GRANDE"):
        ctx.error("E-NOT-SUPPORTED", f"OPTION='{option}' on a model of {k.shape[0]} free dofs "
                  f"(above {eigen.DENSE_LIMIT}) is not supported", path=where,
                  hint="ask for the lowest modes (PLUS_PETITE), a CENTRE or a BANDE")
    wanted = int(settings.get("NMAX_FREQ", 10))
    if option == "PLUS_PETITE":
        return eigen.shifted_spectrum(k, m, 0.0, wanted + 2, ctx, command, start)
    frequencies = as_floats(settings.get("FREQ"))
    if option == "CENTRE":
        shift = np.sign(frequencies[0]) * (2.0 * np.pi * frequencies[0]) ** 2
        return eigen.shifted_spectrum(k, m, shift, wanted + 2, ctx, command, start)
    low, high = ((2.0 * np.pi * f) ** 2 * np.sign(f) for f in frequencies[:2])
    count = 12
    while True:
        spectrum = eigen.shifted_spectrum(k, m, 0.5 * (low + high), count, ctx, command,
                                           start)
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
        if isinstance(matrix, ComplexAssembledMatrix):
            ctx.error("E-NOT-SUPPORTED", f"{what} is complex: complex eigenproblems are not "
                      "supported", path=f"{command} / {what}")
        if matrix.sparse.nnz and not np.isfinite(matrix.sparse.data).all():
            ctx.error("E-MATRIX-NOT-FINITE", f"{what} holds infinite or NaN terms: the "
                      "eigenproblem has no meaning", path=f"{command} / {what}",
                      hint="check the mesh's coordinates (a node at 1e200 makes lengths "
                           "overflow) and the characteristics (E, RHO, section)")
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


def largest_components(shapes: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
    """Per mode, the signed value of its (first) component of largest magnitude among
    ``mask`` (0 for a zero mode); components equal to 1e-10 relative count as ties."""
    pivots = np.zeros(shapes.shape[1])
    rows = np.flatnonzero(mask) if mask is not None else np.arange(shapes.shape[0])
    for j in range(shapes.shape[1]):
        magnitude = np.abs(shapes[rows, j])
        largest = magnitude.max(initial=0.0)
        if largest > 0.0:
            pivots[j] = shapes[rows[int(np.flatnonzero(magnitude >= largest * (1.0 - 1e-10))[0])],
                               j]
    return pivots


def _normalise(shapes: np.ndarray) -> np.ndarray:
    """Divide each mode by its (first) component of largest magnitude."""
    pivots = largest_components(shapes)
    return shapes / np.where(pivots == 0.0, 1.0, pivots)


# ----------------------------------------------------------------------------- MODE_ITER_INV

INV = "MODE_ITER_INV"


@implements("MODE_ITER_INV")
def mode_iter_inv(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    """Every mode of a band (AJUSTE, SEPARE) or the one nearest each FREQ (PROCHE).

    The modes are the exact eigenpairs of the solver (the reference's inverse iterations
    converge to them: its frequencies are Rayleigh quotients accurate far below 1e-6), but
    for AJUSTE's vectors: they are re-run as the reference's secant and inverse iteration
    leave them (inverse_iteration.py), since a singular trial shift leaves a mode 1e-7 off.
    """
    if _on_generalized_model(args):
        from ressort.commands.substructuring.gene_modes import generalized_modes

        return generalized_modes(args, ctx, command=INV, select=_select,
                                 pivots=largest_components)
    if isinstance(args.get("MATR_RIGI"), GeneralizedMatrix):
        from ressort.commands.substructuring.gene_modes import projected_modes

        return projected_modes(args, ctx, command=INV, select=_select,
                               pivots=largest_components)
    stiffness, mass = _matrices(args, ctx, INV)
    require_choice(ctx, args.get("TYPE_RESU", "DYNAMIQUE"), ("DYNAMIQUE",),
                   f"{INV} / TYPE_RESU", "TYPE_RESU")
    settings = args["CALC_FREQ"][0]
    where = f"{INV} / CALC_FREQ"
    option = require_choice(ctx, settings.get("OPTION", "AJUSTE"), ("AJUSTE", "SEPARE",
                            "PROCHE"), f"{where} / OPTION", "OPTION")
    frequencies = as_floats(settings.get("FREQ"))
    k_free, m_free, free, transform = free_matrices(stiffness, mass, ctx, INV)
    shifts = [np.sign(f) * (2.0 * np.pi * f) ** 2 for f in frequencies]
    if option == "PROCHE":
        omega2, vectors, ranks = [], [], []
        dense = k_free.shape[0] <= eigen.DENSE_LIMIT
        start = start_dual(mass, free, transform)
        spectrum = eigen.dense_spectrum(k_free.toarray(), m_free.toarray(), ctx, INV,
                                        start) if dense else None
        for shift in shifts:
            if not dense:
                spectrum = eigen.shifted_spectrum(k_free, m_free, shift, 1, ctx, INV)
            j = int(np.argmin(np.abs(spectrum.omega2 - shift)))
            omega2.append(spectrum.omega2[j])
            vectors.append(spectrum.vectors[:, j])
            ranks.append(j + 1 if dense else len(ranks) + 1)
        return build_basis(stiffness, mass, free, np.asarray(omega2),
                           _expand(transform, np.column_stack(vectors)), np.asarray(ranks),
                           ctx, INV)
    if len(frequencies) < 2 or any(b < a for a, b in zip(frequencies, frequencies[1:],
                                                          strict=False)):
        ctx.error("E-MODES-FREQ", f"OPTION='{option}' needs at least two increasing FREQ "
                  "values: the band to search", path=f"{where} / FREQ")
    band = {"OPTION": "BANDE", "FREQ": (frequencies[0], frequencies[-1])}
    spectrum = _spectrum(k_free, m_free, "BANDE", band, ctx, INV,
                         start_dual(mass, free, transform))
    chosen = _band(spectrum.omega2, band["FREQ"], {"STOP_BANDE_VIDE": "OUI"}, ctx, where)
    count = int(settings.get("NMAX_FREQ", 0))
    if count > 0:
        chosen = chosen[:count]
    ranks = chosen + 1 if spectrum.complete else np.arange(1, len(chosen) + 1)
    vectors = spectrum.vectors[:, chosen]
    if option == "AJUSTE" and transform is None and spectrum.complete:
        vectors = _as_the_reference_iterates(args, stiffness, mass, k_free, m_free, spectrum,
                                             chosen, shifts)
    return build_basis(stiffness, mass, free, spectrum.omega2[chosen],
                       _expand(transform, vectors), ranks, ctx, INV)


def _as_the_reference_iterates(args: dict[str, Any], stiffness: AssembledMatrix,
                               mass: AssembledMatrix, k_free: Any, m_free: Any,
                               spectrum: eigen.Spectrum, chosen: np.ndarray,
                               bounds: list[float]) -> np.ndarray:
    """The AJUSTE vectors as the reference's secant and inverse iteration leave them
    (inverse_iteration.py: a singular trial shift leaves a 1e-7 contamination)."""
    freq = args["CALC_FREQ"][0]
    mode = (args.get("CALC_MODE") or [{}])[0]
    if mode.get("OPTION", "DIRECT") == "RAYLEIGH":  # Rayleigh shifts converge to the exact
        return spectrum.vectors[:, chosen]
    solver = (args.get("SOLVEUR") or [{}])[0]
    settings = inverse_iteration.Settings(
        prec_separe=float(freq.get("PREC_SEPARE", 1.0e-4)),
        nmax_iter_separe=int(freq.get("NMAX_ITER_SEPARE", 30)),
        prec_ajuste=float(freq.get("PREC_AJUSTE", 1.0e-4)),
        nmax_iter_ajuste=int(freq.get("NMAX_ITER_AJUSTE", 15)),
        nmax_freq=int(freq.get("NMAX_FREQ", 0)),
        prec=float(mode.get("PREC", 1.0e-5)), nmax_iter=int(mode.get("NMAX_ITER", 30)),
        nprec=int(solver.get("NPREC", 8)))
    numbering = stiffness.numbering
    return inverse_iteration.reference_vectors(
        numbering.dofs, numbering.blocked, mass.sparse, k_free.toarray(), m_free.toarray(),
        spectrum.omega2, spectrum.vectors, chosen, bounds, settings)


# ----------------------------------------------------------------------------- NORM_MODE

TRANSLATIONS = ("DX", "DY", "DZ")
ROTATIONS = ("DRX", "DRY", "DRZ")


@implements("NORM_MODE")
def norm_mode(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    """Scale every mode by s (elements.md §8.5): MASS_GENE, RIGI_GENE × s², FACT_PARTICI
    × s, MASS_EFFE unchanged; MASS_EFFE_UN_D = MASS_EFFE_D / total mass, the total mass
    being the translational sum of the mass matrix (blocked dofs included) divided by 3."""
    basis: ModalBasis = args["MODE"]
    mass = args.get("MASSE") or basis.mass
    components = np.array([c for _, c in basis.numbering.dofs])
    shapes = basis.shapes
    norm = args.get("NORME")
    label = norm or ""
    if norm == "MASS_GENE":
        scale = 1.0 / np.sqrt(basis.mass_gene)
    elif norm == "RIGI_GENE":
        if np.any(basis.stiffness_gene <= 0.0):
            ctx.error("E-NORM-MODE", "a mode has zero generalized stiffness (rigid-body "
                      "mode): it cannot be normalised by RIGI_GENE", path="NORM_MODE / NORME")
        scale = 1.0 / np.sqrt(basis.stiffness_gene)
    elif norm in ("EUCL", "EUCL_TRAN"):
        mask = np.isin(components, TRANSLATIONS) if norm == "EUCL_TRAN" else None
        rows = shapes[mask] if mask is not None else shapes
        scale = 1.0 / np.linalg.norm(rows, axis=0)
    elif args.get("NOEUD") is not None or args.get("GROUP_NO") is not None:
        scale, label = _on_component(basis, args, ctx)
    else:
        listed = {"TRAN": TRANSLATIONS, "TRAN_ROTA": TRANSLATIONS + ROTATIONS,
                  "ROTA": ROTATIONS}.get(norm) or tuple(as_names(args.get("AVEC_CMP")))
        mask = np.isin(components, listed)
        if args.get("SANS_CMP") is not None:
            listed = tuple(as_names(args["SANS_CMP"]))
            mask = ~np.isin(components, listed)
            label = "SANS_CMP: " + " ".join(listed)
        elif norm in (None, "TRAN"):
            label = "AVEC_CMP: " + " ".join(listed)
        pivots = largest_components(shapes, mask)
        if np.any(pivots == 0.0):
            ctx.error("E-NORM-MODE", "a mode is zero on every component used by the "
                      "normalisation", path="NORM_MODE")
        scale = 1.0 / pivots
    scale = np.asarray(scale, dtype=np.float64)
    for occ in args.get("MODE_SIGNE", []):
        sign = -1.0 if occ.get("SIGNE", "POSITIF") == "NEGATIF" else 1.0
        row = _component_row(basis, occ, ctx, "NORM_MODE / MODE_SIGNE")
        scale = np.where(np.sign(shapes[row] * scale) == -sign, -scale, scale)
    return _scaled(basis, scale, label, mass)


def _component_row(basis: ModalBasis, occ: dict[str, Any], ctx: RunContext,
                   path: str) -> int:
    mesh = basis.numbering.model.mesh
    if occ.get("GROUP_NO") is not None:
        nodes = node_groups(mesh, as_names(occ["GROUP_NO"]), ctx, path)
    else:
        nodes = nodes_named(mesh, as_names(occ["NOEUD"]), ctx, path)
    component = str(occ["NOM_CMP"])
    row = basis.numbering.index(nodes[0], component)
    if row is None:
        ctx.error("E-DOF-ABSENT", f"node {mesh.node_names[nodes[0]]} has no component "
                  f"{component} in the numbering", path=f"{path} / NOM_CMP")
    return row


def _on_component(basis: ModalBasis, args: dict[str, Any],
                  ctx: RunContext) -> tuple[np.ndarray, str]:
    row = _component_row(basis, args, ctx, "NORM_MODE")
    values = basis.shapes[row]
    if np.any(values == 0.0):
        ctx.error("E-NORM-MODE", f"a mode is zero on {args['NOM_CMP']} at that node: it "
                  "cannot be normalised there", path="NORM_MODE / NOM_CMP")
    node, component = basis.numbering.dofs[row]
    return 1.0 / values, f"{basis.numbering.model.mesh.node_names[node]} {component}"


def total_mass(mass: AssembledMatrix) -> float:
    translations = np.array([c in TRANSLATIONS for _, c in mass.numbering.dofs], dtype=float)
    return float(translations @ (mass.sparse @ translations)) / 3.0


def _scaled(basis: ModalBasis, scale: np.ndarray, label: str,
            mass: AssembledMatrix | None) -> ModalBasis:
    extra = dict(basis.extra)
    for component in TRANSLATIONS:
        if f"FACT_PARTICI_{component}" in extra:
            extra[f"FACT_PARTICI_{component}"] = extra[f"FACT_PARTICI_{component}"] * scale
    if mass is not None:
        whole = total_mass(mass)
        if whole > sys.float_info.epsilon:
            for component in TRANSLATIONS:
                if f"MASS_EFFE_{component}" in extra:
                    extra[f"MASS_EFFE_UN_{component}"] = extra[f"MASS_EFFE_{component}"] / whole
    return ModalBasis(
        numbering=basis.numbering, frequencies=basis.frequencies, omega2=basis.omega2,
        shapes=basis.shapes * scale, mass_gene=basis.mass_gene * scale ** 2,
        stiffness_gene=basis.stiffness_gene * scale ** 2, normalisation=label,
        stiffness=basis.stiffness, mass=basis.mass, extra=extra)


# ----------------------------------------------------------------------------- EXTR_MODE


@implements("EXTR_MODE")
def extr_mode(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    """Concatenate the modes each FILTRE_MODE keeps (elements.md §8.7), parameters
    copied unchanged."""
    picked: list[tuple[ModalBasis, int]] = []
    for i, occ in enumerate(args.get("FILTRE_MODE", [])):
        where = f"EXTR_MODE / FILTRE_MODE[{i + 1}]"
        basis: ModalBasis = occ["MODE"]
        if picked and basis.numbering is not picked[0][0].numbering and \
                basis.numbering.dofs != picked[0][0].numbering.dofs:
            ctx.error("E-MODES-NUMBERING", "the modes come from different numberings",
                      path=f"{where} / MODE")
        picked += [(basis, j) for j in _filtered(basis, occ, ctx, where)]
    if not picked:
        ctx.error("E-MODES-EMPTY-BAND", "no mode is kept", path="EXTR_MODE / FILTRE_MODE")
    ranks = [_rank(b, j) for b, j in picked]
    if len(set(ranks)) != len(ranks):
        ctx.warn("W-EXTR-MODE-REPEATED", "some NUME_MODE values repeat in the result",
                 path="EXTR_MODE")
    first = picked[0][0]
    keys = [k for k in first.extra if all(k in b.extra for b, _ in picked)]
    kind = type(first) if type(first).type_name == "mode_gene" else ModalBasis
    return kind(
        numbering=first.numbering,
        frequencies=np.array([b.frequencies[j] for b, j in picked]),
        omega2=np.array([b.omega2[j] for b, j in picked]),
        shapes=np.column_stack([b.shapes[:, j] for b, j in picked]),
        mass_gene=np.array([b.mass_gene[j] for b, j in picked]),
        stiffness_gene=np.array([b.stiffness_gene[j] for b, j in picked]),
        normalisation=first.normalisation, stiffness=first.stiffness, mass=first.mass,
        extra={k: np.array([b.extra[k][j] for b, j in picked]) for k in keys})


def _rank(basis: ModalBasis, j: int) -> int:
    return int(basis.extra["NUME_MODE"][j]) if "NUME_MODE" in basis.extra else j + 1


def _filtered(basis: ModalBasis, occ: dict[str, Any], ctx: RunContext,
              where: str) -> list[int]:
    everything = list(range(basis.n_modes))
    ranks = [_rank(basis, j) for j in everything]
    if occ.get("TOUT_ORDRE") == "OUI":
        return everything
    if occ.get("NUME_ORDRE") is not None:
        wanted = [int(n) for n in _as_ints(occ["NUME_ORDRE"])]
        bad = [n for n in wanted if not 1 <= n <= basis.n_modes]
        if bad:
            ctx.error("E-MODES-ORDER", f"NUME_ORDRE {bad[0]} does not exist (1 to "
                      f"{basis.n_modes})", path=f"{where} / NUME_ORDRE")
        return [n - 1 for n in wanted]
    if occ.get("NUME_MODE") is not None:
        wanted = _as_ints(occ["NUME_MODE"])
        return [j for n in wanted for j in everything if ranks[j] == n]
    if occ.get("NUME_MODE_EXCLU") is not None:
        excluded = set(_as_ints(occ["NUME_MODE_EXCLU"]))
        return [j for j in everything if ranks[j] not in excluded]
    if occ.get("FREQ_MIN") is not None:
        tolerance = float(occ.get("PRECISION", 1.0e-3))
        low, high = float(occ["FREQ_MIN"]) - tolerance, float(occ["FREQ_MAX"]) + tolerance
        return [j for j in everything if low <= basis.frequencies[j] <= high]
    criterion = occ.get("CRIT_EXTR")
    if criterion == "MASS_GENE":
        share = basis.mass_gene / basis.mass_gene.sum()
        return [j for j in everything if share[j] >= float(occ["SEUIL"])]
    if "MASS_EFFE_UN_DX" not in basis.extra:
        ctx.error("E-EXTR-MODE", "CRIT_EXTR='MASS_EFFE_UN' needs the unit effective masses: "
                  "run NORM_MODE on the modes first", path=f"{where} / CRIT_EXTR")
    thresholds = {"DX": occ.get("SEUIL_X"), "DY": occ.get("SEUIL_Y"), "DZ": occ.get("SEUIL_Z")}
    if occ.get("SEUIL") is not None:
        thresholds = dict.fromkeys(thresholds, occ["SEUIL"])
    return [j for j in everything if any(
        limit is not None and basis.extra[f"MASS_EFFE_UN_{c}"][j] >= float(limit)
        for c, limit in thresholds.items())]


def _as_ints(value: Any) -> list[int]:
    return [int(v) for v in (value if isinstance(value, tuple | list) else (value,))]


# ----------------------------------------------------------------------------- MODE_STATIQUE

STAT = "MODE_STATIQUE"


@implements("MODE_STATIQUE")
def mode_statique(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    """Static modes in equation order (elements.md §9): MODE_STAT, then FORCE_NODALE,
    then PSEUDO_MODE; no normalisation; FREQ = 0; NUME_DDL = the equation number."""
    stiffness: AssembledMatrix = args["MATR_RIGI"]
    mass: AssembledMatrix | None = args.get("MATR_MASS")
    numbering = stiffness.numbering
    blocked = numbering.blocked
    free = np.flatnonzero(~blocked)
    if numbering.relations:
        ctx.error("E-NOT-SUPPORTED", "MODE_STATIQUE with LIAISON_DDL relations is not "
                  "supported", path=f"{STAT} / MATR_RIGI")
    lu = static_modes.factorise(stiffness, free, ctx, STAT)
    k = stiffness.sparse
    columns: list[np.ndarray] = []
    equations: list[int] = []
    for factor, want_blocked in (("MODE_STAT", True), ("FORCE_NODALE", False)):
        for i, occ in enumerate(args.get(factor, [])):
            where = f"{STAT} / {factor}[{i + 1}]"
            for dof in _selected_dofs(numbering, occ, want_blocked, ctx, where):
                mode = np.zeros(len(numbering.dofs))
                if want_blocked:
                    mode[dof] = 1.0
                    mode[free] = -lu.solve(np.asarray(k[free][:, [dof]].todense()).ravel())
                else:
                    unit = np.zeros(len(free))
                    unit[np.searchsorted(free, dof)] = 1.0
                    mode[free] = lu.solve(unit)
                columns.append(mode)
                equations.append(dof + 1)
    components = np.array([c for _, c in numbering.dofs])
    for occ in args.get("PSEUDO_MODE", []):
        if mass is None:
            ctx.error("E-STAT-MASS", "PSEUDO_MODE needs MATR_MASS", path=f"{STAT} / MATR_MASS")
        for axis in as_names(occ.get("AXE")):
            direction = (components == f"D{axis}").astype(np.float64)
            mode = np.zeros(len(numbering.dofs))
            mode[free] = lu.solve((mass.sparse @ direction)[free])
            columns.append(mode)
            equations.append(0)
    if not columns:
        ctx.error("E-STAT-EMPTY", "no static mode is asked for", path=STAT,
                  hint="give MODE_STAT, FORCE_NODALE or PSEUDO_MODE")
    shapes = np.column_stack(columns)
    zeros = np.zeros(shapes.shape[1])
    mass_gene = (np.einsum("ij,ij->j", shapes, mass.sparse @ shapes) if mass is not None
                 else zeros)
    return ModalBasis(
        numbering=numbering, frequencies=zeros, omega2=zeros.copy(), shapes=shapes,
        mass_gene=mass_gene, stiffness_gene=np.einsum("ij,ij->j", shapes, k @ shapes),
        normalisation="", stiffness=stiffness, mass=mass,
        extra={"NUME_MODE": np.arange(1.0, shapes.shape[1] + 1),
               "NUME_DDL": np.asarray(equations, dtype=np.float64)})


def _selected_dofs(numbering: Any, occ: dict[str, Any], want_blocked: bool, ctx: RunContext,
                   where: str) -> list[int]:
    """Equations selected by TOUT / NOEUD / GROUP_NO × TOUT_CMP / AVEC_CMP / SANS_CMP,
    each checked blocked (MODE_STAT) or free (FORCE_NODALE), in equation order."""
    mesh = numbering.model.mesh
    if occ.get("TOUT") == "OUI":
        nodes = None
    elif occ.get("GROUP_NO") is not None:
        nodes = set(node_groups(mesh, as_names(occ["GROUP_NO"]), ctx, where))
    else:
        nodes = set(nodes_named(mesh, as_names(occ.get("NOEUD")), ctx, where))
    avec = set(as_names(occ.get("AVEC_CMP"))) if occ.get("AVEC_CMP") is not None else None
    sans = set(as_names(occ.get("SANS_CMP"))) if occ.get("SANS_CMP") is not None else set()
    chosen = []
    for index, (node, component) in enumerate(numbering.dofs):
        if nodes is not None and node not in nodes:
            continue
        if (avec is not None and component not in avec) or component in sans:
            continue
        is_blocked = bool(numbering.blocked[index])
        if nodes is None and is_blocked != want_blocked:
            continue  # TOUT: the dofs of the right kind
        if is_blocked != want_blocked:
            ctx.error("E-STAT-DOF", f"dof {mesh.node_names[node]} {component} is "
                      f"{'free' if want_blocked else 'blocked'}: "
                      f"{'MODE_STAT needs blocked' if want_blocked else 'FORCE_NODALE needs free'}"
                      " dofs", path=where,
                      hint="MODE_STAT acts on dofs blocked by DDL_IMPO, FORCE_NODALE on free "
                           "ones")
        chosen.append(index)
    if not chosen:
        ctx.error("E-STAT-EMPTY", "this occurrence selects no dof", path=where)
    return chosen
