"""The methods modern decks call on concepts (dialect_modern.md §3.2): an explicit list.

Decks of 2016–2020 read their results from Python: ``T.LIST_ARCH()``, ``T.FORCE_NORMALE(1)``,
``T.VARI_INTERNE(1)`` of a generalized transient, ``F.Absc()``, ``F.Ordo()``,
``F.Valeurs()`` of a function, ``L.getValues()`` of a list of reals. Those, and only
those, are reachable; each returns plain deck values (lists, numbers, numpy arrays that
the array caps already bound), never the concept's internals. What each returns is the
2020 reference's (function_ext, dynamicresults_ext), as far as Ressort stores it:
``VARI_INTERNE`` of a DIS_CHOC holds the 13 first internal variables of the reference
(normal force, two tangential forces, the local positions of both nodes, the normal and
tangential velocities, the stick flag); the 7 friction memory variables it also lists
are not stored by Ressort and are not returned.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np

from ressort.base.concepts import ComplexFunction, Function, GeneralizedTransient, RealList

#: names a static check accepts after a dot (the run checks the receiver's type)
CONCEPT_METHOD_NAMES = frozenset({"LIST_ARCH", "FORCE_NORMALE", "VARI_INTERNE", "Absc",
                                  "Ordo", "Valeurs", "getValues"})


class ConceptMethodError(ValueError):
    """A concept method called with a bad argument (located by the evaluator)."""


def _choc_index(result: GeneralizedTransient, index: Any) -> int:
    if isinstance(index, bool) or not isinstance(index, int | np.integer):
        raise ConceptMethodError(f"the nonlinearity number must be an integer, not {index!r}")
    count = len(result.chocs)
    if count == 0:
        raise ConceptMethodError("the transient has no nonlinearity "
                                 "(a linear run)")
    if not 1 <= int(index) <= count:
        raise ConceptMethodError(f"nonlinearity {int(index)} does not exist: the transient "
                                 f"has {count} (numbered from 1)")
    return int(index) - 1


def _column(result: GeneralizedTransient, name: str) -> np.ndarray:
    return np.asarray(result.column(f"choc/{name}"), dtype=np.float64)


def _list_arch(result: GeneralizedTransient) -> list[float]:
    return [float(t) for t in np.asarray(result.instants, dtype=np.float64)]


def _force_normale(result: GeneralizedTransient, index: Any = 1) -> np.ndarray:
    return _column(result, "FORCE_NORMALE")[:, _choc_index(result, index)].copy()


def _vari_interne(result: GeneralizedTransient, index: Any = 1,
                  describe: Any = True) -> np.ndarray:
    choc = _choc_index(result, index)
    rows = len(result.instants)
    parts = [_column(result, "FORCE_NORMALE")[:, choc].reshape(rows, 1),
             _column(result, "FORCE_TANGENTIELLE")[:, choc, :].reshape(rows, 2),
             _column(result, "POSITION_1")[:, choc, :].reshape(rows, 3),
             _column(result, "POSITION_2")[:, choc, :].reshape(rows, 3),
             _column(result, "VITESSE_NORMALE")[:, choc].reshape(rows, 1),
             _column(result, "VITESSE_TANGENTIELLE")[:, choc, :].reshape(rows, 2),
             _column(result, "ADHERENCE")[:, choc].reshape(rows, 1)]
    return np.hstack(parts)


def _valeurs(function: Function) -> tuple[Any, ...]:
    x = np.asarray(function.abscissae, dtype=np.float64).copy()
    y = np.asarray(function.ordinates)
    if isinstance(function, ComplexFunction) or np.iscomplexobj(y):
        return x, np.real(y).astype(np.float64), np.imag(y).astype(np.float64)
    return x, y.astype(np.float64).copy()


def _absc(function: Function) -> np.ndarray:
    return np.asarray(function.abscissae, dtype=np.float64).copy()


def _ordo(function: Function) -> np.ndarray:
    return np.asarray(function.ordinates).copy()


def _get_values_function(function: Function) -> list[float]:
    """A real function's ``getValues()``: the abscissae, then the ordinates (flat)."""
    return [float(v) for v in np.asarray(function.abscissae, dtype=np.float64)] + \
        [float(v) for v in np.asarray(function.ordinates, dtype=np.float64)]


def _list_values(values: RealList) -> list[float]:
    return [float(v) for v in np.asarray(values.values, dtype=np.float64)]


_BY_TYPE: tuple[tuple[type, dict[str, Callable[..., Any]]], ...] = (
    (GeneralizedTransient, {"LIST_ARCH": _list_arch, "FORCE_NORMALE": _force_normale,
                            "VARI_INTERNE": _vari_interne}),
    (Function, {"Absc": _absc, "Ordo": _ordo, "Valeurs": _valeurs,
                "getValues": _get_values_function}),
    (RealList, {"getValues": _list_values, "Valeurs": _list_values}),
)


def concept_method(value: Any, name: str) -> Callable[..., Any] | None:
    """The method ``value.name`` of a concept if a deck may call it, else None."""
    for kind, methods in _BY_TYPE:
        if isinstance(value, kind) and name in methods:
            return functools.partial(methods[name], value)
    return None


def method_names_of(value: Any) -> list[str]:
    return sorted({name for kind, methods in _BY_TYPE if isinstance(value, kind)
                   for name in methods})


def table_cell(table: Any, key: Any) -> Any:
    """``TAB['PARA', row]`` (the reference's table_sdaster.__getitem__): the cell of
    column PARA in row ``row``, rows numbered from 1; ConceptMethodError when the key is
    not such a pair, the column does not exist, the row is beyond the table or the cell
    is empty."""
    if not (isinstance(key, tuple) and len(key) == 2 and isinstance(key[0], str)
            and isinstance(key[1], int | np.integer) and not isinstance(key[1], bool)):
        raise ConceptMethodError(f"a table is read as TABLE['PARA', row], not with {key!r}")
    name, row = key[0], int(key[1])
    if name not in table.types:
        raise ConceptMethodError(f"the table has no column {name!r} (it has: "
                                 f"{', '.join(table.columns)})")
    if not 1 <= row <= len(table.rows):
        raise ConceptMethodError(f"row {row} does not exist: the table has "
                                 f"{len(table.rows)} row(s), numbered from 1")
    value = table.rows[row - 1].get(name)
    if value is None:
        raise ConceptMethodError(f"the cell {name!r} of row {row} is empty")
    return value
