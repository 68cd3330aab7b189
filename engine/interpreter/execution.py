"""The interpreter: one execution of a validated deck, statement by statement.

(Named apart from ``ressort.commands.session``, the DEBUT/FIN family of commands.)

Deck values are evaluated by ``ressort.expressions.evaluate`` (never Python's eval). A call of a
catalog command is bound through the catalog (types checked, defaults filled), run by
its implementation, and its concept is named, kept in the namespace and written to the
results store. Statements outside the safe subset were already reported statically by
``ressort.interpreter.support``; the checks here are the run-time safety net.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from types import MappingProxyType
from typing import Any

from ressort import catalog
from ressort.base.concepts import Concept, Function, GeneralizedTransient
from ressort.base.diagnostics import DeckError, Diagnostic, Span
from ressort.base.records import record
from ressort.commands import implementation_of
from ressort.commands.context import CommandCall, RunContext
from ressort.dialects import DialectOptions
from ressort.expressions import arrays
from ressort.expressions.concept_methods import info_nonl, info_nonl_text
from ressort.expressions.evaluate import (
    MATH_MODULE,
    MATH_NAMES,
    Evaluator,
    bind_target,
    delete_item,
    fail,
    iterated,
    store_item,
)
from ressort.expressions.modules import ASTER_MODULE, OPAQUE_MODULES, OpaqueModule
from ressort.expressions.postfix import Defined, Definition
from ressort.interpreter.include import MAX_INCLUDE_DEPTH, include_unit, read_included
from ressort.interpreter.support import ModuleAliases, import_problem
from ressort.syntax import ast


@record
class CommandEvent:
    """Reported to the caller after each command (live report, timings in JSON)."""

    name: str
    span: Span
    seconds: float
    result: str | None  # name of the produced concept
    finished: bool = True  # False: the command is starting (for a live "running" line)


def keyword_spans(command: str, node: ast.Call) -> dict[str, Span]:
    """Keyword paths of a command call → spans of their values, for run-time diagnostics.

    Paths are spelled as commands spell them: ``CMD / FACTOR[i] / KEYWORD``; the first
    occurrence of a factor keyword is also reachable without its number.
    """
    spans: dict[str, Span] = {}

    def visit(prefix: str, keywords: list[ast.Keyword]) -> None:
        for keyword in keywords:
            if keyword.name is None:
                continue
            path = f"{prefix} / {keyword.name}"
            spans[path] = keyword.value.span
            occurrences = _factor_occurrences(keyword.value)
            for number, occurrence in enumerate(occurrences, start=1):
                spans[f"{path}[{number}]"] = occurrence.span
                visit(f"{path}[{number}]", occurrence.keywords)
            if occurrences:
                visit(path, occurrences[0].keywords)

    visit(command, node.keywords)
    return spans


def _factor_occurrences(value: ast.Expr) -> list[ast.Call]:
    """The ``_F(...)`` calls of a factor keyword's value (one, or a tuple/list of them)."""
    items = value.elts if isinstance(value, (ast.Tuple, ast.List)) else [value]
    return [item for item in items if isinstance(item, ast.Call)
            and isinstance(item.func, ast.Name) and item.func.id == "_F"]


class StopDeck(Exception):
    """FIN() reached: the reference code ignores anything after it."""


class _Return(Exception):
    def __init__(self, value: Any):
        self.value = value


class DeckFunction(Defined):
    """A ``def`` of the deck: runs its body with the interpreter, in a local scope (and,
    called by a formula of a time loop, is compiled with it: ``definition``)."""

    def __init__(self, node: ast.FunctionDef, execution: DeckExecution):
        self.node, self.execution = node, execution

    def definition(self) -> Definition:
        """Its tree and the names its body would see if called now."""
        return Definition(self.node, self.execution.namespace)

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        params = self.node.params.params
        scope = dict(self.execution.namespace)
        positional = [p for p in params if p.kind in ("normal", "posonly")]
        if len(args) > len(positional):
            raise fail("E-EVAL", f"{self.node.name}() takes {len(positional)} positional "
                       f"arguments but {len(args)} were given", self.node.span)
        for param, value in zip(positional, args, strict=False):
            scope[param.name] = value
        for param in params:
            if param.name in kwargs:
                scope[param.name] = kwargs.pop(param.name)
            elif param.name not in scope or param in positional[len(args):]:
                if param.default is None:
                    raise fail("E-EVAL", f"{self.node.name}() missing argument '{param.name}'",
                               self.node.span)
                scope[param.name] = self.execution.evaluator(scope)(param.default)
        if kwargs:
            raise fail("E-EVAL", f"{self.node.name}() got unexpected arguments {sorted(kwargs)}",
                       self.node.span)
        saved = self.execution.namespace
        self.execution.namespace = scope
        try:
            self.execution.execute_block(self.node.body)
        except _Return as result:
            return result.value
        finally:
            self.execution.namespace = saved
        return None


class DeckExecution:
    """One execution of a deck: its namespace (variables and concepts), the run's
    context and the commands run so far."""

    def __init__(self, ctx: RunContext,
                 on_command: Callable[[CommandEvent], None] | None = None):
        self.ctx = ctx
        self.namespace: dict[str, Any] = {}
        self.on_command = on_command
        self.events: list[CommandEvent] = []
        self.include_depth = 0  # INCLUDE inside included files

    # ------------------------------------------------------------------ statements
    def run(self, module: ast.Module) -> None:
        try:
            self.execute_block(module.body)
        except StopDeck:
            pass

    def execute_block(self, body: list[ast.Stmt]) -> None:
        for statement in body:
            self.execute(statement)

    def execute(self, node: ast.Stmt) -> None:
        self.ctx.statement_span = node.span
        if isinstance(node, ast.Assign):
            self._assign(node)
        elif isinstance(node, ast.ExprStmt):
            value = node.value
            if isinstance(value, ast.Call) and self._command_name(value):
                self.run_command(value, target=None)
            else:
                self.evaluator()(value)
        elif isinstance(node, ast.AugAssign):
            current = self.evaluator()(node.target)
            combined = ast.BinOp(op=node.op, left=ast.Constant(value=current, span=node.span),
                                 right=node.value, span=node.span)
            bind_target(node.target, self.evaluator()(combined), self.namespace,
                        self.evaluator())
        elif isinstance(node, ast.If):
            branch = node.body if self.evaluator()(node.test) else node.orelse
            self.execute_block(branch)
        elif isinstance(node, ast.For):
            self._for(node)
        elif isinstance(node, ast.FunctionDef):
            self.namespace[node.name] = DeckFunction(node, self)
        elif isinstance(node, ast.Return):
            raise _Return(None if node.value is None else self.evaluator()(node.value))
        elif isinstance(node, ast.Assert):
            if not self.evaluator()(node.test):
                message = "assertion failed"
                if node.msg is not None:
                    message += f": {self.evaluator()(node.msg)}"
                raise fail("E-ASSERT", message, node.span)
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            self._import(node)
        elif isinstance(node, ast.Delete):
            self._delete(node)
        elif isinstance(node, ast.Pass):
            pass
        else:
            raise fail("E-NOT-SUPPORTED", f"the '{type(node).__name__}' statement is not "
                       "supported by Ressort", node.span)

    def _assign(self, node: ast.Assign) -> None:
        value = node.value
        if isinstance(value, ast.Call) and self._command_name(value):
            if len(node.targets) == 1 and isinstance(node.targets[0], ast.Subscript):
                self._command_into_item(value, node.targets[0])
                return
            if len(node.targets) != 1 or not isinstance(node.targets[0], ast.Name):
                raise fail("E-NOT-SUPPORTED", "a command result must be assigned to one name "
                           "or one item of a list", node.span)
            self.run_command(value, target=node.targets[0].id)
            return
        if isinstance(value, ast.Tuple) and len(value.elts) == 1 and len(node.targets) == 1 \
                and isinstance(node.targets[0], ast.Name) \
                and isinstance(value.elts[0], ast.Call) and self._command_name(value.elts[0]):
            # ``X = CMD(...),`` (a trailing comma, sdnl105c): Python makes X a tuple holding
            # the result; the reference's supervisor still names the concept X
            name = node.targets[0].id
            self.run_command(value.elts[0], target=name)
            self.namespace[name] = (self.namespace[name],)
            self.ctx.warn("W-RESULT-TUPLE", f"'{name} = {self._command_name(value.elts[0])}"
                          "(...),' ends with a comma: the concept is named "
                          f"{name}, and {name} is a tuple holding it", hint="drop the comma "
                          f"unless {name} is meant as a tuple (a list of one concept)")
            return
        result = self.evaluator()(value)
        for target in node.targets:
            bind_target(target, result, self.namespace, self.evaluator())

    def _command_into_item(self, call: ast.Call, target: ast.Subscript) -> None:
        """``DS[k] = CREA_CHAMP(...)``: the concept goes into the deck's list, named after
        the item (``DS[2]``, a name no deck variable can have) in the results."""
        evaluator = self.evaluator()
        container, index = evaluator(target.value), evaluator(target.index)
        base = target.value.id if isinstance(target.value, ast.Name) else "item"
        name = f"{base}[{index!r}]"
        self.run_command(call, target=name)
        concept = self.namespace.pop(name, None)
        try:
            store_item(container, index, concept)
        except (TypeError, ValueError, IndexError, KeyError) as error:
            raise fail("E-EVAL", f"cannot assign this item: {error}", target.span) from None

    def _delete(self, node: ast.Delete) -> None:
        """``del name`` forgets a Python name (concepts too: DETRUIRE's job, but the
        reference code's decks also ``del`` their arrays); ``del l[i]`` an item."""
        for target in node.targets:
            parts = target.elts if isinstance(target, ast.Tuple | ast.List) else [target]
            for part in parts:
                if isinstance(part, ast.Name):
                    if part.id not in self.namespace:
                        raise fail("E-NAME-UNDEFINED", f"name '{part.id}' is not defined",
                                   part.span)
                    del self.namespace[part.id]
                elif isinstance(part, ast.Subscript):
                    evaluator = self.evaluator()
                    container, index = evaluator(part.value), evaluator(part.index)
                    try:
                        delete_item(container, index)
                    except (TypeError, IndexError, KeyError) as error:
                        raise fail("E-EVAL", f"cannot delete this item: {error}",
                                   part.span) from None
                else:
                    raise fail("E-NOT-SUPPORTED", "del takes names or items of lists and "
                               "dicts", part.span)

    def _for(self, node: ast.For) -> None:
        looped = self.evaluator()(node.iter)
        if arrays.is_array(looped):  # its items as the numbers a deck computes with
            iterable = [arrays.checked(item) for item in looped]
        else:
            iterable = iterated(looped, "loop over", node.iter.span)
        for item in iterable:
            if self.ctx.should_stop():  # a stop signal or the time limit, at each iteration
                self.ctx.statement_span = node.span
                self.ctx.stop_if_interrupted()
            bind_target(node.target, item, self.namespace, self.evaluator())
            self.execute_block(node.body)
        else:
            self.execute_block(node.orelse)

    def _import(self, node: ast.Import | ast.ImportFrom) -> None:
        """Bind what a harmless import names: math as a read-only view of its public
        names (``MATH_MODULE``), the reference code's command modules as nothing."""
        problem = import_problem(node)
        if problem is not None:
            raise DeckError(problem)
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == "math":
                    self.namespace[alias.asname or "math"] = MATH_MODULE
                elif alias.name in arrays.MODULES:
                    # ``import numpy.linalg`` binds numpy, ``... as LA`` the linalg view
                    view = arrays.MODULES[alias.name] if alias.asname else arrays.NUMPY
                    self.namespace[alias.asname or "numpy"] = view
                elif alias.name in OPAQUE_MODULES:
                    self.namespace[alias.asname or alias.name] = OPAQUE_MODULES[alias.name]
        elif node.module == "math":
            for alias in node.names:
                if alias.name != "*":
                    self.namespace[alias.asname or alias.name] = MATH_NAMES[alias.name]
        elif node.module in arrays.MODULES:
            view = arrays.MODULES[node.module]
            for alias in node.names:
                names = view.names if alias.name == "*" else \
                    {alias.asname or alias.name: view.names[alias.name]}
                self.namespace.update(names)

    # ------------------------------------------------------------------ expressions
    def evaluator(self, names: dict[str, Any] | None = None) -> Evaluator:
        return Evaluator(self.namespace if names is None else names, self._call_hook,
                         python=self.ctx.options.python, on_division=self._division_differs)

    def _division_differs(self, node: ast.BinOp, left: int, right: int, used: object,
                          other: object) -> None:
        """W-PY2-DIVISION once per place: int / int gives different values in Python 2 and
        3 (a division the upgrade could not prove to be between integers)."""
        seen = self.ctx.divisions_reported
        if node.span in seen:
            return
        seen.add(node.span)
        language = self.ctx.options.python
        self.ctx._emit(Diagnostic(
            "W-PY2-DIVISION", f"{left} / {right} is {used!r} in Python {language}, the "
            f"deck's language (Python {5 - language} gives {other!r}); {used!r} is used",
            node.span, severity="warning",
            hint="write // for floor division or a float (1./2) for true division; "
                 "--python 3 reads the deck as Python 3"))

    def _call_hook(self, node: ast.Call, evaluator: Evaluator) -> Any:
        if not isinstance(node.func, ast.Name):
            if isinstance(node.func, ast.Attribute) and \
                    evaluator(node.func.value) is ASTER_MODULE:
                return self._aster(node, evaluator)
            if isinstance(node.func, ast.Attribute) and node.func.attr == "INFO_NONL":
                receiver = evaluator(node.func.value)
                if isinstance(receiver, GeneralizedTransient) and not node.args \
                        and not node.keywords:  # printed for the deck's author
                    self.ctx.info_at(node.span, "I-PRINT", info_nonl_text(receiver))
                    return info_nonl(receiver)
            return NotImplemented  # the evaluator's allow-lists decide (methods, numpy)
        name = node.func.id
        if name in evaluator.names:
            return NotImplemented
        if name == "_F":
            return self._factor(node, evaluator)
        if name == "print":  # decks print for their author: keep it in the message stream
            values = [evaluator(arg) for arg in node.args]
            self.ctx.info_at(node.span, "I-PRINT", " ".join(str(v) for v in values))
            return None
        if name == "INCLUDE":
            return self._include(node, evaluator)
        if name == "CO":
            if len(node.args) != 1 or node.keywords:
                raise fail("E-CO", "CO() takes exactly one name", node.span)
            target = evaluator(node.args[0])
            if not isinstance(target, str) or not target.isidentifier():
                raise fail("E-CO", "CO() takes the name of the concept to create, as a string",
                           node.span, hint='write CO("NAME")')
            return catalog.Output(target, node.span)
        if name in catalog.CATALOG:
            raise fail("E-NOT-SUPPORTED", f"{name} called inside an expression",
                       node.span, hint=f"write it as its own statement: X = {name}(...)")
        return NotImplemented

    def _include(self, node: ast.Call, evaluator: Evaluator) -> None:
        """``INCLUDE(UNITE=n)``: the unit's file run here, in the deck's namespace."""
        if node.args:
            raise fail("E-CATALOG-POSITIONAL", "INCLUDE takes keyword arguments only",
                       node.args[0].span)
        unit = include_unit(evaluator.keywords(node.keywords), node.span)
        if self.include_depth >= MAX_INCLUDE_DEPTH:
            raise fail("E-INCLUDE", f"INCLUDE nested more than {MAX_INCLUDE_DEPTH} deep (a "
                       "file that includes itself?)", node.span)
        options = self.ctx.options
        module, source, problems = read_included(
            unit, self.ctx.units, node.span, DialectOptions(python=options.python,
                                                            era=options.era),
            options.strict_dialect, self._module_aliases())
        self.ctx.sources[source.path] = source
        errors = [d for d in problems if d.is_error]
        if errors:
            raise DeckError(errors)
        self.include_depth += 1
        try:
            self.execute_block(module.body)
        finally:
            self.include_depth -= 1
            self.ctx.statement_span = node.span
        return None

    def _module_aliases(self) -> ModuleAliases:
        """The names the deck gave its modules so far (an included file uses them too)."""
        aliases = ModuleAliases()
        for name, value in self.namespace.items():
            if value is MATH_MODULE:
                aliases.math.add(name)
            elif isinstance(value, arrays.NumpyView):
                aliases.numpy[name] = value.name
            elif isinstance(value, OpaqueModule):
                aliases.opaque[name] = value.name
        return aliases

    def _aster(self, node: ast.Call, evaluator: Evaluator) -> Any:
        """``aster.getvectjev('NAME               .VALE')``: a function's values, all its
        abscissae then all its ordinates (the reference code's internal vector); the one
        internal object of the reference code a deck may read here."""
        attribute = node.func.attr  # type: ignore[union-attr]
        if attribute != "getvectjev":
            raise fail("E-NOT-SUPPORTED", f"aster.{attribute} is not available in Ressort",
                       node.func.span, hint="decks may read aster.getvectjev('NAME.VALE') "
                                            "of a function only")
        args = [evaluator(arg) for arg in node.args]
        if len(args) != 1 or node.keywords or not isinstance(args[0], str):
            raise fail("E-EVAL", "aster.getvectjev takes one string: the concept's name "
                       "padded to 19 characters, then the object ('.VALE')", node.span)
        name, suffix = args[0][:19].strip(), args[0][19:].strip()
        concept = self.namespace.get(name)
        if suffix != ".VALE" or not isinstance(concept, Function):
            raise fail("E-NOT-SUPPORTED", f"aster.getvectjev('{args[0].strip()}'): only the "
                       "'.VALE' vector of a tabulated function can be read", node.span,
                       hint=f"'{name}' must be a function (DEFI_FONCTION, RECU_FONCTION...) "
                            "and the object its .VALE")
        return tuple(float(v) for v in concept.abscissae) + \
            tuple(float(v) for v in concept.ordinates)

    def _factor(self, node: ast.Call, evaluator: Evaluator) -> dict[str, Any]:
        if node.args:
            raise fail("E-CATALOG-POSITIONAL", "_F() takes keyword arguments only",
                       node.args[0].span)
        return evaluator.keywords(node.keywords)

    # ------------------------------------------------------------------ commands
    def _command_name(self, node: ast.Call) -> str | None:
        if isinstance(node.func, ast.Name) and node.func.id in catalog.CATALOG \
                and node.func.id not in self.namespace:
            return node.func.id
        return None

    def run_command(self, node: ast.Call, target: str | None) -> None:
        name = node.func.id  # type: ignore[union-attr]
        self.ctx.stop_if_interrupted()
        implementation = implementation_of(name, catalog.command_family(name))
        if implementation is None:
            raise fail("E-NOT-SUPPORTED", f"command {name} is not implemented by Ressort yet",
                       node.func.span, hint="see docs/commands.md for the supported commands")
        if node.args:
            raise fail("E-CATALOG-POSITIONAL", f"{name} takes keyword arguments only",
                       node.args[0].span)
        keywords = self.evaluator().keywords(node.keywords)
        reuse = keywords.pop("reuse", None)
        # a read-only view of the names (FORMULE copies those it uses), not a copy per command
        self.ctx.call = CommandCall(name, node.span, target, keyword_spans(name, node),
                                    MappingProxyType(self.namespace), reused=reuse)
        if reuse is not None:
            same = target is not None and reuse is self.namespace.get(target)
            if not isinstance(reuse, Concept) or not same:
                raise fail("E-REUSE", "reuse= must name the concept being assigned", node.span,
                           hint=f"write {target or 'X'} = {name}(reuse={target or 'X'}, ...)")
        arguments = catalog.bind(name, keywords, span=node.span)
        if self.on_command is not None:
            self.on_command(CommandEvent(name, node.span, 0.0, target, finished=False))
        started = time.perf_counter()
        self.ctx.in_command = True  # left True if the command fails: the run ends there
        result = implementation(arguments, self.ctx)
        seconds = time.perf_counter() - started
        if isinstance(result, Concept) and arguments.get("TITRE"):
            # the title lines the reference's title routine keeps with the concept (.TITR)
            titles = arguments["TITRE"]
            result.title_lines = (titles,) if isinstance(titles, str) else tuple(titles)
        produced = self._publish(name, node, target, result)
        # the command's concepts, messages and comparisons reach the disk before the next
        # command starts
        self.ctx.store.commit()
        self.ctx.in_command = False
        event = CommandEvent(name, node.span, seconds, produced)
        self.events.append(event)
        if self.on_command is not None:
            self.on_command(event)
        if name == "FIN":
            raise StopDeck

    def _publish(self, command: str, node: ast.Call, target: str | None, result: Any) -> str | None:
        """Name the produced concept(s), keep them in the namespace, write them to the store."""
        if isinstance(result, dict):
            for output_name, concept in result.items():
                self._keep(output_name, concept, command, node.span)
            return ", ".join(result) or None
        if result is None:
            return None
        if target is None:
            raise DeckError(Diagnostic("E-RESULT-UNNAMED", f"{command} produces a concept; "
                                       "assign it to a name", node.span,
                                       hint=f"write NAME = {command}(...)"))
        self._keep(target, result, command, node.span)
        return target

    def _keep(self, name: str, concept: Any, command: str, span: Span) -> None:
        if isinstance(concept, Concept):
            concept.name = name
            if not getattr(concept, "streamed", False):
                self.ctx.store.put(name, concept, command=command, span=span)
        self.namespace[name] = concept
