"""POST_DYNA_MODA_T RELA_EFFO_DEPL: the phases of a force–displacement relation
(postpro.md §7.5, longtail_nonlinear.md §5.4).

Per archived record the reference stores the relation's argument x = Σ_j ψ_j q_j (REDD)
and its nonlinear flag (REDC: 1, or 0 when |f(x)| ≤ ε). Ressort computes both from the
archived displacements and the RELATION itself, evaluated in Python (the same values the
time loop evaluated at the archived states). One row per maximal run of consecutive
records with flag 1: PHASE (its number), INST_INIT, INST_FIN (its first and last
instants), MAXI (the signed x of largest modulus, the first on ties) and INST_MAXI.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import Table
from ressort.commands.context import RunContext
from ressort.functions.evaluate import evaluate_function

EPS = 2.220446049250313e-16
COLUMNS = {"RELATION": "K8", "NOEUD": "K8", "CMP": "K8", "PHASE": "I", "INST_INIT": "R",
           "INST_FIN": "R", "MAXI": "R", "INST_MAXI": "R"}


def relation_value(function: Any, x: float) -> float:
    """RELATION at ``x``: a FORMULE called with its one parameter, or a function."""
    if function.type_name == "formule":
        return float(function(x))
    return float(evaluate_function(function, x))


def phases(instants: np.ndarray, x: np.ndarray, flags: np.ndarray) -> list[dict[str, Any]]:
    """The rows of the runs of consecutive records with flag 1."""
    rows: list[dict[str, Any]] = []
    start = None
    for i in range(len(flags) + 1):
        on = i < len(flags) and flags[i]
        if on and start is None:
            start = i
        if not on and start is not None:
            window = np.abs(x[start:i])
            peak = start + int(np.argmax(window))
            rows.append({"PHASE": len(rows) + 1, "INST_INIT": float(instants[start]),
                         "INST_FIN": float(instants[i - 1]), "MAXI": float(x[peak]),
                         "INST_MAXI": float(instants[peak])})
            start = None
    return rows


def relation_table(result: Any, occurrence: dict[str, Any], ctx: RunContext) -> Table:
    """The table of the RELA_EFFO_DEPL of ``result`` at (NOEUD, NOM_CMP)."""
    node, component = occurrence.get("NOEUD"), occurrence.get("NOM_CMP")
    node = node if isinstance(node, str) or node is None else node[0]
    found = [r for r in getattr(result, "relations", [])
             if r["kind"] == "DEPL" and r["node"] == node and r["component"] == component]
    if not found:
        ctx.error("E-PDMT-RELATION", f"{result.name} has no RELA_EFFO_DEPL on ({node}, "
                  f"{component}) (the reference: PREPOST4_57)",
                  hint="give the NOEUD and NOM_CMP of one of its RELA_EFFO_DEPL",
                  path="POST_DYNA_MODA_T / RELA_EFFO_DEPL")
    relation = found[0]
    instants = np.asarray(result.instants, dtype=np.float64)
    x = np.asarray(result.column("DEPL"), dtype=np.float64) @ relation["shape"]
    flags = np.array([abs(relation_value(relation["function"], float(v))) > EPS for v in x])
    head = {"RELATION": relation["function"].name, "NOEUD": node, "CMP": component}
    rows = [dict(head, **row) for row in phases(instants, x, flags)]
    return Table(columns=list(COLUMNS), types=dict(COLUMNS), rows=rows,
                 title="POST_DYNA_MODA_T")
