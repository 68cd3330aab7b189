"""REST_SPEC_TEMP: a harmonic result back in time by the normalised inverse DFT — one
harmonic gives a sampled cosine of known amplitude and phase; the grid rules."""

from __future__ import annotations

import math

import numpy as np
from support.diagnostics import error_of
from support.structure import context, run

import ressort.commands.spectral  # noqa: F401
from ressort.base.concepts import GeneralizedHarmonic, ModalBasis


def _harmonic(freqs, values) -> GeneralizedHarmonic:
    basis = ModalBasis(numbering=None, frequencies=np.ones(1), omega2=np.ones(1),
                       shapes=np.ones((1, 1)), mass_gene=np.ones(1), stiffness_gene=np.ones(1))
    depl = np.asarray(values, dtype=np.complex128).reshape(-1, 1)
    return GeneralizedHarmonic(basis=basis, frequencies=np.asarray(freqs, dtype=float),
                               fields={"DEPL": depl})


def test_one_harmonic_is_a_sampled_cosine():
    """X = 2 e^{iπ/3} at f = 3 df (df = 0.5), zero elsewhere on 0…5 df: PROL_ZERO pads to
    N = 8, SYMETRIE='NON' gives 16 instants t_n = n/(16 df) with
    x_n = 2 Re(X e^{2iπ 3 n/16}) / 16."""
    df = 0.5
    freqs = df * np.arange(1, 6)
    values = [0, 0, 2 * np.exp(1j * math.pi / 3), 0, 0]
    ctx = context()
    result = run("REST_SPEC_TEMP", ctx, RESU_GENE=_harmonic(freqs, values),
                 METHODE="PROL_ZERO", SYMETRIE="NON", NOM_CHAM=("DEPL",))
    assert result.type_name == "tran_gene"
    n = np.arange(16)
    np.testing.assert_allclose(result.columns["INST"], n / (16 * df), rtol=1e-14)
    expected = 2 * 2 * np.cos(2 * math.pi * 3 * n / 16 + math.pi / 3) / 16
    np.testing.assert_allclose(result.columns["DEPL"][:, 0], expected, atol=1e-15)
    np.testing.assert_array_equal(result.columns["VITE"], 0.0)
    truncated = run("REST_SPEC_TEMP", ctx, RESU_GENE=_harmonic(freqs, values),
                    METHODE="TRONCATURE", SYMETRIE="OUI", NOM_CHAM=("DEPL",))
    m = np.arange(6)
    np.testing.assert_allclose(truncated.columns["DEPL"][:, 0],
                               2 * np.cos(2 * math.pi * 3 * m / 6 + math.pi / 3) / 6,
                               atol=1e-15)


def test_grid_refusals():
    ctx = context()
    code, message, _ = error_of(lambda: run(
        "REST_SPEC_TEMP", ctx, RESU_GENE=_harmonic([1.0, 2.0, 4.0], [1, 1, 1])))
    assert code == "E-FFT-GRID" and "equally" in message
    code, _, hint = error_of(lambda: run(
        "REST_SPEC_TEMP", ctx, RESU_GENE=_harmonic([0.25, 1.25, 2.25], [1, 1, 1])))
    assert code == "E-FFT-GRID" and "multiple" in hint
    code, _, _ = error_of(lambda: run(
        "REST_SPEC_TEMP", ctx, RESU_GENE=_harmonic([1.0, 2.0], [1, 1]), NOM_CHAM=("ACCE",)))
    assert code == "E-FFT-FIELD"
