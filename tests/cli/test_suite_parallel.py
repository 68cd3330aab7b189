"""``ressort run --jobs N`` / ``--scheduler``: a suite in parallel processes."""

from __future__ import annotations

import contextlib
import importlib.util
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import pytest

from ressort.cli import suite
from ressort.cli.main import main

LINE = """\
DEBUT()
LINE = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))
TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA={x}, VALE_CALC={calc}))
FIN()
"""
LOOP = "DEBUT()\nfor i in range(10**9):\n    a = i\nFIN()\n"


def _deck(folder: Path, name: str, text: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.comm"
    path.write_text(text)
    return path


def test_jobs_runs_a_suite_with_the_reports_of_a_sequential_one(tmp_path, capsys):
    ok = _deck(tmp_path, "ok", LINE.format(x=5., calc=11.))
    nook = _deck(tmp_path, "nook", LINE.format(x=5., calc=12.))
    broken = _deck(tmp_path, "broken", LINE.format(x=5., calc=11.).replace("LINE =", "LINE ="
                                                                             " 1 +"))
    junit = tmp_path / "suite.xml"
    status = main(["run", str(ok), str(nook), str(broken), "--jobs", "2", "--junit", str(junit)])
    assert status == 2  # the worst: an error of the user's input
    out, err = capsys.readouterr()
    progress = [line for line in out.splitlines() if line.startswith("[")]
    assert len(progress) == 3 and {line[:5] for line in progress} == {"[1/3]", "[2/3]", "[3/3]"}
    assert any("NOOK" in line and "0/1 OK" in line and "nook.comm" in line for line in progress)
    assert "12" in out and "11" in out  # the NOOK case's test table, under its line
    summary = out.split("suite:")[1].splitlines()[2:]  # after the totals and the header
    assert [line.split()[0] for line in summary] == ["OK", "NOOK", "ERROR"]  # suite order
    assert "broken.comm:2" in err  # the error, located, as a single run shows it
    document = ET.parse(junit).getroot()
    assert [s.get("name") for s in document] == ["ok", "nook", "broken"]
    assert document.get("failures") == "1" and document.get("errors") == "1"
    for name in ("ok", "nook"):  # results next to each deck, as without --jobs
        assert (tmp_path / f"{name}.h5").exists()


def test_same_named_cases_never_share_a_results_file(tmp_path, capsys):
    first = _deck(tmp_path / "one", "case", LINE.format(x=1., calc=3.))
    second = _deck(tmp_path / "two", "case", LINE.format(x=10., calc=21.))
    out = tmp_path / "results"
    assert main(["run", str(first), str(second), str(first), "--jobs", "3", "--out", str(out),
                 "--json"]) == 0
    record = json.loads(capsys.readouterr().out)  # --json: the record of a suite
    assert record["format"] == "ressort-suite"
    runs = record["runs"]
    assert [r["tests"][0]["value"] for r in runs] == [3.0, 21.0, 3.0]
    files = [Path(r["results_file"]) for r in runs]
    assert len(set(files)) == 3 and all(f.exists() for f in files)
    assert files[0] == out / "case.h5"


def test_a_case_over_its_time_limit_is_stopped_and_reported(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(suite, "GRACE_SECONDS", 1.0)
    slow = _deck(tmp_path, "slow", LOOP)
    junit = tmp_path / "suite.xml"
    status = main(["run", str(slow), "--jobs", "1", "--case-timeout", "3",
                   "--junit", str(junit)])
    out, err = capsys.readouterr()
    assert status == 124  # as for the time limit of a run
    assert "TIME-LIMIT" in out and "E-SUITE-TIMEOUT" in err and "3 s" in err
    assert "E-INTERRUPTED" not in err and "interrupted by the user" not in err
    errors = ET.parse(junit).getroot().findall(".//error")
    assert [e.get("type") for e in errors] == ["E-SUITE-TIMEOUT"]  # the first reason given


def test_case_timeout_without_jobs_stops_the_case_and_says_so(tmp_path, capsys):
    """Serially too, --case-timeout is applied (never ignored): the slow case stops at
    it, as a time limit and not as an interruption, and the suite goes on."""
    slow = _deck(tmp_path, "slow", LOOP)
    ok = _deck(tmp_path, "ok", LINE.format(x=5., calc=11.))
    status = main(["run", str(slow), str(ok), "--case-timeout", "2"])
    out, err = capsys.readouterr()
    assert status == 124
    assert "E-SUITE-TIMEOUT" in err and "--case-timeout 2 s" in err
    assert "E-INTERRUPTED" not in err and "interrupted by the user" not in err
    rows = out.split("suite:")[1].splitlines()[2:]
    assert [row.split()[0] for row in rows] == ["TIME-LIMIT", "OK"]
    with h5py.File(tmp_path / "slow.h5", "r") as results:
        assert results.attrs["status"] == "time-limit"


def test_bad_suite_options_are_refused(tmp_path, capsys):
    deck = _deck(tmp_path, "a", LINE.format(x=1., calc=3.))
    with pytest.raises(SystemExit):
        main(["run", str(deck), "--jobs", "0"])
    assert main(["run", str(deck), "--jobs", "2", "--case-timeout", "-1"]) == 2
    assert "E-CLI" in capsys.readouterr().err


def test_a_refused_suite_leaves_no_fork_server_behind(tmp_path, monkeypatch, capsys):
    """The server is started before the suite is checked (it preloads meanwhile): a
    suite refused then closes it, its folder removed."""
    scratch = tmp_path / "scratch"
    scratch.mkdir()
    monkeypatch.setenv("TMPDIR", str(scratch))
    monkeypatch.setattr(tempfile, "tempdir", None)  # TMPDIR read again
    deck = _deck(tmp_path, "a", LINE.format(x=1., calc=3.))
    assert main(["run", str(deck), str(deck), "--jobs", "2", "--junit", str(deck)]) == 2
    assert "E-" in capsys.readouterr().err
    assert not list(scratch.iterdir())


@pytest.mark.skipif(importlib.util.find_spec("distributed") is None,
                    reason="the optional extra ressort[cluster] (dask.distributed) is not "
                           "installed")
def test_a_suite_on_a_dask_local_cluster(tmp_path, capsys):
    decks = [_deck(tmp_path, f"x{i}", LINE.format(x=float(i), calc=1. + 2. * i))
             for i in range(2)]
    broken = _deck(tmp_path, "nook", LINE.format(x=2., calc=0.))
    junit = tmp_path / "suite.xml"
    status = main(["run", *map(str, decks), str(broken), "--scheduler", "local", "--jobs", "2",
                   "--junit", str(junit)])
    out, _ = capsys.readouterr()
    assert status == 1
    assert len([line for line in out.splitlines() if line.startswith("[")]) == 3
    assert [line.split()[0] for line in out.split("suite:")[1].splitlines()[2:]] == [
        "OK", "OK", "NOOK"]
    assert ET.parse(junit).getroot().get("failures") == "1"


@pytest.mark.skipif(importlib.util.find_spec("distributed") is None,
                    reason="the optional extra ressort[cluster] (dask.distributed) is not "
                           "installed")
def test_dask_workers_run_each_case_in_a_child_of_their_preloaded_server(tmp_path):
    decks = [_deck(tmp_path, f"x{i}", LINE.format(x=float(i), calc=1. + 2. * i))
             for i in range(3)]
    outcomes = list(suite.run_on_dask(suite.case_specs(decks, [], None, None), "local", 2))
    assert all(o.forked and o.exit_status == 0 for o in outcomes)
    assert sorted(o.record["tests"][0]["value"] for o in outcomes) == [1.0, 3.0, 5.0]


def test_a_worker_that_cannot_run_ressort_is_an_internal_error(tmp_path, monkeypatch):
    """A Python without Ressort (a badly set up cluster worker) prints no run record:
    the case is not a NOOK but a failure of the worker, status 3."""
    deck = _deck(tmp_path, "a", LINE.format(x=1., calc=3.))
    python = tmp_path / "python"
    python.write_text("#!/bin/sh\necho 'No module named engine' >&2\nexit 1\n")
    python.chmod(0o755)
    monkeypatch.setattr(suite.sys, "executable", str(python))
    [spec] = suite.case_specs([deck], [], None, None)
    outcome = suite.run_case(spec)
    assert outcome.exit_status == 3 and outcome.record["status"] == "internal-error"
    [diagnostic] = outcome.record["diagnostics"]
    assert diagnostic["code"] == "E-SUITE-WORKER" and "No module named engine" in (
        diagnostic["hint"])


_DASK = pytest.mark.skipif(importlib.util.find_spec("distributed") is None,
                           reason="the optional extra ressort[cluster] (dask.distributed) "
                                  "is not installed")


def _default_stop_signals() -> None:
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, signal.SIG_DFL)


@pytest.mark.parametrize(("number", "status", "said", "where"), [
    (signal.SIGTERM, 143, "stopped by SIGTERM", ["--jobs", "2"]),
    (signal.SIGINT, 130, "interrupted by the user", ["--jobs", "2"]),
    pytest.param(signal.SIGTERM, 143, "stopped by SIGTERM", ["--scheduler", "local"],
                 marks=_DASK)])
def test_a_stop_signal_to_the_parent_stops_every_case_at_once(tmp_path, number, status, said,
                                                               where):
    """As a serial suite: the cases (children of a fork server, here or on a Dask
    worker) close their files as interrupted and the suite ends with 143 (SIGTERM) or
    130 (Ctrl-C) — it does not wait for them to finish."""
    decks = [_deck(tmp_path, name, LOOP) for name in ("first", "second")]
    # a SIGINT ignored by the test's own process would be inherited, and honoured (as a
    # background job's is): the suite gets the default disposition a terminal gives it
    parent = subprocess.Popen([sys.executable, "-m", "ressort", "run", *map(str, decks),
                               *where], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              preexec_fn=_default_stop_signals)
    files = [tmp_path / f"{name}.h5" for name in ("first", "second")]
    _wait_until(lambda: all(f.exists() and f.stat().st_size for f in files))
    time.sleep(0.5)  # both cases are in their loops once their files are written
    parent.send_signal(number)
    _, err = parent.communicate(timeout=30)  # the loops alone would run for minutes
    assert parent.returncode == status, err.decode()
    assert said in err.decode()
    for file in files:
        with h5py.File(file, "r") as results:
            assert results.attrs["status"] == "interrupted"
    assert not _children(parent.pid)  # no case, no server left behind


def _ignore_hangup() -> None:
    """As ``nohup`` starts a command: SIGHUP ignored (the rest as a terminal gives it)."""
    _default_stop_signals()
    signal.signal(signal.SIGHUP, signal.SIG_IGN)


@pytest.mark.parametrize("where", [[], ["--jobs", "2"]])
def test_a_signal_ignored_at_start_stays_ignored_by_the_run_and_its_cases(tmp_path, where):
    """Under ``nohup`` the hang-up of the terminal (SIGHUP to the whole process group)
    stops neither the run nor, in parallel, its cases; SIGTERM still stops them all."""
    decks = [_deck(tmp_path, name, LOOP) for name in ("first", "second")]
    parent = subprocess.Popen([sys.executable, "-m", "ressort", "run", *map(str, decks),
                               *where], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              preexec_fn=_ignore_hangup, start_new_session=True)
    files = [tmp_path / f"{name}.h5" for name in ("first", "second")[:1 + bool(where)]]
    _wait_until(lambda: all(f.exists() and f.stat().st_size for f in files))
    time.sleep(0.5)
    os.killpg(parent.pid, signal.SIGHUP)  # the run, the server and every case
    time.sleep(1.0)
    assert parent.poll() is None  # still running, and so are the cases in parallel
    if where:
        [server] = _children(parent.pid)
        running = [pid for pid in _children(server)
                   if any(str(f) in _open_files(pid) for f in files)]
        assert len(running) == 2
    parent.send_signal(signal.SIGTERM)
    _, err = parent.communicate(timeout=30)
    assert parent.returncode == 143, err.decode()
    for file in files:
        with h5py.File(file, "r") as results:
            assert results.attrs["status"] == "interrupted"
    assert not _children(parent.pid)


def test_a_killed_case_takes_only_itself_down(tmp_path):
    """A case's process killed from outside (the OOM killer, a user): that case is an
    internal error of its worker, the others run to their end, and the suite says 3."""
    loop = _deck(tmp_path, "loop", LOOP)
    oks = [_deck(tmp_path, f"ok{i}", LINE.format(x=float(i), calc=1. + 2. * i))
           for i in range(3)]
    parent = subprocess.Popen([sys.executable, "-m", "ressort", "run", str(loop),
                               *map(str, oks), "--jobs", "2"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    results = tmp_path / "loop.h5"
    _wait_until(lambda: results.exists() and results.stat().st_size)
    [server] = _children(parent.pid)
    [case] = [pid for pid in _children(server)
              if str(results) in _open_files(pid)]  # the case that writes loop.h5
    os.kill(case, signal.SIGKILL)
    out, err = parent.communicate(timeout=60)
    assert parent.returncode == 3, err
    rows = out.split("suite:")[1].splitlines()[2:]
    assert [row.split()[0] for row in rows] == ["INTERNAL-ERROR", "OK", "OK", "OK"]
    assert "E-SUITE-WORKER" in err and "killed by signal 9" in err


def test_cases_run_in_children_of_the_preloaded_server(tmp_path):
    decks = [_deck(tmp_path, f"x{i}", LINE.format(x=float(i), calc=1. + 2. * i))
             for i in range(3)]
    specs = suite.case_specs(decks, [], None, None)
    server = suite.ready(suite.start_server())
    assert server is not None
    try:
        outcomes = list(suite.run_locally(specs, 2, server))
    finally:
        server.close()
    assert all(o.forked and o.exit_status == 0 for o in outcomes)
    assert sorted(o.record["tests"][0]["value"] for o in outcomes) == [1.0, 3.0, 5.0]


def _wait_until(condition, seconds: float = 90) -> None:
    deadline = time.monotonic() + seconds
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.1)


def _children(pid: int) -> list[int]:
    """The live processes whose parent is ``pid`` (Linux's /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            fields = stat.rsplit(")", 1)[1].split()
            if int(fields[1]) == pid and fields[0] != "Z":
                found.append(int(entry.name))
    return found


def _open_files(pid: int) -> str:
    """The paths of the files process ``pid`` holds open."""
    names = []
    with contextlib.suppress(OSError):
        for fd in Path(f"/proc/{pid}/fd").iterdir():
            with contextlib.suppress(OSError):
                names.append(os.readlink(fd))
    return "\n".join(names)
