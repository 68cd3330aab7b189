"""Inputs that are not files a deck can use: devices, FIFOs, huge files, huge integers.

Each used to end in an internal error (exit 3), a multi-gigabyte MemoryError or a hang;
each is now a located user error (exit 2) found before anything is computed.
"""

from __future__ import annotations

import os
import shutil
import threading
from pathlib import Path

import pytest

from ressort.cli import main as cli
from ressort.host import inputs
from ressort.interpreter.pipeline import check_deck, run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"


def _finishes(function, seconds: float = 30.0):
    """Run ``function`` in a thread; fail (instead of hanging the suite) if it blocks."""
    outcome: dict = {}
    worker = threading.Thread(target=lambda: outcome.setdefault("value", function()),
                              daemon=True)
    worker.start()
    worker.join(seconds)
    assert not worker.is_alive(), "the read blocked"
    return outcome["value"]


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_a_device_as_deck_is_refused_at_once(device: str, capsys) -> None:
    if not os.path.exists(device):
        pytest.skip(f"{device} does not exist on this system")
    status = _finishes(lambda: cli.main(["check", device]))
    assert status == 2
    captured = capsys.readouterr()
    assert "E-IO" in captured.out + captured.err and "regular file" in captured.err


def test_a_fifo_as_deck_or_mesh_does_not_hang(tmp_path: Path) -> None:
    fifo = tmp_path / "deck.comm"
    os.mkfifo(fifo)
    checked = _finishes(lambda: check_deck(fifo))
    assert [d.code for d in checked.diagnostics] == ["E-IO"]
    assert "regular file" in checked.diagnostics[0].message
    deck = tmp_path / "case.comm"
    shutil.copy(DECKS / "mass_spring_1dof.comm", deck)
    mesh = tmp_path / "mesh.mail"
    os.mkfifo(mesh)
    result = _finishes(lambda: run_deck(deck, {20: mesh}, tmp_path / "case.h5"))
    assert result.status == "error"
    # found before anything runs: the check reads the deck's mesh
    (error,) = [d for d in [*result.check.diagnostics, *result.messages] if d.is_error]
    assert error.code == "E-MESH-IO" and "regular file" in error.message
    assert any("LIRE_MAILLAGE" in note for note in error.notes)


def test_a_device_as_mesh_is_a_located_error(tmp_path: Path) -> None:
    deck = tmp_path / "case.comm"
    shutil.copy(DECKS / "mass_spring_1dof.comm", deck)
    result = _finishes(lambda: run_deck(deck, {20: Path("/dev/zero")}, tmp_path / "case.h5"))
    assert result.status == "error"
    # found before anything runs: the check reads the deck's mesh
    (error,) = [d for d in [*result.check.diagnostics, *result.messages] if d.is_error]
    assert error.code == "E-MESH-IO" and "regular file" in error.message
    assert any("LIRE_MAILLAGE" in note and ":9:" in note for note in error.notes)


def test_a_file_beyond_the_cap_is_refused_without_reading_it_all(tmp_path: Path,
                                                                  monkeypatch) -> None:
    deck = tmp_path / "big.comm"
    deck.write_text("DEBUT()\n" + "x = 1\n" * 2000 + "FIN()\n")
    monkeypatch.setattr(inputs, "DECK_LIMIT", 1000)
    from ressort.syntax import source
    monkeypatch.setattr(source, "DECK_LIMIT", 1000)
    checked = check_deck(deck)
    assert [d.code for d in checked.diagnostics] == ["E-IO"]
    assert "larger than" in checked.diagnostics[0].message
    with pytest.raises(inputs.InputRefused):
        inputs.read_bounded(deck, 1000)
    assert inputs.read_bounded(deck, 10 ** 6) == deck.read_bytes()


@pytest.mark.parametrize("keyword, value", [
    ("NMAX_ITER", "10**30"), ("NMAX_ITER", "2**63"), ("PAS_ARCH", "2**63"),
    ("PAS_ARCH", "-2**64"),
])
def test_integers_beyond_what_the_kernel_holds_are_refused_by_check(
        tmp_path: Path, keyword: str, value: str) -> None:
    text = (DECKS / "sdnd111a.comm").read_text(encoding="utf-8")
    text = _set_keyword(text, keyword, value)
    deck = tmp_path / "deck.comm"
    deck.write_text(text, encoding="utf-8")
    found = [d for d in check_deck(deck).diagnostics if d.is_error]
    assert [d.code for d in found] == ["E-CATALOG-INT-RANGE"], found
    assert found[0].path.endswith(keyword) and found[0].span is not None


def test_an_integer_computed_at_run_time_is_range_checked_too(tmp_path: Path) -> None:
    text = _set_keyword((DECKS / "sdnd111a.comm").read_text(encoding="utf-8"),
                        "PAS_ARCH", "big()")
    deck = tmp_path / "deck.comm"
    deck.write_text("def big():\n    return 2 ** 63\n" + text, encoding="utf-8")
    result = run_deck(deck, {20: DECKS / "sdnd111a.mail"}, tmp_path / "deck.h5")
    assert result.status == "error"
    assert [d.code for d in result.messages if d.is_error] == ["E-CATALOG-INT-RANGE"]


def _set_keyword(text: str, keyword: str, value: str) -> str:
    """Give ``keyword`` the value ``value`` in the first DYNA_* call (added if absent)."""
    import re

    pattern = re.compile(rf"\b{keyword}\s*=\s*[^,)\n]+")
    if pattern.search(text):
        return pattern.sub(f"{keyword}={value}", text, count=1)
    if keyword == "PAS_ARCH":
        return re.sub(r"\bPAS\s*=", f"PAS_ARCH={value}, PAS=", text, count=1)
    raise AssertionError(f"{keyword} not in the deck")
