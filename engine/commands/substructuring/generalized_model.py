"""DEFI_MODELE_GENE, NUME_DDL_GENE(MODELE_GENE), ASSE_MATR_GENE, ASSE_VECT_GENE: the
generalized model, its numbering and what is assembled on it (substructuring.md §5–§8).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.linalg

from ressort.base.concepts import NodalField
from ressort.base.substructures import (
    ComplexSubstructuredMatrix,
    GeneralizedModel,
    Liaison,
    MacroElement,
    Substructure,
    SubstructuredMatrix,
    SubstructuredVector,
    SubstructureNumbering,
)
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import as_floats, keyword_path, unknown_name
from ressort.commands.substructuring.interfaces import active_components

ORIENTED = 1e-10  # §5.4: a global component is oriented when Σ|R(c, a)| exceeds this
ELIMINATED_ZERO = 2.3e-16  # §6.2: constraint entries set to 0 below this


def rotation(angles_rad: tuple[float, float, float]) -> np.ndarray:
    """R = Rz(α) · Ry(β) · Rx(γ): sub-structure frame → global frame (§5.2)."""
    a, b, g = angles_rad
    rz = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0, 0, 1.0]])
    ry = np.array([[np.cos(b), 0.0, np.sin(b)], [0.0, 1.0, 0.0], [-np.sin(b), 0.0, np.cos(b)]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(g), -np.sin(g)], [0.0, np.sin(g), np.cos(g)]])
    return rz @ ry @ rx


def skeleton_rotation(angles_rad: tuple[float, float, float]) -> np.ndarray:
    """Rx(γ) · Ry(β) · Rz(α): the order the reference rotates restored skeleton fields in
    (quirk 8 of §17; equal to ``rotation`` when at most one angle is non-zero)."""
    a, b, g = angles_rad
    rz = np.array([[np.cos(a), -np.sin(a), 0.0], [np.sin(a), np.cos(a), 0.0], [0, 0, 1.0]])
    ry = np.array([[np.cos(b), 0.0, np.sin(b)], [0.0, 1.0, 0.0], [-np.sin(b), 0.0, np.cos(b)]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(g), -np.sin(g)], [0.0, np.sin(g), np.cos(g)]])
    return rx @ ry @ rz


_SIX = ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")


def six_rotation(r: np.ndarray) -> np.ndarray:
    """The 3×3 rotation acting on translations and on rotations (6×6 block diagonal)."""
    out = np.zeros((6, 6))
    out[:3, :3] = r
    out[3:, 3:] = r
    return out


# ----------------------------------------------------------------------------- DEFI_MODELE_GENE


@implements("DEFI_MODELE_GENE")
def defi_modele_gene(args: dict[str, Any], ctx: RunContext) -> GeneralizedModel:
    command = "DEFI_MODELE_GENE"
    substructures: list[Substructure] = []
    for i, occurrence in enumerate(args["SOUS_STRUC"]):
        where = keyword_path(command, "SOUS_STRUC", i)
        name = str(occurrence["NOM"])
        if any(s.name == name for s in substructures):
            ctx.error("E-GENE-NAME", f"sub-structure '{name}' is defined twice",
                      path=f"{where} / NOM")
        angles = tuple(np.radians(as_floats(occurrence.get("ANGL_NAUT", (0.0, 0.0, 0.0)))))
        placement = angles + as_floats(occurrence.get("TRANS", (0.0, 0.0, 0.0)))
        if not np.isfinite(placement).all():
            ctx.error("E-GENE-PLACEMENT", f"ANGL_NAUT / TRANS of '{name}' must be finite",
                      path=where)
        macro: MacroElement = occurrence["MACR_ELEM_DYNA"]
        if getattr(macro.basis, "interface", None) is None:
            ctx.error("E-GENE-BASIS", f"the macro-element of '{name}' has no interfaces "
                      "(DEFI_BASE_MODALE CLASSIQUE)", path=f"{where} / MACR_ELEM_DYNA")
        substructures.append(Substructure(
            name=name, macro=macro, angles=angles,  # type: ignore[arg-type]
            rotation=rotation(angles),  # type: ignore[arg-type]
            translation=np.asarray(as_floats(occurrence.get("TRANS", (0.0, 0.0, 0.0))))))
    model = GeneralizedModel(substructures=substructures, liaisons=[])
    verif = (args.get("VERIF") or [{}])[0]
    for i, occurrence in enumerate(args["LIAISON"]):
        model.liaisons.append(_liaison(model, occurrence, verif, ctx,
                                       keyword_path(command, "LIAISON", i)))
    linked = {s for li in model.liaisons for s in (li.first, li.second)}
    for s, sub in enumerate(substructures):
        if s not in linked:
            ctx.error("E-GENE-UNLINKED", f"sub-structure '{sub.name}' is in no liaison",
                      path=f"{command} / LIAISON")
    return model


def global_positions(sub: Substructure, nodes: list[int]) -> np.ndarray:
    coords = sub.mesh.coords[np.asarray(nodes, dtype=np.int64)]
    return coords @ sub.rotation.T + sub.translation


def _liaison(model: GeneralizedModel, occurrence: dict[str, Any], verif: dict[str, Any],
             ctx: RunContext, where: str) -> Liaison:
    sides = []
    for k in (1, 2):
        name = str(occurrence[f"SOUS_STRUC_{k}"])
        index = model.index(name)
        if index is None:
            unknown_name(ctx, "sub-structure", name, [s.name for s in model.substructures],
                         f"{where} / SOUS_STRUC_{k}")
        sub = model.substructures[index]
        interface_name = str(occurrence[f"INTERFACE_{k}"])
        definition = sub.macro.basis.interface
        interface = definition.interface(interface_name)
        if interface is None:
            unknown_name(ctx, "interface", interface_name,
                         [i.name for i in definition.interfaces], f"{where} / INTERFACE_{k}")
        sides.append((index, sub, interface))
    (i1, sub1, face1), (i2, sub2, face2) = sides
    nodes1, nodes2 = list(face1.nodes), list(face2.nodes)
    if len(nodes1) != len(nodes2):
        ctx.error("E-GENE-PAIRING", f"interface {face1.name} has {len(nodes1)} nodes, "
                  f"{face2.name} {len(nodes2)}", path=where)
    if verif.get("STOP_ERREUR", "OUI") == "OUI":
        nodes2 = _paired(sub1, nodes1, sub2, nodes2, verif, ctx, where)
    l1, oriented1 = _trace(sub1, face1, nodes1, +1.0)
    l2, oriented2 = _trace(sub2, face2, nodes2, -1.0)
    if oriented1 != oriented2:
        ctx.error("E-GENE-COMPONENTS", f"the paired nodes of {face1.name} and {face2.name} "
                  "couple different global components", path=where,
                  hint="the two interfaces must carry the same coupled components")
    return Liaison(first=i1, second=i2, interface_1=face1.name, interface_2=face2.name,
                   l1=l1, l2=l2, pairs=list(zip(nodes1, nodes2, strict=True)))


def _paired(sub1: Substructure, nodes1: list[int], sub2: Substructure, nodes2: list[int],
            verif: dict[str, Any], ctx: RunContext, where: str) -> list[int]:
    """§5.3: interface 2 reordered so that its i-th node faces the i-th of interface 1."""
    x1, x2 = global_positions(sub1, nodes1), global_positions(sub2, nodes2)
    with np.errstate(over="ignore", invalid="ignore"):
        distances = np.linalg.norm(x1[:, None, :] - x2[None, :, :], axis=2)
    nearest = np.argmin(distances, axis=1)
    if len(set(nearest.tolist())) != len(nearest):
        ctx.error("E-GENE-PAIRING", "two nodes of the first interface face the same node of "
                  "the second", path=where, hint="check TRANS / ANGL_NAUT")
    gap = float(distances[np.arange(len(nodes1)), nearest].max(initial=0.0))
    if verif.get("CRITERE", "RELATIF") == "RELATIF":
        with np.errstate(over="ignore", invalid="ignore"):
            scale = float(np.max(np.maximum(np.linalg.norm(x1, axis=1),
                                            np.linalg.norm(x2, axis=1)), initial=0.0))
        if scale == 0.0:
            ctx.error("E-GENE-PAIRING", "the interface nodes are all at the origin: a relative "
                      "check has no scale", path=where, hint="VERIF=_F(CRITERE='ABSOLU')")
        gap /= scale
    precision = float(verif.get("PRECISION", 1.0e-3))
    if not np.isfinite(gap):
        ctx.error("E-GENE-PAIRING", "the interface nodes' positions overflow: their gap "
                  "cannot be measured", path=where, hint="check TRANS and the coordinates")
    if gap > precision:
        ctx.error("E-GENE-PAIRING", f"the interfaces do not face each other: gap {gap:.3g} > "
                  f"PRECISION {precision:g}", path=where,
                  hint="check TRANS / ANGL_NAUT, or VERIF=_F(STOP_ERREUR='NON')")
    return [nodes2[j] for j in nearest]


def _trace(sub: Substructure, interface: Any, nodes: list[int],
           sign: float) -> tuple[np.ndarray, list[tuple[str, ...]]]:
    """§5.4: the oriented trace ± (R T) of the basis on the interface's coupled dofs, and
    the oriented components per node (accumulated over the nodes, quirk 14)."""
    basis = sub.macro.basis
    definition = basis.interface
    rot = six_rotation(sub.rotation)
    rows: list[np.ndarray] = []
    oriented: list[tuple[str, ...]] = []
    accumulated: set[int] = set()
    for node in nodes:
        active = [c for c in active_components(definition, interface, node) if c in _SIX]
        idx = [_SIX.index(c) for c in active]
        weight = np.abs(rot[:, idx]).sum(axis=1) if idx else np.zeros(6)
        accumulated |= {c for c in range(6) if weight[c] > ORIENTED}
        local = np.zeros((6, basis.n_modes))
        for c, name in zip(idx, active, strict=True):
            local[c] = basis.shapes[basis.numbering.index(node, name)]
        turned = rot @ local
        chosen = sorted(accumulated)
        rows += [sign * turned[c] for c in chosen]
        oriented.append(tuple(_SIX[c] for c in chosen))
    return np.asarray(rows).reshape(-1, basis.n_modes), oriented


# ----------------------------------------------------------------------------- NUME_DDL_GENE


def numbering_of(model: GeneralizedModel, method: str, storage: str,
                 ctx: RunContext) -> SubstructureNumbering:
    if method == "INITIAL":
        ctx.error("E-NOT-SUPPORTED", "NUME_DDL_GENE METHODE='INITIAL' is not supported",
                  path="NUME_DDL_GENE / METHODE")
    if method == "ELIMINE":
        return _eliminated(model, ctx)
    owner_of = [max(li.first, li.second) for li in model.liaisons]
    order: list[tuple[str, int, str]] = []
    for s in range(len(model.substructures)):
        owned = [li for li, o in enumerate(owner_of) if o == s]
        order += [("L", li, "a") for li in owned]
        order.append(("S", s, ""))
        order += [("L", li, "b") for li in owned]
    owner: list[int] = []
    local: list[int] = []
    first = [0] * len(model.substructures)
    blocks: list[tuple[int, str, int]] = []
    for kind, index, which in order:
        if kind == "S":
            first[index] = len(owner)
            size = model.substructures[index].macro.size
            owner += [index + 1] * size
            local += list(range(size))
        else:
            block = len(blocks)
            blocks.append((index, which, len(owner)))
            rows = model.liaisons[index].rows
            owner += [-(block + 1)] * rows
            local += list(range(rows))
    ctx.info(f"NUME_DDL_GENE: {len(model.substructures)} sub-structures, "
             f"{len(model.liaisons)} liaisons, {len(owner)} equations "
             f"({sum(1 for o in owner if o > 0)} modal, {sum(1 for o in owner if o < 0)} "
             "Lagrange)", code="I-GENE-NUMBERING")
    return SubstructureNumbering(model=model, owner=np.asarray(owner), local=np.asarray(local),
                                 first=first, blocks=blocks, method="CLASSIQUE",
                                 storage=storage)


def _eliminated(model: GeneralizedModel, ctx: RunContext) -> SubstructureNumbering:
    """§6.2: q* = T y, T the columns of Q (QR of Cᵀ, no pivoting) spanning ker C."""
    stacking: list[int] = []
    for li in model.liaisons:
        for s in (li.first, li.second):
            if s not in stacking:
                stacking.append(s)
    sizes = [model.substructures[s].macro.size for s in stacking]
    slot = {s: int(sum(sizes[:k])) for k, s in enumerate(stacking)}
    nd = int(sum(sizes))
    c = np.zeros((sum(li.rows for li in model.liaisons), nd))
    row = 0
    for li in model.liaisons:
        n1, n2 = li.l1.shape[1], li.l2.shape[1]
        c[row:row + li.rows, slot[li.first]:slot[li.first] + n1] += li.l1
        c[row:row + li.rows, slot[li.second]:slot[li.second] + n2] += li.l2
        row += li.rows
    c[np.abs(c) <= ELIMINATED_ZERO] = 0.0
    ne = c.shape[0]
    padded = np.zeros((nd, max(nd, ne)))
    padded[:, :ne] = c.T
    q, r = scipy.linalg.qr(padded)
    diagonal = np.abs(np.diag(r))[:nd]
    diagonal = np.concatenate([diagonal, np.zeros(max(nd - diagonal.size, 0))])
    tol = diagonal.max(initial=0.0) * nd * 1e-16
    wanted = nd - ne
    chosen = np.flatnonzero(diagonal <= tol)
    while len(chosen) < wanted:
        tol *= 10.0
        chosen = np.flatnonzero(diagonal <= tol)
    t = q[:, chosen]
    m = t.shape[1]
    ctx.info(f"NUME_DDL_GENE ELIMINE: {nd} coordinates, {ne} liaison equations, "
             f"{m} independent unknowns", code="I-GENE-NUMBERING")
    return SubstructureNumbering(model=model, owner=np.ones(m, dtype=np.int64),
                                 local=np.arange(m), first=[0] * len(model.substructures),
                                 blocks=[], method="ELIMINE", storage="PLEIN",
                                 elimination=t, stacking=stacking)


def nume_ddl_gene_on_model(args: dict[str, Any], ctx: RunContext) -> SubstructureNumbering:
    """NUME_DDL_GENE(MODELE_GENE=...): the projection family delegates here."""
    return numbering_of(args["MODELE_GENE"], str(args.get("METHODE", "CLASSIQUE")),
                        str(args.get("STOCKAGE", "LIGN_CIEL")), ctx)


# ----------------------------------------------------------------------------- ASSE_MATR_GENE


def _macro_matrix(macro: MacroElement, option: str, name: str, ctx: RunContext) -> np.ndarray:
    if option == "RIGI_GENE_C":
        return macro.stiffness.astype(np.complex128)
    if option == "RIGI_GENE":
        if np.iscomplexobj(macro.stiffness):
            ctx.error("E-GENE-COMPLEX", f"the macro-element of '{name}' has a complex "
                      "stiffness", path="ASSE_MATR_GENE / OPTION",
                      hint="OPTION='RIGI_GENE_C' assembles it")
        return macro.stiffness
    if option == "MASS_GENE":
        return macro.mass
    if macro.damping is None:
        ctx.error("E-GENE-AMOR", f"the macro-element of '{name}' has no damping",
                  path="ASSE_MATR_GENE / OPTION",
                  hint="MACR_ELEM_DYNA with MATR_AMOR or AMOR_REDUIT")
    return macro.damping


def conditioning(model: GeneralizedModel) -> float:
    """α = max|K̂| over all sub-structures / max|liaison block| (≥ 1 with the −1, 0.5 of
    the Lagrange–Lagrange block), §7.1 (quirk 2)."""
    ssmax = max(float(np.abs(s.macro.stiffness).max(initial=0.0)) for s in model.substructures)
    xmaxbl = max([1.0] + [float(np.abs(m).max(initial=0.0)) for li in model.liaisons
                          for m in (li.l1, li.l2)])
    return ssmax / xmaxbl if xmaxbl > 1e-20 else 1.0


@implements("ASSE_MATR_GENE")
def asse_matr_gene(args: dict[str, Any], ctx: RunContext) -> SubstructuredMatrix:
    numbering = args["NUME_DDL_GENE"]
    if not isinstance(numbering, SubstructureNumbering):
        ctx.error("E-GENE-NUMBERING", "ASSE_MATR_GENE needs a NUME_DDL_GENE built on a "
                  "MODELE_GENE", path="ASSE_MATR_GENE / NUME_DDL_GENE",
                  hint="project on a modal basis with PROJ_MATR_BASE instead")
    option = str(args["OPTION"])
    model = numbering.model
    if numbering.method == "ELIMINE":
        values = _eliminated_matrix(numbering, option, ctx)
        kind = ComplexSubstructuredMatrix if option == "RIGI_GENE_C" else SubstructuredMatrix
        return kind(numbering=numbering, values=values, option=option)
    n = numbering.size
    values = np.zeros((n, n), dtype=np.complex128 if option == "RIGI_GENE_C" else np.float64)
    for s, sub in enumerate(model.substructures):
        block = _macro_matrix(sub.macro, option, sub.name, ctx)
        start = numbering.first[s]
        values[start:start + sub.macro.size, start:start + sub.macro.size] = block
    alpha = 1.0
    if option in ("RIGI_GENE", "RIGI_GENE_C"):
        alpha = conditioning(model)
        ctx.info(f"ASSE_MATR_GENE: Lagrange conditioning α = {alpha:.6g}", code="I-GENE-ALPHA")
        starts = {(li, which): first for li, which, first in numbering.blocks}
        for li_index, li in enumerate(model.liaisons):
            rows = li.rows
            a, b = starts[(li_index, "a")], starts[(li_index, "b")]
            f1, f2 = numbering.first[li.first], numbering.first[li.second]
            n1, n2 = li.l1.shape[1], li.l2.shape[1]
            for start in (a, b):
                values[start:start + rows, f1:f1 + n1] += alpha * li.l1
                values[start:start + rows, f2:f2 + n2] += alpha * li.l2
                values[f1:f1 + n1, start:start + rows] += alpha * li.l1.T
                values[f2:f2 + n2, start:start + rows] += alpha * li.l2.T
                values[start:start + rows, start:start + rows] -= alpha * np.eye(rows)
            values[a:a + rows, b:b + rows] += alpha * np.eye(rows)
            values[b:b + rows, a:a + rows] += alpha * np.eye(rows)
    kind = ComplexSubstructuredMatrix if option == "RIGI_GENE_C" else SubstructuredMatrix
    return kind(numbering=numbering, values=values, option=option, conditioning=alpha)


def _eliminated_matrix(numbering: SubstructureNumbering, option: str,
                       ctx: RunContext) -> np.ndarray:
    """§7.2: Σ_s T_sᵀ Â_s T_s."""
    t = numbering.elimination
    model = numbering.model
    out = np.zeros((t.shape[1], t.shape[1]),
                   dtype=np.complex128 if option == "RIGI_GENE_C" else np.float64)
    row = 0
    for s in numbering.stacking:
        sub = model.substructures[s]
        block = _macro_matrix(sub.macro, option, sub.name, ctx)
        t_s = t[row:row + sub.macro.size]
        out += t_s.T @ block @ t_s
        row += sub.macro.size
    return out


# ----------------------------------------------------------------------------- ASSE_VECT_GENE


@implements("ASSE_VECT_GENE")
def asse_vect_gene(args: dict[str, Any], ctx: RunContext) -> SubstructuredVector:
    numbering = args["NUME_DDL_GENE"]
    if not isinstance(numbering, SubstructureNumbering):
        ctx.error("E-GENE-NUMBERING", "ASSE_VECT_GENE needs a NUME_DDL_GENE built on a "
                  "MODELE_GENE", path="ASSE_VECT_GENE / NUME_DDL_GENE")
    model = numbering.model
    values = np.zeros(numbering.size)
    for i, occurrence in enumerate(args["CHAR_SOUS_STRUC"]):
        where = keyword_path("ASSE_VECT_GENE", "CHAR_SOUS_STRUC", i)
        name = str(occurrence["SOUS_STRUC"])
        s = model.index(name)
        if s is None:
            unknown_name(ctx, "sub-structure", name, [x.name for x in model.substructures],
                         f"{where} / SOUS_STRUC")
        sub = model.substructures[s]
        field: NodalField = occurrence["VECT_ASSE"]
        basis = sub.macro.basis
        if field.numbering is not basis.numbering and field.numbering.dofs != \
                basis.numbering.dofs:
            ctx.error("E-GENE-NUMBERING", f"VECT_ASSE is not on the numbering of the basis "
                      f"of '{name}'", path=f"{where} / VECT_ASSE",
                      hint="assemble the load with the sub-structure's NUME_DDL")
        projected = basis.shapes.T @ np.asarray(field.values, dtype=np.float64)
        if numbering.method == "ELIMINE":
            # quirk 12: the reduced vector is reset for every loaded sub-structure
            stacked = np.zeros(numbering.elimination.shape[0])
            row = 0
            for k in numbering.stacking:
                size = model.substructures[k].macro.size
                if k == s:
                    stacked[row:row + size] = projected
                row += size
            values = numbering.elimination.T @ stacked
        else:
            start = numbering.first[s]
            values[start:start + sub.macro.size] += projected
    return SubstructuredVector(numbering=numbering, values=values)
