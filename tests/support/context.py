"""A real results store in memory, and a RunContext around it, for tests that call
command implementations directly.

Commands always run with a results store (the interpreter gives them the run's), so
their tests give them one too: the same ``ResultsStore``, its HDF5 file kept in memory
(h5py's core driver without a backing store) — nothing on disk, about a millisecond.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ressort.base.diagnostics import Span
from ressort.commands.context import CommandCall, RunContext
from ressort.store.hdf5 import ResultsStore


def memory_store(name: str = "test.h5") -> ResultsStore:
    """A results store whose file lives in memory only."""
    return ResultsStore(name, in_memory=True)


def context(deck: str | Path = "t.comm", *, command: str = "", span: Span | None = None,
            target: str | None = None, keyword_spans: Mapping[str, Span] | None = None,
            namespace: Mapping[str, Any] | None = None, store: ResultsStore | None = None,
            **fields: Any) -> RunContext:
    """A context as the interpreter makes it, running ``command`` (called at ``span``,
    its result named ``target``), with an in-memory store unless ``store`` is given;
    ``fields``: other RunContext fields (units, options...)."""
    call = CommandCall(command, span, target, dict(keyword_spans or {}), dict(namespace or {}))
    return RunContext(deck_path=Path(deck), store=store if store is not None else memory_store(),
                      call=call, **fields)


def calling(ctx: RunContext, command: str, span: Span | None = None, **call: Any) -> RunContext:
    """``ctx`` now running ``command`` (as the interpreter sets it before each command)."""
    ctx.call = CommandCall(command, span, **call)
    return ctx
