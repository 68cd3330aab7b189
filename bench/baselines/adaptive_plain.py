"""ADAPT_ORDRE2 / ADAPT_ORDRE1 written as a straightforward plain-Python loop — a baseline.

Benchmark baseline only (``scheme_reference_bench.py``): the algorithm of
``engine/numerics/schemes/adaptive.py`` (step from the apparent frequency of the
motion, rejections, growth after quiet steps, the fluid-film fixed point at every
attempt, the archive grid) written with lists of floats and local variables, no numpy
in the loop, no kernel decorators. The force evaluation is the one every scheme
baseline shares (``plain_forces``: diagonal matrices, every obstacle, fluid film,
boundary layer, dry contact; no friction). It reads the same packed arrays
(``kernel_arrays.ProblemArrays``) and the scheme's parameters from ``setup.prepare``; the
checks make it reproduce the compiled kernel bit for bit (final state, accepted and
rejected steps, evaluations, every archived record) before it is timed. It is *not*
the interpreted twin of the kernel.
"""

from __future__ import annotations

import math

from .plain_forces import Model, copy_saved

EPS = 2.220446049250313e-16  # DBL_EPSILON
TINY = 2.2250738585072014e-308  # smallest normal double


class StepTooSmall(ArithmeticError):
    """The step fell to PAS_MINI before INST_FIN."""


def run(data, q0, v0, extra):
    """Integrates ``data`` with ADAPT_ORDRE2/1 (``extra``: the ``setup.prepare`` arrays).
    Returns (q, v, vp, a, counts, archive): counts (accepted, rejected, evaluations,
    forced); archived rows (t, order, q, vp, a, choc rows, step)."""
    _, _, rparams, iparams = extra
    model = Model(data)
    n, fluid = model.n, model.fluid
    dtmax, dtmin = float(rparams[8]), float(rparams[9])
    cmp, cdp, nper = float(rparams[10]), float(rparams[11]), float(rparams[12])
    dtarch, tfin = float(rparams[13]), float(rparams[14])
    nrmax, order1 = int(iparams[1]), int(iparams[3]) == 1
    vmin_maxi, slots = int(iparams[2]) == 1, int(iparams[4])
    nmax_iter, resi_rela = data.nmax_iter, data.resi_rela
    evaluations = 0

    def accelerations(q, v, a, fext, states, iterate):
        """One evaluation, or the added-mass fixed point from ``a``: (a, trial, outs)."""
        nonlocal evaluations
        a, trial, outs, count = model.settle(q, v, a, fext, states, iterate, nmax_iter,
                                             resi_rela)
        evaluations += count
        return a, trial, outs

    t = data.t0
    q, v, vp = list(q0), list(v0), list(v0)
    vmin = [1.0e-15] * n
    a, states, saved = accelerations(q, v, [0.0] * n, model.forces(t),
                                     model.initial_states(), False)
    archive = [(t, 0, list(q), list(vp), list(a), saved, data.dt)]
    dt1, dt2, tarch = 0.0, data.dt, data.t0 + dtarch
    steps = rejected = forced = quiet = 0
    archive_dt = 0.0  # the step that led to the current state (none yet)
    while t < tfin:
        err = 100.0
        nr = 0
        if t + dt2 > tfin:
            dt2 = tfin - t
        while err > 1.0 and nr < nrmax:
            pas1 = 0.5 * (dt1 + dt2)
            if order1 and dt1 == 0.0:
                pas1 = dt2
            pas2 = 0.5 * dt2
            v2 = [v[j] + a[j] * pas1 for j in range(n)]
            q2 = [q[j] + dt2 * v2[j] for j in range(n)]
            vp2 = v2 if order1 else [v2[j] + pas2 * a[j] for j in range(n)]
            a2, trial, outs = accelerations(q2, vp2, a, model.forces(t + dt2), states, fluid)
            states = trial  # every attempt moves the choc history, a rejected one too
            ratio = EPS  # the apparent frequency
            for j in range(n):
                b = max(vmin[j] * dt2, abs(q2[j] - q[j]))
                if b <= TINY:
                    b = EPS
                value = abs(a2[j] - a[j]) / b
                if value > ratio:
                    ratio = value
            err = nper * (math.sqrt(ratio) / (2.0 * math.pi)) * dt2
            if err > 1.0:
                dt2 = dt2 / cdp
                rejected += 1
            if dt2 <= dtmin and abs(tfin - (t + dt2)) > EPS:
                raise StepTooSmall(f"step {dt2} at t = {t}")
            nr += 1
        if err > 1.0 and nr == nrmax:
            forced += 1
        dt1 = dt2
        t2 = t + dt2
        if err < 0.75:
            if quiet == 5:
                dt2 = min(cmp * dt2, dtmax)
                quiet = 4
            quiet += 1
        else:
            quiet = 0
        if t + dt2 > tfin:
            dt2 = tfin - t
        steps += 1
        if t <= tarch <= t2 and len(archive) < slots:
            if t2 - tarch <= tarch - t:
                archive.append((t2, steps, list(q2), list(vp2), list(a2), outs, dt1))
            else:
                archive.append((t, steps - 1, list(q), list(vp), list(a), saved, archive_dt))
            tarch += dtarch
        if vmin_maxi:
            vmin = [max(vmin[j], 0.01 * abs(v2[j])) for j in range(n)]
        else:
            norm = 0.0
            for j in range(n):
                norm += v2[j] * v2[j]
            vmin = [0.01 * math.sqrt(norm)] * n
        archive_dt = dt1  # the step that led to the state now current
        q, v, vp, a, t, saved = q2, v2, vp2, a2, t2, copy_saved(outs, saved)
    while len(archive) < slots:
        archive.append((t, steps, list(q), list(vp), list(a), saved, dt1))
    return q, v, vp, a, (steps, rejected, evaluations, forced), archive
