"""``ressort`` — the command line.

    ressort check DECK.comm|CASE.export... [--syntax-only] [--json] [--mesh FILE]
    ressort run DECK.comm [--mesh FILE] [--unit N=FILE]... [--out DIR] [--json] [--junit FILE]
                [--time-limit SECONDS] [--max-output SIZE]
    ressort run CASE.export [...]
    ressort run A.export B.export ... [--junit FILE]     (a suite: the worst status wins)
    ressort run A.export B.export ... --jobs N [--scheduler ADDRESS|local] [--case-timeout S]
    ressort upgrade DECK.comm [-o OUT] [--check]
    ressort bless CASE... [--force] [--dry-run]          (write computed VALE_CALC)

Exit statuses (also in README and --help): 0 ran and every test OK (check: all files
fine); 1 ran and some test NOOK; 2 error in the user's input (syntax, catalog, runtime
error of the case); 3 internal error (a bug in Ressort); 124 time limit reached;
129/130/143 stopped by SIGHUP/SIGINT/SIGTERM.

What a run writes is made safe in small modules of its own: ``ressort.host.output_paths``
(no result overwrites an input; unwritable results refused up front),
``ressort.host.run_lock`` (one writer per results file), ``ressort.host.stop`` (signals and the
time limit), ``ressort.host.pipe`` (a closed standard output never stops a run).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from dataclasses import field
from pathlib import Path

from ressort import __version__
from ressort.base.diagnostics import DeckError, Diagnostic, ExitStatus, SourceText, Span, render
from ressort.base.records import record
from ressort.host import output_paths, pipe, stop
from ressort.host.run_lock import exclusive_writer

#: default of --max-output: the largest transient archive a run writes without being told
DEFAULT_MAX_OUTPUT = "10G"

EPILOG = """exit status:
  0  ran and every test OK (check: every file fine)
  1  ran and at least one test NOOK
  2  error in the user's input (syntax, catalog, runtime error of the case)
  3  internal error (a bug in Ressort: please report it)
  124 the time limit was reached (P time_limit, --time-limit; results so far on disk)
  129 stopped by SIGHUP (results computed so far are on disk)
  130 interrupted by the user, SIGINT (results computed so far are on disk)
  143 stopped by SIGTERM (results computed so far are on disk)
"""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ressort", description="Run Code_Aster command decks (.comm) — modal transients "
        "with CHOC and LAME_FLUIDE.", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"ressort {__version__}")
    parser.add_argument("--no-color", action="store_true", help="never colour the output")
    sub = parser.add_subparsers(dest="action", required=True, metavar="ACTION")

    check = sub.add_parser("check", help="parse and validate decks without running them",
                           epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    check.add_argument("decks", nargs="+", type=Path, metavar="DECK")
    check.add_argument("--syntax-only", action="store_true", help="parse only, no catalog check")
    check.add_argument("--json", action="store_true",
                       help="one JSON record per file on standard output")
    check.add_argument("--verbose", action="store_true",
                       help="also print notes (e.g. each dialect rewrite applied)")
    check.add_argument("--mesh", type=Path, help="the mesh (unit 20) to check group and node "
                       "names against (default: the .export's, or DECK.mail beside the deck)")
    check.add_argument("--unit", action="append", default=[], metavar="N=FILE",
                       help="attach FILE to logical unit N (repeatable)")

    _dialect_option(check)

    run = sub.add_parser("run", help="run a deck (.comm) or a case (.export)",
                         epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    run.add_argument("decks", type=Path, nargs="+", metavar="DECK.comm|CASE.export",
                     help="one deck, or several run one after the other (a suite): the "
                          "exit status is the worst of the runs")
    run.add_argument("--mesh", type=Path, help="mesh file attached to logical unit 20")
    run.add_argument("--unit", action="append", default=[], metavar="N=FILE",
                     help="attach FILE to logical unit N (repeatable)")
    run.add_argument("--out", type=Path, help="folder for the results file "
                     "(default: next to the deck)")
    run.add_argument("--json", action="store_true", help="print the run report as one JSON object")
    run.add_argument("--junit", type=Path, metavar="FILE", help="also write a JUnit XML report")
    run.add_argument("--digits", type=_digits, metavar="N",
                     help="show values in the test table with N significant digits "
                          "(default: as many as it takes to tell them apart; 17: all)")
    run.add_argument("--time-limit", type=_seconds, metavar="SECONDS",
                     help="stop each deck cleanly after SECONDS (exit 124, results kept); "
                          "overrides the .export's 'P time_limit'")
    run.add_argument("--max-output", type=_size, default=_size(DEFAULT_MAX_OUTPUT),
                     metavar="SIZE", help="refuse a transient whose archive would exceed "
                     f"SIZE bytes (suffixes K, M, G, T; 0: no cap; default {DEFAULT_MAX_OUTPUT})"
                     "; free disk space is always checked")
    run.add_argument("--interpreted", action="store_true",
                     help="run the time loop in plain Python (slow; for debugging)")
    run.add_argument("--quiet", action="store_true", help="print only the test table and errors")
    run.add_argument("--verbose", action="store_true",
                     help="also print informational messages (step counts, defaults used)")
    _dialect_option(run)
    from ressort.cli.suite_options import add_options as add_suite_options

    add_suite_options(run)

    from ressort.cli.bless_options import add_parser as add_bless_parser

    add_bless_parser(sub, argparse.RawDescriptionHelpFormatter)

    upgrade = sub.add_parser("upgrade", help="rewrite a deck of an older syntax (1990s-2012) in "
                             "the modern one", epilog=EPILOG,
                             formatter_class=argparse.RawDescriptionHelpFormatter)
    upgrade.add_argument("deck", type=Path, metavar="DECK")
    upgrade.add_argument("-o", "--output", type=Path, metavar="OUT",
                         help="write the modern deck to OUT (default: standard output)")
    upgrade.add_argument("--check", action="store_true",
                         help="only tell: exit 0 if the deck is modern, 1 if it is not")
    upgrade.add_argument("--verbose", action="store_true",
                         help="print a note for every rewrite rule applied")
    _reading_options(upgrade)
    from ressort.cli.plot import add_parser as add_plot

    add_plot(sub)
    return parser


def _digits(text: str) -> int:
    """``--digits N``: 1 to 17 significant digits (17 spell any double exactly)."""
    if not text.isdigit() or not 1 <= int(text) <= 17:
        raise argparse.ArgumentTypeError(f"expected a number of digits from 1 to 17, "
                                         f"got '{text}'")
    return int(text)


def _dialect_option(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--dialect", choices=("auto", "modern"), default="auto",
                        help="auto: rewrite older syntax (1990s-2012) per construct "
                             "(default); modern: refuse it (E-DIALECT-OLD)")
    _reading_options(parser)


def _reading_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--python", type=int, choices=(2, 3), default=2,
                        help="the Python the deck was written for: 2 (default, as the "
                             "reference ran decks up to 2013: Python 2 syntax accepted, "
                             "integer / floor-divides) or 3")
    parser.add_argument("--era", metavar="DATE|VERSION",
                        help="the version the deck was written for (e.g. 10.3, 11.0.8, "
                             "2008-06): decides the old defaults written out, instead of "
                             "dating the deck by its own constructs")


def _dialect(args: argparse.Namespace, export_version: str | None = None):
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


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got '{text}'")
    return value


_UNITS = {"": 1, "K": 10**3, "M": 10**6, "G": 10**9, "T": 10**12}


def _size(text: str) -> int:
    """``500M``, ``10G``, ``1234`` (bytes); 0 means no cap."""
    number, suffix = text.strip().upper().rstrip("B"), ""
    if number[-1:] in _UNITS:
        number, suffix = number[:-1], number[-1]
    try:
        value = float(number) * _UNITS[suffix]
    except (ValueError, KeyError):
        value = -1.0
    if not 0 <= value < float("inf"):
        raise argparse.ArgumentTypeError(f"expected a size such as 500M or 10G, got '{text}'")
    return int(value)


def main(argv: list[str] | None = None) -> int:
    with pipe.tolerate_closed_output(), stop.stop_at_once_on_signals():
        return _main(argv)


def _main(argv: list[str] | None) -> int:
    args = build_parser().parse_args(argv)
    colour = sys.stdout.isatty() and not args.no_color and not os.environ.get("NO_COLOR")
    try:
        if args.action == "check":
            return _check(args, colour)
        if args.action == "plot":
            from ressort.cli.plot import plot_command

            return plot_command(args)
        if args.action == "bless":
            from ressort.cli.bless import bless_command

            return bless_command(args, colour)
        if args.action == "upgrade":
            from ressort.dialects.command import upgrade_command

            return upgrade_command(args.deck, args.output, args.check, colour, args.verbose,
                                   _dialect(args))
        return _run(args, colour)
    except DeckError as error:
        return _fail(args, error.diagnostics, ExitStatus.USER_ERROR, colour)
    except OSError as error:  # a file or folder the user named cannot be read or written
        where = f" '{error.filename}'" if error.filename else ""
        return _fail(args, [Diagnostic("E-IO", f"cannot use{where}: {error.strerror or error}",
                                       hint="check the path and its permissions")],
                     ExitStatus.USER_ERROR, colour)
    except KeyboardInterrupt as interrupt:
        reason = getattr(interrupt, "reason", None)
        print(stop.describe(reason), file=sys.stderr)
        return stop.exit_status(reason)
    except Exception as exc:  # noqa: BLE001 — the one place that turns bugs into status 3
        print(f"ressort: internal error: {type(exc).__name__}: {exc}\n"
              "This is a bug in Ressort, not in your deck; please report it with the deck. "
              "Set RESSORT_DEBUG=1 to see the traceback.", file=sys.stderr)
        if os.environ.get("RESSORT_DEBUG"):
            traceback.print_exc()
        if getattr(args, "json", False):
            print(json.dumps({"status": "internal-error", "error": f"{type(exc).__name__}: "
                              f"{exc}"}))
        return ExitStatus.INTERNAL_ERROR


def _fail(args: argparse.Namespace, diagnostics: list[Diagnostic], status: int,
          colour: bool) -> int:
    """Report errors that stopped the command before it could report by itself."""
    for diagnostic in diagnostics:
        print(render(diagnostic, colour=colour), file=sys.stderr)
    if getattr(args, "json", False):
        print(json.dumps({"status": "error",
                          "diagnostics": [d.to_json() for d in diagnostics]}))
    return status


# ----------------------------------------------------------------------------- check


def _check(args: argparse.Namespace, colour: bool) -> int:
    from ressort.cli.report import reading_summary
    from ressort.interpreter.pipeline import check_deck

    all_ok = True
    dialect = _dialect(args)
    for argument in args.decks:
        path, units = input_units(args, argument)  # an .export: its deck, with its mesh
        result = check_deck(path, syntax_only=args.syntax_only,
                            strict_dialect=args.dialect == "modern", dialect=dialect,
                            units=units)
        all_ok &= result.ok
        if args.json:
            print(json.dumps({"path": str(path), "ok": result.ok,
                              "diagnostics": [d.to_json() for d in result.diagnostics],
                              "reading": reading_summary(result.diagnostics, dialect)}))
        else:
            shown = [d for d in result.diagnostics if args.verbose or d.severity != "info"]
            _print_diagnostics(shown, result.source, colour)
            if result.ok:
                print(f"{path}: ok")
    return ExitStatus.OK if all_ok else ExitStatus.USER_ERROR


def _print_diagnostics(diagnostics: list[Diagnostic], source: SourceText | None,
                       colour: bool) -> None:
    sources = {source.path: source} if source is not None else {}
    for diagnostic in diagnostics:
        print(render(diagnostic, sources, colour=colour), file=sys.stderr)


# ----------------------------------------------------------------------------- run


@record
class _Case:
    """One deck to run, and every file it reads or writes (checked before any is opened)."""

    deck: Path  # the .comm
    units: dict[int, Path] = field(default_factory=dict)  # logical unit → file
    outputs: dict[int, Path] = field(default_factory=dict)  # result units (R, DR)
    fresh: dict[int, Path] = field(default_factory=dict)  # result-only units, emptied first
    inputs: list[Path] = field(default_factory=list)  # files the run reads: never written
    results: dict[str, tuple[Path, Span | None]] = field(default_factory=dict)
    time_limit: float | None = None
    version: str | None = None  # the .export's ``P version``: may date the deck (--era)


def _case(args: argparse.Namespace, deck: Path) -> _Case:
    """The deck to run, its units, what it reads and writes (.export ``F … R`` files)."""
    case = _Case(deck)
    if deck.suffix == ".export":
        from ressort.formats.export import read_export

        export = read_export(deck)
        case.deck = export.comm
        case.version = export.parameters.get("version") or None
        case.units.update(export.units)
        # a DR file is read then rewritten on purpose: an input the run may write
        case.inputs += [deck, *export.comm_files,
                        *(e.path for e in export.entries if e.data and not e.result)]
        for entry in export.entries:
            if entry.result and not entry.directory and entry.unit > 0:
                where = Span(str(deck), entry.line, 1, entry.line, 2)
                case.results[f"result file '{entry.kind}' of unit {entry.unit}"] = \
                    (entry.path, where)
                case.units.setdefault(entry.unit, entry.path)
                case.outputs[entry.unit] = entry.path
                if not entry.data:  # a DR file is read first: it is not emptied
                    case.fresh[entry.unit] = entry.path
        case.time_limit = _export_time_limit(export.parameters.get("time_limit"), deck)
    else:
        case.inputs.append(deck)
        if args.mesh is None:
            sibling = deck.with_suffix(".mail")
            if sibling.exists():
                case.units[20] = sibling
    if args.mesh is not None:
        case.units[20] = args.mesh
    for item in args.unit:
        number, _, file = item.partition("=")
        if not number.strip().isdigit() or not file:
            raise DeckError(Diagnostic("E-CLI", f"--unit expects N=FILE, got '{item}'"))
        case.units[int(number)] = Path(file)
    if 20 in case.units:
        case.inputs.append(case.units[20])
    if args.time_limit is not None:
        case.time_limit = args.time_limit
    return case


def input_units(args: argparse.Namespace, argument: Path) -> tuple[Path, dict[int, Path]]:
    """The deck a ``.comm`` or ``.export`` argument names and the files its units read
    (the mesh…), for the commands that read a case without running it as ``run`` does
    (``check``, ``bless``): no result file is emptied or checked here."""
    case = read_case(args, argument)
    return case.deck, {unit: path for unit, path in case.units.items()
                       if unit not in case.fresh}


def read_case(args: argparse.Namespace, argument: Path) -> _Case:
    """``_case`` for the actions whose options are fewer than ``run``'s."""
    return _case(argparse.Namespace(**{"time_limit": None, "mesh": None, "unit": [],
                                       **vars(args)}), argument)


def dialect_of(args: argparse.Namespace, case: _Case):
    """The DialectOptions a run of ``case`` uses (--python, --era, the .export's version)."""
    return _dialect(args, case.version)


def run_options(args: argparse.Namespace, dialect, **limits):
    """The RunOptions of one run, ``run`` and ``bless`` alike: how the deck is read
    (--dialect, and ``dialect``: --python, --era) and how the transient runs
    (--interpreted); ``limits``: what only ``run`` sets (time limit, output cap, inputs)."""
    from ressort.commands.context import RunOptions

    return RunOptions(interpreted=bool(getattr(args, "interpreted", False)),
                      strict_dialect=getattr(args, "dialect", None) == "modern",
                      python=dialect.python, era=dialect.era, **limits)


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


def _write_output_units(outputs: dict[int, Path], result, deck: Path) -> None:
    """The reference code's own result files, when the .export asks for them: the
    message file (unit 6: commands, timings, messages) and the result file (unit 8:
    after what IMPR_RESU printed there, the TEST_RESU report, with OK/NOOK per line)."""
    from ressort.cli import report

    if 6 in outputs:
        lines = [report.format_command_line(e.name, e.span, e.seconds, e.result)
                 for e in result.events]
        lines += [render(d) for d in result.check.diagnostics + result.messages]
        lines.append(f"{deck}: {result.status.upper()}")
        outputs[6].write_text("\n".join(lines) + "\n", encoding="utf-8")
    if 8 in outputs and result.tests:
        with outputs[8].open("a", encoding="utf-8") as resu:
            resu.write(report.format_test_report(result.tests) + "\n")


# Exit statuses from the least to the most serious: a suite reports its worst run.
_SEVERITY = (ExitStatus.OK, ExitStatus.NOOK, ExitStatus.USER_ERROR, ExitStatus.TIME_LIMIT,
             ExitStatus.HANGUP, ExitStatus.TERMINATED, ExitStatus.INTERRUPTED)


def _run(args: argparse.Namespace, colour: bool) -> int:
    """Run one deck, or a suite of decks one after the other (``ressort run a b c``)."""
    from ressort.cli import report

    if len(args.decks) > 1 and (args.mesh is not None or args.unit):
        raise DeckError(Diagnostic("E-CLI", "--mesh and --unit apply to a single deck",
                                   hint="run the decks of a suite from their .export files"))
    if args.junit is not None:
        output_paths.refuse_unwritable({"JUnit report": (args.junit, None)})
    from ressort.cli import suite_options

    if suite_options.wanted(args):  # parallel processes, here or on a Dask cluster
        from ressort.cli import suite

        return suite.run_suite(args, colour)
    runs = []
    taken: set[Path] = set()  # results files of the suite so far: each run gets its own
    for deck_argument in args.decks:
        status, deck, result = _run_one(deck_argument, args, colour, taken)
        runs.append((status, deck, result))
        if result.stopped_by in stop.STOP_SIGNALS:  # a signal stops the suite
            break
    if args.json:
        records = [_run_record(deck, result) for _, deck, result in runs]
        if len(args.decks) == 1:
            print(json.dumps(records[0], indent=2))
        else:
            print(json.dumps({"format": "ressort-suite", "runs": records,
                              "status": {r["deck"]: r["status"] for r in records}}, indent=2))
    elif len(runs) > 1:
        print("\nsuite:")
        for _, deck, result in runs:
            counts = f"{sum(t.ok for t in result.tests)}/{len(result.tests)} OK"
            print(f"  {result.status.upper():<12} {counts:>10}  {deck}")
    if args.junit is not None:
        suites = [report.junit_testsuite(deck, result.tests,
                                         result.check.diagnostics + result.messages,
                                         result.seconds) for _, deck, result in runs]
        args.junit.write_text(report.junit_document(suites), encoding="utf-8")
    return max((status for status, _, _ in runs), key=_SEVERITY.index)


def _run_record(deck: Path, result) -> dict:
    from ressort.cli import report

    record = report.run_to_json(deck, result.status, result.events, result.tests,
                                result.check.diagnostics + result.messages,
                                seconds=result.seconds)
    record["results_file"] = str(result.results_path) if result.results_path else None
    return record


def _run_one(deck_argument: Path, args: argparse.Namespace, colour: bool,
             taken: set[Path] | None = None):
    """Run one deck (or .export) and print its report; returns (status, deck, result).

    Before any file is opened: no result may be an input, every result must be writable,
    and the results file gets a name no earlier run of the suite uses (``taken``).
    """
    case = _case(args, deck_argument)
    out_dir = args.out if args.out is not None else case.deck.parent
    results_path = output_paths.unique_results_path(out_dir / (case.deck.stem + ".h5"),
                                                    set() if taken is None else taken)
    results = {**case.results, "results file": (results_path, None)}
    if args.junit is not None:
        results["JUnit report"] = (args.junit, None)
    output_paths.refuse_results_that_are_inputs(case.inputs, results)
    output_paths.refuse_unwritable(results, create_folders=[out_dir] if args.out else [])
    out_dir.mkdir(parents=True, exist_ok=True)
    with exclusive_writer(results_path):
        for path in case.fresh.values():  # a fresh run starts fresh result files
            path.write_text("", encoding="utf-8")
        return _execute(case, results_path, args, colour)


def _execute(case: _Case, results_path: Path, args: argparse.Namespace, colour: bool):
    """Run the checked case with the live report, then print and write its results."""
    from ressort.cli import report
    from ressort.interpreter.pipeline import run_deck

    deck = case.deck
    live = not args.json and not args.quiet
    progress = Progress() if sys.stderr.isatty() and not args.json else None

    def on_command(event) -> None:
        if not event.finished:  # on a terminal, say what is running until it is done
            if live and progress is not None:
                progress.show(report.format_command_start(event.name, event.span, colour))
            return
        if progress is not None:
            progress.clear()
        if live:
            print(report.format_command_line(event.name, event.span, event.seconds, event.result,
                                             colour=colour), flush=True)

    def on_message(diagnostic: Diagnostic) -> None:
        if progress is not None:
            progress.clear()
        if not args.json and (diagnostic.severity == "warning" or
                              (diagnostic.severity == "info" and args.verbose)):
            print(render(diagnostic, colour=colour), file=sys.stderr, flush=True)

    dialect = _dialect(args, case.version)
    options = run_options(args, dialect, time_limit=case.time_limit,
                          max_output=args.max_output or None,
                          protected_inputs=tuple(case.inputs))
    result = run_deck(deck, case.units, results_path, on_command=on_command,
                      on_message=on_message, options=options,
                      on_progress=progress.update if progress is not None else None)
    if progress is not None:
        progress.clear()
    status = {"ok": ExitStatus.OK, "nook": ExitStatus.NOOK, "error": ExitStatus.USER_ERROR,
              }.get(result.status, stop.exit_status(result.stopped_by))
    if not args.json:
        errors = [d for d in result.check.diagnostics + result.messages if d.is_error]
        sources = result.sources or ({result.check.source.path: result.check.source}
                                     if result.check.source else {})
        for diagnostic in errors:
            print(render(diagnostic, sources, colour=colour), file=sys.stderr)
        if result.tests:
            print(report.format_test_report(result.tests, colour=colour,
                                            digits=getattr(args, "digits", None)))
        reading = report.format_reading(report.reading_summary(
            result.check.diagnostics + result.messages))
        if reading and not args.quiet:
            print(reading)
        where = f"; results in {result.results_path}" if result.results_path else ""
        print(f"{deck}: {result.status.upper()} in {report.format_duration(result.seconds)}"
              f"{where}")
    _write_output_units(case.outputs, result, deck)
    return status, deck, result


class Progress:
    """One self-erasing status line on a terminal for long transients (at most 5 per s)."""

    def __init__(self) -> None:
        self.shown = False
        self.last = 0.0

    def update(self, done: int, total: int, t: float, elapsed: float) -> None:
        import time

        now = time.monotonic()
        if now - self.last < 0.2 or total <= 0 or elapsed < 0.5:
            return
        self.last = now
        eta = elapsed * (total - done) / done if done else 0.0
        self.show(f"  {100 * done / total:5.1f} %  step {done}/{total}  "
                  f"t = {t:.6g} s  ETA {eta:.1f} s ")

    def show(self, text: str) -> None:
        """A status line that the next output replaces."""
        sys.stderr.write("\r\033[K" + text)
        sys.stderr.flush()
        self.shown = True

    def clear(self) -> None:
        if self.shown:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()
            self.shown = False
