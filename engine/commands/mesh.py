"""Mesh family: LIRE_MAILLAGE (read a mesh file), DEFI_GROUP (edit its groups) and
CREA_MAILLAGE (a new mesh from another: point cells on nodes).

Besides the two commands, the module offers the name resolution other families need
(``cells_of``, ``nodes_of``): names → indices with a did-you-mean hint and the keyword
path in the error.
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ressort.base.concepts import Mesh
from ressort.base.diagnostics import DeckError, SourceText
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import as_names, unique_in_order
from ressort.formats.ideas import native_text, read_universal
from ressort.formats.mail import CELL_SHAPES, parse_mesh, read_mesh
from ressort.formats.text import read_source, suggest

_CELL_DIMENSION = {"POI": 0, "SEG": 1, "TRI": 2, "QUA": 2, "TET": 3, "PEN": 3, "HEX": 3,
                   "PYR": 3}


def cell_dimension(cell_type: str) -> int:
    """Topological dimension of a cell type (POI1 → 0, SEG2 → 1, QUAD4 → 2, HEXA8 → 3)."""
    return _CELL_DIMENSION[cell_type[:3]]


def _unknown(ctx: RunContext, what: str, name: str, candidates: Iterable[str], path: str,
             code: str):
    ctx.error(code, f"{what} '{name}' does not exist in the mesh", hint=suggest(name, candidates),
              path=path)


def _group_members(table: Mapping[str, list[int]], name: str, kind: str, ctx: RunContext,
                   path: str) -> list[int]:
    """The members of group ``name`` of ``table`` (a ``kind`` group), or E-MESH-UNKNOWN-GROUP.

    Every DEFI_GROUP keyword that names existing groups goes through here, so an unknown
    group always gives the same message and hint, whichever keyword named it.
    """
    if name not in table:
        _unknown(ctx, f"{kind} group", name, table, path, "E-MESH-UNKNOWN-GROUP")
    return table[name]


def _entities_of(ctx: RunContext, path: str, kind: str, code: str, names: Any, groups: Any,
                 table: Mapping[str, list[int]], index_of: Callable[[str], int],
                 known: Sequence[str]) -> list[int]:
    """Members of ``groups``, then the entities listed in ``names``, in order, once.

    One body for cells and nodes (``kind``), so that the two resolve names in the same
    order and report an unknown one the same way; ``code`` is the diagnostic of an
    unknown entity name, ``index_of`` the mesh's name → index lookup (KeyError if unknown).
    """
    found: list[int] = []
    for name in as_names(groups):
        found.extend(_group_members(table, name, kind, ctx, path))
    for name in as_names(names):
        try:
            found.append(index_of(name))
        except KeyError:
            _unknown(ctx, kind, name, known, path, code)
    return unique_in_order(found)


def cells_of(mesh: Mesh, ctx: RunContext, path: str, *, cells: Any = None,
             groups: Any = None, groups_table: Mapping[str, list[int]] | None = None) -> list[int]:
    """Cell indices named by MAILLE (``cells``) and/or GROUP_MA (``groups``), in order, once."""
    table = mesh.groups_ma if groups_table is None else groups_table
    return _entities_of(ctx, path, "cell", "E-MESH-UNKNOWN-CELL", cells, groups, table,
                        mesh.cell_index, mesh.cell_names)


def nodes_of(mesh: Mesh, ctx: RunContext, path: str, *, nodes: Any = None,
             groups: Any = None, groups_table: Mapping[str, list[int]] | None = None) -> list[int]:
    """Node indices named by NOEUD (``nodes``) and/or GROUP_NO (``groups``), in order, once."""
    table = mesh.groups_no if groups_table is None else groups_table
    return _entities_of(ctx, path, "node", "E-MESH-UNKNOWN-NODE", nodes, groups, table,
                        mesh.node_index, mesh.node_names)


def nodes_of_cells(mesh: Mesh, cells: Iterable[int], criterion: str = "TOUS") -> list[int]:
    """Nodes of ``cells`` in increasing index order; ``criterion`` is CRIT_NOEUD.

    TOUS: every node; SOMMET: corner nodes; MILIEU: edge mid-nodes; CENTRE: face and
    volume centre nodes (the node order within each cell type gives which is which).
    """
    chosen: set[int] = set()
    for cell in cells:
        connectivity = mesh.cell_nodes[cell]
        shape = CELL_SHAPES[mesh.cell_types[cell]]
        if criterion == "SOMMET":
            part = connectivity[:shape.vertices]
        elif criterion == "MILIEU":
            part = connectivity[shape.vertices:shape.vertices + shape.edge_midpoints]
        elif criterion == "CENTRE":
            part = connectivity[shape.vertices + shape.edge_midpoints:]
        else:
            part = connectivity
        chosen.update(part)
    return sorted(chosen)


# ============================================================================ LIRE_MAILLAGE


@implements("LIRE_MAILLAGE")
def lire_maillage(args: dict[str, Any], ctx: RunContext) -> Mesh:
    """Read the mesh attached to logical unit UNITE (native format, or MED)."""
    if args.get("FORMAT", "ASTER") == "MED":
        return _read_med(args, ctx)
    unit = int(args.get("UNITE", 20))
    path = ctx.unit_path(unit, "mesh file")
    if args.get("FORMAT") == "IDEAS":
        mesh, warnings = read_ideas(path, ctx)
    else:
        mesh, warnings = _read_native(path, ctx)
    for warning in warnings:
        where = f"{warning.span}: " if warning.span else ""
        ctx.warn(warning.code, where + warning.message, hint=warning.hint)
    ctx.info(f"mesh {path.name}: {len(mesh.node_names)} nodes, {len(mesh.cell_names)} cells, "
             f"{len(mesh.groups_no)} node groups, {len(mesh.groups_ma)} cell groups")
    return mesh


def _read_native(path: Path, ctx: RunContext) -> tuple[Mesh, list]:
    """The mesh in ``path`` and the reader's warnings; its text joins ``ctx.sources``.
    ``ctx.mesh_cache`` (shared by the check and the run of one deck) keeps each file
    read: the run gets a copy of what the check read, unless the file changed in between."""
    cache, sources = ctx.mesh_cache, ctx.sources
    key = _file_key(path)
    if key is not None and key in cache:
        mesh, warnings, read_sources = cache[key]
        sources.update(read_sources)
        return copy.deepcopy(mesh), list(warnings)
    warnings: list = []
    read_sources: dict = {}
    try:
        mesh = read_mesh(path, warnings=warnings, sources=read_sources)
    except DeckError as error:
        called = f"read by LIRE_MAILLAGE at {ctx.current_span}" if ctx.current_span else ""
        raise DeckError([dataclasses.replace(d, notes=(*d.notes, called)) if called else d
                         for d in error.diagnostics]) from None
    finally:
        sources.update(read_sources)
    if key is not None:
        cache[key] = (copy.deepcopy(mesh), list(warnings), read_sources)
    return mesh, warnings


def read_ideas(path: Path, ctx: RunContext) -> tuple[Mesh, list]:
    """An I-DEAS universal file read as PRE_IDEAS converts it (the same datasets, names
    and orders: ``ressort.formats.ideas``), without writing the native file: the 2018
    LIRE_MAILLAGE(FORMAT='IDEAS') is that conversion followed by the native reading."""
    source = read_source(path, "E-MESH-IO", "I-DEAS universal file")
    ctx.sources[source.path] = source
    universal = read_universal(source)
    warnings: list = list(universal.warnings)
    native = SourceText(f"{source.path} (as a native mesh)", native_text(universal))
    return parse_mesh(native, warnings=warnings), warnings


def _file_key(path: Path) -> tuple | None:
    """What tells that a file is still the one read: its path, inode, size and time."""
    try:
        status = path.stat()
    except OSError:
        return None
    return (str(path.resolve()), status.st_ino, status.st_size, status.st_mtime_ns)


def _read_med(args: dict[str, Any], ctx: RunContext) -> Mesh:
    from ressort.formats.med_read import MedReadError, read_med_mesh  # MED decks only

    path = ctx.unit_path(int(args.get("UNITE", 20)), "mesh file")
    try:
        mesh = read_med_mesh(path, args.get("NOM_MED"))
    except MedReadError as problem:
        ctx.error("E-MED-READ", str(problem), path="LIRE_MAILLAGE / UNITE",
                  hint="give a MED mesh file (written by Salome, medcoupling or the "
                       "reference code); NOM_MED chooses among several meshes")
    ctx.info(f"MED mesh {path.name}: {len(mesh.node_names)} nodes, {len(mesh.cell_names)} "
             f"cells, {len(mesh.groups_no)} node groups, {len(mesh.groups_ma)} cell groups")
    return mesh


# ============================================================================ DEFI_GROUP

_UNSUPPORTED_MA = ("OPTION", "NUME_INIT", "NUME_FIN", "POSITION")
_UNSUPPORTED_NO = ("OPTION", "POSITION")


@implements("DEFI_GROUP")
def defi_group(args: dict[str, Any], ctx: RunContext) -> Mesh:
    """Create and destroy groups of a mesh; the mesh itself is returned, updated (reuse).

    Destructions run first, then CREA_GROUP_MA, then CREA_GROUP_NO, each occurrence in
    deck order, so an occurrence can use groups made by the previous ones. The mesh is
    changed only once every occurrence has succeeded.
    """
    mesh = args.get("MAILLAGE")
    if not isinstance(mesh, Mesh):
        ctx.error("E-NOT-SUPPORTED", "DEFI_GROUP: only MAILLAGE= (a mesh) is supported",
                  path="DEFI_GROUP / GRILLE" if "GRILLE" in args else "DEFI_GROUP")
    groups_ma = dict(mesh.groups_ma)
    groups_no = dict(mesh.groups_no)
    for factor, table in (("DETR_GROUP_MA", groups_ma), ("DETR_GROUP_NO", groups_no)):
        for occurrence, keywords in enumerate(args.get(factor) or [], 1):
            _destroy(keywords, table, ctx, f"DEFI_GROUP / {factor}[{occurrence}] / NOM")
    for occurrence, keywords in enumerate(args.get("CREA_GROUP_MA") or [], 1):
        _create_cell_group(mesh, keywords, groups_ma, ctx,
                           f"DEFI_GROUP / CREA_GROUP_MA[{occurrence}]")
    for occurrence, keywords in enumerate(args.get("CREA_GROUP_NO") or [], 1):
        _create_node_groups(mesh, keywords, groups_ma, groups_no, ctx,
                            f"DEFI_GROUP / CREA_GROUP_NO[{occurrence}]")
    mesh.groups_ma = groups_ma
    mesh.groups_no = groups_no
    return mesh


def _destroy(keywords: Mapping[str, Any], table: dict[str, list[int]], ctx: RunContext,
             path: str) -> None:
    for name in as_names(keywords.get("NOM")):
        if table.pop(name, None) is None:
            ctx.warn("W-MESH-NO-SUCH-GROUP", f"group '{name}' does not exist; nothing destroyed",
                     hint=suggest(name, table), path=path)


def _check_supported(keywords: Mapping[str, Any], unsupported: Sequence[str], ctx: RunContext,
                     path: str) -> None:
    for keyword in unsupported:
        if keywords.get(keyword) is not None:
            ctx.error("E-NOT-SUPPORTED", f"{keyword} is not supported yet",
                      hint="build the group with TOUT, MAILLE/NOEUD, GROUP_MA/GROUP_NO, "
                           "UNION, INTERSEC or DIFFE", path=f"{path} / {keyword}")


def _add_group(table: dict[str, list[int]], name: str, members: list[int], ctx: RunContext,
               path: str, kind: str) -> None:
    if name in table:
        ctx.error("E-MESH-GROUP-EXISTS", f"{kind} group '{name}' already exists",
                  hint=f"destroy it first (DETR_GROUP_{'MA' if kind == 'cell' else 'NO'}"
                       f"=_F(NOM='{name}')) or choose another name", path=f"{path} / NOM")
    if not members:
        ctx.warn("W-MESH-EMPTY-GROUP", f"{kind} group '{name}' would be empty; not created",
                 path=path)
        return
    table[name] = members


def _set_operation(keywords: Mapping[str, Any], table: Mapping[str, list[int]], ctx: RunContext,
                   path: str, kind: str) -> list[int] | None:
    """UNION / INTERSEC / DIFFE of existing groups (order of the first group kept)."""
    for operation in ("UNION", "INTERSEC", "DIFFE"):
        names = as_names(keywords.get(operation))
        if not names:
            continue
        members = [_group_members(table, name, kind, ctx, f"{path} / {operation}")
                   for name in names]
        if operation == "UNION":
            return unique_in_order(i for group in members for i in group)
        rest = [set(group) for group in members[1:]]
        if operation == "INTERSEC":
            return [i for i in unique_in_order(members[0]) if all(i in other for other in rest)]
        excluded = set().union(*rest)
        return [i for i in unique_in_order(members[0]) if i not in excluded]
    return None


def _create_cell_group(mesh: Mesh, keywords: Mapping[str, Any], groups_ma: dict[str, list[int]],
                       ctx: RunContext, path: str) -> None:
    _check_supported(keywords, _UNSUPPORTED_MA, ctx, path)
    name = keywords.get("NOM")
    if not name:
        ctx.error("E-CATALOG-MISSING", "NOM is required", path=f"{path} / NOM")
    if keywords.get("TOUT") == "OUI":
        cells = list(range(len(mesh.cell_names)))
    elif keywords.get("MAILLE") is not None:
        cells = cells_of(mesh, ctx, f"{path} / MAILLE", cells=keywords["MAILLE"])
    elif keywords.get("GROUP_MA") is not None:
        cells = cells_of(mesh, ctx, f"{path} / GROUP_MA", groups=keywords["GROUP_MA"],
                         groups_table=groups_ma)
    else:
        cells = _set_operation(keywords, groups_ma, ctx, path, "cell")
        if cells is None:
            ctx.error("E-CATALOG-RULE", "one of TOUT, MAILLE, GROUP_MA, UNION, INTERSEC, DIFFE "
                      "is required", path=path)
    dimension = keywords.get("TYPE_MAILLE", "TOUT")
    if dimension and dimension != "TOUT":
        wanted = int(dimension[0])
        cells = [c for c in cells if cell_dimension(mesh.cell_types[c]) == wanted]
    _add_group(groups_ma, name, cells, ctx, path, "cell")


def _create_node_groups(mesh: Mesh, keywords: Mapping[str, Any], groups_ma: dict[str, list[int]],
                        groups_no: dict[str, list[int]], ctx: RunContext, path: str) -> None:
    _check_supported(keywords, _UNSUPPORTED_NO, ctx, path)
    criterion = keywords.get("CRIT_NOEUD", "TOUS") or "TOUS"
    names = as_names(keywords.get("NOM"))
    if keywords.get("TOUT_GROUP_MA") == "OUI" or (keywords.get("GROUP_MA") is not None
                                                  and not names):
        # one node group per cell group, under the cell group's name
        cell_groups = (list(groups_ma) if keywords.get("TOUT_GROUP_MA") == "OUI"
                       else as_names(keywords["GROUP_MA"]))
        for group in cell_groups:
            _group_members(groups_ma, group, "cell", ctx, f"{path} / GROUP_MA")
            if group in groups_no:
                ctx.warn("W-MESH-GROUP-EXISTS", f"node group '{group}' already exists; kept "
                         "as it is", path=path)
                continue
            _add_group(groups_no, group, nodes_of_cells(mesh, groups_ma[group], criterion), ctx,
                       path, "node")
        return
    if not names:
        ctx.error("E-CATALOG-MISSING", "NOM is required", path=f"{path} / NOM")
    if keywords.get("GROUP_MA") is not None:
        cell_groups = as_names(keywords["GROUP_MA"])
        for group in cell_groups:
            _group_members(groups_ma, group, "cell", ctx, f"{path} / GROUP_MA")
        if len(names) == len(cell_groups):
            pairs = [(name, [group]) for name, group in zip(names, cell_groups, strict=True)]
        elif len(names) == 1:
            pairs = [(names[0], list(cell_groups))]
        else:
            ctx.error("E-MESH-NOM-COUNT", f"NOM gives {len(names)} names for "
                      f"{len(cell_groups)} cell groups", path=f"{path} / NOM",
                      hint="give one name per GROUP_MA, or a single name for their union")
        for name, groups in pairs:
            cells = unique_in_order(c for group in groups for c in groups_ma[group])
            _add_group(groups_no, name, nodes_of_cells(mesh, cells, criterion), ctx, path,
                       "node")
        return
    if len(names) != 1:
        ctx.error("E-MESH-NOM-COUNT", "NOM must be a single name here", path=f"{path} / NOM")
    name = names[0]
    if keywords.get("TOUT") == "OUI":
        nodes = list(range(len(mesh.node_names)))
    elif keywords.get("NOEUD") is not None:
        nodes = nodes_of(mesh, ctx, f"{path} / NOEUD", nodes=keywords["NOEUD"])
    elif keywords.get("GROUP_NO") is not None:
        nodes = nodes_of(mesh, ctx, f"{path} / GROUP_NO", groups=keywords["GROUP_NO"],
                         groups_table=groups_no)
        nodes = _slice(nodes, keywords, ctx, path)
    else:
        nodes = _set_operation(keywords, groups_no, ctx, path, "node")
        if nodes is None:
            ctx.error("E-CATALOG-RULE", "one of TOUT, TOUT_GROUP_MA, GROUP_MA, GROUP_NO, NOEUD, "
                      "UNION, INTERSEC, DIFFE is required", path=path)
    _add_group(groups_no, name, nodes, ctx, path, "node")


def _slice(nodes: list[int], keywords: Mapping[str, Any], ctx: RunContext,
           path: str) -> list[int]:
    """NUME_INIT / NUME_FIN: keep the nodes of positions first..last (1-based) of the group."""
    first = keywords.get("NUME_INIT")
    if first is None:
        return nodes
    last = keywords.get("NUME_FIN")
    last = len(nodes) if last is None else int(last)
    if not 1 <= int(first) <= last <= len(nodes):
        ctx.error("E-MESH-BAD-RANGE", f"NUME_INIT={first}, NUME_FIN={last}: the group has "
                  f"{len(nodes)} nodes", path=f"{path} / NUME_INIT",
                  hint="need 1 <= NUME_INIT <= NUME_FIN <= number of nodes")
    return nodes[int(first) - 1:last]


# ============================================================================ CREA_MAILLAGE


@implements("CREA_MAILLAGE")
def crea_maillage(args: dict[str, Any], ctx: RunContext) -> Mesh:
    """A new mesh: MAILLAGE's nodes, cells and groups, plus (CREA_POI1) one POI1 cell per
    selected node, named like the node, in increasing node number after the existing
    cells (none where a cell of that name exists: a warning), and for each occurrence
    with NOM_GROUP_MA a cell group of its nodes' cells. MAILLAGE is left unchanged."""
    source = args.get("MAILLAGE")
    if not isinstance(source, Mesh):
        ctx.error("E-CATALOG-MISSING", "CREA_MAILLAGE needs MAILLAGE=, the mesh to start from",
                  path="CREA_MAILLAGE / MAILLAGE")
    occurrences = list(args.get("CREA_POI1") or [])
    chosen: list[list[int]] = []
    for number, keywords in enumerate(occurrences, 1):
        path = f"CREA_MAILLAGE / CREA_POI1[{number}]"
        chosen.append(_poi1_nodes(source, keywords, ctx, path))
    cell_names, cell_types = list(source.cell_names), list(source.cell_types)
    cell_nodes = list(source.cell_nodes)
    groups_ma = {name: list(members) for name, members in source.groups_ma.items()}
    existing = {name: index for index, name in enumerate(cell_names)}
    skipped: list[str] = []
    for node in sorted({n for nodes in chosen for n in nodes}):
        name = source.node_names[node]
        if name in existing:
            skipped.append(name)
            continue
        existing[name] = len(cell_names)
        cell_names.append(name)
        cell_types.append("POI1")
        cell_nodes.append((node,))
    if skipped:
        ctx.warn("W-MESH-CELL-EXISTS", f"CREA_POI1: a cell is already named like node(s) "
                 f"{', '.join(skipped[:5])}{'...' if len(skipped) > 5 else ''}: no new "
                 "cell for them", path="CREA_MAILLAGE / CREA_POI1")
    for number, (keywords, nodes) in enumerate(zip(occurrences, chosen, strict=True), 1):
        group = keywords.get("NOM_GROUP_MA")
        if group is None:
            continue
        if group in groups_ma:
            ctx.error("E-MESH-GROUP-EXISTS", f"cell group '{group}' already exists in the mesh",
                      hint="choose another NOM_GROUP_MA",
                      path=f"CREA_MAILLAGE / CREA_POI1[{number}] / NOM_GROUP_MA")
        groups_ma[group] = [existing[source.node_names[n]] for n in sorted(nodes)]
    ctx.info(f"CREA_MAILLAGE: {len(cell_names) - len(source.cell_names)} POI1 cell(s) added "
             f"({len(cell_names)} cells)", code="I-INFO")
    return Mesh(node_names=list(source.node_names), coords=source.coords.copy(),
                cell_names=cell_names, cell_types=cell_types, cell_nodes=cell_nodes,
                groups_no={name: list(m) for name, m in source.groups_no.items()},
                groups_ma=groups_ma, title=source.title)


def _poi1_nodes(mesh: Mesh, keywords: Mapping[str, Any], ctx: RunContext,
                path: str) -> list[int]:
    """The nodes one CREA_POI1 occurrence selects: everything, the nodes of its cells,
    its nodes and node groups (each once)."""
    if keywords.get("TOUT") == "OUI":
        return list(range(len(mesh.node_names)))
    nodes: list[int] = []
    if keywords.get("GROUP_MA") is not None or keywords.get("MAILLE") is not None:
        cells = cells_of(mesh, ctx, path, cells=keywords.get("MAILLE"),
                         groups=keywords.get("GROUP_MA"))
        nodes += nodes_of_cells(mesh, cells)
    nodes += nodes_of(mesh, ctx, path, nodes=keywords.get("NOEUD"),
                      groups=keywords.get("GROUP_NO"))
    return unique_in_order(nodes)
