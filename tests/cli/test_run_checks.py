"""Diagnostics a run owes its user before it computes: physics that cannot be right (a
closed gap, a negative mass or stiffness), a deck that cannot be a case (empty, no
DEBUT), a deck that tests nothing, a transient archive too big for the disk or the cap."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from collections import namedtuple
from pathlib import Path

import h5py
import pytest
from commands.test_commands_dynamics import FILM, run_one_dof

from ressort.cli import main as cli
from ressort.interpreter.pipeline import check_deck, run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"


def codes(result) -> list[str]:
    return [d.code for d in result.check.diagnostics + result.messages]


@pytest.mark.parametrize("distances, state", [("DIST_1=0.5, DIST_2=0.5", "zero gap"),
                                              ("DIST_1=0.6, DIST_2=0.5", "already closed")])
def test_a_fluid_film_with_a_closed_gap_at_the_start_is_an_error(tmp_path: Path, distances: str,
                                                                 state: str) -> None:
    result = run_one_dof(tmp_path, FILM.replace("DIST_1=0.4975, DIST_2=0.4975", distances))
    assert result.status == "error"
    (error,) = [d for d in result.messages if d.is_error]
    assert error.code == "E-DYNA-GAP-CLOSED" and state in error.message
    assert "DIST_1 + DIST_2" in error.message and error.path.endswith("CHOC[1]")
    assert error.span is not None and error.span.line > 1  # at the CHOC occurrence


def test_a_dry_choc_starting_in_contact_runs_with_a_warning(tmp_path: Path) -> None:
    dry = FILM.replace("DIST_1=0.4975, DIST_2=0.4975", "DIST_1=0.5001, DIST_2=0.5")
    dry = dry.replace(", LAME_FLUIDE='OUI', ALPHA=-0.08325, BETA=0.07493, CHI=-0.9996E-6, "
                      "DELTA=-0.1665", "")
    assert "LAME" not in dry
    result = run_one_dof(tmp_path, dry, t_end=0.001)
    assert result.status == "ok", codes(result)
    (warning,) = [d for d in result.messages if d.code == "W-DYNA-GAP-CLOSED"]
    assert "interpenetration 0.0001" in warning.message and warning.severity == "warning"
    with h5py.File(tmp_path / "one_dof.h5", "r") as f:  # the stiff choc pushes at once
        assert f["concepts/TRAN/choc/FORCE_NORMALE"][0, 0] == pytest.approx(2e10 * 1e-4)


def _one_dof_deck(folder: Path, old: str, new: str) -> Path:
    text = (DECKS / "mass_spring_1dof.comm").read_text()
    assert old in text
    deck = folder / "case.comm"
    deck.write_text(text.replace(old, new))
    shutil.copy(DECKS / "mass_spring_1dof.mail", folder / "case.mail")
    return deck


def test_a_negative_mass_is_an_error_naming_it(tmp_path: Path) -> None:
    deck = _one_dof_deck(tmp_path, "m = 2.", "m = -2.")
    result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    assert result.status == "error"
    (error,) = [d for d in result.messages if d.is_error]
    assert error.code == "E-CARA-NEGATIVE-MASS" and "M_T_D_N" in error.message
    assert "-2.0" in error.message and error.path.endswith("VALE")


def test_a_negative_stiffness_is_tolerated_with_a_warning(tmp_path: Path) -> None:
    """The reference prints a negative frequency for ω² < 0: so do we, warned."""
    deck = _one_dof_deck(tmp_path, "k = 800.", "k = -800.")
    deck.write_text(deck.read_text().replace("VALE_REFE=sqrt(k / m)", "VALE_REFE=-sqrt(-k / m)"))
    result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    assert result.status == "nook"
    (warning,) = [d for d in result.messages if d.code == "W-CARA-NEGATIVE-STIFFNESS"]
    assert "K_T_D_N" in warning.message and "-800.0" in warning.message
    frequency = next(t for t in result.tests if "FREQ" in t.what)
    assert frequency.value == pytest.approx(-3.183098861837907, rel=1e-12)


@pytest.mark.parametrize("text, code", [
    ("", "E-DECK-EMPTY"),
    ("# only a comment\n\n", "E-DECK-EMPTY"),
    ("MESH = LIRE_MAILLAGE()\nFIN()\n", "E-DECK-NO-DEBUT"),
    ("x = 1.\n", "E-DECK-NO-DEBUT"),
])
def test_a_deck_that_cannot_be_a_case_is_an_error(tmp_path: Path, text: str, code: str,
                                                  capsys) -> None:
    deck = tmp_path / "bad.comm"
    deck.write_text(text)
    assert code in [d.code for d in check_deck(deck).diagnostics]
    assert cli.main(["run", str(deck)]) == 2
    assert code in capsys.readouterr().err
    assert not (tmp_path / "bad.h5").exists()


def test_statements_before_debut_are_fine(tmp_path: Path) -> None:
    deck = tmp_path / "ok.comm"
    deck.write_text("from math import pi\nx = 2. * pi\nDEBUT()\nFIN()\n")
    assert check_deck(deck).ok


def test_a_deck_without_any_test_warns_everywhere(tmp_path: Path, capsys) -> None:
    deck = tmp_path / "untested.comm"
    deck.write_text("DEBUT()\nx = 1.\nFIN()\n")
    junit = tmp_path / "suite.xml"
    assert cli.main(["run", str(deck), "--junit", str(junit)]) == 0
    assert "W-NO-TEST" in capsys.readouterr().err
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite.get("skipped") == "1" and suite.find("testcase/skipped") is not None
    assert cli.main(["run", str(deck), "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert "W-NO-TEST" in [d["code"] for d in record["diagnostics"]]
    with h5py.File(tmp_path / "untested.h5", "r") as f:
        assert "W-NO-TEST" in list(f["messages/code"].asstr()[:])


def test_a_tested_deck_has_no_such_warning(tmp_path: Path) -> None:
    deck = _one_dof_deck(tmp_path, "m = 2.", "m = 2.")
    result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    assert result.status == "ok" and "W-NO-TEST" not in codes(result)


def test_an_archive_over_the_output_cap_is_refused_before_it_starts(tmp_path: Path,
                                                                   capsys) -> None:
    run_one_dof(tmp_path, "ETAT_INIT=_F(VITE=VGEN)", t_end=1e-3)  # writes the deck files
    deck = tmp_path / "one_dof.comm"
    deck.write_text(deck.read_text().replace("INST_FIN=0.001", "INST_FIN=0.2"))
    assert cli.main(["run", str(deck), "--max-output", "500K", "--quiet"]) == 2
    err = capsys.readouterr().err
    # 20 001 instants of INST, ORDRE, PAS, DEPL, VITE, ACCE (one mode): 6 × 8 bytes each
    assert "E-DYNA-OUTPUT-SIZE" in err and "960 kB (20001 instants of 48 bytes)" in err
    assert "output cap of 500 kB" in err and f"{deck}:" in err
    with h5py.File(tmp_path / "one_dof.h5", "r") as f:
        assert "TRAN" not in f["concepts"]
    assert cli.main(["run", str(deck), "--max-output", "1.2M", "--quiet"]) == 0
    capsys.readouterr()
    with pytest.raises(SystemExit) as refused:  # argparse's own error
        cli.main(["run", str(deck), "--max-output", "lots"])
    assert refused.value.code == 2


def test_an_archive_over_the_free_disk_space_is_refused(tmp_path: Path, monkeypatch) -> None:
    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage(10**7, 10**7 - 10**5, 10**5))
    result = run_one_dof(tmp_path, "ETAT_INIT=_F(VITE=VGEN)", t_end=0.1)  # 10 001 rows
    (error,) = [d for d in result.messages if d.is_error]
    assert error.code == "E-DYNA-OUTPUT-SIZE" and "100 kB free on the disk" in error.message
    assert "480 kB" in error.message
