"""Draw the figures of docs/nonlinear_laws.md from runs of the engine's kernels.

    .venv/bin/python docs/figures/nonlinear_laws.py

Each figure plots what a run computed (the kernels' plain-Python twin, on the one-mode
problems below): the force of the law against its displacement or velocity.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ressort.commands.links import device_axes  # noqa: E402
from ressort.numerics import layout as L  # noqa: E402
from ressort.numerics.driver import integrate  # noqa: E402
from ressort.numerics.obstacle_frame import local_frame  # noqa: E402
from ressort.numerics.problem import Choc, Excitation, Relation, TransientProblem  # noqa: E402

HERE = Path(__file__).resolve().parent


def records(problem: TransientProblem) -> dict[str, np.ndarray]:
    parts: list[tuple[np.ndarray, ...]] = []
    integrate(problem, lambda c: parts.append((c.t.copy(), c.q.copy(), c.v.copy(),
                                              c.a.copy(), c.choc.copy())) is None,
              interpreted=True)
    t, q, v, a, choc = (np.concatenate([p[k] for p in parts]) for k in range(5))
    return {"t": t, "q": q[:, 0], "v": v[:, 0], "a": a[:, 0], "choc": choc}


def unit_x() -> np.ndarray:
    phi = np.zeros((3, 1))
    phi[0, 0] = 1.0
    return phi


def flambage() -> dict[str, np.ndarray]:
    stop = Choc(obstacle="PLAN_Y", phi1=unit_x(), frame=local_frame((0.0, 1.0, 0.0)),
                x1=np.array([0.5, 0.0, 0.0]), jeu=0.5, rigi_nor=8.0, law="FLAMBAGE",
                fnor_crit=4.0, fnor_post=2.0, rigi_nor_post=4.0)
    return records(TransientProblem(mass=np.array([2.0]), stiffness=np.array([0.0]),
                                    damping=np.zeros(1), t0=0.0, dt=1.0e-3, n_steps=5000,
                                    chocs=[stop], v0=np.array([3.0])))


def anti_sism() -> dict[str, np.ndarray]:
    x1, x2 = np.zeros(3), np.array([1.0, 0.0, 0.0])
    frame, _, length = device_axes(x1, x2)
    device = Choc(obstacle="BI_PLAN_Y", phi1=unit_x(), phi2=np.zeros((3, 1)), frame=frame,
                  x1=x1, x2=x2, origin=0.5 * (x1 + x2), dist_1=0.5 * length,
                  dist_2=0.5 * length, law="ANTI_SISM", rigi_k1=100.0, rigi_k2=10.0,
                  seuil_fx=5.0, c=2.0, puis_alpha=0.5, dx_max=0.1)
    return records(TransientProblem(mass=np.array([1.0]), stiffness=np.array([0.0]),
                                    damping=np.zeros(1), t0=0.0, dt=1.0e-3, n_steps=3000,
                                    chocs=[device], q0=np.array([0.3])))


def dashpot() -> dict[str, np.ndarray]:
    law = Relation("VITE", np.array([1.0]), program=(("const", -4.0), ("param", 0.0),
                                                     ("mul", 0.0)))
    return records(TransientProblem(mass=np.array([2.0]), stiffness=np.array([800.0]),
                                    damping=np.zeros(1), t0=0.0, dt=1.0e-4, n_steps=5000,
                                    relations=[law], q0=np.array([0.01])))


def friction() -> dict[str, np.ndarray]:
    """A block pressed by 100 N on a PLAN_Y plane, oscillating on a spring along the plane:
    it sticks while the spring force is below μ_s N, slides against μ_d N."""
    phi = np.zeros((3, 2))
    phi[1, 0] = 1.0  # mode 1: DY (normal), mode 2: DX (along the plane)
    phi[0, 1] = 1.0
    block = Choc(obstacle="PLAN_Y", phi1=phi, frame=local_frame((0.0, 0.0, 1.0)),
                 x1=np.zeros(3), jeu=0.01, rigi_nor=1.0e6, rigi_tan=1.0e6, amor_tan=2.0e3,
                 coulomb=0.2, coulomb_stat=0.3)
    press = Excitation(vector=np.array([100.0, 0.0]))
    return records(TransientProblem(mass=np.array([1.0, 1.0]),
                                    stiffness=np.array([0.0, 1.0e4]), damping=np.zeros(2),
                                    t0=0.0, dt=1.0e-5, n_steps=30000, excitations=[press],
                                    chocs=[block], q0=np.array([0.01 + 1.0e-4, 0.01]),
                                    archive_every=5))


def draw() -> None:
    figure, axes = plt.subplots(2, 2, figsize=(10, 8))
    run = flambage()
    axes[0, 0].plot(run["q"], run["choc"][:, 0, L.O_FORCE_NORMAL])
    axes[0, 0].set(title="FLAMBAGE: buckling at F_c, plateau F_p, crush kept",
                   xlabel="penetration (m)", ylabel="normal force (N)")
    run = anti_sism()
    axes[0, 1].plot(run["choc"][:, 0, L.O_DISTANCE], run["choc"][:, 0, L.O_FORCE_NORMAL])
    axes[0, 1].set(title="ANTI_SISM: smoothed bilinear spring + viscous term",
                   xlabel="elongation d (m)", ylabel="device force F (N)")
    run = dashpot()  # no other force than the spring's: the relation's is m a + k q
    axes[1, 0].plot(run["v"], 2.0 * run["a"] + 800.0 * run["q"], label="run: m a + k q")
    axes[1, 0].plot(run["v"], -4.0 * run["v"], "--", label="the law: −4 v")
    axes[1, 0].legend()
    axes[1, 0].set(title="RELA_EFFO_VITE f(v) = −4 v: a viscous dashpot",
                   xlabel="velocity (m/s)", ylabel="relation force (N)")
    run = friction()
    axes[1, 1].plot(1.0e3 * run["choc"][:, 0, L.O_POSITION_1 + 2],
                    run["choc"][:, 0, L.O_FORCE_TANG])
    axes[1, 1].set(title="COULOMB_STAT_DYNA, pressed by 100 N:\nsticks below 30 N, "
                         "slides at 20 N", xlabel="tangential position (mm)",
                   ylabel="friction force (N)")
    for axis in axes.flat:
        axis.grid(True, alpha=0.3)
    figure.tight_layout()
    figure.savefig(HERE / "nonlinear_laws.png", dpi=90)


if __name__ == "__main__":
    draw()
    print(HERE / "nonlinear_laws.png")
