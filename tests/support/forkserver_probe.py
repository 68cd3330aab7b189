"""A fork server whose children run a probe instead of Ressort, for the fork server's
own tests: ``ForkServer("tests.support.forkserver_probe")`` (with this folder's parent
on ``PYTHONPATH``). Its children can change the server's state, crash and hang, so the
tests see that none of it reaches the next child or the server."""

from __future__ import annotations

import os
import signal
import sys
import time

from ressort.cli import forkserver

#: state every child inherits from the server; a child may change its own copy
SHARED = {"value": "pristine"}


def probe(argv: list[str]) -> int:
    """``set V``: print the inherited value, then change it; ``crash``: abort (SIGABRT);
    ``hang``: sleep for ever, ignoring Ctrl-C; ``status N``: exit with N."""
    action, *rest = argv
    if action == "set":
        print(SHARED["value"], flush=True)
        SHARED["value"] = rest[0]
        return 0
    if action == "crash":
        os.abort()
    if action == "hang":
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        print("hanging", flush=True)
        while True:
            time.sleep(1)
    if action == "status":
        return int(rest[0])
    print(f"unknown probe {action}", file=sys.stderr)
    return 2


def serve(address: str) -> None:
    forkserver.serve(address, probe)
