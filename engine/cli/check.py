"""``ressort check DECK|CASE...``: parse and validate (against the mesh too), run nothing.

Every file is checked, whatever the others give; the exit status is 0 when every file
is fine, 2 otherwise. ``--json`` prints one record per file instead of the diagnostics.
"""

from __future__ import annotations

import argparse
import json
import sys

from ressort.base.diagnostics import Diagnostic, ExitStatus, SourceText, render
from ressort.cli.cases import dialect_options, read_case


def check_command(args: argparse.Namespace, colour: bool) -> int:
    """Check each deck or case of ``args.decks``; see the module docstring."""
    from ressort.cli.report import reading_summary
    from ressort.interpreter.pipeline import check_deck

    all_ok = True
    dialect = dialect_options(args)
    for argument in args.decks:
        case = read_case(args, argument)  # an .export: its deck, with its mesh
        path = case.deck
        result = check_deck(case.decks, syntax_only=args.syntax_only,
                            strict_dialect=args.dialect == "modern", dialect=dialect,
                            units=case.read_units())
        all_ok &= result.ok
        if args.json:
            print(json.dumps({"path": str(path), "ok": result.ok,
                              "diagnostics": [d.to_json() for d in result.diagnostics],
                              "reading": reading_summary(result.diagnostics, dialect)}))
        else:
            shown = [d for d in result.diagnostics if args.verbose or d.severity != "info"]
            print_diagnostics(shown, result.sources, colour)
            if result.ok:
                print(f"{path}: ok")
    return ExitStatus.OK if all_ok else ExitStatus.USER_ERROR


def print_diagnostics(diagnostics: list[Diagnostic],
                      source: SourceText | dict[str, SourceText] | None,
                      colour: bool) -> None:
    """Each diagnostic on standard error, quoting its line of ``source`` (or of the file
    it points to, among several: the command files of a session)."""
    sources = source if isinstance(source, dict) else \
        {source.path: source} if source is not None else {}
    for diagnostic in diagnostics:
        print(render(diagnostic, sources, colour=colour), file=sys.stderr)
