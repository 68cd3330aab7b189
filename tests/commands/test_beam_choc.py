"""decks/beam_choc_stop against its independent solution (tests/beam_choc_reference.py):
the reference values written in the deck are what DOP853 gives on the deck's own modal
system, and the deck's EULER run agrees with them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support.beam_choc_reference import solve

from ressort.formats.export import read_export
from ressort.interpreter.pipeline import run_deck

DECK = Path(__file__).resolve().parents[2] / "decks" / "beam_choc_stop.export"


@pytest.mark.slow
def test_the_deck_reference_values_are_the_fine_step_solution(tmp_path):
    case = read_export(DECK)
    result = run_deck(case.comm, case.units, tmp_path / "choc.h5")
    assert result.status == "ok"
    reference = solve(tmp_path / "choc.h5")
    written = [t.expected for t in result.tests if t.reference == "SOURCE_EXTERNE"]
    computed = [t.value for t in result.tests if t.reference == "SOURCE_EXTERNE"]
    assert len(written) == len(reference) == 6
    np.testing.assert_allclose(written, reference, rtol=1e-7)
    np.testing.assert_allclose(computed, reference, rtol=1e-4)
    assert np.abs(reference).max() > 0.002  # it does hit the stop (gap 2 mm)
