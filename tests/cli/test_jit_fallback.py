"""The path a run takes when there are no ahead-of-time kernels — numba dropped
``pycc``, no C compiler, or ``RESSORT_AOT=0``: the JIT kernels, with the same numbers.

README ("When numba drops pycc") promises this; CI runs it with every test run.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

DECKS = Path(__file__).resolve().parents[2] / "decks"
PROBE = """
import json, sys
from ressort.cli.main import main
status = main(sys.argv[1:])
from ressort.numerics._aot import is_aot
from ressort.numerics.kernel import kernel_module
print(json.dumps({"status": status, "numba": "numba" in sys.modules,
                  "aot": is_aot(kernel_module("schemes.euler").advance)}), file=sys.stderr)
"""


def _run(tmp_path: Path, name: str, **env: str) -> tuple[dict, dict]:
    case = DECKS / "choc_bounce.export"
    done = subprocess.run([sys.executable, "-P", "-c", PROBE, "run", str(case), "--json",
                           "--out", str(tmp_path / name)], capture_output=True, text=True,
                          env={**os.environ, **env}, timeout=900)
    probe = json.loads(done.stderr.strip().splitlines()[-1])
    return json.loads(done.stdout), probe


def test_without_aot_kernels_a_deck_runs_on_the_jit_with_the_same_numbers(tmp_path):
    jit, jit_probe = _run(tmp_path, "jit", RESSORT_AOT="0")
    assert jit_probe == {"status": 0, "numba": True, "aot": False}
    assert jit["status"] == "ok" and jit["summary"]["nook"] == 0
    default, _ = _run(tmp_path, "default")
    assert [t["value"] for t in jit["tests"]] == [t["value"] for t in default["tests"]]
    assert len(jit["tests"]) > 0
