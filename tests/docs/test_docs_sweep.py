"""docs/sweep: one deck × values of a Python variable, run as one suite, read back."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _sweep():
    spec = importlib.util.spec_from_file_location("sweep", ROOT / "docs" / "sweep" / "sweep.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_variant_changes_only_the_assignment(tmp_path):
    sweep = _sweep()
    original = sweep.DECK.read_text()
    [deck] = sweep.write_variants(tmp_path, gaps_mm=(2.5,))
    changed = [(a, b) for a, b in zip(original.splitlines(), deck.read_text().splitlines(),
                                      strict=True) if a != b]
    assert changed == [("gap = 0.005", "gap = 0.0025")]
    assert deck.with_suffix(".mail").exists()
    with pytest.raises(SystemExit):
        sweep.with_value(original, "no_such_variable", 1.0)


def test_the_sweep_runs_as_one_suite_and_follows_the_closed_form(tmp_path):
    """Run here with --jobs (the page runs it on a LocalCluster: the scheduler path is
    tested by tests/test_suite_parallel.py, on the same records)."""
    sweep = _sweep()
    decks = sweep.write_variants(tmp_path, gaps_mm=(2.0, 10.0))
    rows = sweep.amplitudes(sweep.run_suite(decks, None, 2))
    assert [gap for gap, _, _ in rows] == [2.0, 10.0]
    for gap, value, _ in rows:
        omega = 2 * math.pi * sweep.closed_form_frequency(gap * 1e-3)
        assert value == pytest.approx(sweep.V0 / omega, rel=1e-5)
    assert rows[0][1] < rows[1][1] < 0  # a thinner film: more added mass, a larger |X|
