"""Session commands: DEBUT, POURSUITE, FIN, DETRUIRE.

Their options (memory, debug checks, database formats) steer the reference code's own
machinery and never change a result, so Ressort accepts them and records what it was
asked. POURSUITE continues a previous run from its saved database, which Ressort does
not keep: it is refused with a clear message rather than silently run from scratch.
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
    """Continuing a saved run needs the reference code's database: not supported."""
    del args
    ctx.error("E-NOT-SUPPORTED",
              "POURSUITE (continue a previous run from its saved database) is not supported "
              "by Ressort",
              hint="merge the decks of the run and of its continuation into one deck that "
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
