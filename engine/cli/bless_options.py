"""The options of ``ressort bless`` (kept apart from ressort.cli.bless: building the command
line's parser for any action must not import what only blessing needs)."""

from __future__ import annotations

from pathlib import Path

EPILOG = """exit status:
  0  blessed, or nothing to bless
  1  refused: a comparison with VALE_REFE fails (--force blesses anyway)
  2  the case does not run to its end (error in the user's input): nothing written
  3  internal error (a bug in Ressort: please report it)
  130 interrupted by the user: nothing written
"""


def add_parser(sub, formatter) -> None:
    """The ``ressort bless`` sub-command and its options, with its own exit statuses."""
    bless = sub.add_parser("bless", help="run cases and write the computed values into their "
                           "VALE_CALC", epilog=EPILOG, formatter_class=formatter)
    bless.add_argument("decks", type=Path, nargs="+", metavar="DECK.comm|CASE.export")
    bless.add_argument("--force", action="store_true",
                       help="bless even when a comparison with VALE_REFE fails")
    bless.add_argument("--dry-run", action="store_true",
                       help="print the diff, write nothing")
    bless.add_argument("--mesh", type=Path, help="mesh file attached to logical unit 20")
    bless.add_argument("--unit", action="append", default=[], metavar="N=FILE",
                       help="attach FILE to logical unit N (repeatable)")
    bless.add_argument("--out", type=Path, help="keep the results files in this folder "
                       "(default: a temporary one)")
    from ressort.cli.main import _dialect_option

    _dialect_option(bless)  # --dialect, --python, --era: the deck is read as `run` reads it
