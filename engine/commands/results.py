"""EXTR_RESU (some orders and fields of a result, longtail_commands.md §3) and LIRE_RESU.

Orders kept (a mark per stored rank, trap T7):
- no ARCHIVAGE: every order;
- NUME_ORDRE / LIST_ORDRE: order numbers; those the result lacks are dropped silently,
  none found is an error;
- INST / LIST_INST: each value matches the orders whose INST lies within CRITERE /
  PRECISION of it; a value matching none is an error (the reference stopped), several
  are all kept;
- LIST_ARCH: ranks (1-based positions), values ≤ 0 skipped, the list cut at the first
  rank beyond the last order;
- PAS_ARCH: every order — the reference overwrote the given step by 1.
Fields kept: all, those of NOM_CHAM (each must be stored), or all but CHAM_EXCLU.
The orders keep their original numbers and instants; the fields are copied unchanged,
with their numbering (a result on part of the mesh stays on that part).

LIRE_RESU FORMAT='MED', TYPE_RESU='MODE_MECA' (§9): the MED nodal field NOM_CHAM_MED
of the unit's file, one mode per time step (all, or the step numbers NUME_ORDRE), its
frequency the step's time value, as IMPR_RESU writes them. The shapes are numbered by
MATR_RIGI's numbering; dofs the file does not give are 0. The reference leaves the
other modal parameters undefined (§9, UNSURE); Ressort gives MASS_GENE = φᵀMφ and
RIGI_GENE = φᵀKφ from MATR_MASS / MATR_RIGI, so that a basis read back projects as the
one written.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import ModalBasis, PhysicalTransient
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import as_names, as_tuple
from ressort.formats.med_read import MedReadError, read_nodal_steps
from ressort.store.views import read_back

CMD = "EXTR_RESU"


@implements("EXTR_RESU")
def extr_resu(args: dict[str, Any], ctx: RunContext) -> PhysicalTransient:
    source = args["RESULTAT"]
    if not isinstance(source, PhysicalTransient):
        ctx.error("E-NOT-SUPPORTED", f"EXTR_RESU extracts from a dyna_trans here, not a "
                  f"{source.type_name}", path=f"{CMD} / RESULTAT")
    result = read_back(source, ctx.store)
    archive = (args.get("ARCHIVAGE") or [{}])[0]
    rows = kept_rows(np.asarray(result.instants, dtype=np.float64), result.order_numbers,
                     archive, ctx)
    names = _kept_fields(result, archive, ctx)
    outside = set(result.outside)
    instants = np.asarray(result.instants, dtype=np.float64)[rows]
    return PhysicalTransient(
        numbering=result.numbering, instants=instants,
        fields={name: np.asarray(result.field(name))[rows] for name in names},
        outside=tuple(float(t) for t in instants if float(t) in outside),
        orders=np.asarray(result.order_numbers, dtype=np.int64)[rows])


def kept_rows(instants: np.ndarray, orders: np.ndarray, archive: dict[str, Any],
              ctx: RunContext) -> np.ndarray:
    """Rows (sorted) of the stored orders ARCHIVAGE keeps."""
    count = len(orders)
    path = f"{CMD} / ARCHIVAGE"
    if "NUME_ORDRE" in archive or "LIST_ORDRE" in archive:
        wanted = [int(v) for v in as_tuple(archive.get("NUME_ORDRE"))]
        if archive.get("LIST_ORDRE") is not None:
            wanted += [int(v) for v in archive["LIST_ORDRE"].values]
        rows = np.flatnonzero(np.isin(orders, wanted))
        if rows.size == 0:
            ctx.error("E-EXTR-ORDER", "none of the orders asked for is in the result",
                      hint=f"its orders: {int(orders[0])} to {int(orders[-1])}" if count
                      else "the result is empty", path=path)
        return rows
    if "INST" in archive or "LIST_INST" in archive:
        wanted_t = [float(v) for v in as_tuple(archive.get("INST"))]
        if archive.get("LIST_INST") is not None:
            wanted_t += [float(v) for v in archive["LIST_INST"].values]
        precision = float(archive.get("PRECISION", 1.0e-6))
        relative = archive.get("CRITERE", "RELATIF") == "RELATIF"
        chosen: set[int] = set()
        for value in wanted_t:
            limit = precision * abs(value) if relative else precision
            hits = np.flatnonzero(np.abs(instants - value) <= limit)
            if hits.size == 0:
                nearest = float(instants[np.argmin(np.abs(instants - value))]) if count \
                    else None
                ctx.error("E-EXTR-INST", f"no stored instant matches {value!r} within "
                          "PRECISION", hint=f"the nearest is {nearest!r}" if count
                          else "the result is empty", path=f"{path} / INST")
            if hits.size > 1:
                ctx.warn("W-EXTR-INST", f"{hits.size} stored instants match {value!r}: "
                         "all are kept", path=f"{path} / INST")
            chosen.update(int(h) for h in hits)
        return np.asarray(sorted(chosen), dtype=np.int64)
    if archive.get("LIST_ARCH") is not None:
        ranks: list[int] = []
        for rank in (int(v) for v in archive["LIST_ARCH"].values):
            if rank > count:
                break
            if rank > 0:
                ranks.append(rank - 1)
        return np.asarray(sorted(set(ranks)), dtype=np.int64)
    return np.arange(count)  # no ARCHIVAGE, or PAS_ARCH (the reference kept every order)


def _kept_fields(result: PhysicalTransient, archive: dict[str, Any],
                 ctx: RunContext) -> list[str]:
    stored = list(result.fields)
    if archive.get("NOM_CHAM") is not None:
        wanted = as_names(archive["NOM_CHAM"])
        for name in wanted:
            if name not in stored:
                ctx.error("E-EXTR-FIELD", f"{result.name} holds no field {name}",
                          hint=f"its fields: {', '.join(stored)}",
                          path=f"{CMD} / ARCHIVAGE / NOM_CHAM")
        return [name for name in stored if name in wanted]
    dropped = set(as_names(archive.get("CHAM_EXCLU")))
    return [name for name in stored if name not in dropped]


@implements("LIRE_RESU")
def lire_resu(args: dict[str, Any], ctx: RunContext) -> ModalBasis:
    command = "LIRE_RESU"
    stiffness, mass = args.get("MATR_RIGI"), args.get("MATR_MASS")
    if stiffness is None:
        ctx.error("E-LIRE-RESU", "MATR_RIGI is needed: its numbering numbers the modes",
                  path=command)
    numbering = stiffness.numbering
    mesh = args.get("MAILLAGE") or numbering.model.mesh
    if mesh is not numbering.model.mesh:
        ctx.error("E-MESH-MISMATCH", "MAILLAGE is not the mesh of MATR_RIGI's numbering",
                  path=f"{command} / MAILLAGE")
    occurrences = args.get("FORMAT_MED") or []
    if len(occurrences) != 1:
        ctx.error("E-LIRE-RESU", "give one FORMAT_MED occurrence (NOM_CHAM='DEPL' and its "
                  "NOM_CHAM_MED)", path=f"{command} / FORMAT_MED")
    unit = int(args.get("UNITE", 81))
    path = ctx.unit_path(unit, "MED file")
    med_name = str(occurrences[0]["NOM_CHAM_MED"])
    try:
        steps = read_nodal_steps(path, med_name, len(mesh.node_names))
    except MedReadError as exc:
        ctx.error("E-LIRE-RESU", f"cannot read field '{med_name}': {exc}",
                  path=f"{command} / FORMAT_MED")
    if args.get("NUME_ORDRE") is not None:
        wanted = [int(v) for v in as_tuple(args["NUME_ORDRE"])]
        present = {iteration for iteration, *_ in steps}
        missing = [n for n in wanted if n not in present]
        if missing:
            ctx.error("E-LIRE-RESU", f"the file has no step {missing[0]} of '{med_name}'",
                      hint=f"its steps: {sorted(present)}", path=f"{command} / NUME_ORDRE")
        steps = [s for s in steps if s[0] in set(wanted)]
    if not steps:
        ctx.error("E-LIRE-RESU", f"field '{med_name}' has no time step", path=command)
    shapes = np.zeros((len(numbering.dofs), len(steps)))
    for j, (_, _, components, values) in enumerate(steps):
        column = {c: k for k, c in enumerate(components)}
        for row, (node, component) in enumerate(numbering.dofs):
            if component in column:
                shapes[row, j] = values[node, column[component]]
    frequencies = np.asarray([time for _, time, _, _ in steps], dtype=np.float64)
    stiffness_gene = np.einsum("ij,ij->j", shapes, stiffness.sparse @ shapes)
    mass_gene = (np.einsum("ij,ij->j", shapes, mass.sparse @ shapes) if mass is not None
                 else np.full(len(steps), np.nan))
    return ModalBasis(numbering=numbering, frequencies=frequencies,
                      omega2=(2.0 * np.pi * frequencies) ** 2, shapes=shapes,
                      mass_gene=mass_gene, stiffness_gene=stiffness_gene,
                      stiffness=stiffness, mass=mass,
                      extra={"NUME_MODE": np.asarray([s[0] for s in steps], dtype=np.int64)})
