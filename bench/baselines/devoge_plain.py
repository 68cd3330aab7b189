"""DEVOGE (``engine/numerics/schemes/devoge.py``) as a straightforward plain-Python
loop — a benchmark baseline (``scheme_reference_bench.py``).

De Vogelaere's half-step scheme with modal damping on the shared force evaluation of
``plain_forces.py`` (dry chocs: DEVOGE refuses the fluid film); lists of floats, the
kernel's operations in its order, so that it reproduces the kernel bit for bit.
"""

from __future__ import annotations

from .plain_forces import Model, Unsupported, bounded


def run(data, q0, v0, extra):
    """Integrates ``data`` with the ``setup.prepare`` arrays ``extra``; returns
    (q, v, a, archived rows (t, order, q, v, a, choc rows))."""
    coef = extra[0]
    model = Model(data)
    if model.fluid:
        raise Unsupported("DEVOGE refuses the fluid film")
    n = model.n
    m, _, c, w2 = coef.tolist()
    h, t0, n_steps, every = data.dt, data.t0, data.n_steps, data.archive_every
    q, v = list(q0), list(v0)
    states = model.initial_states(q, v)

    def total_force(t, q, v):
        nonlocal states
        f = model.forces(t)
        states, outs = model.choc_forces(q, v, v, states, f, [1.0] * n)
        return f, outs

    f2, outs = total_force(t0, q, v)
    g2 = [f2[j] / m[j] - w2[j] * q[j] for j in range(n)]
    q1 = [q[j] - (h / 2.0) * v[j] + (h * h / 8.0) * (g2[j] - c[j] * v[j]) for j in range(n)]
    g1 = [f2[j] / m[j] - w2[j] * q1[j] for j in range(n)]
    v1 = [((4.0 + h * c[j]) * v[j] - h * (g1[j] + g2[j])) / (4.0 - h * c[j]) for j in range(n)]
    a = [g2[j] - c[j] * v[j] for j in range(n)]
    archive = [(t0, 0, list(q), list(v), list(a), outs)]
    r4 = [4.0 / (4.0 + h * c[j]) for j in range(n)]
    r6 = [6.0 / (6.0 + h * c[j]) for j in range(n)]
    t = t0 + h / 2.0
    for step in range(1, n_steps + 1):
        q3 = [q[j] + (h / 2.0) * v[j] + (h * h / 24.0) * (
            4.0 * g2[j] - g1[j] - c[j] * (4.0 * v[j] - v1[j])) for j in range(n)]
        vstar = [(q3[j] - q[j]) / (h / 2.0) for j in range(n)]
        f3, outs = total_force(t, q3, vstar)
        g3 = [f3[j] / m[j] - w2[j] * q3[j] for j in range(n)]
        v3 = [r4[j] * (v[j] + (h / 4.0) * (g2[j] + g3[j] - c[j] * v[j])) for j in range(n)]
        q4 = [q[j] + h * v[j] + (h * h / 6.0) * (
            g2[j] + 2.0 * g3[j] - c[j] * (v[j] + 2.0 * v3[j])) for j in range(n)]
        vstar = [(q4[j] - q3[j]) / (h / 2.0) for j in range(n)]
        t = t + h / 2.0
        f4, outs = total_force(t, q4, vstar)
        g4 = [f4[j] / m[j] - w2[j] * q4[j] for j in range(n)]
        v = [r6[j] * (v[j] + (h / 6.0) * (g4[j] + 4.0 * g3[j] + g2[j]
                                          - c[j] * (4.0 * v3[j] + v[j]))) for j in range(n)]
        a = [g4[j] - c[j] * v[j] for j in range(n)]
        g1, g2, v1, q = g3, g4, v3, q4
        if not (bounded(q) and bounded(v) and bounded(a)):
            raise ArithmeticError(f"non-finite state at t = {t}")
        if step % every == 0 or step == n_steps:
            archive.append((t, step, list(q), list(v), list(a), outs))
        t = t + h / 2.0
    return q, v, a, archive
