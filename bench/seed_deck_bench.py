"""Wall time of the whole seed case, as a user sees it: a fresh process, start-up included.

Run: ``python -m bench.seed_deck_bench [runs]``. Each run is ``ressort run
decks/sdnd111a.export`` in a new process (two 200 000-step transients, 18 comparisons).

- warm: the usual case (after ``make``): Python's bytecode, the ahead-of-time compiled
  time loop (numba's cache after a plain ``pip install``) and Lark's grammar analysis
  are on disk;
- cold: the first run after a plain ``pip install`` (no ``make``): numba's cache and
  the grammar cache are pointed at empty folders and the ahead-of-time kernels are
  switched off (``RESSORT_AOT=0``: such an install has not built them), so this run
  compiles the time loop and analyses the grammar, as a fresh install's first run does.

Python writes no bytecode cache when ``PYTHONDONTWRITEBYTECODE`` is set (some sandboxes
set it); the runs here unset it, as a user's Python has it, so that modules are compiled
once and not at every run. Figures: wall and CPU (user + system) time of the child, from
``resource.getrusage``. Not a test: the figures depend on the machine.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET_SECONDS = 1.0


def one_run(out: Path, env: dict[str, str], *extra: str) -> tuple[float, float]:
    """(wall seconds, CPU seconds) of one ``ressort run`` of the seed case."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    completed = subprocess.run(
        [sys.executable, "-m", "ressort", "run", str(ROOT / "decks" / "sdnd111a.export"),
         "--quiet", "--out", str(out), *extra], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if completed.returncode != 0:
        raise SystemExit(f"the seed case failed:\n{completed.stdout}\n{completed.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main(argv: list[str]) -> int:
    runs = int(argv[0]) if argv else 5
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder)
        one_run(out, env)  # bytecode and caches in place
        warm = [one_run(out, env) for _ in range(runs)]
        # no ahead-of-time module either: a plain pip install has none
        cold_env = {**env, "NUMBA_CACHE_DIR": str(out / "numba-cache"), "RESSORT_AOT": "0",
                    "XDG_CACHE_HOME": str(out / "user-cache")}
        # the case's 60 s limit is for its computation; a first compilation on a loaded
        # machine can take longer
        cold = one_run(out, cold_env, "--time-limit", "3600")
    walls = sorted(w for w, _ in warm)
    cpus = sorted(c for _, c in warm)
    median_wall, median_cpu = statistics.median(walls), statistics.median(cpus)
    verdict = "meets" if median_wall < TARGET_SECONDS else "does NOT meet"
    print(f"seed case, warm, {runs} runs (fresh process each, start-up included): median "
          f"{median_wall:.2f} s wall (best {walls[0]:.2f}), {median_cpu:.2f} s CPU "
          f"(best {cpus[0]:.2f}) — {verdict} the target (< {TARGET_SECONDS:.1f} s wall)")
    print(f"seed case, cold (first run after a plain pip install: compiles the time loop, "
          f"analyses the grammar): {cold[0]:.1f} s wall, {cold[1]:.1f} s CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
