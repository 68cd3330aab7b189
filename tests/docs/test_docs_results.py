"""docs/results.md: its examples run as written, on the files the decks write, and its
tables are whole (no table cut in two; every concept type the decks store has a row)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import h5py
import pytest
from support.decks import copied_case

from ressort.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
PAGE = (ROOT / "docs" / "results.md").read_text(encoding="utf-8")
EXAMPLES = re.findall(r"```python\n(.*?)```", PAGE, flags=re.S)
CASES = ("sdnd111a", "periodic_bounce", "mass_spring_1dof", "beam_euler_cantilever",
         "history_functions")


@pytest.fixture(scope="module")
def folder(tmp_path_factory) -> Path:
    """A folder laid out as the examples expect: ``decks/<case>.h5``."""
    here = tmp_path_factory.mktemp("results")
    for case in CASES:
        export = copied_case(ROOT / "decks" / f"{case}.export", here / "cases")
        assert main(["run", str(export), "--quiet", "--out", str(here / "decks")]) == 0
    return here


def test_the_page_has_examples():
    assert len(EXAMPLES) >= 4


@pytest.mark.parametrize("number", range(len(EXAMPLES)))
def test_each_example_runs_as_written(folder, number):
    script = folder / f"example{number}.py"
    script.write_text(EXAMPLES[number], encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], cwd=folder, capture_output=True,
                          text=True, timeout=300)
    assert done.returncode == 0, f"example {number}:\n{EXAMPLES[number]}\n{done.stderr}"


def test_no_table_is_cut_in_two():
    lines = PAGE.splitlines()
    for i in range(1, len(lines) - 1):
        if not lines[i].strip():
            assert not (lines[i - 1].startswith("|") and lines[i + 1].startswith("|")), (
                f"a blank line cuts the table at line {i + 1}")


def test_every_concept_type_the_decks_store_has_a_row(folder):
    types = set()
    for results in (folder / "decks").glob("*.h5"):
        with h5py.File(results) as file:
            types |= {group.attrs["type"] for group in file["concepts"].values()}
    assert {"tran_gene", "dyna_trans", "mater", "cham_mater"} <= types
    missing = [t for t in sorted(types) if not re.search(rf"^\| `{t}`", PAGE, flags=re.M)]
    assert missing == []


def test_the_mesh_format_page_says_med_meshes_are_read():
    page = (ROOT / "docs" / "mail_format.md").read_text(encoding="utf-8")
    assert "is not read" not in page and "FORMAT='MED'" in page
    assert "FORMAT='MED'" in (ROOT / "decks" / "beam_med_tube.comm").read_text()
