"""``ressort bless``: computed values written into VALE_CALC, every other byte kept."""

from __future__ import annotations

import math
import shutil
import stat
from pathlib import Path

import pytest

from ressort.cli.main import main

DECKS = Path(__file__).resolve().parents[2] / "decks"
FREQ = math.sqrt(800.0 / 2.0) / (2 * math.pi)  # mass_spring_1dof: k = 800 N/m, m = 2 kg


def _copy_case(tmp_path: Path, name: str) -> Path:
    for suffix in (".comm", ".mail", ".export"):
        shutil.copy(DECKS / f"{name}{suffix}", tmp_path / f"{name}{suffix}")
    return tmp_path / f"{name}.comm"


def _replace(path: Path, old: str, new: str, count: int = 1) -> None:
    text = path.read_text()
    assert text.count(old) >= count, old
    path.write_text(text.replace(old, new, count))


FUNCTION_DECK = """\
# -*- coding: latin-1 -*-
# Fonctions: a line and a formula (accents in comments: é à)
DEBUT()
a = 3.
LINE = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))
SQUARE = FORMULE(NOM_PARA='X', VALE='a*X**2 + 1')
TEST_FONCTION(VALEUR=(
    _F(FONCTION=LINE, VALE_PARA=5., VALE_CALC=0.0),      # placeholder
    _F(FONCTION=SQUARE, VALE_PARA=2.,
       VALE_CALC=0.0,
       REFERENCE='ANALYTIQUE', VALE_REFE=13., PRECISION=1.E-12),
    _F(FONCTION=SQUARE, VALE_PARA=1., VALE_CALC=2*a),    # an expression: left
    _F(FONCTION=LINE, VALE_PARA=10., VALE_CALC=(-1.E+3, 20.5, 99.)),
))
FIN()
"""


def _write_function_deck(tmp_path: Path, text: str = FUNCTION_DECK,
                         newline: str = "\r\n") -> Path:
    deck = tmp_path / "functions.comm"
    deck.write_bytes(text.replace("\n", newline).encode("latin-1"))
    return deck


def test_bless_fills_placeholders_and_keeps_every_other_byte(tmp_path, capsys):
    deck = _write_function_deck(tmp_path)
    deck.chmod(0o640)
    before = deck.read_bytes()
    assert main(["run", str(deck)]) == 1  # placeholders: NOOK
    capsys.readouterr()

    assert main(["bless", str(deck)]) == 0
    out, err = capsys.readouterr()
    after = deck.read_bytes()
    expected = (before
                .replace(b"VALE_PARA=5., VALE_CALC=0.0),", b"VALE_PARA=5., VALE_CALC=11.0),")
                .replace(b"       VALE_CALC=0.0,", b"       VALE_CALC=13.0,")
                # a list of expected values: the one compared (the nearest) is updated
                .replace(b"(-1.E+3, 20.5, 99.)", b"(-1.E+3, 21.0, 99.)"))
    assert after == expected  # CRLF, Latin-1 accents, comments, alignment all kept
    assert stat.S_IMODE(deck.stat().st_mode) == 0o640
    assert "+    _F(FONCTION=LINE, VALE_PARA=5., VALE_CALC=11.0)," in out  # the diff
    assert "-    _F(FONCTION=LINE, VALE_PARA=5., VALE_CALC=0.0)," in out
    assert "W-BLESS-EXPRESSION" in err and "2*a" in err and "4.0" in err
    assert not list(tmp_path.glob(".functions.comm.*"))  # no temporary file left

    # the expression (2*a = 6) is still wrong: only that comparison fails
    assert main(["run", str(deck), "--json"]) == 1
    import json

    record = json.loads(capsys.readouterr().out)
    failing = [t for t in record["tests"] if not t["ok"]]
    assert [t["expected"] for t in failing] == [6.0]
    assert failing[0]["value"] == 4.0


def test_bless_again_changes_nothing(tmp_path, capsys):
    deck = _write_function_deck(tmp_path, FUNCTION_DECK.replace("VALE_CALC=2*a", "VALE_CALC=4."),
                                newline="\n")
    assert main(["bless", str(deck)]) == 0
    blessed = deck.read_bytes()
    capsys.readouterr()
    assert main(["bless", str(deck)]) == 0
    assert "nothing to bless" in capsys.readouterr().out
    assert deck.read_bytes() == blessed
    assert main(["run", str(deck)]) == 0


def test_bless_refuses_when_a_reference_comparison_fails(tmp_path, capsys):
    deck = _write_function_deck(tmp_path, FUNCTION_DECK.replace("VALE_REFE=13.", "VALE_REFE=14."))
    before = deck.read_bytes()
    assert main(["bless", str(deck)]) == 1
    err = capsys.readouterr().err
    assert "not blessed" in err and "--force" in err and "ANALYTIQUE" in err
    assert deck.read_bytes() == before
    assert main(["bless", "--dry-run", "--force", str(deck)]) == 0
    assert "+       VALE_CALC=13.0," in capsys.readouterr().out
    assert deck.read_bytes() == before  # a dry run writes nothing
    assert main(["bless", "--force", str(deck)]) == 0
    assert b"VALE_CALC=13.0," in deck.read_bytes()


def test_bless_a_modern_case_through_its_export(tmp_path, capsys):
    deck = _copy_case(tmp_path, "mass_spring_1dof")
    _replace(deck, "VALE_CALC=3.183098861837907,", "VALE_CALC=3.2,")
    _replace(deck, "VALE_CALC=800.,", "VALE_CALC=0.,")
    assert main(["bless", str(tmp_path / "mass_spring_1dof.export")]) == 0
    text = deck.read_text()
    written = text.split("PARA='FREQ',")[1].split("VALE_CALC=")[1].split(",")[0]
    assert float(written) == pytest.approx(FREQ, rel=1e-14)
    assert repr(float(written)) == written  # the shortest text of the double
    assert "VALE_CALC=800.0," in text
    assert "VALE_CALC=2.," in text  # already right: written as it was
    original = (DECKS / "mass_spring_1dof.comm").read_text()
    assert text.replace(f"VALE_CALC={written},", "VALE_CALC=3.183098861837907,").replace(
        "VALE_CALC=800.0,", "VALE_CALC=800.,") == original
    assert not (tmp_path / "mass_spring_1dof.h5").exists()  # results: a temporary folder


def test_bless_an_old_deck_writes_old_non_regression_values_only(tmp_path, capsys):
    """1995 syntax: VALE + REFERENCE='NON_REGRESSION' is the value to bless; a VALE
    with REFERENCE='ANALYTIQUE' or 'SOURCE_EXTERNE' is a reference, never touched."""
    deck = _copy_case(tmp_path, "sdnd111_1995")
    _replace(deck, "VALE=4.99999888519, PRECISION=1.E-6", "VALE=5.0, PRECISION=1.E-6")
    original = deck.read_text()
    assert main(["bless", "--dry-run", str(deck)]) == 0
    out, err = capsys.readouterr()
    removed = [line for line in out.splitlines() if line.startswith("-") and "VALE=" in line]
    added = [line for line in out.splitlines() if line.startswith("+") and "VALE=" in line]
    assert len(added) == len(removed) == 9  # the frequency and 8 displacements
    assert all("REFERENCE='NON_REGRESSION'" in line for line in added)
    frequency = added[0].split("VALE=")[1].split(",")[0]
    assert float(frequency) == pytest.approx(4.9999988851909, rel=1e-13)
    assert "VALE=4.9999988851909, PRECISION=1.E-9, REFERENCE='ANALYTIQUE'" in original
    # the deck's exponents stay exponents, with every digit: -3.54283E-3 → -3.5428…E-3
    assert "+       VALE=-3.54283" in out and "E-3, PRECISION=1.E-5" in out
    # the reference-only tests of the old syntax: one note, naming all their lines
    assert err.count("W-BLESS-NOT-WRITTEN") == 1 and "9 test(s)" in err
    assert deck.read_text() == original


def test_bless_a_2002_deck_keeps_the_exponent_style(tmp_path, capsys):
    deck = _copy_case(tmp_path, "sdnd111_2002")
    _replace(deck, "VALE=-3.54283E-3, PRECISION=1.E-5", "VALE=-3.5E-3, PRECISION=1.E-5")
    assert main(["bless", str(deck)]) == 0
    text = deck.read_text()
    assert "VALE=-3.5E-3" not in text
    line = next(line for line in text.splitlines() if "PRECISION=1.E-5" in line
                and "NON_REGRESSION" in line)
    value = float(line.split("VALE=")[1].split(",")[0])
    assert value == pytest.approx(-3.54283e-3, rel=1e-5)
    assert "E-" in line.split("VALE=")[1].split(",")[0]  # 'E' as the deck writes it
    capsys.readouterr()
    assert main(["run", str(deck)]) == 0


def test_bless_leaves_a_deck_that_does_not_run(tmp_path, capsys):
    broken = FUNCTION_DECK.replace("VALE_PARA=5.", "VALE_PARA=5., X=1")
    deck = _write_function_deck(tmp_path, broken)
    before = deck.read_bytes()
    assert main(["bless", str(deck)]) == 2
    assert "not blessed" in capsys.readouterr().err
    assert deck.read_bytes() == before


def test_run_explains_placeholders_and_shows_digits(tmp_path, capsys):
    deck = _write_function_deck(tmp_path, FUNCTION_DECK.replace("VALE_PARA=5.", "VALE_PARA=1./3"),
                                newline="\n")
    assert main(["run", str(deck), "--digits", "17"]) == 1
    out = capsys.readouterr().out
    assert "inf %" not in out and "vs 0 (*)" in out
    assert "(*) line 8, line 10: the expected value is 0" in out
    assert "CRITERE='ABSOLU'" in out
    assert "1.6666666666666665" in out  # 1 + 2/3, every digit (the default shows 6)
    with pytest.raises(SystemExit):
        main(["run", str(deck), "--digits", "0"])


def test_bless_an_integer_value(tmp_path, capsys):
    deck = _copy_case(tmp_path, "mass_spring_1dof")
    _replace(deck, "    _F(RESULTAT=MODES, NUME_ORDRE=1, PARA='MASS_GENE',",
             "    _F(RESULTAT=MODES, NUME_ORDRE=1, PARA='NUME_MODE', VALE_CALC_I=0),\n"
             "    _F(RESULTAT=MODES, NUME_ORDRE=1, PARA='MASS_GENE',")
    assert main(["bless", str(deck)]) == 0
    assert "PARA='NUME_MODE', VALE_CALC_I=1)," in deck.read_text()


def _outcome(value, expected, span):
    from ressort.base.outcomes import TestOutcome

    return TestOutcome(span=span, command="TEST_TABLE", what="T", extracted={},
                       reference="NON_REGRESSION", legend="", value=value, expected=expected,
                       error=1.0, tolerance=1e-6, criterion="RELATIF", ok=False,
                       expected_span=span, expected_keyword="VALE_CALC_C")


def test_plan_writes_complex_values_in_their_own_form(tmp_path):
    """VALE_CALC_C as ('RI', re, im), ('MP', modulus, degrees) or a literal 1+2j; and
    VALE_CALC_K (a text) — by keyword name, whichever command made the outcome."""
    from ressort.base.diagnostics import Span
    from ressort.cli import bless

    deck = tmp_path / "complex.comm"
    deck.write_text("TEST_TABLE(VALE_CALC_C=('RI', 0., 0.))\n"
                    "TEST_TABLE(VALE_CALC_C=('MP', 1., 0.))\n"
                    "TEST_TABLE(VALE_CALC_C=1.5+2j)\n"
                    "TEST_TABLE(VALE_CALC_K='AB')\n")
    from ressort.syntax import ast
    from ressort.syntax.parser import parse

    spans = [node.value.span for node in ast.walk(parse(deck.read_text(), str(deck)))
             if isinstance(node, ast.Keyword)]  # where the run would locate them
    assert all(isinstance(span, Span) for span in spans) and len(spans) == 4
    tests = [_outcome(complex(3, -4), 0j, spans[0]), _outcome(2j, complex(1, 0), spans[1]),
             _outcome(complex(0.5, -1), complex(1.5, 2), spans[2]),
             _outcome("ABC", "AB", spans[3])]
    result = bless.plan(deck, tests)
    assert result.new_text == ("TEST_TABLE(VALE_CALC_C=('RI', 3.0, -4.0))\n"
                               "TEST_TABLE(VALE_CALC_C=('MP', 2.0, 90.0))\n"
                               "TEST_TABLE(VALE_CALC_C=0.5-1.0j)\n"
                               "TEST_TABLE(VALE_CALC_K='ABC')\n")
    assert result.notes == []


def test_plan_says_when_a_comparison_has_no_place_in_the_deck(tmp_path):
    from ressort.base.diagnostics import Span
    from ressort.cli import bless

    deck = tmp_path / "t.comm"
    deck.write_text("TEST_TABLE(VALE_CALC=1.)\n")
    orphan = _outcome(2.0, 1.0, None)
    elsewhere = _outcome(2.0, 1.0, Span(str(tmp_path / "other.comm"), 1, 22, 1, 24))
    result = bless.plan(deck, [orphan, elsewhere])
    assert result.edits == [] and result.new_text == deck.read_text()
    assert [n.code for n in result.notes] == ["W-BLESS-NOT-WRITTEN"] * 2
    assert "no known place" in result.notes[0].message
    assert "not written in t.comm" in result.notes[1].message


def test_bless_leaves_a_value_tested_in_a_loop(tmp_path, capsys):
    deck = tmp_path / "loop.comm"
    deck.write_text("DEBUT()\n"
                    "LINE = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))\n"
                    "for x in (1., 2.):\n"
                    "    TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA=x, VALE_CALC=0.))\n"
                    "for x in (3., 3.):  # the same value twice: one place, one value\n"
                    "    TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA=x, VALE_CALC=0.))\n"
                    "FIN()\n")
    assert main(["bless", str(deck)]) == 0
    err = capsys.readouterr().err
    assert "W-BLESS-SEVERAL" in err and "loop.comm:4:" in err and "2 times" in err
    lines = deck.read_text().splitlines()
    assert lines[3].endswith("VALE_CALC=0.))") and lines[5].endswith("VALE_CALC=7.0))")


def test_bless_test_table_values_numbers_and_texts(tmp_path, capsys):
    """TEST_TABLE is blessed by its keyword names like the other test commands: numbers
    (VALE_CALC, VALE_CALC_I) and texts (VALE_CALC_K)."""
    deck = tmp_path / "table.comm"
    deck.write_text(
        "DEBUT()\n"
        "TAB = CREA_TABLE(LISTE=(_F(PARA='N', LISTE_I=(1, 2, 3)),\n"
        "                        _F(PARA='X', LISTE_R=(0.5, 1.5, 2.5)),\n"
        "                        _F(PARA='NAMES', LISTE_K=('a', 'b', 'c'))))\n"
        "TEST_TABLE(TABLE=TAB, NOM_PARA='X', TYPE_TEST='SOMM', VALE_CALC=0.)\n"
        "TEST_TABLE(TABLE=TAB, NOM_PARA='N', TYPE_TEST='MAX', VALE_CALC_I=0)\n"
        "TEST_TABLE(TABLE=TAB, NOM_PARA='NAMES', FILTRE=_F(NOM_PARA='N', VALE_I=2),\n"
        "           VALE_CALC_K='z')\n"
        "FIN()\n")
    assert main(["run", str(deck)]) == 1
    assert main(["bless", str(deck)]) == 0
    text = deck.read_text()
    assert "TYPE_TEST='SOMM', VALE_CALC=4.5)" in text
    assert "TYPE_TEST='MAX', VALE_CALC_I=3)" in text
    assert "VALE_CALC_K='b')" in text
    capsys.readouterr()
    assert main(["run", str(deck)]) == 0


def test_bless_writes_each_command_file_of_a_session(tmp_path, capsys):
    # the first file's test and the second file's test are each blessed in their file
    (tmp_path / "s.comm").write_text(
        "DEBUT()\nL = DEFI_LIST_REEL(VALE=(0., 2.))\n"
        "F = DEFI_FONCTION(NOM_PARA='INST', VALE_PARA=L, VALE_FONC=L)\n"
        "TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=1., VALE_CALC=9.))\nFIN()\n")
    (tmp_path / "s.com1").write_text(
        "POURSUITE()\nTEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=0.5, VALE_CALC=9.))\n"
        "FIN()\n")
    (tmp_path / "s.export").write_text("F comm s.comm D 1\nF comm s.com1 D 1\n")
    assert main(["bless", str(tmp_path / "s.export")]) == 0
    assert "VALE_CALC=1.0" in (tmp_path / "s.comm").read_text()
    assert "VALE_CALC=0.5" in (tmp_path / "s.com1").read_text()
    assert main(["run", str(tmp_path / "s.export")]) == 0
