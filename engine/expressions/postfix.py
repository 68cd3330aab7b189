"""A checked FORMULE expression as a postfix program a compiled time loop can run.

A formula given as ``EXCIT / FONC_MULT`` is read by the time schemes at their own
instants (EULER's accumulated t, NEWMARK's t0 + k·dt, DEVOGE's half steps, the trial
instants of ADAPT and the stages of RUNGE_KUTTA): a tabulation is not accurate enough
(plan of issue 19: RK54 in sdld321b), and a Python callback per evaluation would cost
more than the step (sdnd121a: 2·10⁶ steps). So the expression becomes a short list of
operations on a stack, held in two arrays by ``ressort.numerics.formula`` and run there.

The program is symbolic here: a tuple of ``(operation, value)`` pairs whose operation
names are the contract with the numerics (``OPERATIONS``). It performs the operations
of the Python expression in Python's order (left-associative, ``**`` right-associative),
so ``2*pi*f*INST`` computes ``((2·π)·f)·INST`` as the evaluator does. Every subtree that
does not depend on a parameter is evaluated now, by the same closures the evaluator's
twin uses (``compile.py``), and enters as one constant: deck values frozen at FORMULE
time stay frozen. A formula called by the formula is inlined, its parameters replaced
by the programs of the arguments.

Only a numeric subset compiles (``OPERATIONS``); anything else — ``%``, ``//``, strings,
containers, a tabulated function called inside the formula, a call of an unknown
function — raises ``NotKernel`` with what is outside, so that the caller refuses the
deck with a code before it runs.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from ressort.expressions.compile import compile_expression
from ressort.expressions.evaluate import BUILTIN_FUNCTIONS, MATH_MODULE, MATH_NAMES
from ressort.syntax import ast

#: one operation of a program: its name and its value (a constant's value, a parameter's
#: index, 0.0 otherwise)
Operation = tuple[str, float]
Program = tuple[Operation, ...]

#: math functions of one argument, by name, that the kernel evaluates with the same libm
UNARY_FUNCTIONS = ("sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
                   "exp", "log", "log10", "sqrt", "fabs", "floor", "ceil", "abs")
#: functions of two arguments
BINARY_FUNCTIONS = ("atan2", "pow", "hypot", "min", "max")
_OPERATORS = {"+": "add", "-": "sub", "*": "mul", "/": "div", "**": "power"}
_COMPARISONS = {"<": "lt", "<=": "le", ">": "gt", ">=": "ge", "==": "eq", "!=": "ne"}

#: every operation name a program may hold (the numerics encode them as integers)
OPERATIONS = ("const", "param", "neg", "not", *_OPERATORS.values(), *_COMPARISONS.values(),
              "and", "or", "select", *UNARY_FUNCTIONS, *BINARY_FUNCTIONS)

_FUNCTION_NAMES: dict[int, str] = {
    **{id(MATH_NAMES[name]): name for name in UNARY_FUNCTIONS + BINARY_FUNCTIONS
       if name in MATH_NAMES},
    id(BUILTIN_FUNCTIONS["abs"]): "abs",
    id(BUILTIN_FUNCTIONS["min"]): "min",
    id(BUILTIN_FUNCTIONS["max"]): "max",
}
_MAX_INLINE_DEPTH = 20  # formulas calling formulas: far beyond any deck


class NotKernel(Exception):
    """The expression uses something the kernel cannot evaluate; the message says what."""


#: a formula the expression calls → (its expression, its parameters, its frozen names),
#: or None when the value is not a formula
Inline = Callable[[Any], "tuple[ast.Expr, tuple[str, ...], Mapping[str, Any]] | None"]


def postfix_program(expression: ast.Expr, parameters: tuple[str, ...],
                    bound: Mapping[str, Any], inline: Inline) -> Program:
    """The program computing ``expression`` of ``parameters`` (parameter k is the
    operation ``("param", k)``), or ``NotKernel``."""
    arguments = {name: (("param", float(k)),) for k, name in enumerate(parameters)}
    return _Scope(arguments, bound, inline, 0).program(expression)


def stack_depth(program: Program) -> int:
    """The deepest stack the program needs (the kernel's scratch is sized by it)."""
    depth = deepest = 0
    for operation, _ in program:
        depth += _EFFECT[operation]
        deepest = max(deepest, depth)
    return deepest


_EFFECT = {name: -1 for name in OPERATIONS}
_EFFECT.update({"const": 1, "param": 1, "neg": 0, "not": 0, "select": -2,
                **{name: 0 for name in UNARY_FUNCTIONS}})


class _Scope:
    """One expression's compilation: its parameters' programs and its frozen names."""

    def __init__(self, arguments: Mapping[str, Program], bound: Mapping[str, Any],
                 inline: Inline, depth: int):
        self.arguments, self.bound, self.inline, self.depth = arguments, bound, inline, depth

    def program(self, node: ast.Expr) -> Program:
        if not self.depends(node):
            return (("const", self.constant(node)),)
        method = getattr(self, "node_" + type(node).__name__, None)
        if method is None:
            raise NotKernel(f"{_describe(node)} cannot be evaluated in the time loop")
        return method(node)

    def depends(self, node: ast.Expr) -> bool:
        """Whether the value of ``node`` depends on a parameter of the formula."""
        return any(isinstance(inner, ast.Name) and inner.id in self.arguments
                   for inner in ast.walk(node))

    def constant(self, node: ast.Expr) -> float:
        """A subtree without parameters, evaluated now as the evaluator would."""
        compiled = compile_expression(node, (), self.bound, pure=lambda value: False)
        try:
            value = compiled({}) if compiled is not None else None
        except Exception as error:  # noqa: BLE001 — said as what the kernel cannot hold
            raise NotKernel(f"{_describe(node)} cannot be evaluated: {error}") from None
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise NotKernel(f"{_describe(node)} is not a real number")
        return float(value)

    def node_Name(self, node: ast.Name) -> Program:
        return self.arguments[node.id]

    def node_UnaryOp(self, node: ast.UnaryOp) -> Program:
        operand = self.program(node.operand)
        if node.op == "-":
            return (*operand, ("neg", 0.0))
        if node.op == "+":
            return operand
        if node.op == "not":
            return (*operand, ("not", 0.0))
        raise NotKernel(f"the operator {node.op} cannot be evaluated in the time loop")

    def node_BinOp(self, node: ast.BinOp) -> Program:
        operation = _OPERATORS.get(node.op)
        if operation is None:
            raise NotKernel(f"the operator {node.op} cannot be evaluated in the time loop")
        return (*self.program(node.left), *self.program(node.right), (operation, 0.0))

    def node_BoolOp(self, node: ast.BoolOp) -> Program:
        program = self.program(node.values[0])
        for operand in node.values[1:]:
            program = (*program, *self.program(operand), (node.op, 0.0))
        return program

    def node_Compare(self, node: ast.Compare) -> Program:
        if len(node.ops) != 1 or node.ops[0] not in _COMPARISONS:
            raise NotKernel("only single comparisons (a < b, ...) can be evaluated in the "
                            "time loop")
        return (*self.program(node.left), *self.program(node.comparators[0]),
                (_COMPARISONS[node.ops[0]], 0.0))

    def node_IfExp(self, node: ast.IfExp) -> Program:
        return (*self.program(node.test), *self.program(node.body),
                *self.program(node.orelse), ("select", 0.0))

    def node_Call(self, node: ast.Call) -> Program:
        if node.keywords and any(k.name is None for k in node.keywords):
            raise NotKernel("a call with **arguments cannot be evaluated in the time loop")
        if any(isinstance(a, ast.Starred) for a in node.args):
            raise NotKernel("a call with *arguments cannot be evaluated in the time loop")
        function = self.function(node.func)
        name = _FUNCTION_NAMES.get(id(function))
        if name is not None and not node.keywords:
            arity = 1 if name in UNARY_FUNCTIONS else 2
            if len(node.args) != arity:
                raise NotKernel(f"{name} takes {arity} argument(s) in the time loop, "
                                f"{len(node.args)} given")
            return (*[op for a in node.args for op in self.program(a)], (name, 0.0))
        formula = self.inline(function)
        if formula is None:
            raise NotKernel(f"the call {_describe(node)} cannot be evaluated in the time "
                            "loop (math functions and formulas only)")
        expression, parameters, bound = formula
        if len(node.args) + len(node.keywords) != len(parameters):
            raise NotKernel(f"the call {_describe(node)} gives {len(node.args)} "
                            f"value(s) to a formula of {len(parameters)} parameter(s)")
        if self.depth >= _MAX_INLINE_DEPTH:
            raise NotKernel("formulas call each other too deeply for the time loop")
        given = dict(zip(parameters, [self.program(a) for a in node.args], strict=False))
        for keyword in node.keywords:
            if keyword.name not in parameters or keyword.name in given:
                raise NotKernel(f"the call {_describe(node)} names '{keyword.name}', not a "
                                "free parameter of the formula")
            given[keyword.name] = self.program(keyword.value)
        return _Scope(given, bound, self.inline, self.depth + 1).program(expression)

    def function(self, node: ast.Expr) -> Any:
        """The function a call names: a frozen deck value, math.<name>, math or a builtin."""
        if isinstance(node, ast.Name) and node.id not in self.arguments:
            for table in (self.bound, MATH_NAMES, BUILTIN_FUNCTIONS):
                if node.id in table:
                    return table[node.id]
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                and node.value.id not in self.arguments \
                and self.bound.get(node.value.id) is MATH_MODULE and node.attr in MATH_NAMES:
            return MATH_NAMES[node.attr]  # import math; math.sin(...)
        raise NotKernel(f"{_describe(node)} is not a function the time loop knows")


def _describe(node: ast.Expr) -> str:
    """A short name of a node for messages (the construct, not a reprint of the text)."""
    if isinstance(node, ast.Call):
        func = node.func
        if isinstance(func, ast.Name):
            return f"{func.id}(...)"
        if isinstance(func, ast.Attribute):
            return f"....{func.attr}(...)"
        return "a call"
    if isinstance(node, ast.Name):
        return f"'{node.id}'"
    if isinstance(node, ast.Attribute):
        return f"'.{node.attr}'"
    return {"Subscript": "an index [..]", "Lambda": "a lambda", "Tuple": "a tuple",
            "List": "a list", "Dict": "a dict", "Set": "a set"}.get(
                type(node).__name__, f"a {type(node).__name__} expression")
