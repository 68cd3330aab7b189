"""A suite in parallel starts its longest cases first, as their last runs took: the
order (``longest_first``), the file the durations are kept in, and a real suite."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from ressort.cli import durations
from ressort.cli.main import main

LINE = """DEBUT()
LINE = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))
TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA={x}, VALE_CALC={calc}))
FIN()
"""


@pytest.fixture
def kept(tmp_path, monkeypatch) -> Path:
    path = tmp_path / "cache" / "durations.json"
    monkeypatch.setenv(durations.FILE_VARIABLE, str(path))
    return path


def test_cases_never_run_come_first_then_the_longest(tmp_path):
    cases = [tmp_path / name for name in ("a", "b", "c", "d", "e")]
    known = {durations.case_key(tmp_path / "b"): 1.0, durations.case_key(tmp_path / "c"): 5.0,
             durations.case_key(tmp_path / "e"): 1.0}
    order = durations.longest_first(cases, lambda case: case, known)
    assert [case.name for case in order] == ["a", "d", "c", "b", "e"]


def test_one_case_spelt_two_ways_is_one_entry(tmp_path):
    (tmp_path / "sub").mkdir()
    assert durations.case_key(tmp_path / "sub" / ".." / "a.export") == \
        durations.case_key(tmp_path / "a.export")


def test_recorded_durations_come_back_the_newest_kept(kept, monkeypatch):
    monkeypatch.setattr(durations, "LIMIT", 3)
    durations.record([("/x/a", 1.5), ("/x/b", 2.0)])
    durations.record([("/x/c", 0.5), ("/x/a", 3.0)])  # a is now the newest
    assert durations.recorded() == {"/x/b": 2.0, "/x/c": 0.5, "/x/a": 3.0}
    durations.record([("/x/d", 4.0)])  # beyond LIMIT: the oldest (b) goes
    assert durations.recorded() == {"/x/c": 0.5, "/x/a": 3.0, "/x/d": 4.0}
    assert not [p for p in kept.parent.iterdir() if p != kept]  # no temporary left


@pytest.mark.parametrize("text", ["{not json", "[1, 2]", '{"/x/a": "long", "/x/b": -1}'])
def test_a_damaged_file_is_no_durations(kept, text):
    kept.parent.mkdir()
    kept.write_text(text)
    assert durations.recorded() == {}
    durations.record([("/x/a", 1.0)])  # and is replaced
    assert json.loads(kept.read_text()) == {"/x/a": 1.0}


def test_an_empty_variable_keeps_no_durations(tmp_path, monkeypatch):
    monkeypatch.setenv(durations.FILE_VARIABLE, "")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    durations.record([("/x/a", 1.0)])
    assert durations.recorded() == {} and not list(tmp_path.iterdir())


def test_a_place_that_cannot_be_written_is_no_error(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("")  # a folder cannot be made under a file, even by root
    monkeypatch.setenv(durations.FILE_VARIABLE, str(blocker / "cache" / "durations.json"))
    durations.record([("/x/a", 1.0)])
    assert durations.recorded() == {}
    monkeypatch.delenv(durations.FILE_VARIABLE)
    monkeypatch.setenv("XDG_CACHE_HOME", str(blocker))  # nor the user's cache folder
    assert durations.durations_file() is None


def test_a_suite_records_its_cases_and_the_next_one_starts_the_longest_first(
        tmp_path, kept, capsys):
    decks = []
    for index in range(3):
        deck = tmp_path / f"case{index}.comm"
        deck.write_text(LINE.format(x=float(index), calc=1. + 2. * index))
        decks.append(str(deck))
    assert main(["run", *decks, "--out", str(tmp_path / "serial")]) == 0
    assert set(durations.recorded()) == {durations.case_key(deck) for deck in decks}
    # as if case2 had taken the longest and case0 the shortest
    kept.write_text(json.dumps({durations.case_key(decks[0]): 0.1,
                                durations.case_key(decks[1]): 0.5,
                                durations.case_key(decks[2]): 2.0}))
    capsys.readouterr()
    assert main(["run", *decks, "--jobs", "1", "--out", str(tmp_path / "parallel")]) == 0
    out = capsys.readouterr().out
    started = re.findall(r"^\[\d/3\].*(case\d)\.comm$", out, re.MULTILINE)  # as they end
    assert started == ["case2", "case1", "case0"]
    table = out.split("suite:")[1]
    assert [line.split("case")[-1][0] for line in table.splitlines() if ".comm" in line] == \
        ["0", "1", "2"]  # the report keeps the order given
    assert all(seconds < 2.0 for seconds in durations.recorded().values())  # updated
