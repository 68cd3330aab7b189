"""Choc forces: obstacle distance and normal, fluid film, boundary layer, dry contact,
Coulomb friction (fluid_film.md §2–§5). Kernel code: arrays and scalars only.

Every function is written once and runs either compiled (numba) or as plain Python
(see ``_jit.py``). Conventions, in the obstacle's local frame (rows of P):

- positions are ``P (X0 + u − ORIG_OBST)``; for the ``BI_*`` obstacles the relative
  position, velocity and acceleration are node 1 minus node 2;
- the normal (cosθ, sinθ) lies in the local (y, z) plane; ``d < 0`` is penetration and
  ``vn = v_y cosθ + v_z sinθ`` equals ḋ;
- the force on node 1 is ``F_n (0, cosθ, sinθ)`` plus friction; node 2 gets the opposite.

Friction (``COULOMB`` μ ≠ 0, acting only while ``d ≤ 0``). The tangential directions
are t1 = (0, −sinθ, cosθ) — the direction of the (y, z) plane orthogonal to the
normal — and t2 = local x, the obstacle axis. With vt = (v·t1, v·t2):

- sliding: ``F_t = −μ F_n vt/‖vt‖``; the contact keeps sliding while
  ‖vt‖ > ``SLIDE_VELOCITY_MIN`` and vt does not reverse (vt · vt_prev ≥ 0);
- otherwise the contact tries to stick: a tangential spring and dashpot act on the
  tangential displacement since the anchor (the relative position where sliding was
  last evaluated), preloaded by the last sliding force F_a, as the reference does
  (longtail_nonlinear.md §6.2): ``F_t = F_a − RIGI_TAN Δx_t − AMOR_TAN vt``; it
  sticks as long as ‖F_t‖ ≤ μ F_n, and slides again (anchor and F_a reset to the
  position and the sliding force) as soon as it exceeds;
- out of contact the friction state is reset (not sticking, anchor = current
  relative position, no previous velocity, no preload).

The reference also resets the stick memory at every evaluation for fluid chocs and
keeps the previous tangential velocity out of contact; we do not (fluid and dry chocs
share one friction law; no deck of the 2013 suite depends on either, issue 19).

State discipline: an evaluation reads the committed choc state (``state``) and writes
the trial state (``trial``); the caller commits the trial once the time step is
accepted. Repeated fixed-point evaluations of one step therefore see the same state.
"""

from __future__ import annotations

import math

from . import layout as L
from ._jit import kernel
from .links.anti_sism import anti_sism_force
from .links.flambage import flambage_force


@kernel
def node_motion(i, node, c, q, v, a, with_acceleration, modes):
    """Global component ``c`` of the displacement, velocity and acceleration (zero unless
    ``with_acceleration``) of node ``node`` (0 or 1) of choc ``i``: Σ_j Φ_j q_j, Σ_j Φ_j q̇_j,
    Σ_j Φ_j q̈_j.

    One body for both nodes of a choc: the same sums, in the same order, for each.
    """
    u = 0.0
    w = 0.0
    b = 0.0
    for j in range(q.shape[0]):
        f = modes[i, node, c, j]
        u += f * q[j]
        w += f * v[j]
        if with_acceleration:
            b += f * a[j]
    return u, w, b


@kernel
def local_kinematics(i, q, v, a, with_acceleration, flags, modes, geometry, kin):
    """Local kinematics of choc ``i`` into ``kin`` (5, 3).

    Rows: node 1 position, node 2 position, relative position (node 1 − node 2, or
    node 1 alone), relative velocity, relative acceleration (zero unless
    ``with_acceleration``). ``modes[i, node, c, j]`` is Φ of mode j, global component c.
    """
    two_nodes = flags[i, L.F_TWO_NODES] == 1
    node2_moves = flags[i, L.F_NODE2_MOVES] == 1
    for row in range(5):
        for k in range(3):
            kin[row, k] = 0.0
    for c in range(3):  # global physical quantities, component c, stored in kin temporarily
        u1, w1, b1 = node_motion(i, 0, c, q, v, a, with_acceleration, modes)
        u2 = 0.0
        w2 = 0.0
        b2 = 0.0
        if node2_moves:
            u2, w2, b2 = node_motion(i, 1, c, q, v, a, with_acceleration, modes)
        # + the support motion at the nodes (zero without MULT_APPUI): absolute motion
        u1 += geometry[i, L.G_DRIVE, c]
        w1 += geometry[i, L.G_DRIVE + 1, c]
        b1 += geometry[i, L.G_DRIVE + 2, c]
        u2 += geometry[i, L.G_DRIVE + 3, c]
        w2 += geometry[i, L.G_DRIVE + 4, c]
        b2 += geometry[i, L.G_DRIVE + 5, c]
        kin[0, c] = (geometry[i, L.G_X1, c] + u1) - geometry[i, L.G_ORIGIN, c]
        if two_nodes:
            kin[1, c] = (geometry[i, L.G_X2, c] + u2) - geometry[i, L.G_ORIGIN, c]
        kin[3, c] = w1 - w2
        kin[4, c] = b1 - b2
    # rotate into the local frame: x_local = P x_global
    g0 = kin[0, 0]
    g1 = kin[0, 1]
    g2 = kin[0, 2]
    h0 = kin[1, 0]
    h1 = kin[1, 1]
    h2 = kin[1, 2]
    w0 = kin[3, 0]
    w1 = kin[3, 1]
    w2 = kin[3, 2]
    b0 = kin[4, 0]
    b1 = kin[4, 1]
    b2 = kin[4, 2]
    for k in range(3):
        p0 = geometry[i, L.G_FRAME + k, 0]
        p1 = geometry[i, L.G_FRAME + k, 1]
        p2 = geometry[i, L.G_FRAME + k, 2]
        x1 = p0 * g0 + p1 * g1 + p2 * g2
        x2 = p0 * h0 + p1 * h1 + p2 * h2 if two_nodes else 0.0
        kin[0, k] = x1
        kin[1, k] = x2
        kin[2, k] = x1 - x2 if two_nodes else x1
        kin[3, k] = p0 * w0 + p1 * w1 + p2 * w2
        kin[4, k] = p0 * b0 + p1 * b1 + p2 * b2


@kernel
def obstacle_distance(kind, y1, z1, y2, z2, jeu, dist1, dist2, sign_y, sign_z):
    """Normal distance ``d`` (< 0: penetration) and normal (cosθ, sinθ), §3."""
    if kind == L.PLAN_Y:
        return jeu - abs(y1), (1.0 if y1 < 0.0 else -1.0), 0.0
    if kind == L.PLAN_Z:
        return jeu - abs(z1), 0.0, (1.0 if z1 < 0.0 else -1.0)
    if kind == L.CERCLE:
        r = math.sqrt(y1 * y1 + z1 * z1)
        if r == 0.0:
            return jeu, -1.0, 0.0
        return jeu - r, -y1 / r, -z1 / r
    if kind == L.BI_PLAN_Y:
        return (y2 - y1) * sign_y - dist1 - dist2, -sign_y, 0.0
    if kind == L.BI_PLAN_Z:
        return (z2 - z1) * sign_z - dist1 - dist2, 0.0, -sign_z
    # BI_CERCLE: two circles (cylinders) touching from outside
    dy = y1 - y2
    dz = z1 - z2
    r = math.sqrt(dy * dy + dz * dz)
    if r == 0.0:
        return -dist1 - dist2, 1.0, 0.0
    return r - dist1 - dist2, dy / r, dz / r


@kernel
def layer_weight(d, layer):
    """Weight p of the fluid force against dry contact in the boundary layer (§4)."""
    if d >= layer:
        return 1.0
    if d <= 0.5 * layer:
        return 0.0
    return (d - 0.5 * layer) / (0.5 * layer)


@kernel
def fluid_force(d, vn, an, alpha, beta, chi, delta):
    """Fluid-film normal force A·an/d + B·(vn/d)² + C·vn/d³ + D·vn·|vn|/d² (d > 0)."""
    ratio = vn / d
    return (alpha * an / d + beta * (ratio * ratio) + chi * vn / (d * d * d)
            + delta * vn * abs(vn) / d / d)


@kernel
def contact_force(gap, vn, kn, cn):
    """Dry normal contact: max(0, −K·gap − C·vn) (a compressive force only)."""
    force = -kn * gap - cn * vn
    return force if force > 0.0 else 0.0


@kernel
def reset_friction(trial_row, rel):
    """Out of contact: forget sticking, anchor at the current relative position."""
    trial_row[L.S_STICK] = 0.0
    for k in range(3):
        trial_row[L.S_ANCHOR + k] = rel[k]
    trial_row[L.S_VT_PREV] = 0.0
    trial_row[L.S_VT_PREV + 1] = 0.0
    trial_row[L.S_PRELOAD] = 0.0
    trial_row[L.S_PRELOAD + 1] = 0.0


@kernel
def friction_force(fn, mu, mu_stat, kt, ct, rel, vel, cos_t, sin_t, state_row, trial_row):
    """Coulomb friction with stick/slip; returns (F_t1, F_t2) along (t1, t2): ``mu``
    is the sliding (dynamic) coefficient, ``mu_stat`` the stick threshold's (static;
    both the same for FROTTEMENT='COULOMB', longtail_nonlinear.md §6)."""
    vt1 = -sin_t * vel[1] + cos_t * vel[2]
    vt2 = vel[0]
    speed = math.sqrt(vt1 * vt1 + vt2 * vt2)
    reversal = vt1 * state_row[L.S_VT_PREV] + vt2 * state_row[L.S_VT_PREV + 1] < 0.0
    limit = mu * fn
    sticking = state_row[L.S_STICK] == 1.0
    sliding = (not sticking) and speed > L.SLIDE_VELOCITY_MIN and not reversal
    ft1 = 0.0
    ft2 = 0.0
    if not sliding:
        dx = rel[0] - state_row[L.S_ANCHOR]
        dy = rel[1] - state_row[L.S_ANCHOR + 1]
        dz = rel[2] - state_row[L.S_ANCHOR + 2]
        dt1 = -sin_t * dy + cos_t * dz
        dt2 = dx
        ft1 = state_row[L.S_PRELOAD] - kt * dt1 - ct * vt1
        ft2 = state_row[L.S_PRELOAD + 1] - kt * dt2 - ct * vt2
        if math.sqrt(ft1 * ft1 + ft2 * ft2) <= mu_stat * fn:
            trial_row[L.S_STICK] = 1.0
            for k in range(3):
                trial_row[L.S_ANCHOR + k] = state_row[L.S_ANCHOR + k]
            trial_row[L.S_PRELOAD] = state_row[L.S_PRELOAD]
            trial_row[L.S_PRELOAD + 1] = state_row[L.S_PRELOAD + 1]
        else:
            sliding = True
    if sliding:
        if speed > 0.0:
            ft1 = -limit * vt1 / speed
            ft2 = -limit * vt2 / speed
        else:
            ft1 = 0.0
            ft2 = 0.0
        trial_row[L.S_STICK] = 0.0
        for k in range(3):
            trial_row[L.S_ANCHOR + k] = rel[k]
        trial_row[L.S_PRELOAD] = ft1
        trial_row[L.S_PRELOAD + 1] = ft2
    trial_row[L.S_VT_PREV] = vt1
    trial_row[L.S_VT_PREV + 1] = vt2
    return ft1, ft2


@kernel
def add_generalized_force(i, fx, fy, fz, flags, modes, geometry, r):
    """Local force on node 1 (and its opposite on node 2, when it moves) into the
    generalized force."""
    n = r.shape[0]
    gx = geometry[i, 0, 0] * fx + geometry[i, 1, 0] * fy + geometry[i, 2, 0] * fz
    gy = geometry[i, 0, 1] * fx + geometry[i, 1, 1] * fy + geometry[i, 2, 1] * fz
    gz = geometry[i, 0, 2] * fx + geometry[i, 1, 2] * fy + geometry[i, 2, 2] * fz
    for j in range(n):
        r[j] += modes[i, 0, 0, j] * gx + modes[i, 0, 1, j] * gy + modes[i, 0, 2, j] * gz
    if flags[i, L.F_NODE2_MOVES] == 1:
        for j in range(n):
            r[j] += (modes[i, 1, 0, j] * (-gx) + modes[i, 1, 1, j] * (-gy)
                     + modes[i, 1, 2, j] * (-gz))


@kernel
def choc_contribution(i, q, v, a, flags, params, modes, geometry, added_mass_shape,
                      state, trial, r, mass, kin, out):
    """Evaluate choc ``i``: add its generalized force to ``r`` and, for a fluid choc,
    its added mass to ``mass`` and to ``r`` (fluid_film.md §4–§5, in that order).

    Writes the trial state row ``trial[i]`` and the archive row ``out[i]``.
    """
    fluid = flags[i, L.F_FLUID] == 1
    local_kinematics(i, q, v, a, fluid, flags, modes, geometry, kin)
    d, cos_t, sin_t = obstacle_distance(
        flags[i, L.F_TYPE], kin[0, 1], kin[0, 2], kin[1, 1], kin[1, 2],
        params[i, L.P_JEU], params[i, L.P_DIST1], params[i, L.P_DIST2],
        params[i, L.P_SIGN_Y], params[i, L.P_SIGN_Z])
    vn = kin[3, 1] * cos_t + kin[3, 2] * sin_t
    kn = params[i, L.P_KN]
    for s in range(L.N_STATE):
        trial[i, s] = state[i, s]
    out[i, L.O_CRUSH] = 0.0
    if flags[i, L.F_LAW] != L.LAW_CHOC:
        link_contribution(i, d, vn, cos_t, sin_t, flags, params, modes, geometry, state,
                          trial, r, kin, out)
        return
    f_fluid = 0.0
    f_contact = 0.0
    in_contact = False
    if fluid:
        an = kin[4, 1] * cos_t + kin[4, 2] * sin_t
        in_layer = state[i, L.S_IN_LAYER] == 1.0
        layer = state[i, L.S_LAYER]
        if d > 0.0:
            alpha = params[i, L.P_ALPHA]
            f_fluid = fluid_force(d, vn, an, alpha, params[i, L.P_BETA], params[i, L.P_CHI],
                                  params[i, L.P_DELTA])
            if in_layer:
                if d >= layer:
                    in_layer = False
                    layer = 0.0
            else:
                layer = f_fluid / kn if kn != 0.0 else 0.0
                if d <= layer:
                    in_layer = True
            p = layer_weight(d, layer)
            f_fluid = f_fluid * p
            add_generalized_force(i, 0.0, f_fluid * cos_t, f_fluid * sin_t, flags, modes,
                                  geometry, r)
            coef = alpha * p
            for j in range(r.shape[0]):
                shape = added_mass_shape[i, j]
                mass[j] = mass[j] - shape * coef / d
                r[j] = r[j] - shape * coef * a[j] / d
        trial[i, L.S_IN_LAYER] = 1.0 if in_layer else 0.0
        trial[i, L.S_LAYER] = layer if in_layer else 0.0
        if d <= layer:
            in_contact = True
            f_contact = contact_force(d - layer, vn, kn, params[i, L.P_CN])
            f_contact = f_contact * (1.0 - layer_weight(d, layer))
    elif d <= 0.0:
        in_contact = True
        f_contact = contact_force(d, vn, kn, params[i, L.P_CN])
    fy = f_contact * cos_t
    fz = f_contact * sin_t
    fx = 0.0
    ft1 = 0.0
    ft2 = 0.0
    if in_contact and d <= 0.0 and flags[i, L.F_FRICTION] == 1:
        ft1, ft2 = friction_force(f_contact, params[i, L.P_MU], params[i, L.P_MU_STAT],
                                  params[i, L.P_KT],
                                  params[i, L.P_CT], kin[2], kin[3], cos_t, sin_t,
                                  state[i], trial[i])
        fx = ft2
        fy = fy - ft1 * sin_t
        fz = fz + ft1 * cos_t
    else:
        reset_friction(trial[i], kin[2])
    if in_contact:
        add_generalized_force(i, fx, fy, fz, flags, modes, geometry, r)
    out[i, L.O_FORCE_NORMAL] = f_fluid + f_contact
    out[i, L.O_DISTANCE] = d
    out[i, L.O_VELOCITY_NORMAL] = vn
    out[i, L.O_FORCE_LOCAL] = fx
    out[i, L.O_FORCE_LOCAL + 1] = f_fluid * cos_t + fy
    out[i, L.O_FORCE_LOCAL + 2] = f_fluid * sin_t + fz
    out[i, L.O_FORCE_TANG] = ft1
    out[i, L.O_FORCE_TANG + 1] = ft2
    out[i, L.O_VELOCITY_TANG] = -sin_t * kin[3, 1] + cos_t * kin[3, 2]
    out[i, L.O_VELOCITY_TANG + 1] = kin[3, 0]
    for k in range(3):
        out[i, L.O_POSITION_1 + k] = kin[0, k]
        out[i, L.O_POSITION_2 + k] = kin[1, k]
    out[i, L.O_STICK] = trial[i, L.S_STICK]
    out[i, L.O_CONTACT] = 1.0 if in_contact else 0.0


@kernel(inline=False)
def link_contribution(i, d, vn, cos_t, sin_t, flags, params, modes, geometry, state, trial,
                      r, kin, out):
    """Link ``i`` under the FLAMBAGE or ANTI_SISM law (links/): its normal force into
    ``r``, its archive row into ``out[i]``. The crush of FLAMBAGE is written to the state
    the scheme passes as well as to the trial state: it is never rolled back (§2.4).
    Not inlined: a scheme's compilation took twice as long with it, for a call that
    costs some 10 % of a step with links (``bench/links_bench.py``: ≤ 1.3× C)."""
    fn = 0.0
    in_contact = True
    if flags[i, L.F_LAW] == L.LAW_FLAMBAGE:
        crush = state[i, L.S_CRUSH]
        if d > 0.0:
            in_contact = False
            vn = 0.0
        else:
            fn, crush = flambage_force(-d, vn, params[i, L.P_KN], params[i, L.P_FNOR_CRIT],
                                       params[i, L.P_FNOR_POST], params[i, L.P_KN_POST], crush)
        state[i, L.S_CRUSH] = crush
        trial[i, L.S_CRUSH] = crush
        out[i, L.O_CRUSH] = crush
    else:
        fn = anti_sism_force(d, vn, params[i, L.P_K1], params[i, L.P_K2], params[i, L.P_FY],
                             params[i, L.P_C], params[i, L.P_EXPONENT], params[i, L.P_XMAX])
    reset_friction(trial[i], kin[2])  # anchor := current position, no friction memory
    fy = fn * cos_t
    fz = fn * sin_t
    if in_contact:
        add_generalized_force(i, 0.0, fy, fz, flags, modes, geometry, r)
    out[i, L.O_FORCE_NORMAL] = fn
    out[i, L.O_DISTANCE] = d
    out[i, L.O_VELOCITY_NORMAL] = vn
    out[i, L.O_FORCE_LOCAL] = 0.0
    out[i, L.O_FORCE_LOCAL + 1] = fy
    out[i, L.O_FORCE_LOCAL + 2] = fz
    for k in range(2):
        out[i, L.O_FORCE_TANG + k] = 0.0
        out[i, L.O_VELOCITY_TANG + k] = 0.0
    for k in range(3):
        out[i, L.O_POSITION_1 + k] = kin[0, k]
        out[i, L.O_POSITION_2 + k] = kin[1, k]
    out[i, L.O_STICK] = trial[i, L.S_STICK]
    out[i, L.O_CONTACT] = 1.0 if in_contact else 0.0


@kernel
def reset_choc_states(q, v, flags, params, modes, geometry, state, kin):
    """Initial choc state: outside the boundary layer, not sticking, anchors at the
    initial relative positions; the FLAMBAGE crush of the initial state (ETAT_INIT)."""
    for i in range(state.shape[0]):
        local_kinematics(i, q, v, v, False, flags, modes, geometry, kin)
        for s in range(L.N_STATE):
            state[i, s] = 0.0
        for k in range(3):
            state[i, L.S_ANCHOR + k] = kin[2, k]
        state[i, L.S_CRUSH] = params[i, L.P_CRUSH_INIT]
