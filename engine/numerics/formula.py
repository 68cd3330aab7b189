"""A formula of the instant, run inside the time loop: a postfix program on a stack.

``FONC_MULT`` given as a FORMULE is evaluated by every scheme at its own instants,
exactly (not tabulated), without leaving compiled code. The deck's expression is turned
into a symbolic program by ``ressort.expressions.postfix`` — pairs ``(operation,
value)`` whose operation names are the contract between the two layers — and
``formula_codes.encode`` maps the names to integers: a program is then two arrays, the
operation codes and their values, and several programs sit back to back in one pair
(each excitation keeps its slice).

``run_program`` is a kernel like the others (``_jit.py``): compiled, or plain Python
for its twin. It uses ``math``'s functions, as the deck's evaluator does, so a value it
computes is the Python evaluation's, bit for bit (same libm, same order of operations);
the tests compare the two.
"""

from __future__ import annotations

import math

from ._jit import kernel
from .formula_codes import (
    OP_ACOS,
    OP_ADD,
    OP_AND,
    OP_ASIN,
    OP_ATAN,
    OP_ATAN2,
    OP_CEIL,
    OP_CONST,
    OP_COS,
    OP_COSH,
    OP_DIV,
    OP_EQ,
    OP_EXP,
    OP_FABS,
    OP_FLOOR,
    OP_GE,
    OP_GT,
    OP_HYPOT,
    OP_LE,
    OP_LOG,
    OP_LOG10,
    OP_LT,
    OP_MIN,
    OP_MUL,
    OP_NE,
    OP_NEG,
    OP_NOT,
    OP_OR,
    OP_PARAM,
    OP_POW,
    OP_POWER,
    OP_SELECT,
    OP_SIN,
    OP_SINH,
    OP_SQRT,
    OP_SUB,
    OP_TAN,
    OP_TANH,
)


@kernel(inline=False)
def run_program(codes, values, start, stop, t, stack):
    """The value at instant ``t`` of the program ``codes[start:stop]``; ``stack`` has at
    least the program's depth (the kernels allocate nothing). Compiled as a function of
    its own: excitations, relations and cracks call it from many places, and a copy
    inlined at each made a scheme's compilation several times longer (EULER: 112 s →
    43 s)."""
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
