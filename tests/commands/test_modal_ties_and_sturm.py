"""Tied eigenvalues, singular stiffness, Sturm counts and MODE_RIGIDE, against hand
computations (closed forms) and numpy's eigvalsh."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse
from support.structure import assembled, codes, context, dis_t, mesh, run

from ressort.base.diagnostics import DeckError
from ressort.commands import eigen, sturm, tied_modes

TWO_PI = 2.0 * np.pi


def _bank(frequencies, masses, ctx):
    """Independent oscillators along X (DY, DZ blocked): node i, mass m_i, spring to
    ground (2π f_i)² m_i."""
    model = dis_t(mesh([(float(i), 0.0, 0.0) for i in range(len(frequencies))]), ctx)
    discret = []
    for i, (f, m) in enumerate(zip(frequencies, masses, strict=True)):
        discret.append({"MAILLE": (f"P{i + 1}",), "CARA": "K_T_D_N",
                        "VALE": ((TWO_PI * f) ** 2 * m, 1.0, 1.0)})
        discret.append({"MAILLE": (f"P{i + 1}",), "CARA": "M_T_D_N", "VALE": (m,)})
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=discret)
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    return stiffness, mass


def _free_chain(k1, k2, masses, ctx):
    """N1 -k1- N2 -k2- N3 along X, nothing to ground: one rigid-body mode."""
    model = dis_t(mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0)],
                       segments=((0, 1), (1, 2))), ctx)
    discret = [{"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (k1, 0.0, 0.0)},
               {"MAILLE": ("S2",), "CARA": "K_T_D_L", "VALE": (k2, 0.0, 0.0)}]
    discret += [{"MAILLE": (f"P{i + 1}",), "CARA": "M_T_D_N", "VALE": (m,)}
                for i, m in enumerate(masses)]
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=discret)
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    return stiffness, mass


def _modes(stiffness, mass, ctx, method="JACOBI", **extra):
    calc_freq = extra.pop("CALC_FREQ", {})
    return run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, METHODE=method,
               CALC_FREQ=[calc_freq] if calc_freq else [], **extra)


def _dx(modes, count):
    """The DX components (one node after another: DX DY DZ per node)."""
    return modes.shapes[0::3][:count]


# ------------------------------------------------------------------------- tied groups

def test_a_tied_pair_starts_from_the_mass_diagonal():
    """Masses 2 and 5, both at 3 Hz: the eigenspace is the plane. First vector ∝ diag(M) =
    (2, 5) → (0.4, 1); second M-orthogonal to it: 2·2·x1 + 5·5·x2 = 0 → (1, −4/25)."""
    ctx = context()
    stiffness, mass = _bank([3.0, 3.0], [2.0, 5.0], ctx)
    modes = _modes(stiffness, mass, ctx, CALC_FREQ={"OPTION": "BANDE", "FREQ": (1.0, 10.0)})
    np.testing.assert_allclose(modes.frequencies, [3.0, 3.0], rtol=1e-12)
    np.testing.assert_allclose(_dx(modes, 2)[:, 0], [0.4, 1.0], rtol=1e-12)
    np.testing.assert_allclose(_dx(modes, 2)[:, 1], [1.0, -4.0 / 25.0], rtol=1e-12)
    np.testing.assert_allclose(modes.parameter("MASS_GENE", 1), 2 * 0.16 + 5.0, rtol=1e-12)


def test_equal_oscillators_give_the_sum_and_difference_modes():
    """Two equal masses (the sdnd112a situation): (1, 1) then (1, −1), whatever METHODE."""
    for method in ("JACOBI", "SORENSEN", "TRI_DIAG", "QZ"):
        ctx = context()
        stiffness, mass = _bank([10.0, 10.0], [25.0, 25.0], ctx)
        modes = _modes(stiffness, mass, ctx, method=method)
        np.testing.assert_allclose(_dx(modes, 2), [[1.0, 1.0], [1.0, -1.0]], atol=1e-12)


def test_a_tied_triple_is_completed_by_unit_vectors_in_dof_order():
    """Three equal oscillators, M = I: u = (1, 1, 1); then e1 − (e1·û)û ∝ (2, −1, −1) →
    (1, −½, −½); then e2 without û and that vector ∝ (0, 1, −1)."""
    ctx = context()
    stiffness, mass = _bank([4.0, 4.0, 4.0], [1.0, 1.0, 1.0], ctx)
    modes = _modes(stiffness, mass, ctx)
    np.testing.assert_allclose(_dx(modes, 3), [[1.0, 1.0, 0.0], [1.0, -0.5, 1.0],
                                               [1.0, -0.5, -1.0]], atol=1e-12)


def test_nearly_equal_frequencies_keep_their_own_vectors():
    """A gap of 1e-7 relative is resolved by the solver: the modes stay the unit vectors."""
    ctx = context()
    stiffness, mass = _bank([5.0, 5.0 * (1.0 + 1e-7)], [1.0, 1.0], ctx)
    modes = _modes(stiffness, mass, ctx)
    np.testing.assert_allclose(np.abs(_dx(modes, 2)), np.eye(2), atol=1e-6)


def test_the_shift_invert_path_gives_the_same_tied_basis():
    """The sparse solver (large models) orients tied groups by the same rule."""
    ctx = context()
    frequencies, masses = [1.0, 3.0, 3.0, 7.0, 9.0, 11.0], [1.0, 2.0, 5.0, 1.0, 1.0, 1.0]
    k = scipy.sparse.diags([(TWO_PI * f) ** 2 * m for f, m in zip(frequencies, masses,
                                                                   strict=True)]).tocsr()
    m = scipy.sparse.diags(masses).tocsr()
    start = m @ m.diagonal()
    spectrum = eigen.shifted_spectrum(k, m, 0.0, 4, ctx, "test", start)
    pair = spectrum.vectors[1:3, 1:3]
    pair = pair / pair[np.abs(pair).argmax(axis=0), [0, 1]]
    np.testing.assert_allclose(pair, [[0.4, 1.0], [1.0, -0.16]], rtol=1e-10)


def test_tie_detection_follows_the_solver_resolution():
    omega2 = np.array([1.0, 2.0, 2.0 * (1 + 1e-14), 2.0 * (1 + 1e-6), 5.0])
    assert tied_modes.tied_groups(omega2, 0.0) == [(1, 3)]
    assert tied_modes.tied_groups(np.array([1e-14, -2e-14, 3.0]), -1.0, rigid=1e-12) \
        == [(0, 2)]
    assert tied_modes.tied_groups(np.array([1.0]), 0.0) == []


# -------------------------------------------------------------------- singular stiffness

def test_a_free_chain_with_a_stiff_link_keeps_its_low_mode_exact():
    """m = 1, k1 = 1, k2 = 1e8, free-free: ω² = 0, and ω²_± = (k1 + k2 ± √(k1² − k1k2 +
    k2²)); the low one from the product ω²_+ ω²_- = 3 k1 k2 (no cancellation). The low
    one is fixed by K's entries only to ε·k2 ≈ 2e-8 absolute (1e-8 relative)."""
    ctx = context()
    k1, k2 = 1.0, 1.0e8
    stiffness, mass = _free_chain(k1, k2, [1.0, 1.0, 1.0], ctx)
    modes = _modes(stiffness, mass, ctx, method="SORENSEN",
                   CALC_FREQ={"OPTION": "PLUS_PETITE", "NMAX_FREQ": 3})
    high = k1 + k2 + np.sqrt(k1 * k1 - k1 * k2 + k2 * k2)
    assert modes.omega2[0] == 0.0
    assert modes.omega2[1] == pytest.approx(3.0 * k1 * k2 / high, rel=1e-8)
    assert modes.omega2[2] == pytest.approx(high, rel=1e-7)  # ε ω²/s: high modes lose
    np.testing.assert_allclose(_dx(modes, 3)[:, 0], [1.0, 1.0, 1.0], rtol=1e-8)


def test_a_singular_stiffness_keeps_well_separated_modes_to_round_off():
    """Two free masses (1 and 1) on a spring of 4 along X and 9 along Y: ω² = 8 and 18
    exactly, with a rigid mode in each direction. A shift far below them (s ≪ 8) would
    cost ε·ω⁴/s; the second solve about the lowest flexible mode keeps them to ~ε."""
    ctx = context()
    model = dis_t(mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)], segments=((0, 1),)), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (4.0, 9.0, 0.0)},
        {"MAILLE": ("P1", "P2"), "CARA": "M_T_D_N", "VALE": (1.0,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[{"TOUT": "OUI", "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    modes = _modes(stiffness, mass, ctx, CALC_FREQ={"OPTION": "PLUS_PETITE", "NMAX_FREQ": 4})
    np.testing.assert_allclose(modes.omega2[2:], [8.0, 18.0], rtol=1e-13)


def test_no_stiffness_at_all_gives_only_rigid_modes():
    """K = 0 (a free mass held by nothing but chocs): every mode is rigid, ω² = 0."""
    ctx = context()
    model = dis_t(mesh([(0.0, 0.0, 0.0)]), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (3.0,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[{"TOUT": "OUI", "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    modes = _modes(stiffness, mass, ctx, CALC_FREQ={"OPTION": "PLUS_PETITE", "NMAX_FREQ": 2})
    np.testing.assert_array_equal(modes.omega2, [0.0, 0.0])
    np.testing.assert_allclose(modes.shapes, [[1, 0], [0, 1], [0, 0]], atol=1e-15)


def test_rigid_modes_of_two_free_directions_are_the_translations():
    """A free body moving along X and Y: the rigid group is DX then DY (unit vectors in
    dof order), not a mixture."""
    ctx = context()
    model = dis_t(mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)], segments=((0, 1),)), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (4.0, 9.0, 0.0)},
        {"MAILLE": ("P1", "P2"), "CARA": "M_T_D_N", "VALE": (1.0,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[{"TOUT": "OUI", "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    modes = _modes(stiffness, mass, ctx, method="TRI_DIAG", OPTION="MODE_RIGIDE",
                   CALC_FREQ={"OPTION": "PLUS_PETITE", "NMAX_FREQ": 4})
    np.testing.assert_array_equal(modes.omega2[:2], [0.0, 0.0])
    np.testing.assert_allclose(modes.omega2[2:], [8.0, 18.0], rtol=1e-12)
    np.testing.assert_allclose(modes.shapes[:, 0], [1, 0, 0, 1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(modes.shapes[:, 1], [0, 1, 0, 0, 1, 0], atol=1e-12)


# ------------------------------------------------------------------------ Sturm counts

def test_inertia_counts_the_eigenvalues_below_the_shift():
    rng = np.random.default_rng(7)
    a = rng.normal(size=(12, 12))
    k = a @ a.T + 12 * np.eye(12)
    b = rng.normal(size=(12, 12))
    m = b @ b.T + np.eye(12)
    values = np.sort(np.linalg.eigvals(np.linalg.solve(m, k)).real)
    for sigma in np.concatenate(([0.0, -1.0], 0.5 * (values[:-1] + values[1:]),
                                 [2 * values[-1]])):
        found = sturm.inertia(scipy.sparse.csr_matrix(k), scipy.sparse.csr_matrix(m), sigma)
        assert found.negative == int((values < sigma).sum()) and not found.singular
        shifted = np.linalg.eigvalsh(k - sigma * m)
        assert found.negative == int((shifted < 0).sum())


def test_a_shift_on_an_eigenvalue_is_singular():
    """K = 1e6 [[2, −1], [−1, 2]], M = I: eigenvalues 1e6 and 3e6. At σ = 1e6 (1 + 1e-10)
    the second pivot is ≈ −2e-4 against a diagonal term of 1e6: 10 digits lost (> NPREC 8);
    at 1e6 (1 + 1e-6) only 6. A pivot is judged against its own diagonal term, so an
    uncoupled dof is only singular when exactly zero."""
    k = scipy.sparse.csr_matrix(1e6 * np.array([[2.0, -1.0], [-1.0, 2.0]]))
    m = scipy.sparse.identity(2, format="csr")
    assert sturm.inertia(k, m, 1e6).singular
    assert sturm.inertia(k, m, 1e6 * (1 + 1e-10)).singular
    near = sturm.inertia(k, m, 1e6 * (1 + 1e-6))
    assert not near.singular and near.negative == 1
    assert sturm.inertia(k, m, 1e6, nprec=12).singular
    assert not sturm.inertia(k, m, 1e6 * (1 + 1e-10), nprec=12).singular
    diagonal = scipy.sparse.diags([4.0, 9.0]).tocsr()
    assert sturm.inertia(diagonal, m, 9.0).singular
    assert not sturm.inertia(diagonal, m, 9.0 * (1 + 1e-12)).singular


def test_each_pivot_is_judged_against_its_own_diagonal_term():
    """A stiff uncoupled dof (1e12) next to the coupled pair of the test above, at
    σ = 1e6 (1 + 1e-7): the pair's pivot lost 7 digits against its own 1e6 (not singular),
    but 13 against the stiff dof's term — wherever the ordering puts that dof."""
    pair = 1e6 * np.array([[2.0, -1.0], [-1.0, 2.0]])
    for stiff in range(3):
        k = np.zeros((3, 3))
        rest = [i for i in range(3) if i != stiff]
        k[np.ix_(rest, rest)] = pair
        k[stiff, stiff] = 1e12
        found = sturm.inertia(scipy.sparse.csr_matrix(k), scipy.sparse.identity(3, format="csr"),
                              1e6 * (1 + 1e-7))
        assert not found.singular and found.negative == 1


def test_a_band_from_just_above_zero_includes_the_rigid_mode():
    """LC §19.3: σ_min = (2π·1e-3)² on a singular K is declared singular and becomes
    −(2π·SEUIL_FREQ)²; the rigid mode is returned, with the flexible one."""
    ctx = context()
    stiffness, mass = _free_chain(1.0e6, 1.0e6, [1.0, 1.0, 1.0], ctx)
    band = {"OPTION": "BANDE", "FREQ": (1e-3, 200.0)}
    modes = _modes(stiffness, mass, ctx, method="TRI_DIAG", OPTION="MODE_RIGIDE",
                   CALC_FREQ=band, VERI_MODE=[{"STOP_ERREUR": "NON", "STURM": "NON"}],
                   STOP_BANDE_VIDE="NON")
    np.testing.assert_allclose(modes.omega2, [0.0, 1.0e6], rtol=1e-12)
    assert "I-MODES" in codes(ctx)
    ctx = context()
    alone = _modes(stiffness, mass, ctx, CALC_FREQ={"OPTION": "BANDE", "FREQ": (1.0, 200.0)})
    np.testing.assert_allclose(alone.omega2, [1.0e6], rtol=1e-12)


def test_a_singular_upper_bound_moves_up_by_prec_shift():
    """ω² = 4 exactly on the upper bound f = 1/π (σ = 4): declared singular, moved up by
    5 % → the mode at the bound is kept, and counted."""
    k = scipy.sparse.diags([4.0, 9.0]).tocsr()
    m = scipy.sparse.identity(2, format="csr")
    ctx = context()
    sigma, found = sturm.corrected_bound(k, m, 4.0, 1, sturm.ShiftRules(), ctx, "test")
    assert sigma == pytest.approx(4.0 * 1.05) and found.negative == 1


def test_mode_rigide_needs_tri_diag():
    ctx = context()
    stiffness, mass = _bank([3.0], [1.0], ctx)
    with pytest.raises(DeckError) as caught:
        _modes(stiffness, mass, ctx, method="SORENSEN", OPTION="MODE_RIGIDE")
    assert caught.value.diagnostics[0].code == "E-MODES-RIGIDE"


def test_veri_mode_sturm_reports_a_missed_mode(monkeypatch):
    """A solver that missed a mode (simulated: one more eigenvalue counted) is caught by
    STURM='OUI'; STOP_ERREUR='NON' makes it a warning."""
    ctx = context()
    stiffness, mass = _bank([2.0, 6.0], [1.0, 1.0], ctx)
    real = sturm.inertia
    monkeypatch.setattr(sturm, "inertia", lambda k, m, sigma, nprec=8: sturm.Inertia(
        real(k, m, sigma, nprec).negative + (sigma > 1000.0), False))
    with pytest.raises(DeckError) as caught:
        _modes(stiffness, mass, ctx)
    assert caught.value.diagnostics[0].code == "E-MODES-STURM"
    ctx = context()
    _modes(stiffness, mass, ctx, VERI_MODE=[{"STOP_ERREUR": "NON"}])
    assert "W-MODES-STURM" in codes(ctx)
    ctx = context()
    _modes(stiffness, mass, ctx, VERI_MODE=[{"STURM": "NON"}])
    assert "W-MODES-STURM" not in codes(ctx)


def test_a_nearly_singular_stiffness_keeps_every_mode_of_a_definite_mass():
    """Three masses, the middle one held by 1e-12 N/m springs only (sdnd125a of 2020):
    three modes, ω² = k/m for the two outer ones to the coupling's order, ~0 in the
    middle — none is an 'infinite eigenvalue' (the mass is definite)."""
    from support.context import context

    from ressort.commands import eigen

    k = np.array([[1.0e3, -1.0e-12, 0.0], [-1.0e-12, 2.0e-12, -1.0e-12],
                  [0.0, -1.0e-12, 1.0e3]])
    m = np.diag([4.5, 10.0, 3.7])
    spectrum = eigen.dense_spectrum(k, m, context(), "MODE_ITER_SIMULT")
    assert spectrum.available == 3 and len(spectrum.omega2) == 3
    omega2 = np.sort(spectrum.omega2)
    assert omega2[0] == 0.0 or abs(omega2[0]) < 1e-12
    assert omega2[1] == pytest.approx(1.0e3 / 4.5, rel=1e-12)
    assert omega2[2] == pytest.approx(1.0e3 / 3.7, rel=1e-12)


def _shift_used(monkeypatch) -> list[float]:
    used: list[float] = []
    lanczos = eigen._lanczos

    def recording(k, count, m, sigma, inverse):
        used.append(sigma)
        return lanczos(k, count, m, sigma, inverse)

    monkeypatch.setattr(eigen, "_lanczos", recording)
    return used


def test_an_ill_conditioned_definite_k_keeps_the_shift_at_zero(monkeypatch):
    """A stiff link (1e9 N/m) in series with a soft support (1 N/m): K is definite, its
    factorisation loses 9 digits — a singular shift for the Sturm count's NPREC = 8, not
    a rigid-body mode, so the shift-invert stays at 0 (moved below it, the Lanczos of a
    long slender beam took three times the solves)."""
    used = _shift_used(monkeypatch)
    pair = np.array([[1.0e9 + 1.0, -1.0e9], [-1.0e9, 1.0e9]])
    k = scipy.sparse.block_diag([pair, scipy.sparse.diags(np.arange(2.0, 30.0))]).tocsr()
    m = scipy.sparse.identity(30, format="csr")
    assert sturm.inertia(k, m, 0.0).singular  # at NPREC = 8
    spectrum = eigen.shifted_spectrum(k, m, 0.0, 3, context(), "test")
    assert used == [0.0]
    lowest = np.linalg.eigvalsh(k.toarray())[:3]
    np.testing.assert_allclose(spectrum.omega2[:3], lowest, rtol=1e-9)


def test_a_rigid_body_mode_moves_the_shift_below_zero(monkeypatch):
    """A free-free chain: K is singular at 0, the shift-invert starts just below it and
    the rigid mode comes out at zero."""
    used = _shift_used(monkeypatch)
    n = 30
    k = scipy.sparse.diags([-np.ones(n - 1), np.r_[1.0, 2.0 * np.ones(n - 2), 1.0],
                            -np.ones(n - 1)], [-1, 0, 1]).tocsr()
    m = scipy.sparse.identity(n, format="csr")
    spectrum = eigen.shifted_spectrum(k, m, 0.0, 3, context(), "test")
    assert len(used) == 1 and used[0] < 0.0
    assert spectrum.omega2[0] == 0.0
    np.testing.assert_allclose(spectrum.omega2[1:3],
                               [2 - 2 * np.cos(np.pi * j / n) for j in (1, 2)], rtol=1e-9)
