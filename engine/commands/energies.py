"""POST_ELEM ENER_CIN / ENER_POT of a transient (longtail_commands.md §14).

Per element e and selected order: E_cin,e = ½ v_eᵀ M_e v_e with v the VITE field (DEPL
when the result holds no VITE), E_pot,e = ½ u_eᵀ K_e u_e with u the DEPL field; M_e, K_e
are the element matrices MASS_MECA (MASS_MECA_DIAG on request) and RIGI_MECA that
CALC_MATR_ELEM builds, so Σ_e gives ½ vᵀ M v and ½ uᵀ K u of the assembled matrices.

The table has NUME_ORDRE, INST, LIEU, ENTITE, TOTALE, POUR_CENT: one row per order and
per item of each occurrence (TOUT, then each GROUP_MA, then each MAILLE). LIEU is the
mesh's name for TOUT (trap T9), the group's or the cell's name otherwise; POUR_CENT is
100·TOTALE over the whole model's energy at that order (0 when that is 0). An unknown
or empty group gives a warning and no row, as in the reference. A node-assigned point
element counts in TOUT only (it has no cell).

The fields must cover the whole model: a result restored on part of the mesh has no
energy (E-POST-ELEM-PART).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import PhysicalTransient, Table
from ressort.commands import implements
from ressort.commands.assembly import elementary_matrices
from ressort.commands.context import RunContext
from ressort.commands.postpro import select_rows
from ressort.commands.selection import as_names, cells_named, keyword_path
from ressort.store.views import read_back

CMD = "POST_ELEM"
COLUMNS = {"NUME_ORDRE": "I", "INST": "R", "LIEU": "K24", "ENTITE": "K8", "TOTALE": "R",
           "POUR_CENT": "R"}


@implements("POST_ELEM")
def post_elem(args: dict[str, Any], ctx: RunContext) -> Table:
    source = args.get("RESULTAT")
    if source is None:
        ctx.error("E-NOT-SUPPORTED", "POST_ELEM computes the energies of a RESULTAT here",
                  path=CMD)
    result: PhysicalTransient = read_back(source, ctx.store)
    model = args["MODELE"]
    if result.numbering.part_of is not None:
        ctx.error("E-POST-ELEM-PART", f"{result.name} holds fields on part of the mesh only: "
                  "its energies cannot be computed", path=f"{CMD} / RESULTAT",
                  hint="restore the whole mesh with REST_GENE_PHYS (no NOEUD, GROUP_NO...)")
    if result.numbering.model.mesh is not model.mesh:
        ctx.error("E-MODEL-MISMATCH", f"{result.name} is not on the mesh of MODELE",
                  path=f"{CMD} / MODELE")
    instants = np.asarray(result.instants, dtype=np.float64)
    orders = np.asarray(result.order_numbers, dtype=np.int64)
    rows, _ = select_rows(instants, orders, args, ctx, CMD)
    table = Table(columns=list(COLUMNS), types=dict(COLUMNS), rows=[], title=CMD)
    for keyword, option, field_names in (("ENER_CIN", None, ("VITE", "DEPL")),
                                         ("ENER_POT", "RIGI_MECA", ("DEPL",))):
        for index, occurrence in enumerate(args.get(keyword, [])):
            path = keyword_path(CMD, keyword, index)
            name = next((f for f in field_names if f in result.fields), None)
            if name is None:
                ctx.error("E-POST-ELEM-FIELD", f"{result.name} holds no {field_names[0]} "
                          "field", path=f"{CMD} / RESULTAT",
                          hint="REST_GENE_PHYS(NOM_CHAM=...) chooses the fields restored")
            values = np.asarray(result.field(name), dtype=np.float64)[rows]
            energies = element_energies(
                model, args, option or occurrence.get("OPTION", "MASS_MECA"), values,
                result, ctx)
            _rows(table, occurrence, model, energies, orders[rows], instants[rows], ctx, path)
    return table


def element_energies(model: Any, args: dict[str, Any], option: str, values: np.ndarray,
                     result: PhysicalTransient, ctx: RunContext) -> np.ndarray:
    """(n_elements, n_orders): ½ xᵀ A_e x of each element at each order."""
    elementary = elementary_matrices(option, model, args.get("CARA_ELEM"), [], ctx, CMD,
                                     args.get("CHAM_MATER"))
    numbering = result.numbering
    out = np.zeros((len(elementary.element_matrices), values.shape[0]))
    for element, (dofs, matrix) in enumerate(zip(elementary.element_dofs,
                                                 elementary.element_matrices, strict=True)):
        columns = [numbering.index(node, component) for node, component in dofs]
        if any(c is None for c in columns):
            ctx.error("E-MODEL-MISMATCH", f"{result.name} lacks dofs of the model's "
                      "elements", path=f"{CMD} / MODELE")
        local = values[:, columns]
        out[element] = 0.5 * np.einsum("ti,ij,tj->t", local, matrix, local)
    return out


def _rows(table: Table, occurrence: dict[str, Any], model: Any, energies: np.ndarray,
          orders: np.ndarray, instants: np.ndarray, ctx: RunContext, path: str) -> None:
    mesh = model.mesh
    total = energies.sum(axis=0)
    cell_of = np.asarray([cell for cell, _ in model.elements], dtype=np.int64)
    items: list[tuple[str, str, np.ndarray]] = []
    if occurrence.get("TOUT") == "OUI":
        items.append((mesh.name or "MAILLAGE", "TOUT", total))
    for group in as_names(occurrence.get("GROUP_MA")):
        cells = mesh.groups_ma.get(group)
        if not cells:
            ctx.warn("W-POST-ELEM-GROUP", f"cell group '{group}' "
                     f"{'is empty' if cells is not None else 'does not exist'}: no row",
                     path=f"{path} / GROUP_MA")
            continue
        chosen = np.isin(cell_of, np.asarray(cells, dtype=np.int64))
        items.append((group, "GROUP_MA", energies[chosen].sum(axis=0)))
    for cell, name in zip(cells_named(mesh, as_names(occurrence.get("MAILLE")), ctx,
                                      f"{path} / MAILLE"),
                          as_names(occurrence.get("MAILLE")), strict=True):
        items.append((name, "MAILLE", energies[cell_of == cell].sum(axis=0)))
    for k, (order, instant) in enumerate(zip(orders.tolist(), instants.tolist(),
                                             strict=True)):
        for place, entity, values in items:
            share = 100.0 * values[k] / total[k] if total[k] != 0.0 else 0.0
            table.rows.append({"NUME_ORDRE": int(order), "INST": float(instant),
                               "LIEU": place, "ENTITE": entity, "TOTALE": float(values[k]),
                               "POUR_CENT": float(share)})
