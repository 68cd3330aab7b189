"""The results store: one HDF5 file per run, written as the run goes.

Everything a run produces lands in the file at once and is flushed, so a run that stops
half-way (error, Ctrl-C, SIGKILL) leaves a readable file whose root ``status`` says
``running``. The layout is documented in docs/results.md; the constants below are the
names it speaks of.

Writers: ``ResultsStore`` (``put`` a concept, ``open_stream`` for long transients,
``add_test``, ``add_message``, ``close``). Readers: the same object while the run goes
on (TEST_RESU reads results back through it) and ``open_results(path)`` afterwards; both
answer ``names()`` and ``get(name) -> StoredConcept``.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from collections.abc import Callable, Iterator, Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import h5py
import numpy as np

import engine
from engine.concepts import Concept
from engine.diagnostics import Diagnostic, Span
from engine.runtime import TestOutcome

LAYOUT_VERSION = 1
FINAL_STATUSES = ("ok", "nook", "error", "interrupted", "time-limit")
CONCEPTS, TESTS, MESSAGES = "concepts", "tests", "messages"
#: attributes the store writes on every concept group; ``to_store`` attrs may not use them
RESERVED_ATTRS = ("type", "command", "location", "complete", "streamed", "rows")

_STR = h5py.string_dtype("utf-8")
BLOCK_BYTES = 4 << 20  # a streamed block: the rows appended at once, all columns together
_MAX_BLOCK_ROWS = 1 << 16


def block_rows(row_bytes: int) -> int:
    """Rows of one streamed block, for rows of ``row_bytes`` bytes (all columns).

    Every column of a stream is chunked by this many rows, and a writer that appends
    blocks of this many rows (DYNA_VIBRA does) writes whole chunks only: nothing is
    written twice, and a flush after each block has little left to write.
    """
    return max(1, min(_MAX_BLOCK_ROWS, BLOCK_BYTES // max(1, row_bytes)))
_MAX_ERROR_CHARS = 8000

# (column, dtype) of the /tests and /messages tables; str columns are UTF-8 strings
TEST_COLUMNS: tuple[tuple[str, Any], ...] = (
    ("file", _STR), ("line", np.int64), ("col", np.int64), ("command", _STR),
    ("what", _STR), ("extracted", _STR), ("value_type", _STR),
    ("value", np.float64), ("value_imag", np.float64),
    ("expected", np.float64), ("expected_imag", np.float64),
    ("reference", _STR), ("legend", _STR), ("error", np.float64), ("tolerance", np.float64),
    ("criterion", _STR), ("verdict", _STR),
)
MESSAGE_COLUMNS: tuple[tuple[str, Any], ...] = (
    ("code", _STR), ("severity", _STR), ("message", _STR), ("file", _STR),
    ("line", np.int64), ("col", np.int64), ("path", _STR), ("hint", _STR),
)


def _now() -> str:
    return datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


# ============================================================================ reading


class StoredConcept:
    """Read access to one ``/concepts/<name>`` group.

    For streamed concepts only the committed rows (attribute ``rows``) are visible: a run
    killed during an append may leave a few extra rows in some columns.
    """

    def __init__(self, group: h5py.Group):
        self._group = group
        self.name = group.name.rsplit("/", 1)[-1]
        self.attrs = _read_attrs(group.attrs)
        self.type_name: str = self.attrs.get("type", "")
        self.command: str = self.attrs.get("command", "")
        self.location: str = self.attrs.get("location", "")
        self.streamed = bool(self.attrs.get("streamed", False))
        self.complete = bool(self.attrs.get("complete", False))
        self.links = {k[len("link_"):]: v for k, v in self.attrs.items() if k.startswith("link_")}

    @property
    def n_rows(self) -> int | None:
        """Committed rows of a streamed concept (None for ordinary concepts)."""
        if not self.streamed:
            return None
        return int(self._group.attrs.get("rows", 0))

    def keys(self) -> list[str]:
        """Paths of all datasets, subgroups walked (``'groups_no/MASSES'``)."""
        found: list[str] = []

        def visit(group: h5py.Group, prefix: str) -> None:
            for key, item in group.items():
                if isinstance(item, h5py.Group):
                    visit(item, f"{prefix}{key}/")
                else:
                    found.append(prefix + key)

        visit(self._group, "")
        return found

    def __contains__(self, path: str) -> bool:
        return path in self._group

    def _dataset(self, path: str) -> h5py.Dataset:
        item = self._group.get(path)
        if not isinstance(item, h5py.Dataset):
            raise KeyError(f"concept {self.name} has no dataset '{path}'")
        return item

    def shape(self, path: str) -> tuple[int, ...]:
        dataset = self._dataset(path)
        if self.streamed and dataset.ndim:
            return (min(dataset.shape[0], self.n_rows or 0), *dataset.shape[1:])
        return dataset.shape

    def array(self, path: str) -> Any:
        """The whole dataset: a numpy array, a list of str for string datasets."""
        dataset = self._dataset(path)
        if dataset.ndim == 0:
            value = dataset.asstr()[()] if h5py.check_string_dtype(dataset.dtype) else dataset[()]
            return value if isinstance(value, str) else np.asarray(value)
        return self.rows(path)

    def rows(self, path: str, start: int = 0, stop: int | None = None) -> Any:
        """Rows ``start:stop`` of a dataset, read from disk without loading the rest."""
        dataset = self._dataset(path)
        length = self.shape(path)[0]
        stop = length if stop is None else min(stop, length)
        start = max(0, start)
        if h5py.check_string_dtype(dataset.dtype):
            return [str(s) for s in dataset.asstr()[start:stop]] if stop > start else []
        if stop <= start:
            return np.empty((0, *dataset.shape[1:]), dtype=dataset.dtype)
        return dataset[start:stop]

    def attrs_of(self, path: str) -> dict[str, Any]:
        """Attributes of a subgroup or dataset inside the concept."""
        return _read_attrs(self._group[path].attrs)

    def __repr__(self) -> str:
        return f"StoredConcept({self.name!r}, type={self.type_name!r})"


class _Reading:
    """Read API shared by the live store and the standalone reader."""

    _file: h5py.File

    @property
    def attrs(self) -> dict[str, Any]:
        """Root attributes: engine, deck_path, status, ..."""
        return _read_attrs(self._file.attrs)

    @property
    def status(self) -> str:
        return str(self._file.attrs.get("status", ""))

    def names(self) -> list[str]:
        """Concept names in the order they were (last) written."""
        return list(self._file[CONCEPTS].keys())

    def get(self, name: str) -> StoredConcept:
        group = self._file[CONCEPTS].get(name)
        if group is None:
            raise KeyError(f"no concept '{name}' in the results")
        return StoredConcept(group)

    def __contains__(self, name: str) -> bool:
        return name in self._file[CONCEPTS]

    def tests(self) -> list[dict[str, Any]]:
        """The /tests table as one dict per comparison."""
        return _table_rows(self._file[TESTS])

    def messages(self) -> list[dict[str, Any]]:
        return _table_rows(self._file[MESSAGES])


class ResultsReader(_Reading):
    """A finished (or still running, or abandoned) results file opened read-only."""

    def __init__(self, path: Path | str):
        self.path = Path(path)
        # locking off: a file still open by a running engine can be inspected
        self._file = h5py.File(self.path, "r", locking=False)

    def close(self) -> None:
        if self._file.id.valid:
            self._file.close()

    def __enter__(self) -> ResultsReader:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def open_results(path: Path | str) -> ResultsReader:
    """Open a results file for reading (same ``names``/``get`` API as the live store)."""
    return ResultsReader(path)


# ============================================================================ writing


class StreamWriter:
    """Appends rows to the resizable columns of one streamed concept; nothing kept in RAM."""

    def __init__(self, store: ResultsStore, group: h5py.Group,
                 columns: dict[str, tuple[tuple[int, ...], np.dtype]]):
        self._store = store
        self._group = group
        self.name = group.name.rsplit("/", 1)[-1]
        self._columns = {key: (tuple(shape), np.dtype(dtype))
                         for key, (shape, dtype) in columns.items()}
        self._datasets = {key: group[key] for key in columns}
        self.rows = 0
        self.closed = False

    def append(self, data: Mapping[str, Any] | None = None, /, **columns: Any) -> None:
        """Append k rows to every column (all columns, same k); flushed on return.

        Column names with '/' can be passed as ``append({'choc/FN': a})`` or
        ``append(**{'choc/FN': a})``. An array with exactly the column's row shape counts
        as one row.
        """
        if self.closed:
            raise RuntimeError(f"stream {self.name} is closed")
        given = {**(data or {}), **columns}
        missing = self._columns.keys() - given.keys()
        unknown = given.keys() - self._columns.keys()
        if missing or unknown:
            raise ValueError(f"stream {self.name}: missing columns {sorted(missing)}, "
                             f"unknown columns {sorted(unknown)}")
        blocks: dict[str, np.ndarray] = {}
        count = None
        for key, (shape, dtype) in self._columns.items():
            block = np.asarray(given[key], dtype=dtype)
            if block.ndim == len(shape):
                block = block[np.newaxis]
            if block.shape[1:] != shape:
                raise ValueError(f"stream {self.name}: column {key} rows have shape "
                                 f"{block.shape[1:]}, expected {shape}")
            if count is None:
                count = block.shape[0]
            elif block.shape[0] != count:
                raise ValueError(f"stream {self.name}: columns disagree on the row count")
            blocks[key] = block
        if not count:
            return
        start, stop = self.rows, self.rows + count
        for key, block in blocks.items():
            dataset = self._datasets[key]
            if dataset.shape[0] < stop:  # beyond the expected rows (or none expected)
                dataset.resize(max(stop, 2 * dataset.shape[0]), axis=0)
            dataset.write_direct(np.ascontiguousarray(block),
                                 dest_sel=np.s_[start:stop] if block.ndim == 1 else
                                 np.s_[start:stop, ...])
        self.rows = stop
        self._group.attrs["rows"] = stop  # rows are committed once every column holds them
        self._store._forget(self.name)
        self._store._flush()

    def attrs(self, values: Mapping[str, Any]) -> None:
        """Add or update attributes of the streamed concept (e.g. counters at the end)."""
        for key in values:
            if key in RESERVED_ATTRS:
                raise ValueError(f"attribute '{key}' is reserved by the store")
        _write_attrs(self._group, values)
        self._store._forget(self.name)
        self._store._flush()

    def close(self, complete: bool = True) -> None:
        """Mark the stream finished; ``complete=False`` records that it was cut short."""
        if self.closed:
            return
        self.closed = True
        if self._group.id.valid:
            for dataset in self._datasets.values():
                if dataset.shape[0] != self.rows:  # rows expected but not computed
                    dataset.resize(self.rows, axis=0)
            self._group.attrs["complete"] = bool(complete)
            self._store._forget(self.name)
            self._store._flush()
        self._store._streams.pop(self.name, None)

    def __enter__(self) -> StreamWriter:
        return self

    def __exit__(self, exc_type: object, *rest: object) -> None:
        self.close(complete=exc_type is None)


class ResultsStore(_Reading):
    """The HDF5 file of one run, created (overwritten) on construction.

    ``status`` is ``running`` until ``close``; close sets ``finished``, ``error`` and last
    ``status``. Every write is flushed before the method returns.
    """

    def __init__(self, path: Path | str, *, deck_path: Path | str | None = None,
                 deck_sha256: str | None = None, engine_version: str | None = None,
                 commit_seconds: float = 0.5):
        self.path = Path(path)
        self.commit_seconds = commit_seconds
        self._tests_written = time.monotonic()
        # no file lock: readers (``open_results``, plain h5py) may look while the run goes on
        self._file = h5py.File(self.path, "w", track_order=True, locking=False)
        self._streams: dict[str, StreamWriter] = {}
        self._reads: dict[str, dict[Any, Any]] = {}  # what was read back, per concept
        self._tests = _Table(self._file.create_group(TESTS, track_order=True), TEST_COLUMNS)
        self._messages = _Table(self._file.create_group(MESSAGES, track_order=True),
                                MESSAGE_COLUMNS)
        self._file.create_group(CONCEPTS, track_order=True)
        self.nook_count = 0
        if deck_sha256 is None and deck_path is not None and Path(deck_path).is_file():
            deck_sha256 = hashlib.sha256(Path(deck_path).read_bytes()).hexdigest()
        _write_attrs(self._file, {
            "engine": "ressort",
            "engine_version": engine_version or engine.__version__,
            "layout_version": LAYOUT_VERSION,
            "deck_path": str(deck_path) if deck_path is not None else "",
            "deck_sha256": deck_sha256 or "",
            "started": _now(),
            "finished": "",
            "error": "",
            "status": "running",
        })
        self._flush()

    @property
    def closed(self) -> bool:
        return not self._file.id.valid

    def _flush(self) -> None:
        self._messages.write_pending()
        self._file.flush()

    def commit(self, *, force: bool = False) -> None:
        """Write and flush the queued test comparisons once ``commit_seconds`` have
        passed since they were last written (or with ``force``).

        The interpreter calls this after every command: comparisons reach the file in
        batches, at most ``commit_seconds`` after they were made, and all of them when
        the run ends, however it ends (a SIGKILL loses at most that last interval).
        Writing the 17 columns of /tests costs about 1 ms per batch: per comparison,
        as TEST_RESU used to do, that was most of the time a comparison took.
        """
        if not self._tests.pending:
            return
        if force or time.monotonic() - self._tests_written >= self.commit_seconds:
            self._tests.write_pending()
            self._tests_written = time.monotonic()
            self._flush()

    def tests(self) -> list[dict[str, Any]]:
        self.commit(force=True)
        return super().tests()

    # ------------------------------------------------------------------ concepts

    def _forget(self, name: str) -> None:
        """Drop what was read of ``name``: it is being rewritten or extended."""
        self._reads.pop(name, None)

    def get(self, name: str) -> StoredConcept:
        """As the reader's ``get``; kept until the concept is written again (reading a
        group's attributes costs about a millisecond, TEST_RESU asks once per occurrence)."""
        reads = self._reads.setdefault(name, {})
        if "concept" not in reads:
            reads["concept"] = super().get(name)
        return reads["concept"]

    def memo(self, name: str, key: Any, build: Callable[[], Any]) -> Any:
        """``build()`` once per ``key`` for as long as ``name`` is not written again
        (``views.read_back`` keeps the arrays it read back from the file here)."""
        reads = self._reads.setdefault(name, {})
        if key not in reads:
            reads[key] = build()
        return reads[key]

    def _fresh_group(self, name: str, type_name: str, command: str,
                     span: Span | str | None, streamed: bool) -> h5py.Group:
        if not name or "/" in name or name in (".", ".."):
            raise ValueError(f"invalid concept name {name!r}")
        stream = self._streams.get(name)
        if stream is not None:
            stream.close(complete=False)
        concepts = self._file[CONCEPTS]
        if name in concepts:
            del concepts[name]
        self._forget(name)
        group = concepts.create_group(name, track_order=True)
        group.attrs["type"] = type_name
        group.attrs["command"] = command
        group.attrs["location"] = str(span) if span is not None else ""
        group.attrs["streamed"] = streamed
        group.attrs["complete"] = False
        return group

    def put(self, name: str, concept: Concept, *, command: str = "",
            span: Span | str | None = None) -> None:
        """Write (or replace) ``/concepts/<name>`` from ``concept.to_store()``."""
        stored = concept.to_store()
        group = self._fresh_group(name, concept.type_name, command, span, streamed=False)
        for key in stored.attrs:
            if key in RESERVED_ATTRS:
                raise ValueError(f"{type(concept).__name__}.to_store: attribute '{key}' "
                                 "is reserved by the store")
        _write_attrs(group, stored.attrs)
        _write_attrs(group, _links(concept))
        for key, value in stored.arrays.items():
            _write_value(group, key, value)
        group.attrs["complete"] = True
        self._forget(name)
        self._flush()

    def open_stream(self, name: str, type_name: str, attrs: Mapping[str, Any],
                    columns: Mapping[str, tuple[tuple[int, ...], Any]], *, command: str = "",
                    span: Span | str | None = None,
                    expected_rows: int | None = None) -> StreamWriter:
        """Create ``/concepts/<name>`` with one resizable dataset per column.

        ``columns`` maps a column path (``'DEPL'``, ``'choc/FORCE_NORMALE'``) to
        (row shape, dtype); the first dimension of each dataset grows with ``append``.
        ``expected_rows`` (the archived instants a transient will have) sizes the
        datasets at once, so appending never resizes them: a resize per block was a
        third of the streaming time. Only the ``rows`` attribute tells how many rows
        are written; ``close`` trims the datasets to it.
        """
        group = self._fresh_group(name, type_name, command, span, streamed=True)
        group.attrs["rows"] = 0
        for key in attrs:
            if key in RESERVED_ATTRS:
                raise ValueError(f"attribute '{key}' is reserved by the store")
        _write_attrs(group, attrs)
        chunk_rows = block_rows(sum(
            np.dtype(dtype).itemsize * int(np.prod(tuple(shape), dtype=np.int64))
            for shape, dtype in columns.values()))
        for key, (shape, dtype) in columns.items():
            shape = tuple(int(n) for n in shape)
            dtype = np.dtype(dtype)
            parent, leaf = _parent(group, key)
            parent.create_dataset(leaf, shape=(max(0, int(expected_rows or 0)), *shape),
                                  maxshape=(None, *shape), chunks=(chunk_rows, *shape),
                                  dtype=dtype)
        writer = StreamWriter(self, group, {k: tuple(v) for k, v in columns.items()})
        self._streams[name] = writer
        self._flush()
        return writer

    # ------------------------------------------------------------------ tests and messages

    def add_test(self, outcome: TestOutcome) -> None:
        """Queue one comparison for /tests (written by ``commit``, at the command's end)."""
        span = outcome.span
        value_type = _value_type(outcome.value, outcome.expected)
        self._tests.append({
            "file": span.file if span else "",
            "line": span.line if span else 0,
            "col": span.col if span else 0,
            "command": outcome.command,
            "what": outcome.what,
            "extracted": json.dumps(outcome.extracted, default=_json_default, sort_keys=False),
            "value_type": value_type,
            "value": _real(outcome.value),
            "value_imag": _imag(outcome.value),
            "expected": _real(outcome.expected),
            "expected_imag": _imag(outcome.expected),
            "reference": outcome.reference,
            "legend": outcome.legend or "",
            "error": float(outcome.error),
            "tolerance": float(outcome.tolerance),
            "criterion": outcome.criterion,
            "verdict": outcome.status,
        })
        if not outcome.ok:
            self.nook_count += 1

    def add_message(self, diagnostic: Diagnostic) -> None:
        """Append one warning or error to /messages (flushed at once)."""
        span = diagnostic.span
        self._messages.append({
            "code": diagnostic.code,
            "severity": diagnostic.severity,
            "message": diagnostic.message,
            "file": span.file if span else "",
            "line": span.line if span else 0,
            "col": span.col if span else 0,
            "path": diagnostic.path or "",
            "hint": diagnostic.hint or "",
        })
        self._flush()

    # ------------------------------------------------------------------ end of run

    def close(self, status: str, error: str | None = None) -> None:
        """Finish the file: open streams are marked incomplete, ``status`` is written last."""
        if self.closed:
            return
        if status not in FINAL_STATUSES:
            raise ValueError(f"status must be one of {FINAL_STATUSES}, not {status!r}")
        for stream in list(self._streams.values()):
            stream.close(complete=False)
        self._tests.write_pending()
        self._file.attrs["finished"] = _now()
        # attributes are limited to 64 KiB; the full text stays in /messages
        self._file.attrs["error"] = _text(error or "")[:_MAX_ERROR_CHARS]
        self._flush()
        self._file.attrs["status"] = status
        self._flush()
        self._file.close()

    def __enter__(self) -> ResultsStore:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 traceback: object) -> None:
        if self.closed:
            return
        if exc_type is None:
            self.close("nook" if self.nook_count else "ok")
        elif issubclass(exc_type, KeyboardInterrupt):
            self.close("interrupted", str(exc) or "interrupted by the user")
        else:
            self.close("error", str(exc) or exc_type.__name__)


# ============================================================================ helpers


class _Table:
    """A growing table stored as one 1-D dataset per column plus a ``rows`` attribute.

    Rows are collected in memory and written together by ``write_pending``: one resize
    and one write per column for a whole batch, instead of per row (measured: ~9 ms per
    TEST_RESU comparison when every row resized 17 datasets and flushed the file).
    """

    def __init__(self, group: h5py.Group, columns: tuple[tuple[str, Any], ...]):
        self._group = group
        self._columns = columns
        group.attrs["columns"] = np.array([c for c, _ in columns], dtype=_STR)
        group.attrs["rows"] = 0
        for column, dtype in columns:
            group.create_dataset(column, shape=(0,), maxshape=(None,), chunks=(256,),
                                 dtype=dtype)
        self._datasets = [(group[column], dtype) for column, dtype in columns]
        self.rows = 0
        self._pending: list[dict[str, Any]] = []

    def append(self, row: dict[str, Any]) -> None:
        """Queue one row; it reaches the file at the next ``write_pending``."""
        self._pending.append(row)

    @property
    def pending(self) -> bool:
        return bool(self._pending)

    def write_pending(self) -> None:
        """Write the queued rows, then the ``rows`` attribute (rows are committed once
        every column holds them)."""
        if not self._pending:
            return
        start, stop = self.rows, self.rows + len(self._pending)
        for (column, _), (dataset, dtype) in zip(self._columns, self._datasets, strict=True):
            values = [row[column] for row in self._pending]
            if dtype is _STR:
                block = np.array([_text(v) for v in values], dtype=object)
            else:
                block = np.array(values, dtype=dtype)
            dataset.resize(stop, axis=0)
            dataset[start:stop] = block
        self.rows = stop
        self._group.attrs["rows"] = stop
        self._pending.clear()


def _table_rows(group: h5py.Group) -> list[dict[str, Any]]:
    count = int(group.attrs.get("rows", 0))
    columns = [str(c) for c in group.attrs.get("columns", [])]
    data = {}
    for column in columns:
        dataset = group[column]
        if h5py.check_string_dtype(dataset.dtype):
            data[column] = [str(s) for s in dataset.asstr()[:count]]
        else:
            data[column] = [v.item() for v in dataset[:count]]
    return [{c: data[c][i] for c in columns} for i in range(count)]


def _parent(group: h5py.Group, path: str) -> tuple[h5py.Group, str]:
    """The (created if needed) group holding ``path``'s last component, and that component."""
    parts = path.split("/")
    if any(p in ("", ".", "..") for p in parts):
        raise ValueError(f"invalid store path {path!r}")
    for part in parts[:-1]:
        item = group.get(part)
        group = item if item is not None else group.create_group(part, track_order=True)
    return group, parts[-1]


def _write_value(group: h5py.Group, key: str, value: Any) -> None:
    """One entry of ``Stored.arrays``: arrays, str lists, 0-d numbers, dicts (subgroups)."""
    if value is None:
        return
    if isinstance(value, Mapping):
        parent, leaf = _parent(group, key)
        sub = parent.get(leaf)
        if sub is None:
            sub = parent.create_group(leaf, track_order=True)
        for inner, item in value.items():
            _write_value(sub, str(inner), item)
        return
    parent, leaf = _parent(group, key)
    if isinstance(value, str):
        parent.create_dataset(leaf, data=_text(value), dtype=_STR)
        return
    if isinstance(value, list | tuple) and all(isinstance(v, str) for v in value):
        parent.create_dataset(leaf, data=np.array([_text(v) for v in value], dtype=_STR),
                              dtype=_STR)
        return
    array = np.asarray(value)
    if array.dtype.kind == "O" and not all(isinstance(v, str) for v in array.ravel()):
        raise TypeError(f"cannot store '{key}': object array; store ragged data as a dict "
                        "of offsets and values")
    if array.dtype.kind in "USO":
        parent.create_dataset(leaf, data=np.array([str(v) for v in array.ravel()], dtype=_STR)
                              .reshape(array.shape), dtype=_STR)
        return
    parent.create_dataset(leaf, data=array)


def _text(value: str) -> str:
    """HDF5 variable-length strings cannot hold NUL: keep it visible as an escape."""
    return value.replace("\x00", "\\x00")


def _attr_value(value: Any) -> Any:
    if isinstance(value, str):
        return _text(value)
    if isinstance(value, str | bool | int | float | complex | np.generic):
        return value
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, list | tuple):
        if all(isinstance(v, str) for v in value):
            return np.array(list(value), dtype=_STR)
        return np.asarray(value)
    if isinstance(value, np.ndarray):
        return np.array([str(v) for v in value], dtype=_STR) if value.dtype.kind in "USO" else value
    if isinstance(value, Mapping):
        return json.dumps(value, default=_json_default)
    if isinstance(value, Concept):
        return value.name
    return str(value)


def _write_attrs(target: h5py.Group | h5py.File, values: Mapping[str, Any]) -> None:
    for key, value in values.items():
        if value is not None:
            target.attrs[key] = _attr_value(value)


def _read_attrs(attrs: h5py.AttributeManager) -> dict[str, Any]:
    result: dict[str, Any] = {}
    for key, value in attrs.items():
        if isinstance(value, bytes):
            value = value.decode("utf-8", "replace")
        elif isinstance(value, np.ndarray) and value.dtype.kind == "O":
            value = [v.decode() if isinstance(v, bytes) else str(v) for v in value]
        elif isinstance(value, np.generic):
            value = value.item()
        result[key] = value
    return result


def _links(concept: Concept) -> dict[str, Any]:
    """``link_<field>`` attributes naming the concepts this one refers to."""
    if not dataclasses.is_dataclass(concept):
        return {}
    links: dict[str, Any] = {}
    for item in dataclasses.fields(concept):
        value = getattr(concept, item.name, None)
        if isinstance(value, Concept) and value.name:
            links[f"link_{item.name}"] = value.name
        elif (isinstance(value, list | tuple) and value
              and all(isinstance(v, Concept) for v in value)):
            links[f"link_{item.name}"] = [v.name for v in value]
    return links


def _value_type(value: Any, expected: Any) -> str:
    if isinstance(value, complex | np.complexfloating) or isinstance(
            expected, complex | np.complexfloating):
        return "C"
    if isinstance(value, int | np.integer) and not isinstance(value, bool):
        return "I"
    return "R"


def _real(value: Any) -> float:
    return float(value.real) if isinstance(value, complex | np.complexfloating) else float(value)


def _imag(value: Any) -> float:
    return float(value.imag) if isinstance(value, complex | np.complexfloating) else 0.0


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, complex):
        return {"re": value.real, "im": value.imag}
    if isinstance(value, Concept):
        return value.name or value.type_name
    if isinstance(value, set | frozenset):
        return sorted(value, key=str)
    return str(value)


def iter_rows(concept: StoredConcept, path: str, block: int = 10_000) -> Iterator[np.ndarray]:
    """Blocks of at most ``block`` rows of a (streamed) column, for bounded-memory reading."""
    total = concept.shape(path)[0]
    for start in range(0, total, block):
        yield concept.rows(path, start, start + block)
