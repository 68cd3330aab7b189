"""Keywords of the 2014–2020 catalogs that the internal (2013) catalog accepts as they
are, with their dated defaults (dialect_modern.md §1.9, Appendix A)."""

from __future__ import annotations

import pytest

from ressort import catalog
from ressort.syntax.parser import parse


def errors(text: str) -> list[str]:
    return [d.code for d in catalog.validate(parse(text, "case.comm")) if d.is_error]


@pytest.mark.parametrize("text", [
    "IMPR_RESU(FORMAT='MED', UNITE=81, PROC0='NON', RESU=_F(MAILLAGE=MA))\n",
    "FIN(PROC0='OUI')\n",
])
def test_proc0_is_accepted(text: str) -> None:
    assert errors("MA = LIRE_MAILLAGE()\n" + text) == []


@pytest.mark.parametrize("text", [
    "IMPR_RESU(FORMAT='MED', PROC0='PEUT-ETRE', RESU=_F(MAILLAGE=MA))\n",
    "FIN(PROC0=1)\n",
])
def test_proc0_takes_oui_or_non(text: str) -> None:
    assert errors("MA = LIRE_MAILLAGE()\n" + text) != []


def test_defi_constante_needs_its_value() -> None:
    assert errors("C = DEFI_CONSTANTE(VALE=2.)\n") == []
    assert "E-CATALOG-MISSING" in errors("C = DEFI_CONSTANTE(NOM_RESU='X')\n")
