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

import math

from .. import layout as L
from .._jit import kernel
from ..evaluation import commit, excitation_force, nonlinear_forces, store_record
from ..forces import reset_choc_states
from . import codes as S
from .archive_instants import (
    EPS,
    archive_step,
    cut_to_instant,
    first_record,
    reached_end,
    step_tolerance,
)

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
    an excitation out of its range, or −1. The forces of the chocs and links compile as
    a function of their own (``choc_forces``): both drivers call this at several places,
    and inlining each copy of the link laws made numba's compilation of this module take
    tens of minutes and gigabytes."""
    bad = excitation_force(t, problem, f_out)
    if bad >= 0:
        return bad
    choc_forces(q, v, problem.choc_flags, problem.choc_params, problem.choc_modes,
                problem.choc_geometry, problem.added_mass_shape, problem.rel_table,
                problem.rel_shapes, problem.rel_x, problem.rel_y, problem.rel_program,
                problem.rel_constants, problem.exc_stack, chocs, work.trial, f_out,
                work.scratch[2], work.kin, work.choc_out)
    return -1


@kernel(inline=False)
def choc_forces(q, v, flags, params, modes, geometry, shape, rel_table, rel_shapes, rel_x,
                rel_y, rel_program, rel_constants, exc_stack, chocs, trial, f_out, mass, kin,
                choc_out):
    """The chocs' and links' forces added to ``f_out``, their history committed; its
    arguments are the arrays it reads, not the whole problem: an out-of-line call passes
    each array's descriptor, and the problem's thirty-odd cost more than the forces of a
    small model."""
    for j in range(q.shape[0]):
        mass[j] = 1.0
    nonlinear_forces(q, v, v, flags, params, modes, geometry, shape, rel_table, rel_shapes,
                     rel_x, rel_y, rel_program, rel_constants, exc_stack, chocs, trial, f_out,
                     mass, kin, choc_out)
    commit(trial, chocs)


@kernel
def advance(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """Advance DEVOGE; the common scheme signature (``kernel_arrays.py``; two evaluations
    per step, ``max_evaluations`` is not read). ``state.q``, ``state.v`` are the current
    level (index 2 of the module docstring). The 2015 driver's DEVOGE (iparams
    I_DRIVER_2015) is ``advance_2015``, below."""
    if scheme.iparams[S.I_DRIVER_2015] == 1:
        return advance_2015(problem, scheme, state, work, archive, max_steps,
                            max_evaluations)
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


# ----------------------------------------------------------------------------- the 2015 driver
# dialect_modern.md §2.4 (the driver loop), §2.8 with corrections C1, C2, C4: DEVOGE is
# adaptive (error control on the half-step displacement), the start uses h/8 (a quirk),
# steps are cut to land on the archive instants. M and K diagonal, or both full (§2.1);
# modal damping B = diag(c_i) (a full MATR_AMOR, M⁻¹C, is not written).

# work rows (Workspace.vectors[k]) of the 2015 DEVOGE; level 1 is state.q, state.v
E_Q2 = 0  # level 2: the half level behind
E_V2 = 1
E_G4 = 2
E_F = 3  # forces of the last evaluation
E_Q3 = 4
E_V3 = 5
E_G3 = 6
E_Q4 = 7
E_V4 = 8
E_Q3E = 9  # the Taylor re-estimate of q3 (error estimate)
E_VSTAR = 10
E_G2 = 11
E_G1 = 12
E_Q2E = 13  # the remembered estimate of the previous half level
E_Q1P = 14  # level 1 at the start of the previous accepted step
E_V1P = 15
E_G1P = 16
E_X = 17  # a combination of velocities, before B is applied
E_BX = 18  # B times it
MAX_TRIES = 25  # the 25th try is accepted whatever its error (C1)


@kernel
def g_into(f, q, m, stiff, full, operators, g):
    """g = M⁻¹F − A q into ``g``: per mode F/m − (k/m) q on the diagonal path (the 2015
    driver keeps the sign of k/m, §2.5), G·F − A·q on the full one (``operators`` G, A:
    ``devoge_full.operators``, with the reference's unfactorized-mass quirk)."""
    n = q.shape[0]
    if not full:
        for j in range(n):
            g[j] = f[j] / m[j] - (stiff[j] / m[j]) * q[j]
        return
    for j in range(n):
        total = 0.0
        for col in range(n):
            total += operators[0, j, col] * f[col] - operators[1, j, col] * q[col]
        g[j] = total


DEVOGE_FULL_MK = 1  # iparams I_PATH bits: g = G·F − A·q (M or K stored full)
DEVOGE_FULL_C = 2  # B = M⁻¹C full (MATR_AMOR stored full): H1, H2 as LDU factors


@kernel
def damp_into(b, full_c, operators, x, out):
    """B·x into ``out``: per mode b∘x, or the full M⁻¹C of ``operators[2]``."""
    n = x.shape[0]
    if not full_c:
        for j in range(n):
            out[j] = b[j] * x[j]
        return
    for j in range(n):
        total = 0.0
        for col in range(n):
            total += operators[2, j, col] * x[col]
        out[j] = total


@kernel
def solve_scaled_ldu(factors, ratio, shift, x):
    """The reference's LDU back-substitution (unit L in the strict lower triangle, D on the
    diagonal, unit U in the strict upper one) on x, in place, with the factors of
    shift·I + h0·B rescaled to the step h = ratio·h0 as the reference rescales them
    (QUIRK, dialect_modern.md C2): the diagonal to (d − shift)·ratio + shift, the rest
    times ratio — the factors treated as if they were the matrix."""
    n = x.shape[0]
    for k in range(n - 1):
        r = -x[k]
        for i in range(k + 1, n):
            x[i] = x[i] + r * (factors[i, k] * ratio)
    for k in range(n):
        x[k] = x[k] / ((factors[k, k] - shift) * ratio + shift)
    for k in range(n - 1, 0, -1):
        r = -x[k]
        for i in range(k):
            x[i] = x[i] + r * (factors[i, k] * ratio)


@kernel
def advance_2015(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """DEVOGE of the 2015 driver; the common scheme signature. rparams from R_INSTANTS on:
    the archive instants (t_fin last); ``scheme.mats``: G and A of the full path, or
    none; rparams R_TOL τ, R_CMP α, R_DTMIN / R_DTMAX the step bounds; iparams I_CAP:
    adaptive. Clock: T_NOW time, T_DT2 the next proposal, T_DT1 and T_ARCH the last two
    accepted half steps p₁, p₀. Progress: P_STEPS the step counter, P_QUIET the next
    instant, P_SLOTS the 'forced' state, P_FORCED the steps forced by an instant."""
    t0 = problem.t0
    h0 = problem.dt
    progress = state.progress
    clock = state.clock
    q = state.q
    v = state.v
    a = state.a
    chocs = state.chocs
    n = q.shape[0]
    capacity = archive.t.shape[0]
    w = work.vectors
    q2, v2, g2, g1 = w[E_Q2], w[E_V2], w[E_G2], w[E_G1]
    q3, v3, g3, q4, v4, g4 = w[E_Q3], w[E_V3], w[E_G3], w[E_Q4], w[E_V4], w[E_G4]
    q3e, vstar, f = w[E_Q3E], w[E_VSTAR], w[E_F]
    q2e, q1p, v1p, g1p = w[E_Q2E], w[E_Q1P], w[E_V1P], w[E_G1P]
    m = scheme.coef[S.C_MASS]
    stiff = scheme.coef[S.C_STIFF]
    b = scheme.coef[S.C_DAMP]
    instants = scheme.rparams[S.R_INSTANTS:]
    full = scheme.iparams[S.I_PATH] & DEVOGE_FULL_MK != 0
    full_c = scheme.iparams[S.I_PATH] & DEVOGE_FULL_C != 0
    operators = scheme.mats
    x, bx = w[E_X], w[E_BX]
    tau = scheme.rparams[S.R_TOL]
    alpha = scheme.rparams[S.R_CMP]
    pas_mini = scheme.rparams[S.R_DTMIN]
    pas_maxi = scheme.rparams[S.R_DTMAX]
    t_fin = scheme.rparams[S.R_TFIN]
    adaptive = scheme.iparams[S.I_CAP] == 1
    every = problem.archive_every
    saved = work.choc_backup
    rows = 0
    if progress[S.P_STARTED] == 0:
        reset_choc_states(q, v, problem.choc_flags, problem.choc_params, problem.choc_modes,
                          problem.choc_geometry, chocs, work.kin)
        bad = total_force(t0, q, v, problem, chocs, work, f)
        progress[S.P_EVALUATIONS] += 1
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t0, bad, 0.0
        h = h0
        g_into(f, q, m, stiff, full, operators, g1)
        damp_into(b, full_c, operators, v, bx)
        for j in range(n):
            # QUIRK (§2.8): h/8, not h²/8
            q2[j] = q[j] - (h / 2.0) * v[j] + (h / 8.0) * (g1[j] - bx[j])
        g_into(f, q2, m, stiff, full, operators, g2)  # the start load, reused
        if full_c:
            # QUIRK: H1·v0 with H1's LDU factors taken as the matrix, then H0⁻¹
            for j in range(n):
                total = 0.0
                for col in range(n):
                    total += operators[3, j, col] * v[col]
                v2[j] = total - h * (g1[j] + g2[j])
            solve_scaled_ldu(operators[5], 1.0, 4.0, v2)
        else:
            for j in range(n):
                v2[j] = ((4.0 + h * b[j]) * v[j] - h * (g1[j] + g2[j])) / (4.0 - h * b[j])
        for j in range(n):
            q2e[j] = (2.0 * q2[j] - q[j]) + (h / 2.0) * (2.0 * v2[j] - v[j]) \
                + ((h / 2.0) ** 2 / 24.0) * 13.0 * g1[j]
            q1p[j] = q[j]
            v1p[j] = v[j]
            g1p[j] = f[j]  # QUIRK (C1): the raw force before the first accepted step
            a[j] = g1[j] - bx[j]
        clock[S.T_NOW] = t0
        clock[S.T_DT2] = h0
        clock[S.T_DT1] = h0 / 2.0
        clock[S.T_ARCH] = h0 / 2.0
        rows = first_record(archive, rows, t0, h0, q, v, a, work.choc_out, instants,
                            progress)
    time = clock[S.T_NOW]
    steps = 0
    while steps < max_steps and rows < capacity:
        i = progress[S.P_STEPS] + 1
        tol = step_tolerance(progress)
        if reached_end(t_fin, time, progress):
            break
        h = clock[S.T_DT2]
        h_cut, forced = cut_to_instant(time, h, instants, progress, tol)
        p1 = clock[S.T_DT1]
        p0 = clock[S.T_ARCH]
        hh = h_cut
        h_next = hh
        commit(chocs, saved)  # the choc states of the step's start, restored per try
        tries = 0
        while True:
            tries += 1
            # the choc states are restored before a retry from those saved when the
            # previous step was accepted; QUIRK: before the first accepted step nothing
            # is saved, so the retries of step 1 start from what the last try left
            # (sdnd100b of 2020 needs it: 4/4 values to 1e-12; restoring: 1.5e-5 off)
            if tries > 1 and i > 1:
                commit(saved, chocs)
            half = hh / 2.0
            for j in range(n):
                x[j] = 4.0 * v[j] - v2[j]
            damp_into(b, full_c, operators, x, bx)
            for j in range(n):
                q3[j] = q[j] + half * v[j] + (hh * hh / 24.0) * (
                    4.0 * g1[j] - g2[j] - bx[j])
                vstar[j] = (q3[j] - q[j]) / half
            bad = total_force(time + half, q3, vstar, problem, chocs, work, f)
            progress[S.P_EVALUATIONS] += 1
            if bad >= 0:
                return rows, L.STATUS_OUT_OF_RANGE, time + half, bad, 0.0
            g_into(f, q3, m, stiff, full, operators, g3)
            damp_into(b, full_c, operators, v, bx)
            if full_c:
                for j in range(n):
                    v3[j] = 4.0 * (v[j] + (hh / 4.0) * (g1[j] + g3[j] - bx[j]))
                solve_scaled_ldu(operators[3], hh / h0, 4.0, v3)
            else:
                for j in range(n):
                    v3[j] = 4.0 * (v[j] + (hh / 4.0) * (g1[j] + g3[j] - bx[j])) / (
                        4.0 + hh * b[j])
            for j in range(n):
                x[j] = v[j] + 2.0 * v3[j]
            damp_into(b, full_c, operators, x, bx)
            for j in range(n):
                q4[j] = q[j] + hh * v[j] + (hh * hh / 6.0) * (
                    g1[j] + 2.0 * g3[j] - bx[j])
                vstar[j] = (q4[j] - q3[j]) / half
            bad = total_force(time + hh, q4, vstar, problem, chocs, work, f)
            progress[S.P_EVALUATIONS] += 1
            if bad >= 0:
                return rows, L.STATUS_OUT_OF_RANGE, time + hh, bad, 0.0
            g_into(f, q4, m, stiff, full, operators, g4)
            for j in range(n):
                x[j] = 4.0 * v3[j] + v[j]
            damp_into(b, full_c, operators, x, bx)
            if full_c:
                for j in range(n):
                    v4[j] = 6.0 * (v[j] + (hh / 6.0) * (
                        g4[j] + 4.0 * g3[j] + g1[j] - bx[j]))
                solve_scaled_ldu(operators[4], hh / h0, 6.0, v4)
            else:
                for j in range(n):
                    v4[j] = 6.0 * (v[j] + (hh / 6.0) * (
                        g4[j] + 4.0 * g3[j] + g1[j] - bx[j])) / (6.0 + hh * b[j])
            if not adaptive:
                break
            if tries == 2:  # C1: the memory, recomputed on the first retry only
                for j in range(n):
                    q2e[j] = q1p[j] + p1 * v1p[j] + (p1 * p1 / 24.0) * (
                        7.0 * g1p[j] + 6.0 * g2[j] - g1[j])
            same_step = abs(hh - 2.0 * p1) <= EPS
            same_before = abs(p1 - p0) <= EPS
            case = 0  # also h = 2p₁ with p₁ ≠ p₀: the unreachable case (§2.8 QUIRK)
            if not same_step and same_before:
                case = 1
            elif not same_step and not same_before:
                case = 3
            c1 = half / p1
            a1 = c1 ** 3 * (2.0 + c1) / 3.0
            if case == 0:
                beta = 45.0 * half / 4.0
            elif case == 1:
                beta = 5.0 * p1 * (12.0 + 7.0 * c1 - c1 * c1) / (8.0 * c1)
            else:
                c0 = p1 / p0
                a2 = (1.0 + 2.0 / c0) / 3.0
                beta = 5.0 * half * (c0 * c0 * (12.0 + 7.0 * c1 - c1 * c1)
                                     + c0 * (20.0 + 12.0 * c1 - 2.0 * c1 * c1)
                                     + 2.0 * c1 + 4.0) / (24.0 * c0 * c0 * c1 * c1)
            norm_e = 0.0
            norm_s = 0.0
            for j in range(n):
                if case == 0:
                    q3e[j] = q4[j] - half * v4[j] + (half * half / 24.0) * (
                        7.0 * g4[j] + 6.0 * g3[j] - g1[j])
                else:
                    q3e[j] = q[j] + half * v[j] + (half * half / 24.0) * (
                        7.0 * g1[j] + 6.0 * g3[j] - g4[j])
                d3 = q3e[j] - q3[j]
                d2 = q2e[j] - q2[j]
                if case == 0:
                    e_j = (d3 - d2) / beta
                elif case == 1:
                    e_j = (d3 - a1 * d2) / beta
                else:
                    e_j = (a2 * d3 - a1 * d2) / beta
                norm_e += e_j * e_j
                s_j = max(abs(q3[j]), abs(v3[j]) * hh)
                norm_s += s_j * s_j
            error = math.sqrt(norm_e) * half / n
            scale = tau * (math.sqrt(norm_s) / n + alpha)
            ratio = error / scale if scale > EPS else 0.9 ** 4
            if ratio < (0.9 / 1.5) ** 4:
                factor = 1.5
            elif ratio > (0.9 / 0.5) ** 4:
                factor = 0.5
            else:
                factor = 0.9 * ratio ** (-0.25)
            h_next = min(max(factor * hh, pas_mini), pas_maxi)
            factor = h_next / hh
            if ratio < 1.0 and abs(factor - 1.0) < 0.15:
                h_next = hh
            if ratio > 1.0 and tries < MAX_TRIES:
                progress[S.P_REJECTED] += 1
                for j in range(n):  # C2: level 2 toward level 1, on a retry only
                    q2[j] = q[j] + factor * (q2[j] - q[j])
                    v2[j] = v[j] + factor * (v2[j] - v[j])
                    g2[j] = g1[j] + factor * (g2[j] - g1[j])
                hh = h_next
                continue
            break
        damp_into(b, full_c, operators, v4, bx)
        finite = True
        for j in range(n):
            q1p[j] = q[j]
            v1p[j] = v[j]
            g1p[j] = g1[j]
            q2e[j] = q3e[j]
            q2[j] = q3[j]
            v2[j] = v3[j]
            g2[j] = g3[j]
            q[j] = q4[j]
            v[j] = v4[j]
            g1[j] = g4[j]
            a[j] = g4[j] - bx[j]
            if not (abs(q[j]) < 1.0e300 and abs(v[j]) < 1.0e300):
                finite = False
        time = time + hh
        if not finite:
            return rows, L.STATUS_NON_FINITE, time, 0, 0.0
        clock[S.T_ARCH] = p1
        clock[S.T_DT1] = hh / 2.0
        clock[S.T_DT2] = h_next if adaptive else h0
        progress[S.P_STEPS] = i
        steps += 1
        rows = archive_step(archive, rows, time, i, hh, h, h_cut, forced, tol, h0,
                            not adaptive, every, instants, q, v, a, work.choc_out,
                            progress, clock)
    reached_end(t_fin, clock[S.T_NOW], progress)
    return rows, L.STATUS_OK, 0.0, 0, 0.0
