"""Reading a case from the command line: the deck, its units, what it reads and writes.

A case is a ``.comm`` (with ``--mesh``/``--unit``, or the ``.mail`` beside it) or an
``.export`` (its deck, its ``F`` lines, its ``P`` parameters). ``run``, ``check`` and
``bless`` read it the same way, and read the deck the same way too (its dialect:
``--python``, ``--era``, else the .export's version), so a case blessed is the case run.
"""

from __future__ import annotations

import argparse
from dataclasses import field
from pathlib import Path
from typing import TYPE_CHECKING

from ressort.base.diagnostics import DeckError, Diagnostic, Span
from ressort.base.records import record

if TYPE_CHECKING:
    from ressort.commands.context import RunOptions
    from ressort.dialects import DialectOptions


@record
class Case:
    """One deck to run, and every file it reads or writes (checked before any is opened)."""

    deck: Path  # the .comm (of an .export: its first command file)
    # the command files run after ``deck`` in the same session (an .export's later
    # ``F comm`` lines: .com1, .com2...), in order
    following: list[Path] = field(default_factory=list)
    units: dict[int, Path] = field(default_factory=dict)  # logical unit → file
    outputs: dict[int, Path] = field(default_factory=dict)  # result units (R, DR)
    fresh: dict[int, Path] = field(default_factory=dict)  # result-only units, emptied first
    inputs: list[Path] = field(default_factory=list)  # files the run reads: never written
    results: dict[str, tuple[Path, Span | None]] = field(default_factory=dict)
    time_limit: float | None = None
    version: str | None = None  # the .export's ``P version``: may date the deck (--era)

    def read_units(self) -> dict[int, Path]:
        """The units whose files the deck reads (the mesh…): every unit but the result
        files a run would empty first — for the actions that read a case without running
        it as ``run`` does (``check``, ``bless``), which neither empty nor check those."""
        return {unit: path for unit, path in self.units.items() if unit not in self.fresh}

    @property
    def decks(self) -> list[Path]:
        """Every command file of the case, in the order one session runs them."""
        return [self.deck, *self.following]


def read_case(args: argparse.Namespace, argument: Path) -> Case:
    """The case a ``.comm`` or ``.export`` argument names, with the options of the action
    (``--mesh``, ``--unit``, ``--time-limit``; an action without one reads none)."""
    mesh: Path | None = getattr(args, "mesh", None)
    case = Case(argument)
    if argument.suffix == ".export":
        _read_export(case, argument)
    else:
        case.inputs.append(argument)
        if mesh is None:
            sibling = argument.with_suffix(".mail")
            if sibling.exists():
                case.units[20] = sibling
    if mesh is not None:
        case.units[20] = mesh
    for item in getattr(args, "unit", []):
        number, _, file = item.partition("=")
        if not number.strip().isdigit() or not file:
            raise DeckError(Diagnostic("E-CLI", f"--unit expects N=FILE, got '{item}'"))
        case.units[int(number)] = Path(file)
    if 20 in case.units:
        case.inputs.append(case.units[20])
    if getattr(args, "time_limit", None) is not None:
        case.time_limit = args.time_limit
    return case


def _read_export(case: Case, export_path: Path) -> None:
    """Fill ``case`` from its .export: the deck, the units, the result files, P lines."""
    from ressort.formats.export import read_export

    export = read_export(export_path)
    case.deck, *case.following = export.comm_files
    case.version = export.parameters.get("version") or None
    case.units.update(export.units)
    # a DR file is read then rewritten on purpose: an input the run may write
    case.inputs += [export_path, *export.comm_files,
                    *(e.path for e in export.entries if e.data and not e.result)]
    for entry in export.entries:
        if entry.result and not entry.directory and entry.unit > 0:
            where = Span(str(export_path), entry.line, 1, entry.line, 2)
            case.results[f"result file '{entry.kind}' of unit {entry.unit}"] = \
                (entry.path, where)
            case.units.setdefault(entry.unit, entry.path)
            case.outputs[entry.unit] = entry.path
            if not entry.data:  # a DR file is read first: it is not emptied
                case.fresh[entry.unit] = entry.path
    case.time_limit = _export_time_limit(export.parameters.get("time_limit"), export_path)


def _export_time_limit(text: str | None, export: Path) -> float | None:
    """``P time_limit`` in seconds (the reference's unit); absent or 0: no limit."""
    if not text:
        return None
    try:
        value = float(text.split()[0])
    except ValueError:
        raise DeckError(Diagnostic("E-EXPORT-BAD-LINE", f"time_limit '{text}' is not a "
                                   "number of seconds", Span(str(export), 1, 1, 1, 2),
                                   hint="P time_limit 600")) from None
    return value if value > 0 else None


def dialect_options(args: argparse.Namespace, export_version: str | None = None
                    ) -> DialectOptions:
    """DialectOptions from --python and --era (else the .export's ``P version``, when it
    is a version number: names such as 'stable' date nothing)."""
    from ressort.dialects import DialectOptions
    from ressort.dialects.era import EraError, era_date

    era = None
    if not getattr(args, "era", None) and export_version:
        try:
            era = era_date(export_version)
        except EraError:
            era = None
    elif getattr(args, "era", None):
        try:
            era = era_date(args.era)
        except EraError as error:
            raise DeckError(Diagnostic("E-CLI", str(error), hint="--era 2008-06 or --era "
                                       "10.3")) from None
    return DialectOptions(python=getattr(args, "python", 2) or 2, era=era)


def dialect_of(args: argparse.Namespace, case: Case) -> DialectOptions:
    """The DialectOptions a run of ``case`` uses (--python, --era, the .export's version)."""
    return dialect_options(args, case.version)


def run_options(args: argparse.Namespace, dialect: DialectOptions, **limits) -> RunOptions:
    """The RunOptions of one run, ``run`` and ``bless`` alike: how the deck is read
    (--dialect, and ``dialect``: --python, --era) and how the transient runs
    (--interpreted); ``limits``: what only ``run`` sets (time limit, output cap, inputs)."""
    from ressort.commands.context import RunOptions

    return RunOptions(interpreted=bool(getattr(args, "interpreted", False)),
                      strict_dialect=getattr(args, "dialect", None) == "modern",
                      python=dialect.python, era=dialect.era, **limits)
