"""Draw docs/figures/substructured_chain.png: the transient of decks/substructured_chain,
restored on the skeleton of the two sub-structures, over the whole chain's.

    .venv/bin/python docs/figures/substructured_chain.py

Runs the case in a temporary folder, then restores every archived instant from the
results file (u = Φ q with the skeleton modes MODES_S and the whole chain's modes
MODES_W): what REST_GENE_PHYS computes, at every instant instead of ten.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import h5py
import numpy as np

from ressort.formats.export import read_export
from ressort.interpreter.pipeline import run_deck

HERE = Path(__file__).resolve().parent
DECK = HERE.parents[1] / "decks" / "substructured_chain.export"


def _names(group) -> list[str]:
    return [n.decode() if isinstance(n, bytes) else str(n) for n in group[()]]


def histories(results: Path) -> dict[str, np.ndarray]:
    with h5py.File(results, "r") as store:
        c = store["concepts"]
        whole, skeleton = _names(c["WHOLE/node_names"]), _names(c["SKEL/node_names"])
        nodes = c["NUM_W/dof_node"][()]
        comps = _names(c["NUM_W/dof_component"])

        def whole_row(name: str) -> int:
            index = whole.index(name)
            return next(i for i, (n, k) in enumerate(zip(nodes, comps, strict=True))
                        if n == index and k == "DX")

        modes_w, modes_s = c["MODES_W/DEPL"][()], c["MODES_S/DEPL"][()]
        q_w, q_g = c["TRAN_W/DEPL"][()], c["TRAN_G/DEPL"][()]
        return {
            "t": c["TRAN_G/INST"][()],
            "P3": q_w @ modes_w[:, whole_row("P3")],
            "P5": q_w @ modes_w[:, whole_row("P5")],
            "NO3": q_g @ modes_s[:, 3 * skeleton.index("NO3")],
            "NO6": q_g @ modes_s[:, 3 * skeleton.index("NO6")],
            "force": c["TRAN_G/choc/FORCE_NORMALE"][()][:, 0],
        }


def draw(target: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with tempfile.TemporaryDirectory() as folder:
        case = read_export(DECK)
        result = run_deck(case.comm_files, case.units, Path(folder) / "chain.h5")
        h = histories(result.results_path)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    top.plot(h["t"], 1e3 * h["P3"], color="#2b6cb0", lw=2.5, label="P3, whole chain")
    top.plot(h["t"], 1e3 * h["NO3"], color="#bee3f8", lw=1, ls="--",
             label="NO3 (left half), restored")
    top.plot(h["t"], 1e3 * h["P5"], color="#c53030", lw=2.5, label="P5, whole chain")
    top.plot(h["t"], 1e3 * h["NO6"], color="#fed7d7", lw=1, ls="--",
             label="NO6 (right half), restored")
    top.set_ylabel("DX (mm)")
    top.legend(loc="upper left", fontsize=8)
    top.set_title("decks/substructured_chain: two Craig–Bampton halves vs. the whole chain")
    bottom.plot(h["t"], h["force"], color="#222", lw=1)
    bottom.set_ylabel("choc force P3–P5 (N)")
    bottom.set_xlabel("t (s)")
    gap = max(np.abs(h["NO3"] - h["P3"]).max(), np.abs(h["NO6"] - h["P5"]).max())
    bottom.text(0.01, 0.9, f"largest gap between the two: {gap:.1e} m",
                transform=bottom.transAxes, fontsize=8)
    figure.tight_layout()
    figure.savefig(target, dpi=110)


if __name__ == "__main__":
    draw(HERE / "substructured_chain.png")
