"""The FLAMBAGE and ANTI_SISM links and the RELA_EFFO_DEPL / RELA_EFFO_VITE relations of
a modal transient: from validated keywords to ``numerics.problem`` links and relations
(longtail_nonlinear.md §2–§5; the laws themselves are in ``numerics/links/``).

Links are numbered CHOC first (``dynamics.build_problem``), then every ANTI_SISM, then
every FLAMBAGE (§2.1); their titles are the NOEUD_1 name. A FLAMBAGE link starts from the
crush DEFPLA that ETAT_INIT / RESULTAT archived at the restart instant for the link of the
same number; nothing else of a link's state is restored (§2.4).
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from typing import Any

import numpy as np

from ressort.base.concepts import COMPONENTS, Formula, GeneralizedTransient, ModalBasis
from ressort.commands.context import RunContext
from ressort.expressions.postfix import Program
from ressort.numerics import layout
from ressort.numerics.obstacle_frame import local_frame
from ressort.numerics.problem import Choc, Relation


def link_node(occurrence: dict[str, Any], which: str, basis: ModalBasis, path: str,
          ctx: RunContext) -> int | None:
    """The node of NOEUD_<which> / GROUP_NO_<which> (a group's first node, as the
    reference takes it), or None when neither is given."""
    mesh = basis.numbering.model.mesh
    if f"NOEUD_{which}" in occurrence:
        value = occurrence[f"NOEUD_{which}"]
        name = value if isinstance(value, str) else value[0]
        if name not in mesh.node_names:
            close = difflib.get_close_matches(name, mesh.node_names, n=1)
            ctx.error("E-DYNA-NODE", f"node '{name}' is not in the mesh",
                      hint=f"did you mean '{close[0]}'?" if close else None,
                      path=f"{path} / NOEUD_{which}")
        return mesh.node_index(name)
    if f"GROUP_NO_{which}" in occurrence:
        value = occurrence[f"GROUP_NO_{which}"]
        group = value if isinstance(value, str) else value[0]
        members = mesh.groups_no.get(group)
        if not members:
            close = difflib.get_close_matches(group, list(mesh.groups_no), n=1)
            ctx.error("E-DYNA-NODE", f"node group '{group}' is not in the mesh or is empty",
                      hint=f"did you mean '{close[0]}'?" if close else None,
                      path=f"{path} / GROUP_NO_{which}")
        if len(members) > 1:
            ctx.warn("W-DYNA-NODE-GROUP", f"node group '{group}' has {len(members)} nodes: "
                     "the first one is used", path=f"{path} / GROUP_NO_{which}")
        return int(members[0])
    return None


def modal_rows(basis: ModalBasis, node: int, components: tuple[str, ...]) -> np.ndarray:
    """Mode shapes at ``node``: one row per component (0 where the dof is absent)."""
    rows = np.zeros((len(components), basis.n_modes))
    for c, component in enumerate(components):
        dof = basis.numbering.index(node, component)
        if dof is not None:
            rows[c] = basis.shapes[dof]
    return rows


def node_vector_frame(normal: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The frame of angles (α, β) from ``normal`` and γ making local y the projection of
    ``w`` on the plane normal to it (§3.4): γ = atan2((P0 w)_z, (P0 w)_y)."""
    base = local_frame(normal, 0.0)
    projected = base @ w
    if projected[1] == 0.0 and projected[2] == 0.0:
        return base
    return local_frame(normal, math.degrees(math.atan2(projected[2], projected[1])))


def link_frame(kind: str, occurrence: dict[str, Any], normal: np.ndarray, x1: np.ndarray,
               x2: np.ndarray | None) -> np.ndarray:
    """The frame of a CHOC or FLAMBAGE link (§3.4): ANGL_VRIL when given; without it,
    γ from the node-1 → node-2 vector for BI_PLAN_Y, from that vector × NORM_OBST for
    BI_PLAN_Z, and 0 otherwise."""
    if "ANGL_VRIL" in occurrence:
        return local_frame(normal, float(occurrence["ANGL_VRIL"]))
    if x2 is not None and kind == "BI_PLAN_Y":
        return node_vector_frame(normal, x2 - x1)
    if x2 is not None and kind == "BI_PLAN_Z":
        return node_vector_frame(normal, np.cross(x2 - x1, normal))
    return local_frame(normal, 0.0)


def device_axes(x1: np.ndarray, x2: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """ANTI_SISM's frame (§4.2): e_x = e_y × e_z with e_y along node 1 → node 2 and e_z
    ⊥ e_y built on e_y's smallest component; returns (frame, e_x, L)."""
    axis = x2 - x1
    length = float(np.linalg.norm(axis))
    ey = axis / length
    ax, ay, az = (abs(float(c)) for c in ey)
    if az <= ax and az <= ay:
        ez = np.array([-ey[1], ey[0], 0.0])
    elif ay <= ax and ay <= az:
        ez = np.array([-ey[2], 0.0, ey[0]])
    else:
        ez = np.array([0.0, -ey[2], ey[1]])
    ex = np.cross(ey, ez)
    return node_vector_frame(ex, ey), ex, length


def restart_crush(previous: GeneralizedTransient | None, t0: float, links: int) -> np.ndarray:
    """DEFPLA of each link of ``previous`` at its archived instant ``t0`` (zeros without a
    previous transient or when it archived no crush)."""
    crush = np.zeros(links)
    if previous is None or not previous.chocs:
        return crush
    instants = np.asarray(previous.instants, dtype=np.float64)
    row = int(np.argmin(np.abs(instants - t0)))
    try:
        values = np.asarray(previous.rows("choc/DEFPLA", np.array([row])), float)[0]
    except (KeyError, ValueError):
        return crush
    count = min(links, values.shape[0])
    crush[:count] = values[:count]
    return crush


def device_links(args: dict[str, Any], basis: ModalBasis, ctx: RunContext, first: int,
                 previous: GeneralizedTransient | None, t0: float) -> list[Choc]:
    """Every ANTI_SISM then every FLAMBAGE occurrence as a link, numbered from ``first``
    (the number of CHOC links before them)."""
    mesh = basis.numbering.model.mesh
    command = ctx.current_command
    links: list[Choc] = []
    for index, occurrence in enumerate(args.get("ANTI_SISM", []) or []):
        path = f"{command} / ANTI_SISM[{index + 1}]"
        n1 = link_node(occurrence, "1", basis, path, ctx)
        n2 = link_node(occurrence, "2", basis, path, ctx)
        x1 = mesh.coords[n1].astype(np.float64)
        x2 = mesh.coords[n2].astype(np.float64)
        if not np.linalg.norm(x2 - x1) > 0.0:
            ctx.error("E-DYNA-ANTI-SISM-LENGTH", "ANTI_SISM: NOEUD_1 and NOEUD_2 coincide: the "
                      "device's axis is undefined (the reference: ALGORITH5_26)",
                      hint="give two distinct nodes", path=path)
        if float(occurrence.get("SEUIL_FX", 0.0)) == 0.0:
            ctx.error("E-DYNA-ANTI-SISM-SEUIL", "ANTI_SISM needs SEUIL_FX != 0: its law "
                      "divides by the yield force", hint="give SEUIL_FX", path=path)
        frame, _, length = device_axes(x1, x2)
        links.append(Choc(
            obstacle="BI_PLAN_Y", phi1=modal_rows(basis, n1, COMPONENTS[:3]),
            phi2=modal_rows(basis, n2, COMPONENTS[:3]), frame=frame, x1=x1, x2=x2,
            origin=0.5 * (x1 + x2), dist_1=0.5 * length, dist_2=0.5 * length,
            name=str(occurrence.get("INTITULE", mesh.node_names[n1])), nodes=(n1, n2),
            law="ANTI_SISM",
            rigi_k1=float(occurrence.get("RIGI_K1", 0.0)),
            rigi_k2=float(occurrence.get("RIGI_K2", 0.0)),
            seuil_fx=float(occurrence.get("SEUIL_FX", 0.0)), c=float(occurrence.get("C", 0.0)),
            puis_alpha=float(occurrence.get("PUIS_ALPHA", 0.0)),
            dx_max=float(occurrence.get("DX_MAX", 1.0))))
    flambages = args.get("FLAMBAGE", []) or []
    crush = restart_crush(previous, t0, first + len(links) + len(flambages))
    for index, occurrence in enumerate(flambages):
        links.append(_flambage(occurrence, index, basis, ctx,
                               float(crush[first + len(links)])))
    return links


def _flambage(occurrence: dict[str, Any], index: int, basis: ModalBasis, ctx: RunContext,
              crush: float) -> Choc:
    mesh = basis.numbering.model.mesh
    path = f"{ctx.current_command} / FLAMBAGE[{index + 1}]"
    kind = occurrence["OBSTACLE"].kind
    if kind not in layout.OBSTACLE_CODES:
        ctx.error("E-NOT-SUPPORTED", f"obstacle type {kind} is not supported",
                  hint=f"supported: {', '.join(layout.OBSTACLE_CODES)}",
                  path=f"{path} / OBSTACLE")
    for keyword in ("RIGI_NOR", "FNOR_CRIT", "FNOR_POST_FL", "RIGI_NOR_POST_FL"):
        if keyword not in occurrence:
            ctx.error("E-CATALOG-MISSING", f"FLAMBAGE needs {keyword}", path=path)
    k, f_crit = float(occurrence["RIGI_NOR"]), float(occurrence["FNOR_CRIT"])
    f_post, k_post = float(occurrence["FNOR_POST_FL"]), float(occurrence["RIGI_NOR_POST_FL"])
    if not (k > 0.0 and k_post > 0.0):
        ctx.error("E-DYNA-FLAMBAGE-RIGI", f"FLAMBAGE needs RIGI_NOR > 0 and RIGI_NOR_POST_FL "
                  f"> 0, not {k!r} and {k_post!r} (the reference: ALGORITH5_40)",
                  hint="give positive stiffnesses", path=path)
    if f_crit / k - f_post / k_post < 0.0:
        ctx.error("E-DYNA-FLAMBAGE-CRUSH", f"FLAMBAGE: FNOR_CRIT/RIGI_NOR - FNOR_POST_FL/"
                  f"RIGI_NOR_POST_FL = {f_crit / k - f_post / k_post:.6g} < 0: the "
                  "post-buckling branch would start before the crush at buckling (the "
                  "reference: ALGORITH5_41)",
                  hint="lower FNOR_POST_FL or raise RIGI_NOR_POST_FL", path=path)
    n1 = link_node(occurrence, "1", basis, path, ctx)
    n2 = link_node(occurrence, "2", basis, path, ctx)
    two_nodes = kind in layout.TWO_NODE_OBSTACLES
    if n2 is None:
        n2 = n1
    x1 = mesh.coords[n1].astype(np.float64)
    x2 = mesh.coords[n2].astype(np.float64)
    normal = np.asarray(occurrence["NORM_OBST"], dtype=np.float64)[:3]
    if normal.shape != (3,) or not np.all(np.isfinite(normal)) or not np.any(normal):
        ctx.error("E-DYNA-NORM", "NORM_OBST must be a finite, non-zero 3-vector",
                  path=f"{path} / NORM_OBST")
    origin = (np.asarray(occurrence["ORIG_OBST"], dtype=np.float64)[:3]
              if "ORIG_OBST" in occurrence else 0.5 * (x1 + x2))
    return Choc(
        obstacle=kind, phi1=modal_rows(basis, n1, COMPONENTS[:3]),
        phi2=modal_rows(basis, n2, COMPONENTS[:3]) if two_nodes else None,
        frame=link_frame(kind, occurrence, normal, x1, x2 if two_nodes else None),
        x1=x1, x2=x2 if two_nodes else None, origin=origin,
        jeu=float(occurrence.get("JEU", 1.0)), dist_1=float(occurrence.get("DIST_1", 0.0)),
        dist_2=float(occurrence.get("DIST_2", 0.0)), rigi_nor=k,
        name=str(occurrence.get("INTITULE", mesh.node_names[n1])),
        nodes=(n1, n2 if two_nodes else None), law="FLAMBAGE",
        crush_init=crush, fnor_crit=f_crit, fnor_post=f_post, rigi_nor_post=k_post)


def relation_program(formula: Formula, parameter: str, path: str, ctx: RunContext) -> Program:
    """The postfix program of a RELATION formula of one parameter, which must be the
    relation's NOM_CMP: the reference calls it with that name, for a velocity too (§5.3)."""
    from ressort.commands.functions import kernel_program

    hint = ("write the law with the arithmetic and math functions of its parameter (a def "
            "it calls with if/elif/else and return: docs/language.md), or tabulate it")
    if tuple(formula.parameters) != (parameter,):
        ctx.error("E-DYNA-RELATION", f"RELATION formula of {tuple(formula.parameters)}: the "
                  f"relation calls it with the one parameter NOM_CMP = '{parameter}'",
                  hint=f"write FORMULE(NOM_PARA='{parameter}', ...)", path=path)
    return kernel_program(formula, "E-DYNA-RELATION", "RELATION", hint, path, ctx)


def relation_node(occurrence: dict[str, Any], mesh: Any, path: str, ctx: RunContext) -> str:
    """The node name of a relation: NOEUD, or the first node of GROUP_NO (the 2015 form,
    dialect_modern.md §1.2 row 15; a group of several nodes is warned about, as for
    the chocs' GROUP_NO_1)."""
    if "NOEUD" in occurrence:
        value = occurrence["NOEUD"]
        name = value if isinstance(value, str) else value[0]
        if name not in mesh.node_names:
            close = difflib.get_close_matches(name, mesh.node_names, n=1)
            ctx.error("E-DYNA-NODE", f"node '{name}' is not in the mesh",
                      hint=f"did you mean '{close[0]}'?" if close else None,
                      path=f"{path} / NOEUD")
        return name
    value = occurrence.get("GROUP_NO")
    group = value if isinstance(value, str) or value is None else value[0]
    members = mesh.groups_no.get(group) if group is not None else None
    if not members:
        close = difflib.get_close_matches(str(group), list(mesh.groups_no), n=1)
        ctx.error("E-DYNA-NODE", f"node group '{group}' is not in the mesh or is empty",
                  hint=f"did you mean '{close[0]}'?" if close else "give NOEUD or GROUP_NO",
                  path=f"{path} / GROUP_NO")
    if len(members) > 1:
        ctx.warn("W-DYNA-NODE-GROUP", f"node group '{group}' has {len(members)} nodes: "
                 "the first one is used", path=f"{path} / GROUP_NO")
    return mesh.node_names[int(members[0])]


def relations(args: dict[str, Any], basis: ModalBasis, ctx: RunContext) -> list[Relation]:
    """Every RELA_EFFO_DEPL then every RELA_EFFO_VITE occurrence (§5)."""
    mesh = basis.numbering.model.mesh
    found: list[Relation] = []
    for keyword, kind in (("RELA_EFFO_DEPL", "DEPL"), ("RELA_EFFO_VITE", "VITE")):
        for index, occurrence in enumerate(args.get(keyword, []) or []):
            path = f"{ctx.current_command} / {keyword}[{index + 1}]"
            if "SOUS_STRUC" in occurrence:
                ctx.error("E-NOT-SUPPORTED", f"{keyword} / SOUS_STRUC needs a substructured "
                          "basis, which Ressort does not build", path=f"{path} / SOUS_STRUC")
            component = occurrence.get("NOM_CMP")
            if component is None:
                ctx.error("E-DYNA-RELATION-CMP", f"{keyword} needs NOM_CMP: without it the "
                          "reference reads an undefined component", hint="give NOM_CMP='DX' "
                          "(or DY, DZ, DRX, DRY, DRZ)", path=path)
            if component not in COMPONENTS:
                ctx.error("E-DYNA-RELATION-CMP", f"NOM_CMP = {component!r} is not a dof "
                          f"component ({', '.join(COMPONENTS)})", path=f"{path} / NOM_CMP")
            name = relation_node(occurrence, mesh, path, ctx)
            dof = basis.numbering.index(mesh.node_index(name), component)
            if dof is None:
                ctx.error("E-DYNA-RELATION-DOF", f"the basis has no dof {component} at node "
                          f"'{name}' (the reference: ALGORITH15_16)", path=path)
            shape = np.asarray(basis.shapes[dof], dtype=np.float64).copy()
            function = occurrence["RELATION"]
            label = f"{keyword}[{index + 1}]"
            if function.type_name == "formule":
                found.append(Relation(kind, shape, name=label, program=relation_program(
                    function, component, f"{path} / RELATION", ctx)))
                continue
            if function.type_name != "fonction":
                ctx.error("E-NOT-SUPPORTED", f"RELATION must be a function or a formula, not "
                          f"a {function.type_name}", path=f"{path} / RELATION")
            if tuple(function.interpolation) != ("LIN", "LIN"):
                ctx.error("E-NOT-SUPPORTED", f"RELATION interpolation {function.interpolation} "
                          "is not supported (LIN only)", path=f"{path} / RELATION")
            found.append(Relation(kind, shape, name=label,
                                  abscissae=np.asarray(function.abscissae, dtype=float),
                                  ordinates=np.asarray(function.ordinates, dtype=float),
                                  left=function.left, right=function.right))
    return found



def relation_descriptions(args: dict[str, Any], built: list[Relation], mesh: Any,
                          ctx: RunContext) -> list[dict[str, Any]]:
    """What the result keeps of each relation (for POST_DYNA_MODA_T RELA_EFFO_DEPL), in
    the order of ``relations``: kind, node, component, the RELATION, ψ."""
    found: list[dict[str, Any]] = []
    for keyword, kind in (("RELA_EFFO_DEPL", "DEPL"), ("RELA_EFFO_VITE", "VITE")):
        for occurrence in args.get(keyword, []) or []:
            node = (occurrence["NOEUD"] if "NOEUD" in occurrence
                    else relation_node(occurrence, mesh, keyword, ctx))
            found.append({"kind": kind, "node": node if isinstance(node, str) else node[0],
                          "component": occurrence.get("NOM_CMP"),
                          "function": occurrence["RELATION"],
                          "shape": built[len(found)].shape})
    return found


def yield_to_flambage(chocs: list[Choc], ctx: RunContext) -> list[Choc]:
    """A CHOC on the (NOEUD_1, NOEUD_2) pair of a FLAMBAGE loses its RIGI_NOR and RIGI_TAN
    (the FLAMBAGE takes over), with a warning, as the reference does (ALGORITH5_38, §2.1)."""
    def pair(choc: Choc) -> tuple[int, int]:  # NOEUD_2 defaults to NOEUD_1
        first, second = choc.nodes
        return first, first if second is None else second

    pairs = {pair(c) for c in chocs if c.law == "FLAMBAGE"}
    changed = []
    for choc in chocs:
        if choc.law == "CHOC" and pair(choc) in pairs:
            ctx.warn("W-DYNA-CHOC-FLAMBAGE", f"CHOC {choc.name} links the nodes of a "
                     "FLAMBAGE: its RIGI_NOR and RIGI_TAN are set to 0, the FLAMBAGE takes "
                     "over (the reference: ALGORITH5_38)",
                     hint="remove the CHOC, or give the FLAMBAGE another pair of nodes")
            choc = dataclasses.replace(choc, rigi_nor=0.0, rigi_tan=0.0)
        changed.append(choc)
    return changed


def device_description(link: Choc, basis: ModalBasis) -> Any:
    """What the result keeps of an ANTI_SISM or FLAMBAGE link: its title (INTITULE, else
    the NOEUD_1 name), node names, obstacle, law."""
    from ressort.base.concepts import ChocDescription

    names = basis.numbering.model.mesh.node_names
    node_1, node_2 = link.nodes
    return ChocDescription(label=link.name, node_1=names[node_1],
                           node_2="" if node_2 is None else names[node_2],
                           obstacle=link.obstacle, fluid=False, friction=False, law=link.law)
