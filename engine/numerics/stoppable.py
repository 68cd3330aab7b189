"""Long dense solves that a stop request (signal, time limit) can cut short.

A LAPACK call (``scipy.linalg.eigh``) holds the interpreter for its whole duration:
neither a signal handler nor a watchdog thread runs before it returns, and a dense
eigenproblem of a few thousand dofs takes minutes. Above ``FORK_ABOVE`` unknowns the
solve therefore runs in a forked child process, the parent polling ``should_stop``
between waits on the child's pipe; on a stop request the child is killed and
``Stopped`` is raised. Small solves (every discrete deck) run in-process, as before.
The result is the same either way: the child runs the very same call on a copy of the
same arrays.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import select
import signal
from collections.abc import Callable
from typing import Any

FORK_ABOVE = 400  # dofs: below, a dense eigh takes well under a tenth of a second
POLL_SECONDS = 0.05


class Stopped(Exception):
    """``should_stop`` became true while the solve ran; the child process is gone."""


def call(function: Callable[..., Any], *args: Any, size: int,
         should_stop: Callable[[], bool]) -> Any:
    """``function(*args)``, in a child process when ``size`` is large, stoppable.

    Exceptions raised by ``function`` are raised again here (pickled across)."""
    if size < FORK_ABOVE or not hasattr(os, "fork"):
        return function(*args)
    if should_stop():
        raise Stopped
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: compute, send, leave without running any clean-up
        try:
            os.close(read_end)
            try:
                payload = pickle.dumps((True, function(*args)))
            except BaseException as exc:  # noqa: BLE001 - sent to the parent as is
                payload = pickle.dumps((False, exc))
            with os.fdopen(write_end, "wb") as pipe:
                pipe.write(payload)
        finally:
            os._exit(0)
    os.close(write_end)
    chunks: list[bytes] = []
    try:
        while True:
            ready, _, _ = select.select([read_end], [], [], POLL_SECONDS)
            if ready:
                data = os.read(read_end, 1 << 20)
                if not data:
                    break
                chunks.append(data)
            elif should_stop():
                raise Stopped
    finally:
        os.close(read_end)
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
        with contextlib.suppress(ChildProcessError):
            os.waitpid(pid, 0)
    if not chunks:
        raise RuntimeError("the solver's child process ended without an answer")
    ok, value = pickle.loads(b"".join(chunks))
    if not ok:
        raise value
    return value

