"""Where the seed case's CPU goes besides the libraries it needs: our imports, our work.

Run: ``python -m bench.startup_bench [runs]``. Each figure is a median of ``runs``
fresh processes, taken interleaved (a busy moment of the machine hits every figure):

- the whole run: ``ressort run decks/sdnd111a.export`` as ``ressort.cli.main.main`` runs it,
  wall and CPU (user + system) of the process;
- the floor: a process that only imports the libraries such a run needs (``LIBRARIES``,
  and numba when the run imports it: no ahead-of-time kernels);
  "ours" is the whole run's CPU minus the floor's;
- our imports: after the floor, the CPU time of importing the ``engine`` modules the
  run imported, in the same order (``ressort.numerics`` apart: the time loop's modules,
  numba's decorators included);
- the deck itself: the run done twice in one process, the second one's CPU and wall
  (reading, dialect pass, validation, the commands — the two transients and the results
  file included — with every module already imported).

CPU is the figure to read on a shared machine; wall time needs a quiet one. Not a test:
the figures depend on the machine and on how busy it is.
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SEED = ROOT / "decks" / "sdnd111a.export"

_TWICE = r"""
import os, sys, tempfile, time
import numpy, scipy.linalg, scipy.sparse, scipy.sparse.linalg, h5py, lark  # LIBRARIES
import ressort.cli.main as cli
out = tempfile.mkdtemp()
argv = ['run', sys.argv[1], '--quiet', '--out', out]
import contextlib, io
with contextlib.redirect_stdout(io.StringIO()):
    begun = time.process_time()
    first = cli.main(argv)
    wall, cpu = time.perf_counter(), time.process_time()
    first_cpu = cpu - begun
    second = cli.main(argv)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
assert first == second == 0, (first, second)
print(first_cpu, wall, cpu)
"""

_RUN_ONCE = r"""
import sys, tempfile, contextlib, io
import ressort.cli.main as cli
with contextlib.redirect_stdout(io.StringIO()):
    status = cli.main(['run', sys.argv[1], '--quiet', '--out', tempfile.mkdtemp()])
assert status == 0, status
print(" ".join(m for m in sys.modules if m.split(".")[0] == "ressort" or m == "numba"))
"""

# the libraries a run of the seed needs whatever we do; numba only when the run imports
# it (no ahead-of-time kernels, see engine/numerics/aot_build.py)
LIBRARIES = ("numpy", "scipy.linalg", "scipy.sparse", "scipy.sparse.linalg", "h5py", "lark")

_IMPORT_OURS = r"""
import importlib, sys, time
for name in sys.argv[1].split(","):
    importlib.import_module(name)
ours = [m for m in sys.argv[2].split() if "._interpreted" not in m]  # made by their parent
numerics = [m for m in ours if m.startswith("ressort.numerics")]
started = time.process_time()
for name in numerics:
    importlib.import_module(name)
middle = time.process_time()
for name in ours:
    importlib.import_module(name)
print(middle - started, time.process_time() - middle)
"""


def _child_cpu(command: list[str], env: dict[str, str]) -> tuple[float, float, str]:
    """(wall, CPU) seconds of a child process, and its standard output."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, env=env, cwd=ROOT,
                          check=True)
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stdout


def warm_second_run(env: dict[str, str]) -> tuple[float, float, float]:
    """(CPU of the first run, wall and CPU of the second) in one process."""
    done = subprocess.run([sys.executable, "-c", _TWICE, str(SEED)], capture_output=True,
                          text=True, env=env, cwd=ROOT, check=True)
    first, wall, cpu = done.stdout.split()[-3:]
    return float(first), float(wall), float(cpu)


def main(argv: list[str]) -> int:
    runs = int(argv[0]) if argv else 5
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    once = [sys.executable, "-c", _RUN_ONCE, str(SEED)]
    imported = _child_cpu(once, env)[2].split()  # bytecode and caches in place
    ours = [m for m in imported if m.split(".")[0] == "ressort"]
    FLOOR = LIBRARIES + (("numba",) if "numba" in imported else ())
    floor = [sys.executable, "-c", f"import {', '.join(FLOOR)}"]
    rows: dict[str, list[tuple[float, float]]] = {"run": [], "floor": [], "second": [],
                                                   "imports": [], "first": []}
    for _ in range(runs):  # interleaved: a busy moment of the machine hits every figure
        rows["run"].append(_child_cpu(once, env)[:2])
        rows["floor"].append(_child_cpu(floor, env)[:2])
        first, wall, cpu = warm_second_run(env)
        rows["second"].append((wall, cpu))
        rows["first"].append((first, first))
        out = _child_cpu([sys.executable, "-c", _IMPORT_OURS, ",".join(FLOOR), " ".join(ours)],
                         env)[2].split()
        rows["imports"].append((float(out[0]), float(out[1])))
    median = {key: (statistics.median(a for a, _ in values),
                    statistics.median(b for _, b in values)) for key, values in rows.items()}
    print(f"seed case, whole run in a fresh process (median of {runs}): "
          f"{median['run'][0]:.2f} s wall, {median['run'][1]:.2f} s CPU")
    print(f"  floor: python + {', '.join(FLOOR)} imported: {median['floor'][0]:.2f} s wall, "
          f"{median['floor'][1]:.2f} s CPU")
    print(f"  ours: the rest, {median['run'][1] - median['floor'][1]:.2f} s CPU, of which")
    print(f"    importing our {len(ours)} modules (after the floor): "
          f"{median['imports'][0] + median['imports'][1]:.3f} s CPU "
          f"(ressort.numerics {median['imports'][0]:.3f} s, the rest "
          f"{median['imports'][1]:.3f} s)")
    print(f"    the deck itself, a second run in the same process: {median['second'][1]:.3f} s "
          f"CPU ({median['second'][0]:.3f} s wall; the time loop and the results file "
          "included)")
    print(f"    a first run in a process (the floor and ressort.cli.main imported) costs "
          f"{median['first'][1] - median['second'][1]:.3f} s CPU more than the second: "
          "importing the rest of ours, "
          + ("numba's first call of the cached time loop, " if "numba" in FLOOR
             else "loading the ahead-of-time kernels, ")
          + "Lark's grammar, first calls into scipy and h5py")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
