"""Peak memory of a streamed 10^6-step run, and the seed's refinement study.

Run: ``python -m bench.transient_bench [--refinement]``. Not a test: the figures depend
on the machine. Speed is measured by ``kernel_bench.py`` (against plain C and plain
Python loops of the same algorithm, not against the kernel's interpreted twin, which
is a debugging aid).
"""

from __future__ import annotations

import argparse
import dataclasses
import resource
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import h5py
import numpy as np

from ressort.numerics.cases import seed_problem
from ressort.numerics.driver import ArchiveChunk, integrate
from ressort.numerics.kernel import compiled_available


def memory_of_streamed_run(steps: int, archive_every: int) -> None:
    """A seed run of ``steps`` steps written to a temporary HDF5 file chunk by chunk."""
    dt = 5.0 / steps
    problem = seed_problem(1, t_end=5.0, dt=dt, archive_every=archive_every)
    rows = problem.n_archives
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "transient.h5"
        with h5py.File(path, "w") as h5:
            columns = {"INST": h5.create_dataset("INST", (rows,), "f8"),
                       "DEPL": h5.create_dataset("DEPL", (rows, 1), "f8"),
                       "VITE": h5.create_dataset("VITE", (rows, 1), "f8"),
                       "ACCE": h5.create_dataset("ACCE", (rows, 1), "f8"),
                       "CHOC": h5.create_dataset("CHOC", (rows, 1, 6), "f8")}

            def write(chunk: ArchiveChunk) -> None:
                window = slice(chunk.first_row, chunk.first_row + chunk.rows)
                for name, values in (("INST", chunk.t), ("DEPL", chunk.q), ("VITE", chunk.v),
                                     ("ACCE", chunk.a), ("CHOC", chunk.choc)):
                    columns[name][window] = values

            rss_before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
            tracemalloc.start()
            started = time.perf_counter()
            summary = integrate(problem, write, chunk_rows=8192)
            elapsed = time.perf_counter() - started
            _, peak = tracemalloc.get_traced_memory()
            tracemalloc.stop()
            rss_after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        size = path.stat().st_size
    in_memory = rows * (1 + 3 + 6 + 1) * 8
    print(f"{steps:>9d} steps, {rows:>8d} rows: {elapsed:6.2f} s, traced peak "
          f"{peak / 2**20:6.2f} MiB (all rows in memory would be {in_memory / 2**20:6.1f} MiB), "
          f"max RSS {rss_before / 1024:6.1f} -> {rss_after / 1024:6.1f} MiB, "
          f"file {size / 2**20:6.1f} MiB, completed={summary.completed}")


SEED_TABLE = {  # instant, VALE_CALC (reference code, PAS = 1e-5), VALE_REFE
    1: [(0.13, -3.54283e-3, None), (0.2684, 5.96577600e-3, 5.99203e-3),
        (0.3902, -3.78001303e-3, -3.78488e-3), (0.531, 5.61641064e-3, 5.66919e-3)],
    2: [(0.1282, -3.71527e-3, -3.71678e-3), (0.2651, 5.20064730e-3, 5.22565e-3),
        (0.3876, -3.99033891e-3, -3.99499e-3), (0.5263, 4.64596821e-3, 4.68796e-3)],
}


def refinement_study() -> None:
    """Seed results versus PAS, with the fixed point converged tightly and the sine
    tabulated every 0.1 ms: how far the converged model is from VALE_CALC/VALE_REFE."""
    from ressort.numerics.cases import seed_excitation
    from ressort.numerics.driver import run_in_memory

    fine = np.arange(0.0, 8.1 + 1e-12, 1.0e-4)
    print("relative difference to VALE_CALC | to VALE_REFE, per instant")
    for run in (1, 2):
        for dt, exact in ((1.0e-5, False), (1.0e-5, True), (5.0e-6, True), (2.0e-6, True),
                          (1.0e-6, True), (5.0e-7, True)):
            problem = seed_problem(run, t_end=0.6, dt=dt, archive_every=1)
            if exact:
                problem = dataclasses.replace(problem, excitations=[seed_excitation(fine)],
                                              nmax_iter=500, resi_rela=1.0e-14)
            result = run_in_memory(problem)
            cells = []
            for instant, calc, refe in SEED_TABLE[run]:
                value = float(result.displacement_at([instant], shape=np.ones(1))[0])
                to_refe = f"{(value - refe) / abs(refe):+.2e}" if refe else "    —    "
                cells.append(f"{(value - calc) / abs(calc):+.2e} | {to_refe}")
            label = "as the seed" if not exact else "converged, fine sine"
            print(f"run {run} PAS={dt:7.1e} {label:21s} " + "   ".join(cells))


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--refinement", action="store_true",
                        help="also print the seed's results versus PAS")
    options = parser.parse_args(argv)
    print(f"compiled kernel available: {compiled_available()}")
    print("peak memory of a streamed run (seed, run 1, written to a temporary HDF5 file):")
    memory_of_streamed_run(100_000, 1)
    memory_of_streamed_run(1_000_000, 1)
    memory_of_streamed_run(1_000_000, 10)
    if options.refinement:
        print()
        refinement_study()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
