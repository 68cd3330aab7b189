"""Projection on a modal basis: NUME_DDL_GENE, PROJ_MATR_BASE, PROJ_VECT_BASE, PROJ_BASE.

The older MACRO_PROJ_BASE(PROFIL=...) arrives here as PROJ_BASE(STOCKAGE=...), its old
default 'DIAG' written out, through the dialect rule ``macro-proj-base``.

- Matrices: Φᵀ A Φ. With STOCKAGE='DIAG' only the diagonal is kept; the dropped
  off-diagonal terms are measured and a warning names the largest |Gij| / √|Gii Gjj|
  when it exceeds 1e-8 (e.g. a non-proportional damping matrix).
- Vectors: TYPE_VECT='FORC' (default) gives Φᵀ F. 'DEPL' / 'VITE' / 'ACCE' give the
  coordinates y of the plain Euclidean least-squares fit Φ y ≈ u, i.e. (ΦᵀΦ) y = Φᵀ u —
  not mass-weighted: this is what the reference code does, and it differs from the
  mass-weighted fit as soon as the masses are not uniform (spec, commands.md). The
  relative residual ‖u − Φy‖ / ‖u‖ is reported (info) when it is not negligible.
- A field on another layout of the same mesh is read dof by dof (node, component);
  values on dofs the basis does not have are dropped with a warning.
- NB_VECT keeps the first NB_VECT modes of the basis.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import (
    AssembledMatrix,
    ComplexGeneralizedMatrix,
    GeneralizedMatrix,
    GeneralizedNumbering,
    GeneralizedVector,
    ModalBasis,
    NodalField,
)
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.selection import keyword_path, output_name, require_choice, store_output

VECTOR_KINDS = ("FORC", "DEPL", "VITE", "ACCE")
DIAGONAL_SLACK = 1e-8
RESIDUAL_NOTE = 1e-10


def _basis(basis: Any, ctx: RunContext, path: str) -> ModalBasis:
    if not isinstance(basis, ModalBasis):
        ctx.error("E-NOT-SUPPORTED", "BASE must be a mode_meca (MODE_ITER_SIMULT)", path=path)
    return basis


def generalized_numbering(basis: ModalBasis, storage: str, count: int | None,
                          ctx: RunContext, path: str) -> GeneralizedNumbering:
    require_choice(ctx, storage, ("DIAG", "PLEIN"), f"{path} / STOCKAGE", "STOCKAGE")
    if count is not None and count < 1:
        ctx.error("E-PROJ-NB-VECT", "NB_VECT must be at least 1", path=f"{path} / NB_VECT")
    if count is not None and count < basis.n_modes:
        basis = ModalBasis(
            numbering=basis.numbering, frequencies=basis.frequencies[:count],
            omega2=basis.omega2[:count], shapes=basis.shapes[:, :count],
            mass_gene=basis.mass_gene[:count], stiffness_gene=basis.stiffness_gene[:count],
            normalisation=basis.normalisation, stiffness=basis.stiffness, mass=basis.mass)
    return GeneralizedNumbering(basis=basis, storage=storage)


def project_matrix(matrix: Any, numbering: GeneralizedNumbering, ctx: RunContext,
                   path: str) -> GeneralizedMatrix:
    if not isinstance(matrix, AssembledMatrix):
        ctx.error("E-NOT-SUPPORTED", "only assembled matrices on physical dofs (MATR_ASSE) "
                  "are projected", path=path)
    basis = numbering.basis
    if matrix.numbering.model.mesh is not basis.numbering.model.mesh:
        ctx.error("E-PROJ-NUMBERING", "the matrix and the basis are on different meshes",
                  path=path, hint="assemble on the mesh of the modes")
    # a matrix on another numbering of the mesh: each vector copied onto it dof by dof,
    # as the reference does (a dof of the matrix the basis lacks counts as 0)
    phi = basis.numbering.transferred(basis.shapes, matrix.numbering)
    full = phi.T @ (matrix.sparse @ phi)
    values = full
    if numbering.storage == "DIAG":
        values = np.diag(np.diag(full))
        _check_dropped(full, ctx, path)
    # a complex matrix (RIGI_MECA_HYST, COMB_C) projects on the real modes as Φᵀ A Φ
    kind = ComplexGeneralizedMatrix if np.iscomplexobj(full) else GeneralizedMatrix
    return kind(basis=basis, values=values, storage=numbering.storage)


def _check_dropped(full: np.ndarray, ctx: RunContext, path: str) -> None:
    diagonal = np.abs(np.diag(full))
    scale = np.sqrt(np.outer(diagonal, diagonal))
    scale = np.where(scale > 0.0, scale, max(diagonal.max(initial=0.0), 1e-300))
    ratio = np.abs(full - np.diag(np.diag(full))) / scale
    worst = ratio.max(initial=0.0)
    if worst > DIAGONAL_SLACK:
        i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        ctx.warn("W-PROJ-DIAG", f"STOCKAGE='DIAG' drops off-diagonal terms up to "
                 f"{worst:.3g} of the diagonal (modes {i + 1} and {j + 1})", path=path,
                 hint="STOCKAGE='PLEIN' keeps them")


def _physical(field: NodalField, basis: ModalBasis, ctx: RunContext, path: str) -> np.ndarray:
    """The field's values on the basis' numbering (dof by dof when the layouts differ)."""
    target = basis.numbering
    values = np.asarray(field.values)
    dtype = np.complex128 if np.iscomplexobj(values) else np.float64  # NOEU_DEPL_C: Φᵀ F_c
    if field.numbering is target or field.numbering.dofs == target.dofs:
        return np.asarray(values, dtype=dtype)
    if field.numbering.model.mesh is not target.model.mesh:
        ctx.error("E-PROJ-NUMBERING", "the vector lives on another mesh than the basis",
                  path=path)
    values = np.asarray(field.values, dtype=dtype)
    out = field.numbering.transferred(values, target)
    missing = [row for row, dof in enumerate(field.numbering.dofs) if target.index(*dof) is None]
    lost = float(np.abs(values[missing]).max(initial=0.0))
    if lost > 0.0:
        ctx.warn("W-PROJ-DROPPED", f"the vector has values (up to {lost:.3g}) on dofs the "
                 "basis does not have; they are dropped", path=path)
    return out


def project_vector(field: Any, kind: str, numbering: GeneralizedNumbering, ctx: RunContext,
                   path: str) -> GeneralizedVector:
    require_choice(ctx, kind, VECTOR_KINDS, f"{path} / TYPE_VECT", "TYPE_VECT")
    if not isinstance(field, NodalField):
        ctx.error("E-NOT-SUPPORTED", "only nodal fields (VECT_ASSE) are projected", path=path)
    basis = numbering.basis
    u = _physical(field, basis, ctx, path)
    phi = basis.shapes
    if kind == "FORC":
        return GeneralizedVector(basis=basis, values=phi.T @ u, kind=kind)
    coordinates, *_ = np.linalg.lstsq(phi.T @ phi, phi.T @ u, rcond=None)
    size = np.linalg.norm(u)
    residual = np.linalg.norm(u - phi @ coordinates) / size if size > 0.0 else 0.0
    if residual > RESIDUAL_NOTE:
        ctx.info(f"{path}: the {kind} vector is not in the span of the basis; the "
                 f"least-squares fit leaves a relative residual {residual:.3g}",
                 code="I-PROJ-RESIDUAL")
    return GeneralizedVector(basis=basis, values=coordinates, kind=kind)


def _model_matrix(given: Any, numbering: GeneralizedNumbering, ctx: RunContext,
                  path: str) -> GeneralizedMatrix:
    """MATR_ASSE_GENE: a generalized model's matrix projected on its modes (mode_gene);
    any other generalized matrix is not projected again."""
    from ressort.base.substructures import SubstructuredMatrix
    from ressort.commands.substructuring.gene_modes import project_model_matrix

    if not isinstance(given, SubstructuredMatrix):
        ctx.error("E-NOT-SUPPORTED", "projecting a generalized matrix is supported only for "
                  "a generalized model's (ASSE_MATR_GENE)", path=path)
    return project_model_matrix(given, numbering, ctx, path)


def _model_vector(given: Any, numbering: GeneralizedNumbering, ctx: RunContext,
                  path: str) -> GeneralizedVector:
    """VECT_ASSE_GENE: a generalized model's vector projected on its modes."""
    from ressort.base.substructures import SubstructuredVector
    from ressort.commands.substructuring.gene_modes import project_model_vector

    if not isinstance(given, SubstructuredVector):
        ctx.error("E-NOT-SUPPORTED", "projecting a generalized vector is supported only for "
                  "a generalized model's (ASSE_VECT_GENE)", path=path)
    return project_model_vector(given, numbering, ctx, path)


def _check_base(base: Any, numbering: GeneralizedNumbering, ctx: RunContext,
                path: str) -> None:
    if base is None or base is numbering.basis:
        return
    count = numbering.basis.n_modes
    if (base.numbering is not numbering.basis.numbering or base.n_modes < count
            or not np.array_equal(base.shapes[:, :count], numbering.basis.shapes)):
        ctx.error("E-PROJ-BASE", "BASE is not the basis of NUME_DDL_GENE", path=path)


# ----------------------------------------------------------------------------- commands


@implements("NUME_DDL_GENE")
def nume_ddl_gene(args: dict[str, Any], ctx: RunContext) -> Any:
    if args.get("MODELE_GENE") is not None:
        from ressort.commands.substructuring.generalized_model import nume_ddl_gene_on_model

        return nume_ddl_gene_on_model(args, ctx)
    basis = _basis(args.get("BASE"), ctx, "NUME_DDL_GENE / BASE")
    return generalized_numbering(basis, args.get("STOCKAGE", "PLEIN"), args.get("NB_VECT"),
                                 ctx, "NUME_DDL_GENE")


@implements("PROJ_MATR_BASE")
def proj_matr_base(args: dict[str, Any], ctx: RunContext) -> GeneralizedMatrix:
    numbering: GeneralizedNumbering = args["NUME_DDL_GENE"]
    _check_base(args.get("BASE"), numbering, ctx, "PROJ_MATR_BASE / BASE")
    if args.get("MATR_ASSE_GENE") is not None:
        return _model_matrix(args["MATR_ASSE_GENE"], numbering, ctx,
                             "PROJ_MATR_BASE / MATR_ASSE_GENE")
    return project_matrix(args.get("MATR_ASSE"), numbering, ctx, "PROJ_MATR_BASE / MATR_ASSE")


@implements("PROJ_VECT_BASE")
def proj_vect_base(args: dict[str, Any], ctx: RunContext) -> GeneralizedVector:
    numbering: GeneralizedNumbering = args["NUME_DDL_GENE"]
    _check_base(args.get("BASE"), numbering, ctx, "PROJ_VECT_BASE / BASE")
    if args.get("VECT_ASSE_GENE") is not None:
        return _model_vector(args["VECT_ASSE_GENE"], numbering, ctx,
                             "PROJ_VECT_BASE / VECT_ASSE_GENE")
    return project_vector(args.get("VECT_ASSE"), args.get("TYPE_VECT", "FORC"), numbering,
                          ctx, "PROJ_VECT_BASE / VECT_ASSE")


@implements("PROJ_BASE")
def proj_base(args: dict[str, Any], ctx: RunContext) -> dict[str, Any]:
    """Project every MATR_ASSE_GENE / VECT_ASSE_GENE occurrence; outputs named by CO()."""
    command = "PROJ_BASE"
    basis = _basis(args.get("BASE"), ctx, f"{command} / BASE")
    storage = args.get("STOCKAGE", "PLEIN")
    produced: dict[str, Any] = {}
    given = args.get("NUME_DDL_GENE")
    if isinstance(given, GeneralizedNumbering):
        numbering = given
        _check_base(basis, numbering, ctx, f"{command} / BASE")
        if numbering.storage != storage and args.get("STOCKAGE") is not None:
            ctx.warn("W-PROJ-STORAGE", f"NUME_DDL_GENE has STOCKAGE='{numbering.storage}'; "
                     "it holds over STOCKAGE", path=f"{command} / STOCKAGE")
    else:
        numbering = generalized_numbering(basis, storage, args.get("NB_VECT"), ctx, command)
        if given is not None:
            produced[output_name(given, ctx, f"{command} / NUME_DDL_GENE")] = numbering
    for i, occ in enumerate(args.get("MATR_ASSE_GENE", [])):
        where = keyword_path(command, "MATR_ASSE_GENE", i)
        if occ.get("MATR_ASSE_GENE") is not None:
            matrix = _model_matrix(occ["MATR_ASSE_GENE"], numbering, ctx,
                                   f"{where} / MATR_ASSE_GENE")
        else:
            matrix = project_matrix(occ.get("MATR_ASSE"), numbering, ctx,
                                    f"{where} / MATR_ASSE")
        store_output(produced, output_name(occ["MATRICE"], ctx, f"{where} / MATRICE"),
                     matrix, ctx, where)
    for i, occ in enumerate(args.get("VECT_ASSE_GENE", [])):
        where = keyword_path(command, "VECT_ASSE_GENE", i)
        if occ.get("VECT_ASSE_GENE") is not None:
            vector = _model_vector(occ["VECT_ASSE_GENE"], numbering, ctx,
                                   f"{where} / VECT_ASSE_GENE")
        else:
            vector = project_vector(occ.get("VECT_ASSE"), occ.get("TYPE_VECT", "FORC"),
                                    numbering, ctx, f"{where} / VECT_ASSE")
        store_output(produced, output_name(occ["VECTEUR"], ctx, f"{where} / VECTEUR"), vector,
                     ctx, where)
    return produced
