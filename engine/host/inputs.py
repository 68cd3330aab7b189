"""Reading a user's input file with bounds: regular files only, and not more than a cap.

A deck or a mesh given as ``/dev/zero``, ``/dev/urandom`` or a FIFO would otherwise be
read until memory runs out (a multi-gigabyte MemoryError) or wait forever for a writer.
Such files are refused before they are opened for reading (``stat`` does not block on a
FIFO, and the file is opened non-blocking in case it changed in between); a regular file
is read up to its cap and refused beyond it. The errors are ``OSError``s, so that every
reader reports them as it reports a missing file.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

#: caps, in bytes: a 10 000-line deck is about 0.4 MB, a 10⁵-node mesh about 10 MB
DECK_LIMIT = 64 * 2 ** 20
MESH_LIMIT = 1024 * 2 ** 20
SMALL_FILE_LIMIT = 16 * 2 ** 20  # .export files and other small inputs


class InputRefused(OSError):
    """The file is not a regular file, or it is larger than the cap."""


def read_bounded(path: str | Path, limit: int) -> bytes:
    """The bytes of ``path`` if it is a regular file of at most ``limit`` bytes."""
    status = os.stat(path)  # FileNotFoundError, PermissionError... pass through
    if stat.S_ISDIR(status.st_mode):
        raise IsADirectoryError(errno.EISDIR, "it is a directory")
    if not stat.S_ISREG(status.st_mode):
        raise InputRefused(errno.EINVAL, "it is not a regular file (a device, a FIFO or a "
                           "socket); give a file")
    descriptor = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    with os.fdopen(descriptor, "rb") as stream:
        opened = os.fstat(stream.fileno())
        if not stat.S_ISREG(opened.st_mode):
            raise InputRefused(errno.EINVAL, "it is not a regular file")
        # read what the file holds, not a buffer of the cap (a 1 GiB buffer per mesh
        # would spend a run's memory budget); a file that grows is read on, to the cap
        data = stream.read(min(limit, opened.st_size) + 1)
        while len(data) <= limit:
            more = stream.read(min(limit + 1 - len(data), 1 << 24))
            if not more:
                break
            data += more
    if len(data) > limit:
        raise InputRefused(errno.EFBIG, f"it is larger than {limit // 2 ** 20} MiB, the "
                           "most Ressort reads from such a file")
    return data
