"""Writing one streamed concept (a transient) block by block, in bounded memory.

Every column is chunked by the same number of rows (``chunk_rows``). The writer stages
the rows it is given in one chunk-sized buffer per column and writes whole chunks only,
straight from the buffer to the file (the column's HDF5 chunk cache is off): a chunk is
written once, whatever the size of the blocks the time loop hands over, and a column
that is a strided view (the choc outputs are slices of one kernel array) is copied once,
into a buffer that is reused. Memory: one chunk of every column, about ``BLOCK_BYTES``.

Rows become visible in the file (the partly filled chunk written, then the ``rows``
attribute) when the writer *syncs*: at most every ``flush_seconds`` of wall time while
appending (then the file is flushed), when the stream is closed, and when the live store
reads the concept. A ``kill -9`` therefore loses at most the rows of the last
``flush_seconds``; the file reads as of the last flush (docs/results.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

import h5py
import numpy as np

from ressort.store import lowlevel


class StreamOwner(Protocol):
    """What a stream needs of the store that opened it (``ResultsStore`` is one).

    The writer owns its columns; the store owns the file's flushing, what it has read
    back of each concept, the attributes' rules and its list of open streams. This is
    all the writer may ask of it, so that the store's insides can change freely.
    """

    def changed(self, name: str | None = None) -> None:
        """Something was written that the next flush must carry; ``name``: the rows or
        attributes of that concept changed (what was read of it is stale)."""

    def flush_due(self) -> bool:
        """True when the last flush is older than the store's flush interval."""

    def flush(self) -> None:
        """Carry everything written so far to the file on disk."""

    def write_concept_attrs(self, group: h5py.Group, values: Mapping[str, Any]) -> None:
        """Write attributes on a concept's group, refusing the store's reserved ones."""

    def stream_closed(self, name: str) -> None:
        """The stream of concept ``name`` is finished: no longer the store's to close."""


class _Column:
    """One column: its dataset handle, its row shape and dtype, its staging buffer."""

    __slots__ = ("key", "shape", "dtype", "dataset", "stage", "extent", "_chunk_space",
                 "_file_space")

    def __init__(self, key: str, shape: tuple[int, ...], dtype: np.dtype,
                 dataset: h5py.h5d.DatasetID, chunk_rows: int, extent: int):
        self.key, self.shape, self.dtype, self.dataset = key, shape, dtype, dataset
        self.stage = np.empty((chunk_rows, *shape), dtype=dtype)
        self.extent = extent  # the dataset's current length (rows)
        self._chunk_space = h5py.h5s.create_simple(self.stage.shape)
        self._file_space = dataset.get_space()

    def write(self, start: int, data: np.ndarray) -> None:
        stop = start + data.shape[0]
        if stop > self.extent:  # beyond the expected rows (or none expected)
            self._resize(max(stop, 2 * self.extent))
        whole = data.shape == self.stage.shape
        lowlevel.write_rows(self.dataset, start, data,
                            (self._chunk_space, self._file_space) if whole else None)

    def trim(self, rows: int) -> None:
        if self.extent != rows:
            self._resize(rows)

    def _resize(self, rows: int) -> None:
        self.extent = rows
        self.dataset.set_extent((rows, *self.shape))
        self._file_space = self.dataset.get_space()


class StreamWriter:
    """Appends rows to the columns of one streamed concept (see the module's docstring)."""

    def __init__(self, store: StreamOwner, group: h5py.Group,
                 columns: Mapping[str, tuple[tuple[int, ...], Any]], chunk_rows: int,
                 expected_rows: int):
        self._store = store
        self._group = group
        self.name = group.name.rsplit("/", 1)[-1]
        self.chunk_rows = chunk_rows
        self._columns: list[_Column] = []
        parents: dict[str, h5py.Group] = {"": group}  # 'choc' looked up once, not per column
        for key, (shape, dtype) in columns.items():
            shape, dtype = tuple(int(n) for n in shape), np.dtype(dtype)
            lowlevel.check_path(key)
            folder, _, leaf = key.rpartition("/")
            parent = parents.get(folder)
            if parent is None:
                parent, _ = lowlevel.parent_group(group, f"{folder}/{leaf}")
                parents[folder] = parent
            dataset = lowlevel.new_column(parent, leaf, expected_rows, shape, dtype,
                                          chunk_rows, cache_bytes=0)
            self._columns.append(_Column(key, shape, dtype, dataset, chunk_rows, expected_rows))
        self._keys = {column.key for column in self._columns}
        self.rows = 0  # rows appended
        self._chunk_start = 0  # first row of the chunk being staged
        self._staged = 0  # rows of that chunk in the staging buffers
        self.synced_rows = 0  # ``rows`` as last written to the file's attribute (unflushed)
        self.flushed_rows = 0  # rows the file holds as of the last flush
        self.closed = False

    def append(self, data: Mapping[str, Any] | None = None, /, **columns: Any) -> None:
        """Append k rows to every column (all columns, same k).

        Column names with '/' can be passed as ``append({'choc/FN': a})`` or
        ``append(**{'choc/FN': a})``. An array with exactly the column's row shape counts
        as one row. Nothing is written when the arguments are refused.
        """
        if self.closed:
            raise RuntimeError(f"stream {self.name} is closed")
        given = {**(data or {}), **columns}
        if given.keys() != self._keys:
            missing, unknown = self._keys - given.keys(), given.keys() - self._keys
            raise ValueError(f"stream {self.name}: missing columns {sorted(missing)}, "
                             f"unknown columns {sorted(unknown)}")
        blocks: list[np.ndarray] = []
        count = None
        for column in self._columns:
            block = np.asarray(given[column.key], dtype=column.dtype)
            if block.ndim == len(column.shape):
                block = block[np.newaxis]
            if block.shape[1:] != column.shape:
                raise ValueError(f"stream {self.name}: column {column.key} rows have shape "
                                 f"{block.shape[1:]}, expected {column.shape}")
            if count is None:
                count = block.shape[0]
            elif block.shape[0] != count:
                raise ValueError(f"stream {self.name}: columns disagree on the row count")
            blocks.append(block)
        if not count:
            return
        done = 0
        while done < count:
            take = min(count - done, self.chunk_rows - self._staged)
            whole = self._staged == 0 and take == self.chunk_rows
            for column, block in zip(self._columns, blocks, strict=True):
                part = block[done:done + take]
                if whole and part.flags.c_contiguous:  # a whole chunk: no staging
                    column.write(self._chunk_start, part)
                    continue
                column.stage[self._staged:self._staged + take] = part
                if self._staged + take == self.chunk_rows:
                    column.write(self._chunk_start, column.stage)
            done += take
            self._staged += take
            if self._staged == self.chunk_rows:
                self._chunk_start += self.chunk_rows
                self._staged = 0
        self.rows += count
        self._store.changed(self.name)
        if self._store.flush_due():
            self.sync()
            self._store.flush()

    def sync(self) -> None:
        """Write the staged rows and the ``rows`` attribute (not flushed: the store does)."""
        if self.closed or self.synced_rows == self.rows:
            return
        if self._staged:
            for column in self._columns:
                column.write(self._chunk_start, column.stage[:self._staged])
        lowlevel.set_attr(self._group, "rows", self.rows)  # once every column holds them
        self.synced_rows = self.rows
        self._store.changed()

    def attrs(self, values: Mapping[str, Any]) -> None:
        """Add or update attributes of the streamed concept (e.g. counters at the end)."""
        self._store.write_concept_attrs(self._group, values)
        self._store.changed(self.name)

    def close(self, complete: bool = True) -> None:
        """Mark the stream finished (flushed); ``complete=False``: it was cut short."""
        if self.closed:
            return
        if self._group.id.valid:
            self.sync()
            for column in self._columns:  # rows expected but not computed
                column.trim(self.rows)
            lowlevel.set_attr(self._group, "complete", bool(complete))
            self._store.changed(self.name)
            self._store.flush()  # trimming freed file space: flush before it is reused
        self.closed = True
        self._store.stream_closed(self.name)

    def __enter__(self) -> StreamWriter:
        return self

    def __exit__(self, exc_type: object, *rest: object) -> None:
        self.close(complete=exc_type is None)
