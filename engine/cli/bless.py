"""``ressort bless``: write the values a run computed into the deck's VALE_CALC.

A new test case is written with placeholder (or stale) non-regression values; blessing
runs it and puts each computed value where the deck writes the expected one —
``VALE_CALC``, ``VALE_CALC_I``, ``VALE_CALC_C``, ``VALE_CALC_K`` of TEST_RESU,
TEST_FONCTION and TEST_TABLE, found by keyword name, so any test command that reports
through ``ressort.commands.testing`` is covered — and nothing else: every other byte of
the file (comments, layout, line ends, encoding) is kept. The places come from the
outcomes themselves (``TestOutcome.expected_span``), so decks of every era are handled:
an old ``VALE`` that the dialect rules turned into a VALE_CALC is blessed in place,
while a VALE_CALC the rules *made up* (from a reference VALE) is not in the user's text
and is left, with a note.

Refusals and leftovers are located warnings: a value written as an expression
(``VALE_CALC=2*pi*f``) is left as written — blessing would destroy what it says; a
place reached several times with different values (a TEST_RESU in a loop) is left too.
When a comparison with an independent reference (``VALE_REFE``) fails, blessing would
enshrine a wrong answer: the case is refused unless ``--force``.
"""

from __future__ import annotations

import codecs
import difflib
import math
import os
import sys
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ressort.base.diagnostics import Diagnostic, ExitStatus, Span, render, worst_status
from ressort.base.outcomes import TestOutcome
from ressort.base.records import record
from ressort.cli.cases import dialect_of, read_case, run_options
from ressort.syntax import ast

CALC_KEYWORDS = ("VALE_CALC", "VALE_CALC_I", "VALE_CALC_C", "VALE_CALC_K")
# the pre-2012 single expected value; a non-regression one becomes VALE_CALC (dialects)
OLD_KEYWORDS = ("VALE", "VALE_I", "VALE_C", "VALE_K")


@record(frozen=True)
class Edit:
    """Replace ``text[start:end]`` of the deck with ``new``."""

    start: int
    end: int
    new: str


@dataclass
class BlessPlan:
    """What blessing one deck would do: the new text, and what it could not do."""

    path: Path
    old_text: str
    new_text: str
    edits: list[Edit] = field(default_factory=list)
    notes: list[Diagnostic] = field(default_factory=list)
    refused: list[TestOutcome] = field(default_factory=list)  # failed VALE_REFE tests

    def diff(self) -> str:
        """A unified diff of the deck, as ``diff -u`` would print it."""
        name = str(self.path)
        return "".join(difflib.unified_diff(
            self.old_text.splitlines(keepends=True), self.new_text.splitlines(keepends=True),
            fromfile=name, tofile=f"{name} (blessed)"))


@record(frozen=True)
class _Written:
    """An expected value as the deck writes it: its keyword, its node, its occurrence."""

    keyword: str
    node: ast.Expr
    occurrence: ast.Call


# ----------------------------------------------------------------------------- plan


def plan(path: Path, tests: Sequence[TestOutcome]) -> BlessPlan:
    """The edits that put each computed non-regression value into the deck at ``path``."""
    from ressort.syntax.parser import parse
    from ressort.syntax.source import decode_deck_bytes

    data = path.read_bytes()
    bom = data.startswith(codecs.BOM_UTF8)
    _, encoding = decode_deck_bytes(data, str(path))
    text = data[len(codecs.BOM_UTF8):].decode(encoding) if bom else data.decode(encoding)
    written = _written_values(parse(text, str(path)))
    result = BlessPlan(path, text, text)
    result.refused = [t for t in tests if t.reference != "NON_REGRESSION" and not t.ok]

    by_place: dict[Span, list[TestOutcome]] = {}
    for outcome in tests:
        if outcome.reference != "NON_REGRESSION":
            continue
        span = outcome.expected_span
        if span is None or not _same_file(span.file, path):
            where = (f"is not written in {path.name}" if span is not None else
                     "has no known place in the deck (its command does not report it)")
            result.notes.append(_note("W-BLESS-NOT-WRITTEN", outcome.span, (
                f"{outcome.command}: the expected value of {outcome.what} {where}; left"),
                None))
            continue
        by_place.setdefault(span, []).append(outcome)

    lines = _line_starts(text)
    edits: list[Edit] = []
    made_up: list[Span] = []  # VALE_CALC the dialect rules made from a reference VALE
    for span, outcomes in by_place.items():
        values = {_value_key(o.value) for o in outcomes}
        if len(values) > 1:
            result.notes.append(_note("W-BLESS-SEVERAL", span, (
                f"this {outcomes[0].expected_keyword} is tested {len(outcomes)} times with "
                f"{len(values)} different values (a test in a loop?); left as written"),
                "write one test per value to bless them"))
            continue
        place = written.get(span)
        if place is None or not _is_blessable(place):
            made_up.append(span)
            continue
        edit, note = _edit_for(place, outcomes[0], text, lines)
        if note is not None:
            result.notes.append(note)
        if edit is not None:
            edits.append(edit)
    if made_up:
        made_up.sort(key=lambda span: (span.line, span.col))
        others = ", ".join(str(span.line) for span in made_up[1:])
        result.notes.append(_note("W-BLESS-NOT-WRITTEN", made_up[0], (
            f"{len(made_up)} test(s) of the old syntax compare with a reference VALE only "
            "(REFERENCE other than NON_REGRESSION): no value of theirs is a computed one; "
            "left" + (f" (also lines {others})" if others else "")),
            "run `ressort upgrade` to get VALE_CALC of your own beside them, then bless"))
    edits.sort(key=lambda e: e.start)
    result.edits = edits
    result.new_text = apply_edits(text, edits)
    return result


def apply_edits(text: str, edits: Sequence[Edit]) -> str:
    """``text`` with non-overlapping ``edits`` applied (sorted by position)."""
    pieces, position = [], 0
    for edit in sorted(edits, key=lambda e: e.start):
        pieces.append(text[position:edit.start])
        pieces.append(edit.new)
        position = edit.end
    pieces.append(text[position:])
    return "".join(pieces)


def _same_file(name: str, path: Path) -> bool:
    try:
        return Path(name).resolve() == path.resolve()
    except OSError:
        return False


def _note(code: str, span: Span | None, message: str, hint: str | None) -> Diagnostic:
    return Diagnostic(code, message, span, hint=hint, severity="warning")


def _value_key(value: Any) -> Any:
    return ("nan",) if isinstance(value, float) and math.isnan(value) else value


def _written_values(module: ast.Module) -> dict[Span, _Written]:
    """Every ``VALE…=`` keyword value of the deck as written, by the span of its value."""
    places: dict[Span, _Written] = {}
    for node in ast.walk(module):
        if isinstance(node, ast.Call):
            for keyword in node.keywords:
                if keyword.name in CALC_KEYWORDS + OLD_KEYWORDS:
                    places[keyword.value.span] = _Written(keyword.name, keyword.value, node)
    return places


def _is_blessable(place: _Written) -> bool:
    """A VALE_CALC…, or an old VALE that was a non-regression value (not a reference)."""
    if place.keyword in CALC_KEYWORDS:
        return True
    for keyword in place.occurrence.keywords:
        if keyword.name == "REFERENCE":
            value = keyword.value
            return isinstance(value, ast.Constant) and value.value == "NON_REGRESSION"
    return True


# ----------------------------------------------------------------------------- one value


def _edit_for(place: _Written, outcome: TestOutcome, text: str,
              lines: list[int]) -> tuple[Edit | None, Diagnostic | None]:
    """The edit writing ``outcome.value`` at ``place`` (None: nothing to do or left)."""
    node = place.node
    value = outcome.value
    if place.keyword.endswith("_K") and isinstance(outcome.extracted.get("value"), str):
        value = outcome.extracted["value"]  # a text test reports equal (1) or not (0)
    if place.keyword.endswith("_I") and isinstance(value, float) and value.is_integer():
        value = int(value)  # an integer test: written as an integer, whatever was read
    if isinstance(value, float) and not math.isfinite(value):
        return None, _note("W-BLESS-NOT-FINITE", node.span, (
            f"the computed value is {value}: not written"), None)
    target = node
    if isinstance(node, (ast.Tuple, ast.List)) and not _is_complex_form(node):
        target = _nearest_element(node, outcome.expected)
        if target is None:
            return None, _expression_note(place, node, value, text, lines)
    if _is_complex_form(target):  # ('RI', re, im) / ('MP', modulus, degrees)
        return _complex_form_edit(target, value, text, lines, place, node)
    literal = _literal_value(target)
    if literal is None:
        return None, _expression_note(place, target, value, text, lines)
    if _same_number(literal, value):
        return None, None  # already right: keep the text as written
    start, end = _offsets(target.span, lines)
    return Edit(start, end, format_value(value, text[start:end])), None


def _expression_note(place: _Written, node: ast.Expr, value: Any, text: str,
                     lines: list[int]) -> Diagnostic:
    start, end = _offsets(node.span, lines)
    return _note("W-BLESS-EXPRESSION", node.span, (
        f"{place.keyword} is written as an expression ({text[start:end].strip()}); left as "
        f"written — the computed value is {format_value(value, '')}"),
        "write the number itself if this expression is not the point of the test")


def _nearest_element(node: ast.Tuple | ast.List, expected: Any) -> ast.Expr | None:
    """The element of a list of expected values that the test compared (the nearest)."""
    for element in node.elts:
        literal = _literal_value(element)
        if literal is not None and _same_number(literal, expected):
            return element
    return None


def _literal_value(node: ast.Expr) -> Any | None:
    """The number (or string) a literal spells, with its sign; None for an expression."""
    if isinstance(node, ast.UnaryOp) and node.op in "+-":
        inner = _literal_value(node.operand)
        if isinstance(inner, (int, float, complex)):
            return -inner if node.op == "-" else inner
        return None
    if isinstance(node, ast.Constant) and not isinstance(node.value, bool):
        if isinstance(node.value, (int, float, complex, str)):
            return node.value
    if (isinstance(node, ast.BinOp) and node.op in "+-"
            and isinstance(node.right, ast.Constant) and isinstance(node.right.value, complex)):
        real = _literal_value(node.left)  # 1.5+2j: a complex literal in two pieces
        if isinstance(real, (int, float)):
            imag = node.right.value
            return real + imag if node.op == "+" else real - imag
    return None


def _same_number(a: Any, b: Any) -> bool:
    if isinstance(a, str) or isinstance(b, str):
        return a == b
    try:
        return complex(a) == complex(b)
    except (TypeError, ValueError):
        return False


def _is_complex_form(node: ast.Expr) -> bool:
    return (isinstance(node, (ast.Tuple, ast.List)) and len(node.elts) == 3
            and isinstance(node.elts[0], ast.Constant) and node.elts[0].value in ("RI", "MP"))


def _complex_form_edit(node: ast.Tuple | ast.List, value: Any, text: str, lines: list[int],
                       place: _Written, whole: ast.Expr) -> tuple[Edit | None, Diagnostic | None]:
    import cmath

    value = complex(value)
    first, second = ((value.real, value.imag) if node.elts[0].value == "RI"
                     else (abs(value), math.degrees(cmath.phase(value))))
    parts = []
    for element, number in zip(node.elts[1:], (first, second), strict=True):
        literal = _literal_value(element)
        if not isinstance(literal, (int, float)):
            return None, _expression_note(place, whole, value, text, lines)
        if literal != number:
            start, end = _offsets(element.span, lines)
            parts.append(Edit(start, end, format_value(number, text[start:end])))
    if not parts:
        return None, None
    start, end = _offsets(node.span, lines)  # one edit for the whole form: none overlap
    local = [Edit(p.start - start, p.end - start, p.new) for p in parts]
    return Edit(start, end, apply_edits(text[start:end], local)), None


def format_value(value: Any, old: str) -> str:
    """The shortest text that reads back as ``value``; the exponent's case follows ``old``."""
    if isinstance(value, str):
        quote = '"' if old.strip().startswith('"') else "'"
        return quote + value.replace("\\", "\\\\").replace(quote, "\\" + quote) + quote
    if isinstance(value, bool):
        return str(int(value))
    if isinstance(value, int):
        return str(value)
    if isinstance(value, complex):
        real, imag = format_value(value.real, old), format_value(value.imag, old)
        return f"{real}{'' if imag.startswith('-') else '+'}{imag}j"
    value = float(value)
    letter = "E" if "E" in old else "e" if "e" in old else ""
    if not letter or not math.isfinite(value):
        return repr(value)
    # the deck writes an exponent (-3.54283E-3): so do we, with every digit needed
    for decimals in range(17):
        text = f"{value:.{decimals}E}"
        if float(text) == value:
            break
    mantissa, power = text.split("E")
    if "." not in mantissa:
        mantissa += "."  # 5.E-3, as Aster decks write it
    plus = "+" if int(power) >= 0 and "+" in old.split(letter)[-1] else ""
    return f"{mantissa}{letter}{plus}{int(power)}"


def _line_starts(text: str) -> list[int]:
    """Offsets of the first character of each line; ``\\r\\n``, ``\\r``, ``\\n`` end lines."""
    starts = [0]
    index, size = 0, len(text)
    while index < size:
        char = text[index]
        if char == "\r":
            index += 2 if text.startswith("\r\n", index) else 1
            starts.append(index)
        elif char == "\n":
            index += 1
            starts.append(index)
        else:
            index += 1
    return starts


def _offsets(span: Span, lines: list[int]) -> tuple[int, int]:
    return lines[span.line - 1] + span.col - 1, lines[span.end_line - 1] + span.end_col - 1


# ----------------------------------------------------------------------------- write


def write_atomically(path: Path, text: str) -> None:
    """Replace ``path`` by ``text`` in its own encoding, all at once (a crash leaves the
    old file or the new one, never half of each), keeping its permissions."""
    from ressort.syntax.source import decode_deck_bytes

    data = path.read_bytes()
    bom = data.startswith(codecs.BOM_UTF8)
    _, encoding = decode_deck_bytes(data, str(path))
    payload = (codecs.BOM_UTF8 if bom else b"") + text.encode(encoding)
    mode = path.stat().st_mode & 0o7777
    target = path.resolve()  # through a symbolic link: replace the file it names
    handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".bless",
                                         dir=target.parent)
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(payload)
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temporary, mode)
        os.replace(temporary, target)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


# ----------------------------------------------------------------------------- command


def _tests_by_file(decks: list[Path], tests: Sequence[TestOutcome]
                   ) -> list[tuple[Path, list[TestOutcome]]]:
    """Each command file of the case with the comparisons whose expected value it holds
    (those with no known place go with the first file, which notes them)."""
    if len(decks) == 1:
        return [(decks[0], list(tests))]
    placed = [(deck, [t for t in tests if t.expected_span is not None
                      and _same_file(t.expected_span.file, deck)]) for deck in decks]
    claimed = {id(t) for _, group in placed for t in group}
    placed[0][1].extend(t for t in tests if id(t) not in claimed)
    return placed


def _bless_file(deck: Path, tests: list[TestOutcome], result, args, colour: bool) -> int:
    """Bless one command file with its comparisons; the exit status of that file."""
    blessing = plan(deck, tests)
    for note in blessing.notes:
        print(render(note, result.sources, colour=colour), file=sys.stderr)
    if blessing.refused and not args.force:
        from ressort.cli import report

        print(report.format_test_table(blessing.refused, colour=colour), file=sys.stderr)
        print(f"{deck}: not blessed: {len(blessing.refused)} comparison(s) with an "
              "independent reference fail (the computed values may be wrong); "
              "--force blesses anyway", file=sys.stderr)
        return ExitStatus.NOOK
    if not blessing.edits:
        print(f"{deck}: nothing to bless (every VALE_CALC is already the computed value)")
        return ExitStatus.OK
    sys.stdout.write(blessing.diff())
    if args.dry_run:
        print(f"{deck}: {len(blessing.edits)} value(s) would be blessed (--dry-run: "
              "not written)")
        return ExitStatus.OK
    write_atomically(deck, blessing.new_text)
    print(f"{deck}: {len(blessing.edits)} value(s) blessed")
    return ExitStatus.OK


def bless_command(args, colour: bool) -> int:
    """Run each case, then bless its deck; the exit status is the worst case's.

    0: blessed (or already right); 1: refused, a VALE_REFE comparison fails (``--force``
    blesses anyway); 2: the case does not run to its end (nothing is written).
    """
    from ressort.interpreter.pipeline import run_deck

    worst = ExitStatus.OK
    for argument in args.decks:
        case = read_case(args, argument)
        deck, units = case.deck, case.read_units()  # result files of an .export: not written
        dialect = dialect_of(args, case)  # read as `run` reads it
        with tempfile.TemporaryDirectory(prefix="ressort-bless-") as scratch:
            results = (args.out or Path(scratch)) / (deck.stem + ".h5")
            result = run_deck(case.decks, units, results, options=run_options(args, dialect))
        diagnostics = result.check.diagnostics + result.messages
        errors = [d for d in diagnostics if d.is_error]
        if result.status not in ("ok", "nook"):
            sources = result.sources or ({result.check.source.path: result.check.source}
                                         if result.check.source else {})
            for diagnostic in errors:
                print(render(diagnostic, sources, colour=colour), file=sys.stderr)
            print(f"{deck}: {result.status.upper()}: not blessed", file=sys.stderr)
            if result.status == "interrupted":
                return ExitStatus.INTERRUPTED
            worst = worst_status((worst, ExitStatus.USER_ERROR))
            continue
        for file, tests in _tests_by_file(case.decks, result.tests):
            worst = worst_status((worst, _bless_file(file, tests, result, args, colour)))
    return worst
