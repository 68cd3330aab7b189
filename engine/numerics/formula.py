"""A formula of the instant, run inside the time loop: a postfix program on a stack.

``FONC_MULT`` given as a FORMULE is evaluated by every scheme at its own instants,
exactly (not tabulated), without leaving compiled code. The deck's expression is turned
into a symbolic program by ``ressort.expressions.postfix`` — pairs ``(operation,
value)`` whose operation names are the contract between the two layers — and
``encode`` here maps the names to integers: a program is then two arrays, the
operation codes and their values, and several programs sit back to back in one pair
(each excitation keeps its slice).

``run_program`` is a kernel like the others (``_jit.py``): compiled, or plain Python
for its twin. It uses ``math``'s functions, as the deck's evaluator does, so a value it
computes is the Python evaluation's, bit for bit (same libm, same order of operations);
the tests compare the two.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import kernel
from .errors import ProblemError

# The operation codes; the names are those of ressort.expressions.postfix.OPERATIONS.
OP_CONST, OP_PARAM = 0, 1
OP_NEG, OP_NOT = 2, 3
OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_POWER = 10, 11, 12, 13, 14
OP_LT, OP_LE, OP_GT, OP_GE, OP_EQ, OP_NE = 20, 21, 22, 23, 24, 25
OP_AND, OP_OR, OP_SELECT = 30, 31, 32
(OP_SIN, OP_COS, OP_TAN, OP_ASIN, OP_ACOS, OP_ATAN, OP_SINH, OP_COSH, OP_TANH, OP_EXP,
 OP_LOG, OP_LOG10, OP_SQRT, OP_FABS, OP_FLOOR, OP_CEIL) = range(40, 56)
OP_ATAN2, OP_POW, OP_HYPOT, OP_MIN, OP_MAX = 60, 61, 62, 63, 64

CODES = {
    "const": OP_CONST, "param": OP_PARAM, "neg": OP_NEG, "not": OP_NOT,
    "add": OP_ADD, "sub": OP_SUB, "mul": OP_MUL, "div": OP_DIV, "power": OP_POWER,
    "lt": OP_LT, "le": OP_LE, "gt": OP_GT, "ge": OP_GE, "eq": OP_EQ, "ne": OP_NE,
    "and": OP_AND, "or": OP_OR, "select": OP_SELECT,
    "sin": OP_SIN, "cos": OP_COS, "tan": OP_TAN, "asin": OP_ASIN, "acos": OP_ACOS,
    "atan": OP_ATAN, "sinh": OP_SINH, "cosh": OP_COSH, "tanh": OP_TANH, "exp": OP_EXP,
    "log": OP_LOG, "log10": OP_LOG10, "sqrt": OP_SQRT, "fabs": OP_FABS, "abs": OP_FABS,
    "floor": OP_FLOOR, "ceil": OP_CEIL,
    "atan2": OP_ATAN2, "pow": OP_POW, "hypot": OP_HYPOT, "min": OP_MIN, "max": OP_MAX,
}
_PUSHES = {OP_CONST: 1, OP_PARAM: 1, OP_NEG: 0, OP_NOT: 0, OP_SELECT: -2,
           **{code: 0 for code in range(OP_SIN, OP_CEIL + 1)}}


def encode(program: tuple[tuple[str, float], ...]) -> tuple[np.ndarray, np.ndarray, int]:
    """(operation codes, values, stack depth) of a symbolic program; a program that is
    not well formed (an unknown operation, a stack that does not end with one value) is
    a ProblemError — a bug of the caller, the deck's formula was checked before."""
    codes = np.zeros(len(program), dtype=np.int64)
    values = np.zeros(len(program), dtype=np.float64)
    depth = deepest = 0
    for i, (name, value) in enumerate(program):
        if name not in CODES:
            raise ProblemError(f"formula program: unknown operation {name!r}")
        if name == "param" and value != 0.0:
            raise ProblemError("formula program: the time loop gives one parameter, INST")
        codes[i], values[i] = CODES[name], float(value)
        depth += _PUSHES.get(int(codes[i]), -1)
        if depth < 1:
            raise ProblemError("formula program: an operation lacks its operands")
        deepest = max(deepest, depth)
    if depth != 1:
        raise ProblemError(f"formula program leaves {depth} values, not one")
    return codes, values, deepest


@kernel
def run_program(codes, values, start, stop, t, stack):
    """The value at instant ``t`` of the program ``codes[start:stop]``; ``stack`` has at
    least the program's depth (the kernels allocate nothing)."""
    top = -1
    for i in range(start, stop):
        op = codes[i]
        if op == OP_CONST:
            top += 1
            stack[top] = values[i]
            continue
        if op == OP_PARAM:
            top += 1
            stack[top] = t
            continue
        x = stack[top]
        if op == OP_NEG:
            stack[top] = -x
        elif op == OP_NOT:
            stack[top] = 1.0 if x == 0.0 else 0.0
        elif op >= OP_SIN and op <= OP_CEIL:
            stack[top] = _unary(op, x)
        elif op == OP_SELECT:
            # test, body, orelse → body if test else orelse
            top -= 2
            stack[top] = stack[top + 1] if stack[top] != 0.0 else x
        else:
            top -= 1
            stack[top] = _binary(op, stack[top], x)
    return stack[0]


@kernel
def _unary(op, x):
    if op == OP_SIN:
        return math.sin(x)
    if op == OP_COS:
        return math.cos(x)
    if op == OP_TAN:
        return math.tan(x)
    if op == OP_ASIN:
        return math.asin(x)
    if op == OP_ACOS:
        return math.acos(x)
    if op == OP_ATAN:
        return math.atan(x)
    if op == OP_SINH:
        return math.sinh(x)
    if op == OP_COSH:
        return math.cosh(x)
    if op == OP_TANH:
        return math.tanh(x)
    if op == OP_EXP:
        return math.exp(x)
    if op == OP_LOG:
        return math.log(x)
    if op == OP_LOG10:
        return math.log10(x)
    if op == OP_SQRT:
        return math.sqrt(x)
    if op == OP_FABS:
        return math.fabs(x)
    if op == OP_FLOOR:
        return float(math.floor(x))
    return float(math.ceil(x))


@kernel
def _binary(op, a, b):
    if op == OP_ADD:
        return a + b
    if op == OP_SUB:
        return a - b
    if op == OP_MUL:
        return a * b
    if op == OP_DIV:
        return a / b
    if op == OP_POWER or op == OP_POW:
        return a**b
    if op == OP_LT:
        return 1.0 if a < b else 0.0
    if op == OP_LE:
        return 1.0 if a <= b else 0.0
    if op == OP_GT:
        return 1.0 if a > b else 0.0
    if op == OP_GE:
        return 1.0 if a >= b else 0.0
    if op == OP_EQ:
        return 1.0 if a == b else 0.0
    if op == OP_NE:
        return 1.0 if a != b else 0.0
    if op == OP_AND:
        return b if a != 0.0 else a
    if op == OP_OR:
        return a if a != 0.0 else b
    if op == OP_ATAN2:
        return math.atan2(a, b)
    if op == OP_HYPOT:
        return math.hypot(a, b)
    if op == OP_MIN:
        return b if b < a else a
    return b if b > a else a  # OP_MAX
