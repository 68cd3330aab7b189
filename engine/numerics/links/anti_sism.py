"""ANTI_SISM: the anti-seismic device between two nodes (longtail_nonlinear.md §4).

A smoothed bilinear spring — slope k1 near zero elongation, tending to k2 with an offset
about F_y — plus a nonlinear viscous term, acting in tension and compression (no contact
condition, no friction). The device is a BI_PLAN_Y link in its own frame (local y along
node 1 → node 2, §4.2), so d is the elongation and v_n = ḋ.

Quirk of the reference, kept: the viscous term is c·sign(v_n)·|v_n·d/x_max|^α — the
product of velocity and elongation, not v_n/x_max.
"""

from __future__ import annotations

import math

from .._jit import kernel


@kernel
def anti_sism_force(d, vn, k1, k2, f_yield, c, alpha, x_max):
    """The device's normal force F (along the link's normal) at elongation ``d`` and
    elongation rate ``vn``."""
    ratio = k1 * d / f_yield
    force = -k2 * d - (k1 - k2) * d / math.sqrt(1.0 + ratio * ratio)
    if vn != 0.0:
        sign = 1.0 if vn > 0.0 else -1.0
        force = force - c * sign * abs(vn * d / x_max) ** alpha
    return force
