"""RECU_TABLE and POST_RELEVE_T(OPERATION='EXTRACTION') (longtail_commands.md §15–16).

RECU_TABLE(CO=result, NOM_PARA=(...)): columns NUME_ORDRE then each parameter, one row
per stored order in increasing order: a mode_meca's FREQ, OMEGA2, MASS_GENE,
RIGI_GENE, NUME_MODE and the participation factors it holds; a dyna_trans's INST. A
name longer than 16 characters or not a parameter of the result is an error.

POST_RELEVE_T EXTRACTION: for each ACTION occurrence in turn, one row per selected
order and per selected node (nodes in mesh order) with INTITULE, RESU, NOM_CHAM,
NUME_ORDRE, INST, NOEUD, COOR_X, COOR_Y, COOR_Z and one column per component (NOM_CMP,
or every component the field carries with TOUT_CMP) — empty where the node does not
carry it. A CHAM_GD gives CHAM_GD in place of RESU/NOM_CHAM/NUME_ORDRE/INST. The exact
column set of the reference for nodal fields was not read (§15 leaves it open); no deck
tests such a table.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import COMPONENTS, ModalBasis, NodalField, PhysicalTransient, Table
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.postpro import select_rows
from ressort.commands.selection import as_names, keyword_path, select_nodes
from ressort.store.views import read_back

PARAMETER_LENGTH = 16


@implements("RECU_TABLE")
def recu_table(args: dict[str, Any], ctx: RunContext) -> Table:
    concept = read_back(args["CO"], ctx.store)
    names = as_names(args.get("NOM_PARA"))
    path = "RECU_TABLE / NOM_PARA"
    if isinstance(concept, ModalBasis):
        orders = list(range(1, concept.n_modes + 1))
        available = {name: [concept.parameter(name, mode) for mode in orders]
                     for name in concept.parameter_names()}
        available.setdefault("NUME_MODE", orders)
    elif isinstance(concept, PhysicalTransient):
        orders = [int(o) for o in concept.order_numbers]
        available = {"INST": [float(t) for t in np.asarray(concept.instants)]}
    else:
        ctx.error("E-NOT-SUPPORTED", f"RECU_TABLE reads the parameters of a mode_meca or a "
                  f"dyna_trans, not of a {concept.type_name}", path="RECU_TABLE / CO")
    for name in names:
        if len(name) > PARAMETER_LENGTH:
            ctx.error("E-RECU-TABLE-PARA", f"parameter name '{name}' is longer than "
                      f"{PARAMETER_LENGTH} characters", path=path)
        if name not in available:
            ctx.error("E-RECU-TABLE-PARA", f"{concept.name} has no parameter '{name}'",
                      hint=f"its parameters: {', '.join(available)}", path=path)
    types = {"NUME_ORDRE": "I", **{name: "I" if name == "NUME_MODE" else "R"
                                   for name in names}}
    rows = []
    for k, order in enumerate(orders):
        row: dict[str, Any] = {"NUME_ORDRE": order}
        for name in names:
            value = available[name][k]
            row[name] = int(value) if types[name] == "I" else float(value)
        rows.append(row)
    return Table(columns=list(types), types=types, rows=rows, title=args.get("TITRE", ""))


@implements("POST_RELEVE_T")
def post_releve_t(args: dict[str, Any], ctx: RunContext) -> Table:
    table = Table(columns=[], types={}, rows=[], title="POST_RELEVE_T")
    for index, occurrence in enumerate(args.get("ACTION", [])):
        path = keyword_path("POST_RELEVE_T", "ACTION", index)
        _extract(table, occurrence, ctx, path)
    return table


def _extract(table: Table, occurrence: dict[str, Any], ctx: RunContext, path: str) -> None:
    source = read_back(occurrence.get("RESULTAT", occurrence.get("CHAM_GD")), ctx.store)
    numbering = source.numbering
    mesh = numbering.model.mesh
    carried = {c for _, c in numbering.dofs}
    components = as_names(occurrence.get("NOM_CMP")) or tuple(
        c for c in COMPONENTS if c in carried)
    for component in components:
        if component not in carried:
            ctx.error("E-RELEVE-CMP", f"{source.name} carries no component {component}",
                      hint=f"its components: {', '.join(c for c in COMPONENTS if c in carried)}",
                      path=f"{path} / NOM_CMP")
    nodes = select_nodes(mesh, occurrence, ctx, path).nodes
    head: dict[str, str] = {"INTITULE": "K16"}
    if isinstance(source, NodalField):
        head["CHAM_GD"] = "K8"
        steps = [({"CHAM_GD": source.name}, np.asarray(source.values))]
    else:
        field_name = str(occurrence.get("NOM_CHAM", ""))
        if not isinstance(source, PhysicalTransient) or field_name not in source.fields:
            ctx.error("E-RELEVE-FIELD", f"{source.name} holds no field '{field_name}'",
                      hint=f"its fields: {', '.join(getattr(source, 'fields', {}))}",
                      path=f"{path} / NOM_CHAM")
        head.update({"RESU": "K8", "NOM_CHAM": "K16", "NUME_ORDRE": "I", "INST": "R"})
        instants = np.asarray(source.instants, dtype=np.float64)
        orders = np.asarray(source.order_numbers, dtype=np.int64)
        rows, _ = select_rows(instants, orders, occurrence, ctx, path)
        values = np.asarray(source.field(field_name))
        steps = [({"RESU": source.name, "NOM_CHAM": field_name, "NUME_ORDRE": int(orders[r]),
                   "INST": float(instants[r])}, values[r]) for r in rows.tolist()]
    head.update({"NOEUD": "K8", "COOR_X": "R", "COOR_Y": "R", "COOR_Z": "R"})
    head.update({c: "R" for c in components})
    for name, kind in head.items():
        table.add_column(name, kind)
    for access, values in steps:
        for node in nodes:
            x, y, z = (float(v) for v in mesh.coords[node])
            row: dict[str, Any] = {"INTITULE": str(occurrence["INTITULE"]), **access,
                                   "NOEUD": mesh.node_names[node],
                                   "COOR_X": x, "COOR_Y": y, "COOR_Z": z}
            for component in components:
                dof = numbering.index(node, component)
                if dof is not None:
                    row[component] = float(values[dof])
            table.rows.append(row)
