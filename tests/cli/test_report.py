"""The run report: live lines, the test table, JSON round trip, JUnit XML."""

from __future__ import annotations

import json
import math
import re
import xml.etree.ElementTree as ET

from ressort.base.diagnostics import Diagnostic, Span
from ressort.cli import report
from ressort.commands import context as runtime

ANSI = re.compile(r"\033\[[0-9;]*m")


def outcome(value, expected, ok=True, what="DYNATRAN NUME_ORDRE=1 DEPL NO1 DX",
            reference="NON_REGRESSION", criterion="RELATIF", tolerance=1e-6, line=212,
            legend="") -> runtime.TestOutcome:
    gap = abs(value - expected)
    error = gap / abs(expected) if criterion == "RELATIF" and expected else gap
    if criterion == "RELATIF" and not expected:
        error = 0.0 if gap == 0 else math.inf
    return runtime.TestOutcome(span=Span("decks/sdnd111a.comm", line, 1, line + 8, 12),
                       command="TEST_RESU", what=what,
                       extracted={"RESULTAT": "DYNATRAN", "NUME_ORDRE": 1, "INST": 0.13},
                       reference=reference, legend=legend, value=value, expected=expected,
                       error=error, tolerance=tolerance, criterion=criterion, ok=ok)


def sample() -> list[runtime.TestOutcome]:
    return [
        outcome(-3.5435012345678e-3, -3.5435000000000002e-3, tolerance=1e-3),
        outcome(5.96577600e-03, 5.9920299999999998e-3, reference="NON_DEFINI",
                tolerance=5e-3, line=221, legend="parabolic profile, fluid film"),
        outcome(12345678.9, 12.0, ok=False, what="MODES NUME_MODE=12 FREQ",
                criterion="ABSOLU", tolerance=0.5, line=300),
        outcome(1e-20, 0.0, ok=False, what="X", line=9),
    ]


def columns_of(table: str) -> list[list[str]]:
    """Cut every line at the column boundaries the dashed rule shows."""
    lines = table.splitlines()
    rule = lines[1]
    bounds = [(m.start(), m.end()) for m in re.finditer(r"-+", rule)]
    return [[line[a:b].strip() for a, b in bounds] for line in lines]


def test_table_columns_line_up_with_long_and_short_values():
    tests = sample()
    table = report.format_test_table(tests)
    cells = columns_of(table)
    header, rows = cells[0], cells[2:]
    assert header == ["", "WHERE", "REFERENCE", "LEGENDE", "TESTED", "VALUE", "EXPECTED",
                      "ERROR", "TOLERANCE"]
    assert [row[0] for row in rows] == ["OK", "OK", "NOOK", "NOOK"]
    assert rows[0][1] == "sdnd111a.comm:212"
    assert rows[1][3] == "parabolic profile, fluid film"
    assert rows[2][4] == "MODES NUME_MODE=12 FREQ"
    assert rows[2][5] == "1.23457e+07" and rows[2][6] == "12"
    # values shown to the digit where they differ
    assert (rows[0][5], rows[0][6]) == ("-0.003543501", "-0.0035435")
    assert rows[1][7] == "0.438 %" and rows[1][8] == "0.5 %"
    assert rows[2][7] == "1.23e+07" and rows[2][8] == "0.5 abs"
    assert rows[3][7] == "vs 0 (*)"  # no relative error against 0: explained below
    # every line is cut cleanly at the rule's boundaries; numbers are right-aligned
    lines = table.splitlines()
    bounds = [(m.start(), m.end()) for m in re.finditer(r"-+", lines[1])]
    for line in lines[2:]:
        for a, b in bounds:
            assert line[a - 1:a] in ("", " ") and line[b:b + 1] in ("", " ")
        for column in (5, 6, 7, 8):
            assert line[bounds[column][1] - 1] != " "


def test_legend_column_disappears_when_no_test_has_one():
    tests = [outcome(1.0, 1.0), outcome(2.0, 2.0)]
    table = report.format_test_table(tests)
    assert "LEGENDE" not in table
    assert columns_of(table)[2][3] == "DYNATRAN NUME_ORDRE=1 DEPL NO1 DX"


def test_colour_is_off_by_default_and_does_not_move_columns():
    tests = sample()
    plain = report.format_test_report(tests)
    assert "\033" not in plain
    assert "\033" not in report.format_command_line("DEBUT", None, 0.1)
    coloured = report.format_test_report(tests, colour=True)
    assert "\033[32m" in coloured and "\033[31m" in coloured
    assert ANSI.sub("", coloured) == plain


def test_summary_counts():
    assert report.format_test_summary(sample()) == "4 comparisons: 2 OK, 2 NOOK"
    assert report.format_test_summary(sample()[:1]) == "1 comparison: 1 OK, 0 NOOK"
    assert "no TEST_RESU" in report.format_test_table([])


def test_pairs_show_the_first_differing_digit():
    assert report.format_pair(1.0, 1.0000001) == ("1", "1.0000001")
    assert report.format_pair(-3.5435e-3, -3.5435e-3) == ("-0.0035435", "-0.0035435")
    assert report.format_pair(0.1 + 0.2, 0.3) == ("0.30000000000000004", "0.3")
    assert report.format_pair(2, 3) == ("2", "3")
    assert report.format_pair(complex(1, 2), complex(1, 2.5)) == ("1+2j", "1+2.5j")


def test_command_lines_and_durations():
    line = report.format_command_line("DYNA_VIBRA", Span("a.comm", 112, 1, 140, 2), 12.34,
                                      result="DYNAMOD1")
    assert "DYNA_VIBRA" in line and "→ DYNAMOD1" in line and "line 112" in line
    assert line.endswith("12.3 s")
    short = report.format_command_line("FIN", Span("a.comm", 9, 1, 9, 6), 0.0004)
    assert len(short) == len(line) and short.endswith("0.000 s")
    assert report.format_duration(125) == "2 min 05 s"
    assert report.format_duration(7322) == "2 h 02 min"
    assert "line 5" in report.format_command_start("LIRE_MAILLAGE", Span("a", 5, 1, 5, 9))


def test_json_round_trip_keeps_every_field():
    tests = sample() + [outcome(complex(1, 2), complex(1, 2), what="C")]
    commands = [report.CommandTiming("DEBUT", Span("a.comm", 1, 1, 1, 8), 0.001),
                report.CommandTiming("DYNA_VIBRA", Span("a.comm", 112, 1, 140, 2), 12.5,
                                     "DYNAMOD1")]
    diagnostics = [Diagnostic("W-LIST-STEP", "PAS does not divide", Span("a.comm", 3, 1, 3, 9),
                              hint="use NOMBRE", severity="warning")]
    record = report.run_to_json("decks/sdnd111a.comm", "nook", commands, tests, diagnostics)
    text = json.dumps(record, allow_nan=False)
    assert json.loads(text) == record
    assert record["summary"] == {"comparisons": 5, "ok": 3, "nook": 2}
    assert record["seconds"] == 12.501
    assert record["commands"][1] == {"name": "DYNA_VIBRA", "result": "DYNAMOD1", "line": 112,
                                     "file": "a.comm", "seconds": 12.5}
    assert record["tests"][3]["error"] == "inf"
    assert record["tests"][0]["span"]["line"] == 212
    assert record["diagnostics"][0]["code"] == "W-LIST-STEP"
    back = [report.outcome_from_json(t) for t in json.loads(text)["tests"]]
    assert back == tests


def test_json_accepts_the_interpreters_command_events_as_mappings():
    record = report.run_to_json("x.comm", "ok", [{"name": "FIN", "span": None, "seconds": 0.5,
                                                  "result": None}], [], [], seconds=1.0)
    assert record["commands"] == [{"name": "FIN", "result": None, "line": None, "file": None,
                                   "seconds": 0.5}]
    assert record["seconds"] == 1.0 and record["status"] == "ok"


def test_junit_is_well_formed_with_failures_and_errors():
    tests = sample()
    error = Diagnostic("E-TEST-ORDER", "no stored instant matches 0.27",
                       Span("decks/sdnd111a.comm", 400, 1, 400, 9), hint="nearest: 0.2684")
    text = report.run_to_junit("decks/sdnd111a.comm", tests, [error], seconds=3.25)
    assert text.startswith('<?xml version="1.0" encoding="UTF-8"?>')
    root = ET.fromstring(text.split("\n", 1)[1])
    assert root.tag == "testsuites"
    (suite,) = root.findall("testsuite")
    assert suite.get("name") == "sdnd111a"
    assert (suite.get("tests"), suite.get("failures"), suite.get("errors")) == ("5", "2", "1")
    cases = suite.findall("testcase")
    assert len(cases) == 5 and len({c.get("name") for c in cases}) == 5
    assert cases[0].find("failure") is None
    failure = cases[2].find("failure")
    assert failure is not None and failure.get("type") == "NOOK"
    assert "MODES NUME_MODE=12 FREQ" in failure.get("message")
    assert "tolerance" in failure.text and "RESULTAT = DYNATRAN" in failure.text
    assert cases[2].get("line") == "300"
    run_error = cases[4].find("error")
    assert run_error is not None and run_error.get("type") == "E-TEST-ORDER"
    assert "hint: nearest: 0.2684" in run_error.text
    assert root.get("time") == "3.250"


def test_junit_document_sums_several_decks():
    one = report.junit_testsuite("a.comm", [outcome(1.0, 1.0)])
    two = report.junit_testsuite("b.comm", [outcome(1.0, 2.0, ok=False)])
    root = ET.fromstring(report.junit_document([one, two]).split("\n", 1)[1])
    assert (root.get("tests"), root.get("failures")) == ("2", "1")
    assert [s.get("name") for s in root] == ["a", "b"]


def test_a_relative_test_against_zero_explains_itself_and_suggests_absolu():
    tests = sample()
    text = report.format_test_report(tests)
    assert "inf %" not in text
    notes = text.split("\n\n")[0].splitlines()[-3:]
    assert notes[0].startswith("  (*) line 9: the expected value is 0")
    assert "CRITERE='ABSOLU'" in notes[1] and "ressort bless" in notes[2]
    # a passing test against 0 (the value is 0 too) needs no note
    assert "(*)" not in report.format_test_report([outcome(0.0, 0.0)])
    messages = [f.get("message") for f in
                ET.fromstring(report.run_to_junit("d.comm", tests)).iter("failure")]
    assert "CRITERE='ABSOLU'" in messages[-1] and "CRITERE" not in messages[0]


def test_digits_fixes_the_number_of_significant_digits():
    assert report.format_pair(1.0, 1.0000001, digits=3) == ("1", "1")
    # 17 digits: every bit, written no longer than it takes to read back exactly
    assert report.format_pair(0.1 + 0.2, 2.0, digits=17) == ("0.30000000000000004", "2")
    assert report.format_pair(0.1, 2.0, digits=17) == ("0.1", "2")
    table = report.format_test_table(sample(), digits=12)
    assert "-0.00354350123457" in table
