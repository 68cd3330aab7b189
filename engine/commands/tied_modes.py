"""Which basis a tied eigenvalue gets: the reference's, as far as it is known.

For a repeated ω² the eigensolver may return any M-orthonormal basis of the eigenspace,
and LAPACK's depends on round-off. Transients with LAME_FLUIDE, CHOC or ADAPT are not
invariant under that choice (elements.md §12 C5, adaptive.md "Degenerate modes matter
here"): the film's fixed point is preconditioned mode by mode, and T_s depends on each
mode. The reference's subspace iteration starts from the mass diagonal on the active
dofs, so its first vector of a tied group is the part of diag(M) in the eigenspace: two
equal oscillators give the sum mode (1, 1), then the difference mode (1, -1).

The rule, applied to every group of tied eigenvalues (whatever METHODE):

1. the first vector is the M-orthogonal projection of diag(M) (free dofs) onto the
   group's eigenspace, M-normalised;
2. the others come from M-Gram–Schmidt of the projections of the unit vectors e_1, e_2, …
   taken in dof order (a projection that adds less than 1e-6 of its norm is skipped).

Step 2 is a decision: for a pair it changes nothing (the second vector is then the
M-orthogonal complement, up to sign, fixed later by the normalisation); for larger groups
the reference's choice is not known, and this one at least does not depend on round-off.
If diag(M) has no part in the eigenspace, step 2 gives every vector. Rigid-body modes
(ω² = 0) form one group, built by step 2 alone: the reference (OPTION='MODE_RIGIDE')
seeds one rigid vector per zero pivot of K, in equation order, and the unit vectors in
dof order are our stand-in for that (a translation along DX before one along DZ).

Tied means: equal to what the solver can resolve. The solvers work on ν = 1/(ω² − σ) (σ the
shift of the inverse operator) with an absolute error of a few ε·max|ν|; two consecutive
eigenvalues are tied when |ν_i − ν_j| ≤ ``TIE``·max|ν| and |ω²_i − ω²_j| ≤ ``NEAR``·|ω²_i|.
Nearly equal pairs that the solver does resolve (sdll02b: relative gaps from 2.9e-9) keep
their exact vectors.
"""

from __future__ import annotations

import numpy as np

TIE = 1.0e-10
NEAR = 1.0e-8
INDEPENDENT = 1.0e-6


def tied_groups(omega2: np.ndarray, sigma: float | None,
                rigid: float = 0.0) -> list[tuple[int, int]]:
    """(start, stop) of each run of at least two tied eigenvalues (ω² ascending); every
    |ω²| ≤ ``rigid`` (rigid-body modes, later set to 0) ties with the others. ``sigma``
    None: the direct pencil, whose error is relative to max|ω²| (ν = ω²)."""
    if len(omega2) < 2:
        return []
    with np.errstate(divide="ignore"):
        nu = omega2.astype(np.float64) if sigma is None else 1.0 / (omega2 - sigma)
    finite = np.isfinite(nu)
    scale = np.abs(nu[finite]).max(initial=0.0)
    groups, start = [], 0
    for i in range(1, len(omega2) + 1):
        tied = i < len(omega2) and (
            (abs(omega2[i]) <= rigid and abs(omega2[i - 1]) <= rigid)
            or (finite[i] and finite[i - 1] and abs(nu[i] - nu[i - 1]) <= TIE * scale
                and abs(omega2[i] - omega2[i - 1]) <= NEAR * max(abs(omega2[i]),
                                                                 abs(omega2[i - 1]))))
        if not tied:
            if i - start > 1:
                groups.append((start, i))
            start = i
    return groups


def orient(omega2: np.ndarray, vectors: np.ndarray, m, start_dual: np.ndarray,
           sigma: float | None, rigid: float = 0.0) -> np.ndarray:
    """``vectors`` (M-orthonormal, ω² ascending) with every tied group rebased by the rule
    above; ``start_dual`` is M times the start vector, in the solver's coordinates (with
    LIAISON_DDL, Tᵀ M diag(M) on the free dofs)."""
    groups = tied_groups(omega2, sigma, rigid)
    if not groups:
        return vectors
    vectors = vectors.copy()
    for first, stop in groups:
        block = vectors[:, first:stop]
        weighted = np.asarray(m @ block)  # M V: its rows are the unit vectors' coefficients
        seeds = [] if abs(omega2[first]) <= rigid else [block.T @ start_dual]
        candidates = seeds + list(weighted)
        vectors[:, first:stop] = block @ _gram_schmidt(candidates, stop - first)
    return vectors


def _gram_schmidt(candidates: list[np.ndarray], size: int) -> np.ndarray:
    """An orthonormal basis (columns) of the coefficient space, from the candidates in
    order (coefficients on an M-orthonormal basis: the M inner product is the dot)."""
    basis: list[np.ndarray] = []
    for candidate in candidates:
        norm = float(np.linalg.norm(candidate))
        if norm == 0.0:
            continue
        residual = candidate.astype(np.float64)
        for _ in range(2):  # twice is enough (Kahan–Parlett)
            for vector in basis:
                residual = residual - (vector @ residual) * vector
        length = float(np.linalg.norm(residual))
        if length > INDEPENDENT * norm:
            basis.append(residual / length)
            if len(basis) == size:
                break
    return np.column_stack(basis)
