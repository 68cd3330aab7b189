"""MODE_ITER_SIMULT(TYPE_RESU='GENERAL'): the generalized eigenproblem A x = λ B x of two
real assembled matrices on the free dofs (a mode_flamb; λ is the parameter CHAR_CRIT).

The 2013 catalog names the matrices MATR_A and MATR_B; the mode-iter-matrices dialect
rule renames them MATR_RIGI / MATR_MASS before the catalog sees them. CALC_CHAR_CRIT
selects: TOUT (all), PLUS_PETITE (NMAX_CHAR_CRIT smallest |λ|), CENTRE (nearest
CHAR_CRIT), BANDE (λ within the two CHAR_CRIT). Solved densely (QZ): the models that
use it are small. The sign is that of A x = λ B x — with A = K and B = M,
CHAR_CRIT = ω² (what sdld34a prints).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg

from ressort.base.concepts import AssembledMatrix, BucklingModes
from ressort.commands import eigen
from ressort.commands.context import RunContext
from ressort.commands.free_dofs import free_matrices

CMD = "MODE_ITER_SIMULT"


def general_modes(args: dict[str, Any], ctx: RunContext) -> BucklingModes:
    a: AssembledMatrix = args["MATR_RIGI"]
    b: AssembledMatrix = args["MATR_MASS"]
    if not isinstance(a, AssembledMatrix) or not isinstance(b, AssembledMatrix) or \
            np.iscomplexobj(a.sparse.data) or np.iscomplexobj(b.sparse.data):
        ctx.error("E-NOT-SUPPORTED", "TYPE_RESU='GENERAL' is supported on real assembled "
                  "matrices only", path=f"{CMD} / MATR_RIGI")
    a_free, b_free, free, transform = free_matrices(a, b, ctx, CMD)
    if free.size > eigen.DENSE_LIMIT:
        ctx.error("E-NOT-SUPPORTED", f"TYPE_RESU='GENERAL' on {free.size} free dofs (above "
                  f"{eigen.DENSE_LIMIT}) is not supported", path=f"{CMD} / TYPE_RESU")
    values, vectors = scipy.linalg.eig(a_free.toarray(), b_free.toarray())
    finite = np.isfinite(values)
    values, vectors = values[finite].real, vectors[:, finite].real
    order = np.argsort(values, kind="stable")
    values, vectors = values[order], vectors[:, order]
    settings = (args.get("CALC_CHAR_CRIT") or [{}])[0]
    option = str(settings.get("OPTION", "PLUS_PETITE"))
    count = int(settings.get("NMAX_CHAR_CRIT", 10))
    if option == "PLUS_PETITE":
        chosen = np.sort(np.argsort(np.abs(values), kind="stable")[:count])
    elif option == "CENTRE":
        centre = float(settings["CHAR_CRIT"])
        chosen = np.sort(np.argsort(np.abs(values - centre), kind="stable")[:count])
    elif option == "BANDE":
        low, high = sorted(float(x) for x in settings["CHAR_CRIT"])
        chosen = np.flatnonzero((values >= low) & (values <= high))
    else:
        chosen = np.arange(values.size)
    if chosen.size == 0:
        ctx.error("E-MODES-EMPTY", "no eigenvalue of A x = λ B x is in the requested range",
                  path=f"{CMD} / CALC_CHAR_CRIT")
    if transform is not None:
        vectors = transform @ vectors
    shapes = np.zeros((a.sparse.shape[0], chosen.size))
    shapes[free] = vectors[:, chosen]
    largest = shapes[np.argmax(np.abs(shapes), axis=0), np.arange(chosen.size)]
    shapes = shapes / np.where(largest == 0.0, 1.0, largest)
    lam = values[chosen]
    ctx.info(f"{CMD}: {lam.size} eigenvalue(s) of A x = λ B x, from {lam.min():.6g} to "
             f"{lam.max():.6g}", code="I-MODES")
    return BucklingModes(
        numbering=a.numbering, frequencies=np.zeros(lam.size), omega2=lam, shapes=shapes,
        mass_gene=np.einsum("ij,ij->j", shapes, b.sparse @ shapes),
        stiffness_gene=np.einsum("ij,ij->j", shapes, a.sparse @ shapes),
        normalisation="SANS_CMP: LAGR", stiffness=a, mass=b,
        extra={"CHAR_CRIT": lam, "NUME_MODE": np.arange(1, lam.size + 1, dtype=np.float64)})
