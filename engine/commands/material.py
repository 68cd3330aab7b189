"""DEFI_MATERIAU (ELAS) and AFFE_MATERIAU.

AFFE_MATERIAU: a later occurrence overrides an earlier one on the cells they share (the
reference fills its material map in occurrence order). One material per occurrence:
several MATER in one occurrence only matter for behaviours Ressort does not compute.
"""

from __future__ import annotations

from typing import Any

from ressort.base.concepts import Material, MaterialField, Mesh
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import (
    as_list,
    keyword_path,
    reject_unsupported_factors,
    select_cells,
)

ELAS_VALUES = ("E", "NU", "RHO", "ALPHA", "AMOR_ALPHA", "AMOR_BETA", "AMOR_HYST")


@implements("DEFI_MATERIAU")
def defi_materiau(args: dict[str, Any], ctx: RunContext) -> Material:
    reject_unsupported_factors(args, ("ELAS",), ctx, "DEFI_MATERIAU")
    occurrences = args.get("ELAS") or []
    if not occurrences:
        ctx.error("E-NOT-SUPPORTED", "Ressort computes the linear elastic behaviour ELAS only",
                  path="DEFI_MATERIAU")
    elas = {key: float(occurrences[0][key]) for key in ELAS_VALUES
            if occurrences[0].get(key) is not None}
    return Material(elas=elas)


@implements("AFFE_MATERIAU")
def affe_materiau(args: dict[str, Any], ctx: RunContext) -> MaterialField:
    mesh: Mesh | None = args.get("MAILLAGE")
    model = args.get("MODELE")
    if mesh is None:
        mesh = model.mesh
    elif model is not None and model.mesh is not mesh:
        ctx.error("E-MODEL-MISMATCH", "MODELE is defined on another mesh than MAILLAGE",
                  path="AFFE_MATERIAU / MODELE")
    reject_unsupported_factors(args, ("AFFE",), ctx, "AFFE_MATERIAU")
    per_cell: dict[int, Material] = {}
    for i, occ in enumerate(args.get("AFFE", [])):
        where = keyword_path("AFFE_MATERIAU", "AFFE", i)
        materials = as_list(occ.get("MATER"))
        if len(materials) != 1:
            ctx.error("E-NOT-SUPPORTED", "one MATER per AFFE occurrence is supported",
                      path=f"{where} / MATER")
        for cell in select_cells(mesh, occ, ctx, where):
            per_cell[cell] = materials[0]
    return MaterialField(mesh=mesh, per_cell=per_cell)
