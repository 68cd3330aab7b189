"""The one checker behind ``bind`` (run time) and ``validate`` (static, whole deck).

It walks a command's schema level by level — the command, then each ``_F`` occurrence —
deciding which conditional blocks are active, then checks every keyword given (known,
right type, right count, allowed value, supported), fills defaults, reports missing
mandatory keywords and violated rules. It never stops at the first problem: every
finding becomes a ``Diagnostic`` in ``self.diagnostics`` with the keyword path
(``DYNA_VIBRA / CHOC[2] / DIST_1``), the best span available and a hint.

Values may be plain Python values (run time) or the static stand-ins of
``ressort.catalog.values``; a value that is ``UNKNOWN`` is accepted as it is (the run
will tell), and a block whose condition cannot be decided statically tolerates its
keywords without requiring them.
"""

from __future__ import annotations

import cmath
import difflib
import numbers
from collections.abc import Callable, Mapping
from typing import Any

from ressort.base.diagnostics import Diagnostic, Span
from ressort.catalog.schema import (
    ANY_CONCEPT,
    CO,
    COMPLEX,
    INT,
    REAL,
    SCALAR_TYPES,
    TEXT_TYPES,
    Block,
    Command,
    Factor,
    Rule,
    Simple,
    supported_values,
    type_label,
)
from ressort.catalog.values import (
    ABSENT,
    MISSING,
    UNKNOWN,
    Arg,
    Output,
    StaticConcept,
    StaticFactor,
    StaticSeq,
    concept_name,
    concept_type,
    plain,
)

#: an integer keyword must be held exactly by the kernel's 64-bit integers and by a
#: float (2**53), with room for the kernel's own arithmetic on it
INT_LIMIT = 2 ** 53

Lookup = Callable[[str], Any]


class Checker:
    """Checks and binds one command call; collects diagnostics instead of raising."""

    def __init__(self, command: Command, span: Span | None):
        self.command = command
        self.span = span
        self.diagnostics: list[Diagnostic] = []

    # ------------------------------------------------------------------ entry point
    def run(self, args: Mapping[str, Arg], partial: bool = False) -> dict[str, Any]:
        command = self.command
        if command.unsupported:
            self._report("E-NOT-SUPPORTED", f"{command.name} is not supported by Ressort",
                         self.span, [command.name], hint=command.unsupported)
        bound = self._level(command.entries, command.rules, dict(args), [command.name],
                            parent=None, is_open=False, partial=partial, where=self.span)
        for check in command.checks:  # rules across levels (e.g. a scheme against CHOC)
            check(bound, self._cross_report(args))
        self.diagnostics = one_per_wall(self.diagnostics)
        return bound

    def _cross_report(self, args: Mapping[str, Arg]):
        """``report(code, message, keyword_path, hint)`` for a command's ``checks``: the
        diagnostic points at the first keyword of the path when the deck gives it."""
        def report(code: str, message: str, keywords: tuple[str, ...], hint: str) -> None:
            arg = args.get(keywords[0]) if keywords else None
            span = (arg.name_span if arg is not None else None) or self.span
            self._report(code, message, span, [self.command.name, *keywords], hint=hint)
        return report

    # ------------------------------------------------------------------ one level
    def _level(self, entries: tuple, rules: tuple[Rule, ...], args: dict[str, Arg],
               path: list[str], parent: Lookup | None, is_open: bool, partial: bool,
               where: Span | None) -> dict[str, Any]:
        declared = _declared(entries)
        active: dict[str, Simple | Factor] = {}
        pending: list[Block] = []
        active_rules = list(rules)
        opened = is_open

        def add(items: tuple) -> None:
            for entry in items:
                if isinstance(entry, Block):
                    pending.append(entry)
                elif entry.name not in active:
                    active[entry.name] = entry

        def lookup(name: str) -> Any:
            arg = args.get(name)
            if arg is not None and arg.value is not None:
                return _condition_value(arg.value)
            entry = active.get(name)
            if partial and name in declared:
                return UNKNOWN  # it may come from a **mapping whose keys are not known here
            if isinstance(entry, Simple) and entry.default is not MISSING:
                return entry.default
            if name in declared:
                return ABSENT
            return parent(name) if parent is not None else ABSENT

        add(entries)
        taken: set[int] = set()
        progress = True
        while progress:
            progress = False
            for block in list(pending):
                if id(block) not in taken and block.condition.evaluate(lookup) is True:
                    taken.add(id(block))
                    add(block.entries)
                    active_rules += block.rules
                    opened = opened or block.open
                    progress = True
        undecided: list[Block] = []
        refused: list[Block] = []
        for block in pending:
            if id(block) in taken:
                continue
            (undecided if block.condition.evaluate(lookup) is None else refused).append(block)
        tolerated: dict[str, Simple | Factor] = {}
        for block in undecided:
            opened = opened or block.open
            for entry in _all_entries(block.entries):
                tolerated.setdefault(entry.name, entry)
        only_when: dict[str, str] = {}
        for block in refused:
            for entry in _all_entries(block.entries):
                only_when.setdefault(entry.name, block.condition.describe())

        bound: dict[str, Any] = {}
        unknown: list[tuple[str, Arg]] = []
        for name, arg in args.items():
            if arg.value is None or name in active:
                continue
            if name in tolerated:
                entry = tolerated[name]
                bound[name] = (self._simple(entry, arg, path + [name])
                               if isinstance(entry, Simple)
                               else self._factor(entry, arg, path, lookup))
            elif opened:
                bound[name] = arg.value
            else:
                unknown.append((name, arg))
        missing: list[Simple | Factor] = []

        for name, entry in active.items():
            arg = args.get(name)
            given = arg is not None and arg.value is not None
            if isinstance(entry, Simple):
                if given:
                    bound[name] = self._simple(entry, arg, path + [name])
                elif entry.default is not MISSING:
                    bound[name] = self._default(entry, path + [name], where)
                elif entry.mandatory and not partial:
                    missing.append(entry)
            else:
                if given:
                    bound[name] = self._factor(entry, arg, path, lookup)
                elif entry.status == "d":
                    bound[name] = [self._level(entry.entries, entry.rules, {}, path + [name],
                                               lookup, entry.open, False, where)]
                elif entry.status == "o" and not partial:
                    missing.append(entry)
                    bound[name] = []
                else:
                    bound[name] = []

        # a misspelt keyword is one diagnostic: its did-you-mean names the keyword it was
        # meant to be (a missing mandatory one first, never one already given), and that
        # keyword is not also reported missing, nor a rule it would have satisfied
        present = [name for name, arg in args.items() if arg.value is not None]
        meant: set[str] = set()
        for name, arg in unknown:
            meant |= self._unknown_keyword(name, arg, path, declared - set(present),
                                           only_when, where, [e.name for e in missing])
        for entry in missing:
            if entry.name not in meant:
                self._missing(entry.name, path, where, entry)
        if not partial:
            for rule in active_rules:
                found = rule.violation(present)
                if found is None or (not found[1] and meant & set(rule.keywords)):
                    continue
                message, offenders = found
                span = where
                if offenders and offenders[0] in args:
                    span = args[offenders[0]].name_span or where
                self._report("E-CATALOG-RULE", message, span, path,
                             hint=f"rule {rule.describe()}")
        return bound

    # ------------------------------------------------------------------ factor keywords
    def _factor(self, entry: Factor, arg: Arg, path: list[str], parent: Lookup) -> Any:
        before = len(self.diagnostics)
        occurrences = self._occurrences(entry, arg, path)
        if occurrences is None:
            return UNKNOWN
        here = path + [entry.name]
        count = len(occurrences)
        well_formed = len(self.diagnostics) == before
        if well_formed and (count < entry.min or (entry.max is not None and count > entry.max)):
            self._report("E-CATALOG-COUNT",
                         f"{entry.name} given {count} time(s); {_bounds(entry.min, entry.max)}"
                         " occurrence(s) allowed", arg.name_span or arg.value_span, here,
                         hint=f"give {entry.name} as one _F(...)" if entry.max == 1
                         else f"give {_bounds(entry.min, entry.max)} _F(...) occurrences")
        if entry.unsupported:
            self._report("E-NOT-SUPPORTED", f"{entry.name} is not supported by Ressort",
                         arg.name_span or arg.value_span, here, hint=entry.unsupported)
            return []
        numbered = entry.max != 1 or count > 1
        result = []
        for index, occurrence in enumerate(occurrences, start=1):
            if occurrence is None:
                result.append(UNKNOWN)
                continue
            segment = f"{entry.name}[{index}]" if numbered else entry.name
            result.append(self._level(entry.entries, entry.rules, occurrence.args,
                                      path + [segment], parent, entry.open, occurrence.partial,
                                      occurrence.span or arg.name_span or arg.value_span))
        return result

    def _occurrences(self, entry: Factor, arg: Arg, path: list[str]
                     ) -> list[StaticFactor | None] | None:
        value = arg.value
        if value is UNKNOWN:
            return None
        items: list[Arg]
        if isinstance(value, StaticSeq):
            items = value.items
        elif isinstance(value, list | tuple):
            items = [Arg(item, arg.name_span, arg.value_span) for item in value]
        else:
            items = [arg]
        found: list[StaticFactor | None] = []
        for item in items:
            occurrence = _as_occurrence(item)
            if occurrence is UNKNOWN:
                found.append(None)
            elif occurrence is None:
                self._report("E-CATALOG-TYPE",
                             f"{entry.name} is a factor keyword: expected _F(...), got "
                             f"{_describe(item.value)}", item.value_span or arg.name_span,
                             path + [entry.name], hint=f"write {entry.name}=_F(...)")
            else:
                found.append(occurrence)
        return found

    # ------------------------------------------------------------------ simple keywords
    def _simple(self, entry: Simple, arg: Arg, path: list[str]) -> Any:
        value = arg.value
        if value is UNKNOWN:
            return UNKNOWN
        if COMPLEX in entry.types:
            arg = _complex_literals(arg)
        items = _items(arg)
        if items is None:
            return UNKNOWN
        if isinstance(entry.unsupported, str):
            self._report("E-NOT-SUPPORTED", f"{entry.name} is not supported by Ressort",
                         arg.name_span or arg.value_span, path, hint=entry.unsupported)
        count = len(items)
        if count < entry.min or (entry.max is not None and count > entry.max):
            self._report("E-CATALOG-COUNT",
                         f"{entry.name} takes {_bounds(entry.min, entry.max)} value(s), "
                         f"got {count}", arg.value_span or arg.name_span, path,
                         hint=f"give {_bounds(entry.min, entry.max)} "
                              f"{_labels(entry.types)} value(s)")
        converted = [self._item(entry, item, arg, path) for item in items]
        if not entry.many:
            return converted[0] if converted else UNKNOWN
        return tuple(converted)

    def _item(self, entry: Simple, item: Arg, arg: Arg, path: list[str]) -> Any:
        value = item.value
        if value is UNKNOWN:
            return UNKNOWN
        span = item.value_span or arg.value_span or arg.name_span
        for type_name in entry.types:
            try:
                ok, converted = _convert(type_name, value)
            except OverflowError:  # float(10**400): an integer beyond the reals
                self._report("E-CATALOG-VALUE", f"{entry.name}: an integer of "
                             f"{value.bit_length():,} bits is beyond the range of a real "
                             "number (about 1.8e308)", span, path,
                             hint="give a value a double can hold")
                return UNKNOWN
            if ok:
                break
        else:
            self._wrong_type(entry, value, span, path)
            return UNKNOWN
        if converted is UNKNOWN:
            return UNKNOWN
        if entry.into is not None and not _is_in(converted, entry.into):
            self._report("E-CATALOG-VALUE",
                         f"{converted!r} is not an allowed value of {entry.name}", span, path,
                         hint=_value_hint(converted, entry))
            return converted
        if isinstance(converted, float | complex) and not cmath.isfinite(converted):
            self._report("E-CATALOG-VALUE", f"{entry.name} must be a finite number, got "
                         f"{converted!r}", span, path,
                         hint="NaN and infinite values have no meaning in a deck")
            return converted
        if isinstance(converted, int) and not isinstance(converted, bool) \
                and abs(converted) > INT_LIMIT:
            shown = f"{converted:.3e}" if abs(converted) < 10 ** 300 else "a huge integer"
            self._report("E-CATALOG-INT-RANGE", f"{entry.name}={shown} is beyond the integers "
                         "Ressort can hold", span, path,
                         hint=f"give a value between -2**53 and 2**53 ({INT_LIMIT:,})")
            return UNKNOWN
        if isinstance(converted, numbers.Real) and not isinstance(converted, bool):
            if entry.val_min is not None and converted < entry.val_min:
                self._report("E-CATALOG-VALUE", f"{entry.name} must be >= {entry.val_min}, "
                             f"got {converted!r}", span, path,
                             hint=f"give a value >= {entry.val_min}")
            if entry.val_max is not None and converted > entry.val_max:
                self._report("E-CATALOG-VALUE", f"{entry.name} must be <= {entry.val_max}, "
                             f"got {converted!r}", span, path,
                             hint=f"give a value <= {entry.val_max}")
        reason = None if isinstance(entry.unsupported, str) else entry.unsupported_reason(converted)
        if reason:
            self._report("E-NOT-SUPPORTED", f"{entry.name}={converted!r} is not supported by "
                         "Ressort", span, path, hint=_unsupported_hint(reason, entry))
        return converted

    def _default(self, entry: Simple, path: list[str], where: Span | None) -> Any:
        default = entry.default
        values = list(default) if isinstance(default, tuple) else [default]
        converted = []
        for value in values:
            ok, result = False, value
            for type_name in entry.types:
                ok, result = _convert(type_name, value)
                if ok:
                    break
            converted.append(result if ok else value)
        if not isinstance(entry.unsupported, str):
            for value in converted:
                reason = entry.unsupported_reason(value)
                if reason:
                    self._report("E-NOT-SUPPORTED",
                                 f"{entry.name} is not given and defaults to {value!r}, which "
                                 "Ressort does not support", where, path,
                                 hint=_unsupported_hint(reason, entry))
        if not entry.many:
            return converted[0]
        return tuple(converted)

    # ------------------------------------------------------------------ reports
    def _report(self, code: str, message: str, span: Span | None, path: list[str],
                hint: str | None = None) -> None:
        self.diagnostics.append(Diagnostic(code, message, span or self.span, hint=hint,
                                           path=" / ".join(path)))

    def _missing(self, name: str, path: list[str], where: Span | None,
                 entry: Simple | Factor) -> None:
        if isinstance(entry, Factor):
            hint = f"add {name}=_F(...)"
        else:
            example = _example(entry)
            hint = f"add {name}={example}"
        self._report("E-CATALOG-MISSING", f"mandatory keyword {name} is missing", where,
                     path + [name], hint=hint)

    def _unknown_keyword(self, name: str, arg: Arg, path: list[str], declared: set[str],
                         only_when: dict[str, str], where: Span | None,
                         missing: list[str] = ()) -> set[str]:
        """Report a keyword the level does not declare; return the keyword its
        did-you-mean names when it names only one. ``declared``: the level's keywords
        not already given; ``missing``: the mandatory ones absent, which a misspelling
        most likely meant."""
        span = arg.name_span or arg.value_span or where
        if name in only_when:
            self._report("E-CATALOG-UNKNOWN-KEYWORD",
                         f"keyword {name} is not allowed here", span, path + [name],
                         hint=f"{name} is only allowed when {only_when[name]}")
            return set()
        where_text = path[-1] if len(path) > 1 else path[0]
        close = difflib.get_close_matches(name, sorted(missing), n=1, cutoff=0.6) or \
            difflib.get_close_matches(name, sorted(declared), n=3, cutoff=0.6)
        if close:
            hint = "did you mean " + " or ".join(close) + "?"
        else:
            names = sorted(declared)
            shown = ", ".join(names[:12]) + (", ..." if len(names) > 12 else "")
            hint = f"keywords of {where_text}: {shown}" if names else None
        self._report("E-CATALOG-UNKNOWN-KEYWORD", f"unknown keyword {name} in {where_text}",
                     span, path + [name], hint=hint)
        return set(close) if len(close) == 1 else set()  # only a single, sure match

    def _wrong_type(self, entry: Simple, value: Any, span: Span | None,
                    path: list[str]) -> None:
        found = concept_type(value)
        expected_concepts = [t for t in entry.types if t not in SCALAR_TYPES and t != CO]
        if found is not None and found is not UNKNOWN:
            name = concept_name(value)
            origin = getattr(value, "origin", None)
            where = f" (made by {origin})" if origin else ""
            if expected_concepts:
                self._report("E-CATALOG-CONCEPT-TYPE",
                             f"{entry.name} expects a concept of type "
                             f"{' or '.join(expected_concepts)}; {name} is a {found}{where}",
                             span, path,
                             hint=f"give a {' or '.join(expected_concepts)} concept")
            else:
                self._report("E-CATALOG-TYPE", f"{entry.name} expects {_labels(entry.types)}; "
                             f"got the concept {name} ({found}){where}", span, path,
                             hint=f"give {_labels(entry.types)}")
            return
        if isinstance(value, Output):
            self._report("E-CATALOG-TYPE", f'{entry.name} does not take a CO("...") output',
                         span, path, hint=f"give {_labels(entry.types)}")
            return
        self._report("E-CATALOG-TYPE", f"{entry.name} expects {_labels(entry.types)}, got "
                     f"{_describe(value)}", span, path, hint=f"give {_labels(entry.types)}")


# ----------------------------------------------------------------------------- helpers


_REFUSED = " is not supported by Ressort"


def one_per_wall(diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """Keywords of one occurrence refused for one reason are one wall (ACCE, VITE, DEPL
    and MULT_APPUI of a multi-support EXCIT): one diagnostic, where the first is, that
    names them all. Refusals for different reasons stay apart."""
    groups: dict[tuple[str, str | None], list[Diagnostic]] = {}
    for diagnostic in diagnostics:
        path = diagnostic.path or ""
        if diagnostic.code == "E-NOT-SUPPORTED" and " / " in path \
                and diagnostic.message.endswith(_REFUSED):
            groups.setdefault((path.rsplit(" / ", 1)[0], diagnostic.hint), []).append(diagnostic)
    merged: dict[int, Diagnostic] = {}
    dropped: set[int] = set()
    for group in groups.values():
        names = list(dict.fromkeys(d.message[:-len(_REFUSED)] for d in group))
        if len(names) < 2:
            continue
        first = group[0]
        merged[id(first)] = Diagnostic(
            first.code, f"{', '.join(names[:-1])} and {names[-1]} are not supported by Ressort",
            first.span, hint=first.hint, severity=first.severity, path=first.path,
            notes=first.notes)
        dropped |= {id(d) for d in group[1:]}
    return [merged.get(id(d), d) for d in diagnostics if id(d) not in dropped]


def _declared(entries: tuple) -> set[str]:
    return {entry.name for entry in _all_entries(entries)}


def _all_entries(entries: tuple):
    for entry in entries:
        if isinstance(entry, Block):
            yield from _all_entries(entry.entries)
        else:
            yield entry


def _condition_value(value: Any) -> Any:
    if isinstance(value, StaticFactor | dict):
        return value
    return plain(value)


def _as_occurrence(item: Arg) -> StaticFactor | None | Any:
    value = item.value
    if value is UNKNOWN:
        return UNKNOWN
    if isinstance(value, StaticFactor):
        return value
    if isinstance(value, Mapping):
        return StaticFactor({str(k): Arg(v, item.name_span, item.value_span)
                             for k, v in value.items()}, item.value_span)
    return None


def _complex_literal(value: Any) -> complex | None:
    """('RI', re, im) or ('MP', modulus, degrees), the reference's complex literals."""
    parts = [item.value for item in value.items] if isinstance(value, StaticSeq) else value
    if not isinstance(parts, list | tuple) or len(parts) != 3 or parts[0] not in ("RI", "MP"):
        return None
    if not all(isinstance(p, numbers.Real) and not isinstance(p, bool) for p in parts[1:]):
        return None
    a, b = float(parts[1]), float(parts[2])
    return complex(a, b) if parts[0] == "RI" else cmath.rect(a, b * cmath.pi / 180.0)


def _complex_literals(arg: Arg) -> Arg:
    """A complex keyword's value with its ('RI' | 'MP', a, b) literals made numbers."""
    single = _complex_literal(arg.value)
    if single is not None:
        return Arg(single, arg.name_span, arg.value_span)
    if isinstance(arg.value, StaticSeq):
        items = []
        for item in arg.value.items:
            literal = _complex_literal(item.value)
            items.append(item if literal is None else Arg(literal, item.name_span,
                                                          item.value_span))
        return Arg(StaticSeq(items), arg.name_span, arg.value_span)
    if isinstance(arg.value, list | tuple):
        values = [_complex_literal(v) for v in arg.value]
        if all(v is not None for v in values) and values:
            return Arg(tuple(values), arg.name_span, arg.value_span)
    return arg


def _items(arg: Arg) -> list[Arg] | None:
    value = arg.value
    if isinstance(value, StaticSeq):
        return value.items
    if isinstance(value, list | tuple | range):
        return [Arg(item, arg.name_span, arg.value_span) for item in value]
    tolist = getattr(value, "tolist", None)  # numpy arrays from deck arithmetic
    if callable(tolist) and getattr(value, "ndim", 0) >= 1:
        return [Arg(item, arg.name_span, arg.value_span) for item in tolist()]
    return [arg]


def _convert(type_name: str, value: Any) -> tuple[bool, Any]:
    if isinstance(value, bool):
        return False, None
    if type_name == INT:
        if isinstance(value, numbers.Integral):
            return True, int(value)
        return False, None
    if type_name == REAL:
        if isinstance(value, numbers.Real):
            return True, float(value)
        return False, None
    if type_name == COMPLEX:
        if isinstance(value, numbers.Complex):
            return True, complex(value)
        return False, None
    if type_name in TEXT_TYPES:
        return (True, value) if isinstance(value, str) else (False, None)
    if type_name == CO:
        return (True, value) if isinstance(value, Output) else (False, None)
    found = concept_type(value)
    if found is None:
        return False, None
    if found is UNKNOWN or type_name == ANY_CONCEPT or found == type_name:
        return True, value
    return False, None


def _is_in(value: Any, into: tuple) -> bool:
    if isinstance(value, float):
        return any(isinstance(v, int | float) and abs(v - value) <= 1e-12 * max(1.0, abs(v))
                   for v in into)
    return value in into


def _bounds(low: int, high: int | None) -> str:
    if high is None:
        return f"at least {low}"
    if low == high:
        return f"exactly {low}"
    return f"{low} to {high}"


def _labels(types: tuple[str, ...]) -> str:
    return " or ".join(type_label(t) for t in types)


def _describe(value: Any) -> str:
    if isinstance(value, str):
        return f"text {value!r}"
    if isinstance(value, bool):
        return f"boolean {value}"
    if isinstance(value, numbers.Integral):
        return f"integer {value}"
    if isinstance(value, numbers.Real):
        return f"real {value!r}"
    if isinstance(value, numbers.Complex):
        return f"complex {value!r}"
    if isinstance(value, StaticFactor | Mapping):
        return "_F(...)"
    if isinstance(value, StaticSeq | list | tuple):
        return "a list of values"
    if isinstance(value, StaticConcept):
        return f"the concept {value.name}"
    if value is None:
        return "None"
    return type(value).__name__


def _value_hint(value: Any, entry: Simple) -> str:
    allowed = ", ".join(repr(v) for v in entry.into)
    if isinstance(value, str):
        close = difflib.get_close_matches(value, [v for v in entry.into if isinstance(v, str)],
                                          n=1, cutoff=0.6)
        if close:
            return f"did you mean {close[0]!r}? allowed values: {allowed}"
    return f"allowed values: {allowed}"


def _unsupported_hint(reason: str, entry: Simple) -> str:
    usable = supported_values(entry)
    if usable:
        return f"{reason}; supported: {', '.join(repr(v) for v in usable)}"
    return reason


def _example(entry: Simple) -> str:
    """A value of the keyword's type, as many of them as it takes at least (NORM_OBST
    takes three reals: ``(1.0, 1.0, 1.0)``)."""
    if entry.into:
        one = repr(entry.into[0])
    else:
        first = entry.types[0]
        examples = {INT: "1", REAL: "1.0", COMPLEX: "1+0j", CO: 'CO("NAME")'}
        one = examples.get(first) or ("'...'" if first in TEXT_TYPES else f"<{first}>")
    count = getattr(entry, "min", 1) or 1
    return one if count <= 1 else "(" + ", ".join([one] * count) + ")"
