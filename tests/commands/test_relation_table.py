"""POST_DYNA_MODA_T RELA_EFFO_DEPL (postpro.md §7.5): the phases where the relation acts,
computed from the archived displacements and the RELATION itself."""

from __future__ import annotations

import numpy as np
import pytest
from support.context import context

from ressort.base.concepts import Function
from ressort.base.diagnostics import DeckError
from ressort.commands.relation_table import phases, relation_table


class Result:
    """A transient as POST_DYNA_MODA_T reads it: instants, DEPL, its relations."""

    name = "TRAN"

    def __init__(self, q: np.ndarray, function) -> None:
        self.instants = np.arange(q.shape[0]) * 0.1
        self._q = q
        self.relations = [{"kind": "DEPL", "node": "N1", "component": "DX",
                           "function": function, "shape": np.array([2.0])}]

    def column(self, name: str) -> np.ndarray:
        return self._q


def dead_zone() -> Function:
    """f(x) = 0 for |x| ≤ 1, −(x ∓ 1) beyond (tabulated)."""
    function = Function(abscissae=np.array([-10.0, -1.0, 1.0, 10.0]),
                        ordinates=np.array([9.0, 0.0, 0.0, -9.0]), parameter="DX", result="FX",
                        left="EXCLU", right="EXCLU")
    function.name = "DEAD"
    return function


def test_phases_are_the_runs_where_the_law_acts() -> None:
    x = np.array([0.0, 0.4, 0.9, 0.4, -0.2, -0.8, -0.3, 0.6, 0.7])
    q = x[:, None] / 2.0  # ψ = 2
    table = relation_table(Result(q, dead_zone()), {"NOEUD": "N1", "NOM_CMP": "DX"},
                           context("deck.comm", command="POST_DYNA_MODA_T"))
    assert table.rows == []  # never beyond the dead zone
    x = np.array([0.0, 1.5, 3.0, 0.5, -0.2, -2.5, -1.2, 0.6, 4.0])
    table = relation_table(Result(x[:, None] / 2.0, dead_zone()),
                           {"NOEUD": "N1", "NOM_CMP": "DX"},
                           context("deck.comm", command="POST_DYNA_MODA_T"))
    assert [tuple(round(r[k], 12) for k in ("PHASE", "INST_INIT", "INST_FIN", "MAXI",
                                            "INST_MAXI")) for r in table.rows] == [
        (1, 0.1, 0.2, 3.0, 0.2), (2, 0.5, 0.6, -2.5, 0.5), (3, 0.8, 0.8, 4.0, 0.8)]
    assert table.rows[0]["RELATION"] == "DEAD" and table.rows[0]["CMP"] == "DX"


def test_a_run_to_the_end_ends_at_the_last_instant_and_ties_keep_the_first() -> None:
    rows = phases(np.array([0.0, 1.0, 2.0, 3.0]), np.array([2.0, -2.0, 1.0, 0.5]),
                  np.array([True, True, True, True]))
    assert rows == [{"PHASE": 1, "INST_INIT": 0.0, "INST_FIN": 3.0, "MAXI": 2.0,
                     "INST_MAXI": 0.0}]


def test_an_unknown_relation_is_refused() -> None:
    with pytest.raises(DeckError) as caught:
        relation_table(Result(np.zeros((3, 1)), dead_zone()), {"NOEUD": "N2", "NOM_CMP": "DX"},
                       context("deck.comm", command="POST_DYNA_MODA_T"))
    assert [d.code for d in caught.value.diagnostics] == ["E-PDMT-RELATION"]
