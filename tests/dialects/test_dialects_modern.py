"""The 2014–2020 rules (modern forms → the internal 2013 form), each on its own, the era
they read from a deck, and the constructs they refuse (E-DIALECT-LOSS at the user's text).
"""

from __future__ import annotations

import pytest

from ressort.dialects import upgrade_text
from ressort.dialects.modern import MODERN_RULES
from ressort.dialects.passes import estimate_era
from ressort.dialects.rule import DialectOptions
from ressort.dialects.rules import BY_NAME, RULES
from ressort.syntax.parser import parse


def one(rule: str, text: str):
    return upgrade_text(text, "c.comm", rules=(BY_NAME[rule],))


def loss_of(notes) -> list[tuple[str, str]]:
    return [(f"{n.span.line}:{n.span.col}", n.path) for n in notes if n.code == "E-DIALECT-LOSS"]


GENE = "BASE_CALCUL='GENE', TYPE_CALCUL='TRAN'"

CASES = [
    # CALC_MODES: inverse iterations, with SOLVEUR_MODAL going where MODE_ITER_INV reads it
    ("calc-modes",
     "M = CALC_MODES(MATR_RIGI=K, MATR_MASS=MA, OPTION='PROCHE',\n"
     "               CALC_FREQ=_F(FREQ=(5., 9.)),\n"
     "               SOLVEUR_MODAL=_F(OPTION_INV='DIRECT', PREC_INV=1.E-6,\n"
     "                                PREC_SEPARE=1.E-5))\n",
     "M = MODE_ITER_INV(MATR_RIGI=K, MATR_MASS=MA, CALC_FREQ=_F(OPTION='PROCHE', "
     "FREQ=(5., 9.), PREC_SEPARE=1.E-5), CALC_MODE=_F(OPTION='DIRECT', PREC=1.E-6))\n"),
    # the default option: a plain rename; VERI_MODE/STURM='GLOBAL' → 'OUI'
    ("calc-modes",
     "M = CALC_MODES(MATR_RIGI=K, MATR_MASS=MA, VERI_MODE=_F(STURM='GLOBAL', SEUIL=1.E-5))\n",
     "M = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=MA, VERI_MODE=_F(STURM='OUI', "
     "SEUIL=1.E-5))\n"),
    # NORM_MODE inside becomes a command after, on the same name
    ("calc-modes",
     "M = CALC_MODES(MATR_RIGI=K, MATR_MASS=MA, OPTION='BANDE',\n"
     "               CALC_FREQ=_F(FREQ=(1., 20.)), NORM_MODE=_F(NORME='TRAN'))\n",
     "M = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=MA, CALC_FREQ=_F(OPTION='BANDE', "
     "FREQ=(1., 20.)))\n"
     "M = NORM_MODE(reuse=M, MODE=M, NORME='TRAN')\n"),
    # two chocs and a fluid film (ours): order kept, RELATION dropped
    ("comportement",
     f"T = DYNA_VIBRA({GENE}, COMPORTEMENT=(\n"
     "    _F(RELATION='DIS_CHOC', NOEUD_1='A', OBSTACLE=O, NORM_OBST=(1., 0., 0.)),\n"
     "    _F(RELATION='LAME_FLUIDE', NOEUD_1='B', OBSTACLE=O, NORM_OBST=(1., 0., 0.),"
     " ALPHA=0.5)))\n",
     f"T = DYNA_VIBRA({GENE}, CHOC=(_F(INTITULE='DIS_CHOC        00000001', NOEUD_1='A', "
     "OBSTACLE=O, NORM_OBST=(1., 0., 0.)), "
     "_F(LAME_FLUIDE='OUI', NOEUD_1='B', OBSTACLE=O, NORM_OBST=(1., 0., 0.), ALPHA=0.5),))\n"),
    # the 2016 one-tangent friction is kept in the internal CHOC
    ("comportement",
     f"T = DYNA_VIBRA({GENE}, COMPORTEMENT=_F(RELATION='DIS_CHOC', NOEUD_1='A', OBSTACLE=O,"
     " NORM_OBST=(0., 1., 0.), FROTTEMENT='COULOMB', COULOMB=0.1, UNIDIRECTIONNEL='OUI'))\n",
     f"T = DYNA_VIBRA({GENE}, CHOC=_F(INTITULE='DIS_CHOC        00000001', NOEUD_1='A', "
     "OBSTACLE=O, NORM_OBST=(0., 1., 0.), FROTTEMENT='COULOMB', COULOMB=0.1, "
     "UNIDIRECTIONNEL='OUI'))\n"),
    # a link without INTITULE gets the 2015 driver's title: type, then its number among
    # all the occurrences; a given INTITULE is kept
    ("comportement",
     f"T = DYNA_VIBRA({GENE}, COMPORTEMENT=(_F(RELATION='DIS_CHOC', INTITULE='STOP', "
     "NOEUD_1='A', OBSTACLE=O, NORM_OBST=(1., 0., 0.)),\n"
     "    _F(RELATION='ANTI_SISM', NOEUD_1='A', NOEUD_2='B'),\n"
     "    _F(RELATION='FLAMBAGE', NOEUD_1='B', OBSTACLE=O, NORM_OBST=(1., 0., 0.),"
     " RIGI_NOR_POST_FL=2.)))\n",
     f"T = DYNA_VIBRA({GENE}, CHOC=_F(INTITULE='STOP', NOEUD_1='A', OBSTACLE=O, "
     "NORM_OBST=(1., 0., 0.)), ANTI_SISM=_F(INTITULE='ANTI_SISM       00000002', "
     "NOEUD_1='A', NOEUD_2='B'), FLAMBAGE=_F(INTITULE='FLAMBAGE        00000003', "
     "NOEUD_1='B', OBSTACLE=O, NORM_OBST=(1., 0., 0.), RIGI_NOR_POST_FL=2.))\n"),
    # the 2016 law keyword FONCTION of a force relation is the 2013 RELATION
    ("comportement",
     f"T = DYNA_VIBRA({GENE}, COMPORTEMENT=_F(RELATION='RELA_EFFO_VITE', GROUP_NO='G',"
     " FONCTION=LAW, NOM_CMP='DY'))\n",
     f"T = DYNA_VIBRA({GENE}, RELA_EFFO_VITE=_F(GROUP_NO='G', NOM_CMP='DY', "
     "RELATION=LAW))\n"),
    ("schema-temps-steps",
     f"T = DYNA_VIBRA({GENE}, SCHEMA_TEMPS=_F(SCHEMA='RUNGE_KUTTA_54', PAS_MINI=1.E-6,\n"
     "               TOLERANCE=1.E-6, PAS_MAXI=1.E-3), INCREMENT=_F(PAS=1.E-4, INST_FIN=1.))\n",
     f"T = DYNA_VIBRA({GENE}, SCHEMA_TEMPS=_F(SCHEMA='RUNGE_KUTTA_54', \n"
     "               TOLERANCE=1.E-6), INCREMENT=_F(PAS=1.E-4, INST_FIN=1., PAS_MINI=1.E-6, "
     "PAS_MAXI=1.E-3))\n"),
    # DIFF_CENTRE on a physical basis is not the former EULER: left alone
    ("diff-centre-gene",
     "T = DYNA_VIBRA(BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN', "
     "SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'))\n",
     "T = DYNA_VIBRA(BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN', "
     "SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'))\n"),
    ("formule-context",
     "F = FORMULE(VALE='a*INST', a=2.*b, NOM_PARA='INST')\n",
     "F = FORMULE(VALE='a*INST', NOM_PARA='INST', CONTEXTE=_F(a=2.*b))\n"),
    # the pre-2004 form is another rule's
    ("formule-context",
     'F = FORMULE(REEL="""(REEL:X) = X""")\n',
     'F = FORMULE(REEL="""(REEL:X) = X""")\n'),
    ("recu-fonction-vint",
     "F = RECU_FONCTION(RESU_GENE=T, NOEUD_CHOC='N1', PARA_X='VINT2', PARA_Y='INST')\n",
     "F = RECU_FONCTION(RESU_GENE=T, NOEUD_CHOC='N1', PARA_X='FT1', PARA_Y='INST')\n"),
]


@pytest.mark.parametrize(("rule", "before", "after"), CASES,
                         ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def test_modern_rule(rule, before, after):
    out, notes = one(rule, before)
    assert out == after
    assert not loss_of(notes)


LOSSES = [
    ("calc-modes", "M = CALC_MODES(MATR_RIGI=K, MATR_MASS=MA, AMELIORATION='OUI')\n",
     ("1:56", "AMELIORATION")),
    ("calc-modes", "CALC_MODES(MATR_RIGI=K, MATR_MASS=MA, NORM_MODE=_F(NORME='TRAN'))\n",
     ("1:49", "NORM_MODE")),
    ("comportement", f"T = DYNA_VIBRA({GENE}, COMPORTEMENT=_F(RELATION='DIS_VISC', K1=1.))\n",
     ("1:69", "RELATION")),
    ("comportement", f"T = DYNA_VIBRA({GENE}, COMPORTEMENT=_F(RELATION=R, NOEUD_1='A'))\n",
     ("1:69", "RELATION")),
    ("comportement", f"T = DYNA_VIBRA({GENE}, COMPORTEMENT=_F(RELATION='FLAMBAGE', "
     "NOEUD_1='A', FNOR_CRIT=1., FNOR_POST_FL=.5, ENFO_FL=1.E-3))\n", ("1:69", "RELATION")),
    ("traitement-nonl", f"T = DYNA_VIBRA({GENE}, TRAITEMENT_NONL='IMPLICITE')\n",
     ("1:72", "TRAITEMENT_NONL")),
    ("recu-fonction-vint",
     "F = RECU_FONCTION(RESU_GENE=T, NOEUD_CHOC='N1', PARA_X='INST', PARA_Y='VINT13')\n",
     ("1:71", "PARA_Y")),
]


@pytest.mark.parametrize(("rule", "before", "where"), LOSSES,
                         ids=[f"{c[0]}-{i}" for i, c in enumerate(LOSSES)])
def test_modern_rule_refuses_what_it_cannot_say(rule, before, where):
    out, notes = one(rule, before)
    assert out == before
    assert loss_of(notes) == [where]


def test_modern_rules_run_before_the_tests_and_do_not_date_a_deck_as_old():
    names = [rule.name for rule in RULES]
    assert all(names.index(rule.name) < names.index("test-resu-vale") for rule in MODERN_RULES)
    assert all(not rule.marker for rule in MODERN_RULES)


def _era(text: str, given: str | None = None):
    return estimate_era(parse(text, "c.comm"), RULES, DialectOptions(era=given))


def test_the_driver_follows_the_deck_era():
    # a 2013 deck (no modern form): the 2013 driver, nothing written
    old = f"T = DYNA_VIBRA({GENE}, SCHEMA_TEMPS=_F(SCHEMA='NEWMARK'))\n"
    assert upgrade_text(old, "c.comm")[0] == old
    # CALC_MODES alone dates the deck 2014-06-18: still before the 2015 driver
    modes = "M = CALC_MODES(MATR_RIGI=K, MATR_MASS=MA)\n"
    assert not _era(modes + old).is_after("2015-10-30")
    assert "DRIVER" not in upgrade_text(modes + old, "c.comm")[0]
    # DIFF_CENTRE on a generalized basis dates it after the change: DRIVER='2015' on every
    # generalized transient of the deck, NEWMARK included
    new = old + f"U = DYNA_VIBRA({GENE}, SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'))\n"
    era = _era(new)
    assert era.is_after("2015-10-30") and "2015-10-30" in era.describe()
    text, notes = upgrade_text(new, "c.comm")
    assert text.count("DRIVER='2015'") == 2 and "SCHEMA='EULER'" in text
    assert "I-DIALECT-ERA" in {n.code for n in notes}
    # --era decides against the deck's own forms
    assert not _era(new, "2014-01-01").is_after("2015-10-30")
    assert "DRIVER" not in upgrade_text(new, "c.comm",
                                        options=DialectOptions(era="2014-01-01"))[0]
    # the 2015 default scheme is DIFF_CENTRE (= EULER), written out when absent
    bare = f"T = DYNA_VIBRA({GENE}, TRAITEMENT_NONL='EXPLICITE')\n"
    assert upgrade_text(bare, "c.comm")[0] == (
        f"T = DYNA_VIBRA(SCHEMA_TEMPS=_F(SCHEMA='EULER'), {GENE}, DRIVER='2015')\n")


def test_the_driver_rule_is_idempotent():
    text = f"T = DYNA_VIBRA({GENE}, SCHEMA_TEMPS=_F(SCHEMA='EULER'), DRIVER='2015')\n"
    assert one("driver-2015", text)[0] == text


def _run_text(tmp_path, text: str):
    from ressort.interpreter.pipeline import run_deck

    deck = tmp_path / "deck.comm"
    deck.write_text(text, encoding="utf-8")
    return run_deck(deck, {}, tmp_path / "deck.h5")


def test_a_formula_with_context_values_sees_only_them(tmp_path):
    # the context value is the one passed (2 * 3 = 6, taken at the FORMULE), not a deck
    # variable of the same name assigned later
    ok = _run_text(tmp_path, "DEBUT()\nb = 3.\n"
                   "F = FORMULE(VALE='a*INST', a=2.*b, NOM_PARA='INST')\n"
                   "a = 100.\nassert F(1.5) == 9.\nFIN()\n")
    assert ok.status == "ok", [d.message for d in ok.messages + ok.check.diagnostics
                               if d.is_error]
    # a deck variable the formula uses without passing it: the 2020 rule, located
    bad = _run_text(tmp_path, "DEBUT()\nom = 3.\n"
                    "F = FORMULE(VALE='A*sin(om*INST)', A=2., NOM_PARA='INST')\nFIN()\n")
    errors = [d for d in bad.messages + bad.check.diagnostics if d.is_error]
    assert bad.status == "error" and errors[0].code == "E-FORMULA-NAME"
    assert errors[0].span.line == 3 and "2020 rule" in errors[0].message
    assert "om=om" in errors[0].hint


def test_physical_archives_follow_the_deck_era():
    # PAS_ARCH with INST: read as a 2013 deck (--era 2013) both stay (the catalog then
    # refuses them together); the combination itself dates a deck after 2015-10-30,
    # and so does DIFF_CENTRE on GENE: PAS_ARCH goes, which the physical driver of then
    # does not read beside the instants
    phys = ("P = DYNA_VIBRA(BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN',\n"
            "               ARCHIVAGE=_F(PAS_ARCH=10**6, INST=(0.1, 0.2)))\n")
    assert upgrade_text(phys, "c.comm", options=DialectOptions(era="2013"))[0] == phys
    assert "PAS_ARCH" not in upgrade_text(phys, "c.comm")[0]
    modern = f"U = DYNA_VIBRA({GENE}, SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'))\n"
    out = upgrade_text(modern + phys, "c.comm")[0]
    assert "ARCHIVAGE=_F(INST=(0.1, 0.2))" in out and "PAS_ARCH" not in out
    # PAS_ARCH alone is every PAS_ARCH-th step in both eras
    alone = phys.replace(", INST=(0.1, 0.2)", "")
    assert "PAS_ARCH=10**6" in upgrade_text(modern + alone, "c.comm")[0]


def test_poursuite_code_text_dates_the_deck_and_goes():
    text = "POURSUITE(CODE='OUI')\nX = 1\n"
    assert upgrade_text(text, "c.comm")[0] == "POURSUITE()\nX = 1\n"
    assert _era(text).is_after("2013-10-16")
    # the 2013 factor form is another thing: left to the catalog
    old = "POURSUITE(CODE=_F(NIV_PUB_WEB='INTERNET'))\n"
    assert upgrade_text(old, "c.comm")[0] == old
