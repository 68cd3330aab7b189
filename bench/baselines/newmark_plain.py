"""NEWMARK (``engine/numerics/schemes/newmark.py``) as a straightforward plain-Python
loop — a benchmark baseline (``scheme_reference_bench.py``).

The diagonal path with modal damping, linear (NEWMARK refuses chocs); lists of floats,
the operations of the kernel in its order, so that it reproduces the kernel bit for bit.
"""

from __future__ import annotations

from .plain_forces import Model, Unsupported, bounded

NEWMARK_DIAG_MODAL = 0


def run(data, q0, v0, extra):
    """Integrates ``data`` with the ``setup.prepare`` arrays ``extra``; returns
    (q, v, a, archived rows (t, order, q, v, a, choc rows))."""
    coef, _, rparams, iparams = extra
    model = Model(data)
    if model.chocs or int(iparams[0]) != NEWMARK_DIAG_MODAL:
        raise Unsupported("the NEWMARK baseline has the diagonal modal path only, no choc")
    n = model.n
    m, k, c, w2 = coef.tolist()
    a0, a1, a2, a3, a4, a5, a6, a7 = rparams[:8].tolist()
    t0, dt, n_steps, every = data.t0, data.dt, data.n_steps, data.archive_every
    q, v = list(q0), list(v0)
    fext = model.forces(t0)
    a = [fext[i] / m[i] - w2[i] * q[i] - c[i] * v[i] for i in range(n)]
    archive = [(t0, 0, list(q), list(v), list(a), [])]
    start = t0 + dt
    for step in range(n_steps):
        fext = model.forces(start + step * dt)
        q_new = [0.0] * n
        for i in range(n):
            mi, ci = m[i], c[i]
            x1 = (a2 + a4 * ci) * mi
            x2 = (a0 + a1 * ci) * mi
            x3 = x2 + k[i]
            q_new[i] = (fext[i] + x1 * v[i] + a3 * mi * a[i] + a5 * ci * a[i] + x2 * q[i]) / x3
        for i in range(n):
            a_new = a0 * (q_new[i] - q[i] - dt * v[i]) - a3 * a[i]
            v[i] = v[i] + a6 * a[i] + a7 * a_new
            q[i] = q_new[i]
            a[i] = a_new
        t = t0 + (step + 1) * dt
        if not (bounded(q) and bounded(v) and bounded(a)):
            raise ArithmeticError(f"non-finite state at t = {t}")
        if (step + 1) % every == 0 or step + 1 == n_steps:
            archive.append((t, step + 1, list(q), list(v), list(a), []))
    return q, v, a, archive
