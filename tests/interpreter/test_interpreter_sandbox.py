"""A deck cannot reach into the engine, and what it computes stays within bounds.

Every case here was a defect of the interpreter: a deck that changed the math module
for the rest of the process, an import or a builtin refused only half-way through a run,
an expression nested as deeply as CPython allows that ended in an internal error, and
computations that escaped the size caps. Each one must now be a located diagnostic
(exit 2) found as early as possible, or run correctly.
"""

from __future__ import annotations

import math
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ressort.commands.context import RunOptions
from ressort.dialects import DialectOptions
from ressort.interpreter.pipeline import check_deck, run_deck

ONE_DOF = Path(__file__).resolve().parents[2] / "decks" / "mass_spring_1dof"


def run_text(tmp_path: Path, text: str, name: str = "deck", python: int = 2):
    deck = tmp_path / f"{name}.comm"
    deck.write_text(text, encoding="utf-8")
    return run_deck(deck, {20: ONE_DOF.with_suffix(".mail")}, tmp_path / f"{name}.h5",
                    options=RunOptions(python=python))


def errors(result) -> list:
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def check_errors(tmp_path: Path, text: str, python: int = 2) -> list:
    deck = tmp_path / "deck.comm"
    deck.write_text(text, encoding="utf-8")
    checked = check_deck(deck, dialect=DialectOptions(python=python))
    return [d for d in checked.diagnostics if d.is_error]


# ----------------------------------------------------------------------------- math


@pytest.mark.parametrize("attack", [
    "from math import __setattr__ as S\nS('pi', 3.0)\n",
    "from math import __delattr__ as D\nD('isfinite')\n",
    "from math import __dict__ as T\n",
    "import math\nmath.__setattr__('pi', 3.0)\n",
    "import math\nS = math.__setattr__\n",
    "import math\nmath.pi = 3.0\n",
])
def test_a_deck_cannot_change_the_math_module(tmp_path: Path, attack: str) -> None:
    real_pi, real_isfinite = math.pi, math.isfinite
    found = check_errors(tmp_path, "DEBUT()\n" + attack + "FIN()\n")
    assert found and all(d.span is not None and d.span.line >= 2 for d in found), found
    result = run_text(tmp_path, "DEBUT()\n" + attack + "FIN()\n")
    assert result.status == "error"
    assert math.pi == real_pi and math.isfinite is real_isfinite
    # a later deck of the same process still sees the real pi
    later = run_text(tmp_path, "DEBUT()\nassert pi > 3.14159\nassert isfinite(1.)\nFIN()\n",
                     name="later")
    assert later.status == "ok", errors(later)


def test_a_suite_after_an_attack_still_runs_its_transient(tmp_path: Path) -> None:
    run_text(tmp_path, "DEBUT()\nfrom math import __delattr__ as D\nD('isfinite')\nFIN()\n")
    assert hasattr(math, "isfinite")


@pytest.mark.parametrize("line, words", [
    ("from math import nosuch", "nosuch"),
    ("from math import _private", "_private"),
    ("import math.nosuch", "math.nosuch"),
])
def test_only_public_names_of_math_can_be_imported(tmp_path: Path, line: str,
                                                    words: str) -> None:
    (error,) = check_errors(tmp_path, f"DEBUT()\n{line}\nFIN()\n")
    assert error.code == "E-IMPORT" and words in error.message
    assert (error.span.line, error.span.col) == (2, 1)


def test_import_math_then_attributes_is_what_real_decks_write(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
import math
import math as m
from math import sqrt, pi as PI, cos
x = math.pi
y = math.sqrt(2.)
z = m.cos(0.) + cos(math.pi) + PI - pi
assert abs(x - 3.141592653589793) < 1e-15
assert y == sqrt(2.) and z == 0.
L = DEFI_LIST_REEL(VALE=(math.e, math.pi))
F = FORMULE(NOM_PARA='X', VALE='X * math.pi')
TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=2., VALE_CALC=2. * pi))
FIN()
""")
    assert result.status == "ok", errors(result)


def test_a_misspelt_math_attribute_is_found_by_check(tmp_path: Path) -> None:
    (error,) = check_errors(tmp_path, "DEBUT()\nimport math\nx = math.sqr(2.)\nFIN()\n")
    assert error.code == "E-IMPORT" and "sqr" in error.message and "sqrt" in error.hint
    assert error.span.line == 3


@pytest.mark.parametrize("line, code", [
    ("import os.path", "E-NOT-SUPPORTED"),
    ("import os\nos.system('ls')", "E-NOT-SUPPORTED"),
    ("from os import system", "E-NOT-SUPPORTED"),
    ("import subprocess as math", "E-NOT-SUPPORTED"),
    ("x = getattr(1, 'real')", "E-NOT-SUPPORTED"),
    ("x = type(1)", "E-NOT-SUPPORTED"),
    ("x = isinstance(1, int)", "E-NOT-SUPPORTED"),
    ("x = __import__('os')", "E-NAME-UNDEFINED"),
    ("x = open('f')", "E-NAME-UNDEFINED"),
])
def test_imports_and_builtins_outside_the_subset_are_found_by_check(
        tmp_path: Path, line: str, code: str) -> None:
    found = check_errors(tmp_path, f"DEBUT()\n{line}\nFIN()\n")
    assert [d.code for d in found] == [code] and found[0].span.line == line.count("\n") + 2, \
        found


def test_a_deck_may_define_a_name_that_shadows_a_builtin(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\ntype = 2\nx = type + 1\nassert x == 3\nFIN()\n")
    assert result.status == "ok", errors(result)


@pytest.mark.parametrize("line", [
    "from Accas import *", "from Cata.cata import *", "from Accas import _F",
    "from Utilitai.Utmess import UTMESS", "from code_aster.Commands import *",
    "import Accas", "from Noyau.N_types import is_float",
])
def test_the_reference_codes_command_modules_stay_accepted(tmp_path: Path, line: str) -> None:
    result = run_text(tmp_path, f"{line}\nDEBUT()\nx = 1\nFIN()\n")
    assert result.status == "ok", errors(result)


# ----------------------------------------------------------------------------- depth

DEPTH_OK = 2900  # well inside what compile() accepts (about 2 990 levels in CPython 3.11)
DEPTH_TOO_DEEP = 3500  # beyond what compile() accepts


def _deep(kind: str, n: int) -> str:
    return {
        "sum": "+".join(["1"] * n),
        "minus": "-" * n + "1",
        "not": "not " * n + "1",
        "power": "**".join(["1"] * n),
        "index": "a" + "[0]" * n,
        "ifexp": "0 if 0 else " * n + "1",
    }[kind]


def _expected(kind: str, n: int):
    return {"sum": n, "minus": (-1) ** n, "not": (n % 2 == 0), "power": 1, "index": 7,
            "ifexp": 1}[kind]


KINDS = ["sum", "minus", "not", "power", "index", "ifexp"]


@pytest.mark.parametrize("kind", KINDS)
def test_cpython_accepts_these_depths(kind: str) -> None:
    """The limits the tests below rely on are CPython's own, in a fresh interpreter (its
    compiler's limit shrinks with the depth of the Python stack it is called from)."""
    probe = ("import sys\nsource = sys.stdin.read()\n"
             "try:\n    compile(source, '<deck>', 'exec')\nexcept (RecursionError, SyntaxError,"
             " MemoryError):\n    sys.exit(9)\n")
    for depth, status in ((DEPTH_OK, 0), (DEPTH_TOO_DEEP, 9)):
        done = subprocess.run([sys.executable, "-c", probe], check=False,
                              input="a = " + _deep(kind, depth), text=True)
        assert done.returncode == status


@pytest.mark.parametrize("kind", KINDS)
def test_expressions_as_deep_as_cpython_accepts_run(tmp_path: Path, kind: str) -> None:
    prefix = "a = 7\n" + "a = [a]\n" * DEPTH_OK if kind == "index" else ""
    result = run_text(tmp_path, f"DEBUT()\n{prefix}x = {_deep(kind, DEPTH_OK)}\n"
                                f"assert x == {_expected(kind, DEPTH_OK)!r}\nFIN()\n")
    assert result.status == "ok", errors(result)


@pytest.mark.parametrize("kind", KINDS)
def test_deeper_expressions_are_located_errors(tmp_path: Path, kind: str) -> None:
    text = f"DEBUT()\na = 1\nx = {_deep(kind, DEPTH_TOO_DEEP)}\nFIN()\n"
    (error,) = check_errors(tmp_path, text)
    assert error.code == "E-TOO-DEEP" and error.span.line == 3
    result = run_text(tmp_path, text)
    assert result.status == "error" and [d.code for d in errors(result)] == ["E-TOO-DEEP"]


def test_a_deep_formula_is_a_located_error(tmp_path: Path) -> None:
    text = ("DEBUT()\nF = FORMULE(NOM_PARA='X', VALE='" + "-" * DEPTH_TOO_DEEP + "X')\n"
            "TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=1., VALE_CALC=1.))\nFIN()\n")
    result = run_text(tmp_path, text)
    assert result.status == "error"
    assert [d.code for d in errors(result)] == ["E-TOO-DEEP"]
    assert errors(result)[0].span.line == 2


def test_a_deck_function_calling_itself_without_end_is_a_user_error(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\ndef f(x):\n    return f(x) + 1\ny = f(1)\nFIN()\n")
    (error,) = errors(result)
    assert error.code == "E-EVAL" and "recursion" in error.message


# ----------------------------------------------------------------------------- strings


@pytest.mark.parametrize("literal", ["'\\udcff'", "'abc\\ud800'", "\"\\U0000dfff\"",
                                     "u'\\udcff'"])
def test_a_lone_surrogate_is_found_by_check(tmp_path: Path, literal: str) -> None:
    """Read as Python 3 (``--python 3``), or in a Python 2 unicode literal, these escapes
    make a lone surrogate; a Python 2 byte string keeps them as plain text."""
    text = f"DEBUT()\nx = 1\nT = {literal}\nprint(T)\nFIN()\n"
    (error,) = check_errors(tmp_path, text, python=3)
    assert error.code == "E-STRING-SURROGATE" and error.span.line == 3
    assert run_text(tmp_path, text, python=3).status == "error"


def test_a_lone_surrogate_in_a_keyword_is_found_before_running(tmp_path: Path) -> None:
    text = ONE_DOF.with_suffix(".comm").read_text().replace(
        "GROUP_MA='MASS', CARA='K_T_D_N'", "GROUP_MA='\\udcff', CARA='K_T_D_N'")
    result = run_text(tmp_path, text, python=3)
    assert result.status == "error"
    assert [d.code for d in errors(result)] == ["E-STRING-SURROGATE"]
    assert result.events == []  # nothing ran


# ----------------------------------------------------------------------------- size caps


@pytest.mark.parametrize("expression", [
    "sum(range(10**12))",
    "max(range(10**12))",
    "sorted(range(10**12))",
    "list(range(10**12))",
    "len([i for i in range(10**12)])",
    "len([i for i in range(10**12) if i < 0])",
    "sum(i for i in range(10**12))",
    "0.5 in range(10**12)",
    "factorial(10**7)",
    "comb(10**9, 10**8)",
    "perm(10**9, 10**8)",
    "prod(range(1, 10**7))",
    "lcm(*range(1, 10**6))",
    "'%0999999999d' % 1",
    "'%.999999999f' % 1.",
    "'%*d' % (999999999, 1)",
    "1 << 10**10",
    "(10**1000) ** 1000",
    "10 ** 10 ** 10",
])
def test_runaway_computations_are_bounded(tmp_path: Path, expression: str) -> None:
    # CPU time, not wall time: a guard against an unbounded computation that holds on a
    # loaded machine (the caps stop each of these within a few CPU seconds)
    started = time.process_time()
    result = run_text(tmp_path, f"DEBUT()\nx = {expression}\nFIN()\n")
    assert time.process_time() - started < 60
    (error,) = errors(result)
    assert error.code == "E-EVAL" and error.span.line == 2, error


def test_growing_a_value_in_a_loop_hits_the_cap(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\nx = 3\ns = 'ab'\nfor i in range(200):\n"
                                "    x = x * x\nFIN()\n")
    (error,) = errors(result)
    assert error.code == "E-EVAL" and error.span.line == 5
    result = run_text(tmp_path, "DEBUT()\ns = 'ab'\nfor i in range(200):\n"
                                "    s = s + s\nFIN()\n")
    (error,) = errors(result)
    assert error.code == "E-EVAL" and error.span.line == 4


def test_what_decks_compute_stays_allowed(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
assert sum(range(1001)) == 500500
assert factorial(20) == 2432902008176640000
assert comb(10, 3) == 120 and perm(5, 2) == 20 and prod(range(1, 6)) == 120
assert lcm(4, 6) == 12 and gcd(12, 18) == 6
assert '%05d|%.3f|%-4s|%*d' % (42, pi, 'a', 3, 7) == '00042|3.142|a   |  7'
assert 1 << 40 == 2 ** 40 and 2 ** 10000 > 10 ** 3000
assert len([0.] * 100000) == 100000 and len('ab' * 1000) == 2000
assert max(range(10)) == 9 and sorted((3, 1, 2)) == [1, 2, 3] and 5 in range(10 ** 12)
assert fsum([0.1] * 10) == 1.0 and isclose(hypot(3., 4.), 5.)
FIN()
""")
    assert result.status == "ok", errors(result)
