"""DEBUT, POURSUITE, FIN, DETRUIRE: accepted, recorded, no effect on results."""

from __future__ import annotations

import numpy as np
import pytest
from support.context import context

from ressort.base.concepts import RealList
from ressort.base.diagnostics import DeckError, Span
from ressort.commands import session
from ressort.commands.context import RunContext


def make_ctx(command: str) -> RunContext:
    return context("case.comm", command=command, span=Span("case.comm", 1, 1, 1, 40))


def test_debut_records_the_case_name_and_changes_nothing_else():
    ctx = make_ctx("DEBUT")
    assert session.debut({"CODE": [{"NOM": "SDND111A", "NIV_PUB_WEB": "INTERNET"}],
                          "DEBUG": [{"SDVERI": "OUI"}], "PAR_LOT": "OUI"}, ctx) is None
    assert ctx.case_name == "SDND111A"
    assert [m.severity for m in ctx.messages] == ["info"] and not ctx.tests
    bare = make_ctx("DEBUT")
    session.debut({"PAR_LOT": "OUI"}, bare)
    assert bare.case_name is None


def test_poursuite_is_refused_clearly():
    with pytest.raises(DeckError) as caught:
        session.poursuite({}, make_ctx("POURSUITE"))
    diagnostic = caught.value.diagnostics[0]
    assert diagnostic.code == "E-NOT-SUPPORTED" and "POURSUITE" in diagnostic.message
    assert diagnostic.hint and diagnostic.span.line == 1


def test_fin_and_detruire_only_inform():
    ctx = make_ctx("FIN")
    assert session.fin({"FORMAT_HDF": "NON"}, ctx) is None
    assert ctx.messages[0].severity == "info" and "0 NOOK" in ctx.messages[0].message
    values = RealList(values=np.array([0.0, 1.0]))
    values.name = "LI1"
    ctx = make_ctx("DETRUIRE")
    session.detruire({"CONCEPT": [{"NOM": (values,)}], "INFO": 2}, ctx)
    assert "LI1" in ctx.messages[0].message and ctx.messages[0].severity == "info"
    assert values.values.tolist() == [0.0, 1.0]
