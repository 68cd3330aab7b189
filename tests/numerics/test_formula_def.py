"""A deck ``def`` called by a formula, compiled into the time loop's postfix program
(ressort.expressions.postfix, ``Definition``): its value is that of the same function
run by Python, bit for bit, compiled and plain Python alike; what the subset does not
hold is refused with the def's line.

The expectations are Python's own: each deck function is also written below as an
ordinary Python function (not run by Ressort's interpreter), and the program must give
its value at every point."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ressort.expressions.postfix import (
    MAX_DEFINITION_OPERATIONS,
    Definition,
    NotKernel,
    postfix_program,
    stack_depth,
)
from ressort.numerics import formula
from ressort.numerics._jit import interpreted_module
from ressort.numerics.formula_codes import encode
from ressort.syntax import ast
from ressort.syntax.parser import parse, parse_expression

POINTS = np.concatenate([np.linspace(-0.3, 0.3, 241), [0.0, -0.0, 1e-6, -1e-6, 2e-6,
                                                         0.1, -0.1, 5e-7]])


class _Formula:
    """A formula stand-in: what ``inline`` reads of a FORMULE (tree, parameters, names)."""

    def __init__(self, text: str, parameters: tuple[str, ...], bound: dict):
        self.tree, self.parameters, self.bound = parse_expression(text), parameters, bound


def definitions(text: str, names: dict) -> dict:
    """The defs of ``text`` as Definitions seeing ``names`` (and each other)."""
    module = parse(text, "law.comm")
    found = {s.name: s for s in module.body if isinstance(s, ast.FunctionDef)}
    scope = dict(names)
    scope.update({name: Definition(node, scope) for name, node in found.items()})
    return scope


def inline(value):
    if isinstance(value, _Formula):
        return value.tree, value.parameters, value.bound
    return value if isinstance(value, Definition) else None


def run(text: str, names: dict, parameter: str = "DX") -> list[float]:
    """The program of ``text`` (a formula's expression) at every point, compiled and
    plain Python; both must agree before their values are returned."""
    program = postfix_program(parse_expression(text), (parameter,), names, inline)
    codes, values, depth = encode(program)
    assert depth <= stack_depth(program)
    found = []
    for module in (formula, interpreted_module("formula")):
        stack = np.zeros(depth)
        with np.errstate(divide="ignore", invalid="ignore"):
            found.append([module.run_program(codes, values, 0, len(codes), float(x), stack)
                          for x in POINTS])
    assert found[0] == found[1]
    return found[0]


# sdnd103a's law, as its deck writes it: a local that shadows a deck value (X0), a
# parameter assigned again, one-line ifs, a call of a FORMULE that reads the deck's X0
SDND103A = """
def NONLINEARITE_SOL(X) :
    X0 = 1.E-6
    if X == 0. : return 0
    sign = X/abs(X)
    X = abs(X)
    if X <= X0 : return 0
    else       : return sign* ( f_NLIN(X) )
"""
K0, X0 = 1.0e5, 0.10


def nonlinearite_sol(x: float) -> float:
    """The same law in Python, f_NLIN written out: K0*DX*((abs(DX)-1.E-6)/X0)."""
    x0 = 1.0e-6
    if x == 0.0:
        return 0
    sign = x / abs(x)
    x = abs(x)
    if x <= x0:
        return 0
    return sign * (K0 * x * ((abs(x) - 1.0e-6) / X0))


def test_sdnd103a_law_is_python_bit_for_bit() -> None:
    f_nlin = _Formula("K0*DX*((abs(DX)-1.E-6)/X0) ", ("DX",), {"K0": K0, "X0": X0})
    names = definitions(SDND103A, {"K0": K0, "X0": X0, "f_NLIN": f_nlin})
    found = run("NONLINEARITE_SOL(DX)", names)
    assert found == [float(nonlinearite_sol(float(x))) for x in POINTS]
    # the dead band and the sign, in plain numbers
    assert found[list(POINTS).index(5e-7)] == 0.0
    assert run("NONLINEARITE_SOL(DX)", names)[list(POINTS).index(0.1)] == \
        pytest.approx(K0 * 0.1 * (0.1 - 1e-6) / X0, rel=1e-15)


CHAIN = """
def piecewise(x, k=2.0):
    '''elif chains, augmented assignments, chained names, a test known now'''
    y = z = 0.5 * x
    y += x ** 2
    if LINEAR:
        pass
    else:
        y = -y
    if x < -0.1:
        r = k * sin(x)
    elif x < 0.:
        r = y - atan2(x, 1.)
    elif x == 0.:
        return 7.
    else:
        r = exp(-x) if z > 0.05 else cosh(x)
    r *= k
    return r - helper(r, x)
def helper(a, b):
    return max(a, b) - min(abs(a), 1.)
"""


def piecewise(x: float, k: float = 2.0) -> float:
    y = z = 0.5 * x
    y += x ** 2
    y = -y  # LINEAR is 0 below
    if x < -0.1:
        r = k * math.sin(x)
    elif x < 0.0:
        r = y - math.atan2(x, 1.0)
    elif x == 0.0:
        return 7.0
    else:
        r = math.exp(-x) if z > 0.05 else math.cosh(x)
    r *= k
    return r - (max(r, x) - min(abs(r), 1.0))


@pytest.mark.parametrize(("text", "expected"), [
    ("piecewise(DX)", lambda x: piecewise(x)),
    ("piecewise(DX, 0.5) + 1", lambda x: piecewise(x, 0.5) + 1),
    ("piecewise(k=-1., x=2*DX)", lambda x: piecewise(2 * x, -1.0)),
    ("piecewise(0.2) * DX", lambda x: piecewise(0.2) * x),  # a call with values known now
])
def test_a_def_with_branches_is_python_bit_for_bit(text, expected) -> None:
    names = definitions(CHAIN, {"LINEAR": 0})
    assert run(text, names) == [float(expected(float(x))) for x in POINTS]


def test_a_test_known_now_takes_its_branch_now() -> None:
    """LINEAR = 1 keeps y: no select for that if either way (3 for the ifs on x, and
    one per use of the conditional expression's r: 3), only a value that differs."""
    names = definitions(CHAIN, {"LINEAR": 1})
    program = postfix_program(parse_expression("piecewise(DX)"), ("DX",), names, inline)
    other = postfix_program(parse_expression("piecewise(DX)"), ("DX",),
                            definitions(CHAIN, {"LINEAR": 0}), inline)
    selects = sum(1 for op, _ in program if op == "select")
    assert selects == sum(1 for op, _ in other if op == "select") == 6
    assert program != other


def test_the_untaken_branch_does_not_spoil_the_value() -> None:
    """X/abs(X) is computed at X = 0 too (both branches are), and dropped there."""
    names = definitions("def s(X):\n    if X == 0.: return 0.\n    return X/abs(X)\n", {})
    values = dict(zip(POINTS.tolist(), run("s(DX)", names), strict=False))
    assert values[0.0] == 0.0 and values[0.1] == 1.0 and values[-0.1] == -1.0


@pytest.mark.parametrize(("body", "words"), [
    ("    for i in range(3):\n        X = X + i\n    return X", "line 3: a 'for' loop"),
    ("    while X > 0:\n        X = X - 1\n    return X", "line 3: a 'while' loop"),
    ("    a, b = X, 1\n    return a", "line 3: only a plain name"),
    ("    X[0] = 1\n    return X", "line 3: only a plain name"),
    ("    if X > 0:\n        return X", "line 3: the def can end without 'return'"),
    ("    return", "line 3: 'return' without a value"),
    ("    print(X)\n    return X", "line 3: an expression statement"),
    ("    y = y + X\n    return y", "line 3: 'y' is read before it is assigned"),
    ("    return X % 2", "operator %"),
    ("    X //= 2\n    return X", "line 3: the operator //="),
    ("    def inner(y):\n        return y\n    return inner(X)", "line 3: a nested def"),
    ("    global G\n    return X", "line 3: 'global'"),
])
def test_what_a_def_cannot_do_in_the_time_loop_is_said(body, words) -> None:
    names = definitions(f"\ndef law(X):\n{body}\n", {})
    with pytest.raises(NotKernel, match=words.replace("(", r"\(").replace(")", r"\)")
                       .replace("[", r"\[")) as raised:
        postfix_program(parse_expression("law(DX)"), ("DX",), names, inline)
    assert "def law (line 2)" in str(raised.value) or "operator" in words


@pytest.mark.parametrize(("call", "words"), [
    ("law(DX, 1., 2.)", "gives 3 value"),
    ("law()", "no value to the parameter 'X'"),
    ("law(DX, Y=1.)", "names 'Y'"),
])
def test_a_bad_call_of_a_def_is_said(call, words) -> None:
    names = definitions("def law(X, k=1.):\n    return k*X\n", {})
    with pytest.raises(NotKernel, match=words):
        postfix_program(parse_expression(call), ("DX",), names, inline)


def test_odd_parameters_and_recursion_are_refused() -> None:
    names = definitions("def law(X, *rest):\n    return X\n", {})
    with pytest.raises(NotKernel, match=r"parameter\(s\) \['rest'\]"):
        postfix_program(parse_expression("law(DX)"), ("DX",), names, inline)
    names = definitions("def law(X):\n    if X > 1.: return X\n    return law(2*X)\n", {})
    with pytest.raises(NotKernel, match="too deeply"):
        postfix_program(parse_expression("law(DX)"), ("DX",), names, inline)


def test_a_recursion_on_values_known_now_ends_now() -> None:
    text = "def fact(n):\n    if n <= 1: return 1\n    return n*fact(n-1)\n"
    names = definitions(text, {})
    assert run("fact(5)*DX", names) == [120.0 * float(x) for x in POINTS]


def test_too_many_branches_in_a_row_are_refused() -> None:
    rows = "".join(f"    if X > {k}.: y = y + {k}.\n" for k in range(14))
    names = definitions(f"def law(X):\n    y = X\n{rows}    return y\n", {})
    with pytest.raises(NotKernel, match=f"more than {MAX_DEFINITION_OPERATIONS}"):
        postfix_program(parse_expression("law(DX)"), ("DX",), names, inline)
