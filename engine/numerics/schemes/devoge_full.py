"""The operators of DEVOGE of the 2015 driver on full generalized matrices
(dialect_modern.md §2.1, §2.8, C2), built once before the run; the kernel is
``devoge.advance_2015``.

``mats`` = [G, A, B, F1, F2, F0] (n × n each) with, per the reference routines:

- g = G·F − A·q. A = M⁻¹K, solved with the factorized M (M diagonal: K's rows scaled by
  1/m_i). G is a QUIRK: the reference applies its LDU back-substitution to the
  UNFACTORIZED mass, i.e. with L, U the strict triangles of M and D its diagonal:
  G = ((I + L) D (I + U))⁻¹ — M⁻¹ only for a diagonal M, close to it for a modal basis.
- B = M⁻¹C for a full MATR_AMOR (M full: solved with the factorized M; M diagonal: a
  QUIRK, every entry of row r, column c divided by m_min(r, c), the lower triangle by the
  column's mass).
- F1, F2, F0: the LDU factors (no pivoting, the reference's in-place layout: unit L below
  the diagonal, D on it, unit U above) of 4I + h0·B, 6I + h0·B, 4I − h0·B; the kernel
  rescales F1, F2 to each step as if they were the matrices (C2), and the start takes
  F1 itself as the matrix H1 (both QUIRKS of the reference).
"""

from __future__ import annotations

import numpy as np

from ..errors import ProblemError

FULL_MK = 1  # the path bits of iparams I_PATH (devoge.DEVOGE_FULL_MK, DEVOGE_FULL_C)
FULL_C = 2


def ldu_factors(matrix: np.ndarray) -> np.ndarray:
    """The reference's in-place LDU factorization without pivoting (routine trlds):
    unit L in the strict lower triangle, D on the diagonal, unit U in the strict upper."""
    a = np.array(matrix, dtype=np.float64, copy=True)
    n = a.shape[0]
    for i in range(n):
        for j in range(i):
            if j > 0:
                upper, lower = a[j, i], a[i, j]
                for k in range(j):
                    upper -= a[j, k] * a[k, i] * a[k, k]
                    lower -= a[i, k] * a[k, j] * a[k, k]
                a[j, i], a[i, j] = upper, lower
            a[j, i] /= a[j, j]
            a[i, j] /= a[j, j]
        pivot = a[i, i]
        for k in range(i):
            pivot -= a[i, k] * a[k, i] * a[k, k]
        if pivot == 0.0:
            raise ProblemError(f"a DEVOGE operator has a zero pivot at row {i + 1}")
        a[i, i] = pivot
    return a


def ldu_solve(factors: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve with the factors of ``ldu_factors`` (routine rrlds), column by column; given
    an unfactorized matrix it applies the reference's quirk (G of the module docstring)."""
    x = np.array(rhs, dtype=np.float64, copy=True)
    n = factors.shape[0]
    for k in range(n - 1):
        x[k + 1:] -= np.outer(factors[k + 1:, k], x[k]) if x.ndim == 2 else \
            factors[k + 1:, k] * x[k]
    x = (x.T / np.diag(factors)).T
    for k in range(n - 1, 0, -1):
        x[:k] -= np.outer(factors[:k, k], x[k]) if x.ndim == 2 else factors[:k, k] * x[k]
    return x


def operators(mass: np.ndarray, stiffness: np.ndarray, damping: np.ndarray | None,
              mass_diagonal: bool, h0: float) -> tuple[np.ndarray, int]:
    """(mats, path bits) of the module docstring; M, K, C as (n, n) arrays, ``damping``
    None unless MATR_AMOR is stored full, ``mass_diagonal``: M and K both stored diagonal
    (the 2015 driver keeps both full when either is, §2.1)."""
    n = mass.shape[0]
    eye = np.eye(n)
    mats = np.zeros((6, n, n))
    bits = 0
    if not mass_diagonal:
        bits |= FULL_MK
    factored = ldu_factors(mass)
    if bits & FULL_MK:
        mats[0] = ldu_solve(mass, eye)  # QUIRK: the unfactorized mass
        mats[1] = (stiffness / np.diag(mass)[:, None] if mass_diagonal
                   else ldu_solve(factored, stiffness))
    if damping is not None:
        bits |= FULL_C
        if mass_diagonal:
            m = np.diag(mass)
            rows, cols = np.indices((n, n))
            mats[2] = damping / m[np.minimum(rows, cols)]
        else:
            mats[2] = ldu_solve(factored, damping)
        mats[3] = ldu_factors(4.0 * eye + h0 * mats[2])
        mats[4] = ldu_factors(6.0 * eye + h0 * mats[2])
        mats[5] = ldu_factors(4.0 * eye - h0 * mats[2])
    if not np.all(np.isfinite(mats)):
        raise ProblemError("the generalized mass matrix is singular")
    return (mats if bits else np.zeros((0, 0, 0))), bits
