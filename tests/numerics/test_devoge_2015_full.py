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
