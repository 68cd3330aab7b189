"""Concepts: the typed objects that deck commands produce and consume.

A concept is plain data (numpy arrays, names, references to other concepts). Commands
create them; the results store writes them through ``to_store``; TEST_RESU reads them
back through the store. ``type_name`` is the type the catalog speaks of (``mode_meca``…).

Dof convention: a ``DofNumbering`` lists every dof of the model as (node index,
component name) in node order, components in ``COMPONENTS`` order; blocked dofs stay
in the numbering (flag ``blocked``) so fields always have the full layout. Assembled
matrices are dense over that numbering; solvers work on the free subset.
"""

from __future__ import annotations

from dataclasses import field
from typing import Any, ClassVar

import numpy as np

from ressort.base.records import record

COMPONENTS = ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")
TRANSLATIONS = COMPONENTS[:3]


@record(frozen=True)
class Stored:
    """What a concept writes to the results store: scalar/str attributes and arrays.

    ``arrays`` values are numpy arrays (strings as lists of str); ``links`` name other
    concepts this one refers to (by attribute name → concept name, filled by the store).
    """

    attrs: dict[str, Any] = field(default_factory=dict)
    arrays: dict[str, Any] = field(default_factory=dict)


class Concept:
    """Base of all concepts. ``name`` is the deck name, set by the interpreter."""

    type_name: ClassVar[str] = "concept"
    name: str = ""
    title_lines: tuple[str, ...] = ()  # TITRE of the producing command, when it had one

    def to_store(self) -> Stored:
        return Stored()


# ----------------------------------------------------------------------------- mesh & model


@record
class Mesh(Concept):
    type_name: ClassVar[str] = "maillage"
    node_names: list[str]
    coords: np.ndarray  # (n_nodes, 3)
    cell_names: list[str]
    cell_types: list[str]  # 'POI1', 'SEG2', ...
    cell_nodes: list[tuple[int, ...]]  # node indices of each cell
    groups_no: dict[str, list[int]] = field(default_factory=dict)  # name → node indices
    groups_ma: dict[str, list[int]] = field(default_factory=dict)  # name → cell indices
    title: str = ""

    def node_index(self, name: str) -> int:
        return self._node_lookup()[name]

    def cell_index(self, name: str) -> int:
        return self._cell_lookup()[name]

    def _node_lookup(self) -> dict[str, int]:
        lookup = self.__dict__.get("_nodes")
        if lookup is None or len(lookup) != len(self.node_names):
            lookup = {n: i for i, n in enumerate(self.node_names)}
            self.__dict__["_nodes"] = lookup
        return lookup

    def _cell_lookup(self) -> dict[str, int]:
        lookup = self.__dict__.get("_cells")
        if lookup is None or len(lookup) != len(self.cell_names):
            lookup = {n: i for i, n in enumerate(self.cell_names)}
            self.__dict__["_cells"] = lookup
        return lookup

    def to_store(self) -> Stored:
        return Stored(
            attrs={"title": self.title},
            arrays={
                "node_names": list(self.node_names),
                "coords": self.coords,
                "cell_names": list(self.cell_names),
                "cell_types": list(self.cell_types),
                "cell_nodes": _ragged(self.cell_nodes),
                "groups_no": {k: np.asarray(v, dtype=np.int64) for k, v in self.groups_no.items()},
                "groups_ma": {k: np.asarray(v, dtype=np.int64) for k, v in self.groups_ma.items()},
            },
        )


@record
class Model(Concept):
    """Finite elements on the mesh: here discrete (DIS_T / DIS_TR) elements.

    ``elements`` lists (cell index, modelisation); a node-assigned element uses a
    negative cell index ``-(node_index + 1)`` (a point element created on the node).
    ``node_components`` gives the dof components carried by each node that has any.
    """

    type_name: ClassVar[str] = "modele"
    mesh: Mesh
    elements: list[tuple[int, str]]
    node_components: dict[int, tuple[str, ...]]
    phenomenon: str = "MECANIQUE"

    def to_store(self) -> Stored:
        nodes = sorted(self.node_components)
        return Stored(
            attrs={"phenomenon": self.phenomenon},
            arrays={
                "element_cells": np.asarray([c for c, _ in self.elements], dtype=np.int64),
                "element_modelisation": [m for _, m in self.elements],
                "dof_nodes": np.asarray(nodes, dtype=np.int64),
                "dof_components": [",".join(self.node_components[n]) for n in nodes],
            },
        )


@record
class DiscreteCharacteristic:
    """One DISCRET assignment resolved to one element: matrix kind and values."""

    element: int  # index into Model.elements
    cara: str  # 'K_T_D_N', 'M_T_D_N', ...
    values: tuple[float, ...]
    repere: str = "GLOBAL"
    hysteretic: float = 0.0  # AMOR_HYST η of a K_* occurrence (RIGI_MECA_HYST: (1 + iη)K)


@record
class Material(Concept):
    """DEFI_MATERIAU: the ELAS values given (E, NU, RHO, AMOR_ALPHA, AMOR_BETA...)."""

    type_name: ClassVar[str] = "mater"
    elas: dict[str, float]

    def to_store(self) -> Stored:
        return Stored(attrs={f"ELAS_{k}": v for k, v in self.elas.items()})


@record
class MaterialField(Concept):
    """AFFE_MATERIAU: the material of each cell that has one (cell index → material)."""

    type_name: ClassVar[str] = "cham_mater"
    mesh: Mesh
    per_cell: dict[int, Material]

    def to_store(self) -> Stored:
        cells = sorted(self.per_cell)
        return Stored(arrays={"cells": np.asarray(cells, dtype=np.int64),
                              "material": [self.per_cell[c].name for c in cells]})


@record
class SectionCharacteristic:
    """One POUTRE or BARRE assignment resolved to one element: its section values."""

    element: int  # index into Model.elements
    family: str  # 'POUTRE' | 'BARRE'
    section: str  # 'CERCLE' | 'RECTANGLE' | 'GENERALE'
    values: dict[str, float]


@record
class CaraElem(Concept):
    type_name: ClassVar[str] = "cara_elem"
    model: Model
    discrets: list[DiscreteCharacteristic]
    sections: dict[int, SectionCharacteristic] = field(default_factory=dict)
    angles: dict[int, tuple[float, float, float]] = field(default_factory=dict)  # ORIENTATION

    def to_store(self) -> Stored:
        return Stored(
            arrays={
                "section_element": np.asarray(sorted(self.sections), dtype=np.int64),
                "section_kind": [self.sections[e].section for e in sorted(self.sections)],
                "element": np.asarray([d.element for d in self.discrets], dtype=np.int64),
                "cara": [d.cara for d in self.discrets],
                "repere": [d.repere for d in self.discrets],
                "values": _ragged([d.values for d in self.discrets], dtype=np.float64),
            }
        )


@record
class CharMeca(Concept):
    """Mechanical load: imposed dofs (node, component, value) and nodal forces."""

    type_name: ClassVar[str] = "char_meca"
    model: Model
    imposed: dict[tuple[int, str], float] = field(default_factory=dict)
    nodal_forces: dict[tuple[int, str], float] = field(default_factory=dict)
    # LIAISON_DDL: ((node, component, coefficient), ...) and the imposed value
    relations: list[tuple[tuple[tuple[int, str, float], ...], float]] = field(
        default_factory=list)
    # PESANTEUR: the acceleration vector g·d (ressort.commands.gravity), None without it
    gravity: tuple[float, float, float] | None = None

    def to_store(self) -> Stored:
        return Stored(
            arrays={
                "imposed_node": np.asarray([k[0] for k in self.imposed], dtype=np.int64),
                "imposed_component": [k[1] for k in self.imposed],
                "imposed_value": np.asarray(list(self.imposed.values()), dtype=np.float64),
                "force_node": np.asarray([k[0] for k in self.nodal_forces], dtype=np.int64),
                "force_component": [k[1] for k in self.nodal_forces],
                "force_value": np.asarray(list(self.nodal_forces.values()), dtype=np.float64),
            }
        )


# ----------------------------------------------------------------------------- assembly


@record
class ElementaryMatrices(Concept):
    """CALC_MATR_ELEM result: per element, its dofs and its dense matrix."""

    type_name: ClassVar[str] = "matr_elem_depl_r"
    option: str
    model: Model
    cara: CaraElem | None
    loads: list[CharMeca]
    element_dofs: list[list[tuple[int, str]]]
    element_matrices: list[np.ndarray]

    def to_store(self) -> Stored:
        return Stored(attrs={"option": self.option},
                      arrays={"n_elements": np.asarray(len(self.element_matrices))})


class ComplexElementaryMatrices(ElementaryMatrices):
    """CALC_MATR_ELEM RIGI_MECA_HYST: complex element matrices (1 + iη)K_e, a distinct
    type so that the catalog refuses them where only real ones are allowed."""

    type_name: ClassVar[str] = "matr_elem_depl_c"


@record
class ElementaryVectors(Concept):
    type_name: ClassVar[str] = "vect_elem_depl_r"
    option: str
    loads: list[CharMeca]
    model: Model | None = None
    # what a PESANTEUR load needs to become nodal forces (CALC_VECT_ELEM's keywords)
    materials: MaterialField | None = None
    cara: CaraElem | None = None

    def to_store(self) -> Stored:
        return Stored(attrs={"option": self.option})


@record
class DofNumbering(Concept):
    type_name: ClassVar[str] = "nume_ddl"
    model: Model
    dofs: list[tuple[int, str]]  # (node index, component)
    blocked: np.ndarray  # bool, per dof
    imposed_values: np.ndarray  # float, per dof (0 where free)
    # LIAISON_DDL: Σ coefs · u[equations] = value, one (equations, coefs, value) each
    relations: list[tuple[np.ndarray, np.ndarray, float]] = field(default_factory=list)
    # A profile of part of the mesh (REST_GENE_PHYS on NOEUD/GROUP_NO/...): the numbering it
    # was cut from. Nothing that needs a whole numbering (matrices, energies) accepts it.
    part_of: DofNumbering | None = None

    @property
    def free(self) -> np.ndarray:
        return ~self.blocked

    def index(self, node: int, component: str) -> int | None:
        lookup = self.__dict__.get("_lookup")
        if lookup is None:
            lookup = {d: i for i, d in enumerate(self.dofs)}
            self.__dict__["_lookup"] = lookup
        return lookup.get((node, component))

    def transferred(self, values: np.ndarray, target: DofNumbering) -> np.ndarray:
        """``values`` (rows: this numbering's dofs) on ``target``'s dofs, dof by dof
        (node, component): 0 where this numbering lacks a dof of ``target``; a dof
        ``target`` lacks is dropped. The numberings must be on one mesh."""
        if target is self or target.dofs == self.dofs:
            return values
        out = np.zeros((len(target.dofs), *values.shape[1:]), dtype=values.dtype)
        for row, dof in enumerate(self.dofs):
            index = target.index(*dof)
            if index is not None:
                out[index] = values[row]
        return out

    def to_store(self) -> Stored:
        return Stored(
            arrays={
                "dof_node": np.asarray([d[0] for d in self.dofs], dtype=np.int64),
                "dof_component": [d[1] for d in self.dofs],
                "blocked": self.blocked.astype(np.int8),
                "imposed_values": self.imposed_values,
            }
        )


class AssembledMatrix(Concept):
    """An assembled matrix over the full numbering, held sparse (CSR).

    ``sparse`` is the matrix; ``values`` a dense copy for small models (and the
    tests): never ask a large model for it.
    """

    type_name: ClassVar[str] = "matr_asse_depl_r"

    def __init__(self, numbering: DofNumbering, values: Any = None, option: str = "",
                 sparse: Any = None):
        import scipy.sparse

        self.numbering = numbering
        self.option = option
        self.sparse = scipy.sparse.csr_matrix(sparse if sparse is not None else values)

    @property
    def values(self) -> np.ndarray:
        return self.sparse.toarray()

    def to_store(self) -> Stored:
        csr = self.sparse
        return Stored(attrs={"option": self.option},
                      arrays={"values": {"data": csr.data, "indices": csr.indices.astype(
                          np.int64), "indptr": csr.indptr.astype(np.int64)}})


class ComplexAssembledMatrix(AssembledMatrix):
    """An assembled matrix with complex entries (COMB_MATR_ASSE COMB_C): a distinct type,
    so that the catalog refuses it wherever only real matrices are allowed."""

    type_name: ClassVar[str] = "matr_asse_depl_c"


@record
class NodalField(Concept):
    """A nodal field (cham_no): one value per dof of ``numbering``."""

    type_name: ClassVar[str] = "cham_no"
    numbering: DofNumbering
    values: np.ndarray
    quantity: str = "DEPL_R"

    def value(self, node: int, component: str) -> float:
        i = self.numbering.index(node, component)
        if i is None:
            raise KeyError((node, component))
        return float(self.values[i])

    def to_store(self) -> Stored:
        return Stored(attrs={"quantity": self.quantity}, arrays={"values": self.values})


@record
class LoadCases(Concept):
    """A MULT_ELAS result (CREA_RESU): one nodal field per order, orders 1, 2, ... in
    the order they were given, each with its load case name (NOM_CAS, '' when none).
    The fields keep their own numbering: two orders may lie on different dofs."""

    type_name: ClassVar[str] = "mult_elas"
    field_name: str
    fields: list[NodalField] = field(default_factory=list)
    cases: list[str] = field(default_factory=list)

    @property
    def n_orders(self) -> int:
        return len(self.fields)

    def to_store(self) -> Stored:
        arrays: dict[str, Any] = {
            "NUME_ORDRE": np.arange(1, self.n_orders + 1, dtype=np.int64),
            "NOM_CAS": list(self.cases),
        }
        for order, nodal in enumerate(self.fields, start=1):
            arrays[f"{self.field_name}_{order}"] = nodal.values
        return Stored(attrs={"field": self.field_name, "n_orders": self.n_orders},
                      arrays=arrays)


# ----------------------------------------------------------------------------- modes & projection


@record
class ModalBasis(Concept):
    """MODE_ITER_SIMULT result: eigenpairs sorted by frequency.

    ``shapes[:, j]`` is mode j on the full numbering (0 on blocked dofs).
    """

    type_name: ClassVar[str] = "mode_meca"
    numbering: DofNumbering
    frequencies: np.ndarray
    omega2: np.ndarray
    shapes: np.ndarray  # (ndof, nmodes)
    mass_gene: np.ndarray
    stiffness_gene: np.ndarray
    normalisation: str = ""
    stiffness: AssembledMatrix | None = None
    mass: AssembledMatrix | None = None
    extra: dict[str, np.ndarray] = field(default_factory=dict)  # FACT_PARTICI_DX, ...

    @property
    def n_modes(self) -> int:
        return int(self.shapes.shape[1])

    def parameter_names(self) -> tuple[str, ...]:
        return ("FREQ", "OMEGA2", "MASS_GENE", "RIGI_GENE", *self.extra)

    def parameter(self, name: str, mode: int) -> float:
        """Parameter of mode number ``mode`` (1-based): FREQ, OMEGA2, MASS_GENE, RIGI_GENE,
        and the participation factors and effective masses when computed."""
        table = {
            "FREQ": self.frequencies,
            "OMEGA2": self.omega2,
            "MASS_GENE": self.mass_gene,
            "RIGI_GENE": self.stiffness_gene,
            **self.extra,
        }
        return float(table[name][mode - 1])

    def to_store(self) -> Stored:
        return Stored(
            attrs={"normalisation": self.normalisation, "n_modes": self.n_modes},
            arrays={
                "FREQ": self.frequencies,
                "OMEGA2": self.omega2,
                "MASS_GENE": self.mass_gene,
                "RIGI_GENE": self.stiffness_gene,
                "NUME_MODE": (np.asarray(self.extra["NUME_MODE"], dtype=np.int64)
                              if "NUME_MODE" in self.extra
                              else np.arange(1, self.n_modes + 1, dtype=np.int64)),
                "DEPL": self.shapes.T.copy(),  # (nmodes, ndof)
                **{k: v for k, v in self.extra.items() if k != "NUME_MODE"},
            },
        )


class ComplexModalBasis(ModalBasis):
    """MODE_ITER_SIMULT with MATR_AMOR (or a complex K): damped modes, complex shapes;
    FREQ = |Im λ|/2π, and AMOR_REDUIT = −Re λ/|λ| among the parameters (``extra``)."""

    type_name: ClassVar[str] = "mode_meca_c"


@record
class GeneralizedNumbering(Concept):
    type_name: ClassVar[str] = "nume_ddl_gene"
    basis: ModalBasis
    storage: str = "DIAG"

    def to_store(self) -> Stored:
        return Stored(attrs={"storage": self.storage, "n_modes": self.basis.n_modes})


@record
class GeneralizedMatrix(Concept):
    type_name: ClassVar[str] = "matr_asse_gene_r"
    basis: ModalBasis
    values: np.ndarray  # dense (n, n); diagonal if storage == 'DIAG'
    storage: str = "DIAG"

    def to_store(self) -> Stored:
        return Stored(attrs={"storage": self.storage}, arrays={"values": self.values})


class ComplexGeneralizedMatrix(GeneralizedMatrix):
    """A generalized matrix with complex entries (COMB_MATR_ASSE COMB_C on projected
    matrices): a distinct type, refused wherever only real ones are computed."""

    type_name: ClassVar[str] = "matr_asse_gene_c"


@record
class GeneralizedVector(Concept):
    type_name: ClassVar[str] = "vect_asse_gene"
    basis: ModalBasis
    values: np.ndarray  # (n,)
    kind: str = "FORC"  # FORC | DEPL | VITE | ACCE

    def to_store(self) -> Stored:
        return Stored(attrs={"kind": self.kind}, arrays={"values": self.values})


# ----------------------------------------------------------------------------- functions & lists


@record
class RealList(Concept):
    type_name: ClassVar[str] = "listr8"
    values: np.ndarray

    def to_store(self) -> Stored:
        return Stored(arrays={"values": self.values})


@record
class Function(Concept):
    """A tabulated function (DEFI_FONCTION, CALC_FONC_INTERP)."""

    type_name: ClassVar[str] = "fonction"
    parameter: str
    result: str
    abscissae: np.ndarray
    ordinates: np.ndarray
    interpolation: tuple[str, str] = ("LIN", "LIN")
    left: str = "EXCLU"  # PROL_GAUCHE: CONSTANT | LINEAIRE | EXCLU
    right: str = "EXCLU"  # PROL_DROITE

    def to_store(self) -> Stored:
        return Stored(
            attrs={
                "NOM_PARA": self.parameter,
                "NOM_RESU": self.result,
                "INTERPOL": ",".join(self.interpolation),
                "PROL_GAUCHE": self.left,
                "PROL_DROITE": self.right,
            },
            arrays={"abscissae": self.abscissae, "ordinates": self.ordinates},
        )


@record
class ComplexFunction(Function):
    """A tabulated function with complex ordinates (fonction_c: FFT, EXTRACTION input)."""

    type_name: ClassVar[str] = "fonction_c"

    def to_store(self) -> Stored:
        stored = super().to_store()
        ordinates = np.asarray(self.ordinates, dtype=np.complex128)
        stored.arrays["ordinates"] = ordinates.real.copy()
        stored.arrays["ordinates_imag"] = ordinates.imag.copy()
        return stored


@record
class Nappe(Concept):
    """A family of functions indexed by a parameter (DEFI_NAPPE, SPEC_OSCI).

    ``values`` are the parameter values (strictly increasing), ``members[k]`` the
    function at ``values[k]``; ``interpolation``/``left``/``right`` act on the parameter
    axis, each member keeps its own.
    """

    type_name: ClassVar[str] = "nappe"
    parameter: str  # NOM_PARA (the family's parameter: AMOR...)
    function_parameter: str  # NOM_PARA_FONC (the members' abscissa: FREQ...)
    result: str
    values: np.ndarray
    members: list[Function]
    interpolation: tuple[str, str] = ("LIN", "LIN")
    left: str = "EXCLU"
    right: str = "EXCLU"

    def to_store(self) -> Stored:
        arrays: dict[str, Any] = {"PARA": np.asarray(self.values, dtype=np.float64)}
        for k, member in enumerate(self.members):
            arrays[f"members/{k}"] = {
                "abscissae": member.abscissae, "ordinates": member.ordinates}
        return Stored(
            attrs={"NOM_PARA": self.parameter, "NOM_PARA_FONC": self.function_parameter,
                   "NOM_RESU": self.result, "INTERPOL": ",".join(self.interpolation),
                   "PROL_GAUCHE": self.left, "PROL_DROITE": self.right,
                   "INTERPOL_FONC": ";".join(",".join(m.interpolation) for m in self.members),
                   "PROL_GAUCHE_FONC": ",".join(m.left for m in self.members),
                   "PROL_DROITE_FONC": ",".join(m.right for m in self.members)},
            arrays=arrays)


@record
class IntegerList(Concept):
    """DEFI_LIST_ENTI: a strictly increasing list of integers."""

    type_name: ClassVar[str] = "listis"
    values: np.ndarray

    def to_store(self) -> Stored:
        return Stored(arrays={"values": np.asarray(self.values, dtype=np.int64)})


# Column types of a table: I integer, R real, C complex, K<n> text of at most n characters.
TABLE_TYPES = ("I", "R", "C", "K8", "K16", "K24", "K32", "K80")


# Columns of the tables POST_DYNA_MODA_T produces (name → type), for static checks.
USURE_COLUMNS = {
    "INTITULE": "K8", "NOEUD": "K8", "CALCUL": "K16", "MOYEN": "R", "ECART_TYPE": "R",
    "RMS": "R", "MAXI": "R", "MINI": "R", "MOYEN_T_TOTAL": "R", "MOYEN_T_CHOC": "R",
    "RMS_T_TOTAL": "R", "RMS_T_CHOC": "R", "NB_CHOC_S": "I", "NB_REBON_CHOC": "I",
    "T_CHOC_MOYEN": "R", "T_CHOC_MAXI": "R", "T_CHOC_MINI": "R", "T_REBON_MOYEN": "R",
    "%_T_CHOC": "I", "PUIS_USURE": "R"}
IMPACT_COLUMNS = {
    "INTITULE": "K8", "NOEUD": "K8", "CALCUL": "K16", "CHOC": "I", "INSTANT": "R",
    "F_MAX": "R", "IMPULSION": "R", "T_CHOC": "R", "V_IMPACT": "R", "NB_IMPACT": "I",
    "F_MAX_ABS": "R", "F_MAX_MOY": "R", "F_MAX_ETYPE": "R", "CLASSE": "I", "DEBUT": "R",
    "FIN": "R", "PROBA": "R", "FLAMBAGE": "K8", "ECRAS_RESI": "R", "INST_FLAMB": "R"}

INFO_FONCTION_COLUMNS = {
    "FONCTION": "K8", "METHODE": "K8", "INST_INIT": "R", "INST_FIN": "R", "RMS": "R",
    "MOYENNE": "R", "ECART_TYPE": "R", "NORME": "R", "TYPE": "K8", "INTERVALLE": "I"}


@record
class Table(Concept):
    """A table: ordered, typed columns and rows; a cell may be empty (absent from its row).

    ``rows`` are dicts column → value; ``types`` maps each column to I, R, C or K<n>.
    """

    type_name: ClassVar[str] = "table"
    columns: list[str]
    types: dict[str, str]
    rows: list[dict[str, Any]]
    title: str = ""

    def column(self, name: str) -> list[Any]:
        """The cells of a column, None where empty."""
        return [row.get(name) for row in self.rows]

    def add_column(self, name: str, kind: str) -> None:
        if name not in self.types:
            self.columns.append(name)
            self.types[name] = kind

    def to_store(self) -> Stored:
        arrays: dict[str, Any] = {"columns": list(self.columns),
                                  "types": [self.types[c] for c in self.columns]}
        cells_of: dict[str, Any] = {}  # column name → cells; the store escapes the names
        empty_of: dict[str, Any] = {}
        for name in self.columns:
            kind = self.types[name]
            cells = self.column(name)
            empty = np.array([c is None for c in cells], dtype=bool)
            if kind.startswith("K"):
                data: Any = ["" if c is None else str(c) for c in cells]
            elif kind == "I":
                data = np.array([0 if c is None else int(c) for c in cells], dtype=np.int64)
            elif kind == "C":
                data = np.array([0j if c is None else complex(c) for c in cells])
            else:
                data = np.array([np.nan if c is None else float(c) for c in cells])
            if len(cells) == 0:
                data = np.zeros(0, dtype=np.float64) if not kind.startswith("K") else []
            cells_of[name] = data
            if empty.any():
                empty_of[name] = empty.astype(np.int8)
        arrays["cells"] = cells_of
        if empty_of:
            arrays["empty"] = empty_of
        return Stored(attrs={"title": self.title, "n_rows": len(self.rows)}, arrays=arrays)


@record
class Formula(Concept):
    """FORMULE: an expression of named parameters; ``evaluate`` closes over deck values."""

    type_name: ClassVar[str] = "formule"
    parameters: tuple[str, ...]
    expression: str
    evaluate: Any = None  # callable(**{param: float}) -> float

    def __call__(self, *args: float) -> float:
        return self.evaluate(**dict(zip(self.parameters, args, strict=True)))

    def to_store(self) -> Stored:
        return Stored(attrs={"NOM_PARA": ",".join(self.parameters), "VALE": self.expression})


@record
class Obstacle(Concept):
    """DEFI_OBSTACLE: the obstacle's type (and, for DISCRET, its polygon)."""

    type_name: ClassVar[str] = "table_fonction"
    kind: str
    values: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def to_store(self) -> Stored:
        return Stored(attrs={"TYPE": self.kind}, arrays={"VALE": self.values})


# ----------------------------------------------------------------------------- helpers


def _ragged(rows, dtype=np.int64) -> dict[str, np.ndarray]:
    """A list of variable-length rows as CSR-like (offsets, values) arrays."""
    lengths = [len(r) for r in rows]
    offsets = np.zeros(len(rows) + 1, dtype=np.int64)
    offsets[1:] = np.cumsum(lengths)
    flat = np.asarray([v for r in rows for v in r], dtype=dtype)
    return {"offsets": offsets, "values": flat}


# ----------------------------------------------------------------------------- transients


@record
class ChocDescription:
    """What a transient result keeps of one CHOC occurrence (for reports and restitution)."""

    label: str  # INTITULE, or 'CHOC_<i>'
    node_1: str
    node_2: str  # '' for single-node obstacles
    obstacle: str  # PLAN_Y, BI_PLAN_Z, ...
    fluid: bool
    friction: bool = False  # FROTTEMENT='COULOMB' with a non-zero COULOMB
    law: str = "CHOC"  # or FLAMBAGE, ANTI_SISM (the link's law)


# Per-instant columns of a modal transient, then per-choc columns (shape (nchoc,) or (nchoc, 3)).
TRANSIENT_COLUMNS = ("INST", "ORDRE", "DEPL", "VITE", "ACCE")
CHOC_COLUMNS = ("FORCE_NORMALE", "DISTANCE", "VITESSE_NORMALE", "FORCE_LOCALE",
                "FORCE_TANGENTIELLE", "VITESSE_TANGENTIELLE", "POSITION_1", "POSITION_2",
                "ADHERENCE", "CONTACT", "DEFPLA")
# Row shape of each per-choc column beyond (nchoc,): vectors of the local frame.
CHOC_COLUMN_WIDTH = {"FORCE_LOCALE": 3, "FORCE_TANGENTIELLE": 2, "VITESSE_TANGENTIELLE": 2,
                     "POSITION_1": 3, "POSITION_2": 3}


@record
class GeneralizedTransient(Concept):
    """DYNA_TRAN_MODAL / DYNA_VIBRA(GENE) result (tran_gene).

    The archived steps are streamed to the results store as they are computed (memory
    stays bounded); ``reader`` reads them back (rows on demand). Without a store (unit
    tests) the columns live in memory in ``columns``.
    """

    type_name: ClassVar[str] = "tran_gene"
    basis: ModalBasis
    chocs: list[ChocDescription]
    scheme: str = "EULER"
    step: float = 0.0
    n_steps: int = 0
    columns: dict[str, np.ndarray] | None = None
    reader: Any = None  # ressort.store StoredConcept of this result, when streamed
    streamed: bool = False
    # RELA_EFFO_DEPL / _VITE of the run: kind, node, component, function, shape ψ
    relations: list[dict[str, Any]] = field(default_factory=list)
    # EXCIT occurrences with MULT_APPUI='OUI' (commands/seismic.SupportMotion): the static
    # vector and motion functions that restitution adds back (absolute motion)
    support_motion: list[Any] = field(default_factory=list)

    @property
    def instants(self) -> np.ndarray:
        return self.column("INST")

    def column(self, name: str) -> np.ndarray:
        if self.columns is not None:
            return self.columns[name]
        return self.reader.array(name)

    def rows(self, name: str, indices: np.ndarray) -> np.ndarray:
        """Rows ``indices`` (sorted, unique) of a column, reading only what is needed."""
        if self.columns is not None:
            return self.columns[name][indices]
        if len(indices) == 0:
            return np.zeros((0,), dtype=np.float64)
        indices = np.asarray(indices, dtype=np.int64)
        # one read per run of nearby rows: a few rows far apart in a 10⁷-row column
        # must not read everything between them
        breaks = np.flatnonzero(np.diff(indices) > 4096) + 1
        parts = []
        for run in np.split(indices, breaks):
            first, last = int(run[0]), int(run[-1]) + 1
            parts.append(np.asarray(self.reader.rows(name, first, last))[run - first])
        return parts[0] if len(parts) == 1 else np.concatenate(parts)

    def generalized(self, nom_cham: str) -> np.ndarray:
        return self.column(nom_cham)

    def to_store(self) -> Stored:
        attrs = {"scheme": self.scheme, "step": self.step, "n_steps": self.n_steps,
                 "choc_labels": ",".join(c.label for c in self.chocs),
                 "choc_nodes_1": ",".join(c.node_1 for c in self.chocs),
                 "choc_nodes_2": ",".join(c.node_2 for c in self.chocs)}
        return Stored(attrs=attrs, arrays=dict(self.columns or {}))


@record
class ElnoField:
    """A field by cell and cell node (ELNO) at each order of a result (CALC_CHAMP).

    ``values[k, i, j, c]``: order k, cell ``cells[i]``, j-th node of its connectivity,
    component ``components[c]``.
    """

    cells: np.ndarray
    components: tuple[str, ...]
    values: np.ndarray


@record
class PhysicalTransient(Concept):
    """REST_GENE_PHYS result (dyna_trans): physical fields at the restored instants."""

    type_name: ClassVar[str] = "dyna_trans"
    numbering: DofNumbering
    instants: np.ndarray
    fields: dict[str, np.ndarray]  # 'DEPL' → (n_instants, ndof)
    # requested instants outside the computed interval, restored from its nearest end
    # (a leniency of the reference, W-REST-INST-OUTSIDE); TEST_RESU refuses to test them
    outside: tuple[float, ...] = ()
    # order number of the first instant: 0 when REST_GENE_PHYS picked archived instants
    # (INTERPOL='NON') starting at the first one, as the reference numbers them; else 1
    first_order: int = 1
    # order numbers kept by EXTR_RESU (not renumbered); None: consecutive from first_order
    orders: np.ndarray | None = None
    elno: dict[str, ElnoField] = field(default_factory=dict)  # CALC_CHAMP: SIPM_ELNO...
    # tables attached to the result (DYNA_VIBRA PHYS ENERGIE: PARA_CALC), for RECU_TABLE
    tables: dict[str, Table] = field(default_factory=dict)

    def field(self, nom_cham: str) -> np.ndarray:
        return self.fields[nom_cham]

    @property
    def order_numbers(self) -> np.ndarray:
        if self.orders is not None:
            return np.asarray(self.orders, dtype=np.int64)
        return np.arange(self.first_order, self.first_order + len(self.instants),
                         dtype=np.int64)

    def to_store(self) -> Stored:
        stored = Stored(arrays={"INST": self.instants, "NUME_ORDRE": self.order_numbers,
                                **{name: values for name, values in self.fields.items()}})
        if self.outside:
            stored.arrays["INST_OUTSIDE"] = np.asarray(self.outside, dtype=np.float64)
        for name, cell_field in self.elno.items():
            stored.arrays[name] = {"values": cell_field.values,
                                   "cells": np.asarray(cell_field.cells, dtype=np.int64),
                                   "components": list(cell_field.components)}
        if self.numbering.part_of is not None:  # its own profile: say which dofs it holds
            stored.arrays["dof_node"] = np.asarray([n for n, _ in self.numbering.dofs],
                                                   dtype=np.int64)
            stored.arrays["dof_component"] = [c for _, c in self.numbering.dofs]
        return stored


# ----------------------------------------------------------------------------- harmonic


def _complex_arrays(fields: dict[str, np.ndarray]) -> dict[str, Any]:
    """Complex fields as real and imaginary parts (what every reader of the store
    understands)."""
    return {name: {"real": np.ascontiguousarray(np.real(v)),
                   "imag": np.ascontiguousarray(np.imag(v))} for name, v in fields.items()}


@record
class PhysicalHarmonic(Concept):
    """DYNA_VIBRA PHYS HARM / REST_GENE_PHYS of a harm_gene (dyna_harmo): complex fields
    per frequency, order numbers 1…N (seismic_phys_harm.md §3.4)."""

    type_name: ClassVar[str] = "dyna_harmo"
    numbering: DofNumbering
    frequencies: np.ndarray
    fields: dict[str, np.ndarray]  # 'DEPL' → complex (n_freq, ndof)

    @property
    def order_numbers(self) -> np.ndarray:
        return np.arange(1, len(self.frequencies) + 1, dtype=np.int64)

    def to_store(self) -> Stored:
        return Stored(arrays={"FREQ": np.asarray(self.frequencies, dtype=np.float64),
                              "NUME_ORDRE": self.order_numbers,
                              **_complex_arrays(self.fields)})


@record
class GeneralizedHarmonic(Concept):
    """DYNA_VIBRA GENE HARM (harm_gene): complex generalized fields per frequency, order
    numbers 0…N−1 (seismic_phys_harm.md §3.4)."""

    type_name: ClassVar[str] = "harm_gene"
    basis: ModalBasis
    frequencies: np.ndarray
    fields: dict[str, np.ndarray]  # 'DEPL' → complex (n_freq, n_modes)

    @property
    def order_numbers(self) -> np.ndarray:
        return np.arange(len(self.frequencies), dtype=np.int64)

    def to_store(self) -> Stored:
        return Stored(arrays={"FREQ": np.asarray(self.frequencies, dtype=np.float64),
                              "NUME_ORDRE": self.order_numbers,
                              **_complex_arrays(self.fields)})


class BucklingModes(ModalBasis):
    """MODE_ITER_SIMULT(TYPE_RESU='GENERAL') result (mode_flamb): the eigenpairs of
    A x = λ B x, λ stored as the parameter CHAR_CRIT."""

    type_name: ClassVar[str] = "mode_flamb"

    def parameter_names(self) -> tuple[str, ...]:
        return ("CHAR_CRIT",)
