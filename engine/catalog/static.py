"""Whole-deck static validation, in one pass, before anything runs.

The deck's statements are walked in order (including the bodies of ``for``, ``if``,
``while``, ``def``, ``try``, ``with``) with a static environment: names bound by
commands (with the concept type the catalog says they produce), by CO() outputs of
macros, plain variables (folded to their value when they are simple arithmetic on
literals), loop variables, functions, imports, and the builtin names a deck may use.
Every call of a catalog command is checked by the same checker as the run-time
``bind``; a wrong concept passed three commands later is caught because types travel
with the names. Values that only the run can tell are accepted (``bind`` checks them
then). Nothing is evaluated except literal arithmetic and math functions on literals.
"""

from __future__ import annotations

import difflib
import math
import numbers
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ressort.base.diagnostics import Diagnostic, Span
from ressort.catalog.bind import outputs as outputs_of
from ressort.catalog.bind import result_type as result_type_of
from ressort.catalog.bind import unknown_command
from ressort.catalog.check import Checker
from ressort.catalog.kernel_formulas import (
    TRANSIENT_COMMANDS,
    StaticFormula,
    excitation_problems,
    record_formula,
    static_value,
)
from ressort.catalog.schema import Command
from ressort.catalog.tables import column_problems, columns_made
from ressort.catalog.values import (
    UNKNOWN,
    Arg,
    Output,
    StaticConcept,
    StaticFactor,
    StaticSeq,
)
from ressort.syntax import ast

MATH_NAMES = frozenset(name for name in dir(math) if not name.startswith("_"))
PYTHON_BUILTINS = frozenset({
    "abs", "min", "max", "int", "float", "str", "len", "range", "round", "sum", "list",
    "tuple", "dict", "print", "zip", "enumerate", "sorted", "map", "bool", "True", "False",
    "None", "reversed", "any", "all", "set", "divmod", "isinstance", "type", "repr",
    "format", "filter", "complex", "chr", "ord", "iter", "next", "hasattr", "getattr",
    "object", "Exception", "ValueError", "KeyError", "IndexError", "TypeError",
    "ZeroDivisionError", "AssertionError", "NotImplementedError", "RuntimeError",
    "NameError", "ArithmeticError", "ImportError", "OSError", "IOError", "StopIteration",
    "LookupError", "Warning", "UserWarning", "FloatingPointError", "OverflowError",
    "__name__", "__file__",
})
DECK_BUILTINS = frozenset({"_F", "CO", "INCLUDE", "aster"})
BUILTINS = MATH_NAMES | PYTHON_BUILTINS | DECK_BUILTINS
#: math functions whose cost grows with their integer arguments: never folded here (the
#: interpreter runs them with size caps)
_UNBOUNDED_MATH = frozenset({"factorial", "comb", "perm", "prod", "lcm", "gcd", "isqrt",
                             "fsum", "ldexp"})
FOLDABLE_CALLS: dict[str, Callable[..., Any]] = {
    **{name: getattr(math, name) for name in MATH_NAMES
       if callable(getattr(math, name)) and name not in _UNBOUNDED_MATH},
    "abs": abs, "min": min, "max": max, "int": int, "float": float, "round": round,
}
_BINARY: dict[str, Callable[[Any, Any], Any]] = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv,
    "//": operator.floordiv, "%": operator.mod, "**": operator.pow,
}


@dataclass
class Symbol:
    """What the validator knows of a name: a concept (with its type), a value, or less."""

    kind: str  # 'concept' | 'value' | 'function' | 'module' | 'unknown'
    value: Any = UNKNOWN
    type_name: str | None = None
    origin: str | None = None

    def static_value(self, name: str) -> Any:
        if self.kind == "concept":
            return StaticConcept(self.type_name, name, self.origin)
        if self.kind == "value":
            return self.value
        return UNKNOWN


class Scope:
    def __init__(self, parent: Scope | None = None, function: bool = False):
        self.names: dict[str, Symbol] = {}
        self.parent = parent
        self.function = function or (parent.function if parent else False)

    def find(self, name: str) -> Symbol | None:
        scope: Scope | None = self
        while scope is not None:
            if name in scope.names:
                return scope.names[name]
            scope = scope.parent
        return None

    def remove(self, name: str) -> None:
        scope: Scope | None = self
        while scope is not None:
            if name in scope.names:
                del scope.names[name]
                return
            scope = scope.parent

    def visible(self) -> set[str]:
        names: set[str] = set()
        scope: Scope | None = self
        while scope is not None:
            names |= set(scope.names)
            scope = scope.parent
        return names


class StopDeck(Exception):
    """FIN() reached at the top level: the reference code ignores the rest."""


#: how the validator reads ``INCLUDE(UNITE=n)``: the unit and the call's span → the
#: included module (None when it cannot be read) and the diagnostics of its reading
IncludeReader = Callable[[int, Span | None], tuple[ast.Module | None, list[Diagnostic]]]

#: INCLUDE inside included files, this deep at most (a file that includes itself)
MAX_INCLUDE_DEPTH = 8


class Validator:
    def __init__(self, module: ast.Module, catalog: Mapping[str, Command],
                 names: Scope | None = None, include: IncludeReader | None = None):
        self.module = module
        self.catalog = catalog
        self.diagnostics: list[Diagnostic] = []
        self.table_columns: dict[str, dict[str, str]] = {}  # CREA_TABLE origin → columns
        self.formulas: dict[str, StaticFormula] = {}  # FORMULE name → what the text tells
        # ``names``: what the previous command files of the session left (kept up to date)
        self.scope = names if names is not None else Scope()
        self.include = include
        self._include_depth = 0
        self.module_names = bound_names(module.body, deep=True)
        self.star_import = False
        self._context: list[str] = []  # keyword path of the value being read, for messages

    def run(self) -> list[Diagnostic]:
        try:
            for statement in self.module.body:
                self._statement(statement, top=True)
        except StopDeck:
            pass
        return self.diagnostics

    # ------------------------------------------------------------------ statements
    def _block(self, statements: list[ast.Stmt]) -> None:
        for statement in statements:
            self._statement(statement, top=False)

    def _statement(self, node: ast.Stmt, top: bool) -> None:
        if isinstance(node, ast.ExprStmt):
            value = node.value
            if isinstance(value, ast.Call) and self._command_name(value):
                self._command(value, None, statement=True)
                if top and value.func.id == "FIN":  # type: ignore[union-attr]
                    raise StopDeck
            else:
                self._expr(value)
        elif isinstance(node, ast.Assign):
            self._assign(node.targets, node.value)
        elif isinstance(node, ast.AnnAssign):
            self._expr(node.annotation)
            if node.value is not None:
                self._assign([node.target], node.value)
        elif isinstance(node, ast.AugAssign):
            current = self._expr(node.target)
            value = self._expr(node.value)
            folded = _fold_binary(node.op, current, value)
            if isinstance(node.target, ast.Name):
                self._bind_name(node.target.id, _value_symbol(folded))
            else:
                self._mutated(node.target)
        elif isinstance(node, ast.If):
            self._expr(node.test)
            self._block(node.body)
            self._block(node.orelse)
        elif isinstance(node, ast.For):
            self._expr(node.iter)
            self._prebind(node.body)
            self._bind_target(node.target, UNKNOWN)
            self._block(node.body)
            self._block(node.orelse)
        elif isinstance(node, ast.While):
            self._prebind(node.body)
            self._expr(node.test)
            self._block(node.body)
            self._block(node.orelse)
        elif isinstance(node, ast.FunctionDef):
            self._function(node)
        elif isinstance(node, ast.ClassDef):
            for expr in [*node.bases, *node.decorators]:
                self._expr(expr)
            self._bind_name(node.name, Symbol("function"))
        elif isinstance(node, ast.Return):
            if node.value is not None:
                self._expr(node.value)
        elif isinstance(node, ast.Import):
            for alias in node.names:
                self._bind_name(alias.asname or alias.name.split(".")[0], Symbol("module"))
        elif isinstance(node, ast.ImportFrom):
            for alias in node.names:
                if alias.name == "*":
                    if node.module != "math":
                        self.star_import = True
                else:
                    self._bind_name(alias.asname or alias.name, Symbol("unknown"))
        elif isinstance(node, ast.Try):
            self._block(node.body)
            for handler in node.handlers:
                if handler.type is not None:
                    self._expr(handler.type)
                if handler.name:
                    self._bind_name(handler.name, Symbol("unknown"))
                self._block(handler.body)
            self._block(node.orelse)
            self._block(node.finalbody)
        elif isinstance(node, ast.With):
            for item in node.items:
                self._expr(item.context)
                if item.target is not None:
                    self._bind_target(item.target, UNKNOWN)
            self._block(node.body)
        elif isinstance(node, ast.Delete):
            for target in node.targets:
                if isinstance(target, ast.Name):
                    self._expr(target)
                    self.scope.remove(target.id)
                else:
                    self._expr(target)
                    self._mutated(target)
        elif isinstance(node, ast.Assert):
            self._expr(node.test)
            if node.msg is not None:
                self._expr(node.msg)
        elif isinstance(node, ast.Raise):
            for expr in (node.exc, node.cause):
                if expr is not None:
                    self._expr(expr)
        # Pass, Break, Continue, Global, Match: nothing to check

    def _assign(self, targets: list[ast.Expr], value: ast.Expr) -> None:
        if isinstance(value, ast.Call) and self._command_name(value):
            first = targets[0] if targets else None
            target_name = first.id if isinstance(first, ast.Name) else None
            symbol = self._command(value, target_name)
            for target in targets:
                if isinstance(target, ast.Name):
                    self._bind_name(target.id, symbol)
                else:
                    self._bind_target(target, UNKNOWN)
            return
        static = self._expr(value)
        for target in targets:
            self._bind_target(target, static)

    def _function(self, node: ast.FunctionDef) -> None:
        for expr in node.decorators:
            self._expr(expr)
        for param in node.params.params:
            if param.default is not None:
                self._expr(param.default)
        self._bind_name(node.name, Symbol("function"))
        outer = self.scope
        self.scope = Scope(outer, function=True)
        try:
            for param in node.params.params:
                self.scope.names[param.name] = Symbol("unknown")
            for name in bound_names(node.body, deep=False):
                self.scope.names.setdefault(name, Symbol("unknown"))
            self._block(node.body)
        finally:
            self.scope = outer

    def _prebind(self, body: list[ast.Stmt]) -> None:
        """Names a loop body binds may be used before, on a later iteration."""
        for name in bound_names(body, deep=False):
            if self.scope.find(name) is None:
                self.scope.names[name] = Symbol("unknown")

    def _bind_name(self, name: str, symbol: Symbol) -> None:
        self.scope.names[name] = symbol

    def _bind_target(self, target: ast.Expr, value: Any) -> None:
        if isinstance(target, ast.Name):
            self._bind_name(target.id, _symbol_for(value))
        elif isinstance(target, ast.Tuple | ast.List):
            items = value.items if isinstance(value, StaticSeq) else None
            if items is not None and len(items) != len(target.elts):
                items = None
            for index, element in enumerate(target.elts):
                self._bind_target(element, items[index].value if items else UNKNOWN)
        elif isinstance(target, ast.Starred):
            self._bind_target(target.value, UNKNOWN)
        else:  # subscript or attribute: the base must exist, and its value changes
            self._expr(target)
            self._mutated(target)

    def _mutated(self, node: ast.Expr) -> None:
        """The deck's list (dict, array) under ``node`` changes (an item assigned, a
        method such as append called): its folded value is no longer known."""
        while isinstance(node, ast.Subscript | ast.Attribute):
            node = node.value
        if isinstance(node, ast.Name):
            symbol = self.scope.find(node.id)
            if symbol is not None and symbol.kind == "value":
                self._bind_name(node.id, Symbol("unknown"))

    # ------------------------------------------------------------------ commands
    def _command_name(self, call: ast.Call) -> str | None:
        func = call.func
        if isinstance(func, ast.Name) and func.id in self.catalog:
            symbol = self.scope.find(func.id)
            if symbol is None:
                return func.id
        return None

    def _command(self, call: ast.Call, target: str | None, statement: bool = False) -> Symbol:
        name = call.func.id  # type: ignore[union-attr]
        schema = self.catalog[name]
        for arg in call.args:
            self._expr(arg)
            self._report("E-CATALOG-POSITIONAL", f"{name} takes keyword arguments only",
                         arg.span, name, hint="write KEYWORD=value")
        args: dict[str, Arg] = {}
        partial = False
        reuse: ast.Keyword | None = None
        saved = self._context
        for keyword in call.keywords:
            self._context = [name, keyword.name or "**"]
            if keyword.name is None:
                self._expr(keyword.value)
                partial = True
            elif keyword.name == "reuse":
                reuse = keyword
                self._expr(keyword.value)
            else:
                args[keyword.name] = Arg(self._expr(keyword.value),
                                         keyword.name_span or keyword.span, keyword.value.span)
        self._context = saved
        checker = Checker(schema, call.func.span)
        bound = checker.run(args, partial=partial)
        self.diagnostics += checker.diagnostics
        self._check_reuse(schema, reuse, target, call)
        self._check_formulas(name, target, bound, args)
        made = columns_made(name, bound)
        if made is not None:
            self.table_columns[f"{name} at line {call.span.line}"] = made
        for code, message, keyword, hint in column_problems(name, bound, self.table_columns):
            where = args.get(keyword)
            self._report(code, message, (where.value_span or where.name_span) if where
                         else call.func.span,
                         f"{name} / {keyword}", hint=hint)
        produced = result_type_of(self.catalog, name, bound) if schema.result else None
        if schema.result is not None and target is None and statement:
            self._report("E-RESULT-UNNAMED", f"{name} produces a concept; assign it to a name",
                         call.func.span, name, hint=f"write NAME = {name}(...)")
        origin = f"{name} at line {call.span.line}"
        for output_name, output_type in outputs_of(self.catalog, name, bound):
            self._bind_name(output_name, Symbol("concept", type_name=output_type, origin=origin))
        if name == "DETRUIRE":
            for occurrence in bound.get("CONCEPT", []) or []:
                if isinstance(occurrence, dict):
                    for concept in occurrence.get("NOM", ()) or ():
                        if isinstance(concept, StaticConcept):
                            self.scope.remove(concept.name)
        if schema.result is None:
            return Symbol("unknown")
        return Symbol("concept", type_name=produced, origin=origin)

    def _check_formulas(self, name: str, target: str | None, bound: dict[str, Any],
                        args: dict[str, Arg]) -> None:
        """Record a FORMULE; refuse a FONC_MULT formula the time loop cannot run
        (catalog/kernel_formulas.py), as the run would."""
        if name == "FORMULE" and target is not None:
            self.formulas[target] = record_formula(bound, self._frozen_value)
        if name not in TRANSIENT_COMMANDS:
            return
        where = args.get("EXCIT")
        for index, reason in excitation_problems(bound, self.formulas):
            span = (where.value_span or where.name_span) if where else None
            if where is not None and isinstance(where.value, StaticSeq) \
                    and index < len(where.value.items):
                span = where.value.items[index].value_span or span  # the occurrence
            self._report("E-DYNA-FORMULA", reason, span,
                         f"{name} / EXCIT[{index + 1}] / FONC_MULT",
                         hint="write the load with the arithmetic and math functions of "
                              "INST, or tabulate it first with CALC_FONC_INTERP")

    def _frozen_value(self, name: str) -> Any:
        """The value a FORMULE written here freezes for ``name`` (None: math or builtin)."""
        symbol = self.scope.find(name)
        if symbol is None:
            return None
        if symbol.kind == "concept" and symbol.type_name == "formule" and name in self.formulas:
            return self.formulas[name]
        return static_value(symbol.kind, name, symbol.static_value(name))

    def _check_reuse(self, schema: Command, reuse: ast.Keyword | None, target: str | None,
                     call: ast.Call) -> None:
        name = schema.name
        if reuse is None:
            if schema.reuse == "required":
                self._report("E-REUSE", f"{name} modifies a concept in place and needs reuse=",
                             call.func.span, name,
                             hint=f"write {target or 'X'} = {name}(reuse={target or 'X'}, ...)")
            return
        span = reuse.name_span or reuse.span
        if schema.reuse == "no":
            self._report("E-REUSE", f"{name} does not accept reuse=", span, f"{name} / reuse",
                         hint=f"remove reuse=; {name} creates a new concept")
            return
        value = reuse.value
        if target is None or not isinstance(value, ast.Name) or value.id != target:
            given = value.id if isinstance(value, ast.Name) else "an expression"
            self._report("E-REUSE", f"reuse= must name the concept being assigned "
                         f"({target or 'no assignment'}), not {given}", value.span,
                         f"{name} / reuse",
                         hint=f"write {target or 'X'} = {name}(reuse={target or 'X'}, ...)")

    # ------------------------------------------------------------------ expressions
    def _expr(self, node: ast.Expr | None) -> Any:
        if node is None:
            return UNKNOWN
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.Name):
            return self._name(node)
        if isinstance(node, ast.Call):
            return self._call(node)
        if isinstance(node, ast.Tuple | ast.List):
            return StaticSeq([Arg(self._item(e, index), None, e.span)
                              for index, e in enumerate(node.elts, start=1)])
        if isinstance(node, ast.Dict):
            return self._dict(node)
        if isinstance(node, ast.UnaryOp):
            operand = self._expr(node.operand)
            return _fold_unary(node.op, operand)
        if isinstance(node, ast.BinOp):
            return _fold_binary(node.op, self._expr(node.left), self._expr(node.right))
        if isinstance(node, ast.ListComp | ast.SetComp | ast.GeneratorExp | ast.DictComp):
            self._comprehension(node)
            return UNKNOWN
        if isinstance(node, ast.Lambda):
            outer = self.scope
            self.scope = Scope(outer, function=True)
            try:
                for param in node.params.params:
                    self.scope.names[param.name] = Symbol("unknown")
                self._expr(node.body)
            finally:
                self.scope = outer
            return UNKNOWN
        if isinstance(node, ast.NamedExpr):
            value = self._expr(node.value)
            self._bind_name(node.target.id, _symbol_for(value))
            return value
        if isinstance(node, ast.Subscript):
            base = self._expr(node.value)
            index = self._expr(node.index)
            if isinstance(base, StaticSeq) and isinstance(index, int) and \
                    not isinstance(index, bool) and -len(base.items) <= index < len(base.items):
                return base.items[index].value
            return UNKNOWN
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.Expr):
                self._expr(child)
            elif isinstance(child, ast.Keyword | ast.DictItem):
                self._expr(child.value)
        return UNKNOWN

    def _item(self, node: ast.Expr, index: int) -> Any:
        if not self._context:
            return self._expr(node)
        last = self._context[-1]
        self._context[-1] = f"{last}[{index}]"
        try:
            return self._expr(node)
        finally:
            self._context[-1] = last

    def _name(self, node: ast.Name) -> Any:
        symbol = self.scope.find(node.id)
        if symbol is not None:
            return symbol.static_value(node.id)
        if node.id in BUILTINS:
            return getattr(math, node.id) if node.id in ("pi", "e", "tau") else UNKNOWN
        if self.scope.function and node.id in self.module_names:
            return UNKNOWN
        if self.star_import:
            return UNKNOWN
        visible = sorted(self.scope.visible() | BUILTINS)
        close = difflib.get_close_matches(node.id, visible, n=3, cutoff=0.7)
        hint = ("did you mean " + " or ".join(close) + "?") if close else \
            f"define {node.id} before this line"
        self._report("E-NAME-UNDEFINED", f"name {node.id} is not defined", node.span,
                     " / ".join(self._context) or None, hint=hint)
        return UNKNOWN

    def _call(self, node: ast.Call) -> Any:
        func = node.func
        if isinstance(func, ast.Name):
            name = func.id
            if self._command_name(node):
                symbol = self._command(node, None)
                return symbol.static_value(name) if symbol.kind == "concept" else UNKNOWN
            if self.scope.find(name) is None:
                if name == "_F":
                    return self._factor(node)
                if name == "CO":
                    return self._output(node)
                if name == "INCLUDE":
                    return self._include(node)
                if name not in BUILTINS and _looks_like_command(name) and \
                        not (self.scope.function and name in self.module_names):
                    self.diagnostics.append(unknown_command(self.catalog, name, func.span))
                    self._unknown_command_outputs(name, node)
                    return UNKNOWN
                if name in FOLDABLE_CALLS and not node.keywords:
                    values = [self._expr(arg) for arg in node.args]
                    return _fold_call(FOLDABLE_CALLS[name], values)
        self._expr(func)
        self._arguments(node)
        if isinstance(func, ast.Attribute):  # l.append(x), l.sort(): l changes
            self._mutated(func)
        return UNKNOWN

    def _include(self, node: ast.Call) -> Any:
        """``INCLUDE(UNITE=n)``: the included file's statements checked here, in this
        scope, as the run executes them (when the check knows the deck's units)."""
        self._arguments(node)
        unit = next((self._expr(k.value) for k in node.keywords if k.name == "UNITE"),
                    UNKNOWN)
        if self.include is None or isinstance(unit, bool) or not isinstance(unit, int):
            return UNKNOWN
        if self._include_depth >= MAX_INCLUDE_DEPTH:
            self._report("E-INCLUDE", f"INCLUDE nested more than {MAX_INCLUDE_DEPTH} deep "
                         "(a file that includes itself?)", node.span, "INCLUDE")
            return UNKNOWN
        module, diagnostics = self.include(unit, node.span)
        self.diagnostics += diagnostics
        if module is not None and not any(d.is_error for d in diagnostics):
            self._include_depth += 1
            saved = self.module_names
            self.module_names = saved | bound_names(module.body, deep=True)
            try:
                self._block(module.body)
            finally:
                self._include_depth -= 1
                self.module_names = saved
        return UNKNOWN

    def _unknown_command_outputs(self, name: str, node: ast.Call) -> None:
        """Check an unknown command's arguments as expressions, and bind the concepts it
        would create with ``CO("NAME")`` (their type unknown): the one wall is reported
        once, at the command, not again at every later use of its outputs."""
        values = [self._expr(arg) for arg in node.args]
        values += [self._expr(keyword.value) for keyword in node.keywords]
        origin = f"{name} at line {node.span.line}" if node.span else name
        for output in _outputs_in(values):
            self._bind_name(output, Symbol("concept", type_name=None, origin=origin))

    def _arguments(self, node: ast.Call) -> None:
        for arg in node.args:
            self._expr(arg)
        for keyword in node.keywords:
            self._expr(keyword.value)

    def _factor(self, node: ast.Call) -> StaticFactor:
        for arg in node.args:
            self._expr(arg)
            self._report("E-CATALOG-POSITIONAL", "_F() takes keyword arguments only", arg.span,
                         None, hint="write _F(KEYWORD=value, ...)")
        factor = StaticFactor(span=node.span)
        for keyword in node.keywords:
            self._context.append(keyword.name or "**")
            try:
                if keyword.name is None:
                    self._expr(keyword.value)
                    factor.partial = True
                else:
                    factor.args[keyword.name] = Arg(self._expr(keyword.value),
                                                    keyword.name_span or keyword.span,
                                                    keyword.value.span)
            finally:
                self._context.pop()
        return factor

    def _output(self, node: ast.Call) -> Any:
        self._arguments(node)
        if len(node.args) == 1 and not node.keywords and isinstance(node.args[0], ast.Constant) \
                and isinstance(node.args[0].value, str) and node.args[0].value.isidentifier():
            return Output(node.args[0].value, node.span)
        self._report("E-CO", "CO() takes the name of the concept to create, as a string",
                     node.span, None, hint='write CO("NAME")')
        return UNKNOWN

    def _dict(self, node: ast.Dict) -> Any:
        factor = StaticFactor(span=node.span)
        for item in node.items:
            value = self._expr(item.value)
            if item.key is None:
                factor.partial = True
                continue
            key = self._expr(item.key)
            if isinstance(key, str):
                factor.args[key] = Arg(value, item.key.span, item.value.span)
            else:
                factor.partial = True
        return factor

    def _comprehension(self, node: ast.Expr) -> None:
        outer = self.scope
        self.scope = Scope(outer)
        try:
            for generator in node.generators:  # type: ignore[attr-defined]
                self._expr(generator.iter)
                self._bind_target(generator.target, UNKNOWN)
                for condition in generator.ifs:
                    self._expr(condition)
            if isinstance(node, ast.DictComp):
                self._expr(node.key)
                self._expr(node.value)
            else:
                self._expr(node.elt)  # type: ignore[attr-defined]
        finally:
            self.scope = outer

    # ------------------------------------------------------------------ reports
    def _report(self, code: str, message: str, span: Span | None, path: str | None,
                hint: str | None = None) -> None:
        self.diagnostics.append(Diagnostic(code, message, span, hint=hint, path=path))


def validate(module: ast.Module, catalog: Mapping[str, Command], names: Scope | None = None,
             include: IncludeReader | None = None) -> list[Diagnostic]:
    """The deck's diagnostics. ``names``: the scope a previous command file of the same
    session left (updated with what this one binds); ``include`` reads INCLUDEd units."""
    return Validator(module, catalog, names, include).run()


# ----------------------------------------------------------------------------- helpers


def _outputs_in(values: list[Any]) -> list[str]:
    """The names of the ``CO("NAME")`` outputs in checked argument values, at any depth
    of lists and ``_F`` occurrences."""
    found: list[str] = []
    pending = list(values)
    while pending:
        value = pending.pop()
        if isinstance(value, Output):
            found.append(value.name)
        elif isinstance(value, StaticSeq):
            pending += [item.value for item in value.items]
        elif isinstance(value, StaticFactor):
            pending += [arg.value for arg in value.args.values()]
    return found


def _looks_like_command(name: str) -> bool:
    return any(c.isalpha() for c in name) and name == name.upper() and len(name) > 1


def _symbol_for(value: Any) -> Symbol:
    if isinstance(value, StaticConcept):
        return Symbol("concept", type_name=value.type_name, origin=value.origin)
    return _value_symbol(value)


def _value_symbol(value: Any) -> Symbol:
    if value is UNKNOWN:
        return Symbol("unknown")
    return Symbol("value", value=value)


def _number(value: Any) -> bool:
    return isinstance(value, numbers.Number) and not isinstance(value, bool)


def _fold_unary(op: str, value: Any) -> Any:
    if not _number(value):
        return UNKNOWN
    if op == "-":
        return -value
    if op == "+":
        return +value
    return UNKNOWN


def _fold_binary(op: str, left: Any, right: Any) -> Any:
    function = _BINARY.get(op)
    if function is None:
        return UNKNOWN
    if _number(left) and _number(right):
        if op == "**" and (abs(right) > 64 or abs(left) > 1e12):
            return UNKNOWN
        try:
            return function(left, right)
        except (ArithmeticError, ValueError, TypeError):
            return UNKNOWN
    if op == "+" and isinstance(left, str) and isinstance(right, str):
        return left + right
    return UNKNOWN


def _fold_call(function: Callable[..., Any], values: list[Any]) -> Any:
    if not values or not all(_number(v) for v in values):
        return UNKNOWN
    try:
        result = function(*values)
    except (ArithmeticError, ValueError, TypeError):
        return UNKNOWN
    return result if _number(result) else UNKNOWN


def bound_names(statements: list[ast.Stmt], deep: bool) -> set[str]:
    """Names bound by these statements (and, ``deep``, inside nested functions)."""
    names: set[str] = set()

    def targets(node: ast.Expr) -> None:
        if isinstance(node, ast.Name):
            names.add(node.id)
        elif isinstance(node, ast.Tuple | ast.List):
            for element in node.elts:
                targets(element)
        elif isinstance(node, ast.Starred):
            targets(node.value)

    def visit(statement: ast.Stmt) -> None:
        if isinstance(statement, ast.Assign):
            for target in statement.targets:
                targets(target)
            _co_names(statement.value, names)
        elif isinstance(statement, ast.AnnAssign | ast.AugAssign):
            targets(statement.target)
        elif isinstance(statement, ast.For):
            targets(statement.target)
        elif isinstance(statement, ast.FunctionDef | ast.ClassDef):
            names.add(statement.name)
            if deep and isinstance(statement, ast.FunctionDef):
                names.update(bound_names(statement.body, deep=True))
                names.update(p.name for p in statement.params.params)
            return
        elif isinstance(statement, ast.Import | ast.ImportFrom):
            for alias in statement.names:
                if alias.name != "*":
                    names.add(alias.asname or alias.name.split(".")[0])
        elif isinstance(statement, ast.With):
            for item in statement.items:
                if item.target is not None:
                    targets(item.target)
        elif isinstance(statement, ast.Try):
            for handler in statement.handlers:
                if handler.name:
                    names.add(handler.name)
                for inner in handler.body:
                    visit(inner)
        elif isinstance(statement, ast.ExprStmt):
            _co_names(statement.value, names)
        for field_name in ("body", "orelse", "finalbody"):
            for inner in getattr(statement, field_name, []) or []:
                if isinstance(inner, ast.Stmt):
                    visit(inner)

    for statement in statements:
        visit(statement)
    return names


def _co_names(node: ast.Expr, names: set[str]) -> None:
    for inner in ast.walk(node):
        if isinstance(inner, ast.Call) and isinstance(inner.func, ast.Name) \
                and inner.func.id == "CO" and len(inner.args) == 1:
            argument = inner.args[0]
            if isinstance(argument, ast.Constant) and isinstance(argument.value, str):
                names.add(argument.value)
