"""Time loop speed: the compiled kernel against a plain C loop and a plain-Python loop
of the same algorithm, side by side in one process.

Run: ``python -m bench.kernel_bench [--quick]``. The C baseline (``baselines/c/euler.c``)
is compiled here with the system compiler (``cc``, ``-O2``, no fast-math) when there is
one; otherwise the C column says so. The Python baseline is ``baselines/euler_plain.py`` (plain
floats and lists, *not* the interpreted twin of the kernel). Before timing, each
baseline must reproduce the kernel's final state bit for bit — so the three really run
the same operations. Then the three are timed in turns (interleaved, on a shared
machine), and the median of the runs is reported, in nanoseconds per step.
"""

from __future__ import annotations

import argparse
import ctypes
import dataclasses
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ressort.numerics import layout
from ressort.numerics.cases import chain_problem, seed_problem
from ressort.numerics.driver import integrate
from ressort.numerics.kernel import compiled_available
from ressort.numerics.problem import initial_state

from .baselines import euler_plain
from .baselines.scheme_references import C_FOLDER

C_TARGET = 2.0  # kernel at most 2x the C loop (issue 12)
CAPACITY = 4096  # rows of the archive buffers, as the driver's default chunk


def build_c(folder: Path) -> tuple[ctypes.CDLL | None, str]:
    """Compile ``baselines/c/euler.c``; returns (library, how) or (None, why not)."""
    compiler = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if compiler is None:
        return None, "no C compiler on this machine: C column not measured"
    library = folder / "euler.so"
    command = [compiler, "-O2", "-fno-fast-math", "-ffp-contract=off", "-shared", "-fPIC",
               str(C_FOLDER / "euler.c"), "-o", str(library), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        return None, f"the C baseline did not compile: {done.stderr.strip()[:200]}"
    version = subprocess.run([compiler, "--version"], capture_output=True, text=True)
    return ctypes.CDLL(str(library)), f"{version.stdout.splitlines()[0]} -O2"


def _pointer(array: np.ndarray) -> ctypes.c_void_p:
    return ctypes.c_void_p(array.ctypes.data)


def archive_buffers(n: int, nc: int) -> tuple[np.ndarray, ...]:
    """The C loop's archive (t, order, q, v, a, choc rows), in the kernel's layout: the C
    writes ``layout.N_OUT`` columns per choc (a buffer one column short is overrun)."""
    return (np.zeros(CAPACITY), np.zeros(CAPACITY, dtype=np.int64), np.zeros((CAPACITY, n)),
            np.zeros((CAPACITY, n)), np.zeros((CAPACITY, n)),
            np.zeros((CAPACITY, nc, layout.N_OUT)))


def run_c(library: ctypes.CDLL, problem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The whole transient in C; returns the final (q, v, a)."""
    data = problem.arrays
    q, v = initial_state(problem)
    n, nc = problem.n_modes, len(problem.chocs)
    a = np.zeros(n)
    out = archive_buffers(n, nc)
    arrays = [np.ascontiguousarray(x) for x in (
        data.modal_diag, data.exc_table, data.exc_coef, data.exc_vectors, data.exc_x,
        data.exc_y, data.choc_flags, data.choc_params, data.choc_modes,
        data.choc_geometry[:, :6],  # the C loops know no support motion (rows 6-11)
        data.added_mass_shape)]
    function = library.euler_reference
    function.restype = ctypes.c_int
    status = function(
        ctypes.c_int(n), ctypes.c_int(nc), ctypes.c_int(data.exc_table.shape[0]),
        *[_pointer(x) for x in arrays],
        ctypes.c_double(data.t0), ctypes.c_double(data.dt), ctypes.c_int64(data.n_steps),
        ctypes.c_int64(data.archive_every), ctypes.c_int64(data.nmax_iter),
        ctypes.c_double(data.resi_rela), _pointer(q), _pointer(v), _pointer(a),
        ctypes.c_int64(CAPACITY), *[_pointer(x) for x in out])
    if status != 0:
        raise RuntimeError(f"the C baseline stopped with status {status}")
    return q, v, a


def run_kernel(problem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The transient through the production driver (no-op sink); final (q, v, a)."""
    last = {}

    def sink(chunk) -> None:
        if chunk.rows:
            last["row"] = (chunk.q[-1].copy(), chunk.v[-1].copy(), chunk.a[-1].copy())

    integrate(problem, sink, chunk_rows=CAPACITY, interpreted=False)
    return last["row"]


def run_python(problem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    q0, v0 = initial_state(problem)
    q, v, a, _ = euler_plain.run(problem.arrays, q0.tolist(), v0.tolist())
    return np.array(q), np.array(v), np.array(a)


def _same(x, y) -> bool:
    return all(np.array_equal(p, r) for p, r in zip(x, y, strict=True))


def cases(quick: bool):
    """(label, builder(n_steps), kernel steps, Python steps)."""
    scale = 0.25 if quick else 1.0
    yield ("seed: 1 mode, 1 fluid choc",
           lambda steps: _with_steps(seed_problem(1, t_end=8.0), steps),
           int(200_000 * scale), int(10_000 * scale))
    for modes in (10, 100):
        for chocs in (1, 10, 50):
            work = modes * (1 + chocs)
            yield (f"{modes} modes, {chocs} fluid chocs",
                   lambda steps, m=modes, c=chocs: chain_problem(m, c, n_steps=steps),
                   max(400, int(4_000_000 * scale / work)), max(20, int(60_000 * scale / work)))


def _with_steps(problem, steps: int):
    return dataclasses.replace(problem, n_steps=steps)


def timed(function, problem) -> float:
    started = time.perf_counter()
    function(problem)
    return time.perf_counter() - started


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer steps and rounds")
    options = parser.parse_args(argv)
    rounds = 3 if options.quick else 5
    with tempfile.TemporaryDirectory() as folder:
        library, how = build_c(Path(folder))
        print(f"compiled kernel (numba): {compiled_available()}; C baseline: {how}")
        print(f"{'case':28s} {'kernel ns/step':>14s} {'C ns/step':>10s} {'kernel/C':>9s} "
              f"{'Python ns/step':>15s} {'Python/kernel':>14s}")
        worst = 0.0
        for label, build, steps, py_steps in cases(options.quick):
            # bit-for-bit checks first: a baseline that computes something else is no baseline
            reference = run_kernel(build(steps))
            if library is not None and not _same(run_c(library, build(steps)), reference):
                raise SystemExit(f"{label}: the C baseline does not reproduce the kernel")
            if not _same(run_python(build(py_steps)), run_kernel(build(py_steps))):
                raise SystemExit(f"{label}: the Python baseline does not reproduce the kernel")
            kernel_t, c_t, py_t = [], [], []
            for _ in range(rounds):  # interleaved
                kernel_t.append(timed(run_kernel, build(steps)) / steps)
                if library is not None:
                    c_t.append(timed(lambda p: run_c(library, p), build(steps)) / steps)
                py_t.append(timed(run_python, build(py_steps)) / py_steps)
            kernel_ns = statistics.median(kernel_t) * 1e9
            py_ns = statistics.median(py_t) * 1e9
            if c_t:
                c_ns = statistics.median(c_t) * 1e9
                ratio = kernel_ns / c_ns
                worst = max(worst, ratio)
                c_cells = f"{c_ns:10.0f} {ratio:8.2f}×"
            else:
                c_cells = f"{'—':>10s} {'—':>9s}"
            print(f"{label:28s} {kernel_ns:14.0f} {c_cells} {py_ns:15.0f} "
                  f"{py_ns / kernel_ns:13.0f}×", flush=True)
        if library is not None:
            verdict = "meets" if worst <= C_TARGET else "does NOT meet"
            print(f"worst kernel/C ratio {worst:.2f}× — {verdict} the target (≤ {C_TARGET}×)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
