"""RUNGE_KUTTA_54 / 32 of the 2015 driver (dialect_modern.md §2.4, §2.9) against
independent expectations, on an undamped oscillator (m = 4, k = 400, ω = 10 rad/s)
released from q0 = 1 at rest: the exact motion is cos ωt.

- PAS_MINI = PAS_MAXI switches the error control off: a fixed-step Dormand–Prince 5 /
  Bogacki–Shampine 3 solution, within its order's error of cos ωt, its records on the
  step grid, and an archive instant off the grid is landed on exactly by a cut step;
- adaptive with the 2015 default TOLERANCE (1e-5): within a few τ of cos ωt, with more
  steps than the 2013 driver's default (1e-3) takes on the same problem.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from ressort.numerics.driver import run_in_memory
from ressort.numerics.problem import TransientProblem
from ressort.numerics.schemes.setup import SchemeSettings

M, K, H = 4.0, 400.0, 1.0e-3
OMEGA = math.sqrt(K / M)


def oscillator(t_end: float, archive_every: int = 1) -> TransientProblem:
    return TransientProblem(mass=np.array([M]), stiffness=np.array([K]),
                            damping=np.zeros(1), t0=0.0, dt=H,
                            n_steps=int(round(t_end / H)), archive_every=archive_every,
                            q0=np.array([1.0]), v0=np.array([0.0]))


def settings(scheme: str, t_end: float, era_2015: bool = True, **extra) -> SchemeSettings:
    instants = extra.pop("instants", None)
    chosen = SchemeSettings(scheme=scheme, t_end=t_end, driver_2015=era_2015, **extra)
    if instants is not None:
        chosen.extra["instants"] = np.asarray(instants, dtype=float)
    return chosen


@pytest.mark.parametrize(("scheme", "bound"), [("RUNGE_KUTTA_54", 1.0e-10),
                                               ("RUNGE_KUTTA_32", 1.0e-5)])
def test_fixed_step_follows_the_exact_motion_to_the_order_of_the_pair(scheme: str,
                                                                      bound: float) -> None:
    result = run_in_memory(oscillator(1.0, archive_every=50),
                           settings(scheme, 1.0, tolerance=1.0e-5, dt_min=H, dt_max=H))
    assert result.summary.rejected == 0 and result.summary.steps_done == 1000
    assert list(result.order) == list(range(0, 1001, 50))
    np.testing.assert_allclose(result.t, np.arange(0, 1001, 50) * H, rtol=0.0, atol=1e-12)
    error = np.max(np.abs(result.q[:, 0] - np.cos(OMEGA * result.t)))
    assert error < bound
    assert error > bound / 1.0e4  # an approximation, not the closed form copied


def test_an_archive_instant_off_the_grid_is_landed_on_by_a_cut_step() -> None:
    result = run_in_memory(oscillator(0.1, archive_every=10 ** 8),
                           settings("RUNGE_KUTTA_54", 0.1, dt_min=H, dt_max=H,
                                    instants=[0.0504]))
    # fixed step: after the cut the driver goes back to PAS (not adaptive, C4)
    assert list(result.order) == [0, 51, 101]
    np.testing.assert_allclose(result.t, [0.0, 0.0504, 0.1], rtol=0.0, atol=1.0e-14)
    np.testing.assert_allclose(result.q[:, 0], np.cos(OMEGA * result.t), atol=1.0e-11)
    np.testing.assert_allclose(result.dt[1:], [0.0004, H], rtol=1.0e-9)


def test_adaptive_meets_the_2015_tolerance_with_more_steps_than_2013() -> None:
    problem = oscillator(1.0)
    new = run_in_memory(problem, settings("RUNGE_KUTTA_54", 1.0, tolerance=1.0e-5))
    old = run_in_memory(problem, settings("RUNGE_KUTTA_54", 1.0, era_2015=False,
                                          tolerance=1.0e-3))
    assert new.t[-1] == pytest.approx(1.0, abs=1.0e-12)
    assert np.max(np.abs(new.q[:, 0] - np.cos(OMEGA * new.t))) < 5.0e-5
    assert new.summary.steps_done > old.summary.steps_done
    assert len(np.unique(np.round(np.diff(new.t), 12))) > 1  # the step did adapt
