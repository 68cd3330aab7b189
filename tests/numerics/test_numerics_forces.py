"""Choc forces on constructed states, against forces computed by hand: fluid film,
boundary layer and its weighting, dry contact with damping, Coulomb friction
(fluid_film.md §4). The twin (plain Python) runs the very source the kernel compiles."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ressort.numerics import layout as L
from ressort.numerics._jit import interpreted_module
from ressort.numerics.obstacle_frame import local_frame
from ressort.numerics.problem import Choc, TransientProblem, pack

F = interpreted_module("forces")
M, LAM = 2.0, 10.0


def seed_like(**choc) -> tuple:
    """One mode = DX of node 1 at (1, 0, 0), wall node 2 at the origin, BI_PLAN_Z with a
    5 mm gap: d = 0.005 + q, vn = v, and a normal force F acts on the mode as +F."""
    base = {"dist_1": 0.4975, "dist_2": 0.4975}
    base.update(choc)
    problem = TransientProblem(
        np.array([M]), np.zeros(1), np.zeros(1), 0.0, 1e-5, 1, lam=LAM,
        chocs=[Choc("BI_PLAN_Z", phi1=np.array([[1.0], [0.0], [0.0]]), phi2=np.zeros((3, 1)),
                    frame=local_frame((0.0, 0.0, 1.0)), x1=np.array([1.0, 0.0, 0.0]),
                    x2=np.zeros(3), **base)])
    return pack(problem)


def evaluate(data, d, vn, a=0.0, state=None):
    """Evaluate the choc at distance d, normal velocity vn, acceleration a."""
    q, v, acc = np.array([d - 0.005]), np.array([vn]), np.array([a])
    state = np.zeros((1, L.N_STATE)) if state is None else state
    trial = np.zeros_like(state)
    r, mass, kin, out = np.zeros(1), np.array([M]), np.zeros((5, 3)), np.zeros((1, L.N_OUT))
    F.choc_contribution(0, q, v, acc, data.choc_flags, data.choc_params, data.choc_modes,
                        data.choc_geometry, data.added_mass_shape, state, trial, r, mass, kin,
                        out)
    return r[0], mass[0], trial[0], out[0]


def test_layer_weight_branches():
    assert F.layer_weight(2.0, 1.0) == 1.0
    assert F.layer_weight(1.0, 1.0) == 1.0
    assert F.layer_weight(0.5, 1.0) == 0.0
    assert F.layer_weight(0.2, 1.0) == 0.0
    assert F.layer_weight(0.8, 1.0) == pytest.approx(0.6)
    assert F.layer_weight(0.0, 0.0) == 1.0 and F.layer_weight(-1e-9, 0.0) == 0.0


def test_fluid_force_formula():
    a, b, c, dd = -0.08, 0.07, -1e-6, -0.16
    d, vn, an = 0.004, -0.3, 2.0
    expected = a * an / d + b * (vn / d) ** 2 + c * vn / d ** 3 + dd * vn * abs(vn) / d ** 2
    assert F.fluid_force(d, vn, an, a, b, c, dd) == pytest.approx(expected, rel=1e-14)


def test_fluid_outside_the_layer_with_added_mass():
    alpha, beta = -0.05, 1e-4
    data = seed_like(fluid=True, alpha=alpha, beta=beta, rigi_nor=2e10)
    d, vn, a = 0.004, 0.2, 3.0
    r, mass, trial, out = evaluate(data, d, vn, a)
    film = alpha * a / d + beta * (vn / d) ** 2
    # generalized force: the film force itself, then minus λ·A·a/d (added mass in r)
    assert r == pytest.approx(film - LAM * alpha * a / d, rel=1e-12)
    assert mass == pytest.approx(M - LAM * alpha / d, rel=1e-12)  # d carries ~1e-14
    assert out[L.O_FORCE_NORMAL] == pytest.approx(film, rel=1e-12)
    assert out[L.O_DISTANCE] == pytest.approx(d, rel=1e-12)
    assert out[L.O_VELOCITY_NORMAL] == pytest.approx(vn, rel=1e-14)
    assert out[L.O_FORCE_LOCAL + 2] == pytest.approx(-film, rel=1e-12)  # local z = −X
    assert trial[L.S_IN_LAYER] == 0.0 and trial[L.S_LAYER] == 0.0


def test_fluid_enters_the_boundary_layer():
    """F/K ≥ d: the layer CL = F/K is frozen; p = (d − CL/2)/(CL/2); the dry force
    K (CL − d) weighted by (1 − p) is added."""
    beta, kn, d, vn = 1e-4, 100.0, 0.003, 0.18
    data = seed_like(fluid=True, beta=beta, rigi_nor=kn)
    r, mass, trial, out = evaluate(data, d, vn)
    film = beta * (vn / d) ** 2  # 0.36
    layer = film / kn  # 0.0036 > d
    p = (d - layer / 2) / (layer / 2)
    contact = kn * (layer - d) * (1.0 - p)
    assert p == pytest.approx(2.0 / 3.0)
    assert trial[L.S_IN_LAYER] == 1.0
    assert trial[L.S_LAYER] == pytest.approx(layer, rel=1e-12)
    assert out[L.O_FORCE_NORMAL] == pytest.approx(film * p + contact, rel=1e-10)
    assert r == pytest.approx(film * p + contact, rel=1e-10)
    assert mass == M  # ALPHA = 0: no added mass


def test_fluid_inside_a_frozen_layer():
    beta, kn, cn, d, vn = 1e-4, 100.0, 0.5, 0.003, -0.01
    data = seed_like(fluid=True, beta=beta, rigi_nor=kn, amor_nor=cn)
    state = np.zeros((1, L.N_STATE))
    state[0, L.S_IN_LAYER], state[0, L.S_LAYER] = 1.0, 0.004
    r, _, trial, out = evaluate(data, d, vn, state=state)
    film = beta * (vn / d) ** 2
    p = (0.003 - 0.002) / 0.002
    contact = (-kn * (d - 0.004) - cn * vn) * (1.0 - p)
    assert trial[L.S_LAYER] == 0.004  # frozen, not recomputed from the film force
    assert out[L.O_FORCE_NORMAL] == pytest.approx(film * p + contact, rel=1e-12)
    assert r == pytest.approx(film * p + contact, rel=1e-12)


def test_fluid_leaves_the_layer():
    data = seed_like(fluid=True, beta=1e-4, rigi_nor=100.0)
    state = np.zeros((1, L.N_STATE))
    state[0, L.S_IN_LAYER], state[0, L.S_LAYER] = 1.0, 0.002
    r, _, trial, out = evaluate(data, 0.003, 0.01, state=state)
    assert trial[L.S_IN_LAYER] == 0.0 and trial[L.S_LAYER] == 0.0
    assert r == pytest.approx(1e-4 * (0.01 / 0.003) ** 2, rel=1e-12)  # film only, p = 1


def test_deep_in_the_layer_only_dry_contact_remains():
    kn = 100.0
    data = seed_like(fluid=True, beta=1e-4, alpha=-0.05, rigi_nor=kn)
    state = np.zeros((1, L.N_STATE))
    state[0, L.S_IN_LAYER], state[0, L.S_LAYER] = 1.0, 0.004
    r, mass, _, out = evaluate(data, 0.0015, 0.01, a=5.0, state=state)  # d ≤ CL/2: p = 0
    assert mass == M  # the added mass is weighted by p = 0
    assert r == pytest.approx(kn * (0.004 - 0.0015), rel=1e-12)
    assert out[L.O_FORCE_NORMAL] == pytest.approx(kn * 0.0025, rel=1e-12)


def test_fluid_choc_penetrating_outside_the_layer_gets_full_contact():
    kn = 1e5
    data = seed_like(fluid=True, beta=1e-4, rigi_nor=kn)
    r, _, _, out = evaluate(data, -1e-4, -0.5)
    assert r == pytest.approx(kn * 1e-4, rel=1e-10)
    assert out[L.O_FORCE_NORMAL] == pytest.approx(kn * 1e-4, rel=1e-10)


@pytest.mark.parametrize("d, vn, expected", [
    (0.001, -1.0, 0.0),  # open gap: no force
    (-0.001, 0.0, 1e6 * 0.001),  # spring only
    (-0.001, -0.5, 1e6 * 0.001 + 300.0 * 0.5),  # approaching: spring + dashpot
    (-0.001, 2.0, 1e6 * 0.001 - 300.0 * 2.0),  # leaving: dashpot reduces the force
    (-0.001, 5.0, 0.0),  # leaving fast: the contact never pulls
])
def test_dry_contact_with_damping(d, vn, expected):
    data = seed_like(rigi_nor=1e6, amor_nor=300.0)
    r, mass, _, out = evaluate(data, d, vn)
    assert r == pytest.approx(expected, rel=1e-9, abs=1e-9)
    assert out[L.O_FORCE_NORMAL] == pytest.approx(expected, rel=1e-9, abs=1e-9)
    assert mass == M


# ----------------------------------------------------------------------------- friction

COS, SIN = 0.6, 0.8  # a generic normal: t1 = (0, −0.8, 0.6), t2 = local x


def friction(state, rel, vel, fn=100.0, mu=0.3, kt=1e4, ct=5.0, t1_only=False):
    trial = state.copy()
    ft = F.friction_force(fn, mu, mu, kt, ct, np.asarray(rel, float), np.asarray(vel, float),
                          COS, SIN, state, trial, t1_only)
    return ft, trial


def fresh_state(anchor=(0.0, 0.0, 0.0), stick=0.0, vt_prev=(0.0, 0.0)):
    state = np.zeros(L.N_STATE)
    state[L.S_STICK] = stick
    state[L.S_ANCHOR:L.S_ANCHOR + 3] = anchor
    state[L.S_VT_PREV:L.S_VT_PREV + 2] = vt_prev
    return state


def test_sliding_force_opposes_the_tangential_velocity():
    vel = (0.5, -0.8 * 2.0, 0.6 * 2.0)  # vt1 = 2, vt2 = 0.5
    (ft1, ft2), trial = friction(fresh_state(vt_prev=(1.0, 0.0)), (0.1, 0.2, 0.3), vel)
    speed = math.hypot(2.0, 0.5)
    assert (ft1, ft2) == pytest.approx((-30.0 * 2.0 / speed, -30.0 * 0.5 / speed))
    assert trial[L.S_STICK] == 0.0
    assert list(trial[L.S_ANCHOR:L.S_ANCHOR + 3]) == [0.1, 0.2, 0.3]  # anchor follows
    assert list(trial[L.S_VT_PREV:L.S_VT_PREV + 2]) == pytest.approx([2.0, 0.5])


def test_reversal_sticks_with_the_tangential_spring_and_dashpot():
    anchor = (0.01, 0.02, 0.03)
    rel = (0.0105, 0.02 - 0.8 * 0.001, 0.03 + 0.6 * 0.001)  # Δt1 = 1 mm, Δt2 = 0.5 mm
    vel = (0.0, -0.8 * -0.2, 0.6 * -0.2)  # vt1 = −0.2 reverses vt_prev = (+1, 0)
    (ft1, ft2), trial = friction(fresh_state(anchor, vt_prev=(1.0, 0.0)), rel, vel)
    assert ft1 == pytest.approx(-1e4 * 0.001 - 5.0 * -0.2)
    assert ft2 == pytest.approx(-1e4 * 0.0005)
    assert math.hypot(ft1, ft2) <= 30.0
    assert trial[L.S_STICK] == 1.0
    assert list(trial[L.S_ANCHOR:L.S_ANCHOR + 3]) == list(anchor)


def test_sticking_contact_slips_above_the_coulomb_limit():
    rel = (0.0, -0.8 * 0.01, 0.6 * 0.01)  # Δt1 = 1 cm → spring 100 N > μ Fn = 30 N
    vel = (0.0, -0.8 * 0.1, 0.6 * 0.1)
    (ft1, ft2), trial = friction(fresh_state(stick=1.0), rel, vel)
    assert (ft1, ft2) == pytest.approx((-30.0, 0.0))
    assert trial[L.S_STICK] == 0.0
    assert trial[L.S_ANCHOR:L.S_ANCHOR + 3] == pytest.approx(rel)


def test_slow_contact_without_history_sticks():
    (ft1, ft2), trial = friction(fresh_state(), (0.0, 0.0, 0.0), (1e-7, 0.0, 0.0))
    assert (ft1, ft2) == pytest.approx((0.0, -5.0 * 1e-7))
    assert trial[L.S_STICK] == 1.0


def test_unidirectional_sliding_opposes_the_first_tangent_speed_alone():
    # vt1 = 2, vt2 = 0.5: the 2016 UNIDIRECTIONNEL law slides with μ Fn = 30 N along t1
    # (not 30·2/|vt|), and nothing along t2
    vel = (0.5, -0.8 * 2.0, 0.6 * 2.0)
    (ft1, ft2), trial = friction(fresh_state(vt_prev=(1.0, 0.0)), (0.1, 0.2, 0.3), vel,
                                 t1_only=True)
    assert (ft1, ft2) == pytest.approx((-30.0, 0.0))
    assert trial[L.S_STICK] == 0.0
    assert list(trial[L.S_VT_PREV:L.S_VT_PREV + 2]) == pytest.approx([2.0, 0.5])


def test_unidirectional_stick_ignores_the_second_tangent_and_its_reversal_counts():
    anchor = (0.01, 0.02, 0.03)
    # Δt1 = 1 mm, Δt2 = 5 mm: the t2 spring (50 N) would make the plane law slide, the
    # t1-only law keeps the t1 spring 10 N + dashpot and sticks
    rel = (0.015, 0.02 - 0.8 * 0.001, 0.03 + 0.6 * 0.001)
    vel = (-0.3, -0.8 * 0.2, 0.6 * 0.2)  # vt1 = 0.2 with vt_prev = (1, 1): v·v_prev < 0
    (ft1, ft2), trial = friction(fresh_state(anchor, vt_prev=(1.0, 1.0)), rel, vel,
                                 t1_only=True)
    assert ft1 == pytest.approx(-1e4 * 0.001 - 5.0 * 0.2) and ft2 == 0.0
    assert trial[L.S_STICK] == 1.0
    (pt1, pt2), plane = friction(fresh_state(anchor, vt_prev=(1.0, 1.0)), rel, vel)
    assert plane[L.S_STICK] == 0.0 and pt2 != 0.0


def test_unidirectional_slow_t1_motion_sticks_whatever_the_t2_speed():
    # |vt1| = 1e-7 is below the sliding speed even though vt2 = 1 m/s
    (ft1, ft2), trial = friction(fresh_state(), (0.0, 0.0, 0.0),
                                 (1.0, -0.8 * 1e-7, 0.6 * 1e-7), t1_only=True)
    assert ft1 == pytest.approx(-5.0 * 1e-7) and ft2 == 0.0
    assert trial[L.S_STICK] == 1.0


def test_friction_force_enters_the_local_force_of_a_dry_choc():
    """A PLAN_Y obstacle, node at y = JEU + δ: F_n = K δ, sliding along local x (the
    obstacle axis) at 1 m/s: the local x force is −μ F_n."""
    choc = Choc("PLAN_Y", phi1=np.array([[0.0, 1.0], [1.0, 0.0], [0.0, 0.0]]),
                frame=np.eye(3), x1=np.zeros(3), jeu=0.01, rigi_nor=1e5, coulomb=0.4,
                rigi_tan=1e5)
    data = pack(TransientProblem(np.ones(2), np.zeros(2), np.zeros(2), 0.0, 1e-5, 1,
                                 chocs=[choc]))
    q, v = np.array([0.0101, 0.0]), np.array([0.0, 1.0])  # y = 0.0101, vx = 1
    state = np.zeros((1, L.N_STATE))
    trial, r, mass = np.zeros_like(state), np.zeros(2), np.ones(2)
    out = np.zeros((1, L.N_OUT))
    F.choc_contribution(0, q, v, np.zeros(2), data.choc_flags, data.choc_params,
                        data.choc_modes, data.choc_geometry, data.added_mass_shape, state,
                        trial, r, mass, np.zeros((5, 3)), out)
    fn = 1e5 * 1e-4
    assert out[0, L.O_FORCE_NORMAL] == pytest.approx(fn, rel=1e-9)
    local = out[0, L.O_FORCE_LOCAL:L.O_FORCE_LOCAL + 3]
    assert local == pytest.approx([-0.4 * fn, -fn, 0.0], rel=1e-9)
    # the friction force along (t1, t2) is archived too: t2 is local x
    assert out[0, L.O_FORCE_TANG + 1] == pytest.approx(-0.4 * fn, rel=1e-9)
    assert out[0, L.O_CONTACT] == 1.0
    assert r == pytest.approx([-fn, -0.4 * fn], rel=1e-9)  # mode 1 = DY, mode 2 = DX


def test_the_stick_spring_starts_from_the_last_sliding_force():
    """The preload of longtail_nonlinear.md §6.2: sliding stores its force F_a; when the
    contact sticks next, F_t = F_a − RIGI_TAN·Δ − AMOR_TAN·v_t, and F_a is kept."""
    vel = (0.5, -0.8 * 2.0, 0.6 * 2.0)  # vt = (2, 0.5): slides
    (s1, s2), slid = friction(fresh_state(vt_prev=(1.0, 0.0)), (0.1, 0.2, 0.3), vel)
    assert list(slid[L.S_PRELOAD:L.S_PRELOAD + 2]) == [s1, s2]
    # then a reversal: the spring acts from the anchor, on top of the preload
    rel = (0.1 + 0.0005, 0.2 + 0.8 * 0.001, 0.3 - 0.6 * 0.001)  # Δ = (−1 mm, 0.5 mm)
    back = (0.0, -0.8 * -0.2, 0.6 * -0.2)  # vt1 = −0.2
    (ft1, ft2), stuck = friction(slid, rel, back)
    assert stuck[L.S_STICK] == 1.0
    assert ft1 == pytest.approx(s1 - 1e4 * -0.001 - 5.0 * -0.2)
    assert ft2 == pytest.approx(s2 - 1e4 * 0.0005)
    assert abs(ft1 - (-1e4 * -0.001 - 5.0 * -0.2)) > 10.0  # the preload does count
    assert list(stuck[L.S_PRELOAD:L.S_PRELOAD + 2]) == [s1, s2]
    # out of contact the preload is forgotten
    opened = slid.copy()
    F.reset_friction(opened, np.zeros(3))
    assert list(opened[L.S_PRELOAD:L.S_PRELOAD + 2]) == [0.0, 0.0]
