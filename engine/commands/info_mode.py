"""INFO_MODE: how many eigenfrequencies each interval of FREQ holds (longtail_commands.md
§12, T14).

For each interval [f_{k−1}, f_k] the count is |N(σ_k) − N(σ_{k−1})|, N(σ) the number of
negative pivots of LDLᵀ(K − σM) on the free dofs, σ = (2π f)² (sturm.py). Blocked dofs are
eliminated, so there are no Lagrange pivots to cancel; an eigenvalue exactly on a bound
counts in the interval above it. A bound whose factorisation is singular moves as the
reference moves it (a lower one down, an upper one up; near 0 to ∓(2π SEUIL_FREQ)²), and
the moved bounds are reported in BORNE_MIN_EFFECT / BORNE_MAX_EFFECT (Hz).

The table has the reference's columns in its order: FREQ_MIN, FREQ_MAX, CENTRE_R,
CENTRE_I, RAYON, CHAR_CRIT_MIN, CHAR_CRIT_MAX (empty for TYPE_MODE='DYNAMIQUE'),
BORNE_MIN_EFFECT, BORNE_MAX_EFFECT, NB_MODE; one row per interval.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse

from ressort.base.concepts import (
    AssembledMatrix,
    ComplexAssembledMatrix,
    GeneralizedMatrix,
    Table,
)
from ressort.commands import implements, sturm
from ressort.commands.context import RunContext
from ressort.commands.free_dofs import free_matrices
from ressort.commands.selection import as_floats

CMD = "INFO_MODE"
COLUMNS = ("FREQ_MIN", "FREQ_MAX", "CENTRE_R", "CENTRE_I", "RAYON", "CHAR_CRIT_MIN",
           "CHAR_CRIT_MAX", "BORNE_MIN_EFFECT", "BORNE_MAX_EFFECT", "NB_MODE")


@implements("INFO_MODE")
def info_mode(args: dict[str, Any], ctx: RunContext) -> Table:
    k, m = _matrices(args, ctx)
    frequencies = as_floats(args.get("FREQ"))
    if len(frequencies) < 2 or any(b <= a for a, b in zip(frequencies, frequencies[1:],
                                                           strict=False)):
        ctx.error("E-MODES-FREQ", "FREQ must hold at least two strictly increasing values",
                  path=f"{CMD} / FREQ", hint="give the bounds of the intervals to count")
    rules = sturm.ShiftRules.of((args.get("COMPTAGE") or [{}])[0],
                                (args.get("SOLVEUR") or [{}])[0])
    where = f"{CMD} / FREQ"
    rows = []
    for low, high in zip(frequencies, frequencies[1:], strict=False):
        sigma_low, below = sturm.corrected_bound(k, m, sturm.omega2_of(low), -1, rules, ctx,
                                                 where)
        sigma_high, above = sturm.corrected_bound(k, m, sturm.omega2_of(high), 1, rules,
                                                  ctx, where)
        if min(below.negative, above.negative) < 0:
            ctx.error("E-MODES-SHIFT", f"K − σM is singular at a bound of [{low:g}, {high:g}]"
                      " Hz and the model is too large to count its eigenvalues otherwise",
                      path=where, hint="move the bound slightly")
        rows.append({"FREQ_MIN": low, "FREQ_MAX": high,
                     "BORNE_MIN_EFFECT": _hertz(sigma_low, low),
                     "BORNE_MAX_EFFECT": _hertz(sigma_high, high),
                     "NB_MODE": abs(above.negative - below.negative)})
    types = {name: "R" for name in COLUMNS} | {"NB_MODE": "I"}
    count = sum(row["NB_MODE"] for row in rows)
    ctx.info(f"{CMD}: {count} mode(s) between {frequencies[0]:g} and {frequencies[-1]:g} Hz",
             code="I-MODES")
    return Table(columns=list(COLUMNS), types=types, rows=rows, title=CMD)


def _hertz(sigma: float, given: float) -> float:
    """The bound in Hz: the value given when it did not move (no round trip)."""
    return given if sigma == sturm.omega2_of(given) else sturm.frequency(sigma)


def _matrices(args: dict[str, Any], ctx: RunContext) -> tuple[Any, Any]:
    """K and M on the free dofs (assembled matrices) or whole (generalized ones)."""
    stiffness, mass = args.get("MATR_RIGI"), args.get("MATR_MASS")
    if isinstance(stiffness, ComplexAssembledMatrix) or isinstance(
            getattr(stiffness, "values", None), np.ndarray) and np.iscomplexobj(stiffness.values):
        ctx.error("E-NOT-SUPPORTED", "MATR_RIGI is complex: counting complex modes is not "
                  "supported", path=f"{CMD} / MATR_RIGI")
    if isinstance(stiffness, AssembledMatrix) and isinstance(mass, AssembledMatrix):
        if stiffness.numbering is not mass.numbering and \
                stiffness.numbering.dofs != mass.numbering.dofs:
            ctx.error("E-MODES-NUMBERING", "MATR_RIGI and MATR_MASS have different "
                      "numberings", path=CMD, hint="assemble both with the same NUME_DDL")
        k, m, _, _ = free_matrices(stiffness, mass, ctx, CMD)
        return k, m
    from ressort.base.substructures import SubstructuredMatrix

    if isinstance(stiffness, SubstructuredMatrix) and isinstance(mass, SubstructuredMatrix):
        from ressort.commands.substructuring.gene_modes import reduced_pencil

        k_r, m_r, _ = reduced_pencil(stiffness, mass)  # the liaisons eliminated
        return scipy.sparse.csr_matrix(k_r), scipy.sparse.csr_matrix(m_r)
    if isinstance(stiffness, GeneralizedMatrix) and isinstance(mass, GeneralizedMatrix):
        if stiffness.values.shape != mass.values.shape:
            ctx.error("E-MODES-NUMBERING", "MATR_RIGI and MATR_MASS have different sizes",
                      path=CMD)
        return (scipy.sparse.csr_matrix(np.asarray(stiffness.values, dtype=np.float64)),
                scipy.sparse.csr_matrix(np.asarray(mass.values, dtype=np.float64)))
    ctx.error("E-NOT-SUPPORTED", "INFO_MODE counts the modes of two real assembled "
              "matrices, or of two generalized ones", path=f"{CMD} / MATR_RIGI")
