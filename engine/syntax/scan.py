"""A light scan of brackets and strings, run only after the parser has failed.

An LALR parser notices a missing ')' or a missing quote far from where the user must
fix it (often at the next statement, or at the end of the file). This scan finds the
first unterminated string or unbalanced bracket in the text, skipping comments and
string contents, so the diagnostic can point at the opening quote or bracket.
"""

from __future__ import annotations

import bisect
import re

from ressort.base.records import record

_PAIRS = {")": "(", "]": "[", "}": "{"}
_CLOSER_OF = {"(": ")", "[": "]", "{": "}"}

# What matters to the scan, in order: a line end, a comment, a bracket, a string opening
# (with its prefix), a name (skipped whole so that 'bar"x"' is not taken for a prefix).
_INTERESTING = re.compile(
    r"""#[^\n]*|[()\[\]{}]|(?:(?<!\w)[rRbBuUfF]{1,2})?(?:'''|\"\"\"|'|")|[^\W\d]\w*""")
_STRING_END = {
    "'": re.compile(r"(?:[^'\\\n]|\\[\s\S])*'"),
    '"': re.compile(r'(?:[^"\\\n]|\\[\s\S])*"'),
    "'''": re.compile(r"(?:[^'\\]|\\[\s\S]|'(?!''))*'''"),
    '"""': re.compile(r'(?:[^"\\]|\\[\s\S]|"(?!""))*"""'),
}


@record(frozen=True)
class ScanProblem:
    """The first problem found: its kind, where it is, and the bracket it concerns."""

    kind: str  # 'string' | 'triple-string' | 'unmatched' | 'mismatch' | 'unclosed'
    line: int
    col: int
    end_col: int
    char: str  # the quote(s) or the bracket at (line, col)
    opener: tuple[str, int, int] | None = None  # (bracket, line, col) for mismatch/unclosed
    open_count: int = 0  # brackets still open at the end, for 'unclosed'

    @property
    def position(self) -> tuple[int, int]:
        return self.line, self.col


class _Lines:
    def __init__(self, text: str):
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def locate(self, offset: int) -> tuple[int, int]:
        index = bisect.bisect_right(self.starts, offset) - 1
        return index + 1, offset - self.starts[index] + 1


def first_problem(text: str) -> ScanProblem | None:
    """The first unterminated string or bracket problem of ``text``, or None."""
    lines = _Lines(text)
    stack: list[tuple[str, int]] = []  # (bracket, offset)
    pos = 0
    while True:
        match = _INTERESTING.search(text, pos)
        if match is None:
            break
        piece = match.group()
        start = match.start()
        pos = match.end()
        first = piece[0]
        if first == "#":
            continue
        if first in "([{":
            stack.append((first, start))
            continue
        if first in ")]}":
            if not stack:
                line, col = lines.locate(start)
                return ScanProblem("unmatched", line, col, col + 1, first)
            opener, where = stack.pop()
            if _PAIRS[first] != opener:
                line, col = lines.locate(start)
                o_line, o_col = lines.locate(where)
                return ScanProblem("mismatch", line, col, col + 1, first,
                                   opener=(opener, o_line, o_col))
            continue
        quote_at = len(piece.rstrip("'\""))
        quote = piece[quote_at:]
        if not quote:
            continue  # a name
        end = _STRING_END[quote].match(text, pos)
        if end is None:
            line, col = lines.locate(start)
            kind = "triple-string" if len(quote) == 3 else "string"
            return ScanProblem(kind, line, col, col + len(piece), quote)
        pos = end.end()
    if stack:
        opener, where = stack[-1]
        line, col = lines.locate(where)
        return ScanProblem("unclosed", line, col, col + 1, opener,
                           opener=(opener, line, col), open_count=len(stack))
    return None


def closer_of(opener: str) -> str:
    return _CLOSER_OF[opener]
