"""The EULER time loop of the nonlinear modal transient — the algorithm, in one place.

This file is both the readable reference and, compiled by numba, the production
kernel (``_jit.py`` explains how one source gives both). It follows fluid_film.md
§5–§6 to the letter, order of operations included (one evaluation, shared with the
other schemes, is in ``evaluation.py``):

```
t = t0; q, v given
a = ONE evaluation of the accelerations starting from a = 0      (no iteration)
archive order 0
for i = 1 .. N:
    v = v + dt·a
    q = q + dt·v                      (the new v)
    t = t + dt                        (accumulated, as the reference does)
    f_ext = Σ_e g_e(t) F_e            (the excitation at the new instant)
    a = fixed point of the evaluation, starting from the previous a
        (a single evaluation when no choc is fluid)
    archive when i is a multiple of PAS_ARCH, and at i = N
```

Time is accumulated step by step (``t = t + dt``, held in ``state.clock``), not computed
as ``t0 + i·dt``: the reference's EULER loop adds the step to its running instant, and
both the load and the archived instants use that sum. The two differ by round-off only,
yet decks see it: a CALC_TABLE or INTERPOL='NON' lookup at the stored instants matches
only the accumulated ones, and an energy balance over 10⁶ steps (sdnd121a) moves by 4e-4.

Fixed-point stopping test on sums of squares: ``Σ (a_new − a_old)² ≤ RESI_RELA ·
Σ a_new²``; the new iterate is kept.

Archiving decision (ours, and the reference's: its archiving routine marks every
PAS_ARCH-th step and always the last one): order 0 at t0, then every PAS_ARCH steps,
and the last step N even when N is not a multiple of PAS_ARCH.

Streaming: ``advance`` runs until it has filled its archive, reached N, done
``max_steps`` steps or ``max_evaluations`` evaluations, or failed, and leaves its whole
state in ``state`` (q, v, a, choc states, progress) so the next call continues exactly
where it stopped — the results do not depend on where the calls are cut.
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
from . import codes as S


@kernel
def advance(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """Advance the EULER scheme; see the module docstring and ``kernel_arrays.py``
    (``scheme``: unused, EULER has no constants beyond the problem's).

    ``state.progress``: steps done (P_STEPS), started (P_STARTED: 0 before the initial
    acceleration), evaluations (P_EVALUATIONS), done (P_DONE), the fixed-point
    iterations already done in a paused step (P_RESUME).
    At most ``max_evaluations`` evaluations are made per call: a fixed point with a huge
    NMAX_ITER then returns ``STATUS_PAUSED`` inside its step (its iterations kept in
    P_RESUME, q, v, a in ``state``), so the driver can check for a stop request or the
    time limit between calls; the next call resumes the iteration exactly where it paused.
    Returns (rows written, status, t, count, value): status ``STATUS_DIVERGED`` gives t,
    NMAX_ITER and the last residual ratio; ``STATUS_OUT_OF_RANGE`` gives t and the
    excitation index; ``STATUS_NON_FINITE`` t.
    """
    t0 = problem.t0
    dt = problem.dt
    n_steps = problem.n_steps
    nmax_iter = problem.nmax_iter
    resi_rela = problem.resi_rela
    modal_diag = problem.modal_diag
    modal_full = problem.modal_full
    progress = state.progress
    q = state.q
    v = state.v
    a = state.a
    chocs = state.chocs
    n = q.shape[0]
    capacity = archive.t.shape[0]
    fext = work.scratch[0]
    a_new = work.scratch[4]
    fluid = has_fluid_choc(problem)
    rows = 0

    if progress[S.P_STARTED] == 0:
        t = t0
        state.clock[S.T_NOW] = t0
        reset_choc_states(q, v, problem.choc_flags, problem.choc_modes,
                          problem.choc_geometry, chocs, work.kin)
        bad = excitation_force(t, problem, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t, bad, 0.0
        for j in range(n):
            a[j] = 0.0
        evaluate(problem, modal_diag, modal_full, q, v, a, fext, chocs, work, a_new)
        progress[S.P_EVALUATIONS] += 1
        change, size = sums_of_squares(a_new, a)
        if not math.isfinite(size):
            return rows, L.STATUS_NON_FINITE, t, 0, 0.0
        for j in range(n):
            a[j] = a_new[j]
        commit(work.trial, chocs)
        progress[S.P_STARTED] = 1
        if n_steps == 0:
            progress[S.P_DONE] = 1
        store_record(archive, rows, t, 0, dt, q, v, a, work.choc_out)
        rows += 1
        if rows == capacity:
            return rows, L.STATUS_OK, t, 0, 0.0

    steps = 0
    evaluations = 0
    while progress[S.P_STEPS] < n_steps and steps < max_steps:
        step = progress[S.P_STEPS] + 1
        # P_RESUME: 0 for a fresh step, 1 + k when a call paused after k iterations
        resumed = progress[S.P_RESUME] - 1 if progress[S.P_RESUME] > 0 else 0
        if progress[S.P_RESUME] == 0:
            for j in range(n):
                v[j] = v[j] + dt * a[j]
                q[j] = q[j] + dt * v[j]
            state.clock[S.T_NOW] = state.clock[S.T_NOW] + dt  # a resumed step has its own
        t = state.clock[S.T_NOW]
        bad = excitation_force(t, problem, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t, bad, 0.0
        iterations = nmax_iter if fluid else 1
        converged = not fluid
        change = 0.0
        size = 0.0
        k = resumed
        while k < iterations:
            if evaluations >= max_evaluations:  # pause inside the step; resumed next call
                progress[S.P_RESUME] = 1 + k
                return rows, L.STATUS_PAUSED, t, 0, 0.0
            evaluate(problem, modal_diag, modal_full, q, v, a, fext, chocs, work, a_new)
            evaluations += 1
            progress[S.P_EVALUATIONS] += 1
            k += 1
            change, size = sums_of_squares(a_new, a)
            if not math.isfinite(size):
                return rows, L.STATUS_NON_FINITE, t, 0, 0.0
            for j in range(n):
                a[j] = a_new[j]
            if fluid and change <= resi_rela * size:
                converged = True
                break
        progress[S.P_RESUME] = 0
        if not converged:
            residual = change / size if size > 0.0 else math.inf
            return rows, L.STATUS_DIVERGED, t, nmax_iter, residual
        commit(work.trial, chocs)
        progress[S.P_STEPS] = step
        if step == n_steps:
            progress[S.P_DONE] = 1
        steps += 1
        if step % problem.archive_every == 0 or step == n_steps:
            store_record(archive, rows, t, step, dt, q, v, a, work.choc_out)
            rows += 1
            if rows == capacity:
                break
    return rows, L.STATUS_OK, 0.0, 0, 0.0
