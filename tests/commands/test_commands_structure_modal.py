"""MODE_ITER_SIMULT on discrete systems with closed-form modes (and the seed's pipeline)."""

from __future__ import annotations

import numpy as np
import pytest
from support.structure import (
    assembled,
    chain_structure,
    codes,
    context,
    dis_t,
    mesh,
    run,
    seed_structure,
)

from ressort.base.diagnostics import DeckError

TWO_PI = 2.0 * np.pi


def _modes(stiffness, mass, ctx, **calc_freq):
    return run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
               METHODE="SORENSEN", CALC_FREQ=[calc_freq] if calc_freq else [])


def _bank(frequencies, ctx, masses=None):
    """Independent oscillators along X: node i, mass m_i, spring to ground (2π f_i)² m_i."""
    count = len(frequencies)
    masses = masses or [1.0] * count
    model = dis_t(mesh([(float(i), 0.0, 0.0) for i in range(count)]), ctx)
    discret = []
    for i, (f, m) in enumerate(zip(frequencies, masses, strict=True)):
        discret.append({"MAILLE": (f"P{i + 1}",), "CARA": "K_T_D_N",
                        "VALE": ((TWO_PI * f) ** 2 * m, 1.0, 1.0)})
        discret.append({"MAILLE": (f"P{i + 1}",), "CARA": "M_T_D_N", "VALE": (m,)})
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=discret)
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    return assembled(model, cara, (load,), ctx)


def test_one_dof_mass_spring():
    ctx = context()
    k, m = 3.0e4, 12.0
    model = dis_t(mesh([(0.0, 0.0, 0.0)]), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (k, 5.0, 5.0)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (m,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[{"NOEUD": ("N1",), "DY": 0.0,
                                                              "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    modes = _modes(stiffness, mass, ctx, OPTION="PLUS_PETITE", NMAX_FREQ=10)
    assert modes.n_modes == 1 and "W-MODES-NMAX" in codes(ctx)
    assert modes.parameter("FREQ", 1) == pytest.approx(np.sqrt(k / m) / TWO_PI, rel=1e-12)
    assert modes.parameter("OMEGA2", 1) == pytest.approx(k / m, rel=1e-12)
    assert modes.parameter("MASS_GENE", 1) == pytest.approx(m, rel=1e-12)
    assert modes.parameter("RIGI_GENE", 1) == pytest.approx(k, rel=1e-12)
    np.testing.assert_array_equal(modes.shapes[:, 0], [1.0, 0.0, 0.0])


def test_seed_pipeline_gives_one_mode_at_five_hertz():
    """SDND111: two nodes, K_T_D_N (24674, 1, 1) and M_T_D_N 25 on both, the seed's DDL_IMPO."""
    ctx = context()
    _, model, cara, load = seed_structure(ctx)
    numbering, stiffness, mass = assembled(model, cara, (load,), ctx)
    assert int(numbering.free.sum()) == 1
    modes = _modes(stiffness, mass, ctx, OPTION="CENTRE", NMAX_FREQ=1, FREQ=(0.1,))
    assert modes.n_modes == 1
    expected = np.sqrt(24674.0 / 25.0) / TWO_PI
    assert abs(modes.frequencies[0] / expected - 1.0) < 1e-9
    assert modes.frequencies[0] == pytest.approx(5.0, abs=5e-5)
    assert modes.mass_gene[0] == pytest.approx(25.0, rel=1e-12)
    np.testing.assert_array_equal(modes.shapes[:, 0], [1, 0, 0, 0, 0, 0])
    assert modes.normalisation == "SANS_CMP: LAGR"


def test_two_dof_chain_matches_the_closed_form():
    """Ground -k1- N1(m1) -k2- N2(m2): 2ω⁴ − 6ω² + 3 = 0 for m1=2, m2=1, k1=3, k2=1."""
    ctx = context()
    model, cara, load = chain_structure(ctx)
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    modes = _modes(stiffness, mass, ctx, OPTION="PLUS_PETITE", NMAX_FREQ=2)
    omega2 = np.array([(3 - np.sqrt(3)) / 2, (3 + np.sqrt(3)) / 2])
    np.testing.assert_allclose(modes.omega2, omega2, rtol=1e-12)
    np.testing.assert_allclose(modes.frequencies, np.sqrt(omega2) / TWO_PI, rtol=1e-12)
    ratio = 1.0 / (1.0 - omega2)  # x2 / x1 from the second row
    first = np.array([1.0 / ratio[0], 1.0])  # largest component (x2) set to +1
    second = np.array([1.0, ratio[1]])  # largest component (x1) set to +1
    dx = [0, 3]
    np.testing.assert_allclose(modes.shapes[dx, 0], first, rtol=1e-12)
    np.testing.assert_allclose(modes.shapes[dx, 1], second, rtol=1e-12)
    np.testing.assert_allclose(modes.mass_gene, [2 * first[0] ** 2 + 1, 2 + second[1] ** 2],
                               rtol=1e-12)
    np.testing.assert_allclose(modes.stiffness_gene, modes.omega2 * modes.mass_gene, rtol=1e-12)


def test_plus_petite_centre_bande_and_tout():
    ctx = context()
    _, stiffness, mass = _bank([3.0, 1.0, 5.0, 2.0, 4.0], ctx)
    pick = {
        "PLUS_PETITE": _modes(stiffness, mass, ctx, OPTION="PLUS_PETITE", NMAX_FREQ=3),
        "CENTRE": _modes(stiffness, mass, ctx, OPTION="CENTRE", NMAX_FREQ=2, FREQ=3.9),
        "BANDE": _modes(stiffness, mass, ctx, OPTION="BANDE", FREQ=(2.0, 4.0)),
        "TOUT": _modes(stiffness, mass, ctx, OPTION="TOUT"),
        "PLUS_GRANDE": _modes(stiffness, mass, ctx, OPTION="PLUS_GRANDE", NMAX_FREQ=1),
    }
    expected = {"PLUS_PETITE": [1, 2, 3], "CENTRE": [3, 4], "BANDE": [2, 3, 4],
                "TOUT": [1, 2, 3, 4, 5], "PLUS_GRANDE": [5]}
    for option, modes in pick.items():
        np.testing.assert_allclose(modes.frequencies, expected[option], rtol=1e-12,
                                   err_msg=option)
    # the band edges 2 and 4 are exact modes and are kept; a band ending just below is not
    narrow = _modes(stiffness, mass, ctx, OPTION="BANDE", FREQ=(2.0, 4.0 * (1 - 1e-7)))
    np.testing.assert_allclose(narrow.frequencies, [2, 3], rtol=1e-12)


def test_centre_is_nearest_in_omega_squared():
    """4.51 Hz is nearer 5 Hz than 4 Hz in frequency, but nearer 4 Hz in ω² (the shift)."""
    ctx = context()
    _, stiffness, mass = _bank([4.0, 5.0], ctx)
    modes = _modes(stiffness, mass, ctx, OPTION="CENTRE", NMAX_FREQ=1, FREQ=4.51)
    assert modes.frequencies == pytest.approx([4.0], rel=1e-12)


def test_empty_band_stops_unless_asked_to_go_on():
    ctx = context()
    _, stiffness, mass = _bank([1.0, 2.0], ctx)
    with pytest.raises(DeckError) as caught:
        _modes(stiffness, mass, ctx, OPTION="BANDE", FREQ=(1.2, 1.8))
    assert caught.value.diagnostics[0].code == "E-MODES-EMPTY-BAND"
    empty = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                STOP_BANDE_VIDE="NON", CALC_FREQ=[{"OPTION": "BANDE", "FREQ": (1.2, 1.8)}])
    assert empty.n_modes == 0 and "W-MODES-EMPTY-BAND" in codes(ctx)


def test_a_repeated_eigenvalue_is_never_split():
    ctx = context()
    model = dis_t(mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)]), ctx)
    k = (TWO_PI * 2.0) ** 2
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (k, k, k)},
        {"MAILLE": ("P2",), "CARA": "K_T_D_N", "VALE": (4 * k, 4 * k, 4 * k)},
        {"MAILLE": ("P1", "P2"), "CARA": "M_T_D_N", "VALE": (1.0,)}])
    _, stiffness, mass = assembled(model, cara, (), ctx)
    modes = _modes(stiffness, mass, ctx, OPTION="PLUS_PETITE", NMAX_FREQ=2)
    assert modes.n_modes == 3 and "W-MODES-CLUSTER" in codes(ctx)
    np.testing.assert_allclose(modes.frequencies, [2.0, 2.0, 2.0], rtol=1e-12)
    gram = modes.shapes.T @ mass.values @ modes.shapes
    np.testing.assert_allclose(gram - np.diag(np.diag(gram)), 0.0, atol=1e-12)
    assert np.linalg.matrix_rank(modes.shapes[:3]) == 3  # the whole eigenspace of node 1


def test_rigid_body_mode_has_frequency_zero():
    ctx = context()
    model = dis_t(mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)], segments=((0, 1),)), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (6.0, 0.0, 0.0)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (2.0,)},
        {"MAILLE": ("P2",), "CARA": "M_T_D_N", "VALE": (3.0,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    modes = _modes(stiffness, mass, ctx, OPTION="BANDE", FREQ=(0.0, 10.0))
    assert modes.frequencies[0] == 0.0 and modes.omega2[0] == 0.0
    assert modes.omega2[1] == pytest.approx(6.0 * (1 / 2 + 1 / 3), rel=1e-12)
    np.testing.assert_allclose(modes.shapes[[0, 3], 0], [1.0, 1.0], rtol=1e-12)


def test_massless_dof_is_condensed_out():
    """N1 (mass 4) -k1=2- N2 (no mass) -k2=6- ground: one mode, ω² = k1 k2 / (k1 + k2) / m."""
    ctx = context()
    model = dis_t(mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)], segments=((0, 1),)), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (2.0, 0.0, 0.0)},
        {"MAILLE": ("P2",), "CARA": "K_T_D_N", "VALE": (6.0, 0.0, 0.0)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (4.0,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    modes = _modes(stiffness, mass, ctx, OPTION="TOUT")
    assert modes.n_modes == 1
    assert modes.omega2[0] == pytest.approx(2.0 * 6.0 / 8.0 / 4.0, rel=1e-10)
    np.testing.assert_allclose(modes.shapes[[0, 3], 0], [1.0, 0.25], rtol=1e-10)


def test_modal_errors():
    ctx = context()
    model = dis_t(mesh([(0.0, 0.0, 0.0)]), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_T_N", "SYME": "NON", "VALE": (1, 2, 0, 0, 1, 0, 0, 0, 1)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (1.0,)}])
    _, stiffness, mass = assembled(model, cara, (), ctx)
    with pytest.raises(DeckError) as caught:
        _modes(stiffness, mass, ctx)
    assert caught.value.diagnostics[0].code == "E-NOT-SUPPORTED"
    assert caught.value.diagnostics[0].path == "MODE_ITER_SIMULT / MATR_RIGI"
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (1.0, 1.0, 1.0)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (1.0,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "LIAISON": "ENCASTRE"}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    with pytest.raises(DeckError) as caught:
        _modes(stiffness, mass, ctx)
    assert caught.value.diagnostics[0].code == "E-MODES-NO-FREE-DOF"
    _, stiffness, mass = _bank([1.0], ctx)
    with pytest.raises(DeckError) as caught:
        _modes(stiffness, mass, ctx, OPTION="MILIEU")
    assert caught.value.diagnostics[0].code == "E-NOT-SUPPORTED"


def test_random_chain_against_a_hand_assembled_problem():
    """N nodes in a line, springs to the left neighbour (ground for N1), random k and m."""
    rng = np.random.default_rng(7)
    count = 6
    k, m = rng.uniform(1.0, 10.0, count), rng.uniform(0.5, 3.0, count)
    ctx = context()
    segments = tuple((i, i + 1) for i in range(count - 1))
    model = dis_t(mesh([(float(i), 0.0, 0.0) for i in range(count)], segments=segments), ctx)
    discret = [{"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (k[0], 1.0, 1.0)}]
    discret += [{"MAILLE": (f"S{i}",), "CARA": "K_T_D_L", "VALE": (k[i], 0.0, 0.0)}
                for i in range(1, count)]
    discret += [{"MAILLE": (f"P{i + 1}",), "CARA": "M_T_D_N", "VALE": (m[i],)}
                for i in range(count)]
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=discret)
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    modes = _modes(stiffness, mass, ctx, OPTION="TOUT")
    by_hand = np.diag(k + np.append(k[1:], 0.0)) - np.diag(k[1:], 1) - np.diag(k[1:], -1)
    expected = np.linalg.eigvalsh(np.diag(m ** -0.5) @ by_hand @ np.diag(m ** -0.5))
    np.testing.assert_allclose(modes.omega2, expected, rtol=1e-11)
    phi = modes.shapes
    residual = stiffness.values @ phi - mass.values @ phi * modes.omega2
    assert np.abs(residual).max() < 1e-10 * np.abs(stiffness.values).max()
    np.testing.assert_allclose(np.abs(phi).max(axis=0), 1.0)
    np.testing.assert_allclose(phi.max(axis=0), 1.0)  # the largest component is +1
