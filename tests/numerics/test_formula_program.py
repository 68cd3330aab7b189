"""A FORMULE as a postfix program run by the time loop (ressort.expressions.postfix +
ressort.numerics.formula), against the deck's own tree evaluator: the same value, bit
for bit, at every instant — compiled and plain Python alike."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ressort.expressions.evaluate import MATH_MODULE, evaluate
from ressort.expressions.postfix import NotKernel, postfix_program, stack_depth
from ressort.numerics import formula
from ressort.numerics._jit import interpreted_module
from ressort.numerics.errors import ProblemError
from ressort.numerics.formula_codes import encode
from ressort.syntax.parser import parse_expression

INSTANTS = np.concatenate([np.linspace(-0.3, 5.0, 331), [0.0, 0.1, 0.5, 1e-9, 4.96]])


class _Formula:
    """A formula stand-in: what ``inline`` reads of a FORMULE (tree, parameters, names)."""

    def __init__(self, text: str, parameters: tuple[str, ...], bound: dict):
        self.tree, self.parameters, self.bound = parse_expression(text), parameters, bound

    def __call__(self, *args, **named):
        given = {**dict(zip(self.parameters, args, strict=False)), **named}
        return evaluate(self.tree, {**self.bound, **given})


def inline(value):
    return (value.tree, value.parameters, value.bound) if isinstance(value, _Formula) else None


SHIFTED = _Formula("sin((INST-0.5)*2*pi)", ("INST",), {})
RAMP = _Formula("A*X**2 - X", ("X",), {"A": 3})
CASES = [
    ("sin(50.*INST) ", {}),
    ("Fa*sin(2*pi*f*(INST))", {"Fa": 3.0e3, "f": 5}),
    ("-INST + 2*pi*f*INST", {"f": 5}),
    ("exp(-INST/0.3)*cos(7*INST) + sqrt(abs(INST)) - tanh(INST)**3", {}),
    ("0. if INST < 0.1 else INST**2", {}),
    ("max(INST, 0.2) - min(INST, 1) + atan2(INST, 2.) + math.atan(INST)",
     {"math": MATH_MODULE}),
    ("(INST >= 1.) * 5. + (not INST > 2) - (INST > 0 and INST < 1)", {}),
    ("SHIFTED(INST) * RAMP(X=INST / 2.)", {"SHIFTED": SHIFTED, "RAMP": RAMP}),
    ("floor(10*INST) / 10 + log(1 + INST*INST) + log10(2. + INST) + cosh(INST/9.)", {}),
]


@pytest.mark.parametrize("interpreted", [False, True])
@pytest.mark.parametrize(("text", "bound"), CASES)
def test_the_program_is_the_evaluator_bit_for_bit(text: str, bound: dict,
                                                  interpreted: bool) -> None:
    tree = parse_expression(text)
    program = postfix_program(tree, ("INST",), bound, inline)
    codes, values, depth = encode(program)
    assert depth == stack_depth(program)
    module = interpreted_module("formula") if interpreted else formula
    stack = np.zeros(depth)
    for t in INSTANTS:
        expected = float(evaluate(tree, {**bound, "INST": float(t)}))
        found = module.run_program(codes, values, 0, len(codes), float(t), stack)
        assert found == expected or (math.isnan(found) and math.isnan(expected)), (t, text)


def test_constant_parts_are_frozen_as_one_value_each() -> None:
    """2*pi*f depends on no parameter: one constant; then ×INST, sin, ×Fa."""
    program = postfix_program(parse_expression("Fa*sin(2*pi*f*(INST))"), ("INST",),
                              {"Fa": 3.0e3, "f": 5}, inline)
    assert program == (("const", 3.0e3), ("const", 2 * math.pi * 5), ("param", 0.0),
                       ("mul", 0.0), ("sin", 0.0), ("mul", 0.0))


def test_several_programs_back_to_back_each_read_its_slice() -> None:
    first = encode(postfix_program(parse_expression("2*INST"), ("INST",), {}, inline))
    second = encode(postfix_program(parse_expression("INST - 1"), ("INST",), {},
                                            inline))
    codes = np.concatenate([first[0], second[0]])
    values = np.concatenate([first[1], second[1]])
    stack = np.zeros(3)
    assert formula.run_program(codes, values, 0, 3, 0.75, stack) == 1.5
    assert formula.run_program(codes, values, 3, 6, 0.75, stack) == -0.25


@pytest.mark.parametrize(("text", "bound", "words"), [
    ("INST % 0.5", {}, "operator %"),
    ("INST // 2", {}, "operator //"),
    ("TABLE(INST)", {"TABLE": object()}, "TABLE(...)"),
    ("[INST][0]", {}, "index"),
    ("round(INST, 2)", {}, "round(...)"),
    ("0 < INST < 1", {}, "single comparisons"),
    ("sin(INST, 2)", {}, "takes 1 argument"),
    ("RAMP(INST, INST)", {"RAMP": RAMP}, "1 parameter"),
    ("'a' + INST", {}, "not a real number"),
])
def test_what_the_time_loop_cannot_evaluate_is_said(text: str, bound: dict,
                                                    words: str) -> None:
    with pytest.raises(NotKernel, match=words.replace("(", r"\(").replace(")", r"\)")
                       .replace("[", r"\[")):
        postfix_program(parse_expression(text), ("INST",), bound, inline)


@pytest.mark.parametrize("program", [
    (("const", 1.0), ("add", 0.0)),
    (("const", 1.0), ("const", 2.0)),
    (("param", 1.0),),
    (("cbrt", 0.0),),
])
def test_a_malformed_program_is_refused(program) -> None:
    with pytest.raises(ProblemError):
        encode(program)
