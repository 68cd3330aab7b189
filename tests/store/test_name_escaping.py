"""Names from the deck that are not valid HDF5 paths are escaped, not refused."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest

from ressort.base.concepts import Table
from ressort.store.hdf5 import ResultsStore
from ressort.store.lowlevel import escape_name, unescape_name

AWKWARD = ["", ".", "..", "/", "A/B", "A", "%", "%2E", "%25", "a\x00b", "DX", "é/è", "..."]


@pytest.mark.parametrize("name", AWKWARD)
def test_escape_gives_a_valid_link_name_and_back(name: str) -> None:
    escaped = escape_name(name)
    assert escaped not in ("", ".", "..") and "/" not in escaped and "\x00" not in escaped
    assert unescape_name(escaped) == name


def test_escape_is_one_to_one() -> None:
    assert len({escape_name(n) for n in AWKWARD}) == len(AWKWARD)


def test_ordinary_names_are_stored_as_they_are() -> None:
    for name in ("MASSES", "INST", "N_1", "GROUP-A", "x.y"):
        assert escape_name(name) == name


def test_a_table_with_awkward_column_names_is_stored(tmp_path: Path) -> None:
    names = ["", ".", "..", "/", "A/B", "A"]
    table = Table(columns=list(names), types=dict.fromkeys(names, "R"),
                  rows=[{n: float(k) + 0.5 * i for k, n in enumerate(names)} for i in (0, 1)])
    with ResultsStore(tmp_path / "r.h5") as store:
        store.put("T", table)
        store.close("ok")
    with h5py.File(tmp_path / "r.h5", "r") as results:
        group = results["concepts/T"]
        assert [str(c) for c in group["columns"].asstr()[...]] == names
        stored = {unescape_name(k): group["cells"][k][...] for k in group["cells"]}
    assert set(stored) == set(names)
    for number, name in enumerate(names):
        np.testing.assert_array_equal(stored[name], [number, number + 0.5])
