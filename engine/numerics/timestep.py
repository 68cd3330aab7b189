"""Time-step check VERI_PAS (fluid_film.md §6b).

Explicit schemes are stable only for steps well below the shortest period of the
system, and a stiff choc adds its own, much shorter, period. The reference code
computes a limit period before integrating:

    T_s = min( min_j 2π/ω_j ,  min_{choc, K, node, c, j} 2π / √(ω_j² + K Φ[c, j]²/m_j) )

with K over RIGI_NOR and RIGI_TAN of every choc (when non-zero), c over DX, DY, DZ of
node 1 (and node 2 for the BI_* obstacles), j over the modes with ω_j ≠ 0. The
admissible step is T_s/20 for EULER, T_s/10 for NEWMARK and DEVOGE. What to do when
PAS is larger (error with VERI_PAS='OUI', warning otherwise) is the command layer's
decision: this module only computes the numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .problem import TransientProblem

STEP_FRACTION = {"EULER": 20.0, "NEWMARK": 10.0, "DEVOGE": 10.0,
                 "ADAPT_ORDRE1": 20.0, "ADAPT_ORDRE2": 20.0}


@dataclass(frozen=True)
class StepLimit:
    limit_period: float  # T_s (inf when nothing limits the step)
    admissible_step: float  # T_s / fraction for the scheme
    fraction: float

    def accepts(self, dt: float) -> bool:
        return dt <= self.admissible_step


def limit_period(omega2: np.ndarray, mass: np.ndarray,
                 chocs: list[tuple[np.ndarray, float]]) -> float:
    """T_s from the modal data and, per choc node, (Φ (3, n), stiffness K).

    ``chocs`` lists one entry per (choc, node, K): the node's modal displacements and
    one non-zero stiffness (RIGI_NOR or RIGI_TAN). An unstable mode (ω² < 0) limits
    the step by its growth rate √|ω²| as a stable one does by its pulsation.
    """
    omega2 = np.asarray(omega2, dtype=np.float64)
    mass = np.asarray(mass, dtype=np.float64)
    active = omega2 != 0.0
    period = math.inf
    for w2 in omega2[active]:
        period = min(period, 2.0 * math.pi / math.sqrt(abs(w2)))
    for phi, stiffness in chocs:
        if stiffness == 0.0:
            continue
        phi = np.asarray(phi, dtype=np.float64)
        for j in np.flatnonzero(active):
            for c in range(3):
                w2 = omega2[j] + stiffness * phi[c, j] * phi[c, j] / mass[j]
                if w2 != 0.0:
                    period = min(period, 2.0 * math.pi / math.sqrt(abs(w2)))
    return period


def problem_limit_period(problem: TransientProblem) -> float:
    """T_s of a ``TransientProblem`` (diagonal terms for full matrices)."""
    mass = np.asarray(problem.mass, dtype=np.float64)
    stiffness = np.asarray(problem.stiffness, dtype=np.float64)
    if mass.ndim == 2:
        mass = np.diag(mass)
    if stiffness.ndim == 2:
        stiffness = np.diag(stiffness)
    omega2 = stiffness / mass
    nodes: list[tuple[np.ndarray, float]] = []
    for choc in problem.chocs:
        shapes = [choc.phi1] + ([choc.phi2] if choc.two_nodes and choc.phi2 is not None else [])
        for stiffness_value in (choc.rigi_nor, choc.rigi_tan):
            if stiffness_value != 0.0:
                nodes.extend((phi, float(stiffness_value)) for phi in shapes)
    return limit_period(omega2, mass, nodes)


def step_limit(problem: TransientProblem, scheme: str = "EULER") -> StepLimit:
    """Limit period and admissible step of ``problem`` for ``scheme``."""
    fraction = STEP_FRACTION.get(scheme.upper(), 20.0)
    period = problem_limit_period(problem)
    return StepLimit(period, period / fraction, fraction)


def admissible_step(problem: TransientProblem, scheme: str = "EULER") -> tuple[float, float]:
    """(T_s, admissible step) of ``problem`` — the two numbers VERI_PAS compares PAS to."""
    limit = step_limit(problem, scheme)
    return limit.limit_period, limit.admissible_step
