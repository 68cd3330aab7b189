"""A transient continued into itself: ``R = DYNA_VIBRA(reuse=R, ETAT_INIT=_F(RESULTAT=R), ...)``
(longtail_nonlinear.md §2.5, the reference's resu74).

The old records up to and including the restart instant are kept; the new run's records
are appended without its first one (the duplicate of the restart state); order numbers
continue from the restart record's; the choc columns (FLAMBAGE's crush included) are
concatenated the same way. Ressort applies this when ETAT_INIT / RESULTAT is the very
concept the command assigns (what ``reuse=`` allows) and both runs have the same links.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import CHOC_COLUMNS, GeneralizedTransient

_COLUMNS = ("INST", "ORDRE", "PAS", "DEPL", "VITE", "ACCE")


def kept_records(previous: GeneralizedTransient | None, target: Any, t0: float,
                 links: int) -> dict[str, np.ndarray] | None:
    """The old records to keep ahead of the new run's, or None when the run does not
    continue its own result (or the links differ)."""
    if previous is None or previous is not target or len(previous.chocs) != links:
        return None
    instants = np.asarray(previous.instants, dtype=np.float64)
    last = int(np.argmin(np.abs(instants - t0)))
    rows = np.arange(last + 1)
    names = list(_COLUMNS) + ([f"choc/{name}" for name in CHOC_COLUMNS] if links else [])
    kept: dict[str, np.ndarray] = {}
    for name in names:
        try:
            kept[name] = np.asarray(previous.rows(name, rows))
        except (KeyError, ValueError):
            return None
    return kept
