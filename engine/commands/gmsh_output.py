"""IMPR_RESU FORMAT='GMSH': results as Gmsh views (engine/formats/gmsh.py).

Each occurrence adds, for every field of NOM_CHAM (default: all) and every selected
order, one view: TYPE_CHAM='VECT_3D' (or 'VECT_2D') makes NOM_CMP (default DX, DY, DZ)
one vector; 'SCALAIRE' makes one view per component (NOM_CMP, default every one the
field carries). The first IMPR_RESU of a run on a file writes it anew with its mesh;
later ones add their views (on the same mesh; another mesh is an error).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ressort.base.concepts import COMPONENTS, ModalBasis, NodalField, PhysicalTransient
from ressort.commands.context import RunContext
from ressort.commands.selection import as_names, keyword_path, stored_fields
from ressort.formats import gmsh

CMD = "IMPR_RESU"


def impr_gmsh(args: dict[str, Any], ctx: RunContext, orders_of: Callable[..., list[int]]
              ) -> None:
    unit = args.get("UNITE", 37)
    target = ctx.output_path(unit)
    if target is None:
        ctx.warn("W-IMPR-GMSH-UNIT", f"no file is attached to unit {unit}: nothing is "
                 "written in Gmsh format", hint=f"attach one: --unit {unit}=FILE.msh, or an "
                 f".export line 'F msh FILE R {unit}'")
        return
    target = Path(target)
    for index, occurrence in enumerate(args.get("RESU", []), start=1):
        path = keyword_path(CMD, "RESU", index - 1)
        concept = occurrence.get("RESULTAT", occurrence.get("CHAM_GD"))
        mesh = occurrence.get("MAILLAGE")
        if concept is not None:
            if not isinstance(concept, (PhysicalTransient, ModalBasis, NodalField)):
                ctx.error("E-IMPR-GMSH-TYPE", f"{concept.name} ({concept.type_name}) has no "
                          "nodal field to write", path=path,
                          hint="Gmsh output takes dyna_trans, mode_meca and cham_no")
            mesh = concept.numbering.model.mesh
        if mesh is None:
            continue
        lines = _start(target, mesh, ctx, path)
        if concept is not None:
            lines += gmsh.view_lines(_views(concept, occurrence, ctx, path, orders_of))
        with target.open("a", encoding="utf-8") as out:
            out.write("\n".join(lines) + "\n")
    ctx.info(f"Gmsh file {target.name} written", code="I-IMPR-GMSH")


def _start(target: Path, mesh: Any, ctx: RunContext, path: str) -> list[str]:
    """The mesh lines when the run first writes ``target`` (emptied then), else none."""
    name = mesh.name or "MAILLAGE"
    known = ctx.gmsh_files.get(target)
    if known is None:
        target.write_text("", encoding="utf-8")
        ctx.gmsh_files[target] = name
        lines, skipped = gmsh.mesh_lines(mesh)
        if skipped:
            ctx.warn("W-IMPR-GMSH-CELL", f"{skipped} cell(s) of a type whose Gmsh node order "
                     "differs are not written (their nodes carry the fields)", path=path)
        return lines
    if known != name:
        ctx.error("E-IMPR-GMSH-MESH", f"the Gmsh file already holds mesh {known}, not "
                  f"{name}", hint="write each mesh's results to its own unit", path=path)
    return []


def _views(concept: Any, occurrence: dict[str, Any], ctx: RunContext, path: str,
           orders_of: Callable[..., list[int]]) -> list[gmsh.NodeView]:
    kind = occurrence.get("TYPE_CHAM", "SCALAIRE")
    carried = [c for c in COMPONENTS if c in {c for _, c in concept.numbering.dofs}]
    wanted = as_names(occurrence.get("NOM_CMP"))
    for component in wanted:
        if component not in carried:
            ctx.error("E-IMPR-GMSH-FIELD", f"component {component} is not in "
                      f"{concept.name}", hint=f"components: {', '.join(carried)}",
                      path=f"{path} / NOM_CMP")
    if kind in ("VECT_2D", "VECT_3D"):
        size = 3 if kind == "VECT_3D" else 2
        chosen = wanted or tuple(COMPONENTS[:size])
        if len(chosen) != size:
            ctx.error("E-IMPR-GMSH-FIELD", f"TYPE_CHAM='{kind}' makes a vector of {size} "
                      f"components; NOM_CMP gives {len(chosen)}", path=f"{path} / NOM_CMP")
        groups = [(None, tuple(chosen))]
    else:
        groups = [(c, (c,)) for c in (wanted or carried)]
    if isinstance(concept, NodalField):
        steps = [(concept.name or "CHAMP", 0.0, 0, np.asarray(concept.values))]
    else:
        names, times, orders, available = stored_fields(concept, occurrence, ctx, path,
                                                        "E-IMPR-GMSH-FIELD")
        rows = orders_of(occurrence, np.asarray(times), orders, ctx, path)
        steps = [(f"{concept.name}_{name}", float(times[r]), int(orders[r]),
                  np.asarray(available[name][r])) for name in names for r in rows]
    views = []
    for label, time, step, values in steps:
        for single, components in groups:
            nodes, per_node = gmsh.node_values(concept.numbering.dofs, values, components)
            if kind == "VECT_2D":  # Gmsh vectors have three components
                per_node = np.column_stack([per_node, np.zeros(len(per_node))])
            views.append(gmsh.NodeView(label if single is None else f"{label}_{single}",
                                       time, step, nodes, per_node))
    return views
