"""A run never destroys the user's files and never leaves a corrupted one: results that
are inputs, unwritable results, concurrent runs, same-named cases of a suite, a closed
standard output."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import pytest

from ressort.cli import main as cli
from ressort.host.run_lock import exclusive_writer

DECKS = Path(__file__).resolve().parents[2] / "decks"


def one_dof_export(folder: Path, *lines: str) -> Path:
    """The one-dof case (8 OK) copied to ``folder``, with extra .export lines."""
    for suffix in (".comm", ".mail"):
        shutil.copy(DECKS / f"mass_spring_1dof{suffix}", folder / f"case{suffix}")
    export = folder / "case.export"
    export.write_text("\n".join(["P time_limit 60", "F comm case.comm D 1",
                                 "F mail case.mail D 20", *lines]) + "\n")
    return export


@pytest.mark.parametrize("line, victim", [
    ("F resu case.comm R 8", "case.comm"),
    ("F mess case.comm R 6", "case.comm"),
    ("F resu case.mail R 8", "case.mail"),
    ("F mess ./case.mail R 6", "case.mail"),
    ("F rmed case.mail R 80", "case.mail"),
    ("F resu case.export R 8", "case.export"),
    ("F resu hardlink.comm R 8", "case.comm"),
])
def test_a_result_that_is_an_input_is_refused_before_any_file_is_opened(
        tmp_path: Path, capsys, line: str, victim: str) -> None:
    export = one_dof_export(tmp_path, line)
    os.link(tmp_path / "case.comm", tmp_path / "hardlink.comm")  # same inode, other name
    before = (tmp_path / victim).read_bytes()
    assert cli.main(["run", str(export), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "E-OUTPUT-IS-INPUT" in err and f"{export}:4:1" in err
    assert (tmp_path / victim).read_bytes() == before and before
    assert not (tmp_path / "case.h5").exists()


def test_a_dr_file_is_read_then_written_not_emptied(tmp_path: Path) -> None:
    export = one_dof_export(tmp_path, "F resu case.resu DR 8")
    (tmp_path / "case.resu").write_text("kept from the previous run\n")
    assert cli.main(["run", str(export), "--quiet"]) == 0
    text = (tmp_path / "case.resu").read_text()
    assert text.startswith("kept from the previous run\n") and "8 comparisons: 8 OK" in text


def test_two_results_in_one_file_are_refused(tmp_path: Path, capsys) -> None:
    export = one_dof_export(tmp_path, "F resu out.txt R 8", "F mess out.txt R 6")
    assert cli.main(["run", str(export), "--quiet"]) == 2
    assert "E-OUTPUT-CLASH" in capsys.readouterr().err
    assert not (tmp_path / "out.txt").exists()


def test_an_imprimed_unit_that_is_an_input_is_refused(tmp_path: Path, capsys) -> None:
    """--unit N=FILE has no direction: an IMPR_* writing to the deck is stopped there."""
    export = one_dof_export(tmp_path)
    deck = tmp_path / "case.comm"
    text = deck.read_text().replace("FIN()", "IMPR_RESU(UNITE=8, RESU=_F(RESULTAT=MODES))\nFIN()")
    deck.write_text(text)
    assert cli.main(["run", str(export), "--unit", f"8={deck}", "--quiet"]) == 2
    assert "E-OUTPUT-IS-INPUT" in capsys.readouterr().err
    assert deck.read_text() == text


@pytest.mark.parametrize("line", ["F resu missing/case.resu R 8", "F mess a_folder R 6"])
def test_an_unwritable_result_is_an_error_not_dropped(tmp_path: Path, capsys,
                                                      line: str) -> None:
    export = one_dof_export(tmp_path, line)
    (tmp_path / "a_folder").mkdir()
    assert cli.main(["run", str(export), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "E-IO" in err and f"{export}:4:1" in err
    assert not (tmp_path / "missing").exists() and not (tmp_path / "case.h5").exists()


def test_a_second_writer_of_the_same_results_file_is_refused(tmp_path: Path, capsys) -> None:
    export = one_dof_export(tmp_path, "F resu case.resu R 8")
    (tmp_path / "case.resu").write_text("the other run's report\n")
    with exclusive_writer(tmp_path / "case.h5"):  # another run holds the results file
        assert cli.main(["run", str(export), "--quiet"]) == 2
        assert "E-RESULTS-BUSY" in capsys.readouterr().err
        assert (tmp_path / "case.h5").read_bytes() == b""  # the holder's, untouched
        assert (tmp_path / "case.resu").read_text() == "the other run's report\n"
    assert not (tmp_path / "case.h5").exists()  # created by the holder, left empty: removed
    assert cli.main(["run", str(export), "--quiet"]) == 0  # the lock is gone with its holder
    assert not (tmp_path / "case.h5.lock").exists()  # no lock file: the lock is on the file


def _empty(path: Path) -> bool:
    """True until the run has written its results file (it is created, empty and locked,
    before the deck is read)."""
    return not (path.exists() and path.stat().st_size)


@pytest.mark.slow  # three process start-ups; the lock itself is tested in-process above
def test_two_processes_running_one_deck_at_once(tmp_path: Path) -> None:
    """Real concurrency: while a first run writes the file, a second run of the same deck
    is refused and touches nothing; the first one's file stays valid to its end."""
    deck = tmp_path / "endless.comm"
    deck.write_text("DEBUT()\nX = 1.\nfor i in range(10**12):\n    X = X + 1.\nFIN()\n")
    command = [sys.executable, "-m", "ressort", "run", str(deck), "--quiet"]
    first = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while _empty(tmp_path / "endless.h5") and time.monotonic() < deadline:
        time.sleep(0.1)  # the first run is in its loop once its results file exists
    second = subprocess.run(command, capture_output=True, text=True, timeout=120)
    assert second.returncode == 2 and "E-RESULTS-BUSY" in second.stderr, second.stderr
    assert f"process {first.pid}" in second.stderr
    first.send_signal(signal.SIGTERM)
    _, err = first.communicate(timeout=30)
    assert first.returncode == 143, err.decode()
    with h5py.File(tmp_path / "endless.h5", "r") as results:
        assert results.attrs["status"] == "interrupted"
    assert not (tmp_path / "endless.h5.lock").exists()


def test_same_named_cases_of_a_suite_get_their_own_results_file(tmp_path: Path,
                                                               capsys) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first, second = one_dof_export(tmp_path / "a"), one_dof_export(tmp_path / "b")
    out = tmp_path / "out"
    assert cli.main(["run", str(first), str(second), "--out", str(out), "--json"]) == 0
    files = [run["results_file"] for run in json.loads(capsys.readouterr().out)["runs"]]
    assert files == [str(out / "case.h5"), str(out / "case.2.h5")]
    for file in files:
        with h5py.File(file, "r") as results:
            assert results.attrs["status"] == "ok"
            assert results.attrs["deck_path"].startswith(str(tmp_path / ("a" if file ==
                                                                         files[0] else "b")))


def _broken_pipe_run(arguments: list[str]) -> tuple[int, str]:
    """Run ressort with a standard output whose reader has gone (``| head -0``)."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        process = subprocess.run([sys.executable, "-m", "ressort", *arguments], stdout=write_end,
                                 stderr=subprocess.PIPE, timeout=120)
    finally:
        os.close(write_end)
    return process.returncode, process.stderr.decode()


@pytest.mark.parametrize("flags", [[], ["--json"]])
def test_a_closed_stdout_never_stops_a_run(tmp_path: Path, flags: list[str]) -> None:
    export = one_dof_export(tmp_path, "F resu case.resu R 8")
    status, err = _broken_pipe_run(["run", str(export), *flags])
    assert status == 0, err
    assert "Traceback" not in err and "BrokenPipe" not in err and "internal error" not in err
    with h5py.File(tmp_path / "case.h5", "r") as results:
        assert results.attrs["status"] == "ok" and len(results["tests/verdict"]) == 8
    assert "8 comparisons: 8 OK" in (tmp_path / "case.resu").read_text()


def test_check_json_into_a_closed_pipe(tmp_path: Path) -> None:
    decks = [str(DECKS / "sdnd111a.comm"), str(DECKS / "chain_2dof.comm")]
    status, err = _broken_pipe_run(["check", "--json", *decks])
    assert status == 0, err
    assert "Traceback" not in err and "BrokenPipe" not in err
