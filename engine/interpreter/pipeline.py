"""The whole chain for one deck: read → parse → dialect rewrites → validate → run.

``check_deck`` stops after validation (``ressort check``); ``run_deck`` executes the
deck with a results store and returns what the CLI needs to report and choose the exit
status. Every user error arrives as a ``DeckError``; nothing else should escape.
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from engine import catalog
from engine.diagnostics import DeckError, Diagnostic, SourceText
from engine.dialects import rewrite
from engine.interpreter.session import CommandEvent, Session
from engine.interpreter.support import unsupported_constructs
from engine.runtime import RunContext, TestOutcome
from engine.syntax import ast
from engine.syntax.parser import parse
from engine.syntax.source import read_source


@dataclass
class CheckResult:
    path: Path
    source: SourceText | None
    module: ast.Module | None
    diagnostics: list[Diagnostic] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not any(d.is_error for d in self.diagnostics)


def check_deck(path: Path, syntax_only: bool = False, strict_dialect: bool = False,
               units: dict[int, Path] | None = None) -> CheckResult:
    """Parse (and unless ``syntax_only``, rewrite and validate) one deck.

    ``strict_dialect`` refuses older syntax instead of rewriting it (``--dialect modern``).
    With ``units`` (the files attached to logical units), the names of groups, cells and
    nodes are also checked against the mesh the deck reads (engine.interpreter.meshcheck).
    """
    try:
        source = read_source(path)
    except DeckError as error:
        return CheckResult(path, None, None, error.diagnostics)
    try:
        module = parse(source.text, str(path))
    except DeckError as error:
        return CheckResult(path, source, None, error.diagnostics)
    module.encoding = source.encoding
    if syntax_only:
        return CheckResult(path, source, module)
    module, notes = rewrite(module, strict=strict_dialect)
    diagnostics = list(notes)
    diagnostics += unsupported_constructs(module)
    diagnostics += catalog.validate(module)
    if units and not any(d.is_error for d in diagnostics):
        from engine.interpreter.meshcheck import check_with_mesh

        diagnostics += check_with_mesh(module, units)
    diagnostics.sort(key=lambda d: (d.span.line, d.span.col) if d.span else (0, 0))
    return CheckResult(path, source, module, diagnostics)


@dataclass
class RunResult:
    check: CheckResult
    status: str  # 'ok' | 'nook' | 'error' | 'interrupted'
    tests: list[TestOutcome]
    messages: list[Diagnostic]
    events: list[CommandEvent]
    results_path: Path | None
    seconds: float
    sources: dict[str, SourceText] = field(default_factory=dict)  # deck + files read (mesh)


def run_deck(path: Path, units: dict[int, Path], results_path: Path,
             on_command: Callable[[CommandEvent], None] | None = None,
             on_message: Callable[[Diagnostic], None] | None = None,
             options: dict | None = None) -> RunResult:
    """Check then execute a deck; results go to ``results_path`` (HDF5)."""
    from engine.store.hdf5 import ResultsStore

    started = time.perf_counter()
    checked = check_deck(path, strict_dialect=bool((options or {}).get("strict_dialect")),
                         units=units)
    if not checked.ok:
        return RunResult(checked, "error", [], [], [], None, time.perf_counter() - started)
    assert checked.module is not None and checked.source is not None
    sources: dict[str, SourceText] = {checked.source.path: checked.source}
    ctx = RunContext(deck_path=path, units=units, on_message=on_message,
                     options={**(options or {}), "sources": sources})
    results_path.parent.mkdir(parents=True, exist_ok=True)
    session = Session(ctx, on_command=on_command)
    status = "error"
    with ResultsStore(results_path, deck_path=str(path)) as store:  # it hashes the deck
        ctx.store = store
        forward = ctx.on_message

        def record(diagnostic: Diagnostic) -> None:
            store.add_message(diagnostic)
            if forward is not None:
                forward(diagnostic)

        ctx.on_message = record
        error_text = None
        restore = _stop_softly_on_sigint(ctx)
        try:
            session.run(checked.module)
            status = "nook" if any(not t.ok for t in ctx.tests) else "ok"
        except DeckError as error:
            for diagnostic in error.diagnostics:
                ctx.messages.append(diagnostic)
                store.add_message(diagnostic)
            error_text = "; ".join(d.message for d in error.diagnostics)
            status = "error"
        except KeyboardInterrupt:
            status = "interrupted"
            error_text = "interrupted by the user"
        finally:
            restore()
            store.close(status, error=error_text)
    return RunResult(checked, status, ctx.tests, ctx.messages, session.events, results_path,
                     time.perf_counter() - started, sources)


def _stop_softly_on_sigint(ctx: RunContext) -> Callable[[], None]:
    """First Ctrl-C: ask the running command to stop at a safe point (``ctx.interrupted``)
    so that the results file is closed cleanly; a second one interrupts at once.

    Returns the function that puts the previous handler back.
    """
    if threading.current_thread() is not threading.main_thread():
        return lambda: None
    previous = signal.getsignal(signal.SIGINT)

    def on_sigint(signum, frame) -> None:
        if ctx.interrupted:
            raise KeyboardInterrupt
        ctx.interrupted = True

    signal.signal(signal.SIGINT, on_sigint)
    return lambda: signal.signal(signal.SIGINT, previous)
