"""Compile every scheme's kernel now: ``python -m ressort.numerics.warm_up`` (install time).

Each scheme of the registry runs a few steps of a small problem it accepts, compiled
(numba's JIT; its on-disk cache keeps the result), so that the first deck using a
scheme does not pay for its compilation, and so that each entry kernel's dispatcher
holds the signatures a deck calls it with — the ones ``aot_build.py`` then compiles
ahead of time. The problems take the paths a deck takes: chocs dry and fluid, every
obstacle type, a table excitation (EULER and the adaptive schemes: ``cases.mixed_problem``;
RUNGE_KUTTA and DEVOGE, which refuse the film, with its chocs dry), and a linear
oscillator for NEWMARK (which refuses chocs).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .cases import mixed_problem
from .driver import integrate
from .problem import Excitation, TransientProblem
from .schemes.registry import SCHEMES
from .schemes.setup import SchemeSettings
from .timestep import problem_limit_period


def warm_up_problem(scheme: str) -> TransientProblem:
    """A small problem ``scheme`` accepts (see the module docstring)."""
    if scheme == "NEWMARK":
        return TransientProblem(mass=np.array([1.0]), stiffness=np.array([100.0]),
                                damping=np.array([0.1]), t0=0.0, dt=1.0e-3, n_steps=4,
                                excitations=[Excitation(vector=np.array([1.0]))])
    problem = mixed_problem(n_steps=4)
    if scheme.startswith(("RUNGE", "DEVOGE")):
        problem = without_film(problem)
    return problem


def without_film(problem: TransientProblem) -> TransientProblem:
    """The problem with every choc dry (the schemes that refuse a fluid film)."""
    return dataclasses.replace(problem, chocs=[dataclasses.replace(c, fluid=False)
                                               for c in problem.chocs])


def warm_up() -> bool:
    """Run every scheme compiled once; returns whether every kernel is compiled (False:
    numba is missing or ``RESSORT_INTERPRETED`` is set, runs are plain Python)."""
    compiled = True
    for scheme in SCHEMES:
        problem = warm_up_problem(scheme)
        settings = SchemeSettings(scheme=scheme, t_end=problem.n_steps * problem.dt,
                                  limit_period=problem_limit_period(problem))
        summary = integrate(problem, lambda chunk: None, settings, interpreted=False)
        compiled = compiled and summary.compiled
    return compiled


if __name__ == "__main__":
    print("time schemes compiled:" if warm_up() else "time schemes run in plain Python:",
          "ready")
