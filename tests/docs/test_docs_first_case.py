"""docs/first_case.md works as written: its shell blocks, run in order in an empty folder."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "first_case.md"


def shell_blocks(text: str) -> list[str]:
    return re.findall(r"^```sh\n(.*?)^```", text, flags=re.S | re.M)


def test_the_first_case_page_runs_as_written(tmp_path):
    blocks = shell_blocks(PAGE.read_text(encoding="utf-8"))
    assert len(blocks) >= 7
    script = "set -eu\n" + "\n".join(blocks)
    environment = {**os.environ, "RESSORT_HOME": str(Path(sys.executable).parent.parent.parent)}
    done = subprocess.run(["bash", "-c", script], cwd=tmp_path, env=environment,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    out = done.stdout
    assert "bounce.comm: ok" in out  # check
    assert "exit status 1 (NOOK" in out  # the run with placeholders
    assert "3 value(s) blessed" in out and "+       VALE_CALC=0.0025" in out
    assert "6 comparisons: 6 OK, 0 NOOK" in out  # the run after blessing
    deck = (tmp_path / "bounce" / "bounce.comm").read_text()
    written = [float(v) for v in re.findall(r"VALE_CALC=([-0-9.eE+]+),", deck)]
    # the blessed values are the hand-checked ones, to the precision of the time step
    assert abs(written[0] - 0.0025) < 1e-12
    assert abs(written[1] - (0.005 - 0.5 * (0.02 - 0.01 - 3.141592653589793e-3))) < 1e-8
    assert abs(written[2] + 0.5) < 1e-6
    # everything else of the deck is the page's text
    page_deck = re.search(r"cat > bounce.comm <<'EOF'\n(.*?)^EOF", PAGE.read_text(),
                          flags=re.S | re.M).group(1)
    assert re.sub(r"VALE_CALC=[-0-9.eE+]+,", "VALE_CALC=0.,", deck) == page_deck
