"""A closed standard output (``ressort run … | head -1``) never stops a run.

Python ignores SIGPIPE, so writing to a pipe whose reader has gone raises
BrokenPipeError — in the middle of a run, or at exit while flushing. The usual answer
(Python's own documentation on SIGPIPE) is to point the stream's file descriptor at
``/dev/null`` and carry on: the run finishes, its results file is complete, and nothing
more is printed. Standard error gets the same treatment (``2>&1 | head``).
"""

from __future__ import annotations

import contextlib
import os
import sys
from collections.abc import Iterator
from typing import Any, TextIO


class _PipeSafe:
    """A text stream that turns BrokenPipeError into "write to /dev/null from now on"."""

    def __init__(self, stream: TextIO):
        self._stream = stream
        self.broken = False

    def write(self, text: str) -> int:
        if not self.broken:
            try:
                return self._stream.write(text)
            except BrokenPipeError:
                self._to_devnull()
        return len(text)

    def flush(self) -> None:
        if not self.broken:
            try:
                self._stream.flush()
            except BrokenPipeError:
                self._to_devnull()

    def _to_devnull(self) -> None:
        self.broken = True
        with contextlib.suppress(OSError, ValueError, AttributeError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            try:
                os.dup2(devnull, self._stream.fileno())  # what is still buffered goes there
            finally:
                os.close(devnull)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)


@contextlib.contextmanager
def tolerate_closed_output() -> Iterator[None]:
    """Guard ``sys.stdout`` and ``sys.stderr`` for the ``with`` block."""
    saved = sys.stdout, sys.stderr
    sys.stdout = _PipeSafe(saved[0])  # type: ignore[assignment]
    sys.stderr = _PipeSafe(saved[1])  # type: ignore[assignment]
    try:
        yield
    finally:
        for guarded in (sys.stdout, sys.stderr):
            guarded.flush()
        sys.stdout, sys.stderr = saved
