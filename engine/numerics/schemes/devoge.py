"""DEVOGE (schemes.md §3): De Vogelaere's half-step scheme, fixed step, diagonal data.

Per mode, with g(F, q) = F/m − ω² q, c = 2 ξ ω (modal damping only), h = PAS:

```
start (t0): F2 = F(t0) + F_NL(q0, v0); F1 = F2; g2 = g(F2, q0)
    q1 = q0 − (h/2) v0 + (h²/8)(g2 − c v0)                      (state at t0 − h/2)
    v1 = [(4 + h c) v0 − h (g(F1, q1) + g2)] / (4 − h c)
    archive (t0, q0, v0, g2 − c v0); t = t0 + h/2
step (on entry t = t_n + h/2):
    q3 = q2 + (h/2) v2 + (h²/24)[4 g2 − g1 − c (4 v2 − v1)] ; v3* = (q3 − q2)/(h/2)
    F3 = F(t) + F_NL(q3, v3*)                                   (provisional velocity)
    v3 = 4/(4 + h c) [v2 + (h/4)(g2 + g3 − c v2)]
    q4 = q2 + h v2 + (h²/6)[g2 + 2 g3 − c (v2 + 2 v3)] ; v4* = (q4 − q3)/(h/2)
    t += h/2 ; F4 = F(t) + F_NL(q4, v4*)
    v4 = 6/(6 + h c) [v2 + (h/6)(g4 + 4 g3 + g2 − c (4 v3 + v2))] ; a4 = g4 − c v4
    archive (t accumulated, q4, v4, a4, choc data of the F4 evaluation) every PAS_ARCH
    shift 3 → 1, 4 → 2 ; t += h/2
```

The choc history is advanced at every force evaluation (twice per step), as the
reference does. Time is accumulated by half steps, the stored time too.
"""

from __future__ import annotations

from .. import layout as L
from .._jit import kernel
from ..evaluation import commit, excitation_force, nonlinear_forces, store_record
from ..forces import reset_choc_states
from . import codes as S

# work rows of DEVOGE (Workspace.vectors[k])
D_Q1 = 0
D_V1 = 1
D_F1 = 2
D_F2 = 3
D_Q3 = 4
D_V3 = 5
D_F3 = 6
D_Q4 = 7
D_V4 = 8
D_F4 = 9
D_VSTAR = 10
D_G1 = 11  # g of the half level behind (= g3 of the previous step: same inputs)
D_G2 = 12  # g of the current level (= g4 of the previous step)
D_G3 = 13
D_R4 = 14  # 4/(4 + h c), per mode (a constant of the run)
D_R6 = 15  # 6/(6 + h c)


@kernel
def total_force(t, q, v, problem, chocs, work, f_out):
    """F(t) + F_NL(q, v) into ``f_out``; the choc history advances. Returns the index of
    an excitation out of its range, or −1."""
    n = q.shape[0]
    bad = excitation_force(t, problem, f_out)
    if bad >= 0:
        return bad
    mass = work.scratch[2]
    for j in range(n):
        mass[j] = 1.0
    nonlinear_forces(q, v, v, problem.choc_flags, problem.choc_params, problem.choc_modes,
                     problem.choc_geometry, problem.added_mass_shape, problem.rel_table,
                     problem.rel_shapes, problem.rel_x, problem.rel_y, problem.rel_program,
                     problem.rel_constants, problem.exc_stack, chocs, work.trial, f_out, mass,
                     work.kin, work.choc_out)
    commit(work.trial, chocs)
    return -1


@kernel
def advance(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """Advance DEVOGE; the common scheme signature (``kernel_arrays.py``; two evaluations
    per step, ``max_evaluations`` is not read). ``state.q``, ``state.v`` are the current
    level (index 2 of the module docstring)."""
    t0 = problem.t0
    n_steps = problem.n_steps
    progress = state.progress
    clock = state.clock
    q = state.q
    v = state.v
    a = state.a
    chocs = state.chocs
    n = q.shape[0]
    capacity = archive.t.shape[0]
    h = problem.dt
    vectors = work.vectors
    q1 = vectors[D_Q1]
    v1 = vectors[D_V1]
    f1 = vectors[D_F1]
    f2 = vectors[D_F2]
    q3 = vectors[D_Q3]
    v3 = vectors[D_V3]
    f3 = vectors[D_F3]
    q4 = vectors[D_Q4]
    v4 = vectors[D_V4]
    f4 = vectors[D_F4]
    vstar = vectors[D_VSTAR]
    g1 = vectors[D_G1]
    g2 = vectors[D_G2]
    g3 = vectors[D_G3]
    r4 = vectors[D_R4]
    r6 = vectors[D_R6]
    m = scheme.coef[S.C_MASS]
    w2 = scheme.coef[S.C_OMEGA2]
    c = scheme.coef[S.C_DAMP]
    rows = 0
    if progress[S.P_STARTED] == 0:
        reset_choc_states(q, v, problem.choc_flags, problem.choc_params, problem.choc_modes,
                          problem.choc_geometry, chocs, work.kin)
        bad = total_force(t0, q, v, problem, chocs, work, f2)
        progress[S.P_EVALUATIONS] += 1
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t0, bad, 0.0
        for j in range(n):
            f1[j] = f2[j]
            g2[j] = f2[j] / m[j] - w2[j] * q[j]
            q1[j] = q[j] - (h / 2.0) * v[j] + (h * h / 8.0) * (g2[j] - c[j] * v[j])
            g1[j] = f1[j] / m[j] - w2[j] * q1[j]
            v1[j] = ((4.0 + h * c[j]) * v[j] - h * (g1[j] + g2[j])) / (4.0 - h * c[j])
            a[j] = g2[j] - c[j] * v[j]
        progress[S.P_STARTED] = 1
        clock[S.T_NOW] = t0 + h / 2.0
        store_record(archive, rows, t0, 0, h, q, v, a, work.choc_out)
        rows += 1
    for j in range(n):  # constants of the run (recomputed on resumption: same values)
        r4[j] = 4.0 / (4.0 + h * c[j])
        r6[j] = 6.0 / (6.0 + h * c[j])
    t = clock[S.T_NOW]
    steps = 0
    while progress[S.P_STEPS] < n_steps and steps < max_steps and rows < capacity:
        # g1 = F1/m − ω² q1 and g2 = F2/m − ω² q2 are g3 and g4 of the previous step
        for j in range(n):
            q3[j] = q[j] + (h / 2.0) * v[j] + (h * h / 24.0) * (
                4.0 * g2[j] - g1[j] - c[j] * (4.0 * v[j] - v1[j]))
            vstar[j] = (q3[j] - q[j]) / (h / 2.0)
        bad = total_force(t, q3, vstar, problem, chocs, work, f3)
        progress[S.P_EVALUATIONS] += 1
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t, bad, 0.0
        for j in range(n):
            g3[j] = f3[j] / m[j] - w2[j] * q3[j]
            v3[j] = r4[j] * (v[j] + (h / 4.0) * (g2[j] + g3[j] - c[j] * v[j]))
            q4[j] = q[j] + h * v[j] + (h * h / 6.0) * (
                g2[j] + 2.0 * g3[j] - c[j] * (v[j] + 2.0 * v3[j]))
            vstar[j] = (q4[j] - q3[j]) / (h / 2.0)
        t = t + h / 2.0
        bad = total_force(t, q4, vstar, problem, chocs, work, f4)
        progress[S.P_EVALUATIONS] += 1
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t, bad, 0.0
        finite = True
        for j in range(n):
            g4 = f4[j] / m[j] - w2[j] * q4[j]
            v4[j] = r6[j] * (
                v[j] + (h / 6.0) * (g4 + 4.0 * g3[j] + g2[j] - c[j] * (4.0 * v3[j] + v[j])))
            a[j] = g4 - c[j] * v4[j]
            g1[j] = g3[j]
            g2[j] = g4
            q1[j] = q3[j]
            v1[j] = v3[j]
            f1[j] = f3[j]
            q[j] = q4[j]
            v[j] = v4[j]
            f2[j] = f4[j]
            if not (abs(q[j]) < 1.0e300 and abs(v[j]) < 1.0e300 and abs(a[j]) < 1.0e300):
                finite = False
        if not finite:
            return rows, L.STATUS_NON_FINITE, t, 0, 0.0
        step = progress[S.P_STEPS] + 1
        progress[S.P_STEPS] = step
        steps += 1
        if step % problem.archive_every == 0 or step == n_steps:
            store_record(archive, rows, t, step, h, q, v, a, work.choc_out)
            rows += 1
        t = t + h / 2.0
        clock[S.T_NOW] = t
    if progress[S.P_STEPS] >= n_steps:
        progress[S.P_DONE] = 1
    return rows, L.STATUS_OK, 0.0, 0, 0.0
