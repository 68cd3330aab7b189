"""Seismic excitation: CALC_CHAR_SEISME, and the support motion of a modal transient
(EXCIT with MULT_APPUI='OUI') — seismic_phys_harm.md §1, docs/seismic.md.

The reference integrates the motion *relative* to the supports: the load of a
multi-support excitation is the user's VECT_ASSE_GENE × ACCE(t) (nothing here changes
it). The support motion itself — P_i = Σ_c Δ_c Ψ_{N,c} over the excitation's support
nodes N, times DEPL_i / VITE_i / ACCE_i — is added back where the absolute motion is
wanted: at the choc nodes during the integration (the obstacles are fixed in the
absolute frame, §1.6) and in REST_GENE_PHYS / RECU_FONCTION with MULT_APPUI='OUI'
(§1.7, §1.8). Modal damping acts on the relative velocity (correction C1).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ressort.base.concepts import (
    COMPONENTS,
    AssembledMatrix,
    DofNumbering,
    ModalBasis,
    NodalField,
)
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import as_names, node_groups, nodes_named
from ressort.numerics.problem import Choc

# the components of DIRECTION's entries 1…6
DIRECTION_COMPONENTS = ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")
# which direction entries count: CALC_CHAR_SEISME keeps |Δ_c| > ε_m, the transient's
# support vectors |Δ_c| > 1e-4 (the reference's two routines differ: trap, §5)
LOAD_TOLERANCE = 2.220446049250313e-16
MOTION_TOLERANCE = 1.0e-4


def unit_direction(values: Any, ctx: RunContext, path: str) -> np.ndarray:
    """DIRECTION as a unit vector of 3 or 6 entries (E-SEISME-DIRECTION otherwise)."""
    direction = np.atleast_1d(np.asarray(values, dtype=np.float64))
    if direction.size not in (3, 6):
        ctx.error("E-SEISME-DIRECTION", f"DIRECTION has {direction.size} values: it takes 3 "
                  "(DX, DY, DZ) or 6 (and DRX, DRY, DRZ)", path=path,
                  hint="give DIRECTION=(1., 0., 0.) for a motion along X")
    size = float(np.linalg.norm(direction))
    if not np.isfinite(size) or size == 0.0:
        ctx.error("E-SEISME-DIRECTION", "DIRECTION is the zero vector: the ground motion has "
                  "no direction", path=path, hint="give at least one non-zero component")
    return direction / size


def support_nodes(occurrence: dict[str, Any], numbering: DofNumbering, ctx: RunContext,
                  path: str) -> list[int]:
    """The support nodes of NOEUD or GROUP_NO (groups expanded in their order)."""
    mesh = numbering.model.mesh
    if occurrence.get("GROUP_NO") is not None:
        return node_groups(mesh, as_names(occurrence["GROUP_NO"]), ctx, f"{path} / GROUP_NO")
    if occurrence.get("NOEUD") is not None:
        return nodes_named(mesh, as_names(occurrence["NOEUD"]), ctx, f"{path} / NOEUD")
    ctx.error("E-SEISME-SUPPORT", "the support nodes are missing: give NOEUD or GROUP_NO",
              path=path)


def static_mode(modes: ModalBasis, node: int, component: str, ctx: RunContext,
                path: str) -> np.ndarray:
    """Ψ_{N,c}: the MODE_STAT mode of a unit imposed displacement of ``component`` at
    ``node``, found by its dof (the reference looks modes up by NOEUD_CMP, not rank)."""
    numbering = modes.numbering
    names = numbering.model.mesh.node_names
    equations = modes.extra.get("NUME_DDL")
    if equations is None:
        ctx.error("E-SEISME-MODE-STAT", f"{modes.name or 'MODE_STAT'} holds no static modes: "
                  "give the result of MODE_STATIQUE with MODE_STAT", path=path)
    dof = numbering.index(node, component)
    if dof is not None and numbering.blocked[dof]:
        hits = np.flatnonzero(np.asarray(equations, dtype=np.int64) == dof + 1)
        if hits.size:
            return np.asarray(modes.shapes[:, int(hits[0])], dtype=np.float64)
    ctx.error("E-SEISME-MODE-STAT", f"no static mode of an imposed displacement "
              f"(DEPL_IMPO) of {names[node]} {component} in {modes.name or 'MODE_STAT'}",
              path=path, hint=f"block {component} at {names[node]} (DDL_IMPO) and select it "
              "in MODE_STATIQUE / MODE_STAT")


def support_vector(modes: ModalBasis, nodes: list[int], direction: np.ndarray,
                   tolerance: float, ctx: RunContext, path: str) -> np.ndarray:
    """P = Σ_{c : |Δ_c| > tolerance} Σ_N Δ_c Ψ_{N,c}, on the static modes' numbering."""
    total = np.zeros(modes.shapes.shape[0])
    for c, value in enumerate(direction):
        if abs(value) > tolerance:
            for node in nodes:
                total += value * static_mode(modes, node, DIRECTION_COMPONENTS[c], ctx, path)
    return total


def on_numbering(values: np.ndarray, source: DofNumbering, target: DofNumbering
                 ) -> np.ndarray:
    """A vector of ``source`` dofs on the dofs of ``target`` (0 where it has none)."""
    if source is target or source.dofs == target.dofs:
        return values
    out = np.zeros(len(target.dofs))
    for i, dof in enumerate(target.dofs):
        j = source.index(*dof)
        if j is not None:
            out[i] = values[j]
    return out


@implements("CALC_CHAR_SEISME")
def calc_char_seisme(args: dict[str, Any], ctx: RunContext) -> NodalField:
    """F = −M Δ_vec (MONO_APPUI) or F = −M Σ_N Ψ Δ with blocked dofs zeroed (MODE_STAT)."""
    command = ctx.current_command
    mass: AssembledMatrix = args["MATR_MASS"]
    numbering = mass.numbering
    direction = unit_direction(args["DIRECTION"], ctx, f"{command} / DIRECTION")
    if args.get("MONO_APPUI") == "OUI":
        components = np.array([c for _, c in numbering.dofs])
        drive = np.zeros(len(numbering.dofs))
        for c, value in enumerate(direction):
            drive[components == DIRECTION_COMPONENTS[c]] -= value
        return NodalField(numbering=numbering, values=mass.sparse @ drive)
    modes: ModalBasis = args["MODE_STAT"]
    path = f"{command} / MODE_STAT"
    nodes = support_nodes(args, modes.numbering, ctx, command)
    shape = on_numbering(support_vector(modes, nodes, direction, LOAD_TOLERANCE, ctx, path),
                         modes.numbering, numbering)
    force = -(mass.sparse @ shape)
    force[np.asarray(numbering.blocked, dtype=bool)] = 0.0
    return NodalField(numbering=numbering, values=force)


# ----------------------------------------------------------------------------- transients


@dataclass
class SupportMotion:
    """One EXCIT occurrence with MULT_APPUI='OUI' (or CORR_STAT='OUI'): its vector P (on
    the static modes' numbering) and its DEPL / VITE / ACCE functions of time (for
    CORR_STAT: FONC_MULT, D_FONC_DT, D_FONC_DT2)."""

    occurrence: int  # 0-based EXCIT index
    vector: np.ndarray
    numbering: DofNumbering
    depl: Any
    vite: Any
    acce: Any

    def function(self, field: str) -> Any:
        """The function that multiplies P in the restored field DEPL, VITE or ACCE."""
        return {"DEPL": self.depl, "VITE": self.vite, "ACCE": self.acce,
                "ACCE_ABSOLU": self.acce}[field]

    def at(self, numbering: DofNumbering) -> np.ndarray:
        return on_numbering(self.vector, self.numbering, numbering)


def support_motions(args: dict[str, Any], basis: ModalBasis, ctx: RunContext
                    ) -> list[SupportMotion]:
    """The MULT_APPUI occurrences of EXCIT (their load stays VECT_ASSE_GENE × ACCE)."""
    command = ctx.current_command
    motions: list[SupportMotion] = []
    for i, occurrence in enumerate(args.get("EXCIT", [])):
        if occurrence.get("CORR_STAT") == "OUI":
            motions.append(static_correction(args, i, occurrence, basis, ctx))
            continue
        if occurrence.get("MULT_APPUI") != "OUI":
            continue
        path = f"{command} / EXCIT[{i + 1}]"
        modes = args.get("MODE_STAT")
        if modes is None:
            ctx.error("E-SEISME-MODE-STAT", "MULT_APPUI='OUI' needs the static modes of the "
                      "supports: give MODE_STAT", path=f"{path} / MULT_APPUI",
                      hint="MODE_STAT=MODE_STATIQUE(MATR_RIGI=..., MODE_STAT=_F(...))")
        if "DIRECTION" not in occurrence:
            ctx.error("E-SEISME-DIRECTION", "MULT_APPUI='OUI' needs DIRECTION", path=path)
        direction = unit_direction(occurrence["DIRECTION"], ctx, f"{path} / DIRECTION")
        nodes = support_nodes(occurrence, modes.numbering, ctx, path)
        vector = support_vector(modes, nodes, direction, MOTION_TOLERANCE, ctx, path)
        motions.append(SupportMotion(occurrence=i, vector=vector, numbering=modes.numbering,
                                     depl=occurrence.get("DEPL"), vite=occurrence.get("VITE"),
                                     acce=occurrence.get("ACCE")))
    return motions


def static_correction(args: dict[str, Any], index: int, occurrence: dict[str, Any],
                      basis: ModalBasis, ctx: RunContext) -> SupportMotion:
    """CORR_STAT='OUI' (§1.5): P = U − Σ_m (v(m)/k_m) φ_m, the static response U (order
    number = the occurrence's rank in MODE_CORR) minus its modal part: the residual
    static correction, with FONC_MULT, D_FONC_DT, D_FONC_DT2 as its functions."""
    path = f"{ctx.current_command} / EXCIT[{index + 1}]"
    correction = args.get("MODE_CORR")
    if correction is None:
        ctx.error("E-SEISME-MODE-CORR", "CORR_STAT='OUI' needs the static responses: give "
                  "MODE_CORR", path=f"{path} / CORR_STAT",
                  hint="MODE_CORR=the static response to each EXCIT's load, in EXCIT order")
    if index >= correction.n_modes:
        ctx.error("E-SEISME-MODE-CORR", f"MODE_CORR has {correction.n_modes} field(s): EXCIT "
                  f"occurrence {index + 1} reads its order number {index + 1}",
                  path=f"{path} / CORR_STAT",
                  hint="MODE_CORR holds one static response per EXCIT occurrence, in order")
    if "FONC_MULT" not in occurrence or "VECT_ASSE_GENE" not in occurrence:
        ctx.error("E-SEISME-MODE-CORR", "CORR_STAT='OUI' needs VECT_ASSE_GENE and FONC_MULT "
                  "(the load whose static correction is added)", path=path)
    static = on_numbering(np.asarray(correction.shapes[:, index], dtype=np.float64),
                          correction.numbering, basis.numbering)
    loads = np.asarray(occurrence["VECT_ASSE_GENE"].values, dtype=np.float64)
    stiffness = np.asarray(args["MATR_RIGI"].values, dtype=np.float64)
    k = np.diag(stiffness) if stiffness.ndim == 2 else stiffness
    vector = static - basis.shapes @ (loads / k)
    return SupportMotion(occurrence=index, vector=vector, numbering=basis.numbering,
                         depl=occurrence["FONC_MULT"], vite=occurrence["D_FONC_DT"],
                         acce=occurrence["D_FONC_DT2"])


def drive_functions(motions: list[SupportMotion], chocs: list[Choc]
                    ) -> list[tuple[int, tuple[tuple[str, Any], ...]]]:
    """The support motion at the choc nodes: sets each choc's ``drive1`` / ``drive2``
    (DX, DY, DZ of every P_i at its nodes) and returns, per drive, its EXCIT index and
    its (keyword, function) DEPL, VITE, ACCE — which the transient turns into the
    multipliers of its load evaluation, so that the chocs see the absolute motion
    (§1.6). Nothing without chocs: the integration itself does not need the motion."""
    if not motions or not chocs:
        return []
    for choc in chocs:
        for k, node in enumerate(choc.nodes):
            if node is None:
                continue
            values = np.zeros((3, len(motions)))
            for d, motion in enumerate(motions):
                for c, component in enumerate(COMPONENTS[:3]):
                    dof = motion.numbering.index(node, component)
                    if dof is not None:
                        values[c, d] = motion.vector[dof]
            if k == 0:
                choc.drive1 = values
            else:
                choc.drive2 = values
    return [(m.occurrence, (("DEPL", m.depl), ("VITE", m.vite), ("ACCE", m.acce)))
            for m in motions]


def out_of_range_message(failure: Exception, n_excitations: int,
                         motions: list[SupportMotion]) -> str:
    """The failure's message, naming the support-motion function when the function
    evaluated out of its range is one of the drives (packed after the EXCIT loads)."""
    index = getattr(failure, "excitation", None)
    if index is None or index < n_excitations or not motions:
        return str(failure)
    drive, kind = divmod(index - n_excitations, 3)
    if drive >= len(motions):
        return str(failure)
    keyword = ("DEPL", "VITE", "ACCE")[kind]
    return (f"the support motion function {keyword} of EXCIT[{motions[drive].occurrence + 1}] "
            f"is evaluated at t = {failure.t:.12g}, outside its definition range "
            "(prolongation EXCLU)")


def drive_values(motions: list[SupportMotion], field: str, instants: np.ndarray,
                 ctx: RunContext) -> list[tuple[SupportMotion, np.ndarray]]:
    """Each motion with its function of ``field`` (DEPL, VITE, ACCE) at ``instants``."""
    from ressort.commands.functions import tabulate

    return [(m, np.asarray(tabulate(m.function(field), np.asarray(instants, dtype=float),
                                    ctx), dtype=np.float64)) for m in motions]


# ----------------------------------------------------------------------------- restitution


def support_part(result: Any, field: str, instants: np.ndarray, numbering: DofNumbering,
                 ctx: RunContext) -> np.ndarray:
    """Σ_i P_i · F_i(t) on ``numbering`` (F = DEPL, VITE or ACCE of each MULT_APPUI
    occurrence), (instants, dofs): what MULT_APPUI='OUI' adds to the relative motion."""
    motions = getattr(result, "support_motion", [])
    total = np.zeros((len(instants), len(numbering.dofs)))
    if not motions:
        ctx.warn("W-SEISME-MONO", f"{result.name} has no MULT_APPUI / CORR_STAT "
                 "excitation: the motion is restored without it (a mono-support load)",
                 path=ctx.current_command)
        return total
    whole = numbering.part_of or numbering
    for motion, values in drive_values(motions, field, instants, ctx):
        vector = motion.at(whole)
        if numbering.part_of is not None:
            vector = on_numbering(vector, whole, numbering)
        total += np.outer(values, vector)
    return total


def ground_part(args: dict[str, Any], instants: np.ndarray, numbering: DofNumbering,
                ctx: RunContext) -> np.ndarray:
    """a_mono(t) · Δ on every DX, DY, DZ dof (blocked ones too): what ACCE_ABSOLU adds."""
    from ressort.commands.functions import tabulate

    path = f"{ctx.current_command} / DIRECTION"
    direction = unit_direction(args.get("DIRECTION", ()), ctx, path)
    if direction.size != 3:
        ctx.error("E-SEISME-DIRECTION", "ACCE_MONO_APPUI takes a DIRECTION of 3 values",
                  path=path)
    unit = np.zeros(len(numbering.dofs))
    for i, (_, component) in enumerate(numbering.dofs):
        if component in DIRECTION_COMPONENTS[:3]:
            unit[i] = direction[DIRECTION_COMPONENTS.index(component)]
    ground = np.asarray(tabulate(args["ACCE_MONO_APPUI"], np.asarray(instants, dtype=float),
                                 ctx), dtype=np.float64)
    return np.outer(ground, unit)


def extracted_support_motion(args: dict[str, Any], result: Any, field: str, x: np.ndarray,
                             y: np.ndarray, node: int | None, ctx: RunContext
                             ) -> tuple[np.ndarray, str | None]:
    """RECU_FONCTION on a tran_gene at a node: + Σ_i P_i(dof) F_i(t) with MULT_APPUI, and
    + a_mono(t) with ACCE_MONO_APPUI — added as is, without any direction factor (the
    reference's quirk, §1.8: the user asks for the component along the excitation).
    ``node``: the mesh node extracted (None: a generalized coordinate). Returns the
    ordinates and the function's result name ('ACCE_ABS' with a ground acceleration,
    else None)."""
    from ressort.commands.functions import tabulate

    path = ctx.current_command
    label = None
    wants_motion = "OUI" in (args.get("MULT_APPUI"), args.get("CORR_STAT"))
    ground = args.get("ACCE_MONO_APPUI")
    if not wants_motion and ground is None:
        return y, label
    if field not in ("DEPL", "VITE", "ACCE") or "NOM_CMP" not in args or node is None:
        ctx.error("E-RECU-SUPPORT", "MULT_APPUI / ACCE_MONO_APPUI act on NOM_CHAM DEPL, VITE "
                  "or ACCE at a node (NOEUD or GROUP_NO with NOM_CMP)", path=path)
    if wants_motion:
        motions = getattr(result, "support_motion", [])
        if not motions:
            ctx.warn("W-SEISME-MONO", f"{result.name} has no MULT_APPUI / CORR_STAT "
                     "excitation: the motion is extracted without it (a mono-support load)",
                     path=path)
        component = str(args["NOM_CMP"])
        for motion, values in drive_values(motions, field, x, ctx):
            dof = motion.numbering.index(node, component)
            if dof is not None:
                y = y + motion.vector[dof] * values
    if ground is not None:
        if field != "ACCE":
            ctx.error("E-RECU-SUPPORT", "ACCE_MONO_APPUI goes with NOM_CHAM='ACCE' only",
                      path=f"{path} / ACCE_MONO_APPUI")
        y = y + np.asarray(tabulate(ground, x, ctx), dtype=np.float64)
        label = "ACCE_ABS"
    return y, label
