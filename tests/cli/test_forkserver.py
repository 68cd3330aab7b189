"""The fork server of parallel suites (``ressort.cli.forkserver``): each case in a fresh
child of one preloaded process, isolated from the others and from the server.

The server here runs a probe (tests/support/forkserver_probe.py) in its children, so
that a child can change the state it inherited, crash or hang on purpose.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from ressort.cli import suite
from ressort.cli.forkserver import CaseProcess, ForkServer

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def server(monkeypatch):
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    with ForkServer("tests.support.forkserver_probe") as running:
        yield running


def _case(server: ForkServer, *argv: str) -> CaseProcess:
    return CaseProcess(server.address, list(argv), str(ROOT), *server.output_files())


def _run(server: ForkServer, *argv: str) -> tuple[int | None, str, str]:
    process = _case(server, *argv)
    status = process.wait(30)
    return (status, *process.outputs())


def test_a_child_that_changes_the_server_s_state_changes_nothing_the_next_one_sees(server):
    assert _run(server, "set", "first") == (0, "pristine\n", "")
    assert _run(server, "set", "second") == (0, "pristine\n", "")  # not "first"


def test_a_crashed_child_takes_only_itself_down(server):
    status, _, _ = _run(server, "crash")
    assert status == -signal.SIGABRT
    assert _run(server, "status", "7")[0] == 7  # the server forks the next case as before
    assert server.process is not None and server.process.poll() is None


def test_a_killed_child_reports_the_signal_and_the_server_goes_on(server):
    hanging = _case(server, "hang")
    assert hanging.wait(0.3) is None  # still running
    hanging.kill()
    assert hanging.wait(30) == -signal.SIGKILL and hanging.ended.is_set()
    assert _run(server, "set", "x") == (0, "pristine\n", "")


def test_a_case_that_does_not_stop_at_its_timeout_is_killed_alone(server, monkeypatch):
    monkeypatch.setattr(suite, "GRACE_SECONDS", 0.2)
    hanging = _case(server, "hang")
    started = time.monotonic()
    status, killed = suite._wait_for(hanging, timeout=0.3)
    assert (status, killed) == (-signal.SIGKILL, True)
    assert 0.5 <= time.monotonic() - started < 20
    assert _run(server, "status", "0")[0] == 0


def test_stop_signals_to_the_server_leave_it_serving(server):
    """Ctrl-C or a batch system's SIGTERM reach the whole process group: the server
    ignores them (the suite stops its cases itself), its children do not."""
    assert server.process is not None
    for number in (signal.SIGINT, signal.SIGTERM):
        os.kill(server.process.pid, number)
    time.sleep(0.2)
    assert server.process.poll() is None
    assert _run(server, "status", "0")[0] == 0


def test_closing_the_server_kills_the_cases_it_still_runs(monkeypatch):
    monkeypatch.setenv("PYTHONPATH", str(ROOT))
    server = ForkServer("tests.support.forkserver_probe").start()
    hanging = _case(server, "hang")
    assert hanging.wait(0.3) is None
    server.close()  # its input closes: it kills its children, then ends
    assert hanging.wait(30) == -signal.SIGKILL
    with pytest.raises(ProcessLookupError):
        os.kill(hanging.pid, 0)
    assert not server.folder.exists()


PRELOADED_ENOUGH = """
import contextlib, io, json, os, sys, tempfile
from pathlib import Path
from ressort.cli import preload
scratch = Path(tempfile.mkdtemp())
preload.preload(scratch)
from ressort.cli.main import main
before = set(sys.modules)
read, write = os.pipe()
if os.fork() == 0:
    with contextlib.redirect_stdout(io.StringIO()):
        main(["run", sys.argv[1], "--json", "--out", str(scratch / "out")])
    os.write(write, json.dumps(sorted(set(sys.modules) - before)).encode())
    os._exit(0)
os.close(write)
print(os.read(read, 1 << 20).decode())
"""


def test_a_forked_case_imports_nothing_the_server_has_not(tmp_path):
    """Every module a case needs is in the server (a module imported by the child would
    be loaded again for every case): here the sub-structuring modules, which the
    command family imports only when a deck needs them."""
    deck = Path(__file__).resolve().parents[2] / "decks" / "substructured_chain.export"
    done = subprocess.run([sys.executable, "-c", PRELOADED_ENOUGH, str(deck)],
                          capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert [name for name in json.loads(done.stdout) if name.startswith("ressort")] == []
