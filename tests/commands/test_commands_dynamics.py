"""DYNA_TRAN_MODAL / DYNA_VIBRA through whole decks: loads, damping, checks and failures.

Each case is a one-dof oscillator (m = 25 kg, k = 24674 N/m, the seed's mode) or the seed
itself, compared with closed forms or checked for the diagnostic a user must see.
"""

from __future__ import annotations

import math
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import pytest

from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"
M, K = 25.0, 24674.0
OMEGA = math.sqrt(K / M)

ONE_DOF = """
DEBUT()
MESH = LIRE_MAILLAGE()
MESH = DEFI_GROUP(reuse=MESH, MAILLAGE=MESH, CREA_GROUP_MA=_F(NOM='ALL', TOUT='OUI'))
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(GROUP_MA='ALL', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='ALL', CARA='K_T_D_N', VALE=(24674., 1., 1.)),
                               _F(GROUP_MA='ALL', CARA='M_T_D_N', VALE=25.)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL,
                       DDL_IMPO=(_F(TOUT='OUI', DY=0., DZ=0.), _F(NOEUD='NO2', DX=0.)))
PUSH = AFFE_CHAR_MECA(MODELE=MODEL, FORCE_NODALE=_F(NOEUD='NO1', FX=1.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')),
           VECT_ASSE=_F(VECTEUR=CO('F'), OPTION='CHAR_MECA', CHARGE=PUSH))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M, CALC_FREQ=_F(OPTION='PLUS_PETITE',
                                                                 NMAX_FREQ=1))
V_INIT = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH, NUME_DDL=NUM,
                    PROL_ZERO='OUI', AFFE=_F(NOEUD='NO1', NOM_CMP='DX', VALE=-0.01))
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K)),
          VECT_ASSE_GENE=(_F(VECTEUR=CO('FGEN'), VECT_ASSE=F),
                          _F(VECTEUR=CO('VGEN'), VECT_ASSE=V_INIT, TYPE_VECT='VITE')))
WALL = DEFI_OBSTACLE(TYPE='BI_PLAN_Z')
TRAN = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'), MATR_MASS=MGEN, MATR_RIGI=KGEN,
                       INCREMENT=_F(INST_INIT=0., INST_FIN=@T_END@, PAS=@PAS@@VERI@),
                       ARCHIVAGE=_F(PAS_ARCH=@ARCH@),
                       @MORE@)
PHYS = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM=('DEPL', 'VITE'), TOUT_INST='OUI')
FIN()
"""

FILM = ("CHOC=_F(NOEUD_1='NO1', NOEUD_2='NO2', OBSTACLE=WALL, NORM_OBST=(0., 0., 1.), "
        "DIST_1=0.4975, DIST_2=0.4975, RIGI_NOR=2.E10, LAME_FLUIDE='OUI', ALPHA=-0.08325, "
        "BETA=0.07493, CHI=-0.9996E-6, DELTA=-0.1665)")


def run_one_dof(tmp_path: Path, more: str, t_end: float = 0.1, step: float = 1e-5,
                archive: int = 1, veri: str = ""):
    text = (ONE_DOF.replace("@T_END@", repr(t_end)).replace("@PAS@", repr(step))
            .replace("@VERI@", veri).replace("@ARCH@", str(archive)).replace("@MORE@", more))
    deck = tmp_path / "one_dof.comm"
    deck.write_text(text)
    shutil.copy(DECKS / "sdnd111a.mail", tmp_path / "one_dof.mail")
    return run_deck(deck, {20: tmp_path / "one_dof.mail"}, tmp_path / "one_dof.h5")


def displacement(results: Path, name: str = "PHYS") -> tuple[list[float], list[float]]:
    with h5py.File(results, "r") as f:
        group = f[f"concepts/{name}"]
        return list(group["INST"][:]), list(group["DEPL"][:, 0])


def errors_of(result) -> list:
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def test_constant_force_doubles_the_static_deflection(tmp_path: Path) -> None:
    """F = 100 N suddenly applied, no damping: X(t) = F/k (1 − cos ωt), 2F/k at t = π/ω."""
    half = math.pi / OMEGA
    result = run_one_dof(tmp_path, "EXCIT=_F(VECT_ASSE_GENE=FGEN, COEF_MULT=100.)",
                         t_end=half, step=half / 20000)
    assert result.status == "ok", errors_of(result)
    _, x = displacement(result.results_path)
    assert x[-1] == pytest.approx(2 * 100.0 / K, rel=1e-6)


def test_modal_damping_gives_the_decay_envelope(tmp_path: Path) -> None:
    """Free decay with ξ = 5 %: X(t) = v0/ωd · exp(−ξωt) sin(ωd t)."""
    xi, v0 = 0.05, -0.01
    result = run_one_dof(tmp_path, "ETAT_INIT=_F(VITE=VGEN), AMOR_MODAL=_F(AMOR_REDUIT=0.05)",
                         t_end=0.5)
    assert result.status == "ok", errors_of(result)
    times, x = displacement(result.results_path)
    omega_d = OMEGA * math.sqrt(1 - xi**2)
    for index in (2500, 13000, 50000):
        t = times[index]
        exact = v0 / omega_d * math.exp(-xi * OMEGA * t) * math.sin(omega_d * t)
        assert x[index] == pytest.approx(exact, abs=2e-4 * abs(v0) / OMEGA)


def test_damping_list_shorter_than_the_modes_is_extended(tmp_path: Path) -> None:
    result = run_one_dof(tmp_path, "AMOR_MODAL=_F(AMOR_REDUIT=(0.01, 0.02, 0.03))")
    assert result.status == "ok"
    assert any(d.code == "W-DYNA-AMOR" for d in result.messages)


def test_time_step_above_the_limit_is_an_error_naming_both_steps(tmp_path: Path) -> None:
    result = run_one_dof(tmp_path, FILM, step=2e-5)
    assert result.status == "error"
    (error,) = errors_of(result)
    assert error.code == "E-DYNA-PAS" and "2e-05" in error.message and "1.11" in error.message
    assert error.span is not None and error.span.line > 20


def test_time_step_check_can_be_turned_into_a_warning(tmp_path: Path) -> None:
    result = run_one_dof(tmp_path, FILM, step=1.2e-5, veri=", VERI_PAS='NON'")
    assert result.status == "ok", errors_of(result)
    assert any(d.code == "W-DYNA-PAS" for d in result.messages)


def test_fixed_point_failure_names_instant_and_keeps_the_steps(tmp_path: Path) -> None:
    more = FILM + ", EXCIT=_F(VECT_ASSE_GENE=FGEN, COEF_MULT=-100.), " \
                  "PARA_LAME_FLUI=_F(NMAX_ITER=2, RESI_RELA=1.E-30)"
    result = run_one_dof(tmp_path, more)
    (error,) = errors_of(result)
    assert "did not converge" in error.message and "t = " in error.message
    assert "2 iterations" in error.message
    with h5py.File(result.results_path, "r") as f:
        assert f.attrs["status"] == "error"
        transient = f["concepts/TRAN"]
        assert not transient.attrs["complete"]
        assert transient.attrs["rows"] >= 1 and len(transient["INST"]) >= 1


def test_excitation_outside_its_function_with_exclu(tmp_path: Path) -> None:
    more = ("EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=G)")
    result = run_one_dof(tmp_path, more, t_end=0.1)
    assert result.status == "error"  # G is not defined: caught before running
    text = (ONE_DOF.replace("WALL = DEFI_OBSTACLE",
                            "G = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 0.05, 1.))\n"
                            "WALL = DEFI_OBSTACLE"))
    deck = tmp_path / "exclu.comm"
    deck.write_text(text.replace("@T_END@", "0.1").replace("@PAS@", "1e-05")
                    .replace("@VERI@", "").replace("@ARCH@", "1").replace("@MORE@", more))
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "exclu.h5")
    (error,) = errors_of(result)
    assert "outside its definition range" in error.message
    with h5py.File(tmp_path / "exclu.h5", "r") as f:
        assert f["concepts/TRAN/INST"][-1] == pytest.approx(0.05, abs=2e-5)


def test_newmark_with_choc_is_refused_before_running(tmp_path: Path) -> None:
    text = (DECKS / "sdnd111a.comm").read_text().replace("SCHEMA='EULER'", "SCHEMA='NEWMARK'")
    deck = tmp_path / "newmark.comm"
    deck.write_text(text)
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "newmark.h5")
    codes = {d.code for d in errors_of(result)}
    assert codes == {"E-SCHEME-CHOC"}
    assert not (tmp_path / "newmark.h5").exists()


def test_itmi_is_refused_before_running(tmp_path: Path) -> None:
    text = (DECKS / "sdnd111a.comm").read_text().replace("SCHEMA='EULER'", "SCHEMA='ITMI'")
    deck = tmp_path / "itmi.comm"
    deck.write_text(text)
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "itmi.h5")
    codes = {d.code for d in errors_of(result)}
    assert codes == {"E-NOT-SUPPORTED", "E-SCHEME-ITMI"}
    assert not (tmp_path / "itmi.h5").exists()


@pytest.mark.parametrize("signum, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                            (signal.SIGHUP, 129)])
def test_sigint_leaves_a_valid_file_marked_interrupted(tmp_path: Path, signum: int,
                                                       status: int) -> None:
    """A long linear transient (it cannot fail by itself) stopped by Ctrl-C — or SIGTERM,
    SIGHUP, treated alike: exit 128 + signal, the file valid and marked interrupted
    (with the signal's name), every archived step so far kept."""
    text = (DECKS / "free_vibration_film.comm").read_text()
    indent = "\n" + " " * 23
    text = text.replace(f"INST_FIN=0.2, PAS=1.E-5),{indent}ARCHIVAGE=_F(PAS_ARCH=10)",
                        f"INST_FIN=5000., PAS=1.E-5),{indent}ARCHIVAGE=_F(PAS_ARCH=1000)", 1)
    assert "INST_FIN=5000." in text
    deck = tmp_path / "long.comm"
    deck.write_text(text)
    shutil.copy(DECKS / "free_vibration_film.mail", tmp_path / "long.mail")
    process = subprocess.Popen([sys.executable, "-m", "ressort", "run", str(deck), "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    results = tmp_path / "long.h5"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # wait until the transient has archived something
        time.sleep(0.2)
        try:
            with h5py.File(results, "r", locking=False) as f:
                if "FREE" in f["concepts"] and f["concepts/FREE"].attrs.get("rows", 0) > 0:
                    break
        except (OSError, KeyError):
            continue
    process.send_signal(signum)
    _, err = process.communicate(timeout=60)
    assert process.returncode == status, err.decode()
    with h5py.File(results, "r") as f:
        assert f.attrs["status"] == "interrupted"
        if signum != signal.SIGINT:
            assert signal.Signals(signum).name in f.attrs["error"]
        transient = f["concepts/FREE"]
        rows = int(transient.attrs["rows"])
        assert 0 < rows < 500_001 and len(transient["INST"]) >= rows
        assert not transient.attrs["complete"]
        times = transient["INST"][:rows]
        assert all(b > a for a, b in zip(times, times[1:], strict=False))


def test_archiving_at_listed_instants(tmp_path: Path) -> None:
    """ARCHIVAGE=_F(INST=...): those steps, plus the initial and the last one."""
    result = run_one_dof(tmp_path, "ETAT_INIT=_F(VITE=VGEN), ARCHIVAGE=_F(INST=(0.01, 0.05))",
                         t_end=0.1, archive=1)
    assert result.status == "error"  # PAS_ARCH and INST together: EXCLUS, caught statically
    text = ONE_DOF.replace("ARCHIVAGE=_F(PAS_ARCH=@ARCH@),", "ARCHIVAGE=_F(INST=(0.01, 0.05)),")
    deck = tmp_path / "archive.comm"
    deck.write_text(text.replace("@T_END@", "0.1").replace("@PAS@", "1e-05")
                    .replace("@VERI@", "").replace("@MORE@", "ETAT_INIT=_F(VITE=VGEN)"))
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "archive.h5")
    assert result.status == "ok", errors_of(result)
    times, x = displacement(tmp_path / "archive.h5")
    assert times == pytest.approx([0.0, 0.01, 0.05, 0.1], abs=1e-12)
    assert x[1] == pytest.approx(-0.01 / OMEGA * math.sin(OMEGA * 0.01), rel=1e-4)
    bad = text.replace("INST=(0.01, 0.05)", "INST=(0.0100004,)")
    deck.write_text(bad.replace("@T_END@", "0.1").replace("@PAS@", "1e-05")
                    .replace("@VERI@", "").replace("@MORE@", "ETAT_INIT=_F(VITE=VGEN)"))
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "bad.h5")
    (error,) = errors_of(result)
    assert error.code == "E-DYNA-ARCHIVE" and "not a time step" in error.message


@pytest.mark.parametrize("step", ["float('nan')", "float('inf')", "1.E-30"])
def test_time_grids_that_cannot_be_integrated(tmp_path: Path, step: str) -> None:
    text = (ONE_DOF.replace("@T_END@", "0.1").replace("@PAS@", step).replace("@VERI@", "")
            .replace("@ARCH@", "1").replace("@MORE@", "ETAT_INIT=_F(VITE=VGEN)"))
    deck = tmp_path / "grid.comm"
    deck.write_text(text)
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "grid.h5")
    (error,) = errors_of(result)
    assert error.code in ("E-DYNA-TIME", "E-CATALOG-VALUE"), error


def test_zero_obstacle_normal_and_repeated_labels(tmp_path: Path) -> None:
    zero = FILM.replace("NORM_OBST=(0., 0., 1.)", "NORM_OBST=(0., 0., 0.)")
    result = run_one_dof(tmp_path, zero)
    (error,) = errors_of(result)
    assert error.code == "E-DYNA-NORM" and error.path.endswith("NORM_OBST")
    occurrence = FILM.replace("CHOC=_F(", "_F(INTITULE='GAP', ")
    result = run_one_dof(tmp_path, f"CHOC=({occurrence}, {occurrence})")
    assert result.status == "ok", errors_of(result)
    assert any(d.code == "W-DYNA-INTITULE" for d in result.messages)


def test_exclu_function_ending_exactly_at_inst_fin(tmp_path: Path) -> None:
    """t = 7000 × 1e-4 rounds to 0.7000000000000001: still inside a table ending at 0.7."""
    more = "EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=G)"
    text = ONE_DOF.replace("WALL = DEFI_OBSTACLE",
                           "G = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 0.7, 1.))\n"
                           "WALL = DEFI_OBSTACLE")
    deck = tmp_path / "end.comm"
    deck.write_text(text.replace("@T_END@", "0.7").replace("@PAS@", "1e-04")
                    .replace("@VERI@", "").replace("@ARCH@", "100").replace("@MORE@", more))
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "end.h5")
    assert result.status == "ok", errors_of(result)


def test_initial_displacement_and_a_list_of_instants(tmp_path: Path) -> None:
    """ETAT_INIT=_F(DEPL=) releases the mass from x0: X(t) = x0 cos ωt; the step comes from
    INCREMENT=_F(LIST_INST=) (a uniform list) instead of PAS — same motion."""
    text = ONE_DOF.replace(
        "WALL = DEFI_OBSTACLE",
        "D_INIT = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH,\n"
        "                    NUME_DDL=NUM, PROL_ZERO='OUI',\n"
        "                    AFFE=_F(NOEUD='NO1', NOM_CMP='DX', VALE=0.002))\n"
        "PROJ_BASE(BASE=MODES, VECT_ASSE_GENE=_F(VECTEUR=CO('DGEN'), VECT_ASSE=D_INIT,\n"
        "                                        TYPE_VECT='DEPL'))\n"
        "STEPS = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=0.1, PAS=1.E-5))\n"
        "WALL = DEFI_OBSTACLE")
    text = text.replace("INCREMENT=_F(INST_INIT=0., INST_FIN=@T_END@, PAS=@PAS@@VERI@)",
                        "INCREMENT=_F(LIST_INST=STEPS)")
    deck = tmp_path / "release.comm"
    deck.write_text(text.replace("@ARCH@", "1").replace("@MORE@", "ETAT_INIT=_F(DEPL=DGEN)"))
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "release.h5")
    assert result.status == "ok", errors_of(result)
    times, x = displacement(tmp_path / "release.h5")
    assert times[-1] == pytest.approx(0.1)
    first_order = OMEGA * 1e-5 * 0.002  # the EULER scheme's position error, O(ω·PAS·x0)
    for index in (0, 2500, 7000, len(times) - 1):
        exact = 0.002 * math.cos(OMEGA * times[index])
        assert x[index] == pytest.approx(exact, abs=first_order)
