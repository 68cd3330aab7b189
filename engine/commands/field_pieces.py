"""CREA_CHAMP OPERATION='EXTR' (a field of a result) and 'ASSE' (pieces of fields).

EXTR (longtail_commands.md §11.4): the field NOM_CHAM of one order of a dyna_trans
(NUME_ORDRE, or INST matched within CRITERE/PRECISION: none or several is an error) or
of a mode_meca (NUME_ORDRE / NUME_MODE / FREQ), copied unchanged with its own
numbering — a result restored on part of the mesh gives a field on that part.

ASSE (§11.1–11.3, trap T12): occurrences in order, each taking from its CHAM_GD the
selected nodes (the union, in mesh order) and, with NOM_CMP, those components (renamed
by NOM_CMP_RESU), times COEF_R — the first occurrence too. A later occurrence
overwrites what an earlier one gave, or adds to it with CUMUL='OUI'. The result's
numbering is NUME_DDL's or CHAM_NO's (values at dofs the pieces do not give: an error,
unless PROL_ZERO='OUI' makes them 0; pieces outside it dropped), else a new one holding
exactly the dofs given (nodes in mesh order, components in catalogue order).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import COMPONENTS, DofNumbering, ModalBasis, Model, NodalField
from ressort.commands.assembly import numbering as model_numbering
from ressort.commands.context import RunContext
from ressort.commands.harmonic import complex_coefficient
from ressort.commands.selection import as_names, keyword_path, select_nodes, unknown_name
from ressort.store.views import read_back

CMD = "CREA_CHAMP"


def field_of_result(args: dict[str, Any], ctx: RunContext) -> NodalField:
    """OPERATION='EXTR': one stored field of a result, as a cham_no."""
    result = args.get("RESULTAT")
    if result is None:
        ctx.error("E-CHAMP-EXTR", "OPERATION='EXTR' takes its field from RESULTAT here",
                  path=f"{CMD} / RESULTAT")
    result = read_back(result, ctx.store)
    field_name = str(args.get("NOM_CHAM", ""))
    if isinstance(result, ModalBasis):
        return _mode_field(result, field_name, args, ctx)
    if field_name not in result.fields:
        ctx.error("E-CHAMP-EXTR", f"{result.name} holds no field {field_name}",
                  hint=f"fields: {', '.join(result.fields)}", path=f"{CMD} / NOM_CHAM")
    row = _order_row(np.asarray(result.instants, dtype=np.float64), result.order_numbers,
                     args, ctx, "INST", "instant")
    values = np.array(np.asarray(result.field(field_name))[row], dtype=np.float64)
    return NodalField(numbering=result.numbering, values=values, quantity="DEPL_R")


def _mode_field(basis: ModalBasis, field_name: str, args: dict[str, Any],
                ctx: RunContext) -> NodalField:
    if field_name != "DEPL":
        ctx.error("E-CHAMP-EXTR", f"a mode_meca holds the field DEPL, not {field_name}",
                  path=f"{CMD} / NOM_CHAM")
    if "NUME_MODE" in args:
        args = {**args, "NUME_ORDRE": args["NUME_MODE"]}
    orders = np.arange(1, basis.n_modes + 1)
    row = _order_row(np.asarray(basis.frequencies, dtype=np.float64), orders, args, ctx,
                     "FREQ", "frequency")
    return NodalField(numbering=basis.numbering, values=np.array(basis.shapes[:, row]),
                      quantity="DEPL_R")


def _order_row(values: np.ndarray, orders: np.ndarray, args: dict[str, Any],
               ctx: RunContext, parameter: str, what: str) -> int:
    """Row of the order NUME_ORDRE, or of the one whose ``parameter`` matches."""
    if len(orders) == 0:
        ctx.error("E-CHAMP-EXTR", "the result holds no order", path=f"{CMD} / RESULTAT")
    if "NUME_ORDRE" in args:
        number = int(args["NUME_ORDRE"])
        rows = np.flatnonzero(np.asarray(orders) == number)
        if rows.size == 0:
            ctx.error("E-CHAMP-EXTR", f"order number {number} is not in the result",
                      hint=f"orders {int(orders[0])} to {int(orders[-1])}",
                      path=f"{CMD} / NUME_ORDRE")
        return int(rows[0])
    keyword = next((k for k in ("INST", "FREQ") if k in args), None)
    if keyword is None:
        ctx.error("E-CHAMP-EXTR", "say which order: NUME_ORDRE or " + parameter, path=CMD)
    if keyword != parameter:
        ctx.error("E-CHAMP-EXTR", f"this result is selected by {parameter}, not {keyword}",
                  path=f"{CMD} / {keyword}")
    wanted = float(args[keyword])
    precision = float(args.get("PRECISION", 1.0e-6))
    limit = precision * abs(wanted) if args.get("CRITERE", "RELATIF") == "RELATIF" \
        else precision
    hits = np.flatnonzero(np.abs(values - wanted) <= limit)
    if hits.size != 1:
        nearest = values[np.argmin(np.abs(values - wanted))]
        ctx.error("E-CHAMP-EXTR", f"{hits.size} stored {what}s match {wanted!r} within "
                  f"PRECISION (the nearest is {float(nearest)!r})",
                  hint="exactly one must match: adjust PRECISION / CRITERE",
                  path=f"{CMD} / {keyword}")
    return int(hits[0])


def assemble_pieces(args: dict[str, Any], ctx: RunContext,
                    complex_field: bool = False) -> NodalField:
    """OPERATION='ASSE': the occurrences' pieces combined, on the chosen numbering. A
    complex field (NOEU_DEPL_C) takes complex pieces, each times COEF_C (else COEF_R);
    a real one takes real pieces and COEF_R only."""
    mesh = args["MODELE"].mesh if args.get("MODELE") is not None else args.get("MAILLAGE")
    total: dict[tuple[int, str], Any] = {}
    for index, occurrence in enumerate(args.get("ASSE", [])):
        where = keyword_path(CMD, "ASSE", index)
        piece = _piece(occurrence, mesh, ctx, where, complex_field)
        if "COEF_C" in occurrence:
            if not complex_field:
                ctx.error("E-CHAMP-TYPE", "COEF_C multiplies the pieces of a complex field",
                          path=f"{where} / COEF_C", hint="TYPE_CHAM='NOEU_DEPL_C', or COEF_R")
            coefficient: Any = complex_coefficient(occurrence["COEF_C"])
        else:
            coefficient = float(occurrence.get("COEF_R", 1.0))
        add = index > 0 and occurrence.get("CUMUL", "NON") == "OUI"
        for dof, value in piece.items():
            total[dof] = total.get(dof, 0.0) + coefficient * value if add \
                else coefficient * value
    layout = args["CHAM_NO"].numbering if args.get("CHAM_NO") is not None \
        else args.get("NUME_DDL")
    if layout is None:
        layout = _layout_of(mesh, total, ctx)
    elif layout.model.mesh is not mesh:
        ctx.error("E-MESH-MISMATCH", "NUME_DDL / CHAM_NO is not on the mesh of the pieces",
                  path=CMD)
    values = np.zeros(len(layout.dofs), dtype=np.complex128 if complex_field else np.float64)
    fill = args.get("PROL_ZERO", "NON") == "OUI"
    for row, dof in enumerate(layout.dofs):
        if dof in total:
            values[row] = total[dof]
        elif not fill:
            node, component = dof
            ctx.error("E-CHAMP-ASSE", f"no piece gives {component} on node "
                      f"{mesh.node_names[node]}, a dof of the numbering",
                      hint="PROL_ZERO='OUI' sets such dofs to 0", path=CMD)
    return NodalField(numbering=layout, values=values,
                      quantity="DEPL_C" if complex_field else "DEPL_R")


def _piece(occurrence: dict[str, Any], mesh: Any, ctx: RunContext,
           where: str, complex_field: bool) -> dict[tuple[int, str], Any]:
    field: NodalField = read_back(occurrence["CHAM_GD"], ctx.store)
    if field.numbering.model.mesh is not mesh:
        ctx.error("E-MESH-MISMATCH", f"{field.name} is not on the mesh of the result",
                  path=f"{where} / CHAM_GD")
    if np.iscomplexobj(field.values) != complex_field:
        ctx.error("E-CHAMP-TYPE", f"{field.name} is a "
                  f"{'complex' if np.iscomplexobj(field.values) else 'real'} field and the "
                  f"result a {'complex' if complex_field else 'real'} one",
                  path=f"{where} / CHAM_GD",
                  hint="CREA_CHAMP OPERATION='R2C' or 'C2R' converts a field")
    components = as_names(occurrence.get("NOM_CMP"))
    renamed = as_names(occurrence.get("NOM_CMP_RESU")) or components
    if len(renamed) != len(components):
        ctx.error("E-CHAMP-ASSE", f"NOM_CMP_RESU names {len(renamed)} component(s), NOM_CMP "
                  f"{len(components)}", path=f"{where} / NOM_CMP_RESU")
    for name in renamed:
        if name not in COMPONENTS:
            unknown_name(ctx, "component", name, COMPONENTS, f"{where} / NOM_CMP_RESU")
    rename = dict(zip(components, renamed, strict=True))
    chosen = set(select_nodes(mesh, occurrence, ctx, where).nodes)
    values = np.asarray(field.values)
    piece: dict[tuple[int, str], float] = {}
    for row, (node, component) in enumerate(field.numbering.dofs):
        if node in chosen and (not components or component in rename):
            piece[(node, rename.get(component, component))] = values[row].item()
    return piece


def _layout_of(mesh: Any, total: dict[tuple[int, str], float],
               ctx: RunContext) -> DofNumbering:
    """A numbering of exactly the dofs given: nodes in mesh order, catalogue components."""
    carried: dict[int, set[str]] = {}
    for node, component in total:
        carried.setdefault(node, set()).add(component)
    model = Model(mesh=mesh, elements=[], node_components={
        n: tuple(c for c in COMPONENTS if c in carried[n]) for n in sorted(carried)})
    return model_numbering(model, [], ctx, CMD)
