"""The command line: exit statuses, compiler-like diagnostics, JSON, JUnit, units."""

from __future__ import annotations

import json
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import pytest

from ressort.cli import main as cli
from ressort.commands import IMPLEMENTATIONS, load_all

DECKS = Path(__file__).resolve().parents[2] / "decks"


def one_dof_case(folder: Path, replace: dict[str, str] | None = None) -> Path:
    """A copy of the one-dof deck (and its mesh) in ``folder``, optionally edited."""
    text = (DECKS / "mass_spring_1dof.comm").read_text()
    for old, new in (replace or {}).items():
        assert old in text
        text = text.replace(old, new)
    deck = folder / "case.comm"
    deck.write_text(text)
    shutil.copy(DECKS / "mass_spring_1dof.mail", folder / "case.mail")
    return deck


def test_ok_deck_exits_0_and_writes_results(tmp_path: Path, capsys) -> None:
    deck = one_dof_case(tmp_path)
    assert cli.main(["run", str(deck), "--out", str(tmp_path / "out")]) == 0
    output = capsys.readouterr().out
    assert "MODE_ITER_SIMULT" in output and "8 OK, 0 NOOK" in output
    with h5py.File(tmp_path / "out" / "case.h5", "r") as results:
        assert results.attrs["status"] == "ok"
        assert results["concepts/MODES"].attrs["type"] == "mode_meca"


def test_nook_exits_1(tmp_path: Path, capsys) -> None:
    deck = one_dof_case(tmp_path, {"VALE_CALC=2.,": "VALE_CALC=2.1,"})
    assert cli.main(["run", str(deck)]) == 1
    assert "NOOK" in capsys.readouterr().out
    with h5py.File(tmp_path / "case.h5", "r") as results:
        assert results.attrs["status"] == "nook"


def test_syntax_error_exits_2_with_location_caret_and_words(tmp_path: Path, capsys) -> None:
    deck = one_dof_case(tmp_path, {"k = 800.": "k = (800."})
    assert cli.main(["run", str(deck)]) == 2
    err = capsys.readouterr().err
    assert f"{deck}:" in err and "^" in err
    assert "E-SYNTAX" in err


def test_catalog_errors_exit_2_all_in_one_pass(tmp_path: Path, capsys) -> None:
    deck = one_dof_case(tmp_path, {"NMAX_FREQ=1": "NMAX_FREQS=1",
                                   "MODELISATION='DIS_T'": "MODELISATION='DIS_X'"})
    assert cli.main(["run", str(deck)]) == 2
    err = capsys.readouterr().err
    assert "NMAX_FREQS" in err and "DIS_X" in err
    assert "did you mean" in err.lower()
    assert not (tmp_path / "case.h5").exists()  # nothing ran


def test_runtime_error_exits_2_and_keeps_results(tmp_path: Path, capsys) -> None:
    # a node name the text does not spell (a literal one is found before the run starts)
    deck = one_dof_case(tmp_path, {"NOEUD='N1', DY=0.": "NOEUD='N' + '9', DY=0."})
    assert cli.main(["run", str(deck)]) == 2
    err = capsys.readouterr().err
    assert "N9" in err and "case.comm:" in err
    with h5py.File(tmp_path / "case.h5", "r") as results:
        assert results.attrs["status"] == "error"
        assert "MESH" in results["concepts"]  # what ran before the error is kept


def test_missing_mesh_unit_is_a_user_error(tmp_path: Path, capsys) -> None:
    deck = one_dof_case(tmp_path)
    (tmp_path / "case.mail").unlink()
    assert cli.main(["run", str(deck)]) == 2
    assert "unit 20" in capsys.readouterr().err


def test_mesh_and_unit_options(tmp_path: Path) -> None:
    deck = one_dof_case(tmp_path)
    mesh = tmp_path / "case.mail"
    moved = tmp_path / "elsewhere.mail"
    mesh.rename(moved)
    assert cli.main(["run", str(deck), "--mesh", str(moved), "--quiet"]) == 0
    assert cli.main(["run", str(deck), "--unit", f"20={moved}", "--quiet"]) == 0
    assert cli.main(["run", str(deck), "--unit", "twenty"]) == 2


def test_internal_error_exits_3_without_traceback(tmp_path: Path, capsys, monkeypatch) -> None:
    load_all()

    def broken(args, ctx):
        raise ZeroDivisionError("boom")

    monkeypatch.setitem(IMPLEMENTATIONS, "MODE_ITER_SIMULT", broken)
    deck = one_dof_case(tmp_path)
    assert cli.main(["run", str(deck)]) == 3
    err = capsys.readouterr().err
    assert "internal error" in err and "Traceback" not in err


def test_run_json_report(tmp_path: Path, capsys) -> None:
    deck = one_dof_case(tmp_path)
    assert cli.main(["run", str(deck), "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["status"] == "ok"
    assert record["summary"] == {"comparisons": 8, "ok": 8, "nook": 0}
    assert any(c["name"] == "MODE_ITER_SIMULT" for c in record["commands"])
    assert record["results_file"].endswith("case.h5")


def test_junit_report(tmp_path: Path) -> None:
    deck = one_dof_case(tmp_path, {"VALE_CALC=2.,": "VALE_CALC=2.1,"})
    junit = tmp_path / "report.xml"
    assert cli.main(["run", str(deck), "--junit", str(junit), "--quiet"]) == 1
    suite = ET.parse(junit).getroot().find("testsuite")
    assert suite.get("tests") == "8" and suite.get("failures") == "1"


def test_check_json_one_record_per_file(tmp_path: Path, capsys) -> None:
    good = one_dof_case(tmp_path)
    bad = tmp_path / "bad.comm"
    bad.write_text("DEBUT()\nX = LIRE_MAILLAGE(UNITE=20\nFIN()\n")
    assert cli.main(["check", "--json", str(good), str(bad)]) == 2
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["ok"] for r in records] == [True, False]
    diagnostic = records[1]["diagnostics"][0]
    assert diagnostic["code"].startswith("E-SYNTAX") and diagnostic["line"] >= 2


def test_check_syntax_only_ignores_catalog(tmp_path: Path) -> None:
    deck = tmp_path / "unknown.comm"
    deck.write_text("NOT_A_COMMAND(X=1)\n")
    assert cli.main(["check", "--syntax-only", str(deck)]) == 0
    assert cli.main(["check", str(deck)]) == 2


def test_export_file_finds_comm_and_mesh(tmp_path: Path) -> None:
    for suffix in (".comm", ".mail", ".export"):
        shutil.copy(DECKS / f"chain_2dof{suffix}", tmp_path / f"chain_2dof{suffix}")
    assert cli.main(["run", str(tmp_path / "chain_2dof.export"), "--quiet"]) == 0
    assert (tmp_path / "chain_2dof.h5").exists()


@pytest.mark.parametrize("argv", [["--help"], ["run", "--help"], ["check", "--help"]])
def test_help_documents_exit_statuses(argv: list[str], capsys) -> None:
    with pytest.raises(SystemExit) as stop:
        cli.main(argv)
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert "exit status" in out
    assert ("NOOK" in out) == (argv[0] != "check")  # check runs no test: no NOOK


def test_dialect_modern_refuses_old_syntax_that_auto_rewrites(capsys) -> None:
    old = DECKS / "sdnd111_2002.comm"
    assert cli.main(["check", str(old)]) == 0
    assert "I-DIALECT" not in capsys.readouterr().err  # notes only with --verbose
    assert cli.main(["check", "--verbose", str(old)]) == 0
    assert "I-DIALECT" in capsys.readouterr().err
    assert cli.main(["check", "--dialect", "modern", str(old)]) == 2
    assert "E-DIALECT-OLD" in capsys.readouterr().err


def test_progress_line_is_throttled_and_erased(monkeypatch) -> None:
    import io

    from ressort.cli.run import Progress

    screen = io.StringIO()
    monkeypatch.setattr(cli.sys, "stderr", screen)
    progress = Progress()
    progress.update(10, 100, 0.1, elapsed=0.1)  # too early: nothing shown
    assert screen.getvalue() == ""
    progress.update(50, 100, 0.5, elapsed=1.0)
    assert "50.0 %" in screen.getvalue() and "ETA 1.0 s" in screen.getvalue()
    progress.update(60, 100, 0.6, elapsed=1.1)  # within 0.2 s of the last one: skipped
    assert "60.0 %" not in screen.getvalue()
    progress.clear()
    assert screen.getvalue().endswith("\r\033[K")


def _broken_cases():
    """The catalog suite's mistakes, less the one that is valid older syntax: COULOMB
    without FROTTEMENT is how decks before 2011 asked for friction, and the dialect rule
    'choc-frottement' rewrites it (tests/dialects/test_dialects_rules.py)."""
    from catalog.test_catalog_static import CASES

    return [case for case in CASES if case[0] != "keyword-of-inactive-block"]


@pytest.mark.parametrize("case", _broken_cases(), ids=[c[0] for c in _broken_cases()])
def test_broken_decks_exit_2_before_any_computation(case, tmp_path: Path, capsys) -> None:
    """Each deliberate mistake of the catalog suite, through `ressort run`: status 2, the
    code, file:line:col and a caret on standard error, and no results file at all."""
    from catalog.test_catalog_static import mutate

    _, old, new, code, *_ = case
    deck = tmp_path / "broken.comm"
    deck.write_text(mutate(old, new))
    status = cli.main(["run", str(deck), "--mesh", str(DECKS / "sdnd111a.mail")])
    err = capsys.readouterr().err
    assert status == 2
    assert f"[{code}]" in err and f"{deck}:" in err and "^" in err
    assert not (tmp_path / "broken.h5").exists()


def test_unwritable_outputs_are_user_errors(tmp_path: Path, capsys) -> None:
    deck = one_dof_case(tmp_path)
    a_file = tmp_path / "occupied"
    a_file.write_text("")
    assert cli.main(["run", str(deck), "--out", str(a_file)]) == 2
    assert "E-IO" in capsys.readouterr().err
    assert cli.main(["run", str(deck), "--junit", str(tmp_path), "--quiet"]) == 2
    assert "E-IO" in capsys.readouterr().err
    assert cli.main(["run", str(deck), "--out", str(a_file), "--json"]) == 2
    assert json.loads(capsys.readouterr().out)["diagnostics"][0]["code"] == "E-IO"


def test_run_time_errors_point_at_the_keyword(tmp_path: Path, capsys) -> None:
    deck = one_dof_case(tmp_path, {"NOEUD='N1', DY=0.": "NOEUD='N9', DY=0."})
    assert cli.main(["run", str(deck), "--quiet"]) == 2
    err = capsys.readouterr().err
    line = next(n for n, text in enumerate(deck.read_text().splitlines(), 1) if "'N9'" in text)
    col = deck.read_text().splitlines()[line - 1].index("'N9'") + 1
    assert f"{deck}:{line}:{col}:" in err


def test_export_result_files_get_the_messages_and_the_test_report(tmp_path: Path) -> None:
    """`F mess ... R 6` and `F resu ... R 8` in the .export: written as the reference code
    writes them (commands and messages; the TEST_RESU report), fresh on every run."""
    deck = one_dof_case(tmp_path, {"VALE_CALC=2.,": "VALE_CALC=2.1,"})
    (tmp_path / "case.resu").write_text("left over from an earlier run\n")
    (tmp_path / "out").mkdir()  # a result's folder must exist (E-IO otherwise)
    export = tmp_path / "case.export"
    export.write_text("P time_limit 60\nF comm case.comm D 1\nF mail case.mail D 20\n"
                      "F mess out/case.mess R 6\nF resu case.resu R 8\n")
    assert deck.exists()
    assert cli.main(["run", str(export), "--quiet"]) == 1
    resu = (tmp_path / "case.resu").read_text()
    assert "left over" not in resu
    assert resu.count("NOOK") >= 2 and "8 comparisons: 7 OK, 1 NOOK" in resu
    mess = (tmp_path / "out" / "case.mess").read_text()
    assert "MODE_ITER_SIMULT" in mess and mess.rstrip().endswith("NOOK")


def test_a_suite_of_decks_reports_each_and_exits_with_the_worst(tmp_path: Path,
                                                                capsys) -> None:
    good_dir, bad_dir = tmp_path / "good", tmp_path / "bad"
    good_dir.mkdir()
    bad_dir.mkdir()
    good = one_dof_case(good_dir)
    bad = one_dof_case(bad_dir, {"VALE_CALC=2.,": "VALE_CALC=2.1,"})
    junit = tmp_path / "suite.xml"
    assert cli.main(["run", str(good), str(bad), "--quiet", "--junit", str(junit)]) == 1
    out = capsys.readouterr().out
    assert "suite:" in out and "8/8 OK" in out and "7/8 OK" in out
    suites = ET.parse(junit).getroot().findall("testsuite")
    assert [s.get("failures") for s in suites] == ["0", "1"]
    assert cli.main(["run", str(good), str(bad), "--json"]) == 1
    record = json.loads(capsys.readouterr().out)
    assert record["format"] == "ressort-suite" and len(record["runs"]) == 2
    assert cli.main(["run", str(good), str(bad), "--mesh", "x.mail"]) == 2
