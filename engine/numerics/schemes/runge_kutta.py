"""RUNGE_KUTTA_54 (Dormand–Prince 5(4)) and RUNGE_KUTTA_32 (Bogacki–Shampine 3(2)),
schemes.md §4: embedded pairs, FSAL, the higher-order solution propagated.

```
y = (q, v), y' = (v, a(t, q, v)); a from the equilibrium equation with F(t) + F_NL
start: a = accelerations(F(t0) + F_NL(q0, v0)) — with modal damping WITHOUT the −c v0
       term (the reference's quirk, §4.6: kept); archive order 0 with step h
h = PAS, capped by PAS_MAXI (if given), at least dtmin
while t < tfin:
    if t + h >= tfin: h = tfin − t
    stages s = 2..S+1: Q_s = q + h Σ a_sj kq_j, V_s = v + h Σ a_sj kv_j;
        kq_s = V_s, kv_s = accelerations at (t + c_s h, Q_s, V_s)   (choc history advanced)
    err = max(sqrt((Σ(e_q/sq)² + Σ(e_v/sv)²)/(2N)), 100 eps), s = TOL max(|new|, |old|, 100 eps)
    accept if err < 1 or h ≤ dtmin: (q, v, a) ← new; t += h; archive (every accepted step)
    h ← 0.9 h err^(−pow), within [0.2 h, 5 h]
    if h ≤ dtmin and |tfin − (t + h)| > eps: stop (minimal step reached)
    cap h by PAS_MAXI when given
```
"""

from __future__ import annotations

import math

import numpy as np

from .. import layout as L
from .._jit import kernel
from ..evaluation import commit, evaluate, excitation_force, store_record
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

# Dormand–Prince 5(4): nodes, lower-triangular coefficients, error weights (schemes.md §4.2)
DP_C = (0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0)
DP_A = ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0),
        (44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0),
        (19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0),
        (9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0,
         0.0),
        (35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0))
DP_E = (71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0,
        22.0 / 525.0, -1.0 / 40.0)
# Bogacki–Shampine 3(2); the first three error weights as the reference computes them
BS_C = (0.0, 1.0 / 2.0, 3.0 / 4.0, 1.0, 0.0, 0.0, 0.0)
BS_A = ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (1.0 / 2.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.0, 3.0 / 4.0, 0.0, 0.0, 0.0, 0.0),
        (2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        (0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
BS_E = (7.0 / 24.0 - 2.0 / 9.0, 1.0 / 4.0 - 1.0 / 3.0, 1.0 / 3.0 - 4.0 / 9.0, 1.0 / 8.0,
        0.0, 0.0, 0.0)
# The two tableaux as arrays (index 0: BS32, 1: DP54); numba freezes global arrays into
# the compiled code as constants.
TABLE_A = np.array([BS_A, DP_A])
TABLE_C = np.array([BS_C, DP_C])
TABLE_E = np.array([BS_E, DP_E])
# the 2015 routine writes the Bogacki–Shampine error weights as literals (5/72, −1/12,
# −1/9, 1/8), which differ from the 2013 differences in the last bit
TABLE_E_2015 = np.array([(5.0 / 72.0, -1.0 / 12.0, -1.0 / 9.0, 1.0 / 8.0, 0.0, 0.0, 0.0),
                         DP_E])


@kernel
def stage_accelerations(problem, t, q, v, chocs, work, a_out):
    """Accelerations at (t, q, v); the choc history is advanced (committed) at once, as
    the reference does at every stage, rejected attempts included. Returns the index of
    an excitation out of its range, or −1."""
    fext = work.scratch[0]
    bad = excitation_force(t, problem, fext)
    if bad >= 0:
        return bad
    evaluate(problem, problem.modal_diag, problem.modal_full, q, v, v, fext, chocs, work,
             a_out)
    commit(work.trial, chocs)
    return -1


@kernel
def advance(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """Advance RUNGE_KUTTA_54/32; the common scheme signature (``kernel_arrays.py``;
    ``max_evaluations`` is not read: a step is a fixed number of stages).

    ``scheme.coef`` and ``scheme.mats`` are the matrices of the initial acceleration only
    (``modal_diag``/``modal_full`` layout, the damping actually used): see ``setup.py``.
    The 2015 driver's RUNGE_KUTTA (iparams I_DRIVER_2015) is ``advance_2015``, below.
    """
    if scheme.iparams[S.I_DRIVER_2015] == 1:
        return advance_2015(problem, scheme, state, work, archive, max_steps,
                            max_evaluations)
    t0 = problem.t0
    rparams = scheme.rparams
    iparams = scheme.iparams
    progress = state.progress
    clock = state.clock
    q = state.q
    v = state.v
    a = state.a
    chocs = state.chocs
    vectors = work.vectors
    n = q.shape[0]
    capacity = archive.t.shape[0]
    rk54 = iparams[S.I_RK54] == 1
    pair = 1 if rk54 else 0
    coef_a = TABLE_A[pair]
    coef_c = TABLE_C[pair]
    coef_e = TABLE_E[pair]
    capped = iparams[S.I_CAP] == 1
    stages = 6 if rk54 else 3
    power = 1.0 / 6.0 if rk54 else 0.25
    tol = rparams[S.R_TOL]
    dtmax = rparams[S.R_DTMAX]
    dtmin = rparams[S.R_DTMIN]
    tfin = rparams[S.R_TFIN]
    floor = 100.0 * EPS
    qs = vectors[S.W_Q2]
    vs = vectors[S.W_V2]
    rows = 0
    if progress[S.P_STARTED] == 0:
        t = t0
        h = problem.dt
        if capped and h > dtmax:
            h = dtmax
        if h < dtmin:
            h = dtmin
        reset_choc_states(q, v, problem.choc_flags, problem.choc_params, problem.choc_modes,
                          problem.choc_geometry, chocs, work.kin)
        # the initial acceleration uses the start damping (zero for modal damping, §4.6)
        fext = work.scratch[0]
        bad = excitation_force(t, problem, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t, bad, 0.0
        evaluate(problem, scheme.coef, scheme.mats, q, v, v, fext, chocs, work, a)
        commit(work.trial, chocs)
        progress[S.P_EVALUATIONS] += 1
        progress[S.P_STARTED] = 1
        clock[S.T_NOW] = t
        clock[S.T_DT2] = h
        store_record(archive, rows, t, 0, h, q, v, a, work.choc_out)
        rows += 1
    t = clock[S.T_NOW]
    h = clock[S.T_DT2]
    steps = 0
    while t < tfin and steps < max_steps and rows < capacity:
        if t + h >= tfin:
            h = tfin - t
        for j in range(n):
            vectors[S.W_KQ, j] = v[j]
            vectors[S.W_KV, j] = a[j]
        for s in range(1, stages + 1):
            for j in range(n):
                dq = 0.0
                dv = 0.0
                for k in range(s):
                    c = coef_a[s, k]
                    dq += c * vectors[S.W_KQ + k, j]
                    dv += c * vectors[S.W_KV + k, j]
                qs[j] = q[j] + h * dq
                vs[j] = v[j] + h * dv
            t_stage = t + coef_c[s] * h
            bad = stage_accelerations(problem, t_stage, qs, vs, chocs, work,
                                      vectors[S.W_KV + s])
            progress[S.P_EVALUATIONS] += 1
            if bad >= 0:
                return rows, L.STATUS_OUT_OF_RANGE, t_stage, bad, 0.0
            for j in range(n):
                vectors[S.W_KQ + s, j] = vs[j]
        total = 0.0
        for j in range(n):
            eq = 0.0
            ev = 0.0
            for k in range(stages + 1):
                e = coef_e[k]
                eq += e * vectors[S.W_KQ + k, j]
                ev += e * vectors[S.W_KV + k, j]
            eq = h * eq
            ev = h * ev
            sq = tol * max(abs(qs[j]), abs(q[j]), floor)
            sv = tol * max(abs(vs[j]), abs(v[j]), floor)
            total += (eq / sq) * (eq / sq) + (ev / sv) * (ev / sv)
        err = max(math.sqrt(total / (2.0 * n)), floor)
        if not math.isfinite(err):
            return rows, L.STATUS_NON_FINITE, t + h, 0, 0.0
        accepted = err < 1.0 or h <= dtmin
        if accepted:
            for j in range(n):
                q[j] = qs[j]
                v[j] = vs[j]
                a[j] = vectors[S.W_KV + stages, j]
            t = t + h
            progress[S.P_STEPS] += 1
            store_record(archive, rows, t, progress[S.P_STEPS], h, q, v, a, work.choc_out)
            rows += 1
        else:
            progress[S.P_REJECTED] += 1
        steps += 1
        h_try = 0.9 * h * (1.0 / err) ** power
        if h_try > 5.0 * h:
            h = 5.0 * h
        elif h_try < 0.2 * h:
            h = 0.2 * h
        else:
            h = h_try
        clock[S.T_NOW] = t
        clock[S.T_DT2] = h
        if h <= dtmin and abs(tfin - (t + h)) > EPS and t < tfin:
            # (once INST_FIN is reached the run is over: no failure, our choice)
            return rows, S.STATUS_STEP_TOO_SMALL, t, 0, h
        if capped and h > dtmax:
            h = dtmax
        clock[S.T_DT2] = h
    if t >= tfin:
        progress[S.P_DONE] = 1
    return rows, L.STATUS_OK, 0.0, 0, 0.0


# ----------------------------------------------------------------------------- the 2015 driver
# dialect_modern.md §2.4 (the driver loop), §2.9: the same tableaux, a new error scale
# max(τ|q1 + α|, τ(|Δq| + α), 100 eps) (QUIRK: α inside the absolute value), the guard
# against a retry that does not help, the proposal capped by PAS_MAXI, a step below
# PAS_MINI fatal, no error control when PAS_MINI = PAS_MAXI, and the driver's archive.


@kernel(inline=False)
def advance_2015(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """RUNGE_KUTTA_54/32 of the 2015 driver; the common scheme signature. rparams R_TOL τ,
    R_CMP α, R_DTMIN / R_DTMAX the step bounds (1e-10·h0, 1e10·h0), from R_INSTANTS on
    the archive instants (INST_FIN last); iparams I_CAP: the driver's adaptive flag.
    Clock: T_NOW the time, T_DT2 the next proposal. Progress: P_STEPS the step counter,
    P_QUIET the next instant, P_SLOTS the driver's 'forced' state, P_FORCED the
    sub-steps a cut added. The initial acceleration takes the real damping (§2.2)."""
    t0 = problem.t0
    h0 = problem.dt
    rparams = scheme.rparams
    iparams = scheme.iparams
    progress = state.progress
    clock = state.clock
    q = state.q
    v = state.v
    a = state.a
    chocs = state.chocs
    vectors = work.vectors
    n = q.shape[0]
    capacity = archive.t.shape[0]
    rk54 = iparams[S.I_RK54] == 1
    pair = 1 if rk54 else 0
    coef_a = TABLE_A[pair]
    coef_c = TABLE_C[pair]
    coef_e = TABLE_E_2015[pair]
    stages = 6 if rk54 else 3
    power = 1.0 / 6.0 if rk54 else 0.25
    tau = rparams[S.R_TOL]
    alpha = rparams[S.R_CMP]
    dtmax = rparams[S.R_DTMAX]
    dtmin = rparams[S.R_DTMIN]
    t_fin = rparams[S.R_TFIN]
    instants = rparams[S.R_INSTANTS:]
    every = problem.archive_every
    driver_adaptive = iparams[S.I_CAP] == 1
    epsi = 100.0 * EPS
    controlled = abs(dtmax / dtmin - 1.0) >= epsi
    low = (0.9 / 5.0) ** (1.0 / power)
    high = (0.9 / 0.2) ** (1.0 / power)
    qs = vectors[S.W_Q2]
    vs = vectors[S.W_V2]
    saved = work.choc_backup
    rows = 0
    if progress[S.P_STARTED] == 0:
        reset_choc_states(q, v, problem.choc_flags, problem.choc_params, problem.choc_modes,
                          problem.choc_geometry, chocs, work.kin)
        bad = stage_accelerations(problem, t0, q, v, chocs, work, a)
        progress[S.P_EVALUATIONS] += 1
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t0, bad, 0.0
        clock[S.T_NOW] = t0
        clock[S.T_DT2] = h0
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
        hh = h_cut
        h_next = hh
        previous = 1.7976931348623157e308  # the error of the last rejected try
        commit(chocs, saved)  # the choc states of the step's start, restored per try
        while True:
            commit(saved, chocs)
            for j in range(n):
                vectors[S.W_KQ, j] = v[j]
                vectors[S.W_KV, j] = a[j]
            for st in range(1, stages + 1):
                for j in range(n):  # summed onto q, v term by term, as the reference
                    qs[j] = q[j]
                    vs[j] = v[j]
                    for kk in range(st):
                        c = coef_a[st, kk]
                        qs[j] += hh * c * vectors[S.W_KQ + kk, j]
                        vs[j] += hh * c * vectors[S.W_KV + kk, j]
                t_stage = time + hh * coef_c[st]
                bad = stage_accelerations(problem, t_stage, qs, vs, chocs, work,
                                          vectors[S.W_KV + st])
                progress[S.P_EVALUATIONS] += 1
                if bad >= 0:
                    return rows, L.STATUS_OUT_OF_RANGE, t_stage, bad, 0.0
                for j in range(n):
                    vectors[S.W_KQ + st, j] = vs[j]
            if not controlled:
                h_next = hh
                break
            total = 0.0
            for j in range(n):
                eq = 0.0
                ev = 0.0
                for kk in range(stages + 1):
                    e = coef_e[kk]
                    eq += e * vectors[S.W_KQ + kk, j]
                    ev += e * vectors[S.W_KV + kk, j]
                sq = max(tau * abs(q[j] + alpha), tau * (abs(qs[j] - q[j]) + alpha), epsi)
                sv = max(tau * abs(v[j] + alpha), tau * (abs(vs[j] - v[j]) + alpha), epsi)
                total += (eq / sq) ** 2 + (ev / sv) ** 2
            err = max(hh * math.sqrt(total / (2.0 * n)), epsi)
            if not math.isfinite(err):
                return rows, L.STATUS_NON_FINITE, time + hh, 0, 0.0
            if err * 1.01 > previous:
                err = 0.99  # refining does not help: accept
            if err < low:
                factor = 5.0
            elif err > high:
                factor = 0.2
            else:
                factor = 0.9 * err ** (-power)
            h_next = min(dtmax, hh * factor)
            if err >= 1.0 and h_next >= dtmin:
                progress[S.P_REJECTED] += 1
                previous = err
                hh = h_next
                continue
            if h_next < dtmin:
                clock[S.T_NOW] = time
                return rows, S.STATUS_STEP_TOO_SMALL, time, 0, h_next
            break
        for j in range(n):
            q[j] = qs[j]
            v[j] = vs[j]
            a[j] = vectors[S.W_KV + stages, j]
        time = time + hh
        clock[S.T_DT2] = h_next
        progress[S.P_STEPS] = i
        steps += 1
        rows = archive_step(archive, rows, time, i, hh, h, h_cut, forced, tol, h0,
                            not driver_adaptive, every, instants, q, v, a, work.choc_out,
                            progress, clock)
    reached_end(t_fin, clock[S.T_NOW], progress)
    return rows, L.STATUS_OK, 0.0, 0, 0.0
