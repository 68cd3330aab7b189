"""The whole chain for one deck: read → parse → dialect rewrites → validate → run.

``check_deck`` stops after validation (``ressort check``); ``run_deck`` executes the
deck with a results store and returns what the CLI needs to report and choose the exit
status. Every user error arrives as a ``DeckError``; nothing else should escape.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from contextlib import contextmanager
from dataclasses import field
from pathlib import Path

import numpy as np

from ressort import catalog
from ressort.base.diagnostics import DeckError, Diagnostic, SourceText, Span
from ressort.base.outcomes import TestOutcome
from ressort.base.records import record
from ressort.catalog.static import Scope
from ressort.commands.context import MeshCache, ProgressHook, RunContext, RunOptions
from ressort.dialects import DialectOptions, parse_deck, rewrite
from ressort.expressions.arrays import SAVETXT_FOLDER, SAVETXT_INPUTS
from ressort.host.stop import (
    TIME_LIMIT,
    RunStopped,
    describe,
    soft_stop,
    time_limit_watchdog,
)
from ressort.interpreter.execution import CommandEvent, DeckExecution
from ressort.interpreter.include import read_included
from ressort.interpreter.support import ModuleAliases, unsupported_constructs
from ressort.syntax import ast
from ressort.syntax.depth import MAX_DEPTH, nesting_problem
from ressort.syntax.source import read_source

# A number a message shows reads as a number: numpy 2 writes repr(np.float64(0.01)) as
# ``np.float64(0.01)``, and every f"{value!r}" of a command's message would show that.
np.set_printoptions(legacy="1.25")


@record
class CheckResult:
    """The check of a deck; of a session of several command files, the first file's
    path, source and module, every file's diagnostics (in file order), and in ``parts``
    the check of each file (the first included)."""

    path: Path
    source: SourceText | None
    module: ast.Module | None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    parts: list[CheckResult] = field(default_factory=list)
    included: dict[str, SourceText] = field(default_factory=dict)  # INCLUDEd files read

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics)

    @property
    def sources(self) -> dict[str, SourceText]:
        """Every file read (each command file, the INCLUDEd ones): to quote diagnostics."""
        found = dict(self.included)
        for part in self.parts or [self]:
            if part.source is not None:
                found[part.source.path] = part.source
            found.update(part.included)
        return found


#: Python frames per level of nesting in the deepest of our recursive passes (the
#: interpreter: a few per expression level, more per deck function call)
_FRAMES_PER_LEVEL = 4


@contextmanager
def deep_stack():
    """Let the recursive passes walk expressions as deep as CPython compiles them
    (``ressort.syntax.depth.MAX_DEPTH``): Python's default limit of 1 000 frames is less."""
    previous = sys.getrecursionlimit()
    sys.setrecursionlimit(max(previous, MAX_DEPTH * _FRAMES_PER_LEVEL + 1000))
    try:
        yield
    finally:
        sys.setrecursionlimit(previous)


def check_deck(path: Path | Sequence[Path], syntax_only: bool = False,
               strict_dialect: bool = False, dialect: DialectOptions | None = None,
               units: dict[int, Path] | None = None,
               mesh_cache: MeshCache | None = None) -> CheckResult:
    """Parse (and unless ``syntax_only``, rewrite and validate) one deck, or the command
    files of one session (a sequence of paths: an .export's ``F comm`` lines), each
    checked in the names the ones before it leave, each after the first starting with
    POURSUITE.

    ``strict_dialect`` refuses older syntax instead of rewriting it (``--dialect modern``);
    ``dialect`` says which Python the deck is read as and, optionally, its era.
    With ``units`` (the files attached to logical units, maybe none), the names of
    groups, cells and nodes are also checked against the mesh the deck reads, and a mesh
    read from a unit with no file (or a file that does not exist) is an error
    (ressort.interpreter.meshcheck);
    the meshes read are kept in ``mesh_cache`` (for the run: each file is read once).
    """
    paths = [path] if isinstance(path, Path | str) else list(path)
    names = Scope()  # what the files checked so far leave to the next one
    aliases = ModuleAliases()  # and the names they gave their imported modules
    parts: list[CheckResult] = []
    with deep_stack():
        for number, one in enumerate(paths):
            parts.append(_check_deck(Path(one), syntax_only, strict_dialect, dialect, units,
                                     mesh_cache, names, aliases, continued=number > 0))
    if len(parts) == 1:
        return parts[0]
    first = parts[0]
    return CheckResult(first.path, first.source, first.module,
                       [d for part in parts for d in part.diagnostics], parts)


def _check_deck(path: Path, syntax_only: bool, strict_dialect: bool,
                dialect: DialectOptions | None,
                units: dict[int, Path] | None, mesh_cache: MeshCache | None,
                names: Scope | None = None, aliases: ModuleAliases | None = None,
                continued: bool = False) -> CheckResult:
    try:
        source = read_source(path)
    except DeckError as error:
        return CheckResult(path, None, None, error.diagnostics)
    try:
        module, before = parse_deck(source.text, str(path), dialect)
    except DeckError as error:
        return CheckResult(path, source, None, error.diagnostics)
    module.encoding = source.encoding
    too_deep = nesting_problem(module)
    if too_deep is not None:  # the passes below would exhaust the stack
        return CheckResult(path, source, None, [too_deep])
    if syntax_only:
        return CheckResult(path, source, module)
    module, notes = rewrite(module, strict=strict_dialect, options=dialect, prelude=before)
    diagnostics = list(notes)
    aliases = aliases if aliases is not None else ModuleAliases()
    diagnostics += unsupported_constructs(module, aliases)
    included: dict[str, SourceText] = {}

    def include(unit: int, span: Span | None) -> tuple[ast.Module | None, list[Diagnostic]]:
        try:
            found, text, problems = read_included(unit, units or {}, span, dialect,
                                                  strict_dialect, aliases)
        except DeckError as error:
            return None, error.diagnostics
        included[text.path] = text
        return found, problems

    # without units (a bare .comm checked alone) an INCLUDE is not read: the run says
    diagnostics += catalog.validate(module, names, include if units is not None else None)
    diagnostics += _deck_start(module, str(path), continued)
    if units is not None:  # with the mesh, in the same pass as the catalog's errors
        from ressort.interpreter.meshcheck import check_with_mesh

        diagnostics += check_with_mesh(module, units, mesh_cache, faulty=diagnostics)
    diagnostics.sort(key=lambda d: _in_deck_order(d, str(path)))
    return CheckResult(path, source, module, diagnostics, included=included)


def _in_deck_order(diagnostic: Diagnostic, path: str) -> tuple:
    """Diagnostics in the order of the deck's lines; on one line, what a dialect rule
    says first: a construct a rule declined to rewrite (E-DIALECT-LOSS: an unsupported
    law, say) also leaves a keyword the catalog does not know, and the rule's message is
    the one that says why."""
    span = diagnostic.span
    if span is None:
        return (False, "", 0, 0, 0)
    return (span.file != path, span.file, span.line,
            0 if diagnostic.code in _DIALECT_REFUSALS else 1, span.col)


_DIALECT_REFUSALS = ("E-DIALECT-LOSS", "E-DIALECT-OLD")


STARTING_COMMANDS = ("DEBUT", "POURSUITE")


def _deck_start(module: ast.Module, path: str, continued: bool = False) -> list[Diagnostic]:
    """The reference code stops on a deck that holds nothing, or whose first command is
    not DEBUT (or POURSUITE): so do we. Python statements may come before DEBUT. A
    command file after the first one of a session (``continued``) goes on with what the
    one before left: it starts with POURSUITE (DEBUT would start a new study)."""
    first = None
    for statement in module.body:
        value = getattr(statement, "value", None)
        if isinstance(value, ast.Call) and isinstance(value.func, ast.Name) \
                and value.func.id in catalog.CATALOG:
            first = value
            break
    if not module.body:
        return [Diagnostic("E-DECK-EMPTY", "the deck holds no statement at all",
                           Span.point(path, 1, 1), hint="a deck starts with DEBUT() and "
                           "ends with FIN()")]
    if first is None or first.func.id not in STARTING_COMMANDS:  # type: ignore[union-attr]
        span = first.span if first is not None else module.body[0].span
        found = f"starts with {first.func.id}" if first is not None else \
            "calls no command"  # type: ignore[union-attr]
        return [Diagnostic("E-DECK-NO-DEBUT", f"the deck {found}: the first command must be "
                           "DEBUT()", span, hint="add DEBUT() before the first command, as "
                           "the reference code requires")]
    if continued and first.func.id != "POURSUITE":  # type: ignore[union-attr]
        return [Diagnostic("E-SESSION-NO-POURSUITE", "this command file comes after another "
                           "one of the same case: it must start with POURSUITE(), not "
                           f"{first.func.id}", first.span,  # type: ignore[union-attr]
                           hint="start it with POURSUITE() to go on with the concepts of "
                                "the file before it")]
    return []


def _warn_no_test(ctx: RunContext, path: str) -> None:
    """A deck that tests nothing is not a passed test: say so (report, JSON, JUnit)."""
    warning = Diagnostic("W-NO-TEST", "the deck ran without any test (TEST_RESU, "
                         "TEST_FONCTION, TEST_TABLE): its OK checks no result",
                         Span.point(path, 1, 1), severity="warning",
                         hint="add TEST_RESU with VALE_CALC or VALE_REFE on a result")
    ctx.messages.append(warning)
    if ctx.on_message is not None:
        ctx.on_message(warning)


@record
class RunResult:
    check: CheckResult
    status: str  # 'ok' | 'nook' | 'error' | 'interrupted' | 'time-limit'
    tests: list[TestOutcome]
    messages: list[Diagnostic]
    events: list[CommandEvent]
    results_path: Path | None
    seconds: float
    sources: dict[str, SourceText] = field(default_factory=dict)  # deck + files read (mesh)
    stopped_by: str | None = None  # status 'interrupted' or 'time-limit': the signal, or why


def run_deck(path: Path | Sequence[Path], units: dict[int, Path], results_path: Path,
             on_command: Callable[[CommandEvent], None] | None = None,
             on_message: Callable[[Diagnostic], None] | None = None,
             options: RunOptions | None = None,
             on_progress: ProgressHook | None = None) -> RunResult:
    """Check then execute a deck (or the command files of one session, in order, in one
    namespace: see ``check_deck``); results go to ``results_path`` (HDF5).

    ``options``: what the user asked (the defaults when None); ``options.time_limit``
    (seconds, from the start of this call) stops the run at its next safe point, as a
    stop signal does (``ressort.host.stop``). ``on_progress`` is told how far a
    transient has come, at each chunk of its time loop.
    """

    started = time.perf_counter()
    paths = [Path(path)] if isinstance(path, Path | str) else [Path(p) for p in path]
    path = paths[0]
    options = options if options is not None else RunOptions()
    time_limit = options.time_limit
    deadline = time.monotonic() + float(time_limit) if time_limit is not None else None
    run = _RunState()
    with time_limit_watchdog(time_limit, run.request_stop, run.may_stop):
        try:
            meshes: MeshCache = {}  # the mesh files the check reads, kept for the run
            checked = check_deck(paths, strict_dialect=options.strict_dialect,
                                 dialect=dialect_options(options), units=units,
                                 mesh_cache=meshes)
        except RunStopped as stop:
            if stop.reason != TIME_LIMIT:
                raise
            return _stopped_before_running(path, results_path, time_limit, started)
        except MemoryError:
            checked = CheckResult(path, None, None, [out_of_memory(Span.point(str(path), 1, 1),
                                                                   None, "reading the deck")])
        if not checked.ok:
            return RunResult(checked, "error", [], [], [], None,
                             time.perf_counter() - started, checked.sources)
        return _execute(checked, path, units, results_path, on_command, on_message, options,
                        on_progress, meshes, deadline, run, started)


def out_of_memory(span: Span | None, command: str | None,
                  doing: str = "running the deck") -> Diagnostic:
    """E-MEMORY: an allocation failed (the run's budget, ``--max-memory``, is spent)."""
    from ressort.host.memory import budget, describe

    return Diagnostic("E-MEMORY", f"out of memory while {doing}: the run's budget of "
                      f"{describe(budget())} is spent", span, path=command or None,
                      hint="build smaller values (lists, tables, meshes), or raise "
                           "--max-memory")


class _RunState:
    """Where the run is, for the stops: before its context exists (reading, checking),
    in a command, or closing its results file (``finishing``: nothing interrupts that)."""

    def __init__(self) -> None:
        self.ctx: RunContext | None = None
        self.finishing = False

    def request_stop(self, reason: str) -> None:
        if self.ctx is not None:
            self.ctx.request_stop(reason)

    def may_stop(self, hard: bool) -> bool:
        """Whether the time limit may interrupt the run where it is now."""
        if self.finishing:
            return False
        return self.ctx is None or hard or not self.ctx.in_command

    def at_once(self) -> bool:
        """Whether a stop signal interrupts the run where it is now (a second signal, or
        between commands), rather than waiting for a safe point."""
        return not self.finishing and self.ctx is not None and (
            self.ctx.interrupted or not self.ctx.in_command)


def _stopped_before_running(path: Path, results_path: Path, time_limit: float | None,
                            started: float) -> RunResult:
    """The time limit was reached while the deck was read or checked: a results file
    that says so, and no command run."""
    from ressort.store.hdf5 import ResultsStore

    text = describe(TIME_LIMIT, time_limit)
    diagnostic = Diagnostic("E-TIME-LIMIT", text + " while the deck was read and checked",
                            Span.point(str(path), 1, 1),
                            hint="raise the time limit, or split the deck")
    results_path.parent.mkdir(parents=True, exist_ok=True)
    with ResultsStore(results_path, deck_path=str(path)) as store:
        store.add_message(diagnostic)
        store.close("time-limit", error=text)
    return RunResult(CheckResult(path, None, None), "time-limit", [], [diagnostic], [],
                     results_path, time.perf_counter() - started, stopped_by=TIME_LIMIT)


def _execute(checked: CheckResult, path: Path, units: dict[int, Path], results_path: Path,
             on_command, on_message, options: RunOptions, on_progress,
             meshes: MeshCache, deadline: float | None, run: _RunState,
             started: float) -> RunResult:
    """Execute a checked deck with its results store; every way it ends closes the file."""
    from ressort.store.hdf5 import ResultsStore

    time_limit = options.time_limit
    assert checked.module is not None and checked.source is not None
    sources: dict[str, SourceText] = checked.sources
    modules = [part.module for part in checked.parts] if checked.parts else [checked.module]
    results_path.parent.mkdir(parents=True, exist_ok=True)
    status = "error"
    with ResultsStore(results_path, deck_path=str(path)) as store:  # it hashes the deck
        def keep_message(diagnostic: Diagnostic) -> None:
            store.add_message(diagnostic)
            if on_message is not None:
                on_message(diagnostic)

        ctx = RunContext(deck_path=path, store=store, options=options, units=units,
                         on_message=keep_message, on_progress=on_progress, sources=sources,
                         mesh_cache=meshes, deadline=deadline)
        execution = DeckExecution(ctx, on_command=on_command)
        SAVETXT_FOLDER.set(results_path.parent)  # numpy.savetxt of a modern deck
        SAVETXT_INPUTS.set(frozenset(Path(p).resolve() for p in
                                     [path, *sources, *units.values()]))
        error_text = None
        stopped_by = None
        run.ctx = ctx  # from the end of the deck on, a signal waits for the file's close

        with soft_stop(ctx.request_stop, run.at_once):
            try:
                with deep_stack():
                    for number, module in enumerate(modules):
                        ctx.session_part = number  # POURSUITE goes on from part 0
                        assert module is not None
                        execution.run(module)
                run.finishing = True
                status = "nook" if any(not t.ok for t in ctx.tests) else "ok"
                if not ctx.tests:
                    _warn_no_test(ctx, str(path))
            except DeckError as error:
                run.finishing = True
                for diagnostic in error.diagnostics:
                    ctx.messages.append(diagnostic)
                    store.add_message(diagnostic)
                error_text = "; ".join(d.message for d in error.diagnostics)
                status = "error"
            except MemoryError:
                run.finishing = True
                status = "error"
                diagnostic = out_of_memory(ctx.current_span if ctx.in_command
                                           else ctx.statement_span,
                                           ctx.current_command if ctx.in_command else None)
                ctx.messages.append(diagnostic)
                store.add_message(diagnostic)
                error_text = diagnostic.message
            except KeyboardInterrupt as stop:
                run.finishing = True
                stopped_by = getattr(stop, "reason", None) or ctx.stop_reason or "SIGINT"
                status = "time-limit" if stopped_by == TIME_LIMIT else "interrupted"
                error_text = describe(stopped_by, time_limit)
                ctx.messages.append(Diagnostic(
                    "E-TIME-LIMIT" if status == "time-limit" else "E-INTERRUPTED", error_text,
                    ctx.current_span if ctx.in_command else ctx.statement_span,
                    path=(ctx.current_command or None) if ctx.in_command else None,
                    hint="the results computed so far are in the results file"))
                store.add_message(ctx.messages[-1])
            finally:
                run.finishing = True
                store.close(status, error=error_text)
        if stopped_by is None and ctx.interrupted and ctx.stop_reason != TIME_LIMIT:
            stopped_by = ctx.stop_reason  # a signal while the file was closed: stop a suite
    return RunResult(checked, status, ctx.tests, ctx.messages, execution.events, results_path,
                     time.perf_counter() - started, sources, stopped_by)


def dialect_options(options: RunOptions) -> DialectOptions:
    """How the run options read the deck: its Python (2 or 3) and its era (an ISO date)."""
    return DialectOptions(python=options.python, era=options.era)
