"""Draw docs/figures/seismic_motion.png: relative and absolute motion of a two-support run.

    .venv/bin/ressort run decks/seismic_two_supports.export --out /tmp/seismic
    .venv/bin/python docs/figures/seismic_motion.py /tmp/seismic/seismic_two_supports.h5

Reads the results file of decks/seismic_two_supports (REST_GENE_PHYS with and without
MULT_APPUI, the choc force): the supports' own motions, the relative and absolute
displacement of the mass P2 that hits a wall fixed in the absolute frame.
"""

from __future__ import annotations

import sys
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = Path(__file__).resolve().parent


def dx_columns(concepts) -> dict[str, int]:
    names = [n.decode() for n in concepts["MESH/node_names"][:]]
    nodes = concepts["NUM/dof_node"][:]
    components = [c.decode() for c in concepts["NUM/dof_component"][:]]
    return {names[n]: i for i, (n, c) in enumerate(zip(nodes, components, strict=True))
            if c == "DX"}


def draw(results: Path, out: Path) -> None:
    with h5py.File(results, "r") as f:
        concepts = f["concepts"]
        dx = dx_columns(concepts)
        t = concepts["WABS/INST"][:]
        absolute, relative = concepts["WABS/DEPL"][:], concepts["WREL/DEPL"][:]
        force_t, force = concepts["FORCE/abscissae"][:], concepts["FORCE/ordinates"][:]
    gap = 0.015
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True,
                                      gridspec_kw={"height_ratios": [3, 1]})
    top.plot(t, 1e3 * absolute[:, dx["A"]], color="0.6", lw=1, label="support A (d_A)")
    top.plot(t, 1e3 * absolute[:, dx["B"]], color="0.6", lw=1, ls="--",
             label="support B (d_B)")
    top.plot(t, 1e3 * relative[:, dx["P2"]], color="#2b6cb0", lw=1.5,
             label="P2 relative (REST_GENE_PHYS)")
    top.plot(t, 1e3 * absolute[:, dx["P2"]], color="#c53030", lw=1.5,
             label="P2 absolute (MULT_APPUI='OUI')")
    for side in (-1, 1):
        top.axhline(1e3 * side * gap, color="k", lw=0.8, ls=":")
    top.text(t[-1], 1e3 * gap, " wall (absolute frame)", va="bottom", ha="right", fontsize=8)
    top.set_ylabel("DX (mm)")
    top.legend(fontsize=8, loc="lower left")
    top.set_title("Two supports, two accelerograms, a wall fixed in the absolute frame")
    bottom.plot(force_t, force, color="k", lw=1)
    bottom.set_ylabel("wall force (N)")
    bottom.set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    draw(Path(sys.argv[1]), HERE / "seismic_motion.png")
