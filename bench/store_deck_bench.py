"""The results store's share of a small deck's run: the seed case, warm, in process.

Run: ``python -m bench.store_deck_bench [runs]``. Runs ``ressort run
decks/sdnd111a.export`` once to warm up (imports, numba's cache), then ``runs`` times
(default 7) in the same process, and prints the median CPU time of a whole run and of
the time spent inside the store's entry points (writing concepts, streams, messages,
tests, flushing, closing; reading results back for TEST_RESU and REST_GENE_PHYS), with
the entry points that cost most. Nested calls are counted once. Results go to a
temporary folder. Not a test: figures depend on the machine.
"""

from __future__ import annotations

import contextlib
import io
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import ressort.store.hdf5 as store_module
from ressort.cli.main import main as ressort

DECK = Path(__file__).resolve().parent.parent / "decks" / "sdnd111a.export"
ENTRY_POINTS = {
    store_module.ResultsStore: ("__init__", "put", "open_stream", "commit", "add_message",
                                "add_test", "close", "get", "memo", "tests", "messages",
                                "names", "__contains__"),
    store_module.StreamWriter: ("append", "attrs", "close"),
    store_module.StoredConcept: ("__init__", "rows", "array", "shape", "keys", "attrs_of",
                                 "_attr"),
}


class Meter:
    """CPU seconds spent inside the wrapped functions, outermost calls only."""

    def __init__(self) -> None:
        self.depth = 0
        self.total = 0.0
        self.by_name: dict[str, float] = {}

    def wrap(self, owner: type, name: str) -> None:
        function = owner.__dict__.get(name)
        if function is None:
            return
        label = f"{owner.__name__}.{name}"

        def measured(*args: Any, **kwargs: Any) -> Any:
            if self.depth:
                return function(*args, **kwargs)
            self.depth += 1
            started = time.process_time()
            try:
                return function(*args, **kwargs)
            finally:
                spent = time.process_time() - started
                self.total += spent
                self.by_name[label] = self.by_name.get(label, 0.0) + spent
                self.depth -= 1

        setattr(owner, name, measured)


def measure(runs: int, run: Callable[[], int], meter: Meter) -> tuple[list[float], list[float]]:
    whole, store = [], []
    for _ in range(runs):
        meter.total = 0.0
        started = time.process_time()
        status = run()
        whole.append(time.process_time() - started)
        store.append(meter.total)
        if status != 0:
            raise SystemExit(f"the seed run ended with exit status {status}")
    return whole, store


def main(argv: list[str]) -> int:
    runs = int(argv[0]) if argv else 7
    meter = Meter()
    for owner, names in ENTRY_POINTS.items():
        for name in names:
            meter.wrap(owner, name)
    with tempfile.TemporaryDirectory() as folder:
        def run() -> int:
            with contextlib.redirect_stdout(io.StringIO()):
                return ressort(["run", str(DECK), "--out", folder])

        run()  # warm: imports, numba's cache, the grammar
        meter.by_name.clear()
        whole, store = measure(runs, run, meter)
    print(f"seed case, warm, in process: whole run {statistics.median(whole) * 1000:.0f} ms "
          f"CPU, of which the results store {statistics.median(store) * 1000:.1f} ms "
          f"(median of {runs})")
    for label, spent in sorted(meter.by_name.items(), key=lambda item: -item[1])[:8]:
        print(f"  {label:<28} {spent / runs * 1000:6.1f} ms per run")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
