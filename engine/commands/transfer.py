"""PROJ_CHAMP by collocation (longtail_commands.md §10).

Each target node (VIS_A_VIS TOUT_2 / GROUP_NO_2 / NOEUD_2 / the nodes of GROUP_MA_2,
MAILLE_2; default every node of the target mesh) takes its values from the source cell
(TOUT_1 / GROUP_MA_1 / MAILLE_1; default every cell) it lies on: on a segment [A, B],
ξ = (P − A)·(B − A)/|B − A|² clipped to [0, 1] and u(P) = (1 − ξ) u(A) + ξ u(B),
component by component; a point cell gives its node's values. The nearest cell is
taken (the reference also projected nodes lying off the source, with an alarm):
farther than 1e-6 of the cell's length, W-PROJ-CHAMP-OUTSIDE; farther than
DISTANCE_MAX, the node gets no value (0). A source node lacking a component gives 0.
Other cells (2D, 3D) are refused: their interpolation was not specified.

The projected fields are numbered by NUME_DDL (or CHAM_NO_REFE's numbering, or that of
MODELE_2's model); a result keeps its instants and order numbers.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import NodalField, PhysicalTransient
from ressort.commands import implements
from ressort.commands.assembly import numbering as model_numbering
from ressort.commands.context import RunContext
from ressort.commands.postpro import select_rows
from ressort.commands.selection import (
    as_names,
    cell_groups,
    cells_named,
    keyword_path,
    node_groups,
    nodes_named,
)
from ressort.store.views import read_back

CMD = "PROJ_CHAMP"
_ON_CELL = 1.0e-6


@implements("PROJ_CHAMP")
def proj_champ(args: dict[str, Any], ctx: RunContext) -> PhysicalTransient | NodalField:
    source = read_back(args.get("RESULTAT", args.get("CHAM_GD")), ctx.store)
    source_mesh = (args["MODELE_1"].mesh if args.get("MODELE_1") is not None
                   else args.get("MAILLAGE_1") or source.numbering.model.mesh)
    if source_mesh is not source.numbering.model.mesh:
        ctx.error("E-PROJ-CHAMP", "the field to project does not lie on MAILLAGE_1 / "
                  "MODELE_1", path=f"{CMD} / MAILLAGE_1")
    target_mesh = (args["MODELE_2"].mesh if args.get("MODELE_2") is not None
                   else args["MAILLAGE_2"])
    numbering = _target_numbering(args, target_mesh, ctx)
    weights = collocation(source_mesh, target_mesh, args, ctx)
    rows_of = [[(source.numbering.index(a, c), w) for a, w in weights.get(node, ())]
               for node, c in numbering.dofs]
    matrix = np.zeros((len(numbering.dofs), len(source.numbering.dofs)))
    for row, pairs in enumerate(rows_of):
        for column, weight in pairs:
            if column is not None:
                matrix[row, column] += weight
    if isinstance(source, NodalField):
        return NodalField(numbering=numbering, values=matrix @ np.asarray(source.values),
                          quantity=source.quantity)
    names = as_names(args.get("NOM_CHAM")) or tuple(source.fields)
    for name in names:
        if name not in source.fields:
            ctx.error("E-PROJ-CHAMP", f"{source.name} holds no field {name}",
                      hint=f"its fields: {', '.join(source.fields)}", path=f"{CMD} / NOM_CHAM")
    instants = np.asarray(source.instants, dtype=np.float64)
    orders = np.asarray(source.order_numbers, dtype=np.int64)
    rows, _ = select_rows(instants, orders, args, ctx, CMD)
    return PhysicalTransient(
        numbering=numbering, instants=instants[rows],
        fields={name: np.asarray(source.field(name))[rows] @ matrix.T for name in names},
        orders=orders[rows])


def _target_numbering(args: dict[str, Any], mesh: Any, ctx: RunContext) -> Any:
    chosen = args.get("NUME_DDL")
    if chosen is None and args.get("CHAM_NO_REFE") is not None:
        chosen = args["CHAM_NO_REFE"].numbering
    if chosen is None:
        if args.get("MODELE_2") is None:
            ctx.error("E-PROJ-CHAMP", "give MODELE_2 or NUME_DDL: they number the projected "
                      "fields", path=CMD)
        chosen = model_numbering(args["MODELE_2"], [], ctx, CMD)
    if chosen.model.mesh is not mesh:
        ctx.error("E-PROJ-CHAMP", "NUME_DDL is not a numbering of the target mesh",
                  path=f"{CMD} / NUME_DDL")
    return chosen


def collocation(source: Any, target: Any, args: dict[str, Any], ctx: RunContext
                ) -> dict[int, list[tuple[int, float]]]:
    """Per target node: (source node, weight) pairs of the cell it lies on."""
    occurrences = args.get("VIS_A_VIS") or [{"TOUT_1": "OUI", "TOUT_2": "OUI"}]
    limit = args.get("DISTANCE_MAX")
    coords_1 = np.asarray(source.coords, dtype=np.float64)
    coords_2 = np.asarray(target.coords, dtype=np.float64)
    weights: dict[int, list[tuple[int, float]]] = {}
    for index, occurrence in enumerate(occurrences):
        path = keyword_path(CMD, "VIS_A_VIS", index)
        cells = _source_cells(source, occurrence, ctx, path)
        for cell in cells:
            if source.cell_types[cell] not in ("SEG2", "POI1"):
                ctx.error("E-NOT-SUPPORTED", f"cell {source.cell_names[cell]} is a "
                          f"{source.cell_types[cell]}: Ressort projects from segments (SEG2) "
                          "and points (POI1) only", path=path,
                          hint="restrict the source cells with GROUP_MA_1 / MAILLE_1")
        if not cells:
            ctx.error("E-PROJ-CHAMP", "no source cell to project from", path=path)
        far: list[str] = []
        for node in _target_nodes(target, occurrence, ctx, path):
            distance, size, pairs = min(
                (_on_cell(source, cell, coords_1, coords_2[node]) for cell in cells),
                key=lambda found: found[0])
            if limit is not None and distance > float(limit):
                weights.pop(node, None)
                continue
            if distance > _ON_CELL * max(size, 1.0e-300):
                far.append(target.node_names[node])
            weights[node] = pairs
        if far:
            shown = ", ".join(far[:5]) + (f" and {len(far) - 5} more" if len(far) > 5 else "")
            ctx.warn("W-PROJ-CHAMP-OUTSIDE", f"target node(s) {shown} lie on no source cell: "
                     "they take the values of the nearest one", path=path)
    return weights


def _on_cell(mesh: Any, cell: int, coords: np.ndarray, point: np.ndarray
             ) -> tuple[float, float, list[tuple[int, float]]]:
    """(distance of ``point`` to the cell, the cell's length, collocation weights)."""
    nodes = mesh.cell_nodes[cell]
    if len(nodes) == 1:
        return float(np.linalg.norm(point - coords[nodes[0]])), 0.0, [(nodes[0], 1.0)]
    a, b = coords[nodes[0]], coords[nodes[1]]
    edge = b - a
    length2 = float(edge @ edge)
    xi = 0.0 if length2 == 0.0 else float(np.clip((point - a) @ edge / length2, 0.0, 1.0))
    distance = float(np.linalg.norm(point - (a + xi * edge)))
    return distance, length2 ** 0.5, [(nodes[0], 1.0 - xi), (nodes[1], xi)]


def _source_cells(mesh: Any, occurrence: dict[str, Any], ctx: RunContext,
                  path: str) -> list[int]:
    if occurrence.get("TOUT_1") == "OUI":
        return list(range(len(mesh.cell_names)))
    chosen = cells_named(mesh, as_names(occurrence.get("MAILLE_1")), ctx, f"{path} / MAILLE_1")
    chosen += cell_groups(mesh, as_names(occurrence.get("GROUP_MA_1")), ctx,
                          f"{path} / GROUP_MA_1")
    return sorted(set(chosen))


def _target_nodes(mesh: Any, occurrence: dict[str, Any], ctx: RunContext,
                  path: str) -> list[int]:
    if occurrence.get("TOUT_2") == "OUI":
        return list(range(len(mesh.node_names)))
    chosen = nodes_named(mesh, as_names(occurrence.get("NOEUD_2")), ctx, f"{path} / NOEUD_2")
    chosen += node_groups(mesh, as_names(occurrence.get("GROUP_NO_2")), ctx,
                          f"{path} / GROUP_NO_2")
    cells = cells_named(mesh, as_names(occurrence.get("MAILLE_2")), ctx, f"{path} / MAILLE_2")
    cells += cell_groups(mesh, as_names(occurrence.get("GROUP_MA_2")), ctx,
                         f"{path} / GROUP_MA_2")
    for cell in cells:
        chosen.extend(mesh.cell_nodes[cell])
    return sorted(set(chosen))
