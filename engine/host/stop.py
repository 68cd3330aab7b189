"""Stopping a run cleanly: SIGINT, SIGTERM, SIGHUP and the time limit.

A stop request never kills the run in the middle of a write. The first signal only
*asks*: the running statement or command stops at its next safe point (the next deck
loop iteration, the next chunk of a transient, the next poll of the eigensolver), the
results file is closed with its status marked, and the process exits with 128 + the
signal's number (130, 143, 129). A second signal of the same run stops at once (the
file is still closed by the store). The time limit (``P time_limit`` of the .export,
``--time-limit``) is checked at the same safe points and ends the run with status
``time-limit`` (exit 124, as ``timeout(1)`` does). A stop signal the process was
started ignoring (``nohup``'s SIGHUP, the SIGINT of a background job) stays ignored.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator

from ressort.base.diagnostics import ExitStatus

TIME_LIMIT = "time-limit"
#: the signals that stop a run cleanly, by the name a stop reason carries
STOP_SIGNALS = {"SIGINT": signal.SIGINT, "SIGTERM": signal.SIGTERM}
if hasattr(signal, "SIGHUP"):  # not on Windows
    STOP_SIGNALS["SIGHUP"] = signal.SIGHUP

_EXIT = {"SIGINT": ExitStatus.INTERRUPTED, "SIGTERM": ExitStatus.TERMINATED,
         "SIGHUP": ExitStatus.HANGUP, TIME_LIMIT: ExitStatus.TIME_LIMIT}


class RunStopped(KeyboardInterrupt):
    """The run was asked to stop (``reason``: a signal name or ``time-limit``).

    A KeyboardInterrupt, so that every clean-up written for Ctrl-C (the store marks
    its file ``interrupted``, open streams ``complete = False``) applies unchanged.
    """

    def __init__(self, reason: str = "SIGINT"):
        super().__init__(reason)
        self.reason = reason


def exit_status(reason: str | None) -> ExitStatus:
    """The documented exit status of a run stopped for ``reason`` (default: SIGINT)."""
    return _EXIT.get(reason or "SIGINT", ExitStatus.INTERRUPTED)


def describe(reason: str | None, time_limit: float | None = None) -> str:
    """The sentence kept in the results file and shown to the user."""
    if reason == TIME_LIMIT:
        limit = f" of {time_limit:g} s" if time_limit is not None else ""
        return f"stopped: the time limit{limit} was reached"
    if reason in (None, "", "SIGINT"):
        return "interrupted by the user"
    return f"stopped by {reason}"


def _reason_of(signum: int) -> str:
    return next((name for name, number in STOP_SIGNALS.items() if number == signum), "SIGINT")


@contextlib.contextmanager
def stop_at_once_on_signals() -> Iterator[None]:
    """Outside a run (parsing, reporting), SIGTERM and SIGHUP stop the process as Ctrl-C
    does, by raising ``RunStopped`` — so the exit status says which signal it was."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def at_once(signum, frame) -> None:
        raise RunStopped(_reason_of(signum))

    with _handling([number for name, number in STOP_SIGNALS.items() if name != "SIGINT"],
                   at_once):
        yield


@contextlib.contextmanager
def soft_stop(request: Callable[[str], None], already: Callable[[], bool]) -> Iterator[None]:
    """During the ``with`` block, the first stop signal calls ``request(reason)``; a
    signal arriving when ``already()`` is true raises ``RunStopped`` at once.
    The previous handlers are put back on exit."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_signal(signum, frame) -> None:
        reason = _reason_of(signum)
        if already():
            raise RunStopped(reason)
        request(reason)

    with _handling(list(STOP_SIGNALS.values()), on_signal):
        yield


def ignored_at_start() -> list[str]:
    """The stop signals this process ignores (``nohup`` ignores SIGHUP; a shell without
    job control starts a background command ``&`` with SIGINT ignored): a run leaves
    them ignored, and the cases of a suite in parallel are started ignoring them too."""
    return [name for name, number in STOP_SIGNALS.items()
            if signal.getsignal(number) == signal.SIG_IGN]


@contextlib.contextmanager
def _handling(numbers: list[int], handler: Callable) -> Iterator[None]:
    """``handler`` for the signals ``numbers`` during the block; the previous ones after.
    A signal the process was started ignoring stays ignored, as the shell's ``trap``
    does: whoever started the run asked for it (``nohup``, a background job)."""
    numbers = [number for number in numbers if signal.getsignal(number) != signal.SIG_IGN]
    previous = {number: signal.getsignal(number) for number in numbers}
    for number in numbers:
        signal.signal(number, handler)
    try:
        yield
    finally:
        for number, old in previous.items():
            signal.signal(number, old)


#: after the time limit, how long a running command has to reach its next safe point
#: before it is interrupted wherever it is (as a second Ctrl-C does)
GRACE_SECONDS = 0.5


@contextlib.contextmanager
def time_limit_watchdog(seconds: float | None, request: Callable[[str], None],
                        may_stop: Callable[[bool], bool]) -> Iterator[None]:
    """A time limit that holds whatever runs: at ``seconds`` from now, ``request``
    (``'time-limit'``) asks the run to stop at its next safe point, and ``RunStopped`` is
    raised in the main thread at once if ``may_stop(False)`` — nothing is being written
    (the deck is read or checked, or runs between commands) —, else ``GRACE_SECONDS``
    later if ``may_stop(True)`` (a command that reached no safe point: a long comprehension,
    a deep recursion, a large assembly). ``may_stop`` is false while the results file
    closes: then nothing is raised, the run ends by itself.

    SIGALRM with ``setitimer`` interrupts the main thread between two bytecodes and any
    blocking system call; outside the main thread (no signals there), only the safe
    points see the deadline.
    """
    if seconds is None or not hasattr(signal, "setitimer") or \
            threading.current_thread() is not threading.main_thread():
        yield
        return
    asked = False

    def on_alarm(signum, frame) -> None:
        nonlocal asked
        hard = asked
        if not asked:
            asked = True
            request(TIME_LIMIT)
        if may_stop(hard):
            raise RunStopped(TIME_LIMIT)
        signal.setitimer(signal.ITIMER_REAL, GRACE_SECONDS)

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, max(seconds, 1e-3))
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
