"""Per-step cost follows the coupling: full (PLEIN) matrices that are in fact diagonal
cost what diagonal storage costs, not n² per evaluation.

Run: ``python -m bench.coupling_bench [modes]``. The same chain of ``modes`` modes (no
choc, a harmonic force) three ways, timed in turns: diagonal storage; full storage of
the same diagonal matrices (the kernel detects it: ``layout.MATRICES_FULL_DIAGONAL``);
and the same full matrices forced through the n² path, as before that detection (per
step: the time loop's own clock, best of 3). The
diagonal-in-full path must give the n² path's numbers bit for bit (checked here).
Not a test: the figures depend on the machine.
"""

from __future__ import annotations

import dataclasses
import sys
import time

import numpy as np

from ressort.numerics import layout as L
from ressort.numerics import problem as problem_module
from ressort.numerics.cases import chain_problem
from ressort.numerics.driver import run_in_memory
from ressort.numerics.problem import TransientProblem, pack


def _n2_packing(problem: TransientProblem):
    """The problem's packing with its (diagonal) full matrices on the n² path."""
    data = pack(problem)
    matrices = np.stack([np.diag(d) for d in data.modal_full[:, 0, :]])
    return data._replace(full=L.MATRICES_FULL, modal_full=matrices)


def _problem(modes: int, steps: int, full: bool, n2: bool = False) -> TransientProblem:
    """The chain, in diagonal or full storage; ``n2``: the full storage packed for the
    n² path (a problem is packed when it is built: the packing is swapped meanwhile)."""
    base = chain_problem(modes, 0, n_steps=steps, archive_every=steps)
    if not full:
        return base
    matrices = {name: np.diag(getattr(base, name)) for name in ("mass", "stiffness", "damping")}
    if not n2:
        return dataclasses.replace(base, **matrices)
    problem_module.pack = _n2_packing
    try:
        return dataclasses.replace(base, **matrices)
    finally:
        problem_module.pack = pack


def _run(problem: TransientProblem):
    started = time.perf_counter()
    result = run_in_memory(problem, interpreted=False)
    return time.perf_counter() - started, result


def main(argv: list[str]) -> int:
    modes = int(argv[0]) if argv else 1000
    steps = 20_000
    _run(_problem(modes, 10, True, n2=True))  # compile / load
    _run(_problem(modes, 10, True))
    _, fast = _run(_problem(modes, steps, True))
    _, slow = _run(_problem(modes, 200, True, n2=True))
    _, fast_short = _run(_problem(modes, 200, True))
    if not all(np.array_equal(getattr(fast_short, k), getattr(slow, k)) for k in "qva"):
        raise SystemExit("the diagonal path does not reproduce the n² path")
    # per step: the driver's own clock (``RunSummary.seconds``: the time loop, without
    # the packing and the inverse of the full mass matrix), best of 3
    def per_step(full: bool, n2: bool, count: int) -> float:
        return _run(_problem(modes, count, full, n2))[1].summary.seconds / count

    times: dict[str, list[float]] = {"diag": [], "full-diag": [], "n2": []}
    for _ in range(3):
        times["diag"].append(per_step(False, False, steps))
        times["full-diag"].append(per_step(True, False, steps))
        times["n2"].append(per_step(True, True, 200))
    diag, full_diag, n2 = (min(times[k]) * 1e6 for k in ("diag", "full-diag",
                                                                       "n2"))
    print(f"{modes} modes, no choc: diagonal storage {diag:.1f} µs/step, full storage of "
          f"diagonal matrices {full_diag:.1f} µs/step ({full_diag / diag:.2f}× diagonal; "
          f"bit-identical to the n² path), n² path {n2:.0f} µs/step "
          f"({n2 / full_diag:.0f}× slower)")
    del fast
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
