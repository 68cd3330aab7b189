"""ADAPT_ORDRE2 / ADAPT_ORDRE1 written as a straightforward plain-Python loop — a baseline.

Benchmark baseline only: the algorithm of ``engine/numerics/schemes/adaptive.py`` (step
from the apparent frequency of the motion, rejections, growth after quiet steps, the
fluid-film fixed point at every attempt, the archive grid) written with lists of floats
and local variables, no numpy in the loop, no kernel decorators. The force evaluation
is the EULER baseline's (``euler_plain``: diagonal matrices, every obstacle, fluid film,
boundary layer, dry contact; no friction). It reads the same packed arrays
(``problem.KernelData``) and the scheme's parameters from ``setup.prepare``; the
benchmark checks it reproduces the compiled kernel bit for bit (final state, accepted
and rejected steps, evaluations, archive) before timing it. It is *not* the interpreted
twin of the kernel.
"""

from __future__ import annotations

import math

from euler_plain import _Choc, _interpolate

EPS = 2.220446049250313e-16  # DBL_EPSILON
TINY = 2.2250738585072014e-308  # smallest normal double


class StepTooSmall(ArithmeticError):
    """The step fell to PAS_MINI before INST_FIN."""


def _problem(data):
    """The packed problem as plain lists: (n, mass, stiffness, damping, excitations,
    chocs)."""
    n = data.modal_diag.shape[1]
    mass0, stiffness, damping = data.modal_diag.tolist()
    excitations = []
    x_all, y_all = data.exc_x.tolist(), data.exc_y.tolist()
    for e, (kind, start, stop, left, right) in enumerate(data.exc_table.tolist()):
        table = (x_all[start:stop], y_all[start:stop], left, right) if kind == 1 else None
        excitations.append((float(data.exc_coef[e]), data.exc_vectors[e].tolist(), table))
    chocs = [_Choc(data, i) for i in range(data.choc_flags.shape[0])]
    return n, mass0, stiffness, damping, excitations, chocs


def run(data, q0, v0, rparams, iparams):
    """Integrates ``data`` with ADAPT_ORDRE2/1 (``rparams``/``iparams`` of
    ``setup.prepare``). Returns (q, v, vp, a, archive, counters): archive rows are
    (t, order, dt, q, vp, a); counters (accepted, rejected, evaluations, forced)."""
    n, mass0, stiffness, damping, excitations, chocs = _problem(data)
    fluid = any(c.fluid for c in chocs)
    dtmax, dtmin = float(rparams[8]), float(rparams[9])
    cmp, cdp, nper = float(rparams[10]), float(rparams[11]), float(rparams[12])
    dtarch, tfin = float(rparams[13]), float(rparams[14])
    nrmax, order1 = int(iparams[1]), int(iparams[3]) == 1
    vmin_maxi, slots = int(iparams[2]) == 1, int(iparams[4])
    nmax_iter, resi_rela = data.nmax_iter, data.resi_rela
    evaluations = 0

    def forces(t):
        fext = [0.0] * n
        for coef, vector, table in excitations:
            g = coef
            if table is not None:
                value, defined = _interpolate(*table, t)
                if not defined:
                    raise ArithmeticError(f"excitation out of range at t = {t}")
                g = g * value
            for j in range(n):
                fext[j] += g * vector[j]
        return fext

    def evaluate(q, v, a, fext, states):
        r, mass = list(fext), list(mass0)
        new_states, outs = [], []
        for choc, state in zip(chocs, states, strict=True):
            new_state, out = choc.evaluate(q, v, a, state, r, mass)
            new_states.append(new_state)
            outs.append(out)
        a_new = [(r[j] - damping[j] * v[j] - stiffness[j] * q[j]) / mass[j] for j in range(n)]
        return a_new, new_states, outs

    def accelerations(q, v, a, fext, states, iterate):
        """One evaluation, or the added-mass fixed point from ``a``."""
        nonlocal evaluations
        for _ in range(nmax_iter if iterate else 1):
            a_new, trial, outs = evaluate(q, v, a, fext, states)
            evaluations += 1
            change = size = 0.0
            for j in range(n):
                diff = a_new[j] - a[j]
                change += diff * diff
                size += a_new[j] * a_new[j]
            if not math.isfinite(size):
                raise ArithmeticError("non-finite state")
            a = a_new
            if not iterate or change <= resi_rela * size:
                return a, trial, outs
        raise ArithmeticError("fixed point diverged")

    t = data.t0
    q, v, vp = list(q0), list(v0), list(v0)
    vmin = [1.0e-15] * n
    states = [(False, 0.0)] * len(chocs)
    a, states, _ = accelerations(q, v, [0.0] * n, forces(t), states, False)
    archive = [(t, 0, data.dt, list(q), list(vp), list(a))]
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
            a2, trial, _ = accelerations(q2, vp2, a, forces(t + dt2), states, fluid)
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
        states = trial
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
                archive.append((t2, steps, dt1, list(q2), list(vp2), list(a2)))
            else:
                archive.append((t, steps - 1, archive_dt, list(q), list(vp), list(a)))
            tarch += dtarch
        if vmin_maxi:
            vmin = [max(vmin[j], 0.01 * abs(v2[j])) for j in range(n)]
        else:
            norm = 0.0
            for j in range(n):
                norm += v2[j] * v2[j]
            vmin = [0.01 * math.sqrt(norm)] * n
        archive_dt = dt1  # the step that led to the state now current
        q, v, vp, a, t = q2, v2, vp2, a2, t2
    while len(archive) < slots:
        archive.append((t, steps, dt1, list(q), list(vp), list(a)))
    return q, v, vp, a, archive, (steps, rejected, evaluations, forced)
