"""DYNA_VIBRA(BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN') against closed forms: the discrete
solutions of NEWMARK (trapezoidal rule) and DIFF_CENTRE on a one-dof oscillator, a
Rayleigh-damped beam vibrating in its first mode, WILSON against the exact motion, the
initial-acceleration solve of ETAT_INIT, a restart, archiving, imposed motion, the energy
balance, and the data the schemes refuse."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.beams import assemble, beam_model, line, modes
from support.diagnostics import error_of
from support.structure import run, seed_structure

import ressort.commands.dynamics  # noqa: F401  (registers DYNA_VIBRA)
from ressort.base.concepts import NodalField, PhysicalTransient

K, M = 24674.0, 25.0  # the seed's one free dof: 5 Hz
OMEGA = math.sqrt(K / M)


def oscillator(option: str = "MASS_MECA"):
    """(ctx, stiffness, mass, numbering, dof) of the seed's one-dof oscillator (NO1 DX)."""
    from support.structure import context

    ctx = context()
    grid, model, cara, blocked = seed_structure(ctx)
    rigi = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CARA_ELEM=cara,
               CHARGE=(blocked,))
    mass = run("CALC_MATR_ELEM", ctx, OPTION=option, MODELE=model, CARA_ELEM=cara,
               CHARGE=(blocked,))
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(rigi,))
    k = run("ASSE_MATRICE", ctx, MATR_ELEM=rigi, NUME_DDL=numbering)
    m = run("ASSE_MATRICE", ctx, MATR_ELEM=mass, NUME_DDL=numbering)
    dof = numbering.index(grid.node_index("NO1"), "DX")
    return ctx, k, m, numbering, dof, model, blocked


def field(numbering, values: dict[int, float]) -> NodalField:
    array = np.zeros(len(numbering.dofs))
    for i, v in values.items():
        array[i] = v
    return NodalField(numbering=numbering, values=array)


def phys(ctx, k, m, **args) -> PhysicalTransient:
    return run("DYNA_VIBRA", ctx, TYPE_CALCUL="TRAN", BASE_CALCUL="PHYS", MATR_MASS=m,
               MATR_RIGI=k, **args)


def test_newmark_free_vibration_is_the_trapezoidal_rule_discrete_solution():
    """From u0 with ETAT_INIT DEPL (a0 = −k u0/m solved), the average-acceleration rule
    keeps the amplitude and turns by θ = 2 atan(ω dt / 2) per step: u_n = u0 cos(nθ)."""
    ctx, k, m, numbering, dof, *_ = oscillator()
    dt, steps, u0 = 0.004, 150, 0.01
    result = phys(ctx, k, m, SCHEMA_TEMPS=[{"SCHEMA": "NEWMARK"}],
                  ETAT_INIT=[{"DEPL": field(numbering, {dof: u0})}],
                  INCREMENT=[{"PAS": dt, "INST_FIN": dt * steps}])
    theta = 2.0 * math.atan(OMEGA * dt / 2.0)
    n = np.arange(steps + 1)
    np.testing.assert_allclose(result.instants, dt * n, rtol=0, atol=1e-12)
    np.testing.assert_allclose(result.fields["DEPL"][:, dof], u0 * np.cos(n * theta),
                               rtol=0, atol=1e-12)
    assert result.fields["ACCE"][0, dof] == pytest.approx(-K / M * u0, rel=1e-12)
    assert result.order_numbers[0] == 0


def test_no_etat_init_starts_from_rest_even_under_a_load():
    """§2.5: no ETAT_INIT → a0 = 0 though F(0) ≠ 0; the first NEWMARK step then gives
    u1 = F dt² / (4m + k dt²) (from K* u1 = F + M a0 u0 terms, all zero)."""
    ctx, k, m, numbering, dof, *_ = oscillator()
    dt, force = 0.001, 50.0
    result = phys(ctx, k, m, EXCIT=[{"VECT_ASSE": field(numbering, {dof: force})}],
                  INCREMENT=[{"PAS": dt, "INST_FIN": 2 * dt}])
    assert result.fields["ACCE"][0, dof] == 0.0
    a0 = 4.0 / dt ** 2
    assert result.fields["DEPL"][1, dof] == pytest.approx(force / (K + a0 * M), rel=1e-12)


def test_diff_centre_is_the_central_difference_recurrence():
    """Central differences on a lumped mass: cos θ = 1 − (ω dt)²/2, u_n = u0 cos(nθ)."""
    ctx, k, m, numbering, dof, *_ = oscillator("MASS_MECA_DIAG")
    dt, steps, u0 = 0.002, 100, 0.02
    result = phys(ctx, k, m, SCHEMA_TEMPS=[{"SCHEMA": "DIFF_CENTRE"}],
                  ETAT_INIT=[{"DEPL": field(numbering, {dof: u0})}],
                  INCREMENT=[{"PAS": dt, "INST_FIN": dt * steps}])
    theta = math.acos(1.0 - (OMEGA * dt) ** 2 / 2.0)
    np.testing.assert_allclose(result.fields["DEPL"][:, dof],
                               u0 * np.cos(np.arange(steps + 1) * theta), rtol=0, atol=1e-12)


def test_wilson_approaches_the_exact_motion():
    ctx, k, m, numbering, dof, *_ = oscillator()
    dt, u0 = 2e-4, 0.01
    result = phys(ctx, k, m, SCHEMA_TEMPS=[{"SCHEMA": "WILSON", "THETA": 1.4}],
                  ETAT_INIT=[{"DEPL": field(numbering, {dof: u0})}],
                  INCREMENT=[{"PAS": dt, "INST_FIN": 0.2}])
    exact = u0 * np.cos(OMEGA * result.instants)
    np.testing.assert_allclose(result.fields["DEPL"][:, dof], exact, atol=2e-4 * u0)


def test_rayleigh_damping_decays_the_first_beam_mode_at_its_modal_rate():
    """A beam with AMOR_ALPHA (on K) and AMOR_BETA (on M), started in its first mode, stays
    in it and decays with ξ1 = α ω1 / 2 + β / (2 ω1)."""
    alpha, beta = 1e-4, 2.0
    ctx, model, material, cara = beam_model(line(10), "POU_D_E", {
        "SECTION": "RECTANGLE", "CARA": ("HY", "HZ"), "VALE": (0.02, 0.01)},
        {"E": 2.1e11, "NU": 0.3, "RHO": 7800.0, "AMOR_ALPHA": alpha, "AMOR_BETA": beta})
    clamp = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"GROUP_NO": ("A",), **{c: 0.0 for c in ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")}}])
    numbering, k, m, c = assemble(ctx, model, material, cara, (clamp,),
                                  ("RIGI_MECA", "MASS_MECA", "AMOR_MECA"))
    np.testing.assert_allclose(c.values, alpha * k.values + beta * m.values, atol=1e-6)
    basis = modes(ctx, k, m, 1)
    omega1 = 2 * math.pi * float(basis.frequencies[0])
    xi = alpha * omega1 / 2 + beta / (2 * omega1)
    period = 2 * math.pi / omega1
    dt = period / 400
    shape = basis.shapes[:, 0]
    result = phys(ctx, k, m, MATR_AMOR=c,
                  ETAT_INIT=[{"DEPL": NodalField(numbering=numbering, values=shape.copy())}],
                  INCREMENT=[{"PAS": dt, "INST_FIN": 2 * period}])
    tip = int(np.argmax(np.abs(shape)))
    t = result.instants
    wd = omega1 * math.sqrt(1 - xi ** 2)
    exact = shape[tip] * np.exp(-xi * omega1 * t) * (np.cos(wd * t)
                                                      + xi / math.sqrt(1 - xi ** 2)
                                                      * np.sin(wd * t))
    np.testing.assert_allclose(result.fields["DEPL"][:, tip], exact, atol=1e-3 * abs(shape[tip]))
    other = result.fields["DEPL"][-1] / result.fields["DEPL"][-1][tip]
    np.testing.assert_allclose(other, shape / shape[tip], atol=1e-6)


def test_restart_from_a_previous_result_continues_the_same_motion():
    ctx, k, m, numbering, dof, *_ = oscillator()
    start = [{"DEPL": field(numbering, {dof: 0.01})}]
    whole = phys(ctx, k, m, ETAT_INIT=start, INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.2}])
    first = phys(ctx, k, m, ETAT_INIT=start, INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.1}])
    first.name = "FIRST"
    second = phys(ctx, k, m, ETAT_INIT=[{"RESULTAT": first}],
                  INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.2}])
    assert second.instants[0] == pytest.approx(0.1)
    np.testing.assert_allclose(second.fields["DEPL"][-1], whole.fields["DEPL"][-1],
                               atol=1e-14)


def test_archiving_pas_arch_inst_and_excluded_fields():
    ctx, k, m, numbering, dof, *_ = oscillator()
    start = [{"DEPL": field(numbering, {dof: 0.01})}]
    every = phys(ctx, k, m, ETAT_INIT=start, INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.0105}],
                 ARCHIVAGE=[{"PAS_ARCH": 4}])
    np.testing.assert_allclose(every.instants, [0.0, 0.004, 0.008, 0.010], atol=1e-12)
    chosen = phys(ctx, k, m, ETAT_INIT=start, INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.01}],
                  ARCHIVAGE=[{"INST": (0.005,), "CHAM_EXCLU": ("DEPL",)}])
    np.testing.assert_allclose(chosen.instants, [0.0, 0.005, 0.01], atol=1e-12)
    depl = chosen.fields["DEPL"][:, dof]
    assert np.isnan(depl[0]) and np.isnan(depl[1]) and not np.isnan(depl[2])
    assert not np.isnan(chosen.fields["VITE"][:, dof]).any()


def test_imposed_motion_of_a_charge_follows_its_function():
    """A DDL_IMPO DX = 0.002 on the support NO2 moved by FONC_MULT: the blocked dof is at
    value × g(t) at every step (NEWMARK honours it at t_{n+1})."""
    from support.structure import context

    ctx = context()
    grid, model, cara, _ = seed_structure(ctx)
    moving = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"TOUT": "OUI", "DZ": 0.0, "DY": 0.0}, {"NOEUD": ("NO2",), "DX": 0.002}])
    rigi = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CARA_ELEM=cara,
               CHARGE=(moving,))
    mass = run("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA", MODELE=model, CARA_ELEM=cara,
               CHARGE=(moving,))
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(rigi,))
    k = run("ASSE_MATRICE", ctx, MATR_ELEM=rigi, NUME_DDL=numbering)
    m = run("ASSE_MATRICE", ctx, MATR_ELEM=mass, NUME_DDL=numbering)
    ramp = run("DEFI_FONCTION", ctx, NOM_PARA="INST", VALE=(0.0, 0.0, 1.0, 1.0))
    result = phys(ctx, k, m, MODELE=model, EXCIT=[{"CHARGE": moving, "FONC_MULT": ramp}],
                  INCREMENT=[{"PAS": 0.01, "INST_FIN": 0.1}])
    support = numbering.index(grid.node_index("NO2"), "DX")
    np.testing.assert_allclose(result.fields["DEPL"][:, support], 0.002 * result.instants,
                               atol=1e-15)


def test_energy_balance_of_an_undamped_free_vibration():
    """The trapezoidal rule conserves energy: ENER_CIN + ENER_TOT = 0 (cumulated from the
    initial state), no external work, no scheme dissipation."""
    ctx, k, m, numbering, dof, *_ = oscillator()
    u0 = 0.01
    result = phys(ctx, k, m, ETAT_INIT=[{"DEPL": field(numbering, {dof: u0})}],
                  INCREMENT=[{"PAS": 0.002, "INST_FIN": 0.1}], ENERGIE=[{}])
    table = result.tables["PARA_CALC"]
    assert len(table.rows) == 50
    kinetic = np.asarray(table.column("ENER_CIN"))
    strain = np.asarray(table.column("ENER_TOT"))
    np.testing.assert_allclose(kinetic + strain, 0.0, atol=1e-12 * K * u0 ** 2)
    # half a period after the start, the strain energy lost is all kinetic
    u = result.fields["DEPL"][1:, dof]
    np.testing.assert_allclose(strain, 0.5 * K * (u ** 2 - u0 ** 2), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(table.column("DISS_SCH"), 0.0, atol=1e-12)


def test_refusals():
    ctx, k, m, numbering, dof, *_ = oscillator()
    start = [{"DEPL": field(numbering, {dof: 0.01})}]
    code, message, _ = error_of(lambda: phys(
        ctx, k, m, SCHEMA_TEMPS=[{"SCHEMA": "DIFF_CENTRE"}], ETAT_INIT=start,
        INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.01}]))
    assert code == "E-DYNA-MASS-DIAG"
    ctx, k, md, numbering, dof, *_ = oscillator("MASS_MECA_DIAG")
    code, message, hint = error_of(lambda: phys(
        ctx, k, md, SCHEMA_TEMPS=[{"SCHEMA": "DIFF_CENTRE"}],
        INCREMENT=[{"PAS": 0.02, "INST_FIN": 1.0}]))
    assert code == "E-DYNA-DIFF-CENTRE-STEP" and "stability" in message and "PAS" in hint
    code, _, _ = error_of(lambda: phys(
        ctx, k, md, SCHEMA_TEMPS=[{"SCHEMA": "NEWMARK", "BETA": 0.0}],
        INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.01}]))
    assert code == "E-DYNA-BETA"
    code, message, _ = error_of(lambda: phys(
        ctx, k, md, INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.01}],
        ARCHIVAGE=[{"INST": (0.0055,)}]))
    assert code == "E-DYNA-ARCH-INST" and "0.0055" in message
    code, _, _ = error_of(lambda: phys(
        ctx, k, md, SCHEMA_TEMPS=[{"SCHEMA": "ADAPT_ORDRE2"}],
        INCREMENT=[{"LIST_INST": run("DEFI_LIST_REEL", ctx, VALE=(0.0, 0.1))}]))
    assert code == "E-SCHEME-PAS"


def test_reuse_continues_the_same_result_after_the_restart_order():
    """R = DYNA_VIBRA(reuse=R, ETAT_INIT=_F(RESULTAT=R, NUME_ORDRE=5)): the orders up to 5
    are kept, the new ones follow as 6, 7, …"""
    ctx, k, m, numbering, dof, *_ = oscillator()
    first = phys(ctx, k, m, ETAT_INIT=[{"DEPL": field(numbering, {dof: 0.01})}],
                 INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.01}])
    first.name = "R"
    ctx.call = type(ctx.call)("DYNA_VIBRA", None, "R")
    again = phys(ctx, k, m, ETAT_INIT=[{"RESULTAT": first, "NUME_ORDRE": 5}],
                 INCREMENT=[{"PAS": 0.001, "INST_FIN": 0.008}])
    assert again.order_numbers.tolist() == list(range(9))
    np.testing.assert_allclose(again.instants, 0.001 * np.arange(9), atol=1e-12)
    np.testing.assert_allclose(again.fields["DEPL"][:, dof], first.fields["DEPL"][:9, dof],
                               atol=1e-15)


def test_modal_damping_is_twice_xi_omega_m_lagged_one_step():
    """AMOR_MODAL on the one-dof oscillator: f = 2ξ/(m_g ω³) (Kφ)(Kφ)ᵀ v = 2 ξ ω m v,
    applied with the previous step's velocity; the free decay follows e^{−ξωt}."""
    ctx, k, m, numbering, dof, *_ = oscillator()
    basis = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=k, MATR_MASS=m,
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 1}])
    xi, u0, dt = 0.05, 0.01, 2e-4
    result = phys(ctx, k, m, AMOR_MODAL=[{"MODE_MECA": basis, "AMOR_REDUIT": (xi,)}],
                  ETAT_INIT=[{"DEPL": field(numbering, {dof: u0})}],
                  INCREMENT=[{"PAS": dt, "INST_FIN": 0.4}])
    t = result.instants
    wd = OMEGA * math.sqrt(1 - xi ** 2)
    exact = u0 * np.exp(-xi * OMEGA * t) * (np.cos(wd * t) + xi / math.sqrt(1 - xi ** 2)
                                             * np.sin(wd * t))
    np.testing.assert_allclose(result.fields["DEPL"][:, dof], exact, atol=2e-3 * u0)
    undamped = u0 * np.cos(OMEGA * t)
    assert np.max(np.abs(result.fields["DEPL"][:, dof] - undamped)) > 0.2 * u0
