"""Dry contact and Coulomb friction in motion, against analytical solutions: a mass
bouncing on a stiff wall, and a block sliding / sticking on a plane."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ressort.numerics import layout as L
from ressort.numerics.driver import run_in_memory
from ressort.numerics.problem import Choc, Excitation, TransientProblem

# ----------------------------------------------------------------------------- bounce

MASS, KN, GAP, V0, DT = 1.0, 1.0e6, 0.01, 1.0, 1.0e-6


def bounce(amor_nor: float = 0.0) -> TransientProblem:
    """One mode = DY of a node at the origin, PLAN_Y wall at y = JEU, moving at V0."""
    wall = Choc("PLAN_Y", phi1=np.array([[0.0], [1.0], [0.0]]), frame=np.eye(3),
                x1=np.zeros(3), jeu=GAP, rigi_nor=KN, amor_nor=amor_nor)
    return TransientProblem(np.array([MASS]), np.zeros(1), np.zeros(1), 0.0, DT, 20_000,
                            archive_every=1, chocs=[wall], v0=np.array([V0]))


def test_elastic_bounce_keeps_the_energy_and_penetrates_v_sqrt_m_over_k():
    result = run_in_memory(bounce())
    v_after = result.v[-1, 0]
    # symplectic Euler conserves a modified energy; entering and leaving contact
    # between steps costs O(ω_c·dt) = 1e-3 of it at most
    omega_dt = math.sqrt(KN / MASS) * DT
    assert 0.5 * MASS * v_after ** 2 == pytest.approx(0.5 * MASS * V0 ** 2, rel=omega_dt)
    assert v_after < 0.0  # it came back
    penetration = -result.choc[:, 0, L.O_DISTANCE].min()
    assert penetration == pytest.approx(V0 * math.sqrt(MASS / KN), rel=2 * omega_dt)
    peak = result.choc[:, 0, L.O_FORCE_NORMAL].max()
    assert penetration == pytest.approx(peak / KN, rel=1e-6)  # δ = F/RIGI_NOR
    contact = result.t[result.choc[:, 0, L.O_FORCE_NORMAL] > 0.0]
    duration = contact[-1] - contact[0]
    assert duration == pytest.approx(math.pi * math.sqrt(MASS / KN), abs=3 * DT)


def test_damped_bounce_restitution_matches_the_exact_contact_ode():
    """Kelvin–Voigt wall: the mass leaves when K·δ + C·δ' reaches zero (the wall never
    pulls). The exact rebound speed comes from solving that ODE with scipy."""
    zeta = 0.05
    cn = 2.0 * zeta * math.sqrt(KN * MASS)
    result = run_in_memory(bounce(cn))

    def contact(_t, y):  # y = (penetration, its rate)
        return [y[1], -(KN * y[0] + cn * y[1]) / MASS]

    def released(_t, y):
        return KN * y[0] + cn * y[1]
    released.terminal, released.direction = True, -1
    exact = solve_ivp(contact, (0.0, 1.0), [0.0, V0], events=released, rtol=1e-12,
                      atol=1e-15)
    rebound = -exact.y_events[0][0][1]
    assert rebound / V0 < math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)) + 0.05
    assert -result.v[-1, 0] == pytest.approx(rebound, rel=2e-3)


# ----------------------------------------------------------------------------- friction

G, MU, KT = 9.81, 0.3, 1.0e6


def block(v0: float = 0.0, pull: float = 0.0, n_steps: int = 50_000) -> TransientProblem:
    """A unit mass pressed on a PLAN_Y wall by its weight (mode 2 = DY), free to slide
    along the obstacle axis X (mode 1 = DX), pulled along X by ``pull``."""
    wall = Choc("PLAN_Y", phi1=np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]),
                frame=np.eye(3), x1=np.zeros(3), jeu=GAP, rigi_nor=KN,
                amor_nor=2.0 * math.sqrt(KN), rigi_tan=KT, amor_tan=math.sqrt(KT), coulomb=MU)
    weight = Excitation(np.array([pull, G]), coef=1.0)  # F_x = pull, F_y = m g
    resting = GAP + G / KN  # static penetration m g / K
    return TransientProblem(np.ones(2), np.zeros(2), np.zeros(2), 0.0, 1.0e-5, n_steps,
                            archive_every=10, excitations=[weight], chocs=[wall],
                            q0=np.array([0.0, resting]), v0=np.array([v0, 0.0]))


def test_sliding_block_decelerates_at_mu_g_and_then_sticks():
    v0 = 1.0
    result = run_in_memory(block(v0=v0))
    t, x, vx = result.t, result.q[:, 0], result.v[:, 0]
    t_stop, x_stop = v0 / (MU * G), v0 ** 2 / (2 * MU * G)
    sliding = t < 0.9 * t_stop
    assert vx[sliding] == pytest.approx(v0 - MU * G * t[sliding], abs=2e-4)
    assert result.choc[sliding, 0, L.O_FORCE_LOCAL] == pytest.approx(-MU * G, rel=1e-3)
    stuck = t > t_stop + 0.02
    assert np.all(np.abs(vx[stuck]) < 1e-4)
    assert x[stuck] == pytest.approx(x_stop, rel=1e-3)
    assert np.ptp(x[stuck]) < 1e-6  # it stays where it stopped


def test_pull_below_the_coulomb_limit_sticks_elastically():
    pull = 0.5 * MU * G
    result = run_in_memory(block(pull=pull, n_steps=20_000))
    late = result.t > 0.1
    # the tangential spring holds the load: deflection pull / RIGI_TAN, no sliding
    assert result.q[late, 0] == pytest.approx(pull / KT, rel=0.05)
    assert np.all(np.abs(result.v[late, 0]) < 1e-4)


def test_pull_above_the_coulomb_limit_slides_with_the_net_force():
    pull = 2.0 * MU * G
    result = run_in_memory(block(pull=pull, n_steps=20_000))
    t, x = result.t, result.q[:, 0]
    assert x[-1] == pytest.approx(0.5 * (pull - MU * G) * t[-1] ** 2, rel=1e-2)
