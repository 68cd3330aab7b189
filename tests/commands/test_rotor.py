"""Rotors: MECA_GYRO of a disc on a Campbell diagram (forward/backward whirl and the whirl
direction of each mode, also for a disc spinning about global Z), the spin-up transient of
decks/rotor_spin_up against scipy's ODE solver, and VITESSE_VARIABLE's refusals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.integrate
from support.diagnostics import error_of
from support.structure import Output, context, mesh, run

from ressort.formats.export import read_export
from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"
IP, ID, KR = 0.12, 0.065, 4.0e4  # the values of decks/rotor_spin_up.comm


def _disc(ctx, angles=None):
    """K, M, G of one disc whose spin axis is local x; ``angles``: its ANGL_NAUT."""
    grid = mesh([(0.0, 0.0, 0.0)])
    model = run("AFFE_MODELE", ctx, MAILLAGE=grid, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_TR"}])
    extra = {} if angles is None else {"ORIENTATION": [
        {"MAILLE": ("P1",), "CARA": "ANGL_NAUT", "VALE": angles}]}
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("P1",), "CARA": "K_TR_D_N", "REPERE": "LOCAL",
         "VALE": (1e6, 1e6, 1e6, 0.0, KR, KR)},
        {"MAILLE": ("P1",), "CARA": "M_TR_D_N", "REPERE": "LOCAL",
         "VALE": (10.0, IP, ID, ID, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)}], **extra)
    spin = "DRZ" if angles is not None else "DRX"
    blocked = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"TOUT": "OUI", "DX": 0.0, "DY": 0.0, "DZ": 0.0, spin: 0.0}])
    made = run("ASSEMBLAGE", ctx, MODELE=model, CARA_ELEM=cara, CHARGE=(blocked,),
               NUME_DDL=Output("N"), MATR_ASSE=[
                   {"MATRICE": Output("K"), "OPTION": "RIGI_MECA"},
                   {"MATRICE": Output("M"), "OPTION": "MASS_MECA"},
                   {"MATRICE": Output("G"), "OPTION": "MECA_GYRO"}])
    return made["K"], made["M"], made["G"]


def _whirl(ctx, omega, angles=None):
    stiffness, mass, gyro = _disc(ctx, angles)
    spin = run("COMB_MATR_ASSE", ctx, COMB_R=[{"MATR_ASSE": gyro, "COEF_R": omega}])
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, MATR_AMOR=spin,
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 2}])
    return modes, gyro


def _closed_form(omega):
    root = np.sqrt(omega ** 2 * IP ** 2 + 4 * ID * KR)
    return (-omega * IP + root) / (2 * ID), (omega * IP + root) / (2 * ID)  # backward, forward


def test_the_gyroscopic_matrix_of_a_disc_is_antisymmetric_with_its_polar_inertia():
    ctx = context()
    _, _, gyro = _disc(ctx)
    g = gyro.values
    np.testing.assert_array_equal(g, -g.T)
    dofs = gyro.numbering.dofs
    ry, rz = dofs.index((0, "DRY")), dofs.index((0, "DRZ"))
    assert g[ry, rz] == IP and np.count_nonzero(g) == 2


def test_campbell_diagram_splits_forward_and_backward_whirl():
    """The backward frequency falls and the forward one rises with the speed, as the closed
    form says; in the forward mode (λ = iω) DRZ = −i·DRY: the tilt turns with the spin."""
    ctx = context()
    still = _closed_form(0.0)
    for omega in (0.0, 150.0, 600.0):
        modes, _ = _whirl(ctx, omega)
        backward, forward = _closed_form(omega)
        np.testing.assert_allclose(modes.frequencies * 2 * np.pi, [backward, forward],
                                   rtol=1e-12)
        assert backward <= still[0] <= forward
        if omega:
            dofs = modes.numbering.dofs
            ry, rz = dofs.index((0, "DRY")), dofs.index((0, "DRZ"))
            forward_shape = modes.shapes[:, 1]
            backward_shape = modes.shapes[:, 0]
            assert abs(forward_shape[rz] / forward_shape[ry] - (-1j)) < 1e-10
            assert abs(backward_shape[rz] / backward_shape[ry] - 1j) < 1e-10


def test_a_disc_turned_onto_global_z_whirls_the_same():
    """ANGL_NAUT (0, −90°, 0) sends the local spin axis x onto global Z: the gyroscopic pair
    moves to (DRX, DRY), with the same Campbell frequencies."""
    ctx = context()
    modes, gyro = _whirl(ctx, 300.0, angles=(0.0, -90.0, 0.0))
    np.testing.assert_allclose(modes.frequencies * 2 * np.pi, _closed_form(300.0), rtol=1e-10)
    dofs = gyro.numbering.dofs
    rx, ry = dofs.index((0, "DRX")), dofs.index((0, "DRY"))
    assert abs(abs(gyro.values[rx, ry]) - IP) < 1e-15


def test_spin_up_transient_matches_an_ode_solver(tmp_path: Path) -> None:
    """decks/rotor_spin_up: NEWMARK with VITESSE_VARIABLE against solve_ivp of
    Id θ'' + (C + Ω(t) G) θ' + (K + Ω'(t) K_G) θ = M_y sin(ω_e t) e_y on (DRY, DRZ)."""
    case = read_export(DECKS / "rotor_spin_up.export")
    result = run_deck(case.comm_files, case.units, tmp_path / "rotor.h5")
    assert result.status == "ok"
    computed = [t.value for t in result.tests[-6:]]
    w0, alpha, we, moment = 100.0, 400.0, 90.0, 50.0
    k = np.diag([KR, 1.5 * KR])
    c = np.diag([2.0, 3.0])
    g = np.array([[0.0, IP], [-IP, 0.0]])  # G(DRY, DRZ) = +Ip
    k_g = np.array([[0.0, 0.0], [IP, 0.0]])  # K_G(DRZ, DRY) = +Ip (the reference's layout)

    def motion(t, y):
        theta, rate = y[:2], y[2:]
        force = np.array([moment * np.sin(we * t), 0.0])
        accel = (force - (c + (w0 + alpha * t) * g) @ rate - (k + alpha * k_g) @ theta) / ID
        return np.concatenate([rate, accel])

    instants = [0.1, 0.27, 0.49]
    solution = scipy.integrate.solve_ivp(motion, (0.0, 0.5), np.zeros(4), method="DOP853",
                                         t_eval=instants, rtol=1e-11, atol=1e-14)
    expected = np.concatenate([solution.y[0], solution.y[1]])
    scale = np.array([np.abs(solution.y[0]).max()] * 3 + [np.abs(solution.y[1]).max()] * 3)
    # NEWMARK's phase error on the free whirl (ω h ≈ 0.016) and the speed taken at each
    # step's start: well under 1e-3 of each component's amplitude
    assert np.all(np.abs(np.array(computed) - expected) < 1e-3 * scale)
    # without the gyroscopic coupling DRZ would stay 0: the test would see it
    assert np.abs(solution.y[1]).max() > 1e-5


def _spin_up_args(ctx, **changes):
    """The keywords of a spin-up GENE transient on the deck's disc, with ``changes``."""
    stiffness, mass, gyro = _disc(ctx)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "PLUS_PETITE"}])
    made = run("PROJ_BASE", ctx, BASE=modes, STOCKAGE="PLEIN", MATR_ASSE_GENE=[
        {"MATRICE": Output("MG"), "MATR_ASSE": mass},
        {"MATRICE": Output("KG"), "MATR_ASSE": stiffness},
        {"MATRICE": Output("GG"), "MATR_ASSE": gyro}])
    speed = run("DEFI_FONCTION", ctx, NOM_PARA="INST", VALE=(0.0, 100.0, 1.0, 200.0))
    args = {"TYPE_CALCUL": "TRAN", "BASE_CALCUL": "GENE",
            "SCHEMA_TEMPS": [{"SCHEMA": "NEWMARK"}], "MATR_MASS": made["MG"],
            "MATR_RIGI": made["KG"], "MATR_AMOR": made["GG"], "VITESSE_VARIABLE": "OUI",
            "MATR_GYRO": made["GG"], "VITE_ROTA": speed, "ACCE_ROTA": speed,
            "INCREMENT": [{"INST_FIN": 0.01, "PAS": 1e-3}], "ARCHIVAGE": [{}],
            "PARA_LAME_FLUI": [{"LAMBDA": 10.0, "NMAX_ITER": 20, "RESI_RELA": 1e-3}]}
    args.update(changes)
    return {k: v for k, v in args.items() if v is not None}


def test_vitesse_variable_refusals_and_warnings():
    import ressort.commands.dynamics  # noqa: F401  (registers DYNA_VIBRA)
    import ressort.commands.functions  # noqa: F401

    ctx = context()
    code, _, hint = error_of(lambda: run("DYNA_VIBRA", ctx, **_spin_up_args(ctx,
                                                                           ACCE_ROTA=None)))
    assert code == "E-ROTOR-ACCE" and "ACCE_ROTA" in hint
    code, message, _ = error_of(lambda: run("DYNA_VIBRA", ctx, **_spin_up_args(
        ctx, SCHEMA_TEMPS=[{"SCHEMA": "EULER"}], INCREMENT=[{"INST_FIN": 1e-4, "PAS": 1e-6}])))
    assert code == "E-ROTOR-SCHEME" and "NEWMARK" in message
    ctx = context()
    run("DYNA_VIBRA", ctx, **_spin_up_args(ctx, MATR_AMOR=None,
                                           AMOR_MODAL=[{"AMOR_REDUIT": (0.01,)}]))
    assert "W-ROTOR-IGNORED" in [m.code for m in ctx.messages]


def test_check_reports_the_rotor_refusals_before_anything_runs(tmp_path: Path, capsys) -> None:
    """``ressort check``: VITESSE_VARIABLE with EULER, and with NEWMARK but no ACCE_ROTA."""
    from ressort.cli.main import main

    text = (DECKS / "rotor_spin_up.comm").read_text(encoding="utf-8")
    (tmp_path / "mesh.mail").write_text((DECKS / "rotor_spin_up.mail").read_text())
    for name, deck, code in (
            ("euler", text.replace("SCHEMA='NEWMARK'),", "SCHEMA='EULER'),"), "E-ROTOR-SCHEME"),
            ("no_acce", text.replace("ACCE_ROTA=SPINUP,", ""), "E-ROTOR-ACCE")):
        path = tmp_path / f"{name}.comm"
        path.write_text(deck, encoding="utf-8")
        assert main(["check", str(path), "--mesh", str(tmp_path / "mesh.mail")]) != 0
        captured = capsys.readouterr()
        assert f"error[{code}]" in captured.out + captured.err
