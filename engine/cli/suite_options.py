"""The options of ``ressort run`` that make a suite parallel, and whether they were given
(kept apart from ressort.cli.suite: a single run does not import the suite machinery)."""

from __future__ import annotations


def add_options(run) -> None:
    """The options of ``ressort run`` that make a suite parallel."""
    run.add_argument("--jobs", "-j", type=_positive_int, metavar="N",
                     help="run the cases in N processes at once (one line per finished case)")
    run.add_argument("--scheduler", metavar="ADDRESS",
                     help="hand the cases to a Dask distributed scheduler (tcp://host:8786), "
                          "or to a LocalCluster of --jobs workers with 'local' "
                          "(needs ressort[cluster])")
    run.add_argument("--case-timeout", type=float, metavar="SECONDS",
                     help="with --jobs/--scheduler: stop a case that runs longer (E-SUITE-TIMEOUT)")


def _positive_int(text: str) -> int:
    import argparse

    if not text.isdigit() or int(text) < 1:
        raise argparse.ArgumentTypeError(f"expected a positive number of jobs, got '{text}'")
    return int(text)


def wanted(args) -> bool:
    """Whether ``ressort run`` was asked to run its cases in parallel processes."""
    return bool(getattr(args, "jobs", None) or getattr(args, "scheduler", None))
