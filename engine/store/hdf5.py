"""The results store: one HDF5 file per run, written as the run goes.

Concepts and messages reach the file at the end of the command that made them, a
transient's rows as they stream, and the file is flushed at the end of every command
that wrote to it, about once a second while a transient streams, and at the end of the
run (``ResultsStore``'s docstring; what a ``kill -9`` keeps is in docs/results.md).
A run that stops half-way (error, Ctrl-C, SIGKILL) leaves a readable file whose root
``status`` says ``running``. The layout is documented in docs/results.md; the constants
below are the names it speaks of.

Writers: ``ResultsStore`` (``put`` a concept, ``open_stream`` for long transients,
``add_test``, ``add_message``, ``close``). Readers: the same object while the run goes
on (TEST_RESU reads results back through it) and ``open_results(path)`` afterwards; both
answer ``names()`` and ``get(name) -> StoredConcept``.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import itertools
import json
import time
from collections.abc import Callable, Iterator, Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import h5py
import numpy as np

import ressort
from ressort.base.concepts import Concept
from ressort.base.diagnostics import Diagnostic, Span
from ressort.base.outcomes import TestOutcome
from ressort.store import lowlevel
from ressort.store.lowlevel import parent_group as _parent
from ressort.store.stream import StreamOwner, StreamWriter

LAYOUT_VERSION = 1
FINAL_STATUSES = ("ok", "nook", "error", "interrupted", "time-limit")
CONCEPTS, TESTS, MESSAGES = "concepts", "tests", "messages"
#: attributes the store writes on every concept group; ``to_store`` attrs may not use them
RESERVED_ATTRS = ("type", "command", "location", "complete", "streamed", "rows")

_STR = h5py.string_dtype("utf-8")
BLOCK_BYTES = 8 << 20  # a streamed block: the rows appended at once, all columns together
# (measured, seed rows: 8 MB streamed about 20 % faster than 4 MB, 16 MB 5 % more)
_MAX_BLOCK_ROWS = 1 << 16


def block_rows(row_bytes: int) -> int:
    """Rows of one streamed block, for rows of ``row_bytes`` bytes (all columns).

    Every column of a stream is chunked by this many rows, and a writer that appends
    blocks of this many rows (DYNA_VIBRA does) has them written as they are, without
    staging (engine/store/stream.py); per-call costs are paid once per block.
    """
    return max(1, min(_MAX_BLOCK_ROWS, BLOCK_BYTES // max(1, row_bytes)))


def stream_rows(columns: Mapping[str, tuple[tuple[int, ...], Any]]) -> int:
    """``block_rows`` for the columns of a stream ({path: (row shape, dtype)})."""
    return block_rows(sum(np.dtype(dtype).itemsize * int(np.prod(tuple(shape), dtype=np.int64))
                          for shape, dtype in columns.values()))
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


_MEMORY_FILES = itertools.count(1)  # in-memory stores: a name of their own each


def _now() -> str:
    return datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%S.%fZ")


# ============================================================================ reading


class StoredConcept:
    """Read access to one ``/concepts/<name>`` group.

    For streamed concepts only the committed rows (attribute ``rows``) are visible: a run
    killed during an append may leave a few extra rows in some columns. A view shows the
    concept as it was when the view was made (the live store makes a new one whenever
    the concept is written again); it keeps the datasets it opened, with their shape and
    type (each h5py lookup costs a fraction of a millisecond, TEST_RESU makes many).
    """

    def __init__(self, group: h5py.Group, name: str | None = None):
        self._group = group
        self._datasets: dict[str, tuple[h5py.Dataset, tuple[int, ...], np.dtype, bool]] = {}
        self._some: dict[str, Any] = {}  # attributes read one by one, before ``attrs``
        self.name = name if name is not None else group.name.rsplit("/", 1)[-1]

    @functools.cached_property
    def attrs(self) -> dict[str, Any]:
        """All the group's attributes (read at the first use: reading one costs about
        0.1 ms, and TEST_RESU's read-back only needs ``type``)."""
        return _read_attrs(self._group.attrs)

    def _attr(self, key: str, default: Any) -> Any:
        if "attrs" in self.__dict__:
            return self.attrs.get(key, default)
        if key not in self._some:
            raw = self._group.attrs.get(key)
            self._some[key] = default if raw is None else _read_attrs({key: raw})[key]
        return self._some[key]

    @property
    def type_name(self) -> str:
        return self._attr("type", "")

    @property
    def command(self) -> str:
        return self._attr("command", "")

    @property
    def location(self) -> str:
        return self._attr("location", "")

    @property
    def streamed(self) -> bool:
        return bool(self._attr("streamed", False))

    @property
    def complete(self) -> bool:
        return bool(self._attr("complete", False))

    @property
    def links(self) -> dict[str, Any]:
        return {k[len("link_"):]: v for k, v in self.attrs.items() if k.startswith("link_")}

    @property
    def n_rows(self) -> int | None:
        """Committed rows of a streamed concept (None for ordinary concepts)."""
        if not self.streamed:
            return None
        return int(self._attr("rows", 0))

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

    def _dataset(self, path: str) -> tuple[h5py.Dataset, tuple[int, ...], np.dtype, bool]:
        """(dataset, visible shape, dtype, holds strings) of ``path``, opened once."""
        found = self._datasets.get(path)
        if found is None:
            item = self._group.get(path)
            if not isinstance(item, h5py.Dataset):
                raise KeyError(f"concept {self.name} has no dataset '{path}'")
            shape = item.shape
            if self.streamed and shape:
                shape = (min(shape[0], self.n_rows or 0), *shape[1:])
            found = (item, shape, item.dtype, h5py.check_string_dtype(item.dtype) is not None)
            self._datasets[path] = found
        return found

    def shape(self, path: str) -> tuple[int, ...]:
        return self._dataset(path)[1]

    def array(self, path: str) -> Any:
        """The whole dataset: a numpy array, a list of str for string datasets."""
        dataset, shape, _, text = self._dataset(path)
        if not shape:
            value = dataset.asstr()[()] if text else dataset[()]
            return value if isinstance(value, str) else np.asarray(value)
        return self.rows(path)

    def rows(self, path: str, start: int = 0, stop: int | None = None) -> Any:
        """Rows ``start:stop`` of a dataset, read from disk without loading the rest."""
        dataset, shape, dtype, text = self._dataset(path)
        length = shape[0]
        stop = length if stop is None else min(stop, length)
        start = max(0, start)
        if text:
            return [str(s) for s in dataset.asstr()[start:stop]] if stop > start else []
        if stop <= start:
            return np.empty((0, *shape[1:]), dtype=dtype)
        return dataset[start:stop]

    def attrs_of(self, path: str) -> dict[str, Any]:
        """Attributes of a subgroup or dataset inside the concept."""
        return _read_attrs(self._group[path].attrs)

    def __repr__(self) -> str:
        return f"StoredConcept({self.name!r}, type={self.type_name!r})"


class _Reading:
    """Read API shared by the live store and the standalone reader."""

    _file: h5py.File
    _concepts: h5py.Group

    @property
    def attrs(self) -> dict[str, Any]:
        """Root attributes: engine, deck_path, status, ..."""
        return _read_attrs(self._file.attrs)

    @property
    def status(self) -> str:
        return str(self._file.attrs.get("status", ""))

    def names(self) -> list[str]:
        """Concept names in the order they were (last) written."""
        return list(self._concepts.keys())

    def get(self, name: str) -> StoredConcept:
        group = self._concepts.get(name)
        if group is None:
            raise KeyError(f"no concept '{name}' in the results")
        return StoredConcept(group, name)

    def __contains__(self, name: str) -> bool:
        return name in self._concepts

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
        self._concepts = self._file[CONCEPTS]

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


class ResultsStore(_Reading, StreamOwner):
    """The HDF5 file of one run, created (overwritten) on construction.

    ``status`` is ``running`` until ``close``; close sets ``finished``, ``error`` and last
    ``status``. What survives a ``kill -9`` is what was flushed (docs/results.md, "What a
    killed run keeps"): the file is flushed at the end of every command that wrote to it
    (``commit``), about every ``flush_seconds`` while a transient streams (at its first
    block after that), before the space of a replaced concept can be reused, and at
    ``close``. Flushing after every write, as the store did, was a third of the store's
    time in a small deck and a tenth of a stream's.

    ``in_memory``: the file is kept in memory and never written to disk (HDF5's core
    driver without a backing store), for results thrown away once read: the tests of
    single commands, which run with a real store as every command does.
    """

    def __init__(self, path: Path | str, *, deck_path: Path | str | None = None,
                 deck_sha256: str | None = None, engine_version: str | None = None,
                 commit_seconds: float = 0.5, flush_seconds: float = 1.0,
                 in_memory: bool = False):
        self.path = Path(path)
        self.commit_seconds = commit_seconds
        self.flush_seconds = flush_seconds
        self._tests_written = self._flushed = time.monotonic()
        self._dirty = True
        # no file lock: readers (``open_results``, plain h5py) may look while the run goes on
        if in_memory:  # HDF5 refuses two open files of one name, even in memory
            name = f"{self.path}.{next(_MEMORY_FILES)}"
            self._file = h5py.File(name, "w", track_order=True, locking=False, driver="core",
                                   backing_store=False)
        else:
            self._file = h5py.File(self.path, "w", track_order=True, locking=False)
        self._streams: dict[str, StreamWriter] = {}
        self._reads: dict[str, dict[Any, Any]] = {}  # what was read back, per concept
        self._tests = _Table(lowlevel.new_group(self._file, TESTS), TEST_COLUMNS)
        self._messages = _Table(lowlevel.new_group(self._file, MESSAGES), MESSAGE_COLUMNS)
        self._concepts = lowlevel.new_group(self._file, CONCEPTS)
        self.nook_count = 0
        if deck_sha256 is None and deck_path is not None and Path(deck_path).is_file():
            deck_sha256 = hashlib.sha256(Path(deck_path).read_bytes()).hexdigest()
        _write_attrs(self._file, {
            "engine": "ressort",
            "engine_version": engine_version or ressort.__version__,
            "layout_version": LAYOUT_VERSION,
            "deck_path": str(deck_path) if deck_path is not None else "",
            "deck_sha256": deck_sha256 or "",
            "started": _now(),
            "finished": "",
            "error": "",
            "status": "running",
        })
        self.flush()

    @property
    def closed(self) -> bool:
        return not self._file.id.valid

    # ------------------------------------------------------------------ StreamOwner

    def changed(self, name: str | None = None) -> None:
        """Something was written that the next flush must carry to the file; ``name``:
        that concept changed, what was read back of it is dropped."""
        if name is not None:
            self._forget_reads(name)
        self._dirty = True

    def flush_due(self) -> bool:
        return time.monotonic() - self._flushed >= self.flush_seconds

    def flush(self) -> None:
        """Write the queued messages, then flush the file if anything changed."""
        if self._messages.pending:
            self._messages.write_pending()
            self._dirty = True
        if self._dirty:
            self._file.flush()
            self._dirty = False
            for stream in self._streams.values():
                stream.flushed_rows = stream.synced_rows
        self._flushed = time.monotonic()

    def stream_closed(self, name: str) -> None:
        self._streams.pop(name, None)

    def commit(self, *, force: bool = False) -> None:
        """End of a command: write the queued test comparisons once ``commit_seconds``
        have passed since they were last written (or with ``force``), then flush what
        the command wrote.

        The interpreter calls this after every command, so a command's concepts and
        messages are on disk before the next command starts (which may run for hours).
        Comparisons reach the file in batches, at most ``commit_seconds`` after they
        were made, and all of them when the run ends, however it ends (a SIGKILL loses
        at most that last interval). Writing the 17 columns of /tests costs about 1 ms
        per batch: per comparison, as TEST_RESU used to do, that was most of the time a
        comparison took.
        """
        if self._tests.pending and (
                force or time.monotonic() - self._tests_written >= self.commit_seconds):
            self._tests.write_pending()
            self._tests_written = time.monotonic()
            self._dirty = True
        if self._dirty or self._messages.pending:
            self.flush()

    def tests(self) -> list[dict[str, Any]]:
        self.commit(force=True)
        return super().tests()

    def messages(self) -> list[dict[str, Any]]:
        self.flush()
        return super().messages()

    # ------------------------------------------------------------------ concepts

    def _forget_reads(self, name: str) -> None:
        """Drop what was read of ``name``: it is being rewritten or extended."""
        self._reads.pop(name, None)

    def get(self, name: str) -> StoredConcept:
        """As the reader's ``get``; kept until the concept is written again (reading a
        group's attributes costs about a millisecond, TEST_RESU asks once per occurrence)."""
        stream = self._streams.get(name)
        if stream is not None:  # its latest rows, as this process sees the file
            stream.sync()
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
        """A new, empty ``/concepts/<name>`` with the store's attributes; ``complete``
        only for streams (False until closed): an ordinary concept gets it at the end
        of ``put``, and nothing in between reaches the file (no flush)."""
        if not name or "/" in name or name in (".", ".."):
            raise ValueError(f"invalid concept name {name!r}")
        stream = self._streams.get(name)
        if stream is not None:
            stream.close(complete=False)
        concepts = self._concepts
        self._forget_reads(name)
        if name in concepts:
            del concepts[name]
            # the flushed file still points at the old group: flush before HDF5 reuses
            # its space for new data, or a kill -9 would leave the old group garbled
            self.changed()
            self.flush()
        group = lowlevel.new_group(concepts, name)
        for key, value in (("type", type_name), ("command", command),
                           ("location", str(span) if span is not None else ""),
                           ("streamed", streamed)):
            lowlevel.set_attr(group, key, value)
        if streamed:
            lowlevel.set_attr(group, "complete", False)
        self.changed()
        return group

    def write_concept_attrs(self, group: h5py.Group, values: Mapping[str, Any]) -> None:
        _check_reserved(values)
        _write_attrs(group, values)
        self.changed()

    def put(self, name: str, concept: Concept, *, command: str = "",
            span: Span | str | None = None) -> None:
        """Write (or replace) ``/concepts/<name>`` from ``concept.to_store()``; flushed
        at the end of the command (``commit``)."""
        stored = concept.to_store()
        _check_reserved(stored.attrs, f"{type(concept).__name__}.to_store: ")
        group = self._fresh_group(name, concept.type_name, command, span, streamed=False)
        complete = False
        try:
            _write_attrs(group, stored.attrs)
            _write_attrs(group, _links(concept))
            for key, value in stored.arrays.items():
                _write_value(group, key, value)
            complete = True
        finally:  # last: a concept that could not be written says so
            lowlevel.set_attr(group, "complete", complete)
            self._forget_reads(name)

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
        _check_reserved(attrs)
        for key in columns:  # refused before anything is written
            lowlevel.check_path(key)
        group = self._fresh_group(name, type_name, command, span, streamed=True)
        lowlevel.set_attr(group, "rows", 0)
        _write_attrs(group, attrs)
        expected = max(0, int(expected_rows or 0))
        # a short transient is one chunk: no chunk padded beyond the rows it will hold
        chunk_rows = min(stream_rows(columns), expected) if expected else stream_rows(columns)
        writer = StreamWriter(self, group, columns, chunk_rows, expected)
        self._streams[name] = writer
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
        """Queue one warning or error for /messages (written and flushed at the end of
        the command, ``commit``, and at ``close``)."""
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
        self.changed()  # written at the end of the command (``commit``)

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
        lowlevel.set_attr(self._file, "finished", _now())
        # attributes are limited to 64 KiB; the full text stays in /messages
        lowlevel.set_attr(self._file, "error", _text(error or "")[:_MAX_ERROR_CHARS])
        self.changed()
        self.flush()
        lowlevel.set_attr(self._file, "status", status)  # last, once all the rest is on disk
        self.changed()
        self.flush()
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
        lowlevel.set_attr(group, "columns", np.array([c for c, _ in columns], dtype=_STR))
        lowlevel.set_attr(group, "rows", 0)
        self._datasets = [(lowlevel.new_column(group, column, 0, (), np.dtype(dtype), 256),
                           dtype) for column, dtype in columns]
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
            dataset.set_extent((stop,))
            lowlevel.write_rows(dataset, start, block)
        self.rows = stop
        lowlevel.set_attr(self._group, "rows", stop)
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


def _write_value(group: h5py.Group, key: str, value: Any) -> None:
    """One entry of ``Stored.arrays``: arrays, str lists, 0-d numbers, dicts (subgroups)."""
    if value is None:
        return
    if isinstance(value, Mapping):
        parent, leaf = _parent(group, key)
        sub = parent.get(leaf)
        if sub is None:
            sub = lowlevel.new_group(parent, leaf)
        for inner, item in value.items():  # names from the deck: escaped, never refused
            _write_value(sub, lowlevel.escape_name(str(inner)), item)
        return
    parent, leaf = _parent(group, key)
    if isinstance(value, str):
        lowlevel.new_dataset(parent, leaf, np.array(_text(value), dtype=_STR))
        return
    if isinstance(value, list | tuple) and all(isinstance(v, str) for v in value):
        lowlevel.new_dataset(parent, leaf, np.array([_text(v) for v in value], dtype=_STR))
        return
    array = np.asarray(value)
    if array.dtype.kind == "O" and not all(isinstance(v, str) for v in array.ravel()):
        raise TypeError(f"cannot store '{key}': object array; store ragged data as a dict "
                        "of offsets and values")
    if array.dtype.kind in "USO":
        lowlevel.new_dataset(parent, leaf, np.array([str(v) for v in array.ravel()],
                                                    dtype=_STR).reshape(array.shape))
        return
    lowlevel.new_dataset(parent, leaf, lowlevel.as_array(array))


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
            lowlevel.set_attr(target, key, _attr_value(value))


def _check_reserved(attrs: Mapping[str, Any], who: str = "") -> None:
    for key in attrs:
        if key in RESERVED_ATTRS:
            raise ValueError(f"{who}attribute '{key}' is reserved by the store")


def _read_attrs(attrs: h5py.AttributeManager | Mapping[str, Any]) -> dict[str, Any]:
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
              and all(isinstance(v, Concept) and v.name for v in value)):  # unnamed: copies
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
