"""DEFI_SQUELETTE and REST_SOUS_STRUC: generalized results back on one sub-structure or
on the skeleton (substructuring.md §12–§13).

Every restitution is linear in the generalized vector: U = R q, R the restoration
operator of the target (a sub-structure: its basis vectors at its equations, in its own
frame, quirk 9; the skeleton: those vectors copied to the skeleton nodes and turned by
Rx·Ry·Rz, quirk 8). Modes are restored as R Ψ; a transient (or a harmonic response) on
the model's numbering is restored by REST_GENE_PHYS's own instant (frequency) selection
and interpolation with R as the modal basis, so both commands read them the same way.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import (
    DofNumbering,
    GeneralizedHarmonic,
    GeneralizedTransient,
    ModalBasis,
    Model,
)
from ressort.base.substructures import (
    GeneralizedModel,
    GeneralizedModes,
    Skeleton,
    SubstructureNumbering,
)
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import (
    as_names,
    cell_groups,
    cells_named,
    keyword_path,
    unknown_name,
)
from ressort.commands.substructuring.generalized_model import skeleton_rotation

_SIX = ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")


# ----------------------------------------------------------------------------- DEFI_SQUELETTE


@implements("DEFI_SQUELETTE")
def defi_squelette(args: dict[str, Any], ctx: RunContext) -> Skeleton:
    model: GeneralizedModel = args["MODELE_GENE"]
    chosen: dict[int, list[int]] = {}
    for i, occurrence in enumerate(args["SOUS_STRUC"]):
        where = keyword_path("DEFI_SQUELETTE", "SOUS_STRUC", i)
        name = str(occurrence["NOM"])
        s = model.index(name)
        if s is None:
            ctx.warn("W-SQUEL-NAME", f"sub-structure '{name}' is not in the generalized "
                     "model: ignored", path=f"{where} / NOM")
            continue
        mesh = model.substructures[s].mesh
        if occurrence.get("TOUT") == "OUI":
            cells = list(range(len(mesh.cell_names)))
        else:
            cells = (cells_named(mesh, as_names(occurrence.get("MAILLE")), ctx,
                                 f"{where} / MAILLE")
                     + cell_groups(mesh, as_names(occurrence.get("GROUP_MA")), ctx,
                                   f"{where} / GROUP_MA"))
        chosen[s] = sorted(set(chosen.get(s, [])) | set(cells))
    if not chosen:
        ctx.error("E-SQUEL-EMPTY", "no SOUS_STRUC of the generalized model is named",
                  path="DEFI_SQUELETTE / SOUS_STRUC")
    node_names: list[str] = []
    coords: list[np.ndarray] = []
    cell_names: list[str] = []
    cell_types: list[str] = []
    cell_nodes: list[tuple[int, ...]] = []
    groups_ma: dict[str, list[int]] = {}
    origin: list[tuple[int, int]] = []
    for s in sorted(chosen):  # the generalized model's order, not the occurrences'
        sub = model.substructures[s]
        mesh = sub.mesh
        cells = chosen[s]
        nodes = sorted({n for c in cells for n in mesh.cell_nodes[c]})
        renumber = {}
        for n in nodes:
            renumber[n] = len(node_names)
            node_names.append(f"NO{len(node_names) + 1}")
            coords.append(sub.rotation @ mesh.coords[n] + sub.translation)
            origin.append((s, n))
        members = []
        for c in cells:
            members.append(len(cell_names))
            cell_names.append(f"MA{len(cell_names) + 1}")
            cell_types.append(mesh.cell_types[c])
            cell_nodes.append(tuple(renumber[n] for n in mesh.cell_nodes[c]))
        groups_ma[sub.name] = members
    return Skeleton(node_names=node_names, coords=np.asarray(coords).reshape(-1, 3),
                    cell_names=cell_names, cell_types=cell_types, cell_nodes=cell_nodes,
                    groups_no={}, groups_ma=groups_ma,
                    title="skeleton mesh, classical sub-structuring", model=model,
                    origin=origin)


# ----------------------------------------------------------------------------- operators


def _selection(numbering: SubstructureNumbering, s: int) -> np.ndarray:
    """(n_s × N): sub-structure s's modal coordinates from a generalized vector."""
    size = numbering.model.substructures[s].macro.size
    if numbering.elimination is not None:
        row = 0
        for k in numbering.stacking:
            if k == s:
                return numbering.elimination[row:row + size]
            row += numbering.model.substructures[k].macro.size
    out = np.zeros((size, numbering.size))
    start = numbering.first[s]
    out[:, start:start + size] = np.eye(size)
    return out


def substructure_operator(numbering: SubstructureNumbering, s: int) -> np.ndarray:
    """R of §12.1: Φ_s times the selection of s's coordinates (own frame)."""
    basis = numbering.model.substructures[s].macro.basis
    return basis.shapes @ _selection(numbering, s)


def skeleton_numbering(skeleton: Skeleton) -> DofNumbering:
    """§12.2: each skeleton node with the components of its original node."""
    components: dict[int, tuple[str, ...]] = {}
    dofs: list[tuple[int, str]] = []
    for k, (s, p) in enumerate(skeleton.origin):
        numbering = skeleton.model.substructures[s].numbering
        own = tuple(c for c in _SIX if numbering.index(p, c) is not None)
        components[k] = own
        dofs += [(k, c) for c in own]
    model = Model(mesh=skeleton, elements=[], node_components=components)
    return DofNumbering(model=model, dofs=dofs, blocked=np.zeros(len(dofs), dtype=bool),
                        imposed_values=np.zeros(len(dofs)))


def skeleton_operator(numbering: SubstructureNumbering, skeleton: Skeleton,
                      target: DofNumbering) -> np.ndarray:
    """R of §12.2: values copied from each sub-structure then turned by Rx·Ry·Rz."""
    model = numbering.model
    operators = {s: substructure_operator(numbering, s) for s in {s for s, _ in skeleton.origin}}
    out = np.zeros((len(target.dofs), numbering.size))
    for k, (s, p) in enumerate(skeleton.origin):
        sub = model.substructures[s]
        turn = skeleton_rotation(sub.angles)
        local = np.zeros((6, numbering.size))
        for c, name in enumerate(_SIX):
            dof = sub.numbering.index(p, name)
            if dof is not None:
                local[c] = operators[s][dof]
        turned = np.vstack([turn @ local[:3], turn @ local[3:]])
        for c, name in enumerate(_SIX):
            row = target.index(k, name)
            if row is not None:
                out[row] = turned[c]
    return out


def target_of(numbering: SubstructureNumbering, args: dict[str, Any], ctx: RunContext
              ) -> tuple[DofNumbering, np.ndarray, int | None]:
    """The restored numbering, the operator, and the sub-structure (None: skeleton)."""
    command = "REST_SOUS_STRUC"
    skeleton = args.get("SQUELETTE")
    if skeleton is not None:
        if skeleton.model is not numbering.model:
            ctx.error("E-REST-SQUELETTE", "the skeleton is not of this generalized model",
                      path=f"{command} / SQUELETTE")
        target = skeleton_numbering(skeleton)
        return target, skeleton_operator(numbering, skeleton, target), None
    name = str(args.get("SOUS_STRUC"))
    s = numbering.model.index(name)
    if s is None:
        unknown_name(ctx, "sub-structure", name,
                     [x.name for x in numbering.model.substructures], f"{command} / SOUS_STRUC")
    sub = numbering.model.substructures[s]
    return sub.numbering, substructure_operator(numbering, s), s


# ----------------------------------------------------------------------------- REST_SOUS_STRUC


@implements("REST_SOUS_STRUC")
def rest_sous_struc(args: dict[str, Any], ctx: RunContext) -> Any:
    command = "REST_SOUS_STRUC"
    result = args["RESU_GENE"]
    if isinstance(result, GeneralizedModes):
        return _modes(result, args, ctx)
    if not isinstance(result, GeneralizedTransient | GeneralizedHarmonic):
        ctx.error("E-NOT-SUPPORTED", f"REST_SOUS_STRUC of a {result.type_name} is not "
                  "supported", path=f"{command} / RESU_GENE")
    from ressort.commands.harmonic_results import rest_harmonic
    from ressort.commands.restitution import part_of_numbering, rest_gene_phys

    def restore(kept: dict[str, Any]) -> Any:
        """REST_GENE_PHYS's restitution of the result, harmonic or transient."""
        if isinstance(result, GeneralizedHarmonic):
            return rest_harmonic(kept, ctx, part_of_numbering)
        return rest_gene_phys(_fields(kept), ctx)

    numbering = result.basis.numbering
    if isinstance(numbering, SubstructureNumbering) and \
            not isinstance(result.basis, GeneralizedModes):  # on the model's own numbering
        if args.get("MODE_MECA") is not None:
            ctx.error("E-REST-MODE-MECA", "MODE_MECA is for a transient on the modes of a "
                      "generalized model", path=f"{command} / MODE_MECA")
        target, operator, _ = target_of(numbering, args, ctx)
        # the transient's own vectors are the generalized unknowns: restore with R
        restored = ModalBasis(numbering=target, frequencies=np.zeros(numbering.size),
                              omega2=np.zeros(numbering.size),
                              shapes=operator @ result.basis.shapes,
                              mass_gene=np.zeros(numbering.size),
                              stiffness_gene=np.zeros(numbering.size))
        kept = {k: v for k, v in args.items() if k not in ("NOEUD", "GROUP_NO", "MAILLE",
                                                             "GROUP_MA")}  # quirk 10
        kept["MODE_MECA"] = restored
        return restore(kept)
    if args.get("MODE_MECA") is None:
        ctx.error("E-REST-MODE-MECA", "a result on the modes of a generalized model needs "
                  "MODE_MECA (its modes restored by REST_SOUS_STRUC)",
                  path=f"{command} / MODE_MECA")
    return restore(dict(args))


def _fields(args: dict[str, Any]) -> dict[str, Any]:
    """Only the first NOM_CHAM is restored by the transient branches (§12)."""
    if args.get("TOUT_CHAM") == "OUI":
        args.pop("NOM_CHAM", None)
        return args
    names = args.get("NOM_CHAM")
    if names is not None and not isinstance(names, str):
        args["NOM_CHAM"] = (tuple(names)[0],)
    elif isinstance(names, str):
        args["NOM_CHAM"] = (names,)
    return args


def _modes(modes: GeneralizedModes, args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    """§12.1 / §12.2: the selected generalized modes restored, parameters copied."""
    numbering = modes.numbering
    target, operator, s = target_of(numbering, args, ctx)
    chosen = np.arange(modes.n_modes)
    if args.get("NUME_ORDRE") is not None:
        wanted = np.atleast_1d(np.asarray(args["NUME_ORDRE"], dtype=np.int64))
        bad = [int(w) for w in wanted if not 1 <= w <= modes.n_modes]
        if bad:
            ctx.error("E-REST-ORDER", f"order {bad[0]} is not a mode of the result "
                      f"(1 to {modes.n_modes})", path="REST_SOUS_STRUC / NUME_ORDRE")
        chosen = wanted - 1
    shapes = operator @ modes.shapes[:, chosen]
    sub = None if s is None else numbering.model.substructures[s]
    extra = {"NUME_MODE": np.asarray(modes.extra.get("NUME_MODE", chosen + 1.0))[chosen]}
    return ModalBasis(
        numbering=target, frequencies=modes.frequencies[chosen], omega2=modes.omega2[chosen],
        shapes=shapes, mass_gene=modes.mass_gene[chosen],
        stiffness_gene=modes.stiffness_gene[chosen], normalisation=modes.normalisation,
        stiffness=None if sub is None else sub.macro.basis.stiffness,
        mass=None if sub is None else sub.macro.basis.mass, extra=extra)
