"""One diagnostic per wall: keywords of one occurrence refused for one reason are merged."""

from __future__ import annotations

from ressort.base.diagnostics import Diagnostic, Span
from ressort.catalog.check import one_per_wall

SUPPORT = "imposed support motion (multi-support excitation) is not supported"


def refused(keyword: str, path: str, hint: str, line: int) -> Diagnostic:
    return Diagnostic("E-NOT-SUPPORTED", f"{keyword} is not supported by Ressort",
                      Span.point("deck.comm", line, 5), hint=hint, path=f"{path} / {keyword}")


def test_keywords_of_one_occurrence_refused_for_one_reason_are_one_diagnostic():
    found = one_per_wall([
        refused("ACCE", "DYNA_VIBRA / EXCIT[1]", SUPPORT, 10),
        refused("MODE_STAT", "DYNA_VIBRA", "static correction modes are not supported", 11),
        refused("VITE", "DYNA_VIBRA / EXCIT[1]", SUPPORT, 12),
        refused("MULT_APPUI", "DYNA_VIBRA / EXCIT[1]", SUPPORT, 13),
        refused("ACCE", "DYNA_VIBRA / EXCIT[2]", SUPPORT, 14),
    ])
    assert [(d.span.line, d.message) for d in found] == [
        (10, "ACCE, VITE and MULT_APPUI are not supported by Ressort"),
        (11, "MODE_STAT is not supported by Ressort"),
        (14, "ACCE is not supported by Ressort"),  # another occurrence: another use
    ]
    assert found[0].path == "DYNA_VIBRA / EXCIT[1] / ACCE" and found[0].hint == SUPPORT


def test_other_reasons_and_other_codes_stay_apart():
    other = Diagnostic("E-CATALOG-TYPE", "VITE expects a function", Span.point("d", 3, 1),
                       path="DYNA_VIBRA / EXCIT[1] / VITE")
    given = [refused("ACCE", "DYNA_VIBRA / EXCIT[1]", SUPPORT, 2), other,
             refused("DEPL", "DYNA_VIBRA / EXCIT[1]", "another reason", 4)]
    assert one_per_wall(given) == given


def test_a_function_of_mode_gene_parameters_is_a_known_keyword():
    from ressort import catalog
    from ressort.syntax.parser import parse

    text = """DEBUT()
MAKE_MODES(RESULTAT=CO('GENMODES'))
MASSES = RECU_FONCTION(RESU_GENE=GENMODES, NOM_PARA_RESU='MASS_GENE')
FIN()
"""
    found = [(d.code, d.span.line, d.path) for d in catalog.validate(parse(text, "d.comm"))]
    assert found == [("E-CATALOG-UNKNOWN-COMMAND", 2, "MAKE_MODES")]
