"""DYNA_VIBRA(TYPE_CALCUL='HARM') on the physical or the generalized basis (the
reference's DYNA_LINE_HARM; seismic_phys_harm.md §3.1–§3.4).

At each frequency f (ω² = f²(2π)², the sign of f kept):

    Z(f) = K − ω² M + i ω C        (K real or complex: RIGI_MECA_HYST, COMB_MATR_ASSE COMB_C)
    F(f) = Σ_j μ_j(f) V_j,   μ_j = g_j(f) · exp(i PHAS_DEG_j π/180) · ω^PUIS_PULS_j
    DEPL = Z⁻¹ F,  VITE = i ω DEPL,  ACCE = −ω² DEPL

On the physical basis Z is sparse, factorised once per frequency with the blocked dofs
eliminated (``ressort.numerics.linear.constrained``); on the generalized basis it is a
small dense matrix — on a generalized model's own numbering (ASSE_MATR_GENE) the full
one, the liaisons' Lagrange multipliers solved with the sub-structures' coordinates.
AMOR_MODAL (generalized matrices only) adds C_ii = 2 ξ_i sqrt(|K_ii M_ii|).

Decisions where the spec is silent: an imposed (DDL_IMPO) value of a CHARGE excitation
moves with that excitation's μ(f), as its Dirichlet vector does in the reference; with
VECT_ASSE excitations the numbering's imposed values move with the first one's μ(f).
"""

from __future__ import annotations

import cmath
import math
from typing import Any

import numpy as np
import scipy.sparse

from ressort.base.concepts import (
    AssembledMatrix,
    ComplexFunction,
    DofNumbering,
    GeneralizedHarmonic,
    GeneralizedMatrix,
    GeneralizedVector,
    NodalField,
    PhysicalHarmonic,
)
from ressort.base.substructures import SubstructuredMatrix, SubstructuredVector
from ressort.commands.context import RunContext
from ressort.commands.functions import tabulate
from ressort.commands.physical_transient import charge_vector, check_numbering
from ressort.commands.selection import as_list
from ressort.commands.substructuring.gene_transient import numbering_basis
from ressort.commands.transient_time import reduced_damping
from ressort.functions.evaluate import evaluate_tabulated
from ressort.numerics.linear.constrained import ConstrainedSolver, Constraints, SingularSystem

FIELDS = ("DEPL", "VITE", "ACCE")
TWO_PI = 2.0 * math.pi
#: Z(f) is refused as singular when its smallest LU pivot is below this fraction of the
#: largest: exactly at an undamped resonance the matrix is singular up to rounding only
PIVOT_RATIO = 1e-14


def _path(ctx: RunContext, *parts: str) -> str:
    return " / ".join((ctx.current_command, *parts))


def frequencies(args: dict[str, Any]) -> np.ndarray:
    if "LIST_FREQ" in args:
        return np.asarray(args["LIST_FREQ"].values, dtype=np.float64)
    return np.atleast_1d(np.asarray(args["FREQ"], dtype=np.float64))


def omega_squared(f: float) -> float:
    """f²(2π)² with the sign of f (§3.2)."""
    return math.copysign(f * f * TWO_PI * TWO_PI, f)


def complex_coefficient(value: Any) -> complex:
    """COEF_MULT_C: a complex number, or ('RI', re, im) / ('MP', modulus, degrees)."""
    if isinstance(value, tuple | list):
        form, a, b = value
        return complex(float(a), float(b)) if str(form) == "RI" else \
            cmath.rect(float(a), math.radians(float(b)))
    return complex(value)


def _function_value(function: Any, f: float, ctx: RunContext) -> complex:
    if isinstance(function, ComplexFunction):
        ordinates = np.asarray(function.ordinates, dtype=np.complex128)
        parts = [evaluate_tabulated(f, function.abscissae, part, function.interpolation,
                                    function.left, function.right, function.name,
                                    function.parameter) for part in (ordinates.real,
                                                                     ordinates.imag)]
        return complex(float(parts[0]), float(parts[1]))
    return complex(float(tabulate(function, np.asarray([f]), ctx)[0]))


def multiplier(occurrence: dict[str, Any], f: float, ctx: RunContext) -> complex:
    """μ(f) of one EXCIT occurrence (§3.3)."""
    if "FONC_MULT" in occurrence:
        g = _function_value(occurrence["FONC_MULT"], f, ctx)
    elif "FONC_MULT_C" in occurrence:
        g = _function_value(occurrence["FONC_MULT_C"], f, ctx)
    elif "COEF_MULT_C" in occurrence:
        g = complex_coefficient(occurrence["COEF_MULT_C"])
    else:
        g = complex(float(occurrence.get("COEF_MULT", 1.0)))
    phase = float(occurrence.get("PHAS_DEG", 0.0))
    power = int(occurrence.get("PUIS_PULS", 0))
    mu = g * cmath.exp(1j * phase * math.pi / 180.0)
    if power:
        mu *= (TWO_PI * f) ** power
    return mu


def requested_fields(args: dict[str, Any]) -> tuple[str, ...]:
    """NOM_CHAM, else DEPL, VITE and ACCE (TOUT_CHAM changes nothing, §3.1)."""
    names = as_list(args.get("NOM_CHAM"))
    return tuple(str(n) for n in names) if names else FIELDS


def _derived(name: str, depl: np.ndarray, f: float) -> np.ndarray:
    if name == "DEPL":
        return depl
    if name == "VITE":
        return 1j * TWO_PI * f * depl
    return -omega_squared(f) * depl


def harmonic_response(args: dict[str, Any], ctx: RunContext) -> Any:
    mass = args["MATR_MASS"]
    if isinstance(mass, GeneralizedMatrix | SubstructuredMatrix):
        return _generalized(args, ctx)
    return _physical(args, ctx)


def _reused(args: dict[str, Any], ctx: RunContext, kind: type) -> Any:
    previous = args.get("RESULTAT")
    if previous is None:
        return None
    if not isinstance(previous, kind) or previous.name != ctx.call.target:
        ctx.error("E-HARM-REUSE", "RESULTAT names the harmonic result being continued: "
                  "write R = DYNA_VIBRA(reuse=R, RESULTAT=R, ...)",
                  path=_path(ctx, "RESULTAT"))
    return previous


def _appended(previous: Any, freqs: np.ndarray, fields: dict[str, np.ndarray]
              ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    if previous is None:
        return freqs, fields
    merged = {}
    for name, values in fields.items():
        if name not in previous.fields:
            continue
        merged[name] = np.concatenate([previous.fields[name], values])
    return np.concatenate([previous.frequencies, freqs]), merged


# ----------------------------------------------------------------------------- physical


def _physical(args: dict[str, Any], ctx: RunContext) -> PhysicalHarmonic:
    mass: AssembledMatrix = args["MATR_MASS"]
    stiffness = args["MATR_RIGI"]
    damping = args.get("MATR_AMOR")
    numbering: DofNumbering = mass.numbering
    for keyword, matrix in (("MATR_RIGI", stiffness), ("MATR_AMOR", damping)):
        if matrix is None:
            continue
        if not isinstance(matrix, AssembledMatrix):
            ctx.error("E-HARM-KIND", f"{keyword} is generalized and MATR_MASS is assembled",
                      path=_path(ctx, keyword), hint="give matrices of one kind")
        check_numbering(ctx, numbering, matrix.numbering, keyword)
    if np.iscomplexobj(mass.sparse.data):
        ctx.error("E-HARM-COMPLEX-MASS", "MATR_MASS must be real", path=_path(ctx, "MATR_MASS"))
    if args.get("AMOR_MODAL"):
        ctx.error("E-HARM-AMOR-MODAL", "AMOR_MODAL applies to generalized matrices only (the "
                  "reference refuses it on assembled ones)", path=_path(ctx, "AMOR_MODAL"),
                  hint="give MATR_AMOR, or project on a modal basis (BASE_CALCUL='GENE')")
    occurrences = args.get("EXCIT") or []
    n = len(numbering.dofs)
    vectors = np.zeros((n, len(occurrences)), dtype=np.complex128)
    imposed = np.zeros((n, len(occurrences)))
    kinds = {"CHARGE" if "CHARGE" in o else "VECT_ASSE" for o in occurrences}
    if len(kinds) > 1:
        ctx.error("E-HARM-EXCIT-MIX", "EXCIT mixes VECT_ASSE and CHARGE occurrences",
                  path=_path(ctx, "EXCIT"), hint="give every load one way")
    for i, occ in enumerate(occurrences):
        where = f"EXCIT[{i + 1}]"
        if "VECT_ASSE_GENE" in occ:
            ctx.error("E-HARM-KIND", "VECT_ASSE_GENE goes with generalized matrices",
                      path=_path(ctx, where, "VECT_ASSE_GENE"), hint="give VECT_ASSE")
        if "CHARGE" in occ:
            if args.get("MODELE") is None:
                ctx.error("E-DYNA-MODELE", "an EXCIT by CHARGE needs MODELE",
                          path=_path(ctx, where, "CHARGE"), hint="give MODELE=...")
            vectors[:, i], imposed[:, i] = charge_vector(as_list(occ["CHARGE"]), numbering,
                                                         ctx, args)
        else:
            field: NodalField = occ["VECT_ASSE"]
            check_numbering(ctx, numbering, field.numbering, f"{where} / VECT_ASSE")
            vectors[:, i] = field.values
            if i == 0:
                imposed[:, i] = np.where(numbering.blocked, numbering.imposed_values, 0.0)
    previous = _reused(args, ctx, PhysicalHarmonic)
    constraints = Constraints.of(n, numbering.blocked, numbering.relations)
    freqs = frequencies(args)
    names = requested_fields(args)
    out = {name: np.zeros((freqs.size, n), dtype=np.complex128) for name in names}
    k, m = stiffness.sparse.tocsr(), mass.sparse.tocsr()
    c = damping.sparse.tocsr() if damping is not None else None
    for row, f in enumerate(freqs.tolist()):
        ctx.stop_if_interrupted()
        z = k - omega_squared(f) * m
        if c is not None:
            z = z + (1j * TWO_PI * f) * c
        mu = np.asarray([multiplier(o, f, ctx) for o in occurrences], dtype=np.complex128)
        rhs = vectors @ mu if occurrences else np.zeros(n, dtype=np.complex128)
        fixed = imposed @ mu if imposed.any() else None
        try:
            depl = ConstrainedSolver(scipy.sparse.csr_matrix(z, dtype=np.complex128),
                                     constraints, PIVOT_RATIO).solve(rhs, fixed,
                                                        complex(mu[0]) if mu.size else 1.0)
        except SingularSystem:
            ctx.error("E-HARM-SINGULAR", f"the dynamic matrix K − ω²M + iωC is singular at "
                      f"FREQ = {f:.10g} (a resonance of an undamped system?)",
                      path=_path(ctx, "LIST_FREQ" if "LIST_FREQ" in args else "FREQ"),
                      hint="add damping, or leave out that frequency")
        for name in names:
            out[name][row] = _derived(name, depl, f)
    all_freqs, fields = _appended(previous, freqs, out)
    return PhysicalHarmonic(numbering=numbering, frequencies=all_freqs, fields=fields)


# ----------------------------------------------------------------------------- generalized


def _generalized(args: dict[str, Any], ctx: RunContext) -> GeneralizedHarmonic:
    mass = args["MATR_MASS"]
    stiffness = args["MATR_RIGI"]
    damping = args.get("MATR_AMOR")
    # on a generalized model's own numbering (ASSE_MATR_GENE) the unknowns are the
    # sub-structures' coordinates and the liaisons' Lagrange multipliers, solved together
    on_model = isinstance(mass, SubstructuredMatrix)
    kind = SubstructuredMatrix if on_model else GeneralizedMatrix
    basis = numbering_basis(mass, stiffness) if on_model else mass.basis
    size = np.asarray(mass.values).shape[0]
    matrices = {}
    for keyword, matrix in (("MATR_MASS", mass), ("MATR_RIGI", stiffness),
                            ("MATR_AMOR", damping)):
        if matrix is None:
            continue
        if not isinstance(matrix, kind):
            mixed = isinstance(matrix, GeneralizedMatrix | SubstructuredMatrix)
            ctx.error("E-HARM-KIND", f"{keyword} and MATR_MASS are not on the same "
                      "generalized numbering" if mixed else
                      f"{keyword} is assembled and MATR_MASS is generalized",
                      path=_path(ctx, keyword), hint="give matrices of one kind")
        if on_model and matrix.numbering is not mass.numbering:
            ctx.error("E-HARM-SHAPE", f"{keyword} is not assembled on the numbering of "
                      "MATR_MASS", path=_path(ctx, keyword))
        values = np.asarray(matrix.values)
        if values.ndim == 1:
            values = np.diag(values)
        if values.shape != (size, size):
            ctx.error("E-HARM-SHAPE", f"{keyword} is {values.shape[0]}×{values.shape[1]}, "
                      f"MATR_MASS {size}×{size}", path=_path(ctx, keyword),
                      hint="project every matrix on the same basis")
        matrices[keyword] = values
    m, k = matrices["MATR_MASS"], matrices["MATR_RIGI"]
    c = matrices.get("MATR_AMOR")
    ratios = reduced_damping(args, size, ctx)
    if ratios is not None:  # §3.2: C_ii = 2 ξ_i sqrt(|K_ii M_ii|)
        c = np.diag(2.0 * ratios * np.sqrt(np.abs(np.diag(k) * np.diag(m))))
    occurrences = args.get("EXCIT") or []
    vectors = np.zeros((size, len(occurrences)), dtype=np.complex128)
    for i, occ in enumerate(occurrences):
        where = f"EXCIT[{i + 1}]"
        vector = occ.get("VECT_ASSE_GENE")
        if on_model and not (isinstance(vector, SubstructuredVector)
                             and vector.numbering is mass.numbering):
            ctx.error("E-HARM-SHAPE", "the load is not on the numbering of MATR_MASS",
                      path=_path(ctx, where, "VECT_ASSE_GENE"),
                      hint="assemble it with ASSE_VECT_GENE on that NUME_DDL_GENE")
        if not isinstance(vector, GeneralizedVector | SubstructuredVector):
            ctx.error("E-HARM-KIND", "generalized matrices take VECT_ASSE_GENE loads",
                      path=_path(ctx, where), hint="project the load with PROJ_BASE")
        values = np.asarray(vector.values)
        if values.shape != (size,):
            ctx.error("E-HARM-SHAPE", f"the load has {values.size} components, the matrices "
                      f"{size}", path=_path(ctx, where, "VECT_ASSE_GENE"))
        vectors[:, i] = values
    previous = _reused(args, ctx, GeneralizedHarmonic)
    freqs = frequencies(args)
    names = requested_fields(args)
    out = {name: np.zeros((freqs.size, size), dtype=np.complex128) for name in names}
    for row, f in enumerate(freqs.tolist()):
        z = k - omega_squared(f) * m
        if c is not None:
            z = z + (1j * TWO_PI * f) * c
        mu = np.asarray([multiplier(o, f, ctx) for o in occurrences], dtype=np.complex128)
        rhs = vectors @ mu if occurrences else np.zeros(size, dtype=np.complex128)
        try:
            z = np.asarray(z, dtype=np.complex128)
            if np.linalg.cond(z) * PIVOT_RATIO > 1.0:
                raise np.linalg.LinAlgError("ill-conditioned")
            depl = np.linalg.solve(z, rhs)
        except np.linalg.LinAlgError:
            ctx.error("E-HARM-SINGULAR", f"the generalized dynamic matrix is singular at "
                      f"FREQ = {f:.10g}", hint="add damping, or leave out that frequency",
                      path=_path(ctx, "LIST_FREQ" if "LIST_FREQ" in args else "FREQ"))
        for name in names:
            out[name][row] = _derived(name, depl, f)
    all_freqs, fields = _appended(previous, freqs, out)
    return GeneralizedHarmonic(basis=basis, frequencies=all_freqs, fields=fields)
