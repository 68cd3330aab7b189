"""A fork server for the cases of a suite: start-up paid once, cases still isolated.

Starting Ressort costs about a second of CPU (numpy, scipy, h5py, the catalog, the
grammar, the compiled kernels) — more than most cases take to run. A suite in parallel
(``--jobs``, ``--scheduler``) therefore starts one *server* process per machine (per
Dask worker) that imports and loads all of that once (``preload``), then forks one
child per case: the child starts with everything loaded, runs the case as ``ressort
run CASE --json`` would (the very same ``main``), writes its record to a file and exits.
A child is a copy of a server that never ran a deck, so no deck can change anything a
later deck sees, and a case that crashes or is killed takes only its own process down.
The next child is forked ahead (the *spare*) and prepares what every case does the same
way while the current one runs, so that a case starts at once.

The protocol, on a Unix socket, one connection per case (lines of JSON):
``{"argv": [...], "cwd": ..., "stdout": FILE, "stderr": FILE, "ignore": [SIGNAL...]}`` →
``{"pid": N}`` when the
child is forked → ``{"status": S}`` when it ended (its exit status, or minus the signal
that killed it). The client may signal the child by its pid (it runs on the same host);
a client that disconnects early has its child killed. The server ends when its standard
input closes (its parent went away).

What the server preloads, and the entry a child runs, are ``ressort.cli.preload``'s
(this module knows nothing of a run). The server is started as ``python -P -c ...``:
``-P`` keeps the current folder off ``sys.path``, so that an ``engine/`` or ``ressort/``
folder where the suite runs is never imported in its place; a child moves to the
suite's folder only to run its case.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import selectors
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

READY = "ressort-forkserver ready"
#: what a terminal or a batch system sends a whole process group to stop it: the server
#: ignores them (its parent stops the cases, then closes the server's input), its
#: children get a fresh process's handling back
_STOP_SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP")
                      if hasattr(signal, name))
_STOP_SIGNAL_NAMES = frozenset(number.name for number in _STOP_SIGNALS)


# ----------------------------------------------------------------------------- server


def serve(address: str, entry: Callable[[list[str]], int],
          prepare: Callable[[], None] | None = None) -> None:
    """The server's loop, once preloaded (``ressort.cli.preload.serve``): a child per
    request runs ``entry(argv)`` (``ressort.cli.main.main``) and exits with its status.

    One child is forked ahead, a *spare*, that runs ``prepare()`` (work every case does
    the same way: copying the server's pages that it writes to) and waits for its case:
    a case then starts without waiting for the fork or for that work, which are done
    while the previous case runs. The spare runs nothing of a user's before its case."""
    for number in _STOP_SIGNALS:  # the suite stops its cases itself, then closes our input
        signal.signal(number, signal.SIG_IGN)
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(address)
    listener.listen(64)
    server = _Server(listener, entry, prepare)
    print(READY, flush=True)
    server.loop()


class _Server:
    """The loop's state: the running children, the spare, the connections."""

    def __init__(self, listener: socket.socket, entry: Callable[[list[str]], int],
                 prepare: Callable[[], None] | None) -> None:
        self.listener, self.entry, self.prepare = listener, entry, prepare
        self.selector = selectors.DefaultSelector()
        self.selector.register(listener, selectors.EVENT_READ, ("accept", None))
        self.selector.register(sys.stdin, selectors.EVENT_READ, ("parent", None))
        self.children: dict[int, tuple[socket.socket | None, Any]] = {}  # pid → (client, pidfd)
        self.pending: dict[socket.socket, bytes] = {}
        self.spare: tuple[int, int] | None = None  # (pid, the pipe its request goes down)
        self._fork_spare()

    def loop(self) -> None:
        while True:
            timeout = None if hasattr(os, "pidfd_open") else 0.01
            for key, _ in self.selector.select(timeout):
                kind, data = key.data
                if kind == "parent":
                    if not sys.stdin.buffer.read1(4096):  # our input closed: done
                        self._stop_children()
                        return
                elif kind == "accept":
                    connection, _ = self.listener.accept()
                    self.pending[connection] = b""
                    self.selector.register(connection, selectors.EVENT_READ, ("request", None))
                elif kind == "request":
                    self._read_request(key.fileobj)
                elif kind == "running":  # the client of a running case went away: kill it
                    with contextlib.suppress(OSError):
                        if not key.fileobj.recv(1):
                            os.kill(data, signal.SIGKILL)
                    self.selector.unregister(key.fileobj)
                elif kind == "exited":
                    self._reap(data)
            if not hasattr(os, "pidfd_open"):
                for pid in list(self.children):
                    self._reap(pid, block=False)
            if self.spare is None:  # after a case was handed over, off its critical path
                self._fork_spare()

    def _fork_spare(self) -> None:
        sys.stdout.flush()
        sys.stderr.flush()
        read_end, write_end = os.pipe()
        pid = os.fork()
        if pid == 0:
            os.close(write_end)
            self._spare(read_end)
        os.close(read_end)
        self._watch(pid, None)
        self.spare = (pid, write_end)

    def _spare(self, requests: int) -> None:
        """In the spare child: prepare, wait for the case, run it (never returns)."""
        try:
            self.selector.close()
            self.listener.close()
            for connection, pidfd in self.children.values():
                if connection is not None:
                    connection.close()
                if pidfd is not None:
                    os.close(pidfd)
            for connection in self.pending:
                connection.close()
            if self.prepare is not None:
                with contextlib.suppress(Exception):
                    self.prepare()
            data = b""
            while chunk := os.read(requests, 65536):
                data += chunk
        except BaseException:  # noqa: BLE001 — a spare that cannot start just ends
            os._exit(3)
        if not data:  # the server closed the pipe without a case: nothing to do
            os._exit(0)
        _child(json.loads(data), self.entry)

    def _watch(self, pid: int, connection: socket.socket | None) -> None:
        pidfd = os.pidfd_open(pid) if hasattr(os, "pidfd_open") else None
        self.children[pid] = (connection, pidfd)
        if pidfd is not None:
            self.selector.register(pidfd, selectors.EVENT_READ, ("exited", pid))

    def _read_request(self, connection: socket.socket) -> None:
        chunk = connection.recv(65536)
        if not chunk:
            self.selector.unregister(connection)
            connection.close()
            self.pending.pop(connection, None)
            return
        self.pending[connection] += chunk
        if b"\n" not in self.pending[connection]:
            return
        request = self.pending.pop(connection).split(b"\n", 1)[0]
        self.selector.unregister(connection)
        if self.spare is None:
            self._fork_spare()
        assert self.spare is not None
        pid, requests = self.spare
        self.spare = None
        with contextlib.suppress(OSError):  # a spare that died is reaped as a case that did
            os.write(requests, request)
        os.close(requests)
        self.children[pid] = (connection, self.children[pid][1])
        self.selector.register(connection, selectors.EVENT_READ, ("running", pid))
        connection.sendall(json.dumps({"pid": pid}).encode() + b"\n")

    def _reap(self, pid: int, block: bool = True) -> None:
        done, wait_status = os.waitpid(pid, 0 if block else os.WNOHANG)
        if done == 0:
            return
        connection, pidfd = self.children.pop(pid)
        if pidfd is not None:
            self.selector.unregister(pidfd)
            os.close(pidfd)
        if self.spare is not None and self.spare[0] == pid:  # the spare died unused
            os.close(self.spare[1])
            self.spare = None
        if connection is None:
            return
        with contextlib.suppress(KeyError, ValueError):
            self.selector.unregister(connection)
        with contextlib.suppress(OSError):
            connection.sendall(json.dumps({"status": os.waitstatus_to_exitcode(wait_status)})
                               .encode() + b"\n")
        connection.close()

    def _stop_children(self) -> None:
        for pid in self.children:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        for pid in self.children:
            with contextlib.suppress(OSError):
                os.waitpid(pid, 0)


def _child(request: dict[str, Any], entry: Callable[[list[str]], int]) -> None:
    """In the forked child: run the case as ``ressort ARGV`` and exit with its status."""
    status = 3
    try:  # the dispositions of a fresh process started by the client
        signal.signal(signal.SIGINT, signal.default_int_handler)
        for number in _STOP_SIGNALS[1:]:
            signal.signal(number, signal.SIG_DFL)
        for name in request.get("ignore", ()):  # the client's own, left ignored (nohup)
            if name in _STOP_SIGNAL_NAMES:
                signal.signal(getattr(signal, name), signal.SIG_IGN)
        null = os.open(os.devnull, os.O_RDONLY)
        os.dup2(null, 0)
        for fd, path in ((1, request["stdout"]), (2, request["stderr"])):
            target = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
            os.dup2(target, fd)
            os.close(target)
        os.chdir(request["cwd"])
        sys.argv = ["ressort", *request["argv"]]
        status = entry(list(request["argv"]))
    except SystemExit as exit_:  # argparse refusing an option
        status = exit_.code if isinstance(exit_.code, int) else 2
    except BaseException as error:  # noqa: BLE001 — whatever happens, only this child ends
        with contextlib.suppress(Exception):
            print(f"ressort: internal error in the case's process: {error!r}", file=sys.stderr)
        status = 3
    finally:
        with contextlib.suppress(Exception):
            sys.stdout.flush()
            sys.stderr.flush()
        os._exit(int(status) & 0xFF)


# ----------------------------------------------------------------------------- client


class ForkServerError(RuntimeError):
    """The server could not be started (its Python lacks Ressort, say)."""


class ForkServer:
    """A running fork server, and what a client needs to run a case through it."""

    def __init__(self, preload_module: str = "ressort.cli.preload") -> None:
        #: the module whose ``serve(address)`` the server runs: what it preloads and the
        #: entry its children run (Ressort's; the tests give one of their own)
        self.preload_module = preload_module
        self.folder = Path(tempfile.mkdtemp(prefix="ressort-suite-"))
        self.address = str(self.folder / "server.sock")
        self.process: subprocess.Popen | None = None
        self._numbers = itertools.count(1)  # next() is atomic: threads share the server

    def start(self) -> ForkServer:
        """Start the server and wait until it has preloaded (raises ForkServerError)."""
        return self.spawn().wait_ready()

    def spawn(self) -> ForkServer:
        """Start the server's process without waiting for it: it preloads while the
        caller prepares the cases (``wait_ready`` then waits for it)."""
        command = [sys.executable, "-P", "-c",
                   f"from {self.preload_module} import serve; serve({self.address!r})"]
        with (self.folder / "server.err").open("w") as stderr:
            self.process = subprocess.Popen(command, stdin=subprocess.PIPE,
                                            stdout=subprocess.PIPE, stderr=stderr,
                                            cwd=self.folder)
        return self

    def wait_ready(self) -> ForkServer:
        """Wait until the spawned server has preloaded (raises ForkServerError)."""
        if self.process is None or self.process.stdout is None:
            raise ForkServerError("the fork server was not started")
        line = self.process.stdout.readline().decode(errors="replace").strip()
        if line != READY:
            self.process.wait()
            errors = self.folder / "server.err"
            message = errors.read_text(errors="replace").strip() if errors.exists() else ""
            self.close()
            raise ForkServerError((message.splitlines() or [line or "no message"])[-1])
        return self

    def output_files(self) -> tuple[Path, Path]:
        """Two fresh files for a case's standard output and error."""
        number = next(self._numbers)
        return self.folder / f"case{number}.out", self.folder / f"case{number}.err"

    def close(self) -> None:
        """Stop the server (it kills any case still running) and remove its folder."""
        if self.process is not None:
            with contextlib.suppress(OSError):
                if self.process.stdin is not None:
                    self.process.stdin.close()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
            if self.process.stdout is not None:
                self.process.stdout.close()
            self.process = None
        shutil.rmtree(self.folder, ignore_errors=True)

    def __enter__(self) -> ForkServer:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()


class CaseProcess:
    """One case running in a child of the server: its pid, and how it ended.

    One thread waits for it (``wait``); any other may signal it (``send_signal``,
    ``kill``: the child is on this host) or wait until it has ended (``ended``)."""

    def __init__(self, server_address: str, argv: list[str], cwd: str, stdout: Path,
                 stderr: Path, ignore: tuple[str, ...] = ()) -> None:
        """``ignore``: the stop signals (by name) the child leaves ignored, those its
        client was started ignoring (a child is then as a process the client started)."""
        self.connection = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.ended = threading.Event()
        try:
            self.connection.connect(server_address)
            self.connection.sendall(json.dumps({
                "argv": argv, "cwd": cwd, "stdout": str(stdout), "stderr": str(stderr),
                "ignore": list(ignore)}).encode() + b"\n")
            self._buffer = b""
            started = self._message(None)
        except BaseException:
            self.close()
            raise
        if started is None or "pid" not in started:
            self.close()
            raise ForkServerError("the fork server did not start the case")
        self.pid: int = started["pid"]
        self.returncode: int | None = None
        self._files = (stdout, stderr)

    def _message(self, timeout: float | None) -> dict[str, Any] | None:
        """The server's next line (None: it closed the connection); TimeoutError when
        none comes within ``timeout`` seconds."""
        self.connection.settimeout(timeout)
        while b"\n" not in self._buffer:
            chunk = self.connection.recv(4096)
            if not chunk:
                return None
            self._buffer += chunk
        line, self._buffer = self._buffer.split(b"\n", 1)
        return json.loads(line)

    def wait(self, timeout: float | None = None) -> int | None:
        """The case's exit status (minus the signal that killed it); None when it is
        still running after ``timeout`` seconds. For the one thread that owns the case."""
        if self.returncode is not None:
            return self.returncode
        try:
            ended = self._message(timeout)
        except TimeoutError:
            return None
        except OSError:
            ended = None
        # no status: the server went away, and killed its children as it did
        self.returncode = -signal.SIGKILL if ended is None else int(ended["status"])
        self.close()
        self.ended.set()
        return self.returncode

    def outputs(self) -> tuple[str, str]:
        """What the ended child printed (stdout, stderr), its two files removed once read."""
        texts = []
        for path in self._files:
            try:
                texts.append(path.read_text(encoding="utf-8", errors="replace"))
                path.unlink()
            except OSError:
                texts.append("")
        return texts[0], texts[1]

    def send_signal(self, number: int) -> None:
        if not self.ended.is_set():
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(self.pid, number)

    def kill(self) -> None:
        self.send_signal(signal.SIGKILL)

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self.connection.close()
