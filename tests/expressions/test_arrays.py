"""The numpy subset, methods of a deck's values, item assignment and del, run in decks.

Expected values are worked by hand (closed forms), not by running numpy the same way.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ressort.expressions import arrays
from ressort.interpreter.pipeline import check_deck, run_deck


def run_text(tmp_path: Path, text: str):
    deck = tmp_path / "deck.comm"
    deck.write_text(text)
    return run_deck(deck, {}, tmp_path / "deck.h5")


def errors(result) -> list:
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def test_array_arithmetic_reductions_and_conditions(tmp_path: Path) -> None:
    # t = 0, 0.5, ..., 2: sin(pi t) = 0, 1, 0, -1, 0; cumsum(t)[-1] = 5; sum(t**2) = 7.5
    result = run_text(tmp_path, """DEBUT()
import numpy as NP
t = NP.array([0.5 * i for i in range(5)])
s = NP.sin(NP.pi * t)
assert NP.abs(s[1] - 1.) < 1e-15 and NP.abs(s[3] + 1.) < 1e-15
assert NP.cumsum(t)[4] == 5.
assert NP.sum(t ** 2) == 7.5
assert NP.sqrt(NP.sum((t - 1.) ** 2) / 5.) == (0.5) ** 0.5
above = t >= 1.
assert len(NP.nonzero(above)[0]) == 3 and NP.nonzero(above)[0][0] == 2
z = NP.zeros(5)
z[1:5] = t[0:4]
assert z[4] == 1.5 and z[0] == 0.
ramp = 0.5 * (t - 1. + NP.abs(t - 1.))
assert ramp[4] == 1. and ramp[1] == 0.
L = DEFI_LIST_REEL(VALE=NP.cumsum(t))
T = DEFI_LIST_REEL(VALE=t)
F = DEFI_FONCTION(NOM_PARA='INST', VALE_PARA=T, VALE_FONC=L)
TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=2., VALE_CALC=5., VALE_REFE=5.,
                        REFERENCE='ANALYTIQUE', PRECISION=1.E-14))
FIN()
""")
    assert result.status == "ok", errors(result)


def test_arrays_of_different_lengths_are_joined(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
import numpy as NP
j = NP.concatenate([NP.zeros(2), NP.ones(3)])
assert len(j) == 5 and NP.sum(j) == 3. and NP.sum([1., 2.]) == 3.
assert NP.diff(j)[1] == 1. and len(NP.diff(j, 2)) == 3
FIN()
""")
    assert result.status == "ok", errors(result)


def test_boolean_arrays_subtract_as_the_numpy_of_2013_did(tmp_path: Path) -> None:
    # b = F F T T F: b[1:] - b[:-1] is the exclusive or F T F T (numpy < 1.9)
    result = run_text(tmp_path, """DEBUT()
import numpy as NP
b = NP.array([0., 0., 1., 1., 0.]) >= 0.5
x = b[1:5] - b[0:4]
changes = NP.nonzero(x)[0]
assert len(changes) == 2 and changes[0] == 1 and changes[1] == 3
assert (-b)[0] and not (-b)[2]
FIN()
""")
    assert result.status == "ok", errors(result)


def test_lists_grow_sort_and_take_items(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
L = []
for v in (3., 1., 2.):
    L.append(v)
L.sort()
DS = [None] * 3
DS[1] = L[2]
DS[0:1] = [7, 8]
d = {}
d['a'] = 1
del d['a']
tmp = [1, 2]
del tmp
assert L == [1., 2., 3.] and DS == [7, 8, 3., None] and d == {}
assert len(L) / 2 == 1
FIN()
""")
    assert result.status == "ok", errors(result)


def test_a_deleted_name_is_gone(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\nx = 1\ndel x\ny = x\nFIN()\n")
    assert [d.code for d in errors(result)] == ["E-NAME-UNDEFINED"]


@pytest.mark.parametrize("line, code", [
    ("x = NP.load('f.npy')", "E-NUMPY"),
    ("x = NP.lib", "E-NUMPY"),
    ("x = NP.linalg.lstsq", "E-NUMPY"),
    ("from numpy import fromfile", "E-NUMPY"),
    ("import numpy.random", "E-NUMPY"),
    ("x = NP.zeros(3).tofile", "E-NOT-SUPPORTED"),
])
def test_numpy_names_outside_the_list_are_refused_by_the_check(tmp_path: Path, line: str,
                                                               code: str) -> None:
    deck = tmp_path / "deck.comm"
    deck.write_text(f"DEBUT()\nimport numpy as NP\n{line}\nFIN()\n")
    found = [d for d in check_deck(deck).diagnostics if d.is_error]
    assert [d.code for d in found] == [code] and found[0].span.line == 3, found


@pytest.mark.parametrize("line", [
    "x = NP.zeros(10 ** 8)",
    "x = NP.ones((10 ** 4, 10 ** 4))",
    "x = NP.arange(0., 1., 1.e-9)",
    "a = NP.zeros(10 ** 5)\nb = a.reshape(10 ** 5, 1) + a",  # a broadcast outer sum
    "x = NP.array(['a', 'b'])",
    "x = NP.array([NP])",
    "x = NP.zeros(3, dtype=object)",
    "x = NP.zeros(4)\nx.tofile('f')",
    "a = NP.zeros(10 ** 6)\nb = NP.concatenate([a] * 20)",  # 2e7 items joined
    "x = NP.sum([1., None])",
    "x = NP.diff(NP.zeros(3), 10 ** 9)",  # numpy would loop a billion times
])
def test_arrays_beyond_the_caps_or_of_objects_are_refused_at_their_line(
        tmp_path: Path, line: str) -> None:
    result = run_text(tmp_path, f"DEBUT()\nimport numpy as NP\n{line}\nFIN()\n")
    assert result.status == "error"
    (error,) = errors(result)
    assert error.code in ("E-EVAL", "E-NOT-SUPPORTED")
    assert error.span.line == 2 + line.count("\n") + 1


def test_items_of_concepts_cannot_be_assigned(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\nL = DEFI_LIST_REEL(VALE=(1., 2.))\nL[0] = 3.\n"
                                "FIN()\n")
    (error,) = errors(result)
    assert error.code == "E-EVAL" and error.span.line == 3


def test_getvectjev_gives_abscissae_then_ordinates(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
F = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 10., 1., 20., 2., 30.))
v = aster.getvectjev('F                  .VALE        ')
assert list(v) == [0., 1., 2., 10., 20., 30.]
FIN()
""")
    assert result.status == "ok", errors(result)


@pytest.mark.parametrize("line", ["v = aster.getvectjev('L                  .VALE')",
                                  "v = aster.getvectjev('F                  .PROL')",
                                  "v = aster.getcolljev('F')"])
def test_getvectjev_reads_nothing_else(tmp_path: Path, line: str) -> None:
    result = run_text(tmp_path, "DEBUT()\nL = DEFI_LIST_REEL(VALE=1.)\n"
                      "F = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 1., 2.))\n"
                      f"{line}\nFIN()\n")
    (error,) = errors(result)
    assert error.code == "E-NOT-SUPPORTED" and error.span.line == 4


def test_the_module_view_hands_out_no_real_module() -> None:
    assert not hasattr(arrays.NUMPY, "__dict__")
    assert all(not isinstance(v, type(math)) for v in arrays.NUMPY.names.values())
    with pytest.raises(AttributeError):
        arrays.module_attribute(arrays.NUMPY, "save")


def test_docs_list_every_name_a_deck_may_use() -> None:
    from ressort.expressions import methods

    page = (Path(__file__).resolve().parents[2] / "docs" / "language.md").read_text()
    names = set(arrays.FUNCTIONS) | set(arrays.CONSTANTS) | set(arrays.LINALG) | \
        arrays.ARRAY_ATTRIBUTES | methods.ALL_METHODS
    missing = sorted(name for name in names if f"`{name}`" not in page)
    assert not missing, missing


def test_a_command_result_goes_into_an_item_of_a_list(tmp_path: Path) -> None:
    # DS[k] = DEFI_LIST_REEL(...): the list holds the concepts, each read back later
    result = run_text(tmp_path, """DEBUT()
DS = [None] * 3
for k in range(3):
    DS[k] = DEFI_LIST_REEL(VALE=(0., 1. + k))
F = DEFI_FONCTION(NOM_PARA='INST', VALE_PARA=DS[0], VALE_FONC=DS[2])
TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=0.5, VALE_CALC=1.5, VALE_REFE=1.5,
                        REFERENCE='ANALYTIQUE', PRECISION=1.E-14))
FIN()
""")
    assert result.status == "ok", errors(result)
    assert items_named_in_results(result)


def items_named_in_results(result) -> bool:
    """The items' concepts are named DS[0]... in the results, not deck variables."""
    import h5py

    with h5py.File(result.results_path, "r") as results:
        return {"DS[0]", "DS[1]", "DS[2]"} <= set(results["concepts"])


def test_a_comparison_evaluates_each_operand_once(tmp_path: Path) -> None:
    # a deck function counting its calls: one comparison, one call
    result = run_text(tmp_path, """DEBUT()
calls = []
def side():
    calls.append(1)
    return 2
ok = 1 < side()
assert ok and len(calls) == 1
import numpy as NP
b = NP.zeros(2) < side()
assert len(calls) == 2 and b[0] and b[1]
FIN()
""")
    assert result.status == "ok", errors(result)
