"""The fast path (``engine/syntax/fast.py``) against the general path (lexer, postlexer,
LALR driver): same AST, spans included, or the same diagnostics, on every deck of
decks/, on every deck-like string of the syntax and dialect tests, on the benchmark
deck and on generated decks and random edits of them. Also: the fast path does take
the benchmark deck and the seed deck (or the benchmark would measure the general path).
"""

from __future__ import annotations

import ast as pyast
import importlib.util
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ressort.base.diagnostics import DeckError
from ressort.syntax import fast, parser
from ressort.syntax.build import AstBuilder

ROOT = Path(__file__).resolve().parents[2]
DECKS = sorted((ROOT / "decks").glob("*.comm"))


@pytest.fixture(autouse=True, scope="module")
def _small_chunks():
    """Tokens come in chunks of whole statements (fast._CHUNK tokens at least): small
    chunks here, so that every test crosses chunk boundaries."""
    default = fast._CHUNK
    fast._CHUNK = 3
    yield
    fast._CHUNK = default


def _outcome(text: str, use_fast: bool) -> str:
    """The tree as text (repr shows every field: 1 and True, 1 and 1.0 differ), or the
    diagnostics."""
    try:
        return repr(parser._parse(text, "t.comm", fast=use_fast))
    except DeckError as error:
        return repr([(d.code, d.message, d.span, d.hint) for d in error.diagnostics])


def _taken_by_fast_path(text: str) -> bool:
    parser.parse("x = 1\n")  # the grammar, hence the fast path's tables
    text = text if text.endswith("\n") else text + "\n"
    builder = AstBuilder()
    builder.reset("t.comm", text)
    return fast.parse_fast(text, "t.comm", builder) is not None


def _same(text: str) -> None:
    assert _outcome(text, True) == _outcome(text, False)


def _benchmark_deck(lines: int) -> str:
    spec = importlib.util.spec_from_file_location("parse_bench", ROOT / "bench" /
                                                  "parse_bench.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.make_deck(lines)


def _test_strings() -> list[str]:
    """Every string constant of the syntax and dialect tests that looks like deck text."""
    found: set[str] = set()
    for path in sorted((ROOT / "tests").rglob("test_*.py")):
        if not path.name.startswith(("test_syntax", "test_dialects", "test_deck")):
            continue
        for node in pyast.walk(pyast.parse(path.read_text("utf-8"))):
            if isinstance(node, pyast.Constant) and isinstance(node.value, str) \
                    and ("\n" in node.value or "(" in node.value or "=" in node.value):
                found.add(node.value)
    return sorted(found)


@pytest.mark.parametrize("deck", DECKS, ids=lambda p: p.name)
def test_every_deck_reads_the_same_both_ways(deck):
    _same(deck.read_text("latin-1"))


def test_every_string_of_the_syntax_tests_reads_the_same_both_ways():
    strings = _test_strings()
    assert len(strings) > 300
    taken = 0
    for text in strings:
        _same(text)
        taken += _taken_by_fast_path(text)
    assert taken > 100  # the comparison is not empty: many are read by the fast path


def test_the_benchmark_and_seed_decks_take_the_fast_path(monkeypatch):
    deck = _benchmark_deck(400)
    assert _taken_by_fast_path(deck)
    _same(deck)
    monkeypatch.setattr(fast, "_CHUNK", 4096)  # the chunks of a real parse
    _same(_benchmark_deck(2000))
    assert _taken_by_fast_path((ROOT / "decks" / "sdnd111a.comm").read_text("utf-8"))


@pytest.mark.parametrize("text", [
    "x = (a)\ny = ((a + b)) * c\nz = -(a) ** -(b)\n",          # parentheses in spans
    "A = F(X=(1), Y=(b,), Z=())[0].u\n(f)(x)\n",
    "x = not a == b is not c not in d or e and f < g <= h\n",
    "x = a | b ^ c & d << e >> f + g - h * i / j // k % l @ m ** n ** -o\n",
    "x = - - ~+a ** b * -c\n",
    "for a, (b, c), in x:\n    if a:\n        pass\n    elif b: c = 1; d = 2;\n"
    "    else:\n        e = a,\nelse:\n    f = 1\n",
    "s = 'a' \"b\" '''c\nd''' r'\\e'\nt = b'x' + f'{y}' + u'z'\n",
    "n = 1, 1., .5, 1e5, 1_0, 0x1F, 0o7, 0b1, 1j, 10L\n",     # 10L: the same error
    "x = 07\n",
    "f(a, b=1, a=2)\n", "f(b=1, a)\n", "f(*a)\n", "f(**k)\n", "f(x for x in y)\n",
    "x = [1, 2,]\ny = []\nz = [a for a in b]\n",
    "(a) = 1\n[a, b] = c = d\nf() = 1\n",
    "if x:\npass\n", "if x:\n  a\n b\n", "  x = 1\n", "if x:\n\ta = 1\n",
    "x = (1 +\n     2)  # comment\n\n\n# end", "x = 1 \\\n  + 2\n",
    "x = (" * 120 + "1" + ")" * 120 + "\n",
    "é = 'à'; ü = é\n", "x = $\n", "x = 'abc\n", "print 'x'\n",
    "x = xr'a'\n", "x = rb'a' + Rb'b' + bR'c' + print'd'\n", "x = a==b\n", "(x := 1)\n",
    "e = ...\nf = a.b . c\ng = 1 .real + .5 + 5.\n", "x = {}\n", "x[1:2]\n",
])
def test_shapes_and_errors_read_the_same_both_ways(text):
    _same(text)


@pytest.mark.parametrize("text", [
    "x = (a)\ny = ((a + b)) * c\nz = -(a) ** -(b)\n",
    "A = F(X=(1), Y=(b,), Z=())[0].u\n(f)(x)\n",
    "x = not a == b is not c not in d or e and f < g <= h\n",
    "x = a | b ^ c & d << e >> f + g - h * i / j // k % l @ m ** n ** -o\n",
    "for a, (b, c), in x:\n    if a:\n        pass\n    elif b: c = 1; d = 2;\n"
    "    else:\n        e = a,\nelse:\n    f = 1\n",
    "s = 'a' \"b\" '''c\nd''' r'\\e'\nt = b'x' + f'{y}' + u'z'\n",
    "e = ...\nf = a.b . c\ng = 1 .real + .5 + 5. + None + True + False\n",
    "x = [1, 2,]\ny = []\n(a) = 1\n[a, b] = c = d\n",
])
def test_the_fast_path_reads_these_shapes(text):
    """Not a fallback in disguise: these are read by the fast path itself."""
    assert _taken_by_fast_path(text)


# ------------------------------------------------------------------ generated decks

# Mostly valid pieces, some that are not (keywords as names, Python 2 literals, bad
# escapes), so that both what the fast path reads and what it leaves are compared.
_GOOD_NAMES = st.sampled_from(["a", "B2", "_F", "MAIL", "é", "x_1", "pi", "CO", "reuse"])
_NAMES = _GOOD_NAMES | _GOOD_NAMES | st.sampled_from(["None", "True", "if", "in", "lambda"])
_GOOD_NUMBERS = st.sampled_from(["0", "1", "10", "1.", ".5", "2.5E-3", "1e10", "0x1F",
                                 "1_000", "3j", "0.0"])
_NUMBERS = _GOOD_NUMBERS | _GOOD_NUMBERS | st.sampled_from(["0777", "10L", "1__0"])
_GOOD_STRINGS = st.sampled_from(["'a'", '"b c"', "r'\\x'", "b'y'", "f'{z}'", "'''m\nl'''",
                                 "'\\n\\t'", "u'v'", "'a' 'b'", "'é'"])
_STRINGS = _GOOD_STRINGS | _GOOD_STRINGS | st.sampled_from(["ur'q'", "'\\x4'", "b'é'"])
_BINARY = st.sampled_from([" + ", " - ", "*", " / ", "//", " % ", " ** ", " | ", "&", " ^ ",
                           " << ", " >> ", " < ", " >= ", " == ", " != ", " is ", " is not ",
                           " in ", " not in ", " and ", " or ", " @ "])
_PREFIX = st.sampled_from(["-", "+", "~", "not ", "- "])
_SPACE = st.sampled_from(["", " ", "\n    ", "  # c\n"])


def _expressions(names, numbers, strings):
    atoms = names | names | numbers | strings

    def extend(inner):
        listed = st.lists(inner, max_size=4)
        keywords = st.dictionaries(names, inner, max_size=4).map(lambda d: list(d.items()))
        return (st.tuples(inner, _BINARY, inner).map("".join)
                | st.tuples(_PREFIX, inner).map("".join)
                | inner.map(lambda e: f"({e})")
                | listed.map(lambda es: "(" + ", ".join(es) + ("," if len(es) == 1 else "")
                             + ")")
                | st.tuples(listed, _SPACE).map(lambda x: "[" + ", ".join(x[0]) + x[1] + "]")
                | st.tuples(names, listed, keywords, _SPACE, st.booleans()).map(_call)
                | st.tuples(inner, names).map(lambda x: f"{x[0]}.{x[1]}")
                | st.tuples(inner, inner).map(lambda x: f"{x[0]}[{x[1]}]"))

    return st.recursive(atoms, extend, max_leaves=12)


def _call(parts) -> str:
    func, args, keywords, space, trailing = parts
    items = args + [f"{name}={value}" for name, value in keywords]
    return f"{func}({space}" + f",{space}".join(items) + ("," if trailing and items else "") \
        + ")"


def _statements(depth: int, expr, targets):
    simple = (expr
              | st.tuples(st.lists(targets, min_size=1, max_size=3), expr).map(
                  lambda x: " = ".join(x[0] + [x[1]]))
              | st.tuples(targets, targets).map(lambda x: f"{x[0]}, {x[1]} = f()")
              | st.just("pass") | st.just("def f(a, b=1):\n    return a"))
    lines = simple.map(lambda s: s + "\n")
    if depth == 0:
        return lines

    inner = st.lists(_statements(depth - 1, expr, targets), min_size=1, max_size=3).map(
        lambda body: "".join("    " + line for chunk in body for line in
                             chunk.splitlines(keepends=True)))
    blocks = (st.tuples(expr, inner, st.lists(st.tuples(expr, inner), max_size=2),
                        st.one_of(st.just(""), inner.map(lambda b: "else:\n" + b))).map(_if)
              | st.tuples(targets, expr, inner).map(lambda x: f"for {x[0]} in {x[1]}:\n{x[2]}"))
    return lines | blocks


def _if(parts) -> str:
    test, body, elifs, orelse = parts
    return f"if {test}:\n{body}" + "".join(f"elif {t}:\n{b}" for t, b in elifs) + orelse


def _decks(names, numbers, strings):
    expr = _expressions(names, numbers, strings)
    targets = names | names.map(lambda n: f"({n})") | st.tuples(expr, names).map(
        lambda x: f"{x[0]}.{x[1]}") | st.tuples(names, expr).map(lambda x: f"{x[0]}[{x[1]}]")
    return st.lists(_statements(2, expr, targets), min_size=1, max_size=5).map("".join)


_GOOD_DECKS = _decks(_GOOD_NAMES, _GOOD_NUMBERS, _GOOD_STRINGS)
_DECKS = _decks(_NAMES, _NUMBERS, _STRINGS)
_SETTINGS = settings(max_examples=150, deadline=None,
                     suppress_health_check=[HealthCheck.too_slow])


@_SETTINGS
@given(_GOOD_DECKS)
def test_generated_decks_read_the_same_both_ways(text):
    _same(text)


@_SETTINGS
@given(_DECKS)
def test_generated_decks_with_mistakes_read_the_same_both_ways(text):
    _same(text)


@_SETTINGS
@given(_DECKS, st.data())
def test_random_edits_of_generated_decks_read_the_same_both_ways(text, data):
    for _ in range(data.draw(st.integers(1, 3))):
        at = data.draw(st.integers(0, len(text)))
        cut = data.draw(st.integers(0, 3))
        piece = data.draw(st.sampled_from(["", "(", ")", ",", "=", "\n", "    ", "'", "#",
                                           ":", "\t", "*", "\\\n", "if ", "1"]))
        text = text[:at] + piece + text[at + cut:]
    _same(text)
