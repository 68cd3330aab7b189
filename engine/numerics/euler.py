"""The EULER time loop of the nonlinear modal transient — the algorithm, in one place.

This file is both the readable reference and, compiled by numba, the production
kernel (``_jit.py`` explains how one source gives both). It follows fluid_film.md
§5–§6 to the letter, order of operations included:

```
t = t0; q, v given
a = ONE evaluation of the accelerations starting from a = 0      (no iteration)
archive order 0
for i = 1 .. N:
    v = v + dt·a
    q = q + dt·v                      (the new v)
    t = t0 + i·dt
    f_ext = Σ_e g_e(t) F_e            (the excitation at the new instant)
    a = fixed point of the evaluation, starting from the previous a
        (a single evaluation when no choc is fluid)
    archive when i is a multiple of PAS_ARCH, and at i = N
```

One evaluation (§5): start from the unmodified masses and r = f_ext; every choc adds
its generalized force (and, for a fluid choc, its added mass to the masses and to r);
then ``a_j = (r_j − c_j v_j − k_j q_j) / m_j`` — or ``M⁻¹ (r − C v − K q)`` for full
matrices. Fixed-point stopping test on sums of squares:
``Σ (a_new − a_old)² ≤ RESI_RELA · Σ a_new²``; the new iterate is kept.

Archiving decision (ours, and the reference's: its archiving routine marks every
PAS_ARCH-th step and always the last one): order 0 at t0, then every PAS_ARCH steps,
and the last step N even when N is not a multiple of PAS_ARCH.

Streaming: ``advance`` runs until it has filled its output buffers, reached N, done
``max_steps`` steps or ``max_evaluations`` evaluations, or failed, and leaves its whole
state in the arrays it was given (q, v, a, choc state, progress) so the next call
continues exactly where it stopped — the results do not depend on where the calls are cut.
"""

from __future__ import annotations

import math

from . import layout as L
from ._jit import kernel
from .forces import choc_contribution, reset_choc_states


@kernel
def interpolate(x, y, left, right, t):
    """Linear interpolation in a tabulated function; returns (value, defined).

    With EXCLU, an instant beyond an end by no more than rounding (1e-10 of the table's
    span, e.g. t = 7000 × 1e-4 = 0.7000000000000001 for a table ending at 0.7) takes the
    end value: refusing it would fail a run on its last step for no reason.
    """
    m = x.shape[0]
    last = m - 1
    slack = 1.0e-10 * max(abs(x[last] - x[0]), abs(x[last]), abs(x[0]))
    if t < x[0]:
        if left == L.PROL_EXCLU:
            if x[0] - t <= slack:
                return y[0], True
            return 0.0, False
        if left == L.PROL_CONSTANT or m == 1:
            return y[0], True
        return y[0] + (t - x[0]) * (y[1] - y[0]) / (x[1] - x[0]), True
    if t > x[last]:
        if right == L.PROL_EXCLU:
            if t - x[last] <= slack:
                return y[last], True
            return 0.0, False
        if right == L.PROL_CONSTANT or m == 1:
            return y[last], True
        return y[last] + (t - x[last]) * (y[last] - y[last - 1]) / (x[last] - x[last - 1]), True
    if m == 1:
        return y[0], True
    lo = 0
    hi = last
    while hi - lo > 1:  # largest lo with x[lo] <= t
        mid = (lo + hi) // 2
        if x[mid] <= t:
            lo = mid
        else:
            hi = mid
    return y[lo] + (t - x[lo]) * (y[lo + 1] - y[lo]) / (x[lo + 1] - x[lo]), True


@kernel
def excitation_force(t, exc_table, exc_coef, exc_vectors, exc_x, exc_y, fext):
    """f_ext(t) = Σ_e g_e(t) F_e into ``fext``; returns the index of an excitation
    evaluated outside its range (prolongation EXCLU), or −1."""
    n = fext.shape[0]
    for j in range(n):
        fext[j] = 0.0
    for e in range(exc_vectors.shape[0]):
        g = exc_coef[e]
        if exc_table[e, L.E_KIND] == L.EXC_FUNCTION:
            start = exc_table[e, L.E_START]
            stop = exc_table[e, L.E_STOP]
            value, defined = interpolate(exc_x[start:stop], exc_y[start:stop],
                                         exc_table[e, L.E_LEFT], exc_table[e, L.E_RIGHT], t)
            if not defined:
                return e
            g = g * value
        for j in range(n):
            fext[j] += g * exc_vectors[e, j]
    return -1


@kernel
def accelerations(full, modal_diag, modal_full, q, v, r, mass, work, a_out):
    """Solve the equation of motion for the accelerations, given the right-hand side
    ``r`` (external + choc forces) and the (possibly added-mass modified) masses."""
    n = q.shape[0]
    if full == L.MATRICES_DIAGONAL:
        for j in range(n):
            a_out[j] = ((r[j] - modal_diag[L.M_DAMPING, j] * v[j]
                         - modal_diag[L.M_STIFFNESS, j] * q[j]) / mass[j])
        return
    if full == L.MATRICES_FULL_DIAGONAL:
        # the full formula below with its zero terms left out: subtracting or adding an
        # exact zero leaves a finite sum unchanged, and the leading ``0.0 +`` is what the
        # product sum starts from, so the result is the full path's, bit for bit
        # (``modal_full`` then holds the three diagonals only: shape (3, 1, n))
        for j in range(n):
            total = r[j] - (modal_full[L.M_DAMPING, 0, j] * v[j]
                            + modal_full[L.M_STIFFNESS, 0, j] * q[j])
            work[j] = total
            a_out[j] = 0.0 + modal_full[L.M_MASS, 0, j] * total
        return
    for j in range(n):
        total = r[j]
        for l in range(n):
            total -= (modal_full[L.M_DAMPING, j, l] * v[l]
                      + modal_full[L.M_STIFFNESS, j, l] * q[l])
        work[j] = total
    for j in range(n):
        total = 0.0
        for l in range(n):
            total += modal_full[L.M_MASS, j, l] * work[l]
        a_out[j] = total


@kernel(inline=False)
def evaluate(full, modal_diag, modal_full, choc_flags, choc_params, choc_modes,
             choc_geometry, added_mass_shape, q, v, a, fext, state, trial, r, mass, kin,
             choc_out, work, a_out):
    """One evaluation of the accelerations at (q, v), the fluid forces using ``a``."""
    n = q.shape[0]
    for j in range(n):
        r[j] = fext[j]
        mass[j] = modal_diag[L.M_MASS, j]
    for i in range(state.shape[0]):
        choc_contribution(i, q, v, a, choc_flags, choc_params, choc_modes, choc_geometry,
                          added_mass_shape, state, trial, r, mass, kin, choc_out)
    accelerations(full, modal_diag, modal_full, q, v, r, mass, work, a_out)


@kernel
def commit(trial, state):
    """Accept the trial choc state of the last evaluation."""
    for i in range(state.shape[0]):
        for s in range(state.shape[1]):
            state[i, s] = trial[i, s]


@kernel
def sums_of_squares(a_new, a_old):
    """(Σ (a_new − a_old)², Σ a_new²) — the fixed-point stopping test's two sums."""
    change = 0.0
    size = 0.0
    for j in range(a_new.shape[0]):
        diff = a_new[j] - a_old[j]
        change += diff * diff
        size += a_new[j] * a_new[j]
    return change, size


@kernel
def store_row(row, t, order, q, v, a, choc_out, out_t, out_order, out_q, out_v, out_a,
              out_choc):
    out_t[row] = t
    out_order[row] = order
    for j in range(q.shape[0]):
        out_q[row, j] = q[j]
        out_v[row, j] = v[j]
        out_a[row, j] = a[j]
    for i in range(choc_out.shape[0]):
        for k in range(choc_out.shape[1]):
            out_choc[row, i, k] = choc_out[i, k]


@kernel
def advance(full, modal_diag, modal_full,
            exc_table, exc_coef, exc_vectors, exc_x, exc_y,
            choc_flags, choc_params, choc_modes, choc_geometry, added_mass_shape,
            t0, dt, n_steps, archive_every, nmax_iter, resi_rela,
            progress, q, v, a, state, scratch, kin, trial, choc_out, max_steps,
            max_evaluations, out_t, out_order, out_q, out_v, out_a, out_choc):
    """Advance the EULER scheme; see the module docstring.

    Problem arrays and scalars are those of ``problem.KernelData`` (same order).
    ``progress`` (int64, 3): steps done, started flag (0 before the initial
    acceleration), 0 or 1 + the fixed-point iterations already done in a paused step.
    ``q``, ``v``, ``a``, ``state`` (nc, N_STATE) are updated in place.
    ``scratch`` (5, n), ``kin`` (5, 3), ``trial`` (nc, N_STATE), ``choc_out`` (nc, N_OUT)
    are work arrays (kernels allocate nothing: they run without numba's reference
    counting, see ``_jit.py``).
    At most ``max_evaluations`` evaluations are made per call: a fixed point with a huge
    NMAX_ITER then returns ``STATUS_PAUSED`` inside its step (state kept in ``progress``,
    ``q``, ``v``, ``a``), so the driver can check for a stop request or the time limit
    between calls; the next call resumes the iteration exactly where it paused.
    Outputs are filled from row 0. Returns (rows written, status, t, count, value):
    status ``STATUS_DIVERGED`` gives t, NMAX_ITER and the last residual ratio;
    ``STATUS_OUT_OF_RANGE`` gives t and the excitation index; ``STATUS_NON_FINITE`` t.
    """
    n = q.shape[0]
    nc = state.shape[0]
    capacity = out_t.shape[0]
    fext = scratch[0]
    r = scratch[1]
    mass = scratch[2]
    work = scratch[3]
    a_new = scratch[4]
    fluid = False
    for i in range(nc):
        if choc_flags[i, L.F_FLUID] == 1:
            fluid = True
    rows = 0

    if progress[1] == 0:
        t = t0
        reset_choc_states(q, v, choc_flags, choc_modes, choc_geometry, state, kin)
        bad = excitation_force(t, exc_table, exc_coef, exc_vectors, exc_x, exc_y, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t, bad, 0.0
        for j in range(n):
            a[j] = 0.0
        evaluate(full, modal_diag, modal_full, choc_flags, choc_params, choc_modes,
                 choc_geometry, added_mass_shape, q, v, a, fext, state, trial, r, mass, kin,
                 choc_out, work, a_new)
        change, size = sums_of_squares(a_new, a)
        if not math.isfinite(size):
            return rows, L.STATUS_NON_FINITE, t, 0, 0.0
        for j in range(n):
            a[j] = a_new[j]
        commit(trial, state)
        progress[1] = 1
        store_row(rows, t, 0, q, v, a, choc_out, out_t, out_order, out_q, out_v, out_a, out_choc)
        rows += 1
        if rows == capacity:
            return rows, L.STATUS_OK, t, 0, 0.0

    steps = 0
    evaluations = 0
    while progress[0] < n_steps and steps < max_steps:
        step = progress[0] + 1
        # progress[2]: 0 for a fresh step, 1 + k when a call paused after k iterations
        resumed = progress[2] - 1 if progress[2] > 0 else 0
        if progress[2] == 0:
            for j in range(n):
                v[j] = v[j] + dt * a[j]
                q[j] = q[j] + dt * v[j]
        t = t0 + step * dt
        bad = excitation_force(t, exc_table, exc_coef, exc_vectors, exc_x, exc_y, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t, bad, 0.0
        iterations = nmax_iter if fluid else 1
        converged = not fluid
        change = 0.0
        size = 0.0
        k = resumed
        while k < iterations:
            if evaluations >= max_evaluations:  # pause inside the step; resumed next call
                progress[2] = 1 + k
                return rows, L.STATUS_PAUSED, t, 0, 0.0
            evaluate(full, modal_diag, modal_full, choc_flags, choc_params, choc_modes,
                     choc_geometry, added_mass_shape, q, v, a, fext, state, trial, r, mass,
                     kin, choc_out, work, a_new)
            evaluations += 1
            k += 1
            change, size = sums_of_squares(a_new, a)
            if not math.isfinite(size):
                return rows, L.STATUS_NON_FINITE, t, 0, 0.0
            for j in range(n):
                a[j] = a_new[j]
            if fluid and change <= resi_rela * size:
                converged = True
                break
        progress[2] = 0
        if not converged:
            residual = change / size if size > 0.0 else math.inf
            return rows, L.STATUS_DIVERGED, t, nmax_iter, residual
        commit(trial, state)
        progress[0] = step
        steps += 1
        if step % archive_every == 0 or step == n_steps:
            store_row(rows, t, step, q, v, a, choc_out, out_t, out_order, out_q, out_v, out_a,
                      out_choc)
            rows += 1
            if rows == capacity:
                break
    return rows, L.STATUS_OK, 0.0, 0, 0.0
