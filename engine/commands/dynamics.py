"""DEFI_OBSTACLE, DYNA_TRAN_MODAL and DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE').

This module turns the validated keywords into a ``TransientProblem`` (arrays only) and
streams the archived instants of the integration into the results store; the algorithm
itself lives in ``ressort.numerics`` (fluid_film.md). Keyword semantics follow the
reference catalogs of 2011–2013: see engine/catalog/dynamics.py.
"""

from __future__ import annotations

import contextlib
import math
import shutil
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ressort.base.concepts import (
    CHOC_COLUMN_WIDTH,
    CHOC_COLUMNS,
    COMPONENTS,
    ChocDescription,
    Formula,
    GeneralizedMatrix,
    GeneralizedTransient,
    Mesh,
    ModalBasis,
    Obstacle,
)
from ressort.commands import implements, seismic
from ressort.commands.context import RunContext
from ressort.commands.links import (
    device_description,
    device_links,
    relation_descriptions,
    relations,
    yield_to_flambage,
)
from ressort.commands.rotor_cracks import cracks
from ressort.commands.transient_reuse import kept_records
from ressort.commands.transient_time import (
    as_storage,
    check_time_step,
    first,
    reduced_damping,
    restart,
    scheme_settings,
    time_grid,
    warn_archive_ignored,
)
from ressort.expressions.postfix import Program
from ressort.numerics import layout
from ressort.numerics.driver import ArchiveChunk, initial_distances, integrate
from ressort.numerics.errors import ProblemError, TransientError
from ressort.numerics.obstacle_frame import local_frame
from ressort.numerics.problem import Choc, Excitation, SupportDrive, TransientProblem
from ressort.numerics.schemes.setup import SchemeSettings

SUPPORTED_SCHEMES = ("EULER", "NEWMARK", "ADAPT_ORDRE2", "ADAPT_ORDRE1", "RUNGE_KUTTA_54",
                     "RUNGE_KUTTA_32", "DEVOGE")
STEPS_PER_CALL = 50_000  # bounds the latency of progress reports and of Ctrl-C
# ... and so does this, inside a step too (a fixed point with NMAX_ITER in the billions):
# about 0.01 s of kernel work for one mode, 1 s for 100 modes and 50 fluid chocs
EVALUATIONS_PER_CALL = 100_000
# What each failure of the time integration is called in diagnostics.
FAILURE_CODES = {
    "FixedPointDivergence": "E-DYNA-FIXED-POINT",
    "ExcitationOutOfRange": "E-DYNA-EXCIT-RANGE",
    "NonFiniteState": "E-DYNA-NON-FINITE",
    "StepTooSmall": "E-DYNA-PAS-MINI",
}


def chunk_rows(n: int, nc: int) -> int:
    """Rows per streamed block: one HDF5 chunk of the store's columns for this transient
    (about 8 MB), so a full kernel buffer goes to the file as it is, without staging."""
    from ressort.store.hdf5 import stream_rows

    return stream_rows(_columns(n, nc))


@implements("DEFI_OBSTACLE")
def defi_obstacle(args: dict[str, Any], ctx: RunContext) -> Obstacle:
    values = np.asarray(args.get("VALE", ()), dtype=np.float64)
    return Obstacle(kind=args["TYPE"], values=values)


@implements("DYNA_VIBRA")
def dyna_vibra(args: dict[str, Any], ctx: RunContext) -> Any:
    if args.get("TYPE_CALCUL") == "HARM":
        from ressort.commands.harmonic import harmonic_response

        return harmonic_response(args, ctx)
    if args.get("BASE_CALCUL") == "PHYS":
        from ressort.commands.physical_transient import physical_transient

        return physical_transient(args, ctx)
    return dyna_tran_modal(args, ctx)


@implements("DYNA_TRAN_MODAL")
def dyna_tran_modal(args: dict[str, Any], ctx: RunContext) -> GeneralizedTransient:
    scheme = first(args, "SCHEMA_TEMPS")["SCHEMA"]  # the catalog's default: NEWMARK
    if scheme not in SUPPORTED_SCHEMES:
        ctx.error("E-NOT-SUPPORTED", f"time scheme {scheme} is not supported yet",
                  hint="use SCHEMA_TEMPS=_F(SCHEMA='EULER')",
                  path=f"{ctx.current_command} / SCHEMA_TEMPS / SCHEMA")
    if not isinstance(args["MATR_MASS"], GeneralizedMatrix):  # a generalized model's
        from ressort.commands.substructuring.gene_transient import prepare

        args = prepare(args, ctx, scheme)
    mass: GeneralizedMatrix = args["MATR_MASS"]
    basis = mass.basis
    support = seismic.support_motions(args, basis, ctx)
    problem, chosen = build_problem(args, basis, ctx, scheme, support)
    settings = None
    if scheme == "EULER":
        check_time_step(problem, args, ctx)
    else:
        settings = scheme_settings(scheme, problem, args, ctx)
        settings.driver_2015 = args.get("DRIVER") == "2015"
        if settings.driver_2015 and scheme == "DEVOGE":
            devoge_2015_settings(settings, args, ctx)
        elif settings.driver_2015 and scheme.startswith("ADAPT"):
            settings.extra.update(archive_instants_2015(args))
        elif settings.driver_2015 and scheme.startswith("RUNGE_KUTTA"):
            runge_kutta_2015_settings(settings, args)
        elif scheme.startswith("RUNGE_KUTTA") or (scheme.startswith("ADAPT") and
                                                  chosen is not None):
            warn_archive_ignored(scheme, args, ctx)
            chosen = None
    from ressort.commands import rotor_transient  # VITESSE_VARIABLE's gyroscopic terms

    rotor_transient.attach(args, problem, settings, scheme, ctx)
    _check_initial_gaps(problem, ctx)
    occurrences = choc_occurrences(args.get("CHOC", []), basis.numbering.model.mesh, ctx)
    chocs = [_description(choc, basis, occurrence, ctx) for choc, (_, occurrence) in
             zip(problem.chocs, occurrences, strict=False)]
    chocs += [device_description(link, basis) for link in problem.chocs[len(occurrences):]]
    # one occurrence by cells gives several links of one INTITULE on purpose: count the
    # occurrences, not the links
    labels = [str(o.get("INTITULE", f"CHOC_{i + 1}")) for i, o in enumerate(args.get("CHOC", []))]
    for label in sorted({x for x in labels if labels.count(x) > 1}):
        ctx.warn("W-DYNA-INTITULE", f"{labels.count(label)} CHOC occurrences are named "
                 f"'{label}': their results are told apart by position only",
                 hint="give each CHOC its own INTITULE")
    result = GeneralizedTransient(basis=basis, chocs=chocs, scheme=scheme, step=problem.dt,
                                  n_steps=problem.n_steps, support_motion=support,
                                  relations=relation_descriptions(
                                      args, problem.relations, basis.numbering.model.mesh, ctx))
    _check_output_size(problem, chosen, ctx)
    kept = kept_records(first(args, "ETAT_INIT").get("RESULTAT"),
                        ctx.call.namespace.get(ctx.call.target) if ctx.call.target else None,
                        problem.t0, len(problem.chocs))
    _integrate(problem, result, ctx, chosen, settings, kept)
    return result


# ----------------------------------------------------------------------------- the problem


def build_problem(args: dict[str, Any], basis: ModalBasis, ctx: RunContext,
                  scheme: str = "EULER", support: list | None = None
                  ) -> tuple[TransientProblem, np.ndarray | None]:
    """Validated keywords → arrays of the transient (generalized matrices, loads, chocs),
    and the steps to archive when ARCHIVAGE names instants (None: every PAS_ARCH steps)."""
    command = ctx.current_command
    mass, stiffness = args["MATR_MASS"], args["MATR_RIGI"]
    n = basis.n_modes
    for keyword in ("MATR_RIGI", "MATR_AMOR"):
        other = args.get(keyword)
        if other is not None and other.values.shape != mass.values.shape:
            ctx.error("E-DYNA-SHAPE", f"{keyword} is {other.values.shape}, MATR_MASS "
                      f"{mass.values.shape}: the matrices must be on the same modal basis",
                      path=f"{command} / {keyword}")
    diagonal = all(m.storage == "DIAG" for m in (mass, stiffness))
    if scheme != "EULER":
        # the reference picks the path from the storage of the MASS alone (schemes.md
        # §1.2); DEVOGE keeps the diagonals whatever the storage; a MATR_AMOR is dense
        diagonal = mass.storage == "DIAG" or scheme == "DEVOGE"
        if (args.get("MATR_AMOR") is not None and scheme != "NEWMARK"
                and args["MATR_AMOR"].storage != "DIAG"):
            diagonal = False
        if scheme == "DEVOGE" and args.get("DRIVER") == "2015":
            # M and K both full when either is (§2.1); a full C is the scheme's own path
            diagonal = all(m.storage == "DIAG" for m in (mass, stiffness))
    m = as_storage(mass.values, diagonal)
    k = as_storage(stiffness.values, diagonal)
    c = _damping(args, m, k, n, diagonal, ctx)
    increment = first(args, "INCREMENT")
    t0, dt, t_end = time_grid(increment, args, ctx)
    state = first(args, "ETAT_INIT")
    previous = restart(state, n, ctx)
    if previous is not None:
        t0 = previous[0]
        if not t_end > t0:
            ctx.error("E-DYNA-TIME", f"INST_FIN = {t_end!r} is not after the initial state's "
                      f"instant {t0!r} (ETAT_INIT / RESULTAT)",
                      path=f"{command} / INCREMENT / INST_FIN")
    archive = first(args, "ARCHIVAGE")
    n_steps = (TransientProblem.steps_between(t0, t_end, dt) if scheme == "EULER"
               else int(math.floor((t_end - t0) / dt + 0.5)))  # NINT, halves away from 0
    adaptive_2015 = args.get("DRIVER") == "2015" and (
        scheme == "DEVOGE" or scheme.startswith(("ADAPT", "RUNGE_KUTTA")))
    chosen = None if adaptive_2015 else _archived_steps(archive, t0, dt, n_steps, ctx)
    if chosen is not None and args.get("DRIVER") == "2015":
        chosen = archive_plan_2015(chosen, archive, n_steps)
    fluid = first(args, "PARA_LAME_FLUI")
    chocs = [_choc(occurrence, i, basis, ctx,
                   lambda rigi_tan: default_amor_tan(rigi_tan, args, m, k, c, ctx))
             for i, occurrence in choc_occurrences(args.get("CHOC", []),
                                                   basis.numbering.model.mesh, ctx)]
    chocs = yield_to_flambage(
        chocs + device_links(args, basis, ctx, len(chocs), state.get("RESULTAT"), t0), ctx)
    zero = np.zeros(n)
    drives = [SupportDrive(*(multiplier(f, zero, 1.0, f"{command} / EXCIT[{i + 1}] / {key}",
                                        ctx) for key, f in functions))
              for i, functions in seismic.drive_functions(support or [], chocs)]
    q0 = _initial(state, "DEPL", n, ctx) if previous is None else previous[1]
    v0 = _initial(state, "VITE", n, ctx) if previous is None else previous[2]
    try:
        problem = TransientProblem(
            mass=m, stiffness=k, damping=c, t0=t0, dt=dt,
            n_steps=n_steps,
            archive_every=1 if chosen is not None else int(archive.get("PAS_ARCH", 1)),
            excitations=[_excitation(e, i, n, ctx) for i, e in enumerate(args.get("EXCIT", []))],
            chocs=chocs, drives=drives, relations=relations(args, basis, ctx),
            cracks=cracks(args, basis, ctx),
            q0=q0, v0=v0,
            lam=float(fluid["LAMBDA"]),
            nmax_iter=int(fluid["NMAX_ITER"]),
            resi_rela=float(fluid["RESI_RELA"]),
        )
    except ProblemError as problem_error:
        ctx.error("E-DYNA-PROBLEM", str(problem_error))
    return problem, chosen


def devoge_2015_settings(settings: SchemeSettings, args: dict[str, Any],
                         ctx: RunContext) -> None:
    """DEVOGE of the 2015 driver (dialect_modern.md §2.8): TOLERANCE (1e-5), ALPHA (0),
    PAS_MINI / PAS_MAXI, and the archive instants the steps are cut to land on. Full
    generalized matrices and a full MATR_AMOR take the full path (``devoge_full``)."""
    schema = first(args, "SCHEMA_TEMPS")
    increment = first(args, "INCREMENT")
    if increment.get("INST_FIN") is not None:
        settings.t_end = float(increment["INST_FIN"])
    settings.tolerance = float(schema.get("TOLERANCE", 1.0e-5))
    settings.extra["alpha"] = float(schema.get("ALPHA", 0.0))
    damping = args.get("MATR_AMOR")
    settings.extra["damping_diagonal"] = damping is not None and damping.storage == "DIAG"
    for name, attribute in (("PAS_MINI", "dt_min"), ("PAS_MAXI", "dt_max")):
        if increment.get(name) is not None:
            setattr(settings, attribute, float(increment[name]))
    settings.extra.update(archive_instants_2015(args))


def runge_kutta_2015_settings(settings: SchemeSettings, args: dict[str, Any]) -> None:
    """RUNGE_KUTTA of the 2015 driver (dialect_modern.md §2.9): TOLERANCE 1e-5 by default
    (2013: 1e-3), ALPHA (0), and the archive instants the steps are cut to land on."""
    schema = first(args, "SCHEMA_TEMPS")
    settings.tolerance = float(schema.get("TOLERANCE", 1.0e-5))
    settings.extra["alpha"] = float(schema.get("ALPHA", 0.0))
    settings.extra.update(archive_instants_2015(args))


def archive_instants_2015(args: dict[str, Any]) -> dict[str, np.ndarray]:
    """The instants the 2015 driver cuts its steps to land on (dialect_modern.md §2.3):
    ARCHIVAGE's LIST_INST or INST, as ``SchemeSettings.extra``'s "instants"."""
    archive = first(args, "ARCHIVAGE")
    if "LIST_INST" in archive:
        return {"instants": np.asarray(archive["LIST_INST"].values, dtype=float)}
    if "INST" in archive:
        return {"instants": np.atleast_1d(np.asarray(archive["INST"], dtype=float))}
    return {}


def archive_plan_2015(chosen: np.ndarray, archive: dict[str, Any],
                      n_steps: int) -> np.ndarray | None:
    """The 2015 driver's archive of a fixed-step run (dialect_modern.md §2.3, §2.4): every
    PAS_ARCH-th step (default 1: every step) and the listed instants, and the last one;
    None when that is every step. Instants off the step grid are refused before
    (``_archived_steps``): the 2015 driver would split the step there."""
    every = int(archive.get("PAS_ARCH", 1))
    if every <= 1:
        return None
    regular = np.arange(0, n_steps + 1, every, dtype=np.int64)
    return np.unique(np.concatenate([chosen, regular]))


def _archived_steps(archive: dict[str, Any], t0: float, dt: float, n_steps: int,
                    ctx: RunContext) -> np.ndarray | None:
    """Steps to archive for ARCHIVAGE=_F(LIST_INST= | INST=), or None for PAS_ARCH.

    Each instant must be a time step (t0 + i·PAS) within PRECISION/CRITERE; the initial
    and the last step are archived as well, as with PAS_ARCH (our decision, documented in
    docs/results.md), so a transient always holds its initial state and where it ended.
    """
    if "LIST_INST" in archive:
        wanted, keyword = np.asarray(archive["LIST_INST"].values, dtype=np.float64), "LIST_INST"
    elif "INST" in archive:
        wanted, keyword = np.atleast_1d(np.asarray(archive["INST"], dtype=np.float64)), "INST"
    else:
        return None
    path = f"{ctx.current_command} / ARCHIVAGE / {keyword}"
    steps = np.rint((wanted - t0) / dt).astype(np.int64)
    relative = archive.get("CRITERE", "RELATIF") == "RELATIF"
    precision = float(archive.get("PRECISION", 1.0e-6))
    for t, step in zip(wanted, steps, strict=True):
        tolerance = precision * abs(t) if relative and t != 0.0 else precision
        if step < 0 or step > n_steps:
            ctx.error("E-DYNA-ARCHIVE", f"archive instant {t!r} is outside the computed "
                      f"interval [{t0!r}, {t0 + n_steps * dt!r}]", path=path)
        if abs(t0 + step * dt - t) > tolerance:
            ctx.error("E-DYNA-ARCHIVE", f"archive instant {t!r} is not a time step (nearest "
                      f"{t0 + step * dt!r} with PAS = {dt!r})", hint="choose instants on the "
                      "time grid, or widen PRECISION", path=path)
    return np.unique(np.concatenate([[0, n_steps], steps]))


def _damping(args: dict[str, Any], m: np.ndarray, k: np.ndarray, n: int, diagonal: bool,
             ctx: RunContext) -> np.ndarray:
    """Generalized damping: MATR_AMOR, or modal damping from AMOR_MODAL, or none.

    Modal damping is c_j = 2 ξ_j ω_j per unit mass: C = diag(c_j m_j) on diagonal
    matrices, and C = diag(c_j)·M on full ones — the damping force of mode j is c_j times
    row j of M v, as the reference's acceleration computes it (schemes.md §1.6), not
    c_j M_jj v_j (sdnl133b: its Ritz basis couples the modes through M, and the
    diagonal form loses the lag of the response, 1.4 % at INST 0.9). NEWMARK's steps use
    diag(c_j M_jj) on full matrices (schemes.md §2.3): its kernel builds that from ξ."""
    if args.get("MATR_AMOR") is not None:
        return as_storage(args["MATR_AMOR"].values, diagonal)
    ratios = reduced_damping(args, n, ctx)
    if ratios is None:
        return np.zeros_like(m)
    m_j = m if diagonal else np.diag(m)
    k_j = k if diagonal else np.diag(k)
    rates = 2.0 * ratios * np.sqrt(np.abs(k_j / m_j))
    return rates * m_j if diagonal else rates[:, np.newaxis] * m


def _initial(state: dict[str, Any], keyword: str, n: int, ctx: RunContext) -> np.ndarray:
    vector = state.get(keyword)
    if vector is None:
        return np.zeros(n)
    values = np.asarray(vector.values, dtype=np.float64)
    if values.shape != (n,):
        ctx.error("E-DYNA-SHAPE", f"ETAT_INIT / {keyword} has {values.size} components, "
                  f"the basis {n} modes", path=f"{ctx.current_command} / ETAT_INIT / {keyword}")
    return values


def _excitation(occurrence: dict[str, Any], index: int, n: int, ctx: RunContext) -> Excitation:
    path = f"{ctx.current_command} / EXCIT[{index + 1}]"
    vector = np.asarray(occurrence["VECT_ASSE_GENE"].values, dtype=np.float64)
    if vector.shape != (n,):
        ctx.error("E-DYNA-SHAPE", f"the excitation vector has {vector.size} components, "
                  f"the basis {n} modes", path=path)
    coef = float(occurrence.get("COEF_MULT", 1.0))
    # ACCE (support motion) plays the role of FONC_MULT (seismic_phys_harm.md §1.5)
    keyword = "FONC_MULT" if "FONC_MULT" in occurrence else "ACCE"
    function = occurrence.get(keyword)
    if function is None:
        return Excitation(vector=vector, coef=coef)
    return multiplier(function, vector, coef, f"{path} / {keyword}", ctx)


def multiplier(function: Any, vector: np.ndarray, coef: float, path: str,
               ctx: RunContext) -> Excitation:
    """``coef · function(t) · vector`` as the time loop evaluates it: a tabulated
    function (linear interpolation) or a FORMULE of INST."""
    keyword = path.rsplit(" / ", 1)[-1]
    if function.type_name == "formule":
        return Excitation(vector=vector, coef=coef,
                          program=formula_program(function, path, ctx))
    if function.type_name != "fonction":
        ctx.error("E-NOT-SUPPORTED", f"{keyword} must be a function or a formula of INST, "
                  f"not a {function.type_name}", path=path)
    if tuple(function.interpolation) != ("LIN", "LIN"):
        ctx.error("E-NOT-SUPPORTED", f"{keyword} interpolation {function.interpolation} "
                  "is not supported (LIN only)", path=path)
    return Excitation(vector=vector, coef=coef,
                      abscissae=np.asarray(function.abscissae, dtype=float),
                      ordinates=np.asarray(function.ordinates, dtype=float),
                      left=function.left, right=function.right)


def choc_occurrences(occurrences: list[dict[str, Any]], mesh: Mesh,
                     ctx: RunContext) -> list[tuple[int, dict[str, Any]]]:
    """Each CHOC occurrence as (its index, keywords) with one link per occurrence: a
    CHOC given by GROUP_MA / MAILLE becomes one link per cell, NOEUD_1 and NOEUD_2 the
    cell's first and second nodes, every link with the occurrence's INTITULE (the
    reference's mdchst, 2013; longtail_nonlinear.md §2.1). The cells must be SEG2."""
    expanded: list[tuple[int, dict[str, Any]]] = []
    for index, occurrence in enumerate(occurrences):
        if "GROUP_MA" not in occurrence and "MAILLE" not in occurrence:
            expanded.append((index, occurrence))
            continue
        links, problem = cell_links(occurrence, mesh)
        if problem is not None:
            keyword, message, hint = problem
            ctx.error("E-DYNA-CHOC-CELL", message, hint=hint,
                      path=f"{ctx.current_command} / CHOC[{index + 1}] / {keyword}")
        for node_1, node_2 in links:
            link = {k: v for k, v in occurrence.items() if k not in ("GROUP_MA", "MAILLE")}
            link.update(NOEUD_1=mesh.node_names[node_1], NOEUD_2=mesh.node_names[node_2])
            expanded.append((index, link))
    return expanded


def cell_links(occurrence: dict[str, Any], mesh: Mesh
               ) -> tuple[list[tuple[int, int]], tuple[str, str, str | None] | None]:
    """The (node 1, node 2) of each cell a CHOC names by GROUP_MA or MAILLE, in the order
    given (groups in order, each group's cells in its order), or the first problem as
    (keyword, message, hint): an unknown group or cell, or a cell that is not a SEG2.
    Shared by the run and by ``ressort check``, so both refuse the same decks."""
    import difflib

    cells: list[tuple[str, int]] = []
    for keyword in ("GROUP_MA", "MAILLE"):
        names = occurrence.get(keyword)
        if names is None:
            continue
        for name in [names] if isinstance(names, str) else list(names):
            if keyword == "GROUP_MA":
                members = mesh.groups_ma.get(name)
                if members is None:
                    close = difflib.get_close_matches(name, list(mesh.groups_ma), n=1)
                    return [], (keyword, f"cell group '{name}' is not in the mesh",
                                f"did you mean '{close[0]}'?" if close else None)
                cells.extend((keyword, int(cell)) for cell in members)
            else:
                try:
                    cells.append((keyword, mesh.cell_index(name)))
                except KeyError:
                    close = difflib.get_close_matches(name, mesh.cell_names, n=1)
                    return [], (keyword, f"cell '{name}' is not in the mesh",
                                f"did you mean '{close[0]}'?" if close else None)
    links: list[tuple[int, int]] = []
    for keyword, cell in cells:
        kind = mesh.cell_types[cell]
        if kind != "SEG2":
            return [], (keyword, f"cell '{mesh.cell_names[cell]}' is a {kind}: a CHOC "
                        "given by cells needs SEG2 cells (node 1 and node 2 of the link)",
                        "give the nodes with NOEUD_1 / NOEUD_2, or name SEG2 cells")
        node_1, node_2 = mesh.cell_nodes[cell][:2]
        links.append((int(node_1), int(node_2)))
    return links, None


def formula_program(formula: Formula, path: str, ctx: RunContext) -> Program:
    """The postfix program of a FORMULE of INST that the time loop evaluates at each of
    its instants (expressions/postfix.py), or E-DYNA-FORMULA for what it cannot run —
    the refusal ``check`` gives when it can read the formula (catalog/kernel_formulas.py).
    """
    from ressort.commands.functions import kernel_program

    hint = ("write the load with the arithmetic and math functions of INST (a def it calls "
            "with if/elif/else and return), or tabulate it first with CALC_FONC_INTERP")
    if tuple(formula.parameters) != ("INST",):
        ctx.error("E-DYNA-FORMULA", f"FONC_MULT formula of {tuple(formula.parameters)}: a "
                  "load multiplier is a formula of INST alone", hint=hint, path=path)
    return kernel_program(formula, "E-DYNA-FORMULA", "FONC_MULT", hint, path, ctx)


def _node(occurrence: dict[str, Any], which: int, index: int, basis: ModalBasis,
          ctx: RunContext) -> int | None:
    """The node of NOEUD_<which> or GROUP_NO_<which> (a group of exactly one node)."""
    import difflib

    mesh = basis.numbering.model.mesh
    path = f"{ctx.current_command} / CHOC[{index + 1}]"
    if f"NOEUD_{which}" in occurrence:
        name = _single(occurrence[f"NOEUD_{which}"])
        if name not in mesh.node_names:
            close = difflib.get_close_matches(name, mesh.node_names, n=1)
            ctx.error("E-DYNA-NODE", f"node '{name}' is not in the mesh",
                      hint=f"did you mean '{close[0]}'?" if close else None,
                      path=f"{path} / NOEUD_{which}")
        return mesh.node_index(name)
    if f"GROUP_NO_{which}" in occurrence:
        group = _single(occurrence[f"GROUP_NO_{which}"])
        members = mesh.groups_no.get(group)
        if members is None:
            close = difflib.get_close_matches(group, list(mesh.groups_no), n=1)
            ctx.error("E-DYNA-NODE", f"node group '{group}' is not in the mesh",
                      hint=f"did you mean '{close[0]}'?" if close else None,
                      path=f"{path} / GROUP_NO_{which}")
        if len(members) != 1:
            ctx.error("E-DYNA-NODE", f"node group '{group}' has {len(members)} nodes; a CHOC "
                      "needs exactly one", path=f"{path} / GROUP_NO_{which}")
        return members[0]
    if which == 1:
        ctx.error("E-CATALOG-MISSING", "a CHOC needs NOEUD_1 or GROUP_NO_1", path=path)
    return None


def _single(value: Any) -> str:
    return value if isinstance(value, str) else value[0]


def _modal_displacements(basis: ModalBasis, node: int) -> np.ndarray:
    """Φ at ``node``: (3, n) global DX, DY, DZ of every mode (0 where the dof is absent)."""
    rows = np.zeros((3, basis.n_modes))
    for c, component in enumerate(COMPONENTS[:3]):
        dof = basis.numbering.index(node, component)
        if dof is not None:
            rows[c] = basis.shapes[dof]
    return rows


def _description(choc: Choc, basis: ModalBasis, occurrence: dict[str, Any],
                 ctx: RunContext) -> ChocDescription:
    """What the result keeps of a choc: its label, node names, obstacle, fluid or not."""
    node_1, node_2 = choc.nodes
    if basis.numbering.model.mesh is None:  # nodes on the sub-structures' meshes
        from ressort.commands.substructuring import gene_chocs

        name_1, name_2 = gene_chocs.locate(occurrence, 0, basis, False, ctx).names
    else:
        names = basis.numbering.model.mesh.node_names
        name_1, name_2 = names[node_1], "" if node_2 is None else names[node_2]
    return ChocDescription(label=choc.name, node_1=name_1, node_2=name_2,
                           obstacle=choc.obstacle, fluid=choc.fluid, friction=choc.friction,
                           law=choc.law)


def default_amor_tan(rigi_tan: float, args: dict[str, Any], m: np.ndarray, k: np.ndarray,
                     c: np.ndarray, ctx: RunContext) -> float:
    """The tangential damping the reference computes when a CHOC has RIGI_TAN but no
    AMOR_TAN (since 10.0.3, 2009-05-13; older decks get AMOR_TAN=0. written out by the
    dialect rule ``default-amor-tan``).

    Its rule: on the mode of largest generalized mass j (the first such), with
    k_j = ω_j² m_j, ``AMOR_TAN = 2 √(m_j (k_j + RIGI_TAN)) − 2 a_j √(k_j m_j)``, where a_j
    is that mode's reduced damping ξ_j with modal damping (AMOR_MODAL, or none: 0) but the
    diagonal term C_jj of MATR_AMOR when a damping matrix is given — the reference reads
    both through one array, so a matrix enters as a coefficient, not as a ratio (kept:
    it decides the numbers of such decks).
    """
    m_j = m if m.ndim == 1 else np.diag(m)
    k_j = k if k.ndim == 1 else np.diag(k)
    j = int(np.argmax(m_j))  # the first of equal maxima, as the reference's strict '>'
    omega = math.sqrt(max(float(k_j[j]), 0.0) / float(m_j[j]))
    stiffness = omega**2 * float(m_j[j])
    if args.get("MATR_AMOR") is not None:
        a_j = float(c[j] if c.ndim == 1 else c[j, j])
    else:
        ratios = reduced_damping(args, len(m_j), None)
        a_j = 0.0 if ratios is None else float(ratios[j])
    return (2.0 * math.sqrt(float(m_j[j]) * (stiffness + rigi_tan))
            - 2.0 * a_j * math.sqrt(stiffness * float(m_j[j])))


def _choc(occurrence: dict[str, Any], index: int, basis: ModalBasis, ctx: RunContext,
          computed_amor_tan: Callable[[float], float]) -> Choc:
    path = f"{ctx.current_command} / CHOC[{index + 1}]"
    mesh = basis.numbering.model.mesh
    obstacle: Obstacle = occurrence["OBSTACLE"]
    kind = obstacle.kind
    if kind not in layout.OBSTACLE_CODES:
        ctx.error("E-NOT-SUPPORTED", f"obstacle type {kind} is not supported",
                  hint=f"supported: {', '.join(layout.OBSTACLE_CODES)}", path=f"{path} / OBSTACLE")
    two_nodes = kind in layout.TWO_NODE_OBSTACLES
    located = _on_substructures(occurrence, index, basis, two_nodes, ctx)
    n1, n2 = located.nodes if located is not None else (
        _node(occurrence, 1, index, basis, ctx), _node(occurrence, 2, index, basis, ctx))
    if two_nodes and n2 is None:
        ctx.error("E-CATALOG-MISSING", f"obstacle {kind} needs a second node",
                  hint="give NOEUD_2 or GROUP_NO_2", path=path)
    # A second node on a one-node obstacle is kept (it names the link in the results)
    # but takes no part in the force: the reference reads node 2's motion only for BI_*
    # obstacles (mdfcho, 2013), and sdnl32a gives NOEUD_2 = NOEUD_1 on a PLAN_Y.
    normal = np.asarray(occurrence["NORM_OBST"], dtype=np.float64) if located is None \
        else located.normal
    if not np.all(np.isfinite(normal)) or not np.any(normal):
        ctx.error("E-DYNA-NORM", f"NORM_OBST must be a finite, non-zero vector, not "
                  f"{tuple(float(c) for c in normal)}", hint="give the obstacle's axis, "
                  "e.g. NORM_OBST=(0., 0., 1.)", path=f"{path} / NORM_OBST")
    fluid = occurrence.get("LAME_FLUIDE", "NON") == "OUI"
    friction = occurrence.get("FROTTEMENT", "NON")
    # COULOMB_STAT_DYNA: the stick threshold μ_s, the sliding force μ_d (§6.1)
    coulomb, coulomb_stat = {
        "COULOMB": (float(occurrence.get("COULOMB", 0.0)),) * 2,
        "COULOMB_STAT_DYNA": (float(occurrence.get("COULOMB_DYNA", 0.0)),
                              float(occurrence.get("COULOMB_STAT", 0.0))),
    }.get(friction, (0.0, 0.0))
    return Choc(
        obstacle=kind,
        phi1=_modal_displacements(basis, n1) if located is None else located.phi1,
        phi2=(_modal_displacements(basis, n2) if located is None else located.phi2)
        if two_nodes else None,
        frame=local_frame(tuple(normal), float(occurrence.get("ANGL_VRIL", 0.0))),
        x1=mesh.coords[n1].astype(np.float64) if located is None else located.x1,
        x2=(mesh.coords[n2].astype(np.float64) if located is None else located.x2)
        if two_nodes else None,
        origin=np.asarray(occurrence.get("ORIG_OBST", (0.0, 0.0, 0.0)), dtype=np.float64)
        if located is None else located.origin,
        jeu=float(occurrence.get("JEU", 1.0)),
        dist_1=float(occurrence.get("DIST_1", 0.0)),
        dist_2=float(occurrence.get("DIST_2", 0.0)),
        rigi_nor=float(occurrence.get("RIGI_NOR", 0.0)),
        amor_nor=float(occurrence.get("AMOR_NOR", 0.0)),
        rigi_tan=float(occurrence.get("RIGI_TAN", 0.0)),
        amor_tan=_amor_tan(occurrence, path, computed_amor_tan, ctx),
        coulomb=coulomb, coulomb_stat=coulomb_stat,
        unidirectional=occurrence.get("UNIDIRECTIONNEL", "NON") == "OUI",
        fluid=fluid,
        alpha=float(occurrence.get("ALPHA", 0.0)),
        beta=float(occurrence.get("BETA", 0.0)),
        chi=float(occurrence.get("CHI", 0.0)),
        delta=float(occurrence.get("DELTA", 0.0)),
        name=str(occurrence.get("INTITULE", f"CHOC_{index + 1}")),
        nodes=(n1, n2),
    )


def _on_substructures(occurrence: dict[str, Any], index: int, basis: ModalBasis,
                      two_nodes: bool, ctx: RunContext) -> Any:
    """A CHOC on the modes of a generalized model: its nodes are on sub-structures
    (substructuring.md §11); None on an ordinary modal basis."""
    if basis.numbering.model.mesh is not None:  # an ordinary basis, on a mesh
        if occurrence.get("SOUS_STRUC_1") is not None:
            ctx.error("E-DYNA-SOUS-STRUC", "SOUS_STRUC_1 needs the modes of a generalized "
                      "model", path=f"{ctx.current_command} / CHOC[{index + 1}]")
        return None
    from ressort.commands.substructuring import gene_chocs

    return gene_chocs.locate(occurrence, index, basis, two_nodes, ctx)


def _amor_tan(occurrence: dict[str, Any], path: str,
              computed_amor_tan: Callable[[float], float], ctx: RunContext) -> float:
    """AMOR_TAN as given, or computed as the reference does when RIGI_TAN ≠ 0 (and said,
    as the reference prints it)."""
    if "AMOR_TAN" in occurrence:
        return float(occurrence["AMOR_TAN"])
    rigi_tan = float(occurrence.get("RIGI_TAN", 0.0))
    if rigi_tan == 0.0:
        return 0.0
    value = computed_amor_tan(rigi_tan)
    ctx.info(f"{path}: no AMOR_TAN with RIGI_TAN = {rigi_tan!r}: tangential damping "
             f"computed from the heaviest mode, AMOR_TAN = {value!r}", code="I-DYNA-AMOR-TAN")
    return value


def _check_initial_gaps(problem: TransientProblem, ctx: RunContext) -> None:
    """The distance of every choc at INST_INIT. A fluid film with a closed gap (d <= 0)
    cannot be evaluated (its force divides by d): an error. For dry contact the reference
    allows a start in contact or interpenetrating (a stiff choc then pushes back at once):
    a located warning, so that a mistyped JEU or ORIG_OBST does not go unnoticed."""
    if not problem.chocs:
        return
    try:
        distances = initial_distances(problem)
    except ProblemError:
        return  # reported with its own code when the integration starts
    for index, (choc, d) in enumerate(zip(problem.chocs, distances, strict=True), start=1):
        if choc.law != "CHOC":  # a device acts at any distance; a FLAMBAGE may start loaded
            continue
        path = f"{ctx.current_command} / CHOC[{index}]"
        quantity = ("DIST_1 + DIST_2" if choc.obstacle.startswith("BI_") else "JEU")
        state = "closed (zero gap)" if d == 0 else f"already closed (interpenetration {-d:.6g})"
        message = (f"CHOC[{index}] ({choc.name}): the gap is {state} at t = {problem.t0:g}: "
                   f"distance d = {d:.6g} with {quantity} and the initial position")
        if choc.fluid and d <= 0:
            ctx.error("E-DYNA-GAP-CLOSED", message + "; the fluid-film force cannot be "
                      "evaluated at d <= 0", hint=f"check {quantity}, ORIG_OBST and ETAT_INIT: "
                      "the film needs a positive gap at the start", path=path)
        if d <= 0:
            ctx.warn("W-DYNA-GAP-CLOSED", message + "; the dry contact acts from the first "
                     "step", hint="expected when the deck starts in contact on purpose (a "
                     "preload: the static penetration F/RIGI_NOR, say); if not, check "
                     f"{quantity}, ORIG_OBST and ETAT_INIT", path=path)


def archive_bytes(problem: TransientProblem, chosen: np.ndarray | None) -> int:
    """Projected size of the archive's data: rows × bytes per row of every column."""
    rows = len(chosen) if chosen is not None else problem.n_archives
    per_row = sum(int(np.prod(shape, dtype=np.int64)) * np.dtype(dtype).itemsize
                  for shape, dtype in _columns(problem.n_modes, len(problem.chocs)).values())
    return int(rows) * per_row


def _check_output_size(problem: TransientProblem, chosen: np.ndarray | None,
                       ctx: RunContext) -> None:
    """Refuse, before it starts, a transient whose archive would not fit: over the
    ``--max-output`` cap, or over the free space of the results file's disk."""
    projected = archive_bytes(problem, chosen)
    cap = ctx.options.max_output
    free = None
    with contextlib.suppress(OSError):
        free = shutil.disk_usage(ctx.store.path.parent).free
    rows = len(chosen) if chosen is not None else problem.n_archives
    what = (f"the archive of this transient would take {_bytes(projected)} ({rows} "
            f"instants of {_bytes(projected // max(rows, 1))})")
    path = f"{ctx.current_command} / ARCHIVAGE"
    hint = ("archive fewer instants (ARCHIVAGE=_F(PAS_ARCH=...)), shorten the run, or raise "
            "the cap with --max-output SIZE")
    if cap is not None and projected > cap:
        ctx.error("E-DYNA-OUTPUT-SIZE", f"{what}: more than the output cap of {_bytes(cap)}",
                  hint=hint, path=path)
    if free is not None and projected > free:
        ctx.error("E-DYNA-OUTPUT-SIZE", f"{what}: more than the {_bytes(free)} free on the "
                  "disk of the results file", hint=hint.replace(", or raise the cap with "
                                                               "--max-output SIZE", ""),
                  path=path)


def _bytes(count: int) -> str:
    for unit, size in (("TB", 10**12), ("GB", 10**9), ("MB", 10**6), ("kB", 10**3)):
        if count >= size:
            return f"{count / size:.3g} {unit}"
    return f"{count} bytes"


# ----------------------------------------------------------------------------- integration


def _columns(n: int, nc: int) -> dict[str, tuple[tuple[int, ...], Any]]:
    columns: dict[str, tuple[tuple[int, ...], Any]] = {
        "INST": ((), np.float64), "ORDRE": ((), np.int64),
        "PAS": ((), np.float64),
        "DEPL": ((n,), np.float64), "VITE": ((n,), np.float64), "ACCE": ((n,), np.float64),
    }
    for name in CHOC_COLUMNS if nc else ():  # HDF5 refuses zero-size chunk dimensions
        width = CHOC_COLUMN_WIDTH.get(name)
        columns[f"choc/{name}"] = ((nc, width) if width else (nc,), np.float64)
    return columns


# Stored per-choc column → (first archive slot, number of slots), layout.O_*.
_CHOC_OUTPUTS = {
    "FORCE_NORMALE": (layout.O_FORCE_NORMAL, 1), "DISTANCE": (layout.O_DISTANCE, 1),
    "VITESSE_NORMALE": (layout.O_VELOCITY_NORMAL, 1), "FORCE_LOCALE": (layout.O_FORCE_LOCAL, 3),
    "FORCE_TANGENTIELLE": (layout.O_FORCE_TANG, 2),
    "VITESSE_TANGENTIELLE": (layout.O_VELOCITY_TANG, 2),
    "POSITION_1": (layout.O_POSITION_1, 3), "POSITION_2": (layout.O_POSITION_2, 3),
    "ADHERENCE": (layout.O_STICK, 1), "CONTACT": (layout.O_CONTACT, 1),
    "DEFPLA": (layout.O_CRUSH, 1),
}


def _chunk_columns(chunk: ArchiveChunk, dt: float) -> dict[str, np.ndarray]:
    steps = getattr(chunk, "dt", None)
    columns = {"INST": chunk.t, "ORDRE": chunk.order,
               "PAS": steps if steps is not None else np.full(chunk.rows, dt),
               "DEPL": chunk.q, "VITE": chunk.v, "ACCE": chunk.a}
    if chunk.choc.shape[1]:
        for name, (start, width) in _CHOC_OUTPUTS.items():
            block = chunk.choc[:, :, start:start + width]
            columns[f"choc/{name}"] = block if name in CHOC_COLUMN_WIDTH else block[:, :, 0]
    return columns


def _integrate(problem: TransientProblem, result: GeneralizedTransient, ctx: RunContext,
               chosen: np.ndarray | None = None,
               settings: SchemeSettings | None = None,
               kept: dict[str, np.ndarray] | None = None) -> None:
    """Run the kernel, streaming each chunk to the store.

    ``chosen``: the only steps to keep (ARCHIVAGE by instants; the kernel then archives
    every step and the rows are filtered here, chunk by chunk). ``kept``: the records of
    the result this run continues (``transient_reuse.py``), written first; the run's
    first record (their last one again) is then left out and its order numbers follow.
    """
    name = ctx.call.target or "TRAN_GENE"
    n, nc = problem.n_modes, len(problem.chocs)
    progress = ctx.on_progress
    writer = ctx.store.open_stream(name, result.type_name, result.to_store().attrs,
                                   _columns(n, nc), command=ctx.current_command,
                                   span=ctx.current_span,
                                   expected_rows=(problem.n_archives if chosen is None
                                                  else len(chosen))
                                   + (0 if kept is None else len(kept["INST"]) - 1))
    started = time.perf_counter()
    offset = 0
    if kept is not None:
        writer.append(kept)
        offset = int(kept["ORDRE"][-1])

    def on_chunk(chunk: ArchiveChunk) -> bool:
        columns = _chunk_columns(chunk, problem.dt)
        if chosen is not None:
            keep = np.isin(chunk.order, chosen)
            columns = {key: value[keep] for key, value in columns.items()}
        if kept is not None:
            if chunk.first_row == 0:
                columns = {key: value[1:] for key, value in columns.items()}
            columns["ORDRE"] = columns["ORDRE"] + offset
        writer.append(columns)
        if progress is not None:
            reached = float(chunk.t[-1]) if chunk.rows else problem.t0
            progress(chunk.steps_done, chunk.n_steps, reached, time.perf_counter() - started)
        return not ctx.should_stop()  # a signal or the time limit: every row so far written

    complete = False
    try:
        interpreted = ctx.options.interpreted or None
        summary = integrate(problem, on_chunk, settings, chunk_rows=chunk_rows(n, nc),
                            steps_per_call=STEPS_PER_CALL,
                            evaluations_per_call=EVALUATIONS_PER_CALL, interpreted=interpreted)
        if settings is None:  # EULER
            counts = {"steps": summary.steps_done, "rejected_steps": 0}
            if not problem.has_fluid:  # one evaluation per step (fixed point: not counted)
                counts["acceleration_evaluations"] = summary.steps_done + 1
        else:
            counts = {"steps": summary.steps_done, "rejected_steps": summary.rejected,
                      "acceleration_evaluations": summary.evaluations}
            if summary.forced:
                steps = "1 step was" if summary.forced == 1 else f"{summary.forced} steps were"
                ctx.warn("W-DYNA-NMAX-ITER-PAS", f"{steps} accepted after NMAX_ITER_PAS = "
                         f"{settings.max_reductions} step reductions without meeting the "
                         "apparent-frequency criterion, as the reference code accepts them",
                         hint="expected once at a start from rest under a load rising from 0 "
                         "(no displacement yet: the apparent frequency is huge); more often: "
                         "raise NMAX_ITER_PAS or lower PAS",
                         path=f"{ctx.current_command} / INCREMENT")
            result.n_steps = summary.steps_done
        complete = summary.completed
        writer.attrs({**counts, "n_steps": counts["steps"]})
        ctx.stop_if_interrupted()
        evaluations = counts.get("acceleration_evaluations")
        ctx.info(f"{result.scheme}: {counts['steps']} steps ({counts['rejected_steps']} "
                 "rejected), " + (f"{evaluations} acceleration evaluations, "
                                  if evaluations is not None else "")
                 + f"{summary.rows} archived instants in {summary.seconds:.3f} s "
                 f"({'compiled' if summary.compiled else 'interpreted'} time loop)",
                 code="I-DYNA-STEPS")
    except TransientError as failure:
        message = seismic.out_of_range_message(failure, len(problem.excitations),
                                               result.support_motion)
        ctx.error(FAILURE_CODES.get(type(failure).__name__, "E-DYNA-FAILURE"), message,
                  hint="the instants archived before this one are saved in the results file")
    finally:
        writer.close(complete=complete)
        result.reader = ctx.store.get(name)
        result.streamed = True
