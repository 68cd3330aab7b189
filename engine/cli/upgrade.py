"""``ressort upgrade DECK [-o OUT] [--check] [--to 2013|2020]``: a deck in the modern syntax
(``--to 2020``: in the syntax of Code_Aster 15, dialects/to2020.py).

The modern text goes to OUT (or standard output); the rules that fired and the
constructs that could not be rewritten go to standard error, located in the user's
deck. The file keeps its encoding and its line ends. Exit status: 0 done (with
``--check``: the deck is already modern), 1 (``--check`` only) the deck uses an older
syntax, 2 an error in the deck (it does not parse, or has a construct without a modern
equivalent; the rest is still rewritten).
"""

from __future__ import annotations

import sys
from pathlib import Path

from ressort.base.diagnostics import ExitStatus, render
from ressort.dialects import DialectOptions, upgrade_text, upgrade_to_2020
from ressort.syntax.source import read_source


def upgrade_command(deck: Path, output: Path | None = None, check: bool = False,
                    colour: bool = False, verbose: bool = False,
                    options: DialectOptions | None = None, to: str = "2013") -> int:
    """Run ``ressort upgrade``; see the module docstring. DeckError propagates (status 2).
    ``to='2020'``: the syntax of Code_Aster 15 instead of Ressort's internal (2013) one."""
    source = read_source(deck)
    if to == "2020":
        modern, notes = upgrade_to_2020(source.text, str(deck), options=options)
    else:
        modern, notes = upgrade_text(source.text, str(deck), options=options)
    sources = {source.path: source}
    for note in notes:
        if verbose or note.severity != "info":  # which rules applied: only when asked
            print(render(note, sources, colour=colour), file=sys.stderr)
    failed = any(note.is_error for note in notes)
    if check:
        changed = modern != source.text
        print(f"{deck}: {'older syntax: run ressort upgrade' if changed else 'modern syntax'}",
              file=sys.stderr)
        if failed:
            return ExitStatus.USER_ERROR
        return ExitStatus.NOOK if changed else ExitStatus.OK
    if _uses_crlf(deck):
        modern = modern.replace("\n", "\r\n")
    if output is None:
        sys.stdout.write(modern)
        sys.stdout.flush()
    else:
        output.write_bytes(modern.encode(source.encoding))
        print(f"{deck}: modern syntax written to {output}", file=sys.stderr)
    return ExitStatus.USER_ERROR if failed else ExitStatus.OK


def _uses_crlf(path: Path) -> bool:
    try:
        return b"\r\n" in path.read_bytes()
    except OSError:
        return False
