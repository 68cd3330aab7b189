"""Session commands: DEBUT, POURSUITE, FIN, DETRUIRE, DEBUG.

Their options (memory, debug checks, database formats) steer the reference code's own
machinery and never change a result, so Ressort accepts them and records what it was
asked. POURSUITE continues the study: after another command file of the same case it
goes on in the same session; as the first command of a run it would need the reference
code's saved database, which Ressort does not keep: refused with a clear message rather
than silently run from scratch.
"""

from __future__ import annotations

from typing import Any

from ressort.commands import implements
from ressort.commands.context import RunContext


@implements("DEBUT")
def debut(args: dict[str, Any], ctx: RunContext) -> None:
    """Start of the deck; the case name (CODE/NOM) is kept for the report."""
    code = args.get("CODE") or []
    name = code[0].get("NOM") if code else None
    if name:
        if ctx.case_name is None:
            ctx.case_name = str(name)
        ctx.info(f"DEBUT: case {name}", code="I-SESSION")
    else:
        ctx.info("DEBUT", code="I-SESSION")


@implements("POURSUITE")
def poursuite(args: dict[str, Any], ctx: RunContext) -> None:
    """In a later command file of a session, go on with what the files before left (the
    interpreter keeps its namespace and the store between them). Alone, continuing a
    saved run needs the reference code's database: not supported."""
    del args
    if ctx.session_part > 0:
        ctx.info(f"POURSUITE: command file {ctx.session_part + 1} of the case goes on with "
                 "the concepts and names of the ones before", code="I-SESSION")
        return
    ctx.error("E-NOT-SUPPORTED",
              "POURSUITE (continue a previous run from its saved database) is not supported "
              "by Ressort",
              hint="give both command files in one .export (F comm a.comm D 1, then F comm "
                   "a.com1 D 1): they run as one session; or merge them into one deck that "
                   "starts with DEBUT()")


@implements("FIN")
def fin(args: dict[str, Any], ctx: RunContext) -> None:
    """End of the deck: the interpreter ignores what follows; nothing to compute here."""
    del args
    count = len(ctx.tests)
    failed = sum(1 for t in ctx.tests if not t.ok)
    ctx.info(f"FIN: end of the deck ({count} comparison(s), {failed} NOOK)",
             code="I-SESSION")


@implements("DETRUIRE")
def detruire(args: dict[str, Any], ctx: RunContext) -> None:
    """Freeing concepts matters for the reference code's memory only: recorded, no effect."""
    names: list[str] = []
    for occurrence in args.get("CONCEPT") or []:
        concepts = occurrence.get("NOM", ())
        if not isinstance(concepts, (tuple, list)):
            concepts = (concepts,)
        names.extend(getattr(c, "name", "") or str(c) for c in concepts)
    if args.get("OBJET"):
        names.extend(str(o.get("CHAINE")) for o in args["OBJET"])
    listed = ", ".join(names) if names else "nothing"
    ctx.info(f"DETRUIRE ({listed}): no effect in Ressort, concepts stay available",
             code="I-SESSION")


@implements("DEBUG")
def debug(args: dict[str, Any], ctx: RunContext) -> None:
    """The reference code's developer checks never change a result: recorded only."""
    asked = ", ".join(f"{k}={v}" for k, v in sorted(args.items()) if v is not None)
    ctx.info(f"DEBUG ({asked or 'nothing'}): no effect in Ressort", code="I-SESSION")
