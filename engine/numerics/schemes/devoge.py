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
from ..euler import commit, excitation_force
from ..forces import choc_contribution, reset_choc_states
from . import codes as S
from .archive import store_record

# work rows of DEVOGE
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
def total_force(t, q, v, exc_table, exc_coef, exc_vectors, exc_x, exc_y, choc_flags,
                choc_params, choc_modes, choc_geometry, added_mass_shape, state, trial,
                scratch, kin, choc_out, f_out):
    """F(t) + F_NL(q, v) into ``f_out``; the choc history advances. Returns the index of
    an excitation out of its range, or −1."""
    n = q.shape[0]
    bad = excitation_force(t, exc_table, exc_coef, exc_vectors, exc_x, exc_y, f_out)
    if bad >= 0:
        return bad
    mass = scratch[2]
    for j in range(n):
        mass[j] = 1.0
    for i in range(state.shape[0]):
        choc_contribution(i, q, v, v, choc_flags, choc_params, choc_modes, choc_geometry,
                          added_mass_shape, state, trial, f_out, mass, kin, choc_out)
    commit(trial, state)
    return -1


@kernel
def advance(full, modal_diag, modal_full, exc_table, exc_coef, exc_vectors, exc_x, exc_y,
            choc_flags, choc_params, choc_modes, choc_geometry, added_mass_shape,
            t0, dt, n_steps, archive_every, nmax_iter, resi_rela,
            coef, mats, rparams, iparams,
            progress, tstate, q, v, a, work, state, scratch, kin, trial, choc_out, choc_saved,
            max_steps, out_t, out_order, out_dt, out_q, out_v, out_a, out_choc):
    """Advance DEVOGE; the common scheme signature (``driver.py``). ``q``, ``v`` are the
    current level (index 2 of the module docstring)."""
    n = q.shape[0]
    capacity = out_t.shape[0]
    h = dt
    q1 = work[D_Q1]
    v1 = work[D_V1]
    f1 = work[D_F1]
    f2 = work[D_F2]
    q3 = work[D_Q3]
    v3 = work[D_V3]
    f3 = work[D_F3]
    q4 = work[D_Q4]
    v4 = work[D_V4]
    f4 = work[D_F4]
    vstar = work[D_VSTAR]
    g1 = work[D_G1]
    g2 = work[D_G2]
    g3 = work[D_G3]
    r4 = work[D_R4]
    r6 = work[D_R6]
    m = coef[S.C_MASS]
    w2 = coef[S.C_OMEGA2]
    c = coef[S.C_DAMP]
    rows = 0
    if progress[S.P_STARTED] == 0:
        reset_choc_states(q, v, choc_flags, choc_modes, choc_geometry, state, kin)
        bad = total_force(t0, q, v, exc_table, exc_coef, exc_vectors, exc_x, exc_y,
                          choc_flags, choc_params, choc_modes, choc_geometry,
                          added_mass_shape, state, trial, scratch, kin, choc_out, f2)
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
        tstate[S.T_NOW] = t0 + h / 2.0
        store_record(rows, t0, 0, h, q, v, a, choc_out, out_t, out_order, out_dt, out_q,
                     out_v, out_a, out_choc)
        rows += 1
    for j in range(n):  # constants of the run (recomputed on resumption: same values)
        r4[j] = 4.0 / (4.0 + h * c[j])
        r6[j] = 6.0 / (6.0 + h * c[j])
    t = tstate[S.T_NOW]
    steps = 0
    while progress[S.P_STEPS] < n_steps and steps < max_steps and rows < capacity:
        # g1 = F1/m − ω² q1 and g2 = F2/m − ω² q2 are g3 and g4 of the previous step
        for j in range(n):
            q3[j] = q[j] + (h / 2.0) * v[j] + (h * h / 24.0) * (
                4.0 * g2[j] - g1[j] - c[j] * (4.0 * v[j] - v1[j]))
            vstar[j] = (q3[j] - q[j]) / (h / 2.0)
        bad = total_force(t, q3, vstar, exc_table, exc_coef, exc_vectors, exc_x, exc_y,
                          choc_flags, choc_params, choc_modes, choc_geometry,
                          added_mass_shape, state, trial, scratch, kin, choc_out, f3)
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
        bad = total_force(t, q4, vstar, exc_table, exc_coef, exc_vectors, exc_x, exc_y,
                          choc_flags, choc_params, choc_modes, choc_geometry,
                          added_mass_shape, state, trial, scratch, kin, choc_out, f4)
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
        if step % archive_every == 0 or step == n_steps:
            store_record(rows, t, step, h, q, v, a, choc_out, out_t, out_order, out_dt, out_q,
                         out_v, out_a, out_choc)
            rows += 1
        t = t + h / 2.0
        tstate[S.T_NOW] = t
    if progress[S.P_STEPS] >= n_steps:
        progress[S.P_DONE] = 1
    return rows, L.STATUS_OK, 0.0, 0, 0.0
