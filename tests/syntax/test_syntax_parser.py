"""The parser per construct: the AST we build, its values, literal texts and spans.

(test_syntax_differential.py compares shapes and positions with Python's own ``ast``;
this file checks what is ours: Constant.text, concatenated strings, name spans, the
parenthesised flag, elif chains, module attributes, the deck idioms of language.md.)
"""

from __future__ import annotations

import math

import pytest

from ressort.syntax import ast
from ressort.syntax.parser import parse


def only(source: str) -> ast.Stmt:
    [statement] = parse(source, "t.comm").body
    return statement


def value(source: str) -> ast.Expr:
    statement = only(source)
    assert isinstance(statement, ast.Assign)
    return statement.value


def text_of(source: str, span) -> str:
    """The characters a single-line span covers."""
    line = source.split("\n")[span.line - 1]
    return line[span.col - 1:span.end_col - 1]


@pytest.mark.parametrize("literal, expected", [
    ("1.", 1.0), (".5", 0.5), ("1.E-5", 1e-5), ("24674.E0", 24674.0), ("2e10", 2e10),
    ("0.9996E-6", 0.9996e-6), ("0x1F", 31), ("0o17", 15), ("0b101", 5), ("1_000", 1000),
    ("1j", 1j), ("2.5J", 2.5j), ("00", 0), ("7", 7), ("1_0.5e1_0", 10.5e10),
    ("123456789012345678901234567890", 123456789012345678901234567890),
])
def test_numbers_keep_value_and_text(literal, expected):
    node = value(f"X = {literal}\n")
    assert isinstance(node, ast.Constant)
    assert node.value == expected and type(node.value) is type(expected)
    assert node.text == literal
    assert (node.span.col, node.span.end_col) == (5, 5 + len(literal))


def test_negative_number_is_unary_minus_on_the_literal():
    node = value("X = -0.9996E-6\n")
    assert isinstance(node, ast.UnaryOp) and node.op == "-"
    assert node.operand.text == "0.9996E-6"
    assert (node.span.col, node.span.end_col) == (5, 15)


def test_infinite_float_literal_is_accepted_like_python():
    assert math.isinf(value("X = 1e999\n").value)


@pytest.mark.parametrize("literal, expected", [
    ("'abc'", "abc"), ('"abc"', "abc"), ("'''a\nb'''", "a\nb"), ('"""x"""', "x"),
    ("'a\\tb\\n'", "a\tb\n"), ("r'\\d\\n'", "\\d\\n"), ("u'x'", "x"),
    ("'\\x41\\101\\u00e9'", "AAé"),
    ("'\\N{GREEK SMALL LETTER ALPHA}'", "α"), ("'a\\\nb'", "ab"), ("'\\q'", "\\q"),
    ("'D''UNE'", "DUNE"), ("b'\\x00a'", b"\x00a"), ("rb'\\x'", b"\\x"),
])
def test_strings(literal, expected):
    node = value(f"X = {literal}\n")
    assert isinstance(node, ast.Constant)
    assert node.value == expected
    assert node.text == literal


def test_juxtaposed_strings_across_lines_are_one_constant():
    source = "T = ('A'\n     \"B\"  # comment\n     '''C''')\n"
    node = value(source)
    assert isinstance(node, ast.Constant)
    assert node.value == "ABC"
    assert node.text == "'A'\n     \"B\"  # comment\n     '''C'''"
    assert (node.span.line, node.span.col, node.span.end_line, node.span.end_col) == (1, 6, 3, 13)


def test_fstring_is_kept_as_text():
    node = value("X = f'{a}-{b!r}' 'tail'\n")
    assert isinstance(node, ast.FString)
    assert node.text == "f'{a}-{b!r}' 'tail'"


def test_triple_quoted_formula_spanning_lines():
    source = "F = FORMULE(NOM_PARA='INST', VALE='''A0*sin(W0*INST) *\n   (-W0**2)\n ''')\n"
    call = value(source)
    [_, vale] = call.keywords
    assert vale.value.value == "A0*sin(W0*INST) *\n   (-W0**2)\n "
    assert (vale.value.span.line, vale.value.span.end_line) == (1, 3)


def test_command_call_with_factor_keywords():
    source = ("DEBUT(CODE=_F(NOM='MYCASE', NIV_PUB_WEB='INTERNET'),"
              " DEBUG=_F(SDVERI='OUI'))\n")
    statement = only(source)
    assert isinstance(statement, ast.ExprStmt)
    call = statement.value
    assert isinstance(call, ast.Call) and call.func.id == "DEBUT" and call.args == []
    assert [k.name for k in call.keywords] == ["CODE", "DEBUG"]
    code = call.keywords[0]
    assert text_of(source, code.name_span) == "CODE"
    assert text_of(source, code.span) == "CODE=_F(NOM='MYCASE', NIV_PUB_WEB='INTERNET')"
    inner = code.value
    assert inner.func.id == "_F"
    assert [(k.name, k.value.value) for k in inner.keywords] == [
        ("NOM", "MYCASE"), ("NIV_PUB_WEB", "INTERNET")]


def test_reuse_and_multi_line_call():
    source = ("MESH = DEFI_GROUP(reuse=MESH, MAILLAGE=MESH,\n"
              "                  CREA_GROUP_MA=_F(NOM='ALL', TOUT='OUI'))   # in place\n")
    statement = only(source)
    assert isinstance(statement, ast.Assign)
    assert statement.targets[0].id == "MESH"
    reuse = statement.value.keywords[0]
    assert (reuse.name, reuse.value.id) == ("reuse", "MESH")
    assert (statement.span.line, statement.span.end_line, statement.span.end_col) == (1, 2, 59)


def test_co_outputs_in_a_tuple_of_factors_with_trailing_comma():
    source = ("PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',\n"
              "          MATR_ASSE_GENE=(_F(MATRICE=CO(\"MGEN\"), MATR_ASSE=MASS),\n"
              "                          _F(MATRICE=CO(\"KGEN\"), MATR_ASSE=STIFF)),)\n")
    call = only(source).value
    gene = call.keywords[2].value
    assert isinstance(gene, ast.Tuple) and gene.parenthesized and len(gene.elts) == 2
    co = gene.elts[1].keywords[0].value
    assert (co.func.id, co.args[0].value) == ("CO", "KGEN")


def test_one_element_tuple_and_parenthesised_value():
    assert isinstance(value("X = (0.1,)\n"), ast.Tuple)
    assert value("X = (0.1,)\n").elts[0].value == 0.1
    inner = value("X = (0.1)\n")
    assert isinstance(inner, ast.Constant) and (inner.span.col, inner.span.end_col) == (6, 9)


def test_bare_tuple_is_marked_unparenthesised():
    node = value("X = 1, 2,\n")
    assert isinstance(node, ast.Tuple) and not node.parenthesized
    assert [e.value for e in node.elts] == [1, 2]


def test_dict_with_unpacking_and_keyword_unpacking_in_a_call():
    node = value("X = {'A': 1, **base}\n")
    assert [item.key.value if item.key else None for item in node.items] == ["A", None]
    call = only("TEST_RESU(**motclefs)\n").value
    assert call.keywords[0].name is None and call.keywords[0].value.id == "motclefs"
    assert call.keywords[0].name_span is None


def test_semicolons_and_trailing_semicolon():
    module = parse("a = 1; b = 2;\nFIN();\n")
    assert [type(s).__name__ for s in module.body] == ["Assign", "Assign", "ExprStmt"]


def test_comments_blank_lines_and_continuations():
    source = ("# header\n\n   # indented comment\nX = 1 + \\\n    2   # trailing\n"
              "Y = [1,\n# inside\n     2]\n")
    module = parse(source)
    assert [s.targets[0].id for s in module.body] == ["X", "Y"]
    assert (module.body[0].span.line, module.body[0].span.end_line) == (4, 5)


def test_elif_chain_is_nested_ifs():
    source = "if a:\n    x = 1\nelif b:\n    x = 2\nelse:\n    x = 3\n"
    first = only(source)
    assert isinstance(first, ast.If) and first.test.id == "a"
    [second] = first.orelse
    assert isinstance(second, ast.If) and second.test.id == "b"
    assert second.orelse[0].value.value == 3
    assert (first.span.line, first.span.end_line) == (1, 6)
    assert (second.span.line, second.span.end_line) == (3, 6)


def test_for_loop_over_range_with_tuple_target():
    loop = only("for i, (a, b) in enumerate(pairs):\n    TAB[i] = a * b\n")
    assert isinstance(loop, ast.For)
    assert isinstance(loop.target, ast.Tuple) and not loop.target.parenthesized
    assert isinstance(loop.body[0].targets[0], ast.Subscript)


def test_function_definition_parameters():
    func = only("def f(a, b=2, *args, c, d=4, **kw):\n    return a\n")
    kinds = [(p.name, p.kind, p.default.value if p.default else None)
             for p in func.params.params]
    assert kinds == [("a", "normal", None), ("b", "normal", 2), ("args", "varargs", None),
                     ("c", "kwonly", None), ("d", "kwonly", 4), ("kw", "varkw", None)]
    assert isinstance(func.body[0], ast.Return)


def test_imports():
    module = parse("import os.path as p, sys\nfrom math import *\nfrom .. import x as y\n")
    first, second, third = module.body
    assert [(a.name, a.asname) for a in first.names] == [("os.path", "p"), ("sys", None)]
    assert (second.module, second.names[0].name) == ("math", "*")
    assert (third.level, third.module, third.names[0].asname) == (2, "", "y")


def test_comparisons_and_booleans():
    node = value("X = not a < b <= c and d is not None or e not in f\n")
    assert isinstance(node, ast.BoolOp) and node.op == "or"
    left, right = node.values
    assert left.op == "and"
    negated = left.values[0]
    assert negated.op == "not" and negated.operand.ops == ["<", "<="]
    assert left.values[1].ops == ["is not"]
    assert right.ops == ["not in"]


def test_precedence_of_power_and_unary_minus():
    node = value("X = -2 ** -1 * 3\n")
    assert node.op == "*"
    assert node.left.op == "-" and node.left.operand.op == "**"
    assert node.left.operand.right.op == "-"


def test_subscripts_slices_and_attributes():
    node = value("X = a.b[1:2, ::3][-1].c\n")
    assert isinstance(node, ast.Attribute) and node.attr == "c"
    index = node.value.value.index
    assert isinstance(index, ast.Tuple)
    assert index.elts[1].step.value == 3 and index.elts[1].lower is None


def test_augmented_assignment_assert_pass_and_del():
    module = parse("ii += 1\nassert x > 0, 'neg'\npass\ndel a, b[0]\n")
    aug, check, empty, delete = module.body
    assert (aug.op, aug.target.id) == ("+", "ii")
    assert check.msg.value == "neg"
    assert isinstance(empty, ast.Pass)
    assert len(delete.targets) == 2


def test_comprehensions_lambda_and_conditional():
    node = value("X = [t * i for i in range(9) if i % 2]\n")
    assert isinstance(node, ast.ListComp)
    assert node.generators[0].ifs[0].op == "%"
    assert isinstance(value("F = lambda x, y=2: x + y\n"), ast.Lambda)
    choice = value("X = 1 if a else 2\n")
    assert isinstance(choice, ast.IfExp) and choice.test.id == "a"


def test_try_with_while_class_and_decorator():
    module = parse("try:\n    a\nexcept E as e:\n    b\nfinally:\n    c\n"
                   "with open(f) as g:\n    pass\nwhile n:\n    n -= 1\n"
                   "@dec\nclass A(B):\n    x = 1\n")
    trial, context, loop, klass = module.body
    assert trial.handlers[0].name == "e" and len(trial.finalbody) == 1
    assert context.items[0].target.id == "g"
    assert isinstance(loop, ast.While)
    assert klass.decorators[0].id == "dec" and klass.bases[0].id == "B"
    assert klass.span.line == 12  # the 'class' line, as in Python


def test_module_span_source_and_encoding():
    source = "x = 1\r\ny = 2"
    module = parse(source, "m.comm")
    assert module.source == "x = 1\ny = 2"
    assert module.encoding == "utf-8"
    assert (module.span.line, module.span.col, module.span.end_line, module.span.end_col) == (
        1, 1, 2, 6)
    assert module.body[1].span.line == 2


@pytest.mark.parametrize("source", ["", "\n\n", "# only a comment", "   \n\t\n", "\ufeff"])
def test_empty_decks(source):
    module = parse(source)
    assert module.body == []


def test_tab_indented_block_and_crlf_line_ends():
    module = parse("for i in range(3):\r\n\tif i:\r\n\t\tx = i\r\n\telse:\r\n\t\tx = 0\r\n"
                   "FIN()\r\n")
    loop, fin = module.body
    assert isinstance(loop.body[0], ast.If)
    assert fin.span.line == 6


def test_after_fin_text_is_still_parsed():
    module = parse("FIN()\nx = 1\n")
    assert len(module.body) == 2


def test_every_span_is_inside_the_text():
    source = ("X = _F(A=1., B=(1, 2,), C='s')\nfor i in range(3):\n    if i > 1 and not X:\n"
              "        L = [v ** 2 for v in (1, 2)]\n")
    module = parse(source)
    lines = source.split("\n")
    for node in ast.walk(module):
        span = node.span
        assert 1 <= span.line <= span.end_line <= len(lines)
        assert 1 <= span.col and (span.end_line > span.line or span.end_col >= span.col)
        assert span.end_col <= len(lines[span.end_line - 1]) + 1
