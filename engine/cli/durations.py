"""How long each case of a suite took when it last ran, so that a suite in parallel
starts its longest cases first.

A suite in parallel ends when its last case does: with the cases started in the order
given, one long case given last runs alone at the end while the other workers wait.
Started longest first (the classic greedy schedule: each free worker takes the longest
case left), the workers finish close together. A case's duration is only known once it
has run, so every suite (serial or parallel) records what its cases took, and the next
suite reads it back — as CTest does with its cost data. A case never seen before has no
duration: such cases start first, in the order given, since any of them may be long.

The durations are a cache in the user's cache folder (``suite-durations.json``, one
entry per case file, the last run's wall time, at most ``LIMIT`` entries, the oldest
dropped), or in the file ``RESSORT_SUITE_DURATIONS`` names (empty: neither read nor
written). Nothing else depends on it: a file that cannot be read or written is ignored,
and the reports keep the order the cases were given in.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TypeVar

from ressort.host.user_cache import made_user_cache_folder

FILE_VARIABLE = "RESSORT_SUITE_DURATIONS"
FILE_NAME = "suite-durations.json"
LIMIT = 5000

T = TypeVar("T")


def durations_file() -> Path | None:
    """The file of the recorded durations; None when there is none to use."""
    named = os.environ.get(FILE_VARIABLE)
    if named is not None:
        return Path(named) if named.strip() else None
    folder = made_user_cache_folder()
    return folder / FILE_NAME if folder is not None else None


def case_key(case: str | Path) -> str:
    """A case's entry: its file's absolute path (``sub/../a.export`` and ``a.export``
    are one case)."""
    return str(Path(case).resolve())


def recorded() -> dict[str, float]:
    """The durations recorded so far, by ``case_key`` (empty when there are none)."""
    path = durations_file()
    if path is None:
        return {}
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {key: float(value) for key, value in data.items()
            if isinstance(key, str) and isinstance(value, int | float) and value >= 0}


def longest_first(items: Sequence[T], case_of: Callable[[T], str | Path],
                  durations: Mapping[str, float]) -> list[T]:
    """``items`` in the order to start them: those never run before first (in the order
    given), then the others by decreasing recorded duration (ties: the order given)."""
    keyed = [(durations.get(case_key(case_of(item))), index, item)
             for index, item in enumerate(items)]
    unknown = [item for seconds, _, item in keyed if seconds is None]
    known = sorted(((seconds, index, item) for seconds, index, item in keyed
                    if seconds is not None), key=lambda entry: (-entry[0], entry[1]))
    return unknown + [item for _, _, item in known]


def record(seconds_by_case: Iterable[tuple[str | Path, float]]) -> None:
    """Add the durations of the cases just run to the file (the newest entries last, so
    that the oldest are the ones dropped beyond ``LIMIT``); never raises."""
    path = durations_file()
    if path is None:
        return
    durations = recorded()
    for case, seconds in seconds_by_case:
        key = case_key(case)
        durations.pop(key, None)  # moved to the end: the newest
        durations[key] = round(float(seconds), 4)
    kept = dict(list(durations.items())[-LIMIT:])
    with contextlib.suppress(OSError):
        path.parent.mkdir(parents=True, exist_ok=True)
        # a file of its own, then renamed over: a suite reading it meanwhile sees the
        # old or the new one, never half of one
        handle, temporary = tempfile.mkstemp(prefix=".suite-durations-", dir=path.parent)
        try:
            with os.fdopen(handle, "w", encoding="utf-8") as out:
                json.dump(kept, out)
            os.replace(temporary, path)
        except OSError:
            with contextlib.suppress(OSError):
                os.unlink(temporary)
