"""PROJ_CHAMP by collocation: the chain of deck restitution_part carried onto a finer mesh."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"

FINE = """% Three points along the chain's axis: x = 0, 0.25, 1.25 (the last beyond the chain)
COOR_3D
A 0.0 0.0 0.0
B 0.25 0.0 0.0
C 1.25 0.0 0.0
FINSF
POI1
PA A
PB B
PC C
FINSF
FIN
"""


def run_with(tmp_path: Path, extra: str):
    base = (DECKS / "restitution_part.comm").read_text()
    shutil.copy(DECKS / "restitution_part.mail", tmp_path / "case.mail")
    (tmp_path / "fine.mail").write_text(FINE)
    deck = tmp_path / "case.comm"
    deck.write_text(base.replace("\nFIN()\n", "\n" + extra + "\nFIN()\n"))
    units = {20: tmp_path / "case.mail", 21: tmp_path / "fine.mail"}
    return run_deck(deck, units, tmp_path / "case.h5")


def test_collocation_interpolates_on_the_segment_and_keeps_the_orders(tmp_path: Path) -> None:
    """u(B) = 0.75 u(N1) + 0.25 u(N2) on S12 (closed forms u1, u2 of the deck); C lies
    beyond N2: the nearest point of S12 is N2 (warning); orders and instants kept."""
    result = run_with(tmp_path, """
FINE = LIRE_MAILLAGE(UNITE=21, FORMAT='ASTER')
FMODEL = AFFE_MODELE(MAILLAGE=FINE, AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE',
                                            MODELISATION='DIS_T'))
ON_FINE = PROJ_CHAMP(RESULTAT=BOTH, MAILLAGE_1=MESH, MODELE_2=FMODEL, INST=(0.1234, 0.2),
                     VIS_A_VIS=_F(TOUT_1='OUI', TOUT_2='OUI'))
TEST_RESU(RESU=(
    _F(RESULTAT=ON_FINE, NUME_ORDRE=3, NOM_CHAM='DEPL', NOEUD='B', NOM_CMP='DX',
       VALE_CALC=0.0, REFERENCE='ANALYTIQUE', VALE_REFE=0.75 * u1(0.2) + 0.25 * u2(0.2),
       PRECISION=1.E-4),
    _F(RESULTAT=ON_FINE, INST=0.1234, NOM_CHAM='DEPL', NOEUD='C', NOM_CMP='DX',
       VALE_CALC=0.0, REFERENCE='ANALYTIQUE', VALE_REFE=u2(0.1234), PRECISION=5.E-4),
    _F(RESULTAT=ON_FINE, NUME_ORDRE=3, NOM_CHAM='DEPL', NOEUD='A', NOM_CMP='DX',
       VALE_CALC=0.0, REFERENCE='ANALYTIQUE', VALE_REFE=u1(0.2), PRECISION=1.E-4),
))
ONE = PROJ_CHAMP(CHAM_GD=CH, MODELE_2=FMODEL, VIS_A_VIS=_F(MAILLE_1='S12', NOEUD_2='B'))
TEST_RESU(CHAM_NO=_F(CHAM_GD=ONE, NOEUD='B', NOM_CMP='DX', VALE_CALC=0.0,
                     REFERENCE='ANALYTIQUE', VALE_REFE=0.75 * u1(0.2) + 0.25 * u2(0.2),
                     PRECISION=1.E-4))
""")
    projected = [t for t in result.tests if "ON_FINE" in str(t.extracted)
                 or "ONE" in str(t.extracted)]
    # each TEST_RESU occurrence: VALE_CALC (a placeholder 0, NOOK) and the closed form (OK)
    analytic = [t for t in projected if t.reference == "ANALYTIQUE"]
    assert len(analytic) == 4 and all(t.ok for t in analytic), analytic
    assert [d.code for d in result.messages if d.severity == "warning"
            and d.code.startswith("W-PROJ")] == ["W-PROJ-CHAMP-OUTSIDE"]


@pytest.mark.parametrize("call, code", [
    ("X = PROJ_CHAMP(RESULTAT=BOTH, MAILLAGE_2=MESH, INST=0.2)", "E-PROJ-CHAMP"),
    ("X = PROJ_CHAMP(RESULTAT=BOTH, MODELE_2=MODEL, NOM_CHAM='VITE')", "E-PROJ-CHAMP"),
])
def test_bad_projections_are_refused(tmp_path: Path, call: str, code: str) -> None:
    result = run_with(tmp_path, call)
    assert [d.code for d in result.messages if d.is_error] == [code]
