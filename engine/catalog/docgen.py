"""Generate the command reference (docs/commands.md) from the catalog itself.

    python -m ressort.catalog.docgen > docs/commands.md

The catalog is the single source: what the validator accepts is what the reference
says, keyword by keyword (type, count, default, allowed values, what Ressort does not
support yet, conditions of the blocks, rules, produced concept, CO() outputs).
A test checks that the committed file is up to date.
"""

from __future__ import annotations

import sys

from ressort.catalog.schema import (
    CO,
    MANY,
    Always,
    Block,
    Command,
    Factor,
    Simple,
    describe_result,
    supported_values,
    type_label,
)
from ressort.catalog.values import MISSING

DIAGNOSTIC_CODES = (
    ("E-CATALOG-UNKNOWN-COMMAND", "an upper-case call that is neither a catalog command nor "
                                  "defined in the deck; the hint suggests close names"),
    ("E-CATALOG-UNKNOWN-KEYWORD", "a keyword the command (or the _F occurrence) does not "
                                  "have, or has only under a condition that does not hold"),
    ("E-CATALOG-TYPE", "a value of the wrong kind (text for a real, a number for a concept, "
                       "a value where _F(...) is expected, CO() where not allowed...)"),
    ("E-CATALOG-CONCEPT-TYPE", "a concept of the wrong type (e.g. a mode_meca where a "
                               "matr_asse_gene_r is expected), with where it was made"),
    ("E-CATALOG-MISSING", "a mandatory keyword (or factor keyword) is absent"),
    ("E-CATALOG-VALUE", "a value outside the allowed values or bounds"),
    ("E-CATALOG-INT-RANGE", "an integer beyond what Ressort can hold (more than 2**53 in "
                            "absolute value)"),
    ("E-CATALOG-RULE", "a rule of the level is violated (UN_PARMI, EXCLUS, AU_MOINS_UN, "
                       "PRESENT_PRESENT, PRESENT_ABSENT, ENSEMBLE)"),
    ("E-CATALOG-COUNT", "wrong number of values of a keyword, or of occurrences of a factor "
                        "keyword"),
    ("E-CATALOG-POSITIONAL", "positional arguments given to a command or to _F()"),
    ("E-NAME-UNDEFINED", "a name used before anything defines it"),
    ("E-REUSE", "reuse= on a command that does not accept it, naming another concept than "
                "the one assigned, or missing where the command works in place"),
    ("E-RESULT-UNNAMED", "a command that produces a concept called without NAME = ..."),
    ("E-CO", "CO() without a literal name"),
    ("E-NOT-SUPPORTED", "valid deck syntax that Ressort cannot compute yet (a scheme, an "
                        "option, a feature); the hint says what is supported"),
)

KIND_LABELS = {"operator": "operator (NAME = CMD(...))", "procedure": "procedure (CMD(...))",
               "macro": "macro"}
REUSE_LABELS = {"no": "not allowed", "optional": "allowed (NAME = CMD(reuse=NAME, ...))",
                "required": "required (NAME = CMD(reuse=NAME, ...))"}


def generate(catalog: dict[str, Command], family_of: dict[str, str]) -> str:
    lines: list[str] = []
    add = lines.append
    add("# Command reference")
    add("")
    add("Generated from the catalog (`engine/catalog/`) by "
        "`python -m ressort.catalog.docgen > docs/commands.md`; do not edit by hand.")
    add("")
    add("Every command of a deck is checked against these schemas before anything runs "
        "(`ressort check`), all problems at once, each with its file:line:col, keyword "
        "path and a hint. Keyword names, defaults and allowed values are those of the "
        "reference code's catalogs of versions 10–11 (2010–2013); each family module says "
        "which catalog each fact comes from. Values marked *not supported* are valid deck "
        "syntax that Ressort reports (E-NOT-SUPPORTED) instead of computing.")
    add("")
    add("The schemas describe the modern syntax only. Older decks (1990s–2012: "
        "`MACRO_PROJ_BASE`, `REST_BASE_PHYS`, `MODE_ITER_SIMULT(MATR_A=, MATR_B=)`, the old "
        "`DYNA_TRAN_MODAL` keywords, `TEST_RESU(VALE=, PRECISION=)`...) are rewritten into "
        "it by the dialect rules before the check (docs/dialects.md), so their calls are "
        "checked, and reported, as the commands below.")
    add("")
    add("Reading an entry: `KEYWORD` *type* (count) — mandatory / default — allowed values. "
        "Types: integer, real (an integer is accepted), text, node / node group / cell / "
        "cell group names (text), `CO(\"name\")` outputs of macros, or a concept type "
        "(`mode_meca`...). A factor keyword takes `_F(...)` or a tuple of them; *default "
        "occurrence* means that, when absent, one occurrence of its defaults is used. "
        "*when ...*: keywords that exist only under that condition.")
    add("")
    add("## Diagnostics of the validation")
    add("")
    add("| code | meaning |")
    add("|---|---|")
    for code, meaning in DIAGNOSTIC_CODES:
        add(f"| `{code}` | {meaning} |")
    add("")
    add("## Commands by family")
    add("")
    families: dict[str, list[str]] = {}
    for name in catalog:
        families.setdefault(family_of[name], []).append(name)
    for family, names in families.items():
        links = ", ".join(f"[{n}](#{_anchor(n)})" for n in names)
        add(f"- **{family}** (`engine/catalog/{family}.py`): {links}")
    for family, names in families.items():
        add("")
        add(f"## Family {family}")
        add("")
        add(f"Catalog: `engine/catalog/{family}.py`; implementation: "
            f"`engine/commands/{family}.py`.")
        for name in names:
            _command(catalog[name], lines)
    add("")
    return "\n".join(lines)


def _anchor(name: str) -> str:
    return name.lower()


def _command(command: Command, lines: list[str]) -> None:
    add = lines.append
    add("")
    add(f"### {command.name}")
    add("")
    if command.doc:
        add(command.doc)
        add("")
    add(f"- kind: {KIND_LABELS[command.kind]}")
    add(f"- produces: {describe_result(command.result)}")
    outputs = _outputs(command.entries, [])
    if outputs:
        add(f"- CO() outputs: {'; '.join(outputs)}")
    add(f"- reuse: {REUSE_LABELS[command.reuse]}")
    if command.unsupported:
        add(f"- **not supported**: {command.unsupported}")
    if command.rules:
        add(f"- rules: {', '.join(f'`{r.describe()}`' for r in command.rules)}")
    add("")
    _entries(command.entries, lines, 0)


def _outputs(entries: tuple, path: list[str]) -> list[str]:
    found: list[str] = []
    for entry in entries:
        if isinstance(entry, Block):
            found += _outputs(entry.entries, path)
        elif isinstance(entry, Factor):
            found += _outputs(entry.entries, path + [entry.name])
        elif CO in entry.types and entry.produces is not None:
            found.append(f"{'/'.join(path + [entry.name])} → {describe_result(entry.produces)}")
    return found


def _entries(entries: tuple, lines: list[str], depth: int) -> None:
    indent = "  " * depth
    for entry in entries:
        if isinstance(entry, Block):
            if isinstance(entry.condition, Always):
                for rule in entry.rules:
                    lines.append(f"{indent}- rule `{rule.describe()}`")
                continue
            text = f"{indent}- when `{entry.condition.describe()}`:"
            if entry.doc:
                text += f" {entry.doc}"
            if entry.open and not entry.entries:
                text += " (keywords accepted unchecked)"
            lines.append(text)
            for rule in entry.rules:
                lines.append(f"{indent}  - rule `{rule.describe()}`")
            _entries(entry.entries, lines, depth + 1)
        elif isinstance(entry, Factor):
            lines.append(f"{indent}- {_factor_line(entry)}")
            for rule in entry.rules:
                lines.append(f"{indent}  - rule `{rule.describe()}`")
            _entries(entry.entries, lines, depth + 1)
        else:
            lines.append(f"{indent}- {_simple_line(entry)}")


def _factor_line(entry: Factor) -> str:
    status = {"o": "mandatory", "f": "optional", "d": "default occurrence"}[entry.status]
    parts = [f"`{entry.name}` factor, {_occurrences(entry.min, entry.max)}, {status}"]
    if entry.open:
        parts.append("other keywords accepted unchecked")
    text = "; ".join(parts)
    if entry.unsupported:
        text += f" — **not supported**: {entry.unsupported}"
    if entry.doc:
        text += f" — {entry.doc}"
    return text


def _occurrences(low: int, high: int | None) -> str:
    if high is None:
        return "any number of occurrences"
    if high == 1:
        return "one occurrence"
    return f"up to {high} occurrences"


def _count(entry: Simple) -> str:
    if entry.max == 1:
        return ""
    if entry.max is MANY:
        return f" (list, at least {entry.min})" if entry.min > 1 else " (list)"
    if entry.min == entry.max:
        return f" ({entry.max} values)"
    return f" ({entry.min} to {entry.max} values)"


def _simple_line(entry: Simple) -> str:
    types = " or ".join(type_label(t) for t in entry.types)
    text = f"`{entry.name}` *{types}*{_count(entry)}"
    details: list[str] = []
    if entry.default is not MISSING:
        details.append(f"default {entry.default!r}")
    elif entry.mandatory:
        details.append("mandatory")
    if entry.into is not None:
        details.append("one of " + ", ".join(repr(v) for v in entry.into))
    if entry.val_min is not None:
        details.append(f">= {entry.val_min}")
    if entry.val_max is not None:
        details.append(f"<= {entry.val_max}")
    if details:
        text += " — " + "; ".join(details)
    if isinstance(entry.unsupported, str):
        text += f" — **not supported**: {entry.unsupported}"
    elif entry.unsupported:
        usable = supported_values(entry)
        reasons = list(dict.fromkeys(entry.unsupported.values()))
        if len(entry.unsupported) > len(usable) and usable:
            text += (f" — Ressort supports {', '.join(repr(v) for v in usable)} only "
                     f"({'; '.join(reasons)})")
        else:
            text += " — not supported: " + ", ".join(
                f"{value!r} ({reason})" for value, reason in entry.unsupported.items())
    if entry.doc:
        text += f" — {entry.doc}"
    return text


def main() -> int:
    from ressort.catalog import _FAMILY_OF, CATALOG

    sys.stdout.write(generate(CATALOG, _FAMILY_OF))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
