"""``INCLUDE(UNITE=n)``: the file attached to unit ``n`` read as deck text.

The reference code runs an included file in the deck's own namespace, as if its text
stood where the call is (decks keep lists of values there: instants, tables of
coefficients). The check reads it the same way, so that what it defines is known to
the statements after the call and its own mistakes are found before the run. Both go
through ``read_included``: one reading, one dialect, one set of diagnostics.
"""

from __future__ import annotations

from pathlib import Path

from ressort.base.diagnostics import DeckError, Diagnostic, SourceText, Span
from ressort.dialects import DialectOptions, parse_deck, rewrite
from ressort.interpreter.support import ModuleAliases, unsupported_constructs
from ressort.syntax import ast
from ressort.syntax.source import read_source

#: INCLUDE inside an included file, this deep at most (a file that includes itself)
MAX_INCLUDE_DEPTH = 8


def include_unit(keywords: dict[str, object], span: Span | None) -> int:
    """The unit an INCLUDE call names (``UNITE``, an integer; ``INFO`` is accepted)."""
    unknown = sorted(set(keywords) - {"UNITE", "INFO"})
    if unknown:
        raise DeckError(Diagnostic("E-CATALOG-UNKNOWN-KEYWORD", f"INCLUDE has no keyword "
                                   f"{unknown[0]}", span, hint="write INCLUDE(UNITE=n)"))
    unit = keywords.get("UNITE")
    if isinstance(unit, bool) or not isinstance(unit, int):
        raise DeckError(Diagnostic("E-INCLUDE", "INCLUDE needs UNITE=, the logical unit of "
                                   "the file to include (an integer)", span,
                                   hint="write INCLUDE(UNITE=60) and attach the file to "
                                        "unit 60 (F libr file D 60, or --unit 60=FILE)"))
    return unit


def read_included(unit: int, units: dict[int, Path], span: Span | None,
                  dialect: DialectOptions | None, strict: bool = False,
                  aliases: ModuleAliases | None = None
                  ) -> tuple[ast.Module, SourceText, list[Diagnostic]]:
    """The included file of ``unit`` parsed and rewritten as a deck is, with the notes
    of its reading and what the interpreter could not run in it. Raises DeckError (a
    unit attached to no file, a file that cannot be read or parsed). ``aliases``: the
    module names of the including deck (an included file may use its ``NP``)."""
    path = units.get(unit)
    if path is None:
        raise DeckError(Diagnostic(
            "E-INCLUDE-UNIT", f"INCLUDE(UNITE={unit}): no file is attached to unit {unit}",
            span, hint=f"attach the file to unit {unit} in the .export (F libr file D "
                       f"{unit}) or with --unit {unit}=FILE"))
    source = read_source(path)
    module, before = parse_deck(source.text, str(path), dialect)
    module, notes = rewrite(module, strict=strict, options=dialect, prelude=before)
    diagnostics = list(notes) + unsupported_constructs(module, aliases)
    return module, source, diagnostics
