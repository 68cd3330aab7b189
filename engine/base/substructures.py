"""Concepts of dynamic sub-structuring: interfaces, reduced bases, macro-elements, the
generalized model and its numbering, and the matrices and vectors assembled on it.

A generalized model is a first-class object with its own numbering: its unknowns are the
modal coordinates of each sub-structure's reduced basis and, for each liaison, two blocks
of Lagrange multipliers (substructuring.md §6.1). Whatever consumes it (eigen-solver,
transient, restitution) reads the matrices and the numbering here, never the commands
that built them.
"""

from __future__ import annotations

from dataclasses import field
from typing import Any, ClassVar

import numpy as np

from ressort.base.concepts import (
    AssembledMatrix,
    Concept,
    DofNumbering,
    Mesh,
    ModalBasis,
    Stored,
)
from ressort.base.records import record

INTERFACE_KINDS = ("MNEAL", "CRAIGB", "CB_HARMO", "AUCUN")


@record
class Interface:
    """One interface of DEFI_INTERF_DYNA: its nodes in the user's order, and per node the
    components the user masked (union over the occurrences naming that node)."""

    name: str
    kind: str
    nodes: list[int]
    masks: dict[int, frozenset[str]]


@record
class InterfaceDefinition(Concept):
    """DEFI_INTERF_DYNA (interf_dyna_clas): interfaces on one sub-structure numbering.

    ``static_dofs`` is the deformation table of §2.4: (node, component, kind) of every
    static mode the basis will hold, MNEAL nodes first, then CRAIGB, then CB_HARMO, each
    kind sorted by mesh node number, components in catalog order."""

    type_name: ClassVar[str] = "interf_dyna_clas"
    numbering: DofNumbering
    interfaces: list[Interface]
    static_dofs: list[tuple[int, str, str]]
    frequency: float = 1.0

    def interface(self, name: str) -> Interface | None:
        return next((i for i in self.interfaces if i.name == name), None)

    def to_store(self) -> Stored:
        return Stored(attrs={"interfaces": ",".join(i.name for i in self.interfaces),
                             "kinds": ",".join(i.kind for i in self.interfaces),
                             "FREQ": self.frequency},
                      arrays={"static_node": np.asarray([d[0] for d in self.static_dofs],
                                                        dtype=np.int64),
                              "static_component": [d[1] for d in self.static_dofs]})


@record
class ReducedBasis(ModalBasis):
    """DEFI_BASE_MODALE (a mode_meca): dynamic modes first, then static modes
    (attachment / constraint), no orthonormalisation (§3). ``mode_types`` is MODE_DYN or
    MODE_STA per vector; ``deformations`` PROPRE / ATTACHE / CONTRAINT / CONT-HARM;
    ``static_labels`` the NOEUD_CMP (node name, component) of each static vector."""

    interface: InterfaceDefinition | None = None
    mode_types: tuple[str, ...] = ()
    deformations: tuple[str, ...] = ()
    static_labels: tuple[tuple[str, str], ...] = ()
    damping: AssembledMatrix | None = None

    @property
    def n_dynamic(self) -> int:
        return sum(1 for t in self.mode_types if t == "MODE_DYN")


@record
class MacroElement(Concept):
    """MACR_ELEM_DYNA: the basis projected on the sub-structure's matrices (§4)."""

    type_name: ClassVar[str] = "macr_elem_dyna"
    basis: ReducedBasis
    stiffness: np.ndarray
    mass: np.ndarray
    damping: np.ndarray | None = None

    @property
    def size(self) -> int:
        return int(self.stiffness.shape[0])

    def to_store(self) -> Stored:
        arrays: dict[str, Any] = {"RIGI": self.stiffness, "MASS": self.mass}
        if self.damping is not None:
            arrays["AMOR"] = self.damping
        return Stored(attrs={"size": self.size}, arrays=arrays)


@record
class Substructure:
    """One SOUS_STRUC of DEFI_MODELE_GENE: its macro-element and placement
    (x_global = R x_local + translation, R = Rz(α) Ry(β) Rx(γ))."""

    name: str
    macro: MacroElement
    angles: tuple[float, float, float]  # radians
    rotation: np.ndarray  # (3, 3)
    translation: np.ndarray  # (3,)

    @property
    def numbering(self) -> DofNumbering:
        return self.macro.basis.numbering

    @property
    def mesh(self) -> Mesh:
        return self.macro.basis.numbering.model.mesh


@record
class Liaison:
    """One LIAISON: the kinematic condition L1 q1 + L2 q2 = 0 (§5.4) and the node pairs
    (interface-1 node, facing interface-2 node) it was built from."""

    first: int  # sub-structure indices
    second: int
    interface_1: str
    interface_2: str
    l1: np.ndarray  # (rows, n1)
    l2: np.ndarray  # (rows, n2)
    pairs: list[tuple[int, int]]

    @property
    def rows(self) -> int:
        return int(self.l1.shape[0])


@record
class GeneralizedModel(Concept):
    """DEFI_MODELE_GENE (modele_gene)."""

    type_name: ClassVar[str] = "modele_gene"
    substructures: list[Substructure]
    liaisons: list[Liaison]
    mesh: Any = None  # a generalized model has no mesh of its own

    def index(self, name: str) -> int | None:
        return next((i for i, s in enumerate(self.substructures) if s.name == name), None)

    def to_store(self) -> Stored:
        return Stored(attrs={"substructures": ",".join(s.name for s in self.substructures),
                             "n_liaisons": len(self.liaisons)})


@record
class SubstructureNumbering(Concept):
    """NUME_DDL_GENE on a generalized model (nume_ddl_gene).

    ``owner[e]`` > 0: equation e is a modal coordinate of sub-structure owner−1
    (``local[e]`` its index in the basis); < 0: a Lagrange multiplier of block
    −owner−1. ``blocks`` lists (liaison index, 'a' | 'b', first equation). With
    METHODE='ELIMINE' there are no Lagrange unknowns: the equations are the coordinates y
    of q* = T y (``elimination``), q* the sub-structures' coordinates stacked in
    ``stacking`` order."""

    type_name: ClassVar[str] = "nume_ddl_gene"
    model: GeneralizedModel
    owner: np.ndarray
    local: np.ndarray
    first: list[int]  # per sub-structure, its first equation (CLASSIQUE)
    blocks: list[tuple[int, str, int]]
    method: str = "CLASSIQUE"
    storage: str = "LIGN_CIEL"
    elimination: np.ndarray | None = None
    stacking: list[int] = field(default_factory=list)

    @property
    def size(self) -> int:
        return int(len(self.owner))

    @property
    def modal(self) -> np.ndarray:
        """Mask of the modal (non-Lagrange) equations."""
        return self.owner > 0

    def expanded(self, vectors: np.ndarray) -> np.ndarray:
        """Per sub-structure coordinates, stacked in sub-structure order (Σ n_s rows),
        from generalized vectors (N rows, or m rows with ELIMINE)."""
        sizes = [s.macro.size for s in self.model.substructures]
        out = np.zeros((sum(sizes),) + vectors.shape[1:])
        starts = np.concatenate([[0], np.cumsum(sizes)])
        if self.elimination is not None:
            stacked = self.elimination @ vectors
            offset = 0
            for s in self.stacking:
                out[starts[s]:starts[s] + sizes[s]] = stacked[offset:offset + sizes[s]]
                offset += sizes[s]
            return out
        for s, first in enumerate(self.first):
            out[starts[s]:starts[s] + sizes[s]] = vectors[first:first + sizes[s]]
        return out

    def coordinates(self, vectors: np.ndarray, s: int) -> np.ndarray:
        """The modal coordinates of sub-structure ``s`` in generalized vectors."""
        sizes = [x.macro.size for x in self.model.substructures]
        start = sum(sizes[:s])
        return self.expanded(vectors)[start:start + sizes[s]]

    def to_store(self) -> Stored:
        return Stored(attrs={"method": self.method, "storage": self.storage,
                             "size": self.size},
                      arrays={"owner": self.owner.astype(np.int64),
                              "local": self.local.astype(np.int64)})


@record
class SubstructuredMatrix(Concept):
    """ASSE_MATR_GENE (matr_asse_gene_r): a dense matrix over a generalized model's
    numbering, Lagrange terms included (§7). ``conditioning`` is α (1 for MASS / AMOR)."""

    type_name: ClassVar[str] = "matr_asse_gene_r"
    numbering: SubstructureNumbering
    values: np.ndarray
    option: str
    conditioning: float = 1.0
    storage: str = "PLEIN"

    def to_store(self) -> Stored:
        return Stored(attrs={"option": self.option, "conditioning": self.conditioning},
                      arrays={"values": self.values})


class ComplexSubstructuredMatrix(SubstructuredMatrix):
    """ASSE_MATR_GENE OPTION='RIGI_GENE_C' (matr_asse_gene_c): complex macro-element
    stiffnesses (a hysteretic MATR_RIGI) assembled like RIGI_GENE."""

    type_name: ClassVar[str] = "matr_asse_gene_c"


@record
class SubstructuredVector(Concept):
    """ASSE_VECT_GENE (vect_asse_gene) over a generalized model's numbering."""

    type_name: ClassVar[str] = "vect_asse_gene"
    numbering: SubstructureNumbering
    values: np.ndarray
    kind: str = "FORC"

    def to_store(self) -> Stored:
        return Stored(attrs={"kind": self.kind}, arrays={"values": self.values})


@record
class GeneralizedModes(ModalBasis):
    """Eigenmodes of an assembled generalized model (mode_gene): ``shapes`` are vectors of
    the generalized numbering, Lagrange entries included; ``numbering`` is the
    SubstructureNumbering."""

    type_name: ClassVar[str] = "mode_gene"


@record
class Skeleton(Mesh):
    """DEFI_SQUELETTE (squelette, a mesh): copies of sub-structure cells and nodes in the
    global frame. ``origin[k]`` = (sub-structure index, original node index) of skeleton
    node k."""

    type_name: ClassVar[str] = "squelette"
    model: GeneralizedModel | None = None
    origin: list[tuple[int, int]] = field(default_factory=list)

    def to_store(self) -> Stored:
        stored = super().to_store()
        stored.arrays["origin"] = np.asarray(self.origin, dtype=np.int64).reshape(-1, 2)
        return stored
