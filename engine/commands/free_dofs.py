"""K and M restricted to the free dofs, with LIAISON_DDL relations eliminated: the problem
every modal command (MODE_ITER_SIMULT, MODE_ITER_INV, INFO_MODE) solves or counts."""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg
import scipy.sparse

from ressort.base.concepts import AssembledMatrix
from ressort.commands import eigen
from ressort.commands.context import RunContext


def free_matrices(stiffness: AssembledMatrix, mass: AssembledMatrix, ctx: RunContext,
                  command: str) -> tuple[Any, Any, np.ndarray, np.ndarray | None]:
    """K and M on the free dofs, and with LIAISON_DDL relations on their null space.

    Returns (K_r, M_r, free, T): a mode is ``T y`` on the free dofs (T None without
    relations). The finite eigenpairs of the dualised problem are those of the
    constrained one (elements.md §6.2); dependent or contradictory relations make the
    reference's matrix singular, and are an error here.
    """
    numbering = stiffness.numbering
    free = np.flatnonzero(numbering.free)
    if free.size == 0:
        ctx.error("E-MODES-NO-FREE-DOF", "every dof is blocked: there is no mode to compute",
                  path=command)
    k, m = stiffness.sparse[free][:, free], mass.sparse[free][:, free]
    if not numbering.relations:
        return k, m, free, None
    if free.size > eigen.DENSE_LIMIT:
        ctx.error("E-NOT-SUPPORTED", f"LIAISON_DDL on a model of {free.size} free dofs (above "
                  f"{eigen.DENSE_LIMIT}) is not supported", path=command)
    column = {int(dof): j for j, dof in enumerate(free)}
    rows = np.zeros((len(numbering.relations), free.size))
    for r, (equations, coefs, _) in enumerate(numbering.relations):
        for equation, coef in zip(equations, coefs, strict=True):
            if int(equation) in column:  # a blocked dof adds to the right-hand side only
                rows[r, column[int(equation)]] += coef
    transform = scipy.linalg.null_space(rows)
    if rows.shape[0] - (free.size - transform.shape[1]) != 0:
        names = numbering.model.mesh.node_names
        first = numbering.relations[int(np.argmin(np.abs(rows).sum(axis=1)))]
        node, component = numbering.dofs[int(first[0][0])]
        ctx.error("E-LIAISON-SINGULAR", "the LIAISON_DDL relations are dependent or "
                  "contradictory (with each other or with DDL_IMPO): the constrained matrix "
                  f"is singular (a relation on node {names[node]} {component})", path=command,
                  hint="remove the relations that repeat others, or that only involve "
                       "blocked dofs")
    dense_k, dense_m = k.toarray(), m.toarray()
    return (scipy.sparse.csr_matrix(transform.T @ dense_k @ transform),
            scipy.sparse.csr_matrix(transform.T @ dense_m @ transform), free, transform)
