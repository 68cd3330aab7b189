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

A ``def`` of the deck that the formula calls (sdnd103a's RELATION calls a law written
with ``if``) is compiled too, when its body is a bounded subset: assignments to plain
names, ``if``/``elif``/``else``, ``pass`` and ``return`` of the expressions above
(``Definition``; docs/language.md, "A def in the time loop"). The body becomes one
expression: each assignment binds its name to the program of its value, an ``if`` whose
test is known now takes its branch now, and any other ``if`` becomes a ``select`` of
its two branches, each followed by the statements after the ``if``. Both branches are
computed and the untaken one's value dropped, so a branch that is undefined where it is
not taken (``X/abs(X)`` at 0, guarded by ``if X == 0: return 0``) costs nothing but its
operations: a division by zero gives inf/NaN in the kernels, never an exception.

Only a numeric subset compiles (``OPERATIONS``); anything else — ``%``, ``//``, strings,
containers, a tabulated function called inside the formula, a call of an unknown
function, a loop or any other statement in a ``def`` — raises ``NotKernel`` with what is
outside (and the line, inside a ``def``), so that the caller refuses the deck with a
code before it runs.
"""

from __future__ import annotations

from collections import ChainMap
from collections.abc import Callable, Mapping
from dataclasses import dataclass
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
#: the longest program a ``def`` may become: each ``if`` whose test depends on a
#: parameter copies the statements after it into both branches, so k such ``if`` in a
#: row make 2**k copies; a law of a few branches is some tens of operations
MAX_DEFINITION_OPERATIONS = 4096


class NotKernel(Exception):
    """The expression uses something the kernel cannot evaluate; the message says what."""


@dataclass(frozen=True)
class Definition:
    """A ``def`` of the deck that a formula calls: its tree and the names its body sees
    besides its own (the deck's namespace when the time loop is built, as a call at
    that moment would see them)."""

    node: ast.FunctionDef
    names: Mapping[str, Any]


class Defined:
    """A ``def`` of the deck as a value: the interpreter's functions derive from it
    (``interpreter/execution.py``) and give the compiler their Definition."""

    def definition(self) -> Definition:
        raise NotImplementedError


#: a formula the expression calls → (its expression, its parameters, its frozen names),
#: a deck function it calls → its Definition, or None for any other value
Inline = Callable[
    [Any], "tuple[ast.Expr, tuple[str, ...], Mapping[str, Any]] | Definition | None"]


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
            compiled = self.compiled(node)
            if compiled is not None or not any(isinstance(inner, ast.Call)
                                               for inner in ast.walk(node)):
                return (("const", self.constant(node, compiled)),)
            # it calls a formula or a def with values known now: inlined like any call
        method = getattr(self, "node_" + type(node).__name__, None)
        if method is None:
            raise NotKernel(f"{_describe(node)} cannot be evaluated in the time loop")
        return method(node)

    def depends(self, node: ast.Expr) -> bool:
        """Whether the value of ``node`` depends on a parameter of the formula."""
        return any(isinstance(inner, ast.Name) and inner.id in self.arguments
                   for inner in ast.walk(node))

    def compiled(self, node: ast.Expr) -> Callable[[Mapping[str, Any]], Any] | None:
        """The closures of a subtree without parameters (None: outside their subset)."""
        return compile_expression(node, (), self.bound, pure=lambda value: False)

    def value(self, node: ast.Expr, compiled: Any = None) -> Any:
        """A subtree without parameters, evaluated now as the evaluator would."""
        compiled = compiled or self.compiled(node)
        try:
            return compiled({}) if compiled is not None else None
        except Exception as error:  # noqa: BLE001 — said as what the kernel cannot hold
            raise NotKernel(f"{_describe(node)} cannot be evaluated: {error}") from None

    def constant(self, node: ast.Expr, compiled: Any = None) -> float:
        """``value``, which must be a real number."""
        value = self.value(node, compiled)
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
                            "loop (math functions, formulas and defs of the deck only)")
        if self.depth >= _MAX_INLINE_DEPTH:
            raise NotKernel("formulas call each other too deeply for the time loop")
        if isinstance(formula, Definition):
            return _Body(formula, self.inline, self.depth + 1).call(node, self)
        expression, parameters, bound = formula
        if len(node.args) + len(node.keywords) != len(parameters):
            raise NotKernel(f"the call {_describe(node)} gives {len(node.args)} "
                            f"value(s) to a formula of {len(parameters)} parameter(s)")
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


class _Body:
    """One call of a ``def``: its body turned into one program (module docstring).

    The names the body assigns, its parameters included, are its locals (as in Python:
    one read before its assignment is an error). A local whose value depends on a
    parameter of the formula holds the program of that value; any other holds its value
    now, so that what is known now is computed now, as in a formula."""

    def __init__(self, definition: Definition, inline: Inline, depth: int):
        self.definition, self.inline, self.depth = definition, inline, depth
        function = definition.node
        self.where = f"def {function.name} (line {function.span.line})"
        self.locals = {p.name for p in function.params.params}
        for statement in function.body:
            for inner in ast.walk(statement):
                if isinstance(inner, ast.Assign | ast.AugAssign):
                    targets = inner.targets if isinstance(inner, ast.Assign) else [inner.target]
                    self.locals.update(t.id for t in targets if isinstance(t, ast.Name))

    def refuse(self, node: ast.Node, what: str) -> NotKernel:
        return NotKernel(f"{self.where}, line {node.span.line}: {what}")

    def call(self, node: ast.Call, caller: _Scope) -> Program:
        """The program of ``node``, a call of this def with the caller's arguments."""
        function = self.definition.node
        params = function.params.params
        if function.decorators or function.is_async:
            raise self.refuse(function, "a decorated or async def cannot be evaluated in "
                              "the time loop")
        odd = [p.name for p in params if p.kind not in ("normal", "posonly")]
        if odd:
            raise self.refuse(function, f"the parameter(s) {odd} cannot be given in the "
                              "time loop (plain parameters only)")
        names = [p.name for p in params]
        if len(node.args) > len(names):
            raise NotKernel(f"the call {_describe(node)} gives {len(node.args)} value(s) "
                            f"to {self.where}, of {len(names)} parameter(s)")
        given = dict(zip(names, node.args, strict=False))
        for keyword in node.keywords:
            if keyword.name not in names or keyword.name in given:
                raise NotKernel(f"the call {_describe(node)} names '{keyword.name}', not "
                                f"a free parameter of {self.where}")
            given[keyword.name] = keyword.value
        programs: dict[str, Program] = {}
        values: dict[str, Any] = {}
        for param in params:
            if param.name in given:
                argument, scope = given[param.name], caller
            elif param.default is not None:  # evaluated at the call, as the interpreter does
                argument, scope = param.default, self.scope({}, {})
            else:
                raise NotKernel(f"the call {_describe(node)} gives no value to the "
                                f"parameter '{param.name}' of {self.where}")
            self.bind(param.name, argument, scope, programs, values)
        return self.block(function.body, programs, values)

    def scope(self, programs: dict[str, Program], values: dict[str, Any]) -> _Scope:
        return _Scope(programs, ChainMap(values, self.definition.names), self.inline,
                      self.depth)

    @staticmethod
    def bind(name: str, node: ast.Expr, scope: _Scope, programs: dict[str, Program],
             values: dict[str, Any]) -> None:
        """``name = node``: a program when it depends on a parameter, else its value."""
        compiled = None if scope.depends(node) else scope.compiled(node)
        if compiled is None:
            programs[name] = scope.program(node)
            values.pop(name, None)
        else:
            values[name] = scope.value(node, compiled)
            programs.pop(name, None)

    def expression(self, node: ast.Expr, statement: ast.Stmt,
                   programs: dict[str, Program], values: dict[str, Any]) -> _Scope:
        """The scope to compile ``node`` of ``statement`` in, once sure that it reads no
        local before its assignment."""
        for inner in ast.walk(node):
            if isinstance(inner, ast.Name) and inner.id in self.locals \
                    and inner.id not in programs and inner.id not in values:
                raise self.refuse(statement, f"'{inner.id}' is read before it is assigned")
        return self.scope(programs, values)

    def block(self, statements: list[ast.Stmt], programs: dict[str, Program],
              values: dict[str, Any], last: ast.Node | None = None) -> Program:
        """The program of the value ``statements`` return, the locals being as given
        (``last``: the statement to name if they end without a return, when none)."""
        programs, values = dict(programs), dict(values)
        for index, statement in enumerate(statements):
            if isinstance(statement, ast.Pass) or isinstance(statement, ast.ExprStmt) \
                    and isinstance(statement.value, ast.Constant):
                continue  # pass, a docstring
            if isinstance(statement, ast.Assign | ast.AugAssign):
                self.assign(statement, programs, values)
                continue
            if isinstance(statement, ast.Return):
                if statement.value is None:
                    raise self.refuse(statement, "'return' without a value gives None, "
                                      "not a number")
                scope = self.expression(statement.value, statement, programs, values)
                return self.checked(scope.program(statement.value), statement)
            if isinstance(statement, ast.If):
                rest = statements[index + 1:]
                scope = self.expression(statement.test, statement, programs, values)
                known = None if scope.depends(statement.test) else \
                    scope.compiled(statement.test)
                if known is not None:  # a test known now: Python's truth of its value
                    taken = statement.body if scope.value(statement.test, known) \
                        else statement.orelse
                    return self.block([*taken, *rest], programs, values, statement)
                return self.checked(
                    (*scope.program(statement.test),
                     *self.block([*statement.body, *rest], programs, values, statement),
                     *self.block([*statement.orelse, *rest], programs, values, statement),
                     ("select", 0.0)), statement)
            raise self.refuse(statement, f"{_statement(statement)} cannot be evaluated in "
                              "the time loop (a def called by a formula holds assignments "
                              "to names, if/elif/else, pass and return)")
        where = statements[-1] if statements else last or self.definition.node
        raise self.refuse(where, "the def can end without 'return' after this "
                          "statement: its value would be None, not a number")

    def assign(self, statement: ast.Assign | ast.AugAssign, programs: dict[str, Program],
               values: dict[str, Any]) -> None:
        if isinstance(statement, ast.AugAssign):
            targets = [statement.target]
            value: ast.Expr = ast.BinOp(op=statement.op, left=statement.target,
                                        right=statement.value, span=statement.span)
        else:
            targets, value = statement.targets, statement.value
        if not all(isinstance(target, ast.Name) for target in targets):
            raise self.refuse(statement, "only a plain name can be assigned in the time "
                              "loop (no unpacking, item or attribute)")
        if isinstance(statement, ast.AugAssign) and statement.op not in _OPERATORS:
            raise self.refuse(statement, f"the operator {statement.op}= cannot be "
                              "evaluated in the time loop")
        scope = self.expression(value, statement, programs, values)
        first = targets[0].id
        self.bind(first, value, scope, programs, values)
        for target in targets[1:]:
            if first in programs:
                programs[target.id] = programs[first]
                values.pop(target.id, None)
            else:
                values[target.id] = values[first]
                programs.pop(target.id, None)

    def checked(self, program: Program, statement: ast.Stmt) -> Program:
        if len(program) > MAX_DEFINITION_OPERATIONS:
            raise self.refuse(statement, f"its branches make a program of more than "
                              f"{MAX_DEFINITION_OPERATIONS} operations (each 'if' on a "
                              "parameter copies what follows it): write fewer 'if' in a "
                              "row, or nest them with elif")
        return program


def _statement(node: ast.Stmt) -> str:
    """A short name of a statement for messages."""
    return {"For": "a 'for' loop", "While": "a 'while' loop", "FunctionDef": "a nested def",
            "Global": "'global'", "Nonlocal": "'nonlocal'", "Try": "'try'",
            "ExprStmt": "an expression statement (a call for its effect)",
            "Raise": "'raise'", "With": "'with'", "Import": "an import",
            "ImportFrom": "an import", "Delete": "'del'", "Assert": "'assert'",
            "AnnAssign": "an annotated assignment", "ClassDef": "a class",
            "Break": "'break'", "Continue": "'continue'"}.get(
                type(node).__name__, f"a '{type(node).__name__}' statement")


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
