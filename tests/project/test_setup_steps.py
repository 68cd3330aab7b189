"""The newcomer's first hour: ``make run`` says what each step does and how long it
took, runs the seed case before building what only later runs need, and the project's
metadata is in the form setuptools keeps accepting."""

from __future__ import annotations

import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _dry_run(target: str) -> list[str]:
    """The commands ``make TARGET`` would run on a fresh clone (every step forced)."""
    if shutil.which("make") is None:
        pytest.skip("make is not installed")
    done = subprocess.run(["make", "-n", "-B", target], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def test_every_step_of_make_run_says_what_it_does_and_how_long_it_took():
    lines = _dry_run("run")
    work = [i for i, line in enumerate(lines)
            if any(w in line for w in ("pip install", "/ressort ", "python -m", "-m venv"))]
    assert len(work) >= 5  # venv, pip, install, the seed, the warm-ups and AOT build
    for i in work:  # announced on the line before, and timed in its own line
        assert lines[i].startswith("start=") and "done in" in lines[i], lines[i]
        assert lines[i - 1].startswith("printf '==> %s\\n'"), lines[i]


def test_make_run_runs_the_seed_case_before_the_ahead_of_time_build():
    lines = "\n".join(_dry_run("run"))
    seed = lines.index("ressort run decks/sdnd111a.export")
    assert seed < lines.index("ressort.numerics.aot_build")
    assert seed < lines.index("ressort.numerics.warm_up")  # the warm-ups: after it too
    assert "[test" not in lines[:seed]  # the test tools are not installed for a run


def test_the_license_is_an_spdx_expression():
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "GPL-3.0-or-later"  # a string, not the {text=...} table
