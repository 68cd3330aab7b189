"""The parser's own LALR loop (``parser._Driver``) against Lark's: same AST, spans
included, on every deck of decks/ and on constructs of every kind; syntax errors still
come out as Lark's loop reports them."""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort.base.diagnostics import DeckError
from ressort.syntax import parser

DECKS = sorted((Path(__file__).resolve().parents[2] / "decks").glob("*.comm"))
SNIPPETS = [
    "a = -1 + 2 * 3 ** -4 // 5 % 6 - (7 if x else 8)\n",
    "b = [i for i in range(3) if i > 0], {'k': (1,), 2: [3]}, {4, 5}\n",
    "def f(x, y=2, *args, **kw):\n    return lambda z: x + z\n",
    "for i, j in enumerate([0.1, .2e-3]):\n    if i and not j or i < j <= 3:\n        pass\n"
    "    elif i is not None:\n        del j\n    else:\n        continue\n",
    "M = DEFI_GROUP(reuse=M, MAILLAGE=M, CREA_GROUP_MA=_F(NOM='T', TOUT='OUI'),)\n",
    "s = 'a' 'b' \"c\" '''d\ne''' r'\\x'\nassert s, s[1:2:-1]\n",
    "x = y = f(*a, **k)[0].b\nx += 1; y -= 2\n",
]


def _through_lark(monkeypatch, text: str):
    def refuse(tokens, start):
        raise parser._NoAction

    with monkeypatch.context() as patch:
        patch.setattr(parser._get_machinery().driver, "parse", refuse)
        return parser._parse(text, "t.comm", fast=False)


def _outcome(parse, text: str) -> str:
    """The AST, or the diagnostics of a deck this parser refuses (a Python 2 deck goes
    through the dialect pre-pass before the parser; alone, both loops refuse it alike)."""
    try:
        return repr(parse(text))
    except DeckError as error:
        return repr([(d.code, d.message, d.span) for d in error.diagnostics])


@pytest.mark.parametrize("text", SNIPPETS + [d.read_text("latin-1") for d in DECKS])
def test_the_driver_builds_the_ast_lark_builds(monkeypatch, text):
    ours = _outcome(lambda t: parser._parse(t, "t.comm", fast=False), text)
    assert ours == _outcome(lambda t: _through_lark(monkeypatch, t), text)


def test_expressions_go_through_the_driver_too(monkeypatch):
    ours = parser.parse_expression("AMPL*sin(OMEGA*INST) ", "t.comm", 3, 9)
    with monkeypatch.context() as patch:
        patch.setattr(parser._get_machinery().driver, "parse",
                      lambda tokens, start: (_ for _ in ()).throw(parser._NoAction()))
        assert repr(parser.parse_expression("AMPL*sin(OMEGA*INST) ", "t.comm", 3, 9)) \
            == repr(ours)
    assert ours.span.line == 3 and ours.span.col == 9


@pytest.mark.parametrize("text, line", [("x = 1\nx = (1 +\n", 2), ("f(a b)\n", 1),
                                         ("\n\nx = = 1\n", 3)])
def test_a_syntax_error_is_reported_at_its_place(text, line):
    with pytest.raises(DeckError) as caught:
        parser.parse(text, "t.comm")
    diagnostic = caught.value.diagnostics[0]
    assert diagnostic.code.startswith("E-")
    assert diagnostic.code.startswith("E-SYNTAX") and diagnostic.span.line == line
