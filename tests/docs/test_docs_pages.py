"""The docs pages of authoring: the obstacle drawing is current and computed by the
engine, the pages exist and are linked from the README."""

from __future__ import annotations

import importlib.util
import re
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


def _drawing_module():
    spec = importlib.util.spec_from_file_location("obstacle_geometry",
                                                  DOCS / "figures" / "obstacle_geometry.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_obstacle_drawing_is_the_one_the_script_makes():
    drawn = _drawing_module().draw()
    assert drawn == (DOCS / "figures" / "obstacle_geometry.svg").read_text(encoding="utf-8")
    root = ET.fromstring(drawn)  # well-formed SVG
    texts = [t.text for t in root.iter("{http://www.w3.org/2000/svg}text")]
    # the distances are the engine's: PLAN_Y with JEU=1 and y1=0.55 gives 0.45
    assert "d = JEU − |y1| = 0.45" in texts and "d = 0.75" in texts
    assert "local z = −X" in texts and "local x = Z" in texts  # NORM_OBST=(0,0,1)


def test_the_authoring_pages_exist_and_are_linked_from_the_readme():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    for page in ("mail_format.md", "obstacles.md", "first_case.md", "sweep.md"):
        assert (DOCS / page).exists(), page
        assert f"(docs/{page})" in readme, page
    links = re.findall(r"\]\(([^)#]+)\)", (DOCS / "obstacles.md").read_text())
    assert all((DOCS / link).exists() for link in links if "://" not in link)
