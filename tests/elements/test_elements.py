"""Element layer (engine/elements): sections, frames and beam matrices against closed
forms and the worked values of elements.md."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ressort.elements import ElementError, beam, frames, sections

E, NU, RHO = 2.0e11, 0.3, 7800.0


@pytest.mark.parametrize(("values", "area", "inertia", "torsion"), [
    ({"H": 0.02}, 4.0e-4, 1.333333e-8, 2.253333e-8),
    ({"H": 0.014}, 0.014 ** 2, 0.014 ** 4 / 12, 5.410253e-9),
    ({"H": 1.0}, 1.0, 1.0 / 12, 0.1408333),
])
def test_full_rectangle_worked_values(values, area, inertia, torsion):
    s = sections.rectangle(values)
    assert s.A == pytest.approx(area, rel=1e-12)
    assert s.IY == pytest.approx(inertia, rel=1e-6) and s.IZ == pytest.approx(inertia, rel=1e-6)
    assert s.JX == pytest.approx(torsion, rel=1e-6)
    assert (s.AY, s.AZ) == (1.2, 1.2)
    assert sections.rectangle(values, timoshenko=False).AY == 0.0


def test_rectangle_sides_and_the_larger_half_side_in_torsion():
    s = sections.rectangle({"HY": 0.2, "HZ": 0.1})
    assert s.IY == pytest.approx(0.2 * 0.1 ** 3 / 12, rel=1e-14)  # about y: HY·HZ³/12
    assert s.IZ == pytest.approx(0.1 * 0.2 ** 3 / 12, rel=1e-14)
    a, b = 0.1, 0.05
    torsion = a * b ** 3 * (16 / 3 - 3.36 * b / a * (1 - b ** 4 / (12 * a ** 4)))
    assert s.JX == pytest.approx(torsion)
    assert sections.rectangle({"HY": 0.1, "HZ": 0.2}).JX == pytest.approx(s.JX, rel=1e-14)


@pytest.mark.parametrize(("values", "area", "inertia", "torsion", "shear"), [
    ({"R": 0.1}, 3.1415927e-2, 7.8539816e-5, 1.5707963e-4, 1.16667),
    ({"R": 0.1, "EP": 0.01}, 5.9690260e-3, 2.7009843e-5, 5.4019686e-5, 1.99081),
])
def test_circle_worked_values(values, area, inertia, torsion, shear):
    s = sections.circle(values)
    assert s.A == pytest.approx(area, rel=1e-7)
    assert s.IY == pytest.approx(inertia, rel=1e-7) and s.IZ == s.IY
    assert s.JX == pytest.approx(torsion, rel=1e-7)
    assert s.AY == pytest.approx(shear, rel=1e-12) and s.AZ == s.AY


def test_circle_shear_coefficient_is_interpolated_linearly():
    s = sections.circle({"R": 1.111e-2, "EP": 1.27e-3})
    assert s.AY == pytest.approx(1.986376, abs=5e-7)
    assert sections.circle({"R": 1.0}).AY == 1.16667  # exactly the table value, not 7/6


@pytest.mark.parametrize("values", [{"R": 0.0}, {"R": -1.0}, {"R": 0.1, "EP": 0.2},
                                    {"R": 0.1, "EP": 0.0}])
def test_impossible_circles(values):
    with pytest.raises(ElementError):
        sections.circle(values)


@pytest.mark.parametrize("values", [{"H": 0.0}, {"HY": 0.1, "HZ": -0.1},
                                    {"H": 0.1, "EP": 0.06}])
def test_impossible_rectangles(values):
    with pytest.raises(ElementError):
        sections.rectangle(values)


def test_hollow_rectangle_uses_the_thin_walled_torsion_and_the_shear_table():
    s = sections.rectangle({"H": 0.1, "EP": 0.01})
    assert s.A == pytest.approx(0.1 ** 2 - 0.08 ** 2, rel=1e-12)
    expected = 2 * 0.01 * 0.01 * 0.09 ** 2 * 0.09 ** 2 / (0.1 * 0.01 * 2 - 2e-4)
    assert s.JX == pytest.approx(expected, rel=1e-12)
    # inner/outer = 0.8 both ways: table entry (0.8, 0.8)
    assert s.AY == pytest.approx(2.25238, rel=1e-12) and s.AZ == s.AY


def test_general_section_needs_its_four_values():
    with pytest.raises(ElementError):
        sections.general({"A": 1.0, "IY": 1.0, "IZ": 1.0})
    s = sections.general({"A": 1.0, "IY": 2.0, "IZ": 3.0, "JX": 4.0, "AY": 1.5, "AZ": 1.4})
    assert s.euler().AY == 0.0 and s.AZ == 1.4


def test_default_frames_of_the_spec_examples():
    along_y = frames.rotation(*frames.axis_angles(np.zeros(3), np.array([0.0, 2.0, 0.0])))
    np.testing.assert_allclose(along_y, [[0, 1, 0], [-1, 0, 0], [0, 0, 1]], atol=1e-15)
    vertical = frames.rotation(*frames.axis_angles(np.zeros(3), np.array([0.0, 0.0, 1.0])))
    np.testing.assert_allclose(vertical, [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-15)
    assert frames.axis_angles(np.ones(3), np.ones(3)) is None
    p = frames.rotation(0.3, -0.7, 1.1)
    np.testing.assert_allclose(p @ p.T, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(np.cross(p[0], p[1]), p[2], atol=1e-15)


def test_vect_y_roll_puts_local_y_along_the_vector():
    alpha, beta, _ = frames.axis_angles(np.zeros(3), np.array([1.0, 0.0, 0.0]))
    gamma = frames.roll_from_vector(alpha, beta, (0.0, 1.0, 1.0))
    p = frames.rotation(alpha, beta, gamma)
    np.testing.assert_allclose(p[1], [0, 1 / math.sqrt(2), 1 / math.sqrt(2)], atol=1e-15)


def _rigid_motions(length: float) -> np.ndarray:
    """Columns: 3 translations and 3 small rotations of a beam from 0 to (L, 0, 0)."""
    motions = np.zeros((12, 6))
    for node, x in ((0, 0.0), (1, length)):
        base = 6 * node
        for d in range(3):
            motions[base + d, d] = 1.0
            motions[base + 3 + d, 3 + d] = 1.0
        motions[base + 1, 5] = x  # rotation about z: v = θz x
        motions[base + 2, 4] = -x  # rotation about y: w = −θy x
    return motions


@pytest.mark.parametrize("timoshenko", [False, True])
def test_beam_stiffness_has_exactly_the_six_rigid_motions(timoshenko):
    section = sections.rectangle({"HY": 0.05, "HZ": 0.03}, timoshenko)
    k = beam.stiffness(section, E, NU, 0.7)
    np.testing.assert_allclose(k, k.T, rtol=0, atol=0)
    assert np.abs(k @ _rigid_motions(0.7)).max() < 1e-6 * np.abs(k).max()
    assert np.sum(np.linalg.eigvalsh(k) > 1e-8 * np.abs(k).max()) == 6


def test_timoshenko_element_gives_the_exact_cantilever_tip_deflection():
    section = sections.rectangle({"HY": 0.05, "HZ": 0.03})
    length, force = 0.4, 1000.0
    k = beam.stiffness(section, E, NU, length)
    free = np.arange(6, 12)
    load = np.zeros(6)
    load[1] = force  # v at node 2
    tip = np.linalg.solve(k[np.ix_(free, free)], load)[1]
    g = beam.shear_modulus(E, NU)
    exact = (force * length ** 3 / (3 * E * section.IZ)
             + force * length * section.AY / (g * section.A))
    assert tip == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("timoshenko", [False, True])
def test_consistent_mass_carries_the_element_mass_in_every_direction(timoshenko):
    section = sections.circle({"R": 0.02}, timoshenko)
    m = beam.consistent_mass(section, E, NU, RHO, 0.5)
    total = RHO * section.A * 0.5
    for d in range(3):
        e = np.zeros(12)
        e[[d, 6 + d]] = 1.0
        assert e @ m @ e == pytest.approx(total, rel=1e-12)
    assert np.linalg.eigvalsh(m).min() > 0.0
    polar = RHO * 0.5 * (section.IY + section.IZ)
    assert m[3, 3] == pytest.approx(polar / 3) and m[3, 9] == pytest.approx(polar / 6)


def test_euler_mass_is_the_classical_cubic_one():
    section = sections.circle({"R": 0.02}, timoshenko=False)
    length = 0.5
    m = beam.consistent_mass(section, E, NU, RHO, length)
    mass = RHO * section.A * length
    assert m[1, 1] == pytest.approx(13 / 35 * mass)
    assert m[1, 5] == pytest.approx(11 * length / 210 * mass)
    assert m[1, 11] == pytest.approx(-13 * length / 420 * mass)
    assert m[5, 11] == pytest.approx(-length ** 2 / 140 * mass)
    assert m[2, 4] == pytest.approx(-11 * length / 210 * mass)  # xz plane sign


def test_lumped_mass_keeps_the_reference_non_homogeneous_minimum():
    section = sections.circle({"R": 0.02}, timoshenko=False)
    short = beam.lumped_mass(section, RHO, 1.0)
    long = beam.lumped_mass(section, RHO, 3.0)
    rho_a = RHO * section.A
    assert short[5, 5] == pytest.approx(rho_a / 105 + 2 * RHO * section.IZ / 15)
    assert long[5, 5] == pytest.approx(rho_a * 9 / 48 + 2 * RHO * section.IZ * 3 / 15)
    assert np.count_nonzero(long - np.diag(np.diag(long))) == 0


def test_bar_matrices():
    k = beam.bar_stiffness(2e-4, E, 2.0)
    assert k[0, 0] == E * 2e-4 / 2.0 and k[0, 3] == -k[0, 0] and np.count_nonzero(k) == 4
    m = beam.bar_consistent_mass(2e-4, RHO, 2.0)
    assert m.sum() == pytest.approx(3 * RHO * 2e-4 * 2.0)
    assert beam.bar_lumped_mass(2e-4, RHO, 2.0).sum() == pytest.approx(3 * RHO * 4e-4)
