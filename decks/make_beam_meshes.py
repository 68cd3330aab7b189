"""Write the beam meshes of the beam decks (native .mail format; run from decks/).

    python make_beam_meshes.py

Each mesh is a straight line of SEG2 cells from A (x = 0) to B (x = L) with nodes
N1..N(n+1), cells S1..Sn, node groups A, B, MID (the middle node, n even) and the cell
group BEAM. The files are committed; this script documents how they were made.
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

if __name__ == "__main__":
    here = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).parent
    for name, (title, cells, length) in MESHES.items():
        (here / f"{name}.mail").write_text(line_mesh(title, cells, length), encoding="utf-8")
