"""CALC_MATR_ELEM, CALC_VECT_ELEM, NUME_DDL, ASSE_MATRICE, ASSE_VECTEUR, ASSEMBLAGE.

Matrices are sparse (CSR) over the full dof numbering (see ``ressort.base.concepts``); blocked dofs
stay in the numbering with their imposed value and are eliminated by the solvers. The
reference code dualises them with Lagrange multipliers instead: the modes and every
physical result are the same.

Decisions where the reference semantics need a translation:

- The blocked dofs of a numbering are those imposed by the loads (CHARGE) attached to
  the elementary matrices given to NUME_DDL; two loads imposing different values on one
  dof keep the last one (warning).
- An assembled load vector (ASSE_VECTEUR) holds the nodal forces only. Nonzero imposed
  values (DDL_IMPO) are not a term of it: they live in ``DofNumbering.imposed_values``,
  where a solver that imposes the dofs reads them (warning when such a load is
  assembled, so that nobody expects them in the vector).
- ASSEMBLAGE: a VECT_ASSE occurrence without its own CHARGE uses the macro's CHARGE.
"""

from __future__ import annotations

import cmath
import math
from typing import Any

import numpy as np
import scipy.sparse

from ressort.base.concepts import (
    COMPONENTS,
    AssembledMatrix,
    CaraElem,
    CharMeca,
    ComplexAssembledMatrix,
    ComplexElementaryMatrices,
    ComplexGeneralizedMatrix,
    DofNumbering,
    ElementaryMatrices,
    ElementaryVectors,
    GeneralizedMatrix,
    MaterialField,
    Model,
    NodalField,
)
from ressort.commands import implements, structure
from ressort.commands import special_matrices as special
from ressort.commands.context import RunContext
from ressort.commands.model import MODELISATIONS, element_matrix, element_nodes
from ressort.commands.selection import (
    as_list,
    keyword_path,
    output_name,
    require_choice,
    store_output,
)

MATRIX_OPTIONS = {"RIGI_MECA": "K", "MASS_MECA": "M", "AMOR_MECA": "A", "MASS_MECA_DIAG": "MD",
                  "MECA_GYRO": "G", "RIGI_GYRO": "KG", "RIGI_MECA_HYST": "KH"}


def _same_model(ctx: RunContext, model: Model, other: Model, what: str, path: str) -> None:
    if other is not model:
        ctx.error("E-MODEL-MISMATCH", f"{what} is defined on another model", path=path,
                  hint="every concept of an assembly must come from the same AFFE_MODELE")


# ----------------------------------------------------------------------------- elementary


def elementary_matrices(option: str, model: Model, cara: CaraElem | None,
                        loads: list[CharMeca], ctx: RunContext, command: str,
                        materials: MaterialField | None = None,
                        rayleigh_stiffness: bool = True) -> ElementaryMatrices:
    """Per element: its dofs and its global-frame matrix of the option's family.

    Discrete elements take their DISCRET matrix (MASS_MECA_DIAG: the same mass matrix,
    as the reference does); beams and bars are computed from their section and material
    (``rayleigh_stiffness``: AMOR_MECA includes AMOR_ALPHA·K).
    """
    family = MATRIX_OPTIONS[require_choice(ctx, option, tuple(MATRIX_OPTIONS),
                                           keyword_path(command, keyword="OPTION"), "OPTION")]
    if cara is not None:
        _same_model(ctx, model, cara.model, "CARA_ELEM", keyword_path(command, "CARA_ELEM"))
    for load in loads:
        _same_model(ctx, model, load.model, f"load {load.name or ''}".strip(),
                    keyword_path(command, "CHARGE"))
    if materials is not None and materials.mesh is not model.mesh:
        ctx.error("E-MODEL-MISMATCH", "CHAM_MATER is defined on another mesh",
                  path=keyword_path(command, "CHAM_MATER"))
    per_element: dict[int, np.ndarray] = {}
    discrete_family = {"MD": "M", "KH": "K"}.get(family, family)
    if family in special.ROTOR_FAMILIES:
        per_element.update(special.discrete_rotor_matrices(model, cara, family))
    for item in (cara.discrets if cara is not None and family not in special.ROTOR_FAMILIES
                 else []):
        if item.cara[0] == discrete_family:
            per_element[item.element] = element_matrix(model, item, cara.angles)
            if family == "KH":
                per_element[item.element] = (1.0 + 1j * item.hysteretic) * \
                    per_element[item.element]
    structural = [i for i, (_, m) in enumerate(model.elements) if m not in structure.DISCRETES]
    structural_family = "K" if family == "KH" else family
    matrices = structure.structural_matrices(model, structural, structural_family, cara,
                                             materials, ctx, command, rayleigh_stiffness)
    if family == "KH":
        eta = special.hysteretic_factors(model, list(matrices), materials)
        matrices = {e: (1.0 + 1j * eta[e]) * m for e, m in matrices.items()}
    per_element.update(matrices)
    dofs, matrices = [], []
    for index, (_, modelisation) in enumerate(model.elements):
        components = MODELISATIONS[modelisation]
        element_dofs = [(n, c) for n in element_nodes(model, index) for c in components]
        size = len(element_dofs)
        dofs.append(element_dofs)
        matrices.append(per_element.get(index, np.zeros((size, size))))
    if family == "KH":
        matrices = [np.asarray(m, dtype=np.complex128) for m in matrices]
        return ComplexElementaryMatrices(option=option, model=model, cara=cara,
                                         loads=list(loads), element_dofs=dofs,
                                         element_matrices=matrices)
    if not per_element and family not in special.ROTOR_FAMILIES:
        ctx.warn("W-MATR-ELEM-ZERO", f"no element has a {option} characteristic: the "
                 "elementary matrices are all zero", path=command,
                 hint="AFFE_CARA_ELEM / DISCRET gives them (K_* stiffness, M_* mass, "
                      "A_* damping)")
    return ElementaryMatrices(option=option, model=model, cara=cara, loads=list(loads),
                              element_dofs=dofs, element_matrices=matrices)


@implements("CALC_MATR_ELEM")
def calc_matr_elem(args: dict[str, Any], ctx: RunContext) -> ElementaryMatrices:
    cara, loads = args.get("CARA_ELEM"), as_list(args.get("CHARGE"))
    if args["OPTION"] == "RIGI_MECA_HYST":  # derived from the given RIGI_MECA's elements
        stiffness: ElementaryMatrices = args["RIGI_MECA"]
        _same_model(ctx, args["MODELE"], stiffness.model, "RIGI_MECA",
                    keyword_path("CALC_MATR_ELEM", keyword="RIGI_MECA"))
        cara, loads = cara or stiffness.cara, loads or stiffness.loads
    return elementary_matrices(args["OPTION"], args["MODELE"], cara,
                               loads, ctx, "CALC_MATR_ELEM",
                               args.get("CHAM_MATER"),
                               rayleigh_stiffness=args.get("RIGI_MECA") is not None)


def elementary_vectors(loads: list[CharMeca], model: Model | None, ctx: RunContext,
                       command: str) -> ElementaryVectors:
    if not loads:
        ctx.error("E-VECT-NO-LOAD", "CHAR_MECA needs at least one load (CHARGE)",
                  path=keyword_path(command, "CHARGE"))
    model = model or loads[0].model
    for load in loads:
        _same_model(ctx, model, load.model, f"load {load.name or ''}".strip(),
                    keyword_path(command, "CHARGE"))
    return ElementaryVectors(option="CHAR_MECA", loads=list(loads), model=model)


@implements("CALC_VECT_ELEM")
def calc_vect_elem(args: dict[str, Any], ctx: RunContext) -> ElementaryVectors:
    require_choice(ctx, args.get("OPTION", "CHAR_MECA"), ("CHAR_MECA",),
                   keyword_path("CALC_VECT_ELEM", keyword="OPTION"), "OPTION")
    return elementary_vectors(as_list(args.get("CHARGE")), args.get("MODELE"), ctx,
                              "CALC_VECT_ELEM")


# ----------------------------------------------------------------------------- numbering


def numbering(model: Model, loads: list[CharMeca], ctx: RunContext,
              command: str) -> DofNumbering:
    """Every dof of the model (node order, COMPONENTS order) and the loads' blocked dofs."""
    dofs = [(node, c) for node in sorted(model.node_components)
            for c in COMPONENTS if c in model.node_components[node]]
    position = {d: i for i, d in enumerate(dofs)}
    blocked = np.zeros(len(dofs), dtype=bool)
    values = np.zeros(len(dofs))
    for load in {id(load): load for load in loads}.values():  # a load given twice: once
        for dof, value in load.imposed.items():
            i = position[dof]
            if blocked[i] and values[i] != value:
                node = model.mesh.node_names[dof[0]]
                ctx.warn("W-DDL-CONFLICT", f"dof {node} {dof[1]} is imposed to {values[i]!r} "
                         f"and to {value!r} by two loads; the last one holds", path=command)
            blocked[i] = True
            values[i] = value
    relations = [(np.array([position[(n, c)] for n, c, _ in terms], dtype=np.int64),
                  np.array([a for _, _, a in terms]), value)
                 for load in {id(load): load for load in loads}.values()
                 for terms, value in load.relations]
    return DofNumbering(model=model, dofs=dofs, blocked=blocked, imposed_values=values,
                        relations=relations)


@implements("NUME_DDL")
def nume_ddl(args: dict[str, Any], ctx: RunContext) -> DofNumbering:
    matrices: list[ElementaryMatrices] = as_list(args.get("MATR_RIGI"))
    if matrices:
        model = matrices[0].model
        for elementary in matrices[1:]:
            _same_model(ctx, model, elementary.model, "MATR_RIGI",
                        keyword_path("NUME_DDL", keyword="MATR_RIGI"))
        loads = [load for elementary in matrices for load in elementary.loads]
    elif args.get("MODELE") is not None:
        model, loads = args["MODELE"], as_list(args.get("CHARGE"))
    else:
        ctx.error("E-NUME-DDL", "NUME_DDL needs MATR_RIGI (or MODELE)", path="NUME_DDL")
    return numbering(model, loads, ctx, "NUME_DDL")


# ----------------------------------------------------------------------------- assembly


def assemble_matrix(elementary: list[ElementaryMatrices], dofs: DofNumbering,
                    ctx: RunContext, command: str) -> AssembledMatrix:
    lookup = {d: i for i, d in enumerate(dofs.dofs)}
    kind = np.complex128 if any(isinstance(item, ComplexElementaryMatrices)
                                for item in elementary) else np.float64
    by_size: dict[int, tuple[list, list]] = {}
    for item in elementary:
        _same_model(ctx, dofs.model, item.model, "MATR_ELEM",
                    keyword_path(command, keyword="MATR_ELEM"))
        for element_dofs, matrix in zip(item.element_dofs, item.element_matrices, strict=True):
            indices, matrices = by_size.setdefault(len(element_dofs), ([], []))
            indices.append([lookup[d] for d in element_dofs])
            matrices.append(matrix)
    rows, columns, entries = [np.zeros(0, dtype=np.int64)], [np.zeros(0, dtype=np.int64)], \
        [np.zeros(0)]
    for size, (indices, matrices) in by_size.items():  # one vectorised block per size
        index = np.asarray(indices, dtype=np.int64).reshape(len(indices), size)
        rows.append(np.repeat(index, size, axis=1).ravel())
        columns.append(np.tile(index, (1, size)).ravel())
        entries.append(np.asarray(matrices, dtype=kind).ravel())
    size = len(dofs.dofs)
    matrix = scipy.sparse.coo_matrix((np.concatenate(entries).astype(kind),
                                      (np.concatenate(rows), np.concatenate(columns))),
                                     shape=(size, size)).tocsr()  # duplicates are summed
    assembled = ComplexAssembledMatrix if kind is np.complex128 else AssembledMatrix
    return assembled(numbering=dofs, sparse=matrix, option=elementary[0].option)


def hysteretic_stiffness(model: Model, cara: CaraElem | None, materials: MaterialField | None,
                         loads: list[CharMeca], dofs: DofNumbering, ctx: RunContext,
                         where: str) -> ComplexAssembledMatrix:
    """The assembled complex stiffness K_h = Σ (1 + iη_e) K_e over ``dofs``: what ASSEMBLAGE
    OPTION='RIGI_MECA_HYST' gives (special_matrices.py), for the harmonic solvers."""
    matrix = assemble_matrix([elementary_matrices("RIGI_MECA_HYST", model, cara, loads, ctx,
                                                  where, materials)], dofs, ctx, where)
    assert isinstance(matrix, ComplexAssembledMatrix)
    return matrix


@implements("ASSE_MATRICE")
def asse_matrice(args: dict[str, Any], ctx: RunContext) -> AssembledMatrix:
    if args.get("CHAR_CINE") is not None:
        ctx.error("E-NOT-SUPPORTED", "CHAR_CINE (kinematic loads) is not supported",
                  path="ASSE_MATRICE / CHAR_CINE", hint="block the dofs with AFFE_CHAR_MECA "
                  "/ DDL_IMPO given to CALC_MATR_ELEM (CHARGE)")
    return assemble_matrix(as_list(args["MATR_ELEM"]), args["NUME_DDL"], ctx, "ASSE_MATRICE")


def assemble_vector(loads: list[CharMeca], dofs: DofNumbering, ctx: RunContext,
                    command: str) -> NodalField:
    values = np.zeros(len(dofs.dofs))
    for load in loads:
        _same_model(ctx, dofs.model, load.model, "the load", keyword_path(command))
        for (node, component), force in load.nodal_forces.items():
            values[dofs.index(node, component)] += force
        if any(v != 0.0 for v in load.imposed.values()):
            which = f"load {load.name}" if load.name else "a load"
            ctx.warn("W-IMPOSED-NOT-IN-VECTOR", f"{which} imposes nonzero dof values: they "
                     "are not part of the assembled vector (the numbering keeps them for the "
                     "solvers)", path=command)
    return NodalField(numbering=dofs, values=values, quantity="DEPL_R")


@implements("ASSE_VECTEUR")
def asse_vecteur(args: dict[str, Any], ctx: RunContext) -> NodalField:
    loads = [load for vectors in as_list(args["VECT_ELEM"]) for load in vectors.loads]
    return assemble_vector(loads, args["NUME_DDL"], ctx, "ASSE_VECTEUR")


@implements("ASSEMBLAGE")
def assemblage(args: dict[str, Any], ctx: RunContext) -> dict[str, Any]:
    model: Model = args["MODELE"]
    cara: CaraElem | None = args.get("CARA_ELEM")
    loads = as_list(args.get("CHARGE"))
    if args.get("CHAR_CINE") is not None:
        ctx.error("E-NOT-SUPPORTED", "CHAR_CINE (kinematic loads) is not supported",
                  path="ASSEMBLAGE / CHAR_CINE")
    produced: dict[str, Any] = {}
    given = args.get("NUME_DDL")
    if isinstance(given, DofNumbering):
        dofs = given
        _same_model(ctx, model, dofs.model, "NUME_DDL", "ASSEMBLAGE / NUME_DDL")
    else:
        dofs = numbering(model, loads, ctx, "ASSEMBLAGE")
        produced[output_name(given, ctx, "ASSEMBLAGE / NUME_DDL")] = dofs
    special.require_stiffness_first(args.get("MATR_ASSE", []), ctx, "ASSEMBLAGE")
    for i, occ in enumerate(args.get("MATR_ASSE", [])):
        where = keyword_path("ASSEMBLAGE", "MATR_ASSE", i)
        elementary = elementary_matrices(occ["OPTION"], model, cara, loads, ctx, where,
                                         args.get("CHAM_MATER"))
        store_output(produced, output_name(occ["MATRICE"], ctx, f"{where} / MATRICE"),
                     assemble_matrix([elementary], dofs, ctx, where), ctx, where)
    for i, occ in enumerate(args.get("VECT_ASSE", [])):
        where = keyword_path("ASSEMBLAGE", "VECT_ASSE", i)
        require_choice(ctx, occ.get("OPTION", "CHAR_MECA"), ("CHAR_MECA",),
                       f"{where} / OPTION", "OPTION")
        own = as_list(occ.get("CHARGE")) or loads
        elementary_vectors(own, model, ctx, where)
        store_output(produced, output_name(occ["VECTEUR"], ctx, f"{where} / VECTEUR"),
                     assemble_vector(own, dofs, ctx, where), ctx, where)
    return produced


@implements("COMB_MATR_ASSE")
def comb_matr_asse(args: dict[str, Any], ctx: RunContext) -> AssembledMatrix:
    """Σ c_i A_i entry by entry (elements.md §6.3). The blocked dofs stay those of the
    numbering: the constraint rows the reference keeps in K − ω²M are the elimination's.

    COMB_R gives a real matrix (a complex input needs PARTIE='REEL' or 'IMAG': its part);
    COMB_C gives a complex one (COEF_C, or COEF_R as a real coefficient)."""
    factor = "COMB_C" if args.get("COMB_C") else "COMB_R"
    terms = args.get(factor, [])
    if not terms:
        ctx.error("E-NOT-SUPPORTED", "only combinations COMB_R and COMB_C are supported",
                  path="COMB_MATR_ASSE")
    first = terms[0]["MATR_ASSE"]
    if isinstance(first, GeneralizedMatrix):
        return _combined_generalized(terms, factor, ctx)
    total = None
    for i, occ in enumerate(terms):
        matrix = occ["MATR_ASSE"]
        where = keyword_path("COMB_MATR_ASSE", factor, i)
        if not isinstance(matrix, AssembledMatrix):
            ctx.error("E-COMB-KIND", "assembled and generalized matrices cannot be mixed",
                      path=f"{where} / MATR_ASSE", hint="combine matrices of one kind")
        if matrix.numbering is not first.numbering and (
                matrix.numbering.dofs != first.numbering.dofs
                or not np.array_equal(matrix.numbering.blocked, first.numbering.blocked)):
            ctx.error("E-COMB-NUMBERING", "the matrices have different dof numberings",
                      path=f"{where} / MATR_ASSE", hint="assemble them with the same NUME_DDL")
        term = _coefficient(occ) * _combined_part(matrix.sparse, occ, factor, ctx, where)
        total = term if total is None else total + term
    if factor == "COMB_C":
        return ComplexAssembledMatrix(numbering=first.numbering,
                                      sparse=total.astype(np.complex128), option="COMB_C")
    return AssembledMatrix(numbering=first.numbering, sparse=total, option="COMB_R")


def _combined_generalized(terms: list[dict[str, Any]], factor: str,
                          ctx: RunContext) -> GeneralizedMatrix:
    """The same sum on matrices projected on one modal basis (dense values)."""
    first: GeneralizedMatrix = terms[0]["MATR_ASSE"]
    total = None
    for i, occ in enumerate(terms):
        matrix = occ["MATR_ASSE"]
        where = keyword_path("COMB_MATR_ASSE", factor, i)
        if not isinstance(matrix, GeneralizedMatrix):
            ctx.error("E-COMB-KIND", "assembled and generalized matrices cannot be mixed",
                      path=f"{where} / MATR_ASSE", hint="combine matrices of one kind")
        if matrix.basis is not first.basis or matrix.values.shape != first.values.shape:
            ctx.error("E-COMB-NUMBERING", "the generalized matrices are not on the same "
                      "modal basis", path=f"{where} / MATR_ASSE",
                      hint="project them with the same NUME_DDL_GENE")
        term = _coefficient(occ) * _combined_part(np.asarray(matrix.values), occ, factor, ctx,
                                                  where)
        total = term if total is None else total + term
    storage = first.storage if all(occ["MATR_ASSE"].storage == first.storage
                                   for occ in terms) else "PLEIN"
    if factor == "COMB_C":
        return ComplexGeneralizedMatrix(basis=first.basis,
                                        values=np.asarray(total, dtype=np.complex128),
                                        storage=storage)
    return GeneralizedMatrix(basis=first.basis, values=np.asarray(total, dtype=np.float64),
                             storage=storage)


def _coefficient(occ: dict[str, Any]) -> complex | float:
    """COEF_R, or COEF_C given as a number or as ('RI', re, im) / ('MP', modulus, °)."""
    if occ.get("COEF_C") is None:
        return float(occ["COEF_R"])
    value = occ["COEF_C"]
    if isinstance(value, tuple | list):
        form, a, b = value
        return complex(float(a), float(b)) if form == "RI" else \
            cmath.rect(float(a), math.radians(float(b)))
    return complex(value)


def _combined_part(values: Any, occ: dict[str, Any], factor: str,
                   ctx: RunContext, where: str) -> Any:
    """The values COMB_R/COMB_C adds (sparse or dense): a complex matrix's PARTIE in
    COMB_R, else the matrix itself."""
    complex_input = np.iscomplexobj(values)
    part = occ.get("PARTIE")
    if factor == "COMB_C" or (not complex_input and part is None):
        return values
    if not complex_input:
        ctx.error("E-COMB-PARTIE", "PARTIE applies to a complex matrix; this one is real",
                  path=f"{where} / PARTIE", hint="remove PARTIE")
    if part is None:
        ctx.error("E-COMB-PARTIE", "COMB_R of a complex matrix needs PARTIE='REEL' or "
                  "'IMAG'", path=f"{where} / MATR_ASSE",
                  hint="PARTIE='REEL' or 'IMAG', or combine it in COMB_C")
    chosen = values.real if part == "REEL" else values.imag
    return chosen.tocsr() if scipy.sparse.issparse(chosen) else chosen
