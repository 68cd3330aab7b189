"""DEFI_INTERF_DYNA, DEFI_BASE_MODALE and MACR_ELEM_DYNA: one sub-structure reduced on
its modes and its interface modes (substructuring.md §2–§4).

Ressort eliminates blocked dofs instead of dualising them: a dof blocked by DDL_IMPO is a
dof with the ``blocked`` flag, so the sets of §2.3 read P(n) = components numbered at n,
L(n) = blocked components at n. A constraint mode (CRAIGB) is then the unit imposed
displacement ψ_b = e_b, K_ff ψ_f = −K_fb e_b (what the reference's Lagrange solve gives,
§3.1), and an attachment mode (MNEAL) the static response K_ff x_f = e_d.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse.linalg

from ressort.base.concepts import COMPONENTS, DofNumbering, ModalBasis
from ressort.base.substructures import (
    Interface,
    InterfaceDefinition,
    MacroElement,
    ReducedBasis,
)
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import (
    as_list,
    as_names,
    keyword_path,
    node_groups,
    nodes_named,
)

CATALOG_ORDER = {c: i for i, c in enumerate(COMPONENTS)}
_KIND_ORDER = ("MNEAL", "CRAIGB", "CB_HARMO", "AUCUN")


def node_sets(numbering: DofNumbering) -> tuple[dict[int, set[str]], dict[int, set[str]]]:
    """P(n) and L(n) of §2.3: the components numbered at each node, and those blocked."""
    present: dict[int, set[str]] = {}
    blocked: dict[int, set[str]] = {}
    for (node, component), is_blocked in zip(numbering.dofs, numbering.blocked, strict=True):
        present.setdefault(node, set()).add(component)
        if is_blocked:
            blocked.setdefault(node, set()).add(component)
    return present, blocked


def ordered(components: set[str] | frozenset[str]) -> list[str]:
    return sorted(components, key=lambda c: CATALOG_ORDER.get(c, len(CATALOG_ORDER)))


def active_components(definition: InterfaceDefinition, interface: Interface,
                      node: int) -> list[str]:
    """Act(n) of §2.5: CRAIGB / CB_HARMO L∖Msk; MNEAL and AUCUN P∖L (the mask ignored)."""
    present, blocked = node_sets(definition.numbering)
    p, lag = present.get(node, set()), blocked.get(node, set())
    if interface.kind in ("CRAIGB", "CB_HARMO"):
        return ordered(lag - interface.masks.get(node, frozenset()))
    return ordered(p - lag)


@implements("DEFI_INTERF_DYNA")
def defi_interf_dyna(args: dict[str, Any], ctx: RunContext) -> InterfaceDefinition:
    numbering: DofNumbering = args["NUME_DDL"]
    mesh = numbering.model.mesh
    interfaces: list[Interface] = []
    for i, occurrence in enumerate(args["INTERFACE"]):
        where = keyword_path("DEFI_INTERF_DYNA", "INTERFACE", i)
        nodes = (node_groups(mesh, as_names(occurrence.get("GROUP_NO")), ctx,
                             f"{where} / GROUP_NO")
                 + nodes_named(mesh, as_names(occurrence.get("NOEUD")), ctx,
                               f"{where} / NOEUD"))
        mask = frozenset(as_names(occurrence.get("MASQUE")))
        name = occurrence.get("NOM")
        if name is not None:
            if any(x.name == name for x in interfaces):
                ctx.error("E-INTERF-NAME", f"interface '{name}' is defined twice",
                          path=f"{where} / NOM")
            kind = occurrence.get("TYPE")
            if kind is None:
                ctx.error("E-INTERF-TYPE", f"interface '{name}' has no TYPE",
                          path=f"{where} / TYPE", hint="give TYPE with NOM")
            interfaces.append(Interface(name=str(name), kind=str(kind), nodes=[], masks={}))
        elif not interfaces:
            ctx.error("E-INTERF-NAME", "the first INTERFACE occurrence must give NOM",
                      path=f"{where} / NOM")
        current = interfaces[-1]
        for node in nodes:
            current.nodes.append(node)
            current.masks[node] = current.masks.get(node, frozenset()) | mask
    definition = InterfaceDefinition(numbering=numbering, interfaces=interfaces,
                                     static_dofs=[], frequency=float(args.get("FREQ", 1.0)))
    definition.static_dofs = _deformation_table(definition, ctx)
    for interface in interfaces:
        if not any(active_components(definition, interface, n) for n in interface.nodes):
            ctx.error("E-INTERF-EMPTY", f"interface '{interface.name}' has no coupled "
                      "component", path="DEFI_INTERF_DYNA / INTERFACE",
                      hint="a CRAIGB interface's dofs must be blocked by DDL_IMPO in the "
                           "NUME_DDL; a MNEAL interface's must be free")
    return definition


def _deformation_table(definition: InterfaceDefinition,
                       ctx: RunContext) -> list[tuple[int, str, str]]:
    """§2.4: per kind the sorted interface nodes, and S(n) per node."""
    present, blocked = node_sets(definition.numbering)
    kind_of: dict[int, str] = {}
    masks: dict[int, frozenset[str]] = {}
    for interface in definition.interfaces:
        for node in interface.nodes:
            before = kind_of.get(node)
            if before is not None and before != interface.kind and "AUCUN" not in (
                    before, interface.kind):
                name = definition.numbering.model.mesh.node_names[node]
                ctx.error("E-INTERF-KINDS", f"node {name} is on a {before} and a "
                          f"{interface.kind} interface", path="DEFI_INTERF_DYNA / INTERFACE")
            if before is None or before == "AUCUN":
                kind_of[node] = interface.kind
            masks[node] = masks.get(node, frozenset()) | interface.masks[node]
    table: list[tuple[int, str, str]] = []
    for kind in _KIND_ORDER:
        for node in sorted(n for n, k in kind_of.items() if k == kind):
            p, lag = present.get(node, set()), blocked.get(node, set())
            if kind == "MNEAL":
                chosen = p - lag - masks[node]
            elif kind in ("CRAIGB", "CB_HARMO"):
                chosen = lag - masks[node]
            else:
                chosen = set()
            table += [(node, c, kind) for c in ordered(chosen)]
    return table


# ----------------------------------------------------------------------------- DEFI_BASE_MODALE


@implements("DEFI_BASE_MODALE")
def defi_base_modale(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    if args.get("CLASSIQUE"):
        return _classical(args["CLASSIQUE"][0], ctx)
    from ressort.commands.substructuring.ritz import ritz_basis

    return ritz_basis(args, ctx)


def _classical(occurrence: dict[str, Any], ctx: RunContext) -> ReducedBasis:
    where = "DEFI_BASE_MODALE / CLASSIQUE"
    definition: InterfaceDefinition = occurrence["INTERF_DYNA"]
    sources: list[ModalBasis] = as_list(occurrence["MODE_MECA"])
    counts = [int(c) for c in np.atleast_1d(occurrence.get("NMAX_MODE", 10))]
    if len(counts) == 1:
        counts = counts * len(sources)
    if len(counts) != len(sources):
        ctx.error("E-BASE-NMAX", f"{len(counts)} NMAX_MODE values for {len(sources)} "
                  "MODE_MECA", path=f"{where} / NMAX_MODE", hint="one value, or one per mode")
    numbering = definition.numbering
    for source in sources:
        if source.numbering is not numbering and source.numbering.dofs != numbering.dofs:
            ctx.error("E-BASE-NUMBERING", f"MODE_MECA {source.name} is not on the NUME_DDL of "
                      "the interfaces", path=f"{where} / MODE_MECA")
    if numbering.relations:
        ctx.error("E-NOT-SUPPORTED", "a sub-structure with LIAISON_DDL relations is not "
                  "supported", path=f"{where} / INTERF_DYNA")
    columns, freq, omega2, mass_gene, rigi_gene = [], [], [], [], []
    for source, count in zip(sources, counts, strict=True):
        kept = min(count, source.n_modes)
        columns.append(source.shapes[:, :kept])
        freq += list(source.frequencies[:kept])
        omega2 += list(source.omega2[:kept])
        mass_gene += list(source.mass_gene[:kept])
        rigi_gene += list(source.stiffness_gene[:kept])
    n_dynamic = len(freq)
    stiffness = sources[0].stiffness
    if stiffness is None:
        ctx.error("E-BASE-MATRIX", "the MODE_MECA keeps no stiffness matrix",
                  path=f"{where} / MODE_MECA")
    statics, labels, kinds = _static_modes(definition, stiffness, sources[0].mass, ctx, where)
    shapes = np.hstack(columns + ([statics] if statics.size else []))
    n_static = len(labels)
    zeros = [0.0] * n_static
    mesh = numbering.model.mesh
    return ReducedBasis(
        numbering=numbering, frequencies=np.asarray(freq + zeros),
        omega2=np.asarray(omega2 + zeros), shapes=shapes,
        mass_gene=np.asarray(mass_gene + zeros), stiffness_gene=np.asarray(rigi_gene + zeros),
        normalisation=sources[0].normalisation, stiffness=stiffness, mass=sources[0].mass,
        extra={"NUME_MODE": np.arange(1, n_dynamic + n_static + 1, dtype=np.float64)},
        interface=definition,
        mode_types=("MODE_DYN",) * n_dynamic + ("MODE_STA",) * n_static,
        deformations=("PROPRE",) * n_dynamic + tuple(kinds),
        static_labels=tuple((mesh.node_names[n], c) for n, c in labels))


_DEFORMATION = {"MNEAL": "ATTACHE", "CRAIGB": "CONTRAINT", "CB_HARMO": "CONT-HARM"}


def _static_modes(definition: InterfaceDefinition, stiffness: Any, mass: Any,
                  ctx: RunContext, where: str
                  ) -> tuple[np.ndarray, list[tuple[int, str]], list[str]]:
    """Attachment, constraint and harmonic-constraint modes in deformation-table order.

    The CB_HARMO modes use K − ω²M only when the base has no other static mode (quirk 5
    of §17: the reference factorises once, with K, when MNEAL/CRAIGB modes come first)."""
    numbering = definition.numbering
    table = [d for d in definition.static_dofs if d[2] != "AUCUN"]
    ndof = len(numbering.dofs)
    if not table:
        return np.zeros((ndof, 0)), [], []
    free = np.flatnonzero(numbering.free)
    k = stiffness.sparse.tocsc()
    matrix = k
    kinds = {d[2] for d in table}
    if kinds == {"CB_HARMO"}:
        if mass is None:
            ctx.error("E-BASE-MATRIX", "CB_HARMO modes need the mass of the MODE_MECA",
                      path=where)
        omega = 2.0 * np.pi * definition.frequency
        matrix = (k - omega ** 2 * mass.sparse).tocsc()
    k_ff = matrix[free][:, free].tocsc()
    try:
        solve = scipy.sparse.linalg.factorized(k_ff) if free.size else None
    except RuntimeError:
        solve = None
    if free.size and (solve is None or not np.isfinite(solve(np.ones(free.size))).all()):
        ctx.error("E-BASE-SINGULAR", "the sub-structure's stiffness on its free dofs is "
                  "singular (rigid-body motion): its static modes cannot be computed",
                  path=where, hint="block the rigid-body motion, or use CRAIGB interfaces")
    out = np.zeros((ndof, len(table)))
    labels, deformations = [], []
    for j, (node, component, kind) in enumerate(table):
        dof = numbering.index(node, component)
        if kind == "MNEAL":
            rhs = np.zeros(free.size)
            rhs[int(np.searchsorted(free, dof))] = 1.0
            out[free, j] = solve(rhs) if free.size else 0.0
        else:
            out[dof, j] = 1.0
            if free.size:
                column = matrix[:, dof].toarray().ravel()[free]
                out[free, j] = solve(-column)
        labels.append((node, component))
        deformations.append(_DEFORMATION[kind])
    return out, labels, deformations


# ----------------------------------------------------------------------------- MACR_ELEM_DYNA


@implements("MACR_ELEM_DYNA")
def macr_elem_dyna(args: dict[str, Any], ctx: RunContext) -> MacroElement:
    basis = args["BASE_MODALE"]
    where = "MACR_ELEM_DYNA"
    stiffness = args.get("MATR_RIGI") or basis.stiffness
    mass = args.get("MATR_MASS") or basis.mass
    damping = args.get("MATR_AMOR") or getattr(basis, "damping", None)
    for keyword, matrix in (("MATR_RIGI", stiffness), ("MATR_MASS", mass),
                            ("MATR_AMOR", damping)):
        if matrix is None:
            if keyword == "MATR_AMOR":
                continue
            ctx.error("E-MACR-MATRIX", f"the basis keeps no {keyword}: give it",
                      path=f"{where} / {keyword}")
        if matrix.numbering is not basis.numbering and \
                matrix.numbering.dofs != basis.numbering.dofs:
            ctx.error("E-MACR-NUMBERING", f"{keyword} is not on the basis' numbering",
                      path=f"{where} / {keyword}")
    phi = basis.shapes
    k_hat = phi.T @ (stiffness.sparse @ phi)
    m_hat = phi.T @ (mass.sparse @ phi)
    c_hat = phi.T @ (damping.sparse @ phi) if damping is not None else None
    if args.get("AMOR_REDUIT") is not None:
        c_hat = _reduced_damping(basis, np.atleast_1d(np.asarray(args["AMOR_REDUIT"],
                                                                 dtype=np.float64)), ctx, where)
    for label, matrix in (("stiffness", k_hat), ("mass", m_hat), ("damping", c_hat)):
        if matrix is not None and not np.isfinite(matrix).all():
            ctx.error("E-MACR-NOT-FINITE", f"the projected {label} holds infinite or NaN "
                      "terms", path=where, hint="check the sub-structure's matrices and "
                      "characteristics (a value of 1e308 overflows)")
    return MacroElement(basis=basis, stiffness=_symmetric(k_hat), mass=_symmetric(m_hat),
                        damping=None if c_hat is None else _symmetric(c_hat))


def _symmetric(a: np.ndarray) -> np.ndarray:
    """The upper triangle mirrored: the reference stores the symmetric upper half."""
    upper = np.triu(a)
    return upper + np.triu(a, 1).T


def _reduced_damping(basis: Any, ratios: np.ndarray, ctx: RunContext,
                     where: str) -> np.ndarray:
    """§4: diag(2 ξ_i ω_i m_i) on the dynamic modes, 0 on the static ones."""
    types = getattr(basis, "mode_types", ()) or ("MODE_DYN",) * basis.n_modes
    dynamic = [i for i, t in enumerate(types) if t == "MODE_DYN"]
    if len(ratios) < len(dynamic):
        ctx.warn("W-MACR-AMOR", f"{len(ratios)} AMOR_REDUIT values for {len(dynamic)} "
                 "dynamic modes: the last one is repeated", path=f"{where} / AMOR_REDUIT")
        ratios = np.concatenate([ratios, np.full(len(dynamic) - len(ratios), ratios[-1])])
    elif len(ratios) > len(dynamic):
        ctx.warn("W-MACR-AMOR", f"{len(ratios)} AMOR_REDUIT values for {len(dynamic)} "
                 "dynamic modes: the extra values are ignored", path=f"{where} / AMOR_REDUIT")
    c = np.zeros((basis.n_modes, basis.n_modes))
    for ratio, i in zip(ratios, dynamic, strict=False):
        c[i, i] = 4.0 * np.pi * basis.frequencies[i] * ratio * basis.mass_gene[i]
    return c


@implements("IMPR_MACR_ELEM")
def impr_macr_elem(args: dict[str, Any], ctx: RunContext) -> None:
    """§14: no deck tests the file; Ressort prints nothing but an information line."""
    macro: MacroElement = args["MACR_ELEM_DYNA"]
    ctx.info(f"IMPR_MACR_ELEM: macro-element {macro.name} of {macro.size} vectors; "
             f"FORMAT='{args.get('FORMAT', 'IDEAS')}' is not written by Ressort",
             code="I-IMPR-MACR-ELEM")
