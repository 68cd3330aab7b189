"""Run the ordered rules over a deck until none fires; keep every position traceable.

One pass: every rule, in order, looks at the parse of the current text and proposes
edits; the accepted edits are applied, the new text is parsed again, and the next pass
starts. The passes stop when a pass proposes nothing (the text is modern) — at most
``MAX_PASSES``; rules that keep firing are a bug in a rule, reported as such.

The result is the modern text, the maps that carry positions back to the user's text,
the rules that fired (with where) and the constructs that could not be rewritten.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from ressort.base.diagnostics import DeckError, Diagnostic
from ressort.dialects.edits import EditChain, LineIndex, apply_edits
from ressort.dialects.era import Era, modern_bounds
from ressort.dialects.python2 import Prepass
from ressort.dialects.rule import DialectOptions, Pass, Rule
from ressort.syntax import ast
from ressort.syntax.parser import parse

MAX_PASSES = 8


@dataclass
class Outcome:
    """What the passes did to one deck."""

    original: str
    text: str
    module: ast.Module
    chain: EditChain
    fired: dict[str, list[tuple[int, int]]] = field(default_factory=dict)
    # (rule, message, region, keyword, hint, code, severity)
    losses: list[tuple[str, str, tuple[int, int], str, str, str, str]] = field(
        default_factory=list)
    passes: int = 0
    era: Era = field(default_factory=Era)

    @property
    def changed(self) -> bool:
        return self.text != self.original


def run_rules(module: ast.Module, filename: str, rules: Sequence[Rule],
              options: DialectOptions | None = None,
              prelude: Prepass | None = None) -> Outcome:
    """Rewrite ``module`` (parsed from ``module.source``) with ``rules``; see the module doc.

    ``prelude`` is the Python 2 pre-pass that produced ``module.source`` from the user's
    text: its map starts the chain, so every region leads back to what the user wrote.
    """
    options = options or DialectOptions()
    text = module.source
    chain = EditChain()
    original = text
    fired: dict[str, list[tuple[int, int]]] = {}
    if prelude is not None and prelude.changed:
        original = prelude.original
        chain.maps.append(prelude.mapping)
        fired = {name: list(regions) for name, regions in prelude.fired.items()}
    outcome = Outcome(original, text, module, chain, fired=fired)
    reading = Pass(module, text, options=options)
    outcome.era = estimate_era(module, rules, options, dry=reading)
    seen_losses: set[tuple[str, tuple[int, int]]] = set()
    current = module
    for number in range(MAX_PASSES + 1):
        step = Pass(current, text, options=options, era=outcome.era)
        if number == 0:
            step.reading_of(reading)  # same tree, same text: read once
        for rule in rules:
            step.current_rule = rule.name
            rule.apply(step)
        for loss in step.losses:
            where = chain.region(*loss.where)
            key = (loss.message, where)
            if key not in seen_losses:
                seen_losses.add(key)
                outcome.losses.append((loss.rule, loss.message, where, loss.keyword, loss.hint,
                                       loss.code, loss.severity))
        if not step.accepted:
            if step.deferred:
                raise _internal(filename, "rules deferred edits but none was applied")
            break
        if number == MAX_PASSES:
            raise _internal(filename, f"rules still fire after {MAX_PASSES} passes")
        for proposal in step.accepted:
            outcome.fired.setdefault(proposal.rule, []).append(chain.region(*proposal.where))
        text, mapping = apply_edits(text, step.edits)
        chain.maps.append(mapping)
        try:
            current = parse(text, filename)
        except DeckError as error:
            first = error.diagnostics[0]
            raise _internal(filename, f"a rewrite produced text that does not parse "
                            f"({first.message})") from None
        outcome.passes = number + 1
    outcome.text = text
    outcome.module = current
    return outcome


def estimate_era(module: ast.Module, rules: Sequence[Rule],
                 options: DialectOptions, dry: Pass | None = None) -> Era:
    """The dates the deck's constructs allow (see era.py): which dated rules would fire on
    the deck as written, and which modern forms it uses. ``dry``: a fresh pass over
    ``module`` to run the rules in (its reading is then shared with the first pass)."""
    from ressort.dialects.rules import RULES  # every dated rule dates, whichever ones run

    era = Era(given=options.era)
    if dry is None:
        dry = Pass(module, module.source, options=options)
    for rule in RULES:
        if not rule.marker:
            continue
        before = (len(dry.accepted), len(dry.losses), dry.deferred)
        dry.current_rule = rule.name
        rule.apply(dry)
        if (len(dry.accepted), len(dry.losses), dry.deferred) != before:
            era.old_forms.append(rule.name)
            era.low = max(era.low, rule.valid[0])
            era.high = min(era.high, rule.valid[1])
    from ressort.dialects.modern import modern_markers

    for form, first in modern_bounds(module, dry.nodes()) + modern_markers(dry.nodes()):
        era.modern_forms.append(form)
        era.low = max(era.low, first)
    return era


def remap_spans(module: ast.Module, outcome: Outcome, filename: str) -> None:
    """Point every span of the re-parsed modern ``module`` back into the original text."""
    new_lines = LineIndex(outcome.text)
    old_lines = LineIndex(outcome.original)
    cache: dict[object, object] = {}

    def remap(span):
        if span is None:
            return None
        if span in cache:
            return cache[span]
        start, end = new_lines.region(span)
        old_start, old_end = outcome.chain.region(start, end)
        result = old_lines.span(span.file or filename, old_start, old_end)
        cache[span] = result
        return result

    for node in ast.walk(module):
        node.span = remap(node.span)
        if isinstance(node, ast.Keyword):
            node.name_span = remap(node.name_span)


def _internal(filename: str, message: str) -> DeckError:
    from ressort.base.diagnostics import Span

    return DeckError(Diagnostic(
        "E-DIALECT-INTERNAL", f"internal error in the dialect rewrites: {message}",
        Span.point(filename, 1, 1),
        hint="this is a bug in Ressort; please report it with the deck"))
