"""Every benchmark in one go (``make bench``: ``python -m bench.run_all``), each figure
against its target.

Prints the machine first (CPU model, cores, load average), then: the time loop against
plain C and plain Python (``kernel_bench.py``; every scheme likewise in
``scheme_reference_bench.py``; the link laws in ``links_bench.py``), the whole seed case
warm and cold
(``seed_deck_bench.py``) and where its CPU goes (``startup_bench.py``), the cost of a
test comparison (``test_commands_bench.py``),
per-step cost of full-but-diagonal matrices (``coupling_bench.py``), HDF5 streaming and
restitution memory (``store_bench.py``), the store's share of the seed case
(``store_deck_bench.py``), parsing against ``ast.parse``
(``parse_bench.py``), then the choc statistics (``postpro_bench.py``), a suite with
``--jobs 2`` against the same suite run serially (``suite_bench.py``) and the modes of
a large beam model (``beam_modes_bench.py``) and the cost per step of its direct
transient against its dofs (``physical_transient_bench.py``). ``--quick`` runs shorter
versions.
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent  # each benchmark runs as a module from here


def machine() -> str:
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg()) if hasattr(os, "getloadavg") else "?"
    return (f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, "
            f"Python {platform.python_version()}; load average {load}")


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    runs = [("kernel_bench.py", ["--quick"] if quick else []),
            ("links_bench.py", ["--quick"] if quick else []),
            ("seed_deck_bench.py", ["3"] if quick else ["5"]),
            ("startup_bench.py", ["1"] if quick else ["3"]),
            ("test_commands_bench.py", ["120"] if quick else []),
            ("coupling_bench.py", ["300"] if quick else []),
            ("store_bench.py", ["1000000"] if quick else []),
            ("store_deck_bench.py", ["3"] if quick else []),
            ("parse_bench.py", ["20000"] if quick else []),
            ("schemes_bench.py", []),
            ("scheme_reference_bench.py", ["--quick"] if quick else []),
            ("postpro_bench.py", []),
            ("suite_bench.py", ["1"] if quick else ["3"]),
            ("beam_modes_bench.py", []),
            ("physical_transient_bench.py", ["1000", "10000"] if quick else [])]
    failures = 0
    print(f"machine: {machine()}")
    print(f"started {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}", flush=True)
    for script, arguments in runs:
        print(f"\n=== {script} {' '.join(arguments)}".rstrip(), flush=True)
        module = "bench." + script.removesuffix(".py")
        done = subprocess.run([sys.executable, "-m", module, *arguments], cwd=ROOT)
        if done.returncode:
            print(f"{script} failed (exit status {done.returncode})")
            failures += 1
    print(f"\nmachine at the end: {machine()}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
