"""A parameter sweep: one deck × many values of one of its Python variables.

    .venv/bin/python docs/sweep/sweep.py [--scheduler local|ADDRESS] [--jobs N] [--out DIR]
    .venv/bin/python docs/sweep/sweep.py --plot-only     (the plot again, from the CSV)

The deck is decks/free_vibration_film.comm, whose second run is a mass on a spring
against a fluid film of pure added mass m_a = -ALPHA/gap: its frequency is
sqrt(k/(m + m_a))/2pi, so it falls as the gap closes. The script writes one copy of the
deck per value of ``gap`` — only the text of that assignment changes — and hands them
all to ``ressort run --scheduler … --json`` as one suite (a Dask LocalCluster by
default). It reads the amplitude the deck tests at a quarter period, X = v0/omega, from
the suite's JSON record, and writes docs/sweep/film_gap.csv and, when matplotlib is
installed (``pip install 'ressort[plot]'``), docs/sweep/film_gap.png.

Each variant's non-regression values (VALE_CALC) are those of gap = 5 mm, so the other
variants report NOOK for them (exit status 1): a sweep reads the computed values, and
the ANALYTIQUE comparisons, which follow the variable, say whether they are right. The
gaps start at 1.5 mm: below, half a period outlasts the deck's 0.2 s transient.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

from ressort.syntax import ast
from ressort.syntax.parser import parse

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
DECK = ROOT / "decks" / "free_vibration_film.comm"
GAPS_MM = (1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 15.0, 20.0)
M, K, ALPHA, V0 = 25.0, 24674.0, -0.08325, -1.0e-6  # the deck's values


def with_value(text: str, variable: str, value: float) -> str:
    """``text`` with the value of the top-level assignment ``variable = …`` replaced by
    ``value`` — found by the parser, so comments and every other byte stay as written."""
    module = parse(text, "<sweep>")
    for statement in module.body:
        if (isinstance(statement, ast.Assign) and len(statement.targets) == 1
                and isinstance(statement.targets[0], ast.Name)
                and statement.targets[0].id == variable):
            span = statement.value.span
            lines = text.splitlines(keepends=True)
            start = sum(len(line) for line in lines[:span.line - 1]) + span.col - 1
            end = sum(len(line) for line in lines[:span.end_line - 1]) + span.end_col - 1
            return text[:start] + repr(float(value)) + text[end:]
    raise SystemExit(f"{variable} is not assigned at the top level of the deck")


def write_variants(folder: Path, gaps_mm=GAPS_MM) -> list[Path]:
    """One deck (and its mesh beside it) per gap."""
    folder.mkdir(parents=True, exist_ok=True)
    text = DECK.read_text(encoding="utf-8")
    decks = []
    for gap in gaps_mm:
        deck = folder / f"film_gap_{gap:g}mm.comm"
        deck.write_text(with_value(text, "gap", gap * 1e-3), encoding="utf-8")
        shutil.copy(DECK.with_suffix(".mail"), deck.with_suffix(".mail"))
        decks.append(deck)
    return decks


def run_suite(decks: list[Path], scheduler: str | None, jobs: int) -> dict:
    """``ressort run DECKS… --json`` on the scheduler; the suite's JSON record."""
    command = [sys.executable, "-m", "ressort", "run", *map(str, decks), "--json",
               "--jobs", str(jobs)]
    if scheduler:
        command += ["--scheduler", scheduler]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode not in (0, 1):  # 1: NOOK, expected (see above)
        raise SystemExit(f"the suite failed ({done.returncode}):\n{done.stderr}")
    return json.loads(done.stdout)


def amplitudes(record: dict) -> list[tuple[float, float, float]]:
    """(gap, computed X at a quarter period, its closed form) per run of the suite."""
    rows = []
    for run in record["runs"]:
        gap_mm = float(Path(run["deck"]).stem.removeprefix("film_gap_").removesuffix("mm"))
        [test] = [t for t in run["tests"] if t["reference"] == "ANALYTIQUE"
                  and t["extracted"].get("RESULTAT") == "PHYS1"
                  and t["extracted"].get("NUME_ORDRE") == 1]
        rows.append((gap_mm, test["value"], test["expected"]))
    return sorted(rows)


def closed_form_frequency(gap_m: float) -> float:
    return math.sqrt(K / (M - ALPHA / gap_m)) / (2 * math.pi)


def plot(rows, target: Path) -> bool:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (pip install 'ressort[plot]'): no plot")
        return False
    gaps = [1.4 + i * 0.05 for i in range(380)]
    figure, axes = plt.subplots(figsize=(6.4, 4.0), dpi=110)
    axes.plot(gaps, [closed_form_frequency(g * 1e-3) for g in gaps], color="#2b6cb0",
              label="closed form √(k/(m − ALPHA/gap)) / 2π")
    axes.plot([r[0] for r in rows], [abs(V0 / r[1]) / (2 * math.pi) for r in rows], "o",
              color="#c53030", label="Ressort: |v0 / X(T/4)| / 2π, one run per gap")
    axes.axhline(math.sqrt(K / M) / (2 * math.pi), color="#888", linestyle="--",
                 label="no film: √(k/m) / 2π")
    axes.set_xscale("log")
    ticks = [1.5, 2, 3, 5, 10, 20]
    axes.set_xticks(ticks, [f"{t:g}" for t in ticks])
    axes.set_xticks([], minor=True)
    axes.set_xlabel("fluid gap (mm)")
    axes.set_ylabel("frequency (Hz)")
    axes.set_title("Added-mass film: frequency against the gap")
    axes.legend(fontsize=8)
    axes.grid(True, which="both", alpha=0.3)
    figure.tight_layout()
    figure.savefig(target, metadata={"Software": None})
    return True


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scheduler", default="local",
                        help="Dask scheduler address, or 'local' (default) for a LocalCluster")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=HERE / "runs",
                        help="folder for the variants and their results")
    parser.add_argument("--plot-only", action="store_true",
                        help="plot film_gap.csv again, run nothing")
    args = parser.parse_args(argv)
    table = HERE / "film_gap.csv"
    if args.plot_only:
        with table.open(newline="") as stream:
            rows = [(float(r["gap_mm"]), float(r["X_quarter_period_m"]),
                     float(r["closed_form_m"])) for r in csv.DictReader(stream)]
        return 0 if plot(rows, HERE / "film_gap.png") else 1
    decks = write_variants(args.out)
    rows = amplitudes(run_suite(decks, args.scheduler, args.jobs))
    with table.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["gap_mm", "X_quarter_period_m", "closed_form_m", "relative_error"])
        for gap, value, expected in rows:
            writer.writerow([gap, repr(value), repr(expected),
                             f"{abs(value - expected) / abs(expected):.3e}"])
    if plot(rows, HERE / "film_gap.png"):
        print(f"wrote {HERE / 'film_gap.png'}")
    print(f"wrote {HERE / 'film_gap.csv'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
