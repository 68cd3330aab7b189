"""Deck text → our AST (``ressort.syntax.ast``), or DeckError with located diagnostics.

Public API (other layers code against exactly this):

* ``parse(text, filename)`` → ``ast.Module``
* ``parse_file(path)`` → ``ast.Module`` (``read_source`` + ``parse``)
* ``parse_expression(text, filename, line, col)`` → ``ast.Expr``, for expressions kept
  in strings (``FORMULE(VALE='...')``, ``EVAL("...")`` in old decks); spans point into
  the deck.

The grammar (``grammar/aster.lark``) is compiled once, lazily, into a Lark LALR parser
with our lexer (``lexer.py``), our postlexer (indentation, ``postlex.py``) and our AST
builder (``build.py``) as its transformer, so the concrete tree is never built. Lark's
grammar analysis is cached on disk (in the user's cache folder): it costs more than
parsing a long deck. Set RESSORT_NO_GRAMMAR_CACHE=1 to turn the cache off.
Nothing from Lark leaves this package: every failure becomes a Diagnostic.

A deck is first offered to the fast path (``fast.py``: a hand-written parser for the
shapes that fill long decks, building the same AST); when it gives up, at the first
shape it does not read or at any error, the deck goes the general way described below.

Lark's own LALR loop is generic (one method call per token, a hashed ``Rule`` object
per reduction, a callback even for the dozens of single-child reductions an
expression climbs through); ``_Driver`` runs the same parse table and the same
callbacks in a tighter loop, and leaves out the single-child reductions whose callback
would return its child unchanged: same AST, about twice as fast. On a syntax error it
gives up and the deck is parsed again by Lark's loop, whose exception the diagnostics
(``errors.py``) know how to read.
"""

from __future__ import annotations

import gc
import os
import sys
import threading
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import lark
from lark import Lark
from lark.exceptions import UnexpectedInput
from lark.lexer import PatternStr
from lark.parse_tree_builder import ChildFilter, ExpandSingleChild
from lark.parsers.lalr_analysis import Shift

from ressort.base.diagnostics import DeckError, Diagnostic, Span
from ressort.host.user_cache import made_user_cache_folder
from ressort.syntax import ast
from ressort.syntax.build import AstBuilder
from ressort.syntax.checks import check_module
from ressort.syntax.errors import ParseContext, diagnose
from ressort.syntax.fast import configure as configure_fast_path
from ressort.syntax.fast import parse_fast
from ressort.syntax.lexer import DeckLexer
from ressort.syntax.postlex import DeckPostLexer
from ressort.syntax.problems import SyntaxProblem
from ressort.syntax.source import normalise_newlines, read_source

__all__ = ["parse", "parse_file", "parse_expression"]

_NO_CACHE_VARIABLE = "RESSORT_NO_GRAMMAR_CACHE"


class _NoAction(Exception):
    """The driver met a token the table has no action for (a syntax error)."""


def _passes_its_child_through(size: int, callback) -> bool:
    """True for a one-symbol rule whose callback returns that symbol's value unchanged
    (an inlined ``?rule`` alternative, possibly behind a filter that keeps its child)."""
    if size != 1:
        return False
    while isinstance(callback, ChildFilter):
        if list(callback.to_include) != [(0, False)] or getattr(callback, "append_none", 0):
            return False
        callback = callback.node_builder
    return isinstance(callback, ExpandSingleChild)


class _Driver:
    """LALR over Lark's parse table with Lark's callbacks; see the module docstring.

    Table entries become integers: ``n >= 0`` shifts to (or, after a reduction, goes
    to) state ``n``; ``~r`` reduces by rule ``r`` of ``rules`` = (size, goto symbol,
    callback or None when the reduction leaves the value as it is).
    """

    def __init__(self, lark_parser: Lark):
        inner = lark_parser.parser.parser.parser  # frontend → LALR_Parser → _Parser
        table = inner.parse_table
        callbacks = inner.callbacks
        rule_numbers: dict[object, int] = {}
        self.rules: list[tuple[int, str, object]] = []
        self.states: dict[object, dict[str, int]] = {}
        for state, actions in table.states.items():
            row: dict[str, int] = {}
            for symbol, (action, argument) in actions.items():
                if action is Shift:
                    row[symbol] = argument
                    continue
                number = rule_numbers.get(argument)
                if number is None:
                    number = rule_numbers[argument] = len(self.rules)
                    size = len(argument.expansion)
                    callback = callbacks[argument]
                    kept = None if _passes_its_child_through(size, callback) else callback
                    self.rules.append((size, argument.origin.name, kept))
                row[symbol] = ~number
            self.states[state] = row
        self.token_callbacks = {name: cb for name, cb in callbacks.items()
                                if isinstance(name, str)}
        self.start_states = table.start_states
        self.end_states = table.end_states

    def parse(self, tokens, start: str):
        states, rules, token_callbacks = self.states, self.rules, self.token_callbacks
        end_state = self.end_states[start]
        state_stack = [self.start_states[start]]
        value_stack: list = []
        push_state, push_value = state_stack.append, value_stack.append
        last = None
        for token in tokens:
            last = token
            kind = token.type
            while True:
                action = states[state_stack[-1]].get(kind)
                if action is None:
                    raise _NoAction
                if action >= 0:
                    push_state(action)
                    callback = token_callbacks.get(kind)
                    push_value(token if callback is None else callback(token))
                    break
                size, goto, callback = rules[~action]
                if callback is None:  # one child, passed through: only the state changes
                    state_stack.pop()
                else:
                    if size:
                        children = value_stack[-size:]
                        del state_stack[-size:]
                        del value_stack[-size:]
                    else:
                        children = []
                    push_value(callback(children))
                push_state(states[state_stack[-1]][goto])
        # end of input: reduce until the start symbol is complete
        while True:
            action = states[state_stack[-1]].get("$END")
            if action is None or action >= 0:
                raise _NoAction
            size, goto, callback = rules[~action]
            if callback is None:
                state_stack.pop()
            else:
                if size:
                    children = value_stack[-size:]
                    del state_stack[-size:]
                    del value_stack[-size:]
                else:
                    children = []
                push_value(callback(children))
            push_state(states[state_stack[-1]][goto])
            if state_stack[-1] == end_state:
                del last
                return value_stack[-1]


class _Text:
    """What ``DeckLexer.lex`` reads of Lark's lexer state: the text."""

    __slots__ = ("text",)

    def __init__(self, text: str):
        self.text = text


@dataclass
class _Machinery:
    lark: Lark
    builder: AstBuilder
    postlexer: DeckPostLexer
    keyword_types: frozenset[str]
    literals: dict[str, str]
    driver: _Driver


_lock = threading.Lock()
_machinery: _Machinery | None = None


def _cache_file() -> str | bool:
    """Where Lark keeps its grammar analysis; False (no cache) if there is no such place."""
    if os.environ.get(_NO_CACHE_VARIABLE):
        return False
    folder = made_user_cache_folder()
    if folder is None:
        return False
    version = f"{sys.version_info[0]}{sys.version_info[1]}"
    return str(folder / f"aster-grammar-lark{lark.__version__}-py{version}.cache")


def _build() -> _Machinery:
    grammar = resources.files("ressort.grammar").joinpath("aster.lark").read_text("utf-8")
    builder = AstBuilder()
    postlexer = DeckPostLexer()
    options = dict(parser="lalr", lexer=DeckLexer, postlex=postlexer, transformer=builder,
                   start=["module", "expression"], maybe_placeholders=True)
    cache = _cache_file()
    try:
        parser = Lark(grammar, cache=cache, **options)
    except Exception:  # noqa: BLE001 - a broken cache file must not stop the parser
        parser = Lark(grammar, cache=False, **options)
    literals = {t.name: t.pattern.value for t in parser.terminals
                if isinstance(t.pattern, PatternStr)}
    keywords = {value: name for name, value in literals.items() if value.isidentifier()}
    DeckLexer.configure(literals)
    configure_fast_path(DeckLexer._keywords, DeckLexer._operators)
    return _Machinery(parser, builder, postlexer, frozenset(keywords.values()), literals,
                      _Driver(parser))


def _get_machinery() -> _Machinery:
    global _machinery
    if _machinery is None:
        _machinery = _build()
    return _machinery


# ------------------------------------------------------------------------------- API


def parse(text: str, filename: str = "<deck>") -> ast.Module:
    """Parse a whole deck; raise DeckError (E-SYNTAX, E-INDENT, E-PY2, ...) on errors."""
    return _parse(text, filename, fast=True)


def _parse(text: str, filename: str, fast: bool) -> ast.Module:
    """``parse``; ``fast=False`` leaves out the fast path (fast.py), for the tests that
    compare the two paths."""
    try:
        text = normalise_newlines(text)
        if text.startswith("\ufeff"):
            text = text[1:]
        body = _run(text, filename, expression=False, fast=fast)
        end_line = text.count("\n") + 1
        end_col = len(text) - (text.rfind("\n") + 1) + 1
        return ast.Module(body=body, source=text, span=Span(filename, 1, 1, end_line, end_col))
    except DeckError:
        raise
    except Exception as error:  # noqa: BLE001 - no traceback may reach the user
        raise DeckError(_internal(error, filename)) from None


def parse_file(path: str | Path) -> ast.Module:
    """Read (see ``source.read_source``) and parse a deck file."""
    source = read_source(path)
    module = parse(source.text, str(path))
    module.encoding = source.encoding
    return module


def parse_expression(text: str, filename: str = "<expr>", line: int = 1,
                     col: int = 1) -> ast.Expr:
    """Parse one expression whose first character sits at ``line``:``col`` of the deck."""
    try:
        text = normalise_newlines(text)
        if not _has_code(text):
            raise DeckError(Diagnostic("E-SYNTAX", "expected an expression, found an empty "
                                       "string", Span.point(filename, line, col)))
        # Padding puts every position where it is in the deck; in expression mode the
        # postlexer ignores line ends and leading blanks.
        padded = "\n" * (max(line, 1) - 1) + " " * (max(col, 1) - 1) + text
        return _run(padded, filename, expression=True)
    except DeckError:
        raise
    except Exception as error:  # noqa: BLE001 - no traceback may reach the user
        raise DeckError(_internal(error, filename)) from None


# ------------------------------------------------------------------------------- internals


def _has_code(text: str) -> bool:
    return any(line.strip() and not line.lstrip().startswith("#") for line in text.split("\n"))


def _run(text: str, filename: str, expression: bool, fast: bool = False):
    source = text if expression or text.endswith("\n") else text + "\n"
    collecting = gc.isenabled()
    with _lock:
        machinery = _get_machinery()
        builder, postlexer = machinery.builder, machinery.postlexer
        builder.reset(filename, source)
        postlexer.expression_mode = expression
        postlexer.filename = filename
        DeckLexer.start_depth = 1 if expression else 0
        DeckLexer.filename = filename
        postlexer.text = source
        # The parse allocates many small objects and no reference cycles; pausing the
        # cyclic garbage collector meanwhile saves about 15 % of the time.
        gc.disable()
        start = "expression" if expression else "module"
        try:
            # the common shapes first (fast.py); anything else, the general path
            result = parse_fast(source, filename, builder) if fast else None
            if result is None:
                builder.reset(filename, source)
                result = _general(machinery, source, filename, start)
            if expression:
                check_module([], builder.functions, builder.suspensions)
            else:
                check_module(result, builder.functions, builder.suspensions)
            return result
        except SyntaxProblem as problem:
            raise DeckError(problem.diagnostic()) from None
        except UnexpectedInput as error:
            context = ParseContext(text=text, filename=filename,
                                   keyword_types=machinery.keyword_types,
                                   literals=machinery.literals, expression_mode=expression)
            raise DeckError(diagnose(error, context)) from None
        except RecursionError:
            raise DeckError(Diagnostic("E-SYNTAX", "the deck is nested too deeply to be read",
                                       Span.point(filename, 1, 1))) from None
        finally:
            if collecting:
                gc.enable()
            builder.reset(filename, "")
            postlexer.text = ""


def _general(machinery: _Machinery, source: str, filename: str, start: str):
    """Our lexer, postlexer and LALR driver; Lark's own loop on a syntax error."""
    tokens = machinery.postlexer.process(DeckLexer(None).lex(_Text(source), None))
    try:
        return machinery.driver.parse(tokens, start)
    except (_NoAction, UnexpectedInput):
        # a syntax error: Lark's own loop reports it the way errors.py reads it
        machinery.builder.reset(filename, source)
        return machinery.lark.parse(source, start=start)


def _internal(error: Exception, filename: str) -> Diagnostic:
    return Diagnostic(
        "E-SYNTAX-INTERNAL", f"internal error while reading the deck "
        f"({type(error).__name__}: {error})", Span.point(filename, 1, 1),
        hint="this is a bug in Ressort; please report it with the deck")
