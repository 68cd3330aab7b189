"""Harmonic responses of a sub-structured model, and the functions of a mode_gene, against
closed forms.

The model is test_substructuring's: three unit masses between four unit springs, both ends
fixed, cut into two copies of the sub-structure n1 -1- n2 -1- n3, each reduced exactly
(one fixed-interface mode and one constraint mode). A unit force drives the first mass.
By hand, with a = 2 − ω², the whole chain's (K − ω² M) U = (1, 0, 0) gives

    U1 = (a² − 1) / D,   U2 = a / D,   U3 = 1 / D,   D = a³ − 2a,

and its modes are ω² = 2 − √2, 2, 2 + √2 with shapes (1, √2, 1), (1, 0, −1), (1, −√2, 1).
A mode of the generalized model is normalised to +1 on its largest modal coordinate (the
interface displacement for the first mode, a fixed-interface coordinate for the others),
which fixes its generalized mass: 2, 2 and 4 / (1 + √2/2)².
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from support.diagnostics import error_of
from support.structure import Output, context, run
from support.substructures import _model

import ressort.commands.dynamics  # noqa: F401  (registers DYNA_VIBRA)
import ressort.commands.postpro  # noqa: F401  (RECU_FONCTION)
import ressort.commands.substructuring  # noqa: F401
from ressort.base.concepts import GeneralizedHarmonic, PhysicalHarmonic

TWO_PI = 2.0 * math.pi
FREQS = (0.05, 0.12, 0.2)


def chain_response(f: float) -> tuple[float, float, float]:
    a = 2.0 - (TWO_PI * f) ** 2
    d = a ** 3 - 2.0 * a
    return (a * a - 1.0) / d, a / d, 1.0 / d


def _harmonic(ctx: Any, made: dict[str, Any], **extra: Any) -> Any:
    return run("DYNA_VIBRA", ctx, TYPE_CALCUL="HARM", BASE_CALCUL="GENE",
               MATR_MASS=made["m"], MATR_RIGI=made["k"], FREQ=FREQS,
               EXCIT=[{"VECT_ASSE_GENE": made["f"], "COEF_MULT": 1.0}], **extra)


def _value(result: PhysicalHarmonic, row: int, node: int, field: str = "DEPL") -> complex:
    return complex(result.fields[field][row, result.numbering.index(node, "DX")])


def test_harmonic_on_the_model_numbering_restores_the_whole_chain():
    ctx = context()
    made = _model(ctx)
    harm = _harmonic(ctx, made)
    assert isinstance(harm, GeneralizedHarmonic)
    assert harm.fields["DEPL"].shape == (3, made["gene"].size)  # Lagrange unknowns included
    left = run("REST_SOUS_STRUC", ctx, RESU_GENE=harm, SOUS_STRUC="S1", TOUT_CHAM="OUI")
    right = run("REST_SOUS_STRUC", ctx, RESU_GENE=harm, SOUS_STRUC="S2", NOM_CHAM=("DEPL",))
    assert isinstance(left, PhysicalHarmonic)
    assert set(right.fields) == {"DEPL"}
    for row, f in enumerate(FREQS):
        u1, u2, u3 = chain_response(f)
        w = TWO_PI * f
        assert _value(left, row, 1) == pytest.approx(u1, rel=1e-12)
        assert _value(left, row, 2) == pytest.approx(u2, rel=1e-12)
        assert _value(right, row, 0) == pytest.approx(u2, rel=1e-12)
        assert _value(right, row, 1) == pytest.approx(u3, rel=1e-12)
        assert _value(left, row, 1, "VITE") == pytest.approx(1j * w * u1, rel=1e-12)
        assert _value(left, row, 1, "ACCE") == pytest.approx(-w * w * u1, rel=1e-12)
    skeleton = run("DEFI_SQUELETTE", ctx, MODELE_GENE=made["model"], SOUS_STRUC=[
        {"NOM": "S1", "TOUT": "OUI"}, {"NOM": "S2", "TOUT": "OUI"}])
    whole = run("REST_SOUS_STRUC", ctx, RESU_GENE=harm, SQUELETTE=skeleton,
                NOM_CHAM=("DEPL",), FREQ=(0.12,))
    np.testing.assert_allclose(whole.frequencies, [0.12])
    # skeleton nodes NO1..NO6: S1's n1 n2 n3, then S2's (S2 translated by 0.2)
    u1, u2, u3 = chain_response(0.12)
    got = [_value(whole, 0, k) for k in range(6)]
    np.testing.assert_allclose(got, [0.0, u1, u2, u2, u3, 0.0], rtol=1e-12, atol=1e-15)


def test_harmonic_on_the_model_modes_and_double_restitution():
    ctx = context()
    made = _model(ctx)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=made["k"], MATR_MASS=made["m"],
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 3}])
    projected = run("PROJ_BASE", ctx, BASE=modes, STOCKAGE="PLEIN", MATR_ASSE_GENE=[
        {"MATRICE": Output("MG"), "MATR_ASSE_GENE": made["m"]},
        {"MATRICE": Output("KG"), "MATR_ASSE_GENE": made["k"]}], VECT_ASSE_GENE=[
        {"VECTEUR": Output("FG"), "VECT_ASSE_GENE": made["f"]}])
    harm = run("DYNA_VIBRA", ctx, TYPE_CALCUL="HARM", BASE_CALCUL="GENE",
               MATR_MASS=projected["MG"], MATR_RIGI=projected["KG"], FREQ=FREQS,
               EXCIT=[{"VECT_ASSE_GENE": projected["FG"], "COEF_MULT": 1.0}])
    restored_modes = run("REST_SOUS_STRUC", ctx, RESU_GENE=modes, SOUS_STRUC="S2")
    right = run("REST_SOUS_STRUC", ctx, RESU_GENE=harm, SOUS_STRUC="S2",
                MODE_MECA=restored_modes, NOM_CHAM=("DEPL",), FREQ=(0.2,))
    u1, u2, u3 = chain_response(0.2)
    assert _value(right, 0, 0) == pytest.approx(u2, rel=1e-10)
    assert _value(right, 0, 1) == pytest.approx(u3, rel=1e-10)
    assert error_of(lambda: run("REST_SOUS_STRUC", ctx, RESU_GENE=harm, SOUS_STRUC="S2",
                                NOM_CHAM=("DEPL",)))[0] == "E-REST-MODE-MECA"


class _Out:
    """CO('NAME') as the binder hands it over."""

    def __init__(self, name: str) -> None:
        self.name = name


def test_mode_gene_functions_keep_the_reference_index_shift():
    ctx = context()
    made = _model(ctx)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=made["k"], MATR_MASS=made["m"],
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 3}])
    freqs = np.sqrt([2 - math.sqrt(2), 2.0, 2 + math.sqrt(2)]) / TWO_PI
    np.testing.assert_allclose(modes.frequencies, freqs, rtol=1e-12)
    masses = (2.0, 2.0, 4.0 / (1.0 + math.sqrt(2) / 2) ** 2)
    np.testing.assert_allclose(modes.mass_gene, masses, rtol=1e-12)
    # NOM_PARA_RESU: (f1, m2), (f2, m3), (f3, 0)
    mass = run("RECU_FONCTION", ctx, RESU_GENE=modes, NOM_PARA_RESU="MASS_GENE")
    assert (mass.parameter, mass.result) == ("FREQ", "MASS_GENE")
    np.testing.assert_allclose(mass.abscissae, freqs, rtol=1e-12)
    np.testing.assert_allclose(mass.ordinates, [masses[1], masses[2], 0.0], rtol=1e-12)
    # NUME_CMP_GENE=1, S1's fixed-interface coordinate: (1 − √2/2)/√2, 1, 1 per mode;
    # the points are (0, f3), (f1, 1), (f2, 1)
    first = run("RECU_FONCTION", ctx, RESU_GENE=modes, NOM_CHAM="DEPL", NUME_CMP_GENE=1)
    np.testing.assert_allclose(first.abscissae, [0.0, freqs[0], freqs[1]], rtol=1e-12)
    np.testing.assert_allclose(first.ordinates, [freqs[2], 1.0, 1.0], rtol=1e-12)
    assert error_of(lambda: run("RECU_FONCTION", ctx, RESU_GENE=modes,
                                NOM_PARA_RESU="AMOR"))[0] == "E-RECU-PARA"
    assert error_of(lambda: run("RECU_FONCTION", ctx, RESU_GENE=modes, NOM_CHAM="DEPL",
                                NUME_CMP_GENE=5))[0] == "E-RECU-GENE"


def test_harmonic_refuses_a_load_on_another_numbering():
    ctx = context()
    made, other = _model(ctx), _model(ctx)
    assert error_of(lambda: run(
        "DYNA_VIBRA", ctx, TYPE_CALCUL="HARM", BASE_CALCUL="GENE", MATR_MASS=made["m"],
        MATR_RIGI=made["k"], FREQ=(0.1,),
        EXCIT=[{"VECT_ASSE_GENE": other["f"], "COEF_MULT": 1.0}]))[0] == "E-HARM-SHAPE"
    assert error_of(lambda: run(
        "DYNA_VIBRA", ctx, TYPE_CALCUL="HARM", BASE_CALCUL="GENE", MATR_MASS=made["m"],
        MATR_RIGI=other["k"], FREQ=(0.1,),
        EXCIT=[{"VECT_ASSE_GENE": made["f"], "COEF_MULT": 1.0}]))[0] == "E-HARM-SHAPE"
