"""RUNGE_KUTTA_54 and RUNGE_KUTTA_32 (``engine/numerics/schemes/runge_kutta.py``) as a
straightforward plain-Python loop — a benchmark baseline (``scheme_reference_bench.py``).

The embedded pairs with their step control, on the shared force evaluation of
``plain_forces.py`` (dry chocs: RUNGE_KUTTA refuses the fluid film); lists of floats,
the kernel's operations in its order, so that it reproduces the kernel bit for bit. The
tableaux are the kernel's own tuples (data, not code).
"""

from __future__ import annotations

import math

from ressort.numerics.schemes.runge_kutta import BS_A, BS_C, BS_E, DP_A, DP_C, DP_E

from .plain_forces import Model, Unsupported

EPS = 2.220446049250313e-16
R_DTMAX, R_DTMIN, R_TFIN, R_TOL = 8, 9, 14, 15
I_RK54, I_CAP = 5, 6


def run(data, q0, v0, extra):
    """Integrates ``data`` with the ``setup.prepare`` arrays ``extra``; returns
    (q, v, a, archived rows (t, order, q, v, a, choc rows, step))."""
    coef, _, rparams, iparams = extra
    model = Model(data)
    if model.fluid:
        raise Unsupported("RUNGE_KUTTA refuses the fluid film")
    n = model.n
    rk54 = int(iparams[I_RK54]) == 1
    capped = int(iparams[I_CAP]) == 1
    coef_a, coef_c, coef_e = (DP_A, DP_C, DP_E) if rk54 else (BS_A, BS_C, BS_E)
    stages = 6 if rk54 else 3
    power = 1.0 / 6.0 if rk54 else 0.25
    tol, dtmax, dtmin, tfin = (float(rparams[R_TOL]), float(rparams[R_DTMAX]),
                               float(rparams[R_DTMIN]), float(rparams[R_TFIN]))
    floor = 100.0 * EPS
    t, h = data.t0, data.dt
    if capped and h > dtmax:
        h = dtmax
    if h < dtmin:
        h = dtmin
    q, v = list(q0), list(v0)
    a, states, outs = model.evaluate(q, v, v, model.forces(t), model.initial_states(q, v),
                                     diag=coef.tolist())
    archive = [(t, 0, list(q), list(v), list(a), outs, h)]
    steps = 0
    while t < tfin:
        if t + h >= tfin:
            h = tfin - t
        kq, kv = [v], [a]
        for s in range(1, stages + 1):
            row = coef_a[s]
            qs, vs = [0.0] * n, [0.0] * n
            for j in range(n):
                dq = dv = 0.0
                for k in range(s):
                    c = row[k]
                    dq += c * kq[k][j]
                    dv += c * kv[k][j]
                qs[j] = q[j] + h * dq
                vs[j] = v[j] + h * dv
            accelerations, states, outs = model.evaluate(qs, vs, vs,
                                                         model.forces(t + coef_c[s] * h), states)
            kq.append(vs)
            kv.append(accelerations)
        total = 0.0
        for j in range(n):
            eq = ev = 0.0
            for k in range(stages + 1):
                e = coef_e[k]
                eq += e * kq[k][j]
                ev += e * kv[k][j]
            eq = h * eq
            ev = h * ev
            sq = tol * max(abs(qs[j]), abs(q[j]), floor)
            sv = tol * max(abs(vs[j]), abs(v[j]), floor)
            total += (eq / sq) * (eq / sq) + (ev / sv) * (ev / sv)
        err = max(math.sqrt(total / (2.0 * n)), floor)
        if not math.isfinite(err):
            raise ArithmeticError(f"non-finite state at t = {t + h}")
        if err < 1.0 or h <= dtmin:
            q, v, a = qs, vs, kv[stages]
            t = t + h
            steps += 1
            archive.append((t, steps, list(q), list(v), list(a), outs, h))
        h_try = 0.9 * h * (1.0 / err) ** power
        if h_try > 5.0 * h:
            h = 5.0 * h
        elif h_try < 0.2 * h:
            h = 0.2 * h
        else:
            h = h_try
        if h <= dtmin and abs(tfin - (t + h)) > EPS and t < tfin:
            raise ArithmeticError(f"minimal step reached at t = {t}")
        if capped and h > dtmax:
            h = dtmax
    return q, v, a, archive
