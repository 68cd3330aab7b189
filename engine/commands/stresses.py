"""CALC_CHAMP CONTRAINTE='SIPM_ELNO' on the beams of a dyna_trans (longtail_commands.md §13).

Per beam element (POU_D_E, POU_D_T) and order: the 12 local end forces
f = P (K_e u_e + M_e a_e), with K_e, M_e the element's global RIGI_MECA and MASS_MECA
(consistent) matrices, u the DEPL and a the ACCE fields of the order (the dynamic
correction of the reference for a dyna_trans; without ACCE a = 0, with a warning) and
P the element's local frame on each block of three dofs. Then, A the area and I_y,
I_z the inertias:

    node 1: σ_N = −f₁ / A,  node 2: σ_N = +f₇ / A
    circular section:     σ_M = R / I_y · √(M_y² + M_z²)
    rectangular section:  σ_M = |M_y| h_z / (2 I_y) + |M_z| h_y / (2 I_z)
    SIXXMIN = σ_N − σ_M,   SIXXMAX = σ_N + σ_M

with (M_y, M_z) = (f₅, f₆) at node 1 and (f₁₁, f₁₂) at node 2. Other sections have no
value (W-CALC-CHAMP-SECTION), as in the reference; elements other than beams are left
out. The result is a copy of RESULTAT (its fields, orders and instants) with the ELNO
field SIPM_ELNO: TEST_RESU reads it with MAILLE + NOEUD.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from ressort.base.concepts import ElnoField, PhysicalTransient
from ressort.commands import implements
from ressort.commands.assembly import elementary_matrices
from ressort.commands.context import RunContext
from ressort.commands.postpro import select_rows
from ressort.commands.selection import as_names
from ressort.commands.structure import BEAMS, section_of
from ressort.elements import frames
from ressort.store.views import read_back

CMD = "CALC_CHAMP"
COMPONENTS = ("SIXXMIN", "SIXXMAX")


@implements("CALC_CHAMP")
def calc_champ(args: dict[str, Any], ctx: RunContext) -> PhysicalTransient:
    result: PhysicalTransient = read_back(args["RESULTAT"], ctx.store)
    model = args.get("MODELE") or result.numbering.model
    if result.numbering.part_of is not None:
        ctx.error("E-CALC-CHAMP", f"{result.name} holds fields on part of the mesh only",
                  hint="restore the whole mesh with REST_GENE_PHYS", path=f"{CMD} / RESULTAT")
    cara = args.get("CARA_ELEM")
    if cara is None:
        ctx.error("E-CALC-CHAMP", "SIPM_ELNO needs CARA_ELEM (the beams' sections)",
                  path=CMD)
    if "DEPL" not in result.fields:
        ctx.error("E-CALC-CHAMP", f"{result.name} holds no DEPL field",
                  hint="restore it with REST_GENE_PHYS NOM_CHAM", path=f"{CMD} / RESULTAT")
    instants = np.asarray(result.instants, dtype=np.float64)
    orders = np.asarray(result.order_numbers, dtype=np.int64)
    rows, _ = select_rows(instants, orders, args, ctx, CMD)
    displacement = np.asarray(result.field("DEPL"), dtype=np.float64)[rows]
    if "ACCE" in result.fields:
        acceleration = np.asarray(result.field("ACCE"), dtype=np.float64)[rows]
    else:
        ctx.warn("W-CALC-CHAMP-ACCE", f"{result.name} holds no ACCE: the inertia term of "
                 "SIPM_ELNO is left out", path=f"{CMD} / RESULTAT")
        acceleration = np.zeros_like(displacement)
    elno: dict[str, ElnoField] = dict(result.elno)
    for option in as_names(args.get("CONTRAINTE")):
        elno[option] = beam_extreme_stresses(model, args, cara, result, displacement,
                                             acceleration, ctx)
    kept = {name: np.asarray(values)[rows] for name, values in result.fields.items()}
    return dataclasses.replace(result, instants=instants[rows], fields=kept,
                               orders=orders[rows], elno=elno)


def beam_extreme_stresses(model: Any, args: dict[str, Any], cara: Any,
                          result: PhysicalTransient, displacement: np.ndarray,
                          acceleration: np.ndarray, ctx: RunContext) -> ElnoField:
    """SIPM_ELNO (SIXXMIN, SIXXMAX at both nodes) of every beam with a known section."""
    materials = args.get("CHAM_MATER")
    stiffness = elementary_matrices("RIGI_MECA", model, cara, [], ctx, CMD, materials)
    mass = elementary_matrices("MASS_MECA", model, cara, [], ctx, CMD, materials)
    cells, values, skipped = [], [], []
    coords = model.mesh.coords
    for element, (cell, modelisation) in enumerate(model.elements):
        if modelisation not in BEAMS or cell < 0:
            continue
        item = cara.sections.get(element)
        if item is None or item.section not in ("CERCLE", "RECTANGLE"):
            skipped.append(model.mesh.cell_names[cell])
            continue
        dofs = stiffness.element_dofs[element]
        columns = [result.numbering.index(node, component) for node, component in dofs]
        if any(c is None for c in columns):
            ctx.error("E-MODEL-MISMATCH", f"{result.name} lacks dofs of the model's beams",
                      path=f"{CMD} / MODELE")
        first, second = model.mesh.cell_nodes[cell][:2]
        angles = cara.angles.get(element) or frames.axis_angles(coords[first], coords[second])
        frame = np.kron(np.eye(4), frames.rotation(*angles))
        forces = (displacement[:, columns] @ stiffness.element_matrices[element].T
                  + acceleration[:, columns] @ mass.element_matrices[element].T) @ frame.T
        section = section_of(modelisation, item)
        normal = np.stack([-forces[:, 0], forces[:, 6]], axis=1) / section.A
        bending = np.stack([_bending(item, section, forces[:, 4], forces[:, 5]),
                            _bending(item, section, forces[:, 10], forces[:, 11])], axis=1)
        values.append(np.stack([normal - bending, normal + bending], axis=-1))
        cells.append(cell)
    if skipped:
        ctx.warn("W-CALC-CHAMP-SECTION", f"SIPM_ELNO has no value on {', '.join(skipped[:5])}"
                 f"{' ...' if len(skipped) > 5 else ''}: only circular and rectangular beam "
                 "sections have one", path=f"{CMD} / CONTRAINTE")
    stacked = (np.stack(values, axis=1) if values
               else np.zeros((displacement.shape[0], 0, 2, 2)))
    return ElnoField(cells=np.asarray(cells, dtype=np.int64), components=COMPONENTS,
                     values=stacked)


def _bending(item: Any, section: Any, moment_y: np.ndarray, moment_z: np.ndarray
             ) -> np.ndarray:
    if item.section == "CERCLE":
        return float(item.values["R"]) / section.IY * np.hypot(moment_y, moment_z)
    hy = float(item.values.get("HY", item.values.get("H", 0.0)))
    hz = float(item.values.get("HZ", item.values.get("H", 0.0)))
    return (np.abs(moment_y) * hz / (2.0 * section.IY)
            + np.abs(moment_z) * hy / (2.0 * section.IZ))
