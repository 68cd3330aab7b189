"""Local frames of line and point elements (nautical angles α, β, γ).

Facts (elements.md §1): the rows of P are the local axes in global coordinates,
a global vector V has local components P·V, an element matrix goes to the global
frame as Tᵀ K T with T = P repeated on every group of three dofs. Default angles of a
SEG2: α = atan2(dY, dX), β = −atan2(dZ, √(dX² + dY²)), γ = 0, where the tests against
zero use the smallest positive normal double exactly as the reference does (so a
"vertical" segment whose X/Y differ by round-off takes α from those tiny numbers).
"""

from __future__ import annotations

import math
import sys

import numpy as np

TINY = sys.float_info.min  # r8miem: smallest positive normal double


def rotation(alpha: float, beta: float, gamma: float) -> np.ndarray:
    """P(α, β, γ): rows x_loc, y_loc, z_loc in global coordinates."""
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    cg, sg = math.cos(gamma), math.sin(gamma)
    return np.array([
        [cb * ca, cb * sa, -sb],
        [sg * sb * ca - cg * sa, cg * ca + sg * sb * sa, sg * cb],
        [sg * sa + cg * sb * ca, cg * sb * sa - ca * sg, cg * cb],
    ])


def axis_angles(start: np.ndarray, end: np.ndarray) -> tuple[float, float, float] | None:
    """Default (α, β, 0) of a segment; None when its length is zero."""
    d = np.asarray(end, dtype=np.float64) - np.asarray(start, dtype=np.float64)
    if not (np.abs(d) > TINY).any():
        return None
    dx, dy, dz = (float(v) for v in d)
    alpha = math.atan2(dy, dx) if (abs(dx) > TINY or abs(dy) > TINY) else 0.0
    horizontal = math.sqrt(dx * dx + dy * dy)
    beta = -math.atan2(dz, horizontal) if (abs(dz) > TINY or horizontal > TINY) else 0.0
    return alpha, beta, 0.0


def axis_angles_many(d: np.ndarray) -> np.ndarray:
    """Default (α, β, 0) of many segments from their axes d (n, 3), as ``axis_angles``
    (a zero-length segment gets zeros: the caller refuses it where it matters)."""
    d = np.asarray(d, dtype=np.float64)
    dx, dy, dz = d[:, 0], d[:, 1], d[:, 2]
    horizontal = np.sqrt(dx * dx + dy * dy)
    alpha = np.where((np.abs(dx) > TINY) | (np.abs(dy) > TINY), np.arctan2(dy, dx), 0.0)
    beta = np.where((np.abs(dz) > TINY) | (horizontal > TINY),
                    -np.arctan2(dz, horizontal), 0.0)
    return np.stack([alpha, beta, np.zeros(len(d))], axis=1)


def roll_from_vector(alpha: float, beta: float, vector: tuple[float, ...]) -> float:
    """γ that puts local y along the projection of ``vector`` (ORIENTATION / VECT_Y)."""
    g = rotation(alpha, beta, 0.0) @ np.asarray(vector, dtype=np.float64)
    if abs(g[1]) <= TINY and abs(g[2]) <= TINY:
        return 0.0
    return math.atan2(float(g[2]), float(g[1]))


def rotations(angles: np.ndarray) -> np.ndarray:
    """P for each row (α, β, γ) of ``angles``: shape (n, 3, 3)."""
    alpha, beta, gamma = (np.asarray(angles, dtype=np.float64)[:, k] for k in range(3))
    ca, sa, cb, sb = np.cos(alpha), np.sin(alpha), np.cos(beta), np.sin(beta)
    cg, sg = np.cos(gamma), np.sin(gamma)
    return np.stack([
        np.stack([cb * ca, cb * sa, -sb], axis=-1),
        np.stack([sg * sb * ca - cg * sa, cg * ca + sg * sb * sa, sg * cb], axis=-1),
        np.stack([sg * sa + cg * sb * ca, cg * sb * sa - ca * sg, cg * cb], axis=-1),
    ], axis=1)


def stack_to_global(matrices: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """Tᵀ A T for a stack of element matrices (n, 3b, 3b) and their frames (n, 3, 3)."""
    n, size = matrices.shape[0], matrices.shape[1]
    blocks = matrices.reshape(n, size // 3, 3, size // 3, 3)
    turned = np.einsum("nki,nakbl,nlj->naibj", frames, blocks, frames, optimize=True)
    return turned.reshape(n, size, size)


def to_global(matrix: np.ndarray, frame: np.ndarray) -> np.ndarray:
    """Tᵀ A T with T = ``frame`` on every block of three dofs."""
    blocks = matrix.shape[0] // 3
    transform = np.kron(np.eye(blocks), frame)
    return transform.T @ matrix @ transform
