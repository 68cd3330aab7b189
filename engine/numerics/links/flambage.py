"""FLAMBAGE: a contact spring that buckles and keeps its crush (longtail_nonlinear.md §3).

Loading follows F = k·p (p = −d, the penetration) up to the critical force F_c; the
support then buckles: the force drops to the plateau F_p and the support is crushed
plastically. Unloading and reloading follow a softer elastic branch of stiffness k_p
starting from the cumulative crush δ (DEFPLA), without tension; pressed beyond the
plateau, the crush grows again. δ never decreases; δ > 0 means "buckled".

The first buckling sets δ = F_c/k − F_p/k_p, replaced by 1e-20 when ≤ 0 (then the next
evaluation in the plateau gives δ = p − F_p/k_p at once). The branch test uses the
normal velocity v_n of the evaluation (> 0: the gap opens, an unloading).
"""

from __future__ import annotations

from .._jit import kernel

FIRST_CRUSH_FLOOR = 1.0e-20  # δ written at the first buckling when F_c/k − F_p/k_p ≤ 0


@kernel
def flambage_force(p, vn, k, f_crit, f_post, k_post, crush):
    """(F_n ≥ 0, new crush) for the penetration ``p`` ≥ 0 and normal velocity ``vn``,
    from the crush ``crush`` of the save array the scheme passes."""
    if crush <= 0.0:  # never buckled
        if p < 0.0:
            return 0.0, crush
        if p < f_crit / k:
            return k * p, crush
        crush = f_crit / k - f_post / k_post
        if crush <= 0.0:
            crush = FIRST_CRUSH_FLOOR
        return f_crit, crush
    if p < crush:
        return 0.0, crush
    if vn > 0.0 or p <= f_post / k_post + crush:
        force = k_post * (p - crush)
        return (force if force > 0.0 else 0.0), crush
    return f_post, p - f_post / k_post
