"""Ready-made problems: the seed SDND111 runs and synthetic chains.

Used by the tests and the benchmark; built directly as ``TransientProblem`` values,
without going through a deck, so that the numerics can be checked on their own.
"""

from __future__ import annotations

import math

import numpy as np

from .obstacle_frame import local_frame
from .problem import Choc, Excitation, TransientProblem

# SDND111 data (fluid_film.md §7)
SEED_MASS = 25.0
SEED_STIFFNESS = 24674.0
SEED_FREQUENCY = 3.876
SEED_AMPLITUDE = -100.0
SEED_FILMS = {
    1: {"alpha": -0.08325, "beta": 0.07493, "chi": -0.9996e-6, "delta": -0.1665,
        "nmax_iter": 30, "resi_rela": 1.2e-2},
    2: {"alpha": -0.08325, "beta": 0.041625, "chi": 0.0, "delta": -0.1665,
        "nmax_iter": 20, "resi_rela": 1.0e-3},
}


def list_by_additions(start: float, stop: float, step: float) -> np.ndarray:
    """DEFI_LIST_REEL(DEBUT=start, INTERVALLE=_F(JUSQU_A=stop, PAS=step)) values.

    The reference builds the list by successive additions of the step, and sets the
    interval's last value to JUSQU_A exactly.
    """
    count = int(round((stop - start) / step))
    values = np.empty(count + 1)
    values[0] = start
    for i in range(1, count):
        values[i] = values[i - 1] + step
    values[count] = stop
    return values


def list_by_products(start: float, stop: float, step: float) -> np.ndarray:
    """The same list computed as start + i·step (last value JUSQU_A)."""
    count = int(round((stop - start) / step))
    values = start + np.arange(count + 1) * step
    values[count] = stop
    return values


def seed_excitation(abscissae: np.ndarray | None = None) -> Excitation:
    """FONC_MULT = CALC_FONC_INTERP of −100·sin(2π·3.876·t) on 0 … 8.1 s every 2.5 ms."""
    if abscissae is None:
        abscissae = list_by_additions(0.0, 8.1, 0.0025)
    omega = 2.0 * math.pi * SEED_FREQUENCY
    ordinates = np.array([SEED_AMPLITUDE * math.sin(omega * t) for t in abscissae])
    return Excitation(np.array([1.0]), abscissae=abscissae, ordinates=ordinates,
                      left="CONSTANT", right="EXCLU")


def seed_choc(run: int) -> Choc:
    """The seed's BI_PLAN_Z fluid choc between NO1 (1, 0, 0) and NO2 (0, 0, 0)."""
    film = SEED_FILMS[run]
    return Choc(
        "BI_PLAN_Z",
        phi1=np.array([[1.0], [0.0], [0.0]]),
        phi2=np.zeros((3, 1)),
        frame=local_frame((0.0, 0.0, 1.0), 0.0),
        x1=np.array([1.0, 0.0, 0.0]),
        x2=np.zeros(3),
        dist_1=0.4975, dist_2=0.4975,
        rigi_nor=2.0e10, rigi_tan=2.0e10, coulomb=0.0,
        fluid=True, alpha=film["alpha"], beta=film["beta"], chi=film["chi"],
        delta=film["delta"], name="LIAISON",
    )


def seed_problem(run: int, *, t_end: float = 2.0, dt: float = 1.0e-5,
                 archive_every: int = 10, abscissae: np.ndarray | None = None) -> TransientProblem:
    """SDND111 run 1 or 2: one mode (shape 1 at NO1 DX), m = 25, k = 24674."""
    film = SEED_FILMS[run]
    return TransientProblem(
        mass=np.array([SEED_MASS]), stiffness=np.array([SEED_STIFFNESS]),
        damping=np.zeros(1),
        t0=0.0, dt=dt, n_steps=TransientProblem.steps_between(0.0, t_end, dt),
        archive_every=archive_every,
        excitations=[seed_excitation(abscissae)],
        chocs=[seed_choc(run)],
        nmax_iter=film["nmax_iter"], resi_rela=film["resi_rela"],
    )


def chain_modes(n_masses: int, mass: float = 1.0, stiffness: float = 4.0e4):
    """Modes of a fixed–free chain of equal masses along X: (ω², Φ) mass-normalized."""
    k = np.zeros((n_masses, n_masses))
    for i in range(n_masses):
        k[i, i] = 2.0 * stiffness if i < n_masses - 1 else stiffness
        if i + 1 < n_masses:
            k[i, i + 1] = k[i + 1, i] = -stiffness
    omega2, shapes = np.linalg.eigh(k / mass)
    shapes = shapes / math.sqrt(mass)  # Φᵀ M Φ = I
    return omega2, shapes


def chain_problem(n_modes: int, n_chocs: int, *, n_steps: int = 1000, dt: float = 1.0e-5,
                  archive_every: int = 10, fluid: bool = True, friction: bool = False,
                  gap: float = 5.0e-3, force: float | None = None) -> TransientProblem:
    """A chain of ``n_modes`` masses (all its modes kept) with ``n_chocs`` chocs.

    Choc i links chain node ``nodes[i]`` (moving along X) to a fixed wall through a
    BI_PLAN_Z obstacle like the seed's (gap ``gap``); a harmonic force drives the free
    end (default amplitude: a static end displacement of 15 % of the gap). Fluid
    chocs use the seed's film coefficients scaled to unit modal masses.
    """
    stiffness = 4.0e4
    omega2, shapes = chain_modes(n_modes, stiffness=stiffness)
    if force is None:
        force = 0.15 * gap * stiffness / n_modes
    nodes = np.linspace(n_modes - 1, 0, num=max(n_chocs, 1), dtype=int)[:n_chocs]
    film = SEED_FILMS[1]
    chocs = []
    for i, node in enumerate(nodes):
        phi1 = np.zeros((3, n_modes))
        phi1[0] = shapes[node]
        chocs.append(Choc(
            "BI_PLAN_Z", phi1=phi1, phi2=np.zeros((3, n_modes)),
            frame=local_frame((0.0, 0.0, 1.0)),
            x1=np.array([1.0, 0.0, 0.0]), x2=np.zeros(3),
            dist_1=0.5 * (1.0 - gap), dist_2=0.5 * (1.0 - gap),
            rigi_nor=2.0e8, amor_nor=50.0, rigi_tan=2.0e8, amor_tan=50.0,
            coulomb=0.3 if friction else 0.0,
            fluid=fluid, alpha=film["alpha"] / 25.0, beta=film["beta"] / 25.0,
            chi=film["chi"] / 25.0, delta=film["delta"] / 25.0, name=f"C{i + 1}",
        ))
    times = np.linspace(0.0, 10.0, 4001)
    drive = np.sin(2.0 * math.pi * 3.876 * times)
    return TransientProblem(
        mass=np.ones(n_modes), stiffness=omega2.copy(),
        damping=2.0 * 0.01 * np.sqrt(omega2),
        t0=0.0, dt=dt, n_steps=n_steps, archive_every=archive_every,
        excitations=[Excitation(force * shapes[n_modes - 1].copy(), abscissae=times,
                                ordinates=drive, left="CONSTANT", right="CONSTANT")],
        chocs=chocs, nmax_iter=30, resi_rela=1.0e-3,
    )


def mixed_problem(n_steps: int = 2000, dt: float = 2.0e-5, archive_every: int = 7
                  ) -> TransientProblem:
    """Three modes, five chocs of five obstacle types, friction, a fluid choc whose
    boundary layer is entered (soft RIGI_NOR), two excitations: every branch of the
    force computation is exercised within a few thousand steps."""
    n = 3
    frequencies = np.array([5.0, 8.0, 13.0])
    omega2 = (2.0 * math.pi * frequencies) ** 2
    # modal displacements (global DX, DY, DZ × modes) of node A and node B
    phi_a = np.array([[1.0, 0.3, -0.2], [0.2, 1.0, 0.4], [-0.1, 0.5, 1.0]])
    phi_b = np.array([[0.4, -0.6, 0.3], [0.1, 0.2, -0.5], [0.6, 0.1, 0.2]])
    xa = np.array([0.0, 0.0, 0.0])
    xb = np.array([0.05, 0.0, 0.0])
    common = {"rigi_nor": 5.0e4, "amor_nor": 20.0, "rigi_tan": 4.0e4, "amor_tan": 10.0}
    chocs = [
        Choc("BI_PLAN_Z", phi1=phi_a, phi2=phi_b, frame=local_frame((0.0, 0.0, 1.0)),
             x1=xa, x2=xb, dist_1=0.02, dist_2=0.02, rigi_nor=1.0e3, amor_nor=5.0,
             rigi_tan=1.0e3, amor_tan=1.0, coulomb=0.2, fluid=True,
             alpha=-2.0e-3, beta=1.0e-3, chi=-1.0e-8, delta=-4.0e-3, name="FILM"),
        Choc("PLAN_Y", phi1=phi_a, frame=local_frame((1.0, 0.0, 0.0)), x1=xa,
             jeu=0.004, coulomb=0.3, name="PLANE_Y", **common),
        Choc("CERCLE", phi1=phi_a, frame=local_frame((0.0, 1.0, 0.0), 30.0), x1=xa,
             origin=np.array([0.0, 0.0, 0.001]), jeu=0.005, coulomb=0.25, name="RING",
             **common),
        Choc("BI_CERCLE", phi1=phi_a, phi2=phi_b, frame=local_frame((1.0, 1.0, 0.0)),
             x1=xa, x2=np.array([0.0, 0.03, 0.0]), dist_1=0.012, dist_2=0.012,
             name="TUBES", **common),
        Choc("PLAN_Z", phi1=phi_b, frame=local_frame((0.0, 0.0, 1.0)), x1=xb,
             jeu=0.006, coulomb=0.1, name="PLANE_Z", **common),
    ]
    times = np.linspace(0.0, 0.2, 81)
    return TransientProblem(
        mass=np.ones(n), stiffness=omega2, damping=2.0 * 0.02 * np.sqrt(omega2),
        t0=0.0, dt=dt, n_steps=n_steps, archive_every=archive_every,
        excitations=[
            Excitation(np.array([60.0, -40.0, 80.0]), abscissae=times,
                       ordinates=np.sin(2.0 * math.pi * 9.0 * times),
                       left="LINEAIRE", right="LINEAIRE"),
            Excitation(np.array([5.0, 2.0, -3.0]), coef=1.5),
        ],
        chocs=chocs, q0=np.array([0.002, -0.001, 0.0]), v0=np.array([0.05, 0.1, -0.08]),
        nmax_iter=50, resi_rela=1.0e-6,
    )
