"""The builtins map and filter in a deck (dialect_modern.md §3.1, §3.5): both give lists,
in Python 2 and 3 decks alike, over bounded iterables; bad calls are located errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort.interpreter.pipeline import run_deck


def run_text(tmp_path: Path, text: str):
    deck = tmp_path / "deck.comm"
    deck.write_text(text)
    return run_deck(deck, {}, tmp_path / "out" / "deck.h5")


def errors(result) -> list:
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def test_map_and_filter_give_lists(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
def hardening(p):
    return 200. + 1000. * p
stress = list(map(hardening, [0., 0.01, 0.02]))
assert stress == [200., 210., 220.]
bare = map(hardening, (0.1,))
assert bare == [300.]
pairs = list(map(max, [1, 7, 3], [4, 2, 9]))
assert pairs == [4, 7, 9]
kept = list(filter(None, [0, 3, 0., 5]))
assert kept == [3, 5]
def positive(x):
    return x > 0
assert filter(positive, [-2, 2, -1, 1]) == [2, 1]
FIN()
""")
    assert result.status == "ok", [d.message for d in errors(result)]


@pytest.mark.parametrize("call", ["map(abs)", "map(abs, 3)", "filter(abs, 1.5)"])
def test_a_bad_map_or_filter_is_a_located_error(tmp_path: Path, call: str) -> None:
    result = run_text(tmp_path, f"DEBUT()\nx = {call}\nFIN()\n")
    assert result.status == "error"
    [error] = errors(result)
    assert error.code == "E-EVAL" and error.span.line == 2


def test_map_is_bounded_like_the_other_builtins(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\nx = list(map(abs, range(10**9)))\nFIN()\n")
    assert result.status == "error"
    assert [e.code for e in errors(result)] == ["E-EVAL"]
