"""COMB_MATR_ASSE: COMB_C gives a complex matrix Σ c_i A_i (checked entry by entry on the
2-dof chain), COMB_R takes a part of a complex one, and complex matrices are refused where
only real ones are computed."""

from __future__ import annotations

import cmath
import math
import shutil
from pathlib import Path

import h5py
import numpy as np
import scipy.sparse
from support.diagnostics import error_of
from support.structure import assembled, chain_structure, context, run

from ressort.base.concepts import ComplexAssembledMatrix
from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"


def _chain():
    ctx = context()
    model, cara, load = chain_structure(ctx)
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    return ctx, stiffness, mass


def test_comb_c_is_the_complex_sum_entry_by_entry():
    """K (1 + 0.01 i) − 2 M with COEF_C in both literal forms: ('RI', 1, 0.01) and
    ('MP', 2, 180°) = −2."""
    ctx, stiffness, mass = _chain()
    combined = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": stiffness, "COEF_C": ("RI", 1.0, 0.01)},
        {"MATR_ASSE": mass, "COEF_C": ("MP", 2.0, 180.0)}])
    assert isinstance(combined, ComplexAssembledMatrix)
    assert type(combined).type_name == "matr_asse_depl_c"
    expected = (1 + 0.01j) * stiffness.values + cmath.rect(2.0, math.pi) * mass.values
    np.testing.assert_allclose(combined.values, expected, rtol=0, atol=1e-15)
    # by hand: N1 DX has K = 3 + 1 (ground and link springs) and M = 2: 4.04i... − 4
    assert abs(combined.values[0, 0] - 0.04j) < 1e-15
    assert abs(combined.values[0, 3] - (-1 - 0.01j)) < 1e-15  # the link, N1 DX – N2 DX


def test_comb_c_with_a_real_coefficient_and_comb_r_of_a_part():
    ctx, stiffness, mass = _chain()
    complex_k = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": stiffness, "COEF_C": 1 + 0.05j}, {"MATR_ASSE": mass, "COEF_R": 3.0}])
    np.testing.assert_allclose(complex_k.values, (1 + 0.05j) * stiffness.values
                               + 3.0 * mass.values, atol=1e-15)
    imaginary = run("COMB_MATR_ASSE", ctx, COMB_R=[
        {"MATR_ASSE": complex_k, "COEF_R": 2.0, "PARTIE": "IMAG"}])
    np.testing.assert_allclose(imaginary.values, 0.1 * stiffness.values, atol=1e-15)
    assert not isinstance(imaginary, ComplexAssembledMatrix)
    real = run("COMB_MATR_ASSE", ctx, COMB_R=[
        {"MATR_ASSE": complex_k, "COEF_R": 1.0, "PARTIE": "REEL"},
        {"MATR_ASSE": mass, "COEF_R": -3.0}])
    np.testing.assert_allclose(real.values, stiffness.values, atol=1e-14)


def test_complex_matrices_are_refused_where_only_real_ones_compute():
    ctx, stiffness, mass = _chain()
    complex_k = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": stiffness, "COEF_C": ("RI", 1.0, 0.01)}])
    code, message, _ = error_of(lambda: run("COMB_MATR_ASSE", ctx, COMB_R=[
        {"MATR_ASSE": complex_k, "COEF_R": 1.0}]))
    assert code == "E-COMB-PARTIE" and "PARTIE" in message
    code, _, _ = error_of(lambda: run("COMB_MATR_ASSE", ctx, COMB_R=[
        {"MATR_ASSE": stiffness, "COEF_R": 1.0, "PARTIE": "REEL"}]))
    assert code == "E-COMB-PARTIE"
    # a complex K has damped modes (quadratic_modes.py), by SORENSEN or QZ only
    code, message, _ = error_of(lambda: run("MODE_ITER_SIMULT", ctx, MATR_RIGI=complex_k,
                                            MATR_MASS=mass, METHODE="TRI_DIAG", CALC_FREQ=[]))
    assert code == "E-QUAD-METHOD" and "complex" in message
    code, message, _ = error_of(lambda: run("INFO_MODE", ctx, MATR_RIGI=complex_k,
                                            MATR_MASS=mass, FREQ=(0.0, 1.0)))
    assert code == "E-NOT-SUPPORTED" and "complex" in message


def test_a_deck_builds_a_complex_matrix_and_stores_it(tmp_path: Path) -> None:
    deck = tmp_path / "case.comm"
    deck.write_text("""DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='MASS', CARA='K_T_D_N', VALE=(100., 100., 100.)),
                               _F(GROUP_MA='MASS', CARA='M_T_D_N', VALE=2.)))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
KC = COMB_MATR_ASSE(COMB_C=_F(MATR_ASSE=K, COEF_C=('RI', 1.0, 0.01)))
FIN()
""")
    shutil.copy(DECKS / "mass_spring_1dof.mail", tmp_path / "case.mail")
    result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    assert result.status in ("ok", "no-test"), [m.message for m in result.messages]
    with h5py.File(tmp_path / "case.h5") as stored:
        group = stored["concepts/KC/values"]
        dense = scipy.sparse.csr_matrix((group["data"][:], group["indices"][:],
                                         group["indptr"][:])).toarray()
    np.testing.assert_allclose(dense, (100 + 1j) * np.eye(3), atol=1e-15)


def _generalized(ctx, stiffness, mass):
    from support.structure import Output

    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                METHODE="SORENSEN", CALC_FREQ=[])
    made = run("PROJ_BASE", ctx, BASE=modes, STOCKAGE="DIAG", MATR_ASSE_GENE=[
        {"MATRICE": Output("KG"), "MATR_ASSE": stiffness},
        {"MATRICE": Output("MG"), "MATR_ASSE": mass}])
    return modes, made["KG"], made["MG"]


def test_comb_c_of_generalized_matrices_stays_on_their_basis():
    """(1 + 0.02 i) diag(k_j) − 0.5 diag(m_j): the projected chain's modal values."""
    ctx, stiffness, mass = _chain()
    modes, k_gene, m_gene = _generalized(ctx, stiffness, mass)
    combined = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": k_gene, "COEF_C": ("RI", 1.0, 0.02)},
        {"MATR_ASSE": m_gene, "COEF_R": -0.5}])
    assert type(combined).type_name == "matr_asse_gene_c" and combined.basis is modes
    np.testing.assert_allclose(np.diag(combined.values), (1 + 0.02j) * modes.stiffness_gene
                               - 0.5 * modes.mass_gene, rtol=1e-12)
    real = run("COMB_MATR_ASSE", ctx, COMB_R=[
        {"MATR_ASSE": combined, "COEF_R": 1.0, "PARTIE": "IMAG"}])
    assert type(real).type_name == "matr_asse_gene_r"
    np.testing.assert_allclose(np.diag(real.values), 0.02 * modes.stiffness_gene, rtol=1e-12)
    code, _, _ = error_of(lambda: run("COMB_MATR_ASSE", ctx, COMB_R=[
        {"MATR_ASSE": k_gene, "COEF_R": 1.0}, {"MATR_ASSE": stiffness, "COEF_R": 1.0}]))
    assert code == "E-COMB-KIND"
    code, message, _ = error_of(lambda: run("INFO_MODE", ctx, MATR_RIGI=combined,
                                            MATR_MASS=m_gene, FREQ=(0.0, 1.0)))
    assert code == "E-NOT-SUPPORTED" and "complex" in message
