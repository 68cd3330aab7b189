"""A case of several command files runs as one session; INCLUDE runs a unit's file.

The second file of an .export once went unread (its tests never ran, the case passed):
each test here fails if a later file, or an included one, is skipped or checked apart.
"""

from __future__ import annotations

from pathlib import Path

from ressort.cli.cases import Case
from ressort.formats.export import read_export
from ressort.interpreter.pipeline import check_deck, run_deck

FIRST = """DEBUT()
k = 4.
L = DEFI_LIST_REEL(VALE=(0., 1., 2.))
FIN()
"""


def write(folder: Path, files: dict[str, str]) -> None:
    for name, text in files.items():
        (folder / name).write_text(text)


def session(tmp_path: Path, later: str, units: str = "", extra: dict[str, str] | None = None):
    write(tmp_path, {"case.comm": FIRST, "case.com1": later, **(extra or {})})
    (tmp_path / "case.export").write_text(
        "F comm case.comm D 1\nF comm case.com1 D 1\n" + units)
    export = read_export(tmp_path / "case.export")
    case = Case(export.comm_files[0], following=export.comm_files[1:], units=export.units)
    return case


def test_an_export_lists_every_command_file_of_the_session(tmp_path: Path) -> None:
    case = session(tmp_path, "POURSUITE()\nFIN()\n")
    assert [p.name for p in case.decks] == ["case.comm", "case.com1"]


def test_the_second_file_goes_on_with_the_concepts_and_names_of_the_first(tmp_path):
    # F(t) = k t on (0, 2): F(1.5) = 6 with k = 4, a name of the first file
    case = session(tmp_path, """POURSUITE(CODE=_F(NOM='CASE'))
V = DEFI_LIST_REEL(VALE=[k * t for t in (0., 1., 2.)])
F = DEFI_FONCTION(NOM_PARA='INST', VALE_PARA=L, VALE_FONC=V)
TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=1.5, VALE_CALC=6., VALE_REFE=6.,
                        REFERENCE='ANALYTIQUE', PRECISION=1.E-12))
FIN()
""")
    result = run_deck(case.decks, case.units, tmp_path / "case.h5")
    assert result.status == "ok", result.check.diagnostics + result.messages
    assert len(result.tests) == 2 and all(t.ok for t in result.tests)  # CALC, REFE
    assert abs(result.tests[0].value - 4. * 1.5) < 1e-12


def test_a_failing_test_of_the_second_file_fails_the_case(tmp_path: Path) -> None:
    case = session(tmp_path, """POURSUITE()
F = DEFI_FONCTION(NOM_PARA='INST', VALE_PARA=L, VALE_FONC=L)
TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=1.5, VALE_CALC=1.6))
FIN()
""")
    result = run_deck(case.decks, case.units, tmp_path / "case.h5")
    assert result.status == "nook"


def test_an_error_in_the_second_file_is_found_by_the_check_at_its_line(tmp_path):
    case = session(tmp_path, """POURSUITE()
F = DEFI_FONCTION(NOM_PARA='INST', VALE_PARA=L, VALE_FONC=UNDEFINED_LIST)
FIN()
""")
    result = check_deck(case.decks, units=case.units)
    assert not result.ok
    [error] = [d for d in result.diagnostics if d.is_error]
    assert error.code == "E-NAME-UNDEFINED" and "UNDEFINED_LIST" in error.message
    assert error.span.file.endswith("case.com1") and error.span.line == 2
    assert str(tmp_path / "case.com1") in result.sources  # to quote the line


def test_the_names_of_the_first_file_are_known_to_the_check_of_the_second(tmp_path):
    case = session(tmp_path, "POURSUITE()\nG = DEFI_LIST_REEL(VALE=k)\nFIN()\n")
    assert check_deck(case.decks, units=case.units).ok
    alone = check_deck(case.following[0], units=case.units)
    assert [d.code for d in alone.diagnostics if d.is_error] == ["E-NAME-UNDEFINED"]


def test_a_later_file_must_continue_the_study(tmp_path: Path) -> None:
    case = session(tmp_path, "DEBUT()\nFIN()\n")
    result = check_deck(case.decks, units=case.units)
    assert [d.code for d in result.diagnostics if d.is_error] == ["E-SESSION-NO-POURSUITE"]


def test_include_runs_the_unit_file_in_the_deck_namespace(tmp_path: Path) -> None:
    # the included file reads k (4) and defines instants; the deck tests what it made
    case = session(tmp_path, """POURSUITE()
INCLUDE(UNITE=61)
V = DEFI_LIST_REEL(VALE=doubled)
F = DEFI_FONCTION(NOM_PARA='INST', VALE_PARA=L, VALE_FONC=V)
TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=2., VALE_CALC=16., VALE_REFE=16.,
                        REFERENCE='ANALYTIQUE', PRECISION=1.E-12))
FIN()
""", "F libr case.61 D 61\n", {"case.61": "doubled = [2 * k * t for t in (0., 1., 2.)]\n"})
    assert check_deck(case.decks, units=case.units).ok
    result = run_deck(case.decks, case.units, tmp_path / "case.h5")
    assert result.status == "ok", result.messages
    assert result.tests[0].ok and abs(result.tests[0].value - 16.) < 1e-12


def test_an_include_of_a_unit_without_file_is_refused_by_the_check(tmp_path: Path) -> None:
    case = session(tmp_path, "POURSUITE()\nINCLUDE(UNITE=62)\nFIN()\n")
    result = check_deck(case.decks, units=case.units)
    [error] = [d for d in result.diagnostics if d.is_error]
    assert error.code == "E-INCLUDE-UNIT" and error.span.line == 2


def test_an_error_inside_an_included_file_is_located_there(tmp_path: Path) -> None:
    case = session(tmp_path, "POURSUITE()\nINCLUDE(UNITE=61)\nFIN()\n",
                   "F libr case.61 D 61\n", {"case.61": "a = 1\nb = DEFI_LIST_REEL(VALE=zz)\n"})
    result = check_deck(case.decks, units=case.units)
    [error] = [d for d in result.diagnostics if d.is_error]
    assert error.code == "E-NAME-UNDEFINED" and error.span.file.endswith("case.61")
    assert error.span.line == 2 and str(tmp_path / "case.61") in result.sources


def test_an_include_of_itself_stops_at_the_depth_cap(tmp_path: Path) -> None:
    case = session(tmp_path, "POURSUITE()\nINCLUDE(UNITE=61)\nFIN()\n",
                   "F libr case.61 D 61\n", {"case.61": "INCLUDE(UNITE=61)\n"})
    result = check_deck(case.decks, units=case.units)
    assert [d.code for d in result.diagnostics if d.is_error] == ["E-INCLUDE"]
    ran = run_deck(case.decks, case.units, tmp_path / "case.h5")
    assert ran.status == "error"


def test_a_module_imported_by_the_first_file_serves_the_second(tmp_path: Path) -> None:
    # NP bound in case.comm; case.com1 and its included file use it: no false refusal,
    # while a name outside the numpy list is still refused there
    case = session(tmp_path, "POURSUITE()\nINCLUDE(UNITE=61)\nx = NP.sqrt(k) + y\n"
                             "assert x == 5.\nFIN()\n",
                   "F libr case.61 D 61\n", {"case.61": "y = NP.sum(NP.zeros(3)) + 3.\n"})
    (tmp_path / "case.comm").write_text("DEBUT()\nimport numpy as NP\nk = 4.\nFIN()\n")
    assert check_deck(case.decks, units=case.units).ok
    result = run_deck(case.decks, case.units, tmp_path / "case.h5")
    assert result.status == "ok", result.messages
    (tmp_path / "case.com1").write_text("POURSUITE()\nx = NP.load('a')\nFIN()\n")
    checked = check_deck(case.decks, units=case.units)
    assert [(d.code, d.span.line) for d in checked.diagnostics if d.is_error] == \
        [("E-NUMPY", 2)]
