"""EXCIT / FONC_MULT given a FORMULE of INST, evaluated exactly by every scheme.

Independent expectations:
- the closed form of the undamped 1-dof oscillator m ẍ + k x = F₀ sin(Ω t) from rest,
  x(t) = F₀ / (k − m Ω²) · (sin Ω t − (Ω/ω) sin ω t), for each scheme within its own
  accuracy at the deck's step;
- a second method: the same load tabulated finely (CALC_FONC_INTERP) agrees with the
  formula to the tabulation's error, while the formula run is closer to the closed form;
- the formula's value in the loop is the deck evaluator's (tests/numerics/
  test_formula_program.py), so a load constant in time given as a formula equals the
  same load given by COEF_MULT, bit for bit.
"""

from __future__ import annotations

import math
from pathlib import Path

import h5py
import numpy as np
import pytest

from ressort.interpreter.pipeline import run_deck

MESH = Path(__file__).resolve().parents[2] / "decks" / "sdnd111a.mail"
M, K = 25.0, 24674.0
OMEGA = math.sqrt(K / M)
LOAD_OMEGA = 20.0  # rad/s, away from the resonance (31.4 rad/s)
F0 = 100.0

DECK = """DEBUT()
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
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('FGEN'), VECT_ASSE=F))
AMPL = 100.
W = 20.
SHAPE = FORMULE(VALE='sin(W*INST)', NOM_PARA='INST')
LOAD = FORMULE(VALE='AMPL*SHAPE(INST)', NOM_PARA='INST')
W = 999.  # a later change: the formulas keep the values of their own time
FINE = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=0.6, PAS=@TABLE_STEP@))
TABLE = CALC_FONC_INTERP(FONCTION=LOAD, LIST_PARA=FINE, PROL_DROITE='CONSTANT')
TRAN = @COMMAND@(@SCHEMA@MATR_MASS=MGEN, MATR_RIGI=KGEN,
                       INCREMENT=_F(INST_INIT=0., INST_FIN=0.5, PAS=@PAS@),
                       EXCIT=_F(VECT_ASSE_GENE=FGEN, @LOAD@))
PHYS = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM='DEPL', TOUT_INST='OUI')
FIN()
"""


def closed_form(t: np.ndarray) -> np.ndarray:
    return F0 / (K - M * LOAD_OMEGA**2) * (np.sin(LOAD_OMEGA * t)
                                            - LOAD_OMEGA / OMEGA * np.sin(OMEGA * t))


def run(tmp_path: Path, name: str, scheme: str, load: str, step: float = 1e-4,
        table_step: float = 1e-3, command: str = "DYNA_VIBRA", deck: str = DECK):
    folder = tmp_path / name
    folder.mkdir()
    schema = f"SCHEMA_TEMPS=_F(SCHEMA='{scheme}'), "
    if command == "DYNA_VIBRA":
        schema = "TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', " + schema
    text = (deck.replace("@SCHEMA@", schema).replace("@LOAD@", load)
            .replace("@PAS@", repr(step)).replace("@TABLE_STEP@", repr(table_step))
            .replace("@COMMAND@", command))
    (folder / "load.comm").write_text(text)
    (folder / "load.mail").write_text(MESH.read_text())
    result = run_deck(folder / "load.comm", {20: folder / "load.mail"}, folder / "load.h5")
    errors = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert result.status == "ok", errors
    with h5py.File(folder / "load.h5", "r") as f:
        group = f["concepts/PHYS"]
        return np.asarray(group["INST"][:]), np.asarray(group["DEPL"][:, 0])


# scheme → (time step, relative accuracy expected against the closed form's amplitude)
SCHEMES = {
    "EULER": (1e-5, 2e-3),
    "NEWMARK": (1e-4, 1e-4),
    "DEVOGE": (1e-4, 1e-4),
    "ADAPT_ORDRE2": (1e-4, 1e-2),  # its steps grow with the apparent frequency
    "RUNGE_KUTTA_54": (1e-3, 1e-2),  # adaptive, to its default TOLERANCE = 1e-3
    "RUNGE_KUTTA_32": (1e-3, 1e-2),
}


@pytest.mark.parametrize("scheme", list(SCHEMES))
def test_a_formula_load_gives_the_closed_form_response(tmp_path: Path, scheme: str) -> None:
    step, accuracy = SCHEMES[scheme]
    t, x = run(tmp_path, "formula", scheme, "FONC_MULT=LOAD", step=step)
    expected = closed_form(t)
    amplitude = np.abs(expected).max()
    assert amplitude > 3e-3  # the load does move the mass
    error = np.abs(x - expected).max() / amplitude
    assert error < accuracy, (scheme, error)


@pytest.mark.parametrize("scheme", ["NEWMARK", "DEVOGE"])
def test_the_formula_is_closer_than_its_tabulation(tmp_path: Path, scheme: str) -> None:
    """Second method: the formula tabulated every 5 ms (CALC_FONC_INTERP, linear in
    between) gives the same response to the tabulation's error (about Ω² h²/8 of the
    load), and the exact formula is the closer of the two to the closed form."""
    step = SCHEMES[scheme][0]
    t, x = run(tmp_path, "formula", scheme, "FONC_MULT=LOAD", step=step)
    t2, tabulated = run(tmp_path, "table", scheme, "FONC_MULT=TABLE", step=step,
                        table_step=5e-3)
    np.testing.assert_array_equal(t, t2)
    expected = closed_form(t)
    amplitude = np.abs(expected).max()
    gap = np.abs(x - tabulated).max() / amplitude
    assert 1e-6 < gap < (LOAD_OMEGA * 5e-3) ** 2  # they differ, by the table's error
    assert np.abs(x - expected).max() < np.abs(tabulated - expected).max()


def test_the_old_command_takes_a_formula_too(tmp_path: Path) -> None:
    t, x = run(tmp_path, "old", "NEWMARK", "FONC_MULT=LOAD", command="DYNA_TRAN_MODAL")
    t2, x2 = run(tmp_path, "new", "NEWMARK", "FONC_MULT=LOAD")
    np.testing.assert_array_equal(x, x2)


@pytest.mark.parametrize("scheme", ["EULER", "DEVOGE", "RUNGE_KUTTA_32"])
def test_a_constant_formula_is_the_coefficient_bit_for_bit(tmp_path: Path,
                                                           scheme: str) -> None:
    """'AMPL + 0.*INST' is 100 at every instant: the run equals COEF_MULT=100."""
    flat = DECK.replace("W = 999.", "W = 999.\nFLAT = FORMULE(VALE='AMPL + 0.*INST', "
                        "NOM_PARA='INST')")
    _, x = run(tmp_path, "flat", scheme, "FONC_MULT=FLAT", deck=flat)
    _, y = run(tmp_path, "coef", scheme, "COEF_MULT=100.", deck=flat)
    np.testing.assert_array_equal(x, y)
    assert np.abs(x).max() > 1e-3


def test_a_formula_the_loop_cannot_run_is_refused_at_run_time(tmp_path: Path) -> None:
    """A formula whose text ``check`` cannot read (built by the deck) is refused by the
    run, with the code ``check`` gives when it can read it."""
    built = DECK.replace("W = 999.", "W = 999.\nMOD = FORMULE(VALE='INST ' + '% 0.1', "
                         "NOM_PARA='INST')")
    with pytest.raises(AssertionError, match="E-DYNA-FORMULA"):
        run(tmp_path, "mod", "NEWMARK", "FONC_MULT=MOD", deck=built)
