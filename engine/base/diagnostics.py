"""Diagnostics: every user-facing error or warning is a value with a code, a message,
a deck location and a hint. The CLI alone decides how they are rendered and which exit
status follows; every other layer only creates, collects or raises them."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from enum import IntEnum
from typing import NamedTuple

from ressort.base.records import record


class ExitStatus(IntEnum):
    """Documented process exit statuses of ``ressort``."""

    OK = 0  # ran, every test OK (or check: every file fine)
    NOOK = 1  # ran, at least one test NOOK
    USER_ERROR = 2  # error in the user's input: syntax, catalog, runtime error of the case
    INTERNAL_ERROR = 3  # a bug in Ressort; must never happen
    TIME_LIMIT = 124  # the time limit (P time_limit, --time-limit) was reached; as timeout(1)
    HANGUP = 129  # stopped by SIGHUP (128 + 1); results so far are on disk
    INTERRUPTED = 130  # stopped by the user (SIGINT); results so far are on disk
    TERMINATED = 143  # stopped by SIGTERM (128 + 15); results so far are on disk


#: The exit statuses from the least to the most serious: an action over several cases (a
#: suite, ``ressort bless``) exits with the worst of theirs. A stop asked by a signal
#: outranks everything (it stops the whole suite), a bug outranks any finding about the
#: input, and a time limit (one case's own) outranks an error in that input.
WORST_LAST = (ExitStatus.OK, ExitStatus.NOOK, ExitStatus.USER_ERROR, ExitStatus.TIME_LIMIT,
              ExitStatus.INTERNAL_ERROR, ExitStatus.HANGUP, ExitStatus.TERMINATED,
              ExitStatus.INTERRUPTED)


def seriousness(status: int) -> int:
    """The rank of ``status`` in ``WORST_LAST``; a status it does not know (a worker
    killed by a signal, say) ranks above every known one."""
    return WORST_LAST.index(status) if status in WORST_LAST else len(WORST_LAST)


def worst_status(statuses: Iterable[int], default: int = ExitStatus.OK) -> int:
    """The most serious of ``statuses`` (the first of equals); ``default`` when none."""
    return max(statuses, key=seriousness, default=default)


class Span(NamedTuple):
    """A region of a source file; lines and columns are 1-based, the end is exclusive.

    A named tuple rather than a frozen dataclass: the parser makes one per AST node
    (hundreds of thousands on a long deck), and a tuple is built about ten times
    faster; it is just as immutable, compares and hashes by its fields alike.
    """

    file: str
    line: int
    col: int
    end_line: int
    end_col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"

    @staticmethod
    def point(file: str, line: int, col: int) -> Span:
        return Span(file, line, col, line, col + 1)


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One finding about the user's input.

    ``code`` is stable and documented (e.g. ``E-SYNTAX``, ``E-CATALOG-UNKNOWN-KEYWORD``);
    ``path`` is the keyword path inside a command call, e.g. ``DYNA_VIBRA / CHOC[2] / DIST_1``.
    """

    code: str
    message: str
    span: Span | None = None
    hint: str | None = None
    severity: str = "error"  # "error" | "warning" | "info"
    path: str | None = None
    notes: tuple[str, ...] = ()

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    def to_json(self) -> dict:
        record = {
            "code": self.code,
            "severity": self.severity,
            "message": self.message,
            "file": self.span.file if self.span else None,
            "line": self.span.line if self.span else None,
            "col": self.span.col if self.span else None,
            "end_line": self.span.end_line if self.span else None,
            "end_col": self.span.end_col if self.span else None,
            "path": self.path,
            "hint": self.hint,
        }
        if self.notes:
            record["notes"] = list(self.notes)
        return record


class DeckError(Exception):
    """Raised to stop processing because of errors in the user's input (exit status 2)."""

    def __init__(self, diagnostics: Diagnostic | list[Diagnostic]):
        self.diagnostics = [diagnostics] if isinstance(diagnostics, Diagnostic) else diagnostics
        super().__init__("; ".join(d.message for d in self.diagnostics))


@record
class SourceText:
    """The decoded text of a file, kept so diagnostics can quote the offending line."""

    path: str
    text: str
    encoding: str = "utf-8"
    _lines: list[str] = field(default_factory=list, repr=False)

    def line(self, number: int) -> str:
        if not self._lines:
            self._lines = self.text.splitlines() or [""]
        if 1 <= number <= len(self._lines):
            return self._lines[number - 1]
        return ""


def render(diagnostic: Diagnostic, sources: dict[str, SourceText] | None = None,
           colour: bool = False) -> str:
    """Format a diagnostic like a compiler does: location, message, the line, a caret, a hint."""
    red, yellow, cyan, bold, reset = (
        ("\033[31m", "\033[33m", "\033[36m", "\033[1m", "\033[0m") if colour else ("",) * 5
    )
    tint = {"error": red, "warning": yellow}.get(diagnostic.severity, cyan)
    where = f"{diagnostic.span}: " if diagnostic.span else ""
    label = f"{tint}{diagnostic.severity}[{diagnostic.code}]{reset}"
    head = f"{bold}{where}{label}{bold}: {diagnostic.message}{reset}"
    out = [head]
    if diagnostic.path:
        out.append(f"  in {diagnostic.path}")
    span = diagnostic.span
    if span and sources and span.file in sources:
        text = sources[span.file].line(span.line).replace("\t", " ")
        if text or span.line:
            gutter = f"{span.line:>5} | "
            out.append(f"{gutter}{text}")
            width = max(1, (span.end_col - span.col) if span.end_line == span.line else 1)
            width = min(width, max(1, len(text) - span.col + 1))
            out.append(" " * (len(gutter) + span.col - 1) + f"{tint}^{'~' * (width - 1)}{reset}")
    for note in diagnostic.notes:
        out.append(f"  note: {note}")
    if diagnostic.hint:
        out.append(f"  {cyan}hint{reset}: {diagnostic.hint}")
    return "\n".join(out)
