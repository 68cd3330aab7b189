"""Whole decks in the style real ones are written (decks written for this test), and size.

The decks mix what language.md lists: multi-line calls, nested _F, CO(), reuse, comments,
numbers such as 24674.E0 / .5 / 1.E-5, trailing commas, one-element tuples, old-dialect
strings, control flow. Each test checks the tree, not just that parsing succeeded.
"""

from __future__ import annotations

import time

import pytest

from ressort.syntax import ast
from ressort.syntax.parser import parse

MODAL_TRANSIENT = '''\
# -*- coding: utf-8 -*-
# Two masses on springs, one shock against a plane obstacle (deck written for a test).
DEBUT(CODE=_F(NOM='TWOMASS', NIV_PUB_WEB='INTERNET'), DEBUG=_F(SDVERI='OUI'))

MESH = LIRE_MAILLAGE(UNITE=20, FORMAT='ASTER')
MESH = DEFI_GROUP(reuse=MESH, MAILLAGE=MESH,
                  CREA_GROUP_MA=_F(NOM='ALL', TOUT='OUI'),)

K = 24674.E0          # N/m
M = .5                # kg
FREQ = 3.876
OMEGA = 2. * pi * FREQ

MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(GROUP_MA='ALL', PHENOMENE='MECANIQUE',
                            MODELISATION='DIS_T'))

CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(CARA='K_T_D_L', GROUP_MA='SPRING',
                                  VALE=(K, 0., 0.,)),
                               _F(CARA='M_T_D_N', GROUP_MA='MASS', VALE=M),
                               ),)

ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA,
           NUME_DDL=CO("NUMDDL"),
           MATR_ASSE=(_F(MATRICE=CO("STIFF"), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO("MASS"), OPTION='MASS_MECA'),),)

MODES = MODE_ITER_SIMULT(MATR_RIGI=STIFF, MATR_MASS=MASS,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=2))

PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO("MGEN"), MATR_ASSE=MASS),
                          _F(MATRICE=CO("KGEN"), MATR_ASSE=STIFF)),)

WALL = DEFI_OBSTACLE(TYPE='PLAN_Z')

TRAN = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE',
                  SCHEMA_TEMPS=_F(SCHEMA='EULER'),
                  MATR_MASS=MGEN, MATR_RIGI=KGEN,
                  AMOR_MODAL=_F(AMOR_REDUIT=(0.05,)),
                  INCREMENT=_F(INST_INIT=0., INST_FIN=1., PAS=1.E-5),
                  CHOC=_F(GROUP_NO_1='MASS', OBSTACLE=WALL,
                          ORIG_OBST=(-1., 0., 0.), NORM_OBST=(0., 0., 1.),
                          JEU=1.1005, RIGI_NOR=5.76E7, AMOR_NOR=0.,
                          RIGI_TAN=0., FROTTEMENT='COULOMB', COULOMB=0.),
                  ARCHIVAGE=_F(PAS_ARCH=8))

SINE = FORMULE(NOM_PARA='INST', VALE='AMPL*sin(OMEGA*INST) ')

TEST_RESU(RESU=_F(RESULTAT=MODES, NUME_ORDRE=1, PARA='FREQ',
                  VALE_CALC=35.355339059, VALE_REFE=35.36,
                  REFERENCE='ANALYTIQUE', PRECISION=1.E-3,
                  CRITERE='RELATIF'),)
FIN()
'''

OLD_DIALECT = '''\
# -*- coding: iso-8859-1 -*-
DEBUT(CODE=_F(NOM='OLDCASE'))
FREQ = DEFI_VALEUR(R8=3.876)
OMEGA = DEFI_VALEUR(R8=EVAL("""2.* PI * FREQ """))
FORCE = FORMULE(REEL="""(REEL:INST) = AMPL*SIN(OMEGA*INST)
                     """)
TRAN = DYNA_TRAN_MODAL(METHODE='EULER', MASS_GENE=MGEN, RIGI_GENE=KGEN,
                       AMOR_REDUIT=(0.05, 0.05,),
                       EXCIT=_F(VECT_GENE=FGEN, FONC_MULT=FORCE),
                       INCREMENT=_F(INST_INIT=0., INST_FIN=2., PAS=-0.9996E-6 * -1.E+3))
FIN();
'''

CONTROL_FLOW = '''\
from math import sqrt, pi
import os.path as osp

DEBUT(PAR_LOT='NON')

def spring(k, m=1.0):
    """Natural frequency of one oscillator."""
    return sqrt(k / m) / (2. * pi)

stiff = [1.E4, 2.E4, 4.E4]
freqs = [spring(k) for k in stiff if k > 0]
table = {}
for i, k in enumerate(stiff):
    if freqs[i] < 20.:
        table['LOW%d' % i] = k
    elif freqs[i] < 40.:
        table['MID%d' % i] = k
    else:
        continue
    table['N'] = table.get('N', 0) + 1
assert len(freqs) == 3, 'three springs'
motcles = {'VALEUR': []}
motcles['VALEUR'].append(_F(FONCTION=F1, VALE_PARA=1., VALE_REFE=table['N']))
TEST_FONCTION(**motcles)
last = freqs[-1]; first = freqs[0]
pairs = list(zip(stiff[::2], freqs[1:]))
FIN()
'''


def test_modal_transient_deck():
    module = parse(MODAL_TRANSIENT, "twomass.comm")
    kinds = [type(s).__name__ for s in module.body]
    assert kinds.count("Assign") == 12 and kinds.count("ExprStmt") == 5
    calls = [s.value.func.id for s in module.body
             if isinstance(s, (ast.Assign, ast.ExprStmt)) and isinstance(s.value, ast.Call)]
    assert calls[0] == "DEBUT" and calls[-1] == "FIN"
    assert "DYNA_VIBRA" in calls and "PROJ_BASE" in calls
    by_name = {s.targets[0].id: s for s in module.body if isinstance(s, ast.Assign)}
    assert by_name["K"].value.text == "24674.E0" and by_name["M"].value.value == 0.5
    choc = {k.name: k.value for k in by_name["TRAN"].value.keywords}["CHOC"]
    choc_keywords = {k.name: k.value for k in choc.keywords}
    assert choc_keywords["RIGI_NOR"].text == "5.76E7"
    assert isinstance(choc_keywords["ORIG_OBST"].elts[0], ast.UnaryOp)
    amor = {k.name: k.value for k in by_name["TRAN"].value.keywords}["AMOR_MODAL"]
    assert isinstance(amor.keywords[0].value, ast.Tuple)  # one-element tuple (0.05,)
    assert len(amor.keywords[0].value.elts) == 1
    assembly = next(s.value for s in module.body if isinstance(s, ast.ExprStmt)
                    and s.value.func.id == "ASSEMBLAGE")
    names = [k.value.args[0].value for k in assembly.keywords if k.name == "NUME_DDL"]
    assert names == ["NUMDDL"]
    assert module.body[-1].span.line == MODAL_TRANSIENT.count("\n")


def test_old_dialect_deck_keeps_its_strings_for_the_rewrite_rules():
    module = parse(OLD_DIALECT, "old.comm")
    omega = module.body[2].value
    assert omega.func.id == "DEFI_VALEUR"
    evaluated = omega.keywords[0].value
    assert evaluated.func.id == "EVAL" and evaluated.args[0].value == "2.* PI * FREQ "
    formula = module.body[3].value.keywords[0].value
    assert formula.value.startswith("(REEL:INST) = AMPL*SIN")
    assert (formula.span.line, formula.span.end_line) == (5, 6)
    pas = module.body[4].value.keywords[-1].value.keywords[-1].value
    assert pas.op == "*" and pas.left.operand.text == "0.9996E-6"


def test_control_flow_deck():
    module = parse(CONTROL_FLOW, "flow.comm")
    kinds = [type(s).__name__ for s in module.body]
    assert kinds[:3] == ["ImportFrom", "Import", "ExprStmt"]
    func = module.body[3]
    assert isinstance(func, ast.FunctionDef) and func.name == "spring"
    assert [p.name for p in func.params.params] == ["k", "m"]
    assert isinstance(func.body[0].value, ast.Constant)  # the docstring
    loop = next(s for s in module.body if isinstance(s, ast.For))
    branch = loop.body[0]
    assert isinstance(branch.orelse[0], ast.If)  # elif
    assert isinstance(branch.orelse[0].orelse[0], ast.Continue)
    assert isinstance(loop.body[1], ast.Assign)
    assert any(isinstance(s, ast.Assert) for s in module.body)
    splat = next(s for s in module.body if isinstance(s, ast.ExprStmt)
                 and isinstance(s.value.func, ast.Name) and s.value.func.id == "TEST_FONCTION")
    assert splat.value.keywords[0].name is None


def _large_deck(target: int) -> str:
    """About ``target`` characters: long comment banners, a long accelerogram, commands."""
    banner = "#" + "=" * 78 + "\n" + "".join(f"# line {i} of a long header comment " + "-" * 40
                                              + "\n" for i in range(150))
    values = ",\n".join(f"    {i * 1.E-3:.6E}, {((i * 37) % 1000 - 500) / 997:.9E}"
                        for i in range(300))
    block = (banner + "ACC = DEFI_FONCTION(NOM_PARA='INST', VALE=(\n" + values + ",\n),\n"
             "                    PROL_DROITE='CONSTANT', TITRE='''accelerogram\n  text''')\n"
             "RES = DYNA_VIBRA(TYPE_CALCUL='TRAN', EXCIT=_F(FONC_MULT=ACC, COEF_MULT=1.E-5))\n")
    parts = ["DEBUT()\n"]
    size = 0
    while size < target:
        parts.append(block)
        size += len(block)
    parts.append("FIN()\n")
    return "".join(parts)


def test_a_five_megabyte_deck_parses():
    deck = _large_deck(5_000_000)
    assert len(deck) >= 5_000_000
    module = parse(deck, "big.comm")
    assert isinstance(module.body[-1].value, ast.Call)
    assert module.body[-1].span.line == deck.count("\n")


@pytest.mark.slow
def test_five_megabytes_of_dense_code():
    line = "X{0} = F{0}(A=1.5E-3, B=(1, 2, 3,), C='text', D=_F(E={0}))\n"
    deck = "".join(line.format(i) for i in range(80_000))
    assert len(deck) > 5_000_000
    start = time.process_time()
    module = parse(deck, "dense.comm")
    assert len(module.body) == 80_000
    assert time.process_time() - start < 60.0
