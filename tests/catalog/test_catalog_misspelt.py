"""A misspelt keyword is one diagnostic, with a did-you-mean that is right."""

from __future__ import annotations

import pytest

from ressort import catalog
from ressort.base.diagnostics import DeckError, Span
from ressort.catalog import check
from ressort.catalog.schema import REAL, Simple

SPAN = Span("deck.comm", 3, 1, 3, 40)


def _errors(command: str, **keywords) -> list:
    with pytest.raises(DeckError) as caught:
        catalog.bind(command, keywords, span=SPAN)
    return caught.value.diagnostics


def _mesh():
    """A stand-in mesh concept: only its type and its name matter to the catalog."""
    mesh = type("FakeMesh", (), {"type_name": "maillage"})()
    mesh.name = "MESH"
    return mesh


def test_a_misspelt_mandatory_keyword_is_one_diagnostic_naming_it():
    [diagnostic] = _errors("AFFE_MODELE", MAILLAGE=_mesh(), AFFE={
        "TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISTION": "DIS_T"})
    assert diagnostic.code == "E-CATALOG-UNKNOWN-KEYWORD"
    assert diagnostic.hint == "did you mean MODELISATION?"  # not also "missing, add ..."


def test_a_did_you_mean_never_names_a_keyword_already_given():
    [diagnostic] = _errors("AFFE_MODELE", MAILLAGE=_mesh(), AFFE={
        "TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T",
        "MODELISTION": "DIS_T"})
    assert diagnostic.code == "E-CATALOG-UNKNOWN-KEYWORD"
    assert "MODELISATION" not in (diagnostic.hint or "")


def test_a_missing_keyword_of_three_reals_is_shown_with_three():
    normal = Simple("NORM_OBST", REAL, mandatory=True, min=3, max=3)
    assert check._example(normal) == "(1.0, 1.0, 1.0)"
    assert check._example(Simple("JEU", REAL)) == "1.0"
