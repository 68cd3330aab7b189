"""ROTOR_FISS: the breathing crack of a rotor (longtail_nonlinear.md §7), EULER only.

The crack frame P turns with the rotor: angles (α, β) of the rotor axis (from the cells
next to the two lips, ``commands/links.py``) and γ = θ(t) = ANGL_INIT·π/180 + VITE_ROTA·t.
With r_D, r_G the rotations of the lips (NOEUD_D, NOEUD_G) and ρ = P (r_G − r_D), the
opening direction φ = atan2(ρ_y, ρ_z) in [0, 2π) picks the bending stiffness K(φ) =
K_PHI(φ) and its derivative K'(φ) = DK_DPHI(φ) (functions of ABSC); the moment

    μ_loc = (0, K ρ_y + ½ K' ρ_z, K ρ_z − ½ K' ρ_y),  μ = Pᵀ μ_loc

acts +μ on NOEUD_D and −μ on NOEUD_G. Nothing is archived for a crack. The two
functions sit in the relations' function pools (``relations.py``), in rows of kind
``layout.REL_ROTOR`` that the relation loop skips.
"""

from __future__ import annotations

import math

from .. import layout as L
from .._jit import kernel
from .relations import relation_value


@kernel
def crack_frame(alpha, beta, gamma, frame):
    """P (rows = local axes) for the angles (α, β, γ), as ``obstacle_frame.local_frame``."""
    ca = math.cos(alpha)
    sa = math.sin(alpha)
    cb = math.cos(beta)
    sb = math.sin(beta)
    cg = math.cos(gamma)
    sg = math.sin(gamma)
    frame[0, 0] = cb * ca
    frame[0, 1] = cb * sa
    frame[0, 2] = -sb
    frame[1, 0] = sg * sb * ca - cg * sa
    frame[1, 1] = cg * ca + sg * sb * sa
    frame[1, 2] = sg * cb
    frame[2, 0] = sg * sa + cg * sb * ca
    frame[2, 1] = cg * sb * sa - ca * sg
    frame[2, 2] = cg * cb


@kernel
def rotor_forces(t, q, rotor_table, rotor_params, rotor_modes, rel_table, rel_x, rel_y,
                 program, constants, stack, frame, r):
    """Add every crack's moments at instant ``t`` and displacement ``q`` to ``r``;
    ``frame`` is a (3, 3) scratch array."""
    n = q.shape[0]
    for c in range(rotor_table.shape[0]):
        gamma = rotor_params[c, L.RP_ANGLE0] + rotor_params[c, L.RP_SPEED] * t
        crack_frame(rotor_params[c, L.RP_ALPHA], rotor_params[c, L.RP_BETA], gamma, frame)
        g0 = 0.0
        g1 = 0.0
        g2 = 0.0
        for j in range(n):
            g0 += (rotor_modes[c, 1, 0, j] - rotor_modes[c, 0, 0, j]) * q[j]
            g1 += (rotor_modes[c, 1, 1, j] - rotor_modes[c, 0, 1, j]) * q[j]
            g2 += (rotor_modes[c, 1, 2, j] - rotor_modes[c, 0, 2, j]) * q[j]
        rho_y = frame[1, 0] * g0 + frame[1, 1] * g1 + frame[1, 2] * g2
        rho_z = frame[2, 0] * g0 + frame[2, 1] * g1 + frame[2, 2] * g2
        phi = math.atan2(rho_y, rho_z)
        if phi < 0.0:
            phi = phi + 2.0 * math.pi
        k = relation_value(rotor_table[c, 0], phi, rel_table, rel_x, rel_y, program,
                           constants, stack)
        dk = relation_value(rotor_table[c, 1], phi, rel_table, rel_x, rel_y, program,
                            constants, stack)
        my = k * rho_y + 0.5 * dk * rho_z
        mz = k * rho_z - 0.5 * dk * rho_y
        m0 = frame[1, 0] * my + frame[2, 0] * mz
        m1 = frame[1, 1] * my + frame[2, 1] * mz
        m2 = frame[1, 2] * my + frame[2, 2] * mz
        for j in range(n):
            r[j] += ((rotor_modes[c, 0, 0, j] - rotor_modes[c, 1, 0, j]) * m0
                     + (rotor_modes[c, 0, 1, j] - rotor_modes[c, 1, 1, j]) * m1
                     + (rotor_modes[c, 0, 2, j] - rotor_modes[c, 1, 2, j]) * m2)
