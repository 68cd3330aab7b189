"""The archive writer shared by every scheme: one row = instant, order, step, state."""

from __future__ import annotations

from .._jit import kernel
from ..euler import store_row


@kernel
def store_record(row, t, order, dt, q, v, a, choc_out, out_t, out_order, out_dt, out_q,
                 out_v, out_a, out_choc):
    """EULER's row writer plus the step size of the record (variable for adaptive
    schemes, stored so that a results file says which step produced each instant)."""
    store_row(row, t, order, q, v, a, choc_out, out_t, out_order, out_q, out_v, out_a,
              out_choc)
    out_dt[row] = dt
