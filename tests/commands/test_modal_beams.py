"""MODE_ITER_INV, the MODE_ITER_SIMULT options, NORM_MODE and EXTR_MODE on a beam, and
the sparse shift-invert path against the dense one."""

from __future__ import annotations

import numpy as np
import pytest
from support.beams import assemble, beam_model, line
from support.structure import run

from ressort.commands import eigen
from ressort.commands.context import DeckError

STEEL = {"E": 2.1e11, "NU": 0.3, "RHO": 7800.0}
RECT = {"SECTION": "RECTANGLE", "CARA": ("HY", "HZ"), "VALE": (0.02, 0.01)}


@pytest.fixture(scope="module")
def cantilever():
    ctx, model, field, cara = beam_model(line(10), "POU_D_E", RECT, STEEL)
    clamp = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"GROUP_NO": ("A",), **{c: 0.0 for c in ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")}}])
    _, stiffness, mass = assemble(ctx, model, field, cara, (clamp,))
    lowest = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                 CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 8}])
    return ctx, stiffness, mass, lowest


def test_inverse_iteration_band_and_nearest(cantilever):
    ctx, stiffness, mass, lowest = cantilever
    f = lowest.frequencies
    band = run("MODE_ITER_INV", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, CALC_FREQ=[
        {"OPTION": "AJUSTE", "FREQ": (f[1] * 0.99, f[3] * 1.01), "NMAX_FREQ": 0}])
    np.testing.assert_allclose(band.frequencies, f[1:4], rtol=1e-12)
    assert band.extra["NUME_MODE"].tolist() == [2.0, 3.0, 4.0]
    np.testing.assert_allclose(np.abs(band.shapes), np.abs(lowest.shapes[:, 1:4]), atol=1e-9)
    capped = run("MODE_ITER_INV", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, CALC_FREQ=[
        {"OPTION": "SEPARE", "FREQ": (0.0, f[2], f[5] * 1.01), "NMAX_FREQ": 2}])
    np.testing.assert_allclose(capped.frequencies, f[:2], rtol=1e-12)
    near = run("MODE_ITER_INV", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, CALC_FREQ=[
        {"OPTION": "PROCHE", "FREQ": (f[4] * 1.02, f[0] * 0.9)}])
    np.testing.assert_allclose(near.frequencies, [f[4], f[0]], rtol=1e-12)
    with pytest.raises(DeckError) as caught:
        run("MODE_ITER_INV", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, CALC_FREQ=[
            {"OPTION": "AJUSTE", "FREQ": (f[0] * 1.01, f[1] * 0.99)}])
    assert caught.value.diagnostics[0].code == "E-MODES-EMPTY-BAND"


def test_centre_and_band_options(cantilever):
    ctx, stiffness, mass, lowest = cantilever
    f = lowest.frequencies
    centre = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                 CALC_FREQ=[{"OPTION": "CENTRE", "FREQ": f[3], "NMAX_FREQ": 3}])
    np.testing.assert_allclose(centre.frequencies, f[2:5], rtol=1e-12)
    band = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
               CALC_FREQ=[{"OPTION": "BANDE", "FREQ": (f[0] * 1.01, f[2] * 1.01)}])
    np.testing.assert_allclose(band.frequencies, f[1:3], rtol=1e-12)


def test_normalisations(cantilever):
    ctx, _, mass, lowest = cantilever
    unit = run("NORM_MODE", ctx, MODE=lowest, NORME="MASS_GENE")
    np.testing.assert_allclose(unit.mass_gene, 1.0, rtol=1e-12)
    np.testing.assert_allclose(unit.stiffness_gene, lowest.omega2, rtol=1e-10)
    np.testing.assert_allclose(unit.extra["MASS_EFFE_DZ"], lowest.extra["MASS_EFFE_DZ"],
                               rtol=1e-12, atol=1e-25)
    total = 7800.0 * 2e-4 * 1.0
    np.testing.assert_allclose(unit.extra["MASS_EFFE_UN_DZ"],
                               lowest.extra["MASS_EFFE_DZ"] / total, rtol=1e-10, atol=1e-25)
    assert unit.extra["MASS_EFFE_UN_DZ"][0] == pytest.approx(0.6130760900, rel=1e-4)
    tran = run("NORM_MODE", ctx, MODE=lowest, NORME="TRAN")
    components = np.array([c for _, c in lowest.numbering.dofs])
    translations = np.isin(components, ("DX", "DY", "DZ"))
    np.testing.assert_allclose(np.abs(tran.shapes[translations]).max(axis=0), 1.0)
    assert tran.normalisation == "AVEC_CMP: DX DY DZ"
    tip = run("NORM_MODE", ctx, MODE=lowest, GROUP_NO=("B",), NOM_CMP="DZ",
              MODE_SIGNE=[{"GROUP_NO": ("B",), "NOM_CMP": "DZ", "SIGNE": "NEGATIF"}])
    row = lowest.numbering.index(10, "DZ")
    assert tip.shapes[row, 0] == pytest.approx(-1.0)
    eucl = run("NORM_MODE", ctx, MODE=lowest, NORME="EUCL")
    np.testing.assert_allclose(np.linalg.norm(eucl.shapes, axis=0), 1.0)


def test_extract_modes(cantilever):
    ctx, _, _, lowest = cantilever
    picked = run("EXTR_MODE", ctx, FILTRE_MODE=[
        {"MODE": lowest, "NUME_MODE": (3, 1)},
        {"MODE": lowest, "FREQ_MIN": lowest.frequencies[4], "FREQ_MAX":
         lowest.frequencies[5], "PRECISION": 1e-3}])
    np.testing.assert_allclose(picked.frequencies, lowest.frequencies[[2, 0, 4, 5]])
    assert picked.extra["NUME_MODE"].tolist() == [3.0, 1.0, 5.0, 6.0]
    with pytest.raises(DeckError) as caught:
        run("EXTR_MODE", ctx, FILTRE_MODE=[{"MODE": lowest, "CRIT_EXTR": "MASS_EFFE_UN",
                                            "SEUIL": 0.1}])
    assert caught.value.diagnostics[0].code == "E-EXTR-MODE"
    unit = run("NORM_MODE", ctx, MODE=lowest, NORME="MASS_GENE")
    heavy = run("EXTR_MODE", ctx, FILTRE_MODE=[{"MODE": unit, "CRIT_EXTR": "MASS_EFFE_UN",
                                                "SEUIL": 0.1}])
    assert heavy.extra["NUME_MODE"].tolist() == [1.0, 2.0, 3.0, 4.0]  # first two per plane


def test_sparse_shift_invert_matches_the_dense_solver(cantilever):
    ctx, stiffness, mass, lowest = cantilever
    free = np.flatnonzero(stiffness.numbering.free)
    k = stiffness.sparse[free][:, free]
    m = mass.sparse[free][:, free]
    sparse = eigen.shifted_spectrum(k, m, 0.0, 6, ctx, "test")
    np.testing.assert_allclose(sparse.omega2, lowest.omega2[:6], rtol=1e-10)
    overlap = np.abs(sparse.vectors.T @ (m @ sparse.vectors))
    np.testing.assert_allclose(overlap, np.eye(6), atol=1e-8)


def test_every_option_gives_the_same_modes_on_the_sparse_path(cantilever, monkeypatch):
    ctx, stiffness, mass, lowest = cantilever
    monkeypatch.setattr(eigen, "DENSE_LIMIT", 10)
    f = lowest.frequencies
    for calc_freq, expected in (
            ({"OPTION": "PLUS_PETITE", "NMAX_FREQ": 5}, f[:5]),
            ({"OPTION": "CENTRE", "FREQ": f[3], "NMAX_FREQ": 3}, f[2:5]),
            ({"OPTION": "BANDE", "FREQ": (f[0] * 1.01, f[6] * 1.01)}, f[1:7])):
        found = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                    CALC_FREQ=[calc_freq])
        np.testing.assert_allclose(found.frequencies, expected, rtol=1e-10)
    found = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 4}])
    np.testing.assert_allclose(found.shapes, lowest.shapes[:, :4], atol=1e-8)
    np.testing.assert_allclose(found.mass_gene, lowest.mass_gene[:4], rtol=1e-8)
    near = run("MODE_ITER_INV", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, CALC_FREQ=[
        {"OPTION": "PROCHE", "FREQ": (f[4] * 1.02,)}])
    np.testing.assert_allclose(near.frequencies, [f[4]], rtol=1e-10)


def test_static_modes_of_a_cantilever():
    """MODE_STAT on the clamp's DZ: a rigid translation of the whole beam; FORCE_NODALE at
    the tip: the cantilever deflection F L³ / (3 E I); PSEUDO_MODE Z: u = K⁻¹ M e_Z, the
    deflection under the beam's own weight per unit g: q L⁴ / (8 E I) at the tip."""
    ctx, model, field, cara = beam_model(line(10), "POU_D_E", RECT, STEEL)
    clamp = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"GROUP_NO": ("A",), **{c: 0.0 for c in ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")}}])
    numbering, stiffness, mass = assemble(ctx, model, field, cara, (clamp,))
    modes = run("MODE_STATIQUE", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                MODE_STAT=[{"GROUP_NO": ("A",), "AVEC_CMP": ("DZ",)}],
                FORCE_NODALE=[{"GROUP_NO": ("B",), "AVEC_CMP": ("DZ",)}],
                PSEUDO_MODE=[{"AXE": ("Z",)}])
    dz = np.array([c == "DZ" for _, c in numbering.dofs])
    np.testing.assert_allclose(modes.shapes[dz, 0], 1.0, rtol=1e-10)
    iy = 0.02 * 0.01 ** 3 / 12
    tip = numbering.index(10, "DZ")
    assert modes.shapes[tip, 1] == pytest.approx(1.0 / (3 * STEEL["E"] * iy), rel=1e-10)
    weight = STEEL["RHO"] * 2e-4
    assert modes.shapes[tip, 2] == pytest.approx(weight / (8 * STEEL["E"] * iy), rel=1e-10)
    assert modes.extra["NUME_DDL"].tolist()[:2] == [numbering.index(0, "DZ") + 1, tip + 1]
    with pytest.raises(DeckError) as caught:
        run("MODE_STATIQUE", ctx, MATR_RIGI=stiffness,
            MODE_STAT=[{"GROUP_NO": ("B",), "TOUT_CMP": "OUI"}])
    assert caught.value.diagnostics[0].code == "E-STAT-DOF"
    assert "N11" in caught.value.diagnostics[0].message


def test_constraints_leaving_a_rigid_motion_name_a_node():
    ctx, model, field, cara = beam_model(line(4), "POU_D_E", RECT, STEEL)
    pinned = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"GROUP_NO": ("A",), "DX": 0.0, "DY": 0.0, "DZ": 0.0, "DRY": 0.0, "DRZ": 0.0}])
    _, stiffness = assemble(ctx, model, field, cara, (pinned,), ("RIGI_MECA",))
    with pytest.raises(DeckError) as caught:  # the torsion DRX is left free everywhere
        run("MODE_STATIQUE", ctx, MATR_RIGI=stiffness,
            MODE_STAT=[{"GROUP_NO": ("A",), "AVEC_CMP": ("DX",)}])
    problem = caught.value.diagnostics[0]
    assert problem.code == "E-STAT-SINGULAR" and "DRX" in problem.message


def test_comb_matr_asse_is_the_entrywise_combination(cantilever):
    ctx, stiffness, mass, lowest = cantilever
    shifted = run("COMB_MATR_ASSE", ctx, COMB_R=[{"MATR_ASSE": stiffness, "COEF_R": 1.0},
                                                 {"MATR_ASSE": mass, "COEF_R": -4.0}])
    np.testing.assert_allclose(shifted.values, stiffness.values - 4.0 * mass.values)
    assert shifted.numbering is stiffness.numbering


def _tube(ctx_loads):
    ctx, model, field, cara = beam_model(line(8), "POU_D_E", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (0.01,)}, STEEL)
    clamp = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"GROUP_NO": ("A",), **{c: 0.0 for c in ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")}}])
    loads = (clamp, *ctx_loads(ctx, model))
    _, stiffness, mass = assemble(ctx, model, field, cara, loads)
    return ctx, stiffness, mass


def test_liaison_ddl_ties_the_two_bending_planes():
    """A circular cantilever with DY(tip) = DZ(tip): bending along (0, 1, 1) is free
    (cantilever), along (0, 1, -1) the tip is held (propped cantilever)."""
    tie = [{"NOEUD": ("N9", "N9"), "DDL": ("DY", "DZ"), "COEF_MULT": (1.0, -1.0),
            "COEF_IMPO": 0.0}]
    ctx, k, m = _tube(lambda ctx, model: (run("AFFE_CHAR_MECA", ctx, MODELE=model,
                                                 LIAISON_DDL=tie),))
    tied = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=k, MATR_MASS=m,
               CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 3}])
    ctx, k, m = _tube(lambda ctx, model: ())
    free = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=k, MATR_MASS=m,
               CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 1}])
    ctx, k, m = _tube(lambda ctx, model: (run("AFFE_CHAR_MECA", ctx, MODELE=model,
                                                 DDL_IMPO=[{"GROUP_NO": ("B",), "DZ": 0.0}]),))
    propped = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=k, MATR_MASS=m,
                  CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 2}])
    # lowest: the free cantilever along (0,1,1); next the propped one along (0,1,-1)
    # (propped.frequencies[0] is its free XY-plane cantilever mode, [1] the propped one)
    assert tied.frequencies[0] == pytest.approx(free.frequencies[0], rel=1e-10)
    assert tied.frequencies[1] == pytest.approx(propped.frequencies[1], rel=1e-10)
    numbering = tied.numbering
    dy, dz = numbering.index(8, "DY"), numbering.index(8, "DZ")
    np.testing.assert_allclose(tied.shapes[dy], tied.shapes[dz], atol=1e-12)


def test_dependent_relations_are_a_singular_matrix():
    tie = {"NOEUD": ("N9", "N9"), "DDL": ("DY", "DZ"), "COEF_MULT": (1.0, -1.0),
           "COEF_IMPO": 0.0}

    def twice(ctx, model):
        return (run("AFFE_CHAR_MECA", ctx, MODELE=model, LIAISON_DDL=[tie]),
                run("AFFE_CHAR_MECA", ctx, MODELE=model, LIAISON_DDL=[tie]))
    ctx, k, m = _tube(twice)
    with pytest.raises(DeckError) as caught:
        run("MODE_ITER_SIMULT", ctx, MATR_RIGI=k, MATR_MASS=m,
            CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 3}])
    assert caught.value.diagnostics[0].code == "E-LIAISON-SINGULAR"
    assert "N9" in caught.value.diagnostics[0].message
    on_clamp = {"NOEUD": ("N1",), "DDL": ("DZ",), "COEF_MULT": (1.0,), "COEF_IMPO": 0.0}
    ctx, k, m = _tube(lambda ctx, model: (run("AFFE_CHAR_MECA", ctx, MODELE=model,
                                                 LIAISON_DDL=[on_clamp]),))
    with pytest.raises(DeckError) as caught:
        run("MODE_ITER_SIMULT", ctx, MATR_RIGI=k, MATR_MASS=m,
            CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 3}])
    assert caught.value.diagnostics[0].code == "E-LIAISON-SINGULAR"
    assert "N1 DZ" in caught.value.diagnostics[0].message


def test_veri_mode_checks_the_residual(cantilever, monkeypatch):
    ctx, stiffness, mass, lowest = cantilever
    original = eigen.dense_spectrum

    def spoiled(*args):
        spectrum = original(*args)
        spectrum.omega2 = spectrum.omega2 * (1.0 + 1e-4)  # a wrong eigenvalue
        return spectrum
    monkeypatch.setattr(eigen, "dense_spectrum", spoiled)
    with pytest.raises(DeckError) as caught:
        run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
            CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 2}],
            VERI_MODE=[{"STOP_ERREUR": "OUI", "SEUIL": 1e-6}])
    assert caught.value.diagnostics[0].code == "E-MODES-VERIF"
    run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
        CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 2}],
        VERI_MODE=[{"STOP_ERREUR": "NON", "SEUIL": 1e-6}])
    assert "W-MODES-VERIF" in [d.code for d in ctx.messages]
