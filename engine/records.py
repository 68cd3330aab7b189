"""``record``: a dataclass whose ``__eq__`` and ``__repr__`` are shared, not generated.

``dataclasses.dataclass`` writes ``__init__``, ``__repr__`` and ``__eq__`` of each class
as source text and compiles them: about half a millisecond per class at import, and a
run imports well over a hundred of them. ``record`` lets the dataclass generate only
``__init__`` and gives the class the two functions below, which do what the generated
ones do (same class, then the compared fields in order; ``Name(field=value, ...)`` over
the shown fields, ``...`` on a cycle) and follow the same rules: a class that writes
its own ``__eq__`` or ``__repr__`` keeps it, and a compared, mutable record is
unhashable unless it defines ``__hash__``. For non-frozen classes only.
"""

from __future__ import annotations

import reprlib
from dataclasses import dataclass, fields
from typing import Any, TypeVar

T = TypeVar("T", bound=type)

_COMPARED: dict[type, tuple[str, ...]] = {}
_SHOWN: dict[type, tuple[str, ...]] = {}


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
    """``@record`` or ``@record(kw_only=True, ...)``: ``@dataclass`` with the same options
    (not ``frozen``, ``eq`` or ``repr``), its ``__eq__`` and ``__repr__`` shared."""
    if options.get("frozen") or "eq" in options or "repr" in options:
        raise TypeError("record: frozen, eq and repr are not options of a record")

    def wrap(kind: T) -> T:
        own = kind.__dict__
        explicit_hash = own.get("__hash__", None) is not None
        made = dataclass(kind, eq=False, repr=False, **options)
        if "__repr__" not in own:
            made.__repr__ = _shown_as
        if "__eq__" not in own:
            made.__eq__ = _equal
        if not explicit_hash:
            made.__hash__ = None  # as a dataclass with eq: mutable and compared, unhashable
        return made

    return wrap if cls is None else wrap(cls)
