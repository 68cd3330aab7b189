"""The time schemes of the registry (engine/numerics/schemes): compiled kernel equals its
plain-Python twin bit for bit and chunking changes nothing (EULER among them); each
scheme other than EULER reaches its closed form with its order of accuracy, the
reference's quirks are there, bad input fails cleanly."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ressort.numerics import layout as L
from ressort.numerics.cases import mixed_problem, seed_problem
from ressort.numerics.driver import integrate, run_in_memory
from ressort.numerics.errors import ProblemError, StepTooSmall
from ressort.numerics.kernel import is_compiled, scheme_kernels
from ressort.numerics.problem import Excitation, TransientProblem
from ressort.numerics.schemes.registry import SCHEMES
from ressort.numerics.schemes.setup import SchemeSettings, archive_slots
from ressort.numerics.timestep import problem_limit_period

FIELDS = ("t", "order", "dt", "q", "v", "a", "choc")
OMEGA = 2.0 * math.pi  # 1 Hz
MASS = 2.0
STIFFNESS = MASS * OMEGA * OMEGA


def assert_identical(first, second):
    for name in FIELDS:
        x, y = getattr(first, name), getattr(second, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y), f"{name}: max difference {np.max(np.abs(x - y))}"
    for name in ("steps_done", "rejected", "evaluations", "rows"):
        assert getattr(first.summary, name) == getattr(second.summary, name), name


def oscillator(dt: float, t_end: float = 1.0, xi: float = 0.0, v0: float = 0.0,
               load: float = 1.0) -> TransientProblem:
    """m q'' + 2 ξ ω m q' + k q = load (a step from t = 0), from q = 0, q' = v0."""
    return TransientProblem(
        mass=np.array([MASS]), stiffness=np.array([STIFFNESS]),
        damping=np.array([2.0 * xi * OMEGA * MASS]), t0=0.0, dt=dt,
        n_steps=int(math.floor(t_end / dt + 0.5)),
        excitations=[Excitation(vector=np.array([load]))], v0=np.array([v0]))


def settings(scheme: str, problem: TransientProblem, xi: float = 0.0, **extra) -> SchemeSettings:
    t_end = problem.t0 + problem.n_steps * problem.dt
    return SchemeSettings(scheme=scheme, t_end=t_end, reduced_damping=np.array([xi] *
                          problem.n_modes), limit_period=problem_limit_period(problem), **extra)


def step_response(t, xi: float = 0.0, load: float = 1.0):
    wd = OMEGA * math.sqrt(1.0 - xi * xi)
    return load / STIFFNESS * (1.0 - np.exp(-xi * OMEGA * t) * (
        np.cos(wd * t) + xi * OMEGA / wd * np.sin(wd * t)))


FIXED_STEP = {  # settings making every scheme run with the fixed step PAS
    "NEWMARK": {}, "DEVOGE": {},
    "RUNGE_KUTTA_54": {"tolerance": 1.0e6}, "RUNGE_KUTTA_32": {"tolerance": 1.0e6},
    "ADAPT_ORDRE2": {}, "ADAPT_ORDRE1": {},
}


def fixed_step_run(scheme: str, dt: float, xi: float):
    problem = oscillator(dt, xi=xi)
    extra = dict(FIXED_STEP[scheme])
    if scheme.startswith(("ADAPT", "RUNGE")):
        extra["dt_max"] = dt
    if scheme.startswith("ADAPT"):
        extra["points_per_period"] = 1  # the apparent frequency never cuts the step
    return run_in_memory(problem, settings(scheme, problem, xi, **extra))


# ----------------------------------------------------------------------------- twins


def test_every_scheme_has_a_compiled_kernel_and_a_plain_python_twin():
    for scheme in SCHEMES:
        compiled, twin = scheme_kernels(scheme, False), scheme_kernels(scheme, True)
        assert is_compiled(compiled.advance) and not is_compiled(twin.advance)
        assert compiled.__file__ == twin.__file__  # the very same source


@pytest.mark.parametrize("scheme", SCHEMES)
def test_twin_equals_kernel_on_a_damped_oscillator(scheme):
    problem = oscillator(2.0e-3, xi=0.05, v0=0.3)
    chosen = settings(scheme, problem, 0.05, dt_max=5.0e-3, tolerance=1.0e-7)
    assert_identical(run_in_memory(problem, chosen),
                     run_in_memory(problem, chosen, interpreted=True))


def dry(problem: TransientProblem) -> TransientProblem:
    """The mixed case without its fluid film (RUNGE_KUTTA and DEVOGE refuse films)."""
    chocs = [dataclasses.replace(c, fluid=False) for c in problem.chocs]
    return dataclasses.replace(problem, chocs=chocs)


@pytest.mark.parametrize("scheme", ["DEVOGE", "RUNGE_KUTTA_54", "RUNGE_KUTTA_32",
                                    "ADAPT_ORDRE2", "ADAPT_ORDRE1"])
def test_twin_equals_kernel_with_chocs_and_friction(scheme):
    base = mixed_problem(n_steps=600)
    problem = base if scheme.startswith("ADAPT") else dry(base)
    chosen = settings(scheme, problem, dt_max=1.0e-4, tolerance=1.0e-5)
    compiled = run_in_memory(problem, chosen)
    assert_identical(compiled, run_in_memory(problem, chosen, interpreted=True))
    assert np.all(compiled.choc[:, :, L.O_FORCE_NORMAL].max(axis=0)[1:] > 0.0)  # contacts


@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("chunk_rows, steps_per_call", [(1, None), (7, 13), (3, 1)])
def test_chunked_equals_single_pass(scheme, chunk_rows, steps_per_call):
    problem = dataclasses.replace(oscillator(5.0e-3, xi=0.02, v0=0.1), archive_every=3)
    chosen = settings(scheme, problem, 0.02, dt_max=1.0e-2, tolerance=1.0e-6, pas_arch=2)
    assert_identical(run_in_memory(problem, chosen, chunk_rows=10_000),
                     run_in_memory(problem, chosen, chunk_rows=chunk_rows,
                                   steps_per_call=steps_per_call))


# ----------------------------------------------------------------------------- accuracy

ORDERS = [  # scheme, ξ, steps, expected order
    ("NEWMARK", 0.0, (0.02, 0.01), 2.0),
    ("NEWMARK", 0.05, (0.02, 0.01), 2.0),
    ("DEVOGE", 0.0, (0.04, 0.02), 4.0),
    ("DEVOGE", 0.2, (0.01, 0.005), 3.0),  # schemes.md §3.4: 3 with damping
    ("RUNGE_KUTTA_54", 0.05, (0.1, 0.05), 5.0),
    ("RUNGE_KUTTA_32", 0.05, (0.04, 0.02), 3.0),
    ("ADAPT_ORDRE2", 0.0, (0.02, 0.01), 2.0),
    ("ADAPT_ORDRE2", 0.05, (0.02, 0.01), 2.0),
    ("ADAPT_ORDRE1", 0.05, (0.02, 0.01), 1.0),
]


@pytest.mark.parametrize("scheme, xi, steps, order", ORDERS,
                         ids=[f"{s}-xi{x}" for s, x, _, _ in ORDERS])
def test_observed_order_of_accuracy(scheme, xi, steps, order):
    errors = []
    for dt in steps:
        run = fixed_step_run(scheme, dt, xi)
        assert run.t[-1] == pytest.approx(1.0, abs=1e-12)
        assert np.allclose(np.diff(run.t[1:-1]), dt, rtol=1e-6)  # a fixed step indeed
        errors.append(np.max(np.abs(run.q[:, 0] - step_response(run.t, xi))))
    observed = math.log(errors[0] / errors[1]) / math.log(steps[0] / steps[1])
    assert observed == pytest.approx(order, abs=0.3), (errors, observed)


@pytest.mark.parametrize("scheme", ["RUNGE_KUTTA_54", "RUNGE_KUTTA_32"])
def test_runge_kutta_meets_its_tolerance_with_fewer_steps_when_looser(scheme):
    counts = []
    for tol in (1.0e-4, 1.0e-8):
        problem = oscillator(1.0e-3, xi=0.05)
        run = run_in_memory(problem, settings(scheme, problem, 0.05, tolerance=tol))
        error = np.max(np.abs(run.q[:, 0] - step_response(run.t, 0.05))) * STIFFNESS
        assert error < 200 * tol
        assert run.summary.rows == run.summary.steps_done + 1  # every accepted step stored
        assert np.allclose(np.cumsum(run.dt[1:]), run.t[1:] - run.t[0], rtol=1e-12)
        counts.append(run.summary.steps_done)
    assert counts[0] < counts[1]


def test_adaptive_step_follows_the_apparent_frequency():
    """Without PAS_MAXI, ADAPT_ORDRE2 settles at NB_POIN_PERIODE points per period
    (err = nper·f·dt ≈ 1 for f = 1 Hz: dt ≈ 1/50 s) and archives every T_s/20."""
    problem = oscillator(1.0e-3, t_end=3.0)
    run = run_in_memory(problem, settings("ADAPT_ORDRE2", problem))
    assert problem_limit_period(problem) == pytest.approx(1.0)
    assert run.summary.steps_done < 250  # far fewer than 3000 steps of 1 ms
    assert 0.01 < np.median(run.dt[1:]) <= 0.02 + 1e-12
    assert len(run.t) == archive_slots(0.0, 3.0, 0.05) == 61
    assert run.t[-1] == pytest.approx(3.0, abs=1e-12)
    assert np.max(np.abs(run.q[:, 0] - step_response(run.t))) < 0.01 * 2.0 / STIFFNESS


# ----------------------------------------------------------------------------- quirks


def test_newmark_a5_term_lacks_the_mass_on_the_diagonal_path():
    """schemes.md §2.5: q_new = (F + x1 v + a3 m a + a5 c a + x2 q)/x3 with c = 2ξω."""
    m, k, xi, h, beta, gamma = 3.0, 300.0, 0.1, 0.01, 0.3025, 0.6
    problem = TransientProblem(mass=np.array([m]), stiffness=np.array([k]),
                               damping=np.zeros(1), t0=0.0, dt=h, n_steps=1,
                               excitations=[Excitation(vector=np.array([2.0]))],
                               v0=np.array([0.5]))
    run = run_in_memory(problem, settings("NEWMARK", problem, xi, beta=beta,
                                                 gamma=gamma))
    w2 = k / m
    c = 2.0 * xi * math.sqrt(w2)
    a0 = 2.0 / m - w2 * 0.0 - c * 0.5
    assert run.a[0, 0] == pytest.approx(a0, rel=1e-14)
    b0, b1, b2, b3 = 1 / (beta * h * h), gamma / (beta * h), 1 / (beta * h), 1 / (2 * beta) - 1
    b4, b5 = gamma / beta - 1, h / 2 * (gamma / beta - 2)
    x1, x2 = (b2 + b4 * c) * m, (b0 + b1 * c) * m
    q1 = (2.0 + x1 * 0.5 + b3 * m * a0 + b5 * c * a0 + x2 * 0.0) / (x2 + k)
    assert run.q[1, 0] == pytest.approx(q1, rel=1e-13)
    consistent = (2.0 + x1 * 0.5 + b3 * m * a0 + b5 * c * m * a0) / (x2 + k)
    assert abs(q1 - consistent) > 1e-9 * abs(q1)  # the quirk is visible here


def test_runge_kutta_initial_acceleration_ignores_modal_damping():
    """schemes.md §4.6: a0 = F0/m − ω² q0, without −c v0 (modal damping only)."""
    problem = oscillator(1.0e-3, t_end=0.01, xi=0.2, v0=1.0)
    run = run_in_memory(problem, settings("RUNGE_KUTTA_54", problem, 0.2))
    assert run.a[0, 0] == pytest.approx(1.0 / MASS, rel=1e-14)
    newmark = run_in_memory(problem, settings("NEWMARK", problem, 0.2))
    assert newmark.a[0, 0] == pytest.approx(1.0 / MASS - 2 * 0.2 * OMEGA * 1.0, rel=1e-14)


def test_devoge_accumulates_its_time_by_half_steps():
    problem = oscillator(0.1, t_end=30.0)
    run = run_in_memory(problem, settings("DEVOGE", problem))
    accumulated = 0.0
    for _ in range(problem.n_steps):
        accumulated = accumulated + 0.05
        accumulated = accumulated + 0.05
    assert run.t[-1] == accumulated and run.t[-1] != 30.0
    assert run.summary.evaluations == 2 * problem.n_steps + 1


def test_euler_accumulates_its_time_step_by_step():
    problem = oscillator(0.1, t_end=30.0)
    run = run_in_memory(problem, settings("EULER", problem))
    accumulated, expected = 0.0, [0.0]
    for _ in range(problem.n_steps):
        accumulated = accumulated + 0.1
        expected.append(accumulated)
    assert np.array_equal(run.t, np.array(expected))
    computed = np.arange(problem.n_steps + 1) * 0.1  # t0 + i·dt, which the reference does not use
    assert np.count_nonzero(run.t != computed) > 0


def test_euler_time_does_not_depend_on_where_a_paused_run_resumes():
    problem = oscillator(0.1, t_end=30.0)
    whole = run_in_memory(problem, settings("EULER", problem))
    pieces = run_in_memory(problem, settings("EULER", problem), chunk_rows=7, steps_per_call=3,
                           evaluations_per_call=2)
    assert np.array_equal(whole.t, pieces.t)


def test_full_path_equals_diagonal_path_on_decoupled_matrices():
    omega2 = np.array([40.0, 900.0])
    masses = np.array([2.0, 0.5])
    load = np.array([1.0, -3.0])

    def problem(full: bool) -> TransientProblem:
        shape = np.diag if full else np.asarray
        return TransientProblem(mass=shape(masses), stiffness=shape(masses * omega2),
                                damping=shape(np.zeros(2)), t0=0.0, dt=1e-3, n_steps=500,
                                excitations=[Excitation(vector=load)])

    for scheme in ("NEWMARK", "RUNGE_KUTTA_54", "ADAPT_ORDRE2"):
        runs = []
        for full in (False, True):
            p = problem(full)
            runs.append(run_in_memory(p, settings(
                scheme, p, 0.03, diagonal_mass=not full, dt_max=1e-3)))
        assert np.allclose(runs[0].q, runs[1].q, rtol=1e-9, atol=1e-14), scheme


def test_newmark_matr_amor_on_the_diagonal_path_equals_modal_damping():
    xi = 0.05
    problem = oscillator(1.0e-3, xi=xi)
    modal = run_in_memory(problem, settings("NEWMARK", problem, xi))
    matrix = run_in_memory(problem, settings(
        "NEWMARK", problem, damping_matrix=np.array([[2 * xi * OMEGA * MASS]])))
    assert np.allclose(modal.q, matrix.q, rtol=1e-10, atol=1e-16)


def test_adapt_archives_every_slot_and_fills_the_last_with_the_final_state():
    problem = oscillator(1.0e-3, t_end=0.5)
    run = run_in_memory(problem, settings("ADAPT_ORDRE2", problem, dt_max=1.0e-3,
                                                 pas_arch=10))
    assert len(run.t) == archive_slots(0.0, 0.5, 1.0e-2) == 51
    assert np.all(np.abs(run.t - np.round(run.t, 2)) <= 5.0e-4 + 1e-12)  # nearest step end
    assert run.t[-1] == pytest.approx(0.5)


def test_apparent_frequency_is_the_running_maximum_from_eps():
    """adaptive.md C2: sqrt(max(eps, max_j |Δa_j| / b_j)) / 2π, b_j = max(vmin_j dt, |Δq_j|),
    b_j → eps only at or below the smallest normal number."""
    twin = scheme_kernels("ADAPT_ORDRE2", True)
    q, q2 = np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.5, 2.0])
    a, a2 = np.array([0.0, 0.0, 1.0]), np.array([0.0, 2.0, 4.0])
    vmin = np.array([1.0e-320, 0.1, 1.0])
    ratio = max(2.0 / 0.5, 3.0 / (1.0 * 0.01))  # mode 0: 0/eps, mode 2: b = vmin·dt
    expected = math.sqrt(ratio) / (2.0 * math.pi)
    assert twin.apparent_frequency(q, q2, a, a2, vmin, 0.01) == pytest.approx(expected,
                                                                           rel=1e-15)
    still = np.zeros(3)
    assert twin.apparent_frequency(still, still, still, still, still, 0.01) == \
        math.sqrt(2.220446049250313e-16) / (2.0 * math.pi)


# ----------------------------------------------------------------------------- bad input


def test_newmark_beta_zero_is_refused():
    problem = oscillator(1.0e-3)
    with pytest.raises(ProblemError, match="BETA"):
        run_in_memory(problem, settings("NEWMARK", problem, beta=0.0))


@pytest.mark.parametrize("scheme, extra", [
    ("RUNGE_KUTTA_54", {"tolerance": 1.0e-15, "dt_min": 1.0e-4}),
    ("ADAPT_ORDRE2", {"dt_min": 5.0e-4, "points_per_period": 5_000}),
])
def test_step_below_pas_mini_stops_after_delivering_every_step(scheme, extra):
    problem = oscillator(1.0e-3, xi=0.01, v0=1.0)
    delivered = []
    with pytest.raises(StepTooSmall) as caught:
        integrate(problem, lambda chunk: delivered.append(chunk.t.copy()),
                  settings(scheme, problem, 0.01, **extra))
    failure = caught.value
    assert failure.step <= failure.minimum
    times = np.concatenate(delivered)
    assert times[0] == 0.0 and len(times) >= 1
    assert times[-1] <= failure.t + 1e-15


def test_seed_under_adapt_ordre2_is_close_to_euler_at_a_fine_step():
    """The fluid film under ADAPT_ORDRE2 against EULER at PAS = 1e-6 (0.3 s)."""
    reference = run_in_memory(seed_problem(1, t_end=0.3, dt=1.0e-6, archive_every=100))
    problem = seed_problem(1, t_end=0.3, dt=1.0e-5)
    adapt = run_in_memory(problem, settings("ADAPT_ORDRE2", problem))
    ref = np.interp(adapt.t, reference.t, reference.q[:, 0])
    scale = np.max(np.abs(reference.q[:, 0]))
    assert np.max(np.abs(adapt.q[:, 0] - ref)) < 2.0e-3 * scale
    assert adapt.summary.evaluations > adapt.summary.steps_done  # fixed-point iterations
