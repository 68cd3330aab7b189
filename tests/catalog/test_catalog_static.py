"""ressort.catalog.validate: whole-deck static validation of real deck text, in one pass.

The reference deck below is the seed case (SDND111: a mass on a spring hitting a wall
through a fluid film) written for these tests in the 2012 style; it validates with no
diagnostic. Each broken deck changes one thing in it and must produce exactly the right
diagnostic: code, file:line:col, keyword path and a hint.
"""

from __future__ import annotations

import pytest

from ressort import catalog
from ressort.syntax.parser import parse

SEED = """\
# SDND111 - mass-spring system damped by a fluid film (2012 syntax)
DEBUT(CODE=_F(NIV_PUB_WEB='INTERNET'), DEBUG=_F(SDVERI='OUI'))

MAILLAGE = LIRE_MAILLAGE(FORMAT='ASTER')
MAILLAGE = DEFI_GROUP(reuse=MAILLAGE, MAILLAGE=MAILLAGE,
                      CREA_GROUP_NO=_F(GROUP_MA=('MASSE', 'ENCASTRE')))

MODELE = AFFE_MODELE(MAILLAGE=MAILLAGE,
                     AFFE=_F(GROUP_MA=('MASSE', 'ENCASTRE'), PHENOMENE='MECANIQUE',
                             MODELISATION='DIS_T'))

CARA = AFFE_CARA_ELEM(MODELE=MODELE,
                      DISCRET=(_F(GROUP_MA='MASSE', CARA='M_T_D_N', VALE=25.),
                               _F(GROUP_MA='MASSE', CARA='K_T_D_N', VALE=(24674., 0., 0.)),
                               _F(GROUP_MA='ENCASTRE', CARA='K_T_D_N', VALE=(0., 0., 0.))))

CHARGE = AFFE_CHAR_MECA(MODELE=MODELE,
                        DDL_IMPO=(_F(GROUP_NO='ENCASTRE', DX=0., DY=0., DZ=0.),
                                  _F(GROUP_NO='MASSE', DY=0., DZ=0.)))

RIGI_ELE = CALC_MATR_ELEM(OPTION='RIGI_MECA', MODELE=MODELE, CARA_ELEM=CARA, CHARGE=CHARGE)
MASS_ELE = CALC_MATR_ELEM(OPTION='MASS_MECA', MODELE=MODELE, CARA_ELEM=CARA, CHARGE=CHARGE)
NUMEDDL = NUME_DDL(MATR_RIGI=RIGI_ELE)
RIGIDITE = ASSE_MATRICE(MATR_ELEM=RIGI_ELE, NUME_DDL=NUMEDDL)
MASSE = ASSE_MATRICE(MATR_ELEM=MASS_ELE, NUME_DDL=NUMEDDL)

MODES = MODE_ITER_SIMULT(MATR_RIGI=RIGIDITE, MATR_MASS=MASSE, METHODE='JACOBI',
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))

FORCE = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MAILLAGE,
                   NUME_DDL=NUMEDDL, PROL_ZERO='OUI',
                   AFFE=_F(GROUP_NO='MASSE', NOM_CMP=('DX', 'DY', 'DZ'), VALE=(1., 0., 0.)))

PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MASSEGEN'), MATR_ASSE=MASSE),
                          _F(MATRICE=CO('RIGIDGEN'), MATR_ASSE=RIGIDITE)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('VECTGEN'), VECT_ASSE=FORCE, TYPE_VECT='FORC'))

FREQ = 3.876
OMEGA = 2. * pi * FREQ
AMPL = -100.
SINUS = FORMULE(NOM_PARA='INST', VALE='AMPL*sin(OMEGA*INST)')
LISTE = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=8.1, PAS=0.0025))
FSIN = CALC_FONC_INTERP(FONCTION=SINUS, LIST_PARA=LISTE, NOM_PARA='INST', NOM_RESU='FORC',
                        INTERPOL='LIN', PROL_GAUCHE='CONSTANT', PROL_DROITE='EXCLU')

OBSTACLE = DEFI_OBSTACLE(TYPE='BI_PLAN_Z')

TRAN_GE1 = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'),
                           MATR_MASS=MASSEGEN, MATR_RIGI=RIGIDGEN,
                           AMOR_MODAL=_F(AMOR_REDUIT=0.),
                           INCREMENT=_F(INST_INIT=0., INST_FIN=2., PAS=1.E-5),
                           ARCHIVAGE=_F(PAS_ARCH=10),
                           EXCIT=_F(VECT_ASSE_GENE=VECTGEN, FONC_MULT=FSIN),
                           PARA_LAME_FLUI=_F(NMAX_ITER=30, RESI_RELA=1.2E-2),
                           CHOC=(_F(INTITULE='NO1/NO2', NOEUD_1='NO1', NOEUD_2='NO2',
                                    OBSTACLE=OBSTACLE, NORM_OBST=(0., 0., 1.),
                                    DIST_1=0.4975, DIST_2=0.4975, RIGI_NOR=2.E10,
                                    RIGI_TAN=2.E10, FROTTEMENT='COULOMB', COULOMB=0.,
                                    LAME_FLUIDE='OUI', ALPHA=-0.08325, BETA=0.07493,
                                    CHI=-0.9996E-6, DELTA=-0.1665),))

TRAN_GE2 = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE',
                      SCHEMA_TEMPS=_F(SCHEMA='EULER'),
                      MATR_MASS=MASSEGEN, MATR_RIGI=RIGIDGEN,
                      INCREMENT=_F(INST_INIT=0., INST_FIN=2., PAS=1.E-5),
                      ARCHIVAGE=_F(PAS_ARCH=10),
                      EXCIT=_F(VECT_ASSE_GENE=VECTGEN, FONC_MULT=FSIN),
                      CHOC=_F(INTITULE='NO1/NO2', NOEUD_1='NO1', NOEUD_2='NO2',
                              OBSTACLE=OBSTACLE, NORM_OBST=(0., 0., 1.),
                              DIST_1=0.4975, DIST_2=0.4975, RIGI_NOR=2.E10,
                              RIGI_TAN=2.E10, FROTTEMENT='COULOMB', COULOMB=0.,
                              LAME_FLUIDE='OUI', ALPHA=-0.08325, BETA=0.041625,
                              CHI=0., DELTA=-0.1665))

LISTIMP = DEFI_LIST_REEL(VALE=(0.13, 0.2684, 0.3902, 0.531))
RESU1 = REST_GENE_PHYS(RESU_GENE=TRAN_GE1, NOM_CHAM='DEPL', LIST_INST=LISTIMP,
                       INTERPOL='LIN')
RESU2 = REST_GENE_PHYS(RESU_GENE=TRAN_GE2, NOM_CHAM='DEPL',
                       INST=(0.1282, 0.2651, 0.3876, 0.5263), INTERPOL='LIN')

TEST_RESU(RESU=(_F(RESULTAT=RESU1, INST=0.13, NOM_CHAM='DEPL', NOEUD='NO1', NOM_CMP='DX',
                   VALE_CALC=-3.54283E-3),
                _F(RESULTAT=RESU1, INST=0.2684, NOM_CHAM='DEPL', NOEUD='NO1', NOM_CMP='DX',
                   VALE_CALC=5.96577600E-3, REFERENCE='SOURCE_EXTERNE',
                   VALE_REFE=5.99203E-3, PRECISION=5.E-3),
                _F(RESULTAT=RESU2, INST=0.2651, NOM_CHAM='DEPL', NOEUD='NO1', NOM_CMP='DX',
                   VALE_CALC=5.20064730E-3, REFERENCE='SOURCE_EXTERNE',
                   VALE_REFE=5.22565E-3, PRECISION=5.E-3)))

FIN()
"""


def check(text: str) -> list:
    return catalog.validate(parse(text, "sdnd111.comm"))


def mutate(old: str, new: str, text: str = SEED) -> str:
    assert text.count(old) >= 1, f"not in the deck: {old!r}"
    return text.replace(old, new, 1)


def position(text: str, needle: str, anchor: str | None = None) -> tuple[int, int]:
    start = text.find(anchor) if anchor else 0
    assert start >= 0, anchor
    index = text.find(needle, start)
    assert index >= 0, needle
    line = text.count("\n", 0, index) + 1
    col = index - (text.rfind("\n", 0, index) + 1) + 1
    return line, col


def describe(diagnostics: list) -> str:
    return "\n".join(f"{d.span} {d.code} [{d.path}] {d.message} | {d.hint}" for d in diagnostics)


def test_the_reference_deck_validates_cleanly():
    assert check(SEED) == []


# Each case: id, text replaced, replacement, expected code, where the span must point
# (needle, searched from the anchor, default: the replacement), path, a word of the hint.
CASES = [
    ("unknown-command", "MODES = MODE_ITER_SIMULT(", "MODES = MODE_ITER_SIMULTT(",
     "E-CATALOG-UNKNOWN-COMMAND", "MODE_ITER_SIMULTT", None, "MODE_ITER_SIMULTT",
     "did you mean MODE_ITER_SIMULT"),
    ("unknown-keyword", "STOCKAGE='DIAG'", "STOKAGE='DIAG'",
     "E-CATALOG-UNKNOWN-KEYWORD", "STOKAGE", None, "PROJ_BASE / STOKAGE", "STOCKAGE"),
    ("unknown-keyword-in-occurrence", "DIST_2=0.4975, RIGI_NOR=2.E10,\n                      "
     "              RIGI_TAN", "DISTT_2=0.4975, RIGI_NOR=2.E10,\n                      "
     "              RIGI_TAN", "E-CATALOG-UNKNOWN-KEYWORD", "DISTT_2", None,
     "DYNA_TRAN_MODAL / CHOC[1] / DISTT_2", "DIST_2"),
    ("keyword-of-inactive-block", "FROTTEMENT='COULOMB', COULOMB=0.,\n                   "
     "                 LAME_FLUIDE='OUI', ALPHA=-0.08325, BETA=0.07493",
     "COULOMB=0.,\n                                    LAME_FLUIDE='OUI', ALPHA=-0.08325, "
     "BETA=0.07493", "E-CATALOG-UNKNOWN-KEYWORD", "COULOMB", None,
     "DYNA_TRAN_MODAL / CHOC[1] / COULOMB", "FROTTEMENT"),
    ("wrong-scalar-type", "NMAX_FREQ=1)", "NMAX_FREQ='1')",
     "E-CATALOG-TYPE", "'1'", None, "MODE_ITER_SIMULT / CALC_FREQ / NMAX_FREQ", "integer"),
    ("text-for-a-real", "DIST_1=0.4975, DIST_2=0.4975, RIGI_NOR=2.E10,\n                    "
     "                RIGI_TAN=2.E10, FROTTEMENT='COULOMB', COULOMB=0.,\n                    "
     "                LAME_FLUIDE='OUI', ALPHA=-0.08325, BETA=0.07493",
     "DIST_1='0.4975', DIST_2=0.4975, RIGI_NOR=2.E10,\n                                    "
     "RIGI_TAN=2.E10, FROTTEMENT='COULOMB', COULOMB=0.,\n                                    "
     "LAME_FLUIDE='OUI', ALPHA=-0.08325, BETA=0.07493", "E-CATALOG-TYPE", "'0.4975'", None,
     "DYNA_TRAN_MODAL / CHOC[1] / DIST_1", "real"),
    ("wrong-concept-type", "MATR_MASS=MASSEGEN, MATR_RIGI=RIGIDGEN,\n                   "
     "        AMOR", "MATR_MASS=MODES, MATR_RIGI=RIGIDGEN,\n                           AMOR",
     "E-CATALOG-CONCEPT-TYPE", "MODES", "MATR_MASS=MODES", "DYNA_TRAN_MODAL / MATR_MASS",
     "matr_asse_gene_r"),
    ("wrong-concept-type-in-a-list", "CALC_MATR_ELEM(OPTION='RIGI_MECA', MODELE=MODELE, "
     "CARA_ELEM=CARA, CHARGE=CHARGE)", "CALC_MATR_ELEM(OPTION='RIGI_MECA', MODELE=MODELE, "
     "CARA_ELEM=CARA, CHARGE=(CHARGE, CARA))", "E-CATALOG-CONCEPT-TYPE", "CARA)", None,
     "CALC_MATR_ELEM / CHARGE", "char_meca"),
    ("concept-type-from-the-arguments", "RESU_GENE=TRAN_GE2", "RESU_GENE=RESU1",
     "E-CATALOG-CONCEPT-TYPE", "RESU1", "RESU_GENE=RESU1", "REST_GENE_PHYS / RESU_GENE",
     "tran_gene"),
    ("missing-keyword", "OBSTACLE=OBSTACLE, NORM_OBST=(0., 0., 1.),\n                        "
     "            DIST_1=0.4975, DIST_2=0.4975, RIGI_NOR=2.E10,\n                           "
     "         RIGI_TAN=2.E10, FROTTEMENT='COULOMB', COULOMB=0.,\n                           "
     "         LAME_FLUIDE='OUI', ALPHA=-0.08325, BETA=0.07493",
     "OBSTACLE=OBSTACLE,\n                                    DIST_1=0.4975, DIST_2=0.4975, "
     "RIGI_NOR=2.E10,\n                                    RIGI_TAN=2.E10, FROTTEMENT='COULOMB'"
     ", COULOMB=0.,\n                                    LAME_FLUIDE='OUI', ALPHA=-0.08325, "
     "BETA=0.07493", "E-CATALOG-MISSING", "_F(INTITULE", "CHOC=(_F",
     "DYNA_TRAN_MODAL / CHOC[1] / NORM_OBST", "NORM_OBST"),
    ("missing-factor-keyword", "INCREMENT=_F(INST_INIT=0., INST_FIN=2., PAS=1.E-5),\n      "
     "                     ARCHIVAGE", "ARCHIVAGE", "E-CATALOG-MISSING", "DYNA_TRAN_MODAL",
     "TRAN_GE1 = ", "DYNA_TRAN_MODAL / INCREMENT", "_F"),
    ("value-not-allowed", "TYPE='BI_PLAN_Z'", "TYPE='BI_PLAN_ZZ'",
     "E-CATALOG-VALUE", "'BI_PLAN_ZZ'", None, "DEFI_OBSTACLE / TYPE", "BI_PLAN_Z"),
    ("value-out-of-bounds", "DIST_2=0.4975, RIGI_NOR=2.E10,\n                              "
     "RIGI_TAN", "DIST_2=-0.4975, RIGI_NOR=2.E10,\n                              RIGI_TAN",
     "E-CATALOG-VALUE", "-0.4975", None, "DYNA_VIBRA / CHOC[1] / DIST_2", ">="),
    ("rule-un-parmi", "NOEUD_1='NO1', NOEUD_2='NO2',\n                                    "
     "OBSTACLE", "NOEUD_1='NO1', GROUP_NO_1='MASSE', NOEUD_2='NO2',\n                       "
     "             OBSTACLE", "E-CATALOG-RULE", "GROUP_NO_1", None, "DYNA_TRAN_MODAL / CHOC[1]",
     "UN_PARMI"),
    ("rule-exclus", "ARCHIVAGE=_F(PAS_ARCH=10),\n                           EXCIT",
     "ARCHIVAGE=_F(PAS_ARCH=10, INST=(0.1, 0.2)),\n                           EXCIT",
     "E-CATALOG-RULE", "INST=(0.1", None, "DYNA_TRAN_MODAL / ARCHIVAGE", "EXCLUS"),
    ("rule-au-moins-un", "_F(GROUP_NO='MASSE', DY=0., DZ=0.)", "_F(GROUP_NO='MASSE')",
     "E-CATALOG-RULE", "_F(GROUP_NO='MASSE')", None, "AFFE_CHAR_MECA / DDL_IMPO[2]",
     "AU_MOINS_UN"),
    ("rule-ensemble", "LISTE = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=8.1, "
     "PAS=0.0025))", "LISTE = DEFI_LIST_REEL(DEBUT=0.)", "E-CATALOG-RULE", "DEBUT=0.)", None,
     "DEFI_LIST_REEL", "ENSEMBLE"),
    ("rule-present-present", "NOEUD='NO1', NOM_CMP='DX',\n                   VALE_CALC=-3",
     "NOEUD='NO1',\n                   VALE_CALC=-3", "E-CATALOG-RULE", "NOEUD='NO1'",
     "INST=0.13", "TEST_RESU / RESU[1]", "PRESENT_PRESENT"),
    ("rule-present-absent", "NOEUD_1='NO1', NOEUD_2='NO2',\n                              "
     "OBSTACLE", "GROUP_MA='MASSE', NOEUD_2='NO2',\n                              OBSTACLE",
     "E-CATALOG-RULE", "NOEUD_2", "GROUP_MA='MASSE', NOEUD_2", "DYNA_VIBRA / CHOC[1]",
     "PRESENT_ABSENT"),
    ("count-of-values", "NORM_OBST=(0., 0., 1.),\n                              DIST_1",
     "NORM_OBST=(0., 1.),\n                              DIST_1", "E-CATALOG-COUNT",
     "(0., 1.)", None, "DYNA_VIBRA / CHOC[1] / NORM_OBST", "3"),
    ("count-of-occurrences", "AMOR_MODAL=_F(AMOR_REDUIT=0.),",
     "AMOR_MODAL=(_F(AMOR_REDUIT=0.), _F(AMOR_REDUIT=0.1)),", "E-CATALOG-COUNT",
     "AMOR_MODAL", None, "DYNA_TRAN_MODAL / AMOR_MODAL", "_F"),
    ("undefined-name-as-value", "FONC_MULT=FSIN),\n                           PARA",
     "FONC_MULT=FSINUS),\n                           PARA", "E-NAME-UNDEFINED", "FSINUS", None,
     "DYNA_TRAN_MODAL / EXCIT / FONC_MULT", "FSIN"),
    ("undefined-name-in-arithmetic", "OMEGA = 2. * pi * FREQ", "OMEGA = 2. * pi * FRQ",
     "E-NAME-UNDEFINED", "FRQ", None, None, "FREQ"),
    ("name-used-before-its-definition", "FREQ = 3.876\n", "FREQ = 3.876 + AMPL\n",
     "E-NAME-UNDEFINED", "AMPL", "FREQ = 3.876", None, "AMPL"),
    ("co-output-used-before-the-macro", "FORCE = CREA_CHAMP(", "IMPR_RESU(RESU=_F(CHAM_GD="
     "VECTGEN))\nFORCE = CREA_CHAMP(", "E-NAME-UNDEFINED", "VECTGEN", None,
     "IMPR_RESU / RESU / CHAM_GD", "VECTGEN"),
    ("reuse-on-another-name", "FORCE = CREA_CHAMP(", "FORCE = CREA_CHAMP(reuse=MODES, ",
     "E-REUSE", "MODES", None, "CREA_CHAMP / reuse", "FORCE"),
    ("reuse-not-accepted", "LISTIMP = DEFI_LIST_REEL(", "LISTE = DEFI_LIST_REEL(reuse=LISTE, "
     "VALE=(1., 2.))\nLISTIMP = DEFI_LIST_REEL(", "E-REUSE", "reuse", None,
     "DEFI_LIST_REEL / reuse", "remove"),
    ("reuse-missing", "DEFI_GROUP(reuse=MAILLAGE, ", "DEFI_GROUP(", "E-REUSE", "DEFI_GROUP",
     None, "DEFI_GROUP", "reuse=MAILLAGE"),
    ("positional-argument", "NUME_DDL(MATR_RIGI=RIGI_ELE)",
     "NUME_DDL(RIGI_ELE, MATR_RIGI=RIGI_ELE)", "E-CATALOG-POSITIONAL", "RIGI_ELE,", None,
     "NUME_DDL", "KEYWORD="),
    ("scheme-not-supported", "SCHEMA_TEMPS=_F(SCHEMA='EULER'),\n                      MATR",
     "SCHEMA_TEMPS=_F(SCHEMA='WILSON'),\n                      MATR", "E-NOT-SUPPORTED",
     "'WILSON'", None, "DYNA_VIBRA / SCHEMA_TEMPS / SCHEMA", "NEWMARK"),
    ("default-scheme-refuses-choc", "SCHEMA_TEMPS=_F(SCHEMA='EULER'),\n                   "
     "        MATR", "MATR", "E-SCHEME-CHOC", "CHOC", "TRAN_GE1 = ",
     "DYNA_TRAN_MODAL / CHOC", "DEVOGE"),
    ("feature-not-supported", "PARA_LAME_FLUI=_F(NMAX_ITER=30, RESI_RELA=1.2E-2),",
     "PARA_LAME_FLUI=_F(NMAX_ITER=30, RESI_RELA=1.2E-2),\n                           "
     "PALIER_EDYOS=_F(UNITE=1),", "E-NOT-SUPPORTED", "PALIER_EDYOS", None,
     "DYNA_TRAN_MODAL / PALIER_EDYOS", "not supported"),
    ("co-output-where-not-allowed", "_F(MATRICE=CO('RIGIDGEN'), MATR_ASSE=RIGIDITE)",
     "_F(MATRICE=CO('RIGIDGEN'), MATR_ASSE=CO('K'))", "E-CATALOG-TYPE", "CO('K')", None,
     "PROJ_BASE / MATR_ASSE_GENE[2] / MATR_ASSE", "matr_asse_depl_r"),
    ("value-where-factor-expected", "ARCHIVAGE=_F(PAS_ARCH=10),\n                      EXCIT",
     "ARCHIVAGE=10,\n                      EXCIT", "E-CATALOG-TYPE", "10,", "ARCHIVAGE=10",
     "DYNA_VIBRA / ARCHIVAGE", "_F"),
    ("result-not-assigned", "OBSTACLE = DEFI_OBSTACLE(TYPE='BI_PLAN_Z')",
     "OBSTACLE = DEFI_OBSTACLE(TYPE='BI_PLAN_Z')\nDEFI_OBSTACLE(TYPE='PLAN_Y')",
     "E-RESULT-UNNAMED", "DEFI_OBSTACLE(TYPE='PLAN_Y')", None, "DEFI_OBSTACLE", "NAME ="),
    ("used-after-destruction", "RESU1 = REST_GENE_PHYS(", "DETRUIRE(CONCEPT=_F(NOM=LISTIMP))"
     "\nRESU1 = REST_GENE_PHYS(", "E-NAME-UNDEFINED", "LISTIMP,", "LIST_INST=LISTIMP",
     "REST_GENE_PHYS / LIST_INST", "LISTIMP"),
]


@pytest.mark.parametrize("case", CASES, ids=[case[0] for case in CASES])
def test_broken_deck(case):
    _, old, new, code, needle, anchor, path, hint_word = case
    deck = mutate(old, new)
    found = check(deck)
    assert len(found) == 1, describe(found)
    (diagnostic,) = found
    assert diagnostic.code == code, describe(found)
    assert diagnostic.span.file == "sdnd111.comm"
    assert (diagnostic.span.line, diagnostic.span.col) == position(
        deck, needle, anchor if anchor is not None else new), describe(found)
    assert diagnostic.path == path, describe(found)
    assert hint_word in (diagnostic.hint or ""), describe(found)


def test_there_are_at_least_25_kinds_of_mistakes():
    assert len({case[3] for case in CASES}) >= 12
    assert len(CASES) >= 25


def test_every_mistake_of_a_deck_is_reported_in_one_pass():
    deck, applied = SEED, []
    for case in CASES:
        old, new = case[1], case[2]
        if case[0] == "unknown-command":
            continue  # the whole call (or branch) would no longer be checked
        if old in deck and not any(old in other[2] or other[2] in old for other in applied):
            deck = deck.replace(old, new, 1)
            applied.append(case)
    found = check(deck)
    seen = {(d.code, d.path) for d in found}
    assert len(applied) >= 20
    for case in applied:
        assert (case[3], case[6]) in seen, (case[0], describe(found))


def test_a_wrong_concept_three_commands_later():
    deck = mutate("OBSTACLE = DEFI_OBSTACLE(TYPE='BI_PLAN_Z')",
                  "OBSTACLE = DEFI_LIST_REEL(VALE=(0., 1.))")
    found = check(deck)
    # the list is made at one line and passed to two transients further down
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-CONCEPT-TYPE", "DYNA_TRAN_MODAL / CHOC[1] / OBSTACLE"),
        ("E-CATALOG-CONCEPT-TYPE", "DYNA_VIBRA / CHOC[1] / OBSTACLE")]
    made = position(deck, "OBSTACLE = DEFI_LIST_REEL")[0]
    assert all(f"listr8 (made by DEFI_LIST_REEL at line {made})" in d.message for d in found)
    assert all(d.span.line > made + 3 for d in found)


def test_types_flow_through_macro_outputs_and_results_of_arguments():
    deck = mutate("MATR_MASS=MASSEGEN, MATR_RIGI=RIGIDGEN,\n                      INCREMENT",
                  "MATR_MASS=MASSEGEN, MATR_RIGI=VECTGEN,\n                      INCREMENT")
    (found,) = check(deck)
    assert found.code == "E-CATALOG-CONCEPT-TYPE" and found.path == "DYNA_VIBRA / MATR_RIGI"
    assert "VECTGEN is a vect_asse_gene (made by PROJ_BASE" in found.message


def test_control_flow_decks_are_walked_without_false_alarms():
    deck = SEED.replace("FIN()\n", """\
INSTANTS = (0.13, 0.2684)
for k, t in enumerate(INSTANTS):
    if k > 0:
        TEST_RESU(RESU=_F(RESULTAT=RESU1, INST=t, NOM_CHAM='DEPL', NOEUD='NO1',
                          NOM_CMP='DX', VALE_CALC=LAST))
    LAST = 1.0e-3 * t

def restore(result, when):
    return REST_GENE_PHYS(RESU_GENE=result, NOM_CHAM='DEPL', INST=when, INTERPOL='LIN')

RESU3 = restore(TRAN_GE1, 0.2)
try:
    import numpy as np
except ImportError:
    np = None
VALUES = [2.0 * x for x in INSTANTS if x > 0.1]
FIN()
""")
    assert check(deck) == []


def test_control_flow_bodies_are_checked_too():
    deck = SEED.replace("FIN()\n", """\
for t in (0.13, 0.2684):
    TEST_RESU(RESU=_F(RESULTAT=RESU1, INST=t, NOM_CHAM='DEPL', NOEUD='NO1',
                      NOM_CMPP='DX', VALE_CALC=1.0))
def f():
    return DEFI_OBSTACLE(TYPE='PLAN_X')
FIN()
""")
    found = check(deck)
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-UNKNOWN-KEYWORD", "TEST_RESU / RESU[1] / NOM_CMPP"),
        ("E-CATALOG-RULE", "TEST_RESU / RESU[1]"),  # NOEUD without NOM_CMP, then
        ("E-CATALOG-VALUE", "DEFI_OBSTACLE / TYPE")]


def test_text_after_fin_is_ignored():
    assert check(SEED + "\nGARBAGE_COMMAND(X=1)\n") == []


def test_values_unknown_statically_are_accepted():
    deck = mutate("NMAX_FREQ=1)", "NMAX_FREQ=len(INSTANTS))").replace(
        "MODES = MODE", "INSTANTS = [0.1]\nMODES = MODE", 1)
    assert check(deck) == []
    # folded arithmetic is checked: a real where an integer is expected
    deck = mutate("NMAX_FREQ=1)", "NMAX_FREQ=2 / 2)")
    (found,) = check(deck)
    assert found.code == "E-CATALOG-TYPE" and "real 1.0" in found.message


def test_a_mapping_expanded_into_an_occurrence_does_not_trigger_false_conditions():
    """INCREMENT=_F(INST_INIT=0., INST_FIN=2., **step) with step = {'PAS': 1.E-5}: the
    conditions on PAS cannot be decided statically, so nothing is reported."""
    deck = mutate("INCREMENT=_F(INST_INIT=0., INST_FIN=2., PAS=1.E-5)",
                  "INCREMENT=_F(INST_INIT=0., INST_FIN=2., **STEP)")
    deck = deck.replace("DEBUT(", "STEP = {'PAS': 1.E-5}\nDEBUT(", 1)
    assert check(deck) == []


def test_non_finite_reals_are_refused_at_run_time():
    from ressort.base.diagnostics import DeckError
    from ressort.catalog import bind

    with pytest.raises(DeckError) as error:
        bind("DEFI_LIST_REEL", {"VALE": (0.0, float("nan"))})
    assert error.value.diagnostics[0].code == "E-CATALOG-VALUE"
    assert "finite" in error.value.diagnostics[0].message


def test_outputs_of_an_unknown_command_are_one_wall_not_a_cascade():
    """CO() outputs of a command Ressort does not have are bound: their later uses are
    not reported as undefined names, and what else is wrong there still is."""
    text = SEED.replace("FIN()", """\
BUILD_GENE(NUME_DDL_GENE=CO('NUMGEN'), MATRICES=_F(RIGI=CO('RIGGEN')))
AGAIN = PROJ_MATR_BASE(BASE=MODES, NUME_DDL_GENE=NUMGEN, MATR_ASSE=RIGGEN)
LATER = PROJ_MATR_BASE(BASE=MODES, NUME_DDL_GENE=NUMGEN, MATR_ASSE=NOWHERE)
FIN()""")
    found = [(d.code, d.message) for d in check(text)]
    assert found == [("E-CATALOG-UNKNOWN-COMMAND", "unknown command BUILD_GENE"),
                     ("E-NAME-UNDEFINED", "name NOWHERE is not defined")], describe(check(text))


def test_runge_kutta_takes_alpha_in_the_2015_driver_only():
    """ALPHA shifts RUNGE_KUTTA's error scale in the 2015 driver (dialect_modern.md §2.9);
    before it the keyword does not exist."""
    old = "SCHEMA_TEMPS=_F(SCHEMA='EULER'),\n                      MATR"
    new = "SCHEMA_TEMPS=_F(SCHEMA='RUNGE_KUTTA_54', ALPHA=0.1),\n                      MATR"
    before = [d for d in check(mutate(old, new)) if d.path.endswith("ALPHA")]
    assert [d.code for d in before] == ["E-CATALOG-UNKNOWN-KEYWORD"]
    assert "DRIVER='2015'" in before[0].hint
    modern = new.replace("ALPHA=0.1),", "ALPHA=0.1), DRIVER='2015',")
    assert check(mutate(old, modern)) == []
