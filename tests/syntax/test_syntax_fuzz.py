"""Property: whatever the text, the parser returns a tree or located diagnostics.

Arbitrary text, deck-like alphabets and random edits of a valid deck must never raise
anything but DeckError, and every diagnostic must carry a code and a span inside the
text. (An E-SYNTAX-INTERNAL diagnostic would mean a bug: it is counted as a failure.)
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ressort.base.diagnostics import DeckError
from ressort.syntax.parser import parse, parse_expression

VALID_DECK = """\
DEBUT(CODE=_F(NOM='FUZZ'))
MESH = DEFI_GROUP(reuse=MESH, MAILLAGE=MESH,
                  CREA_GROUP_MA=_F(NOM='ALL', TOUT='OUI'),)
K = 24674.E0 * (1. + .5) ** -2
F = FORMULE(NOM_PARA='INST', VALE='''A*sin(W*INST)''')
for i, k in enumerate([1.E-5, 2e10]):
    if i > 0 and not k:
        L = [v for v in (k,) if v]
    else:
        D = {'a': i, **{}}
def f(x, y=2, *a, **kw):
    return x if y else None
TEST_RESU(RESU=(_F(VALE_CALC=-0.9996E-6, PRECISION=1.E-3), ), **D)
FIN()
"""

DECK_ALPHABET = st.sampled_from(list("()[]{}'\"#\\\n\t :;,.=+-*/<>!@%^&|~`?_aEFIxyz019"))
SNIPPETS = st.sampled_from(["if ", "else:", "elif", "lambda", " not ", "yield", "print ",
                            "'''", '"""', "\n    ", "\n\t", "0777", "for x in y:", "def ",
                            "class ", ":=", "**", "_F(", "),", "\r\n", "\x00", "\u00e9"])

_SETTINGS = settings(max_examples=150, deadline=None,
                     suppress_health_check=[HealthCheck.too_slow])


def check(text: str, expression: bool = False) -> None:
    try:
        if expression:
            parse_expression(text, "fuzz")
        else:
            parse(text, "fuzz")
    except DeckError as error:
        assert error.diagnostics
        lines = text.replace("\r\n", "\n").replace("\r", "\n").count("\n") + 2
        for diagnostic in error.diagnostics:
            assert diagnostic.code.startswith("E-")
            assert diagnostic.code != "E-SYNTAX-INTERNAL", diagnostic.message
            assert diagnostic.span is not None and diagnostic.span.file == "fuzz"
            assert 1 <= diagnostic.span.line <= lines
            assert diagnostic.span.col >= 1 and diagnostic.message


@_SETTINGS
@given(st.text())
def test_arbitrary_text(text):
    check(text)


@_SETTINGS
@given(st.text())
def test_arbitrary_text_as_an_expression(text):
    check(text, expression=True)


@_SETTINGS
@given(st.lists(st.one_of(DECK_ALPHABET, SNIPPETS), max_size=60).map("".join))
def test_deck_like_text(text):
    check(text)


@_SETTINGS
@given(st.data())
def test_random_edits_of_a_valid_deck(data):
    text = VALID_DECK
    for _ in range(data.draw(st.integers(1, 4))):
        position = data.draw(st.integers(0, len(text)))
        action = data.draw(st.sampled_from(["delete", "insert", "replace"]))
        piece = data.draw(st.one_of(DECK_ALPHABET, SNIPPETS))
        if action == "delete":
            text = text[:position] + text[position + 1:]
        elif action == "insert":
            text = text[:position] + piece + text[position:]
        else:
            text = text[:position] + piece + text[position + len(piece):]
    check(text)


def test_the_valid_deck_is_valid():
    module = parse(VALID_DECK)
    assert len(module.body) == 8
