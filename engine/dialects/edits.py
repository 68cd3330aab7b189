"""Text edits against a deck, and the map that carries positions back through them.

Dialect rules never build trees: they propose edits of the user's text (replace the
characters ``[start, end)`` by new text). Applying the edits gives the modern text,
which is parsed again; an ``OffsetMap`` then says, for every position of the new text,
where it came from in the old one. Text copied unchanged maps exactly; text a rule
inserted maps to the region the rule names as its origin (by default the text it
replaced), so a diagnostic about a rewritten keyword still points at what the user
wrote.
"""

from __future__ import annotations

import bisect
from dataclasses import field

from ressort.base.diagnostics import Span
from ressort.base.records import record


@record(frozen=True)
class TextEdit:
    """Replace ``text[start:end]`` by ``new``; ``origin`` is the old region ``new`` stands for."""

    start: int
    end: int
    new: str
    origin: tuple[int, int] | None = None

    @property
    def source_region(self) -> tuple[int, int]:
        return self.origin if self.origin is not None else (self.start, self.end)

    def conflicts_with(self, other: TextEdit) -> bool:
        """True when the two edits cannot both apply in one pass (order or overlap unclear)."""
        if self.start == self.end and other.start == other.end:
            return self.start == other.start
        if self.start == self.end:
            return other.start < self.start < other.end
        if other.start == other.end:
            return self.start < other.start < self.end
        return self.start < other.end and other.start < self.end


class LineIndex:
    """Offsets ↔ (line, column), both 1-based, for one text with ``\\n`` line ends."""

    def __init__(self, text: str):
        self.text = text
        self.starts = [0]
        found = text.find("\n")
        while found >= 0:
            self.starts.append(found + 1)
            found = text.find("\n", found + 1)

    def offset(self, line: int, col: int) -> int:
        line = min(max(line, 1), len(self.starts))
        return min(self.starts[line - 1] + max(col, 1) - 1, len(self.text))

    def position(self, offset: int) -> tuple[int, int]:
        offset = min(max(offset, 0), len(self.text))
        line = bisect.bisect_right(self.starts, offset)
        return line, offset - self.starts[line - 1] + 1

    def span(self, file: str, start: int, end: int) -> Span:
        line, col = self.position(start)
        end_line, end_col = self.position(max(end, start))
        return Span(file, line, col, end_line, end_col)

    def region(self, span: Span) -> tuple[int, int]:
        return self.offset(span.line, span.col), self.offset(span.end_line, span.end_col)


@record
class _Piece:
    new_start: int
    new_end: int
    old_start: int
    old_end: int
    copied: bool


@record
class OffsetMap:
    """Where each position of an edited text came from in the text before the edits."""

    pieces: list[_Piece] = field(default_factory=list)
    new_length: int = 0
    old_length: int = 0

    def _piece_at(self, position: int) -> _Piece | None:
        starts = [p.new_start for p in self.pieces]
        index = bisect.bisect_right(starts, position) - 1
        if 0 <= index < len(self.pieces) and position < self.pieces[index].new_end:
            return self.pieces[index]
        return None

    def start(self, position: int) -> int:
        """The old position of the character at new ``position`` (a region's start)."""
        if position >= self.new_length:
            return self.old_length
        piece = self._piece_at(position)
        if piece is None:
            return self.old_length
        if piece.copied:
            return piece.old_start + position - piece.new_start
        return piece.old_start

    def end(self, position: int) -> int:
        """The old position just after the character before new ``position`` (a region's end)."""
        if position <= 0:
            return 0
        piece = self._piece_at(position - 1)
        if piece is None:
            return self.old_length
        if piece.copied:
            return piece.old_start + position - piece.new_start
        return piece.old_end


def apply_edits(text: str, edits: list[TextEdit]) -> tuple[str, OffsetMap]:
    """Apply non-conflicting edits; return the new text and its map back to ``text``."""
    ordered = sorted(edits, key=lambda e: (e.start, e.end))
    for first, second in zip(ordered, ordered[1:], strict=False):
        if first.conflicts_with(second):
            raise ValueError(f"conflicting edits {first} and {second}")
    out: list[str] = []
    mapping = OffsetMap(old_length=len(text))
    cursor = 0
    length = 0

    def add(piece_text: str, old_start: int, old_end: int, copied: bool) -> None:
        nonlocal length
        if piece_text:
            mapping.pieces.append(_Piece(length, length + len(piece_text), old_start, old_end,
                                         copied))
            out.append(piece_text)
            length += len(piece_text)

    for edit in ordered:
        add(text[cursor:edit.start], cursor, edit.start, True)
        origin_start, origin_end = edit.source_region
        add(edit.new, origin_start, origin_end, False)
        cursor = edit.end
    add(text[cursor:], cursor, len(text), True)
    mapping.new_length = length
    return "".join(out), mapping


@record
class EditChain:
    """The maps of successive passes, newest last: carries a region back to the original."""

    maps: list[OffsetMap] = field(default_factory=list)

    def region(self, start: int, end: int) -> tuple[int, int]:
        for mapping in reversed(self.maps):
            new_start, new_end = mapping.start(start), mapping.end(end)
            start, end = new_start, max(new_end, new_start)
        return start, end
