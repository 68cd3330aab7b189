"""AFFE_MODELE, AFFE_CARA_ELEM, AFFE_CHAR_MECA and the element matrices they lead to."""

from __future__ import annotations

import numpy as np
import pytest
from support.structure import codes, context, dis_t, mesh, run

from ressort.base.diagnostics import DeckError


def _error(call):
    with pytest.raises(DeckError) as caught:
        call()
    return caught.value.diagnostics[0]


def _element(model, cara, option, index, ctx):
    elementary = run("CALC_MATR_ELEM", ctx, OPTION=option, MODELE=model, CARA_ELEM=cara)
    return elementary.element_matrices[index], elementary.element_dofs[index]


# ----------------------------------------------------------------------------- AFFE_MODELE


def test_dis_t_on_every_cell_gives_three_translations_per_node():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (1, 0, 0)], segments=((0, 1),)), ctx)
    assert model.elements == [(0, "DIS_T"), (1, "DIS_T"), (2, "DIS_T")]
    assert model.node_components == {0: ("DX", "DY", "DZ"), 1: ("DX", "DY", "DZ")}


def test_nodes_get_point_elements_and_later_occurrences_reassign():
    ctx = context()
    grid = mesh([(0, 0, 0), (1, 0, 0), (2, 0, 0)], segments=((0, 1),), points=False,
                groups_no={"END": [2]})
    model = run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T"},
        {"MAILLE": ("S1",), "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_TR"},
        {"GROUP_NO": ("END",), "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T"}])
    assert model.elements == [(0, "DIS_TR"), (-3, "DIS_T")]
    assert model.node_components[0] == ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")
    assert model.node_components[2] == ("DX", "DY", "DZ")


def test_affe_modele_errors_name_the_keyword_and_suggest():
    ctx = context()
    grid = mesh([(0, 0, 0)], groups_ma={"RESSORT": [0]})
    bad = _error(lambda: run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DKT"}]))
    assert bad.code == "E-NOT-SUPPORTED" and bad.path == "AFFE_MODELE / AFFE[1] / MODELISATION"
    no_segment = _error(lambda: run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "POU_D_T"}]))
    assert no_segment.code == "E-MODEL-EMPTY"  # a beam lies on SEG2 cells only
    unknown = _error(lambda: run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"GROUP_MA": ("RESORT",), "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T"}]))
    assert unknown.code == "E-UNKNOWN-GROUP" and "RESSORT" in unknown.hint


# ----------------------------------------------------------------------------- AFFE_CARA_ELEM


def test_k_t_d_l_is_a_spring_between_the_two_nodes():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (2, 0, 0)], segments=((0, 1),), points=False), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (10.0, 20.0, 30.0)}])
    matrix, dofs = _element(model, cara, "RIGI_MECA", 0, ctx)
    k = np.diag([10.0, 20.0, 30.0])
    np.testing.assert_array_equal(matrix, np.block([[k, -k], [-k, k]]))
    assert dofs == [(0, "DX"), (0, "DY"), (0, "DZ"), (1, "DX"), (1, "DY"), (1, "DZ")]


def test_full_symmetric_matrices_are_upper_triangles_by_columns():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (1, 0, 0)], segments=((0, 1),)), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "M_T_L", "VALE": tuple(float(v) for v in range(1, 22))},
        {"MAILLE": ("P1",), "CARA": "K_T_N", "VALE": (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)},
        {"MAILLE": ("P2",), "CARA": "K_T_N", "SYME": "NON", "VALE": tuple(range(1, 10))}])
    expected_mass = np.array([
        [1, 2, 4, 7, 11, 16],
        [2, 3, 5, 8, 12, 17],
        [4, 5, 6, 9, 13, 18],
        [7, 8, 9, 10, 14, 19],
        [11, 12, 13, 14, 15, 20],
        [16, 17, 18, 19, 20, 21]], dtype=float)
    np.testing.assert_array_equal(_element(model, cara, "MASS_MECA", 2, ctx)[0], expected_mass)
    np.testing.assert_array_equal(_element(model, cara, "RIGI_MECA", 0, ctx)[0],
                                  [[1, 2, 4], [2, 3, 5], [4, 5, 6]])
    np.testing.assert_array_equal(_element(model, cara, "RIGI_MECA", 1, ctx)[0],
                                  [[1, 4, 7], [2, 5, 8], [3, 6, 9]])


def test_local_frame_of_a_diagonal_spring_is_rotated_into_global():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (1, 1, 0), (1, 1, 1)], segments=((0, 1), (0, 2)),
                       points=False), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (4.0, 2.0, 6.0), "REPERE": "LOCAL"},
        {"MAILLE": ("S2",), "CARA": "K_T_D_L", "VALE": (9.0, 0.0, 0.0)}])
    axis, across = np.array([1, 1, 0]) / np.sqrt(2), np.array([-1, 1, 0]) / np.sqrt(2)
    block = 4.0 * np.outer(axis, axis) + 2.0 * np.outer(across, across) + 6.0 * np.diag([0, 0, 1])
    matrix = _element(model, cara, "RIGI_MECA", 0, ctx)[0]
    np.testing.assert_allclose(matrix, np.block([[block, -block], [-block, block]]), atol=1e-14)
    # the second occurrence gives no REPERE: it keeps the previous one (LOCAL)
    assert [d.repere for d in cara.discrets] == ["LOCAL", "LOCAL"]
    space = np.ones(3) / np.sqrt(3)
    along = 9.0 * np.outer(space, space)
    np.testing.assert_allclose(_element(model, cara, "RIGI_MECA", 1, ctx)[0],
                               np.block([[along, -along], [-along, along]]), atol=1e-14)


def test_eccentric_point_mass_couples_translations_and_rotations():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0)]), ctx, "DIS_TR")
    values = (2.0, 1.0, 2.0, 3.0, 0.01, 0.02, 0.03, 0.1, 0.2, 0.3)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "M_TR_D_N", "VALE": values}])
    mass = _element(model, cara, "MASS_MECA", 0, ctx)[0]
    np.testing.assert_allclose(np.diag(mass)[:3], 2.0)
    assert mass[1, 3] == pytest.approx(-0.6)  # (DY, DRX) = -m ez
    assert mass[0, 4] == pytest.approx(0.6)  # (DX, DRY) = m ez
    assert mass[2, 4] == pytest.approx(-0.2)  # (DZ, DRY) = -m ex
    assert mass[0, 5] == pytest.approx(-0.4)  # (DX, DRZ) = -m ey
    assert mass[3, 3] == pytest.approx(1.0 + 2.0 * (0.2**2 + 0.3**2))
    assert mass[3, 4] == pytest.approx(0.01 - 2.0 * 0.1 * 0.2)  # Ixy - m ex ey
    assert mass[4, 5] == pytest.approx(0.02 - 2.0 * 0.2 * 0.3)  # Iyz - m ey ez
    np.testing.assert_allclose(mass, mass.T)
    # kinetic energy of a rotation about z: the centre of mass moves at |w x e|
    w = np.array([0, 0, 0, 0, 0, 1.0])
    assert w @ mass @ w == pytest.approx(3.0 + 2.0 * (0.1**2 + 0.2**2))


def test_a_later_occurrence_replaces_the_whole_family_on_an_element():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0)]), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (1.0, 2.0, 3.0)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (5.0,)},
        {"MAILLE": ("P1",), "CARA": "K_T_N", "VALE": (7.0, 0.0, 7.0, 0.0, 0.0, 7.0)}])
    assert [d.cara for d in cara.discrets] == ["K_T_N", "M_T_D_N"]
    np.testing.assert_array_equal(_element(model, cara, "RIGI_MECA", 0, ctx)[0], 7 * np.eye(3))
    np.testing.assert_array_equal(_element(model, cara, "MASS_MECA", 0, ctx)[0], 5 * np.eye(3))


def test_node_keywords_reach_the_point_elements_created_on_nodes():
    ctx = context()
    grid = mesh([(0, 0, 0), (1, 0, 0)], points=False, groups_no={"MASSES": [0, 1]})
    model = run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"GROUP_NO": ("MASSES",), "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T"}])
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"NOEUD": ("N2",), "CARA": "M_T_D_N", "VALE": (3.0,)}])
    assert [(d.element, d.cara) for d in cara.discrets] == [(1, "M_T_D_N")]


def test_cara_errors():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (1, 0, 0)], segments=((0, 1),)), ctx)

    def cara(**occurrence):
        return lambda: run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[occurrence])

    count = _error(cara(MAILLE=("P1",), CARA="K_T_D_N", VALE=(1.0, 2.0)))
    assert count.code == "E-CARA-VALUES" and "takes 3" in count.message
    assert count.path == "AFFE_CARA_ELEM / DISCRET[1] / VALE"
    assert _error(cara(MAILLE=("P1",), CARA="K_T_L", VALE=(1.0,) * 20)).code == "E-CARA-VALUES"
    unknown = _error(cara(MAILLE=("PP1",), CARA="K_T_D_N", VALE=(1.0, 2.0, 3.0)))
    assert unknown.code == "E-UNKNOWN-CELL" and unknown.hint == "did you mean 'P1'?"
    node = _error(cara(NOEUD=("NO1",), CARA="M_T_D_N", VALE=(1.0,)))
    assert node.code == "E-UNKNOWN-NODE" and "'N1'" in node.hint
    kind = _error(cara(MAILLE=("P1",), CARA="K_T_D_L", VALE=(1.0, 2.0, 3.0)))
    assert kind.code == "E-CARA-ELEMENT"
    rotations = _error(cara(MAILLE=("P1",), CARA="K_TR_D_N", VALE=(1.0,) * 6))
    assert rotations.code == "E-CARA-ELEMENT" and "DIS_TR" in rotations.hint
    name = _error(cara(MAILLE=("P1",), CARA="K_T_DN", VALE=(1.0,)))
    assert name.code == "E-NOT-SUPPORTED" and "K_T_D_N" in name.hint


def test_segment_mass_kinds_give_no_mass_as_in_the_reference():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (1, 0, 0)], segments=((0, 1),), points=False), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "M_T_D_L", "VALE": (4.0,)}])
    assert "W-CARA-IGNORED" in codes(ctx)
    np.testing.assert_array_equal(_element(model, cara, "MASS_MECA", 0, ctx)[0], 0.0)


# ----------------------------------------------------------------------------- AFFE_CHAR_MECA


def test_ddl_impo_later_occurrences_override_and_missing_components():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (1, 0, 0)]), ctx)
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"TOUT": "OUI", "DX": 0.0, "DRX": 0.0},
        {"NOEUD": ("N1",), "DX": 0.5}])
    assert load.imposed == {(0, "DX"): 0.5, (1, "DX"): 0.0}
    assert "W-DOF-ABSENT" in codes(ctx)  # DRX exists on no node of a DIS_T model
    named = _error(lambda: run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"NOEUD": ("N2",), "DRZ": 0.0}]))
    assert named.code == "E-DOF-ABSENT" and "DX, DY, DZ" in named.hint
    moment = _error(lambda: run("AFFE_CHAR_MECA", ctx, MODELE=model, FORCE_NODALE=[
        {"NOEUD": ("N1",), "MX": 1.0}]))
    assert moment.path == "AFFE_CHAR_MECA / FORCE_NODALE[1]"


def test_forces_override_per_dof_and_encastre_blocks_everything():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (1, 0, 0)]), ctx, "DIS_TR")
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"NOEUD": ("N1",), "LIAISON": "ENCASTRE"}],
               FORCE_NODALE=[{"TOUT": "OUI", "FX": 1.0, "MZ": 2.0},
                             {"NOEUD": ("N2",), "FX": 3.0}])
    assert load.imposed == {(0, c): 0.0 for c in ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")}
    assert load.nodal_forces == {(0, "DX"): 1.0, (0, "DRZ"): 2.0, (1, "DX"): 3.0,
                                 (1, "DRZ"): 2.0}
    unsupported = _error(lambda: run("AFFE_CHAR_MECA", ctx, MODELE=model,
                                     ROTATION=[{"VITESSE": 9.81}]))
    assert unsupported.code == "E-NOT-SUPPORTED"


def test_numbering_keeps_blocked_dofs_with_their_values():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (1, 0, 0)]), ctx)
    first = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[{"NOEUD": ("N2",), "DY": 0.1}])
    second = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[{"NOEUD": ("N2",), "DY": 0.2}],
                 FORCE_NODALE=[{"NOEUD": ("N1",), "FZ": -4.0}])
    rigidity = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model,
                   CHARGE=(first, second))
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(rigidity,))
    assert numbering.dofs == [(0, "DX"), (0, "DY"), (0, "DZ"), (1, "DX"), (1, "DY"), (1, "DZ")]
    assert numbering.blocked.tolist() == [False] * 4 + [True, False]
    assert numbering.imposed_values[4] == 0.2
    assert "W-DDL-CONFLICT" in codes(ctx) and "W-MATR-ELEM-ZERO" in codes(ctx)
    vectors = run("CALC_VECT_ELEM", ctx, OPTION="CHAR_MECA", CHARGE=(second,))
    field = run("ASSE_VECTEUR", ctx, VECT_ELEM=vectors, NUME_DDL=numbering)
    np.testing.assert_array_equal(field.values, [0, 0, -4.0, 0, 0, 0])
    assert "W-IMPOSED-NOT-IN-VECTOR" in codes(ctx)


def test_rotations_turn_with_the_local_frame_too():
    """A DIS_TR spring along Y: local x = global Y, local y = −X, local z = Z."""
    ctx = context()
    model = dis_t(mesh([(0, 0, 0), (0, 2, 0)], segments=((0, 1),), points=False), ctx, "DIS_TR")
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_TR_D_L", "VALE": (1.0, 2.0, 3.0, 4.0, 5.0, 6.0),
         "REPERE": "LOCAL"}])
    matrix, dofs = _element(model, cara, "RIGI_MECA", 0, ctx)
    block = np.diag([2.0, 1.0, 3.0, 5.0, 4.0, 6.0])
    np.testing.assert_allclose(matrix, np.block([[block, -block], [-block, block]]), atol=1e-14)
    assert len(dofs) == 12


def test_components_of_other_physics_are_refused():
    ctx = context()
    model = dis_t(mesh([(0, 0, 0)]), ctx)
    refused = _error(lambda: run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"TOUT": "OUI", "DX": 0.0, "TEMP": 20.0}]))
    assert refused.code == "E-NOT-SUPPORTED" and refused.path.endswith("DDL_IMPO[1] / TEMP")
