"""The operation codes of a formula's postfix program, and ``encode`` (no kernel here).

Kept apart from ``formula.py`` (the kernel that runs the programs) so that packing a
problem (``problem.py``) never imports the JIT: a run on the ahead-of-time kernels
does not load numba (tests/numerics/test_aot_kernels.py).
"""

from __future__ import annotations

import numpy as np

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
