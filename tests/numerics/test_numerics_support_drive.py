"""Chocs under support motion (MULT_APPUI): the choc kinematics add the support motion
at the choc nodes, evaluated by the load evaluation at each instant (seismic.md)."""

from __future__ import annotations

import numpy as np
import pytest

from ressort.numerics import layout as L
from ressort.numerics.driver import run_in_memory
from ressort.numerics.errors import ProblemError
from ressort.numerics.problem import Choc, Excitation, SupportDrive, TransientProblem

MASS, KN, GAP, V0, DT, STEPS = 1.0, 1.0e5, 0.01, 1.0, 1.0e-5, 4000


def wall(origin_y: float = 0.0, drive: np.ndarray | None = None) -> Choc:
    """A PLAN_Y wall at |y − origin| = JEU around a node moving along Y (one mode)."""
    return Choc("PLAN_Y", phi1=np.array([[0.0], [1.0], [0.0]]), frame=np.eye(3),
                x1=np.zeros(3), origin=np.array([0.0, origin_y, 0.0]), jeu=GAP,
                rigi_nor=KN, drive1=drive)


def problem(choc: Choc, drives: list[SupportDrive] | None = None,
            excitations: list[Excitation] | None = None) -> TransientProblem:
    return TransientProblem(np.array([MASS]), np.zeros(1), np.zeros(1), 0.0, DT, STEPS,
                            chocs=[choc], v0=np.array([V0]), drives=drives or [],
                            excitations=excitations or [])


def constant(value: float) -> Excitation:
    return Excitation(vector=np.zeros(1), coef=value)


def test_a_constant_support_displacement_is_a_shifted_obstacle() -> None:
    """The node's absolute position is Φq + D: the same motion as without the drive and
    with the wall moved by −D."""
    shift = 0.004
    drive = SupportDrive(constant(shift), constant(0.0), constant(0.0))
    moved = run_in_memory(problem(wall(0.0, np.array([[0.0], [1.0], [0.0]])), [drive]))
    shifted = run_in_memory(problem(wall(-shift)))
    np.testing.assert_allclose(moved.q, shifted.q, rtol=0, atol=1e-14)
    np.testing.assert_allclose(moved.choc[:, 0, L.O_DISTANCE],
                               shifted.choc[:, 0, L.O_DISTANCE], rtol=0, atol=1e-14)
    assert moved.choc[:, 0, L.O_FORCE_NORMAL].max() > 0.0  # it hit the wall


def test_the_drive_velocity_enters_the_normal_velocity() -> None:
    speed = 0.25
    drive = SupportDrive(constant(0.0), constant(speed), constant(0.0))
    moved = run_in_memory(problem(wall(0.0, np.array([[0.0], [1.0], [0.0]])), [drive]))
    still = run_in_memory(problem(wall()))
    vn_moved = moved.choc[0, 0, L.O_VELOCITY_NORMAL]
    vn_still = still.choc[0, 0, L.O_VELOCITY_NORMAL]
    assert abs(vn_moved - vn_still) == pytest.approx(speed, rel=1e-12)


def test_a_tabulated_drive_follows_time_and_the_load_is_unchanged() -> None:
    """A ramp d(t) = 2 t: the distance at each archived instant is JEU − |q + d| until
    contact; the excitation (the EXCIT load) is not changed by the drive."""
    x = np.array([0.0, 1.0])
    ramp = Excitation(vector=np.zeros(1), abscissae=x, ordinates=2.0 * x)
    drive = SupportDrive(ramp, constant(2.0), constant(0.0))
    load = [Excitation(vector=np.array([-MASS * 3.0]))]  # a constant push back
    moved = run_in_memory(problem(wall(0.0, np.array([[0.0], [1.0], [0.0]])), [drive], load))
    free = moved.choc[:, 0, L.O_FORCE_NORMAL] == 0.0
    expected = GAP - np.abs(moved.q[:, 0] + 2.0 * moved.t)
    np.testing.assert_allclose(moved.choc[free, 0, L.O_DISTANCE], expected[free],
                               rtol=0, atol=1e-13)
    alone = run_in_memory(TransientProblem(np.array([MASS]), np.zeros(1), np.zeros(1), 0.0,
                                           DT, 10, v0=np.array([V0]), excitations=load))
    np.testing.assert_allclose(moved.a[:10], alone.a[:10], rtol=0, atol=1e-14)


def test_a_drive_of_the_wrong_shape_is_refused() -> None:
    drive = SupportDrive(constant(0.0), constant(0.0), constant(0.0))
    with pytest.raises(ProblemError, match="drive1"):
        problem(wall(0.0, np.zeros((3, 2))), [drive])
