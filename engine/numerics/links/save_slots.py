"""The reference's 14-value save array of a link, mapped onto Ressort's archive columns,
and ADAPT's partial copy of it (longtail_nonlinear.md §2.1, §2.4).

The reference stores the save arrays of all links slot by slot — (slot 1 of link 1,
slot 1 of link 2, …, slot 2 of link 1, …) — and on each accepted ADAPT step copies only
the first 14 reals of the trial arrays into the accepted ones. With one link that is the
whole array; with L ≥ 2 links slot s of link l (0-based) is copied only when
s·L + l < 14, so the accepted state keeps stale tangential velocities, node-2 positions,
stick flags and crushes. The records ADAPT archives from its accepted state (the old end
of a step, and the final filling of the slots) carry those stale values: reproduced.
"""

from __future__ import annotations

from .. import layout as L
from .._jit import kernel

SAVE_SIZE = 14  # reals of one link's save array, and of ADAPT's copy


@kernel
def save_slot(column):
    """0-based slot of the reference's save array holding archive column ``column``
    (layout.O_*), or −1 for the columns Ressort derives itself (always copied)."""
    if column == L.O_FORCE_NORMAL:
        return 0
    if column == L.O_FORCE_TANG or column == L.O_FORCE_TANG + 1:
        return 1 + column - L.O_FORCE_TANG
    if L.O_POSITION_1 <= column < L.O_POSITION_1 + 3:
        return 3 + column - L.O_POSITION_1
    if column == L.O_VELOCITY_NORMAL:
        return 6
    if column == L.O_VELOCITY_TANG or column == L.O_VELOCITY_TANG + 1:
        return 7 + column - L.O_VELOCITY_TANG
    if L.O_POSITION_2 <= column < L.O_POSITION_2 + 3:
        return 9 + column - L.O_POSITION_2
    if column == L.O_STICK:
        return 12
    if column == L.O_CRUSH:
        return 13
    return -1


@kernel
def copy_saved_slots(choc_out, choc_saved):
    """ADAPT's acceptance: the trial columns ``choc_out`` into the accepted ``choc_saved``,
    for the slots the reference's 14-real copy reaches."""
    links = choc_out.shape[0]
    for i in range(links):
        for k in range(choc_out.shape[1]):
            slot = save_slot(k)
            if slot < 0 or slot * links + i < SAVE_SIZE:
                choc_saved[i, k] = choc_out[i, k]
