"""Text edits and the maps that carry positions of the edited text back to the original."""

from __future__ import annotations

import pytest

from ressort.dialects.edits import EditChain, LineIndex, TextEdit, apply_edits


def test_line_index_round_trip():
    text = "ab\n\ncdé\nf"
    lines = LineIndex(text)
    for offset in range(len(text) + 1):
        assert lines.offset(*lines.position(offset)) == offset
    assert lines.position(0) == (1, 1)
    assert lines.position(3) == (2, 1)  # the empty line
    assert lines.position(4) == (3, 1)
    assert lines.offset(3, 3) == text.index("é")
    span = lines.span("d.comm", 4, 7)
    assert (span.line, span.col, span.end_line, span.end_col) == (3, 1, 3, 4)
    assert lines.region(span) == (4, 7)


def test_apply_replacement_insertion_deletion():
    text = "MASS_GENE=M, AMOR_REDUIT=0., X=1"
    edits = [TextEdit(0, 9, "MATR_MASS"),                     # rename
             TextEdit(13, 13, "AMOR_MODAL=_F(", (13, 27)),    # insert (wrap start)
             TextEdit(27, 27, ")", (13, 27)),                 # insert (wrap end)
             TextEdit(27, 32, "")]                            # delete ", X=1"
    new, mapping = apply_edits(text, edits)
    assert new == "MATR_MASS=M, AMOR_MODAL=_F(AMOR_REDUIT=0.)"
    # copied text maps exactly
    position = new.index("AMOR_REDUIT")
    assert mapping.start(position) == text.index("AMOR_REDUIT")
    assert mapping.end(position + len("AMOR_REDUIT")) == text.index("AMOR_REDUIT") + 11
    # inserted and replacing text maps to the region it stands for
    assert mapping.start(new.index("MATR_MASS")) == 0
    assert mapping.end(len("MATR_MASS")) == 9
    assert mapping.start(new.index("AMOR_MODAL")) == 13
    assert mapping.end(len(new)) == 27  # the inserted ')' stands for the wrapped text


def test_conflicting_edits_are_refused():
    assert TextEdit(0, 5, "x").conflicts_with(TextEdit(3, 8, "y"))
    assert TextEdit(4, 4, "x").conflicts_with(TextEdit(4, 4, "y"))  # order unclear
    assert TextEdit(4, 4, "x").conflicts_with(TextEdit(2, 6, "y"))  # inside a replacement
    assert not TextEdit(4, 4, "x").conflicts_with(TextEdit(4, 6, "y"))  # at its start
    assert not TextEdit(0, 4, "x").conflicts_with(TextEdit(4, 6, "y"))  # touching
    with pytest.raises(ValueError):
        apply_edits("abcdef", [TextEdit(0, 3, "x"), TextEdit(2, 4, "y")])


def test_chain_of_two_passes_maps_to_the_original():
    original = "A = EVAL('1+PI') ; B = 2"
    first, map1 = apply_edits(original, [TextEdit(4, 16, "1+pi")])
    assert first == "A = 1+pi ; B = 2"
    second, map2 = apply_edits(first, [TextEdit(0, 0, "# modern\n", (0, 1))])
    chain = EditChain([map1, map2])
    b = second.index("B")
    assert chain.region(b, b + 1) == (original.index("B"), original.index("B") + 1)
    # the rewritten expression maps to the EVAL call it replaced
    start = second.index("1+pi")
    assert chain.region(start, start + 4) == (4, 16)
    # text inserted in the second pass maps to its origin in the original
    assert chain.region(0, len("# modern")) == (0, 1)
