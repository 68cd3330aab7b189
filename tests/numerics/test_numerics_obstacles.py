"""Local frames (fluid_film.md §2) and obstacle distances and normals (§3), against
values computed by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ressort.numerics import layout as L
from ressort.numerics._jit import interpreted_module
from ressort.numerics.obstacle_frame import frame_angles, local_frame
from ressort.numerics.problem import Choc, TransientProblem, pack

forces_twin = interpreted_module("forces")


def test_frame_of_the_seed_normal():
    """NORM_OBST = (0, 0, 1): local x = global Z, local y = global Y, local z = −global X."""
    frame = local_frame((0.0, 0.0, 1.0), 0.0)
    assert frame == pytest.approx(np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]]), abs=1e-15)
    assert frame_angles((0.0, 0.0, 1.0)) == pytest.approx((0.0, -math.pi / 2))


@pytest.mark.parametrize("normal, vril, expected", [
    ((1.0, 0.0, 0.0), 0.0, [[1, 0, 0], [0, 1, 0], [0, 0, 1]]),
    ((0.0, 1.0, 0.0), 0.0, [[0, 1, 0], [-1, 0, 0], [0, 0, 1]]),
    ((1.0, 0.0, 0.0), 90.0, [[1, 0, 0], [0, 0, 1], [0, -1, 0]]),
    ((0.0, 0.0, 2.0), 90.0, [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]),
    ((0.0, 0.0, 0.0), 0.0, [[1, 0, 0], [0, 1, 0], [0, 0, 1]]),
])
def test_frame_examples(normal, vril, expected):
    assert local_frame(normal, vril) == pytest.approx(np.array(expected, float), abs=1e-15)


@pytest.mark.parametrize("normal, vril", [((1.0, 2.0, -0.5), 17.0), ((-3.0, 0.1, 4.0), -60.0),
                                         ((0.3, -0.4, 0.0), 200.0)])
def test_frame_is_a_rotation_whose_x_axis_is_the_normal(normal, vril):
    frame = local_frame(normal, vril)
    assert frame @ frame.T == pytest.approx(np.eye(3), abs=1e-14)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    unit = np.asarray(normal) / np.linalg.norm(normal)
    assert frame[0] == pytest.approx(unit, abs=1e-14)


# (type, y1, z1, y2, z2, jeu, dist1, dist2, s_y, s_z) → (d, cos, sin), by hand
DISTANCES = [
    (L.PLAN_Y, 0.3, 9.0, 0, 0, 1.0, 0, 0, 1, 1, (0.7, -1.0, 0.0)),
    (L.PLAN_Y, -1.2, 0.0, 0, 0, 1.0, 0, 0, 1, 1, (-0.2, 1.0, 0.0)),
    (L.PLAN_Y, 0.0, 0.0, 0, 0, 0.5, 0, 0, 1, 1, (0.5, -1.0, 0.0)),  # sign(0) = +1
    (L.PLAN_Z, 5.0, -0.25, 0, 0, 0.2, 0, 0, 1, 1, (-0.05, 0.0, 1.0)),
    (L.PLAN_Z, 0.0, 0.1, 0, 0, 0.2, 0, 0, 1, 1, (0.1, 0.0, -1.0)),
    (L.CERCLE, 0.3, 0.4, 0, 0, 1.0, 0, 0, 1, 1, (0.5, -0.6, -0.8)),
    (L.CERCLE, -0.6, 0.8, 0, 0, 0.5, 0, 0, 1, 1, (-0.5, 0.6, -0.8)),
    (L.CERCLE, 0.0, 0.0, 0, 0, 0.5, 0, 0, 1, 1, (0.5, -1.0, 0.0)),
    (L.BI_PLAN_Y, 0.1, 0, 1.0, 0, 0, 0.3, 0.2, 1, 1, (0.4, -1.0, 0.0)),
    (L.BI_PLAN_Y, 0.1, 0, -1.0, 0, 0, 0.3, 0.2, -1, 1, (0.6, 1.0, 0.0)),
    (L.BI_PLAN_Z, 0, -1.003, 0, 0.0, 0, 0.4975, 0.4975, 1, 1, (0.008, 0.0, -1.0)),
    (L.BI_PLAN_Z, 0, 0.5, 0, 0.2, 0, 0.1, 0.1, 1, -1, (0.1, 0.0, 1.0)),
    (L.BI_CERCLE, 3.0, 4.0, 0.0, 0.0, 0, 2.0, 2.0, 1, 1, (1.0, 0.6, 0.8)),
    (L.BI_CERCLE, 0.0, 1.0, 0.0, 2.5, 0, 1.0, 1.0, 1, 1, (-0.5, 0.0, -1.0)),
]


@pytest.mark.parametrize("case", DISTANCES)
def test_obstacle_distance_and_normal(case):
    *arguments, expected = case
    for function in (forces_twin.obstacle_distance,):
        assert function(*arguments) == pytest.approx(expected, abs=1e-12)


def test_compiled_obstacle_distance_agrees():
    from ressort.numerics.forces import obstacle_distance

    for *arguments, _expected in DISTANCES:
        typed = (int(arguments[0]), *(float(x) for x in arguments[1:]))
        assert obstacle_distance(*typed) == forces_twin.obstacle_distance(*typed)


def _one_choc(obstacle, **extra) -> Choc:
    return Choc(obstacle, phi1=np.array([[1.0], [0.0], [0.0]]),
                phi2=np.zeros((3, 1)) if obstacle.startswith("BI_") else None,
                frame=local_frame((0.0, 0.0, 1.0)), x1=np.array([1.0, 0.0, 0.0]),
                x2=np.zeros(3) if obstacle.startswith("BI_") else None, **extra)


def test_seed_geometry_distance_is_five_millimetres_plus_dx():
    """§3: with the seed geometry d = 0.005 + DX(NO1) and vn = v."""
    choc = _one_choc("BI_PLAN_Z", dist_1=0.4975, dist_2=0.4975)
    problem = TransientProblem(np.ones(1), np.ones(1), np.zeros(1), 0.0, 1e-3, 1, chocs=[choc])
    data = pack(problem)
    assert data.choc_params[0, L.P_SIGN_Z] == 1.0  # z2 − z1 = 0 − (−1) > 0 initially
    kin = np.zeros((5, 3))
    for q, v in [(0.0, 0.0), (-0.003, 0.7), (0.0021, -1.5)]:
        forces_twin.local_kinematics(0, np.array([q]), np.array([v]), np.zeros(1), False,
                                     data.choc_flags, data.choc_modes, data.choc_geometry, kin)
        d, cos_t, sin_t = forces_twin.obstacle_distance(
            L.BI_PLAN_Z, kin[0, 1], kin[0, 2], kin[1, 1], kin[1, 2], 0.0, 0.4975, 0.4975,
            1.0, 1.0)
        assert d == pytest.approx(0.005 + q, abs=1e-15)
        assert (cos_t, sin_t) == (0.0, -1.0)
        assert kin[3, 1] * cos_t + kin[3, 2] * sin_t == pytest.approx(v, abs=1e-15)


def test_initial_signs_follow_the_mesh_configuration():
    choc = Choc("BI_PLAN_Y", phi1=np.zeros((3, 1)), phi2=np.zeros((3, 1)),
                frame=np.eye(3), x1=np.array([0.0, 2.0, 0.0]), x2=np.array([0.0, 1.0, 0.0]))
    problem = TransientProblem(np.ones(1), np.ones(1), np.zeros(1), 0.0, 1e-3, 1, chocs=[choc])
    assert pack(problem).choc_params[0, L.P_SIGN_Y] == -1.0
