"""Discrete element characteristics (AFFE_CARA_ELEM / DISCRET): counts, storage, matrices.

Facts, from the reference code's catalog ``catapy/commande/affe_cara_elem.capy``
(v10–11, block texts of each CARA) and from how its DISCRET processing fills the
element maps (read, not copied):

- A symmetric full matrix is given as its upper triangle **stored column by column**
  (catalog text "triangulaire supérieure par colonne"): (1,1), (1,2), (2,2), (1,3),
  (2,3), (3,3), … so the term (i, j), i ≤ j, counted from 0, is value number
  ``j (j + 1) / 2 + i``. (Equivalently: the lower triangle row by row.)
- ``SYME='NON'`` matrices are given whole, column by column ("matrice pleine par
  colonne"): term (i, j) is value number ``j n + i``.
- Counts: ``*_T_D_N`` 3, ``*_T_D_L`` 3, ``*_TR_D_N`` 6, ``*_TR_D_L`` 6, ``*_T_N`` 6 (9),
  ``*_T_L`` 21 (36), ``*_TR_N`` 21 (36), ``*_TR_L`` 78 (144) — in brackets with
  ``SYME='NON'``; ``M_T_D_N`` 1 (a point mass, the same on DX, DY, DZ); ``M_T_D_L`` 1;
  ``M_TR_D_N`` 10; ``M_TR_D_L`` 4.
- ``*_D_L`` (stiffness or damping): the diagonal D of one node, element matrix
  ``[[D, −D], [−D, D]]``.
- ``M_TR_D_N`` values are (m, Ixx, Iyy, Izz, Ixy, Iyz, Ixz, ex, ey, ez): mass, the
  inertia tensor at the centre of mass (the matrix terms as given, no sign change) and
  the offset e of the centre of mass from the node; the 6×6 matrix is the rigid-link
  transport: translations m·I, coupling m·[e]ₓᵀ, rotations I + m(|e|² I − e eᵀ).
- ``M_T_D_L`` and ``M_TR_D_L`` are accepted by the v10–11 catalog but the reference code
  of that era puts **no** value in the mass map for them (the element gets zero mass);
  we do the same and warn (see model.py).

Element dof order: node 1 components then node 2 components, in ``COMPONENTS`` order
(DX DY DZ [DRX DRY DRZ]).
"""

from __future__ import annotations

import numpy as np

from ressort.base.records import record

FAMILIES = {"K": "stiffness", "M": "mass", "A": "damping"}
IGNORED_BY_REFERENCE = frozenset({"M_T_D_L", "M_TR_D_L"})


@record(frozen=True)
class CaraKind:
    """What a CARA name says: family (K/M/A), rotations or not, diagonal, 1 or 2 nodes."""

    name: str
    family: str
    rotations: bool
    diagonal: bool
    nodes: int

    @property
    def components_per_node(self) -> int:
        return 6 if self.rotations else 3

    @property
    def size(self) -> int:
        return self.nodes * self.components_per_node

    def value_count(self, symmetric: bool = True) -> int:
        if self.diagonal:
            if self.family == "M":
                return {("N", False): 1, ("L", False): 1, ("N", True): 10,
                        ("L", True): 4}[("N" if self.nodes == 1 else "L", self.rotations)]
            return self.components_per_node
        n = self.size
        return n * (n + 1) // 2 if symmetric else n * n


def kind(cara: str) -> CaraKind | None:
    """Parse ``K_T_D_N``-like names (None if the name is not a discrete CARA)."""
    parts = cara.split("_")
    if len(parts) not in (3, 4) or parts[0] not in FAMILIES or parts[1] not in ("T", "TR"):
        return None
    if parts[-1] not in ("N", "L") or (len(parts) == 4 and parts[2] != "D"):
        return None
    return CaraKind(cara, parts[0], parts[1] == "TR", len(parts) == 4,
                    1 if parts[-1] == "N" else 2)


ALL_CARA = tuple(f"{f}_{t}{d}_{n}" for f in "KMA" for t in ("T", "TR")
                 for d in ("_D", "") for n in "NL")


def upper_by_columns(values: np.ndarray, n: int) -> np.ndarray:
    """Symmetric n×n matrix from its upper triangle stored column by column."""
    matrix = np.zeros((n, n))
    k = 0
    for j in range(n):
        for i in range(j + 1):
            matrix[i, j] = matrix[j, i] = values[k]
            k += 1
    return matrix


def full_by_columns(values: np.ndarray, n: int) -> np.ndarray:
    return np.asarray(values, dtype=np.float64).reshape(n, n).T.copy()


def _eccentric_mass(values: np.ndarray) -> np.ndarray:
    m, ixx, iyy, izz, ixy, iyz, ixz, ex, ey, ez = values
    e = np.array([ex, ey, ez])
    cross = np.array([[0.0, -ez, ey], [ez, 0.0, -ex], [-ey, ex, 0.0]])  # [e]x: [e]x w = e × w
    inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    matrix = np.zeros((6, 6))
    matrix[:3, :3] = m * np.eye(3)
    # centre-of-mass velocity u̇ + θ̇ × e = u̇ − [e]x θ̇  →  coupling block −m [e]x
    matrix[:3, 3:] = -m * cross
    matrix[3:, :3] = matrix[:3, 3:].T
    matrix[3:, 3:] = inertia + m * (e @ e * np.eye(3) - np.outer(e, e))
    return matrix


def local_matrix(cara: CaraKind, values: np.ndarray, symmetric: bool = True) -> np.ndarray:
    """The element matrix in the frame the values are given in (element dof order)."""
    values = np.asarray(values, dtype=np.float64)
    n = cara.size
    if not cara.diagonal:
        return upper_by_columns(values, n) if symmetric else full_by_columns(values, n)
    if cara.family == "M":
        if cara.name in IGNORED_BY_REFERENCE:
            return np.zeros((n, n))
        if cara.rotations:
            return _eccentric_mass(values)
        return values[0] * np.eye(3)
    block = np.diag(values)
    if cara.nodes == 1:
        return block
    return np.block([[block, -block], [-block, block]])
