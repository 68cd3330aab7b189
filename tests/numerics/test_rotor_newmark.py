"""NEWMARK's rotor path (schemes/rotor.py): at a constant speed it is the full path with
C + ΩG (another kernel, another solve: equal to 1e-10 of the amplitude); with Ω̇ ≠ 0 the
K_G term acts; the compiled kernel and its plain-Python twin agree bit for bit."""

from __future__ import annotations

import numpy as np

from ressort.numerics.driver import run_in_memory
from ressort.numerics.problem import Excitation, TransientProblem
from ressort.numerics.schemes.setup import RotorSpeeds, SchemeSettings

MASS = np.array([[2.0, 0.1], [0.1, 1.5]])
STIFF = np.array([[900.0, -50.0], [-50.0, 400.0]])
DAMP = np.array([[0.8, 0.0], [0.0, 0.5]])
GYRO = np.array([[0.0, 0.3], [-0.3, 0.0]])
RIGY = np.array([[0.0, 0.0], [0.3, 0.0]])


def _problem(damping: np.ndarray) -> TransientProblem:
    return TransientProblem(mass=MASS, stiffness=STIFF, damping=damping, t0=0.0, dt=1e-3,
                            n_steps=800, excitations=[Excitation(vector=np.array([1.0, 0.0]),
                                                                 program=None)])


def _settings(problem: TransientProblem, damping: np.ndarray, speeds=None) -> SchemeSettings:
    settings = SchemeSettings(scheme="NEWMARK", t_end=0.8, diagonal_mass=False,
                              damping_matrix=damping)
    if speeds is not None:
        settings.extra["rotor"] = RotorSpeeds(gyro=GYRO, rigy=RIGY, speeds=speeds)
    return settings


def test_a_constant_speed_is_the_full_path_with_the_spin_in_the_damping():
    omega = 40.0
    speeds = np.tile([omega, 0.0], (801, 1))
    rotor_problem = _problem(DAMP)
    rotor = run_in_memory(rotor_problem, _settings(rotor_problem, DAMP, speeds))
    # the plain path starts from C + ΩG: give both the same start (the rotor's uses C)
    spun = DAMP + omega * GYRO
    plain_problem = _problem(spun)
    plain = run_in_memory(plain_problem, _settings(plain_problem, spun))
    scale = np.abs(plain.q).max()
    # the initial accelerations differ by the start damping (plain C for the rotor): from
    # rest with v0 = 0 they are the same, and so is every step
    np.testing.assert_allclose(rotor.q, plain.q, rtol=0, atol=1e-10 * scale)
    assert np.abs(rotor.q[:, 1]).max() > 1e-3 * scale  # the spin couples the two dofs


def test_the_spin_up_stiffness_acts_and_the_twin_agrees():
    speeds = np.column_stack([10.0 + 50.0 * np.arange(801) * 1e-3, np.full(801, 50.0)])
    problem = _problem(DAMP)
    compiled = run_in_memory(problem, _settings(problem, DAMP, speeds))
    twin = run_in_memory(problem, _settings(problem, DAMP, speeds), interpreted=True)
    np.testing.assert_array_equal(compiled.q, twin.q)
    without = speeds.copy()
    without[:, 1] = 0.0
    steady = run_in_memory(problem, _settings(problem, DAMP, without))
    assert np.abs(compiled.q - steady.q).max() > 1e-6 * np.abs(steady.q).max()
