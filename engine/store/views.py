"""Concepts as read back from the results store.

TEST_RESU checks what the results file holds, not a private in-memory copy: for every
concept kind it tests, ``read_back`` returns an object of the same class whose numeric
arrays come from the store (``StoredConcept.array``), while the dof layout and the mesh
(the names the test selects by) come from the live concept. Where nothing was stored
(a concept created outside the interpreter, or not a concept) the concept itself is
returned.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np

from ressort.base.concepts import (
    Concept,
    GeneralizedVector,
    ModalBasis,
    NodalField,
    PhysicalTransient,
)

if TYPE_CHECKING:
    from ressort.store.hdf5 import ResultsStore


def read_back(concept: Any, store: ResultsStore) -> Any:
    """``concept`` with its tested arrays replaced by the stored ones.

    Read once per concept and kept by the store until that concept is written again
    (``ResultsStore.memo``): a TEST_RESU of many occurrences reads the file once.
    """
    if not isinstance(concept, Concept) or not concept.name:
        return concept
    kept, view = store.memo(concept.name, ("view", id(concept)),
                            lambda: (concept, _read_back(concept, store)))
    return view if kept is concept else _read_back(concept, store)


def _read_back(concept: Concept, store: ResultsStore) -> Any:
    view = _stored_view(concept, store)
    if view is not concept:
        view.name = concept.name
    return view


def _stored_view(concept: Concept, store: ResultsStore) -> Any:
    if concept.name not in store:
        return concept
    stored = store.get(concept.name)
    if stored.type_name != concept.type_name:
        return concept
    if isinstance(concept, ModalBasis):
        return dataclasses.replace(
            concept,
            frequencies=stored.array("FREQ"), omega2=stored.array("OMEGA2"),
            mass_gene=stored.array("MASS_GENE"), stiffness_gene=stored.array("RIGI_GENE"),
            shapes=np.ascontiguousarray(np.asarray(stored.array("DEPL")).T))
    if isinstance(concept, PhysicalTransient):
        fields = {name: stored.array(name) for name in concept.fields}
        elno = {name: dataclasses.replace(cells, values=stored.array(f"{name}/values"))
                for name, cells in concept.elno.items()}
        return dataclasses.replace(concept, instants=stored.array("INST"), fields=fields,
                                   elno=elno)
    if isinstance(concept, (NodalField, GeneralizedVector)):
        return dataclasses.replace(concept, values=stored.array("values"))
    return concept  # streamed transients already read through the store
