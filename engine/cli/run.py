"""``ressort run DECK|CASE...``: run a deck, or a suite of them one after the other.

What a run writes is made safe before any file is opened, in modules of its own:
``ressort.host.output_paths`` (no result overwrites an input; unwritable results refused
up front), ``ressort.host.run_lock`` (one writer per output file, locked as a file),
``ressort.host.stop`` (signals and the time limit). A suite in parallel processes
(``--jobs``, ``--scheduler``) is ``ressort.cli.suite``; it prints the same reports and
exits with the same worst status.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time
from pathlib import Path

from ressort.base.diagnostics import DeckError, Diagnostic, ExitStatus, render, worst_status
from ressort.cli.cases import Case, dialect_of, read_case, run_options
from ressort.cli.options import parallel_wanted
from ressort.host import output_paths, stop
from ressort.host.memory import memory_budget
from ressort.host.run_lock import exclusive_writers


def run_command(args: argparse.Namespace, colour: bool) -> int:
    """Run one deck, or a suite of decks one after the other (``ressort run a b c``)."""
    if parallel_wanted(args):  # parallel processes, here or on a Dask cluster
        from ressort.cli import suite

        # the fork server preloads (about a second) while the suite is checked
        server = None if args.scheduler else suite.start_server()
        try:
            check_run_options(args)
        except BaseException:
            if server is not None:
                server.close()
            raise
        return suite.run_suite(args, colour, server=server)
    from ressort.cli import report

    check_run_options(args)
    started = time.monotonic()
    runs = []
    taken: set[Path] = set()  # results files of the suite so far: each run gets its own
    for deck_argument in args.decks:
        status, deck, result = run_one(deck_argument, args, colour, taken)
        runs.append((status, deck_argument, result))
        if result.stopped_by in stop.STOP_SIGNALS:  # a signal stops the suite
            break
    exit_status = worst_status(status for status, _, _ in runs)
    records = [_run_record(case, result) for _, case, result in runs]
    if len(args.decks) > 1:  # for a later suite in parallel to start the longest first
        from ressort.cli import durations

        durations.record((case, result.seconds) for _, case, result in runs
                         if result.stopped_by not in stop.STOP_SIGNALS)  # not cut short
    if args.json:
        if len(args.decks) == 1:
            print(json.dumps(records[0], indent=2))
        else:
            print(json.dumps(report.suite_to_json(records, exit_status,
                                                  time.monotonic() - started), indent=2))
    elif len(runs) > 1:
        print("\n" + report.format_suite_table(records, time.monotonic() - started, colour))
    if args.junit is not None:
        suites = [report.junit_testsuite(result.check.path, result.tests,
                                         result.check.diagnostics + result.messages,
                                         result.seconds) for _, _, result in runs]
        args.junit.write_text(report.junit_document(suites), encoding="utf-8")
    return exit_status


def check_run_options(args: argparse.Namespace) -> None:
    """What is refused before any case runs, serially or in parallel (DeckError)."""
    if len(args.decks) > 1 and (args.mesh is not None or args.unit):
        raise DeckError(Diagnostic("E-CLI", "--mesh and --unit apply to a single deck",
                                   hint="run the decks of a suite from their .export files"))
    case_timeout = getattr(args, "case_timeout", None)
    if case_timeout is not None and not 0 < case_timeout < float("inf"):
        raise DeckError(Diagnostic("E-CLI", f"--case-timeout must be a positive number of "
                                   f"seconds, got {case_timeout:g}"))
    if args.junit is not None:
        output_paths.refuse_unwritable({"JUnit report": (args.junit, None)})
    if len(args.decks) > 1 or args.junit is not None:
        refuse_files_shared_in_suite(args)


def refuse_files_shared_in_suite(args: argparse.Namespace) -> None:
    """Before any case of a suite runs (one after the other or in parallel): no case
    writes another's file, and the JUnit report is no case's file. A case that cannot be
    read is left to report its own error when it runs."""
    cases = []
    for index, deck_argument in enumerate(args.decks):
        try:
            case = read_case(args, deck_argument)
        except (DeckError, OSError):
            continue
        folder = args.out if args.out is not None else case.deck.parent
        results = {**case.results, "results file": (folder / (case.deck.stem + ".h5"), None)}
        cases.append((f"{deck_argument}" if args.decks.count(deck_argument) == 1
                      else f"{deck_argument} (#{index + 1})", case.inputs, results))
    junit = {"JUnit report": (args.junit, None)} if args.junit is not None else {}
    output_paths.refuse_files_shared_by_cases(cases, junit)


def _run_record(case: Path, result) -> dict:
    """The JSON record of one run: ``case`` as given, its results file absolute."""
    from ressort.cli import report

    record = report.run_to_json(result.check.path, result.status, result.events, result.tests,
                                result.check.diagnostics + result.messages,
                                seconds=result.seconds)
    record["case"] = str(case)
    record["results_file"] = (os.path.abspath(result.results_path) if result.results_path
                              else None)
    return record


def run_one(deck_argument: Path, args: argparse.Namespace, colour: bool,
            taken: set[Path] | None = None):
    """Run one deck (or .export) and print its report; returns (status, deck, result).

    Before any file is opened: no result may be an input, every result must be writable,
    and the results file gets a name no earlier run of the suite uses (``taken``).
    """
    case = read_case(args, deck_argument)
    out_dir = args.out if args.out is not None else case.deck.parent
    results_path = output_paths.unique_results_path(out_dir / (case.deck.stem + ".h5"),
                                                    set() if taken is None else taken)
    results = {**case.results, "results file": (results_path, None)}
    if args.junit is not None:
        results["JUnit report"] = (args.junit, None)
    output_paths.refuse_results_that_are_inputs(case.inputs, results)
    output_paths.refuse_unwritable(results, create_folders=[out_dir] if args.out else [])
    out_dir.mkdir(parents=True, exist_ok=True)
    # every file the run writes, locked as a file (its inode) until the run is done
    with exclusive_writers(path for path, _ in results.values()
                           if path is not args.junit) as held:
        for path in case.fresh.values():  # a fresh run starts fresh result files
            held.empty(path)
        return _execute(case, results_path, args, colour)


def _execute(case: Case, results_path: Path, args: argparse.Namespace, colour: bool):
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

    dialect = dialect_of(args, case)
    time_limit, by_case_timeout = _time_limit(case.time_limit, getattr(args, "case_timeout",
                                                                         None))
    options = run_options(args, dialect, time_limit=time_limit,
                          max_output=args.max_output or None,
                          protected_inputs=tuple(case.inputs))
    with memory_budget(getattr(args, "max_memory", None)):
        result = run_deck(case.decks, case.units, results_path, on_command=on_command,
                          on_message=on_message, options=options,
                          on_progress=progress.update if progress is not None else None)
    if progress is not None:
        progress.clear()
    if by_case_timeout and result.status == "time-limit":
        result.messages[:] = [_case_timeout_diagnostic(d, time_limit) for d in result.messages]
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


def _time_limit(own: float | None, case_timeout: float | None) -> tuple[float | None, bool]:
    """The time limit a case runs with — the smaller of its own (``--time-limit``, the
    .export's) and ``--case-timeout`` — and whether it is the case timeout."""
    if case_timeout is None or (own is not None and own < case_timeout):
        return own, False
    return case_timeout, True


def _case_timeout_diagnostic(diagnostic: Diagnostic, limit: float | None) -> Diagnostic:
    """A stop at the time limit that ``--case-timeout`` set says so (E-SUITE-TIMEOUT)."""
    if diagnostic.code != "E-TIME-LIMIT":
        return diagnostic
    return dataclasses.replace(
        diagnostic, code="E-SUITE-TIMEOUT",
        message=f"the case ran longer than --case-timeout {limit:g} s and was stopped",
        hint="raise --case-timeout, or make the case shorter; the results computed so far "
             "are in the results file")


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
