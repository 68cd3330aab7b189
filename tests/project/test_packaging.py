"""Every Python package of the engine is listed in pyproject.toml: a plain
``pip install .`` (not editable) ships exactly those, so a package left out would be
missing from a user's install while every test run from the tree still passed."""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_engine_package_is_shipped() -> None:
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
                 ["packages"])
    found = {".".join(("ressort", *init.parent.relative_to(ROOT / "engine").parts))
             for init in (ROOT / "engine").rglob("__init__.py")
             if "__pycache__" not in init.parts}
    assert found - listed == set()
    assert "ressort.grammar" in listed  # the grammar folder, mapped by package-dir
