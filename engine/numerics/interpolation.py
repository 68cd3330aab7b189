"""Linear interpolation in a tabulated function, inside the time loop (kernel code):
the excitations' FONC_MULT and the RELATION of RELA_EFFO_DEPL / RELA_EFFO_VITE."""

from __future__ import annotations

from . import layout as L
from ._jit import kernel


@kernel
def interpolate(x, y, left, right, t):
    """Linear interpolation in a tabulated function; returns (value, defined).

    With EXCLU, an instant beyond an end by no more than rounding (1e-10 of the table's
    span, e.g. t = 7000 × 1e-4 = 0.7000000000000001 for a table ending at 0.7) takes the
    end value: refusing it would fail a run on its last step for no reason.
    """
    m = x.shape[0]
    last = m - 1
    slack = 1.0e-10 * max(abs(x[last] - x[0]), abs(x[last]), abs(x[0]))
    if t < x[0]:
        if left == L.PROL_EXCLU:
            if x[0] - t <= slack:
                return y[0], True
            return 0.0, False
        if left == L.PROL_CONSTANT or m == 1:
            return y[0], True
        return y[0] + (t - x[0]) * (y[1] - y[0]) / (x[1] - x[0]), True
    if t > x[last]:
        if right == L.PROL_EXCLU:
            if t - x[last] <= slack:
                return y[last], True
            return 0.0, False
        if right == L.PROL_CONSTANT or m == 1:
            return y[last], True
        return y[last] + (t - x[last]) * (y[last] - y[last - 1]) / (x[last] - x[last - 1]), True
    if m == 1:
        return y[0], True
    lo = 0
    hi = last
    while hi - lo > 1:  # largest lo with x[lo] <= t
        mid = (lo + hi) // 2
        if x[mid] <= t:
            lo = mid
        else:
            hi = mid
    return y[lo] + (t - x[lo]) * (y[lo + 1] - y[lo]) / (x[lo + 1] - x[lo]), True
