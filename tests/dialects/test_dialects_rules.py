"""Each dialect rule on its own: exact text before → after, and the constructs it refuses.

Every rule's own example (the data in ``ressort.dialects.RULES``, also printed in
docs/dialects.md) is checked, then further cases per rule: old defaults made explicit,
layouts kept, dict occurrences, and the information-losing constructs that must be an
E-DIALECT-LOSS error at the user's text instead of a silent drop.
"""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from ressort.dialects import RULES, upgrade_text
from ressort.dialects.rules import BY_NAME


@dataclass
class Case:
    rule: str
    before: str
    after: str | None = None
    loss: tuple[str, str] | None = None  # ('line:col', keyword) of the E-DIALECT-LOSS

    def __str__(self) -> str:
        return f"{self.rule}: {self.before.splitlines()[0][:40]}"


def run_one(rule_name: str, text: str):
    return upgrade_text(text, "c.comm", rules=(BY_NAME[rule_name],))


@pytest.mark.parametrize("rule", RULES, ids=lambda r: r.name)
def test_rule_example(rule):
    out, notes = run_one(rule.name, rule.before)
    assert out == rule.after
    codes = {n.code for n in notes}
    if rule.after == rule.before:
        assert codes == {"E-DIALECT-LOSS"}
    else:
        expected = {"I-DIALECT", "I-DIALECT-ERA"} if rule.changed else {"I-DIALECT"}
        if any(n.code == "I-DIALECT-VERSION" for n in notes):  # a 2014–2020 example
            expected.add("I-DIALECT-VERSION")
        if rule.name == "py2-division":  # its example has 1/3: the Python 2 value, warned
            expected.add("W-PY2-DIVISION")
        assert codes == expected
        assert all(rule.name in n.message and n.severity == "info" for n in notes
                   if n.code == "I-DIALECT")


def test_rules_are_data_with_names_eras_and_examples():
    names = [rule.name for rule in RULES]
    assert len(names) == len(set(names))
    for rule in RULES:
        assert rule.era and rule.summary and rule.before and callable(rule.apply)
        assert rule.name == rule.name.lower() and " " not in rule.name
    # values first (they sit inside everything), tests last
    assert names.index("eval-expression") < names.index("defi-valeur")
    assert names.index("dtm-schema") < names.index("dtm-matrices")
    assert names[-2:] == ["test-resu-vale", "test-fonction-vale-refe"]


CASES = [
    Case('eval-expression',
         'X = 2*EVAL("""A + SQRT(B)""")\n',
         'X = 2*(A + sqrt(B))\n'),
    Case('eval-expression',
         'X = EVAL("""MAX(A, B)""")\n',
         'X = max(A, B)\n'),
    Case('eval-expression',
         'Y = EVAL("""1.D-3*COS(30.*DG_RD)\n'
         '   + LOG10(Z)""")\n',
         'Y = (1.E-3*cos(30.*(pi/180.))\n'
         '   + log10(Z))\n'),
    Case('eval-expression',
         'PI = 3.\n'
         'X = EVAL("""PI*2""")\n',
         'PI = 3.\n'
         'X = PI*2\n'),
    Case('eval-expression',
         'X = EVAL("""HEAVYSID(T)""")\n',
         loss=('1:5', 'HEAVYSID')),
    Case('eval-expression',
         'T = DEFI_LIST_REEL(VALE=(0., EVAL("""MOD(7., 2.)""")))\n',
         'T = DEFI_LIST_REEL(VALE=(0., fmod(7., 2.)))\n'),
    Case('defi-valeur',
         'N = DEFI_VALEUR(IS=4)\n'
         "S = DEFI_VALEUR(TX='DX')\n"
         'L = DEFI_VALEUR(R8=(1., 2.,))\n',
         'N = 4\n'
         "S = 'DX'\n"
         'L = (1., 2.,)\n'),
    Case('defi-valeur',
         "Z = DEFI_VALEUR(C8=('RI', 1., 0.))\n",
         loss=('1:5', 'C8')),
    Case('formule-reel',
         'F = FORMULE(REEL="""(REEL:X, REEl:Y) =\n'
         '   X*Y + ATAN2(Y, X)""")\n',
         "F = FORMULE(NOM_PARA=('X', 'Y'), VALE='X*Y + atan2(Y, X)')\n"),
    Case('formule-reel',
         'G = FORMULE(COMPLEXE="""(REEL:FREQ) = EXP(FREQ)""")\n',
         "G = FORMULE(NOM_PARA='FREQ', VALE_C='exp(FREQ)')\n"),
    Case('formule-reel',
         'H = FORMULE(ENTIER="""(REEL:X) = INT(X)""")\n',
         loss=('1:5', 'ENTIER')),
    Case('formule-reel',
         'K = FORMULE(REEL="""X + 1""")\n',
         loss=('1:5', 'REEL')),
    Case('formule-math-case',
         "F = FORMULE(NOM_PARA=('X', 'PI'), VALE='''SQRT(X)*PI + EXP(1.D0)''')\n",
         "F = FORMULE(NOM_PARA=('X', 'PI'), VALE='''sqrt(X)*PI + exp(1.E0)''')\n"),
    Case('formule-math-case',
         "F = FORMULE(NOM_PARA='INST', VALE='sin(INST)')\n",
         "F = FORMULE(NOM_PARA='INST', VALE='sin(INST)')\n"),
    Case('affe-cham-no',
         "V = AFFE_CHAM_NO(MAILLAGE=MA, GRANDEUR='DEPL_R',\n"
         "                 AFFE=(_F(TOUT='OUI', NOM_CMP=('DX', 'DY', 'DZ'), VALE=(0.,)),\n"
         "                       _F(NOEUD='NO1', NOM_CMP='DX', VALE=-1.)))\n",
         "V = CREA_CHAMP(MAILLAGE=MA, OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R',\n"
         "                 AFFE=(_F(TOUT='OUI', NOM_CMP=('DX', 'DY', 'DZ'), VALE=(0., 0., 0.)),\n"
         "                       _F(NOEUD='NO1', NOM_CMP='DX', VALE=-1.)))\n"),
    Case('affe-cham-no',
         "V = AFFE_CHAM_NO(MAILLAGE=MA, GRANDEUR='DEPL_R', CHAM_NO_AFFE=W)\n",
         loss=('1:5', 'CHAM_NO_AFFE')),
    Case('macro-proj-base',
         "MACRO_PROJ_BASE(BASE=MODES, PROFIL='PLEIN', NB_VECT=2,\n"
         "                MATR_ASSE_GENE=_F(MATRICE=CO('KGEN'), MATR_ASSE=K))\n",
         "PROJ_BASE(BASE=MODES, STOCKAGE='PLEIN', NB_VECT=2,\n"
         "                MATR_ASSE_GENE=_F(MATRICE=CO('KGEN'), MATR_ASSE=K))\n"),
    Case('macro-proj-base',
         'MACRO_PROJ_BASE(BASE=MODES,\n'
         "                MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M, PROFIL='DIAG'),\n"
         "                                _F(MATRICE=CO('KGEN'), MATR_ASSE=K, PROFIL='DIAG')))\n",
         "PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',\n"
         "                MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),\n"
         "                                _F(MATRICE=CO('KGEN'), MATR_ASSE=K)))\n"),
    Case('macro-proj-base',
         'MACRO_PROJ_BASE(BASE=MODES,\n'
         "                MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M, PROFIL='DIAG'),\n"
         "                                _F(MATRICE=CO('KGEN'), MATR_ASSE=K, PROFIL='PLEIN')))\n",
         loss=('1:1', 'PROFIL')),
    Case('rest-base-phys',
         "P = REST_BASE_PHYS(RESU_GENE=T, LIST_INST=L, INTERPOL='LIN')\n",
         "P = REST_GENE_PHYS(RESU_GENE=T, LIST_INST=L, INTERPOL='LIN', NOM_CHAM='ACCE')\n"),
    Case('mode-iter-matrices',
         "B = MODE_ITER_SIMULT(TYPE_RESU='MODE_FLAMB', MATR_A=K, MATR_B=KG)\n",
         "B = MODE_ITER_SIMULT(TYPE_RESU='MODE_FLAMB', MATR_RIGI=K, MATR_RIGI_GEOM=KG)\n"),
    Case('dtm-schema',
         "T = DYNA_TRAN_MODAL(METHODE='ADAPT', MASS_GENE=M, RIGI_GENE=K)\n",
         "T = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='ADAPT_ORDRE2'), MASS_GENE=M, RIGI_GENE=K)\n"),
    Case('dtm-schema',
         "T = DYNA_TRAN_MODAL(METHODE='ITMI', MASS_GENE=M, RIGI_GENE=K,\n"
         '                    BASE_ELAS_FLUI=MELFLU, NUME_VITE_FLUI=2,\n'
         '                    INCREMENT=_F(INST_FIN=1., PAS=1.E-3))\n',
         "T = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='ITMI', BASE_ELAS_FLUI=MELFLU, NUME_VITE_FLU"
         "I=2), MASS_GENE=M, RIGI_GENE=K,\n"
         '                    INCREMENT=_F(INST_FIN=1., PAS=1.E-3))\n'),
    Case('dtm-schema',
         "T = DYNA_TRAN_MODAL(METHODE='EULER', SCHEMA_TEMPS=_F(SCHEMA='EULER'), MASS_GENE=M)\n",
         loss=('1:5', 'METHODE')),
    Case('dtm-schema',
         'T = DYNA_TRAN_MODAL(MATR_MASS=M, MATR_RIGI=K, INCREMENT=_F(INST_FIN=1., PAS=1.E-3))\n',
         'T = DYNA_TRAN_MODAL(MATR_MASS=M, MATR_RIGI=K, INCREMENT=_F(INST_FIN=1., PAS=1.E-3))\n'),
    Case('dtm-schema',
         "T = DYNA_TRAN_MODAL(METHODE='ITMI', MASS_GENE=M, NB_MODE_DIAG=3)\n",
         loss=('1:63', 'NB_MODE_DIAG')),
    Case('dtm-para-lame-flui',
         'T = DYNA_TRAN_MODAL(NMAX_ITER=30, MATR_MASS=M, LAMBDA=5.)\n',
         'T = DYNA_TRAN_MODAL(PARA_LAME_FLUI=_F(NMAX_ITER=30, LAMBDA=5.), MATR_MASS=M)\n'),
    Case('dtm-para-lame-flui',
         'T = DYNA_TRAN_MODAL(NMAX_ITER=30, PARA_LAME_FLUI=_F(LAMBDA=5.))\n',
         loss=('1:5', 'NMAX_ITER')),
    Case('dtm-excit',
         "T = DYNA_TRAN_MODAL(EXCIT=({'VECT_GENE': F1, 'COEF_MULT': 2.},\n"
         "                           _F(NUME_MODE=1, MULT_APPUI='NON', COEF_MULT=1.)))\n",
         "T = DYNA_TRAN_MODAL(EXCIT=({'VECT_ASSE_GENE': F1, 'COEF_MULT': 2.},\n"
         '                           _F(NUME_ORDRE=1, COEF_MULT=1.)))\n'),
    Case('dtm-etat-init',
         'T = DYNA_TRAN_MODAL(ETAT_INIT=_F(RESU_GENE=T0, INST_INIT=0.5))\n',
         'T = DYNA_TRAN_MODAL(ETAT_INIT=_F(RESULTAT=T0, INST_INIT=0.5))\n'),
    Case('choc-noeu',
         "T = DYNA_TRAN_MODAL(FLAMBAGE=_F(NOEU_1='A'), CHOC=(_F(NOEU_1='B'), _F(NOEUD_1='C')))\n",
         "T = DYNA_TRAN_MODAL(FLAMBAGE=_F(NOEUD_1='A'), CHOC=(_F(NOEUD_1='B'), _F(NOEUD_1='C')))"
         "\n"),
    Case('choc-frottement',
         "T = DYNA_TRAN_MODAL(CHOC=_F(NOEUD_1='N1',\n"
         '                            AMOR_TAN=5.,\n'
         '                            COULOMB=0.1))\n',
         "T = DYNA_TRAN_MODAL(CHOC=_F(NOEUD_1='N1',\n"
         '                            AMOR_TAN=5.,\n'
         "                            FROTTEMENT='COULOMB',\n"
         '                            COULOMB=0.1))\n'),
    Case('choc-frottement',
         "T = DYNA_TRAN_MODAL(CHOC=_F(NOEUD_1='N1', FROTTEMENT='COULOMB', COULOMB=0.1))\n",
         "T = DYNA_TRAN_MODAL(CHOC=_F(NOEUD_1='N1', FROTTEMENT='COULOMB', COULOMB=0.1))\n"),
    Case('test-resu-vale',
         "TEST_RESU(RESU=_F(RESULTAT=R, INST=0.5, NOM_CHAM='DEPL', NOEUD='N', NOM_CMP='DX',\n"
         "                  VALE=1.5, REFERENCE='NON_REGRESSION', VERSION='6.3.14'))\n",
         "TEST_RESU(RESU=_F(RESULTAT=R, INST=0.5, NOM_CHAM='DEPL', NOEUD='N', NOM_CMP='DX',\n"
         "                  VALE_CALC=1.5, TOLE_MACHINE=1.E-3, LEGENDE='VERSION 6.3.14'))\n"),
    Case('test-resu-vale',
         "TEST_RESU(RESU=_F(RESULTAT=R, INST=0.5, NOM_CHAM='DEPL', NOEUD='N', NOM_CMP='DX',\n"
         "                  VALE=1.5, PRECISION=(1.E-2, 1.E-4), CRITERE='RELATIF'))\n",
         "TEST_RESU(RESU=_F(RESULTAT=R, INST=0.5, NOM_CHAM='DEPL', NOEUD='N', NOM_CMP='DX',\n"
         "                  VALE_CALC=1.5, TOLE_MACHINE=(1.E-2, 1.E-4), CRITERE='RELATIF'))\n"),
    Case('test-resu-vale',
         "TEST_RESU(CHAM_NO=_F(CHAM_GD=U, NOEUD='N', NOM_CMP='DX', VALE_I=3,\n"
         "                     REFERENCE='ANALYTIQUE', PRECISION=0.))\n",
         "TEST_RESU(CHAM_NO=_F(CHAM_GD=U, NOEUD='N', NOM_CMP='DX', VALE_CALC_I=3, TOLE_MACHINE=0."
         ", VALE_REFE_I=3,\n"
         "                     REFERENCE='ANALYTIQUE', PRECISION=0.))\n"),
    Case('test-resu-vale',
         "TEST_RESU(RESU=_F(RESULTAT=R, INST=0.5, PARA='FREQ',\n"
         "                  VALE=1.5, PRECISION=(1.E-2, 1.E-4), REFERENCE='AUTRE_ASTER'))\n",
         "TEST_RESU(RESU=_F(RESULTAT=R, INST=0.5, PARA='FREQ',\n"
         '                  VALE_CALC=1.5, TOLE_MACHINE=(1.E-2, 1.E-4),\n'
         "                  VALE_REFE=1.5, PRECISION=1.E-2, REFERENCE='AUTRE_ASTER'))\n"),
    Case('test-resu-vale',
         "TEST_RESU(RESU=_F(RESULTAT=R, INST=0.5, PARA='FREQ', VALE=1.5,\n"
         "                  REFERENCE='NON_REGRESSION', VERSION='6.3', LEGENDE='mine'))\n",
         loss=('2:55', 'VERSION')),
    Case('test-resu-vale',
         "TEST_RESU(RESU=_F(RESULTAT=R, NUME_ORDRE=1, PARA='FREQ', VALE_CALC=1.5))\n",
         "TEST_RESU(RESU=_F(RESULTAT=R, NUME_ORDRE=1, PARA='FREQ', VALE_CALC=1.5))\n"),
    Case('test-fonction-vale-refe',
         'TEST_FONCTION(UNITE=8, VALEUR=_F(FONCTION=F, VALE_PARA=0.5, VALE_REFE=0.25,\n'
         "                                 PRECISION=1.E-6, REFERENCE='NON_REGRESSION'),\n"
         "              ATTRIBUT=_F(FONCTION=F, ATTR='INTERPOL', ATTR_REFE='LIN LIN',\n"
         "                          REFERENCE='NON_REGRESSION'))\n",
         'TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=0.5, VALE_CALC=0.25,\n'
         '                                 TOLE_MACHINE=1.E-6),\n'
         "              ATTRIBUT=_F(FONCTION=F, ATTR='INTERPOL', ATTR_REFE='LIN LIN'))\n"),
    Case('test-fonction-vale-refe',
         'TEST_FONCTION(UNITE=29, VALEUR=_F(FONCTION=F, VALE_PARA=0.5, VALE_REFE=0.25))\n',
         loss=('1:21', 'UNITE')),
]


@pytest.mark.parametrize("case", CASES, ids=str)
def test_rule_case(case: Case):
    out, notes = run_one(case.rule, case.before)
    losses = [n for n in notes if n.code == "E-DIALECT-LOSS"]
    if case.loss is None:
        assert out == case.after
        assert not losses
    else:
        assert out == case.before  # nothing is dropped
        assert len(losses) == 1
        loss = losses[0]
        assert f"{loss.span.line}:{loss.span.col}" == case.loss[0]
        assert loss.path == case.loss[1]
        assert loss.severity == "error" and loss.hint
        assert case.rule in loss.message


def test_a_rule_leaves_modern_text_alone():
    modern = ("T = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'), MATR_MASS=M, MATR_RIGI=K,\n"
              "                    AMOR_MODAL=_F(AMOR_REDUIT=0.), EXCIT=_F(VECT_ASSE_GENE=F,\n"
              "                    COEF_MULT=1.), PARA_LAME_FLUI=_F(NMAX_ITER=30))\n")
    for rule in RULES:
        out, notes = run_one(rule.name, modern)
        assert out == modern and notes == [], rule.name


def test_rest_base_phys_writes_both_old_defaults_in_one_place():
    """Two old defaults appended at the same point must not block each other."""
    text = "P = REST_BASE_PHYS(RESU_GENE=T, LIST_INST=L)\n"
    new, notes = upgrade_text(text, "old.comm")
    assert not [n for n in notes if n.is_error]
    assert new == ("P = REST_GENE_PHYS(RESU_GENE=T, LIST_INST=L, PRECISION=1.E-3, "
                   "NOM_CHAM='ACCE')\n")
