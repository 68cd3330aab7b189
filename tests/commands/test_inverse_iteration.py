"""MODE_ITER_INV AJUSTE re-runs the reference's secant and inverse iteration
(inverse_iteration.py): the pieces against closed forms, and a chain whose middle mode the
chain leaves contaminated, against the contamination of four inverse iterations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.structure import context as make_context
from support.structure import dis_t, mesh, run

from ressort.commands import inverse_iteration as ii

K, M = 2.0e4, 20.0  # springs and masses of the chain: ω² = (k/m)(2 − √2, 2, 2 + √2)
LAMBDA = (K / M) * np.array([2.0 - math.sqrt(2.0), 2.0, 2.0 + math.sqrt(2.0)])
BOUNDS_HZ = (3.8, 7.0, 9.3)


def lcg(count: int, seed: int = 526815) -> np.ndarray:
    """The Park–Miller generator in integers: s ← 16807 s mod (2³¹ − 1), r = s / 2³¹."""
    out = []
    for _ in range(count):
        seed = (16807 * seed) % 2147483647
        out.append(seed / 2147483648.0)
    return np.asarray(out)


def test_ggubs_is_the_park_miller_sequence():
    np.testing.assert_array_equal(ii.ggubs(500), lcg(500))


def test_reference_numbering_interleaves_two_multipliers_per_blocked_dof():
    dofs = [(0, "DX"), (0, "DY"), (0, "DZ"), (1, "DX"), (1, "DY"), (1, "DZ"), (2, "DX")]
    blocked = np.array([True, True, True, False, True, True, False])
    count, positions = ii.reference_positions(dofs, blocked)
    # node 0: 3 + 3 dofs + 3; node 1: 2 + 3 dofs + 2; node 2: its dof alone
    assert positions.tolist() == [3, 4, 5, 11, 12, 13, 16]
    assert count == 17


def _band() -> list[float]:
    return [(2.0 * math.pi * f) ** 2 for f in BOUNDS_HZ]


def test_a_trial_on_an_eigenvalue_hands_on_one_percent_more():
    shifts = ii.ajuste_shifts(LAMBDA, _band(), ii.Settings())
    assert sorted(shifts) == [0, 1, 2]
    # λ₂ = 2 k/m: the secant's fourth trial lands on it (4e-12), which is singular
    assert shifts[1].singular
    assert shifts[1].value == pytest.approx(1.01 * LAMBDA[1], rel=1e-9)
    for rank in (0, 2):  # the others stop on PREC_AJUSTE, far closer than 1 %
        assert not shifts[rank].singular
        assert abs(shifts[rank].value - LAMBDA[rank]) < 1e-4 * LAMBDA[rank]
    # with more decimals allowed, nothing is singular and the secant converges on λ₂
    loose = ii.ajuste_shifts(LAMBDA, _band(), ii.Settings(nprec=12))
    assert not any(shift.singular for shift in loose.values())
    assert loose[1].value == pytest.approx(LAMBDA[1], rel=1e-9)


def test_tied_eigenvalues_are_not_re_run():
    tied = np.array([1.0, 4.0, 4.0, 9.0])
    assert ii.ajuste_shifts(tied, [0.5, 10.0], ii.Settings(nmax_iter_separe=3)) is None


def test_inverse_iteration_against_its_closed_form():
    """On K = diag(λ), M = I, n iterations from x₀ give x ∝ x₀ / (λ − σ)ⁿ."""
    lam = np.array([1.0, 2.0, 3.5])
    x0 = np.array([0.3, 0.5, 0.7])
    shift = 2.04  # 4 % from λ₂: (0.04/1)⁴ = 2.6e-6 of the neighbours after four passes
    x = ii.inverse_iteration(np.diag(lam), np.eye(3), shift, x0, x0, ii.Settings())
    for n in range(1, 31):
        expected = x0 / (lam - shift) ** n
        if np.allclose(x / x[1], expected / expected[1], rtol=1e-12, atol=0.0):
            break
    else:
        pytest.fail("the iterate is no power of the shifted inverse")
    # the stopping test |1 − |x̂ₙ₋₁ᵀ xₙ / xₙᵀ xₙ|| < 1e-5 is met at the fourth pass here
    assert n == 4


@pytest.fixture(scope="module")
def chain():
    """N1 … N5 along X, four springs k, masses m at N2 … N4, N1 and N5 clamped, DY and DZ
    blocked: sdld103a's chain with values of our own (the same spectrum)."""
    ctx = make_context()
    grid = mesh([(float(i), 0.0, 0.0) for i in range(5)],
                segments=((0, 1), (1, 2), (2, 3), (3, 4)))
    model = dis_t(grid, ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1", "S2", "S3", "S4"), "CARA": "K_T_D_L", "VALE": (K, 0.0, K)},
        {"MAILLE": ("P2", "P3", "P4"), "CARA": "M_T_D_N", "VALE": (M,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"NOEUD": ("N1", "N5"), "DX": 0.0, "DY": 0.0, "DZ": 0.0},
        {"NOEUD": ("N2", "N3", "N4"), "DY": 0.0, "DZ": 0.0}])
    rigidity = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CARA_ELEM=cara,
                   CHARGE=(load,))
    masses = run("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA", MODELE=model, CARA_ELEM=cara,
                 CHARGE=(load,))
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(rigidity,))
    stiffness = run("ASSE_MATRICE", ctx, MATR_ELEM=rigidity, NUME_DDL=numbering)
    mass = run("ASSE_MATRICE", ctx, MATR_ELEM=masses, NUME_DDL=numbering)
    return ctx, stiffness, mass


def _dx(basis, stiffness) -> np.ndarray:
    numbering = stiffness.numbering
    rows = [numbering.index(n, "DX") for n in (1, 2, 3)]
    return basis.shapes[rows]


def test_the_middle_mode_keeps_four_iterations_of_its_neighbours(chain):
    ctx, stiffness, mass = chain
    basis = run("MODE_ITER_INV", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "AJUSTE", "FREQ": BOUNDS_HZ}])
    np.testing.assert_allclose(basis.omega2, LAMBDA, rtol=1e-12)
    shapes = _dx(basis, stiffness)
    exact = np.array([[1.0, math.sqrt(2.0), 1.0], [1.0, 0.0, -1.0],
                      [1.0, -math.sqrt(2.0), 1.0]]).T / math.sqrt(4.0 * M)  # M-normed
    # expected: x₀ = the generator at DX of N2, N3, N4 (equations 11, 18, 25), c = Φᵀ M x₀,
    # σ = 1.01 λ₂, four iterations: mode 2 = φ₂ + Σ_k (c_k / c₂) (μ₂ / μ_k)⁴ φ_k
    x0 = lcg(39)[[11, 18, 25]]
    c = exact.T @ (M * x0)
    mu = LAMBDA - 1.01 * LAMBDA[1]
    eps = (c / c[1]) * (mu[1] / mu) ** 4
    coordinates = exact.T @ (M * shapes)  # each mode on the exact ones
    middle = coordinates[:, 1] / coordinates[1, 1]
    np.testing.assert_allclose(middle[[0, 2]], eps[[0, 2]], rtol=1e-6)
    assert 1e-8 < abs(middle[0]) < 1e-6 and 1e-8 < abs(middle[2]) < 1e-6
    for j in (0, 2):  # the other two are exact to round-off
        others = coordinates[:, j] / coordinates[j, j]
        assert np.abs(np.delete(others, j)).max() < 1e-13


def test_rayleigh_shifts_leave_exact_modes(chain):
    ctx, stiffness, mass = chain
    basis = run("MODE_ITER_INV", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "AJUSTE", "FREQ": BOUNDS_HZ}],
                CALC_MODE=[{"OPTION": "RAYLEIGH"}])
    shapes = _dx(basis, stiffness)
    middle = shapes[:, 1] / shapes[0, 1]
    np.testing.assert_allclose(middle, [1.0, 0.0, -1.0], atol=1e-13)
