"""What every plain-Python baseline of a time scheme shares: the excitation, the choc
forces (fluid film, boundary layer, dry contact) and one evaluation of the accelerations.

Benchmark baselines only (``bench/kernel_bench.py``, ``bench/scheme_reference_bench.py``):
the algorithm of ``engine/numerics/forces.py`` and ``evaluation.py`` (diagonal matrices,
every obstacle, fluid film, boundary layer, dry contact, Coulomb friction, as in
``c/forces.h``) written the way one writes it in Python without numpy in the
loop: lists of floats, local variables, no kernel decorators, no layout indirection. It
reads the same packed arrays (``kernel_arrays.ProblemArrays``); the benchmarks check that each
scheme's loop built on it gives the compiled kernel's numbers bit for bit. It is *not*
the interpreted twin (that one runs the kernel source itself on numpy arrays, which is
much slower than this).
"""

from __future__ import annotations

import math

PLAN_Y, PLAN_Z, CERCLE, BI_PLAN_Y, BI_PLAN_Z = 0, 1, 2, 3, 4
SLIDE_VELOCITY_MIN = 1.0e-6  # layout.SLIDE_VELOCITY_MIN
# a choc's state: (in the boundary layer, its thickness, sticking (1.0/0.0), anchor
# (3), previous tangential velocity (2))


class Unsupported(ValueError):
    """A problem these baselines do not write (full matrices)."""


def interpolate(x, y, left, right, t):
    last = len(x) - 1
    slack = 1.0e-10 * max(abs(x[last] - x[0]), abs(x[last]), abs(x[0]))
    if t < x[0]:
        if left == 2:
            return (y[0], True) if x[0] - t <= slack else (0.0, False)
        if left == 0 or last == 0:
            return y[0], True
        return y[0] + (t - x[0]) * (y[1] - y[0]) / (x[1] - x[0]), True
    if t > x[last]:
        if right == 2:
            return (y[last], True) if t - x[last] <= slack else (0.0, False)
        if right == 0 or last == 0:
            return y[last], True
        return y[last] + (t - x[last]) * (y[last] - y[last - 1]) / (x[last] - x[last - 1]), True
    if last == 0:
        return y[0], True
    lo, hi = 0, last
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if x[mid] <= t:
            lo = mid
        else:
            hi = mid
    return y[lo] + (t - x[lo]) * (y[lo + 1] - y[lo]) / (x[lo + 1] - x[lo]), True


def weight(d, layer):
    if d >= layer:
        return 1.0
    if d <= 0.5 * layer:
        return 0.0
    return (d - 0.5 * layer) / (0.5 * layer)


def distance(kind, y1, z1, y2, z2, jeu, dist1, dist2, sign_y, sign_z):
    if kind == PLAN_Y:
        return jeu - abs(y1), (1.0 if y1 < 0.0 else -1.0), 0.0
    if kind == PLAN_Z:
        return jeu - abs(z1), 0.0, (1.0 if z1 < 0.0 else -1.0)
    if kind == CERCLE:
        r = math.sqrt(y1 * y1 + z1 * z1)
        return (jeu, -1.0, 0.0) if r == 0.0 else (jeu - r, -y1 / r, -z1 / r)
    if kind == BI_PLAN_Y:
        return (y2 - y1) * sign_y - dist1 - dist2, -sign_y, 0.0
    if kind == BI_PLAN_Z:
        return (z2 - z1) * sign_z - dist1 - dist2, 0.0, -sign_z
    dy, dz = y1 - y2, z1 - z2
    r = math.sqrt(dy * dy + dz * dz)
    return (-dist1 - dist2, 1.0, 0.0) if r == 0.0 else (r - dist1 - dist2, dy / r, dz / r)


class Choc:
    """One choc's constants as plain floats and lists."""

    def __init__(self, data, i):
        flags = data.choc_flags[i].tolist()
        self.kind, self.two, self.fluid, self.friction, self.moves2, law = flags
        if law != 0:
            raise Unsupported("the plain-Python baselines have CHOC links only")
        (self.jeu, self.dist1, self.dist2, self.sign_y, self.sign_z, self.kn, self.cn,
         self.kt, self.ct, self.mu, self.alpha, self.beta, self.chi,
         self.delta) = data.choc_params[i].tolist()[:14]
        self.phi1 = data.choc_modes[i, 0].tolist()  # 3 lists of n
        self.phi2 = data.choc_modes[i, 1].tolist()
        geometry = data.choc_geometry[i].tolist()
        self.frame, self.x1, self.x2, self.origin = geometry[:3], geometry[3], geometry[4], \
            geometry[5]
        self.shape = data.added_mass_shape[i].tolist()

    def kinematics(self, q, v, a, with_acc):
        n = len(q)
        glob1, glob2, vel, acc = [0.0] * 3, [0.0] * 3, [0.0] * 3, [0.0] * 3
        for c in range(3):
            f1, f2 = self.phi1[c], self.phi2[c]
            u1 = w1 = b1 = u2 = w2 = b2 = 0.0
            for j in range(n):
                u1 += f1[j] * q[j]
                w1 += f1[j] * v[j]
                if with_acc:
                    b1 += f1[j] * a[j]
            if self.moves2:
                for j in range(n):
                    u2 += f2[j] * q[j]
                    w2 += f2[j] * v[j]
                    if with_acc:
                        b2 += f2[j] * a[j]
            glob1[c] = (self.x1[c] + u1) - self.origin[c]
            if self.two:
                glob2[c] = (self.x2[c] + u2) - self.origin[c]
            vel[c] = w1 - w2
            acc[c] = b1 - b2
        pos1, pos2, lvel, lacc = [0.0] * 3, [0.0] * 3, [0.0] * 3, [0.0] * 3
        for k in range(3):
            p0, p1, p2 = self.frame[k]
            pos1[k] = p0 * glob1[0] + p1 * glob1[1] + p2 * glob1[2]
            pos2[k] = p0 * glob2[0] + p1 * glob2[1] + p2 * glob2[2] if self.two else 0.0
            lvel[k] = p0 * vel[0] + p1 * vel[1] + p2 * vel[2]
            lacc[k] = p0 * acc[0] + p1 * acc[1] + p2 * acc[2]
        return pos1, pos2, lvel, lacc

    def relative(self, pos1, pos2):
        """The relative position (node 1 − node 2, or node 1 alone)."""
        return tuple(pos1[k] - pos2[k] for k in range(3)) if self.two else tuple(pos1)

    def friction_force(self, fn, rel, vel, cos_t, sin_t, stick, anchor, vt_prev, preload):
        """Coulomb friction with stick and slip (forces.py ``friction_force``):
        (ft1, ft2, new stick, new anchor, new previous tangential velocity, new preload:
        the last sliding force, which the stick spring starts from)."""
        vt1 = -sin_t * vel[1] + cos_t * vel[2]
        vt2 = vel[0]
        speed = math.sqrt(vt1 * vt1 + vt2 * vt2)
        reversal = vt1 * vt_prev[0] + vt2 * vt_prev[1] < 0.0
        limit = self.mu * fn
        sliding = stick != 1.0 and speed > SLIDE_VELOCITY_MIN and not reversal
        ft1 = ft2 = 0.0
        if not sliding:
            dx = rel[0] - anchor[0]
            dy = rel[1] - anchor[1]
            dz = rel[2] - anchor[2]
            dt1 = -sin_t * dy + cos_t * dz
            dt2 = dx
            ft1 = preload[0] - self.kt * dt1 - self.ct * vt1
            ft2 = preload[1] - self.kt * dt2 - self.ct * vt2
            if math.sqrt(ft1 * ft1 + ft2 * ft2) <= limit:
                stick = 1.0
            else:
                sliding = True
        if sliding:
            if speed > 0.0:
                ft1 = -limit * vt1 / speed
                ft2 = -limit * vt2 / speed
            else:
                ft1 = ft2 = 0.0
            stick, anchor, preload = 0.0, rel, (ft1, ft2)
        return ft1, ft2, stick, anchor, (vt1, vt2), preload

    def add_force(self, fx, fy, fz, r):
        (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = self.frame
        gx = a0 * fx + b0 * fy + c0 * fz
        gy = a1 * fx + b1 * fy + c1 * fz
        gz = a2 * fx + b2 * fy + c2 * fz
        m0, m1, m2 = self.phi1
        for j in range(len(r)):
            r[j] += m0[j] * gx + m1[j] * gy + m2[j] * gz
        if self.moves2:
            m0, m1, m2 = self.phi2
            for j in range(len(r)):
                r[j] += m0[j] * (-gx) + m1[j] * (-gy) + m2[j] * (-gz)

    def evaluate(self, q, v, a, state, r, mass):
        """Adds the choc's forces to r (and added mass to mass); returns the new state
        and the archive row (the 19 columns of layout.O_*; a CHOC has no crush)."""
        pos1, pos2, vel, acc = self.kinematics(q, v, a, self.fluid)
        d, cos_t, sin_t = distance(self.kind, pos1[1], pos1[2], pos2[1], pos2[2], self.jeu,
                                   self.dist1, self.dist2, self.sign_y, self.sign_z)
        vn = vel[1] * cos_t + vel[2] * sin_t
        kn = self.kn
        in_layer, layer, stick, anchor, vt_prev, preload = state
        rel = self.relative(pos1, pos2)
        if anchor is None:  # the first evaluation, at the initial state
            anchor = rel
        f_fluid = f_contact = 0.0
        in_contact = False
        if self.fluid:
            an = acc[1] * cos_t + acc[2] * sin_t
            if d > 0.0:
                alpha = self.alpha
                ratio = vn / d
                f_fluid = (alpha * an / d + self.beta * (ratio * ratio)
                           + self.chi * vn / (d * d * d) + self.delta * vn * abs(vn) / d / d)
                if in_layer:
                    if d >= layer:
                        in_layer, layer = False, 0.0
                else:
                    layer = f_fluid / kn if kn != 0.0 else 0.0
                    if d <= layer:
                        in_layer = True
                w = weight(d, layer)
                f_fluid = f_fluid * w
                self.add_force(0.0, f_fluid * cos_t, f_fluid * sin_t, r)
                coef = alpha * w
                shape = self.shape
                for j in range(len(r)):
                    mass[j] = mass[j] - shape[j] * coef / d
                    r[j] = r[j] - shape[j] * coef * a[j] / d
            if not in_layer:
                layer = 0.0
            if d <= layer:
                in_contact = True
                f_contact = max(0.0, -kn * (d - layer) - self.cn * vn) * (1.0 - weight(d, layer))
        elif d <= 0.0:
            in_contact = True
            f_contact = max(0.0, -kn * d - self.cn * vn)
        fx, fy, fz = 0.0, f_contact * cos_t, f_contact * sin_t
        ft1 = ft2 = 0.0
        if in_contact and d <= 0.0 and self.friction:
            ft1, ft2, stick, anchor, vt_prev, preload = self.friction_force(
                f_contact, rel, vel, cos_t, sin_t, stick, anchor, vt_prev, preload)
            fx = ft2
            fy = fy - ft1 * sin_t
            fz = fz + ft1 * cos_t
        else:  # out of contact (or no friction): the friction state is reset
            stick, anchor, vt_prev, preload = 0.0, rel, (0.0, 0.0), (0.0, 0.0)
        if in_contact:
            self.add_force(fx, fy, fz, r)
        out = (f_fluid + f_contact, d, vn, fx, f_fluid * cos_t + fy, f_fluid * sin_t + fz,
               ft1, ft2, -sin_t * vel[1] + cos_t * vel[2], vel[0], *pos1, *pos2, stick,
               1.0 if in_contact else 0.0, 0.0)
        return (in_layer, layer, stick, anchor, vt_prev, preload), out


class Model:
    """The packed problem as lists: modal diagonals, excitations, chocs."""

    def __init__(self, data):
        if data.full:
            raise Unsupported("the plain-Python baselines have diagonal matrices only")
        self.n = data.modal_diag.shape[1]
        self.mass, self.stiffness, self.damping = data.modal_diag.tolist()
        self.excitations = []
        x_all, y_all = data.exc_x.tolist(), data.exc_y.tolist()
        for e, (kind, start, stop, left, right) in enumerate(data.exc_table.tolist()):
            if kind == 2:
                raise Unsupported("the plain-Python baselines have no formula loads")
            table = (x_all[start:stop], y_all[start:stop], left, right) if kind == 1 else None
            self.excitations.append((float(data.exc_coef[e]), data.exc_vectors[e].tolist(),
                                     table))
        self.chocs = [Choc(data, i) for i in range(data.choc_flags.shape[0])]
        self.fluid = any(c.fluid for c in self.chocs)

    def forces(self, t):
        """f_ext(t) as a new list; ArithmeticError out of an excitation's range."""
        n = self.n
        fext = [0.0] * n
        for coef, vector, table in self.excitations:
            g = coef
            if table is not None:
                value, defined = interpolate(*table, t)
                if not defined:
                    raise ArithmeticError(f"excitation out of range at t = {t}")
                g = g * value
            for j in range(n):
                fext[j] += g * vector[j]
        return fext

    def choc_forces(self, q, v, a, states, r, mass):
        """Every choc's forces added into r (and mass); (new states, archive rows)."""
        new_states, outs = [], []
        for choc, state in zip(self.chocs, states, strict=True):
            new_state, out = choc.evaluate(q, v, a, state, r, mass)
            new_states.append(new_state)
            outs.append(out)
        return new_states, outs

    def evaluate(self, q, v, a, fext, states, diag=None):
        """One evaluation of the accelerations: (a_new, new states, archive rows).
        ``diag`` replaces the modal (mass, stiffness, damping) lists when given."""
        mass0, stiffness, damping = diag or (self.mass, self.stiffness, self.damping)
        r, mass = list(fext), list(mass0)
        new_states, outs = self.choc_forces(q, v, a, states, r, mass)
        a_new = [(r[j] - damping[j] * v[j] - stiffness[j] * q[j]) / mass[j]
                 for j in range(self.n)]
        return a_new, new_states, outs

    def settle(self, q, v, a, fext, states, iterate, nmax_iter, resi_rela):
        """One evaluation, or (``iterate``: a fluid film) the added-mass fixed point from
        ``a`` with its sums-of-squares test: (a, new states, archive rows, evaluations).
        A non-finite state or a fixed point that does not converge raises
        ArithmeticError."""
        for count in range(1, (nmax_iter if iterate else 1) + 1):
            a_new, trial, outs = self.evaluate(q, v, a, fext, states)
            change = size = 0.0
            for j in range(self.n):
                diff = a_new[j] - a[j]
                change += diff * diff
                size += a_new[j] * a_new[j]
            if not math.isfinite(size):
                raise ArithmeticError("non-finite state")
            a = a_new
            if not iterate or change <= resi_rela * size:
                return a, trial, outs, count
        raise ArithmeticError("fixed point diverged")

    def initial_states(self, q=None, v=None):
        """Outside the boundary layer, not sticking, anchors at the relative positions of
        the initial (q, v). Without them, the anchors are taken at the first evaluation
        (``None`` until then): the same numbers, as every scheme first evaluates at the
        initial state."""
        if q is None:
            return [(False, 0.0, 0.0, None, (0.0, 0.0), (0.0, 0.0))] * len(self.chocs)
        states = []
        for choc in self.chocs:
            pos1, pos2, _, _ = choc.kinematics(q, v, v, False)
            states.append((False, 0.0, 0.0, choc.relative(pos1, pos2), (0.0, 0.0), (0.0, 0.0)))
        return states


def bounded(values) -> bool:
    """The scheme kernels' finite test (|x| < 1e300)."""
    return all(abs(x) < 1.0e300 for x in values)


# slot of the reference's 14-real save array per archive column (links/save_slots.py;
# -1: a column Ressort derives itself)
SAVE_SLOTS = (0, -1, 6, -1, -1, -1, 1, 2, 7, 8, 3, 4, 5, 9, 10, 11, 12, -1, 13)


def copy_saved(outs, saved):
    """ADAPT's acceptance: only the first 14 reals of the trial save arrays, stored slot
    by slot over the links, reach the accepted ones."""
    links = len(outs)
    return [tuple(out[k] if SAVE_SLOTS[k] < 0 or SAVE_SLOTS[k] * links + i < 14
                  else saved[i][k] for k in range(len(out)))
            for i, out in enumerate(outs)]
