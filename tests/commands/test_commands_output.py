"""IMPR_RESU / IMPR_FONCTION through a deck: text listings to the attached unit."""

from __future__ import annotations

import shutil
from pathlib import Path

from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"


def test_listings_go_to_the_attached_unit_and_med_without_a_file_warns(tmp_path: Path) -> None:
    text = (DECKS / "mass_spring_1dof.comm").read_text().replace("FIN()", """
IMPR_RESU(FORMAT='RESULTAT', UNITE=8, RESU=_F(RESULTAT=MODES))
IMPR_RESU(FORMAT='MED', RESU=_F(RESULTAT=MODES))
F = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 2., 3.))
IMPR_FONCTION(FORMAT='TABLEAU', UNITE=29, COURBE=_F(FONCTION=F))
FIN()""")
    deck = tmp_path / "case.comm"
    deck.write_text(text)
    shutil.copy(DECKS / "mass_spring_1dof.mail", tmp_path / "case.mail")
    units = {20: tmp_path / "case.mail", 8: tmp_path / "case.resu", 29: tmp_path / "f.txt"}
    result = run_deck(deck, units, tmp_path / "case.h5")
    assert result.status == "ok"
    listing = (tmp_path / "case.resu").read_text()
    assert "MODES (mode_meca)" in listing and "3.18309886183791E+00" in listing
    printed = (tmp_path / "f.txt").read_text()
    assert "INST" in printed and " 2.00000E+00  3.00000E+00" in printed
    assert any(d.code == "W-IMPR-MED-UNIT" for d in result.messages)
