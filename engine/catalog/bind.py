"""Run-time binding: the arguments a command implementation receives.

``bind`` checks the evaluated keywords of one call against the catalog (the same
checker as the static validation), fills the defaults and converts the values to the
documented form (scalars where the catalog allows one value, tuples otherwise, floats
for reals, one list of dicts per factor keyword). Every problem found is raised at once
in a ``DeckError``. ``result_type`` and ``outputs`` answer, from the arguments, which
concept type a command produces and which CO() outputs a macro creates.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from typing import Any

from ressort.base.diagnostics import DeckError, Diagnostic, Span
from ressort.catalog.check import Checker, _all_entries
from ressort.catalog.schema import CO, Command, Factor, Simple, evaluate_result, first_entry
from ressort.catalog.values import (
    ABSENT,
    MISSING,
    Arg,
    Output,
    StaticFactor,
    StaticSeq,
    plain,
)


def bind(catalog: Mapping[str, Command], command: str, keywords: Mapping[str, Any],
         span: Span | None = None) -> dict[str, Any]:
    schema = catalog.get(command)
    if schema is None:
        raise DeckError(unknown_command(catalog, command, span))
    args = {name: Arg(value) for name, value in keywords.items() if name != "reuse"}
    checker = Checker(schema, span)
    bound = checker.run(args)
    errors = [d for d in checker.diagnostics if d.is_error]
    if errors:
        raise DeckError(errors)
    return bound


def unknown_command(catalog: Mapping[str, Command], name: str, span: Span | None) -> Diagnostic:
    close = difflib.get_close_matches(name, sorted(catalog), n=3, cutoff=0.6)
    hint = ("did you mean " + " or ".join(close) + "?") if close else \
        "the commands Ressort knows are listed in docs/commands.md"
    return Diagnostic("E-CATALOG-UNKNOWN-COMMAND", f"unknown command {name}", span, hint=hint,
                      path=name)


def _level_lookup(entries: tuple, values: Mapping[str, Any], parent=None):
    def lookup(name: str) -> Any:
        value = values.get(name)
        if value is not None:
            return plain(value.value if isinstance(value, Arg) else value)
        entry = first_entry(entries, name)
        if isinstance(entry, Simple) and entry.default is not MISSING:
            return entry.default
        if entry is None and parent is not None:
            return parent(name)
        return ABSENT
    return lookup


def result_type(catalog: Mapping[str, Command], command: str,
                keywords: Mapping[str, Any]) -> str | None:
    schema = catalog.get(command)
    if schema is None:
        return None
    return evaluate_result(schema.result, _level_lookup(schema.entries, keywords))


def outputs(catalog: Mapping[str, Command], command: str,
            keywords: Mapping[str, Any]) -> list[tuple[str, str | None]]:
    schema = catalog.get(command)
    if schema is None:
        return []
    found: list[tuple[str, str | None]] = []
    _collect(schema.entries, keywords, None, found, set())
    return found


def _collect(entries: tuple, values: Mapping[str, Any], parent, found: list,
             seen: set[int]) -> None:
    lookup = _level_lookup(entries, values, parent)
    for entry in _all_entries(entries):
        value = values.get(entry.name)
        if value is None:
            continue
        if isinstance(value, Arg):
            value = value.value
        if isinstance(entry, Simple) and CO in entry.types and entry.produces is not None:
            for item in _flat(value):
                if isinstance(item, Output) and id(item) not in seen:
                    seen.add(id(item))
                    found.append((item.name, evaluate_result(entry.produces, lookup)))
        elif isinstance(entry, Factor):
            for occurrence in _occurrences(value):
                _collect(entry.entries, occurrence, lookup, found, seen)


def _flat(value: Any) -> list[Any]:
    if isinstance(value, StaticSeq):
        return [item.value for item in value.items]
    if isinstance(value, list | tuple):
        return list(value)
    return [value]


def _occurrences(value: Any) -> list[Mapping[str, Any]]:
    result = []
    for item in _flat(value):
        if isinstance(item, StaticFactor):
            result.append({name: arg.value for name, arg in item.args.items()})
        elif isinstance(item, Mapping):
            result.append(item)
    return result
