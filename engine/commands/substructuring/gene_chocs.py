"""CHOC on the modes of a generalized model: nodes located on sub-structures
(SOUS_STRUC_1 / SOUS_STRUC_2), their modal displacements and initial positions in the
global frame (substructuring.md §11). The force model is the ordinary one: only the
geometry the choc sees is built here.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import ModalBasis
from ressort.base.records import record
from ressort.base.substructures import Substructure, SubstructureNumbering
from ressort.commands.context import RunContext
from ressort.commands.selection import unknown_name
from ressort.commands.substructuring.gene_modes import zero_lagrange
from ressort.commands.substructuring.restore import substructure_operator


@record
class LocatedChoc:
    """What the ordinary CHOC needs, in the global frame."""

    nodes: tuple[int, int | None]
    names: tuple[str, str]
    phi1: np.ndarray
    phi2: np.ndarray | None
    x1: np.ndarray
    x2: np.ndarray | None
    origin: np.ndarray
    normal: np.ndarray


def _substructure(numbering: SubstructureNumbering, name: Any, path: str,
                  ctx: RunContext) -> tuple[int, Substructure]:
    model = numbering.model
    s = model.index(str(name))
    if s is None:
        unknown_name(ctx, "sub-structure", str(name), [x.name for x in model.substructures],
                     path)
    return s, model.substructures[s]


def _node(sub: Substructure, occurrence: dict[str, Any], which: int, path: str,
          ctx: RunContext) -> int:
    mesh = sub.mesh
    if f"NOEUD_{which}" in occurrence:
        value = occurrence[f"NOEUD_{which}"]
        name = value if isinstance(value, str) else value[0]
        if name not in mesh.node_names:
            unknown_name(ctx, f"node of sub-structure {sub.name}", name, [],
                         f"{path} / NOEUD_{which}")
        return mesh.node_index(name)
    value = occurrence[f"GROUP_NO_{which}"]
    group = value if isinstance(value, str) else value[0]
    members = mesh.groups_no.get(group)
    if not members:
        unknown_name(ctx, f"node group of sub-structure {sub.name}", group,
                     sorted(mesh.groups_no), f"{path} / GROUP_NO_{which}")
    if len(members) > 1:
        ctx.warn("W-DYNA-GROUP-NODE", f"group '{group}' has {len(members)} nodes: the first "
                 "is the choc's node", path=f"{path} / GROUP_NO_{which}")
    return members[0]


def _displacements(basis: ModalBasis, s: int, sub: Substructure, node: int) -> np.ndarray:
    """u_i = R_s Σ_j Ψ_i(e_s + j) φ_{s,j}(node) on DX, DY, DZ (3, n_modes)."""
    numbering: SubstructureNumbering = basis.numbering
    operator = substructure_operator(numbering, s)
    rows = np.zeros((3, numbering.size))
    for c, component in enumerate(("DX", "DY", "DZ")):
        dof = sub.numbering.index(node, component)
        if dof is not None:
            rows[c] = operator[dof]
    return sub.rotation @ rows @ zero_lagrange(basis)


def locate(occurrence: dict[str, Any], index: int, basis: ModalBasis, two_nodes: bool,
           ctx: RunContext) -> LocatedChoc:
    """The choc's nodes on their sub-structures (§11)."""
    path = f"{ctx.current_command} / CHOC[{index + 1}]"
    numbering: SubstructureNumbering = basis.numbering
    if occurrence.get("SOUS_STRUC_1") is None:
        ctx.error("E-DYNA-SOUS-STRUC", "on the modes of a generalized model a CHOC needs "
                  "SOUS_STRUC_1", path=path)
    s1, sub1 = _substructure(numbering, occurrence["SOUS_STRUC_1"], f"{path} / SOUS_STRUC_1",
                             ctx)
    n1 = _node(sub1, occurrence, 1, path, ctx)
    second = "NOEUD_2" in occurrence or "GROUP_NO_2" in occurrence
    if second:
        if occurrence.get("SOUS_STRUC_2") is None:
            ctx.error("E-DYNA-SOUS-STRUC", "NOEUD_2 / GROUP_NO_2 needs SOUS_STRUC_2",
                      path=path)
        s2, sub2 = _substructure(numbering, occurrence["SOUS_STRUC_2"],
                                 f"{path} / SOUS_STRUC_2", ctx)
        n2 = _node(sub2, occurrence, 2, path, ctx)
        for li in numbering.model.liaisons:
            if {li.first, li.second} == {s1, s2} and ((n1, n2) in li.pairs
                                                       or (n2, n1) in li.pairs):
                ctx.error("E-DYNA-CHOC-INTERFACE", "the two nodes are a paired interface "
                          "couple: they move together", path=path)
    else:
        s2, sub2, n2 = s1, sub1, n1
    x1 = sub1.rotation @ sub1.mesh.coords[n1] + sub1.translation
    x2 = sub2.rotation @ sub2.mesh.coords[n2] + sub2.translation
    frame = str(occurrence.get("REPERE", "GLOBAL"))
    normal = np.asarray(occurrence["NORM_OBST"], dtype=np.float64)
    origin = np.asarray(occurrence["ORIG_OBST"], dtype=np.float64) \
        if "ORIG_OBST" in occurrence else 0.5 * (x1 + x2)
    if frame != "GLOBAL":
        _, placed = _substructure(numbering, frame, f"{path} / REPERE", ctx)
        normal = placed.rotation @ normal
        if "ORIG_OBST" in occurrence:
            origin = placed.rotation @ origin + placed.translation
    phi1 = _displacements(basis, s1, sub1, n1)
    phi2 = _displacements(basis, s2, sub2, n2) if two_nodes else None
    name_1 = sub1.mesh.node_names[n1]
    name_2 = sub2.mesh.node_names[n2] if second else ""
    return LocatedChoc(nodes=(n1, n2 if second else None), names=(name_1, name_2),
                       phi1=phi1, phi2=phi2, x1=x1, x2=x2 if two_nodes else None,
                       origin=origin, normal=normal)
