"""Old syntax keeps its old meaning through the rewrite alone.

The catalog and the executor know the modern syntax only; what they used to do for the
old names (MACRO_PROJ_BASE's 'DIAG' storage, REST_BASE_PHYS's PRECISION=1e-3 and
NOM_CHAM='ACCE', the old TEST_RESU's single comparison with PRECISION, default 1e-3, and
its PRECISION=(test, instant)) must now come out of the dialect rules. One deck in the
old syntax — a 2 kg mass on an 800 N/m spring, pushed by a constant 10 N force — is run
and every outcome checked against closed forms and the old rules of the verdict.
"""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import h5py
import pytest

from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"
MASS, STIFFNESS, FORCE = 2.0, 800.0, 10.0
OMEGA = math.sqrt(STIFFNESS / MASS)  # 20 rad/s
FREQ = OMEGA / (2.0 * math.pi)  # 3.183098861837907 Hz


def displacement(t: float) -> float:
    """x(t) = F/k (1 − cos ωt): a constant force applied at rest, no damping."""
    return FORCE / STIFFNESS * (1.0 - math.cos(OMEGA * t))


def acceleration(t: float) -> float:
    return FORCE / MASS * math.cos(OMEGA * t)


OLD_DECK = f"""DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='MASS', CARA='K_T_D_N', VALE=(800., 800., 800.)),
                               _F(GROUP_MA='MASS', CARA='M_T_D_N', VALE=2.)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(NOEUD='N1', DY=0., DZ=0.))
PUSH = AFFE_CHAR_MECA(MODELE=MODEL, FORCE_NODALE=_F(NOEUD='N1', FX=1.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')),
           VECT_ASSE=_F(VECTEUR=CO('F'), OPTION='CHAR_MECA', CHARGE=PUSH))
MODES = MODE_ITER_SIMULT(MATR_A=K, MATR_B=M, CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
MACRO_PROJ_BASE(BASE=MODES,
                MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),
                                _F(MATRICE=CO('KGEN'), MATR_ASSE=K)),
                VECT_ASSE_GENE=_F(VECTEUR=CO('FGEN'), VECT_ASSE=F))
TRAN = DYNA_TRAN_MODAL(MASS_GENE=MGEN, RIGI_GENE=KGEN, AMOR_REDUIT=(0.,),
                       NMAX_ITER=30, RESI_RELA=1.E-2,
                       INCREMENT=_F(INST_INIT=0., INST_FIN=0.1, PAS=1.E-4),
                       ARCHIVAGE=_F(PAS_ARCH=100),
                       EXCIT=_F(VECT_GENE=FGEN, COEF_MULT=10.))
PHYS = REST_BASE_PHYS(RESU_GENE=TRAN, INST=0.05002, NOM_CHAM='ACCE')
EVERY = REST_BASE_PHYS(RESU_GENE=TRAN, TOUT_ORDRE='OUI')
TEST_RESU(RESU=(_F(RESULTAT=MODES, NUME_ORDRE=1, PARA='FREQ', VALE={FREQ * 1.005!r},
                   PRECISION=1.E-2),
                _F(RESULTAT=MODES, NUME_ORDRE=1, PARA='FREQ', VALE={FREQ * 1.005!r},
                   REFERENCE='ANALYTIQUE'),
                _F(RESULTAT=MODES, NUME_ORDRE=1, PARA='FREQ', VALE={FREQ * 1.0005!r},
                   REFERENCE='NON_REGRESSION', VERSION='6.3.14')),
          GENE=_F(RESU_GENE=TRAN, INST=0.0502, NOM_CHAM='DEPL', NUME_CMP_GENE=1,
                  VALE={displacement(0.05)!r}, PRECISION=(1.E-2, 1.E-2)))
FIN()
"""


@pytest.fixture(scope="module")
def old_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("old")
    deck = folder / "old.comm"
    deck.write_text(OLD_DECK, encoding="utf-8")
    shutil.copy(DECKS / "mass_spring_1dof.mail", folder / "old.mail")
    result = run_deck(deck, {20: folder / "old.mail"}, folder / "old.h5")
    errors = [d.message for d in result.check.diagnostics + result.messages if d.is_error]
    assert not errors
    return result


def test_every_old_construct_was_rewritten(old_run):
    fired = {d.message.split("rule '")[1].split("'")[0]
             for d in old_run.check.diagnostics if d.code == "I-DIALECT"}
    assert fired == {"mode-iter-matrices", "macro-proj-base", "dtm-schema", "dtm-matrices",
                     "dtm-amor-modal", "dtm-para-lame-flui", "dtm-excit", "rest-base-phys",
                     "test-resu-vale"}


def test_old_test_resu_keeps_its_single_comparison_and_verdict(old_run):
    loose, twin_calc, twin_refe, labelled, gene = old_run.tests
    gap = 0.005 / 1.005  # |f − 1.005 f| / (1.005 f)
    # VALE + PRECISION=1.E-2: one comparison, OK at 0.5 %
    assert loose.ok and loose.tolerance == 1e-2 and loose.error == pytest.approx(gap)
    # REFERENCE='ANALYTIQUE', no PRECISION: the old 1e-3 → NOOK, in both comparisons
    assert (twin_calc.reference, twin_refe.reference) == ("NON_REGRESSION", "ANALYTIQUE")
    for outcome in (twin_calc, twin_refe):
        assert not outcome.ok and outcome.tolerance == 1e-3
        assert outcome.expected == FREQ * 1.005
        assert outcome.error == pytest.approx(gap)
    # NON_REGRESSION without PRECISION: the old default 1e-3, not the modern 1e-6
    assert labelled.ok and labelled.tolerance == 1e-3 and labelled.legend == "VERSION 6.3.14"
    assert labelled.error == pytest.approx(0.0005 / 1.0005)
    assert old_run.status == "nook"


def test_old_precision_pair_selects_the_instant(old_run):
    *_, gene = old_run.tests
    # archived every 0.01 s: 0.0502 is instant 0.05 (the 6th archived instant, the
    # NUME_ORDRE TEST_RESU GENE counts in) within the relative 1e-2 of the second
    # PRECISION value; the modern default 1e-6 would match nothing
    assert gene.extracted["NUME_ORDRE"] == 6 and gene.extracted["INST"] == 0.0502
    assert gene.ok and gene.tolerance == 1e-2
    assert gene.value == pytest.approx(displacement(0.05), rel=1e-2)


def test_macro_proj_base_keeps_its_diagonal_storage(old_run):
    with h5py.File(old_run.results_path, "r") as store:
        assert store["concepts/MGEN"].attrs["storage"] == "DIAG"
        assert store["concepts/KGEN"].attrs["storage"] == "DIAG"
        assert store["concepts/MGEN/values"][()].ravel() == pytest.approx([MASS])


def test_rest_base_phys_keeps_its_precision_and_field_defaults(old_run):
    with h5py.File(old_run.results_path, "r") as store:
        matched = store["concepts/PHYS"]
        # 0.05002 is 4e-4 away from the archived 0.05: inside the old 1e-3 (EULER stores
        # its accumulated time: 500 steps of 1e-4 added one by one, not 500 × 1e-4)
        archived = 0.0
        for _ in range(500):
            archived += 1.0e-4
        assert list(matched["INST"][()]) == [archived] and archived == pytest.approx(0.05)
        assert matched["ACCE"][0, 0] == pytest.approx(acceleration(0.05), rel=1e-2)
        every = store["concepts/EVERY"]
        assert {"ACCE"} == set(every) - {"INST", "NUME_ORDRE"}  # NOM_CHAM='ACCE' by default
        assert list(every["INST"][()]) == pytest.approx([0.01 * i for i in range(11)])
