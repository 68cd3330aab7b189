"""All benchmarks in one go (``make bench``): parsing, the time loop, the whole seed case,
the modes of a large beam model."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

for script in ("parse_bench.py", "transient_bench.py", "schemes_bench.py",
               "seed_deck_bench.py", "postpro_bench.py", "beam_modes_bench.py"):
    print(f"\n=== {script}", flush=True)
    subprocess.run([sys.executable, str(HERE / script)], check=True)
