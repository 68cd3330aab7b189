"""Dialect rewrite rules: older deck syntax (1990s–2012) → the modern syntax the catalog describes.

One mechanism serves running and upgrading. Each rule in ``RULES`` (ordered) looks at
the parsed deck and proposes text edits of the user's source; the edited text is parsed
again, and rules run again until none fires (``passes``). So:

- ``rewrite(module)`` — used by the pipeline before validation — returns the parse of
  the modern text, with every span pointing back into the user's original text;
- ``upgrade_text(text, filename)`` returns that modern text itself (``ressort upgrade``).

Running an old deck therefore executes exactly the tree of its upgraded text: the two
give bit-identical results by construction. The executor and the catalog only ever see
modern decks. Constructs without a modern equivalent are E-DIALECT-LOSS errors, never
silent drops; each rule that fired is reported once as an I-DIALECT note.
"""

from __future__ import annotations

import dataclasses

from ressort.base.diagnostics import DeckError, Diagnostic
from ressort.dialects.edits import LineIndex
from ressort.dialects.era import MODERN
from ressort.dialects.modern import DRIVER_CHANGE
from ressort.dialects.passes import Outcome, remap_spans, run_rules
from ressort.dialects.python2 import TEXT_RULES, Prepass, prepass
from ressort.dialects.rule import DialectOptions, Rule
from ressort.dialects.rules import BY_NAME, RULES
from ressort.syntax import ast
from ressort.syntax.parser import parse
from ressort.syntax.source import normalise_newlines

__all__ = ["RULES", "DialectOptions", "notes_of", "parse_deck", "rewrite", "upgrade_text"]

_ALL_RULES = {**{rule.name: rule for rule in TEXT_RULES}, **BY_NAME}


def parse_deck(text: str, filename: str,
               options: DialectOptions | None = None) -> tuple[ast.Module, Prepass | None]:
    """Parse a deck as its Python read it: Python 2 (the default) goes through the
    pre-pass first. The module's text is the Python 3 one; pass the pre-pass to
    ``rewrite`` so that spans lead back to the user's text. A syntax error is reported
    at the user's text. Raises DeckError.
    """
    options = options or DialectOptions()
    if options.python != 2:
        return parse(text, filename), None
    text = normalise_newlines(text)
    if text.startswith("\ufeff"):
        text = text[1:]
    before = prepass(text)
    if not before.changed:
        return parse(text, filename), None
    try:
        return parse(before.text, filename), before
    except DeckError as error:
        raise DeckError([_back(d, before, filename) for d in error.diagnostics]) from None


def _back(diagnostic: Diagnostic, before: Prepass, filename: str) -> Diagnostic:
    """A diagnostic about the pre-pass's text, located in the user's text."""
    if diagnostic.span is None or before.mapping is None:
        return diagnostic
    new_lines, old_lines = LineIndex(before.text), LineIndex(before.original)
    start, end = new_lines.region(diagnostic.span)
    span = old_lines.span(diagnostic.span.file or filename, before.mapping.start(start),
                          max(before.mapping.end(end), before.mapping.start(start)))
    return dataclasses.replace(diagnostic, span=span)


def rewrite(module: ast.Module, *, strict: bool = False,
            rules: tuple[Rule, ...] = RULES, options: DialectOptions | None = None,
            prelude: Prepass | None = None) -> tuple[ast.Module, list[Diagnostic]]:
    """Apply the ordered rewrite rules; return the modern module and the rules' notes.

    ``strict=True`` turns every rewrite into an error (E-DIALECT-OLD): for users who want
    their decks kept in the modern syntax. ``prelude``: what ``parse_deck`` returned.
    """
    filename = module.span.file if module.span else "<deck>"
    if not module.source:  # a tree built without its text: nothing to edit
        return module, []
    try:
        outcome = run_rules(module, filename, rules, options, prelude)
    except DeckError as error:
        return module, list(error.diagnostics)
    notes = notes_of(outcome, filename, strict=strict)
    if not outcome.changed:
        return module, notes
    modern = outcome.module
    remap_spans(modern, outcome, filename)
    modern.source = outcome.original
    modern.encoding = module.encoding
    return modern, notes


def upgrade_text(text: str, filename: str, rules: tuple[Rule, ...] = RULES,
                 options: DialectOptions | None = None) -> tuple[str, list[Diagnostic]]:
    """The deck ``text`` in modern syntax (untouched parts kept as written), and the notes.

    Raises DeckError if ``text`` does not parse.
    """
    module, before = parse_deck(text, filename, options)
    outcome = run_rules(module, filename, rules, options, before)
    return outcome.text, notes_of(outcome, filename)


def upgrade_to_2020(text: str, filename: str,
                    options: DialectOptions | None = None) -> tuple[str, list[Diagnostic]]:
    """The deck ``text`` in the syntax of Code_Aster 15 (2020): first our internal form
    (every reading rule), then the 2020 forms (``to2020.py``); the notes of both."""
    from ressort.dialects.to2020 import TO_2020_RULES

    internal, notes = upgrade_text(text, filename, options=options)
    module = parse(internal, filename)
    outcome = run_rules(module, filename, TO_2020_RULES, options)
    return outcome.text, notes + notes_of(outcome, filename)


def notes_of(outcome: Outcome, filename: str, strict: bool = False) -> list[Diagnostic]:
    """One note per rule that fired (where first, the other places as notes), then losses;
    an I-DIALECT-ERA note says how the deck was dated when an old default was written."""
    lines = LineIndex(outcome.original)
    notes: list[Diagnostic] = []
    dated = [name for name in outcome.fired if getattr(_ALL_RULES.get(name), "changed", None)]
    if dated:
        first = min(r for name in dated for r in outcome.fired[name])
        notes.append(Diagnostic(
            "I-DIALECT-ERA", f"rules whose defaults depend on the deck's era applied "
            f"({', '.join(dated)}): the deck is {outcome.era.describe()}",
            lines.span(filename, *first), severity="info",
            hint="give the deck's version with --era (e.g. --era 11.2 or --era 2012-06) if "
                 "this guess is wrong"))
    era = outcome.era
    if (era.low > MODERN and not era.old_forms) or (era.given is not None
                                                     and era.given > MODERN):
        driver = "2015" if era.is_after(DRIVER_CHANGE) else "2013"
        notes.append(Diagnostic(
            "I-DIALECT-VERSION", f"the deck is {era.describe()}: its generalized "
            f"transients run the {driver} driver", lines.span(filename, 0, 0),
            severity="info", hint="give the deck's version with --era (e.g. --era 15.2 or "
                                  "--era 2013) if this guess is wrong"))
    for name, regions in outcome.fired.items():
        rule = _ALL_RULES.get(name)
        era = rule.era if rule else "older versions"
        summary = rule.summary if rule else name
        first, *others = sorted(regions)
        also = tuple(f"also at {lines.span(filename, *r)}" for r in others[:20])
        if len(others) > 20:
            also += (f"and {len(others) - 20} more",)
        count = len(regions)
        where = f"{count} place{'s' if count > 1 else ''}"
        if strict:
            notes.append(Diagnostic(
                "E-DIALECT-OLD", f"old syntax ({era}, rule '{name}', {where}): {summary}",
                lines.span(filename, *first), severity="error", notes=also,
                hint="run 'ressort upgrade DECK -o NEW.comm' to get the modern syntax"))
        else:
            notes.append(Diagnostic(
                "I-DIALECT", f"older syntax rewritten ({era}, rule '{name}', {where}): "
                f"{summary}", lines.span(filename, *first), severity="info", notes=also))
    for rule_name, message, region, keyword, hint, code, severity in outcome.losses:
        notes.append(Diagnostic(
            code, f"{message} (rule '{rule_name}')", lines.span(filename, *region),
            hint=hint, severity=severity, path=keyword or None))
    notes.sort(key=lambda d: (d.span.line, d.span.col) if d.span else (0, 0))
    return notes
