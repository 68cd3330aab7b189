"""The memory a run may take, as a whole: ``--max-memory`` (default: a fraction of the
machine).

The caps of single values (a string, a list, an integer) do not bound their total: a
hundred strings each under the cap, a table of ten million rows, a mesh that takes
twenty times its file's size. So the process itself gets a ceiling — ``RLIMIT_DATA``,
which on Linux counts the heap and every private anonymous mapping (numpy's arrays,
Python's objects) — at what it already uses plus the budget. Beyond it an allocation
fails and raises ``MemoryError`` wherever it happens: the run reports it as
``E-MEMORY`` (exit 2) and closes its results file, instead of the kernel killing the
process or the machine swapping. The commands whose size is known before they build
(a Lanczos basis, a list of integers) compare it with ``budget()`` up front and say
which keyword asks too much.

The previous limit is put back after the run (a test process runs many). Where
``resource`` does not exist (Windows), only the up-front checks apply.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

try:
    import resource
except ImportError:  # pragma: no cover - not POSIX
    resource = None  # type: ignore[assignment]

#: the default budget: this fraction of the machine's memory
DEFAULT_FRACTION = 0.75
_budget: int | None = None


def machine_memory() -> int:
    """The machine's physical memory in bytes (16 GiB when it cannot be told)."""
    try:
        return int(os.sysconf("SC_PHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, OSError, ValueError):
        return 16 * 2 ** 30


def default_budget() -> int:
    return int(DEFAULT_FRACTION * machine_memory())


def budget() -> int:
    """Bytes the running deck may still build (the run's budget, else the default)."""
    return _budget if _budget is not None else default_budget()


def describe(size: float) -> str:
    """``1.5 GiB``, ``300 MiB``: a size as people read it."""
    for unit, scale in (("TiB", 2 ** 40), ("GiB", 2 ** 30), ("MiB", 2 ** 20), ("KiB", 2 ** 10)):
        if size >= scale:
            return f"{size / scale:.3g} {unit}"
    return f"{int(size)} bytes"


def _data_in_use() -> int:
    """What the process's data segment holds now (Linux: VmData), 0 if unknown."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmData:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return 0


@contextlib.contextmanager
def memory_budget(size: int | None) -> Iterator[None]:
    """During the block, the process may allocate ``size`` bytes more than it holds now
    (``None``: the default budget); the previous limit and budget come back after."""
    global _budget
    wanted = default_budget() if size is None or size <= 0 else int(size)
    previous_budget, _budget = _budget, wanted
    previous = None
    if resource is not None and hasattr(resource, "RLIMIT_DATA"):
        with contextlib.suppress(ValueError, OSError):
            previous = resource.getrlimit(resource.RLIMIT_DATA)
            soft, hard = previous
            ceiling = _data_in_use() + wanted
            if hard != resource.RLIM_INFINITY:
                ceiling = min(ceiling, hard)
            if soft == resource.RLIM_INFINITY or ceiling < soft:
                resource.setrlimit(resource.RLIMIT_DATA, (ceiling, hard))
            else:
                previous = None  # already lower: left as it is
    try:
        yield
    finally:
        _budget = previous_budget
        if previous is not None:
            with contextlib.suppress(ValueError, OSError):
                resource.setrlimit(resource.RLIMIT_DATA, previous)
