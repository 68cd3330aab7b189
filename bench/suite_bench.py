"""A suite in parallel against the same suite run one case after the other.

``ressort run decks/*.export --jobs 2`` runs each case in a fresh child of one fork
server (``ressort.cli.forkserver``) that paid Ressort's start-up once; the same suite
run serially runs every case in one process. Both are timed as whole commands, fresh
processes, interleaved, best of N (the machine is shared: the best run is the one least
disturbed), CPU counted over every process of the run (the server and its children
included: each is waited for). Targets (issue 22): the CPU of ``--jobs 2`` at most 1.2×
the serial run's, its wall time at most 0.6× on two idle cores, and the overhead a
suite adds per case (fork, files, report) under 20 ms. That overhead is a slope: tiny
cases run with ``--jobs 1`` and serially, N of them and then 2N, the difference of the
two modes' extra time per added case; the fork server's start-up (imports, warm-up run),
paid once per suite whatever its size, is reported apart.

The parallel runs start the longest cases first, as recorded by the runs before them
(``ressort.cli.durations``; the bench keeps that record in its scratch folder, and a
first untimed serial run fills it). The bench also prints the least wall time two
workers could reach with the cases as they ran — the server's start-up plus half the
sum of the cases' own times in their children (a bound: it leaves out the per-case
overhead and any imbalance) — and the same with each case as fast as in the serial
process, so that a missed target says where the time went.

    python bench/suite_bench.py [REPEATS]
"""

from __future__ import annotations

import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESSORT = Path(sys.executable).with_name("ressort")
TINY = """DEBUT()
LINE = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))
TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA={x}, VALE_CALC={calc}))
FIN()
"""
TINY_CASES = 40


def timed(command: list[str], cwd: Path) -> tuple[float, float, str]:
    """(wall, CPU) seconds of one command, CPU of it and every process it waited for,
    and what it printed."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    done = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed ({done.returncode}): {done.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stdout


def best_of(repeats: int, commands: dict[str, list[str]], cwd: Path,
            out: Path) -> tuple[dict[str, tuple[float, float]], dict[str, str]]:
    """Each command ``repeats`` times, interleaved; the best wall and best CPU of each,
    and what the run of the best wall printed."""
    best: dict[str, tuple[float, float]] = {}
    printed: dict[str, str] = {}
    for _ in range(repeats):
        for name, command in commands.items():
            shutil.rmtree(out, ignore_errors=True)
            wall, cpu, stdout = timed(command, cwd)
            old = best.get(name, (float("inf"), float("inf")))
            if wall < old[0]:
                printed[name] = stdout
            best[name] = (min(old[0], wall), min(old[1], cpu))
    return best, printed


def server_start_up(repeats: int) -> float:
    """Seconds from spawning a fork server to its being ready to fork (best of N)."""
    from ressort.cli.forkserver import ForkServer

    best = float("inf")
    for _ in range(repeats):
        started = time.perf_counter()
        server = ForkServer().start()
        best = min(best, time.perf_counter() - started)
        server.close()
    return best


def case_seconds(suite_json: str) -> list[float]:
    """Each case's own ``seconds``, from a suite's ``--json`` record."""
    return [float(run["seconds"]) for run in json.loads(suite_json)["runs"]]


def main(argv: list[str]) -> int:
    repeats = int(argv[0]) if argv else 3
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    cases = sorted(str(p) for p in (ROOT / "decks").glob("*.export"))
    failures = 0
    with tempfile.TemporaryDirectory(prefix="ressort-suite-bench-") as scratch:
        folder = Path(scratch)
        out = folder / "out"
        os.environ["RESSORT_SUITE_DURATIONS"] = str(folder / "suite-durations.json")
        base = [str(RESSORT), "run", "--quiet", "--out", str(out)]
        # -- the decks of decks/, serially and with --jobs 2 (the longest first, as the
        # untimed first run recorded them)
        timed([*base, *cases], folder)
        best, printed = best_of(repeats, {"serial": [*base, *cases, "--json"],
                                          "jobs 2": [*base, *cases, "--jobs", "2", "--json"]},
                                folder, out)
        (serial_wall, serial_cpu), (jobs_wall, jobs_cpu) = best["serial"], best["jobs 2"]
        print(f"suite of {len(cases)} cases (decks/*.export), best of {repeats}, "
              f"load average {load:.1f} at the start:")
        print(f"  {'':<10} {'wall':>8} {'CPU':>8}")
        for name, (wall, cpu) in best.items():
            print(f"  {name:<10} {wall:>6.2f} s {cpu:>6.2f} s")
        cpu_ratio, wall_ratio = jobs_cpu / serial_cpu, jobs_wall / serial_wall
        print(f"  --jobs 2 / serial: CPU {cpu_ratio:.2f}× (target ≤ 1.2), wall "
              f"{wall_ratio:.2f}× (target ≤ 0.6 on two idle cores)")
        failures += cpu_ratio > 1.2
        server_ready = server_start_up(repeats)
        serial_cases, jobs_cases = case_seconds(printed["serial"]), case_seconds(printed["jobs 2"])
        # -- per-case overhead: tiny cases, --jobs 1 against serial, N then 2N cases
        tiny = folder / "tiny"
        tiny.mkdir()
        decks = []
        for index in range(2 * TINY_CASES):
            deck = tiny / f"tiny{index:03d}.comm"
            deck.write_text(TINY.format(x=float(index % 10), calc=1. + 2. * (index % 10)))
            decks.append(str(deck))
        half = decks[:TINY_CASES]
        best, _ = best_of(repeats, {"serial N": [*base, *half],
                                    "jobs 1 N": [*base, *half, "--jobs", "1"],
                                    "serial 2N": [*base, *decks],
                                    "jobs 1 2N": [*base, *decks, "--jobs", "1"]}, folder, out)
        serial_slope = (best["serial 2N"][0] - best["serial N"][0]) / TINY_CASES
        jobs_slope = (best["jobs 1 2N"][0] - best["jobs 1 N"][0]) / TINY_CASES
        overhead = jobs_slope - serial_slope
        start_up = best["jobs 1 N"][0] - best["serial N"][0] - TINY_CASES * overhead
        print(f"tiny cases (N = {TINY_CASES}), wall: serial {best['serial N'][0]:.2f} s / "
              f"{best['serial 2N'][0]:.2f} s, --jobs 1 {best['jobs 1 N'][0]:.2f} s / "
              f"{best['jobs 1 2N'][0]:.2f} s (N / 2N cases)")
        print(f"  per case: serial {serial_slope * 1e3:.1f} ms, --jobs 1 "
              f"{jobs_slope * 1e3:.1f} ms: overhead per case {overhead * 1e3:.1f} ms "
              f"(target < 20 ms); the fork server's start-up, once per suite: "
              f"{start_up:.2f} s")
        failures += overhead > 0.020
        # -- where the wall time of --jobs 2 goes: the least two workers could reach
        least = server_ready + sum(jobs_cases) / 2
        least_warm = server_ready + sum(serial_cases) / 2
        print(f"the least wall of --jobs 2 with these cases: the server's start-up "
              f"{server_ready:.2f} s + half of {sum(jobs_cases):.2f} s (the "
              f"{len(jobs_cases)} cases' own times in their children) = {least:.2f} s, "
              f"{least / serial_wall:.2f}× the serial run")
        print(f"  were each case as fast as in the serial process ({sum(serial_cases):.2f} s "
              f"in all, the first case's lazy imports included): {least_warm:.2f} s, "
              f"{least_warm / serial_wall:.2f}×")
    if hasattr(os, "getloadavg"):
        print(f"load average {os.getloadavg()[0]:.1f} at the end (two cores)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
