"""The methods of a deck's own values that a deck may call: an explicit list per type.

Decks build lists of instants and sort them, look keys up in dicts, split strings.
Those methods, and only those, are reachable (``a.append(x)``, ``l.sort()``); concepts
and modules have no methods a deck may call (the math and numpy views are handled
apart). Methods that grow a container are capped as the rest of the language is.
"""

from __future__ import annotations

import re
import string
from collections.abc import Callable
from typing import Any

#: what a deck may call on its lists, dicts and strings (names a static check knows too)
LIST_METHODS = frozenset({"append", "extend", "insert", "pop", "remove", "index", "count",
                          "sort", "reverse", "copy"})
DICT_METHODS = frozenset({"keys", "values", "items", "get", "copy", "update", "pop",
                          "setdefault"})
STR_METHODS = frozenset({"join", "split", "strip", "lstrip", "rstrip", "upper", "lower",
                         "replace", "startswith", "endswith", "find", "ljust", "rjust",
                         "center", "zfill", "count", "index", "isdigit", "isalpha",
                         "format"})
ALL_METHODS = LIST_METHODS | DICT_METHODS | STR_METHODS


def method_of(value: Any, name: str, max_items: int,
              too_large: Callable[[str], Exception]) -> Any:
    """The bound method ``value.name`` if a deck may call it, else AttributeError.
    ``max_items``: the longest list or string a method may make (``too_large(what)`` is
    raised beyond)."""
    allowed = LIST_METHODS if isinstance(value, list) else DICT_METHODS if \
        isinstance(value, dict) else STR_METHODS if isinstance(value, str) else frozenset()
    if name not in allowed:
        kind = type(value).__name__
        raise AttributeError(f"'{kind}' values have no method '{name}' a deck may call")
    if isinstance(value, list) and name in ("append", "insert", "extend"):
        return _growing(value, name, max_items, too_large)
    if isinstance(value, str) and name in ("ljust", "rjust", "center", "zfill", "join",
                                           "replace"):
        return _bounded_text(value, name, max_items, too_large)
    if isinstance(value, str) and name == "format":
        return _safe_format(value, max_items, too_large)
    return getattr(value, name)


# the widest field a deck's format may ask for ('{:>80}' yes, '{:>99999999}' no)
_MAX_FIELD_WIDTH = 1000


def _safe_format(text: str, max_items: int,
                 too_large: Callable[[str], Exception]) -> Callable[..., Any]:
    """``str.format`` on plain fields only: ``{}``, ``{0}``, ``{name}`` with a format
    spec of bounded widths. A field that reaches into its value (``{0.attr}``,
    ``{0[key]}``) would let the text walk the engine's objects, and a nested spec
    (``{:{w}}``) would hide a width: both are refused before anything is formatted."""
    def formatted(*args: Any, **kwargs: Any) -> str:
        try:
            fields = list(string.Formatter().parse(text))
        except ValueError as error:
            raise ValueError(f"format(): {error}") from None
        for _, name, spec, _ in fields:
            if name is None:
                continue
            if "." in name or "[" in name:
                raise ValueError(f"format(): the field {{{name}}} reaches into its value; "
                                 "a deck's fields name a value only ({}, {0}, {name})")
            if "{" in (spec or ""):
                raise ValueError("format(): a nested format spec is not supported")
            widths = [int(w) for w in re.findall(r"\d+", spec or "")]
            if any(w > _MAX_FIELD_WIDTH for w in widths):
                raise too_large(f"a formatted field of {max(widths):,} characters is")
        result = text.format(*args, **kwargs)
        if len(result) > max_items:
            raise too_large(f"a string of {len(result):,} characters is")
        return result

    return formatted


def _growing(items: list, name: str, max_items: int,
             too_large: Callable[[str], Exception]) -> Callable[..., Any]:
    method = getattr(items, name)

    def grow(*args: Any) -> Any:
        added = len(args[-1]) if name == "extend" and hasattr(args[-1], "__len__") else 1
        if len(items) + added > max_items:
            raise too_large(f"a list of more than {max_items:,} items is")
        if name == "extend" and not hasattr(args[-1], "__len__"):
            args = (list(_take(args[-1], max_items - len(items), too_large)),)
        return method(*args)

    return grow


def _take(iterable: Any, room: int, too_large: Callable[[str], Exception]):
    for count, item in enumerate(iterable):
        if count >= room:
            raise too_large("a list this long is")
        yield item


def _bounded_text(text: str, name: str, max_items: int,
                  too_large: Callable[[str], Exception]) -> Callable[..., Any]:
    """A string method whose result length is known before it is made, and capped."""
    method = getattr(text, name)

    def bounded(*args: Any) -> Any:
        if name == "replace" and len(args) >= 2 and all(isinstance(a, str) for a in args[:2]):
            old, new = args[0], args[1]
            times = text.count(old) if old else len(text) + 1
            length = len(text) + times * (len(new) - len(old))
        elif name == "join" and args and isinstance(args[0], list | tuple):
            length = sum(len(p) for p in args[0] if isinstance(p, str)) + \
                len(text) * max(len(args[0]) - 1, 0)
        else:
            length = max([a for a in args if isinstance(a, int) and not isinstance(a, bool)],
                         default=0)
        if length > max_items:
            raise too_large(f"a string of {length:,} characters is")
        return method(*args)

    return bounded
