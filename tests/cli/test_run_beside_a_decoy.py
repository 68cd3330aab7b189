"""Ressort runs from any folder, even one holding a Python package of its own.

``python -m ressort`` puts the current folder first on ``sys.path``, and so do the
processes of a parallel suite (``--jobs``): each runs ``python -m ressort run CASE`` in
the folder the suite was started from. When the import package was named ``engine``,
a folder with an ``engine/`` package of its own (the source tree of another project, or
an old checkout of this one) took its place and the run failed in every worker. Named
``ressort``, the package is found whatever ``engine/`` the folder holds; these runs
prove it with a decoy that fails loudly as soon as anything imports it.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

DECKS = Path(__file__).resolve().parents[2] / "decks"
DECOY = "raise ImportError('the decoy engine package was imported instead of Ressort')\n"


def _folder_with_a_decoy(tmp_path: Path) -> Path:
    folder = tmp_path / "elsewhere"
    (folder / "engine").mkdir(parents=True)
    (folder / "engine" / "__init__.py").write_text(DECOY, encoding="utf-8")
    (folder / "engine" / "__main__.py").write_text(DECOY, encoding="utf-8")
    return folder


def _ressort(folder: Path, *arguments: str) -> subprocess.CompletedProcess[str]:
    """``python -m ressort ARGUMENTS`` started in ``folder`` (first on its sys.path)."""
    return subprocess.run([sys.executable, "-m", "ressort", *arguments], cwd=folder,
                          capture_output=True, text=True, timeout=600)


def test_a_run_beside_a_decoy_engine_package_is_ressorts(tmp_path: Path) -> None:
    folder = _folder_with_a_decoy(tmp_path)
    done = _ressort(folder, "run", str(DECKS / "mass_spring_1dof.export"), "--json",
                    "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    record = json.loads(done.stdout)
    assert record["format"] == "ressort-run" and record["status"] == "ok"
    assert record["summary"]["comparisons"] > 0 and record["summary"]["nook"] == 0
    assert "decoy" not in done.stderr


def test_a_parallel_suite_beside_a_decoy_engine_package_is_ressorts(tmp_path: Path) -> None:
    """Each case's process starts in the decoy's folder too."""
    folder = _folder_with_a_decoy(tmp_path)
    cases = [str(DECKS / f"{name}.export") for name in ("mass_spring_1dof", "chain_2dof")]
    done = _ressort(folder, "run", *cases, "--jobs", "2", "--json",
                    "--out", str(tmp_path / "out"))
    assert done.returncode == 0, done.stderr
    record = json.loads(done.stdout)
    assert record["format"] == "ressort-suite"
    assert [run["status"] for run in record["runs"]] == ["ok", "ok"]
    assert all(run["summary"]["comparisons"] > 0 for run in record["runs"])
    assert "decoy" not in done.stderr


def test_a_parallel_suite_beside_a_decoy_ressort_package_is_ressorts(tmp_path: Path) -> None:
    """The ``ressort`` command keeps the current folder off ``sys.path``; so must the fork
    server it starts for ``--jobs`` (``python -P``), or a ``ressort/`` folder where the
    suite runs would be imported in its place in every case."""
    folder = _folder_with_a_decoy(tmp_path)
    (folder / "ressort").mkdir()
    for name in ("__init__.py", "__main__.py"):
        (folder / "ressort" / name).write_text(DECOY, encoding="utf-8")
    command = Path(sys.executable).with_name("ressort")
    cases = [str(DECKS / f"{name}.export") for name in ("mass_spring_1dof", "chain_2dof")]
    done = subprocess.run([str(command), "run", *cases, "--jobs", "2", "--json", "--out",
                           str(tmp_path / "out")], cwd=folder, capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    record = json.loads(done.stdout)
    assert [run["status"] for run in record["runs"]] == ["ok", "ok"]
    assert "decoy" not in done.stderr
