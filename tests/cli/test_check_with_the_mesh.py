"""``ressort check`` says what ``run`` would say about the mesh, in the same pass."""

from __future__ import annotations

import shutil
from pathlib import Path

from ressort.cli.main import main

DECKS = Path(__file__).resolve().parents[2] / "decks"


def _alone(tmp_path: Path) -> Path:
    """The one-dof deck, copied without its mesh."""
    deck = tmp_path / "alone.comm"
    shutil.copy(DECKS / "mass_spring_1dof.comm", deck)
    return deck


def test_a_deck_reading_a_mesh_with_none_attached_is_an_error(tmp_path, capsys):
    deck = _alone(tmp_path)
    assert main(["check", str(deck)]) == 2
    err = capsys.readouterr().err
    assert "E-UNIT" in err and "no mesh file is attached to logical unit 20" in err
    assert "alone.comm:" in err  # located at LIRE_MAILLAGE


def test_a_mesh_file_that_does_not_exist_is_an_error(tmp_path, capsys):
    deck = _alone(tmp_path)
    assert main(["check", str(deck), "--mesh", str(tmp_path / "nowhere.mail")]) == 2
    err = capsys.readouterr().err
    assert "E-UNIT" in err and "nowhere.mail' does not exist" in err


def test_mesh_errors_come_with_the_catalog_errors(tmp_path, capsys):
    text = (DECKS / "mass_spring_1dof.comm").read_text()
    group = "GROUP_MA='MASS'" if "GROUP_MA='MASS'" in text else 'GROUP_MA="MASS"'
    assert group in text
    text = text.replace(group, "GROUP_MA='GRUOND'").replace("MODELISATION=", "MODELISTION=")
    deck = tmp_path / "two_mistakes.comm"
    deck.write_text(text)
    shutil.copy(DECKS / "mass_spring_1dof.mail", tmp_path / "two_mistakes.mail")
    assert main(["check", str(deck)]) == 2
    err = capsys.readouterr().err
    assert "E-CATALOG-UNKNOWN-KEYWORD" in err and "did you mean MODELISATION?" in err
    assert "E-CATALOG-MISSING" not in err  # the misspelling is one diagnostic
    assert "E-MESH-UNKNOWN-GROUP" in err and "'GRUOND'" in err
