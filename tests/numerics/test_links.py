"""The laws of longtail_nonlinear.md §3–§6 in the kernels (plain-Python twin), each
against an independent expectation: closed forms, and scipy's ODE solver on the same
equations (``solve_ivp``, a second integrator written here from the spec's formulas)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ressort.numerics import layout as L
from ressort.numerics._jit import interpreted_module
from ressort.numerics.driver import integrate
from ressort.numerics.obstacle_frame import local_frame
from ressort.numerics.problem import Choc, Relation, TransientProblem
from ressort.numerics.schemes.setup import SchemeSettings

flambage = interpreted_module("links.flambage")
anti_sism = interpreted_module("links.anti_sism")
save_slots = interpreted_module("links.save_slots")
forces = interpreted_module("forces")


def run(problem: TransientProblem, scheme: str = "EULER", **settings) -> dict:
    """Every archived record of ``problem`` under ``scheme`` (the twin kernels)."""
    parts: list[tuple[np.ndarray, ...]] = []

    def keep(chunk) -> bool:
        parts.append((chunk.t.copy(), chunk.q.copy(), chunk.v.copy(), chunk.choc.copy()))
        return True

    options = None if scheme == "EULER" else SchemeSettings(
        scheme=scheme, t_end=problem.t0 + problem.n_steps * problem.dt, **settings)
    integrate(problem, keep, options, interpreted=True)
    t, q, v, choc = (np.concatenate([p[k] for p in parts]) for k in range(4))
    return {"t": t, "q": q, "v": v, "choc": choc}


# ------------------------------------------------------------------------------ FLAMBAGE


def test_flambage_law_branches() -> None:
    law = flambage.flambage_force
    k, fc, fp, kp = 8.0, 4.0, 2.0, 4.0
    assert law(0.25, -1.0, k, fc, fp, kp, 0.0) == (2.0, 0.0)  # elastic loading
    force, crush = law(0.6, -1.0, k, fc, fp, kp, 0.0)  # buckles: F_c, crush r = 0 → 1e-20
    assert (force, crush) == (4.0, flambage.FIRST_CRUSH_FLOOR)
    assert law(0.6, -1.0, 8.0, 4.0, 1.0, 4.0, 0.0) == (4.0, 0.25)  # r = 0.5 − 0.25
    assert law(1.5, -1.0, k, fc, fp, kp, 1.0) == (2.0, 1.0)  # plateau: δ = p − F_p/k_p
    assert law(1.2, -1.0, k, fc, fp, kp, 1.0) == pytest.approx((0.8, 1.0))  # reloading
    assert law(1.2, 1.0, k, fc, fp, kp, 1.0) == pytest.approx((0.8, 1.0))  # unloading
    assert law(1.7, 1.0, k, fc, fp, kp, 1.0) == pytest.approx((2.8, 1.0))  # v_n > 0: elastic
    assert law(0.9, -1.0, k, fc, fp, kp, 1.0) == (0.0, 1.0)  # inside the crush: no force


def buckling_stop(**changes) -> TransientProblem:
    """A mass m = 2 hitting a FLAMBAGE stop at v0 = 3 (k = 8, F_c = 4, F_p = 2, k_p = 4)."""
    phi = np.zeros((3, 1))
    phi[0, 0] = 1.0
    choc = Choc(obstacle="PLAN_Y", phi1=phi, frame=local_frame((0.0, 1.0, 0.0)),
                x1=np.array([0.5, 0.0, 0.0]), jeu=0.5, rigi_nor=8.0, law="FLAMBAGE",
                fnor_crit=4.0, fnor_post=2.0, rigi_nor_post=4.0, name="N1")
    values = dict(mass=np.array([2.0]), stiffness=np.array([0.0]), damping=np.zeros(1),
                  t0=0.0, dt=1.0e-3, n_steps=5000, chocs=[choc], v0=np.array([3.0]))
    values.update(changes)
    return TransientProblem(**values)


@pytest.mark.parametrize("scheme", ["EULER", "DEVOGE", "RUNGE_KUTTA_54"])
def test_a_stop_crushes_at_its_buckling_load_and_keeps_its_residual_crush(scheme) -> None:
    records = run(buckling_stop(), scheme, dt_max=1.0e-3)
    crush = records["choc"][:, 0, L.O_CRUSH]
    force = records["choc"][:, 0, L.O_FORCE_NORMAL]
    t_b = math.asin(4.0 * 2.0 / (8.0 * 3.0)) / 2.0
    v_b = 3.0 * math.cos(2.0 * t_b)
    assert records["t"][np.argmax(crush > 0.0)] == pytest.approx(t_b, abs=2.0e-3)
    assert np.all(np.diff(crush) >= 0.0)  # the crush never decreases
    assert force.max() <= 4.0 * (1.0 + 1.0e-12)  # never above F_c
    assert crush[-1] == pytest.approx(0.5 + 2.0 * v_b**2 / 4.0 - 0.5, rel=2.0e-3)  # = 4
    # it leaves the stop at the residual crush with velocity −F_p/sqrt(k_p m)
    assert records["v"][-1, 0] == pytest.approx(-2.0 / math.sqrt(8.0), rel=2.0e-3)


def test_a_restart_carries_the_crush() -> None:
    first = run(buckling_stop(n_steps=1000))
    crush = float(first["choc"][-1, 0, L.O_CRUSH])
    assert crush > 0.0
    stop = buckling_stop().chocs[0]
    stop.crush_init = crush
    second = run(buckling_stop(t0=1.0, n_steps=4000, q0=first["q"][-1], v0=first["v"][-1],
                               chocs=[stop]))
    whole = run(buckling_stop())
    assert second["choc"][-1, 0, L.O_CRUSH] == pytest.approx(whole["choc"][-1, 0, L.O_CRUSH],
                                                             rel=1.0e-9)


def test_adapt_restarts_its_trial_crush_at_zero() -> None:
    """The reference's quirk (§2.4): after a restart, ADAPT's first trial evaluation sees
    no crush, so a link pressed beyond F_c/k buckles again (crush 1e-20); here the link
    unloads (v_n > 0), so the elastic branch then starts from that crush: force k_p p.
    The accepted initial record keeps the restart's crush."""
    stop = buckling_stop().chocs[0]
    stop.crush_init = 1.0
    records = run(buckling_stop(q0=np.array([1.8]), v0=np.array([-1.0e-9]), chocs=[stop],
                                n_steps=2), "ADAPT_ORDRE2", dt_max=1.0e-3)
    assert records["choc"][0, 0, L.O_CRUSH] == 1.0
    assert records["choc"][0, 0, L.O_FORCE_NORMAL] == pytest.approx(4.0 * 0.8)  # k_p (p − δ)
    assert records["choc"][1, 0, L.O_CRUSH] == flambage.FIRST_CRUSH_FLOOR
    assert records["choc"][1, 0, L.O_FORCE_NORMAL] == pytest.approx(4.0 * 1.8, rel=1e-5)


def test_adapt_copies_only_fourteen_saved_reals() -> None:
    out = np.arange(3 * L.N_OUT, dtype=float).reshape(3, L.N_OUT) + 1.0
    saved = np.zeros_like(out)
    save_slots.copy_saved_slots(out, saved)
    for k in range(L.N_OUT):
        slot = save_slots.save_slot(k)
        for i in range(3):
            reached = slot < 0 or 3 * slot + i < 14
            assert saved[i, k] == (out[i, k] if reached else 0.0)
    assert saved[1, L.O_VELOCITY_NORMAL] == 0.0 and saved[0, L.O_FORCE_NORMAL] != 0.0
    one = np.zeros((1, L.N_OUT))
    save_slots.copy_saved_slots(out[:1], one)
    assert np.array_equal(one, out[:1])  # one link: the whole array


# ------------------------------------------------------------------------------ ANTI_SISM


def device_force(d: float, vn: float, k1: float, k2: float, fy: float, c: float,
                 alpha: float, xmax: float) -> float:
    force = -k2 * d - (k1 - k2) * d / math.sqrt(1.0 + (k1 * d / fy) ** 2)
    if vn != 0.0:
        force -= c * math.copysign(1.0, vn) * abs(vn * d / xmax) ** alpha
    return force


def test_anti_sism_law_against_its_formula() -> None:
    for d, vn in ((0.0, 0.0), (0.01, 0.3), (-0.2, 1.5), (0.5, -2.0)):
        assert anti_sism.anti_sism_force(d, vn, 100.0, 10.0, 5.0, 2.0, 0.5, 0.1) == \
            pytest.approx(device_force(d, vn, 100.0, 10.0, 5.0, 2.0, 0.5, 0.1), rel=1e-14)
    # small elongations: a spring of stiffness k1; large: slope k2
    assert anti_sism.anti_sism_force(1.0e-6, 0.0, 100.0, 10.0, 5.0, 0.0, 0.0, 1.0) == \
        pytest.approx(-1.0e-4, rel=1e-8)
    big = [anti_sism.anti_sism_force(d, 0.0, 100.0, 10.0, 5.0, 0.0, 0.0, 1.0) for d in (10, 11)]
    assert big[0] - big[1] == pytest.approx(10.0, rel=1e-3)


def test_anti_sism_oscillator_against_scipy() -> None:
    """A mass on an anti-seismic device tied to a fixed node: RUNGE_KUTTA_54 against
    solve_ivp on m ü = −F(d = −u, ḋ = −u̇) (node 1 moves towards node 2)."""
    from ressort.commands.links import device_axes

    k1, k2, fy, c, alpha, xmax, m = 100.0, 10.0, 5.0, 2.0, 0.5, 0.1, 1.0
    x1, x2 = np.zeros(3), np.array([1.0, 0.0, 0.0])
    frame, _, length = device_axes(x1, x2)
    phi = np.zeros((3, 1))
    phi[0, 0] = 1.0
    link = Choc(obstacle="BI_PLAN_Y", phi1=phi, phi2=np.zeros((3, 1)), frame=frame, x1=x1,
                x2=x2, origin=0.5 * (x1 + x2), dist_1=0.5 * length, dist_2=0.5 * length,
                law="ANTI_SISM", rigi_k1=k1, rigi_k2=k2, seuil_fx=fy, c=c, puis_alpha=alpha,
                dx_max=xmax)
    problem = TransientProblem(mass=np.array([m]), stiffness=np.array([0.0]),
                               damping=np.zeros(1), t0=0.0, dt=1.0e-3, n_steps=2000,
                               chocs=[link], q0=np.array([0.3]))
    records = run(problem, "RUNGE_KUTTA_54", tolerance=1.0e-9, dt_max=1.0e-3)

    def rhs(_t, y):
        return [y[1], -device_force(-y[0], -y[1], k1, k2, fy, c, alpha, xmax) / m]

    exact = solve_ivp(rhs, (0.0, 2.0), [0.3, 0.0], t_eval=records["t"], rtol=1e-11,
                      atol=1e-13, method="DOP853")
    assert records["q"][:, 0] == pytest.approx(exact.y[0], abs=2.0e-6)
    force = records["choc"][:, 0, L.O_FORCE_NORMAL]
    d = records["choc"][:, 0, L.O_DISTANCE]
    assert d == pytest.approx(-records["q"][:, 0], abs=1e-12)  # the elongation
    assert force[0] == pytest.approx(device_force(-0.3, 0.0, k1, k2, fy, c, alpha, xmax))


# ------------------------------------------------------------------------------ relations


def oscillator(**changes) -> TransientProblem:
    values = dict(mass=np.array([2.0]), stiffness=np.array([800.0]), damping=np.zeros(1),
                  t0=0.0, dt=1.0e-4, n_steps=5000, q0=np.array([0.01]))
    values.update(changes)
    return TransientProblem(**values)


DASHPOT = (("const", -4.0), ("param", 0.0), ("mul", 0.0))  # f(v) = −4 v


def test_a_velocity_law_is_a_viscous_dashpot() -> None:
    viscous = run(oscillator(relations=[Relation("VITE", np.array([1.0]), program=DASHPOT)]))
    modal = run(oscillator(damping=np.array([4.0])))
    assert viscous["q"][:, 0] == pytest.approx(modal["q"][:, 0], rel=1e-12, abs=1e-16)
    xi, w = 4.0 / (2.0 * 2.0 * 20.0), 20.0
    wd = w * math.sqrt(1.0 - xi**2)
    t = viscous["t"]
    exact = 0.01 * np.exp(-xi * w * t) * (np.cos(wd * t) + xi * w / wd * np.sin(wd * t))
    assert viscous["q"][:, 0] == pytest.approx(exact, abs=2.0e-5)  # EULER: first order


@pytest.mark.parametrize("scheme", ["DEVOGE", "ADAPT_ORDRE2", "RUNGE_KUTTA_54"])
def test_a_tabulated_displacement_law_is_an_added_spring(scheme) -> None:
    spring = Relation("DEPL", np.array([1.0]), abscissae=np.array([-1.0, 1.0]),
                      ordinates=np.array([400.0, -400.0]))
    records = run(oscillator(relations=[spring], n_steps=2000), scheme, dt_max=1.0e-4,
                  tolerance=1.0e-9)
    exact = 0.01 * np.cos(math.sqrt(1200.0 / 2.0) * records["t"])
    assert records["q"][:, 0] == pytest.approx(exact, abs=5.0e-6)


def test_an_excluded_function_outside_its_range_stops_the_run() -> None:
    from ressort.numerics.errors import NonFiniteState

    spring = Relation("DEPL", np.array([1.0]), abscissae=np.array([-1.0e-3, 1.0e-3]),
                      ordinates=np.array([0.4, -0.4]))
    with pytest.raises(NonFiniteState):
        run(oscillator(relations=[spring]))


# ------------------------------------------------------------------------------ COULOMB_STAT_DYNA


def test_static_and_dynamic_coefficients() -> None:
    """A stuck contact holds any force up to μ_s F_n; beyond, it slides against μ_d F_n."""
    state = np.zeros(L.N_STATE)
    trial = np.zeros(L.N_STATE)
    rel = np.array([0.0, 0.0, 2.5e-4])  # the spring's extension along t1 (= local z)
    still = np.zeros(3)
    ft1, _ = forces.friction_force(100.0, 0.2, 0.3, 1.0e5, 0.0, rel, still, 1.0, 0.0, state,
                                   trial)
    assert ft1 == pytest.approx(-25.0) and trial[L.S_STICK] == 1.0  # 25 < μ_s F_n = 30
    rel = np.array([0.0, 0.0, 3.5e-4])
    ft1, _ = forces.friction_force(100.0, 0.2, 0.3, 1.0e5, 0.0, rel, np.array([0, 0, 0.1]),
                                   1.0, 0.0, state, trial)
    assert ft1 == pytest.approx(-20.0) and trial[L.S_STICK] == 0.0  # slides: μ_d F_n
    assert trial[L.S_PRELOAD] == pytest.approx(-20.0)  # the next stick starts from it


# ------------------------------------------------------------------------------ ROTOR_FISS


def crack_problem(steps: int, dt: float) -> TransientProblem:
    """Two lips of a rotor along X, each with unit rotational inertias about Y and Z
    (modes: DRY and DRZ of NOEUD_D, then of NOEUD_G), coupled by a breathing crack
    K(φ) = 100 + 40 cos φ turning at Ω = 10 rad/s."""
    from ressort.numerics.problem import Crack

    d = np.zeros((3, 4))
    d[1, 0] = d[2, 1] = 1.0
    g = np.zeros((3, 4))
    g[1, 2] = g[2, 3] = 1.0
    stiffness = {"program": (("const", 100.0), ("const", 40.0), ("param", 0.0), ("cos", 0.0),
                             ("mul", 0.0), ("add", 0.0))}
    derivative = {"program": (("const", -40.0), ("param", 0.0), ("sin", 0.0), ("mul", 0.0))}
    crack = Crack(rotations_d=d, rotations_g=g, alpha=0.0, beta=0.0, angle0=0.3, speed=10.0,
                  stiffness=stiffness, derivative=derivative)
    return TransientProblem(mass=np.ones(4), stiffness=np.zeros(4), damping=np.zeros(4),
                            t0=0.0, dt=dt, n_steps=steps, cracks=[crack],
                            q0=np.array([0.01, 0.004, 0.0, 0.0]))


def crack_rhs(t: float, y: np.ndarray) -> list[float]:
    """The spec's moments (§7.3) for ``crack_problem``, written out."""
    theta = 0.3 + 10.0 * t
    cg, sg = math.cos(theta), math.sin(theta)
    frame = np.array([[1.0, 0.0, 0.0], [0.0, cg, sg], [0.0, -sg, cg]])
    rho = frame @ (np.array([0.0, y[2], y[3]]) - np.array([0.0, y[0], y[1]]))
    phi = math.atan2(rho[1], rho[2]) % (2.0 * math.pi)
    k, dk = 100.0 + 40.0 * math.cos(phi), -40.0 * math.sin(phi)
    moment = frame.T @ np.array([0.0, k * rho[1] + 0.5 * dk * rho[2],
                                 k * rho[2] - 0.5 * dk * rho[1]])
    return [*y[4:], moment[1], moment[2], -moment[1], -moment[2]]


def test_a_breathing_crack_against_scipy() -> None:
    records = run(crack_problem(20000, 2.0e-5))
    exact = solve_ivp(crack_rhs, (0.0, records["t"][-1]), [0.01, 0.004, 0.0, 0.0, 0, 0, 0, 0],
                      t_eval=records["t"], rtol=1e-10, atol=1e-13, method="DOP853")
    assert records["q"] == pytest.approx(exact.y[:4].T, abs=2.0e-5)  # EULER: first order
    # the crack only couples the lips: the total angular momentum stays zero
    assert records["v"].sum(axis=1)[-1] == pytest.approx(0.0, abs=1e-12)


def test_only_euler_takes_a_crack() -> None:
    from ressort.numerics.errors import ProblemError

    with pytest.raises(ProblemError):
        run(crack_problem(10, 1.0e-4), "DEVOGE")


def test_a_bad_function_of_an_excitation_or_a_relation_is_refused_by_name() -> None:
    from ressort.numerics.problem import Excitation, ProblemError, Relation

    base = dict(mass=np.ones(1), stiffness=np.ones(1), damping=np.zeros(1), t0=0.0,
                dt=1.0e-3, n_steps=2)
    decreasing = Relation("DEPL", np.ones(1), abscissae=np.array([0.0, -1.0]),
                          ordinates=np.zeros(2), name="RELA_EFFO_DEPL 1")
    unknown = Excitation(vector=np.ones(1), abscissae=np.array([0.0, 1.0]),
                         ordinates=np.zeros(2), left="LOIN")
    for extra, expected in (({"relations": [decreasing]},
                             "RELA_EFFO_DEPL 1: abscissae must increase strictly"),
                            ({"excitations": [unknown]},
                             "excitation 1: unknown prolongation 'LOIN'")):
        with pytest.raises(ProblemError, match=expected):
            TransientProblem(**base, **extra).arrays  # noqa: B018 — packing checks them
