"""ASSEMBLAGE, CREA_CHAMP and the projections on a modal basis (PROJ_BASE, and NUME_DDL_GENE
with PROJ_MATR_BASE / PROJ_VECT_BASE one object at a time)."""

from __future__ import annotations

import numpy as np
import pytest
from support.structure import (
    Output,
    assembled,
    chain_structure,
    codes,
    context,
    dis_t,
    mesh,
    run,
    seed_structure,
)

from ressort.base.concepts import AssembledMatrix, DofNumbering, NodalField
from ressort.base.diagnostics import DeckError


def _field(numbering, dx1, dx2):
    values = np.zeros(len(numbering.dofs))
    values[[0, 3]] = dx1, dx2
    return NodalField(numbering=numbering, values=values)


def test_assemblage_macro_equals_the_step_by_step_assembly():
    ctx = context()
    model, cara, load = chain_structure(ctx)
    force = run("AFFE_CHAR_MECA", ctx, MODELE=model, FORCE_NODALE=[{"NOEUD": ("N2",),
                                                                    "FX": 3.0}])
    made = run("ASSEMBLAGE", ctx, MODELE=model, CARA_ELEM=cara, CHARGE=(load,),
               NUME_DDL=Output("NUME"),
               MATR_ASSE=[{"MATRICE": Output("K"), "OPTION": "RIGI_MECA"},
                          {"MATRICE": Output("M"), "OPTION": "MASS_MECA"}],
               VECT_ASSE=[{"VECTEUR": Output("F"), "OPTION": "CHAR_MECA", "CHARGE": (force,)}])
    assert sorted(made) == ["F", "K", "M", "NUME"]
    numbering, stiffness, mass = assembled(model, cara, (load,), ctx)
    assert isinstance(made["NUME"], DofNumbering)
    assert made["NUME"].blocked.tolist() == numbering.blocked.tolist()
    np.testing.assert_array_equal(made["K"].values, stiffness.values)
    np.testing.assert_array_equal(made["M"].values, mass.values)
    np.testing.assert_array_equal(made["F"].values, [0, 0, 0, 3.0, 0, 0])
    k = stiffness.values[np.ix_([0, 3], [0, 3])]
    np.testing.assert_array_equal(k, [[4.0, -1.0], [-1.0, 1.0]])
    with pytest.raises(DeckError) as caught:
        run("ASSEMBLAGE", ctx, MODELE=model, CARA_ELEM=cara, NUME_DDL=made["NUME"],
            MATR_ASSE=[{"MATRICE": Output("K"), "OPTION": "RIGI_MECA"},
                       {"MATRICE": Output("K"), "OPTION": "MASS_MECA"}])
    assert caught.value.diagnostics[0].code == "E-MACRO-OUTPUT"


def _basis(ctx, count=2, damping=False):
    model, cara, load = chain_structure(ctx, damping)
    made = run("ASSEMBLAGE", ctx, MODELE=model, CARA_ELEM=cara, CHARGE=(load,),
               NUME_DDL=Output("NUME"),
               MATR_ASSE=[{"MATRICE": Output("K"), "OPTION": "RIGI_MECA"},
                          {"MATRICE": Output("M"), "OPTION": "MASS_MECA"},
                          {"MATRICE": Output("C"), "OPTION": "AMOR_MECA"}])
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=made["K"], MATR_MASS=made["M"],
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": count}])
    return made, modes


def test_force_and_initial_velocity_projections():
    ctx = context()
    made, modes = _basis(ctx, count=1)
    phi = modes.shapes[[0, 3], 0]
    force = _field(made["NUME"], 0.0, 3.0)
    velocity = _field(made["NUME"], 1.0, 0.0)
    out = run("PROJ_BASE", ctx, BASE=modes, STOCKAGE="DIAG", VECT_ASSE_GENE=[
        {"VECTEUR": Output("FG"), "VECT_ASSE": force, "TYPE_VECT": "FORC"},
        {"VECTEUR": Output("VG"), "VECT_ASSE": velocity, "TYPE_VECT": "VITE"}])
    assert out["FG"].values == pytest.approx([3.0 * phi[1]], rel=1e-12)
    euclidean = phi[0] / (phi @ phi)
    mass_weighted = 2.0 * phi[0] / (2.0 * phi[0] ** 2 + phi[1] ** 2)
    assert out["VG"].values == pytest.approx([euclidean], rel=1e-12)
    assert abs(euclidean - mass_weighted) > 0.05 * abs(euclidean)  # the masses are not uniform
    assert out["VG"].kind == "VITE"
    assert "I-PROJ-RESIDUAL" in codes(ctx)  # one mode cannot carry this velocity exactly


def test_a_velocity_in_the_span_is_recovered_exactly():
    ctx = context()
    made, modes = _basis(ctx)
    coordinates = np.array([0.7, -1.3])
    velocity = NodalField(numbering=made["NUME"], values=modes.shapes @ coordinates)
    out = run("PROJ_BASE", ctx, BASE=modes, VECT_ASSE_GENE=[
        {"VECTEUR": Output("V"), "VECT_ASSE": velocity, "TYPE_VECT": "DEPL"}])
    np.testing.assert_allclose(out["V"].values, coordinates, rtol=1e-12)


def test_plein_keeps_what_diag_drops():
    ctx = context()
    made, modes = _basis(ctx, damping=True)
    plein = run("PROJ_BASE", ctx, BASE=modes, STOCKAGE="PLEIN", MATR_ASSE_GENE=[
        {"MATRICE": Output("MG"), "MATR_ASSE": made["M"]},
        {"MATRICE": Output("CG"), "MATR_ASSE": made["C"]}])
    phi = modes.shapes
    np.testing.assert_allclose(plein["CG"].values, phi.T @ made["C"].values @ phi, rtol=1e-12)
    assert abs(plein["CG"].values[0, 1]) > 0.1  # damping on N1 only: not proportional
    np.testing.assert_allclose(np.diag(plein["MG"].values), modes.mass_gene, rtol=1e-12)
    assert "W-PROJ-DIAG" not in codes(ctx)
    diag = run("PROJ_BASE", ctx, BASE=modes, STOCKAGE="DIAG", MATR_ASSE_GENE=[
        {"MATRICE": Output("CG"), "MATR_ASSE": made["C"]}])
    np.testing.assert_array_equal(diag["CG"].values,
                                  np.diag(np.diag(plein["CG"].values)))
    assert diag["CG"].storage == "DIAG" and "W-PROJ-DIAG" in codes(ctx)


def test_the_one_object_at_a_time_forms_and_nb_vect():
    ctx = context()
    made, modes = _basis(ctx)
    numbering = run("NUME_DDL_GENE", ctx, BASE=modes, STOCKAGE="DIAG", NB_VECT=1)
    assert numbering.basis.n_modes == 1
    stiffness = run("PROJ_MATR_BASE", ctx, BASE=modes, NUME_DDL_GENE=numbering,
                    MATR_ASSE=made["K"])
    np.testing.assert_allclose(stiffness.values, [[modes.stiffness_gene[0]]], rtol=1e-12)
    force = run("PROJ_VECT_BASE", ctx, BASE=modes, NUME_DDL_GENE=numbering,
                VECT_ASSE=_field(made["NUME"], 1.0, 1.0), TYPE_VECT="FORC")
    assert force.values == pytest.approx([modes.shapes[[0, 3], 0].sum()], rel=1e-12)
    new = run("PROJ_BASE", ctx, BASE=modes, NUME_DDL_GENE=Output("NG"), MATR_ASSE_GENE=[
        {"MATRICE": Output("KG"), "MATR_ASSE": made["K"]}])
    assert new["KG"].storage == "PLEIN" and new["NG"].storage == "PLEIN"  # the default
    with pytest.raises(DeckError) as caught:
        run("PROJ_VECT_BASE", ctx, NUME_DDL_GENE=numbering, VECT_ASSE=_field(made["NUME"], 1, 0),
            TYPE_VECT="VITESSE")
    assert caught.value.diagnostics[0].code == "E-NOT-SUPPORTED"
    assert "VITE" in caught.value.diagnostics[0].hint


def test_crea_champ_layouts_overrides_and_errors():
    ctx = context()
    made, modes = _basis(ctx)
    grid = made["NUME"].model.mesh
    field = run("CREA_CHAMP", ctx, OPERATION="AFFE", TYPE_CHAM="NOEU_DEPL_R", MAILLAGE=grid,
                PROL_ZERO="OUI", CHAM_NO=_field(made["NUME"], 0.0, 0.0), AFFE=[
                    {"TOUT": "OUI", "NOM_CMP": ("DX", "DY"), "VALE": (0.0, 0.0)},
                    {"NOEUD": ("N1",), "NOM_CMP": ("DX", "DY"), "VALE": (-1.0, 0.5)}])
    assert field.numbering is made["NUME"]
    np.testing.assert_array_equal(field.values, [-1.0, 0.5, 0, 0, 0, 0])
    bare = run("CREA_CHAMP", ctx, OPERATION="AFFE", TYPE_CHAM="NOEU_DEPL_R", MAILLAGE=grid,
               AFFE=[{"NOEUD": ("N2",), "NOM_CMP": ("DX",), "VALE": (2.0,)}])
    assert bare.numbering.dofs == [(1, "DX")] and bare.values.tolist() == [2.0]
    projected = run("PROJ_BASE", ctx, BASE=modes, VECT_ASSE_GENE=[
        {"VECTEUR": Output("F"), "VECT_ASSE": bare, "TYPE_VECT": "FORC"}])
    np.testing.assert_allclose(projected["F"].values, 2.0 * modes.shapes[3], rtol=1e-12)

    def crea(**changes):
        args = dict(OPERATION="AFFE", TYPE_CHAM="NOEU_DEPL_R", NUME_DDL=made["NUME"], AFFE=[
            {"NOEUD": ("N1",), "NOM_CMP": ("DX",), "VALE": (1.0,)}])
        args.update(changes)
        with pytest.raises(DeckError) as caught:
            run("CREA_CHAMP", ctx, **args)
        return caught.value.diagnostics[0]

    assert crea(OPERATION="EVAL").code == "E-NOT-SUPPORTED"
    assert crea(AFFE=[{"NOEUD": ("N1",), "NOM_CMP": ("DRX",), "VALE": (1.0,)}]).code == \
        "E-DOF-ABSENT"
    wrong = crea(AFFE=[{"NOEUD": ("N1",), "NOM_CMP": ("DXX",), "VALE": (1.0,)}])
    assert wrong.code == "E-UNKNOWN-NAME" and "'DX'" in wrong.hint
    counts = crea(AFFE=[{"TOUT": "OUI", "NOM_CMP": ("DX", "DY"), "VALE": (1.0,)}])
    assert counts.code == "E-CHAMP-VALUES" and counts.path == "CREA_CHAMP / AFFE[1] / VALE"


def test_projection_refuses_a_matrix_of_another_numbering():
    ctx = context()
    made, modes = _basis(ctx)
    other = dis_t(mesh([(0.0, 0.0, 0.0)]), ctx)
    numbering = run("NUME_DDL", ctx, MODELE=other)
    foreign = AssembledMatrix(numbering=numbering, values=np.eye(3))
    with pytest.raises(DeckError) as caught:
        run("PROJ_BASE", ctx, BASE=modes, MATR_ASSE_GENE=[
            {"MATRICE": Output("X"), "MATR_ASSE": foreign}])
    assert caught.value.diagnostics[0].code == "E-PROJ-NUMBERING"


def test_seed_projections():
    """SDND111: generalized mass 25, stiffness 24674, force 1, initial velocities −1, −0.1."""
    ctx = context()
    grid, model, cara, blocked = seed_structure(ctx)
    force = run("AFFE_CHAR_MECA", ctx, MODELE=model, FORCE_NODALE=[{"NOEUD": ("NO1",),
                                                                    "FX": 1.0}])
    numbering, stiffness, mass = assembled(model, cara, (blocked,), ctx)
    vectors = run("CALC_VECT_ELEM", ctx, OPTION="CHAR_MECA", CHARGE=(force,))
    load = run("ASSE_VECTEUR", ctx, VECT_ELEM=vectors, NUME_DDL=numbering)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "CENTRE", "NMAX_FREQ": 1, "FREQ": (0.1,)}])
    velocities = [run("CREA_CHAMP", ctx, OPERATION="AFFE", PROL_ZERO="OUI",
                      TYPE_CHAM="NOEU_DEPL_R", MAILLAGE=grid, CHAM_NO=load, AFFE=[
                          {"TOUT": "OUI", "NOM_CMP": ("DX", "DY"), "VALE": (0.0, 0.0)},
                          {"NOEUD": ("NO1",), "NOM_CMP": ("DX", "DY"), "VALE": (v, 0.0)}])
                  for v in (-1.0, -0.1)]
    out = run("PROJ_BASE", ctx, BASE=modes, STOCKAGE="DIAG", MATR_ASSE_GENE=[
        {"MATRICE": Output("MASSEGEN"), "MATR_ASSE": mass},
        {"MATRICE": Output("RIGIDGEN"), "MATR_ASSE": stiffness}], VECT_ASSE_GENE=[
        {"VECTEUR": Output("VITINI1"), "VECT_ASSE": velocities[0], "TYPE_VECT": "VITE"},
        {"VECTEUR": Output("VITINI2"), "VECT_ASSE": velocities[1], "TYPE_VECT": "VITE"},
        {"VECTEUR": Output("FOGENE"), "VECT_ASSE": load}])
    assert out["MASSEGEN"].values.tolist() == [[25.0]]
    assert out["RIGIDGEN"].values.tolist() == [[24674.0]]
    assert out["VITINI1"].values.tolist() == [-1.0]
    assert out["VITINI2"].values == pytest.approx([-0.1], rel=1e-15)
    assert out["FOGENE"].values.tolist() == [1.0] and out["FOGENE"].kind == "FORC"
    assert not [m for m in ctx.messages if m.severity == "warning"]
