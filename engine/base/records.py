"""``record``: a dataclass whose ``__eq__`` and ``__repr__`` are shared, not generated.

``dataclasses.dataclass`` writes ``__init__``, ``__repr__`` and ``__eq__`` of each class
as source text and compiles them: about half a millisecond per class at import, and a
run imports well over a hundred of them. ``record`` lets the dataclass generate only
``__init__`` and gives the class the two functions below, which do what the generated
ones do (same class, then the compared fields in order; ``Name(field=value, ...)`` over
the shown fields, ``...`` on a cycle) and follow the same rules: a class that writes
its own ``__eq__`` or ``__repr__`` keeps it; a mutable record is unhashable and a
frozen one hashes its compared fields, unless it defines ``__hash__`` itself.
"""

from __future__ import annotations

import reprlib
from dataclasses import dataclass, fields
from typing import Any, TypeVar

T = TypeVar("T", bound=type)

_COMPARED: dict[type, tuple[str, ...]] = {}
_SHOWN: dict[type, tuple[str, ...]] = {}
_HASHED: dict[type, tuple[str, ...]] = {}


def _compared(kind: type) -> tuple[str, ...]:
    names = _COMPARED.get(kind)
    if names is None:
        names = _COMPARED[kind] = tuple(f.name for f in fields(kind) if f.compare)
    return names


def _shown(kind: type) -> tuple[str, ...]:
    names = _SHOWN.get(kind)
    if names is None:
        names = _SHOWN[kind] = tuple(f.name for f in fields(kind) if f.repr)
    return names


def _hashed_fields(kind: type) -> tuple[str, ...]:
    names = _HASHED.get(kind)
    if names is None:
        names = _HASHED[kind] = tuple(f.name for f in fields(kind)
                                      if (f.compare if f.hash is None else f.hash))
    return names


def _hash(self: Any) -> int:
    return hash(tuple(getattr(self, n) for n in _hashed_fields(self.__class__)))


def _equal(self: Any, other: Any) -> Any:
    if other.__class__ is self.__class__:
        names = _compared(self.__class__)
        return tuple(getattr(self, n) for n in names) == tuple(getattr(other, n) for n in names)
    return NotImplemented


@reprlib.recursive_repr()
def _shown_as(self: Any) -> str:
    shown = ", ".join(f"{n}={getattr(self, n)!r}" for n in _shown(self.__class__))
    return f"{self.__class__.__qualname__}({shown})"


def record(cls: T | None = None, /, **options: Any) -> Any:
    """``@record`` or ``@record(frozen=True, kw_only=True, ...)``: ``@dataclass`` with the
    same options (not ``eq``, ``repr`` or ``unsafe_hash``), its ``__eq__``, ``__repr__``
    (and, frozen, ``__hash__``) shared."""
    if {"eq", "repr", "unsafe_hash"} & set(options):
        raise TypeError("record: eq, repr and unsafe_hash are not options of a record")
    frozen = bool(options.get("frozen"))

    def wrap(kind: T) -> T:
        own = kind.__dict__
        explicit_hash = "__hash__" in own and not (own["__hash__"] is None
                                                    and "__eq__" in own)
        made = dataclass(kind, eq=False, repr=False, **options)
        if "__repr__" not in own:
            made.__repr__ = _shown_as
        if "__eq__" not in own:
            made.__eq__ = _equal
        if not explicit_hash:  # as a dataclass with eq: by value when frozen, else none
            made.__hash__ = _hash if frozen else None
        return made

    return wrap if cls is None else wrap(cls)
