"""docs/diagnostics.md must stay the complete reference of the diagnostic codes.

A user who meets a code looks it up there, so every code the engine can emit needs a
row, and a row for a code nothing emits any more misleads. Codes are string literals at
the place that emits them (or in a table next to it), so a scan of the sources finds
them all without importing the engine: the check stays fast and cannot be fooled by
which modules happen to be imported.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ENGINE = ROOT / "engine"
DOC = ROOT / "docs" / "diagnostics.md"

CODE = r"[EWI]-[A-Z0-9]+(?:-[A-Z0-9]+)*"
# A string literal that is exactly one code: "E-MESH-SYNTAX", 'W-LIST-STEP'.
LITERAL = re.compile(rf"""(?<![\w"'])(["'])({CODE})\1""")
# A string that starts like a code but is completed at run time: "E-DYNA-" + name,
# f"E-{family}-...". Such codes cannot be found by the scan above.
BUILT = re.compile(r"""(?<![\w"'])[fF]?(["'])([EWI]-[A-Z0-9-]*)(\{|(?<=-)\1)""")
# A table row of the reference: | `CODE` | severity | ...
ROW = re.compile(rf"^\|\s*`({CODE})`\s*\|(.*)$", re.MULTILINE)
MENTION = re.compile(rf"`({CODE})`")
SEVERITY = {"E": "error", "W": "warning", "I": "info"}

# Codes formed at run time, by the start of the string that forms them, with every code
# each can produce. Empty while every code is a literal; a new entry needs its codes
# documented like any other.
DYNAMIC_CODES: dict[str, tuple[str, ...]] = {}


@cache
def sources() -> tuple[tuple[str, str], ...]:
    """(path relative to the project, text) of every Python source of the engine."""
    return tuple((path.relative_to(ROOT).as_posix(), path.read_text(encoding="utf-8"))
                 for path in sorted(ENGINE.rglob("*.py")))


@cache
def emitted_codes() -> frozenset[str]:
    found = {match.group(2) for _, text in sources() for match in LITERAL.finditer(text)}
    for codes in DYNAMIC_CODES.values():
        found.update(codes)
    return frozenset(found)


@cache
def doc_text() -> str:
    return DOC.read_text(encoding="utf-8")


def documented_rows() -> list[tuple[str, list[str]]]:
    """(code, the other cells) of every table row whose first cell is a code."""
    rows = []
    for match in ROW.finditer(doc_text()):
        cells = [cell.strip() for cell in match.group(2).rstrip().rstrip("|").split("|")]
        rows.append((match.group(1), cells))
    return rows


def test_the_scan_finds_the_codes_of_every_layer():
    # A broken regex or a moved folder would make the other tests pass vacuously.
    codes = emitted_codes()
    assert len(codes) > 100
    for code in ("E-SYNTAX", "I-DIALECT", "E-CATALOG-UNKNOWN-KEYWORD", "E-EVAL",
                 "E-MESH-UNKNOWN-SECTION", "W-MODES-CLUSTER", "E-DYNA-FIXED-POINT",
                 "E-TEST-ORDER", "E-IO", "I-INFO"):
        assert code in codes


def test_no_code_is_built_at_run_time_unless_listed():
    built = {(path, match.group(2)) for path, text in sources()
             for match in BUILT.finditer(text)}
    unlisted = sorted((path, start) for path, start in built if start not in DYNAMIC_CODES)
    assert not unlisted, (
        f"codes formed at run time {unlisted}: use fixed codes, or list every code the "
        "construction can produce in DYNAMIC_CODES and document them")
    stale = sorted(set(DYNAMIC_CODES) - {start for _, start in built})
    assert not stale, f"DYNAMIC_CODES lists constructions the engine no longer has: {stale}"


def test_every_emitted_code_is_documented():
    documented = {code for code, _ in documented_rows()}
    missing = sorted(emitted_codes() - documented)
    assert not missing, f"codes emitted by the engine but not in {DOC.name}: {missing}"


def test_every_documented_code_is_still_emitted():
    documented = {code for code, _ in documented_rows()}
    stale = sorted(documented - emitted_codes())
    assert not stale, f"codes in {DOC.name} that nothing emits any more: {stale}"


def test_codes_mentioned_in_the_text_exist():
    unknown = sorted(set(MENTION.findall(doc_text())) - emitted_codes())
    assert not unknown, f"{DOC.name} mentions codes the engine does not have: {unknown}"


def test_each_code_has_one_complete_row_with_the_severity_of_its_prefix():
    seen: dict[str, int] = {}
    for code, cells in documented_rows():
        seen[code] = seen.get(code, 0) + 1
        assert len(cells) == 4, f"{code}: expected severity | emitted by | meaning | what to do"
        assert all(cells), f"{code}: a cell of its row is empty"
        assert cells[0] == SEVERITY[code[0]], f"{code}: severity {cells[0]!r}"
    repeated = sorted(code for code, count in seen.items() if count > 1)
    assert not repeated, f"codes with more than one row: {repeated}"


def test_the_exit_statuses_are_explained():
    text = doc_text()
    for status, word in ((0, "OK"), (1, "NOOK"), (2, "user"), (3, "internal"),
                         (130, "interrupt")):
        assert re.search(rf"^\|\s*`?{status}`?\s*\|.*{word}", text,
                         re.MULTILINE | re.IGNORECASE), f"exit status {status}"


def test_every_exit_status_is_in_the_readme_the_docs_and_the_help():
    from ressort.base.diagnostics import ExitStatus
    from ressort.cli.options import EPILOG  # ressort run --help: every status

    readme = (DOC.parent.parent / "README.md").read_text(encoding="utf-8")
    for status in ExitStatus:
        for name, text in (("README.md", readme), (DOC.name, doc_text())):
            assert re.search(rf"^\|\s*`?{int(status)}`?\s*\|", text, re.MULTILINE), \
                f"exit status {int(status)} ({status.name}) missing from {name}"
        assert re.search(rf"^\s+{int(status)}\s", EPILOG, re.MULTILINE), \
            f"exit status {int(status)} missing from --help"
