"""Reader of the launcher files of the reference code (``.export``).

An export file names the deck, the files attached to logical units and the run
parameters. Each line is one record::

    P name value...          a parameter (time_limit, memory_limit, testlist, ...)
    A name value...          an argument of the run
    F type path D|R|DR unit  a file (``comm`` is unit 1, a mesh usually 20)
    R type path D|R|DR unit  a directory

``#`` starts a comment. Paths are relative to the export file's folder; the reader
returns them absolute, so they stay valid whatever the working directory. Input files
may be checked for existence; result paths are not checked.
"""

from __future__ import annotations

from dataclasses import field
from pathlib import Path

from ressort.base.diagnostics import DeckError, Diagnostic, SourceText, Span
from ressort.base.records import record
from ressort.formats.text import read_source, token_column
from ressort.host.inputs import SMALL_FILE_LIMIT

_MODES = {"D", "R", "DR", "RD", "DC", "RC", "DRC"}  # C: compressed, accepted and ignored


@record(frozen=True)
class ExportEntry:
    """One ``F`` (file) or ``R`` (directory) line."""

    kind: str  # 'comm', 'mail', 'mmed', 'rmed', 'resu', 'mess', ...
    path: Path  # resolved against the export file's folder
    data: bool  # D: read by the run
    result: bool  # R: written by the run
    unit: int
    directory: bool
    line: int


@record
class ExportSpec:
    """What a launcher file asks for. ``units`` maps logical units to input files."""

    path: Path
    parameters: dict[str, str] = field(default_factory=dict)
    arguments: dict[str, str] = field(default_factory=dict)
    entries: list[ExportEntry] = field(default_factory=list)

    @property
    def comm_files(self) -> list[Path]:
        """The decks, in file order (the reference code runs several in sequence)."""
        return [e.path for e in self.entries if e.kind == "comm" and e.data]

    @property
    def comm(self) -> Path:
        return self.comm_files[0]

    @property
    def units(self) -> dict[int, Path]:
        """Input files and directories by logical unit (the decks excluded)."""
        return {e.unit: e.path for e in self.entries
                if e.data and e.kind != "comm" and e.unit > 0}

    @property
    def results(self) -> list[ExportEntry]:
        """Entries the run writes (R or DR)."""
        return [e for e in self.entries if e.result]

    @property
    def result_units(self) -> dict[int, Path]:
        """Output files by logical unit (units 0 — no unit — are left out)."""
        return {e.unit: e.path for e in self.entries if e.result and e.unit > 0}


def read_export(path: Path | str, *, check_inputs: bool = True,
                sources: dict[str, SourceText] | None = None) -> ExportSpec:
    """Read an export file. ``check_inputs`` makes a missing input file an error.

    Raises DeckError (codes ``E-EXPORT-*``) located at the export file's line.
    """
    source = read_source(path, "E-EXPORT-IO", "export file", SMALL_FILE_LIMIT)
    if sources is not None:
        sources[source.path] = source
    return parse_export(source, Path(path).absolute().parent, check_inputs=check_inputs)


def parse_export(source: SourceText, folder: Path, *, check_inputs: bool = True) -> ExportSpec:
    """Parse decoded export text; relative paths are taken from ``folder``."""
    spec = ExportSpec(Path(source.path))
    errors: list[Diagnostic] = []
    seen_units: dict[int, int] = {}

    def fail(code: str, message: str, line: int, col: int = 1, width: int = 1,
             hint: str | None = None) -> None:
        errors.append(Diagnostic(code, message, Span(source.path, line, col, line, col + width),
                                 hint=hint))

    for number, raw in enumerate(source.text.splitlines(), 1):
        tokens = raw.split("#", 1)[0].split()
        if not tokens:
            continue
        tag = tokens[0]
        if tag in ("P", "A"):
            if len(tokens) < 2:
                fail("E-EXPORT-BAD-LINE", f"'{tag}' line without a name", number,
                     hint=f"{tag} name value")
                continue
            target = spec.parameters if tag == "P" else spec.arguments
            target[tokens[1]] = " ".join(tokens[2:])
        elif tag in ("F", "R"):
            entry = _entry(tokens, number, raw, folder, fail)
            if entry is None:
                continue
            if entry.data and entry.kind != "comm" and entry.unit > 0:
                if entry.unit in seen_units:
                    fail("E-EXPORT-DUPLICATE-UNIT",
                         f"unit {entry.unit} is attached twice (first at line "
                         f"{seen_units[entry.unit]})", number,
                         token_column(raw, 4), len(tokens[4]))
                    continue
                seen_units[entry.unit] = number
            if check_inputs and entry.data and not entry.path.exists():
                fail("E-EXPORT-MISSING-FILE", f"input {entry.kind} file '{tokens[2]}' does "
                     f"not exist (looked for {entry.path})", number, token_column(raw, 2),
                     len(tokens[2]), hint="paths are relative to the export file's folder")
                continue
            spec.entries.append(entry)
        else:
            fail("E-EXPORT-BAD-LINE", f"unknown record type '{tag}'", number,
                 token_column(raw, 0), len(tag), hint="lines start with P, A, F or R")
    if not errors and not spec.comm_files:
        fail("E-EXPORT-NO-COMM", "the export file names no command file", 1,
             hint="add a line: F comm case.comm D 1")
    if errors:
        raise DeckError(errors)
    return spec


def _entry(tokens: list[str], number: int, raw: str, folder: Path, fail) -> ExportEntry | None:
    """An F/R line: ``F type path mode unit``; None (after reporting) when malformed."""
    if len(tokens) != 5:
        fail("E-EXPORT-BAD-LINE", f"'{tokens[0]}' line needs 4 fields (type path D|R|DR unit), "
             f"found {len(tokens) - 1}", number, hint="e.g. F mail case.mail D 20")
        return None
    tag, kind, name, mode, unit_text = tokens
    if mode.upper() not in _MODES:
        fail("E-EXPORT-BAD-LINE", f"'{mode}' is not D, R or DR", number,
             token_column(raw, 3), len(mode), hint="D = input, R = result, DR = both")
        return None
    try:
        unit = int(unit_text)
    except ValueError:
        fail("E-EXPORT-BAD-LINE", f"unit '{unit_text}' is not an integer", number,
             token_column(raw, 4), len(unit_text))
        return None
    if unit < 0:
        fail("E-EXPORT-BAD-LINE", f"unit {unit} is negative", number, token_column(raw, 4),
             len(unit_text))
        return None
    location = Path(name)
    if not location.is_absolute():
        location = folder / location
    mode = mode.upper()
    return ExportEntry(kind=kind, path=location, data="D" in mode, result="R" in mode,
                       unit=unit, directory=tag == "R", line=number)
