"""The link laws in the time loop against the plain-C loop (issue 20: ≤ 2× C).

Run: ``python -m bench.links_bench [--quick]``. Cases: chains of 10 and 100 modes with
10 links struck at 10 m/s (``baselines/scheme_references.py``'s dry chains), half of
them FLAMBAGE stops that buckle and keep crushing, the other half CHOC with
FROTTEMENT='COULOMB_STAT_DYNA' (μ_s = 0.3, μ_d = 0.2; the chain moves along their
normals, so they strike and stick); EULER, DEVOGE and ADAPT_ORDRE2.
The C loops (``baselines/c/``, whose ``forces.h`` carries the same laws) must reproduce
the kernel's last archived row bit for bit before and during the timing; kernel and C
are timed in turns (CPU time of this thread), the median reported in ns per accepted
step, with the ratio to C against the 2× target.
"""

from __future__ import annotations

import dataclasses
import math
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

for _variable in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")

from ressort.numerics.kernel import compiled_available  # noqa: E402
from ressort.numerics.problem import TransientProblem  # noqa: E402

from .baselines import scheme_references as R  # noqa: E402

C_TARGET = 2.0
SCHEMES = ("EULER", "DEVOGE", "ADAPT_ORDRE2")


def with_links(problem: TransientProblem) -> TransientProblem:
    """Every other choc a FLAMBAGE stop (it buckles at a quarter of the strike's force
    scale), the others dry chocs with static and dynamic Coulomb coefficients."""
    links = []
    for i, choc in enumerate(problem.chocs):
        if i % 2 == 0:
            k = choc.rigi_nor
            links.append(dataclasses.replace(choc, law="FLAMBAGE", coulomb=0.0,
                                             coulomb_stat=None, fnor_crit=1.0e-4 * k,
                                             fnor_post=0.5e-4 * k, rigi_nor_post=0.5 * k))
        else:
            links.append(dataclasses.replace(choc, coulomb=0.2, coulomb_stat=0.3))
    return dataclasses.replace(problem, chocs=links)


def case(modes: int, chocs: int, steps: int) -> TransientProblem:
    return with_links(R._chain(R.DRY, modes, chocs, steps))


def job(scheme: str, modes: int, chocs: int, steps: int) -> R.Job:
    return R.Job.of(R.reference(scheme), case(modes, chocs, steps))


def measure(scheme: str, modes: int, chocs: int, c_function, rounds: int,
            target_s: float) -> tuple[float, float, int]:
    first = R.Job.of(R.reference(scheme), case(modes, chocs, 2000))
    R.run_kernel(first)
    kernel = R.run_kernel(first)
    outcome = R.run_c(c_function, first)
    if not outcome.agrees(kernel):
        raise SystemExit(f"{scheme}, {modes} modes: the C baseline does not reproduce the "
                         "kernel bit for bit")
    started = time.thread_time()
    R.run_kernel(first)
    per_step = (time.thread_time() - started) / max(kernel.steps, 1)
    steps = max(2000, min(200_000, math.ceil(target_s / max(per_step, 1e-9))))
    timed_job = job(scheme, modes, chocs, steps)
    kernel_t, c_t = [], []
    for _ in range(rounds):
        started = time.thread_time()
        kernel = R.run_kernel(timed_job)
        kernel_t.append((time.thread_time() - started) / kernel.steps)
        started = time.thread_time()
        outcome = R.run_c(c_function, timed_job)
        c_t.append((time.thread_time() - started) / kernel.steps)
        if not outcome.agrees(kernel):
            raise SystemExit(f"{scheme}, {modes} modes: C and kernel differ")
    return statistics.median(kernel_t) * 1e9, statistics.median(c_t) * 1e9, kernel.steps


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    if not compiled_available():
        print("links bench: no compiled kernel (numba missing or RESSORT_INTERPRETED set)")
        return 0
    with tempfile.TemporaryDirectory() as folder:
        compiled = R.CompiledReferences(Path(folder))
        print(f"links bench: C baseline {compiled.description}")
        if compiled.compiler is None:
            return 0
        worst = 0.0
        print(f"{'scheme':<14}{'case':<28}{'kernel ns':>11}{'C ns':>10}{'ratio':>8}")
        for scheme in SCHEMES:
            function = compiled.function(R.reference(scheme))
            for modes in ((10,) if quick else (10, 100)):
                kernel_ns, c_ns, steps = measure(scheme, modes, 10, function,
                                                 3 if quick else 5, 0.1 if quick else 0.25)
                ratio = kernel_ns / c_ns
                worst = max(worst, ratio)
                label = f"{modes} modes, 5 FLAMBAGE + 5 CHOC"
                print(f"{scheme:<14}{label:<28}{kernel_ns:>11.0f}{c_ns:>10.0f}"
                      f"{ratio:>7.2f}×")
        verdict = "OK" if worst <= C_TARGET else "ABOVE TARGET"
        print(f"worst kernel/C ratio {worst:.2f}× (target ≤ {C_TARGET:g}×): {verdict}")
    return 0 if worst <= C_TARGET else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
