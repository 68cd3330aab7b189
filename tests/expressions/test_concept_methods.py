"""The methods modern decks call on concepts (dialect_modern.md §3.2), run in decks.

Expected values are written by hand from the deck's own data (a function's points, a
list's values, the archive's instants), or cross-checked against a second route to the
same quantity (RECU_FONCTION of the choc force).
"""

from __future__ import annotations

import shutil
from pathlib import Path

from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"


def run_text(tmp_path: Path, text: str, mesh: bool = False):
    deck = tmp_path / "deck.comm"
    deck.write_text(text)
    units = {20: DECKS / "sdnd111a.mail"} if mesh else {}
    return run_deck(deck, units, tmp_path / "out" / "deck.h5")


def errors(result) -> list:
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def test_function_and_list_methods(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
F = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 1., 3., 2., 5.))
x, y = F.Valeurs()
assert list(x) == [0., 1., 2.] and list(y) == [1., 3., 5.]
assert list(F.Absc()) == [0., 1., 2.] and F.Ordo()[2] == 5.
assert F.getValues() == [0., 1., 2., 1., 3., 5.]
L = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=1., PAS=0.25))
assert L.getValues() == [0., 0.25, 0.5, 0.75, 1.] and L.Valeurs() == L.getValues()
FIN()
""")
    assert result.status == "ok", [d.message for d in errors(result)]


def test_a_concept_has_only_its_listed_methods(tmp_path: Path) -> None:
    result = run_text(tmp_path, """DEBUT()
L = DEFI_LIST_REEL(VALE=(0., 1.))
v = L.Absc()
FIN()
""")
    assert result.status == "error"
    [error] = errors(result)
    assert error.code == "E-NOT-SUPPORTED" and error.span.line == 3


_TRANSIENT = """DEBUT()
import numpy as np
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
LOAD = AFFE_CHAR_MECA(MODELE=MODEL, FORCE_NODALE=_F(NOEUD='NO1', FX=-10.))
K_EL = CALC_MATR_ELEM(OPTION='RIGI_MECA', MODELE=MODEL, CARA_ELEM=CARA, CHARGE=CLAMPS)
M_EL = CALC_MATR_ELEM(OPTION='MASS_MECA', MODELE=MODEL, CARA_ELEM=CARA, CHARGE=CLAMPS)
F_EL = CALC_VECT_ELEM(OPTION='CHAR_MECA', CHARGE=LOAD)
NUM = NUME_DDL(MATR_RIGI=K_EL)
K_AS = ASSE_MATRICE(MATR_ELEM=K_EL, NUME_DDL=NUM)
M_AS = ASSE_MATRICE(MATR_ELEM=M_EL, NUME_DDL=NUM)
F_AS = ASSE_VECTEUR(VECT_ELEM=F_EL, NUME_DDL=NUM)
MODES = CALC_MODES(MATR_RIGI=K_AS, MATR_MASS=M_AS, CALC_FREQ=_F(NMAX_FREQ=1))
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M_AS),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K_AS)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('FGEN'), VECT_ASSE=F_AS, TYPE_VECT='FORC'))
WALL = DEFI_OBSTACLE(TYPE='BI_PLAN_Z')
ONE = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 10., 1.))
T = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'),
               MATR_MASS=MGEN, MATR_RIGI=KGEN, AMOR_MODAL=_F(AMOR_REDUIT=0.05),
               EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=ONE),
               INCREMENT=_F(INST_FIN=0.5, PAS=1.E-4), ARCHIVAGE=_F(PAS_ARCH=100),
               COMPORTEMENT=_F(RELATION='DIS_CHOC', NOEUD_1='NO1', NOEUD_2='NO2',
                               OBSTACLE=WALL, NORM_OBST=(0., 0., 1.), DIST_1=0.495,
                               DIST_2=0.495, RIGI_NOR=1.E5))
FN = RECU_FONCTION(RESU_GENE=T, NOEUD_CHOC='NO1', PARA_X='INST', PARA_Y='VINT1')
"""


def test_transient_methods_agree_with_the_stored_choc_quantities(tmp_path: Path) -> None:
    result = run_text(tmp_path, _TRANSIENT + """
inst = T.LIST_ARCH()
assert len(inst) == 51 and inst[0] == 0. and abs(inst[-1] - 0.5) < 1e-12
fn = T.FORCE_NORMALE(1)
vint = T.VARI_INTERNE(1)
assert vint.shape == (51, 13)
assert np.sum(np.abs(vint[:, 0] - fn)) == 0.
assert list(fn) == list(FN.Ordo()) and list(FN.Absc()) == inst
# a load of 10 N pushes the mass through the 1 cm gap: the film is pressed
assert np.max(fn) > 0. and np.min(fn) >= 0.
np.savetxt('vint.csv', vint, delimiter=',')
FIN()
""", mesh=True)
    assert result.status == "ok", [d.message for d in errors(result)]
    written = (tmp_path / "out" / "vint.csv").read_text().splitlines()
    assert len(written) == 51 and len(written[0].split(",")) == 13


def test_transient_methods_refuse_bad_indices_and_savetxt_paths(tmp_path: Path) -> None:
    for line, code in (("x = T.FORCE_NORMALE(2)", "E-EVAL"),
                       ("x = T.VARI_INTERNE(1.5)", "E-EVAL"),
                       ("np.savetxt('../escape.csv', T.FORCE_NORMALE(1))", None)):
        folder = tmp_path / str(abs(hash(line)))
        folder.mkdir()
        result = run_text(folder, _TRANSIENT + line + "\nFIN()\n", mesh=True)
        assert result.status == "error", line
        found = errors(result)
        assert found and found[0].span.line == _TRANSIENT.count("\n") + 1, line
        if code:
            assert found[0].code == code
        assert not (folder / "escape.csv").exists() and not (folder.parent / "escape.csv"
                                                              ).exists()


def test_savetxt_never_writes_over_a_file_the_run_reads(tmp_path: Path) -> None:
    # the results go beside the deck: savetxt aimed at the deck's own name is refused
    deck = tmp_path / "deck.comm"
    text = "DEBUT()\nimport numpy as np\nnp.savetxt('deck.comm', np.zeros(3))\nFIN()\n"
    deck.write_text(text)
    result = run_deck(deck, {}, tmp_path / "deck.h5")
    assert result.status == "error"
    assert "the run reads it" in errors(result)[0].message
    assert deck.read_text() == text


def _modern_device(tmp_path: Path, tail: str):
    """anti_sism_device.comm's EULER run written as a 2016+ deck (COMPORTEMENT, no
    INTITULE: the link is titled 'ANTI_SISM       00000001'), then ``tail``."""
    text = (DECKS / "anti_sism_device.comm").read_text()
    head = text[:text.index("DEVICE = ")]
    run = ("T = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE',\n"
           "               SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'), MATR_MASS=MGEN,\n"
           "               MATR_RIGI=KGEN, ETAT_INIT=_F(DEPL=UGEN),\n"
           "               INCREMENT=_F(INST_FIN=t1, PAS=1.E-5), ARCHIVAGE=_F(PAS_ARCH=100),\n"
           "               COMPORTEMENT=_F(RELATION='ANTI_SISM', NOEUD_1='N1', NOEUD_2='N2',\n"
           "                               RIGI_K1=k1, RIGI_K2=0.1 * k1, SEUIL_FX=1.E3))\n"
           "import numpy as np\n")
    deck = tmp_path / "deck.comm"
    deck.write_text(head + run + tail)
    shutil.copy(DECKS / "anti_sism_device.mail", tmp_path / "deck.mail")
    return run_deck(deck, {20: tmp_path / "deck.mail"}, tmp_path / "out" / "deck.h5")


def test_device_methods_and_the_2016_default_title(tmp_path: Path) -> None:
    # the device force starts at k1 u0 = 1 N (its spring), and RECU_FONCTION by the
    # reference's default title reads the same force as FORCE_AXIALE
    result = _modern_device(tmp_path, """
info = T.INFO_NONL()
assert info == [['ANTI_SISM']]
f = T.FORCE_AXIALE(1)
assert abs(f[0] - k1 * u0) < 1.E-5 * k1 * u0
v = T.VARI_INTERNE(1)
assert v.shape == (len(T.LIST_ARCH()), 8)
assert np.sum(np.abs(v[:, 0] - f)) == 0.
assert abs(v[0, 0] - k1 * u0) < 1.E-5
FD = RECU_FONCTION(RESU_GENE=T, NOEUD_CHOC='N1', INTITULE='ANTI_SISM       00000001',
                   PARA_X='INST', PARA_Y='VINT1')
assert list(FD.Ordo()) == list(f)
FIN()
""")
    assert result.status == "ok", [d.message for d in errors(result)]


def test_a_device_has_no_normal_force(tmp_path: Path) -> None:
    result = _modern_device(tmp_path, "x = T.FORCE_NORMALE(1)\nFIN()\n")
    assert result.status == "error"
    [error] = errors(result)
    assert error.code == "E-EVAL" and "FORCE_NORMALE" in error.message


def test_info_nonl_reads_the_fields_of_the_previous_nonlinearity() -> None:
    # the 2020 quirk: entry i holds its own type and the fields of entry i - 1
    from types import SimpleNamespace

    from ressort.base.concepts import ChocDescription
    from ressort.expressions.concept_methods import info_nonl, info_nonl_text

    links = [ChocDescription("STOP", "A", "B", "BI_PLAN_Z", False),
             ChocDescription("DEV", "C", "D", "", False, law="ANTI_SISM"),
             ChocDescription("FL", "E", "", "PLAN_Y", False, law="FLAMBAGE")]
    result = SimpleNamespace(name="T", chocs=links)
    assert info_nonl(result) == [["DIS_CHOC"], ["ANTI_SISM", "STOP", "A", "B", "", ""],
                                 ["FLAMBAGE", "DEV", "C", "D", "", ""]]
    printed = info_nonl_text(result).splitlines()
    assert len(printed) == 4 and "FLAMBAGE" in printed[3] and "FL" in printed[3]
