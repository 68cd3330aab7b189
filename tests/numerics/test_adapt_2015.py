"""ADAPT_ORDRE2 / ADAPT_ORDRE1 of the 2015 driver (dialect_modern.md §2.4, §2.10, C3, C4)
against independent expectations.

One undamped oscillator (m = 4, k = 400, ω = 10 rad/s) released from q0 = 1 at rest.
With PAS_MAXI = PAS and COEF_MULT_PAS = 1 the step never grows, and the apparent-frequency
error (50 · ω/2π · h ≈ 0.08) never rejects, so the scheme is a recurrence written here:

- ADAPT_ORDRE2: v_mid = v + a·h/2 on the first step, v + a·h after (C3: the centred
  velocity takes the step on entry, not the previous one), q ← q + h·v_mid: the central
  difference q_n = cos nθ, cos θ = 1 − h²ω²/2; the archived velocity is the predicted
  v_mid + (h/2)·a with the acceleration of the step's start;
- ADAPT_ORDRE1: v ← v + h·a, q ← q + h·v from the first step: q_n = cos nθ + B sin nθ,
  B = −(h²ω²/2)/sin θ, the archived velocity v itself.

The driver's archive (§2.4): every PAS_ARCH-th step counted without the sub-steps a cut
adds, the listed instants hit exactly (the step that would pass one is cut, the
remainder is the next step, and the scheme keeps that step as its proposal), and
INST_FIN. Where the eras must agree (a constant step, no rejection, every step
archived) the 2015 records are the 2013 kernel's, on a problem with a striking choc.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ressort.numerics.driver import run_in_memory
from ressort.numerics.errors import ProblemError, StepTooSmall
from ressort.numerics.obstacle_frame import local_frame
from ressort.numerics.problem import Choc, TransientProblem
from ressort.numerics.schemes.setup import SchemeSettings

M, K, H = 4.0, 400.0, 1.0e-3
OMEGA = math.sqrt(K / M)
THETA = math.acos(1.0 - (H * OMEGA) ** 2 / 2.0)


def oscillator(t_end: float, archive_every: int = 1, chocs: list | None = None,
               v0: float = 0.0) -> TransientProblem:
    return TransientProblem(mass=np.array([M]), stiffness=np.array([K]),
                            damping=np.zeros(1), t0=0.0, dt=H,
                            n_steps=int(round(t_end / H)), archive_every=archive_every,
                            chocs=chocs or [], q0=np.array([1.0]), v0=np.array([v0]))


def settings(scheme: str, t_end: float, era_2015: bool = True, **extra) -> SchemeSettings:
    instants = extra.pop("instants", None)
    chosen = SchemeSettings(scheme=scheme, t_end=t_end, dt_max=H, coef_mult=1.0,
                            driver_2015=era_2015, **extra)
    if instants is not None:
        chosen.extra["instants"] = np.asarray(instants, dtype=float)
    return chosen


def test_adapt_ordre2_is_the_central_difference_with_the_predicted_velocity() -> None:
    result = run_in_memory(oscillator(0.5), settings("ADAPT_ORDRE2", 0.5))
    n = np.arange(501)
    exact = np.cos(n * THETA)
    assert result.summary.rejected == 0 and result.summary.steps_done == 500
    assert np.array_equal(result.order, n)
    np.testing.assert_allclose(result.t, n * H, rtol=0.0, atol=1.0e-12)
    np.testing.assert_allclose(result.q[:, 0], exact, rtol=0.0, atol=1.0e-11)
    # the prediction adds half a step of the acceleration of the step's START
    predicted = (exact[1:] - exact[:-1]) / H - (H / 2.0) * OMEGA ** 2 * exact[:-1]
    np.testing.assert_allclose(result.v[1:, 0], predicted, rtol=0.0, atol=1.0e-8)
    np.testing.assert_allclose(result.a[:, 0], -OMEGA ** 2 * exact, rtol=0.0, atol=1.0e-9)


def test_adapt_ordre1_is_the_symplectic_euler_step_from_the_start() -> None:
    result = run_in_memory(oscillator(0.5), settings("ADAPT_ORDRE1", 0.5))
    n = np.arange(501)
    b = -((H * OMEGA) ** 2 / 2.0) / math.sin(THETA)
    exact = np.cos(n * THETA) + b * np.sin(n * THETA)
    np.testing.assert_allclose(result.q[:, 0], exact, rtol=0.0, atol=1.0e-11)
    np.testing.assert_allclose(result.v[1:, 0], (exact[1:] - exact[:-1]) / H, rtol=0.0,
                               atol=1.0e-8)


def symplectic_euler(steps: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """A second computation of ADAPT_ORDRE2 of 2015 with the given steps and no rejection:
    v_mid = v + a·h (a·h/2 on the first step), q ← q + h·v_mid; returns (t, q) after each."""
    q, v, a, t = 1.0, 0.0, -OMEGA ** 2, 0.0
    times, values = [0.0], [1.0]
    for index, h in enumerate(steps):
        v = v + a * (h / 2.0 if index == 0 else h)
        q = q + h * v
        a = -OMEGA ** 2 * q
        t += h
        times.append(t)
        values.append(q)
    return np.array(times), np.array(values)


def test_the_driver_cuts_the_step_at_an_instant_and_keeps_the_remainder_as_its_step() -> None:
    t_end = 0.3
    result = run_in_memory(oscillator(t_end, archive_every=100),
                           settings("ADAPT_ORDRE2", t_end, instants=[0.1235]))
    # 123 steps of 1 ms, the cut step to 0.1235, then the 0.5 ms remainder, which the
    # scheme keeps (COEF_MULT_PAS = 1): 354 steps of 0.5 ms in all to INST_FIN
    steps = [H] * 123 + [0.0005] * 354
    times, values = symplectic_euler(steps)
    # periodic records at (i − 1 cut) ≡ 0 (mod 100), the instant (step 124), INST_FIN
    orders = [0, 100, 124, 201, 301, 401, 477]
    assert list(result.order) == orders
    np.testing.assert_allclose(result.t, [0.0, 0.1, 0.1235, 0.162, 0.212, 0.262, 0.3],
                               rtol=0.0, atol=1.0e-12)
    np.testing.assert_allclose(result.t, times[orders], rtol=0.0, atol=1.0e-12)
    np.testing.assert_allclose(result.q[:, 0], values[orders], rtol=0.0, atol=1.0e-11)
    np.testing.assert_allclose(result.dt[1:], [H, 0.0005, 0.0005, 0.0005, 0.0005, 0.0005])


def test_the_2013_driver_would_use_the_previous_step_in_the_centred_velocity() -> None:
    """After the cut the two eras part (C3): 2013's v_mid = v + a·(h_prev + h)/2."""
    t_end = 0.3
    new = run_in_memory(oscillator(t_end), settings("ADAPT_ORDRE2", t_end,
                                                    instants=[0.1235]))
    steps = [H] * 123 + [0.0005] * 354
    _, values = symplectic_euler(steps)
    np.testing.assert_allclose(new.q[-1, 0], values[-1], rtol=0.0, atol=1.0e-11)
    q, v, a, previous = 1.0, 0.0, -OMEGA ** 2, 0.0
    for h in steps:  # the 2013 recurrence on the same steps
        v = v + a * (previous + h) / 2.0
        q = q + h * v
        a = -OMEGA ** 2 * q
        previous = h
    assert abs(q - values[-1]) > 1.0e-6


def striking_choc(stiffness: float = 4.0e3) -> Choc:
    """A dry BI_PLAN_Z stop between the moving node (1, 0, 0) and a fixed one at the
    origin, 0.2 of clearance along X: an amplitude of 1 strikes it."""
    return Choc("BI_PLAN_Z", phi1=np.array([[1.0], [0.0], [0.0]]),
                frame=local_frame((0.0, 0.0, 1.0), 0.0), x1=np.array([1.0, 0.0, 0.0]),
                phi2=np.zeros((3, 1)), x2=np.zeros(3), dist_1=0.4, dist_2=0.4,
                rigi_nor=stiffness, name="STOP")


@pytest.mark.parametrize("scheme", ["ADAPT_ORDRE2", "ADAPT_ORDRE1"])
def test_both_eras_agree_on_a_constant_step_without_rejection(scheme: str) -> None:
    problem = oscillator(0.6, chocs=[striking_choc()])
    old = run_in_memory(problem, settings(scheme, 0.6, era_2015=False,
                                          points_per_period=5))
    new = run_in_memory(problem, settings(scheme, 0.6, points_per_period=5))
    assert old.summary.rejected == 0 and new.summary.rejected == 0
    assert np.any(new.choc[:, 0, 0] != 0.0)  # the stop was struck
    assert len(old.t) == len(new.t) == 601
    for name in ("t", "q", "v", "a", "choc"):
        np.testing.assert_allclose(getattr(new, name), getattr(old, name), rtol=0.0,
                                   atol=1.0e-12, err_msg=name)


def test_a_step_below_pas_mini_is_fatal() -> None:
    """A stiff stop with PAS_MINI = PAS/2: the error at the strike asks for steps the
    2015 ADAPT refuses below PAS_MINI (ALGORITH5_23) instead of going on."""
    problem = oscillator(0.6, chocs=[striking_choc(4.0e9)])
    with pytest.raises(StepTooSmall) as raised:
        run_in_memory(problem, settings("ADAPT_ORDRE2", 0.6, dt_min=H / 2.0))
    assert 0.0 < raised.value.t < 0.6


def test_archive_instants_outside_the_run_are_refused() -> None:
    with pytest.raises(ProblemError):
        run_in_memory(oscillator(0.1), settings("ADAPT_ORDRE2", 0.1, instants=[0.2]))
