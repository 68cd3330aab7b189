"""Streaming a transient to the results file, and restituting it, with bounded memory.

Run: ``python -m bench.store_bench [rows [repeat]]``. Writes ``rows`` archived instants
of a seed-shaped transient (1 mode, 1 choc: 192 bytes a row, 16 columns) through the
store's streaming writer exactly as DYNA_VIBRA does (the same columns, blocks of
``chunk_rows`` rows from the kernel's buffers, the choc columns strided slices of one
kernel array), then runs REST_GENE_PHYS on it (a few instants, interpolated, and by
order numbers). Side by side, in the same run and interleaved (``repeat`` times each,
medians), the baseline: plain h5py writing the same blocks into datasets of the final
length chunked by the block (``dataset[a:b] = block``), flushed once at the end.
Prints MB written per CPU-second (target: at least 400) and the traced peak memory of
each phase, which must not grow with ``rows`` (default 10⁷: a 1.9 GB file in a
temporary folder, removed after each run). Not a test: figures depend on the machine.
"""

from __future__ import annotations

import resource
import statistics
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import h5py
import numpy as np

from ressort.base.concepts import GeneralizedTransient
from ressort.commands.dynamics import STEPS_PER_CALL, _chunk_columns, _columns, chunk_rows
from ressort.commands.restitution import rest_gene_phys
from ressort.numerics import layout as L
from ressort.numerics.driver import ArchiveChunk
from ressort.store.hdf5 import ResultsStore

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


N_MODES, N_CHOCS = 1, 1
COLUMNS = _columns(N_MODES, N_CHOCS)
ROW_BYTES = sum(np.dtype(dtype).itemsize * int(np.prod(shape)) for shape, dtype in
                COLUMNS.values())


def kernel_blocks(rows: int):
    """The column blocks the time loop hands over for ``rows`` archived instants (its
    buffers, allocated here, reused from one block to the next, as the kernel's are)."""
    n, nc = N_MODES, N_CHOCS
    # a block is at most what one kernel call archives (STEPS_PER_CALL steps)
    block = min(chunk_rows(n, nc), STEPS_PER_CALL)
    t = np.zeros(block)
    order = np.zeros(block, dtype=np.int64)
    q, v, a = (np.random.default_rng(k).normal(size=(block, n)) for k in range(3))
    choc = np.random.default_rng(4).normal(size=(block, nc, L.N_OUT))
    return _blocks(rows, block, t, order, q, v, a, choc)


def _blocks(rows, block, t, order, q, v, a, choc):
    done = 0
    while done < rows:
        count = min(block, rows - done)
        t[:count] = np.arange(done, done + count) * 1e-5
        order[:count] = np.arange(done, done + count)
        chunk = ArchiveChunk(done, t[:count], order[:count], q[:count], v[:count], a[:count],
                             choc[:count], done + count, rows)
        yield done, _chunk_columns(chunk, 1e-5)
        done += count


def stream(path: Path, rows: int) -> tuple[float, float, int]:
    """(CPU seconds, wall seconds, traced peak) of the store writing ``rows``."""
    store = ResultsStore(path)
    blocks = kernel_blocks(rows)  # the kernel's buffers are not the store's memory
    tracemalloc.start()
    started_cpu, started = time.process_time(), time.perf_counter()
    writer = store.open_stream("TRAN", "tran_gene", {"scheme": "EULER"}, COLUMNS,
                               expected_rows=rows)
    for _, columns in blocks:
        writer.append(columns)
    writer.close()
    cpu, wall = time.process_time() - started_cpu, time.perf_counter() - started
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    store.close("ok")
    return cpu, wall, peak


def plain_h5py(path: Path, rows: int) -> tuple[float, float]:
    """(CPU seconds, wall seconds) of plain h5py writing the same blocks: the baseline."""
    block = min(chunk_rows(N_MODES, N_CHOCS), STEPS_PER_CALL)
    started_cpu, started = time.process_time(), time.perf_counter()
    with h5py.File(path, "w") as f:
        group = f.create_group("TRAN")
        datasets = {key: group.create_dataset(key, shape=(rows, *shape), dtype=dtype,
                                              maxshape=(None, *shape), chunks=(block, *shape))
                    for key, (shape, dtype) in COLUMNS.items()}
        for start, columns in kernel_blocks(rows):
            for key, values in columns.items():
                datasets[key][start:start + len(values)] = values
        group.attrs["rows"] = rows
    return time.process_time() - started_cpu, time.perf_counter() - started


def restitute(path: Path, rows: int) -> tuple[float, int]:
    """(CPU seconds, traced peak) of REST_GENE_PHYS at a few instants and order numbers."""
    from ressort.store.hdf5 import open_results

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
    repeat = int(argv[1]) if len(argv) > 1 else 3
    print(f"{ROW_BYTES} bytes a row ({len(COLUMNS)} columns), blocks of "
          f"{min(chunk_rows(N_MODES, N_CHOCS), STEPS_PER_CALL)} rows; CPU seconds, "
          f"medians of {repeat} interleaved runs", flush=True)
    with tempfile.TemporaryDirectory() as folder:
        for count in sorted({min(rows, 100_000), rows}):
            path = Path(folder) / f"stream{count}.h5"
            size = count * ROW_BYTES / 1e6
            ours, plain, peaks = [], [], []
            for _ in range(repeat):
                cpu, wall, peak = stream(path, count)
                ours.append((cpu, wall))
                peaks.append(peak)
                if _ == repeat - 1:
                    rest_cpu, rest_peak = restitute(path, count)
                path.unlink()
                plain.append(plain_h5py(path, count))
                path.unlink()
            cpu = statistics.median(c for c, _ in ours)
            wall = statistics.median(w for _, w in ours)
            plain_cpu = statistics.median(c for c, _ in plain)
            rate = size / cpu
            verdict = ("meets" if rate >= TARGET_MB_PER_CPU_S else "does NOT meet") + \
                f" ≥ {TARGET_MB_PER_CPU_S:.0f}" if count == rows else "set-up included"
            print(f"{count:>9d} rows, {size:7.1f} MB: store {rate:6.0f} MB per CPU-second "
                  f"({cpu:.2f} s CPU, {wall:.2f} s wall; {verdict}); plain h5py "
                  f"{size / plain_cpu:6.0f} MB per CPU-second ({plain_cpu:.2f} s CPU); "
                  f"store traced peak {max(peaks) / 2**20:5.1f} MiB; REST_GENE_PHYS "
                  f"{rest_cpu * 1000:.0f} ms CPU, traced peak {rest_peak / 2**20:5.1f} MiB",
                  flush=True)
    maxrss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"max RSS of the whole benchmark: {maxrss:.0f} MiB")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
