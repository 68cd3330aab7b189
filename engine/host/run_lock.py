"""One writer per output file: two runs that would write one file at once are refused.

Every file a run writes (the HDF5 results, the .export's result files, the units its
IMPR_* commands write) is opened here before the run starts and held with an exclusive
``flock`` until the run has closed them all. The lock is on the file itself — on its
inode, not on a companion file named after its path — so two runs writing one file
through two names (a hard link, a symlinked folder, ``sub/../x``) are kept apart too,
and there is no lock file that could be an input or a symbolic link. The files are
opened with ``O_NOFOLLOW``: a run never writes through a symbolic link (a result that
is one is refused, ``E-OUTPUT-SYMLINK``), nor into a device or a FIFO.

A second run that finds a file locked is refused (``E-RESULTS-BUSY``, naming the other
process when ``/proc/locks`` tells it) and writes nothing. The kernel releases a flock
when its process ends, however it ends, so a killed run leaves no stale lock. A file
this run created and left empty (the run stopped before writing it) is removed again.

The HDF5 file is opened without HDF5's own file locking, on purpose: readers (h5py,
``open_results``) may inspect it while the run goes on. Where ``fcntl`` does not exist
(Windows), runs are not locked.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
from collections.abc import Iterable, Iterator
from pathlib import Path

from ressort.base.diagnostics import DeckError, Diagnostic

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None  # type: ignore[assignment]

_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
_NONBLOCK = getattr(os, "O_NONBLOCK", 0)


class HeldOutputs:
    """The locked output files of a run: ``empty(path)`` truncates one through its lock."""

    def __init__(self) -> None:
        self.descriptors: dict[Path, int] = {}
        self.created: set[Path] = set()

    def empty(self, path: Path) -> None:
        """Start ``path`` afresh (a result file of a fresh run), through the locked file."""
        descriptor = self.descriptors.get(path)
        if descriptor is None:
            path.write_text("", encoding="utf-8")
        else:
            os.ftruncate(descriptor, 0)


@contextlib.contextmanager
def exclusive_writer(results: Path) -> Iterator[None]:
    """Hold the writer's lock of one file for the ``with`` block (see ``exclusive_writers``)."""
    with exclusive_writers([results]):
        yield


@contextlib.contextmanager
def exclusive_writers(paths: Iterable[Path]) -> Iterator[HeldOutputs]:
    """Open and lock every file of ``paths`` (created when missing, never truncated) for
    the ``with`` block; ``DeckError`` (E-RESULTS-BUSY, E-OUTPUT-SYMLINK, E-IO) when one
    cannot be held — then the ones already taken are released and nothing was written."""
    held = HeldOutputs()
    try:
        for path in dict.fromkeys(Path(p) for p in paths):
            _take(path, held)
        yield held
    finally:
        _release(held)


def _take(path: Path, held: HeldOutputs) -> None:
    existed = os.path.lexists(path)
    try:
        descriptor = os.open(path, os.O_WRONLY | os.O_CREAT | _NOFOLLOW | _NONBLOCK, 0o644)
    except OSError as error:
        if error.errno == errno.ELOOP or (os.path.islink(path)):
            raise DeckError(Diagnostic(
                "E-OUTPUT-SYMLINK", f"the output '{path}' is a symbolic link: Ressort never "
                "writes through one (it could point at any file)",
                hint="remove the link, or name the file it points to")) from None
        raise DeckError(Diagnostic("E-IO", f"cannot write '{path}': "
                                   f"{error.strerror or error}",
                                   hint="check the path and its permissions")) from None
    if not stat.S_ISREG(os.fstat(descriptor).st_mode):
        os.close(descriptor)
        raise DeckError(Diagnostic("E-IO", f"cannot write '{path}': it is not a regular file "
                                   "(a device, a FIFO or a socket)",
                                   hint="give the result a file of its own"))
    if fcntl is not None:
        try:
            fcntl.flock(descriptor, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(descriptor)
            os.close(descriptor)
            raise DeckError(Diagnostic(
                "E-RESULTS-BUSY", f"the file '{path}' is being written by another run"
                f"{holder}; this run was refused and wrote nothing",
                hint="wait for the other run to finish, or give this one its own folder "
                     "(--out DIR)")) from None
    held.descriptors[path] = descriptor
    if not existed:
        held.created.add(path)


def _release(held: HeldOutputs) -> None:
    for path, descriptor in held.descriptors.items():
        with contextlib.suppress(OSError):
            if path in held.created:  # created here and never written: leave no trace
                status = os.fstat(descriptor)
                if status.st_size == 0 and os.path.samestat(status, os.lstat(path)):
                    os.unlink(path)
        os.close(descriptor)
    held.descriptors.clear()


def _holder(descriptor: int) -> str:
    """`` (process N)`` when ``/proc/locks`` names the process holding the file's flock."""
    inode = os.fstat(descriptor).st_ino
    try:
        with open("/proc/locks", encoding="ascii", errors="replace") as table:
            for line in table:
                fields = line.split()
                if len(fields) > 5 and fields[1] == "FLOCK" and \
                        fields[5].rsplit(":", 1)[-1] == str(inode) and fields[4].isdigit() \
                        and int(fields[4]) != os.getpid():
                    return f" (process {fields[4]})"
    except OSError:
        pass
    return ""
