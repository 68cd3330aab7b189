"""Shared helpers of the structural commands: which nodes and cells an occurrence names.

Deck keywords name mesh entities in five ways (``TOUT='OUI'``, ``NOEUD``, ``GROUP_NO``,
``MAILLE``, ``GROUP_MA``), optionally minus ``SANS_NOEUD`` / ``SANS_GROUP_NO`` /
``SANS_MAILLE`` / ``SANS_GROUP_MA``. Every command resolves them the same way here, so an
unknown name always gives the same diagnostic with a did-you-mean hint.

Keyword paths in diagnostics read ``COMMAND / FACTOR[i] / KEYWORD`` with ``i`` counted
from 1, as a user counts the occurrences in the deck.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from typing import Any, NoReturn

from ressort.base.concepts import Mesh
from ressort.base.records import record
from ressort.commands.context import RunContext

NODE_KEYWORDS = ("TOUT", "NOEUD", "GROUP_NO", "MAILLE", "GROUP_MA")
CELL_KEYWORDS = ("TOUT", "MAILLE", "GROUP_MA")


def as_names(value: Any) -> tuple[str, ...]:
    """A keyword value as a tuple of texts (the binder gives a str when ``max == 1``)."""
    if value is None:
        return ()
    if isinstance(value, str):
        return (value,)
    return tuple(value)


def as_tuple(value: Any) -> tuple:
    """A keyword that may hold one value or several, as a tuple (absent: empty)."""
    if value is None:
        return ()
    if isinstance(value, (tuple, list)):
        return tuple(value)
    return (value,)


def as_list(value: Any) -> list[Any]:
    """A concept keyword that may hold one concept or several, as a list."""
    if value is None:
        return []
    if isinstance(value, (list, tuple)):
        return list(value)
    return [value]


def as_floats(value: Any) -> tuple[float, ...]:
    if value is None:
        return ()
    if isinstance(value, (int, float)):
        return (float(value),)
    return tuple(float(v) for v in value)


def keyword_path(command: str, factor: str | None = None, index: int | None = None,
                 keyword: str | None = None) -> str:
    """``CMD / FACTOR[i] / KEYWORD`` (``index`` is 0-based here, shown 1-based)."""
    parts = [command]
    if factor is not None:
        parts.append(factor if index is None else f"{factor}[{index + 1}]")
    if keyword is not None:
        parts.append(keyword)
    return " / ".join(parts)


def suggestion(name: str, candidates: Iterable[str]) -> str | None:
    """The closest known name, for a "did you mean" hint (None if nothing is close)."""
    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return close[0] if close else None


def unknown_name(ctx: RunContext, what: str, name: str, candidates: Sequence[str],
                 path: str, code: str = "E-UNKNOWN-NAME") -> NoReturn:
    """Stop on a name the mesh (or a list of allowed values) does not know."""
    close = suggestion(name, candidates)
    if close is not None:
        hint = f"did you mean '{close}'?"
    elif candidates and len(candidates) <= 12:
        hint = "known: " + ", ".join(candidates)
    else:
        hint = None
    ctx.error(code, f"{what} '{name}' does not exist", hint=hint, path=path)


def require_choice(ctx: RunContext, value: str, allowed: Sequence[str], path: str,
                   what: str = "value") -> str:
    """Check a text against the values this engine implements (E-NOT-SUPPORTED otherwise)."""
    if value not in allowed:
        close = suggestion(value, allowed)
        hint = f"did you mean '{close}'?" if close else "supported: " + ", ".join(allowed)
        ctx.error("E-NOT-SUPPORTED", f"{what} '{value}' is not supported", hint=hint, path=path)
    return value


def reject_unsupported_factors(args: dict[str, Any], supported: Iterable[str],
                               ctx: RunContext, command: str) -> None:
    """Stop on a factor keyword (a non-empty list of occurrences) this engine does not do.

    Simple keywords are left alone: the binder adds their defaults and they do not change
    what the supported part computes.
    """
    allowed = set(supported)
    for key, value in args.items():
        if key in allowed or not isinstance(value, list) or not value:
            continue
        if all(isinstance(item, dict) for item in value):
            ctx.error("E-NOT-SUPPORTED", f"{command}: factor keyword {key} is not supported",
                      hint="supported here: " + ", ".join(sorted(allowed)),
                      path=keyword_path(command, key))


def output_name(value: Any, ctx: RunContext, path: str) -> str:
    """The name of a macro output ``CO('NAME')`` (an ``ressort.catalog.Output``)."""
    name = getattr(value, "name", None)
    if not isinstance(name, str) or not name:
        ctx.error("E-MACRO-OUTPUT", "an output of the macro has no name", path=path,
                  hint="write CO('NAME')")
    return name


def store_output(produced: dict[str, Any], name: str, concept: Any, ctx: RunContext,
                 path: str) -> None:
    """Add one macro output, refusing a name produced twice by the same call."""
    if name in produced:
        ctx.error("E-MACRO-OUTPUT", f"CO('{name}') is produced twice", path=path)
    produced[name] = concept


# ----------------------------------------------------------------------------- names → indices


def unique_in_order(indices: Iterable[int]) -> list[int]:
    """Each index once, where it first appears: the order a deck lists entities in is kept
    (it is the order of a group's members and of the dofs they give)."""
    return list(dict.fromkeys(indices))


def _indices_named(names: Sequence[str], known: Sequence[str], what: str, code: str,
                   ctx: RunContext, path: str) -> list[int]:
    """Positions in ``known`` of ``names``, in the order given; an unknown one stops with ``code``.

    One body for node and cell names, so both give the same message and hint.
    """
    lookup = {n: i for i, n in enumerate(known)}
    out = []
    for name in names:
        if name not in lookup:
            unknown_name(ctx, what, name, known, path, code)
        out.append(lookup[name])
    return out


def _group_members(names: Sequence[str], groups: dict[str, list[int]], what: str,
                   ctx: RunContext, path: str) -> list[int]:
    """Members of the groups ``names`` one after the other (repeats kept: callers dedupe)."""
    out: list[int] = []
    for name in names:
        if name not in groups:
            unknown_name(ctx, what, name, sorted(groups), path, "E-UNKNOWN-GROUP")
        out.extend(groups[name])
    return out


def nodes_named(mesh: Mesh, names: Sequence[str], ctx: RunContext, path: str) -> list[int]:
    return _indices_named(names, mesh.node_names, "node", "E-UNKNOWN-NODE", ctx, path)


def cells_named(mesh: Mesh, names: Sequence[str], ctx: RunContext, path: str) -> list[int]:
    return _indices_named(names, mesh.cell_names, "cell", "E-UNKNOWN-CELL", ctx, path)


def node_groups(mesh: Mesh, names: Sequence[str], ctx: RunContext, path: str) -> list[int]:
    return _group_members(names, mesh.groups_no, "node group", ctx, path)


def cell_groups(mesh: Mesh, names: Sequence[str], ctx: RunContext, path: str) -> list[int]:
    return _group_members(names, mesh.groups_ma, "cell group", ctx, path)


# ----------------------------------------------------------------------------- occurrences


@record(frozen=True)
class NodeSelection:
    """Nodes an occurrence designates, in node order; ``named`` were listed by NOEUD."""

    nodes: tuple[int, ...]
    named: frozenset[int]
    everything: bool  # TOUT='OUI'


def _listed_cells(mesh: Mesh, occurrence: dict[str, Any], ctx: RunContext, path: str,
                  prefix: str = "") -> list[int]:
    """Cells of MAILLE then GROUP_MA (with ``prefix='SANS_'``: of SANS_MAILLE then
    SANS_GROUP_MA), as listed, repeats kept.

    Both selections, and the cells they add or remove, read the two keywords in this
    one order, so the first unknown name reported is the same everywhere.
    """
    cells = cells_named(mesh, as_names(occurrence.get(prefix + "MAILLE")), ctx,
                        f"{path} / {prefix}MAILLE")
    return cells + cell_groups(mesh, as_names(occurrence.get(prefix + "GROUP_MA")), ctx,
                               f"{path} / {prefix}GROUP_MA")


def select_cells(mesh: Mesh, occurrence: dict[str, Any], ctx: RunContext,
                 path: str) -> list[int]:
    """Cells of TOUT / MAILLE / GROUP_MA minus SANS_MAILLE / SANS_GROUP_MA, first-seen order."""
    if occurrence.get("TOUT") == "OUI":
        chosen = list(range(len(mesh.cell_names)))
    else:
        chosen = _listed_cells(mesh, occurrence, ctx, path)
    removed = set(_listed_cells(mesh, occurrence, ctx, path, prefix="SANS_"))
    return [c for c in unique_in_order(chosen) if c not in removed]


def select_nodes(mesh: Mesh, occurrence: dict[str, Any], ctx: RunContext,
                 path: str) -> NodeSelection:
    """Nodes of TOUT / NOEUD / GROUP_NO / MAILLE / GROUP_MA (cells give their nodes)."""
    everything = occurrence.get("TOUT") == "OUI"
    named = nodes_named(mesh, as_names(occurrence.get("NOEUD")), ctx, f"{path} / NOEUD")
    if everything:
        chosen = list(range(len(mesh.node_names)))
    else:
        chosen = list(named)
        chosen += node_groups(mesh, as_names(occurrence.get("GROUP_NO")), ctx,
                              f"{path} / GROUP_NO")
        for cell in _listed_cells(mesh, occurrence, ctx, path):
            chosen.extend(mesh.cell_nodes[cell])
    removed = set(nodes_named(mesh, as_names(occurrence.get("SANS_NOEUD")), ctx,
                              f"{path} / SANS_NOEUD"))
    removed |= set(node_groups(mesh, as_names(occurrence.get("SANS_GROUP_NO")), ctx,
                               f"{path} / SANS_GROUP_NO"))
    for cell in _listed_cells(mesh, occurrence, ctx, path, prefix="SANS_"):
        removed.update(mesh.cell_nodes[cell])
    nodes = tuple(sorted(n for n in set(chosen) if n not in removed))
    return NodeSelection(nodes, frozenset(n for n in named if n not in removed), everything)


def has_any(occurrence: dict[str, Any], keywords: Iterable[str]) -> bool:
    return any(occurrence.get(k) not in (None, (), [], "") for k in keywords)


def stored_fields(concept: Any, occurrence: dict[str, Any], ctx: Any, path: str,
                  code: str) -> tuple[tuple[str, ...], Any, Any, dict[str, Any]]:
    """What IMPR_RESU prints of a mode basis or a physical result: the fields asked
    (NOM_CHAM, else all it holds; one it does not hold is ``code``), with the result's
    instants (frequencies), order numbers and arrays per field."""
    import numpy as np

    from ressort.base.concepts import ModalBasis, PhysicalHarmonic

    if isinstance(concept, ModalBasis):
        times, available = concept.frequencies, {"DEPL": concept.shapes.T}
        orders = np.arange(1, concept.n_modes + 1)
    elif isinstance(concept, PhysicalHarmonic):
        times, available, orders = concept.frequencies, concept.fields, concept.order_numbers
    else:
        times, available, orders = concept.instants, concept.fields, concept.order_numbers
    names = as_names(occurrence.get("NOM_CHAM")) or tuple(available)
    for name in names:
        if name not in available:
            ctx.error(code, f"{concept.name} holds no field {name}",
                      hint=f"fields: {', '.join(available)}", path=f"{path} / NOM_CHAM")
    return names, times, orders, available
