"""What a running command may use: the run's options, its call, units, store, messages.

The interpreter creates one ``RunContext`` per run and hands it to every command
implementation. Commands never print: they report through ``info``/``warn`` and fail
through ``error``, which raises a ``DeckError`` located at the running command.

Three kinds of state live here, each typed: ``RunOptions``, what the user asked for,
fixed for the whole run (``ressort run`` and ``ressort bless`` build it alike);
``CommandCall``, what the interpreter knows of the command being run, replaced before
each one; and the run's own memory (meshes read, MED files being written, warnings
already given), which lasts as long as the run.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import field
from pathlib import Path
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, NoReturn

from ressort.base.diagnostics import DeckError, Diagnostic, SourceText, Span
from ressort.base.outcomes import TestOutcome
from ressort.base.records import record
from ressort.host.stop import TIME_LIMIT, RunStopped

if TYPE_CHECKING:
    from ressort.base.concepts import Mesh
    from ressort.formats.med_write import NodalSeries
    from ressort.store.hdf5 import ResultsStore

__all__ = ["CommandCall", "MeshCache", "ProgressHook", "RunContext", "RunOptions",
           "TestOutcome"]

#: the meshes a run has read: (path, inode, size, mtime) → (mesh, reader warnings,
#: sources read); shared by the check against the mesh and the run, so a file is read once
MeshCache = dict[tuple, tuple["Mesh", list[Diagnostic], dict[str, SourceText]]]
#: a transient's progress: (steps done, steps in all, instant reached, seconds elapsed)
ProgressHook = Callable[[int, int, float, float], None]


@record(frozen=True)
class RunOptions:
    """What the user asked of one run (command line, .export), fixed while it runs."""

    interpreted: bool = False  # the transient runs its plain-Python twin (--interpreted)
    strict_dialect: bool = False  # older syntax is refused, not rewritten (--dialect modern)
    python: int = 2  # the Python the deck is read as (--python)
    era: str | None = None  # the date the deck was written for (--era, P version)
    time_limit: float | None = None  # wall-clock seconds from the start of the run
    max_output: int | None = None  # bytes a transient's archive may take (None: no cap)
    protected_inputs: tuple[Path, ...] = ()  # files the run reads: never written

    def __post_init__(self) -> None:
        if self.python not in (2, 3):
            raise ValueError(f"python must be 2 or 3, not {self.python!r}")


@record(frozen=True)
class CommandCall:
    """The command being run, as the interpreter calls it."""

    name: str  # 'DYNA_VIBRA'; '' before the first command
    span: Span | None  # the whole call in the deck
    target: str | None = None  # the name its result is assigned to (X = CMD(...))
    # keyword path → span of its value in the deck, e.g. "DYNA_VIBRA / CHOC[1] / NOEUD_1"
    # (first occurrences also without "[1]"), for diagnostics at the right keyword
    keyword_spans: Mapping[str, Span] = field(default_factory=lambda: MappingProxyType({}))
    # a read-only view of the deck's names (FORMULE copies those it uses)
    namespace: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))
    # the concept named by reuse= (X = CMD(reuse=X, ...)): the one the command adds to
    reused: Any = None


NO_CALL = CommandCall("", None)


@record
class RunContext:
    """Shared state of one run. ``call`` is set by the interpreter before each command."""

    deck_path: Path
    store: ResultsStore  # where the run's concepts, messages and comparisons go
    options: RunOptions = RunOptions()
    units: dict[int, Path] = field(default_factory=dict)  # logical unit → file
    call: CommandCall = NO_CALL
    statement_span: Span | None = None  # the deck statement being executed
    messages: list[Diagnostic] = field(default_factory=list)
    tests: list[TestOutcome] = field(default_factory=list)
    case_name: str | None = None  # DEBUT's CODE / NOM, kept for the report
    on_message: Callable[[Diagnostic], None] | None = None  # live reporting hook (CLI)
    on_progress: ProgressHook | None = None  # a transient's progress line (CLI)
    # the run's memory: the files read (deck, meshes) for diagnostics, the meshes read
    # (shared with the check), the MED files being written (file → mesh name → (mesh,
    # field name → series)) and the divisions already warned about (W-PY2-DIVISION)
    sources: dict[str, SourceText] = field(default_factory=dict)
    mesh_cache: MeshCache = field(default_factory=dict)
    med_files: dict[Path, dict[str, tuple[Mesh, dict[str, NodalSeries]]]] = \
        field(default_factory=dict)
    gmsh_files: dict[Path, str] = field(default_factory=dict)  # file → its mesh's name
    divisions_reported: set[Span] = field(default_factory=set)
    # set by the first Ctrl-C (SIGTERM, SIGHUP) or when the time limit is reached: long
    # commands stop at their next safe point (a transient after its current chunk, its
    # rows written), then the run ends as interrupted; ``stop_reason`` says why
    interrupted: bool = False
    stop_reason: str = ""  # 'SIGINT' | 'SIGTERM' | 'SIGHUP' | 'time-limit'
    deadline: float | None = None  # time.monotonic() at which the time limit is reached
    # True while a command runs (it may be writing the store: a stop waits for its safe
    # point); between commands a stop signal raises at once, wherever the deck is
    in_command: bool = False
    # which command file of the session runs (an .export's ``F comm`` lines, from 0):
    # POURSUITE in a later one goes on with what the ones before left
    session_part: int = 0
    # the run's stream of pseudo-random numbers (GENE_MATR_ALEA), made at its first draw
    random_stream: Any = None

    @property
    def current_command(self) -> str:
        """The running command's name (the last one run, between commands)."""
        return self.call.name

    @property
    def current_span(self) -> Span | None:
        """The running command's call in the deck: where its diagnostics point."""
        return self.call.span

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

    def run_folder(self) -> Path:
        """The folder a deck's relative paths and working files (``fort.n``) start from:
        the results file's."""
        return self.store.path.parent.resolve()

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
        it is one of the run's inputs (``options.protected_inputs``: deck, mesh...)."""
        from ressort.host.output_paths import same_file

        path = self.units.get(unit) if unit is not None else None
        if path is not None:
            for source in self.options.protected_inputs:
                if same_file(Path(path), Path(source)):
                    self.error("E-OUTPUT-IS-INPUT", f"unit {unit} is attached to '{path}', an "
                               "input of the run: writing there would destroy it",
                               hint=f"attach another file to unit {unit}")
        return path

    def span_of(self, path: str | None) -> Span | None:
        """The deck location of a keyword path, or of its nearest enclosing keyword."""
        while path and " / " in path:
            span = self.call.keyword_spans.get(path)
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
