"""``ressort`` — the command line: its parser, and which action runs.

    ressort check DECK.comm|CASE.export... [--syntax-only] [--json] [--mesh FILE]
    ressort run DECK.comm [--mesh FILE] [--unit N=FILE]... [--out DIR] [--json] [--junit FILE]
                [--time-limit SECONDS] [--max-output SIZE]
    ressort run CASE.export [...]
    ressort run A.export B.export ... [--junit FILE]     (a suite: the worst status wins)
    ressort run A.export B.export ... --jobs N [--scheduler ADDRESS|local] [--case-timeout S]
    ressort upgrade DECK.comm [-o OUT] [--check]
    ressort bless CASE... [--force] [--dry-run]          (write computed VALE_CALC)

Exit statuses (also in README and --help): 0 ran and every test OK (check: all files
fine); 1 ran and some test NOOK; 2 error in the user's input (syntax, catalog, runtime
error of the case); 3 internal error (a bug in Ressort); 124 time limit reached;
129/130/143 stopped by SIGHUP/SIGINT/SIGTERM.

Each action is a module of its own (``check``, ``run``, ``bless``, ``upgrade``, ``plot``;
``suite`` for a suite in parallel); their options are all in ``options``, the reading of
a case in ``cases``. Here, only what every action shares: the one place that turns what
escapes an action — an error in the user's input, a file that cannot be used, a signal,
a bug — into its message and its exit status.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import sys
import traceback

from ressort import __version__
from ressort.base.diagnostics import DeckError, Diagnostic, ExitStatus, render
from ressort.cli import options
from ressort.cli.check import check_command
from ressort.cli.options import TOP_EPILOG
from ressort.cli.run import run_command
from ressort.host import pipe, stop


@functools.cache
def build_parser() -> argparse.ArgumentParser:
    """The parser of ``ressort`` and of each of its actions; built once per process
    (parsing leaves it unchanged, so a process that runs several cases reuses it)."""
    parser = argparse.ArgumentParser(
        prog="ressort", description="Run Code_Aster command decks (.comm) — modal transients "
        "with CHOC and LAME_FLUIDE.", epilog=TOP_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"ressort {__version__}")
    options.colour_option(parser, top=True)
    sub = parser.add_subparsers(dest="action", required=True, metavar="ACTION")
    options.add_check(sub)
    options.add_run(sub)
    options.add_bless(sub)
    options.add_upgrade(sub)
    options.add_plot(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    with pipe.tolerate_closed_output(), stop.stop_at_once_on_signals():
        return _main(argv)


def _main(argv: list[str] | None) -> int:
    args = build_parser().parse_args(argv)
    colour = sys.stdout.isatty() and not args.no_color and not os.environ.get("NO_COLOR")
    try:
        return _dispatch(args, colour)
    except DeckError as error:
        return _fail(args, error.diagnostics, ExitStatus.USER_ERROR, colour)
    except OSError as error:  # a file or folder the user named cannot be read or written
        where = f" '{error.filename}'" if error.filename else ""
        return _fail(args, [Diagnostic("E-IO", f"cannot use{where}: {error.strerror or error}",
                                       hint="check the path and its permissions")],
                     ExitStatus.USER_ERROR, colour)
    except MemoryError:  # outside a deck's run (its run reports E-MEMORY itself)
        return _fail(args, [Diagnostic("E-MEMORY", "out of memory", hint="raise --max-memory, "
                                       "or give smaller inputs")], ExitStatus.USER_ERROR, colour)
    except KeyboardInterrupt as interrupt:
        reason = getattr(interrupt, "reason", None)
        print(stop.describe(reason), file=sys.stderr)
        return stop.exit_status(reason)
    except Exception as exc:  # noqa: BLE001 — the one place that turns bugs into status 3
        print(f"ressort: internal error: {type(exc).__name__}: {exc}\n"
              "This is a bug in Ressort, not in your deck; please report it with the deck. "
              "Set RESSORT_DEBUG=1 to see the traceback.", file=sys.stderr)
        if os.environ.get("RESSORT_DEBUG"):
            traceback.print_exc()
        if getattr(args, "json", False):
            print(json.dumps({"status": "internal-error", "error": f"{type(exc).__name__}: "
                              f"{exc}"}))
        return ExitStatus.INTERNAL_ERROR


def _dispatch(args: argparse.Namespace, colour: bool) -> int:
    """Run the action asked for. Those a plain run never needs are imported only when
    asked (blessing, upgrading, matplotlib's plotting)."""
    if args.action == "check":
        return check_command(args, colour)
    if args.action == "plot":
        from ressort.cli.plot import plot_command

        return plot_command(args)
    if args.action == "bless":
        from ressort.cli.bless import bless_command

        return bless_command(args, colour)
    if args.action == "upgrade":
        from ressort.cli.cases import dialect_options
        from ressort.cli.upgrade import upgrade_command

        return upgrade_command(args.deck, args.output, args.check, colour, args.verbose,
                               dialect_options(args), to=args.to)
    return run_command(args, colour)


def _fail(args: argparse.Namespace, diagnostics: list[Diagnostic], status: int,
          colour: bool) -> int:
    """Report errors that stopped the command before it could report by itself."""
    for diagnostic in diagnostics:
        print(render(diagnostic, colour=colour), file=sys.stderr)
    if getattr(args, "json", False):
        print(json.dumps({"status": "error",
                          "diagnostics": [d.to_json() for d in diagnostics]}))
    return status
