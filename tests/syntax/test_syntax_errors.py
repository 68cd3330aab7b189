"""Bad input: every error is a located diagnostic in words, never a traceback."""

from __future__ import annotations

import pytest

from ressort.base.diagnostics import DeckError, ExitStatus, SourceText, render
from ressort.syntax import build
from ressort.syntax.parser import parse


def diagnose(source: str):
    with pytest.raises(DeckError) as caught:
        parse(source, "bad.comm")
    [diagnostic] = caught.value.diagnostics
    assert diagnostic.span is not None and diagnostic.span.file == "bad.comm"
    return diagnostic


def where(diagnostic):
    return diagnostic.span.line, diagnostic.span.col


# ----------------------------------------------------------------------- brackets


def test_unclosed_bracket_at_end_of_file_points_at_the_opener():
    d = diagnose("DEBUT()\nMESH = LIRE_MAILLAGE(UNITE=20,\n                     FORMAT='ASTER'\n")
    assert d.code == "E-SYNTAX-BRACKET"
    assert where(d) == (2, 21)
    assert d.message == ("unexpected end of file — the '(' opened at line 2 is never "
                         "closed")
    assert d.hint == "add the missing ')'"


def test_unclosed_bracket_found_at_a_later_statement():
    d = diagnose("A = F(X=1,\n      Y=2\nB = G(3)\nFIN()\n")
    assert d.code == "E-SYNTAX-BRACKET"
    assert where(d) == (1, 6)
    assert "never closed" in d.message
    assert any("bad.comm:3:1" in note and "expected ',' or ')'" in note for note in d.notes)


def test_mismatched_closer_names_the_opener():
    d = diagnose("X = [1, 2)\n")
    assert d.code == "E-SYNTAX-BRACKET"
    assert where(d) == (1, 10)
    assert d.message == "')' does not match the '[' opened at line 1, column 5"
    assert d.notes == ("the '[' is at bad.comm:1:5",)


def test_unmatched_closer():
    d = diagnose("DEBUT()\nFIN())\n")
    assert (d.code, where(d)) == ("E-SYNTAX-BRACKET", (2, 6))
    assert d.message.startswith("unmatched ')'")


def test_brackets_in_strings_and_comments_are_ignored_by_the_scan():
    d = diagnose("X = ['(', \"[\"  # ) ]\n     ,)\n")
    assert d.code == "E-SYNTAX-BRACKET" and where(d) == (2, 7)


# ----------------------------------------------------------------------- strings


def test_unterminated_string():
    d = diagnose("DEBUT()\nX = FORMULE(NOM_PARA='INST', VALE='sin(INST)\nFIN()\n")
    assert d.code == "E-SYNTAX-STRING"
    assert where(d) == (2, 35)
    assert "never closed" in d.message
    assert "triple quotes" in d.hint


def test_unterminated_triple_quoted_string():
    d = diagnose('X = 1\nT = """start\nof a title\n')
    assert d.code == "E-SYNTAX-STRING"
    assert where(d) == (2, 5)
    assert "triple-quoted" in d.message


def test_unterminated_string_with_prefix():
    d = diagnose("X = r'abc\n")
    assert (d.code, where(d)) == ("E-SYNTAX-STRING", (1, 5))


# ----------------------------------------------------------------------- words


@pytest.mark.parametrize("source, position, message", [
    ("f(a b)\n", (1, 5), "unexpected name 'b' — expected ',' or ')'"),
    ("X = \n", (1, 5), "unexpected end of line — expected an expression"),
    ("f(a=)\n", (1, 5), "unexpected ')' — expected an expression"),
    ("if x = 1:\n    pass\n", (1, 6), "unexpected '=' — expected ':'"),
    ("X = 3 4\n", (1, 7), "unexpected number 4 — expected an operator or end of line"),
    ("X = [1, 2 3]\n", (1, 11), "unexpected number 3 — expected ',' or ']'"),
    ("X = {1: 2 3: 4}\n", (1, 11), "unexpected number 3 — expected ',' or '}'"),
    ("def 3(): pass\n", (1, 5), "unexpected number 3 — expected a name"),
    ("for x y in z:\n    pass\n", (1, 7), "unexpected name 'y' — expected ',' or 'in'"),
    ("else:\n    pass\n", (1, 1), "unexpected keyword 'else' — expected a statement"),
    ("X = a.\n", (1, 7), "unexpected end of line — expected a name"),
    ("X = [1,,2]\n", (1, 8), "unexpected ',' — expected an expression or ']'"),
    ("X = 1 +\n", (1, 8), "unexpected end of line — expected an expression"),
])
def test_expected_tokens_in_words(source, position, message):
    d = diagnose(source)
    assert d.code == "E-SYNTAX"
    assert where(d) == position
    assert d.message == message


def test_missing_comma_between_keyword_arguments_on_two_lines():
    d = diagnose("X = F(A=1\n      B=2)\n")
    assert where(d) == (2, 7)
    assert d.hint == "a ',' is probably missing at the end of line 1"


def test_assignment_instead_of_comparison_hint():
    assert diagnose("if x = 1:\n    pass\n").hint == "to compare two values, write '=='"


def test_reserved_word_used_as_a_name():
    d = diagnose("class = 3\n")
    assert where(d) == (1, 7)
    assert "reserved word" in d.hint


@pytest.mark.parametrize("char, hint_words", [
    ("$", "no meaning"), ("?", "no meaning"), ("!", "'not x'"), ("\u2019", "typographic"),
    ("\u00a0", "non-breaking"), ("\x07", "invisible"),
])
def test_stray_characters(char, hint_words):
    d = diagnose(f"X = 1\nY = 2 {char} 3\n")
    assert d.code == "E-SYNTAX"
    assert where(d) == (2, 7)
    assert d.message.startswith("unexpected character")
    assert hint_words in d.hint


def test_backslash_not_at_end_of_line():
    d = diagnose("X = 1 + \\ \n    2\n")
    assert (d.code, where(d)) == ("E-SYNTAX", (1, 9))
    assert "last character" in d.hint


# ----------------------------------------------------------------------- indentation


def test_expected_indented_block():
    d = diagnose("for i in range(3):\nx = i\n")
    assert (d.code, where(d)) == ("E-INDENT", (2, 1))
    assert d.message == "expected an indented block after the 'for' on line 1"


def test_expected_indented_block_at_end_of_file():
    d = diagnose("def f():\n")
    assert d.code == "E-INDENT"
    assert "after the 'def' on line 1" in d.message


def test_unexpected_indentation():
    d = diagnose("X = 1\n    Y = 2\n")
    assert (d.code, where(d), d.message) == ("E-INDENT", (2, 5), "unexpected indentation")


def test_indented_first_line():
    assert where(diagnose("  X = 1\n")) == (1, 3)


def test_dedent_to_no_enclosing_level():
    d = diagnose("if x:\n        a = 1\n    b = 2\n")
    assert (d.code, where(d)) == ("E-INDENT", (3, 5))
    assert "columns 1, 9" in d.hint


def test_inconsistent_tabs_and_spaces():
    d = diagnose("if x:\n\ty = 1\n        z = 2\n")
    assert (d.code, where(d)) == ("E-INDENT", (3, 9))
    assert "tabs and spaces" in d.message


# ----------------------------------------------------------------------- Python 2


@pytest.mark.parametrize("source, position, words", [
    ("print 'young=', E\n", (1, 1), "print statement"),
    ("for i in l:\n    print i, l[i]\n", (2, 5), "print statement"),
    ("if x: print 'x'\n", (1, 7), "print statement"),
    ("exec 'x = 1'\n", (1, 1), "exec statement"),
    ("X = `Y`\n", (1, 5), "backquotes"),
    ("if a <> b:\n    pass\n", (1, 6), "'<>'"),
    ("X = 0777\n", (1, 5), "octal"),
    ("X = 10L\n", (1, 5), "long integer"),
    ("X = ur'\\d'\n", (1, 5), "prefix 'ur'"),
    ("try:\n    a\nexcept E, e:\n    pass\n", (3, 9), "except X, name"),
    ("raise aster.error, 'msg'\n", (1, 18), "raise X, value"),
])
def test_python2_constructs(source, position, words):
    d = diagnose(source)
    assert d.code == "E-PY2"
    assert where(d) == position
    assert words in d.message
    assert d.hint


def test_print_function_and_print_name_are_python3():
    parse("print('x', 1)\nprint\nprint >>f, 'x'\nprint (1), 2\n")


# ----------------------------------------------------------------------- compile-time checks


@pytest.mark.parametrize("source, position, message", [
    ("f(a=1, a=2)\n", (1, 8), "keyword argument repeated: a"),
    ("f(a=1, 2)\n", (1, 8), "a positional argument cannot follow keyword arguments"),
    ("return 1\n", (1, 1), "'return' outside a function"),
    ("break\n", (1, 1), "'break' outside a loop"),
    ("1 = x\n", (1, 1), "cannot assign to a literal"),
    ("f() = 1\n", (1, 1), "cannot assign to a function call"),
    ("X = 09\n", (1, 5), "leading zeros are not allowed in the decimal integer '09'"),
    ("X = '\\x4'\n", (1, 5), "truncated \\xXX escape in a string"),
    ("def f(a=1, b):\n    pass\n", (1, 12),
     "parameter 'b' without a default follows a parameter with a default"),
    ("X = a if b\n", (1, 7), "expected 'else' after the condition of this 'if'"),
])
def test_python_compile_time_errors(source, position, message):
    d = diagnose(source)
    assert d.code == "E-SYNTAX"
    assert where(d) == position
    assert d.message == message


def test_repeated_keyword_in_a_factor_points_at_the_second_name():
    d = diagnose("TEST_RESU(RESU=_F(NOM_CMP='DX',\n                  NOM_CMP='DY'))\n")
    assert where(d) == (2, 19)
    assert (d.span.end_col - d.span.col) == len("NOM_CMP")


# ----------------------------------------------------------------------- robustness


def test_deep_nesting_is_a_diagnostic():
    d = diagnose("X = " + "(" * 300 + "1" + ")" * 300 + "\n")
    assert d.code == "E-SYNTAX" and "brackets" in d.message


def test_deeply_nested_blocks_are_a_diagnostic():
    source = "".join("    " * i + "if x:\n" for i in range(120)) + "    " * 120 + "pass\n"
    assert diagnose(source).code == "E-INDENT"


def test_internal_errors_become_a_diagnostic(monkeypatch):
    def broken(text):
        raise ZeroDivisionError("boom")

    monkeypatch.setattr(build, "number_value", broken)
    d = diagnose("X = 1\n")
    assert d.code == "E-SYNTAX-INTERNAL"
    assert "ZeroDivisionError" in d.message and "bug" in d.hint


def test_render_shows_location_line_and_caret():
    source = "DEBUT()\nX = F(A=1\n      B=2)\n"
    with pytest.raises(DeckError) as caught:
        parse(source, "case.comm")
    [diagnostic] = caught.value.diagnostics
    text = render(diagnostic, {"case.comm": SourceText("case.comm", source)})
    lines = text.split("\n")
    assert lines[0] == ("case.comm:3:7: error[E-SYNTAX]: unexpected name 'B' — expected ',' "
                        "or ')'")
    assert lines[1] == "    3 |       B=2)"
    assert lines[2] == " " * 14 + "^"
    assert "hint: a ',' is probably missing at the end of line 2" in text


def test_deck_errors_map_to_the_user_error_exit_status():
    assert ExitStatus.USER_ERROR == 2  # the CLI maps DeckError to this status
