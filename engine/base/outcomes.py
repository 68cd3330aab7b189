"""The outcome of one comparison of TEST_RESU, TEST_FONCTION or TEST_TABLE.

It lives at the bottom layer because three layers speak of it: the commands that make
it, the results store that writes it to /tests, and the CLI that reports and blesses it.
"""

from __future__ import annotations

from typing import Any

from ressort.base.diagnostics import Span
from ressort.base.records import record


@record
class TestOutcome:
    """One comparison made by TEST_RESU / TEST_FONCTION / TEST_TABLE."""

    __test__ = False  # not a pytest test class, despite its name

    span: Span | None  # location of the TEST_* call in the deck
    command: str  # 'TEST_RESU'
    what: str  # human description of the extracted quantity
    extracted: dict[str, Any]  # RESULTAT, NUME_ORDRE/INST, NOM_CHAM, NOEUD, NOM_CMP, PARA...
    reference: str  # 'NON_REGRESSION', 'ANALYTIQUE', 'SOURCE_EXTERNE', 'AUTRE_ASTER', 'NON_DEFINI'
    legend: str
    value: float | complex | int
    expected: float | complex | int
    error: float  # relative (as a fraction) or absolute error, per criterion
    tolerance: float
    criterion: str  # 'RELATIF' | 'ABSOLU'
    ok: bool
    # where the expected value is written (the value of VALE_CALC, VALE_REFE…) and that
    # keyword's name: ``ressort bless`` writes computed values there
    expected_span: Span | None = None
    expected_keyword: str | None = None
    # a zero VALE_CALC without ORDRE_GRANDEUR in a deck of 2014 or later: not compared,
    # reported SKIP (and not a failure), as the reference does since 2014-01-31
    skipped: bool = False

    @property
    def status(self) -> str:
        if self.skipped:
            return "SKIP"
        return "OK" if self.ok else "NOOK"
