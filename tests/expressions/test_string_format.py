"""str.format in a deck (dialect_modern.md §3.2: 'CAS A {0}'.format(k)): plain fields
with bounded specs; fields that reach into a value and huge widths are refused."""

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


def test_plain_fields_format_as_python_does(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
assert 'CAS A {0}'.format(3) == 'CAS A 3'
assert '{}-{}'.format('N', 12) == 'N-12'
assert '{x:>7.3f}|{0:03d}'.format(5, x=2.5) == '  2.500|005'
assert '{{literal}} {0!r}'.format('a') == "{literal} 'a'"
FIN()
""")
    assert result.status == "ok", [d.message for d in errors(result)]


@pytest.mark.parametrize("call, words", [
    ("'{0.__class__}'.format(1)", "reaches into"),
    ("'{0[0]}'.format([1])", "reaches into"),
    ("'{:{w}}'.format(1, w=5)", "nested"),
    ("'{:>99999999}'.format(1)", "too large"),
    ("'{1}'.format(1)", "out of range"),
    ("'{'.format(1)", "format"),
])
def test_what_a_format_may_not_do_is_a_located_error(tmp_path: Path, call: str,
                                                       words: str) -> None:
    result = run_text(tmp_path, f"DEBUT()\nx = {call}\nFIN()\n")
    assert result.status == "error"
    [error] = errors(result)
    assert error.code == "E-EVAL" and error.span.line == 2 and words in error.message
