"""DEFI_BASE_MODALE RITZ (substructuring.md §3.2): the vectors of the first occurrence
(MODE_MECA's first NMAX_MODE each, or a whole BASE_MODALE), then the first NMAX_MODE
vectors of MODE_INTF, typed MODE_STA; no orthonormalisation (ORTHO='NON').

MODE_INTF may also be a mult_elas (CREA_RESU MULT_ELAS, sdnl105c): its fields, order by
order, are static shapes; as every vector of the second occurrence they are MODE_STA,
with FREQ 0 and no generalized mass or stiffness. Each vector is copied onto NUME_REF
dof by dof (node, component); a dof NUME_REF lacks is dropped."""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import LoadCases, ModalBasis
from ressort.base.substructures import ReducedBasis
from ressort.commands.context import RunContext
from ressort.commands.selection import as_list


def ritz_basis(args: dict[str, Any], ctx: RunContext) -> ReducedBasis:
    where = "DEFI_BASE_MODALE / RITZ"
    occurrences = args.get("RITZ") or []
    if not occurrences:
        ctx.error("E-NOT-SUPPORTED", "only CLASSIQUE and RITZ bases are supported",
                  path="DEFI_BASE_MODALE")
    pieces: list[tuple[ModalBasis | LoadCases, int, str]] = []
    for i, occurrence in enumerate(occurrences):
        if occurrence.get("BASE_MODALE") is not None:
            base = occurrence["BASE_MODALE"]
            pieces.append((base, base.n_modes, "KEEP"))
            continue
        sources = occurrence.get("MODE_MECA") or occurrence.get("MODE_INTF")
        sources = as_list(sources) if sources is not None else []
        for source in sources:
            if isinstance(source, LoadCases) and occurrence.get("MODE_MECA") is not None:
                ctx.error("E-BASE-SOURCE", f"{source.name} is a mult_elas: MODE_MECA takes "
                          "modes (mode_meca)", hint="give the static shapes to MODE_INTF",
                          path=f"{where}[{i + 1}] / MODE_MECA")
        counts = occurrence.get("NMAX_MODE")
        counts = [int(c) for c in np.atleast_1d(counts)] if counts is not None else \
            [_size(s) for s in sources]
        if len(counts) == 1:
            counts = counts * len(sources)
        if len(counts) != len(sources):
            ctx.error("E-BASE-NMAX", f"{len(counts)} NMAX_MODE values for {len(sources)} "
                      "bases", path=f"{where}[{i + 1}] / NMAX_MODE")
        kind = "MODE_STA" if i > 0 else "MODE_DYN"
        pieces += [(s, min(c, _size(s)), kind) for s, c in zip(sources, counts, strict=True)]
    if len(pieces) > 1 and args.get("NUME_REF") is None:
        ctx.error("E-BASE-NUME-REF", "a RITZ basis of several sources needs NUME_REF",
                  path="DEFI_BASE_MODALE / NUME_REF")
    numbering = args.get("NUME_REF") or _numbering(pieces[0][0])
    columns, freq, omega2, mgen, kgen, types = [], [], [], [], [], []
    for base, count, kind in pieces:
        static = kind == "MODE_STA" or isinstance(base, LoadCases)
        if isinstance(base, LoadCases):  # static shapes: MODE_STA, FREQ 0 (§3.2)
            vectors = [_copied(f.values[:, None], f.numbering, numbering, ctx, where)
                       for f in base.fields[:count]]
            columns.append(np.hstack(vectors) if vectors else
                           np.zeros((len(numbering.dofs), 0)))
            types += ["MODE_STA"] * count
        else:
            columns.append(_copied(base.shapes[:, :count], base.numbering, numbering, ctx,
                                   where))
            own = getattr(base, "mode_types", ()) or ("MODE_DYN",) * base.n_modes
            types += list(own[:count]) if kind == "KEEP" else [kind] * count
        freq += [0.0] * count if static else list(base.frequencies[:count])
        omega2 += [0.0] * count if static else list(base.omega2[:count])
        mgen += [0.0] * count if static else list(base.mass_gene[:count])
        kgen += [0.0] * count if static else list(base.stiffness_gene[:count])
    first = next((base for base, _, _ in pieces if isinstance(base, ModalBasis)), None)
    if first is None:
        ctx.error("E-BASE-SOURCE", "a RITZ basis starts from modes: the first occurrence "
                  "gives MODE_MECA or BASE_MODALE", path=f"{where}[1]")
    total = len(freq)
    return ReducedBasis(
        numbering=numbering, frequencies=np.asarray(freq), omega2=np.asarray(omega2),
        shapes=np.hstack(columns), mass_gene=np.asarray(mgen), stiffness_gene=np.asarray(kgen),
        normalisation=first.normalisation, stiffness=first.stiffness, mass=first.mass,
        extra={"NUME_MODE": np.arange(1, total + 1, dtype=np.float64)},
        interface=args.get("INTERF_DYNA"), mode_types=tuple(types),
        deformations=tuple("PROPRE" if t == "MODE_DYN" else "STATIQUE" for t in types))


def _size(source: ModalBasis | LoadCases) -> int:
    """The number of vectors a source holds: modes, or orders of a mult_elas."""
    return source.n_orders if isinstance(source, LoadCases) else source.n_modes


def _numbering(source: ModalBasis | LoadCases) -> Any:
    return source.fields[0].numbering if isinstance(source, LoadCases) else source.numbering


def _copied(vectors: np.ndarray, own: Any, numbering: Any, ctx: RunContext,
            where: str) -> np.ndarray:
    """``vectors`` (columns on the numbering ``own``) on ``numbering``, dof by dof
    (§3.2: the vectors keep their values; a dof the reference numbering lacks is
    dropped)."""
    if own is not numbering and own.model.mesh is not numbering.model.mesh:
        ctx.error("E-BASE-NUMBERING", "a vector of the basis is on another mesh than "
                  "NUME_REF", path=where)
    return own.transferred(vectors, numbering)
