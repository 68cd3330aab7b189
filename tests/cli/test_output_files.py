"""Every file a run writes is resolved once, compared with every input and every other
output of the run or the suite, and locked as a file — whatever way it was attached
(.export, --mesh, --unit, --junit, --out, a suite serial or in parallel)."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import h5py
import pytest

from ressort.cli import main as cli
from ressort.host.run_lock import exclusive_writer

DECKS = Path(__file__).resolve().parents[2] / "decks"
PRINT_MODES = "IMPR_RESU(UNITE=31, RESU=_F(RESULTAT=MODES))\nFIN()"


def one_dof(folder: Path, *lines: str, deck_end: str | None = None) -> Path:
    """The one-dof case (8 OK) in ``folder``, its .export with extra lines."""
    folder.mkdir(parents=True, exist_ok=True)
    for suffix in (".comm", ".mail"):
        shutil.copy(DECKS / f"mass_spring_1dof{suffix}", folder / f"case{suffix}")
    if deck_end is not None:
        deck = folder / "case.comm"
        deck.write_text(deck.read_text().replace("FIN()", deck_end))
    export = folder / "case.export"
    export.write_text("\n".join(["F comm case.comm D 1", "F mail case.mail D 20", *lines])
                      + "\n")
    return export


def test_a_mesh_named_like_the_old_lock_file_is_only_read(tmp_path: Path) -> None:
    one_dof(tmp_path)
    mesh = tmp_path / "case.h5.lock"
    shutil.copy(tmp_path / "case.mail", mesh)
    before = mesh.read_bytes()
    assert cli.main(["run", str(tmp_path / "case.comm"), "--mesh", str(mesh), "--quiet"]) == 0
    assert mesh.read_bytes() == before


def test_a_data_file_named_like_the_old_lock_file_is_kept(tmp_path: Path) -> None:
    export = one_dof(tmp_path, "F libr case.h5.lock D 31")
    (tmp_path / "case.h5.lock").write_text("the user's data\n")
    assert cli.main(["run", str(export), "--quiet"]) == 0
    assert (tmp_path / "case.h5.lock").read_text() == "the user's data\n"


def test_a_symlink_where_a_lock_file_was_is_never_written_through(tmp_path: Path) -> None:
    one_dof(tmp_path)
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "case.h5.lock").symlink_to(victim)
    assert cli.main(["run", str(tmp_path / "case.comm"), "--out", str(out), "--quiet"]) == 0
    assert victim.read_text() == "precious\n"


def test_a_results_file_that_is_a_symlink_is_refused(tmp_path: Path, capsys) -> None:
    one_dof(tmp_path)
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    (tmp_path / "case.h5").symlink_to(victim)
    assert cli.main(["run", str(tmp_path / "case.comm"), "--quiet"]) == 2
    assert "E-OUTPUT-SYMLINK" in capsys.readouterr().err
    assert victim.read_text() == "precious\n"


@pytest.mark.parametrize("jobs", [[], ["--jobs", "2"]])
@pytest.mark.parametrize("target", ["a/case.mail", "a/case.export", "a/case.h5"])
def test_a_junit_report_that_is_a_file_of_a_case_is_refused(tmp_path: Path, capsys,
                                                            jobs: list[str], target: str) -> None:
    first, second = one_dof(tmp_path / "a"), one_dof(tmp_path / "b")
    victim = tmp_path / target
    existed = victim.exists()
    before = victim.read_bytes() if existed else None
    status = cli.main(["run", str(first), str(second), *jobs, "--junit", str(victim),
                       "--quiet"])
    assert status == 2
    assert "E-OUTPUT-IS-INPUT" in capsys.readouterr().err
    assert (victim.read_bytes() if existed else victim.exists()) == (before if existed
                                                                     else False)


def test_an_existing_unit_file_is_an_input_never_written(tmp_path: Path, capsys) -> None:
    one_dof(tmp_path, deck_end=PRINT_MODES)
    data = tmp_path / "data.dat"
    data.write_text("1. 2.\n3. 4.\n")
    assert cli.main(["run", str(tmp_path / "case.comm"), "--unit", f"31={data}",
                     "--quiet"]) == 2
    assert "E-OUTPUT-IS-INPUT" in capsys.readouterr().err
    assert data.read_text() == "1. 2.\n3. 4.\n"


def test_a_new_unit_file_is_a_result_of_the_run(tmp_path: Path) -> None:
    one_dof(tmp_path, deck_end=PRINT_MODES)
    printed = tmp_path / "modes.txt"
    assert cli.main(["run", str(tmp_path / "case.comm"), "--unit", f"31={printed}",
                     "--quiet"]) == 0
    assert "MODES" in printed.read_text() or printed.stat().st_size > 0


def test_a_unit_file_that_is_the_results_file_is_refused(tmp_path: Path, capsys) -> None:
    one_dof(tmp_path, deck_end=PRINT_MODES)
    assert cli.main(["run", str(tmp_path / "case.comm"), "--unit",
                     f"31={tmp_path / 'case.h5'}", "--quiet"]) == 2
    assert "E-OUTPUT-CLASH" in capsys.readouterr().err


def _results_files(capsys) -> list[str]:
    return [run["results_file"] for run in json.loads(capsys.readouterr().out)["runs"]]


def test_one_deck_spelled_two_ways_in_a_serial_suite_gets_two_results(tmp_path: Path,
                                                                      capsys) -> None:
    one_dof(tmp_path)
    (tmp_path / "sub").mkdir()
    (tmp_path / "link").symlink_to(tmp_path, target_is_directory=True)
    spellings = [tmp_path / "sub" / ".." / "case.comm", tmp_path / "case.comm",
                 tmp_path / "link" / "case.comm"]
    assert cli.main(["run", *map(str, spellings), "--json"]) == 0
    files = _results_files(capsys)
    real = {os.path.realpath(f) for f in files}
    assert len(real) == 3  # three runs, three files: none lost
    for file in files:
        with h5py.File(file, "r") as results:
            assert results.attrs["status"] == "ok" and len(results["tests/verdict"]) == 8


def test_a_second_run_through_a_hard_link_is_refused(tmp_path: Path, capsys) -> None:
    one_dof(tmp_path / "a")
    one_dof(tmp_path / "b")
    with exclusive_writer(tmp_path / "a" / "case.h5"):  # a first run writes a/case.h5
        os.link(tmp_path / "a" / "case.h5", tmp_path / "b" / "case.h5")
        assert cli.main(["run", str(tmp_path / "b" / "case.comm"), "--quiet"]) == 2
        assert "E-RESULTS-BUSY" in capsys.readouterr().err


@pytest.mark.parametrize("jobs", [[], ["--jobs", "2"]])
def test_cases_of_a_suite_sharing_a_result_file_are_refused(tmp_path: Path, capsys,
                                                            jobs: list[str]) -> None:
    """One rule, serial or parallel: no case writes another case's file; nothing runs."""
    shared = tmp_path / "shared.resu"
    first = one_dof(tmp_path / "a", f"F resu {shared} R 8")
    second = one_dof(tmp_path / "b", f"F resu {shared} R 8")
    shared.write_text("kept\n")
    assert cli.main(["run", str(first), str(second), *jobs, "--quiet"]) == 2
    assert "E-OUTPUT-CLASH" in capsys.readouterr().err
    assert shared.read_text() == "kept\n"
    assert not (tmp_path / "a" / "case.h5").exists()


def test_a_case_writing_another_cases_input_is_refused(tmp_path: Path, capsys) -> None:
    first = one_dof(tmp_path / "a")
    second = one_dof(tmp_path / "b", f"F resu {tmp_path / 'a' / 'case.mail'} R 8")
    before = (tmp_path / "a" / "case.mail").read_bytes()
    assert cli.main(["run", str(first), str(second), "--quiet"]) == 2
    assert "E-OUTPUT-IS-INPUT" in capsys.readouterr().err
    assert (tmp_path / "a" / "case.mail").read_bytes() == before


def test_two_result_files_on_one_unit_are_refused(tmp_path: Path, capsys) -> None:
    export = one_dof(tmp_path, "F resu one.resu R 8", "F resu two.resu R 8")
    assert cli.main(["run", str(export), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "E-EXPORT-DUPLICATE-UNIT" in err and f"{export}:4:1" in err


@pytest.mark.parametrize("value", ["nan", "-5", "inf"])
def test_a_time_limit_that_is_not_a_duration_is_an_error(tmp_path: Path, capsys,
                                                         value: str) -> None:
    export = one_dof(tmp_path, f"P time_limit {value}")
    assert cli.main(["run", str(export), "--quiet"]) == 2
    assert "E-EXPORT-BAD-LINE" in capsys.readouterr().err
