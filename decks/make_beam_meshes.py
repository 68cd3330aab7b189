"""Write the beam meshes of the beam decks (native .mail format; run from decks/).

    python make_beam_meshes.py

Each mesh is a straight line of SEG2 cells from A (x = 0) to B (x = L) with nodes
N1..N(n+1), cells S1..Sn, node groups A, B, MID (the middle node, n even) and the cell
group BEAM; and one MED file (beam_med_tube.med, an oblique tube, see med_tube). The
files are committed; this script documents how they were made.
"""

from __future__ import annotations

import sys
from pathlib import Path


def line_mesh(title: str, cells: int, length: float) -> str:
    lines = ["TITRE", f" {title}", "FINSF", "COOR_3D"]
    lines += [f"N{i + 1}  {length * i / cells:.17g}  0.0  0.0" for i in range(cells + 1)]
    lines += ["FINSF", "SEG2"]
    lines += [f"S{i + 1}  N{i + 1}  N{i + 2}" for i in range(cells)]
    lines += ["FINSF", "GROUP_MA", "BEAM", *(f"S{i + 1}" for i in range(cells)), "FINSF"]
    for name, node in (("A", 1), ("B", cells + 1), ("MID", cells // 2 + 1)):
        lines += [f"GROUP_NO NOM={name}", f"N{node}", "FINSF"]
    lines.append("FIN")
    return "\n".join(lines) + "\n"


MESHES = {
    "beam_euler_cantilever": ("clamped-free Euler beam, 20 cells, L = 1", 20, 1.0),
    "beam_timoshenko_pinned": ("simply supported Timoshenko beam, 20 cells, L = 1", 20, 1.0),
    "beam_choc_stop": ("simply supported beam hitting a stop, 10 cells, L = 1", 10, 1.0),
}

def med_tube(path: Path, cells: int = 20, length: float = 1.0) -> None:
    """A MED file as Salome writes them (no node or cell names): a tube of ``cells`` SEG2
    along (1, 1, 1) from the origin; cell group TUBE, node groups CLAMP and TIP."""
    import medcoupling as mc

    step = length / cells / 3 ** 0.5
    coords = mc.DataArrayDouble([step * i for i in range(cells + 1) for _ in range(3)],
                                cells + 1, 3)
    segments = mc.MEDCouplingUMesh("TUBE", 1)
    segments.setCoords(coords)
    segments.allocateCells(cells)
    for i in range(cells):
        segments.insertNextCell(mc.NORM_SEG2, [i, i + 1])
    segments.finishInsertingCells()
    med = mc.MEDFileUMesh()
    med.setMeshAtLevel(0, segments)
    groups = []
    for name, members in (("TUBE", list(range(cells))),):
        array = mc.DataArrayInt(members)
        array.setName(name)
        groups.append(array)
    med.setGroupsAtLevel(0, groups)
    nodes = []
    for name, members in (("CLAMP", [0]), ("TIP", [cells])):
        array = mc.DataArrayInt(members)
        array.setName(name)
        nodes.append(array)
    med.setGroupsAtLevel(1, nodes)
    med.write(str(path), 2)


if __name__ == "__main__":
    here = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent
    for name, (title, cells, length) in MESHES.items():
        (here / f"{name}.mail").write_text(line_mesh(title, cells, length), encoding="utf-8")
    med_tube(here / "beam_med_tube.med")
