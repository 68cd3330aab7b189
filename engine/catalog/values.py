"""The values the catalog checker works on, at run time and statically.

At run time ``bind`` receives plain Python values (numbers, str, tuples, dicts from
``_F``, concept objects, ``Output`` markers). Statically, before anything runs, the deck's
expressions are reduced to the small set of stand-ins below: a literal when it can be
folded, ``StaticConcept`` for a name produced by an earlier command, ``StaticSeq`` and
``StaticFactor`` for tuples and ``_F(...)`` with their source spans, ``UNKNOWN`` for
anything that only the run can tell. One checker (``ressort.catalog.check``) accepts both
worlds, so the static and the run-time verdicts cannot drift apart.
"""

from __future__ import annotations

from dataclasses import field
from typing import Any

from ressort.base.diagnostics import Span
from ressort.base.records import record


class _Marker:
    """A named sentinel that prints as its name (shows up in messages and reprs)."""

    __slots__ = ("label",)

    def __init__(self, label: str):
        self.label = label

    def __repr__(self) -> str:
        return self.label

    def __bool__(self) -> bool:
        return False


UNKNOWN = _Marker("UNKNOWN")  # a value that only the run can tell
ABSENT = _Marker("ABSENT")  # a keyword that was not given and has no default
MISSING = _Marker("MISSING")  # "no default" in a catalog entry


@record(frozen=True)
class Output:
    """``CO("NAME")``: the name under which a macro command will store one of its outputs."""

    name: str
    span: Span | None = None


@record
class Arg:
    """One keyword (or list item) as written: its value and where it was written."""

    value: Any
    name_span: Span | None = None
    value_span: Span | None = None


@record
class StaticConcept:
    """A name bound to a concept by an earlier command; ``type_name`` None when unknown."""

    type_name: str | None
    name: str
    origin: str | None = None  # e.g. "MODE_ITER_SIMULT at line 40", for messages


@record
class StaticSeq:
    """A tuple or list literal, item by item (each with its own span)."""

    items: list[Arg]


@record
class StaticFactor:
    """``_F(...)`` (or a dict literal): one occurrence of a factor keyword.

    ``partial`` is set when ``**something`` was expanded into it: the keywords that
    expansion brings are unknown, so "missing keyword" and rule checks are skipped.
    """

    args: dict[str, Arg] = field(default_factory=dict)
    span: Span | None = None
    partial: bool = False


def concept_type(value: Any) -> Any:
    """The concept type name of ``value``; UNKNOWN for a concept of unknown type; None if
    ``value`` is not a concept at all."""
    if isinstance(value, StaticConcept):
        return value.type_name if value.type_name is not None else UNKNOWN
    type_name = getattr(type(value), "type_name", None)
    if isinstance(type_name, str):
        return type_name
    return None


def concept_name(value: Any) -> str:
    return getattr(value, "name", "") or "?"


def plain(value: Any) -> Any:
    """The value a block condition or a result rule compares: literals as they are,
    one-item sequences unwrapped, sequences of known literals as tuples, else UNKNOWN."""
    if isinstance(value, StaticSeq):
        items = [plain(item.value) for item in value.items]
        if any(item is UNKNOWN for item in items):
            return UNKNOWN
        value = tuple(items)
    if isinstance(value, list | tuple) and len(value) == 1:
        return plain(value[0])
    if isinstance(value, list):
        return tuple(value)
    return value
