"""``ressort`` — the command line.

    ressort check DECK.comm|CASE.export... [--syntax-only] [--json] [--mesh FILE]
    ressort run DECK.comm [--mesh FILE] [--unit N=FILE]... [--out DIR] [--json] [--junit FILE]
    ressort run CASE.export [...]
    ressort run A.export B.export ... [--junit FILE]     (a suite: the worst status wins)
    ressort run A.export B.export ... --jobs N [--scheduler ADDRESS|local] [--case-timeout S]
    ressort upgrade DECK.comm [-o OUT] [--check]
    ressort bless CASE... [--force] [--dry-run]          (write computed VALE_CALC)

Exit statuses (also in README and --help): 0 ran and every test OK (check: all files
fine); 1 ran and some test NOOK; 2 error in the user's input (syntax, catalog, runtime
error of the case); 3 internal error (a bug in Ressort); 130 interrupted (SIGINT).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from pathlib import Path

from engine import __version__
from engine.diagnostics import DeckError, Diagnostic, ExitStatus, SourceText, render

EPILOG = """exit status:
  0  ran and every test OK (check: every file fine)
  1  ran and at least one test NOOK
  2  error in the user's input (syntax, catalog, runtime error of the case)
  3  internal error (a bug in Ressort: please report it)
  130 interrupted by the user (results computed so far are on disk)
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

    for sub_parser in (check,):
        _dialect_option(sub_parser)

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
    run.add_argument("--interpreted", action="store_true",
                     help="run the time loop in plain Python (slow; for debugging)")
    run.add_argument("--quiet", action="store_true", help="print only the test table and errors")
    run.add_argument("--verbose", action="store_true",
                     help="also print informational messages (step counts, defaults used)")
    _dialect_option(run)
    from engine.suite import add_options as add_suite_options

    add_suite_options(run)

    from engine.bless import add_parser as add_bless_parser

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


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    colour = sys.stdout.isatty() and not args.no_color and not os.environ.get("NO_COLOR")
    try:
        if args.action == "check":
            return _check(args, colour)
        if args.action == "bless":
            from engine.bless import bless_command

            return bless_command(args, colour)
        if args.action == "upgrade":
            from engine.dialects.command import upgrade_command

            return upgrade_command(args.deck, args.output, args.check, colour, args.verbose)
        return _run(args, colour)
    except DeckError as error:
        return _fail(args, error.diagnostics, ExitStatus.USER_ERROR, colour)
    except OSError as error:  # a file or folder the user named cannot be read or written
        where = f" '{error.filename}'" if error.filename else ""
        return _fail(args, [Diagnostic("E-IO", f"cannot use{where}: {error.strerror or error}",
                                       hint="check the path and its permissions")],
                     ExitStatus.USER_ERROR, colour)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return ExitStatus.INTERRUPTED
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
    from engine.interpreter.pipeline import check_deck

    all_ok = True
    for argument in args.decks:
        path, units, _ = _units(args, argument)  # an .export: its deck, checked with its mesh
        result = check_deck(path, syntax_only=args.syntax_only,
                            strict_dialect=args.dialect == "modern", units=units)
        all_ok &= result.ok
        if args.json:
            print(json.dumps({"path": str(path), "ok": result.ok,
                              "diagnostics": [d.to_json() for d in result.diagnostics]}))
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


def _units(args: argparse.Namespace,
           deck: Path) -> tuple[Path, dict[int, Path], dict[int, Path]]:
    """The deck to run, its input units and its output units (.export ``R`` files)."""
    units: dict[int, Path] = {}
    outputs: dict[int, Path] = {}
    if deck.suffix == ".export":
        from engine.formats.export import read_export

        case = read_export(deck)
        deck = case.comm
        units.update(case.units)
        outputs.update({unit: path for unit, path in case.result_units.items()
                        if not path.is_dir()})
    elif args.mesh is None:
        sibling = deck.with_suffix(".mail")
        if sibling.exists():
            units[20] = sibling
    if args.mesh is not None:
        units[20] = args.mesh
    for item in args.unit:
        number, _, file = item.partition("=")
        if not number.strip().isdigit() or not file:
            raise DeckError(Diagnostic("E-CLI", f"--unit expects N=FILE, got '{item}'"))
        units[int(number)] = Path(file)
    return deck, units, outputs


def _write_output_units(outputs: dict[int, Path], result, deck: Path) -> None:
    """The reference code's own result files, when the .export asks for them: the
    message file (unit 6: commands, timings, messages) and the result file (unit 8:
    after what IMPR_RESU printed there, the TEST_RESU report, with OK/NOOK per line)."""
    from engine import report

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
_SEVERITY = (ExitStatus.OK, ExitStatus.NOOK, ExitStatus.USER_ERROR, ExitStatus.INTERRUPTED)


def _run(args: argparse.Namespace, colour: bool) -> int:
    """Run one deck, or a suite of decks one after the other (``ressort run a b c``)."""
    from engine import report

    if len(args.decks) > 1 and (args.mesh is not None or args.unit):
        raise DeckError(Diagnostic("E-CLI", "--mesh and --unit apply to a single deck",
                                   hint="run the decks of a suite from their .export files"))
    from engine import suite

    if suite.wanted(args):  # parallel processes, here or on a Dask cluster
        return suite.run_suite(args, colour)
    runs = []
    for deck_argument in args.decks:
        status, deck, result = _run_one(deck_argument, args, colour)
        runs.append((status, deck, result))
        if status == ExitStatus.INTERRUPTED:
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
    from engine import report

    record = report.run_to_json(deck, result.status, result.events, result.tests,
                                result.check.diagnostics + result.messages,
                                seconds=result.seconds)
    record["results_file"] = str(result.results_path) if result.results_path else None
    return record


def _run_one(deck_argument: Path, args: argparse.Namespace, colour: bool):
    """Run one deck (or .export) and print its report; returns (status, deck, result)."""
    from engine import report
    from engine.interpreter.pipeline import run_deck

    deck, units, outputs = _units(args, deck_argument)
    for unit, path in outputs.items():  # a fresh run starts fresh result files
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text("", encoding="utf-8")
        units.setdefault(unit, path)
    out_dir = args.out if args.out is not None else deck.parent
    results_path = out_dir / (deck.stem + ".h5")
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

    options = {"interpreted": args.interpreted, "strict_dialect": args.dialect == "modern",
               "progress_callback": progress.update if progress is not None else None}
    result = run_deck(deck, units, results_path, on_command=on_command, on_message=on_message,
                      options=options)
    if progress is not None:
        progress.clear()
    status = {"ok": ExitStatus.OK, "nook": ExitStatus.NOOK, "error": ExitStatus.USER_ERROR,
              "interrupted": ExitStatus.INTERRUPTED}[result.status]
    if not args.json:
        errors = [d for d in result.check.diagnostics + result.messages if d.is_error]
        sources = result.sources or ({result.check.source.path: result.check.source}
                                     if result.check.source else {})
        for diagnostic in errors:
            print(render(diagnostic, sources, colour=colour), file=sys.stderr)
        if result.tests:
            print(report.format_test_report(result.tests, colour=colour,
                                            digits=getattr(args, "digits", None)))
        where = f"; results in {result.results_path}" if result.results_path else ""
        print(f"{deck}: {result.status.upper()} in {report.format_duration(result.seconds)}"
              f"{where}")
    _write_output_units(outputs, result, deck)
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
