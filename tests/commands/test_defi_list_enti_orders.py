"""DEFI_LIST_ENTI(OPERATION='NUME_ORDRE'): the orders of a result whose parameter lies in
INTERV_R (to 2015) or in any of the INTERVALLE/VALE intervals (since 2015-04-24)."""

from __future__ import annotations

import numpy as np
import pytest
from support.context import context
from support.diagnostics import error_of

from ressort.base.concepts import DofNumbering, Mesh, ModalBasis, Model
from ressort.commands.calculus import defi_list_enti


def basis(frequencies: list[float]) -> ModalBasis:
    mesh = Mesh(node_names=["N1"], coords=np.zeros((1, 3)), cell_names=[], cell_types=[],
                cell_nodes=[])
    model = Model(mesh=mesh, elements=[], node_components={0: ("DX",)})
    numbering = DofNumbering(model=model, dofs=[(0, "DX")], blocked=np.zeros(1, dtype=bool),
                             imposed_values=np.zeros(1))
    f = np.asarray(frequencies)
    modes = ModalBasis(numbering=numbering, frequencies=f, omega2=(2 * np.pi * f) ** 2,
                       shapes=np.ones((1, f.size)), mass_gene=np.ones(f.size),
                       stiffness_gene=(2 * np.pi * f) ** 2)
    modes.name = "MODES"
    return modes


MODES = basis([1.0, 2.5, 4.0, 7.5, 9.0])


def orders(**keywords) -> list[int]:
    args = {"OPERATION": "NUME_ORDRE", "RESULTAT": MODES, "PARAMETRE": "FREQ", **keywords}
    return defi_list_enti(args, context(command="DEFI_LIST_ENTI")).values.tolist()


def test_one_closed_interval_the_2013_way():
    assert orders(INTERV_R=(2.5, 7.5)) == [2, 3, 4]


def test_several_intervals_give_the_orders_in_any_of_them():
    # 1.0 and 9.0 in two separate intervals, 4.0 in two overlapping ones (kept once)
    assert orders(INTERVALLE=[{"VALE": (0.5, 1.5)}, {"VALE": (3.0, 5.0)},
                              {"VALE": (3.9, 4.1)}, {"VALE": (8.0, 10.0)}]) == [1, 3, 5]


def test_intervals_holding_no_order_are_refused():
    code, message, _ = error_of(lambda: orders(INTERVALLE=[{"VALE": (1.1, 1.2)},
                                                           {"VALE": (5.0, 6.0)}]))
    assert code == "E-LIST-EMPTY" and "[1.1, 1.2], [5, 6]" in message


@pytest.mark.parametrize("keywords", ["", "INTERV_R=(1., 2.), INTERVALLE=_F(VALE=(1., 2.))"])
def test_the_catalog_wants_one_of_the_two_forms(keywords: str) -> None:
    from ressort import catalog
    from ressort.syntax.parser import parse

    text = ("L = DEFI_LIST_ENTI(OPERATION='NUME_ORDRE', RESULTAT=M, PARAMETRE='FREQ'"
            + (", " + keywords if keywords else "") + ")\n")
    found = [d.code for d in catalog.validate(parse("M = CALC_MODES()\n" + text, "c.comm"))
             if d.is_error and d.span.line == 2]
    assert "E-CATALOG-RULE" in found
