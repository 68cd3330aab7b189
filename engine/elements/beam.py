"""Straight 2-node beams, POU_D_E (Euler–Bernoulli) and POU_D_T (Timoshenko).

Local dof order (u1 v1 w1 θx1 θy1 θz1 u2 v2 w2 θx2 θy2 θz2); the entries below are
elements.md §2.2–2.4 restated (1-based indices as in the spec):

- stiffness: axial E A/L, torsion G JX/L, bending in plane xy with IZ and the shear
  parameter φy = 12 E IZ AY/(G A L²), in plane xz with IY and φz = 12 E IY AZ/(G A L²);
  G = E / (2 (1 + ν)); eccentric shear centre terms when EY or EZ ≠ 0;
- consistent mass: axial and torsion (polar inertia IY + IZ, not JX) linear-shape
  terms; bending with shear and rotary inertia only when AY and AZ are both non-zero
  (a Euler beam has no rotary inertia at all);
- lumped mass: diagonal in the local frame, with the reference's non-homogeneous
  c = min(ρ A L³/105, ρ A L²/48) on the bending rotations (reproduced as is).
"""

from __future__ import annotations

import numpy as np

from ressort.elements import ElementError
from ressort.elements.sections import Section


def shear_modulus(young: float, poisson: float) -> float:
    return young / (2.0 * (1.0 + poisson))


def _symmetric(entries: dict[tuple[int, int], float | np.ndarray],
               size: int = 12) -> np.ndarray:
    """The symmetric matrix of the listed (i ≤ j, 1-based) entries; with array entries
    (one value per element) a stack of matrices, shape (n, size, size)."""
    batch = np.broadcast_shapes(*(np.shape(v) for v in entries.values()))
    matrix = np.zeros(batch + (size, size))
    for (i, j), value in entries.items():
        matrix[..., i - 1, j - 1] = value
        matrix[..., j - 1, i - 1] = value
    return matrix


def stiffness(section: Section, young: float, poisson: float,
              length: float | np.ndarray) -> np.ndarray:
    """Local 12×12 stiffness (RIGI_MECA); an array of lengths gives a stack (n, 12, 12)."""
    e, g, s, L = young, shear_modulus(young, poisson), section, length
    if e == 0.0 and g == 0.0:
        return np.zeros(np.shape(length) + (12, 12))
    if g == 0.0:
        raise ElementError("the shear modulus is zero while E is not")
    phi_y = 12.0 * e * s.IZ * s.AY / (g * s.A * L * L)
    phi_z = 12.0 * e * s.IY * s.AZ / (g * s.A * L * L)
    k: dict[tuple[int, int], float] = {}
    k[1, 1] = k[7, 7] = e * s.A / L
    k[1, 7] = -e * s.A / L
    k[2, 2] = k[8, 8] = 12.0 * e * s.IZ / ((1.0 + phi_y) * L ** 3)
    k[2, 8] = -k[2, 2]
    k[2, 6] = k[2, 12] = 6.0 * e * s.IZ / ((1.0 + phi_y) * L ** 2)
    k[6, 8] = k[8, 12] = -k[2, 6]
    k[6, 6] = k[12, 12] = (4.0 + phi_y) * e * s.IZ / ((1.0 + phi_y) * L)
    k[6, 12] = (2.0 - phi_y) * e * s.IZ / ((1.0 + phi_y) * L)
    k[3, 3] = k[9, 9] = 12.0 * e * s.IY / ((1.0 + phi_z) * L ** 3)
    k[3, 9] = -k[3, 3]
    k[3, 5] = k[3, 11] = -6.0 * e * s.IY / ((1.0 + phi_z) * L ** 2)
    k[5, 9] = k[9, 11] = 6.0 * e * s.IY / ((1.0 + phi_z) * L ** 2)
    k[5, 5] = k[11, 11] = (4.0 + phi_z) * e * s.IY / ((1.0 + phi_z) * L)
    k[5, 11] = (2.0 - phi_z) * e * s.IY / ((1.0 + phi_z) * L)
    torsion = g * s.JX / L
    k[4, 4] = k[10, 10] = torsion
    k[4, 10] = -torsion
    if s.EY != 0.0 or s.EZ != 0.0:
        _eccentric(k, -s.EY, -s.EZ, torsion)
    return _symmetric(k)


def _eccentric(k: dict[tuple[int, int], float], ey: float, ez: float, torsion: float) -> None:
    """Shear-centre offset terms (elements.md §2.2, GENERALE sections only)."""
    t = torsion + ez * ez * k[2, 2] + ey * ey * k[3, 3]
    k[4, 4] = k[10, 10] = t
    k[4, 10] = -t
    k[2, 4] = -ez * k[2, 2]
    k[3, 4] = ey * k[3, 3]
    k[4, 5] = ey * k[3, 5]
    k[4, 6] = -ez * k[2, 6]
    k[2, 10] = -k[2, 4]
    k[3, 10] = -k[3, 4]
    k[4, 8] = k[2, 10]
    k[4, 9] = k[3, 10]
    k[4, 11] = k[4, 5]
    k[4, 12] = k[4, 6]
    k[5, 10] = -k[4, 5]
    k[6, 10] = -k[4, 6]
    k[8, 10] = k[2, 4]
    k[9, 10] = k[3, 4]
    k[10, 11] = k[5, 10]
    k[10, 12] = k[6, 10]


def _bending_mass(c: float, L: float, phi: float, r: float) -> tuple[float, ...]:
    """(m22, m26, m28, m2_12, m66, m6_12) of one bending plane (xy signs)."""
    return (
        c * (13.0 / 35.0 + 7.0 * phi / 10.0 + phi ** 2 / 3.0 + 6.0 * r / 5.0),
        c * L * (11.0 / 210.0 + 11.0 * phi / 120.0 + phi ** 2 / 24.0 + r / 10.0 - phi * r / 2.0),
        c * (9.0 / 70.0 + 3.0 * phi / 10.0 + phi ** 2 / 6.0 - 6.0 * r / 5.0),
        c * L * (-13.0 / 420.0 - 3.0 * phi / 40.0 - phi ** 2 / 24.0 + r / 10.0 - phi * r / 2.0),
        c * L * L * (1.0 / 105.0 + phi / 60.0 + phi ** 2 / 120.0
                     + r * (2.0 / 15.0 + phi / 6.0 + phi ** 2 / 3.0)),
        c * L * L * (-1.0 / 140.0 - phi / 60.0 - phi ** 2 / 120.0
                     - r * (1.0 / 30.0 + phi / 6.0 - phi ** 2 / 6.0)),
    )


def consistent_mass(section: Section, young: float, poisson: float, density: float,
                    length: float | np.ndarray) -> np.ndarray:
    """Local 12×12 consistent mass (MASS_MECA); array lengths give a stack."""
    s, L, rho = section, length, density
    m = rho * s.A * L
    if s.AY != 0.0 and s.AZ != 0.0:
        g = shear_modulus(young, poisson)
        phi_y = 12.0 * young * s.IZ * s.AY / (g * s.A * L * L)
        phi_z = 12.0 * young * s.IY * s.AZ / (g * s.A * L * L)
        r_z, r_y = s.IZ / (s.A * L * L), s.IY / (s.A * L * L)
    else:
        phi_y = phi_z = r_z = r_y = 0.0
    entries: dict[tuple[int, int], float] = {}
    entries[1, 1] = entries[7, 7] = m / 3.0
    entries[1, 7] = m / 6.0
    polar = rho * L * (s.IY + s.IZ)
    entries[4, 4] = entries[10, 10] = polar / 3.0
    entries[4, 10] = polar / 6.0
    a22, a26, a28, a2_12, a66, a6_12 = _bending_mass(m / (1.0 + phi_y) ** 2, L, phi_y, r_z)
    entries[2, 2] = entries[8, 8] = a22
    entries[2, 6] = a26
    entries[8, 12] = -a26
    entries[2, 8] = a28
    entries[2, 12] = a2_12
    entries[6, 8] = -a2_12
    entries[6, 6] = entries[12, 12] = a66
    entries[6, 12] = a6_12
    b33, b35, b39, b3_11, b55, b5_11 = _bending_mass(m / (1.0 + phi_z) ** 2, L, phi_z, r_y)
    entries[3, 3] = entries[9, 9] = b33
    entries[3, 5] = -b35
    entries[9, 11] = b35
    entries[3, 9] = b39
    entries[3, 11] = -b3_11
    entries[5, 9] = b3_11
    entries[5, 5] = entries[11, 11] = b55
    entries[5, 11] = b5_11
    return _symmetric(entries)


def lumped_mass(section: Section, density: float, length: float | np.ndarray) -> np.ndarray:
    """Local 12×12 diagonal mass (MASS_MECA_DIAG); array lengths give a stack."""
    s, L, rho = section, np.asarray(length, dtype=np.float64), density
    half = rho * s.A * L / 2.0
    c = np.minimum(rho * s.A * L ** 3 / 105.0, rho * s.A * L ** 2 / 48.0)
    diagonal = (half, half, half, rho * L * (s.IY + s.IZ) / 2.0,
                c + 2.0 * rho * s.IY * L / 15.0, c + 2.0 * rho * s.IZ * L / 15.0)
    return _symmetric({(i + 1 + 6 * node, i + 1 + 6 * node): value
                       for node in (0, 1) for i, value in enumerate(diagonal)})


def bar_stiffness(area: float, young: float, length: float | np.ndarray) -> np.ndarray:
    """Local 6×6 bar stiffness on (u1 v1 w1 u2 v2 w2): axial only (elements.md §3)."""
    axial = young * area / np.asarray(length, dtype=np.float64)
    return _symmetric({(1, 1): axial, (4, 4): axial, (1, 4): -axial}, size=6)


def bar_consistent_mass(area: float, density: float, length: float | np.ndarray) -> np.ndarray:
    eye = np.eye(3)
    pattern = np.block([[2 * eye, eye], [eye, 2 * eye]]) / 6.0
    return rho_a_l(area, density, length)[..., None, None] * pattern


def bar_lumped_mass(area: float, density: float, length: float | np.ndarray) -> np.ndarray:
    return rho_a_l(area, density, length)[..., None, None] / 2.0 * np.eye(6)


def rho_a_l(area: float, density: float, length: float | np.ndarray) -> np.ndarray:
    return density * area * np.asarray(length, dtype=np.float64)
