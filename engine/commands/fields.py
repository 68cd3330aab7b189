"""CREA_CHAMP(TYPE_CHAM='NOEU_DEPL_R' or 'NOEU_DEPL_C'): a nodal displacement field.

OPERATION='ASSE' and 'EXTR' are in ``field_pieces``; 'AFFE', 'R2C' (a real field made
complex) and 'C2R' (a part of a complex field) are here.

Layout (which dofs the field has), first found of: CHAM_NO (the dofs of that field),
NUME_DDL, MODELE (every dof of the model), else the (node, component) pairs the AFFE
occurrences assign (the field then carries a bare layout model: no elements). Values:
a later occurrence overrides an earlier one; every dof not assigned is 0 (PROL_ZERO
only says so explicitly). A component the layout lacks on a node is skipped for TOUT /
groups and is an error for a node named by NOEUD, as in AFFE_CHAR_MECA.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import COMPONENTS, DofNumbering, Mesh, Model, NodalField
from ressort.commands import implements
from ressort.commands.assembly import numbering
from ressort.commands.context import RunContext
from ressort.commands.field_pieces import assemble_pieces, field_of_result
from ressort.commands.selection import (
    as_floats,
    as_names,
    keyword_path,
    require_choice,
    select_nodes,
    unknown_name,
)
from ressort.store.views import read_back

CMD = "CREA_CHAMP"
#: the operations Ressort carries out (the catalog refuses the others before a run)
OPERATIONS = ("AFFE", "ASSE", "EXTR", "R2C", "C2R")


@implements("CREA_CHAMP")
def crea_champ(args: dict[str, Any], ctx: RunContext) -> NodalField:
    operation = require_choice(ctx, args.get("OPERATION", ""), OPERATIONS,
                               f"{CMD} / OPERATION", "OPERATION")
    kind = require_choice(ctx, args.get("TYPE_CHAM", ""), ("NOEU_DEPL_R", "NOEU_DEPL_C"),
                          f"{CMD} / TYPE_CHAM", "TYPE_CHAM")
    wanted = {"R2C": "NOEU_DEPL_C", "C2R": "NOEU_DEPL_R", "AFFE": "NOEU_DEPL_R",
              "EXTR": "NOEU_DEPL_R"}.get(operation)
    if wanted is not None and kind != wanted:
        ctx.error("E-CHAMP-TYPE", f"OPERATION='{operation}' makes a {wanted} field, not "
                  f"{kind}", path=f"{CMD} / TYPE_CHAM", hint=f"TYPE_CHAM='{wanted}'")
    if operation == "EXTR":
        return field_of_result(args, ctx)
    if operation == "ASSE":
        return assemble_pieces(args, ctx, complex_field=kind == "NOEU_DEPL_C")
    if operation in ("R2C", "C2R"):
        return _converted(args, ctx, operation)
    return _assign(args, ctx)


def _converted(args: dict[str, Any], ctx: RunContext, operation: str) -> NodalField:
    """R2C: the real field as complex values (imaginary parts 0); C2R: one part of a
    complex field — PARTIE REEL, IMAG, MODULE or PHASE (atan2(imag, real) in degrees, as
    the reference's CHRECO). Either keeps the field's dof layout."""
    source: NodalField = read_back(args["CHAM_GD"], ctx.store)
    values = np.asarray(source.values)
    if (operation == "R2C") == np.iscomplexobj(values):
        have, need = ("complex", "real") if operation == "R2C" else ("real", "complex")
        ctx.error("E-CHAMP-TYPE", f"{source.name} is a {have} field: OPERATION="
                  f"'{operation}' takes a {need} one", path=f"{CMD} / CHAM_GD")
    if operation == "R2C":
        return NodalField(numbering=source.numbering, values=values.astype(np.complex128),
                          quantity="DEPL_C")
    part = str(args["PARTIE"])
    converted = {"REEL": lambda v: v.real, "IMAG": lambda v: v.imag, "MODULE": np.abs,
                 "PHASE": lambda v: np.degrees(np.arctan2(v.imag, v.real))}[part](values)
    return NodalField(numbering=source.numbering,
                      values=np.ascontiguousarray(converted, dtype=np.float64),
                      quantity="DEPL_R")


def _assign(args: dict[str, Any], ctx: RunContext) -> NodalField:
    layout = _layout(args, ctx)
    mesh = _mesh(args, layout, ctx)
    assigned: dict[tuple[int, str], float] = {}
    for i, occ in enumerate(args.get("AFFE", [])):
        where = keyword_path(CMD, "AFFE", i)
        components = as_names(occ.get("NOM_CMP"))
        values = as_floats(occ.get("VALE"))
        if len(components) != len(values):
            ctx.error("E-CHAMP-VALUES", f"NOM_CMP names {len(components)} component(s), VALE "
                      f"gives {len(values)} value(s)", path=f"{where} / VALE")
        for component in components:
            if component not in COMPONENTS:
                unknown_name(ctx, "component", component, COMPONENTS, f"{where} / NOM_CMP")
        selection = select_nodes(mesh, occ, ctx, where)
        for node in selection.nodes:
            for component, value in zip(components, values, strict=True):
                if layout is not None and layout.index(node, component) is None:
                    if node in selection.named:
                        ctx.error("E-DOF-ABSENT", f"the field's layout has no {component} on "
                                  f"node {mesh.node_names[node]}", path=where)
                    continue
                assigned[(node, component)] = value
    if layout is None:
        layout = _bare_layout(mesh, assigned, ctx)
    values = np.zeros(len(layout.dofs))
    for (node, component), value in assigned.items():
        values[layout.index(node, component)] = value
    return NodalField(numbering=layout, values=values, quantity="DEPL_R")


def _layout(args: dict[str, Any], ctx: RunContext) -> DofNumbering | None:
    if args.get("CHAM_NO") is not None:
        return args["CHAM_NO"].numbering
    if args.get("NUME_DDL") is not None:
        return args["NUME_DDL"]
    if args.get("MODELE") is not None:
        return numbering(args["MODELE"], [], ctx, CMD)
    return None


def _mesh(args: dict[str, Any], layout: DofNumbering | None, ctx: RunContext) -> Mesh:
    mesh = args.get("MAILLAGE")
    if mesh is None and args.get("MODELE") is not None:
        mesh = args["MODELE"].mesh
    if layout is not None:
        if mesh is not None and mesh is not layout.model.mesh:
            ctx.error("E-MESH-MISMATCH", "MAILLAGE is not the mesh of the layout "
                      "(CHAM_NO / NUME_DDL / MODELE)", path=f"{CMD} / MAILLAGE")
        mesh = layout.model.mesh
    if mesh is None:
        ctx.error("E-CHAMP-MESH", "CREA_CHAMP needs MAILLAGE, MODELE, NUME_DDL or CHAM_NO",
                  path=CMD)
    return mesh


def _bare_layout(mesh: Mesh, assigned: dict[tuple[int, str], float],
                 ctx: RunContext) -> DofNumbering:
    """A numbering holding exactly the assigned dofs (node order, COMPONENTS order)."""
    carried: dict[int, set[str]] = {}
    for node, component in assigned:
        carried.setdefault(node, set()).add(component)
    model = Model(mesh=mesh, elements=[], node_components={
        n: tuple(c for c in COMPONENTS if c in carried[n]) for n in sorted(carried)})
    return numbering(model, [], ctx, CMD)
