"""CREA_RESU OPERATION='AFFE', TYPE_RESU='MULT_ELAS': a result of load cases.

As the reference's routine does it (crtype, 2013): each AFFE occurrence, in order, adds
one order numbered after those the result already has (a new result starts at 1; with
reuse= the orders go on from the last one), holding a copy of the occurrence's field
(CHAM_GD) under NOM_CHAM and, when given, the load case name NOM_CAS. A MODELE given
in an occurrence must be on the field's mesh (the reference stops: ALGORITH2_1).
Several orders may share a NOM_CAS: the name is a parameter, not a key.

Ressort's fields are nodal displacement fields (cham_no, quantity DEPL_R); NOM_CHAM
must then be 'DEPL' (the catalog refuses the others).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from ressort.base.concepts import LoadCases, NodalField
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import keyword_path

CMD = "CREA_RESU"


@implements("CREA_RESU")
def crea_resu(args: dict[str, Any], ctx: RunContext) -> LoadCases:
    field_name = str(args["NOM_CHAM"])
    reused = ctx.call.reused
    if reused is not None and not isinstance(reused, LoadCases):
        ctx.error("E-REUSE", f"reuse= names a {getattr(reused, 'type_name', 'value')}, not "
                  "a mult_elas: CREA_RESU adds load cases to a MULT_ELAS result",
                  path=f"{CMD} / reuse")
    if isinstance(reused, LoadCases) and reused.field_name != field_name:
        ctx.error("E-CREA-RESU-FIELD", f"the result holds {reused.field_name} fields, not "
                  f"{field_name}", path=f"{CMD} / NOM_CHAM",
                  hint=f"give NOM_CHAM='{reused.field_name}', or make a new result")
    fields = list(reused.fields) if isinstance(reused, LoadCases) else []
    cases = list(reused.cases) if isinstance(reused, LoadCases) else []
    for index, occurrence in enumerate(args["AFFE"]):
        where = keyword_path(CMD, "AFFE", index)
        nodal = occurrence["CHAM_GD"]
        if not isinstance(nodal, NodalField):
            ctx.error("E-NOT-SUPPORTED", f"CHAM_GD is a {getattr(nodal, 'type_name', '?')}: "
                      "Ressort's MULT_ELAS results hold nodal fields (cham_no)",
                      path=f"{where} / CHAM_GD")
        model, mesh = occurrence.get("MODELE"), nodal.numbering.model.mesh
        if model is not None and model.mesh is not mesh:
            ctx.error("E-MESH-MISMATCH", f"the field is on the mesh {mesh.name}, the model on "
                      f"{model.mesh.name}", path=f"{where} / MODELE",
                      hint="give the model the field was made on, or none")
        # a copy: the field may be changed or destroyed after, the result keeps its values
        fields.append(dataclasses.replace(nodal, values=nodal.values.copy()))
        cases.append(str(occurrence.get("NOM_CAS", "")))
    return LoadCases(field_name=field_name, fields=fields, cases=cases)
