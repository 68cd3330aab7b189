"""The decks shipped in decks/ run clean in a parallel suite, and print no warning a user
cannot interpret: each one that a clean run gives says why it is expected there."""

from __future__ import annotations

import json

from support.decks import DECKS, copied_case

from ressort.cli.main import main
from ressort.cli.report import LENIENCIES

#: how a warning of a clean run says why it is expected (its message or its hint); the
#: leniencies of the reference (docs/dialects.md) say what the reference did instead
EXPLAINED = ("expected", "as the reference code did")


def _explained(diagnostic: dict) -> bool:
    text = f"{diagnostic['message']} {diagnostic['hint'] or ''}"
    return any(words in text for words in EXPLAINED)


def test_every_shipped_deck_runs_clean_and_explains_its_warnings(tmp_path, capsys):
    cases = [str(copied_case(p, tmp_path / "cases")) for p in sorted(DECKS.glob("*.export"))]
    assert main(["run", *cases, "--jobs", "2", "--json", "--out", str(tmp_path)]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["exit_status"] == 0 and record["totals"]["cases"] == len(cases)
    assert record["totals"]["by_status"] == {"ok": len(cases)}
    unexplained = [(run["case"], d["code"], d["message"]) for run in record["runs"]
                   for d in run["diagnostics"] if d["severity"] == "warning"
                   and d["code"] not in LENIENCIES and not _explained(d)]
    assert unexplained == []
