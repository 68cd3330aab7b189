"""DYNA_VIBRA / DYNA_TRAN_MODAL directly on a generalized model's matrices (§10).

The transient does not fork: this module turns the assembled generalized matrices into
the mass, stiffness and damping the ordinary full-matrix path integrates, Lagrange
unknowns included (quirk 1 of §17). The reference computes the acceleration as
a = D · M_tmp⁻¹ · D · r with M_tmp = M + (mmax/kmax) K_lag and D = mmax on the Lagrange
equations, 1 elsewhere (10.4–10.5); giving the schemes the mass D⁻¹ M_tmp D⁻¹ yields the
same acceleration. The step is limited by the pulsations of the sub-structures' dynamic
modes only (10.3).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import GeneralizedMatrix, ModalBasis
from ressort.base.substructures import SubstructuredMatrix, SubstructureNumbering
from ressort.commands.context import RunContext
from ressort.commands.transient_time import GENERALIZED_PULSATIONS

SCHEMES = ("EULER", "ADAPT_ORDRE1", "ADAPT_ORDRE2", "RUNGE_KUTTA_54", "RUNGE_KUTTA_32")
REFUSED = ("ETAT_INIT", "CHOC", "RELA_EFFO_DEPL", "RELA_EFFO_VITE", "AMOR_MODAL",
           "AMOR_REDUIT", "FLAMBAGE", "ANTI_SISM")


def stored_maximum(values: np.ndarray) -> float:
    """The signed maximum over the stored (upper-triangle) terms, starting from 0."""
    return max(0.0, float(np.triu(values).max(initial=0.0)))


def augmented(mass: np.ndarray, stiffness: np.ndarray, damping: np.ndarray | None,
              lagrange: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """(D⁻¹ M_tmp D⁻¹, C_tmp) of §10.4 for the Lagrange mask ``lagrange``."""
    mmax, kmax = stored_maximum(mass), stored_maximum(stiffness)
    touched = lagrange[:, None] | lagrange[None, :]
    k_lag = np.where(touched, stiffness, 0.0)
    coef = mmax / kmax if kmax > 0.0 else 0.0
    m_tmp = mass + coef * k_lag
    d = np.where(lagrange, mmax if mmax > 0.0 else 1.0, 1.0)
    m_eff = m_tmp / np.outer(d, d)
    c_tmp = None
    if damping is not None:
        cmax = stored_maximum(damping)
        c_tmp = damping + (cmax / kmax if kmax > 0.0 else 0.0) * k_lag
    return m_eff, c_tmp


def pulsations(mass: np.ndarray, stiffness: np.ndarray,
               numbering: SubstructureNumbering) -> np.ndarray:
    """10.3: √|k/m| on each sub-structure's dynamic modes, 0 on static and Lagrange ones.

    (The reference's misaligned indexing beyond two sub-structures, quirk 13, affects
    only this time-step check; it is not reproduced.)"""
    omega = np.zeros(numbering.size)
    if numbering.method == "ELIMINE":
        return omega
    for s, sub in enumerate(numbering.model.substructures):
        types = sub.macro.basis.mode_types
        for j, kind in enumerate(types):
            if kind != "MODE_DYN":
                continue
            e = numbering.first[s] + j
            if mass[e, e] != 0.0:
                omega[e] = np.sqrt(abs(stiffness[e, e] / mass[e, e]))
    return omega


def numbering_basis(mass: SubstructuredMatrix, stiffness: SubstructuredMatrix) -> ModalBasis:
    """The basis a result on a generalized model's own numbering is written on: one unit
    vector per equation (Lagrange ones included), so that its generalized fields are the
    model's unknowns themselves."""
    n = mass.numbering.size
    return ModalBasis(numbering=mass.numbering, frequencies=np.zeros(n), omega2=np.zeros(n),
                      shapes=np.eye(n), mass_gene=np.diag(mass.values).copy(),
                      stiffness_gene=np.diag(stiffness.values).copy())


def prepare(args: dict[str, Any], ctx: RunContext, scheme: str) -> dict[str, Any]:
    """The transient's keywords with the matrices the ordinary path integrates, and the
    pulsations that limit its step (under ``GENERALIZED_PULSATIONS``)."""
    command = ctx.current_command
    mass: SubstructuredMatrix = args["MATR_MASS"]
    stiffness = args["MATR_RIGI"]
    if scheme not in SCHEMES:
        ctx.error("E-GENE-SCHEME", f"{scheme} does not run on a generalized model's "
                  "numbering", path=f"{command} / SCHEMA_TEMPS / SCHEMA",
                  hint="EULER, ADAPT_ORDRE1/2 or RUNGE_KUTTA_54/32; or project on the "
                       "model's modes (MODE_ITER_SIMULT + PROJ_BASE)")
    for keyword in REFUSED:
        if args.get(keyword):
            ctx.error("E-GENE-KEYWORD", f"{keyword} is not allowed on a generalized model's "
                      "numbering", path=f"{command} / {keyword}",
                      hint="project on the model's modes (MODE_ITER_SIMULT + PROJ_BASE)")
    numbering = mass.numbering
    if np.iscomplexobj(stiffness.values):
        ctx.error("E-NOT-SUPPORTED", "a complex generalized stiffness (RIGI_GENE_C) has no "
                  "transient", path=f"{command} / MATR_RIGI")
    for keyword in ("MATR_RIGI", "MATR_AMOR"):
        other = args.get(keyword)
        if other is not None and (not isinstance(other, SubstructuredMatrix)
                                  or other.numbering is not numbering):
            ctx.error("E-DYNA-SHAPE", f"{keyword} is not assembled on the numbering of "
                      "MATR_MASS", path=f"{command} / {keyword}")
    for i, excitation in enumerate(args.get("EXCIT", [])):
        vector = excitation.get("VECT_ASSE_GENE")
        if vector is not None and getattr(vector, "numbering", None) is not numbering:
            ctx.error("E-DYNA-SHAPE", "the load is not on the numbering of MATR_MASS",
                      path=f"{command} / EXCIT[{i + 1}] / VECT_ASSE_GENE")
    lagrange = ~numbering.modal
    damping = args.get("MATR_AMOR")
    m_eff, c_tmp = augmented(mass.values, stiffness.values,
                             None if damping is None else damping.values, lagrange)
    basis = numbering_basis(mass, stiffness)
    prepared = dict(args)
    prepared["MATR_MASS"] = GeneralizedMatrix(basis=basis, values=m_eff, storage="PLEIN")
    prepared["MATR_RIGI"] = GeneralizedMatrix(basis=basis, values=stiffness.values,
                                              storage="PLEIN")
    if c_tmp is not None:
        prepared["MATR_AMOR"] = GeneralizedMatrix(basis=basis, values=c_tmp, storage="PLEIN")
    prepared[GENERALIZED_PULSATIONS] = pulsations(mass.values, stiffness.values, numbering)
    return prepared
