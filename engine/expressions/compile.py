"""A checked deck expression turned once into nested Python closures — never eval/exec.

FORMULE's expression is evaluated thousands of times (CALC_FONC_INTERP tabulates it at
every point of a list; a transient may read it at every step). Walking the tree with
``ressort.expressions.evaluate.Evaluator`` costs some 50 µs per evaluation; the closures built
here from OUR tree cost about 1 µs for ``AMPL*sin(OMEGA*INST)``.

They perform the same operations as the evaluator, in the same order, with the same
functions (``operator.mul``'s float product is ``a * b``; ``sin`` is ``math.sin``), so
the results are the same bit for bit; the evaluator's caps (``_check_binary``) run
unchanged on every operand that is not a pair of floats (a pair of floats never hits a
cap). Only a pure subset compiles: constants, names (the parameters, the deck values
frozen at FORMULE time, math, the whitelisted builtins), unary and binary operators,
comparisons, ``and``/``or``, conditional expressions, ``math.name``, tuples and lists,
and calls of functions the caller declares pure (math, builtins, tabulated functions).
``compile_expression`` returns None for anything else and the evaluator walks the tree
as before. When a closure raises, the caller evaluates the tree again with the
evaluator, which reports the error exactly as it always did: the subset has no side
effects, so running it twice changes nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from ressort.expressions.evaluate import (
    _BINARY,
    _COMPARE,
    BUILTIN_FUNCTIONS,
    CONSTANT_NAMES,
    MATH_MODULE,
    MATH_NAMES,
    _bounded,
    _check_binary,
)
from ressort.syntax import ast

#: a compiled expression: the parameters' values by name → the expression's value
Compiled = Callable[[Mapping[str, Any]], Any]

_PURE_IDS = frozenset(id(f) for f in (*MATH_NAMES.values(), *BUILTIN_FUNCTIONS.values()))

# types the evaluator lets a deck call (any other class is refused)
_CALLABLE_TYPES = (int, float, str, bool, list, tuple, dict, set, range, complex, zip,
                   enumerate, reversed)


class _NotCompiled(Exception):
    """The expression uses something outside the compiled subset."""


def compile_expression(expression: ast.Expr, parameters: tuple[str, ...],
                       bound: Mapping[str, Any],
                       pure: Callable[[Any], bool] = lambda value: False) -> Compiled | None:
    """Closures computing ``expression`` as ``Evaluator(bound + parameters)`` does (Python
    3 division, no call hook), or None when it is outside the compiled subset.

    ``bound``: the deck values the expression uses, frozen; ``pure(value)``: whether a
    bound callable may be called here (math and builtins always may).
    """
    try:
        return _Compiler(frozenset(parameters), bound, pure).expr(expression)
    except (_NotCompiled, RecursionError):
        return None


class _Compiler:
    def __init__(self, parameters: frozenset[str], bound: Mapping[str, Any],
                 pure: Callable[[Any], bool]):
        self.parameters, self.bound, self.pure = parameters, bound, pure

    def expr(self, node: ast.Expr) -> Compiled:
        method = getattr(self, "compile_" + type(node).__name__, None)
        if method is None:
            raise _NotCompiled
        return method(node)

    def constant_of(self, node: ast.Expr) -> tuple[bool, Any]:
        """(True, value) when ``node`` has a value known now (a non-parameter name,
        ``math.name``, a literal)."""
        if isinstance(node, ast.Constant):
            return True, node.value
        if isinstance(node, ast.Name) and node.id not in self.parameters:
            return True, self.lookup(node.id)
        if isinstance(node, ast.Attribute):
            found, base = self.constant_of(node.value)
            if found and base is MATH_MODULE and node.attr in MATH_NAMES:
                return True, MATH_NAMES[node.attr]
        return False, None

    def lookup(self, name: str) -> Any:
        """The evaluator's order: the names given (parameters first), then the
        constants, math and the builtins; an unknown name is left to the evaluator."""
        if name in self.bound:
            return self.bound[name]
        for table in (CONSTANT_NAMES, MATH_NAMES, BUILTIN_FUNCTIONS):
            if name in table:
                return table[name]
        raise _NotCompiled

    # -- leaves
    def compile_Constant(self, node: ast.Constant) -> Compiled:
        value = node.value
        return lambda values: value

    def compile_Name(self, node: ast.Name) -> Compiled:
        name = node.id
        if name in self.parameters:
            return lambda values: values[name]
        value = self.lookup(name)
        return lambda values: value

    def compile_Attribute(self, node: ast.Attribute) -> Compiled:
        found, value = self.constant_of(node)
        if not found:
            raise _NotCompiled
        return lambda values: value

    # -- operators
    def compile_UnaryOp(self, node: ast.UnaryOp) -> Compiled:
        operand = self.expr(node.operand)
        if node.op == "-":
            return lambda values: -operand(values)
        if node.op == "+":
            return lambda values: +operand(values)
        if node.op == "not":
            return lambda values: not operand(values)
        if node.op == "~":
            return lambda values: ~operand(values)
        raise _NotCompiled

    def compile_BinOp(self, node: ast.BinOp) -> Compiled:
        op = node.op
        function = _BINARY.get(op)
        if function is None:
            raise _NotCompiled
        left, right = self.expr(node.left), self.expr(node.right)

        def binary(values: Mapping[str, Any]) -> Any:
            a, b = left(values), right(values)
            if type(a) is float and type(b) is float:
                return function(a, b)  # no cap applies to two floats
            _check_binary(op, a, b)
            if op == "/" and isinstance(a, int) and isinstance(b, int):
                a // b  # the evaluator computes both quotients (Python 3 uses the true one)
            return function(a, b)

        return binary

    def compile_BoolOp(self, node: ast.BoolOp) -> Compiled:
        operands = [self.expr(operand) for operand in node.values]
        is_and = node.op == "and"

        def boolean(values: Mapping[str, Any]) -> Any:
            value: Any = None
            for operand in operands:
                value = operand(values)
                if is_and != bool(value):
                    return value
            return value

        return boolean

    def compile_Compare(self, node: ast.Compare) -> Compiled:
        first = self.expr(node.left)
        steps = [(op, _COMPARE[op], self.expr(comparator))
                 for op, comparator in zip(node.ops, node.comparators, strict=True)]

        def compare(values: Mapping[str, Any]) -> bool:
            left = first(values)
            for op, function, comparator in steps:
                right = comparator(values)
                if op in ("in", "not in") and isinstance(right, range) \
                        and type(left) not in (int, bool):
                    _bounded(right)
                if not function(left, right):
                    return False
                left = right
            return True

        return compare

    def compile_IfExp(self, node: ast.IfExp) -> Compiled:
        test, body, orelse = self.expr(node.test), self.expr(node.body), self.expr(node.orelse)
        return lambda values: body(values) if test(values) else orelse(values)

    # -- containers
    def elements(self, elements: list[ast.Expr]) -> list[Compiled]:
        if any(isinstance(element, ast.Starred) for element in elements):
            raise _NotCompiled
        return [self.expr(element) for element in elements]

    def compile_Tuple(self, node: ast.Tuple) -> Compiled:
        parts = self.elements(node.elts)
        return lambda values: tuple([part(values) for part in parts])

    def compile_List(self, node: ast.List) -> Compiled:
        parts = self.elements(node.elts)
        return lambda values: [part(values) for part in parts]

    # -- calls
    def compile_Call(self, node: ast.Call) -> Compiled:
        found, function = self.constant_of(node.func)
        if not found or not (id(function) in _PURE_IDS or self.pure(function)):
            raise _NotCompiled
        if not callable(function) or isinstance(function, type) \
                and function not in _CALLABLE_TYPES:
            raise _NotCompiled  # the evaluator reports it
        arguments = self.elements(node.args)
        if any(keyword.name is None for keyword in node.keywords):
            raise _NotCompiled
        named = [(keyword.name, self.expr(keyword.value)) for keyword in node.keywords]
        if not named and len(arguments) == 1:
            (only,) = arguments
            return lambda values: function(only(values))
        if not named and len(arguments) == 2:
            first, second = arguments
            return lambda values: function(first(values), second(values))

        def call(values: Mapping[str, Any]) -> Any:
            positional = [argument(values) for argument in arguments]
            keywords = {name: value(values) for name, value in named}
            return function(*positional, **keywords)

        return call
