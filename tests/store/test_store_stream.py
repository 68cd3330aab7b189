"""Streamed concepts: chunked appends, partial reads, bounded memory, killed runs."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time

import h5py
import numpy as np
import pytest

from ressort.store.hdf5 import ResultsStore, iter_rows, open_results

COLUMNS = {"INST": ((), np.float64), "DEPL": ((3,), np.float64),
           "choc/FORCE_NORMALE": ((2,), np.float64), "choc/ETAT": ((2,), np.int8)}


def block(start: int, count: int) -> dict[str, np.ndarray]:
    """Rows start..start+count of a transient whose values are known in closed form."""
    steps = np.arange(start, start + count)
    t = steps * 1e-4
    return {"INST": t,
            "DEPL": np.stack([np.sin(t), np.cos(t), steps.astype(float)], axis=1),
            "choc/FORCE_NORMALE": np.stack([-t, 2 * t], axis=1),
            "choc/ETAT": np.stack([steps % 2, (steps + 1) % 2], axis=1).astype(np.int8)}


def test_1e5_rows_in_chunks_read_back_whole_and_in_parts(tmp_path):
    path = tmp_path / "r.h5"
    n, chunk = 100_000, 10_000
    with ResultsStore(path) as store:
        writer = store.open_stream("TRAN", "tran_gene", {"SCHEMA": "EULER", "PAS": 1e-4},
                                   COLUMNS, command="DYNA_VIBRA", span="case.comm:30:1")
        for start in range(0, n, chunk):
            writer.append(block(start, chunk))
            assert store.get("TRAN").n_rows == start + chunk  # visible while running
        writer.attrs({"n_steps": n})
        writer.close(complete=True)
    with h5py.File(path, "r") as f:
        group = f["concepts/TRAN"]
        assert group.attrs["type"] == "tran_gene" and group.attrs["command"] == "DYNA_VIBRA"
        assert group.attrs["location"] == "case.comm:30:1"
        assert group.attrs["streamed"] and group.attrs["complete"]
        assert group.attrs["rows"] == n and group.attrs["n_steps"] == n
        assert group.attrs["SCHEMA"] == "EULER"
        depl = group["DEPL"]
        assert depl.shape == (n, 3) and depl.maxshape == (None, 3) and depl.chunks[1:] == (3,)
        assert group["choc/FORCE_NORMALE"].shape == (n, 2)
        assert group["choc/ETAT"].dtype == np.int8
        np.testing.assert_allclose(group["INST"][-1], (n - 1) * 1e-4)
    with open_results(path) as reader:
        tran = reader.get("TRAN")
        assert tran.streamed and tran.complete and tran.n_rows == n
        assert tran.shape("DEPL") == (n, 3)
        part = tran.rows("DEPL", 54_321, 54_324)
        expected = block(54_321, 3)["DEPL"]
        np.testing.assert_allclose(part, expected)
        np.testing.assert_array_equal(tran.rows("choc/ETAT", n - 2), block(n - 2, 2)["choc/ETAT"])
        assert tran.rows("INST", n + 5, n + 10).shape == (0,)
        total = sum(len(b) for b in iter_rows(tran, "INST", block=30_000))
        assert total == n
        np.testing.assert_allclose(tran.array("choc/FORCE_NORMALE")[:, 1], 2 * np.arange(n) * 1e-4)


def test_single_rows_and_positional_mapping(tmp_path):
    with ResultsStore(tmp_path / "r.h5") as store:
        writer = store.open_stream("T", "tran_gene", {}, {"INST": ((), "f8"), "Q": ((2,), "f8")})
        writer.append(INST=0.0, Q=[1.0, 2.0])  # one row given without its leading dimension
        writer.append({"INST": [0.1, 0.2], "Q": [[3.0, 4.0], [5.0, 6.0]]})
        view = store.get("T")
        assert view.array("INST").tolist() == [0.0, 0.1, 0.2]
        assert view.array("Q")[:, 1].tolist() == [2.0, 4.0, 6.0]


def test_bad_appends_are_refused_and_write_nothing(tmp_path):
    with ResultsStore(tmp_path / "r.h5") as store:
        writer = store.open_stream("T", "tran_gene", {}, {"INST": ((), "f8"), "Q": ((2,), "f8")})
        with pytest.raises(ValueError, match="missing"):
            writer.append(INST=[0.0])
        with pytest.raises(ValueError, match="unknown"):
            writer.append(INST=[0.0], Q=[[0.0, 0.0]], R=[1.0])
        with pytest.raises(ValueError, match="shape"):
            writer.append(INST=[0.0], Q=[[0.0, 0.0, 0.0]])
        with pytest.raises(ValueError, match="row count"):
            writer.append(INST=[0.0, 1.0], Q=[[0.0, 0.0]])
        with pytest.raises(ValueError, match="reserved"):
            writer.attrs({"rows": 3})
        assert writer.rows == 0 and store.get("T").n_rows == 0


@pytest.mark.parametrize("path", ["", "a//b", "a/", "/a", "a/..", "../a", "."])
def test_bad_column_paths_are_refused_before_anything_is_written(tmp_path, path):
    with ResultsStore(tmp_path / "r.h5") as store:
        with pytest.raises(ValueError, match="invalid store path"):
            store.open_stream("T", "tran_gene", {}, {"INST": ((), "f8"), path: ((), "f8")})
        assert "T" not in store


def test_streams_left_open_are_marked_incomplete_at_close(tmp_path):
    path = tmp_path / "r.h5"
    store = ResultsStore(path)
    writer = store.open_stream("T", "tran_gene", {}, {"INST": ((), "f8")})
    writer.append(INST=[0.0, 1.0])
    store.close("error", "DYNA_VIBRA failed")
    with pytest.raises(RuntimeError):
        writer.append(INST=[2.0])
    with open_results(path) as reader:
        tran = reader.get("T")
        assert not tran.complete and tran.n_rows == 2
        assert reader.status == "error"


def test_rows_beyond_the_committed_count_are_hidden(tmp_path):
    """A run killed between resizing two columns leaves one column longer than ``rows``."""
    path = tmp_path / "r.h5"
    with ResultsStore(path) as store:
        writer = store.open_stream("T", "tran_gene", {}, {"INST": ((), "f8"), "Q": ((1,), "f8")})
        writer.append(INST=[0.0, 1.0], Q=[[0.0], [1.0]])
    with h5py.File(path, "r+") as f:
        f["concepts/T/INST"].resize(3, axis=0)
    with open_results(path) as reader:
        assert reader.get("T").array("INST").tolist() == [0.0, 1.0]
        assert reader.get("T").shape("INST") == (2,)


MEMORY_PROBE = textwrap.dedent("""
    import resource, sys
    import numpy as np
    from ressort.store.hdf5 import ResultsStore

    def rss_mb():
        with open('/proc/self/statm') as f:
            return int(f.read().split()[1]) * resource.getpagesize() / 2**20

    store = ResultsStore(sys.argv[1])
    writer = store.open_stream('TRAN', 'tran_gene', {}, {
        'INST': ((), np.float64), 'DEPL': ((8,), np.float64), 'choc/FN': ((2,), np.float64)})
    rows = 10_000
    inst, depl, fn = np.arange(rows, dtype=float), np.ones((rows, 8)), np.zeros((rows, 2))
    peak = 0.0
    for i in range(100):  # 1e6 steps, 88 MB of data
        writer.append({'INST': inst + i * rows, 'DEPL': depl, 'choc/FN': fn})
        if i == 5:
            base = rss_mb()
        peak = max(peak, rss_mb())
    writer.close()
    store.close('ok')
    print(peak - base)
""")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc/self/statm")
def test_a_1e6_step_stream_keeps_memory_bounded(tmp_path):
    path = tmp_path / "big.h5"
    done = subprocess.run([sys.executable, "-c", MEMORY_PROBE, str(path)], capture_output=True,
                          text=True, check=True, timeout=120)
    growth_mb = float(done.stdout.strip())
    assert growth_mb < 30, growth_mb  # 88 MB were written
    with open_results(path) as reader:
        tran = reader.get("TRAN")
        assert tran.n_rows == 1_000_000
        assert tran.rows("INST", 999_999)[0] == 999_999.0


KILLED_WRITER = textwrap.dedent("""
    import sys, time
    import numpy as np
    from ressort.base.concepts import RealList
    from ressort.base.diagnostics import Diagnostic
    from ressort.store.hdf5 import ResultsStore

    store = ResultsStore(sys.argv[1], deck_path='case.comm', flush_seconds=float(sys.argv[2]))
    store.put('LINST', RealList(values=np.linspace(0.0, 1.0, 5)), command='DEFI_LIST_REEL')
    store.add_message(Diagnostic('W-TEST', 'a warning of the first command', severity='warning'))
    store.commit()  # the end of the command: flushed
    writer = store.open_stream('TRAN', 'tran_gene', {}, {'INST': ((), 'f8'), 'Q': ((3,), 'f8')},
                               expected_rows=10**7)
    flushed, start, size = 0, 0, int(sys.argv[3])
    while True:  # blocks of ``size`` rows (700: some rows stay staged at each flush)
        steps = np.arange(start, start + size, dtype=float)
        writer.append(INST=steps, Q=np.stack([steps, -steps, steps % 7], axis=1))
        start += size
        if writer.flushed_rows != flushed:
            flushed = writer.flushed_rows
            print('flushed', flushed, flush=True)
        if start == 10 * size:
            print('appended', start, flush=True)
        time.sleep(0.002 if size < 10_000 else 0.05)  # big blocks: a few MB a second
""")


def killed_writer(path, flush_seconds: float, wait_for: str, lines: int,
                  then_wait: float = 0.0, block: int = 700) -> list[str]:
    """Run KILLED_WRITER (appending blocks of ``block`` rows) until it printed ``lines``
    lines starting with ``wait_for``, wait ``then_wait`` seconds, then SIGKILL it; the
    lines it printed."""
    child = subprocess.Popen([sys.executable, "-c", KILLED_WRITER, str(path), str(flush_seconds),
                              str(block)], stdout=subprocess.PIPE, text=True)
    seen: list[str] = []
    try:
        while sum(line.startswith(wait_for) for line in seen) < lines:
            line = child.stdout.readline()
            assert line, "the writer stopped"
            seen.append(line.strip())
        time.sleep(then_wait)
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait(timeout=30)
        child.stdout.close()
    assert child.returncode == -signal.SIGKILL
    return seen


def assert_transient_rows(tran, rows: int) -> None:
    """Every committed row holds what the writer appended (step k: INST k, Q (k, -k, k % 7))."""
    steps = np.arange(rows, dtype=float)
    np.testing.assert_array_equal(tran.rows("INST", 0, rows), steps)
    np.testing.assert_array_equal(tran.rows("Q", 0, rows),
                                  np.stack([steps, -steps, steps % 7], axis=1))


def test_a_run_killed_with_sigkill_keeps_every_row_up_to_the_last_flush(tmp_path):
    path = tmp_path / "killed.h5"
    seen = killed_writer(path, 0.2, "flushed", 3)
    last_flushed = max(int(line.split()[1]) for line in seen if line.startswith("flushed"))
    assert last_flushed > 0 and last_flushed % 700 == 0
    with h5py.File(path, "r") as f:  # plain h5py opens the file of a killed run
        assert f.attrs["status"] == "running" and f.attrs["finished"] == ""
        assert f["concepts/TRAN"].attrs["rows"] >= last_flushed
    with open_results(path) as reader:
        assert reader.status == "running"  # the run did not end: the file says so
        assert reader.names() == ["LINST", "TRAN"]
        assert reader.get("LINST").array("values").tolist() == [0.0, 0.25, 0.5, 0.75, 1.0]
        assert [m["code"] for m in reader.messages()] == ["W-TEST"]
        tran = reader.get("TRAN")
        assert not tran.complete
        # the child may have flushed once more between its last line and the kill
        assert last_flushed <= tran.n_rows <= last_flushed + 700 * 200
        assert_transient_rows(tran, tran.n_rows)


@pytest.mark.parametrize(("delay", "block"), [(0.03, 700), (0.11, 700), (0.07, 70_000)])
def test_a_kill_between_flushes_leaves_the_last_flushed_state(tmp_path, delay, block):
    """Killed at another moment of the interval (appending, staging, writing whole
    chunks: 70 000 rows are more than a chunk of these 32-byte rows)."""
    path = tmp_path / "killed.h5"
    seen = killed_writer(path, 0.2, "flushed", 2, then_wait=delay, block=block)
    last_flushed = max(int(line.split()[1]) for line in seen if line.startswith("flushed"))
    with open_results(path) as reader:
        assert reader.status == "running"
        tran = reader.get("TRAN")
        assert tran.n_rows >= last_flushed and not tran.complete
        assert_transient_rows(tran, tran.n_rows)


def test_rows_appended_since_the_last_flush_are_lost_to_a_kill(tmp_path):
    """The bound is the flush interval: with an hour, 7000 appended rows are not on disk
    yet (nothing written since the end of the first command), and the file is still
    readable."""
    path = tmp_path / "killed.h5"
    seen = killed_writer(path, 3600.0, "appended", 1)
    assert not any(line.startswith("flushed") for line in seen)
    with open_results(path) as reader:
        assert reader.status == "running"
        assert reader.get("LINST").array("values").tolist() == [0.0, 0.25, 0.5, 0.75, 1.0]
        assert [m["code"] for m in reader.messages()] == ["W-TEST"]
        assert "TRAN" not in reader or reader.get("TRAN").n_rows == 0


@pytest.mark.parametrize("blocks", [(7, 20, 45, 3, 1, 64, 20), (20,) * 9, (200,), (1,) * 70])
def test_blocks_of_any_size_land_in_whole_chunks(tmp_path, monkeypatch, blocks):
    """Rows are staged into chunks of ``stream_rows`` rows; blocks smaller, larger or
    not aligned with a chunk, contiguous or strided (slices of one wider array, as the
    kernel's choc outputs are), read back as written, and the live store sees every row."""
    import ressort.store.hdf5 as store_module

    monkeypatch.setattr(store_module, "BLOCK_BYTES", 20 * 50)  # 50-byte rows: 20 a chunk
    path = tmp_path / "r.h5"
    total = sum(blocks)
    with ResultsStore(path) as store:
        writer = store.open_stream("TRAN", "tran_gene", {}, COLUMNS, expected_rows=150)
        assert writer.chunk_rows == 20
        start = 0
        for count in blocks:
            columns = block(start, count)
            wide = np.zeros((count, 2, 3))  # FORCE_NORMALE as a strided view, like the kernel's
            wide[:, :, 1] = columns["choc/FORCE_NORMALE"]
            columns["choc/FORCE_NORMALE"] = wide[:, :, 1]
            writer.append(columns)
            start += count
            assert store.get("TRAN").n_rows == start  # the live store syncs before reading
        writer.close()
    with h5py.File(path, "r") as f:
        group = f["concepts/TRAN"]
        assert group.attrs["rows"] == total and group.attrs["complete"]
        assert group["DEPL"].chunks == (20, 3) and group["DEPL"].shape == (total, 3)
        assert group["choc/ETAT"].chunks == (20, 2)
        expected = block(0, total)
        for key, values in expected.items():
            np.testing.assert_array_equal(group[key][...], values, err_msg=key)


def test_a_short_transient_is_one_chunk_of_its_own_length(tmp_path):
    with ResultsStore(tmp_path / "r.h5") as store:
        writer = store.open_stream("T", "tran_gene", {}, COLUMNS, expected_rows=37)
        writer.append(block(0, 37))
        writer.close()
        assert store.get("T").n_rows == 37
    with h5py.File(tmp_path / "r.h5", "r") as f:
        assert f["concepts/T/INST"].chunks == (37,) and f["concepts/T/DEPL"].shape == (37, 3)


def test_a_stream_longer_than_expected_grows_and_is_trimmed(tmp_path):
    with ResultsStore(tmp_path / "r.h5") as store:
        writer = store.open_stream("T", "tran_gene", {}, COLUMNS, expected_rows=10)
        for start in range(0, 95, 19):
            writer.append(block(start, 19))
        writer.close()
    with open_results(tmp_path / "r.h5") as reader:
        tran = reader.get("T")
        assert tran.n_rows == 95 and tran.shape("DEPL") == (95, 3)
        np.testing.assert_array_equal(tran.array("INST"), block(0, 95)["INST"])


@pytest.mark.parametrize(("modes", "chocs"), [(1, 1), (10, 3), (100, 0)])
def test_the_time_loop_hands_over_whole_chunks(tmp_path, modes, chocs):
    """DYNA_VIBRA's kernel buffers hold exactly one chunk of its stream's columns: a full
    buffer is written as it is (its blocks were once sized by a stale row size)."""
    from ressort.commands.dynamics import _columns, chunk_rows
    from ressort.store.hdf5 import BLOCK_BYTES

    with ResultsStore(tmp_path / "r.h5") as store:
        writer = store.open_stream("T", "tran_gene", {}, _columns(modes, chocs),
                                   expected_rows=10**8)
        assert writer.chunk_rows == chunk_rows(modes, chocs)
        row_bytes = sum(np.dtype(d).itemsize * int(np.prod(s))
                        for s, d in _columns(modes, chocs).values())
        assert abs(writer.chunk_rows * row_bytes - BLOCK_BYTES) <= row_bytes


class _Owner:
    """A stand-in for the store: a stream asks of its owner only ``StreamOwner``."""

    def __init__(self, due: bool):
        self.due, self.calls = due, []

    def changed(self, name=None):
        self.calls.append(("changed", name))

    def flush_due(self):
        return self.due

    def flush(self):
        self.calls.append(("flush",))

    def write_concept_attrs(self, group, values):
        group.attrs.update(values)

    def stream_closed(self, name):
        self.calls.append(("closed", name))


def test_a_stream_needs_only_the_stream_owner_protocol(tmp_path):
    from ressort.store.stream import StreamWriter

    with h5py.File(tmp_path / "bare.h5", "w") as file:
        owner = _Owner(due=True)
        writer = StreamWriter(owner, file.create_group("TRAN"), COLUMNS, chunk_rows=4,
                              expected_rows=6)
        writer.append(block(0, 6))
        assert owner.calls == [("changed", "TRAN"), ("changed", None), ("flush",)]
        writer.attrs({"n_steps": 6})
        writer.close()
        assert owner.calls[-2:] == [("flush",), ("closed", "TRAN")]
        assert file["TRAN"].attrs["rows"] == 6 and file["TRAN"].attrs["n_steps"] == 6
        assert np.array_equal(file["TRAN/DEPL"][:], block(0, 6)["DEPL"])


def test_the_store_is_a_stream_owner(tmp_path):
    from ressort.store.stream import StreamOwner

    with ResultsStore(tmp_path / "r.h5") as store:
        assert StreamOwner in type(store).__mro__  # says so; and has every member
        for member in ("changed", "flush_due", "flush", "write_concept_attrs",
                       "stream_closed"):
            assert callable(getattr(store, member))
