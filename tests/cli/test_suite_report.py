"""The report of a suite: a totals line, labelled columns, one way of writing paths,
each case's results file; its JSON record with the exit status and the totals."""

from __future__ import annotations

import json
import os
from pathlib import Path

from ressort.cli import report
from ressort.cli.main import main

LINE = """\
DEBUT()
LINE = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))
TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA=5., VALE_CALC={calc}))
FIN()
"""


def _suite(folder: Path) -> list[str]:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "ok.comm").write_text(LINE.format(calc=11.))
    (folder / "nook.comm").write_text(LINE.format(calc=12.))
    (folder / "broken.comm").write_text("DEBUT()\nx = 1 +\nFIN()\n")
    return ["cases/ok.comm", "cases/nook.comm", "cases/broken.comm"]


def _table(out: str) -> list[str]:
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("suite: "))
    return lines[start:]


def test_the_suite_table_has_totals_columns_and_results_paths(tmp_path, monkeypatch,
                                                              capsys):
    monkeypatch.chdir(tmp_path)
    cases = _suite(tmp_path / "cases")
    for extra in ([], ["--jobs", "2"]):  # one after the other, and in parallel: one table
        assert main(["run", *cases, "--out", "results", *extra]) == 2
        table = _table(capsys.readouterr().out)
        assert table[0].startswith("suite: 3 cases: 1 OK, 1 NOOK, 1 ERROR; tests: 1 OK, "
                                   "1 NOOK; ")
        assert table[1].split() == ["STATUS", "TESTS", "TIME", "CASE", "RESULTS"]
        rows = [line.split() for line in table[2:5]]
        assert [row[0] for row in rows] == ["OK", "NOOK", "ERROR"]
        assert rows[0][1:3] == ["1/1", "OK"] and rows[1][1:3] == ["0/1", "OK"]
        assert rows[2][1] == "-" and "0/0" not in table[4]  # an error tested nothing
        # the cases as relative paths, as given; the results files written the same way
        assert [row[-2:] for row in rows] == [["cases/ok.comm", "results/ok.h5"],
                                              ["cases/nook.comm", "results/nook.h5"],
                                              ["cases/broken.comm", "-"]]


def test_the_suite_json_carries_the_exit_status_and_the_totals(tmp_path, monkeypatch,
                                                               capsys):
    monkeypatch.chdir(tmp_path)
    cases = _suite(tmp_path / "cases")
    for extra in ([], ["--jobs", "2"]):
        assert main(["run", *cases, "--out", "results", "--json", *extra]) == 2
        record = json.loads(capsys.readouterr().out)
        assert record["format"] == "ressort-suite" and record["exit_status"] == 2
        assert record["totals"] == {"cases": 3, "by_status": {"ok": 1, "nook": 1, "error": 1},
                                    "tests": {"comparisons": 2, "ok": 1, "nook": 1}}
        assert [r["case"] for r in record["runs"]] == cases
        assert record["runs"][0]["results_file"] == str(tmp_path / "results" / "ok.h5")


def test_a_single_comm_run_gives_an_absolute_results_file(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    _suite(tmp_path / "cases")
    assert main(["run", "cases/ok.comm", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["results_file"] == str(tmp_path / "cases" / "ok.h5")
    assert os.path.isabs(record["results_file"])


def test_a_time_limit_row_says_how_far_the_case_came():
    run = {"status": "time-limit", "deck": "d.comm", "seconds": 3.0, "results_file": None,
           "summary": {"comparisons": 3, "ok": 3, "nook": 0}}
    status, tests, _, _, results = report.suite_row_cells(run)
    assert (status, tests, results) == ("TIME-LIMIT", "3/3 OK so far", "-")
    stopped_early = {**run, "summary": {"comparisons": 0, "ok": 0, "nook": 0}}
    assert report.suite_row_cells(stopped_early)[1] == "-"
    untested = {**stopped_early, "status": "ok"}
    assert report.suite_row_cells(untested)[1] == "none"
