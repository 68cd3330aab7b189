"""DEVOGE of the 2015 driver on full generalized matrices (dialect_modern.md §2.1, §2.8):
the full path against independent expectations.

- Decoupled matrices stored full give the numbers of the diagonal path.
- Coupled ones show the reference's QUIRK: it applies its LDLᵀ back-substitution to the
  UNFACTORIZED mass, so the forces are multiplied by G = ((I + L) D (I + L)ᵀ)⁻¹ (L the
  strict lower triangle of M, D its diagonal) instead of M⁻¹, while A = M⁻¹K is exact.
  Under a constant force and strong modal damping the motion settles where
  G·F = A·q, i.e. q* = K⁻¹ M G F — not the static K⁻¹F: a closed form.
"""

from __future__ import annotations

import numpy as np

from ressort.numerics.driver import run_in_memory
from ressort.numerics.problem import Excitation, TransientProblem
from ressort.numerics.schemes import devoge_full
from ressort.numerics.schemes.setup import SchemeSettings

MASS = np.array([[2.0, 0.3], [0.3, 1.0]])
STIFFNESS = np.array([[800.0, -100.0], [-100.0, 500.0]])
FORCE = np.array([3.0, -1.0])


def problem(mass: np.ndarray, stiffness: np.ndarray, t_end: float, dt: float = 1.0e-3,
            force: np.ndarray | None = None) -> TransientProblem:
    n = mass.shape[0]
    excitations = [] if force is None else [Excitation(force)]
    return TransientProblem(mass=mass, stiffness=stiffness, damping=np.zeros(n), t0=0.0,
                            dt=dt, n_steps=int(round(t_end / dt)), archive_every=10,
                            excitations=excitations, q0=np.array([0.01, -0.02]),
                            v0=np.array([0.3, 0.1]))


def fixed_step(t_end: float, xi: float = 0.0) -> SchemeSettings:
    return SchemeSettings(scheme="DEVOGE", t_end=t_end, driver_2015=True, dt_min=1.0e-3,
                          dt_max=1.0e-3, reduced_damping=np.array([xi, xi]))


def test_decoupled_full_matrices_give_the_diagonal_path() -> None:
    m, k = np.array([2.0, 1.0]), np.array([800.0, 500.0])
    diagonal = run_in_memory(problem(m, k, 0.5, force=FORCE), fixed_step(0.5, 0.05))
    full = run_in_memory(problem(np.diag(m), np.diag(k), 0.5, force=FORCE),
                         fixed_step(0.5, 0.05))
    assert np.array_equal(diagonal.t, full.t)
    np.testing.assert_allclose(full.q, diagonal.q, rtol=0.0, atol=1.0e-15)
    np.testing.assert_allclose(full.v, diagonal.v, rtol=0.0, atol=1.0e-13)


def test_coupled_matrices_settle_where_the_unfactorized_mass_puts_them() -> None:
    run = run_in_memory(problem(MASS, STIFFNESS, 3.0, force=FORCE), fixed_step(3.0, 0.9))
    unit_lower = np.tril(MASS, -1) + np.eye(2)
    g = np.linalg.inv(unit_lower @ np.diag(np.diag(MASS)) @ unit_lower.T)
    settled = np.linalg.solve(STIFFNESS, MASS @ g @ FORCE)
    static = np.linalg.solve(STIFFNESS, FORCE)
    np.testing.assert_allclose(run.q[-1], settled, rtol=1.0e-8)
    assert np.max(np.abs(settled - static) / np.abs(static)) > 0.1  # the quirk shows


def test_the_reference_ldu_solves_a_non_symmetric_system() -> None:
    matrix = np.array([[4.0, 1.0, 0.5], [0.2, 3.0, -1.0], [0.7, 0.4, 5.0]])
    rhs = np.array([1.0, -2.0, 0.5])
    factors = devoge_full.ldu_factors(matrix)
    np.testing.assert_allclose(devoge_full.ldu_solve(factors, rhs),
                               np.linalg.solve(matrix, rhs), rtol=1.0e-13)
    lower = np.tril(factors, -1) + np.eye(3)
    upper = np.triu(factors, 1) + np.eye(3)
    np.testing.assert_allclose(lower @ np.diag(np.diag(factors)) @ upper, matrix,
                               rtol=1.0e-13)


def damped(damping: np.ndarray, stored_diagonal: bool, adaptive: bool,
           t_end: float = 0.5) -> SchemeSettings:
    chosen = SchemeSettings(scheme="DEVOGE", t_end=t_end, driver_2015=True,
                            damping_matrix=damping,
                            **({} if adaptive else {"dt_min": 1.0e-3, "dt_max": 1.0e-3}))
    chosen.extra["damping_diagonal"] = stored_diagonal
    return chosen


def test_a_diagonal_matr_amor_stored_full_gives_the_diagonal_path() -> None:
    """The full M⁻¹C path (LDU solves of H1, H2 rescaled to each step) on a diagonal C:
    the numbers of the per-mode path, fixed step and adaptive."""
    m, k, c = np.array([2.0, 1.0]), np.array([800.0, 500.0]), np.diag([3.0, 2.0])
    for adaptive in (False, True):
        diagonal = run_in_memory(problem(m, k, 0.5, force=FORCE), damped(c, True, adaptive))
        full = run_in_memory(problem(m, k, 0.5, force=FORCE), damped(c, False, adaptive))
        assert full.summary.steps_done == diagonal.summary.steps_done
        np.testing.assert_allclose(full.q, diagonal.q, rtol=0.0, atol=1.0e-13)
        np.testing.assert_allclose(full.a, diagonal.a, rtol=0.0, atol=1.0e-9)


def test_a_coupled_matr_amor_damps_to_the_static_equilibrium() -> None:
    """A coupled C (M, K diagonal; fixed step): the motion is damped out, and the load is
    then held by the springs alone, q = K⁻¹F (C takes no part in the equilibrium)."""
    m, k = np.array([2.0, 1.0]), np.array([800.0, 500.0])
    c = np.array([[60.0, 15.0], [15.0, 40.0]])
    run = run_in_memory(problem(m, k, 3.0, force=FORCE), damped(c, False, False, 3.0))
    np.testing.assert_allclose(run.q[-1], FORCE / k, rtol=1.0e-9)
    np.testing.assert_allclose(run.v[-1], 0.0, atol=1.0e-9)
