"""``ressort run --jobs N`` and ``--scheduler ADDRESS``: a suite of cases in parallel.

Each case runs in a process of its own, a child forked from a *fork server* that has
imported Ressort and loaded the grammar and the kernels once (``ressort.cli.forkserver``):
a case starts in milliseconds instead of a second, and still shares nothing with the
other cases (no interpreter state, no numba or HDF5 handles) — a case that hangs can be
stopped alone, one that crashes takes only itself down. What comes back is the very
JSON record ``ressort run CASE --json`` prints: the suite's reports (the table, ``--json``,
``--junit``) are built from it exactly as for a suite run one case after the other, and
the exit status is the worst case's.

Where the processes run: ``--jobs N`` keeps N of them going on this machine (threads
only wait for them); ``--scheduler ADDRESS`` hands the same function, one task per
case, to a Dask distributed cluster (``local`` starts a LocalCluster here), each worker
with a fork server of its own (``ressort.cli.dask_plugin``). The cluster's workers need
Ressort installed and the cases' files at the same paths (a shared file system), as a
batch system would.

A per-case time limit (``--case-timeout SECONDS``) is passed on to each case, which stops
itself at it as at ``--time-limit`` (its results file closed with everything computed so
far) and says so (E-SUITE-TIMEOUT, exit status 124); a case that has not ended
``GRACE_SECONDS`` later is killed. Each case's own time limit (the .export's
``P time_limit``, ``--time-limit``) applies inside its process too. Two cases whose
results files would be the same (same deck name in one ``--out`` folder, or the same
deck twice) get distinct folders.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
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
from ressort.cli.forkserver import CaseProcess, ForkServer, ForkServerError
from ressort.host import stop

GRACE_SECONDS = 5.0  # after a case's --case-timeout, before a case still running is killed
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


def run_case(spec: CaseSpec, server: ForkServer | None = None) -> CaseOutcome:
    """Run one case in a child of the fork server (with none: in a fresh ``python -P -m
    ressort`` process); never raises for the case's own failures (they are in the
    outcome). Runs wherever it is called: in a thread of ``--jobs`` or on a Dask worker.

    The case stops itself at its ``--case-timeout`` (passed on in its arguments, a time
    limit like ``--time-limit``, with its results file closed); one that has not ended
    ``GRACE_SECONDS`` later is killed."""
    started = time.monotonic()
    backstop = None if spec.timeout is None else spec.timeout + GRACE_SECONDS
    if server is not None:
        status, stdout, stderr, killed = _run_forked(spec, server, backstop)
    else:
        status, stdout, stderr, killed = _run_fresh(spec, backstop)
    seconds = time.monotonic() - started
    record = _record_of(spec, stdout, status, seconds)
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
        ended = f"was killed by signal {-status}" if status < 0 else f"ended with status {status}"
        record["diagnostics"].append(Diagnostic(
            "E-SUITE-WORKER", f"the process running the case {ended}",
            hint=(stderr.strip().splitlines() or ["no message"])[-1]).to_json())
        status = ExitStatus.INTERNAL_ERROR
    return CaseOutcome(spec, int(status), record, seconds, killed, stderr)


def _run_forked(spec: CaseSpec, server: ForkServer,
                backstop: float | None) -> tuple[int, str, str, bool]:
    """The case in a child of ``server``: (exit status, stdout, stderr, killed)."""
    out, err = server.output_files()
    try:
        process = CaseProcess(server.address, list(spec.argv), spec.cwd or os.getcwd(),
                              out, err)
    except (OSError, ForkServerError) as error:
        return -1, "", f"the fork server did not run the case: {error}", False
    server.running.add(process)
    try:
        status = process.wait(backstop)
        killed = status is None
        if killed:
            process.signal(signal.SIGKILL)
            status = process.wait()
    finally:
        server.running.discard(process)
    texts = []
    for path in (out, err):
        try:
            texts.append(path.read_text(encoding="utf-8", errors="replace"))
            path.unlink()
        except OSError:
            texts.append("")
    return int(status if status is not None else -signal.SIGKILL), texts[0], texts[1], killed


def _run_fresh(spec: CaseSpec, backstop: float | None) -> tuple[int, str, str, bool]:
    """The case in a fresh process (no fork server): (exit status, stdout, stderr, killed).
    ``-P``: the current folder (a decoy ``ressort/`` there) stays off ``sys.path``."""
    command = [sys.executable, "-P", "-m", "ressort", *spec.argv]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               stdin=subprocess.DEVNULL, text=True, cwd=spec.cwd)
    killed = False
    try:
        stdout, stderr = process.communicate(timeout=backstop)
    except subprocess.TimeoutExpired:
        killed = True
        process.kill()
        stdout, stderr = process.communicate()
    return process.returncode, stdout, stderr, killed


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
                spawned: ForkServer | None = None) -> Iterator[CaseOutcome]:
    """The outcomes as the cases finish, ``jobs`` children of one fork server at a time
    (threads here only wait for them); ``spawned``: a server already starting. Where no
    server can start, a fresh process per case."""
    try:
        server: ForkServer | None = (spawned or ForkServer().spawn()).wait_ready()
    except (OSError, ForkServerError):
        server = None
    try:
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            futures = [pool.submit(run_case, spec, server) for spec in specs]
            try:
                for future in as_completed(futures):
                    yield future.result()
            except BaseException:  # Ctrl-C, SIGTERM: the running cases stop as this does
                for future in futures:
                    future.cancel()
                if server is not None:
                    _stop_running(server)
                raise
    finally:
        if server is not None:
            server.close()


def _stop_running(server: ForkServer) -> None:
    """Ask every running case to stop (as Ctrl-C does: results files closed), and give
    them ``GRACE_SECONDS`` before the server kills what is left."""
    for process in list(server.running):
        process.signal(signal.SIGINT)
    deadline = time.monotonic() + GRACE_SECONDS
    while server.running and time.monotonic() < deadline:
        time.sleep(0.05)


def run_on_dask(specs: Sequence[CaseSpec], address: str,
                jobs: int | None) -> Iterator[CaseOutcome]:
    """The outcomes as the cases finish on a Dask cluster (``local``: a LocalCluster on
    this machine running ``jobs`` cases at a time). Each worker gets a fork server of its
    own (``ressort.cli.dask_plugin``), preloaded once, that forks a child per case."""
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
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_case_on_worker(spec: CaseSpec) -> CaseOutcome:
    """A Dask task: one case, in a child of this worker's fork server (the worker
    plugin's; none: a fresh process)."""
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
    spawned = None
    if not args.scheduler:  # the server preloads while the cases are read
        try:
            spawned = ForkServer().spawn()
        except OSError:
            spawned = None
    try:
        specs = case_specs(args.decks, child_options(args), args.out, args.case_timeout)
    except BaseException:
        if spawned is not None:
            spawned.close()
        raise
    if args.scheduler:
        outcomes_iter = run_on_dask(specs, args.scheduler, args.jobs)
    else:
        outcomes_iter = run_locally(specs, args.jobs or os.cpu_count() or 1, spawned)
    outcomes: list[CaseOutcome] = []
    try:
        for outcome in outcomes_iter:
            outcomes.append(outcome)
            if not args.json:
                emit(progress_line(outcome, len(outcomes), len(specs)))
                _show_problems(outcome, colour, args)
    except KeyboardInterrupt as interrupt:
        reason = getattr(interrupt, "reason", None)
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
