"""What ``check`` accepts, ``run`` runs: a deck that passes the check does not stop at
run time on a construct the interpreter lacks (INCLUDE, whatever its state)."""

from __future__ import annotations

from pathlib import Path

from ressort.cli import main as cli

INCLUDED = """A = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))
"""
DECK = """DEBUT()
INCLUDE(UNITE=31)
TEST_FONCTION(VALEUR=_F(FONCTION=A, VALE_PARA=5., VALE_CALC=11.))
FIN()
"""


def test_include_passes_check_exactly_when_it_runs(tmp_path: Path, capsys) -> None:
    deck = tmp_path / "main.comm"
    deck.write_text(DECK)
    included = tmp_path / "included.comm"
    included.write_text(INCLUDED)
    checked = cli.main(["check", str(deck), "--unit", f"31={included}"])
    check_out = capsys.readouterr()
    ran = cli.main(["run", str(deck), "--unit", f"31={included}", "--quiet"])
    run_out = capsys.readouterr()
    assert ran in (0, 1, 2)
    assert (checked == 0) == (ran in (0, 1)), (check_out.err, run_out.err)
    if checked != 0:  # both refuse it, at the same place and for the same reason
        assert f"{deck}:2:1" in check_out.err and f"{deck}:2:1" in run_out.err
    assert included.read_text() == INCLUDED  # an input: never written
