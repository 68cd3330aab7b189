"""The EULER time loop written as a straightforward plain-Python loop — a baseline.

Benchmark baseline only (``bench/kernel_bench.py``, ``bench/scheme_reference_bench.py``):
the algorithm of ``engine/numerics/schemes/euler.py`` written the way one writes it in
Python without numpy in the loop, on the shared force evaluation of ``plain_forces.py``
(lists of floats, as ``c/euler.c`` on ``c/forces.h``). The benchmarks check it
gives the compiled kernel's numbers bit for bit before timing it. It is *not* the
interpreted twin of the kernel.
"""

from __future__ import annotations

from .plain_forces import Model


def run(data, q0, v0, extra=None):
    """Integrates the packed problem ``data``; returns (q, v, a, archived rows).

    ``extra`` (the other schemes' ``setup.prepare`` arrays) is not used by EULER.
    """
    model = Model(data)
    n, fluid = model.n, model.fluid
    t0, dt, n_steps, every = data.t0, data.dt, data.n_steps, data.archive_every
    q, v = list(q0), list(v0)
    a, states, outs = model.evaluate(q, v, [0.0] * n, model.forces(t0),
                                     model.initial_states(q, v))
    archive = [(t0, 0, list(q), list(v), list(a), outs)]
    t = t0
    for step in range(1, n_steps + 1):
        for j in range(n):
            v[j] = v[j] + dt * a[j]
            q[j] = q[j] + dt * v[j]
        t = t + dt  # accumulated, as the reference's loop does
        fext = model.forces(t)
        a, states, outs, _ = model.settle(q, v, a, fext, states, fluid, data.nmax_iter,
                                          data.resi_rela)
        if step % every == 0 or step == n_steps:
            archive.append((t, step, list(q), list(v), list(a), outs))
    return q, v, a, archive
