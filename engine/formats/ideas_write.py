"""I-DEAS universal file output (IMPR_RESU FORMAT='IDEAS'): nodal fields as dataset 55.

Dataset 55 ("data at nodes") holds one field at one instant, frequency or mode:

    record 1-5   five identification lines (80 characters)
    record 6     model type, analysis type, data characteristic, specific data type,
                 data type, values per node (6I10)
    record 7     integer parameters: their count, the count of real parameters, then the
                 integers (8I10)
    record 8     the real parameters (6E13.5)
    record 9-10  per node: its label (I10), then its values (6E13.5; complex values as
                 real, imaginary pairs)

Analysis types: 1 static, 2 normal mode (reals: frequency, modal mass, viscous and
hysteretic damping ratios), 4 transient (real: the time), 5 frequency response (real:
the frequency). Data characteristic 2 is three translations, 3 three translations and
three rotations; specific data types 8 displacement, 11 velocity, 12 acceleration, 0
anything else. Node labels are the mesh's node numbers (from 1). Every dataset is framed
by ``    -1`` lines.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from ressort.base.records import record

DELIMITER = "    -1"
STATIC, NORMAL_MODE, TRANSIENT, FREQUENCY_RESPONSE = 1, 2, 4, 5
SPECIFIC = {"DEPL": 8, "VITE": 11, "ACCE": 12}
TRANSLATIONS = ("DX", "DY", "DZ")
ROTATIONS = ("DRX", "DRY", "DRZ")


@record
class NodalData:
    """One field at one step: ``values[k]`` the components of node ``nodes[k]`` (a label
    from 1), in the order of ``components``."""

    title: str
    field: str
    analysis: int
    step: int
    reals: tuple[float, ...]
    components: tuple[str, ...]
    nodes: np.ndarray
    values: np.ndarray  # (n_nodes, n_components), real or complex


def _e13(values: Iterable[float]) -> list[str]:
    """Lines of 6E13.5."""
    items = [f"{float(v):13.5E}" for v in values]
    return ["".join(items[i:i + 6]) for i in range(0, len(items), 6)] or [""]


def components_of(carried: Iterable[str]) -> tuple[str, ...]:
    """The six components when a rotation is carried, else the three translations."""
    carried = set(carried)
    return TRANSLATIONS + ROTATIONS if carried & set(ROTATIONS) else TRANSLATIONS


def dataset_55(data: NodalData) -> list[str]:
    """The lines of one dataset 55, framed by its delimiters."""
    complex_values = np.iscomplexobj(data.values)
    characteristic = 3 if len(data.components) == 6 else 2
    integers = (1, data.step)  # load case, then step / mode number
    reals = data.reals
    lines = [DELIMITER, "    55",
             f"{data.title[:80]}", f"{data.field[:80]}", "NONE", "NONE", "NONE",
             "".join(f"{v:10d}" for v in (1, data.analysis, characteristic,
                                           SPECIFIC.get(data.field, 0),
                                           5 if complex_values else 2,
                                           len(data.components))),
             "".join(f"{v:10d}" for v in (len(integers), len(reals), *integers))]
    lines += _e13(reals)
    for node, row in zip(np.asarray(data.nodes).tolist(), np.asarray(data.values), strict=True):
        lines.append(f"{int(node):10d}")
        if complex_values:
            flat: Sequence[float] = np.column_stack((row.real, row.imag)).ravel().tolist()
        else:
            flat = np.asarray(row, dtype=np.float64).tolist()
        lines += _e13(flat)
    lines.append(DELIMITER)
    return lines
