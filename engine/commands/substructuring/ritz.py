"""DEFI_BASE_MODALE RITZ (substructuring.md §3.2): the vectors of the first occurrence
(MODE_MECA's first NMAX_MODE each, or a whole BASE_MODALE), then the first NMAX_MODE
vectors of MODE_INTF, typed MODE_STA; no orthonormalisation (ORTHO='NON')."""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import ModalBasis
from ressort.base.substructures import ReducedBasis
from ressort.commands.context import RunContext
from ressort.commands.selection import as_list


def ritz_basis(args: dict[str, Any], ctx: RunContext) -> ReducedBasis:
    where = "DEFI_BASE_MODALE / RITZ"
    occurrences = args.get("RITZ") or []
    if not occurrences:
        ctx.error("E-NOT-SUPPORTED", "only CLASSIQUE and RITZ bases are supported",
                  path="DEFI_BASE_MODALE")
    pieces: list[tuple[ModalBasis, int, str]] = []
    for i, occurrence in enumerate(occurrences):
        if occurrence.get("BASE_MODALE") is not None:
            base = occurrence["BASE_MODALE"]
            pieces.append((base, base.n_modes, "KEEP"))
            continue
        sources = occurrence.get("MODE_MECA") or occurrence.get("MODE_INTF")
        sources = as_list(sources) if sources is not None else []
        for source in sources:
            if not isinstance(source, ModalBasis):
                ctx.error("E-NOT-SUPPORTED", f"a {type(source).__name__} result (CREA_RESU "
                          "MULT_ELAS) as a source of a RITZ basis is not supported",
                          hint="give MODE_MECA or MODE_INTF a mode_meca result",
                          path=f"{where}[{i + 1}]")
        counts = occurrence.get("NMAX_MODE")
        counts = [int(c) for c in np.atleast_1d(counts)] if counts is not None else \
            [s.n_modes for s in sources]
        if len(counts) == 1:
            counts = counts * len(sources)
        if len(counts) != len(sources):
            ctx.error("E-BASE-NMAX", f"{len(counts)} NMAX_MODE values for {len(sources)} "
                      "bases", path=f"{where}[{i + 1}] / NMAX_MODE")
        kind = "MODE_STA" if i > 0 else "MODE_DYN"
        pieces += [(s, min(c, s.n_modes), kind) for s, c in zip(sources, counts, strict=True)]
    if len(pieces) > 1 and args.get("NUME_REF") is None:
        ctx.error("E-BASE-NUME-REF", "a RITZ basis of several sources needs NUME_REF",
                  path="DEFI_BASE_MODALE / NUME_REF")
    numbering = args.get("NUME_REF") or pieces[0][0].numbering
    columns, freq, omega2, mgen, kgen, types = [], [], [], [], [], []
    for base, count, kind in pieces:
        columns.append(_on_numbering(base, count, numbering, ctx, where))
        static = kind == "MODE_STA"
        own = getattr(base, "mode_types", ()) or ("MODE_DYN",) * base.n_modes
        types += list(own[:count]) if kind == "KEEP" else [kind] * count
        freq += [0.0] * count if static else list(base.frequencies[:count])
        omega2 += [0.0] * count if static else list(base.omega2[:count])
        mgen += [0.0] * count if static else list(base.mass_gene[:count])
        kgen += [0.0] * count if static else list(base.stiffness_gene[:count])
    first = pieces[0][0]
    total = len(freq)
    return ReducedBasis(
        numbering=numbering, frequencies=np.asarray(freq), omega2=np.asarray(omega2),
        shapes=np.hstack(columns), mass_gene=np.asarray(mgen), stiffness_gene=np.asarray(kgen),
        normalisation=first.normalisation, stiffness=first.stiffness, mass=first.mass,
        extra={"NUME_MODE": np.arange(1, total + 1, dtype=np.float64)},
        interface=args.get("INTERF_DYNA"), mode_types=tuple(types),
        deformations=tuple("PROPRE" if t == "MODE_DYN" else "STATIQUE" for t in types))


def _on_numbering(base: ModalBasis, count: int, numbering: Any, ctx: RunContext,
                  where: str) -> np.ndarray:
    """The first ``count`` vectors of ``base`` on ``numbering``, copied dof by dof
    (node, component) when the numberings differ on the same mesh (§3.2: the vectors
    keep their values; a dof the reference numbering lacks is dropped)."""
    if base.numbering is numbering or base.numbering.dofs == numbering.dofs:
        return base.shapes[:, :count]
    if base.numbering.model.mesh is not numbering.model.mesh:
        ctx.error("E-BASE-NUMBERING", f"{base.name} is on another mesh than NUME_REF",
                  path=where)
    out = np.zeros((len(numbering.dofs), count))
    for row, dof in enumerate(base.numbering.dofs):
        target = numbering.index(*dof)
        if target is not None:
            out[target] = base.shapes[row, :count]
    return out
