"""decks/substructured_chain: the chain split in two Craig-Bampton halves against the
chain solved whole, over every restored instant and the choc's force history."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from ressort.formats.export import read_export
from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"
# whole-chain node → skeleton node (left half NO1..NO4, right half NO5..NO8)
SKELETON = {"P2": "NO2", "P3": "NO3", "P4": "NO4", "P5": "NO6", "P6": "NO7"}


def _values(concepts, result: str, field: str, node: str, mesh_nodes: list[str],
            numbering: str) -> np.ndarray:
    """The DX history of ``node`` in a restored result on a stored numbering."""
    group = concepts[numbering]
    nodes = group["dof_node"][()]
    components = [c.decode() if isinstance(c, bytes) else str(c)
                  for c in group["dof_component"][()]]
    index = mesh_nodes.index(node)
    row = next(i for i, (n, c) in enumerate(zip(nodes, components, strict=True))
               if n == index and c == "DX")
    return concepts[f"{result}/{field}"][()][:, row]


def test_restored_transient_and_choc_force_agree_with_the_whole_chain(tmp_path: Path):
    case = read_export(DECKS / "substructured_chain.export")
    result = run_deck(case.comm_files, case.units, tmp_path / "chain.h5")
    assert result.status == "ok"
    with h5py.File(result.results_path, "r") as store:
        concepts = store["concepts"]
        force_w = concepts["TRAN_W/choc/FORCE_NORMALE"][()]
        force_g = concepts["TRAN_G/choc/FORCE_NORMALE"][()]
        assert (np.abs(force_w) > 1.0).sum() > 50  # the choc works, for a while
        np.testing.assert_allclose(force_g, force_w, rtol=0, atol=1e-9 * np.abs(force_w).max())
        whole = [n.decode() if isinstance(n, bytes) else str(n)
                 for n in concepts["WHOLE/node_names"][()]]
        skeleton = [n.decode() if isinstance(n, bytes) else str(n)
                    for n in concepts["SKEL/node_names"][()]]
        for field in ("DEPL", "VITE", "ACCE"):
            for node, twin in SKELETON.items():
                a = _values(concepts, "PHYS_W", field, node, whole, "NUM_W")
                restored = concepts[f"PHYS_G/{field}"][()]
                # the skeleton numbering: per node its DX, DY, DZ (DIS_T), nodes in order
                assert restored.shape[1] == 3 * len(skeleton)
                b = restored[:, 3 * skeleton.index(twin)]
                np.testing.assert_allclose(b, a, rtol=0, atol=1e-9 * np.abs(a).max())
