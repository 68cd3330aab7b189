"""Driver and problem description: full (PLEIN) matrices, excitations and their
prolongations, failures delivered after the archive, bad descriptions, the
compiled/interpreted switch."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

from ressort.numerics import _jit
from ressort.numerics import layout as L
from ressort.numerics.cases import seed_choc
from ressort.numerics.driver import integrate, run_in_memory
from ressort.numerics.errors import ExcitationOutOfRange, NonFiniteState, ProblemError
from ressort.numerics.kernel import is_compiled
from ressort.numerics.obstacle_frame import local_frame
from ressort.numerics.problem import Choc, Excitation, TransientProblem

reference_twin = _jit.interpreted_module("evaluation")

M_FULL = np.array([[2.0, 0.3], [0.3, 1.0]])
K_FULL = np.array([[400.0, -100.0], [-100.0, 300.0]])
C_FULL = np.array([[0.4, 0.0], [0.0, 0.2]])


def euler_by_hand(m, k, c, f, q, v, dt, steps):
    """The EULER scheme of fluid_film.md §6 written directly with numpy."""
    a = np.linalg.solve(m, f - c @ v - k @ q)
    for _ in range(steps):
        v = v + dt * a
        q = q + dt * v
        a = np.linalg.solve(m, f - c @ v - k @ q)
    return q, v, a


def test_full_matrices_follow_the_scheme():
    force = np.array([1.0, -2.0])
    problem = TransientProblem(M_FULL, K_FULL, C_FULL, 0.0, 1e-3, 500, archive_every=100,
                               excitations=[Excitation(force, coef=3.0)],
                               q0=np.array([0.01, 0.0]), v0=np.array([0.0, -0.2]))
    result = run_in_memory(problem)
    q, v, a = euler_by_hand(M_FULL, K_FULL, C_FULL, 3.0 * force, np.array([0.01, 0.0]),
                            np.array([0.0, -0.2]), 1e-3, 500)
    assert result.q[-1] == pytest.approx(q, rel=1e-10)
    assert result.v[-1] == pytest.approx(v, rel=1e-10)
    assert result.a[-1] == pytest.approx(a, rel=1e-10)


def test_full_matrices_with_a_dry_choc_run():
    wall = Choc("PLAN_Y", phi1=np.array([[0.0, 0.0], [1.0, 0.5], [0.0, 0.0]]), frame=np.eye(3),
                x1=np.zeros(3), jeu=0.005, rigi_nor=1e5)
    problem = TransientProblem(M_FULL, K_FULL, C_FULL, 0.0, 1e-4, 2000, chocs=[wall],
                               v0=np.array([0.3, 0.0]))
    result = run_in_memory(problem)
    assert result.choc[:, 0, L.O_FORCE_NORMAL].max() > 0.0
    assert result.summary.completed


def test_full_mass_with_a_fluid_choc_is_refused():
    with pytest.raises(ProblemError, match="LAME_FLUIDE needs a diagonal"):
        TransientProblem(np.eye(1) * 25.0, np.array([24674.0]), np.zeros(1), 0.0, 1e-5, 10,
                         chocs=[seed_choc(1)])


@pytest.mark.parametrize("change, message", [
    ({"mass": np.array([1.0, 2.0])}, "stiffness must have shape"),
    ({"mass": np.array([-1.0])}, "mass must be positive"),
    ({"dt": 0.0}, "time step must be positive"),
    ({"n_steps": -1}, "number of steps"),
    ({"archive_every": 0}, "PAS_ARCH"),
    ({"nmax_iter": 0}, "NMAX_ITER"),
    ({"mass": np.eye(2)}, "singular|shape"),
])
def test_bad_descriptions_are_refused(change, message):
    arguments = {"mass": np.array([1.0]), "stiffness": np.array([1.0]),
                 "damping": np.zeros(1), "t0": 0.0, "dt": 1e-3, "n_steps": 10}
    arguments.update(change)
    with pytest.raises(ProblemError, match=message):
        TransientProblem(**arguments)


def test_bad_chocs_and_excitations_are_refused():
    base = {"mass": np.ones(1), "stiffness": np.ones(1), "damping": np.zeros(1),
            "t0": 0.0, "dt": 1e-3, "n_steps": 10}
    with pytest.raises(ProblemError, match="not supported"):
        TransientProblem(**base, chocs=[Choc("DISCRET", phi1=np.zeros((3, 1)),
                                             frame=np.eye(3), x1=np.zeros(3))])
    with pytest.raises(ProblemError, match="needs node 2"):
        TransientProblem(**base, chocs=[Choc("BI_PLAN_Y", phi1=np.zeros((3, 1)),
                                             frame=np.eye(3), x1=np.zeros(3))])
    with pytest.raises(ProblemError, match="increase strictly"):
        TransientProblem(**base, excitations=[Excitation(np.ones(1), abscissae=np.array(
            [0.0, 1.0, 1.0]), ordinates=np.zeros(3))])
    with pytest.raises(ProblemError, match="prolongation"):
        TransientProblem(**base, excitations=[Excitation(np.ones(1), abscissae=np.array(
            [0.0, 1.0]), ordinates=np.zeros(2), left="LINEAR")])


@pytest.mark.parametrize("t, left, right, expected, defined", [
    (0.5, L.PROL_EXCLU, L.PROL_EXCLU, 15.0, True),
    (1.0, L.PROL_EXCLU, L.PROL_EXCLU, 20.0, True),
    (2.5, L.PROL_EXCLU, L.PROL_EXCLU, 5.0, True),
    (-1.0, L.PROL_CONSTANT, L.PROL_EXCLU, 10.0, True),
    (-1.0, L.PROL_LINEAIRE, L.PROL_EXCLU, 0.0, True),
    (-1.0, L.PROL_EXCLU, L.PROL_CONSTANT, 0.0, False),
    (4.0, L.PROL_EXCLU, L.PROL_CONSTANT, 0.0, True),
    (4.0, L.PROL_EXCLU, L.PROL_LINEAIRE, -10.0, True),
    (3.0001, L.PROL_CONSTANT, L.PROL_EXCLU, 0.0, False),
])
def test_interpolation_and_prolongations(t, left, right, expected, defined):
    x, y = np.array([0.0, 1.0, 2.0, 3.0]), np.array([10.0, 20.0, 10.0, 0.0])
    value, ok = reference_twin.interpolate(x, y, left, right, t)
    assert ok == defined
    if defined:
        assert value == pytest.approx(expected)


def test_exclu_outside_the_function_stops_after_delivering_the_archive():
    function = Excitation(np.ones(1), abscissae=np.array([0.0, 0.001]),
                          ordinates=np.array([0.0, 1.0]), left="CONSTANT", right="EXCLU")
    problem = TransientProblem(np.ones(1), np.ones(1), np.zeros(1), 0.0, 1e-5, 200,
                               archive_every=50, excitations=[Excitation(np.ones(1)), function])
    rows = []
    with pytest.raises(ExcitationOutOfRange) as raised:
        integrate(problem, lambda chunk: rows.extend(chunk.order))
    assert raised.value.t == pytest.approx(101e-5)
    assert raised.value.excitation == 1
    assert rows == [0, 50, 100]


def test_exclu_at_the_start_fails_before_any_row():
    function = Excitation(np.ones(1), abscissae=np.array([1.0, 2.0]),
                          ordinates=np.array([0.0, 1.0]), left="EXCLU", right="EXCLU")
    problem = TransientProblem(np.ones(1), np.ones(1), np.zeros(1), 0.0, 1e-5, 10,
                               excitations=[function])
    rows = []
    with pytest.raises(ExcitationOutOfRange) as raised:
        integrate(problem, lambda chunk: rows.extend(chunk.order))
    assert raised.value.t == 0.0 and rows == []


def test_unstable_step_is_reported_as_non_finite():
    problem = TransientProblem(np.ones(1), np.array([1e6]), np.zeros(1), 0.0, 1.0, 1000,
                               archive_every=10, q0=np.array([1.0]))
    rows = []
    with pytest.raises(NonFiniteState) as raised:
        integrate(problem, lambda chunk: rows.extend(chunk.t))
    assert 1.0 < raised.value.t < 1000.0
    assert rows and rows[0] == 0.0


def test_callback_errors_propagate():
    problem = TransientProblem(np.ones(1), np.ones(1), np.zeros(1), 0.0, 1e-3, 10)

    def broken(_chunk):
        raise KeyError("disk full")

    with pytest.raises(KeyError, match="disk full"):
        integrate(problem, broken)


def test_interpreted_run_of_a_frame_with_vril_matches_compiled():
    choc = Choc("CERCLE", phi1=np.array([[0.2], [1.0], [0.4]]),
                frame=local_frame((1.0, 1.0, 1.0), 33.0), x1=np.zeros(3), jeu=0.002,
                rigi_nor=1e5, coulomb=0.2, rigi_tan=1e5, amor_tan=10.0)
    problem = TransientProblem(np.ones(1), np.array([400.0]), np.zeros(1), 0.0, 1e-4, 300,
                               chocs=[choc], v0=np.array([0.5]))
    compiled, twin = run_in_memory(problem), run_in_memory(problem, interpreted=True)
    assert np.array_equal(compiled.q, twin.q) and np.array_equal(compiled.choc, twin.choc)


def test_compile_falls_back_when_no_cache_location_is_writable(monkeypatch):
    import numba

    real = numba.njit

    def refusing(*args, **options):
        if options.get("cache"):
            raise RuntimeError("cannot cache function: no locator available")
        return real(*args, **options)

    monkeypatch.setattr(numba, "njit", refusing)

    def twice(x):
        return 2.0 * x

    compiled = _jit._compile(twice, {"_nrt": False})
    assert is_compiled(compiled) and compiled(4.0) == 8.0


def test_environment_switch_selects_the_interpreted_kernels():
    code = ("from ressort.numerics.kernel import compiled_available, scheme_kernels; "
            "print(compiled_available(), scheme_kernels('EULER').__name__)")
    env = {**os.environ, "RESSORT_INTERPRETED": "1"}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout.split()
    assert out == ["False", "ressort.numerics._interpreted.schemes.euler"]


def test_compiled_division_by_zero_does_not_raise_like_the_twin():
    """numba's default error model raises ZeroDivisionError; the kernels use numpy's, so
    that a zero distance or mass becomes inf/NaN, which the loop reports."""
    from ressort.numerics.forces import fluid_force

    twin = _jit.interpreted_module("forces")
    with np.errstate(divide="ignore", invalid="ignore"):
        assert np.isnan(twin.fluid_force(np.float64(0.0), 1.0, 1.0, 1.0, 1.0, 0.0, 0.0))
    assert np.isnan(fluid_force(0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0))


def _full_but_diagonal_problem(n: int = 6, steps: int = 300) -> TransientProblem:
    omega2 = (2.0 * np.pi * np.linspace(3.0, 40.0, n)) ** 2
    masses = np.linspace(1.0, 3.0, n)
    wall = Choc("PLAN_Y", phi1=np.vstack([np.zeros(n), np.linspace(1.0, -0.5, n), np.zeros(n)]),
                frame=np.eye(3), x1=np.zeros(3), jeu=0.002, rigi_nor=1e5, amor_nor=3.0)
    return TransientProblem(np.diag(masses), np.diag(omega2 * masses),
                            np.diag(0.04 * np.sqrt(omega2) * masses), 0.0, 2e-4, steps,
                            archive_every=1, chocs=[wall],
                            excitations=[Excitation(np.linspace(-1.0, 2.0, n), coef=40.0)],
                            v0=np.linspace(0.3, -0.1, n))


def test_full_matrices_that_are_diagonal_take_the_diagonal_path():
    from ressort.numerics.problem import pack

    assert pack(_full_but_diagonal_problem()).full == L.MATRICES_FULL_DIAGONAL
    coupled = TransientProblem(M_FULL, K_FULL, C_FULL, 0.0, 1e-3, 5)
    assert pack(coupled).full == L.MATRICES_FULL
    assert coupled.arrays.full == L.MATRICES_FULL  # the packing the problem keeps


def test_a_problem_is_packed_once_when_built_and_runs_on_that_packing(monkeypatch):
    from ressort.numerics import problem as problem_module

    packings = []
    real_pack = problem_module.pack

    def counting(problem):
        packings.append(problem)
        return real_pack(problem)

    monkeypatch.setattr(problem_module, "pack", counting)
    problem = _full_but_diagonal_problem(steps=20)
    run_in_memory(problem, interpreted=True)
    assert packings == [problem]
    with pytest.raises(AttributeError):
        problem.n_steps = 5  # frozen: a changed problem is a new one, packed afresh


@pytest.mark.parametrize("interpreted", [False, True])
def test_the_diagonal_path_gives_the_full_path_numbers_bit_for_bit(monkeypatch, interpreted):
    from ressort.numerics import problem as problem_module
    from ressort.numerics.problem import pack

    fast = run_in_memory(_full_but_diagonal_problem(), interpreted=interpreted)
    def full_path(problem):  # the same matrices through the n² path
        data = pack(problem)
        matrices = np.stack([np.diag(d) for d in data.modal_full[:, 0, :]])
        return data._replace(full=L.MATRICES_FULL, modal_full=matrices)

    monkeypatch.setattr(problem_module, "pack", full_path)  # packed as the problem is built
    slow = run_in_memory(_full_but_diagonal_problem(), interpreted=interpreted)
    assert fast.choc[:, 0, L.O_FORCE_NORMAL].max() > 0.0  # the wall is hit
    for name in ("q", "v", "a", "choc"):
        assert np.array_equal(getattr(fast, name), getattr(slow, name)), name
