"""Gyroscopic matrices (ressort.elements.gyroscopic): the Euler beam's G against the
kinetic-energy integral of its Hermite shape functions, antisymmetry, the Timoshenko shear
reading α_inv = 2/(AY + AZ), and the RIGI_GYRO layout the reference assembles."""

from __future__ import annotations

import numpy as np

from ressort.elements import gyroscopic
from ressort.elements.sections import Section

RHO, NU = 7800.0, 0.3
DISC = Section(A=np.pi * 0.05 ** 2, IY=np.pi * 0.05 ** 4 / 4, IZ=np.pi * 0.05 ** 4 / 4,
               JX=np.pi * 0.05 ** 4 / 2, AY=1.16667, AZ=1.16667)


def _rotation_rows(x: float, length: float) -> tuple[np.ndarray, np.ndarray]:
    """θy(x) and θz(x) as rows over the 12 local dofs, from the cubic Hermite shapes of v
    (dofs v, θz) and w (dofs w, θy), with θz = v' and θy = −w'."""
    xi = x / length
    d1 = (-6 * xi + 6 * xi ** 2) / length
    d2 = 1 - 4 * xi + 3 * xi ** 2
    d3 = (6 * xi - 6 * xi ** 2) / length
    d4 = -2 * xi + 3 * xi ** 2
    theta_z = np.zeros(12)
    theta_z[[1, 5, 7, 11]] = (d1, d2, d3, d4)  # v = N1 v1 + N2 θz1 + N3 v2 + N4 θz2
    theta_y = np.zeros(12)
    theta_y[[2, 4, 8, 10]] = (-d1, d2, -d3, d4)  # w = N1 w1 − N2 θy1 + N3 w2 − N4 θy2
    return theta_y, theta_z


def _energy_gyroscopic(polar: float, length: float) -> np.ndarray:
    """G = ρ I_p ∫ (Nθyᵀ Nθz − Nθzᵀ Nθy) dx, by 4-point Gauss (exact for these quadratics)."""
    points, weights = np.polynomial.legendre.leggauss(4)
    g = np.zeros((12, 12))
    for p, w in zip(points, weights, strict=True):
        theta_y, theta_z = _rotation_rows(0.5 * length * (p + 1), length)
        g += 0.5 * length * w * (np.outer(theta_y, theta_z) - np.outer(theta_z, theta_y))
    return RHO * polar * g


def test_euler_beam_gyroscopic_matrix_is_the_kinetic_energy_integral():
    length = 0.37
    g = gyroscopic.beam_gyroscopic(DISC.euler(), RHO, NU, length, timoshenko=False)[0]
    expected = _energy_gyroscopic(DISC.IY + DISC.IZ, length)
    np.testing.assert_allclose(g, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())
    # the disc's sign: G(θy, θz) > 0 on a node, as on a DIS_TR disc
    assert g[4, 5] > 0 and gyroscopic.disc_gyroscopic(2.0)[4, 5] == 2.0


def test_timoshenko_gyroscopic_matrix_is_antisymmetric_and_reads_the_shear_as_2_over_sum():
    length = 0.2
    g = gyroscopic.beam_gyroscopic(DISC, RHO, NU, length, timoshenko=True)[0]
    np.testing.assert_array_equal(g, -g.T)
    polar = DISC.IY + DISC.IZ
    phi = 12 * polar * (2 / (DISC.AY + DISC.AZ)) * (1 + NU) / (DISC.A * length ** 2)
    c = RHO * polar / (30 * length * (1 + phi) ** 2)
    assert abs(g[4, 5] - (4 + 5 * phi + 10 * phi ** 2) * c * length ** 2) < 1e-15 * abs(g[4, 5])
    # a slender element tends to the Euler matrix (φ → 0 like 1/L²)
    long = 40.0
    slender = gyroscopic.beam_gyroscopic(DISC, RHO, NU, long, timoshenko=True)[0]
    euler = _energy_gyroscopic(polar, long)
    np.testing.assert_allclose(slender, euler, atol=1e-3 * np.abs(euler).max())


def test_a_stack_of_lengths_gives_one_matrix_each():
    stack = gyroscopic.beam_gyroscopic(DISC, RHO, NU, np.array([0.1, 0.3]), timoshenko=True)
    assert stack.shape == (2, 12, 12)
    np.testing.assert_array_equal(
        stack[1], gyroscopic.beam_gyroscopic(DISC, RHO, NU, 0.3, timoshenko=True)[0])


def test_rigi_gyro_has_the_reference_layout():
    """The reference's column slip (6·j + i) and its transposed assembly: rows {2, 4, 5, 7}
    × columns {3, 5, 9, 11} (1-based) and no other entry; the disc's single (θz, θy)."""
    k = gyroscopic.beam_rigi_gyro(DISC, RHO, NU, 0.25, timoshenko=True)[0]
    rows, columns = np.nonzero(k)
    assert set(rows + 1) == {2, 4, 5, 7} and set(columns + 1) == {3, 5, 9, 11}
    f = 12 * (DISC.IY + DISC.IZ) * (2 / (DISC.AY + DISC.AZ)) * (1 + NU) / (DISC.A * 0.25 ** 2)
    c = RHO * (DISC.IY + DISC.IZ) / (30 * 0.25 * (1 + f) ** 2)
    assert abs(k[1, 2] + 36 * c) < 1e-12 * 36 * c  # intended (3, 2) = −36c, transposed
    disc = gyroscopic.disc_rigi_gyro(0.7)
    assert disc[5, 4] == 0.7 and np.count_nonzero(disc) == 1
