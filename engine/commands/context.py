"""What a running command may use: logical units, the results store, messages.

The interpreter creates one ``RunContext`` per run and hands it to every command
implementation. Commands never print: they report through ``info``/``warn`` and fail
through ``error``, which raises a ``DeckError`` located at the running command.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import field
from pathlib import Path
from typing import Any, NoReturn

from ressort.base.diagnostics import DeckError, Diagnostic, Span
from ressort.base.outcomes import TestOutcome
from ressort.base.records import record
from ressort.host.stop import TIME_LIMIT, RunStopped


@record
class RunContext:
    """Shared state of one run. ``current_span``/``current_command`` are set by the interpreter."""

    deck_path: Path
    units: dict[int, Path] = field(default_factory=dict)  # logical unit → file
    store: Any = None  # ressort.store.hdf5.ResultsStore (None in some unit tests)
    messages: list[Diagnostic] = field(default_factory=list)
    tests: list[TestOutcome] = field(default_factory=list)
    current_span: Span | None = None
    current_command: str = ""
    on_message: Callable[[Diagnostic], None] | None = None  # live reporting hook (CLI)
    # keyword path of the running command → span of its value in the deck, e.g.
    # "DYNA_VIBRA / CHOC[1] / NOEUD_1" (first occurrences also without "[1]")
    keyword_spans: dict[str, Span] = field(default_factory=dict)
    options: dict[str, Any] = field(default_factory=dict)  # e.g. {'interpreted': True}
    # set by the first Ctrl-C (SIGTERM, SIGHUP) or when the time limit is reached: long
    # commands stop at their next safe point (a transient after its current chunk, its
    # rows written), then the run ends as interrupted; ``stop_reason`` says why
    interrupted: bool = False
    stop_reason: str = ""  # 'SIGINT' | 'SIGTERM' | 'SIGHUP' | 'time-limit'
    deadline: float | None = None  # time.monotonic() at which the time limit is reached
    # True while a command runs (it may be writing the store: a stop waits for its safe
    # point); between commands a stop signal raises at once, wherever the deck is
    in_command: bool = False
    statement_span: Span | None = None  # the deck statement being executed

    def request_stop(self, reason: str) -> None:
        """Ask the run to stop at its next safe point (a signal handler calls this)."""
        if not self.interrupted:
            self.interrupted, self.stop_reason = True, reason

    def should_stop(self) -> bool:
        """True once a stop was asked for or the deadline has passed (cheap: safe points
        call it at every deck loop iteration and every chunk of a transient)."""
        if not self.interrupted and self.deadline is not None \
                and time.monotonic() >= self.deadline:
            self.request_stop(TIME_LIMIT)
        return self.interrupted

    def stop_if_interrupted(self) -> None:
        if self.should_stop():
            raise RunStopped(self.stop_reason or "SIGINT")

    def unit_path(self, unit: int, what: str = "file") -> Path:
        path = self.units.get(unit)
        if path is None:
            self.error(
                "E-UNIT",
                f"no {what} is attached to logical unit {unit}",
                hint=f"pass --unit {unit}=FILE (or --mesh FILE for unit 20), "
                     "or list it in the .export file",
            )
        if not path.exists():
            self.error("E-UNIT", f"unit {unit}: file '{path}' does not exist")
        return path

    def output_path(self, unit: int | None) -> Path | None:
        """The file a command writes on ``unit`` (None: nothing attached), refused when
        it is one of the run's inputs (``options['protected_inputs']``: deck, mesh...)."""
        from ressort.host.output_paths import same_file

        path = self.units.get(unit) if unit is not None else None
        if path is not None:
            for source in self.options.get("protected_inputs", ()):
                if same_file(Path(path), Path(source)):
                    self.error("E-OUTPUT-IS-INPUT", f"unit {unit} is attached to '{path}', an "
                               "input of the run: writing there would destroy it",
                               hint=f"attach another file to unit {unit}")
        return path

    def span_of(self, path: str | None) -> Span | None:
        """The deck location of a keyword path, or of its nearest enclosing keyword."""
        while path and " / " in path:
            span = self.keyword_spans.get(path)
            if span is not None:
                return span
            path = path.rsplit(" / ", 1)[0]
        return None

    def _emit(self, diagnostic: Diagnostic) -> None:
        self.messages.append(diagnostic)
        if self.on_message is not None:
            self.on_message(diagnostic)

    def info_at(self, span: Span, code: str, message: str) -> None:
        """An informational message located at ``span`` (not at the running command)."""
        self._emit(Diagnostic(code, message, span, severity="info"))

    def info(self, message: str, code: str = "I-INFO") -> None:
        self._emit(Diagnostic(code, message, self.current_span, severity="info",
                              path=self.current_command or None))

    def warn(self, code: str, message: str, hint: str | None = None,
             path: str | None = None) -> None:
        self._emit(Diagnostic(code, message, self.span_of(path) or self.current_span, hint=hint,
                              severity="warning", path=path or self.current_command or None))

    def error(self, code: str, message: str, hint: str | None = None,
              path: str | None = None, span: Span | None = None) -> NoReturn:
        raise DeckError(Diagnostic(code, message,
                                   span or self.span_of(path) or self.current_span, hint=hint,
                                   path=path or self.current_command or None))
