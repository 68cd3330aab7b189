"""Damped (quadratic) modes and hysteretic stiffness: MODE_ITER_SIMULT with MATR_AMOR or a
complex K against numpy's eigenvalues of the companion matrix written out here, the AMOR_HYST
rules of AFFE_CARA_ELEM, RIGI_MECA_HYST, and the refusals of bad input."""

from __future__ import annotations

import numpy as np
import pytest
from support.diagnostics import error_of
from support.structure import Output, chain_structure, context, run

from ressort.base.concepts import ComplexAssembledMatrix, ComplexModalBasis


def _chain_matrices(ctx):
    """K, M, C of the 2-dof chain with its dashpot on N1 (support.structure), assembled."""
    model, cara, load = chain_structure(ctx, damping=True)
    made = run("ASSEMBLAGE", ctx, MODELE=model, CARA_ELEM=cara, CHARGE=(load,),
               NUME_DDL=Output("NUM"), MATR_ASSE=[
                   {"MATRICE": Output("K"), "OPTION": "RIGI_MECA"},
                   {"MATRICE": Output("M"), "OPTION": "MASS_MECA"},
                   {"MATRICE": Output("C"), "OPTION": "AMOR_MECA"}])
    return model, cara, load, made["K"], made["M"], made["C"]


def _companion_roots(k: np.ndarray, m: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Roots of det(λ²M + λC + K) from the first-order form x' = A x, one per conjugate
    pair (Im λ > 0), sorted by |λ|."""
    n = k.shape[0]
    m_inv = np.linalg.inv(m)
    companion = np.block([[np.zeros((n, n)), np.eye(n)], [-m_inv @ k, -m_inv @ c]])
    roots = np.linalg.eigvals(companion)
    roots = roots[roots.imag > 0]
    return roots[np.argsort(np.abs(roots))]


def test_two_dof_dashpot_modes_are_the_companion_roots():
    ctx = context()
    _, _, _, stiffness, mass, damping = _chain_matrices(ctx)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                MATR_AMOR=damping, CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 2}])
    assert isinstance(modes, ComplexModalBasis) and modes.type_name == "mode_meca_c"
    # by hand: ground 3, link 1, masses 2 and 1, dashpot 0.5 on N1 (support.structure)
    k = np.array([[4.0, -1.0], [-1.0, 1.0]])
    m = np.diag([2.0, 1.0])
    c = np.diag([0.5, 0.0])
    roots = _companion_roots(k, m, c)
    np.testing.assert_allclose(modes.frequencies, roots.imag / (2 * np.pi), rtol=1e-12)
    np.testing.assert_allclose(
        [modes.parameter("AMOR_REDUIT", j) for j in (1, 2)], -roots.real / np.abs(roots),
        rtol=1e-11)
    # each shape solves its quadratic problem, normalised by its largest component (= 1)
    free = np.flatnonzero(stiffness.numbering.free)
    for j, root in enumerate(roots):
        shape = modes.shapes[free, j]
        residual = (root ** 2 * m + root * c + k) @ shape
        assert np.abs(residual).max() < 1e-10
        assert abs(shape[np.argmax(np.abs(shape))] - 1.0) < 1e-14
    assert np.all(modes.shapes[~stiffness.numbering.free] == 0)


def test_centre_keeps_the_roots_nearest_the_shift_sorted_by_modulus():
    ctx = context()
    _, _, _, stiffness, mass, damping = _chain_matrices(ctx)
    roots = _companion_roots(np.array([[4.0, -1.0], [-1.0, 1.0]]), np.diag([2.0, 1.0]),
                             np.diag([0.5, 0.0]))
    upper = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                MATR_AMOR=damping, CALC_FREQ=[{"OPTION": "CENTRE", "NMAX_FREQ": 1,
                                               "FREQ": abs(roots[1]) / (2 * np.pi)}])
    np.testing.assert_allclose(upper.frequencies, [roots[1].imag / (2 * np.pi)], rtol=1e-12)


def test_hysteretic_loss_factor_of_one_dof():
    """K_h = k(1 + iη): λ = i√(k/m)·√(1 + iη), so AMOR_REDUIT = sin(atan(η)/2) (≈ η/2)."""
    ctx = context()
    model, cara, load = chain_structure(ctx)
    eta = 0.2
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (3.0, 1.0, 1.0), "AMOR_HYST": eta},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (2.0,)},
        {"MAILLE": ("P2",), "CARA": "M_T_D_N", "VALE": (1.0,)}])
    blocked = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}, {"NOEUD": ("N2",), "DX": 0.0}])
    made = run("ASSEMBLAGE", ctx, MODELE=model, CARA_ELEM=cara, CHARGE=(blocked,),
               NUME_DDL=Output("NUM"), MATR_ASSE=[
                   {"MATRICE": Output("KH"), "OPTION": "RIGI_MECA_HYST"},
                   {"MATRICE": Output("K"), "OPTION": "RIGI_MECA"},
                   {"MATRICE": Output("M"), "OPTION": "MASS_MECA"}])
    assert isinstance(made["KH"], ComplexAssembledMatrix)
    np.testing.assert_allclose(made["KH"].values, (1 + 1j * eta) * made["K"].values,
                               atol=1e-15)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=made["KH"], MATR_MASS=made["M"],
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 1}])
    omega0 = np.sqrt(3.0 / 2.0)
    root = 1j * omega0 * np.sqrt(1 + 1j * eta)
    assert abs(modes.parameter("AMOR_REDUIT", 1) - np.sin(np.arctan(eta) / 2)) < 1e-13
    assert abs(modes.frequencies[0] - root.imag / (2 * np.pi)) < 1e-13


def test_amor_hyst_is_kept_by_stiffness_kinds_only():
    """η goes with the K_* kind of its occurrence; on a mass it is nothing; a later K_*
    occurrence without AMOR_HYST resets it to 0."""
    ctx = context()
    model, _, load = chain_structure(ctx)

    def hysteretic(*discret):
        cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=list(discret))
        elementary = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model,
                         CARA_ELEM=cara, CHARGE=(load,))
        numbering = run("NUME_DDL", ctx, MATR_RIGI=(elementary,))
        hyst = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA_HYST", MODELE=model,
                   RIGI_MECA=elementary)
        assert hyst.type_name == "matr_elem_depl_c"
        return run("ASSE_MATRICE", ctx, MATR_ELEM=hyst, NUME_DDL=numbering).values

    spring = {"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (3.0, 3.0, 3.0)}
    kept = hysteretic(dict(spring, AMOR_HYST=0.1))
    assert abs(kept[0, 0] - (3.0 + 0.3j)) < 1e-15
    on_mass = hysteretic(spring, {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (2.0,),
                                  "AMOR_HYST": 0.1})
    assert on_mass[0, 0] == 3.0
    reset = hysteretic(dict(spring, AMOR_HYST=0.1), spring)
    assert reset[0, 0] == 3.0


def test_bad_input_is_refused_with_its_own_code():
    ctx = context()
    model, cara, load, stiffness, mass, damping = _chain_matrices(ctx)
    damped = {"MATR_RIGI": stiffness, "MATR_MASS": mass, "MATR_AMOR": damping}
    code, _, _ = error_of(lambda: run("MODE_ITER_SIMULT", ctx, **damped, CALC_FREQ=[
        {"OPTION": "BANDE", "FREQ": (0.0, 1.0)}]))
    assert code == "E-QUAD-OPTION"
    code, _, _ = error_of(lambda: run("MODE_ITER_SIMULT", ctx, **damped, METHODE="JACOBI",
                                      CALC_FREQ=[]))
    assert code == "E-QUAD-METHOD"
    code, _, _ = error_of(lambda: run("MODE_ITER_SIMULT", ctx, **damped, CALC_FREQ=[
        {"OPTION": "CENTRE", "FREQ": 0.0}]))
    assert code == "E-QUAD-SHIFT"
    code, message, hint = error_of(lambda: run(
        "ASSEMBLAGE", ctx, MODELE=model, CARA_ELEM=cara, CHARGE=(load,), NUME_DDL=Output("N"),
        MATR_ASSE=[{"MATRICE": Output("KH"), "OPTION": "RIGI_MECA_HYST"}]))
    assert code == "E-HYST-NO-RIGI" and "RIGI_MECA" in hint
    complex_c = run("COMB_MATR_ASSE", ctx, COMB_C=[{"MATR_ASSE": damping, "COEF_C": 1j}])
    code, message, _ = error_of(lambda: run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness,
                                            MATR_MASS=mass, MATR_AMOR=complex_c, CALC_FREQ=[]))
    assert code == "E-NOT-SUPPORTED" and "real" in message


@pytest.mark.parametrize("count", [5])
def test_more_modes_than_the_problem_has_warns_and_keeps_all(count):
    ctx = context()
    _, _, _, stiffness, mass, damping = _chain_matrices(ctx)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                MATR_AMOR=damping, CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": count}])
    assert modes.n_modes == 2
    assert "W-MODES-NMAX" in [m.code for m in ctx.messages]


def test_the_hysteretic_stiffness_function_gives_the_assembled_complex_matrix():
    """assembly.hysteretic_stiffness, the entry point harmonic solvers call: the
    matrix ASSEMBLAGE OPTION='RIGI_MECA_HYST' gives, (1 + iη)K on the ground spring."""
    from ressort.commands.assembly import hysteretic_stiffness

    ctx = context()
    model, _, load = chain_structure(ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (3.0, 1.0, 1.0), "AMOR_HYST": 0.05},
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (1.0, 0.0, 0.0)}])
    made = run("ASSEMBLAGE", ctx, MODELE=model, CARA_ELEM=cara, CHARGE=(load,),
               NUME_DDL=Output("NUM"), MATR_ASSE=[
                   {"MATRICE": Output("K"), "OPTION": "RIGI_MECA"},
                   {"MATRICE": Output("KH"), "OPTION": "RIGI_MECA_HYST"}])
    direct = hysteretic_stiffness(model, cara, None, [load], made["NUM"], ctx, "test")
    assert isinstance(direct, ComplexAssembledMatrix) and direct.numbering is made["NUM"]
    np.testing.assert_array_equal(direct.values, made["KH"].values)
    dofs = direct.numbering.dofs
    n1, n2 = dofs.index((0, "DX")), dofs.index((1, "DX"))
    assert abs(direct.values[n1, n1] - (3.0 * (1 + 0.05j) + 1.0)) < 1e-15
    assert direct.values[n1, n2] == -1.0  # the link has no AMOR_HYST: real
