"""ADAPT_ORDRE2 / ADAPT_ORDRE1 (adaptive.md): centred differences, step from an
apparent frequency of the motion. Same forces and fluid-film fixed point as EULER.

```
start: a = ONE evaluation from a = 0 (as EULER); archive order 0; tarch = t0 + dtarch
dt1 = 0; dt2 = PAS; vmin_j = 1e-15
while t < tfin:
    err = 100; nr = 0; if t + dt2 > tfin: dt2 = tfin − t
    while err > 1 and nr < NMAX_ITER_PAS:
        pas1 = (dt1 + dt2)/2 ; pas2 = dt2/2        ORDRE1: pas1 = dt2 on the first step
        v2 = v + pas1 a ; q2 = q + dt2 v2 ; vp2 = v2 + pas2 a      ORDRE1: vp2 = v2
        a2 = accelerations at (t + dt2, q2, vp2) (fluid: fixed point from a)
        f = sqrt(max(eps, max_j |a2_j − a_j| / b_j)) / 2π,  b_j = max(vmin_j dt2, |q2_j − q_j|)
        err = NB_POIN_PERIODE · f · dt2 ; if err > 1: dt2 /= COEF_DIVI_PAS (a rejection)
        if dt2 ≤ dtmin and |tfin − (t + dt2)| > eps: stop (step too small)
        nr += 1
    dt1 = dt2 ; t2 = t + dt2
    err < 0.75: after 5 quiet steps dt2 = min(COEF_MULT_PAS dt2, dtmax) ; else quiet = 0
    if t + dt2 > tfin: dt2 = tfin − t
    if t ≤ tarch ≤ t2: archive the closer of (t2: q2, vp2, a2) and (t: q, vp, a)
                       (t2 on a tie); tarch += dtarch          (one slot per step at most)
    vmin: NORM → 0.01 ‖v2‖ for every j ; MAXI → max(vmin_j, 0.01 |v2_j|)
    (t, q, v, vp, a) ← (t2, q2, v2, vp2, a2)
slots still empty at the end get the final state (time = final t)
```

The archived velocity is the predicted one (vp). The order number of a record is the
number of accepted steps that led to its state (our choice: the reference numbers its
slots, and a slot's state is one of the two ends of a step). Choc states are committed
after every attempt, a rejected one too (the reference never rolls its friction memory
or its trial save array back: sdnd104a's wear power depends on it); the FLAMBAGE crush
of the trial state restarts at zero in every run; the accepted state's archive columns
take only the reference's 14-real copy of the trial ones (``links/save_slots.py``).
"""

from __future__ import annotations

import math

from .. import layout as L
from .._jit import kernel
from ..evaluation import (
    commit,
    evaluate,
    excitation_force,
    has_fluid_choc,
    store_record,
    sums_of_squares,
)
from ..forces import reset_choc_states
from ..links.save_slots import copy_saved_slots
from . import codes as S
from .archive_instants import (
    EPS,
    archive_step,
    cut_to_instant,
    first_record,
    reached_end,
    step_tolerance,
)

TINY = 2.2250738585072014e-308  # the reference's r8miem


@kernel
def fixed_point(problem, q, v, a_start, fext, chocs, work, fluid, nmax_iter, a_out):
    """Accelerations at (q, v): one evaluation, or the added-mass fixed point from
    ``a_start`` when a choc is fluid. Returns (evaluations, status, residual)."""
    n = q.shape[0]
    a_new = work.scratch[4]
    for j in range(n):
        a_out[j] = a_start[j]
    iterations = nmax_iter if fluid else 1
    change = 0.0
    size = 0.0
    for k in range(iterations):
        evaluate(problem, problem.modal_diag, problem.modal_full, q, v, a_out, fext, chocs,
                 work, a_new)
        change, size = sums_of_squares(a_new, a_out)
        if not math.isfinite(size):
            return k + 1, L.STATUS_NON_FINITE, 0.0
        for j in range(n):
            a_out[j] = a_new[j]
        if not fluid:
            return 1, L.STATUS_OK, 0.0
        if change <= problem.resi_rela * size:
            return k + 1, L.STATUS_OK, 0.0
    return iterations, L.STATUS_DIVERGED, change / size if size > 0.0 else math.inf


@kernel
def apparent_frequency(q, q2, a, a2, vmin, dt2):
    """sqrt(max(eps, max_j |a2_j − a_j| / b_j)) / 2π (routine frqapp, adaptive.md C2)."""
    ratio = EPS
    for j in range(q.shape[0]):
        b = max(vmin[j] * dt2, abs(q2[j] - q[j]))
        if b <= TINY:
            b = EPS
        value = abs(a2[j] - a[j]) / b
        if value > ratio:
            ratio = value
    return math.sqrt(ratio) / (2.0 * math.pi)


@kernel
def advance(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """Advance ADAPT_ORDRE2/1; the common scheme signature (``kernel_arrays.py``;
    ``max_evaluations`` is not read: each attempt's fixed point is bounded by NMAX_ITER).
    The 2015 driver's ADAPT (iparams I_DRIVER_2015) is ``advance_2015``, below."""
    if scheme.iparams[S.I_DRIVER_2015] == 1:
        return advance_2015(problem, scheme, state, work, archive, max_steps,
                            max_evaluations)
    t0 = problem.t0
    dt = problem.dt
    nmax_iter = problem.nmax_iter
    rparams = scheme.rparams
    iparams = scheme.iparams
    progress = state.progress
    clock = state.clock
    q = state.q
    v = state.v
    a = state.a
    chocs = state.chocs
    choc_out = work.choc_out
    choc_saved = work.choc_saved
    n = q.shape[0]
    nc = chocs.shape[0]
    capacity = archive.t.shape[0]
    dtmax = rparams[S.R_DTMAX]
    dtmin = rparams[S.R_DTMIN]
    cmp = rparams[S.R_CMP]
    cdp = rparams[S.R_CDP]
    nper = rparams[S.R_NPER]
    dtarch = rparams[S.R_DTARCH]
    tfin = rparams[S.R_TFIN]
    nrmax = iparams[S.I_NRMAX]
    order1 = iparams[S.I_ORDER1] == 1
    vmin_maxi = iparams[S.I_VMIN_MAXI] == 1
    slots = iparams[S.I_SLOTS]
    fext = work.scratch[0]
    q2 = work.vectors[S.W_Q2]
    v2 = work.vectors[S.W_V2]
    vp2 = work.vectors[S.W_VP2]
    a2 = work.vectors[S.W_A2]
    vp = work.vectors[S.W_VP]
    vmin = work.vectors[S.W_VMIN]
    fluid = has_fluid_choc(problem)
    rows = 0
    if progress[S.P_STARTED] == 0:
        t = t0
        reset_choc_states(q, v, problem.choc_flags, problem.choc_params, problem.choc_modes,
                          problem.choc_geometry, chocs, work.kin)
        bad = excitation_force(t, problem, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t, bad, 0.0
        for j in range(n):
            a[j] = 0.0
            vp[j] = v[j]
            vmin[j] = 1.0e-15
        # ONE evaluation, no iteration (as EULER)
        count, status, residual = fixed_point(problem, q, v, a, fext, chocs, work, False, 1,
                                              a2)
        progress[S.P_EVALUATIONS] += count
        if status != L.STATUS_OK:
            return rows, status, t, 0, 0.0
        for j in range(n):
            a[j] = a2[j]
        commit(work.trial, chocs)
        for i in range(nc):
            for k in range(L.N_OUT):
                choc_saved[i, k] = choc_out[i, k]
            # the trial save array starts at zero in every run: a restarted buckled
            # FLAMBAGE loses its crush for one evaluation (longtail_nonlinear.md §2.4)
            chocs[i, L.S_CRUSH] = 0.0
        clock[S.T_NOW] = t
        clock[S.T_DT1] = 0.0
        clock[S.T_DT2] = dt
        clock[S.T_ARCH] = t0 + dtarch
        progress[S.P_STARTED] = 1
        store_record(archive, rows, t, 0, dt, q, vp, a, choc_saved)
        rows += 1
        progress[S.P_SLOTS] = 1
    t = clock[S.T_NOW]
    dt1 = clock[S.T_DT1]
    dt2 = clock[S.T_DT2]
    tarch = clock[S.T_ARCH]
    steps = 0
    while t < tfin and steps < max_steps and rows < capacity:
        err = 100.0
        nr = 0
        if t + dt2 > tfin:
            dt2 = tfin - t
        while err > 1.0 and nr < nrmax:
            pas1 = 0.5 * (dt1 + dt2)
            if order1 and dt1 == 0.0:
                pas1 = dt2
            pas2 = 0.5 * dt2
            for j in range(n):
                v2[j] = v[j] + a[j] * pas1
                q2[j] = q[j] + dt2 * v2[j]
                vp2[j] = v2[j] if order1 else v2[j] + pas2 * a[j]
            t_new = t + dt2
            bad = excitation_force(t_new, problem, fext)
            if bad >= 0:
                return rows, L.STATUS_OUT_OF_RANGE, t_new, bad, 0.0
            count, status, residual = fixed_point(problem, q2, vp2, a, fext, chocs, work,
                                                  fluid, nmax_iter, a2)
            progress[S.P_EVALUATIONS] += count
            if status == L.STATUS_DIVERGED:
                return rows, status, t_new, nmax_iter, residual
            if status != L.STATUS_OK:
                return rows, status, t_new, 0, 0.0
            # every attempt moves the choc history, a rejected one too: the reference
            # keeps one global friction memory and one trial save array, and never
            # rolls them back (longtail_nonlinear.md §2.4, trap 1)
            commit(work.trial, chocs)
            err = nper * apparent_frequency(q, q2, a, a2, vmin, dt2) * dt2
            if err > 1.0:
                dt2 = dt2 / cdp
                progress[S.P_REJECTED] += 1
            if dt2 <= dtmin and abs(tfin - (t + dt2)) > EPS:
                clock[S.T_NOW] = t
                return rows, S.STATUS_STEP_TOO_SMALL, t, nr + 1, dt2
            nr += 1
        if err > 1.0 and nr == nrmax:
            progress[S.P_FORCED] += 1
        dt1 = dt2
        t2 = t + dt2
        if err < 0.75:
            if progress[S.P_QUIET] == 5:
                dt2 = min(cmp * dt2, dtmax)
                progress[S.P_QUIET] = 4
            progress[S.P_QUIET] += 1
        else:
            progress[S.P_QUIET] = 0
        if t + dt2 > tfin:
            dt2 = tfin - t
        step = progress[S.P_STEPS] + 1
        if t <= tarch <= t2 and progress[S.P_SLOTS] < slots:
            if t2 - tarch <= tarch - t:
                store_record(archive, rows, t2, step, dt1, q2, vp2, a2, choc_out)
            else:
                store_record(archive, rows, t, step - 1, clock[S.T_DT1], q, vp, a,
                             choc_saved)
            rows += 1
            progress[S.P_SLOTS] += 1
            tarch += dtarch
        if vmin_maxi:
            for j in range(n):
                vmin[j] = max(vmin[j], 0.01 * abs(v2[j]))
        else:
            norm = 0.0
            for j in range(n):
                norm += v2[j] * v2[j]
            norm = 0.01 * math.sqrt(norm)
            for j in range(n):
                vmin[j] = norm
        for j in range(n):
            q[j] = q2[j]
            v[j] = v2[j]
            vp[j] = vp2[j]
            a[j] = a2[j]
        copy_saved_slots(choc_out, choc_saved)  # the reference's 14-real copy (§2.4)
        t = t2
        progress[S.P_STEPS] = step
        steps += 1
        clock[S.T_NOW] = t
        clock[S.T_DT1] = dt1
        clock[S.T_DT2] = dt2
        clock[S.T_ARCH] = tarch
    if t >= tfin:
        while progress[S.P_SLOTS] < slots and rows < capacity:
            store_record(archive, rows, t, progress[S.P_STEPS], dt1, q, vp, a, choc_saved)
            rows += 1
            progress[S.P_SLOTS] += 1
        if progress[S.P_SLOTS] >= slots:
            progress[S.P_DONE] = 1
    return rows, L.STATUS_OK, 0.0, 0, 0.0


# ----------------------------------------------------------------------------- the 2015 driver
# dialect_modern.md §2.4 (the driver loop), §2.10 with corrections C3, C4: the same centred
# step and apparent-frequency test, a growth counter of its own, PAS_MAXI 1e6·PAS by
# default, and the archive of the driver (every PAS_ARCH-th step and the listed instants,
# the steps cut to land on them) instead of the nearest-state grid of 2013.


@kernel(inline=False)
def advance_2015(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """ADAPT_ORDRE2/1 of the 2015 driver; the common scheme signature. rparams from
    R_INSTANTS on: the archive instants (INST_FIN last); iparams I_CAP: the driver's
    adaptive flag (it keeps the scheme's proposal after a cut). Clock: T_NOW the time,
    T_DT2 the step proposed for the next step. Progress: P_STEPS the step counter, P_QUIET the next
    instant, P_SLOTS the driver's 'forced' state, P_FORCED the sub-steps a cut added,
    P_STABLE the growth counter. State: q, v the carried level (v the centred velocity),
    a; W_VP the predicted velocity of the carried level (the archived one)."""
    t0 = problem.t0
    h0 = problem.dt
    nmax_iter = problem.nmax_iter
    rparams = scheme.rparams
    iparams = scheme.iparams
    progress = state.progress
    clock = state.clock
    q = state.q
    v = state.v
    a = state.a
    chocs = state.chocs
    n = q.shape[0]
    capacity = archive.t.shape[0]
    dtmax = rparams[S.R_DTMAX]
    dtmin = rparams[S.R_DTMIN]
    cmult = rparams[S.R_CMP]
    cdivi = rparams[S.R_CDP]
    nper = rparams[S.R_NPER]
    t_fin = rparams[S.R_TFIN]
    nrmax = iparams[S.I_NRMAX]
    order1 = iparams[S.I_ORDER1] == 1
    vmin_maxi = iparams[S.I_VMIN_MAXI] == 1
    driver_adaptive = iparams[S.I_CAP] == 1
    epsi = 100.0 * EPS
    controlled = abs(dtmax / dtmin - 1.0) >= epsi  # the integrator's own test
    instants = rparams[S.R_INSTANTS:]
    every = problem.archive_every
    fext = work.scratch[0]
    q2 = work.vectors[S.W_Q2]
    vmid = work.vectors[S.W_V2]
    vp2 = work.vectors[S.W_VP2]
    a2 = work.vectors[S.W_A2]
    vp = work.vectors[S.W_VP]
    vmin = work.vectors[S.W_VMIN]
    saved = work.choc_backup
    fluid = has_fluid_choc(problem)
    rows = 0
    if progress[S.P_STARTED] == 0:
        reset_choc_states(q, v, problem.choc_flags, problem.choc_params, problem.choc_modes,
                          problem.choc_geometry, chocs, work.kin)
        bad = excitation_force(t0, problem, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t0, bad, 0.0
        for j in range(n):
            a[j] = 0.0
            vp[j] = v[j]
            vmin[j] = 1.0e-15
        # the initial acceleration (§2.2): one evaluation, its choc state kept (C7)
        count, status, residual = fixed_point(problem, q, v, a, fext, chocs, work, False, 1,
                                              a2)
        progress[S.P_EVALUATIONS] += count
        if status != L.STATUS_OK:
            return rows, status, t0, 0, 0.0
        for j in range(n):
            a[j] = a2[j]
        commit(work.trial, chocs)
        clock[S.T_NOW] = t0
        clock[S.T_DT2] = h0
        progress[S.P_STABLE] = 1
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
        # the step: h_entry is the step on entry (the cut one), zero on the very first
        # step of ADAPT_ORDRE2 (C3); h_try the step of the current try
        h_entry = h_cut
        if i == 1 and not order1:
            h_entry = 0.0
        h_try = h_cut
        h_next = h_cut
        commit(chocs, saved)  # the choc states of the step's start, restored per try
        tries = 1
        while True:
            commit(saved, chocs)
            pas1 = 0.5 * (h_entry + h_try)
            if order1 and h_try <= 1.0e-13:
                pas1 = h_try  # QUIRK of ADAPT_ORDRE1: a test on the try step, not the first
            for j in range(n):
                vmid[j] = v[j] + a[j] * pas1
                q2[j] = q[j] + vmid[j] * h_try
                vp2[j] = vmid[j] if order1 else vmid[j] + 0.5 * h_try * a[j]
            t_new = time + h_try
            bad = excitation_force(t_new, problem, fext)
            if bad >= 0:
                return rows, L.STATUS_OUT_OF_RANGE, t_new, bad, 0.0
            count, status, residual = fixed_point(problem, q2, vp2, a, fext, chocs, work,
                                                  fluid, nmax_iter, a2)
            progress[S.P_EVALUATIONS] += count
            if status == L.STATUS_DIVERGED:
                return rows, status, t_new, nmax_iter, residual
            if status != L.STATUS_OK:
                return rows, status, t_new, 0, 0.0
            if not controlled:
                h_next = h_try
                break
            err = max(nper * apparent_frequency(q, q2, a, a2, vmin, h_try) * h_try, epsi)
            if order1 and i <= 5:
                err = 0.0  # ADAPT_ORDRE1 never rejects its first five steps
            factor = 1.0
            if err >= 1.0:
                factor = 1.0 / cdivi
            elif progress[S.P_STABLE] > 4:
                if err < 0.75:
                    factor = cmult
                    progress[S.P_STABLE] = 1
            else:
                progress[S.P_STABLE] += 1
            h_next = min(dtmax, h_try * factor)
            if err >= 1.0 and h_next >= dtmin and tries < nrmax:
                tries += 1
                progress[S.P_REJECTED] += 1
                h_try = h_next
                continue
            if h_next < dtmin:
                clock[S.T_NOW] = time
                return rows, S.STATUS_STEP_TOO_SMALL, time, tries, h_next
            if err >= 1.0:
                progress[S.P_REJECTED] += 1  # NMAX_ITER_PAS tries: accepted (DYNAMIQUE_18)
            break
        commit(work.trial, chocs)
        if controlled:
            if vmin_maxi:
                for j in range(n):
                    vmin[j] = max(abs(vmid[j] * 0.01), vmin[j])
            else:
                norm = 0.0
                for j in range(n):
                    norm += vmid[j] * vmid[j]
                norm = math.sqrt(norm) * 0.01
                for j in range(n):
                    vmin[j] = norm
        finite = True
        for j in range(n):
            q[j] = q2[j]
            v[j] = vmid[j]
            vp[j] = vp2[j]
            a[j] = a2[j]
            if not (abs(q[j]) < 1.0e300 and abs(v[j]) < 1.0e300 and abs(a[j]) < 1.0e300):
                finite = False
        time = time + h_try
        if not finite:
            return rows, L.STATUS_NON_FINITE, time, 0, 0.0
        clock[S.T_DT2] = h_next
        progress[S.P_STEPS] = i
        steps += 1
        rows = archive_step(archive, rows, time, i, h_try, h, h_cut, forced, tol, h0,
                            not driver_adaptive, every, instants, q, vp, a, work.choc_out,
                            progress, clock)
    reached_end(t_fin, clock[S.T_NOW], progress)
    return rows, L.STATUS_OK, 0.0, 0, 0.0
