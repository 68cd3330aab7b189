"""The catalog language: a command is plain, inspectable data.

A ``Command`` holds ``Simple`` keywords (value type, count, default, allowed values),
``Factor`` keywords (``_F`` occurrences holding their own keywords), conditional
``Block``s (keywords that exist only when a condition on other keywords holds) and rules
(``UN_PARMI`` ...). The produced concept type is a ``ResultRule`` when it depends on the
arguments, and CO() outputs of macros are ``Simple`` keywords of type ``CO`` carrying a
``produces`` rule. Nothing here executes deck text: conditions and rules are small
objects that read keyword values through a ``lookup`` function, and describe themselves
for the generated reference (``docgen``).

Value types are short strings, as in the reference catalogs: ``I`` integer, ``R`` real
(an integer is accepted and converted), ``C`` complex, ``TXM`` text, ``no``/``grno``/
``ma``/``grma`` names of nodes, node groups, cells, cell groups (text), ``CO`` an output
name, ``assd`` any concept; any other string is a concept type name (``mode_meca``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from ressort.base.records import record
from ressort.catalog.values import ABSENT, MISSING, UNKNOWN, concept_type

INT, REAL, COMPLEX, TEXT = "I", "R", "C", "TXM"
NODE, NODE_GROUP, CELL, CELL_GROUP = "no", "grno", "ma", "grma"
CO = "CO"
ANY_CONCEPT = "assd"
MANY = None  # max=MANY: no upper bound ('**' in the reference catalogs)

TEXT_TYPES = frozenset({TEXT, NODE, NODE_GROUP, CELL, CELL_GROUP})
SCALAR_TYPES = frozenset({INT, REAL, COMPLEX}) | TEXT_TYPES

TYPE_LABELS = {
    INT: "integer", REAL: "real", COMPLEX: "complex", TEXT: "text", NODE: "node name",
    NODE_GROUP: "node group name", CELL: "cell name", CELL_GROUP: "cell group name",
    CO: 'CO("name") output', ANY_CONCEPT: "any concept",
}

# Concept families used by several commands (the reference's abstract base types).
RESULT_TYPES = ("dyna_trans", "mode_meca", "dyna_harmo", "evol_elas", "evol_noli",
                "evol_ther", "mult_elas", "mode_meca_c", "mode_flamb", "acou_harmo",
                "mode_acou", "evol_char", "fourier_elas", "fourier_ther", "comb_fourier",
                "evol_varc")
FIELD_TYPES = ("cham_no", "cham_elem", "carte")
TABLE_TYPES = ("table", "table_fonction", "table_container")
FUNCTION_TYPES = ("fonction", "nappe", "formule")
ELEM_MATRIX_TYPES = ("matr_elem_depl_r", "matr_elem_depl_c", "matr_elem_temp_r",
                     "matr_elem_pres_c")
ELEM_VECTOR_TYPES = ("vect_elem_depl_r", "vect_elem_temp_r", "vect_elem_pres_c")


def type_label(type_name: str) -> str:
    return TYPE_LABELS.get(type_name, type_name)


def _repr_value(value: Any) -> str:
    return repr(value)


Lookup = Callable[[str], Any]  # keyword name -> value | ABSENT | UNKNOWN


# ----------------------------------------------------------------------------- conditions


class Condition:
    """A condition on keyword values; ``evaluate`` answers True, False or None (unknown)."""

    def evaluate(self, lookup: Lookup) -> bool | None:
        raise NotImplementedError

    def describe(self) -> str:
        raise NotImplementedError

    def keywords(self) -> tuple[str, ...]:
        """The keywords the condition reads."""
        keyword = getattr(self, "keyword", None)
        if keyword is not None:
            return (keyword,)
        parts = getattr(self, "parts", None) or ((self.part,) if hasattr(self, "part") else ())
        return tuple(k for part in parts for k in part.keywords())


@record(frozen=True)
class Always(Condition):
    """Always true: a block that only carries rules for its level."""

    def evaluate(self, lookup: Lookup) -> bool | None:
        return True

    def describe(self) -> str:
        return "always"


@record(frozen=True)
class Eq(Condition):
    keyword: str
    value: Any

    def evaluate(self, lookup: Lookup) -> bool | None:
        current = lookup(self.keyword)
        if current is UNKNOWN:
            return None
        return current is not ABSENT and current == self.value

    def describe(self) -> str:
        return f"{self.keyword} == {_repr_value(self.value)}"


@record(frozen=True)
class In(Condition):
    keyword: str
    values: tuple

    def evaluate(self, lookup: Lookup) -> bool | None:
        current = lookup(self.keyword)
        if current is UNKNOWN:
            return None
        return current is not ABSENT and current in self.values

    def describe(self) -> str:
        return f"{self.keyword} in ({', '.join(_repr_value(v) for v in self.values)})"


@record(frozen=True)
class Present(Condition):
    keyword: str

    def evaluate(self, lookup: Lookup) -> bool | None:
        current = lookup(self.keyword)
        if current is UNKNOWN:
            return True  # given, value unknown: it is present
        return current is not ABSENT

    def describe(self) -> str:
        return f"{self.keyword} is given"


@record(frozen=True)
class Absent(Condition):
    keyword: str

    def evaluate(self, lookup: Lookup) -> bool | None:
        current = lookup(self.keyword)
        if current is UNKNOWN:
            return False
        return current is ABSENT

    def describe(self) -> str:
        return f"{self.keyword} is not given"


@record(frozen=True)
class TypeIs(Condition):
    """The keyword holds a concept of one of ``types``."""

    keyword: str
    types: tuple[str, ...]

    def evaluate(self, lookup: Lookup) -> bool | None:
        current = lookup(self.keyword)
        if current is UNKNOWN:
            return None
        if current is ABSENT:
            return False
        found = concept_type(current)
        if found is UNKNOWN:
            return None
        return found in self.types

    def describe(self) -> str:
        return f"{self.keyword} is a {' or '.join(self.types)}"


@record(frozen=True)
class StartsWith(Condition):
    keyword: str
    prefix: str

    def evaluate(self, lookup: Lookup) -> bool | None:
        current = lookup(self.keyword)
        if current is UNKNOWN:
            return None
        return isinstance(current, str) and current.startswith(self.prefix)

    def describe(self) -> str:
        return f"{self.keyword} starts with {self.prefix!r}"


@record(frozen=True)
class All(Condition):
    parts: tuple[Condition, ...]

    def __init__(self, *parts: Condition):
        object.__setattr__(self, "parts", parts)

    def evaluate(self, lookup: Lookup) -> bool | None:
        results = [part.evaluate(lookup) for part in self.parts]
        if any(result is False for result in results):
            return False
        return None if any(result is None for result in results) else True

    def describe(self) -> str:
        return " and ".join(_wrap(part) for part in self.parts)


@record(frozen=True)
class AnyOf(Condition):
    parts: tuple[Condition, ...]

    def __init__(self, *parts: Condition):
        object.__setattr__(self, "parts", parts)

    def evaluate(self, lookup: Lookup) -> bool | None:
        results = [part.evaluate(lookup) for part in self.parts]
        if any(result is True for result in results):
            return True
        return None if any(result is None for result in results) else False

    def describe(self) -> str:
        return " or ".join(_wrap(part) for part in self.parts)


@record(frozen=True)
class Not(Condition):
    part: Condition

    def evaluate(self, lookup: Lookup) -> bool | None:
        result = self.part.evaluate(lookup)
        return None if result is None else not result

    def describe(self) -> str:
        return f"not ({self.part.describe()})"


def _wrap(condition: Condition) -> str:
    text = condition.describe()
    return f"({text})" if isinstance(condition, All | AnyOf) else text


# ----------------------------------------------------------------------------- rules


@record(frozen=True)
class Rule:
    """A rule on which keywords of one level (command or occurrence) are given."""

    keywords: tuple[str, ...]

    def __init__(self, *keywords: str):
        object.__setattr__(self, "keywords", keywords)

    kind = "RULE"

    def violation(self, present: list[str]) -> tuple[str, list[str]] | None:
        """None when satisfied, else (message, the offending keywords given)."""
        raise NotImplementedError

    def describe(self) -> str:
        return f"{self.kind}({', '.join(self.keywords)})"

    def _given(self, present: list[str]) -> list[str]:
        return [k for k in self.keywords if k in present]


class UN_PARMI(Rule):  # noqa: N801 - the reference's rule names, kept for readers
    """Exactly one of the keywords."""

    kind = "UN_PARMI"

    def violation(self, present):
        given = self._given(present)
        if len(given) == 1:
            return None
        if not given:
            return f"one of {', '.join(self.keywords)} is required", []
        return f"only one of {', '.join(self.keywords)} may be given, not " \
               f"{' and '.join(given)}", given[1:]


class EXCLUS(Rule):  # noqa: N801
    """At most one of the keywords."""

    kind = "EXCLUS"

    def violation(self, present):
        given = self._given(present)
        if len(given) <= 1:
            return None
        return f"{' and '.join(given)} exclude each other", given[1:]


class AU_MOINS_UN(Rule):  # noqa: N801
    """At least one of the keywords."""

    kind = "AU_MOINS_UN"

    def violation(self, present):
        if self._given(present):
            return None
        return f"at least one of {', '.join(self.keywords)} is required", []


class PRESENT_PRESENT(Rule):  # noqa: N801
    """If the first keyword is given, all the others must be given too."""

    kind = "PRESENT_PRESENT"

    def violation(self, present):
        first, *others = self.keywords
        if first not in present:
            return None
        missing = [k for k in others if k not in present]
        if not missing:
            return None
        return f"{first} requires {' and '.join(missing)}", [first]


class PRESENT_ABSENT(Rule):  # noqa: N801
    """If the first keyword is given, none of the others may be given."""

    kind = "PRESENT_ABSENT"

    def violation(self, present):
        first, *others = self.keywords
        if first not in present:
            return None
        clash = [k for k in others if k in present]
        if not clash:
            return None
        return f"{first} cannot be given with {' or '.join(clash)}", clash


class ENSEMBLE(Rule):  # noqa: N801
    """All the keywords or none of them."""

    kind = "ENSEMBLE"

    def violation(self, present):
        given = self._given(present)
        if not given or len(given) == len(self.keywords):
            return None
        missing = [k for k in self.keywords if k not in given]
        return f"{', '.join(self.keywords)} go together: {' and '.join(missing)} " \
               f"missing", given[:1]


# ----------------------------------------------------------------------------- results


class ResultRule:
    """The concept type a command (or a CO output) produces, from its arguments."""

    def evaluate(self, lookup: Lookup) -> str | None:
        raise NotImplementedError

    def describe(self) -> str:
        raise NotImplementedError

    def possible(self) -> tuple[str, ...]:
        raise NotImplementedError


def evaluate_result(rule: str | ResultRule | None, lookup: Lookup) -> str | None:
    if rule is None or isinstance(rule, str):
        return rule
    return rule.evaluate(lookup)


def describe_result(rule: str | ResultRule | None) -> str:
    if rule is None:
        return "nothing"
    if isinstance(rule, str):
        return rule
    return rule.describe()


@record(frozen=True)
class ByValue(ResultRule):
    keyword: str
    mapping: Mapping[Any, str]
    otherwise: str | None = None

    def evaluate(self, lookup):
        value = lookup(self.keyword)
        if value is UNKNOWN:
            return None
        return self.mapping.get(value, self.otherwise)

    def describe(self):
        groups: dict[str, list[str]] = {}
        for key, value in self.mapping.items():
            groups.setdefault(value, []).append(repr(key))
        parts = [f"{t} if {self.keyword} in ({', '.join(keys)})" for t, keys in groups.items()]
        if self.otherwise:
            parts.append(f"{self.otherwise} otherwise")
        return "; ".join(parts)

    def possible(self):
        return tuple(dict.fromkeys([*self.mapping.values(), *filter(None, [self.otherwise])]))


@record(frozen=True)
class ByType(ResultRule):
    """The type follows the concept type of an input keyword."""

    keyword: str
    mapping: Mapping[str, str]
    otherwise: str | None = None

    def evaluate(self, lookup):
        value = lookup(self.keyword)
        if value is UNKNOWN or value is ABSENT:
            return None if value is UNKNOWN else self.otherwise
        found = concept_type(value)
        if found is UNKNOWN or found is None:
            return None
        return self.mapping.get(found, self.otherwise)

    def describe(self):
        parts = [f"{out} from a {src} {self.keyword}" for src, out in self.mapping.items()]
        return "; ".join(parts)

    def possible(self):
        return tuple(dict.fromkeys(self.mapping.values()))


@record(frozen=True)
class ByPrefix(ResultRule):
    keyword: str
    mapping: Mapping[str, str]

    def evaluate(self, lookup):
        value = lookup(self.keyword)
        if not isinstance(value, str):
            return None
        for prefix, out in self.mapping.items():
            if value.startswith(prefix):
                return out
        return None

    def describe(self):
        return "; ".join(f"{out} if {self.keyword} starts with {p!r}"
                         for p, out in self.mapping.items())

    def possible(self):
        return tuple(dict.fromkeys(self.mapping.values()))


@record(frozen=True)
class ByCondition(ResultRule):
    cases: tuple[tuple[Condition, str], ...]
    otherwise: str | None = None

    def evaluate(self, lookup):
        for condition, out in self.cases:
            result = condition.evaluate(lookup)
            if result is None:
                return None
            if result:
                return out
        return self.otherwise

    def describe(self):
        parts = [f"{out} if {condition.describe()}" for condition, out in self.cases]
        if self.otherwise:
            parts.append(f"{self.otherwise} otherwise")
        return "; ".join(parts)

    def possible(self):
        return tuple(dict.fromkeys([out for _, out in self.cases]
                                   + ([self.otherwise] if self.otherwise else [])))


# ----------------------------------------------------------------------------- entries


def _types(value: str | tuple[str, ...]) -> tuple[str, ...]:
    return (value,) if isinstance(value, str) else tuple(value)


@record(frozen=True)
class Simple:
    """A simple keyword: one value, or a list of ``min``..``max`` values, of ``types``.

    ``unsupported`` marks values Ressort accepts as valid but cannot compute yet: a
    mapping value → reason, or a reason string meaning "any value of this keyword".
    ``produces`` (CO keywords only) is the type of the concept created under that name.
    """

    name: str
    types: tuple[str, ...]
    mandatory: bool = False
    default: Any = MISSING
    min: int = 1
    max: int | None = 1
    into: tuple | None = None
    val_min: float | None = None
    val_max: float | None = None
    unsupported: Mapping[Any, str] | str | None = None
    produces: str | ResultRule | None = None
    doc: str = ""

    def __init__(self, name: str, types: str | tuple[str, ...], *, mandatory: bool = False,
                 default: Any = MISSING, min: int = 1, max: int | None = 1,  # noqa: A002
                 into: tuple | None = None, val_min: float | None = None,
                 val_max: float | None = None, unsupported: Mapping[Any, str] | str | None = None,
                 produces: str | ResultRule | None = None, doc: str = ""):
        for key, value in dict(name=name, types=_types(types), mandatory=mandatory,
                               default=default, min=min, max=max,
                               into=tuple(into) if into is not None else None,
                               val_min=val_min, val_max=val_max, unsupported=unsupported,
                               produces=produces, doc=doc).items():
            object.__setattr__(self, key, value)

    @property
    def many(self) -> bool:
        return self.max != 1

    def unsupported_reason(self, value: Any) -> str | None:
        if self.unsupported is None:
            return None
        if isinstance(self.unsupported, str):
            return self.unsupported
        try:
            return self.unsupported.get(value)
        except TypeError:
            return None


@record(frozen=True)
class Factor:
    """A factor keyword: ``_F(...)`` occurrences (``min``..``max``) of its own keywords.

    ``status``: 'o' mandatory, 'f' optional, 'd' optional and, when absent, one
    occurrence of its defaults is delivered. ``open`` accepts keywords not described
    (passed through unchecked) — used for option groups Ressort ignores (SOLVEUR).
    """

    name: str
    entries: tuple = ()
    status: str = "f"
    min: int = 1
    max: int | None = 1
    rules: tuple[Rule, ...] = ()
    unsupported: str | None = None
    open: bool = False
    doc: str = ""

    def __init__(self, name: str, *entries: Any, status: str = "f", min: int = 1,  # noqa: A002
                 max: int | None = 1, rules: tuple[Rule, ...] = (),  # noqa: A002
                 unsupported: str | None = None, open: bool = False,  # noqa: A002
                 doc: str = ""):
        if status not in ("o", "f", "d"):
            raise ValueError(f"factor {name}: status must be 'o', 'f' or 'd'")
        for key, value in dict(name=name, entries=tuple(entries), status=status, min=min,
                               max=max, rules=tuple(rules), unsupported=unsupported,
                               open=open, doc=doc).items():
            object.__setattr__(self, key, value)


@record(frozen=True)
class Block:
    """Keywords (and rules) that exist only while ``condition`` holds."""

    condition: Condition
    entries: tuple = ()
    rules: tuple[Rule, ...] = ()
    open: bool = False
    doc: str = ""

    def __init__(self, condition: Condition, *entries: Any, rules: tuple[Rule, ...] = (),
                 open: bool = False, doc: str = ""):  # noqa: A002
        for key, value in dict(condition=condition, entries=tuple(entries), rules=tuple(rules),
                               open=open, doc=doc).items():
            object.__setattr__(self, key, value)


Entry = Simple | Factor | Block

KINDS = ("operator", "procedure", "macro")
REUSE = ("no", "optional", "required")


@record(frozen=True)
class Command:
    """One command of the catalog.

    ``kind``: 'operator' (produces a concept: ``X = CMD(...)``), 'procedure' (produces
    nothing), 'macro' (may produce a concept and CO() outputs). ``result`` is the
    produced type (or a rule). ``reuse``: whether ``reuse=X`` is refused, allowed or
    required. ``unsupported``: a reason when Ressort accepts the command but cannot run it.
    """

    name: str
    kind: str
    entries: tuple = ()
    result: str | ResultRule | None = None
    reuse: str = "no"
    rules: tuple[Rule, ...] = ()
    doc: str = ""
    unsupported: str | None = None
    family: str = ""
    checks: tuple[Callable[..., None], ...] = ()

    def __init__(self, name: str, *entries: Any, kind: str = "operator",
                 result: str | ResultRule | None = None, reuse: str = "no",
                 rules: tuple[Rule, ...] = (), doc: str = "", unsupported: str | None = None,
                 family: str = "", checks: tuple[Callable[..., None], ...] = ()):
        if kind not in KINDS:
            raise ValueError(f"command {name}: kind must be one of {KINDS}")
        if reuse not in REUSE:
            raise ValueError(f"command {name}: reuse must be one of {REUSE}")
        for key, value in dict(name=name, entries=tuple(entries), kind=kind, result=result,
                               reuse=reuse, rules=tuple(rules), doc=doc,
                               unsupported=unsupported, family=family,
                               checks=tuple(checks)).items():
            object.__setattr__(self, key, value)

    def with_family(self, family: str) -> Command:
        copy = object.__new__(Command)
        for key in self.__dataclass_fields__:
            object.__setattr__(copy, key, getattr(self, key))
        object.__setattr__(copy, "family", family)
        return copy


# ----------------------------------------------------------------------------- walking helpers


def iter_entries(entries: tuple, *, into_blocks: bool = True):
    """Yield the Simple/Factor entries of one level (descending into blocks)."""
    for entry in entries:
        if isinstance(entry, Block):
            if into_blocks:
                yield from iter_entries(entry.entries)
        else:
            yield entry


def first_entry(entries: tuple, name: str) -> Simple | Factor | None:
    for entry in iter_entries(entries):
        if entry.name == name:
            return entry
    return None


def supported_values(entry: Simple) -> tuple:
    """The allowed values that Ressort can also compute."""
    if entry.into is None:
        return ()
    if isinstance(entry.unsupported, str):
        return ()
    unsupported = entry.unsupported or {}
    return tuple(v for v in entry.into if v not in unsupported)

