"""A deck runs as its own version ran it: era semantics against independent expectations.

One oscillator (m = 4 kg, k = 400 N/m, ω = 10 rad/s; the mode is normalised to 1, so the
generalized mass, stiffness and force are m, k, 1), written in the 2013 syntax and in
the 2020 one. Expectations are computed here, from the textbook recurrences and closed
forms, not by the engine:

- DIFF_CENTRE (2020) is the former EULER, the symplectic Euler step; under a step load
  F its displacement is exactly q_n = (F/k)(1 − cos nθ − B sin nθ) with
  cos θ = 1 − h²ω²/2, B = −(h²ω²/2)/sin θ (the central-difference recurrence);
- DEVOGE of the 2015 driver is adaptive (TOLERANCE): its step response stays within
  1e-5 of the exact (1/k)(1 − cos ωt), its steps vary, and it lands on the instants;
- NEWMARK (β = 1/4, γ = 1/2) under a ramp F0·t: the 2013 driver takes the load of the
  END of each step, the 2015 driver the load of its START (dialect_modern.md §2.7): two
  different recurrences, each deck must follow its own, and both converge to the exact
  (F0/k)(t − sin ωt/ω), the 2013 one to second order, the 2015 one to first order.
"""

from __future__ import annotations

import math
from pathlib import Path

import h5py
import numpy as np
import pytest

from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"
M, K, F0, H = 4.0, 400.0, 3.0, 1.0e-3
OMEGA = math.sqrt(K / M)

_MODEL = """
MAIL = LIRE_MAILLAGE(UNITE=20, FORMAT='ASTER')
MAIL = DEFI_GROUP(reuse=MAIL, MAILLAGE=MAIL, CREA_GROUP_MA=_F(NOM='ALL', TOUT='OUI'))
MODEL = AFFE_MODELE(MAILLAGE=MAIL, AFFE=_F(GROUP_MA='ALL', PHENOMENE='MECANIQUE',
                                          MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='ALL', CARA='K_T_D_N', VALE=(400., 1., 1.)),
                               _F(GROUP_MA='ALL', CARA='M_T_D_N', VALE=4.)))
CLAMPS = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=(_F(TOUT='OUI', DZ=0.),
                                                _F(NOEUD='NO2', DX=0., DY=0.),
                                                _F(NOEUD='NO1', DY=0.)))
LOAD = AFFE_CHAR_MECA(MODELE=MODEL, FORCE_NODALE=_F(NOEUD='NO1', FX=1.))
K_EL = CALC_MATR_ELEM(OPTION='RIGI_MECA', MODELE=MODEL, CARA_ELEM=CARA, CHARGE=CLAMPS)
M_EL = CALC_MATR_ELEM(OPTION='MASS_MECA', MODELE=MODEL, CARA_ELEM=CARA, CHARGE=CLAMPS)
F_EL = CALC_VECT_ELEM(OPTION='CHAR_MECA', CHARGE=LOAD)
NUM = NUME_DDL(MATR_RIGI=K_EL)
K_AS = ASSE_MATRICE(MATR_ELEM=K_EL, NUME_DDL=NUM)
M_AS = ASSE_MATRICE(MATR_ELEM=M_EL, NUME_DDL=NUM)
F_AS = ASSE_VECTEUR(VECT_ELEM=F_EL, NUME_DDL=NUM)
"""

DECK_2013 = "DEBUT()\n" + _MODEL + """
MODES = MODE_ITER_SIMULT(MATR_RIGI=K_AS, MATR_MASS=M_AS,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M_AS),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K_AS)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('FGEN'), VECT_ASSE=F_AS, TYPE_VECT='FORC'))
F0 = 3.
RAMP = FORMULE(VALE='F0*INST', NOM_PARA='INST')
STEP = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 10., 1.))
DC = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', SCHEMA_TEMPS=_F(SCHEMA='EULER'),
                MATR_MASS=MGEN, MATR_RIGI=KGEN, EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=STEP),
                INCREMENT=_F(INST_FIN=1., PAS=1.E-3), ARCHIVAGE=_F(PAS_ARCH=250))
NM = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', SCHEMA_TEMPS=_F(SCHEMA='NEWMARK'),
                MATR_MASS=MGEN, MATR_RIGI=KGEN, EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=RAMP),
                INCREMENT=_F(INST_FIN=1., PAS=1.E-3))
FIN()
"""

DECK_2020 = "DEBUT()\n" + _MODEL + """
MODES = CALC_MODES(MATR_RIGI=K_AS, MATR_MASS=M_AS, OPTION='PLUS_PETITE',
                   CALC_FREQ=_F(NMAX_FREQ=1))
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M_AS),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K_AS)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('FGEN'), VECT_ASSE=F_AS, TYPE_VECT='FORC'))
F0 = 3.
RAMP = FORMULE(VALE='F0*INST', NOM_PARA='INST', F0=F0)
STEP = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 10., 1.))
DC = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'),
                MATR_MASS=MGEN, MATR_RIGI=KGEN, EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=STEP),
                INCREMENT=_F(INST_FIN=1., PAS=1.E-3),
                ARCHIVAGE=_F(PAS_ARCH=10**6, INST=(0.25, 0.5, 0.75)))
NM = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', SCHEMA_TEMPS=_F(SCHEMA='NEWMARK'),
                MATR_MASS=MGEN, MATR_RIGI=KGEN, EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=RAMP),
                INCREMENT=_F(INST_FIN=1., PAS=1.E-3))
DV = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE',
                SCHEMA_TEMPS=_F(SCHEMA='DEVOGE', TOLERANCE=1.E-8),
                MATR_MASS=MGEN, MATR_RIGI=KGEN, EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=STEP),
                INCREMENT=_F(INST_FIN=1., PAS=1.E-3), ARCHIVAGE=_F(INST=(0.0123, 0.5)))
# a zero VALE_CALC without ORDRE_GRANDEUR: reported SKIP since 2014 (the value is not 0)
TEST_RESU(GENE=_F(RESU_GENE=NM, NOM_CHAM='DEPL', NUME_CMP_GENE=1, NUME_ORDRE=500,
                  VALE_CALC=0.))
# with ORDRE_GRANDEUR: an absolute test at TOLE_MACHINE x ORDRE_GRANDEUR (OK at 1e-6 x 1e4)
TEST_RESU(GENE=_F(RESU_GENE=NM, NOM_CHAM='DEPL', NUME_CMP_GENE=1, NUME_ORDRE=500,
                  VALE_CALC=0., ORDRE_GRANDEUR=1.E4))
FIN()
"""


def _run(text: str, folder: Path) -> dict[str, dict[str, np.ndarray]]:
    deck = folder / "osc.comm"
    deck.write_text(text, encoding="utf-8")
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, folder / "osc.h5")
    assert result.status == "ok", [m.message for m in result.check.diagnostics
                                   + result.messages if m.is_error]
    found: dict[str, dict[str, np.ndarray]] = {"tests": [t.status for t in result.tests]}
    with h5py.File(folder / "osc.h5", "r") as store:
        for name in ("DC", "NM", "DV", "MGEN", "KGEN", "FGEN"):
            if name not in store["concepts"]:
                continue
            group = store["concepts"][name]
            found[name] = {key: group[key][()] for key in group if isinstance(
                group[key], h5py.Dataset)}
    return found


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    old = tmp_path_factory.mktemp("deck2013")
    new = tmp_path_factory.mktemp("deck2020")
    return _run(DECK_2013, old), _run(DECK_2020, new)


def _newmark(load_at_start: bool, steps: int) -> np.ndarray:
    """Average-acceleration Newmark on m q'' + k q = F0 t, from rest: the textbook form."""
    beta, gamma = 0.25, 0.5
    q, v = 0.0, 0.0
    a = (F0 * 0.0 - K * q) / M
    out = [q]
    effective = K + M / (beta * H * H)
    for n in range(steps):
        load = F0 * (n * H if load_at_start else (n + 1) * H)
        q_new = (load + M * (q / (beta * H * H) + v / (beta * H)
                             + (1.0 / (2.0 * beta) - 1.0) * a)) / effective
        a_new = (q_new - q - H * v) / (beta * H * H) - (1.0 / (2.0 * beta) - 1.0) * a
        v = v + H * ((1.0 - gamma) * a + gamma * a_new)
        q, a = q_new, a_new
        out.append(q)
    return np.array(out)


def test_the_projected_oscillator_is_the_one_written(runs):
    for run in runs:
        assert run["MGEN"]["values"].ravel() == pytest.approx([M], rel=1e-12)
        assert run["KGEN"]["values"].ravel() == pytest.approx([K], rel=1e-12)
        assert run["FGEN"]["values"].ravel() == pytest.approx([1.0], rel=1e-12)


def test_diff_centre_is_the_symplectic_euler_step_in_closed_form(runs):
    _, new = runs
    dc = new["DC"]
    # the 2015 archive: the listed instants with PAS_ARCH, plus the initial and last
    assert dc["INST"] == pytest.approx([0.0, 0.25, 0.5, 0.75, 1.0], abs=1e-12)
    assert list(dc["ORDRE"]) == [0, 250, 500, 750, 1000]
    x = (H * OMEGA) ** 2
    theta = math.acos(1.0 - x / 2.0)
    b = -(x / 2.0) / math.sin(theta)
    for order, q in zip(dc["ORDRE"], dc["DEPL"][:, 0], strict=True):
        expected = 1.0 / K * (1.0 - math.cos(order * theta) - b * math.sin(order * theta))
        assert q == pytest.approx(expected, rel=1e-9, abs=1e-15)
        # and close to the exact step response: the scheme lags by about h/2 (hω/2 = 0.5 %)
        exact = 1.0 / K * (1.0 - math.cos(OMEGA * order * H))
        assert q == pytest.approx(exact, abs=1e-2 / K)


def test_diff_centre_gives_the_2013_euler_numbers(runs):
    old, new = runs
    # the same steps; the 2013 deck archives every 250 steps (0, .25, .5, .75, 1)
    assert list(old["DC"]["ORDRE"]) == list(new["DC"]["ORDRE"])
    np.testing.assert_array_equal(old["DC"]["DEPL"], new["DC"]["DEPL"])


def test_each_deck_gets_its_own_newmark(runs):
    old, new = runs
    steps = 1000
    expect_2013, expect_2015 = _newmark(False, steps), _newmark(True, steps)
    got_2013, got_2015 = old["NM"]["DEPL"][:, 0], new["NM"]["DEPL"][:, 0]
    np.testing.assert_allclose(got_2013, expect_2013, rtol=1e-10, atol=1e-16)
    np.testing.assert_allclose(got_2015, expect_2015, rtol=1e-10, atol=1e-16)
    assert abs(got_2015[-1] - got_2013[-1]) > 1e-3 * abs(got_2013[-1])  # really two eras
    t = np.arange(steps + 1) * H
    exact = F0 / K * (t - np.sin(OMEGA * t) / OMEGA)
    error_2013 = np.max(np.abs(got_2013 - exact))
    error_2015 = np.max(np.abs(got_2015 - exact))
    assert error_2013 < 1e-5 * np.max(np.abs(exact))  # second order in the load
    assert error_2013 < error_2015 < 5e-3 * np.max(np.abs(exact))  # first order: h·F0/(2k)


def test_a_zero_value_is_skipped_in_a_2020_deck_unless_ordre_grandeur(runs):
    _, new = runs
    assert new["tests"] == ["SKIP", "OK"]


def test_devoge_2015_is_adaptive_and_lands_on_the_archive_instants(runs):
    _, new = runs
    dv = new["DV"]
    t, q = dv["INST"], dv["DEPL"][:, 0]
    # every accepted step is archived (INST alone: PAS_ARCH 1), and the steps are cut to
    # land exactly on 0.0123 (off the 1e-3 grid) and 0.5
    assert np.min(np.abs(t - 0.0123)) < 1e-15 and np.min(np.abs(t - 0.5)) < 1e-15
    assert abs(t[-1] - 1.0) < 1e-12 and np.all(np.diff(t) > 0.0)
    steps = np.diff(t)
    assert steps.max() / steps.min() > 2.0  # the step adapts (not a fixed 1e-3 grid)
    # an error-controlled step response: close to the exact (1/k)(1 - cos ωt)
    exact = (1.0 - np.cos(OMEGA * t)) / K
    assert np.max(np.abs(q - exact)) < 1e-5 * (2.0 / K)
