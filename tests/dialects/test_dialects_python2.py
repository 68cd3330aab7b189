"""Python 2 decks: the pre-pass (text → Python 3, positions kept) and integer division.

Each construct of dialects.md §3 is rewritten to the Python 3 that means the same, the
Python 3 text is left alone, every later diagnostic still points at the user's Python 2
text, and ``a / b`` between integers floors as Python 2 did (``--python 3``: it does
not, and Python 2 syntax is refused).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort.base.diagnostics import DeckError
from ressort.commands.context import RunOptions
from ressort.dialects import DialectOptions, parse_deck, rewrite, upgrade_text
from ressort.dialects.division import integer_names
from ressort.dialects.python2 import TEXT_RULES, prepass
from ressort.interpreter.pipeline import check_deck, run_deck
from ressort.syntax.parser import parse

DECKS = Path(__file__).resolve().parents[2] / "decks"
PYTHON3 = DialectOptions(python=3)


@pytest.mark.parametrize("rule", TEXT_RULES, ids=lambda r: r.name)
def test_text_rule_example(rule):
    done = prepass(rule.before)
    assert done.text == rule.after
    assert set(done.fired) == {rule.name}
    parse(done.text)  # Python 3 now
    assert prepass(rule.after).text == rule.after  # and left alone


@pytest.mark.parametrize("before, after", [
    ("print\n", "print()\n"),
    ("print x,\n", "print(x, end=' ')\n"),
    ("print (a), b\n", "print((a), b)\n"),
    ("print -x\n", "print(-x)\n"),
    ("if N: print 'n', N\n", "if N: print('n', N)\n"),
    ("for i in range(2):\n    print i  # comment\n",
     "for i in range(2):\n    print(i)  # comment\n"),
    ("X = 1; print X\n", "X = 1; print(X)\n"),
    ("print 'a', (1,\n         2)\n", "print('a', (1,\n         2))\n"),
    ("try:\n    pass\nexcept (KeyError, ValueError), e:\n    pass\n",
     "try:\n    pass\nexcept (KeyError, ValueError) as e:\n    pass\n"),
    ("try:\n    pass\nexcept KeyError,err:\n    pass\n",
     "try:\n    pass\nexcept KeyError as err:\n    pass\n"),
    ("print >>f, 'a', b\n", "print('a', b, file=f)\n"),
    ("print 'a %s'\\\n      % (x)\n", "print('a %s'\\\n      % (x))\n"),
    ("A = 00\nB = 010\nC = 0x1FL\n", "A = 00\nB = 0o10\nC = 0x1F\n"),
    ("L = u'\\N{DEGREE SIGN}' + r'\\N' + '\\\\N' + '\\u00e9'\n",
     "L = u'\\N{DEGREE SIGN}' + r'\\N' + '\\\\N' + '\\\\u00e9'\n"),
    ("L = ur'\\d'\n", "L = r'\\d'\n"),
    ("xrange = 3\nY = xrange\n", "xrange = 3\nY = xrange\n"),  # the deck's own name
])
def test_prepass_cases(before, after):
    assert prepass(before).text == after
    parse(after)


@pytest.mark.parametrize("text", [
    "print(x)\n", "print('a', b)\n", "print = 3\n", "X.print = 2\n",
    "try:\n    pass\nexcept KeyError as e:\n    pass\n", "S = 'a\\nb' + \"it's\"\n",
    "if a != b:\n    pass\n",
])
def test_python3_text_is_left_alone(text):
    assert not prepass(text).changed


def test_every_modern_deck_of_the_repository_is_left_alone():
    for deck in ("sdnd111a", "chain_2dof", "choc_bounce", "free_vibration_film",
                 "mass_spring_1dof", "two_masses_choc", "sdnd111_2002", "sdnd111_1995"):
        assert not prepass((DECKS / f"{deck}.comm").read_text(encoding="utf-8")).changed


def test_diagnostics_point_at_the_python2_text():
    text = ("DEBUT()\n"
            "print 'x', 1\n"
            "T = DEFI_LIST_REEL(VALE=(0., 1.), NOPE=1)\n"
            "print 'y'; Z = )\n")
    with pytest.raises(DeckError) as error:
        parse_deck(text, "p.comm")
    syntax = error.value.diagnostics[0]
    assert syntax.code.startswith("E-SYNTAX") and (syntax.span.line, syntax.span.col) == (4, 16)
    fixed = text.replace("Z = )", "U = DEFI_LIST_REEL(VALE=(0., 1.), NOPE=1)")
    module, before = parse_deck(fixed, "p.comm")
    modern, notes = rewrite(module, prelude=before)
    assert modern.source == fixed
    from ressort import catalog

    unknown = [d for d in catalog.validate(modern) if d.code == "E-CATALOG-UNKNOWN-KEYWORD"]
    assert [(d.span.line, d.span.col) for d in unknown] == [(3, 35), (4, 46)]
    prints = [n for n in notes if "py2-print" in n.message]
    assert len(prints) == 1 and prints[0].span.line == 2 and "also at p.comm:4:1" in \
        prints[0].notes


def test_python3_mode_refuses_python2_syntax():
    with pytest.raises(DeckError) as error:
        parse_deck("print 'x'\n", "p.comm", PYTHON3)
    assert error.value.diagnostics[0].code == "E-PY2"


# ----------------------------------------------------------------------------- division


def _names(text: str) -> set[str]:
    return integer_names(parse(text))


def test_integer_inference():
    assert _names("N = 50\nM = N*2 + 1\nK = len(L)\nI = int(X)\nH = N/2\n") == \
        {"N", "M", "K", "I", "H"}
    assert _names("N = 50\nN = 2.5\n") == set()  # one float assignment: unknown
    assert _names("for I in range(3):\n    pass\n") == {"I"}
    assert _names("for I in (1, 2):\n    pass\n") == set()
    assert _names("N = 1\nN += 1\nP = N ** 2\nQ = N ** -1\n") == {"N", "P"}
    assert _names("def F(N):\n    return N\nN = 3\n") == set()  # N is also a parameter
    assert _names("A, B = 1, 2\nC = True\n") == set()


@pytest.mark.parametrize("before, after", [
    ("X = 1/2\n", "X = 1//2\n"),
    ("N = 7\nX = N / 2\n", "N = 7\nX = N // 2\n"),
    ("X = (1 + 2)/(3)\n", "X = (1 + 2)//(3)\n"),
    ("X = 1./2\nY = 1/2.\nZ = A/2\n", "X = 1./2\nY = 1/2.\nZ = A/2\n"),
    ("X = 1 / \\\n    2  # 1/2 here\n", "X = 1 // \\\n    2  # 1/2 here\n"),
])
def test_division_rule(before, after):
    out, notes = upgrade_text(before, "d.comm")
    assert out == after
    warned = [n for n in notes if n.code == "W-PY2-DIVISION"]
    assert len(warned) == (1 if before.startswith(("X = 1/2", "X = 1 /")) else 0)
    assert upgrade_text(before, "d.comm", options=PYTHON3)[0] == before


def _run(tmp_path: Path, text: str, python: int):
    deck = tmp_path / "div.comm"
    deck.write_text(text, encoding="utf-8")
    return run_deck(deck, {}, tmp_path / f"div{python}.h5", options=RunOptions(python=python))


DYNAMIC = ("DEBUT()\n"
           "def HALF(N):\n"
           "    return N/2\n"
           "A = HALF(7)\n"
           "B = HALF(8)\n"
           "C = 1/3\n"
           "assert A == {a!r} and B == {b!r} and C == {c!r}\n"
           "FIN()\n")


def test_integer_division_follows_the_decks_python(tmp_path):
    """Python 2 (default): floors, with a located warning where Python 3 differs: at run
    time for N/2 (a parameter), at check time for the literal 1/3 (written 1//3)."""
    result = _run(tmp_path, DYNAMIC.format(a=3, b=4, c=0), 2)
    assert result.status == "ok", [m.message for m in result.messages]
    warned = [m for m in result.messages if m.code == "W-PY2-DIVISION"]
    assert len(warned) == 1 and (warned[0].span.line, warned[0].span.col) == (3, 12)
    assert "7 / 2 is 3 in Python 2" in warned[0].message and "3.5" in warned[0].message
    static = [d for d in result.check.diagnostics if d.code == "W-PY2-DIVISION"]
    assert [(d.span.line, d.span.col) for d in static] == [(6, 5)]
    assert "1/3 is 0 in Python 2" in static[0].message
    result = _run(tmp_path, DYNAMIC.format(a=3.5, b=4.0, c=1 / 3), 3)
    assert result.status == "ok", [m.message for m in result.messages]
    warned = [m for m in result.messages if m.code == "W-PY2-DIVISION"]
    assert {(m.span.line, m.span.col) for m in warned} == {(3, 12), (6, 5)}


def test_the_2008_deck_needs_python2_division():
    """Its PAS_ARCH = NSTEP/NARCH is an int only in Python 2."""
    deck = DECKS / "sdnd111_2008.comm"
    assert check_deck(deck).ok
    read_as_3 = check_deck(deck, dialect=PYTHON3)
    assert not read_as_3.ok
    assert read_as_3.diagnostics[0].code == "E-PY2"  # its print statements, first


# ----------------------------------------------------------------------------- robustness

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

PY2_SNIPPETS = st.sampled_from([
    "print ", "print >>", "except ", "raise ", ", e:", "0755", "07", "10L", "<>", "`",
    "'\\N'", "u'\\N{A}'", "ur'", "xrange(", "\n", "\n    ", "(", ")", ",", ":", ";", "'",
    '"', "#", "\\\n", "x", " ", "=", "if x: ", "try:\n", "1/2", "N/2",
])


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(PY2_SNIPPETS, max_size=30).map("".join))
def test_python2_reading_only_ever_gives_located_diagnostics(text):
    """Whatever the text, the pre-pass + parse + rewrite give a tree or DeckError, located
    in the user's text (never a traceback, never an internal-error code)."""
    try:
        module, before = parse_deck(text, "fuzz")
        rewrite(module, prelude=before)
    except DeckError as error:
        lines = text.count("\n") + 2
        for diagnostic in error.diagnostics:
            assert "INTERNAL" not in diagnostic.code, diagnostic.message
            assert diagnostic.span is not None and 1 <= diagnostic.span.line <= lines
