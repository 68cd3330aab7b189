"""Nanoseconds per step of every time scheme, beside EULER, in one run.

Run: ``python -m bench.schemes_bench [--quick]``. Not a test: the figures depend on the
machine. Compiled kernels only (numba); each figure is the best of three warm runs
of at least a quarter of a second, less the fixed cost of a run.
Cases: the seed (SDND111 run 1: one mode, one fluid choc), the seed without its choc
(for the schemes that refuse a fluid film or any choc), and chains of 10 and 100 modes
with 1 or 10 chocs — dry chocs with friction (every scheme but NEWMARK takes them) and
fluid chocs (EULER and ADAPT_* only). Step: PAS = 1e-5 s everywhere; RUNGE_KUTTA with
TOLERANCE = 1e-6 and PAS_MAXI = PAS; ADAPT_* with its defaults (PAS_MAXI = T_s/20).
For the adaptive schemes a "step" is an accepted step (its rejected attempts and extra
evaluations are inside the figure); the evaluations per step are shown beside it.
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from ressort.numerics.cases import chain_problem, seed_problem
from ressort.numerics.driver import integrate
from ressort.numerics.schemes.setup import SchemeSettings
from ressort.numerics.timestep import problem_limit_period

MIN_SECONDS = 0.25
SEED_MAX_STEPS = 200_000  # the seed deck's 2 s at PAS = 1e-5 s
CHAIN_MAX_STEPS = 1 << 30
SCHEMES = ("EULER", "NEWMARK", "DEVOGE", "RUNGE_KUTTA_54", "RUNGE_KUTTA_32",
           "ADAPT_ORDRE2", "ADAPT_ORDRE1")


def accepts(scheme: str, problem) -> bool:
    if scheme == "NEWMARK":
        return not problem.chocs
    if scheme in ("DEVOGE", "RUNGE_KUTTA_54", "RUNGE_KUTTA_32"):
        return not problem.has_fluid
    return True


def settings(scheme: str, problem) -> SchemeSettings:
    return SchemeSettings(scheme=scheme, t_end=problem.t0 + problem.n_steps * problem.dt,
                          tolerance=1.0e-6, limit_period=problem_limit_period(problem),
                          dt_max=problem.dt if scheme.startswith("RUNGE") else None)


def run_once(scheme: str, problem, chosen: SchemeSettings | None) -> tuple[float, int, int]:
    """(seconds, accepted steps, evaluations) of one run."""
    started = time.perf_counter()
    summary = integrate(problem, lambda chunk: None, chosen)
    if scheme == "EULER":  # (its fixed point's iterations are not what is compared)
        return time.perf_counter() - started, summary.steps_done, summary.steps_done
    return time.perf_counter() - started, summary.steps_done, summary.evaluations


def measure(scheme: str, problem, max_steps: int) -> tuple[float, float]:
    """(ns per step, evaluations per step).

    The span is doubled until a run lasts at least ``MIN_SECONDS`` or reaches
    ``max_steps`` (the seed's fluid-film fixed point stops converging near t = 6 s, so
    its span stays within the seed deck's 2 s); a shorter run is then repeated until the
    repeats last ``MIN_SECONDS``. The figure is the best of three such timings minus the
    fixed cost of a run (preparing the scheme, allocating the buffers), itself the best
    of three runs of one step.
    """
    def best(case, repeats: int = 1) -> tuple[float, int, int]:
        chosen = None if scheme == "EULER" else settings(scheme, case)
        run_once(scheme, case, chosen)  # load the compiled code, warm the caches

        def repeated() -> tuple[float, int, int]:
            runs = [run_once(scheme, case, chosen) for _ in range(repeats)]
            return (sum(r[0] for r in runs), sum(r[1] for r in runs),
                    sum(r[2] for r in runs))
        return min((repeated() for _ in range(3)), key=lambda r: r[0])

    fixed = best(dataclasses.replace(problem, n_steps=1))[0]
    case = problem
    while True:
        seconds, steps, evaluations = best(case)
        if seconds >= MIN_SECONDS or 2 * case.n_steps > max_steps:
            break
        case = dataclasses.replace(case, n_steps=2 * case.n_steps)
    repeats = 1
    if seconds < MIN_SECONDS:
        repeats = int(np.ceil(MIN_SECONDS / max(seconds, 1e-6)))
        seconds, steps, evaluations = best(case, repeats)
    return max(seconds - repeats * fixed, 0.0) / max(steps, 1) * 1e9, \
        evaluations / max(steps, 1)


def dry(problem):
    return dataclasses.replace(problem, chocs=[dataclasses.replace(c, fluid=False,
                                                                   coulomb=0.3)
                                               for c in problem.chocs])


def cases(quick: bool):
    scale = 0.2 if quick else 1.0
    seed_steps = int(20_000 * scale)
    table = np.arange(0.0, 400.0, 0.0025)  # the seed's table, long enough for any span
    seed = seed_problem(1, t_end=seed_steps * 1e-5, abscissae=table)
    yield "seed: 1 mode, 1 fluid choc", seed, SEED_MAX_STEPS
    yield "seed without its choc", dataclasses.replace(seed, chocs=[]), SEED_MAX_STEPS
    for modes in (10, 100):
        steps = max(500, int(scale * 100_000 / modes))
        yield f"{modes} modes, no choc", chain_problem(modes, 0, n_steps=steps), CHAIN_MAX_STEPS
        for chocs in (1, 10):
            steps = max(500, int(scale * 200_000 / (modes * (1 + chocs))))
            fluid = chain_problem(modes, chocs, n_steps=steps)
            yield f"{modes} modes, {chocs} dry chocs", dry(fluid), CHAIN_MAX_STEPS
            yield f"{modes} modes, {chocs} fluid chocs", fluid, CHAIN_MAX_STEPS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps (a smoke run)")
    quick = parser.parse_args().quick
    print("ns per step (evaluations of the accelerations per step in brackets)")
    print(f"{'case':28s}" + "".join(f"{s:>18s}" for s in SCHEMES))
    for label, problem, max_steps in cases(quick):
        cells = []
        for scheme in SCHEMES:
            if not accepts(scheme, problem):
                cells.append(f"{'-':>18s}")
                continue
            ns, evaluations = measure(scheme, problem, max_steps)
            text = f"{ns:8.0f}" + ("" if scheme in ("EULER",) else f" ({evaluations:4.1f})")
            cells.append(f"{text:>18s}")
        print(f"{label:28s}" + "".join(cells), flush=True)


if __name__ == "__main__":
    main()
