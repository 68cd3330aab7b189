"""Streaming a transient to the results file, and restituting it, with bounded memory.

Run: ``python bench/store_bench.py [rows]``. Writes ``rows`` archived instants of a
seed-shaped transient (1 mode, 1 choc: 88 bytes a row) through the store's streaming
writer exactly as DYNA_VIBRA does (the same columns, blocks of ``chunk_rows`` rows from
the kernel's buffers), then runs REST_GENE_PHYS on it (a few instants, interpolated,
and by order numbers). Prints MB written per CPU-second (target: at least 400) and the
traced peak memory of each phase, which must not grow with ``rows`` (default 10⁷: a
0.9 GB file in a temporary folder, removed afterwards). Not a test: figures depend on
the machine.
"""

from __future__ import annotations

import resource
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from engine.commands.dynamics import STEPS_PER_CALL, _chunk_columns, _columns, chunk_rows
from engine.commands.restitution import rest_gene_phys
from engine.concepts import GeneralizedTransient
from engine.numerics import layout as L
from engine.numerics.driver import ArchiveChunk
from engine.store.hdf5 import ResultsStore

TARGET_MB_PER_CPU_S = 400.0


class _Context:
    """What REST_GENE_PHYS reads of a RunContext."""

    current_command = "REST_GENE_PHYS"

    def error(self, code, message, **_):
        raise SystemExit(f"{code}: {message}")

    def warn(self, code, message, **_):
        raise SystemExit(f"unexpected warning {code}: {message}")


class _Basis:
    def __init__(self):
        self.n_modes = 1
        self.shapes = np.ones((3, 1))
        self.numbering = None


def stream(path: Path, rows: int) -> tuple[float, float, int, int]:
    """(CPU seconds, wall seconds, bytes of data, traced peak) of writing ``rows``."""
    n, nc = 1, 1
    # a block is at most what one kernel call archives (STEPS_PER_CALL steps)
    block = min(chunk_rows(n, nc), STEPS_PER_CALL)
    t = np.zeros(block)
    order = np.zeros(block, dtype=np.int64)
    q, v, a = (np.random.default_rng(k).normal(size=(block, n)) for k in range(3))
    choc = np.random.default_rng(4).normal(size=(block, nc, L.N_OUT))
    row_bytes = 8 * (2 + 3 * n + nc * (3 + 3))
    store = ResultsStore(path)
    tracemalloc.start()
    started_cpu, started = time.process_time(), time.perf_counter()
    writer = store.open_stream("TRAN", "tran_gene", {"scheme": "EULER"}, _columns(n, nc),
                               expected_rows=rows)
    done = 0
    while done < rows:
        count = min(block, rows - done)
        t[:count] = np.arange(done, done + count) * 1e-5
        order[:count] = np.arange(done, done + count)
        chunk = ArchiveChunk(done, t[:count], order[:count], q[:count], v[:count], a[:count],
                             choc[:count], done + count, rows)
        writer.append(_chunk_columns(chunk))
        done += count
    writer.close()
    cpu, wall = time.process_time() - started_cpu, time.perf_counter() - started
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    store.close("ok")
    return cpu, wall, rows * row_bytes, peak


def restitute(path: Path, rows: int) -> tuple[float, int]:
    """(CPU seconds, traced peak) of REST_GENE_PHYS at a few instants and order numbers."""
    from engine.store.hdf5 import open_results

    with open_results(path) as reader:
        result = GeneralizedTransient(basis=_Basis(), chocs=[], reader=reader.get("TRAN"),
                                      streamed=True)
        last = (rows - 1) * 1e-5
        tracemalloc.start()
        started = time.process_time()
        physical = rest_gene_phys({"RESU_GENE": result, "INST": [0.0, 0.3 * last, last],
                                   "INTERPOL": "LIN", "NOM_CHAM": "DEPL"}, _Context())
        ordered = rest_gene_phys({"RESU_GENE": result, "NUME_ORDRE": [1, rows // 2, rows - 1],
                                  "NOM_CHAM": "DEPL"}, _Context())
        cpu = time.process_time() - started
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert physical.fields["DEPL"].shape == (3, 3) and ordered.fields["DEPL"].shape == (3, 3)
    return cpu, peak


def main(argv: list[str]) -> int:
    rows = int(argv[0]) if argv else 10_000_000
    with tempfile.TemporaryDirectory() as folder:
        for count in sorted({min(rows, 100_000), rows}):
            path = Path(folder) / f"stream{count}.h5"
            cpu, wall, size, peak = stream(path, count)
            rest_cpu, rest_peak = restitute(path, count)
            rate = size / 1e6 / cpu
            verdict = "meets" if rate >= TARGET_MB_PER_CPU_S else "does NOT meet"
            print(f"{count:>9d} rows, {size / 1e6:7.1f} MB: {rate:6.0f} MB per CPU-second "
                  f"({cpu:.2f} s CPU, {wall:.2f} s wall; {verdict} ≥ "
                  f"{TARGET_MB_PER_CPU_S:.0f}), traced peak {peak / 2**20:5.1f} MiB; "
                  f"REST_GENE_PHYS {rest_cpu * 1000:.0f} ms CPU, traced peak "
                  f"{rest_peak / 2**20:5.1f} MiB", flush=True)
            path.unlink()
    maxrss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"max RSS of the whole benchmark: {maxrss:.0f} MiB")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
