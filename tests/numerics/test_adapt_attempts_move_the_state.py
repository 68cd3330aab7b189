"""ADAPT's rejected attempts move the choc history, as the reference's (longtail_nonlinear.md
§2.4 and trap 1: one global friction memory, one trial save array, never rolled back;
sdnd104a's wear power under ADAPT_ORDRE2 depends on it).

A block slides slowly to a stop on a preloaded wall; ADAPT's first step from PAS = 1 ms
is rejected several times. The expectation is written out here from the scheme's text
(adaptive.md: each attempt's predicted state from the same (q, v, a), its step divided by
COEF_DIVI_PAS after each rejection) and the force evaluation alone: the history after the
step is what the attempts, applied one after the other, leave. The same attempts applied
each to the history of the step's start would leave another history: the test tells the
two apart.
"""

from __future__ import annotations

import math

import numpy as np

from ressort.numerics import layout as L
from ressort.numerics._jit import interpreted_module
from ressort.numerics.kernel import scheme_kernels
from ressort.numerics.kernel_arrays import allocate
from ressort.numerics.problem import Choc, Excitation, TransientProblem, initial_state
from ressort.numerics.schemes import codes as S
from ressort.numerics.schemes.setup import SchemeSettings, prepare

KN, KT, MU, G, GAP = 1.0e6, 1.0e6, 0.3, 9.81, 0.01
V0 = 2.0e-3  # stops in V0/(MU G) = 0.7 ms: the first attempts see the velocity reversed
CT = 3.0e3


def sliding_block() -> TransientProblem:
    wall = Choc("PLAN_Y", phi1=np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]),
                frame=np.eye(3), x1=np.zeros(3), jeu=GAP, rigi_nor=KN,
                amor_nor=2.0 * math.sqrt(KN), rigi_tan=KT, amor_tan=CT, coulomb=MU)
    weight = Excitation(np.array([0.0, G]), coef=1.0)
    return TransientProblem(np.ones(2), np.zeros(2), np.zeros(2), 0.0, 1.0e-3, 10,
                            excitations=[weight], chocs=[wall],
                            q0=np.array([0.0, GAP + G / KN]), v0=np.array([V0, 0.0]))


def test_every_attempt_of_a_step_moves_the_friction_memory() -> None:
    problem = sliding_block()
    settings = SchemeSettings(scheme="ADAPT_ORDRE2", t_end=problem.t0 + 10 * problem.dt,
                              dt_max=problem.dt)
    constants = prepare(problem, settings)
    module = scheme_kernels("ADAPT_ORDRE2", interpreted=True)
    state, work, archive = allocate(*initial_state(problem), 1, 64)
    arrays = problem.arrays
    module.advance(arrays, constants, state, work, archive, 0, 1)  # the start only
    q, v, a = state.q.copy(), state.v.copy(), state.a.copy()
    start = state.chocs.copy()
    module.advance(arrays, constants, state, work, archive, 1, 1)  # one step
    rejected = int(state.progress[S.P_REJECTED])
    assert 2 <= rejected < settings.max_reductions  # not accepted by NMAX_ITER_PAS

    evaluation = interpreted_module("evaluation")
    fext, a_out = np.zeros(2), np.zeros(2)

    steps = [problem.dt]  # each rejection divides the step by COEF_DIVI_PAS
    for _ in range(rejected):
        steps.append(steps[-1] / settings.coef_divi)

    def attempt(k: int, history: np.ndarray) -> np.ndarray:
        """The history after attempt k applied to ``history``."""
        dt2 = steps[k]
        v2 = v + a * (0.5 * dt2)  # pas1 = (dt1 + dt2)/2, dt1 = 0 on the first step
        q2 = q + dt2 * v2
        vp2 = v2 + (0.5 * dt2) * a
        evaluation.excitation_force(problem.t0 + dt2, arrays, fext)
        chocs = history.copy()
        evaluation.evaluate(arrays, arrays.modal_diag, arrays.modal_full, q2, vp2, a, fext,
                            chocs, work, a_out)
        return work.trial.copy()

    history = start
    for k in range(rejected + 1):
        history = attempt(k, history)
    assert np.array_equal(state.chocs, history)
    rolled_back = attempt(rejected, start)
    assert not np.array_equal(state.chocs, rolled_back)
    # what tells them apart: rejected attempts saw the block reversed and slid back
    # (their sliding force is the preload of the stick spring), so the accepted one,
    # reversed with respect to them, sticks, where from the step's start it slides on
    assert state.chocs[0, L.S_STICK] != rolled_back[0, L.S_STICK]
