"""Sparse linear systems of the physical basis: a matrix restricted to the free dofs, the
blocked dofs moved to the right-hand side, LIAISON_DDL relations kept as Lagrange rows.

The reference dualises every constraint (Lagrange multipliers in the numbering). Ressort's
numberings keep the blocked dofs with their imposed value instead; solving
``A u = r`` with ``u[blocked]`` imposed is, on the free rows, ``A_ff u_f = r_f − A_fb u_b``
— the same solution as the dualised system, without the multipliers. A linear relation
``Σ a_j u_j = value`` stays a constraint row of a saddle-point system, so a relation
between free dofs is honoured exactly, as in the reference.

One factorisation (``scipy.sparse.linalg.splu``) is made per matrix and reused for every
right-hand side: the transient factorises once per time-step group, the harmonic response
once per frequency.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse
import scipy.sparse.linalg


class SingularSystem(ValueError):
    """The constrained matrix cannot be factorised (a free dof without stiffness or mass,
    dependent relations); the command reports it as a Diagnostic."""


@dataclass
class Constraints:
    """What a numbering imposes: blocked dofs and linear relations (rows over all dofs)."""

    size: int
    blocked: np.ndarray  # bool per dof
    relations: scipy.sparse.csr_matrix | None = None  # (n_relations, size)
    relation_values: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def free(self) -> np.ndarray:
        return np.flatnonzero(~self.blocked)

    @property
    def blocked_indices(self) -> np.ndarray:
        return np.flatnonzero(self.blocked)

    @classmethod
    def of(cls, size: int, blocked: np.ndarray,
           relations: list[tuple[np.ndarray, np.ndarray, float]]) -> Constraints:
        """From a numbering's blocked mask and its LIAISON_DDL (equations, coefs, value)."""
        if not relations:
            return cls(size=size, blocked=np.asarray(blocked, dtype=bool))
        rows = np.concatenate([np.full(len(eq), r) for r, (eq, _, _) in enumerate(relations)])
        cols = np.concatenate([np.asarray(eq, dtype=np.int64) for eq, _, _ in relations])
        vals = np.concatenate([np.asarray(co, dtype=np.float64) for _, co, _ in relations])
        matrix = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(len(relations), size))
        return cls(size=size, blocked=np.asarray(blocked, dtype=bool), relations=matrix,
                   relation_values=np.asarray([v for _, _, v in relations], dtype=np.float64))


class ConstrainedSolver:
    """``A u = r`` with the blocked entries of ``u`` imposed and the relations honoured,
    factorised once."""

    def __init__(self, matrix: scipy.sparse.spmatrix, constraints: Constraints,
                 pivot_ratio: float = 0.0):
        """``pivot_ratio``: refuse the matrix as singular when its smallest LU pivot is
        below that fraction of the largest (a harmonic response exactly at an undamped
        resonance is singular only up to rounding)."""
        self.constraints = constraints
        free, blocked = constraints.free, constraints.blocked_indices
        csr = scipy.sparse.csr_matrix(matrix)
        rows = csr[free]
        self.a_ff = rows[:, free]
        self.a_fb = rows[:, blocked] if blocked.size else None
        self.n_free = free.size
        system = self.a_ff
        self.r_b = None
        if constraints.relations is not None:
            r_f = constraints.relations[:, free]
            self.r_b = constraints.relations[:, blocked] if blocked.size else None
            system = scipy.sparse.bmat([[self.a_ff, r_f.T], [r_f, None]])
        dtype = np.complex128 if np.iscomplexobj(csr.data) else np.float64
        self.dtype = dtype
        if system.shape[0] == 0:
            self.lu = None
            return
        try:
            self.lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(system, dtype=dtype))
        except RuntimeError as error:  # "Factor is exactly singular"
            raise SingularSystem(str(error)) from None
        if pivot_ratio > 0.0:
            pivots = np.abs(self.lu.U.diagonal())
            if pivots.size and pivots.min() <= pivot_ratio * pivots.max():
                raise SingularSystem(f"smallest pivot {pivots.min():.3g}, largest "
                                     f"{pivots.max():.3g}")

    def solve(self, rhs: np.ndarray, imposed: np.ndarray | None = None,
              relation_scale: float = 1.0) -> np.ndarray:
        """The full solution: ``imposed`` on the blocked dofs (values over all dofs, only
        the blocked entries read; None: 0), the relations' values times
        ``relation_scale``."""
        c = self.constraints
        free, blocked = c.free, c.blocked_indices
        dtype = np.result_type(self.dtype, rhs.dtype)
        out = np.zeros(c.size, dtype=dtype)
        u_b = None
        if imposed is not None and blocked.size:
            u_b = imposed[blocked]
            out[blocked] = u_b
        r = np.asarray(rhs[free], dtype=dtype)
        if u_b is not None and self.a_fb is not None and np.any(u_b):
            r = r - self.a_fb @ u_b
        if c.relations is not None:
            g = c.relation_values * relation_scale
            if u_b is not None and self.r_b is not None:
                g = g - self.r_b @ u_b
            r = np.concatenate([r, np.asarray(g, dtype=dtype)])
        if self.lu is None:
            return out
        x = self.lu.solve(r)
        if not np.all(np.isfinite(x)):
            raise SingularSystem("the solution is not finite")
        out[free] = x[:self.n_free]
        return out
