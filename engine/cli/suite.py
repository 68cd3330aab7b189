"""``ressort run --jobs N`` and ``--scheduler ADDRESS``: a suite of cases in parallel.

Each case runs in a process of its own, a fresh child forked from a *fork server* that
has imported Ressort and loaded the grammar and the kernels once
(``ressort.cli.forkserver``, ``ressort.cli.preload``): a case starts in milliseconds
instead of a second, and still shares nothing with the other cases (no interpreter
state, no numba or HDF5 handles) — a case that hangs can be stopped alone, one that
crashes takes only itself down. Where no server can start, a case runs in a fresh
``python -P -m ressort`` process. What comes back is the very JSON record ``ressort run
CASE --json`` prints: the suite's reports (the summary, ``--json``, ``--junit``) are
built from it exactly as for a suite run one case after the other, and the exit status
is the worst case's.

Where the processes run: ``--jobs N`` keeps N of them going on this machine (threads
only wait for them); ``--scheduler ADDRESS`` hands the same function, one task per
case, to a Dask distributed cluster (``local`` starts a LocalCluster here), each worker
with a fork server of its own (``ressort.cli.dask_plugin``). The cluster's
workers need Ressort installed and the cases' files at the same paths (a shared file
system), as a batch system would.

A per-case time limit (``--case-timeout SECONDS``) is passed on to each case, which
stops itself at it as at ``--time-limit`` (its results file closed with everything
computed so far) and says so (E-SUITE-TIMEOUT, exit status 124); a case still running
``GRACE_SECONDS`` later is killed, alone, and reported the same way. Each case's own time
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
from typing import Any, Protocol

from ressort.base.diagnostics import (
    DeckError,
    Diagnostic,
    ExitStatus,
    Span,
    render,
    worst_status,
)
from ressort.cli import durations
from ressort.cli.forkserver import CaseProcess, ForkServer, ForkServerError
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
    forked: bool = False  # run in a child of a preloaded fork server (else afresh)


# ----------------------------------------------------------------------------- one case


def run_case(spec: CaseSpec, server: ForkServer | None = None) -> CaseOutcome:
    """Run one case in a child of the preloaded fork server ``server`` (with none, or
    when it cannot take the case: in a fresh ``python -P -m ressort`` process); never
    raises for the case's own failures (they are in the outcome). Runs wherever it is
    called: in a thread of ``--jobs`` or on a Dask worker.

    At ``spec.timeout`` the case stops itself (its results file closed with what was
    computed); one that does not is killed ``GRACE_SECONDS`` later."""
    started = time.monotonic()
    if _RUNNING.stopping is not None:  # the suite is stopping: this case is not started
        return CaseOutcome(spec, int(stop.exit_status(_RUNNING.stopping)),
                           _record_of(spec, "", stop.exit_status(_RUNNING.stopping), 0.0), 0.0)
    process: _CaseHandle | None = None
    if server is not None:
        try:
            process = CaseProcess(server.address, list(spec.argv), spec.cwd or os.getcwd(),
                                  *server.output_files(), ignore=tuple(stop.ignored_at_start()))
        except (OSError, ForkServerError):
            process = None  # the server is gone: a process of the case's own
    if process is None:
        process = FreshCase(spec)
    _RUNNING.add(process)
    try:
        status, killed = _wait_for(process, spec.timeout)
    finally:
        _RUNNING.discard(process)
    stdout, stderr = process.outputs()
    seconds = time.monotonic() - started
    record = _record_of(spec, stdout, status, seconds)
    timed_out = killed or (status == ExitStatus.TIME_LIMIT and any(
        d.get("code") == "E-SUITE-TIMEOUT" for d in record["diagnostics"]))
    if killed:
        status = ExitStatus.TIME_LIMIT
        record["status"] = "time-limit"
        record["diagnostics"].insert(0, Diagnostic(  # first: why the case stopped
            "E-SUITE-TIMEOUT", f"the case ran longer than --case-timeout {spec.timeout:g} s, "
            f"did not stop at it and was killed {GRACE_SECONDS:g} s later",
            hint="raise --case-timeout, or make the case shorter; its results file holds "
            "what was written before").to_json())
    elif status < 0 or status not in _STATUS_OF_EXIT or (
            status in (0, 1) and record.get("commands") is None):
        # killed by a signal, crashed, or never ran Ressort (no run record printed: a
        # worker whose Python lacks Ressort, say)
        record["status"] = "internal-error"
        record["commands"] = record.get("commands") or []
        ended = (f"was killed by signal {-status}" if status < 0
                 else f"ended with status {status}")
        record["diagnostics"].append(Diagnostic(
            "E-SUITE-WORKER", f"the process running the case {ended}",
            hint=(stderr.strip().splitlines() or ["no message"])[-1]).to_json())
        status = ExitStatus.INTERNAL_ERROR
    return CaseOutcome(spec, int(status), record, seconds, timed_out, stderr,
                       isinstance(process, CaseProcess))


class _CaseHandle(Protocol):
    """A running case, forked (``CaseProcess``) or started afresh (``FreshCase``)."""

    ended: threading.Event

    def wait(self, timeout: float | None = None) -> int | None: ...

    def outputs(self) -> tuple[str, str]: ...

    def send_signal(self, number: int) -> None: ...

    def kill(self) -> None: ...


class FreshCase:
    """A case in a fresh ``python -P -m ressort`` process (``-P``: a decoy ``ressort/``
    in the current folder is never imported), with ``CaseProcess``'s interface."""

    def __init__(self, spec: CaseSpec) -> None:
        command = [sys.executable, "-P", "-m", "ressort", *spec.argv]
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                                        text=True, cwd=spec.cwd)
        self.ended = threading.Event()
        self._texts = ("", "")

    def wait(self, timeout: float | None = None) -> int | None:
        """The exit status (minus a signal's), None while running after ``timeout``;
        the outputs are read meanwhile (a full pipe would block the case)."""
        try:
            stdout, stderr = self.process.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None
        self._texts = (stdout or "", stderr or "")
        self.ended.set()
        return self.process.returncode

    def outputs(self) -> tuple[str, str]:
        return self._texts

    def send_signal(self, number: int) -> None:
        with contextlib.suppress(OSError):
            self.process.send_signal(number)

    def kill(self) -> None:
        with contextlib.suppress(OSError):
            self.process.kill()


def _wait_for(process: _CaseHandle, timeout: float | None) -> tuple[int, bool]:
    """Wait for the case to end: (its exit status, whether it had to be killed). The case
    stops itself at its ``--case-timeout`` (in its arguments: a time limit like
    ``--time-limit``, which closes its results file and says E-SUITE-TIMEOUT); one still
    running ``GRACE_SECONDS`` later is killed."""
    status = process.wait(None if timeout is None else timeout + GRACE_SECONDS)
    if status is not None:
        return status, False
    process.kill()
    status = process.wait()
    return int(status if status is not None else -signal.SIGKILL), True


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


def run_locally(specs: Sequence[CaseSpec], jobs: int,
                server: ForkServer | None = None) -> Iterator[CaseOutcome]:
    """The outcomes as the cases finish, ``jobs`` children of the fork server ``server``
    at a time (threads here only wait for them; no server: a fresh process per case). A
    stop of the suite (Ctrl-C, SIGTERM, SIGHUP: ``KeyboardInterrupt`` here) is passed on
    to the running cases at once by ``run_suite`` — each closes its results file and
    ends — and no other starts. The server is the caller's to close, after that stop."""
    _RUNNING.stopping = None
    pool = ThreadPoolExecutor(max_workers=max(1, jobs))
    try:
        futures = [pool.submit(run_case, spec, server) for spec in specs]
        for future in as_completed(futures):
            yield future.result()
    except BaseException:  # the suite stops: run_suite passes the stop on to the cases
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def start_server() -> ForkServer | None:
    """A fork server preloading (it does while the caller reads the cases; ``ready``
    waits for it), or None where none can start (the cases then run afresh)."""
    try:
        return ForkServer().spawn()
    except OSError:
        return None


def ready(server: ForkServer | None) -> ForkServer | None:
    """``server`` once preloaded; None when it failed (its folder removed)."""
    if server is None:
        return None
    try:
        return server.wait_ready()
    except (OSError, ForkServerError):
        return None


class _RunningCases:
    """The case processes running now, so that a stop of the suite reaches them all."""

    def __init__(self) -> None:
        self._processes: set[_CaseHandle] = set()
        self._lock = threading.Lock()
        self.stopping: str | None = None  # the signal passed on, once the suite stops

    def add(self, process: _CaseHandle) -> None:
        with self._lock:
            self._processes.add(process)
            late = self.stopping
        if late is not None:  # started while the suite was stopping
            _send(process, late)

    def discard(self, process: _CaseHandle) -> None:
        with self._lock:
            self._processes.discard(process)

    def stop_all(self, reason: str) -> None:
        """Pass the stop on (the same signal; SIGINT for a time limit), then wait for the
        cases to close their files, killing those still running after the grace period."""
        passed_on = reason if reason in stop.STOP_SIGNALS else "SIGINT"
        if passed_on in stop.ignored_at_start():  # the cases ignore it too (nohup, &)
            passed_on = "SIGTERM"
        with self._lock:
            self.stopping = passed_on
            processes = list(self._processes)
        for process in processes:
            _send(process, self.stopping)
        deadline = time.monotonic() + GRACE_SECONDS
        for process in processes:  # each is waited for by its own thread, which sets ended
            if not process.ended.wait(max(0.0, deadline - time.monotonic())):
                process.kill()


def _send(process: _CaseHandle, reason: str) -> None:
    process.send_signal(stop.STOP_SIGNALS[reason])


_RUNNING = _RunningCases()


def run_on_dask(specs: Sequence[CaseSpec], address: str,
                jobs: int | None) -> Iterator[CaseOutcome]:
    """The outcomes as the cases finish on a Dask cluster (``local``: a LocalCluster on
    this machine running ``jobs`` cases at a time)."""
    _RUNNING.stopping = None
    try:
        from distributed import Client, LocalCluster
        from distributed import as_completed as dask_completed

        from ressort.cli.dask_plugin import PLUGIN_NAME, ForkServerPlugin
    except ImportError:
        raise DeckError(Diagnostic(
            "E-CLI", "--scheduler needs Dask distributed, which is not installed",
            hint="pip install 'ressort[cluster]'")) from None
    cluster = None
    if address == "local":
        # each case runs in a child of the worker's fork server: threads suffice here
        cluster = LocalCluster(n_workers=1, threads_per_worker=max(1, jobs or 2),
                               processes=False, dashboard_address=None)
        client = Client(cluster)
    else:
        client = Client(address)
    try:
        client.register_plugin(ForkServerPlugin(), name=PLUGIN_NAME)
        futures = [client.submit(run_case_on_worker, spec, pure=False,
                                 key=f"ressort-case-{spec.index}-{time.time_ns()}")
                   for spec in specs]
        for future in dask_completed(futures):
            yield future.result()
    except KeyboardInterrupt as interrupted:  # raised here, where the suite waits: the
        # cases stop (their files closed) before the cluster closes and its workers'
        # fork servers kill what is left
        _RUNNING.stop_all(getattr(interrupted, "reason", None) or "SIGINT")
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_case_on_worker(spec: CaseSpec) -> CaseOutcome:
    """A Dask task: one case, in a child of this worker's fork server (the worker
    plugin's, ``ressort.cli.dask_plugin``; none: a fresh process)."""
    from distributed import get_worker

    from ressort.cli.dask_plugin import PLUGIN_NAME

    plugin = get_worker().plugins.get(PLUGIN_NAME)
    return run_case(spec, getattr(plugin, "server", None))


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


def run_suite(args, colour: bool, emit: Callable[[str], None] = print,
              server: ForkServer | None = None) -> int:
    """Run ``args.decks`` in parallel; print a line per finished case (with its errors
    and test table when it is not OK), then the reports of a sequential suite.
    ``server``: a fork server already spawned (``start_server``), closed here; none: one
    is started here (``--jobs``)."""
    from ressort.cli import report

    started = time.monotonic()
    if server is None and not args.scheduler:
        server = start_server()  # it preloads while the cases are read
    try:
        if args.case_timeout is not None and not args.case_timeout > 0:
            raise DeckError(Diagnostic("E-CLI", f"--case-timeout must be positive, got "
                                       f"{args.case_timeout}"))
        specs = case_specs(args.decks, child_options(args), args.out, args.case_timeout)
        # the longest first, as the cases' last runs took (the reports keep the order given)
        started_in_order = durations.longest_first(specs, lambda spec: spec.case,
                                                   durations.recorded())
        if args.scheduler:
            outcomes_iter = run_on_dask(started_in_order, args.scheduler, args.jobs)
        else:
            outcomes_iter = run_locally(started_in_order, args.jobs or os.cpu_count() or 1,
                                        ready(server))
        outcomes: list[CaseOutcome] = []
        try:
            for outcome in outcomes_iter:
                outcomes.append(outcome)
                if not args.json:
                    emit(progress_line(outcome, len(outcomes), len(specs)))
                    _show_problems(outcome, colour, args)
        except KeyboardInterrupt as interrupted:  # as a serial suite: 130, 143 or 129
            reason = getattr(interrupted, "reason", None)
            # the running cases first (a case starting meanwhile is not run), then the
            # cases not started are dropped
            _RUNNING.stop_all(reason or "SIGINT")
            outcomes_iter.close()
            print(stop.describe(reason), file=sys.stderr)
            return stop.exit_status(reason)
    finally:  # after the stop: the server would kill the cases still closing their files
        if server is not None:
            server.close()
    outcomes.sort(key=lambda o: o.spec.index)
    durations.record((o.spec.case, o.seconds) for o in outcomes)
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
