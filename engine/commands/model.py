"""AFFE_MODELE, AFFE_CARA_ELEM (DISCRET), AFFE_CHAR_MECA (DDL_IMPO, FORCE_NODALE).

Reference semantics kept here (facts of the v10–11 catalogs and of how the reference
code fills its maps):

- AFFE_MODELE: a later occurrence re-assigns a cell (or a node) an earlier one gave.
  DIS_T / DIS_TR exist on POI1 and SEG2 cells; other cell types of a selection get no
  element (warning). GROUP_NO / NOEUD create a point element on each node (Model
  convention: cell index ``-(node + 1)``).
- AFFE_CARA_ELEM keeps **one map per family** (stiffness K, mass M, damping A): on one
  element, a later DISCRET occurrence of the same family replaces the earlier one
  entirely, whatever its CARA (K_T_D_N then K_T_N: only K_T_N remains); the families are
  independent (a K and an M on the same element both hold). Node keywords reach the point
  elements created on those nodes. An occurrence without REPERE takes the REPERE of the
  previous occurrence (GLOBAL for the first): the reference reads REPERE only when given.
- REPERE='LOCAL' on a 2-node element is the element's axis frame (discrete.py); on a point
  element it is the global frame (ORIENTATION, which would turn it, is not supported).
  AMOR_HYST (η) is kept only by an occurrence's stiffness kinds (K_*): given with M_* or A_*
  it has no effect, and a later K_* occurrence without it sets η = 0 (RIGI_MECA_HYST).
- AFFE_CHAR_MECA: a later occurrence overrides an earlier one on the same dof. A
  component the model lacks on a node is an error when the node was named by NOEUD,
  and is skipped when the node came from TOUT / GROUP_NO / GROUP_MA / MAILLE (a
  warning if no node of the occurrence has it at all). ``LIAISON='ENCASTRE'`` blocks
  every dof of the node.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import (
    COMPONENTS,
    CaraElem,
    CharMeca,
    DiscreteCharacteristic,
    Mesh,
    Model,
)
from ressort.commands import discrete as dis
from ressort.commands import implements, structure
from ressort.commands.context import RunContext
from ressort.commands.selection import (
    NODE_KEYWORDS,
    as_floats,
    as_names,
    has_any,
    keyword_path,
    reject_unsupported_factors,
    require_choice,
    select_cells,
    select_nodes,
)
from ressort.elements import frames

MODELISATIONS = {"DIS_T": COMPONENTS[:3], "DIS_TR": COMPONENTS, "POU_D_E": COMPONENTS,
                 "POU_D_T": COMPONENTS, "BARRE": COMPONENTS[:3], "2D_BARRE": COMPONENTS[:2]}
DISCRETE_CELLS = {"POI1": 1, "SEG2": 2}
DISCRETES, BEAMS, BARS = structure.DISCRETES, structure.BEAMS, structure.BARS
element_nodes = structure.element_nodes


def cell_types_of(modelisation: str) -> tuple[str, ...]:
    """Cell types a modelisation attaches to (others of a selection get no element)."""
    return tuple(DISCRETE_CELLS) if modelisation in DISCRETES else ("SEG2",)
FORCE_COMPONENTS = {"FX": "DX", "FY": "DY", "FZ": "DZ", "MX": "DRX", "MY": "DRY", "MZ": "DRZ"}


# ----------------------------------------------------------------------------- AFFE_MODELE


@implements("AFFE_MODELE")
def affe_modele(args: dict[str, Any], ctx: RunContext) -> Model:
    mesh: Mesh = args["MAILLAGE"]
    on_cells: dict[int, str] = {}
    on_nodes: dict[int, str] = {}
    for i, occ in enumerate(args.get("AFFE", [])):
        where = keyword_path("AFFE_MODELE", "AFFE", i)
        require_choice(ctx, occ.get("PHENOMENE", "MECANIQUE"), ("MECANIQUE",),
                       f"{where} / PHENOMENE", "phenomenon")
        modelisations = as_names(occ.get("MODELISATION"))
        if len(modelisations) != 1:
            ctx.error("E-NOT-SUPPORTED", "exactly one MODELISATION per occurrence is supported",
                      path=f"{where} / MODELISATION")
        modelisation = require_choice(ctx, modelisations[0], tuple(MODELISATIONS),
                                      f"{where} / MODELISATION", "modelisation")
        assigned = 0
        accepted = cell_types_of(modelisation)
        if has_any(occ, ("TOUT", "MAILLE", "GROUP_MA")):
            cells = select_cells(mesh, occ, ctx, where)
            skipped = [mesh.cell_names[c] for c in cells if mesh.cell_types[c] not in accepted]
            for cell in cells:
                if mesh.cell_types[cell] in accepted:
                    on_cells[cell] = modelisation
                    assigned += 1
            if skipped:
                ctx.warn("W-MODEL-CELL-TYPE", f"{len(skipped)} cell(s) of a type other than "
                         f"{'/'.join(accepted)} get no {modelisation} element (first: "
                         f"{skipped[0]})", path=where)
        if has_any(occ, ("NOEUD", "GROUP_NO")) and modelisation not in DISCRETES:
            ctx.error("E-MODEL-NODES", f"{modelisation} elements lie on SEG2 cells; nodes "
                      "(NOEUD / GROUP_NO) only carry discrete elements", path=where,
                      hint="name the cells with GROUP_MA / MAILLE")
        if has_any(occ, ("NOEUD", "GROUP_NO")):
            selection = select_nodes(mesh, {k: occ.get(k) for k in ("NOEUD", "GROUP_NO")},
                                     ctx, where)
            for node in selection.nodes:
                on_nodes[node] = modelisation
                assigned += 1
        if assigned == 0:
            ctx.error("E-MODEL-EMPTY", "this occurrence assigns no element", path=where,
                      hint="DIS_T / DIS_TR apply to POI1 and SEG2 cells, or to nodes; beams "
                           "and bars to SEG2 cells")
    elements = [(c, m) for c, m in sorted(on_cells.items())]
    elements += [(-(n + 1), m) for n, m in sorted(on_nodes.items())]
    carried: dict[int, set[str]] = {}
    model = Model(mesh=mesh, elements=elements, node_components={})
    for index, (_, modelisation) in enumerate(elements):
        for node in element_nodes(model, index):
            carried.setdefault(node, set()).update(MODELISATIONS[modelisation])
    model.node_components = {n: tuple(c for c in COMPONENTS if c in carried[n])
                             for n in sorted(carried)}
    return model


# ----------------------------------------------------------------------------- AFFE_CARA_ELEM


def _targets(model: Model, occ: dict[str, Any], ctx: RunContext, where: str) -> list[int]:
    """Model elements an occurrence reaches: cells' elements, nodes' point elements."""
    mesh = model.mesh
    by_cell = {cell: i for i, (cell, _) in enumerate(model.elements)}
    found: list[int] = []
    missing: list[str] = []
    if has_any(occ, ("MAILLE", "GROUP_MA")):
        for cell in select_cells(mesh, {k: occ.get(k) for k in ("MAILLE", "GROUP_MA")},
                                 ctx, where):
            if cell in by_cell:
                found.append(by_cell[cell])
            else:
                missing.append(mesh.cell_names[cell])
    if has_any(occ, ("NOEUD", "GROUP_NO")):
        for node in select_nodes(mesh, {k: occ.get(k) for k in ("NOEUD", "GROUP_NO")},
                                 ctx, where).nodes:
            if -(node + 1) in by_cell:
                found.append(by_cell[-(node + 1)])
            else:
                missing.append(f"node {mesh.node_names[node]}")
    if missing:
        ctx.warn("W-CARA-NO-ELEMENT", f"{len(missing)} entity(ies) carry no element of the "
                 f"model and get nothing (first: {missing[0]})", path=where,
                 hint="node keywords reach only the point elements AFFE_MODELE created on "
                      "nodes (GROUP_NO / NOEUD there)")
    if not found:
        ctx.error("E-CARA-NO-ELEMENT", "this occurrence reaches no element of the model",
                  path=where)
    return list(dict.fromkeys(found))


def _cara_kind(name: str, ctx: RunContext, where: str) -> dis.CaraKind:
    cara = dis.kind(name)
    if cara is None:
        require_choice(ctx, name, dis.ALL_CARA, f"{where} / CARA", "CARA")
        ctx.error("E-NOT-SUPPORTED", f"CARA '{name}' is not supported", path=where)
    return cara


def _check_element(model: Model, element: int, cara: dis.CaraKind, repere: str,
                   ctx: RunContext, where: str) -> None:
    modelisation = model.elements[element][1]
    nodes = len(element_nodes(model, element))
    label = _element_label(model, element)
    if modelisation not in DISCRETES:
        ctx.error("E-CARA-ELEMENT", f"DISCRET {cara.name} on the {modelisation} element "
                  f"{label}: DISCRET is for DIS_T / DIS_TR elements", path=f"{where} / CARA",
                  hint="POUTRE gives beam sections, BARRE bar sections")
    if nodes != cara.nodes:
        ctx.error("E-CARA-ELEMENT", f"{cara.name} is for {cara.nodes}-node elements; "
                  f"{label} has {nodes} node(s)", path=f"{where} / CARA",
                  hint="_N kinds go on POI1 cells or nodes, _L kinds on SEG2 cells")
    if cara.rotations != (modelisation == "DIS_TR"):
        ctx.error("E-CARA-ELEMENT", f"{cara.name} does not fit the {modelisation} element "
                  f"{label}", path=f"{where} / CARA",
                  hint="_TR_ kinds need DIS_TR, _T_ kinds need DIS_T")


def _element_label(model: Model, element: int) -> str:
    cell = model.elements[element][0]
    if cell < 0:
        return f"point element on node {model.mesh.node_names[-cell - 1]}"
    return f"cell {model.mesh.cell_names[cell]}"


@implements("AFFE_CARA_ELEM")
def affe_cara_elem(args: dict[str, Any], ctx: RunContext) -> CaraElem:
    model: Model = args["MODELE"]
    reject_unsupported_factors(args, ("DISCRET", "POUTRE", "BARRE", "ORIENTATION"), ctx,
                               "AFFE_CARA_ELEM")
    assigned: dict[tuple[int, str], DiscreteCharacteristic] = {}
    repere = "GLOBAL"
    for i, occ in enumerate(args.get("DISCRET", [])):
        where = keyword_path("AFFE_CARA_ELEM", "DISCRET", i)
        if occ.get("VALE_F") is not None:
            ctx.error("E-NOT-SUPPORTED", "VALE_F (sensitivity parameters) is not supported",
                      path=f"{where} / VALE_F")
        repere = require_choice(ctx, occ.get("REPERE") or repere, ("GLOBAL", "LOCAL"),
                                f"{where} / REPERE", "REPERE")
        symmetric = require_choice(ctx, occ.get("SYME", "OUI"), ("OUI", "NON"),
                                   f"{where} / SYME", "SYME") == "OUI"
        values = as_floats(occ.get("VALE"))
        hysteresis = float(occ.get("AMOR_HYST") or 0.0)  # kept by K_* kinds only (§8.1)
        elements = _targets(model, occ, ctx, where)
        start = 0
        for name in as_names(occ.get("CARA")):
            cara = _cara_kind(name, ctx, where)
            if not symmetric and cara.diagonal:
                ctx.error("E-CARA-SYME", f"{name} is diagonal: SYME='NON' does not apply",
                          path=f"{where} / SYME")
            count = cara.value_count(symmetric)
            own = values[start:start + count]
            if len(own) != count:
                ctx.error("E-CARA-VALUES", f"{name} takes {count} value(s)"
                          f"{'' if symmetric else ' with SYME=NON'}, VALE gives "
                          f"{len(values) - start}", path=f"{where} / VALE",
                          hint=_count_hint(cara, symmetric))
            start += count
            _check_signs(cara, own, symmetric, ctx, f"{where} / VALE")
            if name in dis.IGNORED_BY_REFERENCE:
                ctx.warn("W-CARA-IGNORED", f"{name}: the reference code (v10-11) assigns no "
                         "mass for this kind; the element gets zero mass", path=where,
                         hint="put the mass on the nodes with M_T_D_N / M_TR_D_N")
            for element in elements:
                _check_element(model, element, cara, repere, ctx, where)
                assigned[(element, cara.family)] = DiscreteCharacteristic(
                    element, name, own, repere,
                    hysteresis if cara.family == "K" else 0.0)
        if start != len(values):
            ctx.error("E-CARA-VALUES", f"VALE gives {len(values)} values, CARA uses {start}",
                      path=f"{where} / VALE")
    order = {"K": 0, "M": 1, "A": 2}
    discrets = [assigned[k] for k in sorted(assigned, key=lambda k: (k[0], order[k[1]]))]
    sections = {}
    for family, allowed in (("POUTRE", BEAMS), ("BARRE", BARS)):
        sections.update(structure.sections_of(model, family, allowed, args.get(family, []), ctx))
    angles = structure.orientations(model, args.get("ORIENTATION", []), ctx)
    return CaraElem(model=model, discrets=discrets, sections=sections, angles=angles)


def _check_signs(cara: dis.CaraKind, values: Any, symmetric: bool, ctx: RunContext,
                 path: str) -> None:
    """A negative mass is an error: no mode of such a system means anything and the
    eigensolvers need a positive mass. A negative stiffness is what the reference code
    tolerates (it then prints a negative frequency, FREQ = sign(ω²)·√|ω²|/2π): a warning.
    Checked on the values that must be positive: the mass (first value of M_TR_*), the
    stiffnesses of a diagonal kind, the diagonal terms of a matrix kind."""
    values = np.asarray(values, dtype=np.float64)
    if cara.family == "M" and cara.diagonal:
        checked = values[:1]
    elif cara.diagonal:
        checked = values
    else:
        n = cara.size
        where = [k * (k + 3) // 2 for k in range(n)] if symmetric else \
            [k * n + k for k in range(n)]
        checked = values[where]
    negative = checked[checked < 0]
    if not negative.size:
        return
    if cara.family == "M":
        ctx.error("E-CARA-NEGATIVE-MASS", f"{cara.name}: negative mass {float(negative[0])!r}",
                  hint="masses and diagonal mass terms must be >= 0", path=path)
    if cara.family == "K":
        ctx.warn("W-CARA-NEGATIVE-STIFFNESS", f"{cara.name}: negative stiffness "
                 f"{float(negative[0])!r}; the modes it drives have ω² < 0 (printed as a negative "
                 "frequency, as the reference code does)", path=path)


def _count_hint(cara: dis.CaraKind, symmetric: bool) -> str:
    if cara.diagonal:
        return "diagonal kinds take one value per component (M_T_D_N: the mass)"
    if symmetric:
        return (f"the upper triangle of the {cara.size}x{cara.size} matrix, column by column: "
                "(1,1), (1,2), (2,2), (1,3), ...")
    return f"the whole {cara.size}x{cara.size} matrix, column by column"


def element_matrix(model: Model, item: DiscreteCharacteristic,
                   angles: dict[int, tuple[float, float, float]] | None = None) -> np.ndarray:
    """Global-frame matrix of one characteristic (element dof order).

    REPERE='LOCAL': the element frame of its nautical angles (the axis of a segment, or
    ORIENTATION); with three zero angles (a point element without ORIENTATION) no
    rotation is made, as in the reference.
    """
    cara = dis.kind(item.cara)
    symmetric = len(item.values) == cara.value_count(True)
    matrix = dis.local_matrix(cara, np.asarray(item.values), symmetric)
    if item.repere == "LOCAL":
        element_angles = structure.element_angles(model, item.element, angles or {})
        if any(a != 0.0 for a in element_angles):
            matrix = frames.to_global(matrix, frames.rotation(*element_angles))
    return matrix


# ----------------------------------------------------------------------------- AFFE_CHAR_MECA


def _affect(model: Model, occ: dict[str, Any], components: dict[str, float],
            target: dict[tuple[int, str], float], ctx: RunContext, where: str) -> None:
    """Write ``components`` on the occurrence's nodes, per the rule in the module doc."""
    selection = select_nodes(model.mesh, occ, ctx, where)
    hits = dict.fromkeys(components, 0)
    for node in selection.nodes:
        carried = model.node_components.get(node, ())
        for component, value in components.items():
            if component in carried:
                target[(node, component)] = value
                hits[component] += 1
            elif node in selection.named:
                name = model.mesh.node_names[node]
                have = ", ".join(carried) if carried else "no dof (no element on it)"
                ctx.error("E-DOF-ABSENT", f"node {name} has no component {component} in "
                          "the model", path=where, hint=f"node {name} carries: {have}")
    for component, count in hits.items():
        if count == 0 and selection.nodes:
            ctx.warn("W-DOF-ABSENT", f"no node of this occurrence carries {component}; "
                     "nothing is imposed for it", path=where)


@implements("AFFE_CHAR_MECA")
def affe_char_meca(args: dict[str, Any], ctx: RunContext) -> CharMeca:
    model: Model = args["MODELE"]
    reject_unsupported_factors(args, ("DDL_IMPO", "FORCE_NODALE", "LIAISON_DDL"), ctx,
                               "AFFE_CHAR_MECA")
    load = CharMeca(model=model)
    for i, occ in enumerate(args.get("DDL_IMPO", [])):
        where = keyword_path("AFFE_CHAR_MECA", "DDL_IMPO", i)
        _only_components(occ, COMPONENTS, ctx, where)
        if not has_any(occ, NODE_KEYWORDS):
            ctx.error("E-DDL-NO-TARGET", "DDL_IMPO names no node", path=where)
        values = {c: float(occ[c]) for c in COMPONENTS if occ.get(c) is not None}
        if occ.get("LIAISON") is not None:
            require_choice(ctx, occ["LIAISON"], ("ENCASTRE",), f"{where} / LIAISON", "LIAISON")
            _encastre(model, occ, load.imposed, ctx, where)
        elif not values:
            ctx.error("E-DDL-NO-COMPONENT", "DDL_IMPO imposes no component", path=where)
        _affect(model, occ, values, load.imposed, ctx, where)
    for i, occ in enumerate(args.get("FORCE_NODALE", [])):
        where = keyword_path("AFFE_CHAR_MECA", "FORCE_NODALE", i)
        _only_components(occ, tuple(FORCE_COMPONENTS), ctx, where)
        if occ.get("ANGL_NAUT") is not None:
            ctx.error("E-NOT-SUPPORTED", "ANGL_NAUT (forces in a rotated frame) is not "
                      "supported", path=f"{where} / ANGL_NAUT")
        values = {FORCE_COMPONENTS[k]: float(occ[k]) for k in FORCE_COMPONENTS
                  if occ.get(k) is not None}
        _affect(model, occ, values, load.nodal_forces, ctx, where)
    relations: dict[tuple[tuple[int, str, float], ...], float] = {}
    for i, occ in enumerate(args.get("LIAISON_DDL", [])):
        where = keyword_path("AFFE_CHAR_MECA", "LIAISON_DDL", i)
        terms = _relation(model, occ, ctx, where)
        relations.pop(terms, None)  # an identical relation is kept once: the last one
        relations[terms] = float(occ["COEF_IMPO"])
    load.relations = list(relations.items())
    return load


def _relation(model: Model, occ: dict[str, Any], ctx: RunContext,
              where: str) -> tuple[tuple[int, str, float], ...]:
    mesh = model.mesh
    if occ.get("GROUP_NO") is not None:
        nodes = [n for g in as_names(occ["GROUP_NO"])
                 for n in select_nodes(mesh, {"GROUP_NO": (g,)}, ctx, where).nodes]
    else:
        nodes = [select_nodes(mesh, {"NOEUD": (n,)}, ctx, where).nodes[0]
                 for n in as_names(occ.get("NOEUD"))]
    components, coefs = as_names(occ.get("DDL")), as_floats(occ.get("COEF_MULT"))
    if not len(nodes) == len(components) == len(coefs):
        ctx.error("E-LIAISON-DDL", f"{len(nodes)} node(s), {len(components)} DDL and "
                  f"{len(coefs)} COEF_MULT: one of each per term", path=where)
    for node, component in zip(nodes, components, strict=True):
        if component not in model.node_components.get(node, ()):
            ctx.error("E-DOF-ABSENT", f"node {mesh.node_names[node]} has no component "
                      f"{component} in the model", path=f"{where} / DDL")
    return tuple(zip(nodes, components, coefs, strict=True))


def _only_components(occ: dict[str, Any], known: tuple[str, ...], ctx: RunContext,
                     where: str) -> None:
    """Refuse a numeric keyword of another physics (GRX, PRES, TEMP ...) instead of dropping it."""
    for key, value in occ.items():
        if key not in known and isinstance(value, (int, float)) and not isinstance(value, bool):
            ctx.error("E-NOT-SUPPORTED", f"component {key} is not supported on discrete "
                      "elements", path=f"{where} / {key}", hint="supported: " + ", ".join(known))


def _encastre(model: Model, occ: dict[str, Any], target: dict[tuple[int, str], float],
              ctx: RunContext, where: str) -> None:
    for node in select_nodes(model.mesh, occ, ctx, where).nodes:
        for component in model.node_components.get(node, ()):
            target[(node, component)] = 0.0
