"""MODE_ITER_SIMULT with MATR_AMOR, or with a complex MATR_RIGI: damped (complex) modes.

The quadratic problem (λ² M + λ C + K) φ = 0 on the free dofs (C = 0 without MATR_AMOR) is
solved through its linearisation, the 2n generalized problem

    [ 0   I ] z = λ [ I  0 ] z,    z = (φ, λφ),
    [ −K −C ]       [ 0  M ]

by dense LAPACK (QZ); the reference's Arnoldi/Lanczos variants find the same eigenvalues.
Reference semantics kept (longtail_nonlinear.md §8.3):

- Refused with MATR_AMOR: CALC_FREQ OPTION='BANDE' and 'PLUS_GRANDE', OPTION='MODE_RIGIDE',
  METHODE='JACOBI', and a zero shift (CENTRE with FREQ = 0) for SORENSEN or APPROCHE
  IMAG/COMPLEXE. A complex K needs METHODE SORENSEN or QZ.
- Kept roots: one of each conjugate pair, Im λ > 0 (with a complex K only those are kept;
  with a real K the conjugate of each is dropped, and real roots of an overdamped mode are
  kept once each); sorted by |λ|. PLUS_PETITE keeps the NMAX_FREQ smallest |λ|, CENTRE the
  NMAX_FREQ nearest |λ| to 2π FREQ (then sorted by |λ|), TOUT all.
- Per mode: FREQ = |Im λ|/2π (not |λ|/2π), AMOR_REDUIT = −Re λ/|λ|, OMEGA2 = (2π FREQ)².
- Shapes on the full numbering (0 on blocked dofs), each divided by its component of largest
  modulus (that component is 1). MASS_GENE = Re φᴴMφ and RIGI_GENE = Re φᴴKφ (informative:
  no deck tests them).
- APPROCHE only matters in this damped branch, and the dense solver makes it moot; a
  MODE_ITER_SIMULT without MATR_AMOR ignores it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.linalg

from ressort.base.concepts import AssembledMatrix, ComplexAssembledMatrix, ComplexModalBasis
from ressort.commands import eigen
from ressort.commands.context import RunContext
from ressort.commands.selection import require_choice

CMD = "MODE_ITER_SIMULT"


def is_quadratic(args: dict[str, Any]) -> bool:
    return args.get("MATR_AMOR") is not None or \
        isinstance(args.get("MATR_RIGI"), ComplexAssembledMatrix)


def damped_modes(args: dict[str, Any], ctx: RunContext) -> ComplexModalBasis:
    stiffness, mass, damping = _matrices(args, ctx)
    settings = (args.get("CALC_FREQ") or [{}])[0]
    option = _check_options(args, settings, isinstance(stiffness, ComplexAssembledMatrix), ctx)
    numbering = stiffness.numbering
    if numbering.relations:
        ctx.error("E-NOT-SUPPORTED", "damped modes with LIAISON_DDL relations are not "
                  "supported", path=CMD, hint="block the dofs with DDL_IMPO instead")
    free = np.flatnonzero(numbering.free)
    if free.size == 0:
        ctx.error("E-MODES-NO-FREE-DOF", "every dof is blocked: there is no mode to compute",
                  path=CMD)
    if 2 * free.size > eigen.DENSE_LIMIT:
        ctx.error("E-NOT-SUPPORTED", f"damped modes of {free.size} free dofs: the dense "
                  f"solver takes at most {eigen.DENSE_LIMIT // 2}", path=CMD)
    k, m = _dense(stiffness, free), _dense(mass, free)
    c = _dense(damping, free) if damping is not None else np.zeros_like(m)
    roots, vectors = quadratic_roots(k, m, c)
    chosen = _select(roots, option, settings, ctx)
    roots, vectors = roots[chosen], vectors[:, chosen]
    shapes = np.zeros((stiffness.sparse.shape[0], len(roots)), dtype=np.complex128)
    shapes[free] = vectors
    shapes = _normalise(shapes)
    frequencies = np.abs(roots.imag) / (2.0 * math.pi)
    moduli = np.abs(roots)
    reduced = -roots.real / np.where(moduli > 0.0, moduli, 1.0)  # a zero root: 0
    ctx.info(f"{CMD}: {len(roots)} damped mode(s)" + (
        f", from {frequencies.min():.6g} to {frequencies.max():.6g} Hz" if len(roots) else ""),
        code="I-MODES")
    full_m = mass.sparse @ shapes
    full_k = stiffness.sparse @ shapes
    return ComplexModalBasis(
        numbering=numbering, frequencies=frequencies, omega2=(2.0 * math.pi * frequencies) ** 2,
        shapes=shapes, mass_gene=np.einsum("ij,ij->j", shapes.conj(), full_m).real,
        stiffness_gene=np.einsum("ij,ij->j", shapes.conj(), full_k).real,
        normalisation="SANS_CMP: LAGR", stiffness=None, mass=mass,
        extra={"NUME_MODE": np.arange(1, len(roots) + 1, dtype=np.float64),
               "AMOR_REDUIT": reduced})


def quadratic_roots(k: np.ndarray, m: np.ndarray,
                    c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Finite roots λ of det(λ²M + λC + K) = 0 and their vectors φ (columns)."""
    n = k.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-k, -c]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), m]])
    values, vectors = scipy.linalg.eig(a, b)
    finite = np.isfinite(values)
    return values[finite], vectors[:n, finite]


def _select(roots: np.ndarray, option: str, settings: dict[str, Any],
            ctx: RunContext) -> np.ndarray:
    """Indices of the kept roots, sorted by |λ| (module doc)."""
    scale = max(float(np.abs(roots).max(initial=0.0)), 1.0)
    upper = np.flatnonzero(roots.imag > 1e-13 * scale)
    real = np.flatnonzero(np.abs(roots.imag) <= 1e-13 * scale)
    candidates = np.concatenate([upper, real])
    candidates = candidates[np.argsort(np.abs(roots[candidates]), kind="stable")]
    if option == "TOUT":
        return candidates
    wanted = int(settings.get("NMAX_FREQ", 10))
    if wanted < 1:
        ctx.error("E-MODES-NMAX", "NMAX_FREQ must be at least 1",
                  path=f"{CMD} / CALC_FREQ / NMAX_FREQ")
    if wanted > len(candidates):
        ctx.warn("W-MODES-NMAX", f"NMAX_FREQ={wanted} but the problem has only "
                 f"{len(candidates)} damped mode(s): all are kept",
                 path=f"{CMD} / CALC_FREQ / NMAX_FREQ")
        return candidates
    if option == "CENTRE":
        shift = 2.0 * math.pi * float(settings["FREQ"])
        near = np.argsort(np.abs(np.abs(roots[candidates]) - shift), kind="stable")[:wanted]
        kept = candidates[near]
        return kept[np.argsort(np.abs(roots[kept]), kind="stable")]
    return candidates[:wanted]


def _check_options(args: dict[str, Any], settings: dict[str, Any], complex_k: bool,
                   ctx: RunContext) -> str:
    where = f"{CMD} / CALC_FREQ"
    option = require_choice(ctx, settings.get("OPTION", "PLUS_PETITE"),
                            ("PLUS_PETITE", "CENTRE", "TOUT", "BANDE", "PLUS_GRANDE"),
                            f"{where} / OPTION", "OPTION")
    method = args.get("METHODE", "SORENSEN")
    if option in ("BANDE", "PLUS_GRANDE"):
        ctx.error("E-QUAD-OPTION", f"CALC_FREQ OPTION='{option}' is not available for damped "
                  "(quadratic) modes", path=f"{where} / OPTION",
                  hint="OPTION='CENTRE' (with FREQ) or 'PLUS_PETITE'")
    if args.get("OPTION", "SANS") == "MODE_RIGIDE":
        ctx.error("E-QUAD-OPTION", "OPTION='MODE_RIGIDE' is not available for damped modes",
                  path=f"{CMD} / OPTION", hint="remove OPTION")
    if method == "JACOBI":
        ctx.error("E-QUAD-METHOD", "METHODE='JACOBI' cannot solve a quadratic eigenproblem",
                  path=f"{CMD} / METHODE", hint="METHODE='SORENSEN', 'TRI_DIAG' or 'QZ'")
    if complex_k and method not in ("SORENSEN", "QZ"):
        ctx.error("E-QUAD-METHOD", f"a complex MATR_RIGI needs METHODE='SORENSEN' or 'QZ', not "
                  f"'{method}'", path=f"{CMD} / METHODE", hint="METHODE='SORENSEN'")
    approach = settings.get("APPROCHE", "REEL")
    if option == "CENTRE" and float(settings.get("FREQ", 0.0)) == 0.0 and (
            method == "SORENSEN" or approach in ("IMAG", "COMPLEXE")):
        ctx.error("E-QUAD-SHIFT", "a damped mode search needs a non-zero shift: CENTRE with "
                  "FREQ=0", path=f"{where} / FREQ", hint="give FREQ > 0")
    return option


def _matrices(args: dict[str, Any], ctx: RunContext) -> tuple[AssembledMatrix, AssembledMatrix,
                                                              AssembledMatrix | None]:
    stiffness, mass, damping = (args.get(k) for k in ("MATR_RIGI", "MATR_MASS", "MATR_AMOR"))
    for what, matrix in (("MATR_RIGI", stiffness), ("MATR_MASS", mass), ("MATR_AMOR", damping)):
        if matrix is None and what == "MATR_AMOR":
            continue
        if not isinstance(matrix, AssembledMatrix):
            ctx.error("E-NOT-SUPPORTED", f"damped modes need {what} as an assembled matrix on "
                      "physical dofs (generalized quadratic problems are not supported)",
                      path=f"{CMD} / {what}")
        if what != "MATR_RIGI" and isinstance(matrix, ComplexAssembledMatrix):
            ctx.error("E-NOT-SUPPORTED", f"{what} must be real", path=f"{CMD} / {what}")
        if matrix.sparse.nnz and not np.isfinite(matrix.sparse.data).all():
            ctx.error("E-MATRIX-NOT-FINITE", f"{what} holds infinite or NaN terms",
                      path=f"{CMD} / {what}")
        if matrix.numbering.dofs != stiffness.numbering.dofs:
            ctx.error("E-MODES-NUMBERING", f"{what} and MATR_RIGI have different numberings",
                      path=CMD, hint="assemble them with the same NUME_DDL")
    return stiffness, mass, damping


def _dense(matrix: AssembledMatrix, free: np.ndarray) -> np.ndarray:
    return matrix.sparse[free][:, free].toarray()


def _normalise(shapes: np.ndarray) -> np.ndarray:
    """Each mode divided by its (first) component of largest modulus."""
    out = shapes.copy()
    for j in range(shapes.shape[1]):
        magnitude = np.abs(shapes[:, j])
        if magnitude.max(initial=0.0) > 0.0:
            out[:, j] /= shapes[int(np.flatnonzero(magnitude >= magnitude.max()
                                                   * (1.0 - 1e-10))[0]), j]
    return out
