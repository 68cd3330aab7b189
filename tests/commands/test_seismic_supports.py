"""Two supports with different accelerograms (decks/seismic_two_supports) against a
direct solution of the same model's physical equations of motion (scipy's ODE solver).

The deck integrates the motion relative to the supports on the modal basis (MULT_APPUI)
and restores the absolute motion; here the absolute motion is integrated directly,
M ẍ + K_ff x = −K_fs d(t), without modes, static modes or seismic loads. With the wall,
the relative motion y = x − Ψ d is integrated in physical coordinates with the modal
damping written as a physical matrix C = M Φ diag(2 ξ ω) Φᵀ M and the wall force on the
absolute position of P2 — and, to show the test can tell, the wrong reading (the wall
seeing the relative motion) is checked to miss.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.linalg
from scipy.integrate import solve_ivp

from ressort.formats.export import read_export
from ressort.interpreter.pipeline import run_deck

DECK = Path(__file__).resolve().parents[2] / "decks" / "seismic_two_supports.export"

# the deck's data, restated
K1, K2, K3 = 400.0, 300.0, 500.0
MASSES = np.array([1.0, 1.5])
DA, WA = 0.01, 2 * np.pi * 2.0
DB, WB = 0.02, 2 * np.pi * 1.3
JEU, RIGI_NOR, XI = 0.015, 1.0e5, 0.02
STIFFNESS = np.array([[K1 + K2, -K2], [-K2, K2 + K3]])
COUPLING = np.array([[K1, 0.0], [0.0, K3]])  # −K_fs: force on P1, P2 per unit d_A, d_B
PSI = np.linalg.solve(STIFFNESS, COUPLING)  # static modes on the free dofs (columns A, B)


def support(t):
    """(d, v, a) of the supports A and B at t."""
    d = np.array([DA * np.sin(WA * t), DB * np.sin(WB * t)])
    v = np.array([DA * WA * np.cos(WA * t), DB * WB * np.cos(WB * t)])
    a = np.array([-DA * WA**2 * np.sin(WA * t), -DB * WB**2 * np.sin(WB * t)])
    return d, v, a


def absolute_undamped(times: np.ndarray) -> np.ndarray:
    """x_f(t) of P1, P2 from M ẍ + K x = −K_fs d, starting where the supports start."""

    def rhs(t, y):
        d, _, _ = support(t)
        return np.concatenate([y[2:], (-STIFFNESS @ y[:2] + COUPLING @ d) / MASSES])

    _, v0, _ = support(0.0)
    solution = solve_ivp(rhs, (0.0, times[-1]), np.concatenate([np.zeros(2), PSI @ v0]),
                         method="DOP853", rtol=1e-11, atol=1e-14, dense_output=True)
    return solution.sol(times)[:2].T


def wall_relative(times: np.ndarray, wall_sees_absolute: bool = True) -> np.ndarray:
    """y(t) of P1, P2 with 2 % modal damping and the two-sided wall at P2."""
    omega2, phi = scipy.linalg.eigh(STIFFNESS, np.diag(MASSES))  # mass-normalised
    m = np.diag(MASSES)
    damping = m @ phi @ np.diag(2 * XI * np.sqrt(omega2)) @ phi.T @ m

    def rhs(t, y):
        d, _, a = support(t)
        u, w = y[:2], y[2:]
        position = u[1] + (PSI @ d)[1] if wall_sees_absolute else u[1]
        force = np.zeros(2)
        if abs(position) > JEU:
            force[1] = -RIGI_NOR * (abs(position) - JEU) * np.sign(position)
        return np.concatenate([w, (-m @ PSI @ a - damping @ w - STIFFNESS @ u + force)
                               / MASSES])

    solution = solve_ivp(rhs, (0.0, times[-1]), np.zeros(4), method="DOP853", rtol=1e-10,
                         atol=1e-13, max_step=2e-4, dense_output=True)
    return solution.sol(times)[:2].T


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> dict[str, np.ndarray]:
    case = read_export(DECK)
    out = tmp_path_factory.mktemp("seismic") / "seismic_two_supports.h5"
    run = run_deck(case.comm_files, case.units, out)
    assert run.status == "ok" and run.tests and all(t.ok for t in run.tests)
    with h5py.File(run.results_path, "r") as f:
        concepts = f["concepts"]
        names = [n.decode() for n in concepts["MESH/node_names"][:]]
        nodes = concepts["NUM/dof_node"][:]
        components = [c.decode() for c in concepts["NUM/dof_component"][:]]
        dx = {names[n]: i for i, (n, c) in enumerate(zip(nodes, components, strict=True))
              if c == "DX"}
        columns = [dx["P1"], dx["P2"], dx["A"], dx["B"]]
        data = {"t": concepts["ABS/INST"][:]}
        for name in ("ABS", "REL", "WABS", "WREL"):
            data[name] = concepts[f"{name}/DEPL"][:][:, columns]
        data["ABS_VITE"] = concepts["ABS/VITE"][:][:, columns]
        data["P2_ABS"] = concepts["P2_ABS/ordinates"][:]
        data["P2_ABS_t"] = concepts["P2_ABS/abscissae"][:]
        data["FORCE"] = concepts["FORCE/ordinates"][:]
    return data


def test_absolute_motion_matches_the_direct_solution(results) -> None:
    t = results["t"]
    expected = absolute_undamped(t)
    scale = np.abs(expected).max()
    assert np.abs(results["ABS"][:, :2] - expected).max() < 1e-5 * scale
    # the supports move exactly as their functions say
    d = np.array([support(tau)[0] for tau in t])
    assert np.allclose(results["ABS"][:, 2:], d, rtol=0, atol=1e-9 * DB)


def test_relative_motion_is_the_absolute_minus_the_drive(results) -> None:
    t = results["t"]
    d = np.array([support(tau)[0] for tau in t])
    expected = absolute_undamped(t) - d @ PSI.T
    assert np.abs(results["REL"][:, :2] - expected).max() < 1e-5 * np.abs(expected).max()
    assert np.all(results["REL"][:, 2:] == 0.0)  # the supports do not move relatively


def test_absolute_velocity_adds_the_support_velocity(results) -> None:
    t = results["t"]
    v = np.array([support(tau)[1] for tau in t])
    # finite differences of the direct solution are not needed: the supports' own rows
    assert np.allclose(results["ABS_VITE"][:, 2:], v, rtol=0, atol=1e-7 * DB * WB)


def test_wall_fixed_in_the_absolute_frame(results) -> None:
    t = results["t"]
    expected = wall_relative(t)
    scale = np.abs(expected).max()
    assert np.abs(results["WREL"][:, :2] - expected).max() < 3e-4 * scale
    d = np.array([support(tau)[0] for tau in t])
    absolute = expected + d @ PSI.T
    assert np.abs(results["WABS"][:, :2] - absolute).max() < 3e-4 * np.abs(absolute).max()
    assert np.abs(results["P2_ABS"] - results["WABS"][:, 1]).max() < 1e-12
    assert np.abs(absolute[:, 1]).max() > JEU and results["FORCE"].max() > 0.0  # it hits
    wrong = wall_relative(t, wall_sees_absolute=False)
    assert np.abs(results["WREL"][:, :2] - wrong).max() > 0.1 * scale


def _physical_deck(tmp_path: Path, extra: str) -> tuple:
    """The deck's model, static modes and seismic loads, then a direct (PHYS) transient
    driven by the same two supports."""
    case = read_export(DECK)
    text = Path(case.comm_files[0]).read_text()
    head = text[:text.index("TRAN = DYNA_VIBRA")]
    comm = tmp_path / "phys.comm"
    comm.write_text(head + """
PHYS = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='PHYS', SCHEMA_TEMPS=_F(SCHEMA='NEWMARK'),
                  MATR_MASS=M, MATR_RIGI=K, EXTRA
                  EXCIT=(_F(VECT_ASSE=LOAD_A, ACCE=ACC_A, VITE=VIT_A, DEPL=DEP_A,
                            MULT_APPUI='OUI', DIRECTION=(1., 0., 0.), NOEUD='A'),
                         _F(VECT_ASSE=LOAD_B, ACCE=ACC_B, VITE=VIT_B, DEPL=DEP_B,
                            MULT_APPUI='OUI', DIRECTION=(1., 0., 0.), NOEUD='B')),
                  INCREMENT=_F(INST_FIN=1., PAS=1.E-4), ARCHIVAGE=_F(PAS_ARCH=100))
FIN()
""".replace("EXTRA", extra))
    return run_deck(comm, case.units, tmp_path / "phys.h5")


def test_physical_transient_with_mult_appui_integrates_the_relative_motion(tmp_path) -> None:
    """§1.10: the direct transient's unknowns are the motion relative to the supports,
    under the loads −M Ψ a(t): the direct solution minus Ψ d(t)."""
    run = _physical_deck(tmp_path, "MODE_STAT=STATIC,")
    assert run.status in ("ok", "no-test"), [d.message for d in run.messages if d.is_error]
    with h5py.File(run.results_path, "r") as f:
        concepts = f["concepts"]
        names = [n.decode() for n in concepts["MESH/node_names"][:]]
        nodes = concepts["NUM/dof_node"][:]
        components = [c.decode() for c in concepts["NUM/dof_component"][:]]
        dx = {names[n]: i for i, (n, c) in enumerate(zip(nodes, components, strict=True))
              if c == "DX"}
        t = concepts["PHYS/INST"][:]
        relative = concepts["PHYS/DEPL"][:][:, [dx["P1"], dx["P2"]]]
    d = np.array([support(tau)[0] for tau in t])
    expected = absolute_undamped(t) - d @ PSI.T
    assert np.abs(relative - expected).max() < 1e-4 * np.abs(expected).max()


def test_physical_transient_with_mult_appui_needs_the_static_modes(tmp_path) -> None:
    run = _physical_deck(tmp_path, "")
    assert [d.code for d in run.messages if d.is_error] == ["E-SEISME-MODE-STAT"]
    damped = _physical_deck(tmp_path, "MODE_STAT=STATIC, AMOR_MODAL=_F(MODE_MECA=MODES, "
                                      "AMOR_REDUIT=0.02),")
    assert [d.code for d in damped.messages if d.is_error] == ["E-NOT-SUPPORTED"]
