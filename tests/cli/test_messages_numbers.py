"""Numbers in messages read as numbers: ``0.01``, never ``np.float64(0.01)``."""

from __future__ import annotations

import h5py
import numpy as np

import ressort.interpreter.pipeline  # noqa: F401 — a run's messages are made with it loaded
from ressort.cli.main import main


def test_a_numpy_number_in_a_message_reads_as_a_number():
    assert f"{np.float64(0.01)!r}" == "0.01" and repr(np.int64(3)) == "3"


def test_verbose_messages_and_the_stored_messages_show_plain_numbers(tmp_path, capsys):
    from pathlib import Path

    decks = Path(__file__).resolve().parents[2] / "decks"
    case = decks / "beam_choc_stop.export"  # an info message with a damping ratio
    assert main(["run", str(case), "--verbose", "--out", str(tmp_path)]) == 0
    err = capsys.readouterr().err
    assert "info[" in err and "np.float64" not in err and "np.int64" not in err
    [results] = tmp_path.glob("*.h5")
    with h5py.File(results) as stored:
        texts = [str(v) for name in stored["messages"] for v in
                 np.asarray(stored["messages"][name]).ravel()]
    assert texts and not any("np.float" in t or "np.int" in t for t in texts)
