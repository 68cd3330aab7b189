"""One order of the exit statuses, from the least to the most serious: every action over
several cases (a suite in order or in parallel, ``ressort bless``) exits with the worst
of theirs by it, as docs/diagnostics.md says."""

from __future__ import annotations

import re
from pathlib import Path

from ressort.base.diagnostics import WORST_LAST, ExitStatus, seriousness, worst_status

DOCS = Path(__file__).resolve().parents[2] / "docs" / "diagnostics.md"


def test_every_status_has_one_rank() -> None:
    assert sorted(WORST_LAST) == sorted(ExitStatus)
    assert len(set(WORST_LAST)) == len(WORST_LAST)


def test_the_worst_wins_and_a_signal_outranks_everything() -> None:
    assert worst_status([]) == ExitStatus.OK
    assert worst_status([ExitStatus.NOOK, ExitStatus.OK]) == ExitStatus.NOOK
    assert worst_status([ExitStatus.USER_ERROR, ExitStatus.TIME_LIMIT]) == ExitStatus.TIME_LIMIT
    assert worst_status([ExitStatus.INTERNAL_ERROR, ExitStatus.TIME_LIMIT]) \
        == ExitStatus.INTERNAL_ERROR
    assert worst_status([ExitStatus.INTERRUPTED, ExitStatus.INTERNAL_ERROR,
                         ExitStatus.HANGUP]) == ExitStatus.INTERRUPTED


def test_a_status_of_no_rank_is_worse_than_any_known_one() -> None:
    """A worker process killed by a signal ends with a status Ressort never gives."""
    assert seriousness(-9) > seriousness(ExitStatus.INTERRUPTED)
    assert worst_status([ExitStatus.INTERRUPTED, -9]) == -9


def test_the_documented_order_is_this_one() -> None:
    text = " ".join(DOCS.read_text(encoding="utf-8").split())
    order = re.search(r"in the order ((?:\d+, )+\d+)", text)
    assert order is not None
    assert [int(s) for s in order.group(1).split(", ")] == [int(s) for s in WORST_LAST]
