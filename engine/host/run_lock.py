"""One writer per results file: two runs of the same deck at once must not both write it.

The HDF5 file is opened without HDF5's own file locking, on purpose: readers (h5py,
``open_results``) may inspect it while the run goes on. Writers are kept apart by an
exclusive ``flock`` on a companion file ``<results>.lock``, taken before any output is
opened and held until the run has closed them all. A second run that finds the lock
taken is refused (``E-RESULTS-BUSY``) and writes nothing. The kernel releases a flock
when its process ends, however it ends, so a killed run leaves no stale lock; the lock
file is removed by the run that holds it.

Where ``fcntl`` does not exist (Windows), runs are not locked.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path

from ressort.base.diagnostics import DeckError, Diagnostic

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None  # type: ignore[assignment]


def lock_path(results: Path) -> Path:
    return results.with_name(results.name + ".lock")


@contextlib.contextmanager
def exclusive_writer(results: Path) -> Iterator[None]:
    """Hold the writer's lock of ``results`` for the ``with`` block, or raise
    ``DeckError(E-RESULTS-BUSY)`` when another process holds it."""
    if fcntl is None:
        yield
        return
    path = lock_path(results)
    while True:
        descriptor = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _read_holder(descriptor)
            os.close(descriptor)
            raise DeckError(Diagnostic(
                "E-RESULTS-BUSY", f"the results file '{results}' is being written by another "
                f"run{holder}; this run was refused and wrote nothing",
                hint="wait for the other run to finish, or give this one its own folder "
                     "(--out DIR)")) from None
        # the holder we waited on may have removed the file before we locked it:
        # then our lock is on an orphan inode, and we try again on the new file
        try:
            if os.path.samestat(os.fstat(descriptor), os.stat(path)):
                break
        except FileNotFoundError:
            pass
        os.close(descriptor)
    try:
        os.ftruncate(descriptor, 0)
        os.write(descriptor, f"{os.getpid()}\n".encode())
        yield
    finally:
        with contextlib.suppress(OSError):
            os.unlink(path)
        os.close(descriptor)


def _read_holder(descriptor: int) -> str:
    try:
        text = os.pread(descriptor, 32, 0).decode("ascii", "replace").strip()
    except OSError:
        return ""
    return f" (process {text})" if text.isdigit() else ""
