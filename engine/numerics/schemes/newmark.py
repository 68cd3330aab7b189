"""NEWMARK (schemes.md §2): the implicit average-acceleration family, fixed step, linear.

The reference (2013) runs it without nonlinear forces (CHOC is refused at validation),
on one of three paths chosen by how the generalized mass is stored (§1.2):

```
a0 = 1/(β h²)  a1 = γ/(β h)  a2 = 1/(β h)  a3 = 1/(2β) − 1  a4 = γ/β − 1
a5 = (h/2)(γ/β − 2)  a6 = h(1 − γ)  a7 = γ h                      (setup.py)
start: F0 = F(t0); a from the equilibrium equation (§1.6); archive order 0
step n → n+1: F = F(T + n·h) with T = fl(t0 + h)   (the load at the END of the step;
  the 2015 driver, iparams[I_DRIVER_2015]: F(t0 + n·h), the START, and the a5 term
  with m_i — dialect_modern.md §2.7)
  diagonal, modal damping (c_i = 2 ξ_i ω_i):
      x1 = (a2 + a4 c_i) m_i ; x2 = (a0 + a1 c_i) m_i ; x3 = x2 + k_i
      q_i ← (F_i + x1 v_i + a3 m_i a_i + a5 c_i a_i + x2 q_i) / x3
      (the a5 term without m_i: the reference's quirk, kept)
  diagonal, MATR_AMOR: r = C (a1 q + a4 v + a5 a) + F + m (a0 q + a2 v + a3 a); q ← Ŝ⁻¹ r
  full:                r = F + P6 a + P4 v + P5 q;                           q ← Ŝ⁻¹ r
  then a_new = a0 (q_new − q − h v) − a3 a ;  v_new = v + a6 a + a7 a_new
  archive at t0 + (n+1) h (computed, not accumulated) every PAS_ARCH steps and the last
```

With a rotor of variable speed (VITESSE_VARIABLE) the full path is ``rotor.py``'s.
Ŝ⁻¹, P4, P5, P6 are computed once by ``setup.py`` (the reference factorizes Ŝ; an
inverse computed in double precision agrees to round-off).
"""

from __future__ import annotations

from .. import layout as L
from .._jit import kernel
from ..evaluation import excitation_force, store_record
from . import codes as S
from .rotor import rotor_step


@kernel
def initial_acceleration(path, coef, mats, q, v, fext, tmp, a):
    """a from the equilibrium equation at the start (schemes.md §1.6)."""
    n = q.shape[0]
    if path == S.NEWMARK_DIAG_MODAL:
        for i in range(n):
            a[i] = (fext[i] / coef[S.C_MASS, i] - coef[S.C_OMEGA2, i] * q[i]
                    - coef[S.C_DAMP, i] * v[i])
        return
    if path == S.NEWMARK_DIAG_MATRIX:
        for i in range(n):
            cv = 0.0
            for j in range(n):
                cv += mats[S.NM_C, i, j] * v[j]
            a[i] = fext[i] / coef[S.C_MASS, i] - coef[S.C_OMEGA2, i] * q[i] - cv / coef[S.C_MASS, i]
        return
    for i in range(n):
        total = fext[i]
        for j in range(n):
            total -= mats[S.NM_C0, i, j] * v[j] + mats[S.NM_K, i, j] * q[j]
        tmp[i] = total
    for i in range(n):
        total = 0.0
        for j in range(n):
            total += mats[S.NM_M_INV, i, j] * tmp[j]
        a[i] = total


@kernel
def newmark_step(path, coef, mats, rparams, dt, fext, q, v, a, rhs, q_new, a5_mass):
    """The displacement at the end of the step, into ``q_new`` (``a5_mass``: 1 per mode
    in the 2013 driver, m_i in the 2015 one)."""
    n = q.shape[0]
    a0 = rparams[S.R_A0]
    a1 = rparams[S.R_A0 + 1]
    a2 = rparams[S.R_A0 + 2]
    a3 = rparams[S.R_A0 + 3]
    a4 = rparams[S.R_A0 + 4]
    a5 = rparams[S.R_A0 + 5]
    if path == S.NEWMARK_DIAG_MODAL:
        for i in range(n):
            m = coef[S.C_MASS, i]
            c = coef[S.C_DAMP, i]
            x1 = (a2 + a4 * c) * m
            x2 = (a0 + a1 * c) * m
            x3 = x2 + coef[S.C_STIFF, i]
            # 2013: the a5 term without m_i (the reference's quirk); 2015: with it (§2.7)
            q_new[i] = (fext[i] + x1 * v[i] + a3 * m * a[i] + a5 * c * a5_mass[i] * a[i]
                        + x2 * q[i]) / x3
        return
    if path == S.NEWMARK_DIAG_MATRIX:
        for i in range(n):
            total = 0.0
            for j in range(n):
                total += mats[S.NM_C, i, j] * (a1 * q[j] + a4 * v[j] + a5 * a[j])
            m = coef[S.C_MASS, i]
            rhs[i] = total + fext[i] + m * (a0 * q[i] + a2 * v[i] + a3 * a[i])
    else:
        for i in range(n):
            total = fext[i]
            for j in range(n):
                total += (mats[S.NM_P6, i, j] * a[j] + mats[S.NM_C, i, j] * v[j]
                          + mats[S.NM_P5, i, j] * q[j])
            rhs[i] = total
    for i in range(n):
        total = 0.0
        for j in range(n):
            total += mats[S.NM_S_INV, i, j] * rhs[j]
        q_new[i] = total


@kernel
def advance(problem, scheme, state, work, archive, max_steps, max_evaluations):
    """Advance NEWMARK; the common scheme signature (``kernel_arrays.py``; one evaluation
    per step, so ``max_evaluations`` is not needed). Returns (rows written, status, t,
    count, value) like EULER's ``advance``.
    """
    t0 = problem.t0
    dt = problem.dt
    n_steps = problem.n_steps
    coef = scheme.coef
    mats = scheme.mats
    rparams = scheme.rparams
    progress = state.progress
    q = state.q
    v = state.v
    a = state.a
    n = q.shape[0]
    capacity = archive.t.shape[0]
    path = scheme.iparams[S.I_PATH]
    a6 = rparams[S.R_A0 + 6]
    a7 = rparams[S.R_A0 + 7]
    a0 = rparams[S.R_A0]
    a3 = rparams[S.R_A0 + 3]
    fext = work.vectors[S.W_F]
    rhs = work.vectors[S.W_T1]
    q_new = work.vectors[S.W_Q2]
    a_new = work.vectors[S.W_A2]
    rows = 0
    if progress[S.P_STARTED] == 0:
        bad = excitation_force(t0, problem, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t0, bad, 0.0
        initial_acceleration(path, coef, mats, q, v, fext, rhs, a)
        progress[S.P_EVALUATIONS] += 1
        progress[S.P_STARTED] = 1
        store_record(archive, rows, t0, 0, dt, q, v, a, work.choc_out)
        rows += 1
    start = t0 + dt
    driver_2015 = scheme.iparams[S.I_DRIVER_2015] == 1
    if driver_2015:  # 2015: F(t_n), the load of the START of the step n → n+1 (§2.7)
        start = t0
    a5_mass = coef[S.C_MASS] if driver_2015 else work.vectors[S.W_T2]
    if not driver_2015:
        for i in range(n):
            a5_mass[i] = 1.0
    steps = 0
    while progress[S.P_STEPS] < n_steps and steps < max_steps and rows < capacity:
        step = progress[S.P_STEPS]  # n: this step goes from n to n + 1
        t_load = start + step * dt
        bad = excitation_force(t_load, problem, fext)
        if bad >= 0:
            return rows, L.STATUS_OUT_OF_RANGE, t_load, bad, 0.0
        if path == S.NEWMARK_FULL_ROTOR:
            rotor_step(mats, rparams, step, fext, q, v, a, rhs, q_new)
        else:
            newmark_step(path, coef, mats, rparams, dt, fext, q, v, a, rhs, q_new, a5_mass)
        finite = True
        for i in range(n):
            a_new[i] = a0 * (q_new[i] - q[i] - dt * v[i]) - a3 * a[i]
            v[i] = v[i] + a6 * a[i] + a7 * a_new[i]
            q[i] = q_new[i]
            a[i] = a_new[i]
            if not (abs(q[i]) < 1.0e300 and abs(v[i]) < 1.0e300 and abs(a[i]) < 1.0e300):
                finite = False
        t = t0 + (step + 1) * dt
        if not finite:
            return rows, L.STATUS_NON_FINITE, t, 0, 0.0
        progress[S.P_STEPS] = step + 1
        progress[S.P_EVALUATIONS] += 1
        steps += 1
        if (step + 1) % problem.archive_every == 0 or step + 1 == n_steps:
            store_record(archive, rows, t, step + 1, dt, q, v, a, work.choc_out)
            rows += 1
    if progress[S.P_STEPS] >= n_steps:
        progress[S.P_DONE] = 1
    return rows, L.STATUS_OK, 0.0, 0, 0.0
