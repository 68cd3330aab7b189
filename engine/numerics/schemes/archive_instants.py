"""The 2015 driver's walk through the archive instants, shared by its schemes.

DEVOGE, ADAPT_ORDRE2/1 and RUNGE_KUTTA of the 2015 driver (dialect_modern.md §2.4) cut
a step that would pass the next requested instant so that it lands on it, archive
there, then take the remainder of the cut step before going back to the scheme's own
step; between instants they archive every PAS_ARCH-th step not counting the remainders.
One source for the three schemes: ``progress[P_QUIET]`` is the next instant to land on,
``progress[P_SLOTS]`` the cut state (0 free, 1 cut to land, 2 the remainder),
``progress[P_FORCED]`` the remainders taken so far.
"""

from __future__ import annotations

from .._jit import kernel
from ..evaluation import store_record
from . import codes as S

EPS = 2.220446049250313e-16  # DBL_EPSILON, the reference's r8prem


@kernel
def first_record(archive, rows, t0, h0, q, v, a, choc_out, instants, progress):
    """Archive the initial state at ``t0`` and mark the run started; the next instant to
    land on is the first one after ``t0``. Returns the archive's new row count."""
    progress[S.P_QUIET] = 0
    while progress[S.P_QUIET] < instants.shape[0] and abs(
            instants[progress[S.P_QUIET]] - t0) <= EPS:
        progress[S.P_QUIET] += 1
    progress[S.P_STARTED] = 1
    store_record(archive, rows, t0, 0, h0, q, v, a, choc_out)
    return rows + 1


@kernel
def step_tolerance(progress):
    """The rounding the driver allows on the instants at the next step: ten ulps of 1
    per step taken (the reference's)."""
    return (progress[S.P_STEPS] + 1) * 10.0 * EPS


@kernel
def reached_end(t_fin, time, progress):
    """Whether ``time`` has reached ``t_fin`` within ``step_tolerance``; the run is then
    marked done."""
    if not t_fin - time > step_tolerance(progress):
        progress[S.P_DONE] = 1
        return True
    return False


@kernel
def cut_to_instant(time, h, instants, progress, tol):
    """(the step to take, the cut state): ``h`` cut to land on the next instant when it
    would pass it, the state 1 also when it lands there by itself."""
    h_cut = h
    k = progress[S.P_QUIET]
    forced = progress[S.P_SLOTS]
    if k < instants.shape[0]:
        if time + h - instants[k] > tol:
            h_cut = instants[k] - time
            forced = 1
        elif abs(time + h - instants[k]) < tol:
            forced = 1
    return h_cut, forced


@kernel
def archive_step(archive, rows, time, i, h_step, h, h_cut, forced, tol, h0, fixed_step,
                 every, instants, q, v, a, choc_out, progress, clock):
    """After accepted step ``i`` (its size ``h_step``, cut from ``h`` to ``h_cut``):
    archive it if it landed on its instant or is a PAS_ARCH-th step, schedule the
    remainder of a cut step, and return the archive's new row count. ``fixed_step``:
    the scheme goes back to ``h0`` after a cut (the non-adaptive runs)."""
    k = progress[S.P_QUIET]
    if forced == 2:
        forced = 0
        if fixed_step:
            clock[S.T_DT2] = h0
    if forced == 1:
        if abs(time - instants[k]) <= tol:
            store_record(archive, rows, time, i, h_step, q, v, a, choc_out)
            rows += 1
            progress[S.P_QUIET] = k + 1
            forced = 0
            if abs(h - h_cut) > tol:
                progress[S.P_FORCED] += 1
                clock[S.T_DT2] = h - h_cut
                forced = 2
            elif fixed_step:
                clock[S.T_DT2] = h0
    elif (i - progress[S.P_FORCED]) % every == 0:
        store_record(archive, rows, time, i, h_step, q, v, a, choc_out)
        rows += 1
    progress[S.P_SLOTS] = forced
    clock[S.T_NOW] = time
    return rows
