"""The FLAMBAGE rows of POST_DYNA_MODA_T OPTION='IMPACT' (postpro.md §7.4,
longtail_nonlinear.md §3.6).

For a link whose crush DEFPLA at archived instant number n_p (counted from the first
archived instant — the reference's quirk; n_p is the IMPACT window's sample count, from
the mean archived step) is > 0: a row CALCUL='FLAMBAGE', FLAMBAGE='OUI', ECRAS_RESI =
that crush, INST_FLAMB = the first archived instant with a crush > 0. A link between two
distinct nodes gets the crush halved, on two rows (NOEUD_1, then NOEUD_2).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def window_count(instants: np.ndarray, start: float, stop: float) -> int:
    """n_p of the IMPACT window: Δt = (t_N − t_1)/(N − 1), i_0 = int((start − t_1)/Δt) + 1,
    i_1 = min(int((stop − t_1)/Δt) + 1, N)."""
    n = instants.shape[0]
    dt = (float(instants[-1]) - float(instants[0])) / (n - 1)
    i0 = int((start - float(instants[0])) / dt) + 1
    i1 = min(int((stop - float(instants[0])) / dt) + 1, n)
    return i1 - i0 + 1


def flambage_rows(instants: np.ndarray, crush: np.ndarray, choc: Any, index: int,
                  start: float, stop: float) -> list[dict[str, Any]]:
    """The FLAMBAGE rows of link ``index`` (``choc``: its ChocDescription; ``crush``: its
    archived DEFPLA per record), none when it did not buckle."""
    n_p = window_count(instants, start, stop)
    if n_p < 1 or n_p > crush.shape[0] or not crush[n_p - 1] > 0.0:
        return []
    first = float(instants[int(np.argmax(crush > 0.0))])
    value = float(crush[n_p - 1])
    row = {"INTITULE": choc.label, "CALCUL": "FLAMBAGE", "CHOC": index + 1,
           "FLAMBAGE": "OUI", "INST_FLAMB": first}
    if choc.node_2 and choc.node_2 != choc.node_1:
        return [dict(row, NOEUD=choc.node_1, ECRAS_RESI=value / 2.0),
                dict(row, NOEUD=choc.node_2, ECRAS_RESI=value / 2.0)]
    return [dict(row, NOEUD=choc.node_1, ECRAS_RESI=value)]
