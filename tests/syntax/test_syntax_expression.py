"""parse_expression: expressions kept in strings (FORMULE VALE, EVAL), located in the deck."""

from __future__ import annotations

import pytest

from ressort.base.diagnostics import DeckError
from ressort.syntax import ast
from ressort.syntax.parser import parse, parse_expression


def test_spans_point_into_the_deck_where_the_string_content_starts():
    deck = "F = FORMULE(NOM_PARA='INST', VALE='AMPL*sin(OMEGA*INST) ')\n"
    literal = parse(deck).body[0].value.keywords[1].value
    line, col = literal.span.line, literal.span.col + 1  # after the opening quote
    node = parse_expression(literal.value, "case.comm", line, col)
    assert isinstance(node, ast.BinOp) and node.op == "*"
    assert node.left.id == "AMPL"
    call = node.right
    assert call.func.id == "sin"
    span = call.args[0].span
    assert span.file == "case.comm"
    assert deck.split("\n")[0][span.col - 1:span.end_col - 1] == "OMEGA*INST"


def test_multi_line_text_with_leading_and_trailing_line_ends():
    text = "\n   A0*sin(W0*INST) *\n   (-W0**2 + K0/M0)\n  "
    node = parse_expression(text, "case.comm", 10, 36)
    assert node.op == "*"
    assert (node.span.line, node.span.col) == (11, 4)
    assert (node.right.span.line, node.right.span.col) == (12, 5)


def test_first_line_columns_are_offset_later_lines_are_not():
    node = parse_expression("a +\nb", line=5, col=20)
    assert (node.left.span.line, node.left.span.col) == (5, 20)
    assert (node.right.span.line, node.right.span.col) == (6, 1)


def test_comments_and_tabs_are_allowed():
    node = parse_expression("\tsqrt(K / M)  # natural frequency\n")
    assert node.func.id == "sqrt"


def test_tuple_expression_is_unparenthesised():
    node = parse_expression("a, b")
    assert isinstance(node, ast.Tuple) and not node.parenthesized
    assert [e.id for e in node.elts] == ["a", "b"]


def test_old_style_upper_case_math_names_are_just_names():
    node = parse_expression("2.* PI * FREQ ")
    assert node.right.id == "FREQ" and node.left.right.id == "PI"


def test_a_default_position_is_line_1_col_1():
    node = parse_expression("x")
    assert (node.span.file, node.span.line, node.span.col) == ("<expr>", 1, 1)


@pytest.mark.parametrize("text", ["", "   ", "\n\n", "# just a comment"])
def test_empty_expression(text):
    with pytest.raises(DeckError) as caught:
        parse_expression(text, "case.comm", 3, 7)
    [d] = caught.value.diagnostics
    assert d.code == "E-SYNTAX" and (d.span.line, d.span.col) == (3, 7)
    assert "empty" in d.message


@pytest.mark.parametrize("text, position, code", [
    ("AMPL*sin(OMEGA*INST", (4, 18), "E-SYNTAX-BRACKET"),
    ("a +", (4, 13), "E-SYNTAX"),
    ("x = 1", (4, 12), "E-SYNTAX"),
    ("(REEL:INST) = AMPL*SIN(OMEGA*INST)", (4, 15), "E-SYNTAX"),
    ("a) + (b", (4, 11), "E-SYNTAX-BRACKET"),
    ("yield 1", (4, 10), "E-SYNTAX"),
    ("'abc", (4, 10), "E-SYNTAX-STRING"),
    ("1 $ 2", (4, 12), "E-SYNTAX"),
])
def test_errors_are_located_in_the_deck(text, position, code):
    with pytest.raises(DeckError) as caught:
        parse_expression(text, "case.comm", 4, 10)
    [d] = caught.value.diagnostics
    assert d.code == code, d.message
    assert (d.span.file, d.span.line, d.span.col) == ("case.comm", *position)


def test_end_of_expression_is_named_as_such():
    with pytest.raises(DeckError) as caught:
        parse_expression("a +")
    assert "end of the expression" in caught.value.diagnostics[0].message


def test_expression_after_a_deck_parse_and_back():
    """The shared parser switches modes cleanly between calls."""
    first = parse("if x:\n    y = (1,\n         2)\n")
    node = parse_expression("\n(1,\n 2)\n")
    second = parse("if x:\n    y = (1,\n         2)\n")
    assert isinstance(node, ast.Tuple)
    assert repr(first.body) == repr(second.body)
