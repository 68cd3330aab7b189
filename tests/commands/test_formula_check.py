"""``ressort check`` refuses a FONC_MULT FORMULE the time loop cannot evaluate, in the
same pass as every other wall, at the EXCIT occurrence (catalog/kernel_formulas.py);
formulas inside the subset — deck constants, math, formulas calling formulas — pass."""

from __future__ import annotations

from pathlib import Path

from ressort.interpreter.pipeline import check_deck

DECK = """DEBUT()
f = 5
Fa = 3.E3
import math
G = FORMULE(VALE='sin(INST)', NOM_PARA='INST')
GOOD = FORMULE(VALE='Fa*sin(2*pi*f*(INST)) + G(INST) + math.cos(INST)', NOM_PARA='INST')
MODULO = FORMULE(VALE='INST % 0.5', NOM_PARA='INST')
NESTED = FORMULE(VALE='G(INST) * (INST // 2)', NOM_PARA='INST')
TWO = FORMULE(VALE='X + INST', NOM_PARA=('X', 'INST'))
T1 = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', MATR_MASS=M, MATR_RIGI=K,
     INCREMENT=_F(INST_FIN=1., PAS=0.1),
     EXCIT=(_F(VECT_ASSE_GENE=V, FONC_MULT=GOOD),
            _F(VECT_ASSE_GENE=V, FONC_MULT=MODULO),
            _F(VECT_ASSE_GENE=V, FONC_MULT=NESTED),
            _F(VECT_ASSE_GENE=V, FONC_MULT=TWO)))
FIN()
"""


def test_check_reports_each_formula_outside_the_loop_subset(tmp_path: Path) -> None:
    deck = tmp_path / "loads.comm"
    deck.write_text(DECK)
    found = [d for d in check_deck(deck).diagnostics if d.code == "E-DYNA-FORMULA"]
    assert [(d.span.line, d.path) for d in found] == [
        (13, "DYNA_VIBRA / EXCIT[2] / FONC_MULT"),
        (14, "DYNA_VIBRA / EXCIT[3] / FONC_MULT"),
        (15, "DYNA_VIBRA / EXCIT[4] / FONC_MULT"),
    ]
    assert "MODULO" in found[0].message and "operator %" in found[0].message
    assert "operator //" in found[1].message
    assert "INST alone" in found[2].message


def test_a_formula_using_a_value_only_the_run_knows_is_left_to_the_run(tmp_path) -> None:
    deck = tmp_path / "later.comm"
    deck.write_text(DECK.replace("f = 5", "f = len(range(5)) % 3"))
    found = [d for d in check_deck(deck).diagnostics if d.code == "E-DYNA-FORMULA"]
    assert len(found) == 3  # GOOD still passes: f is a number the text does not tell
