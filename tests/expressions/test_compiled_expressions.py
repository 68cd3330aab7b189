"""FORMULE's compiled closures against the tree evaluator: same values bit for bit, same
errors, on thousands of random formulas (ressort.expressions.compile)."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from ressort.base.concepts import Function
from ressort.base.diagnostics import DeckError
from ressort.commands.functions import FormulaEvaluator, TabulatedCall
from ressort.expressions.compile import compile_expression
from ressort.expressions.evaluate import MATH_MODULE
from ressort.syntax import ast
from ressort.syntax.parser import parse_expression

TABLE = Function(parameter="INST", result="TOUT", abscissae=np.array([-2.0, 0.0, 1.0, 4.0]),
                 ordinates=np.array([1.5, -0.25, 3.0, 0.125]), interpolation=("LIN", "LIN"),
                 left="CONSTANT", right="EXCLU")
BOUND = {"A": -100.0, "W": 2.0 * math.pi * 3.876, "N": 7, "Z": 0, "T": (1.0, 2.5, -3.0),
         "F": TabulatedCall(TABLE), "B": True, "math": MATH_MODULE}
UNARY_MATH = ("sin", "cos", "tan", "exp", "sqrt", "log", "atan", "fabs", "floor", "tanh",
              "log10", "asin", "cosh")
BINARY_MATH = ("atan2", "pow", "hypot", "fmod", "copysign")
BUILTINS_1 = ("abs", "float", "int", "round", "bool")
BUILTINS_N = ("min", "max")
OPERATORS = ("+", "-", "*", "/", "//", "%", "**")
COMPARISONS = ("<", "<=", "==", "!=", ">", ">=")
LEAVES = ("X", "Y", "A", "W", "N", "Z", "B", "pi", "e", "math.pi", "0", "1", "2", "3",
          "0.5", "-2.5", "1e308", "1.e-300", "0.", "True", "None", "T")
POINTS = (0.0, -0.0, 1.0, -1.0, 0.5, 2.5, 3.0, -7.25, 1e-300, 1e300, 4.0, 0.1, 2, -3, 0)


def _formula(rng: random.Random, depth: int) -> str:
    if depth <= 0 or rng.random() < 0.2:
        return rng.choice(LEAVES)
    inner = lambda: _formula(rng, depth - 1)  # noqa: E731
    kind = rng.randrange(11)
    if kind <= 2:
        return f"({inner()} {rng.choice(OPERATORS)} {inner()})"
    if kind == 3:
        return f"{rng.choice(UNARY_MATH)}({inner()})"
    if kind == 4:
        return f"{rng.choice(BINARY_MATH)}({inner()}, {inner()})"
    if kind == 5:
        return rng.choice((f"-{inner()}", f"+{inner()}", f"(not {inner()})"))
    if kind == 6:
        return f"({inner()} {rng.choice(COMPARISONS)} {inner()} {rng.choice(COMPARISONS)} " \
               f"{inner()})"
    if kind == 7:
        return f"({inner()} {rng.choice(('and', 'or'))} {inner()})"
    if kind == 8:
        return f"({inner()} if {inner()} else {inner()})"
    if kind == 9:
        return rng.choice((f"{rng.choice(BUILTINS_1)}({inner()})",
                           f"{rng.choice(BUILTINS_N)}({inner()}, {inner()})",
                           f"F({inner()})", f"({inner()} in T)",
                           f"min(({inner()}, {inner()}))", f"max([{inner()}, {inner()}, X])",
                           f"round({inner()}, ndigits=2)"))
    return f"math.{rng.choice(UNARY_MATH)}({inner()})"


def _outcome(function, **params):
    try:
        value = function(**params)
    except DeckError as error:
        return "error", [(d.code, d.message, d.span) for d in error.diagnostics]
    return "value", (type(value), repr(value))


def _same_value(compiled, params, expected) -> None:
    """The closures alone (no fallback): the value the evaluator gives, or an exception."""
    try:
        value = compiled(params)
    except Exception:  # noqa: BLE001 — the evaluator must have failed too
        assert expected[0] == "error"
        return
    assert expected == ("value", (type(value), repr(value)))


@pytest.mark.parametrize("seed", range(8))
def test_random_formulas_give_the_evaluators_numbers_and_errors(seed):
    rng = random.Random(seed)
    checked = failures = 0
    for _ in range(250):
        text = _formula(rng, rng.randrange(1, 6))
        expression = parse_expression(text)
        formula = FormulaEvaluator(expression, ("X", "Y"), dict(BOUND), text)
        assert formula.compiled is not None, text  # the whole grammar above compiles
        compiled = formula.compiled
        for _ in range(4):
            params = {"X": rng.choice(POINTS), "Y": rng.choice(POINTS)}
            formula.compiled = None
            expected = _outcome(formula, **params)
            formula.compiled = compiled
            assert _outcome(formula, **params) == expected, (text, params)
            _same_value(compiled, params, expected)
            checked += 1
            failures += expected[0] == "error"
    assert checked == 1000 and 50 < failures < 900  # both paths are exercised


def test_the_seed_excitation_tabulates_to_the_same_bits():
    text = "AMPL*sin(OMEGA*INST)"
    bound = {"AMPL": -100.0, "OMEGA": 2.0 * math.pi * 3.876}
    formula = FormulaEvaluator(parse_expression(text), ("INST",), bound, text)
    points = np.arange(3241) * 0.0025
    fast = np.array([formula(INST=x) for x in points.tolist()])
    assert fast[1] == -100.0 * math.sin(2.0 * math.pi * 3.876 * 0.0025)  # closed form
    formula.compiled = None
    slow = np.array([formula(INST=x) for x in points.tolist()])
    assert fast.tobytes() == slow.tobytes()


def test_what_does_not_compile_is_left_to_the_evaluator():
    for text in ("[t * X for t in T][1]", "T[N - 6]", "undefined_name + X", "max(*T)",
                 "X.real", "f'{X}'", "G(X)"):
        formula = FormulaEvaluator(parse_expression(text), ("X",),
                                   {**BOUND, "G": lambda x: x}, text)
        assert formula.compiled is None, text
    formula = FormulaEvaluator(parse_expression("T[1] * X"), ("X",), dict(BOUND), "T[1]*X")
    assert formula(X=2.0) == 5.0  # evaluated by the tree walker


def test_an_error_is_reported_where_the_evaluator_reports_it():
    text = "A / (X - 1.)"
    formula = FormulaEvaluator(parse_expression(text, "deck.comm", 12, 20), ("X",),
                               dict(BOUND), text)
    assert formula.compiled is not None
    with pytest.raises(DeckError) as caught:
        formula(X=1.0)
    diagnostic = caught.value.diagnostics[0]
    assert (diagnostic.code, diagnostic.message) == ("E-EVAL", "division by zero")
    assert (diagnostic.span.file, diagnostic.span.line, diagnostic.span.col) == \
        ("deck.comm", 12, 20)
    with pytest.raises(DeckError) as outside:  # the tabulated function's own error
        FormulaEvaluator(parse_expression("F(X)"), ("X",), dict(BOUND), "F(X)")(X=5.0)
    assert outside.value.diagnostics[0].code == "E-FUNCTION-DOMAIN"


def test_parameters_hide_deck_values_and_math_names():
    for text, params, expected in (("pi * 2", {"pi": 3.0}, 6.0), ("A + 1", {"A": 1.0}, 2.0),
                                   ("sin(0.) + X", {"X": 1.5}, 1.5)):
        formula = FormulaEvaluator(parse_expression(text), tuple(params), dict(BOUND), text)
        assert formula.compiled is not None
        assert formula(**params) == expected


def test_compiling_needs_our_tree_only():
    # a constant tree built by hand compiles too: nothing is parsed or evaluated as text
    tree = ast.BinOp(op="*", left=ast.Constant(value=3.0, span=None),
                     right=ast.Name(id="X", span=None), span=None)
    compiled = compile_expression(tree, ("X",), {})
    assert compiled is not None and compiled({"X": 0.5}) == 1.5
