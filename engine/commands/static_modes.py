"""The static solves behind MODE_STATIQUE (registered in modal.py): one factorisation
of the stiffness on the free dofs, checked for singularity.

A stiffness that is singular on the free dofs — constraints that leave a rigid-body
motion, or dofs with no stiffness at all — is an error that names the node and the
component carrying most of the motion the constraints let free (a null vector).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from ressort.base.concepts import AssembledMatrix
from ressort.commands.context import RunContext

SINGULAR = 1e-12


def factorise(stiffness: AssembledMatrix, free: np.ndarray, ctx: RunContext, command: str):
    """LU of K_ff; E-STAT-SINGULAR (naming a node) when K_ff is singular."""
    k = stiffness.sparse[free][:, free].tocsc()
    try:
        lu = scipy.sparse.linalg.splu(k)
        pivots = np.abs(lu.U.diagonal())
        if pivots.min(initial=np.inf) > SINGULAR * pivots.max(initial=0.0):
            return lu
    except RuntimeError:
        pass
    node, component = _null_dof(k, stiffness, free)
    names = stiffness.numbering.model.mesh.node_names
    ctx.error("E-STAT-SINGULAR", "the stiffness is singular on the free dofs: the "
              f"constraints leave a motion without stiffness, largest at node {names[node]} "
              f"{component}", path=f"{command} / MATR_RIGI",
              hint="block more dofs (DDL_IMPO) so that no rigid-body motion remains")


def _null_dof(k: scipy.sparse.spmatrix, stiffness: AssembledMatrix,
              free: np.ndarray) -> tuple[int, str]:
    if k.shape[0] <= 2500:
        _, vectors = scipy.linalg.eigh(k.toarray(), subset_by_index=(0, 0))
        vector = vectors[:, 0]
    else:
        _, vectors = scipy.sparse.linalg.eigsh(k, k=1, sigma=-1e-6 * abs(k).max(),
                                               which="LM")
        vector = vectors[:, 0]
    return stiffness.numbering.dofs[int(free[int(np.argmax(np.abs(vector)))])]
