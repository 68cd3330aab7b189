"""Gyroscopic matrices of rotors: MECA_GYRO (G) and RIGI_GYRO (K_G) of beams and discs.

Only the spin about the element's local x axis is represented (seismic_phys_harm.md §4.1–4.2,
longtail_nonlinear.md §9, restated). Local dof order (u1 v1 w1 θx1 θy1 θz1 u2 v2 w2 θx2 θy2 θz2),
1-based indices as in the spec.

Beam (POU_D_E / POU_D_T), with I_p = IY + IZ, α_inv = 2/(AY + AZ) for Timoshenko (the stored
section shear coefficients, 1.16667 for a full disc — not their inverses) and 0 for Euler:

    φ = 12 I_p α_inv (1 + ν) / (A L²),   c = ρ I_p / (30 L (1 + φ)²)
    s1 = (3 − 15φ) c L,   s2 = (4 + 5φ + 10φ²) c L²,   s3 = (1 + 5φ − 5φ²) c L²

MECA_GYRO: from the upper-triangle table U(r, c) of the reference, the assembled local matrix
is G = Uᵀ − U (G(r, c) = −U(r, c), G(c, r) = +U(r, c)); the disc's single pair is
G(θy, θz) = +Ixx, G(θz, θy) = −Ixx. With this sign a forward whirl's frequency grows with
the spin speed (tests/elements/test_gyroscopic.py checks it on a Campbell diagram).

RIGI_GYRO: the reference writes entry (i, j) of its intended matrix at position 6·j + i of a
12×12 column-major array, which sends the intended columns 6, 8, 12 to columns 4, 5, 7
(column 2 stays). What it assembles is the **transpose** of that misplaced matrix (nonzero in
rows {2, 4, 5, 7} × columns {3, 5, 9, 11}), and the disc's single entry is
K_G(θz, θy) = +Ixx. seismic_phys_harm.md §4.2 derives "no transposition" from reading the
storage; sdll144a settles it the other way: with the transposed matrices (and the speeds of
the step's start, rotor.py) its printed value is reproduced to 1e-10, as derived it is 0.13 %
off, and without the column slip 9e-7 off. Both quirks are kept (docs/rotors_damping.md).
"""

from __future__ import annotations

import numpy as np

from ressort.elements.sections import Section

# (r, c) → factor name and sign of U(r, c); "36" stands for 36 c.
_UPPER = {
    (2, 3): ("36", -1.0), (2, 5): ("s1", 1.0), (3, 6): ("s1", 1.0), (5, 6): ("s2", -1.0),
    (3, 8): ("36", -1.0), (5, 8): ("s1", 1.0), (3, 12): ("s1", 1.0), (5, 12): ("s3", 1.0),
    (2, 9): ("36", 1.0), (6, 9): ("s1", 1.0), (8, 9): ("36", -1.0), (2, 11): ("s1", 1.0),
    (6, 11): ("s3", -1.0), (8, 11): ("s1", -1.0), (9, 12): ("s1", -1.0), (11, 12): ("s2", -1.0),
}

# RIGI_GYRO intended entries per column j: (row i, factor, sign), before the slip and the
# transposition.
_RIGY_COLUMNS = {
    2: ((3, "36", -1.0), (5, "s1", 1.0), (9, "36", 1.0), (11, "s1", 1.0)),
    6: ((3, "s1", -1.0), (5, "s2", 1.0), (9, "s1", 1.0), (11, "s3", -1.0)),
    8: ((3, "36", 1.0), (5, "s1", -1.0), (9, "36", -1.0), (11, "s1", -1.0)),
    12: ((3, "s1", -1.0), (5, "s3", -1.0), (9, "s1", 1.0), (11, "s2", 1.0)),
}
RIGY_MISPLACED_COLUMN = {2: 2, 6: 4, 8: 5, 12: 7}  # the reference's 6·j + i slip


def _factors(section: Section, density: float, poisson: float,
             length: np.ndarray, timoshenko: bool) -> dict[str, np.ndarray]:
    """36c, s1, s2, s3 of each element of a stack (one value per length)."""
    L = np.asarray(length, dtype=np.float64)
    polar = section.IY + section.IZ
    alpha_inv = 2.0 / (section.AY + section.AZ) if timoshenko and section.AY + section.AZ > 0 \
        else 0.0
    phi = 12.0 * polar * alpha_inv * (1.0 + poisson) / (section.A * L * L)
    c = density * polar / (30.0 * L * (1.0 + phi) ** 2)
    return {"36": 36.0 * c, "s1": (3.0 - 15.0 * phi) * c * L,
            "s2": (4.0 + 5.0 * phi + 10.0 * phi * phi) * c * L * L,
            "s3": (1.0 + 5.0 * phi - 5.0 * phi * phi) * c * L * L}


def beam_gyroscopic(section: Section, density: float, poisson: float,
                    length: float | np.ndarray, timoshenko: bool) -> np.ndarray:
    """Local antisymmetric G of a beam stack, shape (n, 12, 12) (one per length)."""
    lengths = np.atleast_1d(np.asarray(length, dtype=np.float64))
    f = _factors(section, density, poisson, lengths, timoshenko)
    g = np.zeros((len(lengths), 12, 12))
    for (r, c), (name, sign) in _UPPER.items():
        value = sign * f[name]
        g[:, r - 1, c - 1] = -value
        g[:, c - 1, r - 1] = value
    return g


def beam_rigi_gyro(section: Section, density: float, poisson: float,
                   length: float | np.ndarray, timoshenko: bool) -> np.ndarray:
    """Local K_G of a beam stack as the reference assembles it (misplaced columns)."""
    lengths = np.atleast_1d(np.asarray(length, dtype=np.float64))
    f = _factors(section, density, poisson, lengths, timoshenko)
    k = np.zeros((len(lengths), 12, 12))
    for column, entries in _RIGY_COLUMNS.items():
        placed = RIGY_MISPLACED_COLUMN[column]
        for row, name, sign in entries:
            k[:, placed - 1, row - 1] += sign * f[name]  # transposed (module doc)
    return k


def disc_gyroscopic(polar_inertia: float) -> np.ndarray:
    """Local 6×6 G of a DIS_TR point disc spinning about local x (Ixx = polar inertia)."""
    g = np.zeros((6, 6))
    g[4, 5] = polar_inertia
    g[5, 4] = -polar_inertia
    return g


def disc_rigi_gyro(polar_inertia: float) -> np.ndarray:
    """Local 6×6 K_G of a DIS_TR point disc: the single term K_G(θz, θy) = +Ixx."""
    k = np.zeros((6, 6))
    k[5, 4] = polar_inertia
    return k
