"""Local frame of an obstacle from ``NORM_OBST`` and ``ANGL_VRIL`` (fluid_film.md §2).

The obstacle's local x axis is the normal given by the user (the axis of the obstacle:
a plane's generator, a circle's axis); local y and z span the plane in which distances
and normals are measured. ``ANGL_VRIL`` turns that plane about local x.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def frame_angles(normal: Sequence[float]) -> tuple[float, float]:
    """The two angles (α, β), in radians, that bring global X onto ``normal``."""
    nx, ny, nz = (float(c) for c in normal)
    alpha = 0.0 if nx == 0.0 and ny == 0.0 else math.atan2(ny, nx)
    horizontal = math.sqrt(nx * nx + ny * ny)
    beta = 0.0 if horizontal == 0.0 and nz == 0.0 else -math.atan2(nz, horizontal)
    return alpha, beta


def local_frame(normal: Sequence[float], angl_vril_deg: float = 0.0) -> np.ndarray:
    """Rotation matrix P (3, 3): rows are the local axes expressed in global axes.

    ``x_local = P @ x_global``; ``x_global = P.T @ x_local``.
    """
    alpha, beta = frame_angles(normal)
    gamma = math.radians(float(angl_vril_deg))
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    cg, sg = math.cos(gamma), math.sin(gamma)
    return np.array(
        [
            [cb * ca, cb * sa, -sb],
            [sg * sb * ca - cg * sa, cg * ca + sg * sb * sa, sg * cb],
            [sg * sa + cg * sb * ca, cg * sb * sa - ca * sg, cg * cb],
        ],
        dtype=np.float64,
    )
