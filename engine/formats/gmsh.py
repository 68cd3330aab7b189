"""Gmsh output (IMPR_RESU FORMAT='GMSH'): the mesh and nodal fields in MSH 2.2 ASCII.

The reference wrote Gmsh's older "pos" views; nothing reads them back and the layout is
not specified (longtail_commands.md §18), so Ressort writes the format Gmsh reads today:
``$MeshFormat`` 2.2, ``$Nodes`` (1-based tags in mesh order), ``$Elements`` and one
``$NodeData`` block per field and instant (string tag: the view's name; real tag: the
instant; integer tags: the order number, the number of components, the number of
nodes). A field on part of the mesh lists its own nodes only.

Native and Gmsh local node orders agree for the cells written here (points, segments,
triangles, quadrangles and the linear 3D cells); the quadratic 3D cells, whose edge
orders differ, are left out of ``$Elements`` (their nodes still carry the fields).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ressort.base.concepts import Mesh

# native cell type → Gmsh element type number (same local node order)
GMSH_TYPES = {"POI1": 15, "SEG2": 1, "SEG3": 8, "TRIA3": 2, "TRIA6": 9, "QUAD4": 3,
              "QUAD8": 16, "QUAD9": 10, "TETRA4": 4, "HEXA8": 5, "PENTA6": 6, "PYRAM5": 7}


@dataclass(frozen=True)
class NodeView:
    """One field at one instant: values (n_nodes_listed, n_components) at ``nodes``."""

    name: str
    time: float
    step: int
    nodes: np.ndarray  # 0-based mesh node indices
    values: np.ndarray


def mesh_lines(mesh: Mesh) -> tuple[list[str], int]:
    """The header, nodes and elements of ``mesh``; and how many cells were left out."""
    lines = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat", "$Nodes", str(len(mesh.node_names))]
    lines += [f"{i + 1} {x!r} {y!r} {z!r}"
              for i, (x, y, z) in enumerate(np.asarray(mesh.coords, dtype=float).tolist())]
    lines.append("$EndNodes")
    written = [(c, t) for c, t in enumerate(mesh.cell_types) if t in GMSH_TYPES]
    lines += ["$Elements", str(len(written))]
    for number, (cell, kind) in enumerate(written, start=1):
        nodes = " ".join(str(n + 1) for n in mesh.cell_nodes[cell])
        lines.append(f"{number} {GMSH_TYPES[kind]} 2 0 {cell + 1} {nodes}")
    lines.append("$EndElements")
    return lines, len(mesh.cell_types) - len(written)


def view_lines(views: Iterable[NodeView]) -> list[str]:
    """One ``$NodeData`` block per view."""
    lines: list[str] = []
    for view in views:
        values = np.atleast_2d(np.asarray(view.values, dtype=float))
        lines += ["$NodeData", "1", f'"{view.name}"', "1", repr(float(view.time)), "3",
                  str(int(view.step)), str(values.shape[1]), str(len(view.nodes))]
        lines += [f"{int(n) + 1} " + " ".join(repr(v) for v in row)
                  for n, row in zip(np.asarray(view.nodes).tolist(), values.tolist(),
                                    strict=True)]
        lines.append("$EndNodeData")
    return lines


def node_values(dofs: Sequence[tuple[int, str]], values: np.ndarray,
                components: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """Nodes carrying any of ``components`` (mesh order) and their values (0 where a
    node lacks one of them), from per-dof ``values``."""
    column = {c: j for j, c in enumerate(components)}
    nodes = sorted({n for n, c in dofs if c in column})
    row = {n: i for i, n in enumerate(nodes)}
    out = np.zeros((len(nodes), len(components)))
    for k, (node, component) in enumerate(dofs):
        j = column.get(component)
        if j is not None:
            out[row[node], j] = values[k]
    return np.asarray(nodes, dtype=np.int64), out
