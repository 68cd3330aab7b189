"""Every time scheme's compiled kernel against a plain C loop and a plain-Python loop
of the same algorithm, side by side in one process (issue 12's kernel target: ≤ 2× C).

Run: ``python -m bench.scheme_reference_bench [--quick] [--schemes EULER,DEVOGE,...]``.
The schemes and their baselines are the registry of ``baselines/scheme_references.py``. The C
loops are compiled here with the system compiler (``cc -O2``, no fast-math, no FMA
contraction) when there is one; otherwise the C column says so. Cases: the seed (1
mode, 1 choc) and chains of 10 and 100 modes × 1, 10 and 50 chocs, with fluid chocs
where the scheme takes them, dry chocs with Coulomb friction (μ = 0.3) where it
refuses the film (DEVOGE, RUNGE_KUTTA_*), no choc where it refuses chocs (NEWMARK:
the seed's mode and 10 and 100 modes). Modal damping ξ = 1 % on the chains;
RUNGE_KUTTA with TOLERANCE = 1e-6 and PAS_MAXI = PAS. The fluid chains start at rest;
the dry chains start moving toward their walls at 10 m/s, so that every dry choc
strikes (within 70 steps) and rattles; the seed's dry choc strikes its wall under
the seed's drive.

Before timing, each baseline must reproduce the kernel's last archived row (instant,
q, v, a, choc columns) and its accepted steps bit for bit — and every timed run is
checked again. A short calibration run picks the step counts so that the faster of
kernel and C runs at least a quarter of a second (kernel and C run the same problem,
over at most 2 s of simulated time — the seed deck's span — repeated when that is not
enough: the fluid seed's fixed point stops converging near t = 6 s);
the three are then timed in turns (interleaved, on a shared machine) and the median is
reported, in nanoseconds of CPU time (the timing thread's, so that the machine's other
loads stay out of it) per accepted step ("×": runs per timing). Plain Python runs a
shorter span of the same case (its first "Py steps" steps), a quarter of a second too,
less a run without steps (set-up, initial evaluation). As the work of a step varies
along a run (the fluid film's fixed-point iterations, rejected attempts), its ratio to
the kernel is per evaluation of the accelerations (counted by the C loop, which takes
the kernel's every decision; without C: the kernel timed over the Python's span): so
"Python/kernel" is not the ratio of the "Python" and "kernel" columns.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

# one BLAS thread: numpy's OpenBLAS threads spin for a while after each call (the
# chains' eigenmodes, an inverse in a scheme's setup; perf shows them during the timed
# loops) and, on a small machine, compete with the loop being timed. Set before numpy
# is imported.
for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

from ressort.numerics.kernel import compiled_available  # noqa: E402 (after the BLAS setting)

from .baselines import scheme_references as R  # noqa: E402

C_TARGET = 2.0  # kernel at most 2× the C loop (issue 12)
SPAN_STEPS = 200_000  # the longest run: 2 s of 1e-5 s steps, the seed deck's span


@dataclass
class Row:
    kernel_ns: float
    c_ns: float | None
    python_ns: float  # over the Python's own span, its set-up left out
    python_ratio: float  # plain Python / kernel over that same span (nan: not measurable)
    steps: int  # accepted steps of a kernel or C run
    runs: int  # runs per timing
    python_steps: int


def timed(run, *arguments) -> tuple[float, R.Outcome]:
    """CPU seconds of this thread (a shared machine's other loads and the preemptions
    they cause stay out of it), and the run's outcome."""
    started = time.thread_time()
    outcome = run(*arguments)
    return time.thread_time() - started, outcome


def repeated(run, job: R.Job, runs: int) -> tuple[float, R.Outcome]:
    """CPU seconds of ``runs`` runs of ``job`` and their outcome (all the same)."""
    total, outcome = 0.0, None
    for _ in range(runs):
        seconds, outcome = timed(run, job)
        total += seconds
    return total, outcome


def stepping(run, job: R.Job, zero_job: R.Job, repeats: int) -> float:
    """Seconds of ``job``'s steps alone: the best of ``repeats`` runs less the best of
    as many runs without steps, interleaved."""
    full, zero = math.inf, math.inf
    for _ in range(repeats):
        full = min(full, timed(run, job)[0])
        zero = min(zero, timed(run, zero_job)[0])
    return full - zero


def check(entry: R.Reference, case: R.Case, side: str, outcome: R.Outcome,
          kernel: R.Outcome) -> None:
    if not outcome.agrees(kernel, entry.exact):
        how = "bit for bit" if entry.exact else "to 1e-12 relative"
        raise SystemExit(f"{entry.scheme}, {case.label}: the {side} baseline does not "
                         f"reproduce the kernel {how}")


def measure(entry: R.Reference, case: R.Case, c_function, target: float,
            rounds: int) -> Row:
    def job(steps: int) -> R.Job:
        return R.Job.of(entry, case.build(steps))

    # calibration (and first checks) on a short run
    first = max(20, min(20_000, int(200_000 / max(case.work, 1))))
    short_job = job(first)
    R.run_kernel(short_job)  # loads the compiled code
    fastest, kernel = timed(R.run_kernel, short_job)
    if c_function is not None:
        c_s, outcome = timed(R.run_c, c_function, short_job)
        check(entry, case, "C", outcome, kernel)
        fastest = min(fastest, c_s)
    zero_job = job(0)  # set-up and initial evaluation only
    python_zero = timed(R.run_plain, zero_job)[0]
    python_job = job(3)
    while True:  # the plain-Python rate, over a span that lasts at least 0.02 s
        python_s, outcome = timed(R.run_plain, python_job)
        if python_s - python_zero >= 0.02 or python_job.problem.n_steps >= first:
            break
        python_job = job(4 * python_job.problem.n_steps)
    check(entry, case, "plain-Python", outcome, R.run_kernel(python_job))
    # n_steps of the timed runs (scaled on the spans: RUNGE_KUTTA's accepted steps vary)
    needed = max(first, math.ceil(first * target / fastest))
    steps = min(SPAN_STEPS, needed)  # a longer need repeats the run (the fluid seed's
    runs = math.ceil(needed / steps)  # fixed point stops converging near t = 6 s)
    python_steps = math.ceil(python_job.problem.n_steps * target
                             / max(python_s - python_zero, 1.0e-4))
    timed_job, python_job = job(steps), job(python_steps)
    python_kernel = R.run_kernel(python_job)
    # Python/kernel: the work of a step varies along a run (fixed-point iterations,
    # rejected attempts), and plain Python covers only the first steps; so the ratio is
    # per evaluation of the accelerations, counted by the C loop (which takes the
    # kernel's every decision), Python less a run without steps (set-up, initial
    # evaluation). Without C: the kernel over the Python's span, less a run without
    # steps, best of interleaved runs.
    if c_function is not None:
        evaluations = R.run_c(c_function, timed_job).evaluations
        python_evaluations = (R.run_c(c_function, python_job).evaluations
                              - R.run_c(c_function, zero_job).evaluations)
    else:
        single = timed(R.run_kernel, python_job)[0] + timed(R.run_kernel, zero_job)[0]
        repeats = max(3, min(200, math.ceil(0.05 / max(single, 1.0e-6))))
    kernel_t, c_t, python_t, ratios = [], [], [], []
    for _ in range(rounds):  # interleaved; every run checked
        kernel_s, kernel = repeated(R.run_kernel, timed_job, runs)
        kernel_t.append(kernel_s / (runs * kernel.steps))
        if c_function is not None:
            seconds, outcome = repeated(lambda job: R.run_c(c_function, job), timed_job, runs)
            check(entry, case, "C", outcome, kernel)
            c_t.append(seconds / (runs * kernel.steps))
        seconds, outcome = timed(R.run_plain, python_job)
        check(entry, case, "plain-Python", outcome, python_kernel)
        python_span = seconds - timed(R.run_plain, zero_job)[0]
        python_t.append(python_span / python_kernel.steps)
        if c_function is not None:
            per_evaluation = kernel_s / (runs * evaluations)
            ratios.append(python_span / python_evaluations / per_evaluation)
        else:
            kernel_span = stepping(R.run_kernel, python_job, zero_job, repeats)
            ratios.append(python_span / kernel_span if kernel_span > 0.0 else math.nan)
    return Row(statistics.median(kernel_t) * 1e9,
               statistics.median(c_t) * 1e9 if c_t else None,
               statistics.median(python_t) * 1e9, statistics.median(ratios), kernel.steps,
               runs, python_kernel.steps)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="shorter timings (0.05 s), a smoke run")
    parser.add_argument("--schemes", default=",".join(e.scheme for e in R.REFERENCES),
                        help="comma-separated schemes of the registry (default: all)")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved runs per figure")
    options = parser.parse_args(argv)
    target = 0.05 if options.quick else 0.25
    chosen = [R.reference(name.strip()) for name in options.schemes.split(",") if name]
    worst: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as folder:
        compiled = R.CompiledReferences(Path(folder))
        print(f"compiled kernels (numba): {compiled_available()}; C baselines: "
              f"{compiled.description}")
        print("CPU ns per accepted step (this thread's CPU time), median of "
              f"{options.rounds} interleaved runs (shared machine: indicative figures)")
        print(f"{'scheme':15s} {'case':34s} {'steps':>9s} {'×':>2s} {'kernel':>10s} {'C':>10s} "
              f"{'kernel/C':>9s} {'Py steps':>8s} {'Python':>12s} {'Python/kernel':>14s}")
        for entry in chosen:
            function = compiled.function(entry)
            for case in R.cases(entry.variant):
                row = measure(entry, case, function, target, options.rounds)
                if row.c_ns is not None:
                    ratio = row.kernel_ns / row.c_ns
                    worst[entry.scheme] = max(worst.get(entry.scheme, 0.0), ratio)
                    c_cells = f"{row.c_ns:10.0f} {ratio:8.2f}×"
                else:
                    c_cells = f"{'—':>10s} {'—':>9s}"
                python_ratio = (f"{row.python_ratio:13.0f}×" if math.isfinite(row.python_ratio)
                                else f"{'—':>14s}")
                print(f"{entry.scheme:15s} {case.label:34s} {row.steps:9d}{row.runs:>3d} "
                      f"{row.kernel_ns:10.0f} {c_cells} {row.python_steps:8d} "
                      f"{row.python_ns:12.0f} {python_ratio}", flush=True)
            agreement = ("bit for bit" if entry.exact
                         else "to 1e-12 relative only (NOT bit for bit)")
            print(f"{'':15s} ({entry.scheme}: both baselines reproduce the kernel "
                  f"{agreement})", flush=True)
    if worst:
        for scheme, ratio in worst.items():
            verdict = "meets" if ratio <= C_TARGET else "does NOT meet"
            print(f"{scheme}: worst kernel/C {ratio:.2f}× — {verdict} the target "
                  f"(≤ {C_TARGET}×)")
    else:
        print("kernel/C not measured: no C compiler")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
