"""The seed SDND111, integrated by the compiled kernel, against the reference code's
printed values (fluid_film.md §7) — and its time-step check (§6b)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ressort.numerics.cases import list_by_additions, list_by_products, seed_problem
from ressort.numerics.driver import run_in_memory
from ressort.numerics.kernel import compiled_available
from ressort.numerics.timestep import admissible_step, step_limit

# (instant, VALE_CALC, relative tolerance): 1e-6 for the values printed with 9 digits,
# 1e-5 for the two printed with 6 digits only.
SEED_VALUES = {
    1: [(0.13, -3.54283e-3, 1e-5), (0.2684, 5.96577600e-3, 1e-6),
        (0.3902, -3.78001303e-3, 1e-6), (0.531, 5.61641064e-3, 1e-6)],
    2: [(0.1282, -3.71527e-3, 1e-5), (0.2651, 5.20064730e-3, 1e-6),
        (0.3876, -3.99033891e-3, 1e-6), (0.5263, 4.64596821e-3, 1e-6)],
}


@pytest.fixture(scope="module")
def seed_runs():
    return {run: run_in_memory(seed_problem(run)) for run in (1, 2)}


def test_the_compiled_kernel_is_used():
    assert compiled_available()


@pytest.mark.parametrize("run", [1, 2])
def test_seed_matches_the_reference_printed_values(seed_runs, run):
    result = seed_runs[run]
    assert result.summary.compiled and result.summary.completed
    assert result.summary.steps_done == 200_000
    for instant, expected, tolerance in SEED_VALUES[run]:
        dx_no1 = result.displacement_at([instant], shape=np.array([1.0]))[0]
        assert dx_no1 == pytest.approx(expected, rel=tolerance), instant


def test_seed_first_instants_within_the_deck_tole_machine(seed_runs):
    """The public deck checks t = 0.13 (run 1) against −3.5435e-3 and t = 0.1282 (run 2)
    against −3.71678e-3, both with TOLE_MACHINE = 1e-3."""
    run1 = seed_runs[1].displacement_at([0.13])[0]
    run2 = seed_runs[2].displacement_at([0.1282])[0]
    assert abs(run1 - -3.5435e-3) / 3.5435e-3 < 1e-3
    assert abs(run2 - -3.71678e-3) / 3.71678e-3 < 1e-3


def test_seed_archive_layout(seed_runs):
    result = seed_runs[1]
    assert result.t.shape == (20_001,)
    assert result.order[0] == 0 and result.order[-1] == 200_000
    assert np.all(np.diff(result.order) == 10)
    accumulated = 0.0  # EULER adds its step to its time, 200 000 times
    for _ in range(200_000):
        accumulated += 1.0e-5
    assert result.t[-1] == accumulated and accumulated == pytest.approx(2.0, abs=1e-10)
    # the wall is 5 mm away and the film never lets the mass touch it
    assert result.choc[:, 0, 1].min() > 0.0
    assert result.choc[0, 0, 1] == pytest.approx(0.005, rel=1e-12)


def test_seed_does_not_depend_on_how_the_abscissae_are_built():
    """DEFI_LIST_REEL adds the step repeatedly; start + i·step gives the same figures
    to far better than the tolerances (the two lists differ by a few ulps)."""
    added = list_by_additions(0.0, 8.1, 0.0025)
    multiplied = list_by_products(0.0, 8.1, 0.0025)
    assert added.shape == multiplied.shape == (3241,)
    assert added[-1] == multiplied[-1] == 8.1
    assert np.max(np.abs(added - multiplied)) < 1e-12
    short = {"t_end": 0.3}
    a = run_in_memory(seed_problem(1, abscissae=added, **short)).displacement_at([0.2684])[0]
    b = run_in_memory(seed_problem(1, abscissae=multiplied, **short)).displacement_at([0.2684])[0]
    assert a == pytest.approx(b, rel=1e-12)


def test_seed_time_step_check():
    limit = step_limit(seed_problem(1), "EULER")
    omega_contact = math.sqrt(24674.0 / 25.0 + 2.0e10 / 25.0)
    assert limit.limit_period == pytest.approx(2.0 * math.pi / omega_contact, rel=1e-12)
    assert limit.admissible_step == pytest.approx(1.11e-5, rel=1e-3)
    assert limit.accepts(1.0e-5)
    assert not limit.accepts(2.0e-5)
    assert admissible_step(seed_problem(1)) == (limit.limit_period, limit.admissible_step)
    assert step_limit(seed_problem(1), "NEWMARK").admissible_step == pytest.approx(
        limit.limit_period / 10.0)
