"""GENE_MATR_ALEA: the nonparametric random matrix model and the reference's stream.

Independent expectations: the model's own definition (E[G] = I, so the mean of many
realisations is the mean matrix; the dispersion ‖G − I‖_F / ‖I‖_F is δ on average in
the mean square; every realisation symmetric positive definite), the variates' laws
(Gamma(α): mean and variance α; the polar normal pairs), and the stream's rules (one per
run, INIT_ALEA restarts it, the era picks Python 2.7's jumpahead). That the stream is
the reference's own was checked on sdnl105d (docs/substructuring.md): its RMS table
agrees to 5e-11 once the sign of a tie-normalised mode is the reference's.
"""

from __future__ import annotations

import numpy as np
import pytest
from support.context import context
from support.diagnostics import error_of

import ressort.commands.substructuring  # noqa: F401  (registers the commands)
from ressort.base.concepts import GeneralizedMatrix, ModalBasis
from ressort.base.substructures import MacroElement
from ressort.commands.context import RunOptions
from ressort.commands.substructuring.random_matrices import (
    ReferenceStream,
    gene_matr_alea,
    realisation,
)

MEAN = np.array([[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]])


def _basis() -> ModalBasis:
    return ModalBasis(numbering=None, frequencies=np.ones(3), omega2=np.ones(3),
                      shapes=np.eye(3), mass_gene=np.ones(3), stiffness_gene=np.ones(3))


def test_the_realisations_average_to_the_mean_with_the_asked_dispersion() -> None:
    ctx, draws, delta = context(), ReferenceStream(), 0.3
    samples = [realisation(MEAN, delta, draws, ctx, "t") for _ in range(4000)]
    for one in samples[:50]:
        np.testing.assert_allclose(one, one.T, rtol=0, atol=0)
        assert np.linalg.eigvalsh(one).min() > 0.0
    np.testing.assert_allclose(np.mean(samples, axis=0), MEAN, rtol=0, atol=0.03)
    # G = T⁻ᵀ A T⁻¹ with MEAN = TᵀT; δ² = E‖G − I‖²_F / n
    t = np.linalg.cholesky(MEAN).T
    inverse = np.linalg.inv(t)
    spread = [np.linalg.norm(inverse.T @ a @ inverse - np.eye(3)) ** 2 / 3 for a in samples]
    assert np.sqrt(np.mean(spread)) == pytest.approx(delta, rel=0.03)


def test_the_variates_follow_their_laws_and_the_normals_come_in_pairs() -> None:
    draws = ReferenceStream()
    gammas = np.array([draws.gamma(7.5) for _ in range(20000)])
    assert gammas.mean() == pytest.approx(7.5, rel=0.01)
    assert gammas.var() == pytest.approx(7.5, rel=0.05)
    normals = np.array([draws.normal() for _ in range(20000)])
    assert abs(normals.mean()) < 0.02 and normals.std() == pytest.approx(1.0, rel=0.02)
    # the polar method: a pair (v2·f, v1·f) from one accepted point (v1, v2)
    a, b = ReferenceStream(), ReferenceStream()
    first, second = a.normal(), a.normal()
    while True:
        v1, v2 = 2.0 * b.uniform() - 1.0, 2.0 * b.uniform() - 1.0
        if 0.0 < v1 * v1 + v2 * v2 < 1.0:
            break
    assert np.isclose(first / second, v2 / v1, rtol=1e-12)


def test_one_stream_per_run_init_alea_restarts_it_and_the_era_picks_the_python() -> None:
    mean = GeneralizedMatrix(basis=_basis(), values=MEAN, storage="PLEIN")
    ctx = context()
    one = gene_matr_alea({"MATR_MOYEN": mean, "COEF_VAR": 0.1}, ctx)
    two = gene_matr_alea({"MATR_MOYEN": mean, "COEF_VAR": 0.1}, ctx)
    assert not np.allclose(one.values, two.values)  # the stream goes on
    again = gene_matr_alea({"MATR_MOYEN": mean, "COEF_VAR": 0.1}, context())
    np.testing.assert_array_equal(again.values, one.values)  # a new run starts anew
    # INIT_ALEA restarts the uniforms; gasdev's saved normal is not reset: n = 3 takes 3
    # normals, so after two matrices none is saved (a equals a fresh run's), after a
    # third one is (b's normals are shifted by one)
    a = gene_matr_alea({"MATR_MOYEN": mean, "COEF_VAR": 0.1, "INIT_ALEA": 7}, ctx)
    fresh = gene_matr_alea({"MATR_MOYEN": mean, "COEF_VAR": 0.1, "INIT_ALEA": 7}, context())
    np.testing.assert_array_equal(a.values, fresh.values)
    b = gene_matr_alea({"MATR_MOYEN": mean, "COEF_VAR": 0.1, "INIT_ALEA": 7}, ctx)
    assert not np.allclose(b.values, a.values)
    # decks from 2013-11-06 on ran Python 2.7, whose jumpahead hashes the jump first
    later = context(options=RunOptions(era="2014-01-01"))
    newer = gene_matr_alea({"MATR_MOYEN": mean, "COEF_VAR": 0.1}, later)
    assert not np.allclose(newer.values, one.values)
    assert ReferenceStream(0, python27=True).uniform() != ReferenceStream(0).uniform()


def test_a_macro_element_draws_its_stiffness_and_keeps_the_rest() -> None:
    macro = MacroElement(basis=_basis(), stiffness=MEAN, mass=np.eye(3), damping=None)
    ctx = context()
    drawn = gene_matr_alea({"MATR_MOYEN": macro, "COEF_VAR_RIGI": 0.2,
                            "COEF_VAR_MASS": 0.0, "COEF_VAR_AMOR": 0.1}, ctx)
    assert isinstance(drawn, MacroElement) and drawn.basis is macro.basis
    assert not np.allclose(drawn.stiffness, MEAN)
    np.testing.assert_array_equal(drawn.mass, np.eye(3))
    assert drawn.damping is None
    assert [d.code for d in ctx.messages] == ["W-ALEA-NO-DAMPING"]


def test_refusals() -> None:
    mean = GeneralizedMatrix(basis=_basis(), values=MEAN, storage="PLEIN")
    code, message, _ = error_of(lambda: gene_matr_alea(
        {"MATR_MOYEN": mean, "COEF_VAR": 0.9}, context()))
    assert code == "E-ALEA-DISPERSION" and "0.707107" in message  # n = 3: √(4/8)
    diagonal = GeneralizedMatrix(basis=_basis(), values=MEAN, storage="DIAG")
    code, _, _ = error_of(lambda: gene_matr_alea({"MATR_MOYEN": diagonal}, context()))
    assert code == "E-ALEA-STORAGE"
    indefinite = GeneralizedMatrix(basis=_basis(), values=-MEAN, storage="PLEIN")
    code, _, _ = error_of(lambda: gene_matr_alea({"MATR_MOYEN": indefinite}, context()))
    assert code == "E-ALEA-NOT-DEFINITE"
