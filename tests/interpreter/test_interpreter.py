"""The interpreter's safe subset: what runs, what is refused (before running), and how."""

from __future__ import annotations

from pathlib import Path

import h5py
import pytest

from ressort.interpreter.pipeline import check_deck, run_deck


def run_text(tmp_path: Path, text: str):
    deck = tmp_path / "deck.comm"
    deck.write_text(text)
    return run_deck(deck, {}, tmp_path / "deck.h5")


def errors(result) -> list:
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def test_arithmetic_loops_functions_and_comprehensions(tmp_path: Path) -> None:
    result = run_text(tmp_path, """
DEBUT()
def square(x, offset=0.):
    return x * x + offset
total = 0
for i in range(1, 4):
    total += square(i)
if total > 100:
    total = -1
elif total == 14:
    total = total * 2
else:
    total = 0
values = [square(v, offset=1.) for v in (1., 2.) if v > 0]
a, b = values
OMEGA = 2. * pi * 3.876
L = DEFI_LIST_REEL(VALE=(0., a + b + cos(0.) + abs(-1) + max(1, 2) + int(2.7), total))
F = FORMULE(NOM_PARA='X', VALE='X * OMEGA')
TEST_FONCTION(VALEUR=(
    _F(FONCTION=F, VALE_PARA=1., VALE_CALC=OMEGA),
    _F(FONCTION=F, VALE_PARA=2., VALE_CALC=2. * 2. * pi * 3.876),
))
assert total == 28, 'loop'
print('total is', total)
FIN()
THIS_IS_IGNORED_AFTER_FIN(X=1)
""")
    assert result.status == "ok", errors(result)
    assert len(result.tests) == 2
    assert any(d.code == "I-PRINT" and "total is 28" in d.message for d in result.messages)


@pytest.mark.parametrize("snippet, words", [
    ("while x < 3:\n    x += 1\n", "'while'"),
    ("f = lambda x: x\n", "lambda"),
    ("try:\n    x = 1\nexcept:\n    x = 2\n", "'try'"),
    ("class A:\n    pass\n", "class"),
    ("x = x.__class__\n", "attribute"),
    ("x = f'{1}'\n", "f-string"),
    ("with x:\n    pass\n", "'with'"),
])
def test_constructs_outside_the_subset_are_reported_before_running(
        tmp_path: Path, snippet: str, words: str) -> None:
    deck = tmp_path / "deck.comm"
    deck.write_text("DEBUT()\nx = 1\n" + snippet + "FIN()\n")
    checked = check_deck(deck)
    (diagnostic,) = [d for d in checked.diagnostics if d.code == "E-NOT-SUPPORTED"]
    assert words in diagnostic.message
    assert diagnostic.span.line == 3 and diagnostic.hint


@pytest.mark.parametrize("text, code, line", [
    ("DEBUT()\nx = 1 / 0\nFIN()\n", "E-EVAL", 2),
    ("DEBUT()\nx = 1\nassert x == 2, 'x must be 2'\nFIN()\n", "E-ASSERT", 3),
    ("DEBUT()\nimport subprocess\nFIN()\n", "E-NOT-SUPPORTED", 2),
    ("DEBUT()\nx = [1, 2][5]\nFIN()\n", "E-EVAL", 2),
    ("DEBUT()\nx = 10 ** 10 ** 10\nFIN()\n", "E-EVAL", 2),
])
def test_runtime_errors_are_diagnostics_at_their_line(tmp_path: Path, text: str, code: str,
                                                       line: int) -> None:
    result = run_text(tmp_path, text)
    assert result.status == "error"
    (error,) = errors(result)
    assert error.code == code and error.span.line == line


def test_undefined_name_suggests_the_close_one(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\nOMEGA = 2.\nL = DEFI_LIST_REEL(VALE=(OMEGAA,))\nFIN()\n")
    (error,) = errors(result)
    assert error.code == "E-NAME-UNDEFINED" and "OMEGA" in (error.hint or "")


def test_math_imports_are_accepted(tmp_path: Path) -> None:
    result = run_text(tmp_path, "from math import sqrt, pi\nimport math\nDEBUT()\n"
                                "L = DEFI_LIST_REEL(VALE=(sqrt(4.), math.pi))\nFIN()\n")
    # math.pi is what real decks write: a read-only view of math's public names
    assert result.status == "ok", errors(result)


def test_loop_creates_concepts_named_by_the_deck(tmp_path: Path) -> None:
    result = run_text(tmp_path, """
DEBUT()
for step in (0.1, 0.2):
    L = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=1., PAS=step))
    F = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 0., 1., step))
    TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=0.5, VALE_CALC=step / 2.))
FIN()
""")
    assert result.status == "ok", errors(result)
    assert [round(t.expected, 3) for t in result.tests] == [0.05, 0.1]


@pytest.mark.parametrize("text, words", [
    ("def f(x):\n    return f(x)\ny = f(1)\n", "recursion"),
    ("x = [0] * 10 ** 10\n", "sequence of more than"),
    ("x = 'a' * 10 ** 10\n", "sequence of more than"),
])
def test_runaway_expressions_are_user_errors(tmp_path: Path, text: str, words: str) -> None:
    result = run_text(tmp_path, "DEBUT()\n" + text + "FIN()\n")
    (error,) = errors(result)
    assert error.code == "E-EVAL" and words in error.message


def test_a_command_assigned_with_a_trailing_comma_is_named_and_held_in_a_tuple(
        tmp_path: Path) -> None:
    """``X = CMD(...),`` (sdnl105c): Python makes X a one-item tuple; the concept is still
    named X, as the reference's supervisor names it, and a keyword taking a list takes X."""
    result = run_text(tmp_path, """
DEBUT()
L = DEFI_LIST_REEL(VALE=(0., 1., 2.)),
count = len(L)
F = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 0., 2., 4.))
G = CALC_FONCTION(COMB=_F(FONCTION=F, COEF=1.), LIST_PARA=L[0])
TEST_FONCTION(VALEUR=_F(FONCTION=G, VALE_PARA=1., VALE_CALC=2.))
assert count == 1, 'a tuple of one concept'
FIN()
""")
    assert result.status == "ok", errors(result)
    warnings = [d for d in result.messages if d.code == "W-RESULT-TUPLE"]
    assert len(warnings) == 1 and "L is a tuple" in warnings[0].message
    with h5py.File(tmp_path / "deck.h5", "r") as store:
        assert "L" in store["concepts"]


def test_a_table_cell_is_read_by_column_and_row(tmp_path: Path) -> None:
    """``TABLE['PARA', row]`` (rows from 1), as sdnl105d reads INFO_FONCTION's RMS."""
    result = run_text(tmp_path, """
DEBUT()
T = CREA_TABLE(LISTE=(_F(PARA='X', LISTE_R=(1.5, 2.5)), _F(PARA='N', LISTE_K=('a', 'b'))))
x = T['X', 2]
name = T['N', 1]
assert x == 2.5 and name == 'a', 'cells'
y = T['Y', 1]
FIN()
""")
    (error,) = errors(result)
    assert error.code == "E-TABLE-CELL" and "no column 'Y'" in error.message
    assert "X, N" in error.message


def test_python2_dict_methods_are_refused_for_their_order(tmp_path: Path) -> None:
    """iteritems() & co. (sdnl105d): Python 2 iterated a dict in its hash table's order,
    which insertion-ordered dicts do not give; refused at the check, with that reason."""
    result = run_text(tmp_path, """
DEBUT()
d = dict([(g, 0.) for g in ['ACCE', 'VITE', 'DEPL']])
values = [y for x, y in d.iteritems()]
FIN()
""")
    (error,) = errors(result)
    assert error.code == "E-NOT-SUPPORTED" and "Python 2 dict method" in error.message
