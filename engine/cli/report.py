"""The run report: live command lines, the TEST_RESU table, JSON and JUnit XML.

Pure formatting: every function takes plain values (TestOutcome, Diagnostic, command
timings) and returns text, a dict or an XML element; the CLI decides where they go and
whether the stream is a terminal (``colour``, off by default). Numbers in the table
carry just enough digits to show where a value and its expected value differ; JSON
and JUnit keep the full values.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ressort.base.diagnostics import Diagnostic, Span
from ressort.base.outcomes import TestOutcome
from ressort.base.records import record

JSON_FORMAT_VERSION = 1
NO_TEST = "W-NO-TEST"  # the warning of a deck that ran without testing anything

_GREEN, _RED, _YELLOW, _BOLD, _DIM, _RESET = (
    "\033[32m", "\033[31m", "\033[33m", "\033[1m", "\033[2m", "\033[0m")


@record(frozen=True)
class CommandTiming:
    """One executed command (the interpreter's CommandEvent has the same fields)."""

    name: str
    span: Span | None
    seconds: float
    result: str | None = None


def _paint(text: str, code: str, colour: bool) -> str:
    return f"{code}{text}{_RESET}" if colour and text else text


# ----------------------------------------------------------------------------- live lines


def format_duration(seconds: float) -> str:
    """``0.004 s``, ``12.3 s``, ``2 min 05 s``: readable at a glance, aligned on 's'."""
    if seconds < 10:
        return f"{seconds:.3f} s"
    if seconds < 60:
        return f"{seconds:.1f} s"
    minutes, rest = divmod(int(round(seconds)), 60)
    if minutes < 60:
        return f"{minutes} min {rest:02d} s"
    hours, minutes = divmod(minutes, 60)
    return f"{hours} h {minutes:02d} min"


def format_command_start(name: str, span: Span | None, colour: bool = False) -> str:
    """The line shown while a (long) command runs."""
    where = f"line {span.line}" if span else ""
    return f"  {_paint(name, _BOLD, colour)} ({where}) …" if where else f"  {name} …"


def format_command_line(name: str, span: Span | None, seconds: float,
                        result: str | None = None, colour: bool = False) -> str:
    """One line per finished command: name, concept produced, deck line, elapsed time."""
    where = f"line {span.line}" if span else ""
    produced = f"→ {result}" if result else ""
    head = f"  {name:<20} {produced:<16} {where:>10}"
    duration = f"{format_duration(seconds):>12}"
    if colour:
        head = f"  {_BOLD}{name:<20}{_RESET} {produced:<16} {_DIM}{where:>10}{_RESET}"
    return f"{head} {duration}".rstrip()


# ----------------------------------------------------------------------------- numbers


def format_pair(value: Any, expected: Any, digits: int | None = None) -> tuple[str, str]:
    """Both numbers with as many significant digits as it takes to tell them apart, or
    with ``digits`` significant digits when given (``--digits N``: 17 shows every bit)."""
    if _is_integer(value) and _is_integer(expected):
        return str(int(value)), str(int(expected))
    if digits is not None:
        return _number(value, digits), _number(expected, digits)
    digits = _digits_to_differ(value, expected)
    return _number(value, digits), _number(expected, digits)


def _is_integer(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _digits_to_differ(a: Any, b: Any) -> int:
    parts_a, parts_b = _parts(a), _parts(b)
    if not all(math.isfinite(x) for x in parts_a + parts_b):
        return 6
    if parts_a == parts_b:
        for digits in range(6, 18):
            if all(float(f"{x:.{digits}g}") == x for x in parts_a):
                return digits
        return 17
    for digits in range(6, 18):
        if any(f"{x:.{digits}g}" != f"{y:.{digits}g}" for x, y in zip(parts_a, parts_b,
                                                                          strict=True)):
            return digits
    return 17


def _parts(value: Any) -> list[float]:
    if isinstance(value, complex):
        return [value.real, value.imag]
    return [float(value), 0.0]


def _number(value: Any, digits: int) -> str:
    if _is_integer(value):
        return str(value)
    if isinstance(value, complex):
        return (f"{value.real:.{_enough(value.real, digits)}g}"
                f"{value.imag:+.{_enough(value.imag, digits)}g}j")
    return f"{float(value):.{_enough(float(value), digits)}g}"


def _enough(x: float, digits: int) -> int:
    """``digits``, or fewer when they already spell ``x`` exactly (0.3, not 0.2999…)."""
    if not math.isfinite(x):
        return digits
    # at least the integer digits of x, so that 800 prints as 800, not 8e+02
    start = max(1, int(math.floor(math.log10(abs(x)))) + 1) if 1.0 <= abs(x) < 1e15 else 1
    for shorter in range(min(start, digits), digits):
        if float(f"{x:.{shorter}g}") == x:
            return shorter
    return digits


def format_error(outcome: TestOutcome) -> str:
    """Relative errors in %, absolute errors as they are."""
    error = outcome.error
    if math.isnan(error):
        return "nan"
    if outcome.criterion == "RELATIF":
        if against_zero(outcome):  # no relative error exists against 0
            return "vs 0 (*)"
        return "inf %" if math.isinf(error) else f"{error * 100:.3g} %"
    return "inf" if math.isinf(error) else f"{error:.3g}"


def against_zero(outcome: TestOutcome) -> bool:
    """A relative test of a non-zero value against 0, which nothing but 0 passes."""
    return (outcome.criterion == "RELATIF" and not outcome.ok and _is_zero(outcome.expected)
            and not _is_zero(outcome.value))


def _is_zero(value: Any) -> bool:
    try:
        return complex(value) == 0
    except (TypeError, ValueError):
        return False


def zero_notes(tests: Sequence[TestOutcome]) -> list[str]:
    """Why a NOOK against 0 with a relative tolerance can never pass, and what to do."""
    spans = [o.expected_span or o.span for o in tests if against_zero(o)]
    lines = sorted({span.line if span else 0 for span in spans})
    if not lines:
        return []
    where = ", ".join(f"line {line}" for line in lines)
    return [f"(*) {where}: the expected value is 0 and the tolerance is relative "
            "(CRITERE='RELATIF', the default), so only exactly 0 passes.",
            "    If 0 is the answer, test it with CRITERE='ABSOLU' and an absolute "
            "tolerance (TOLE_MACHINE, PRECISION);",
            "    if VALE_CALC=0. is a placeholder, `ressort bless` writes the computed value."]


def format_tolerance(outcome: TestOutcome) -> str:
    if outcome.criterion == "RELATIF":
        return f"{outcome.tolerance * 100:.3g} %"
    return f"{outcome.tolerance:.3g} abs"


# ----------------------------------------------------------------------------- table

_COLUMNS = ("", "WHERE", "REFERENCE", "LEGENDE", "TESTED", "VALUE", "EXPECTED", "ERROR",
            "TOLERANCE")
_RIGHT = {"VALUE", "EXPECTED", "ERROR", "TOLERANCE"}


def _location(span: Span | None) -> str:
    return f"{Path(span.file).name}:{span.line}" if span else "-"


def table_rows(tests: Sequence[TestOutcome], digits: int | None = None) -> list[list[str]]:
    """The table's cells, one row per comparison (no colour, no padding)."""
    rows = []
    for outcome in tests:
        value, expected = format_pair(outcome.value, outcome.expected, digits)
        rows.append([outcome.status, _location(outcome.span), outcome.reference,
                     outcome.legend or "", outcome.what, value, expected,
                     format_error(outcome), format_tolerance(outcome)])
    return rows


def format_test_table(tests: Sequence[TestOutcome], colour: bool = False,
                      digits: int | None = None) -> str:
    """Aligned table of every comparison; status coloured only when asked."""
    if not tests:
        return "  no TEST_RESU / TEST_FONCTION comparison in this deck"
    rows = table_rows(tests, digits)
    columns = [i for i, title in enumerate(_COLUMNS)
               if title != "LEGENDE" or any(row[i] for row in rows)]
    widths = {i: max(len(_COLUMNS[i]), *(len(row[i]) for row in rows)) for i in columns}
    widths[0] = 4

    def line(cells: Sequence[str], header: bool = False) -> str:
        out = []
        for i in columns:
            cell = cells[i]
            padded = cell.rjust(widths[i]) if _COLUMNS[i] in _RIGHT else cell.ljust(widths[i])
            if i == 0 and not header:
                padded = _paint(padded, _GREEN if cell == "OK" else _BOLD + _RED, colour)
            out.append(padded)
        return "  " + "  ".join(out).rstrip()

    header = line(list(_COLUMNS), header=True)
    if colour:
        header = _BOLD + header + _RESET
    rule = "  " + "  ".join("-" * widths[i] for i in columns)
    return "\n".join([header, rule, *(line(row) for row in rows)])


def format_test_summary(tests: Sequence[TestOutcome], colour: bool = False) -> str:
    """``12 comparisons: 11 OK, 1 NOOK``."""
    ok = sum(1 for t in tests if t.ok)
    nook = len(tests) - ok
    text = f"{len(tests)} comparison{'s' if len(tests) != 1 else ''}: {ok} OK, {nook} NOOK"
    return _paint(text, (_GREEN if nook == 0 else _BOLD + _RED), colour and bool(tests))


def format_test_report(tests: Sequence[TestOutcome], colour: bool = False,
                       digits: int | None = None) -> str:
    notes = "".join(f"\n  {note}" for note in zero_notes(tests))
    return (f"{format_test_table(tests, colour, digits)}{notes}\n\n"
            f"  {format_test_summary(tests, colour)}")


# ----------------------------------------------------------------------------- JSON


def _json_number(value: Any) -> Any:
    """JSON has no inf/nan/complex: spell them so they survive a round trip."""
    if isinstance(value, bool):
        return value
    if isinstance(value, complex):
        return {"real": _json_number(value.real), "imag": _json_number(value.imag)}
    if isinstance(value, int):
        return value
    value = float(value)
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return value


def _from_json_number(value: Any) -> Any:
    if isinstance(value, dict):
        return complex(_from_json_number(value["real"]), _from_json_number(value["imag"]))
    if isinstance(value, str):
        return float(value)
    return value


def _json_value(value: Any) -> Any:
    if isinstance(value, (int, float, complex)) and not isinstance(value, bool):
        return _json_number(value)
    if isinstance(value, (list, tuple)):
        return [_json_value(v) for v in value]
    if isinstance(value, Mapping):
        return {str(k): _json_value(v) for k, v in value.items()}
    if value is None or isinstance(value, (str, bool)):
        return value
    if hasattr(value, "item"):  # numpy scalar
        return _json_value(value.item())
    return str(value)


def _span_json(span: Span | None) -> dict[str, Any] | None:
    if span is None:
        return None
    return {"file": span.file, "line": span.line, "col": span.col,
            "end_line": span.end_line, "end_col": span.end_col}


def outcome_to_json(outcome: TestOutcome) -> dict[str, Any]:
    return {
        "status": outcome.status,
        "ok": outcome.ok,
        "command": outcome.command,
        "span": _span_json(outcome.span),
        "what": outcome.what,
        "extracted": _json_value(outcome.extracted),
        "reference": outcome.reference,
        "legend": outcome.legend,
        "value": _json_number(outcome.value),
        "expected": _json_number(outcome.expected),
        "error": _json_number(outcome.error),
        "error_unit": "fraction" if outcome.criterion == "RELATIF" else "absolute",
        "tolerance": _json_number(outcome.tolerance),
        "criterion": outcome.criterion,
    }


def outcome_from_json(record: Mapping[str, Any]) -> TestOutcome:
    """Inverse of ``outcome_to_json`` (used to compare runs, and by tests)."""
    span = record.get("span")
    extracted = {k: _from_json_number(v) if isinstance(v, dict) else v
                 for k, v in (record.get("extracted") or {}).items()}
    return TestOutcome(
        span=Span(**span) if span else None,
        command=record["command"], what=record["what"], extracted=extracted,
        reference=record["reference"], legend=record["legend"],
        value=_from_json_number(record["value"]), expected=_from_json_number(record["expected"]),
        error=float(_from_json_number(record["error"])),
        tolerance=float(_from_json_number(record["tolerance"])),
        criterion=record["criterion"], ok=bool(record["ok"]),
    )


def _command_json(command: Any) -> dict[str, Any]:
    get = command.get if isinstance(command, Mapping) else lambda k: getattr(command, k, None)
    span = get("span")
    return {"name": get("name"), "result": get("result"), "line": span.line if span else None,
            "file": span.file if span else None, "seconds": _json_number(get("seconds") or 0.0)}


def run_to_json(deck: str | Path, status: str, commands: Iterable[Any],
                tests: Sequence[TestOutcome], diagnostics: Iterable[Diagnostic],
                seconds: float | None = None) -> dict[str, Any]:
    """One JSON object for the whole run (``json.dumps`` works on it as is)."""
    commands = list(commands)
    ok = sum(1 for t in tests if t.ok)
    return {
        "format": "ressort-run",
        "version": JSON_FORMAT_VERSION,
        "deck": str(deck),
        "status": status,
        "seconds": _json_number(seconds if seconds is not None
                                else sum(float(_command_json(c)["seconds"]) for c in commands)),
        "summary": {"comparisons": len(tests), "ok": ok, "nook": len(tests) - ok},
        "commands": [_command_json(c) for c in commands],
        "tests": [outcome_to_json(t) for t in tests],
        "diagnostics": [d.to_json() for d in diagnostics],
        "reading": reading_summary(diagnostics),
    }


# Warnings that stand for a leniency of the reference code: what it tolerated, Ressort
# tolerates with a located warning (docs/dialects.md, "Leniencies").
LENIENCIES = frozenset({"W-REST-INST-OUTSIDE", "W-PY2-DIVISION"})


def reading_summary(diagnostics: Iterable[Diagnostic], dialect: Any = None) -> dict[str, Any]:
    """How the deck was read: every rewrite rule applied (with all its places), how the
    deck was dated, and every leniency used, located. Built from the notes themselves."""
    rules: list[dict[str, Any]] = []
    leniencies: list[dict[str, Any]] = []
    era = None
    version = {"message": "a deck of the 2013 catalog or older (no construct of 2014-2020)",
               "driver": "2013"}
    for diagnostic in diagnostics:
        where = str(diagnostic.span) if diagnostic.span else None
        if diagnostic.code == "I-DIALECT" and "rule '" in diagnostic.message:
            name = diagnostic.message.split("rule '", 1)[1].split("'", 1)[0]
            places = [where] + [n[len("also at "):] for n in diagnostic.notes
                                if n.startswith("also at ")]
            rules.append({"rule": name, "message": diagnostic.message, "places": places})
        elif diagnostic.code == "I-DIALECT-ERA":
            era = {"message": diagnostic.message, "at": where}
        elif diagnostic.code == "I-DIALECT-VERSION":
            version = {"message": diagnostic.message,
                       "driver": "2015" if "2015 driver" in diagnostic.message else "2013"}
        elif diagnostic.code in LENIENCIES:
            leniencies.append({"code": diagnostic.code, "message": diagnostic.message,
                               "at": where})
    summary: dict[str, Any] = {"rules": rules, "era": era, "version": version,
                               "leniencies": leniencies}
    if dialect is not None:
        summary["python"] = dialect.python
        summary["era_given"] = dialect.era
    return summary


def format_reading(summary: dict[str, Any]) -> str:
    """How the deck was read, for the terminal: the rules applied (each with its first
    places) and the leniencies used; empty for a modern deck that needed none."""
    lines: list[str] = []
    if summary["rules"]:
        lines.append(f"read as its own version ran it: {len(summary['rules'])} rewrite "
                     "rule(s) applied (ressort upgrade shows the modern deck)")
        for rule in summary["rules"]:
            places = rule["places"]
            shown = ", ".join(places[:3]) + (f" and {len(places) - 3} more"
                                             if len(places) > 3 else "")
            lines.append(f"  {rule['rule']:<24} {shown}")
    if summary.get("era"):
        lines.append(f"  dated: {summary['era']['message']}")
    if summary["leniencies"]:
        lines.append(f"{len(summary['leniencies'])} leniency(ies) of the reference used:")
        for item in summary["leniencies"]:
            lines.append(f"  {item['code']:<24} {item['at']}")
    return "\n".join(lines)


# ----------------------------------------------------------------------------- JUnit XML


def junit_testsuite(deck: str | Path, tests: Sequence[TestOutcome],
                    diagnostics: Iterable[Diagnostic] = (), seconds: float = 0.0) -> ET.Element:
    """One <testsuite> per deck, one <testcase> per comparison; NOOK → <failure>.

    Errors of the run (severity "error") become one <testcase name="run"> with an
    <error>, so a CI job sees a deck that stopped as well as one that failed a test.
    A deck that ran but tests nothing (``W-NO-TEST``) gets one <testcase name="run">
    marked <skipped>: a CI suite shows it instead of counting it as passed.
    """
    stem = Path(str(deck)).stem or str(deck)
    diagnostics = list(diagnostics)
    errors = [d for d in diagnostics if d.is_error]
    untested = [d for d in diagnostics if d.code == NO_TEST] if not errors else []
    failures = sum(1 for t in tests if not t.ok)
    suite = ET.Element("testsuite", {
        "name": stem, "tests": str(len(tests) + (1 if errors or untested else 0)),
        "failures": str(failures), "errors": str(1 if errors else 0),
        "skipped": str(1 if untested else 0),
        "time": f"{seconds:.3f}", "file": str(deck),
    })
    for number, outcome in enumerate(tests, start=1):
        line = outcome.span.line if outcome.span else 0
        case = ET.SubElement(suite, "testcase", {
            "classname": f"{stem}.{outcome.command}",
            "name": f"{number:03d} line {line}: {outcome.what} [{outcome.reference}]",
            "file": outcome.span.file if outcome.span else str(deck),
            "line": str(line), "time": "0",
        })
        if not outcome.ok:
            value, expected = format_pair(outcome.value, outcome.expected)
            failure = ET.SubElement(case, "failure", {
                "type": "NOOK",
                "message": f"NOOK {outcome.reference}: {outcome.what} = {value}, expected "
                           f"{expected}, error {format_error(outcome)} > tolerance "
                           f"{format_tolerance(outcome)}" + (
                               "; against 0 a relative tolerance passes only 0: use "
                               "CRITERE='ABSOLU'" if against_zero(outcome) else ""),
            })
            failure.text = _failure_details(outcome)
    if errors:
        case = ET.SubElement(suite, "testcase", {"classname": f"{stem}.run", "name": "run",
                                                 "file": str(deck), "time": f"{seconds:.3f}"})
        first = errors[0]
        element = ET.SubElement(case, "error", {"type": first.code, "message": first.message})
        element.text = "\n".join(_diagnostic_text(d) for d in errors)
    if untested:
        case = ET.SubElement(suite, "testcase", {"classname": f"{stem}.run", "name": "run",
                                                 "file": str(deck), "time": f"{seconds:.3f}"})
        ET.SubElement(case, "skipped", {"type": NO_TEST, "message": untested[0].message})
    return suite


def _failure_details(outcome: TestOutcome) -> str:
    lines = [f"{outcome.command} at {outcome.span}" if outcome.span else outcome.command,
             f"tested: {outcome.what}"]
    lines += [f"  {key} = {value}" for key, value in outcome.extracted.items()]
    lines += [f"reference: {outcome.reference}" + (f" ({outcome.legend})" if outcome.legend
                                                    else ""),
              f"value:     {outcome.value!r}", f"expected:  {outcome.expected!r}",
              f"error:     {format_error(outcome)} ({outcome.criterion})",
              f"tolerance: {format_tolerance(outcome)}"]
    return "\n".join(lines)


def _diagnostic_text(diagnostic: Diagnostic) -> str:
    where = f"{diagnostic.span}: " if diagnostic.span else ""
    text = f"{where}{diagnostic.code}: {diagnostic.message}"
    return text + (f"\n  hint: {diagnostic.hint}" if diagnostic.hint else "")


def junit_document(suites: Iterable[ET.Element]) -> str:
    """The XML text of a <testsuites> holding the decks' suites."""
    suites = list(suites)
    root = ET.Element("testsuites", {
        "tests": str(sum(int(s.get("tests", "0")) for s in suites)),
        "failures": str(sum(int(s.get("failures", "0")) for s in suites)),
        "errors": str(sum(int(s.get("errors", "0")) for s in suites)),
        "time": f"{sum(float(s.get('time', '0')) for s in suites):.3f}",
    })
    root.extend(suites)
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") \
        + "\n"


def run_to_junit(deck: str | Path, tests: Sequence[TestOutcome],
                 diagnostics: Iterable[Diagnostic] = (), seconds: float = 0.0) -> str:
    """JUnit XML text for one deck."""
    return junit_document([junit_testsuite(deck, tests, diagnostics, seconds)])


# ----------------------------------------------------------------------------- suites

#: the order of the statuses in a suite's totals line (the worst last, as exit statuses)
SUITE_STATUSES = ("ok", "nook", "error", "time-limit", "interrupted", "internal-error")


def display_path(path: str | Path | None) -> str:
    """The one way a suite report writes a path: relative to the current folder when it
    is inside it (``decks/sdnd111a.export``), else absolute; ``-`` for none."""
    if path is None or str(path) == "":
        return "-"
    absolute = Path(os.path.abspath(path))
    try:
        return str(absolute.relative_to(Path.cwd()))
    except ValueError:
        return str(absolute)


def suite_totals(records: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The cases by status and the comparisons OK/NOOK of a suite's run records."""
    by_status: dict[str, int] = {}
    for run in records:
        by_status[run["status"]] = by_status.get(run["status"], 0) + 1
    ok = sum(int(run["summary"]["ok"]) for run in records)
    nook = sum(int(run["summary"]["nook"]) for run in records)
    return {"cases": len(records), "by_status": by_status,
            "tests": {"comparisons": ok + nook, "ok": ok, "nook": nook}}


def format_suite_totals(totals: Mapping[str, Any], seconds: float | None = None) -> str:
    """``suite: 24 cases: 23 OK, 1 ERROR; tests: 510 OK, 0 NOOK; 3.2 s``."""
    known = [s for s in SUITE_STATUSES if s in totals["by_status"]]
    others = sorted(set(totals["by_status"]) - set(SUITE_STATUSES))
    statuses = ", ".join(f"{totals['by_status'][s]} {s.upper()}" for s in known + others)
    tests = totals["tests"]
    cases = f"{totals['cases']} case{'s' if totals['cases'] != 1 else ''}"
    took = f"; {format_duration(seconds)}" if seconds is not None else ""
    return (f"suite: {cases}: {statuses or 'none'}; tests: {tests['ok']} OK, "
            f"{tests['nook']} NOOK{took}")


def suite_row_cells(run: Mapping[str, Any]) -> list[str]:
    """STATUS, TESTS, TIME, CASE, RESULTS of one case. A case that stopped before
    testing anything shows ``-`` for its tests, never ``0/0 OK``; one that stopped part
    way shows how far it came (``3/3 OK before it stopped``)."""
    summary = run["summary"]
    if summary["comparisons"] == 0:
        tests = "-" if run["status"] not in ("ok", "nook") else "none"
    else:
        tests = f"{summary['ok']}/{summary['comparisons']} OK"
        if run["status"] not in ("ok", "nook"):
            tests += " so far"
    seconds = run.get("seconds")
    took = format_duration(float(seconds)) if isinstance(seconds, (int, float)) else "-"
    return [run["status"].upper(), tests, took, display_path(run.get("case") or run["deck"]),
            display_path(run.get("results_file"))]


_SUITE_COLUMNS = ("STATUS", "TESTS", "TIME", "CASE", "RESULTS")


def format_suite_table(records: Sequence[Mapping[str, Any]], seconds: float | None = None,
                       colour: bool = False) -> str:
    """The suite report: the totals line, then one labelled row per case, in the order
    the cases were given."""
    rows = [suite_row_cells(run) for run in records]
    widths = [max(len(title), *(len(row[i]) for row in rows)) if rows else len(title)
              for i, title in enumerate(_SUITE_COLUMNS)]

    def line(cells: Sequence[str], header: bool = False) -> str:
        padded = [cells[0].ljust(widths[0]), cells[1].rjust(widths[1]),
                  cells[2].rjust(widths[2]), cells[3].ljust(widths[3]), cells[4]]
        if not header and colour:
            padded[0] = _paint(padded[0], _GREEN if cells[0] == "OK" else _BOLD + _RED, True)
        return "  " + "  ".join(padded).rstrip()

    totals = format_suite_totals(suite_totals(records), seconds)
    return "\n".join([totals, line(_SUITE_COLUMNS, header=True),
                      *(line(row) for row in rows)])


def suite_to_json(records: Sequence[Mapping[str, Any]], exit_status: int,
                  seconds: float | None = None) -> dict[str, Any]:
    """The ``ressort-suite`` record: every run record, the suite's exit status and its
    totals (cases by status, comparisons OK/NOOK)."""
    return {"format": "ressort-suite", "version": JSON_FORMAT_VERSION,
            "exit_status": int(exit_status), "totals": suite_totals(records),
            "seconds": _json_number(seconds) if seconds is not None else None,
            "runs": list(records), "status": {r["deck"]: r["status"] for r in records}}
