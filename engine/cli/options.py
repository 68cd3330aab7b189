"""The options of every ``ressort`` action, and the types that read their values.

Only argparse here: building the parser of any action imports nothing the actions
themselves need (the suite machinery, blessing, matplotlib), so that ``ressort run`` on
one deck starts as fast as it can, and every action module can import these helpers
without importing one another.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

#: default of --max-output: the largest transient archive a run writes without being told
DEFAULT_MAX_OUTPUT = "10G"

EPILOG = """exit status:
  0  ran and every test OK
  1  ran and at least one test NOOK
  2  error in the user's input (syntax, catalog, runtime error of the case)
  3  internal error (a bug in Ressort: please report it)
  124 the time limit was reached (P time_limit, --time-limit; results so far on disk)
  129 stopped by SIGHUP (results computed so far are on disk)
  130 interrupted by the user, SIGINT (results computed so far are on disk)
  143 stopped by SIGTERM (results computed so far are on disk)
"""

CHECK_EPILOG = """exit status:
  0  every file fine
  2  an error in some file (syntax, catalog, mesh): each one is reported
  3  internal error (a bug in Ressort: please report it)
  130 interrupted by the user
"""

UPGRADE_EPILOG = """exit status:
  0  the modern deck written (--check: the deck is already modern)
  1  --check only: the deck uses older syntax
  2  error in the user's input (the deck cannot be read)
  3  internal error (a bug in Ressort: please report it)
"""

PLOT_EPILOG = """exit status:
  0  the picture written (or, with no NAME, what can be drawn listed)
  2  not a results file, no such concept, choc or dof, or matplotlib not installed
  3  internal error (a bug in Ressort: please report it)
"""

TOP_EPILOG = """each action's exit statuses: ressort ACTION --help
  (run: 0 every test OK, 1 a test NOOK, 2 error in the input, 3 internal error,
  124 time limit, 129/130/143 stopped by SIGHUP/SIGINT/SIGTERM)
"""

BLESS_EPILOG = """exit status:
  0  blessed, or nothing to bless
  1  refused: a comparison with VALE_REFE fails (--force blesses anyway)
  2  the case does not run to its end (error in the user's input): nothing written
  3  internal error (a bug in Ressort: please report it)
  130 interrupted by the user: nothing written
"""

_FORMATTER = argparse.RawDescriptionHelpFormatter


# ----------------------------------------------------------------------------- actions


def add_check(sub: Any) -> None:
    """``ressort check``: parse and validate, run nothing."""
    check = sub.add_parser("check", help="parse and validate decks without running them",
                           epilog=CHECK_EPILOG, formatter_class=_FORMATTER)
    colour_option(check)
    check.add_argument("decks", nargs="+", type=Path, metavar="DECK")
    check.add_argument("--syntax-only", action="store_true", help="parse only, no catalog check")
    check.add_argument("--json", action="store_true",
                       help="one JSON record per file on standard output")
    check.add_argument("--verbose", action="store_true",
                       help="also print notes (e.g. each dialect rewrite applied)")
    check.add_argument("--mesh", type=Path, help="the mesh (unit 20) to check group and node "
                       "names against (default: the .export's, or DECK.mail beside the deck)")
    check.add_argument("--unit", action="append", default=[], metavar="N=FILE",
                       help="attach FILE to logical unit N (repeatable)")
    dialect_options(check)


def add_run(sub: Any) -> None:
    """``ressort run``: one deck, or a suite (one after the other, or in parallel)."""
    run = sub.add_parser("run", help="run a deck (.comm) or a case (.export)",
                         epilog=EPILOG, formatter_class=_FORMATTER)
    colour_option(run)
    run.add_argument("decks", type=Path, nargs="+", metavar="DECK.comm|CASE.export",
                     help="one deck, or several run one after the other (a suite): the "
                          "exit status is the worst of the runs")
    run.add_argument("--mesh", type=Path, help="mesh file attached to logical unit 20")
    run.add_argument("--unit", action="append", default=[], metavar="N=FILE",
                     help="attach FILE to logical unit N (repeatable)")
    run.add_argument("--out", type=Path, help="folder for the results file "
                     "(default: next to the deck)")
    run.add_argument("--json", action="store_true", help="print the run report as one JSON object")
    run.add_argument("--junit", type=Path, metavar="FILE", help="also write a JUnit XML report")
    run.add_argument("--digits", type=digits, metavar="N",
                     help="show values in the test table with N significant digits "
                          "(default: as many as it takes to tell them apart; 17: all)")
    run.add_argument("--time-limit", type=seconds, metavar="SECONDS",
                     help="stop each deck cleanly after SECONDS (exit 124, results kept); "
                          "overrides the .export's 'P time_limit'")
    run.add_argument("--max-output", type=size, default=size(DEFAULT_MAX_OUTPUT),
                     metavar="SIZE", help="refuse a transient whose archive would exceed "
                     f"SIZE bytes (suffixes K, M, G, T; 0: no cap; default {DEFAULT_MAX_OUTPUT})"
                     "; free disk space is always checked")
    run.add_argument("--max-memory", type=size, default=None, metavar="SIZE",
                     help="the memory a deck may build beyond what Ressort holds (suffixes "
                     "K, M, G, T; default and 0: three quarters of the machine's memory); "
                     "beyond it the run stops with E-MEMORY, its results file closed")
    run.add_argument("--interpreted", action="store_true",
                     help="run the time loop in plain Python (slow; for debugging)")
    run.add_argument("--quiet", action="store_true", help="print only the test table and errors")
    run.add_argument("--verbose", action="store_true",
                     help="also print informational messages (step counts, defaults used)")
    dialect_options(run)
    suite_options(run)


def suite_options(run: argparse.ArgumentParser) -> None:
    """The options of ``ressort run`` that make a suite parallel."""
    run.add_argument("--jobs", "-j", type=positive_int, metavar="N",
                     help="run the cases N at a time, each in a fresh child of one preloaded "
                          "fork server (one line per finished case)")
    run.add_argument("--scheduler", metavar="ADDRESS",
                     help="hand the cases to a Dask distributed scheduler (tcp://host:8786), "
                          "or to a LocalCluster of --jobs workers with 'local' "
                          "(needs ressort[cluster])")
    run.add_argument("--case-timeout", type=float, metavar="SECONDS",
                     help="stop each case that runs longer than SECONDS (E-SUITE-TIMEOUT, exit "
                          "124, results kept), with or without --jobs; the smallest of it, "
                          "--time-limit and 'P time_limit' applies")


def parallel_wanted(args: argparse.Namespace) -> bool:
    """Whether ``ressort run`` was asked to run its cases in parallel processes."""
    return bool(getattr(args, "jobs", None) or getattr(args, "scheduler", None))


def add_bless(sub: Any) -> None:
    """``ressort bless``, with its own exit statuses."""
    bless = sub.add_parser("bless", help="run cases and write the computed values into their "
                           "VALE_CALC", epilog=BLESS_EPILOG, formatter_class=_FORMATTER)
    colour_option(bless)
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
    dialect_options(bless)  # --dialect, --python, --era: the deck is read as `run` reads it


def add_upgrade(sub: Any) -> None:
    """``ressort upgrade``: an older deck in the modern syntax."""
    upgrade = sub.add_parser("upgrade", help="rewrite a deck of an older syntax (1990s-2012) in "
                             "the modern one", epilog=UPGRADE_EPILOG,
                             formatter_class=_FORMATTER)
    colour_option(upgrade)
    upgrade.add_argument("deck", type=Path, metavar="DECK")
    upgrade.add_argument("-o", "--output", type=Path, metavar="OUT",
                         help="write the modern deck to OUT (default: standard output)")
    upgrade.add_argument("--check", action="store_true",
                         help="only tell: exit 0 if the deck is modern, 1 if it is not")
    upgrade.add_argument("--verbose", action="store_true",
                         help="print a note for every rewrite rule applied")
    upgrade.add_argument("--to", choices=("2013", "2020"), default="2013",
                         help="2013 (default): the syntax Ressort validates against (decks of "
                              "1990s-2020 read into it); 2020: the syntax of Code_Aster 15")
    reading_options(upgrade)


def add_plot(sub: Any) -> None:
    """``ressort plot``: curves of a results file (matplotlib only when it draws)."""
    plot = sub.add_parser("plot", help="draw stored functions, histories and choc quantities "
                          "of a results file to PNG (needs matplotlib: ressort[plot])",
                          description="Draw concepts of a results file (RESULTS.h5, written "
                          "by ressort run) to one PNG: a function (fonction, nappe), the "
                          "modal coordinates of a transient (tran_gene) or one of its chocs, "
                          "a dof of a physical transient (dyna_trans). Every curve is "
                          "labelled; the axes carry the field and its unit.",
                          epilog=PLOT_EPILOG, formatter_class=_FORMATTER)
    colour_option(plot)
    plot.add_argument("results", type=Path, metavar="RESULTS.h5",
                      help="a results file written by ressort run")
    plot.add_argument("names", nargs="*", metavar="NAME",
                      help="concepts to draw on one figure (none: list what can be drawn)")
    plot.add_argument("-o", "--output", type=Path, metavar="FILE.png",
                      help="the picture (default: RESULTS_NAME.png next to the results)")
    plot.add_argument("--choc", metavar="LABEL",
                      help="of a tran_gene: draw this choc (its INTITULE, or its number "
                           "from 1) instead of the modal coordinates")
    plot.add_argument("--kind", choices=("history", "force-gap", "phase"), default="history",
                      help="history: against time (default); force-gap: a choc's normal "
                           "force against its normal distance; phase: velocity against "
                           "displacement (of each mode, a choc, or a dof)")
    plot.add_argument("--field", choices=("DEPL", "VITE", "ACCE"), default="DEPL",
                      help="the field drawn against time (default DEPL)")
    plot.add_argument("--dof", type=int, default=0, metavar="INDEX",
                      help="of a dyna_trans: the dof drawn, from 0 (default 0)")
    plot.add_argument("--title", default="", help="the picture's title (default: the "
                      "concepts drawn and the results file)")


# ----------------------------------------------------------------------------- shared


def colour_option(parser: argparse.ArgumentParser, top: bool = False) -> None:
    """``--no-color``, before the action (``ressort --no-color run``) or after it
    (``ressort run --no-color``): an action's own copy leaves the value alone unless
    given (SUPPRESS), so that the one before the action still counts."""
    parser.add_argument("--no-color", action="store_true",
                        default=False if top else argparse.SUPPRESS,
                        help="never colour the output (as NO_COLOR=1 does)")


def dialect_options(parser: argparse.ArgumentParser) -> None:
    """``--dialect`` (rewrite older syntax, or refuse it) and the reading options."""
    parser.add_argument("--dialect", choices=("auto", "modern"), default="auto",
                        help="auto: rewrite older syntax (1990s-2012) per construct "
                             "(default); modern: refuse it (E-DIALECT-OLD)")
    reading_options(parser)


def reading_options(parser: argparse.ArgumentParser) -> None:
    """``--python`` and ``--era``: how the deck's own version read it."""
    parser.add_argument("--python", type=int, choices=(2, 3), default=2,
                        help="the Python the deck was written for: 2 (default, as the "
                             "reference ran decks up to 2013: Python 2 syntax accepted, "
                             "integer / floor-divides) or 3")
    parser.add_argument("--era", metavar="DATE|VERSION",
                        help="the version the deck was written for (e.g. 10.3, 11.0.8, "
                             "2008-06): decides the old defaults written out, instead of "
                             "dating the deck by its own constructs")


# ----------------------------------------------------------------------------- value types


def digits(text: str) -> int:
    """``--digits N``: 1 to 17 significant digits (17 spell any double exactly)."""
    if not text.isdigit() or not 1 <= int(text) <= 17:
        raise argparse.ArgumentTypeError(f"expected a number of digits from 1 to 17, "
                                         f"got '{text}'")
    return int(text)


def seconds(text: str) -> float:
    """``--time-limit SECONDS``: a positive, finite number."""
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got '{text}'")
    return value


_UNITS = {"": 1, "K": 10**3, "M": 10**6, "G": 10**9, "T": 10**12}


def size(text: str) -> int:
    """``500M``, ``10G``, ``1234`` (bytes); 0 means no cap."""
    number, suffix = text.strip().upper().rstrip("B"), ""
    if number[-1:] and number[-1:] in _UNITS:  # '' is in _UNITS too: --max-output ''
        number, suffix = number[:-1], number[-1]
    try:
        value = float(number) * _UNITS[suffix]
    except (ValueError, KeyError):
        value = -1.0
    if not 0 <= value < float("inf"):
        raise argparse.ArgumentTypeError(f"expected a size such as 500M or 10G, got '{text}'")
    return int(value)


def positive_int(text: str) -> int:
    """``--jobs N``: at least one process."""
    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"expected a positive number of jobs, got '{text}'")
    return int(text)
