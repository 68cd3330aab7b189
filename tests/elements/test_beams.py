"""Beams and bars through the commands: convergence to closed forms, frames, damping,
lumped mass, and the diagnostics of impossible input (each names the cell)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.beams import assemble, beam_model, line, modes
from support.structure import context, run

from ressort.commands.context import DeckError

STEEL = {"E": 2.1e11, "NU": 0.3, "RHO": 7800.0}
BETA_L = (1.8751040687119611, 4.6940911329741745)


def _error(call):
    with pytest.raises(DeckError) as caught:
        call()
    return caught.value.diagnostics[0]


def _clamp(ctx, model, group="A"):
    return run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"GROUP_NO": (group,), **{c: 0.0 for c in ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")}}])


def _cantilever(cells, modelisation="POU_D_E", direction=(1.0, 0.0, 0.0), count=2,
                section=None):
    section = section or {"SECTION": "RECTANGLE", "CARA": ("HY", "HZ"), "VALE": (0.02, 0.01)}
    ctx, model, field, cara = beam_model(line(cells, direction=direction), modelisation,
                                         section, STEEL)
    _, stiffness, mass = assemble(ctx, model, field, cara, (_clamp(ctx, model),))
    return modes(ctx, stiffness, mass, count)


def _euler_cantilever(beta_l, inertia, area=2e-4, length=1.0):
    return beta_l ** 2 / (2 * math.pi * length ** 2) * math.sqrt(
        STEEL["E"] * inertia / (STEEL["RHO"] * area))


def test_euler_cantilever_converges_in_h4_to_the_closed_form():
    exact = _euler_cantilever(BETA_L[1], 0.02 * 0.01 ** 3 / 12)  # 2nd bending mode, XZ
    errors = []
    for cells in (4, 8, 16):
        found = _cantilever(cells, count=3).frequencies[2]
        errors.append(abs(found / exact - 1.0))
    assert errors[2] < 1e-5
    for coarse, fine in zip(errors, errors[1:], strict=False):
        assert 12.0 < coarse / fine < 20.0  # consistent-mass Euler beam: O(h^4)


def test_timoshenko_converges_in_h2_and_lies_below_euler():
    h, length = 0.1, 1.0
    area, inertia = h * h, h ** 4 / 12
    kga = STEEL["E"] / 2.6 * area / 1.2
    k = math.pi / length
    a = STEEL["RHO"] ** 2 * area * inertia
    b = STEEL["RHO"] * area * (STEEL["E"] * inertia * k * k + kga) + \
        STEEL["RHO"] * inertia * kga * k * k
    c = kga * STEEL["E"] * inertia * k ** 4
    exact = math.sqrt((b - math.sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * math.pi)
    errors = []
    for cells in (10, 20, 40):
        ctx, model, field, cara = beam_model(line(cells), "POU_D_T", {
            "SECTION": "RECTANGLE", "CARA": ("H",), "VALE": (h,)}, STEEL)
        supports = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
            {"TOUT": "OUI", "DZ": 0.0, "DRX": 0.0, "DRY": 0.0},
            {"GROUP_NO": ("A",), "DX": 0.0, "DY": 0.0}, {"GROUP_NO": ("B",), "DY": 0.0}])
        _, stiffness, mass = assemble(ctx, model, field, cara, (supports,))
        errors.append(modes(ctx, stiffness, mass, 1).frequencies[0] / exact - 1.0)
    assert all(e > 0 for e in errors) and errors[2] < 1e-5
    for coarse, fine in zip(errors, errors[1:], strict=False):
        assert 3.5 < coarse / fine < 4.5
    euler = k * k * math.sqrt(STEEL["E"] * inertia / (STEEL["RHO"] * area)) / (2 * math.pi)
    assert exact < 0.99 * euler


def test_frequencies_do_not_depend_on_the_beam_direction():
    tube = {"SECTION": "CERCLE", "CARA": ("R", "EP"), "VALE": (0.02, 0.005)}
    along_x = _cantilever(6, "POU_D_T", count=6, section=tube)
    oblique = _cantilever(6, "POU_D_T", direction=(1.0, -2.0, 0.5), count=6, section=tube)
    vertical = _cantilever(6, "POU_D_T", direction=(0.0, 0.0, 1.0), count=6, section=tube)
    np.testing.assert_allclose(oblique.frequencies, along_x.frequencies, rtol=1e-10)
    np.testing.assert_allclose(vertical.frequencies, along_x.frequencies, rtol=1e-10)
    # a vertical beam: total effective mass of the modes is in X and Y, none in Z bending
    assert np.all(vertical.extra["MASS_EFFE_DZ"][:4] < 1e-20)


def test_vect_y_turns_the_section():
    ctx, model, field, _ = beam_model(line(4), "POU_D_E", {
        "SECTION": "RECTANGLE", "CARA": ("HY", "HZ"), "VALE": (0.02, 0.01)}, STEEL)
    turned = run("AFFE_CARA_ELEM", ctx, MODELE=model,
                 POUTRE=[{"GROUP_MA": ("BEAM",), "SECTION": "RECTANGLE", "VARI_SECT": "CONSTANT",
                          "CARA": ("HY", "HZ"), "VALE": (0.02, 0.01)}],
                 ORIENTATION=[{"GROUP_MA": ("BEAM",), "CARA": "VECT_Y", "VALE": (0., 0., 1.)}])
    _, stiffness, mass = assemble(ctx, model, field, turned, (_clamp(ctx, model),))
    found = modes(ctx, stiffness, mass, 1)
    # local y is now global Z: the weak plane (bending about local y) is now XY
    assert found.extra["MASS_EFFE_DY"][0] > 0.5 and found.extra["MASS_EFFE_DZ"][0] < 1e-20
    assert found.frequencies[0] == pytest.approx(
        _euler_cantilever(BETA_L[0], 0.02 * 0.01 ** 3 / 12), rel=1e-4)


def test_rayleigh_damping_is_alpha_k_plus_beta_m():
    elas = {**STEEL, "AMOR_ALPHA": 1e-4, "AMOR_BETA": 2.0}
    ctx, model, field, cara = beam_model(line(3), "POU_D_T", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.02,)}, elas)
    _, k, m, c = assemble(ctx, model, field, cara, (), ("RIGI_MECA", "MASS_MECA", "AMOR_MECA"))
    np.testing.assert_allclose(c.values, 1e-4 * k.values + 2.0 * m.values, rtol=1e-13,
                               atol=1e-12 * np.abs(c.values).max())
    beta_only = run("CALC_MATR_ELEM", ctx, OPTION="AMOR_MECA", MODELE=model, CHAM_MATER=field,
                    CARA_ELEM=cara)
    np.testing.assert_allclose(beta_only.element_matrices[0],
                               2.0 * run("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA",
                                         MODELE=model, CHAM_MATER=field,
                                         CARA_ELEM=cara).element_matrices[0])


def test_lumped_mass_is_diagonal_and_keeps_the_total_mass():
    ctx, model, field, cara = beam_model(line(4, 2.0, (1.0, 1.0, 0.0)), "POU_D_E", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.02,)}, STEEL)
    _, lumped = assemble(ctx, model, field, cara, (), ("MASS_MECA_DIAG",))
    dofs = lumped.numbering.dofs
    dx = np.array([c == "DX" for _, c in dofs], dtype=float)
    total = STEEL["RHO"] * math.pi * 0.02 ** 2 * 2.0
    assert dx @ lumped.values @ dx == pytest.approx(total, rel=1e-12)
    translations = [i for i, (_, c) in enumerate(dofs) if c in ("DX", "DY", "DZ")]
    block = lumped.values[np.ix_(translations, translations)]
    # translations stay uncoupled after the rotation (the translational block is m I)
    assert np.allclose(block, np.diag(np.diag(block)), atol=1e-12 * total)


def test_bar_truss_mode():
    """Two BARRE cells of length 1 in line, both ends fixed: the middle node's axial dof
    has k = 2 EA and the consistent m = 2 · 2ρA/6, so ω² = 2E / (4ρ/6)."""
    ctx, model, field, cara = beam_model(line(2, 2.0), "BARRE", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.01,)}, STEEL)
    fixed = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}, {"GROUP_NO": ("A", "B"), "DX": 0.0}])
    _, stiffness, mass = assemble(ctx, model, field, cara, (fixed,))
    found = modes(ctx, stiffness, mass, 1)
    # one free dof, cell length 1: k = 2 EA, m = 2 · 2 ρAL/6
    omega2 = 2 * STEEL["E"] / (4 * STEEL["RHO"] / 6)
    assert found.omega2[0] == pytest.approx(omega2, rel=1e-12)


# ----------------------------------------------------------------------------- bad input


def test_beam_without_section_names_the_cell():
    ctx, model, field, _ = beam_model(line(2), "POU_D_E", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.02,)}, STEEL)
    partial = run("AFFE_CARA_ELEM", ctx, MODELE=model, POUTRE=[
        {"MAILLE": ("S1",), "SECTION": "CERCLE", "VARI_SECT": "CONSTANT", "CARA": ("R",),
         "VALE": (0.02,)}])
    bad = _error(lambda: run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model,
                             CHAM_MATER=field, CARA_ELEM=partial))
    assert bad.code == "E-CARA-MISSING" and "cell S2" in bad.message
    missing = _error(lambda: run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model,
                                 CHAM_MATER=field))
    assert missing.code == "E-CARA-MISSING" and "cell S1" in missing.message


@pytest.mark.parametrize(("section", "text"), [
    ({"SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.0,)}, "R = 0.0"),
    ({"SECTION": "CERCLE", "CARA": ("R", "EP"), "VALE": (0.01, 0.02)}, "EP"),
    ({"SECTION": "RECTANGLE", "CARA": ("HY", "HZ"), "VALE": (0.01, -0.02)}, "HZ"),
    ({"SECTION": "GENERALE", "CARA": ("A", "IY", "IZ", "JX"), "VALE": (1e-4, 0., 1e-8, 1e-8)},
     "IY"),
])
def test_impossible_sections_name_the_cell(section, text):
    ctx = context()
    model = run("AFFE_MODELE", ctx, MAILLAGE=line(2), AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "POU_D_T"}])
    bad = _error(lambda: run("AFFE_CARA_ELEM", ctx, MODELE=model, POUTRE=[
        {"GROUP_MA": ("BEAM",), "VARI_SECT": "CONSTANT", **section}]))
    assert bad.code == "E-CARA-SECTION" and "cell S1" in bad.message and text in bad.message
    assert bad.path == "AFFE_CARA_ELEM / POUTRE[1] / VALE"


def test_zero_length_beam_names_the_cell_and_its_nodes():
    mesh = line(2)
    mesh.coords[2] = mesh.coords[1]
    ctx, model, field, cara = beam_model(mesh, "POU_D_E", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.02,)}, STEEL)
    bad = _error(lambda: run("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA", MODELE=model,
                             CHAM_MATER=field, CARA_ELEM=cara))
    assert bad.code == "E-ELEMENT-LENGTH" and "cell S2" in bad.message and "N2" in bad.message


def test_material_without_rho_is_refused_for_a_mass_only():
    ctx, model, field, cara = beam_model(line(2), "POU_D_E", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.02,)}, {"E": 2e11, "NU": 0.3})
    run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CHAM_MATER=field,
        CARA_ELEM=cara)
    bad = _error(lambda: run("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA", MODELE=model,
                             CHAM_MATER=field, CARA_ELEM=cara))
    assert bad.code == "E-MATER-VALUE" and "RHO" in bad.message and "cell S1" in bad.message
    uncovered = run("AFFE_MATERIAU", ctx, MAILLAGE=model.mesh, AFFE=[
        {"MAILLE": ("S1",), "MATER": tuple(field.per_cell.values())[:1]}])
    bad = _error(lambda: run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model,
                             CHAM_MATER=uncovered, CARA_ELEM=cara))
    assert bad.code == "E-MATER-MISSING" and "cell S2" in bad.message


def test_discret_on_a_beam_and_poutre_on_a_discrete_are_refused():
    ctx, model, _, _ = beam_model(line(2), "POU_D_E", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.02,)}, STEEL)
    bad = _error(lambda: run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"GROUP_MA": ("BEAM",), "CARA": "K_T_D_L", "VALE": (1.0, 1.0, 1.0)}]))
    assert bad.code == "E-CARA-ELEMENT" and "POU_D_E" in bad.message
    discrete = run("AFFE_MODELE", ctx, MAILLAGE=model.mesh, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T"}])
    bad = _error(lambda: run("AFFE_CARA_ELEM", ctx, MODELE=discrete, POUTRE=[
        {"GROUP_MA": ("BEAM",), "SECTION": "CERCLE", "VARI_SECT": "CONSTANT", "CARA": ("R",),
         "VALE": (0.02,)}]))
    assert bad.code == "E-CARA-ELEMENT" and "DIS_T" in bad.message


def test_angl_naut_on_a_segment_is_refused():
    ctx, model, _, _ = beam_model(line(2), "POU_D_E", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.02,)}, STEEL)
    bad = _error(lambda: run("AFFE_CARA_ELEM", ctx, MODELE=model, POUTRE=[
        {"GROUP_MA": ("BEAM",), "SECTION": "CERCLE", "VARI_SECT": "CONSTANT", "CARA": ("R",),
         "VALE": (0.02,)}], ORIENTATION=[{"MAILLE": ("S2",), "CARA": "ANGL_NAUT",
                                          "VALE": (0., 90., 0.)}]))
    assert bad.code == "E-CARA-ORIENTATION" and "cell S2" in bad.message


def test_beams_on_nodes_are_refused():
    bad = _error(lambda: run("AFFE_MODELE", context(), MAILLAGE=line(2), AFFE=[
        {"GROUP_NO": ("A",), "PHENOMENE": "MECANIQUE", "MODELISATION": "POU_D_T"}]))
    assert bad.code == "E-MODEL-NODES"


def test_angl_naut_turns_a_local_discrete_on_a_point():
    """elements.md §1.3: ANGL_NAUT = (0, -90, 0) makes x_loc = global Z, so the first
    inertia of a local M_TR_D_N acts about global Z (DRZ)."""
    from support.structure import mesh

    grid = mesh([(0.0, 0.0, 0.0)])
    ctx = context()
    model = run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_TR"}])
    values = (2.0, 5.0, 7.0, 11.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model,
               DISCRET=[{"MAILLE": ("P1",), "CARA": "M_TR_D_N", "REPERE": "LOCAL",
                         "VALE": values, "SYME": "OUI"}],
               ORIENTATION=[{"MAILLE": ("P1",), "CARA": "ANGL_NAUT", "VALE": (0., -90., 0.)}])
    m = run("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA", MODELE=model,
            CARA_ELEM=cara).element_matrices[0]
    np.testing.assert_allclose(np.diag(m), [2, 2, 2, 11, 7, 5], atol=1e-12)
    plain = run("AFFE_CARA_ELEM", ctx, MODELE=model,
                DISCRET=[{"MAILLE": ("P1",), "CARA": "M_TR_D_N", "REPERE": "LOCAL",
                          "VALE": values, "SYME": "OUI"}])
    m = run("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA", MODELE=model,
            CARA_ELEM=plain).element_matrices[0]
    np.testing.assert_allclose(np.diag(m), [2, 2, 2, 5, 7, 11])  # zero angles: as given


def test_local_discrete_on_an_inclined_segment_follows_its_axis():
    from support.structure import mesh

    grid = mesh([(0.0, 0.0, 0.0), (0.0, 3.0, 0.0)], segments=((0, 1),), points=False)
    ctx = context()
    model = run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T"}])
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "REPERE": "LOCAL", "VALE": (10.0, 1.0, 2.0),
         "SYME": "OUI"}])
    k = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model,
            CARA_ELEM=cara).element_matrices[0]
    # along +Y: x_loc = Y, y_loc = -X, z_loc = Z
    np.testing.assert_allclose(np.diag(k)[:3], [1.0, 10.0, 2.0], atol=1e-12)


def test_2d_bar_is_the_plane_part_of_the_3d_bar():
    mesh_2d = line(1, 2.0, (3.0, 4.0, 0.0))
    matrices = {}
    for modelisation in ("BARRE", "2D_BARRE"):
        ctx, model, field, cara = beam_model(mesh_2d, modelisation, {
            "SECTION": "GENERALE", "CARA": ("A",), "VALE": (1e-4,)}, STEEL)
        matrices[modelisation] = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model,
                                     CHAM_MATER=field, CARA_ELEM=cara).element_matrices[0]
    keep = [0, 1, 3, 4]
    np.testing.assert_allclose(matrices["2D_BARRE"], matrices["BARRE"][np.ix_(keep, keep)])
    c, s = 0.6, 0.8
    axial = STEEL["E"] * 1e-4 / 2.0
    np.testing.assert_allclose(matrices["2D_BARRE"][:2, :2],
                               axial * np.array([[c * c, c * s], [c * s, s * s]]), rtol=1e-12)


@pytest.mark.parametrize(("edit", "code", "named"), [
    (("VALE=(HY, HZ)", "VALE=(HY, 0.)"), "E-CARA-SECTION", "cell S1"),
    (("RHO=RHO", "ALPHA=0."), "E-MATER-VALUE", "cell S1"),
    (("POUTRE=_F(GROUP_MA='BEAM',", "POUTRE=_F(MAILLE='S1',"), "E-CARA-MISSING", "cell S2"),
])
def test_bad_beam_decks_stop_with_status_2_at_the_keyword(tmp_path, capsys, edit, code, named):
    from pathlib import Path

    from ressort.cli import main as cli

    decks = Path(__file__).resolve().parents[2] / "decks"
    text = (decks / "beam_euler_cantilever.comm").read_text()
    assert edit[0] in text
    deck = tmp_path / "bad.comm"
    deck.write_text(text.replace(edit[0], edit[1]))
    mail = tmp_path / "bad.mail"
    mail.write_text((decks / "beam_euler_cantilever.mail").read_text())
    assert cli.main(["run", str(deck), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert code in err and named in err and "bad.comm:" in err


def test_syme_non_takes_the_whole_matrix_by_columns():
    from support.structure import mesh

    grid = mesh([(0.0, 0.0, 0.0)])
    ctx = context()
    model = run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T"}])
    values = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_T_N", "SYME": "NON", "VALE": values}])
    k = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model,
            CARA_ELEM=cara).element_matrices[0]
    np.testing.assert_array_equal(k, [[1, 4, 7], [2, 5, 8], [3, 6, 9]])
