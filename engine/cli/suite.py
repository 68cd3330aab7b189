"""``ressort run --jobs N`` and ``--scheduler ADDRESS``: a suite of cases in parallel.

Each case runs in a process of its own — ``python -m ressort run CASE --json`` — so the
cases share nothing (no interpreter state, no numba or HDF5 handles), a case that hangs
can be stopped alone, and what comes back is the very JSON record a single run prints:
the suite's reports (the summary, ``--json``, ``--junit``) are built from it exactly as
for a suite run one case after the other, and the exit status is the worst case's.

Where the processes run: ``--jobs N`` keeps N of them going on this machine (threads
only wait for them); ``--scheduler ADDRESS`` hands the same function, one task per
case, to a Dask distributed cluster (``local`` starts a LocalCluster here). The cluster's
workers need Ressort installed and the cases' files at the same paths (a shared file
system), as a batch system would.

A per-case time limit (``--case-timeout SECONDS``) stops a case that runs too long:
first softly, as Ctrl-C does, so that its results file is closed with everything
computed so far, then for good after a grace period; the case is reported as timed out
(E-SUITE-TIMEOUT, exit status 124 as for the time limit of a run). Each case's own time
limit (the .export's ``P time_limit``, ``--time-limit``) applies inside its process too.
Two cases whose results files would be the same (same deck name in one ``--out``
folder, or the same deck twice) get distinct folders.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ressort.base.diagnostics import (
    DeckError,
    Diagnostic,
    ExitStatus,
    Span,
    render,
    worst_status,
)
from ressort.host import stop

GRACE_SECONDS = 5.0  # after the soft stop of a timed-out case, before it is killed
_STATUS_OF_EXIT = {0: "ok", 1: "nook", 2: "error", 3: "internal-error", 124: "time-limit",
                   129: "interrupted", 130: "interrupted", 143: "interrupted"}


@dataclass(frozen=True)
class CaseSpec:
    """One case of the suite, as a worker process runs it."""

    index: int  # position in the suite, from 1
    case: str  # the deck or .export, as given
    argv: tuple[str, ...]  # ``ressort`` arguments for this case (``run CASE --json ...``)
    timeout: float | None = None
    cwd: str | None = None


@dataclass
class CaseOutcome:
    """What came back from one case: its exit status and its run record (JSON)."""

    spec: CaseSpec
    exit_status: int
    record: dict[str, Any]
    seconds: float
    timed_out: bool = False
    stderr: str = ""


# ----------------------------------------------------------------------------- one case


def run_case(spec: CaseSpec) -> CaseOutcome:
    """Run one case in a fresh ``python -m ressort`` process; never raises for the case's
    own failures (they are in the outcome). Runs wherever it is called: in a thread of
    ``--jobs`` or on a Dask worker."""
    command = [sys.executable, "-P", "-m", "ressort", *spec.argv]  # -P: never the cwd first
    started = time.monotonic()
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               stdin=subprocess.DEVNULL, text=True, cwd=spec.cwd)
    _RUNNING.add(process)
    timed_out = False
    try:
        stdout, stderr = process.communicate(timeout=spec.timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
        process.send_signal(signal.SIGINT)  # soft stop: the results file is closed cleanly
        try:
            stdout, stderr = process.communicate(timeout=GRACE_SECONDS)
        except subprocess.TimeoutExpired:
            process.kill()
            stdout, stderr = process.communicate()
    finally:
        _RUNNING.discard(process)
    seconds = time.monotonic() - started
    status = process.returncode
    record = _record_of(spec, stdout, status, seconds)
    if timed_out:
        status = ExitStatus.TIME_LIMIT
        record["status"] = "time-limit"
        record["diagnostics"].insert(0, Diagnostic(  # first: why the case stopped
            "E-SUITE-TIMEOUT", f"the case ran longer than its time limit of {spec.timeout:g} s "
            "and was stopped", hint="raise --case-timeout, or make the case shorter").to_json())
    elif status < 0 or status not in _STATUS_OF_EXIT or (
            status in (0, 1) and record.get("commands") is None):
        # killed by a signal, crashed, or never ran Ressort (no run record printed: a
        # worker whose Python lacks Ressort, say)
        record["status"] = "internal-error"
        record["commands"] = record.get("commands") or []
        record["diagnostics"].append(Diagnostic(
            "E-SUITE-WORKER", f"the process running the case ended with status {status}",
            hint=(stderr.strip().splitlines() or ["no message"])[-1]).to_json())
        status = ExitStatus.INTERNAL_ERROR
    return CaseOutcome(spec, int(status), record, seconds, timed_out, stderr)


def _record_of(spec: CaseSpec, stdout: str, status: int, seconds: float) -> dict[str, Any]:
    """The run record the case printed, completed into a full ``ressort-run`` record
    when the case stopped before it could print one (an error of the command line, an
    internal error, a kill)."""
    from ressort.cli import report

    try:
        printed = json.loads(stdout) if stdout.strip() else {}
    except json.JSONDecodeError:
        printed = {}
    if printed.get("format") == "ressort-run":
        return printed
    diagnostics = [diagnostic_from_json(d) for d in printed.get("diagnostics", [])]
    if printed.get("status") == "internal-error":
        diagnostics.append(Diagnostic("E-SUITE-WORKER", f"internal error of Ressort: "
                                      f"{printed.get('error', '')}"))
    record = report.run_to_json(spec.case, printed.get("status")
                                or _STATUS_OF_EXIT.get(status, "internal-error"),
                                [], [], diagnostics, seconds=seconds)
    record["results_file"] = None
    if not printed:
        record["commands"] = None  # nothing came back from Ressort itself
    return record


def diagnostic_from_json(record: dict[str, Any]) -> Diagnostic:
    """Inverse of ``Diagnostic.to_json``."""
    span = None
    if record.get("file") and record.get("line"):
        span = Span(record["file"], record["line"], record.get("col") or 1,
                    record.get("end_line") or record["line"],
                    record.get("end_col") or (record.get("col") or 1) + 1)
    return Diagnostic(record["code"], record["message"], span, hint=record.get("hint"),
                      severity=record.get("severity", "error"), path=record.get("path"))


# ----------------------------------------------------------------------------- the suite


def case_specs(cases: Sequence[Path], child_options: Sequence[str], out: Path | None,
               timeout: float | None) -> list[CaseSpec]:
    """One spec per case, each with a results folder of its own when two would collide."""
    targets = [_results_folder(case, out) for case in cases]
    seen: dict[Path, int] = {}
    specs = []
    for index, (case, (folder, stem)) in enumerate(zip(cases, targets, strict=True), start=1):
        key = (folder / f"{stem}.h5").resolve()
        seen[key] = seen.get(key, 0) + 1
        if seen[key] > 1:  # the same results file as an earlier case: a folder of its own
            folder = folder / f"{stem}.{index}"
        argv = ["run", str(case), "--json", "--out", str(folder), *child_options]
        if timeout is not None:  # the case stops itself at it, its results file closed
            argv += ["--case-timeout", repr(timeout)]
        specs.append(CaseSpec(index, str(case), tuple(argv), timeout, os.getcwd()))
    return specs


def _results_folder(case: Path, out: Path | None) -> tuple[Path, str]:
    """Where a case's results file goes (the folder and the deck's stem)."""
    deck = case
    if case.suffix == ".export":
        from ressort.formats.export import read_export

        try:
            deck = read_export(case, check_inputs=False).comm
        except (DeckError, OSError, IndexError):
            deck = case  # the case reports its own error when it runs
    return (out if out is not None else deck.parent), deck.stem


def run_locally(specs: Sequence[CaseSpec], jobs: int) -> Iterator[CaseOutcome]:
    """The outcomes as the cases finish, ``jobs`` processes at a time. A stop of the
    suite (Ctrl-C, SIGTERM, SIGHUP: ``KeyboardInterrupt`` here) is passed on to the
    running cases at once — each closes its results file and ends — and no other starts."""
    _RUNNING.stopping = None
    pool = ThreadPoolExecutor(max_workers=max(1, jobs))
    try:
        futures = [pool.submit(run_case, spec) for spec in specs]
        for future in as_completed(futures):
            yield future.result()
    except BaseException:  # the suite stops: run_suite passes the stop on to the cases
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


class _RunningCases:
    """The case processes running now, so that a stop of the suite reaches them all."""

    def __init__(self) -> None:
        self._processes: set[subprocess.Popen] = set()
        self._lock = threading.Lock()
        self.stopping: str | None = None  # the signal passed on, once the suite stops

    def add(self, process: subprocess.Popen) -> None:
        with self._lock:
            self._processes.add(process)
            late = self.stopping
        if late is not None:  # started while the suite was stopping
            _send(process, late)

    def discard(self, process: subprocess.Popen) -> None:
        with self._lock:
            self._processes.discard(process)

    def stop_all(self, reason: str) -> None:
        """Pass the stop on (the same signal; SIGINT for a time limit), then wait for the
        cases to close their files, killing those still running after the grace period."""
        with self._lock:
            self.stopping = reason if reason in stop.STOP_SIGNALS else "SIGINT"
            processes = list(self._processes)
        for process in processes:
            _send(process, self.stopping)
        deadline = time.monotonic() + GRACE_SECONDS
        for process in processes:
            try:
                process.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                process.kill()


def _send(process: subprocess.Popen, reason: str) -> None:
    with contextlib.suppress(OSError):
        process.send_signal(stop.STOP_SIGNALS[reason])


_RUNNING = _RunningCases()


def run_on_dask(specs: Sequence[CaseSpec], address: str,
                jobs: int | None) -> Iterator[CaseOutcome]:
    """The outcomes as the cases finish on a Dask cluster (``local``: a LocalCluster on
    this machine running ``jobs`` cases at a time)."""
    try:
        from distributed import Client, LocalCluster
        from distributed import as_completed as dask_completed
    except ImportError:
        raise DeckError(Diagnostic(
            "E-CLI", "--scheduler needs Dask distributed, which is not installed",
            hint="pip install 'ressort[cluster]'")) from None
    cluster = None
    if address == "local":
        # each task starts a process of its own: the workers need only be threads
        cluster = LocalCluster(n_workers=1, threads_per_worker=max(1, jobs or 2),
                               processes=False, dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        futures = [client.submit(run_case, spec, pure=False, key=f"ressort-case-{spec.index}-"
                                 f"{time.time_ns()}") for spec in specs]
        for future in dask_completed(futures):
            yield future.result()
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


# ----------------------------------------------------------------------------- reports


def progress_line(outcome: CaseOutcome, done: int, total: int) -> str:
    """``[ 3/10] OK          18/18 OK    1.25 s  decks/sdnd111a.export``: the cells of
    the suite table's row, as each case finishes."""
    from ressort.cli import report

    status, tests, took, case, _ = report.suite_row_cells(outcome.record)
    width = len(str(total))
    return f"[{done:>{width}}/{total}] {status:<14} {tests:>10} {took:>10}  {case}"


def child_options(args) -> list[str]:
    """The options of the parent ``ressort run`` that each case's process needs."""
    options = []
    if args.interpreted:
        options.append("--interpreted")
    if args.dialect != "auto":
        options += ["--dialect", args.dialect]
    if getattr(args, "python", None) is not None:
        options += ["--python", str(args.python)]
    if getattr(args, "era", None):
        options += ["--era", args.era]
    if getattr(args, "time_limit", None) is not None:
        options += ["--time-limit", repr(args.time_limit)]
    if getattr(args, "max_output", None) is not None:
        options += ["--max-output", str(args.max_output)]
    if getattr(args, "max_memory", None) is not None:
        options += ["--max-memory", str(args.max_memory)]
    if args.mesh is not None:
        options += ["--mesh", str(args.mesh)]
    for unit in args.unit:
        options += ["--unit", unit]
    return options


def run_suite(args, colour: bool, emit: Callable[[str], None] = print) -> int:
    """Run ``args.decks`` in parallel; print a line per finished case (with its errors
    and test table when it is not OK), then the reports of a sequential suite."""
    from ressort.cli import report

    started = time.monotonic()
    if args.case_timeout is not None and not args.case_timeout > 0:
        raise DeckError(Diagnostic("E-CLI", f"--case-timeout must be positive, got "
                                   f"{args.case_timeout}"))
    specs = case_specs(args.decks, child_options(args), args.out, args.case_timeout)
    if args.scheduler:
        outcomes_iter = run_on_dask(specs, args.scheduler, args.jobs)
    else:
        outcomes_iter = run_locally(specs, args.jobs or os.cpu_count() or 1)
    outcomes: list[CaseOutcome] = []
    try:
        for outcome in outcomes_iter:
            outcomes.append(outcome)
            if not args.json:
                emit(progress_line(outcome, len(outcomes), len(specs)))
                _show_problems(outcome, colour, args)
    except KeyboardInterrupt as interrupted:  # as a serial suite: 130, 143 or 129
        reason = getattr(interrupted, "reason", None)
        outcomes_iter.close()  # no case starts any more
        _RUNNING.stop_all(reason or "SIGINT")
        print(stop.describe(reason), file=sys.stderr)
        return stop.exit_status(reason)
    outcomes.sort(key=lambda o: o.spec.index)
    records = [o.record for o in outcomes]
    for outcome in outcomes:
        outcome.record["case"] = outcome.spec.case
    exit_status = worst_status(o.exit_status for o in outcomes)
    seconds = time.monotonic() - started
    if args.json:
        emit(json.dumps(report.suite_to_json(records, exit_status, seconds), indent=2))
    else:
        emit("\n" + report.format_suite_table(records, seconds, colour))
    if args.junit is not None:
        suites = [report.junit_testsuite(
            o.record["deck"], [report.outcome_from_json(t) for t in o.record["tests"]],
            [diagnostic_from_json(d) for d in o.record["diagnostics"]],
            float(o.record.get("seconds") or o.seconds)) for o in outcomes]
        args.junit.write_text(report.junit_document(suites), encoding="utf-8")
    return exit_status


def _show_problems(outcome: CaseOutcome, colour: bool, args) -> None:
    """A case that is not OK: its errors and its test table, under its progress line."""
    from ressort.cli import report

    if outcome.exit_status == ExitStatus.OK:
        return
    for record in outcome.record["diagnostics"]:
        diagnostic = diagnostic_from_json(record)
        if diagnostic.is_error:
            print(render(diagnostic, colour=colour), file=sys.stderr)
    tests = [report.outcome_from_json(t) for t in outcome.record["tests"]]
    if tests and not args.quiet:
        print(report.format_test_report(tests, colour=colour,
                                        digits=getattr(args, "digits", None)))
