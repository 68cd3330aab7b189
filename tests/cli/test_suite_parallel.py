"""``ressort run --jobs N`` / ``--scheduler``: a suite in parallel processes."""

from __future__ import annotations

import importlib.util
import json
import signal
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from ressort.cli import suite
from ressort.cli.forkserver import CaseProcess, ForkServer, ForkServerError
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


def test_bad_suite_options_are_refused(tmp_path, capsys):
    deck = _deck(tmp_path, "a", LINE.format(x=1., calc=3.))
    with pytest.raises(SystemExit):
        main(["run", str(deck), "--jobs", "0"])
    assert main(["run", str(deck), "--jobs", "2", "--case-timeout", "-1"]) == 2
    assert "E-CLI" in capsys.readouterr().err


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


def test_a_worker_that_cannot_run_ressort_is_an_internal_error(tmp_path, monkeypatch):
    """A Python without Ressort (a badly set up cluster worker) prints no run record:
    the case is not a NOOK but a failure of the worker, status 3."""
    deck = _deck(tmp_path, "a", LINE.format(x=1., calc=3.))
    python = tmp_path / "python"
    python.write_text("#!/bin/sh\necho 'No module named engine' >&2\nexit 1\n")
    python.chmod(0o755)
    monkeypatch.setattr(suite.sys, "executable", str(python))
    [spec] = suite.case_specs([deck], [], None, None)
    outcome = suite.run_case(spec)  # no fork server: a fresh process of that Python
    assert outcome.exit_status == 3 and outcome.record["status"] == "internal-error"
    [diagnostic] = outcome.record["diagnostics"]
    assert diagnostic["code"] == "E-SUITE-WORKER" and "No module named engine" in (
        diagnostic["hint"])


def test_a_worker_whose_fork_server_cannot_start_reports_why(tmp_path, monkeypatch):
    """The same Python without Ressort cannot even start the fork server: the suite
    falls back to a process per case, which says why it cannot run."""
    deck = _deck(tmp_path, "a", LINE.format(x=1., calc=3.))
    python = tmp_path / "python"
    python.write_text("#!/bin/sh\necho 'No module named ressort' >&2\nexit 1\n")
    python.chmod(0o755)
    monkeypatch.setattr(sys, "executable", str(python))
    with pytest.raises(ForkServerError, match="No module named ressort"):
        ForkServer().start()
    [outcome] = list(suite.run_locally(suite.case_specs([deck], [], None, None), 1))
    assert outcome.exit_status == 3
    assert "No module named ressort" in outcome.record["diagnostics"][-1]["hint"]


def test_cases_are_children_of_one_preloaded_server_and_die_alone(tmp_path):
    """Each case is a fresh child of the server (its own pid, never the server's); a
    case killed outright takes only itself down: the next case of the same server runs."""
    slow = _deck(tmp_path, "slow", LOOP)
    ok = _deck(tmp_path, "ok", LINE.format(x=10., calc=21.))
    with ForkServer() as server:
        assert server.process is not None
        [spec_slow, spec_ok] = suite.case_specs([slow, ok], [], tmp_path / "out", None)
        out, err = server.output_files()
        running = CaseProcess(server.address, list(spec_slow.argv), str(tmp_path), out, err)
        assert running.pid != server.process.pid
        time.sleep(0.5)
        running.signal(signal.SIGKILL)
        assert running.wait(30) == -signal.SIGKILL
        first = suite.run_case(spec_ok, server)
        second = suite.run_case(spec_ok, server)
        assert server.process.poll() is None  # the server outlived the killed case
    for outcome in (first, second):
        assert outcome.exit_status == 0 and outcome.record["tests"][0]["value"] == 21.0


def test_a_killed_case_is_reported_and_the_suite_goes_on(tmp_path, monkeypatch, capsys):
    """A case whose process dies (killed here by the test, as the OOM killer would) is an
    internal error of its own; the other cases of the suite are reported as usual."""
    slow = _deck(tmp_path, "slow", LOOP)
    ok = _deck(tmp_path, "ok", LINE.format(x=10., calc=21.))
    real_wait = CaseProcess.wait

    def wait_then_kill_slow(self, timeout=None):
        if "slow.comm" in " ".join(self.argv):
            time.sleep(0.3)
            self.signal(signal.SIGKILL)
        return real_wait(self, timeout)

    monkeypatch.setattr(CaseProcess, "wait", wait_then_kill_slow)
    status = main(["run", str(slow), str(ok), "--jobs", "2", "--json"])
    record = json.loads(capsys.readouterr().out)
    assert status == 3 and record["exit_status"] == 3
    assert [r["status"] for r in record["runs"]] == ["internal-error", "ok"]
    assert "killed by signal 9" in record["runs"][0]["diagnostics"][-1]["message"]
    assert record["totals"]["by_status"] == {"internal-error": 1, "ok": 1}


def test_case_timeout_without_jobs_stops_the_case_and_says_so(tmp_path, capsys):
    """--case-timeout is never ignored: run one after the other, each case gets it as its
    time limit, and the case stopped by it says which limit that was."""
    slow = _deck(tmp_path, "slow", LOOP)
    ok = _deck(tmp_path, "ok", LINE.format(x=10., calc=21.))
    status = main(["run", str(slow), str(ok), "--case-timeout", "2", "--json"])
    record = json.loads(capsys.readouterr().out)
    assert status == 124 and record["exit_status"] == 124
    stopped, done = record["runs"]
    assert stopped["status"] == "time-limit" and done["status"] == "ok"
    codes = [d["code"] for d in stopped["diagnostics"] if d["severity"] == "error"]
    assert codes == ["E-SUITE-TIMEOUT"]
    assert "--case-timeout 2 s" in stopped["diagnostics"][-1]["message"]


def test_a_time_limit_smaller_than_the_case_timeout_is_the_one_reported(tmp_path, capsys):
    slow = _deck(tmp_path, "slow", LOOP)
    assert main(["run", str(slow), "--case-timeout", "60", "--time-limit", "1",
                 "--json"]) == 124
    record = json.loads(capsys.readouterr().out)
    assert [d["code"] for d in record["diagnostics"] if d["severity"] == "error"] == [
        "E-TIME-LIMIT"]
