"""ADAPT_ORDRE2 / ADAPT_ORDRE1 speed: the compiled kernel against a plain C loop and a
plain-Python loop of the same algorithm, side by side in one process.

Run: ``python bench/adaptive_reference_bench.py [--quick]``. The C baseline
(``adaptive_reference.c``) is compiled here with the system compiler (``-O2``, no
fast-math, no FMA contraction) when there is one; otherwise the C column says so. The
Python baseline is ``adaptive_plain.py`` (plain floats and lists, *not* the interpreted
twin). Before timing, each baseline must reproduce the kernel bit for bit: final state
(q, v, predicted v, a), accepted and rejected steps, evaluations, and every archived
record. Then the three are timed in turns and the median is reported, in nanoseconds
per accepted step (its rejected attempts and fixed-point iterations inside). The Python
loop runs a shorter span (it is slow); its ratio is taken against the kernel on that
same span, as a run's first steps (rejections from rest, tiny steps) cost more.

Cases: fluid chocs, as EULER's benchmark: the seed (1 mode, 1 fluid choc) and chains of
10 and 100 modes with 1, 10 and 50 fluid chocs; PAS = 1e-5 s, the scheme's defaults
(PAS_MAXI = T_s/20).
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

sys.path.insert(0, str(Path(__file__).resolve().parent))

import adaptive_plain  # noqa: E402

from engine.numerics import layout as L  # noqa: E402
from engine.numerics.cases import chain_problem, seed_problem  # noqa: E402
from engine.numerics.problem import initial_state, pack  # noqa: E402
from engine.numerics.schemes import codes as S  # noqa: E402
from engine.numerics.schemes.driver import run_scheme, scheme_module  # noqa: E402
from engine.numerics.schemes.setup import SchemeSettings, prepare  # noqa: E402
from engine.numerics.timestep import problem_limit_period  # noqa: E402

HERE = Path(__file__).resolve().parent
SCHEMES = ("ADAPT_ORDRE2", "ADAPT_ORDRE1")
C_TARGET = 2.0  # kernel at most 2x the C loop (issue 12)
CAPACITY = 4096  # rows of the archive buffers, as the driver's default chunk


@dataclasses.dataclass
class Outcome:
    """What a run must reproduce: the final state, the counters, the archive."""

    final: tuple[np.ndarray, ...]  # q, v, vp, a
    counts: tuple[int, ...]  # accepted, rejected, evaluations, forced
    archive: tuple[np.ndarray, ...]  # t, order, dt, q, vp, a (the last rows kept)

    def same_as(self, other: Outcome) -> bool:
        return (self.counts == other.counts
                and all(np.array_equal(x, y) for x, y in zip(self.final, other.final,
                                                             strict=True))
                and all(np.array_equal(x, y) for x, y in zip(self.archive, other.archive,
                                                             strict=True)))


def settings(scheme: str, problem) -> SchemeSettings:
    return SchemeSettings(scheme=scheme, t_end=problem.t0 + problem.n_steps * problem.dt,
                          limit_period=problem_limit_period(problem))


def build_c(folder: Path) -> tuple[ctypes.CDLL | None, str]:
    """Compile ``adaptive_reference.c``; returns (library, how) or (None, why not)."""
    compiler = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
    if compiler is None:
        return None, "no C compiler on this machine: C column not measured"
    library = folder / "adaptive_reference.so"
    command = [compiler, "-O2", "-fno-fast-math", "-ffp-contract=off", "-shared", "-fPIC",
               "-I", str(HERE), str(HERE / "adaptive_reference.c"), "-o", str(library), "-lm"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        return None, f"the C baseline did not compile: {done.stderr.strip()[:200]}"
    version = subprocess.run([compiler, "--version"], capture_output=True, text=True)
    return ctypes.CDLL(str(library)), f"{version.stdout.splitlines()[0]} -O2"


def _pointer(array: np.ndarray) -> ctypes.c_void_p:
    return ctypes.c_void_p(array.ctypes.data)


def run_c(library: ctypes.CDLL, problem, chosen: SchemeSettings,
          capacity: int = CAPACITY) -> Outcome:
    """The whole transient in C."""
    data = pack(problem)
    _, _, rparams, iparams = prepare(problem, data, chosen)
    q, v = initial_state(problem)
    n, nc = problem.n_modes, len(problem.chocs)
    vp, a = np.zeros(n), np.zeros(n)
    counts = np.zeros(5, dtype=np.int64)
    out = (np.zeros(capacity), np.zeros(capacity, dtype=np.int64), np.zeros(capacity),
           np.zeros((capacity, n)), np.zeros((capacity, n)), np.zeros((capacity, n)))
    arrays = [np.ascontiguousarray(x) for x in (
        data.modal_diag, data.exc_table, data.exc_coef, data.exc_vectors, data.exc_x,
        data.exc_y, data.choc_flags, data.choc_params, data.choc_modes, data.choc_geometry,
        data.added_mass_shape)]
    function = library.adaptive_reference
    function.restype = ctypes.c_int
    real = ctypes.c_double
    status = function(
        ctypes.c_int(n), ctypes.c_int(nc), ctypes.c_int(data.exc_table.shape[0]),
        *[_pointer(x) for x in arrays],
        real(data.t0), real(data.dt), ctypes.c_int64(data.nmax_iter), real(data.resi_rela),
        *[real(rparams[k]) for k in (S.R_DTMAX, S.R_DTMIN, S.R_CMP, S.R_CDP, S.R_NPER,
                                     S.R_DTARCH, S.R_TFIN)],
        ctypes.c_int64(iparams[S.I_NRMAX]), ctypes.c_int(int(iparams[S.I_ORDER1])),
        ctypes.c_int(int(iparams[S.I_VMIN_MAXI])), ctypes.c_int64(iparams[S.I_SLOTS]),
        _pointer(q), _pointer(v), _pointer(vp), _pointer(a), _pointer(counts),
        ctypes.c_int64(capacity), *[_pointer(x) for x in out])
    if status != 0:
        raise RuntimeError(f"the C baseline stopped with status {status}")
    rows = int(counts[4])
    order = np.roll(np.arange(capacity), -(rows % capacity))[-min(rows, capacity):] \
        if rows > capacity else np.arange(rows)
    return Outcome((q, v, vp, a), tuple(int(x) for x in counts[:4]),
                   tuple(x[order] for x in out))


def run_kernel(problem, chosen: SchemeSettings, capacity: int = CAPACITY) -> Outcome:
    """The compiled kernel called as its driver calls it (``schemes/driver.py``), keeping
    the final state and the last ``capacity`` records (the driver keeps those to
    itself)."""
    module = scheme_module(chosen.scheme, interpreted=False)
    data = pack(problem)
    coef, mats, rparams, iparams = prepare(problem, data, chosen)
    n, nc = problem.n_modes, len(problem.chocs)
    q, v = initial_state(problem)
    a = np.zeros(n)
    progress = np.zeros(S.N_PROGRESS, dtype=np.int64)
    tstate = np.zeros(S.N_TIME)
    work = np.zeros((S.N_WORK, n))
    state, trial = np.zeros((nc, L.N_STATE)), np.zeros((nc, L.N_STATE))
    scratch, kin = np.zeros((5, n)), np.zeros((5, 3))
    choc_work, choc_saved = np.zeros((nc, L.N_OUT)), np.zeros((nc, L.N_OUT))
    out = (np.zeros(capacity), np.zeros(capacity, dtype=np.int64), np.zeros(capacity),
           np.zeros((capacity, n)), np.zeros((capacity, n)), np.zeros((capacity, n)))
    out_choc = np.zeros((capacity, nc, L.N_OUT))
    pieces: list[tuple[np.ndarray, ...]] = []
    while progress[S.P_DONE] == 0:
        rows, status, *_ = module.advance(
            *data, coef, mats, rparams, iparams, progress, tstate, q, v, a, work, state,
            scratch, kin, trial, choc_work, choc_saved, 2**62, *out, out_choc)
        if status != L.STATUS_OK:
            raise RuntimeError(f"the kernel stopped with status {status}")
        pieces = pieces[-1:] + [tuple(x[:rows].copy() for x in out)]
    archive = tuple(np.concatenate([p[k] for p in pieces])[-capacity:] for k in range(6))
    counts = tuple(int(progress[k]) for k in (S.P_STEPS, S.P_REJECTED, S.P_EVALUATIONS,
                                              S.P_FORCED))
    return Outcome((q, v, work[S.W_VP].copy(), a), counts, archive)


def run_production(problem, chosen: SchemeSettings) -> None:
    """The production path that is timed: the chunked driver with a no-op sink."""
    run_scheme(problem, chosen, lambda chunk: None, chunk_rows=CAPACITY, interpreted=False)


def run_python(problem, chosen: SchemeSettings, capacity: int = CAPACITY) -> Outcome:
    data = pack(problem)
    _, _, rparams, iparams = prepare(problem, data, chosen)
    q0, v0 = initial_state(problem)
    q, v, vp, a, archive, counts = adaptive_plain.run(data, q0.tolist(), v0.tolist(),
                                                      rparams, iparams)
    kept = archive[-capacity:]
    columns = (np.array([r[0] for r in kept]), np.array([r[1] for r in kept], dtype=np.int64),
               np.array([r[2] for r in kept]), *(np.array([r[k] for r in kept]).reshape(
                   len(kept), problem.n_modes) for k in (3, 4, 5)))
    return Outcome(tuple(np.array(x) for x in (q, v, vp, a)), counts, columns)


def with_span(problem, steps: int):
    """``problem`` integrated over ``steps`` × PAS (the scheme ends at that instant)."""
    return dataclasses.replace(problem, n_steps=steps)


def cases(quick: bool):
    """(label, problem builder(span in PAS), kernel span, Python span).

    Every run starts from rest, so its first steps are rejections down to a tiny step
    and a slow growth back (by COEF_MULT_PAS after five quiet steps): even a span of one
    PAS takes dozens of steps. The Python spans are long enough for the kernel's run of
    the same span to last milliseconds (its fixed cost, packing the problem, small).
    """
    scale = 0.25 if quick else 1.0
    seed = seed_problem(1, t_end=1.0e-5)  # its table runs to 8.1 s: spans up to 810 000
    yield ("seed: 1 mode, 1 fluid choc", lambda steps: with_span(seed, steps),
           int(200_000 * scale), int(10_000 * scale))
    for modes in (10, 100):
        for chocs in (1, 10, 50):
            work = modes * (1 + chocs)
            yield (f"{modes} modes, {chocs} fluid chocs",
                   lambda steps, m=modes, c=chocs: chain_problem(m, c, n_steps=steps),
                   max(400, int(4_000_000 * scale / work)), max(1, int(60_000 * scale / work)))


def timed(function, *arguments) -> float:
    started = time.perf_counter()
    function(*arguments)
    return time.perf_counter() - started


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps and rounds")
    options = parser.parse_args(argv)
    rounds = 3 if options.quick else 5
    python_rounds = 1 if options.quick else 3  # the slow column: fewer rounds
    with tempfile.TemporaryDirectory() as folder:
        library, how = build_c(Path(folder))
        print(f"C baseline: {how}")
        print(f"{'scheme':13s} {'case':28s} {'steps':>7s} {'kernel ns/step':>14s} "
              f"{'C ns/step':>10s} {'kernel/C':>9s} {'Python ns/step':>15s} "
              f"{'Python/kernel':>14s}")
        worst = 0.0
        for scheme in SCHEMES:
            for label, build, span, py_span in cases(options.quick):
                problem, small = build(span), build(py_span)
                chosen, small_chosen = settings(scheme, problem), settings(scheme, small)
                # bit-for-bit checks first: a baseline that computes something else is none
                reference = run_kernel(problem, chosen)
                if library is not None and not run_c(library, problem, chosen).same_as(
                        reference):
                    raise SystemExit(f"{scheme}, {label}: the C baseline does not reproduce "
                                     "the kernel")
                small_reference = run_kernel(small, small_chosen)
                if not run_python(small, small_chosen).same_as(small_reference):
                    raise SystemExit(f"{scheme}, {label}: the Python baseline does not "
                                     "reproduce the kernel")
                steps, py_steps = reference.counts[0], small_reference.counts[0]
                kernel_t, c_t, py_t, small_t = [], [], [], []
                for turn in range(rounds):  # interleaved
                    kernel_t.append(timed(run_production, problem, chosen) / steps)
                    if library is not None:
                        c_t.append(timed(run_c, library, problem, chosen) / steps)
                    if turn < python_rounds:
                        py_t.append(timed(run_python, small, small_chosen) / py_steps)
                        small_t.append(timed(run_production, small, small_chosen) / py_steps)
                kernel_ns = statistics.median(kernel_t) * 1e9
                py_ns = statistics.median(py_t) * 1e9
                # Python against the kernel on the same short span: the start of a run
                # (rejections, tiny steps) costs more per step than the rest
                py_ratio = py_ns / (statistics.median(small_t) * 1e9)
                if c_t:
                    c_ns = statistics.median(c_t) * 1e9
                    ratio = kernel_ns / c_ns
                    worst = max(worst, ratio)
                    c_cells = f"{c_ns:10.0f} {ratio:8.2f}×"
                else:
                    c_cells = f"{'—':>10s} {'—':>9s}"
                print(f"{scheme:13s} {label:28s} {steps:7d} {kernel_ns:14.0f} {c_cells} "
                      f"{py_ns:15.0f} {py_ratio:13.0f}×", flush=True)
        if library is not None:
            verdict = "meets" if worst <= C_TARGET else "does NOT meet"
            print(f"worst kernel/C ratio {worst:.2f}× — {verdict} the target (≤ {C_TARGET}×)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
