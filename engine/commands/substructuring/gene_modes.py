"""Eigenmodes of an assembled generalized model (mode_gene) and the projection of its
matrices and vectors on them (substructuring.md §9).

The reference solves the N×N problem with its Lagrange rows; its finite eigenpairs are
those of K̂, M̂ restricted to ker C (C q = 0 the liaison conditions), which is what is
solved here (dense: the generalized problems are small). Each mode is then completed
with its Lagrange multipliers (λ_a = λ_b, from the modal rows by least squares) and
normalised to +1 on its component of largest magnitude over the modal equations (§9.1).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.linalg

from ressort.base.concepts import GeneralizedMatrix, GeneralizedNumbering, GeneralizedVector
from ressort.base.substructures import (
    GeneralizedModes,
    SubstructuredMatrix,
    SubstructuredVector,
    SubstructureNumbering,
)
from ressort.commands import eigen
from ressort.commands.context import RunContext

CMD = "MODE_ITER_SIMULT"


def constraint_rows(numbering: SubstructureNumbering) -> np.ndarray:
    """C over the modal equations (in their numbering order): one row per liaison row."""
    modal = np.flatnonzero(numbering.modal)
    column = {int(e): j for j, e in enumerate(modal)}
    model = numbering.model
    rows = []
    for li in model.liaisons:
        block = np.zeros((li.rows, modal.size))
        for s, matrix in ((li.first, li.l1), (li.second, li.l2)):
            start = numbering.first[s]
            for j in range(matrix.shape[1]):
                block[:, column[start + j]] += matrix[:, j]
        rows.append(block)
    return np.vstack(rows) if rows else np.zeros((0, modal.size))


def reduced_pencil(stiffness: SubstructuredMatrix, mass: SubstructuredMatrix
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Tᵀ K̂ T, Tᵀ M̂ T, T) with T an orthonormal basis of ker C over the modal
    equations: the constrained problem whose eigenpairs are the model's (§9.1)."""
    numbering = stiffness.numbering
    modal = np.flatnonzero(numbering.modal)
    k = stiffness.values[np.ix_(modal, modal)]
    m = mass.values[np.ix_(modal, modal)]
    if numbering.method == "ELIMINE":
        t = np.eye(modal.size)
    else:
        t = scipy.linalg.null_space(constraint_rows(numbering))
    kr, mr = t.T @ k @ t, t.T @ m @ t
    return 0.5 * (kr + kr.T), 0.5 * (mr + mr.T), t


def generalized_modes(args: dict[str, Any], ctx: RunContext, *, select: Callable[..., Any],
                      pivots: Callable[[np.ndarray], np.ndarray],
                      command: str = CMD) -> GeneralizedModes:
    """MODE_ITER_SIMULT (and MODE_ITER_INV) on ASSE_MATR_GENE matrices. ``select`` and
    ``pivots`` are the modal family's mode selection (CALC_FREQ) and normalisation
    pivots, handed over by MODE_ITER_SIMULT so that both paths choose alike."""

    stiffness, mass = args["MATR_RIGI"], args["MATR_MASS"]
    if not isinstance(mass, SubstructuredMatrix) or mass.numbering is not stiffness.numbering:
        ctx.error("E-MODES-NUMBERING", "MATR_RIGI and MATR_MASS must be assembled on the "
                  "same generalized numbering", path=f"{CMD} / MATR_MASS")
    if args.get("MATR_AMOR") is not None:
        ctx.error("E-NOT-SUPPORTED", "quadratic (damped) modes are not supported",
                  path=f"{CMD} / MATR_AMOR")
    if np.iscomplexobj(stiffness.values):
        ctx.error("E-NOT-SUPPORTED", "complex modes of a generalized model (RIGI_GENE_C) are "
                  "not supported", path=f"{command} / MATR_RIGI")
    numbering: SubstructureNumbering = stiffness.numbering
    modal = np.flatnonzero(numbering.modal)
    kr, mr, t = reduced_pencil(stiffness, mass)
    omega2, vectors, chosen = _chosen(kr, mr, args, ctx, command, select)
    coordinates = _normalised(t @ vectors, pivots)
    shapes = np.zeros((numbering.size, len(chosen)))
    shapes[modal] = coordinates
    _multipliers(stiffness.values, mass.values, shapes, omega2, numbering)
    return _modes(numbering, omega2, shapes, stiffness.values, mass.values, chosen, ctx,
                  f"{command}: {len(omega2)} mode(s) of the generalized model")


def projected_modes(args: dict[str, Any], ctx: RunContext, *, select: Callable[..., Any],
                    pivots: Callable[[np.ndarray], np.ndarray],
                    command: str = CMD) -> GeneralizedModes:
    """MODE_ITER_SIMULT (and MODE_ITER_INV) on matrices projected on a modal basis
    (PROJ_MATR_BASE, or their COMB_MATR_ASSE, sdnl105c): a mode_gene whose vectors are
    coordinates on that basis — every eigenpair of the dense problem, chosen by
    CALC_FREQ, each normalised to +1 on its component of largest magnitude (the basis
    numbering has no Lagrange unknown). REST_GENE_PHYS turns them into physical modes."""
    stiffness, mass = args["MATR_RIGI"], args["MATR_MASS"]
    if not isinstance(mass, GeneralizedMatrix) or mass.basis is not stiffness.basis:
        ctx.error("E-MODES-NUMBERING", "MATR_RIGI and MATR_MASS must be projected on the "
                  "same modal basis", path=f"{command} / MATR_MASS")
    if args.get("MATR_AMOR") is not None:
        ctx.error("E-NOT-SUPPORTED", "quadratic (damped) modes are not supported",
                  path=f"{command} / MATR_AMOR")
    if np.iscomplexobj(stiffness.values) or np.iscomplexobj(mass.values):
        ctx.error("E-NOT-SUPPORTED", "complex generalized matrices have no real modes",
                  path=f"{command} / MATR_RIGI")
    k = 0.5 * (stiffness.values + stiffness.values.T)
    m = 0.5 * (mass.values + mass.values.T)
    omega2, vectors, chosen = _chosen(k, m, args, ctx, command, select)
    numbering = GeneralizedNumbering(basis=stiffness.basis, storage=stiffness.storage)
    return _modes(numbering, omega2, _normalised(vectors, pivots), k, m, chosen, ctx,
                  f"{command}: {len(omega2)} mode(s) of the projected matrices")


def _chosen(k: np.ndarray, m: np.ndarray, args: dict[str, Any], ctx: RunContext,
            command: str, select: Callable[..., Any]
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ω², vectors, indices) of the modes CALC_FREQ chooses among every eigenpair of the
    dense problem: MODE_ITER_SIMULT's selection, or MODE_ITER_INV's."""
    settings = (args.get("CALC_FREQ") or [{}])[0]
    spectrum = eigen.dense_spectrum(k, m, ctx, command)
    if command == CMD:
        chosen = select(spectrum.omega2, settings, args, ctx, spectrum.available)
    else:
        chosen = _inverse_iteration_choice(spectrum.omega2, settings, ctx, command)
    return spectrum.omega2[chosen], spectrum.vectors[:, chosen], chosen


def _normalised(vectors: np.ndarray, pivots: Callable[[np.ndarray], np.ndarray]
                ) -> np.ndarray:
    """Each vector divided by its component of largest magnitude (§9.1)."""
    largest = pivots(vectors)
    return vectors / np.where(largest == 0.0, 1.0, largest)


def _modes(numbering: Any, omega2: np.ndarray, shapes: np.ndarray, k: np.ndarray,
           m: np.ndarray, chosen: np.ndarray, ctx: RunContext, what: str) -> GeneralizedModes:
    frequencies = np.sign(omega2) * np.sqrt(np.abs(omega2)) / (2.0 * np.pi)
    if len(omega2):
        ctx.info(f"{what}, from {frequencies.min():.6g} to {frequencies.max():.6g} Hz",
                 code="I-MODES")
    return GeneralizedModes(
        numbering=numbering, frequencies=frequencies, omega2=omega2, shapes=shapes,
        mass_gene=np.einsum("ij,ij->j", shapes, m @ shapes),
        stiffness_gene=np.einsum("ij,ij->j", shapes, k @ shapes),
        normalisation="SANS_CMP: LAGR",
        extra={"NUME_MODE": (np.asarray(chosen) + 1).astype(np.float64)})


def _inverse_iteration_choice(omega2: np.ndarray, settings: dict[str, Any], ctx: RunContext,
                              command: str) -> np.ndarray:
    """MODE_ITER_INV: the mode nearest each FREQ (PROCHE), or every mode between the
    lowest and the highest FREQ (AJUSTE, SEPARE)."""
    wanted = np.atleast_1d(np.asarray(settings.get("FREQ", ()), dtype=np.float64))
    if wanted.size == 0:
        ctx.error("E-MODES-FREQ", "MODE_ITER_INV needs CALC_FREQ / FREQ",
                  path=f"{command} / CALC_FREQ / FREQ")
    frequency = np.sign(omega2) * np.sqrt(np.abs(omega2)) / (2.0 * np.pi)
    if settings.get("OPTION", "AJUSTE") == "PROCHE":
        return np.asarray(sorted({int(np.argmin(np.abs(frequency - f))) for f in wanted}))
    low, high = wanted.min(), wanted.max()
    return np.flatnonzero((frequency >= low * (1 - 1e-10)) & (frequency <= high * (1 + 1e-10)))


def _multipliers(k: np.ndarray, m: np.ndarray, shapes: np.ndarray, omega2: np.ndarray,
                 numbering: SubstructureNumbering) -> None:
    """Fill the Lagrange entries: both blocks of a liaison hold the same λ, which makes
    the modal rows hold, K_mm q + K_ml λ = ω² M_mm q (least squares)."""
    if not numbering.blocks:
        return
    modal = np.flatnonzero(numbering.modal)
    by_liaison: dict[int, list[int]] = {}
    for li, _which, first in numbering.blocks:
        by_liaison.setdefault(li, []).append(first)
    columns, targets = [], []
    for li, firsts in sorted(by_liaison.items()):
        rows = numbering.model.liaisons[li].rows
        coupling = sum(k[np.ix_(modal, np.arange(f, f + rows))] for f in firsts)
        columns.append(coupling)
        targets.append([np.arange(f, f + rows) for f in firsts])
    a = np.hstack(columns)
    for j in range(shapes.shape[1]):
        q = shapes[modal, j]
        residual = omega2[j] * (m[np.ix_(modal, modal)] @ q) - k[np.ix_(modal, modal)] @ q
        lam, *_ = np.linalg.lstsq(a, residual, rcond=None)
        offset = 0
        for equations in targets:
            size = len(equations[0])
            for eq in equations:
                shapes[eq, j] = lam[offset:offset + size]
            offset += size


def zero_lagrange(modes: Any) -> np.ndarray:
    """Ψ with its Lagrange entries set to 0 (§9.2)."""
    shapes = np.array(modes.shapes, dtype=np.float64)
    numbering = modes.numbering
    if isinstance(numbering, SubstructureNumbering):
        shapes[~numbering.modal] = 0.0
    return shapes


def project_model_matrix(matrix: SubstructuredMatrix, numbering: GeneralizedNumbering,
                         ctx: RunContext, path: str) -> GeneralizedMatrix:
    """P = Ψᵀ A Ψ over the modal equations (PROJ_MATR_BASE MATR_ASSE_GENE)."""
    basis = numbering.basis
    if basis.numbering is not matrix.numbering:
        ctx.error("E-PROJ-NUMBERING", "the matrix is not on the numbering of the modes",
                  path=path, hint="project on the modes of this generalized model")
    psi = zero_lagrange(basis)
    full = psi.T @ matrix.values @ psi
    values = np.diag(np.diag(full)) if numbering.storage == "DIAG" else full
    return GeneralizedMatrix(basis=basis, values=values, storage=numbering.storage)


def project_model_vector(vector: SubstructuredVector, numbering: GeneralizedNumbering,
                         ctx: RunContext, path: str) -> GeneralizedVector:
    """P = Ψᵀ F (PROJ_VECT_BASE VECT_ASSE_GENE)."""
    basis = numbering.basis
    if basis.numbering is not vector.numbering:
        ctx.error("E-PROJ-NUMBERING", "the vector is not on the numbering of the modes",
                  path=path, hint="project on the modes of this generalized model")
    return GeneralizedVector(basis=basis, values=zero_lagrange(basis).T @ vector.values,
                             kind=vector.kind)
