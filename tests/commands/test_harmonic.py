"""DYNA_VIBRA(TYPE_CALCUL='HARM') against closed-form transfer functions: the two-dof chain
with hysteretic damping (complex stiffness (1 + iη) K from COMB_MATR_ASSE COMB_C), the
load multipliers (COEF_MULT_C, PHAS_DEG, PUIS_PULS, FONC_MULT), the generalized basis with
AMOR_MODAL and a complete basis against the physical result, their restitution,
extraction and test, and the data refused."""

from __future__ import annotations

import cmath
import math

import numpy as np
import pytest
from support.diagnostics import error_of
from support.structure import Output, assembled, chain_structure, context, run

import ressort.commands.dynamics  # noqa: F401  (registers DYNA_VIBRA)
import ressort.commands.postpro  # noqa: F401
import ressort.commands.restitution  # noqa: F401
from ressort.base.concepts import NodalField
from ressort.commands.harmonic_results import harmonic_value

ETA = 0.02


def chain():
    """The chain ground -3- N1 (mass 2) -1- N2 (mass 1): K = [[4, −1], [−1, 1]],
    M = diag(2, 1) on the X dofs; a unit force on N2 DX."""
    ctx = context()
    model, cara, load = chain_structure(ctx)
    numbering, stiffness, mass = assembled(model, cara, (load,), ctx)
    x1 = numbering.index(0, "DX")
    x2 = numbering.index(1, "DX")
    force = np.zeros(len(numbering.dofs))
    force[x2] = 1.0
    return ctx, numbering, stiffness, mass, NodalField(numbering=numbering, values=force), \
        x1, x2


def closed_form(omega: float, eta: float) -> tuple[complex, complex]:
    """(U1, U2) of ((1 + iη) K − ω² M) U = (0, 1) by Cramer's rule."""
    s = 1 + 1j * eta
    a, b, d = 4 * s - 2 * omega ** 2, -s, s - omega ** 2
    det = a * d - b * b
    return -b / det, a / det


def harm(ctx, m, k, **args):
    return run("DYNA_VIBRA", ctx, TYPE_CALCUL="HARM", BASE_CALCUL="PHYS", MATR_MASS=m,
               MATR_RIGI=k, **args)


def test_hysteretic_chain_matches_the_transfer_function():
    ctx, numbering, stiffness, mass, force, x1, x2 = chain()
    hysteretic = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": stiffness, "COEF_C": ("RI", 1.0, ETA)}])
    freqs = (0.05, 0.15, 0.2, 0.3)
    result = harm(ctx, mass, hysteretic, FREQ=freqs,
                  EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}])
    assert result.type_name == "dyna_harmo"
    np.testing.assert_array_equal(result.order_numbers, [1, 2, 3, 4])
    for row, f in enumerate(freqs):
        w = 2 * math.pi * f
        u1, u2 = closed_form(w, ETA)
        assert result.fields["DEPL"][row, x1] == pytest.approx(u1, rel=1e-12)
        assert result.fields["DEPL"][row, x2] == pytest.approx(u2, rel=1e-12)
        assert result.fields["VITE"][row, x2] == pytest.approx(1j * w * u2, rel=1e-12)
        assert result.fields["ACCE"][row, x2] == pytest.approx(-w * w * u2, rel=1e-12)
    # near the first resonance (ω² = (3 − √3)/2) the hysteretic response is mostly
    # imaginary: the damping is what bounds it
    w1 = math.sqrt((3 - math.sqrt(3)) / 2)
    peak = harm(ctx, mass, hysteretic, FREQ=(w1 / (2 * math.pi),),
                EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}], NOM_CHAM=("DEPL",))
    assert set(peak.fields) == {"DEPL"}
    value = peak.fields["DEPL"][0, x2]
    assert abs(value.imag) > 10 * abs(value.real)
    assert value == pytest.approx(closed_form(w1, ETA)[1], rel=1e-10)


def test_load_multipliers_phase_power_and_functions():
    """μ = g(f) · exp(i φ π/180) · ω^p with g from COEF_MULT_C and from FONC_MULT."""
    ctx, numbering, stiffness, mass, force, x1, x2 = chain()
    hysteretic = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": stiffness, "COEF_C": ("RI", 1.0, ETA)}])
    f = 0.1
    w = 2 * math.pi * f
    result = harm(ctx, mass, hysteretic, FREQ=(f,), EXCIT=[
        {"VECT_ASSE": force, "COEF_MULT_C": ("RI", 2.0, -1.0), "PHAS_DEG": 30.0,
         "PUIS_PULS": 2}])
    mu = (2 - 1j) * cmath.exp(1j * math.radians(30.0)) * w ** 2
    assert result.fields["DEPL"][0, x2] == pytest.approx(mu * closed_form(w, ETA)[1],
                                                         rel=1e-12)
    ramp = run("DEFI_FONCTION", ctx, NOM_PARA="FREQ", VALE=(0.0, 0.0, 1.0, 10.0))
    scaled = harm(ctx, mass, hysteretic, FREQ=(f,), EXCIT=[
        {"VECT_ASSE": force, "FONC_MULT": ramp}])
    assert scaled.fields["DEPL"][0, x2] == pytest.approx(10 * f * closed_form(w, ETA)[1],
                                                         rel=1e-12)


def test_viscous_damping_matrix_and_reuse_appends_frequencies():
    ctx, numbering, stiffness, mass, force, x1, x2 = chain()
    damping = run("COMB_MATR_ASSE", ctx, COMB_R=[{"MATR_ASSE": stiffness, "COEF_R": 0.01}])
    first = harm(ctx, mass, stiffness, MATR_AMOR=damping, FREQ=(0.1,),
                 EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}])
    first.name = "R"
    ctx.call = type(ctx.call)("DYNA_VIBRA", None, "R")
    more = harm(ctx, mass, stiffness, MATR_AMOR=damping, FREQ=(0.2,), RESULTAT=first,
                EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}])
    np.testing.assert_allclose(more.frequencies, [0.1, 0.2])
    for row, f in enumerate((0.1, 0.2)):
        w = 2 * math.pi * f
        # viscous C = 0.01 K: (1 + 0.01 i ω) K − ω² M, the same closed form with η = 0.01 ω
        assert more.fields["DEPL"][row, x2] == pytest.approx(closed_form(w, 0.01 * w)[1],
                                                             rel=1e-12)


def _generalized(ctx, stiffness, mass, force, storage="PLEIN"):
    basis = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 2}])
    made = run("PROJ_BASE", ctx, BASE=basis, STOCKAGE=storage, MATR_ASSE_GENE=[
        {"MATRICE": Output("MG"), "MATR_ASSE": mass},
        {"MATRICE": Output("KG"), "MATR_ASSE": stiffness}],
        VECT_ASSE_GENE=[{"VECTEUR": Output("FG"), "VECT_ASSE": force, "TYPE_VECT": "FORC"}])
    return basis, made["MG"], made["KG"], made["FG"]


def test_generalized_with_modal_damping_against_the_single_mode_closed_form():
    """AMOR_MODAL: C_ii = 2 ξ_i sqrt(K_ii M_ii); each mode is an oscillator with
    q_i = f_i / (k_i − ω² m_i + 2 i ξ_i ω sqrt(k_i m_i))."""
    ctx, numbering, stiffness, mass, force, x1, x2 = chain()
    basis, mg, kg, fg = _generalized(ctx, stiffness, mass, force, "DIAG")
    ratios = (0.01, 0.05)
    f = 0.12
    w = 2 * math.pi * f
    result = run("DYNA_VIBRA", ctx, TYPE_CALCUL="HARM", BASE_CALCUL="GENE", MATR_MASS=mg,
                 MATR_RIGI=kg, FREQ=(f,), AMOR_MODAL=[{"AMOR_REDUIT": ratios}],
                 EXCIT=[{"VECT_ASSE_GENE": fg, "COEF_MULT": 1.0}])
    assert result.type_name == "harm_gene"
    assert result.order_numbers.tolist() == [0]
    kd, md, fv = np.diag(kg.values) if kg.values.ndim == 2 else kg.values, \
        np.diag(mg.values) if mg.values.ndim == 2 else mg.values, fg.values
    for i, xi in enumerate(ratios):
        expected = fv[i] / (kd[i] - w * w * md[i] + 2j * xi * w * math.sqrt(kd[i] * md[i]))
        assert result.fields["DEPL"][0, i] == pytest.approx(expected, rel=1e-12)


def test_complete_basis_with_complex_projected_stiffness_equals_the_physical_response():
    """C8: Φᵀ K_c Φ on the complete basis, restituted, is the physical response; then
    RECU_FONCTION and TEST_RESU read the complex values."""
    ctx, numbering, stiffness, mass, force, x1, x2 = chain()
    hysteretic = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": stiffness, "COEF_C": ("RI", 1.0, ETA)}])
    basis, mg, kg, fg = _generalized(ctx, stiffness, mass, force)
    kgc = run("COMB_MATR_ASSE", ctx, COMB_C=[{"MATR_ASSE": kg, "COEF_C": ("RI", 1.0, ETA)}])
    freqs = (0.05, 0.1, 0.3)
    gene = run("DYNA_VIBRA", ctx, TYPE_CALCUL="HARM", BASE_CALCUL="GENE", MATR_MASS=mg,
               MATR_RIGI=kgc, FREQ=freqs, EXCIT=[{"VECT_ASSE_GENE": fg, "COEF_MULT": 1.0}])
    gene.name = "HG"
    physical = harm(ctx, mass, hysteretic, FREQ=freqs,
                    EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}])
    back = run("REST_GENE_PHYS", ctx, RESU_GENE=gene, TOUT_CHAM="OUI")
    assert back.type_name == "dyna_harmo"
    for name in ("DEPL", "VITE", "ACCE"):
        np.testing.assert_allclose(back.fields[name], physical.fields[name], rtol=1e-10,
                                   atol=1e-12)
    chosen = run("REST_GENE_PHYS", ctx, RESU_GENE=gene, NOM_CHAM=("DEPL",), FREQ=(0.1,))
    np.testing.assert_allclose(chosen.frequencies, [0.1])
    curve = run("RECU_FONCTION", ctx, RESULTAT=physical, NOM_CHAM="DEPL", NOEUD="N2",
                NOM_CMP="DX")
    assert curve.type_name == "fonction_c" and curve.parameter == "FREQ"
    np.testing.assert_allclose(curve.abscissae, freqs)
    expected = [closed_form(2 * math.pi * f, ETA)[1] for f in freqs]
    np.testing.assert_allclose(curve.ordinates, expected, rtol=1e-12)
    gene_curve = run("RECU_FONCTION", ctx, RESU_GENE=gene, NOM_CHAM="DEPL", NOEUD="N2",
                     NOM_CMP="DX", LIST_FREQ=run("DEFI_LIST_REEL", ctx, VALE=(0.1, 0.3)))
    np.testing.assert_allclose(gene_curve.ordinates, expected[1:], rtol=1e-10)
    value, where = harmonic_value(physical, {"NOM_CHAM": "DEPL", "NOEUD": "N2",
                                             "NOM_CMP": "DX", "FREQ": 0.3}, ctx, "TEST_RESU")
    assert value == pytest.approx(expected[2], rel=1e-12) and where["FREQ"] == 0.3
    mode_value, _ = harmonic_value(gene, {"NOM_CHAM": "DEPL", "NUME_CMP_GENE": 2,
                                          "NUME_ORDRE": 0}, ctx, "TEST_RESU")
    assert mode_value == gene.fields["DEPL"][0, 1]
    vector = run("RECU_GENE", ctx, RESU_GENE=gene, FREQ=0.3, NOM_CHAM="DEPL")
    np.testing.assert_array_equal(vector.values, gene.fields["DEPL"][2])


def test_refusals():
    ctx, numbering, stiffness, mass, force, x1, x2 = chain()
    code, _, hint = error_of(lambda: harm(ctx, mass, stiffness, FREQ=(0.1,),
                                          AMOR_MODAL=[{"AMOR_REDUIT": (0.02,)}],
                                          EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}]))
    assert code == "E-HARM-AMOR-MODAL" and "GENE" in hint
    resonance = math.sqrt((3 - math.sqrt(3)) / 2) / (2 * math.pi)
    code, message, _ = error_of(lambda: harm(ctx, mass, stiffness, FREQ=(resonance,),
                                             EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}]))
    assert code == "E-HARM-SINGULAR" and "singular" in message
    basis, mg, kg, fg = _generalized(ctx, stiffness, mass, force)
    code, _, _ = error_of(lambda: harm(ctx, mass, kg, FREQ=(0.1,),
                                       EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}]))
    assert code == "E-HARM-KIND"
    result = harm(ctx, mass, stiffness, FREQ=(0.1,),
                  EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}])
    code, message, _ = error_of(lambda: run("RECU_FONCTION", ctx, RESULTAT=result,
                                            NOM_CHAM="DEPL", NOEUD="N2", NOM_CMP="DX",
                                            FREQ=(0.2,)))
    assert code == "E-HARM-FREQ" and "0.2" in message


def test_complex_matrix_and_complex_vector_project_on_the_real_modes():
    """C8: PROJ_MATR_BASE of (1 + iη) K is (1 + iη) ΦᵀKΦ, PROJ_VECT_BASE of a complex
    load is Φᵀ F_c; the harmonic response on the complete basis is then the physical one,
    (1 + i) times the chain's transfer function."""
    ctx, numbering, stiffness, mass, force, x1, x2 = chain()
    hysteretic = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": stiffness, "COEF_C": ("RI", 1.0, ETA)}])
    basis, mg, kg, fg = _generalized(ctx, stiffness, mass, force)
    gene = run("NUME_DDL_GENE", ctx, BASE=basis, STOCKAGE="PLEIN")
    kc = run("PROJ_MATR_BASE", ctx, BASE=basis, NUME_DDL_GENE=gene, MATR_ASSE=hysteretic)
    assert kc.type_name == "matr_asse_gene_c"
    np.testing.assert_allclose(kc.values, (1 + 1j * ETA) * kg.values, rtol=1e-12, atol=1e-14)
    complex_force = NodalField(numbering=numbering, values=(1 + 1j) * force.values,
                               quantity="DEPL_C")
    fc = run("PROJ_VECT_BASE", ctx, BASE=basis, NUME_DDL_GENE=gene, VECT_ASSE=complex_force,
             TYPE_VECT="FORC")
    np.testing.assert_allclose(fc.values, (1 + 1j) * fg.values, rtol=1e-12)
    f = 0.1
    result = run("DYNA_VIBRA", ctx, TYPE_CALCUL="HARM", BASE_CALCUL="GENE", MATR_MASS=mg,
                 MATR_RIGI=kc, FREQ=(f,), EXCIT=[{"VECT_ASSE_GENE": fc, "COEF_MULT": 1.0}])
    back = run("REST_GENE_PHYS", ctx, RESU_GENE=result, NOM_CHAM=("DEPL",))
    expected = (1 + 1j) * closed_form(2 * math.pi * f, ETA)[1]
    assert back.fields["DEPL"][0, x2] == pytest.approx(expected, rel=1e-12)


def test_ideas_writes_a_frequency_response_per_frequency(tmp_path):
    """IMPR_RESU FORMAT='IDEAS' of a dyna_harmo: one dataset 55 per field and frequency,
    analysis type 5 (frequency response) with the frequency as its real parameter, the
    complex DX of each node as (real, imaginary) — the chain's transfer function."""
    import ressort.commands.output  # noqa: F401  (registers IMPR_RESU)

    ctx, numbering, stiffness, mass, force, x1, x2 = chain()
    hysteretic = run("COMB_MATR_ASSE", ctx, COMB_C=[
        {"MATR_ASSE": stiffness, "COEF_C": ("RI", 1.0, ETA)}])
    result = harm(ctx, mass, hysteretic, FREQ=(0.05, 0.1), NOM_CHAM=("DEPL",),
                  EXCIT=[{"VECT_ASSE": force, "COEF_MULT": 1.0}])
    result.name = "H"
    ctx.units[30] = tmp_path / "h.unv"
    run("IMPR_RESU", ctx, FORMAT="IDEAS", UNITE=30, RESU=[{"RESULTAT": result}])
    lines = (tmp_path / "h.unv").read_text().splitlines()
    assert lines.count("    55") == 2
    for k, f in enumerate((0.05, 0.1)):
        start = [i for i, line in enumerate(lines) if line == "    55"][k] - 1
        record6 = [int(lines[start + 7][i:i + 10]) for i in range(0, 60, 10)]
        assert record6 == [1, 5, 2, 8, 5, 3]  # frequency response, 3 dof, complex
        assert float(lines[start + 9]) == pytest.approx(f)
        assert lines[start + 12] == f"{2:10d}"  # node N2, after N1's label and values
        real, imag = (float(lines[start + 13][i:i + 13]) for i in (0, 13))
        expected = closed_form(2 * math.pi * f, ETA)[1]
        assert complex(real, imag) == pytest.approx(expected, rel=1e-5)  # E13.5
