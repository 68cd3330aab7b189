"""A hand-written parser for the shapes that fill long decks; Lark does the rest.

Most of a long deck is command calls with keyword arguments, ``_F(...)`` factors,
tuples of numbers, names, strings, simple arithmetic, and a few ``for`` and ``if``
blocks. For these, the general path (``lexer.py`` → ``postlex.py`` → the LALR driver of
``parser.py`` → the callbacks of ``build.py``) pays, per token, a token object, two
generator hops, several table look-ups and reductions, and a callback; this module
reads the same text with one regular expression into plain tuples and builds the same
nodes by recursive descent, calling the builder's own methods for everything but the
hottest nodes (names, literals, keyword arguments, calls), so that the checks and
spans are the builder's.

It never reports anything: at the first token or shape it does not handle, or at the
first error of any kind, it gives up (``parse_fast`` returns None) and the whole deck
goes the general way, which gives the diagnostics. So it only has to be right on what
it accepts: ``tests/test_syntax_fast.py`` compares both paths on every deck, the test
corpus and generated inputs. Blocks must be indented with spaces, lines must not end
with a backslash: otherwise the general path reads the deck.
"""

from __future__ import annotations

import re

from engine.diagnostics import Span
from engine.syntax import ast
from engine.syntax import build
from engine.syntax.build import AstBuilder
from engine.syntax.lexer import _NUMBER, _STRING, DeckToken

__all__ = ["parse_fast"]

_RADIX = frozenset("xXoObB")
_MAX_DEPTH = 200  # brackets open at once; the general path reports more
_MAX_BLOCKS = 100  # nested blocks; idem
_new_tuple = tuple.__new__  # a Span without the call of its constructor


class _GiveUp(Exception):
    """Not a shape this module reads; the general path takes the deck."""


# Infix operators of a 'test' (everything) and of an 'arith' (no comparison, no
# boolean operator): see the grammar's flat operator lists.
_ARITH_INFIX = frozenset(("|", "^", "&", "<<", ">>", "+", "-", "*", "/", "//", "%", "@",
                          "**"))
_TEST_INFIX = _ARITH_INFIX | frozenset(("<", ">", "==", "!=", "<=", ">=", "in", "not", "is",
                                        "or", "and"))
_ARITH_PREFIX = frozenset(("+", "-", "~"))
_TEST_PREFIX = _ARITH_PREFIX | frozenset(("not",))
# Tokens after which a comma-separated list goes on with another item.
_ITEM_START = frozenset(("NAME", "NUMBER", "STRING", "(", "[", "{", "-", "+", "~", "not",
                         "None", "True", "False", "...", "lambda", "await", "*", "yield"))
_CONSTANTS = {"None": None, "True": True, "False": False, "...": Ellipsis}


class _Tables:
    """What the tokenizer needs from the compiled grammar (``DeckLexer.configure``)."""

    def __init__(self, keywords: dict[str, str], operators: dict[str, str]):
        alternatives = "|".join(re.escape(op) for op in sorted(operators, key=len,
                                                                reverse=True))
        # Blanks are part of each match, so that they cost no turn of the loop; the
        # last alternative takes any other character (the general path reports it).
        self.pattern = re.compile(
            r"[ \t\f]*(?:(?P<NL>(?:\n[ \t\f]*|#[^\n]*)+)"
            rf"|(?P<STRING>{_STRING})"
            r"|(?P<NAME>[^\W\d]\w*)"
            rf"|(?P<NUMBER>{_NUMBER})"
            rf"|(?P<OP>{alternatives})"
            r"|(?P<OTHER>[\s\S]))")
        self.keywords = frozenset(keywords)
        self.types = {**keywords, **operators}  # token text → terminal name


_tables: _Tables | None = None


def configure(keywords: dict[str, str], operators: dict[str, str]) -> None:
    """Learn the terminals from the grammar (called by the parser module once)."""
    global _tables
    _tables = _Tables(keywords, operators)


def parse_fast(text: str, filename: str, builder: AstBuilder) -> list[ast.Stmt] | None:
    """The module body of ``text`` (ending with a line end), or None when the general
    path must read it. ``builder`` must have been reset for this text."""
    if _tables is None:
        return None
    try:
        tokens = _tokenize(text, _tables)
        return _Parser(tokens, filename, builder).module()
    except Exception:  # noqa: BLE001 - any doubt: the general path decides
        return None


def _tokenize(text: str, tables: _Tables) -> list[tuple]:
    """Tokens as tuples (kind, text, start offset, line, col, end line, end col), with
    NEWLINE, INDENT and DEDENT as the postlexer makes them; kind is the token's own
    text for keywords and operators."""
    tokens: list[tuple] = []
    append = tokens.append
    keywords = tables.keywords
    line, line_start = 1, 0
    depth = 0
    indents = [0]
    size = len(text)
    for found in tables.pattern.finditer(text):
        kind = found.lastgroup
        start, stop = found.span(kind)
        value = text[start:stop]
        if kind == "NAME":
            col = start - line_start + 1
            append((value if value in keywords else "NAME", value, start, line, col, line,
                    col + stop - start))
        elif kind == "OP":
            col = start - line_start + 1
            if value == "(" or value == "[" or value == "{":
                depth += 1
                if depth > _MAX_DEPTH:
                    raise _GiveUp
            elif value == ")" or value == "]" or value == "}":
                depth -= 1
                if depth < 0:
                    raise _GiveUp
            append((value, value, start, line, col, line, col + stop - start))
        elif kind == "NUMBER":
            col = start - line_start + 1
            append(("NUMBER", value, start, line, col, line, col + stop - start))
        elif kind == "STRING":
            col = start - line_start + 1
            first_line = line
            breaks = value.count("\n")
            if breaks:
                line += breaks
                line_start = start + value.rfind("\n") + 1
            append(("STRING", value, start, first_line, col, line, stop - line_start + 1))
        elif kind == "NL":
            col = start - line_start + 1
            first_line = line
            breaks = value.count("\n")
            if breaks:
                line += breaks
                line_start = start + value.rfind("\n") + 1
            if depth:
                continue
            append(("NEWLINE", value, start, first_line, col, line, stop - line_start + 1))
            if stop == size:
                continue
            indentation = value[value.rfind("\n") + 1:] if breaks else None
            if indentation is None or "\t" in indentation or "\f" in indentation:
                raise _GiveUp
            width = len(indentation)
            if width > indents[-1]:
                indents.append(width)
                if len(indents) > _MAX_BLOCKS:
                    raise _GiveUp
                append(("INDENT", "", stop, line, 0, line, 0))
            elif width < indents[-1]:
                while width < indents[-1]:
                    indents.pop()
                    append(("DEDENT", "", stop, line, 0, line, 0))
                if width != indents[-1]:
                    raise _GiveUp
        else:  # a character no token starts with, a backslash continuation...
            raise _GiveUp
    if depth or not tokens or tokens[0][4] != 1:
        raise _GiveUp
    for _ in range(len(indents) - 1):
        append(("DEDENT", "", size, line, 0, line, 0))
    append(("EOF", "", size, line, 0, line, 0))
    append(("EOF", "", size, line, 0, line, 0))
    return tokens


class _Parser:
    """Recursive descent over the tuples of ``_tokenize``; see the module docstring."""

    def __init__(self, tokens: list[tuple], filename: str, builder: AstBuilder):
        self.tokens = tokens
        self.kinds = [token[0] for token in tokens]
        self.at = 0
        self.file = filename
        self.builder = builder
        self.parenthesized = builder.parenthesized
        self.types = _tables.types

    # ----------------------------------------------------------------- helpers

    def _token(self, token: tuple) -> DeckToken:
        """The Lark token the general lexer would have made (for the builder's methods)."""
        kind, value, start, line, col, end_line, end_col = token
        name = kind if kind in ("NAME", "NUMBER", "STRING") else self.types[kind]
        return DeckToken(name, value, start, line, col, end_line, end_col, start + len(value))

    def _expect(self, kind: str) -> tuple:
        token = self.tokens[self.at]
        if token[0] != kind:
            raise _GiveUp
        self.at += 1
        return token

    def _start(self, node) -> tuple[int, int]:
        """Where a span that begins with ``node`` begins (its '(' if parenthesized)."""
        outer = self.parenthesized.get(id(node))
        if outer is not None:
            return outer[0].line, outer[0].column
        span = node.span
        return span.line, span.col

    def _end(self, node) -> tuple[int, int]:
        outer = self.parenthesized.get(id(node))
        if outer is not None:
            return outer[1].end_line, outer[1].end_column
        span = node.span
        return span.end_line, span.end_col

    # ----------------------------------------------------------------- statements

    def module(self) -> list:
        kinds = self.kinds
        body: list = []
        while True:
            kind = kinds[self.at]
            if kind == "EOF":
                return body
            if kind == "NEWLINE":
                self.at += 1
                continue
            statement = self.statement()
            if type(statement) is list:
                body.extend(statement)
            else:
                body.append(statement)

    def statement(self):
        kind = self.kinds[self.at]
        if kind == "if":
            return self.if_stmt()
        if kind == "for":
            return self.for_stmt()
        return self.simple_line()

    def simple_line(self) -> list:
        kinds = self.kinds
        smalls = [self.small()]
        while kinds[self.at] == ";":
            self.at += 1
            if kinds[self.at] == "NEWLINE":
                break
            smalls.append(self.small())
        self._expect("NEWLINE")
        return smalls

    def small(self):
        kinds = self.kinds
        if kinds[self.at] == "pass":
            token = self.tokens[self.at]
            self.at += 1
            return ast.Pass(span=Span(self.file, token[3], token[4], token[5], token[6]))
        first = self.testlist_star()
        if kinds[self.at] != "=":
            return self.builder.expr_stmt([first])
        children = [first]
        while kinds[self.at] == "=":
            self.at += 1
            children.append(self.testlist_star())
        return self.builder.assign(children)

    def suite(self) -> list:
        kinds = self.kinds
        if kinds[self.at] != "NEWLINE":
            return self.simple_line()
        self.at += 1
        self._expect("INDENT")
        body: list = []
        while kinds[self.at] != "DEDENT":
            if kinds[self.at] == "NEWLINE":
                raise _GiveUp
            statement = self.statement()
            if type(statement) is list:
                body.extend(statement)
            else:
                body.append(statement)
        self.at += 1
        return body

    def if_stmt(self):
        kinds, builder = self.kinds, self.builder
        children = [self._token(self._expect("if")), self.test()]
        self._expect(":")
        children.append(self.suite())
        while kinds[self.at] == "elif":
            keyword = self._token(self.tokens[self.at])
            self.at += 1
            test = self.test()
            self._expect(":")
            children.append(builder.elif_clause([keyword, test, self.suite()]))
        children.append(self.else_clause())
        return builder.if_stmt(children)

    def else_clause(self):
        if self.kinds[self.at] != "else":
            return None
        self.at += 1
        self._expect(":")
        return self.builder.else_clause([self.suite()])

    def for_stmt(self):
        keyword = self._token(self._expect("for"))
        target = self.exprlist()
        self._expect("in")
        iterable = self.testlist_star()
        self._expect(":")
        body = self.suite()
        return self.builder.for_stmt([keyword, target, iterable, body, self.else_clause()])

    # ----------------------------------------------------------------- expressions

    def testlist_star(self):
        return self._bare_tuple(self.test)

    def exprlist(self):
        return self._bare_tuple(self.arith)

    def _bare_tuple(self, item):
        """``a`` or ``a, b`` or ``a,``: the grammar's ``bare_tuple``."""
        first = item()
        kinds = self.kinds
        if kinds[self.at] != ",":
            return first
        elts = [first]
        while kinds[self.at] == ",":
            comma = self.tokens[self.at]
            self.at += 1
            if kinds[self.at] not in _ITEM_START:
                end = comma[5], comma[6]
                break
            elts.append(item())
        else:
            end = self._end(elts[-1])
        line, col = self._start(first)
        return ast.Tuple(elts=elts, parenthesized=False,
                         span=_new_tuple(Span, (self.file, line, col, end[0], end[1])))

    def arith(self):
        return self.test(_ARITH_PREFIX, _ARITH_INFIX)

    def test(self, prefixes=_TEST_PREFIX, infixes=_TEST_INFIX):
        """The flat operator list of the grammar's ``test`` (or ``arith``), given to the
        builder's precedence climbing; a lone operand is returned as it is."""
        kinds = self.kinds
        if kinds[self.at] not in prefixes:
            operand = self.primary()
            if kinds[self.at] not in infixes:
                return operand
            flat = [operand]
        else:
            flat = []
            self._operand(flat, prefixes)
        while kinds[self.at] in infixes:
            token = self.tokens[self.at]
            self.at += 1
            flat.append(self._token(token))
            if token[0] == "not":
                flat.append(self._token(self._expect("in")))
            self._operand(flat, prefixes)
        return self.builder._operators(flat)

    def _operand(self, flat: list, prefixes: frozenset) -> None:
        """Prefix operators, then a primary, onto the flat list."""
        kinds = self.kinds
        while kinds[self.at] in prefixes:
            flat.append(self._token(self.tokens[self.at]))
            self.at += 1
        flat.append(self.primary())

    def primary(self):
        token = self.tokens[self.at]
        kind = token[0]
        self.at += 1
        if kind == "NAME":
            node = ast.Name(id=token[1], span=_new_tuple(Span, (self.file,) + token[3:]))
        elif kind == "NUMBER":
            node = self.number(token)
        elif kind == "STRING":
            if self.kinds[self.at] == "STRING":
                node = self.strings(token)
            else:
                node = self.string(token)
        elif kind == "(":
            node = self.paren(token)
        elif kind == "[":
            node = self.list_display(token)
        elif kind in _CONSTANTS:
            node = ast.Constant(value=_CONSTANTS[kind], text=kind,
                                span=_new_tuple(Span, (self.file,) + token[3:]))
        else:
            raise _GiveUp
        kinds = self.kinds
        while True:
            kind = kinds[self.at]
            if kind == "(":
                node = self.call(node)
            elif kind == ".":
                self.at += 1
                name = self._expect("NAME")
                line, col = self._start(node)
                node = ast.Attribute(value=node, attr=name[1], span=_new_tuple(
                    Span, (self.file, line, col, name[5], name[6])))
            elif kind == "[":
                self.at += 1
                if kinds[self.at] == ":":
                    raise _GiveUp
                index = self.test()
                close = self._expect("]")
                line, col = self._start(node)
                node = ast.Subscript(value=node, index=index, span=_new_tuple(
                    Span, (self.file, line, col, close[5], close[6])))
            else:
                return node

    def call(self, func):
        kinds, tokens = self.kinds, self.tokens
        self.at += 1  # '('
        args: list = []
        keywords: list = []
        names: set[str] = set()
        file = self.file
        while kinds[self.at] != ")":
            kind = kinds[self.at]
            if kind == "NAME" and kinds[self.at + 1] == "=":
                name = tokens[self.at]
                self.at += 2
                value = self.test()
                word = name[1]
                if word in names:
                    raise _GiveUp  # the builder says it: keyword argument repeated
                names.add(word)
                end_line, end_col = self._end(value)
                keywords.append(ast.Keyword(
                    name=word, value=value,
                    name_span=_new_tuple(Span, (file,) + name[3:]),
                    span=_new_tuple(Span, (file, name[3], name[4], end_line, end_col))))
            elif keywords or kind == "*" or kind == "**":
                raise _GiveUp
            else:
                args.append(self.test())
            kind = kinds[self.at]
            if kind == ",":
                self.at += 1
            elif kind != ")":
                raise _GiveUp  # a generator expression, a walrus, an error...
        close = tokens[self.at]
        self.at += 1
        line, col = self._start(func)
        return ast.Call(func=func, args=args, keywords=keywords,
                        span=_new_tuple(Span, (file, line, col, close[5], close[6])))

    def _items(self, closer: str) -> tuple[list, tuple]:
        """``a, b, c`` up to ``closer``; returns the items and the closing token."""
        kinds = self.kinds
        elts = [self.test()]
        while kinds[self.at] == ",":
            self.at += 1
            if kinds[self.at] == closer:
                break
            elts.append(self.test())
        return elts, self._expect(closer)

    def paren(self, opening: tuple):
        kinds = self.kinds
        if kinds[self.at] == ")":
            close = self.tokens[self.at]
            self.at += 1
            return ast.Tuple(elts=[], span=Span(self.file, opening[3], opening[4], close[5],
                                                close[6]))
        first = self.test()
        if kinds[self.at] == ")":
            close = self.tokens[self.at]
            self.at += 1
            self.parenthesized[id(first)] = (self._token(opening), self._token(close))
            return first
        if kinds[self.at] != ",":
            raise _GiveUp  # a generator expression, a walrus, an error...
        self.at += 1
        if kinds[self.at] == ")":
            elts, close = [first], self._expect(")")
        else:
            elts, close = self._items(")")
            elts.insert(0, first)
        return ast.Tuple(elts=elts, span=_new_tuple(Span, (self.file, opening[3], opening[4],
                                                           close[5], close[6])))

    def list_display(self, opening: tuple):
        if self.kinds[self.at] == "]":
            close = self.tokens[self.at]
            self.at += 1
            elts = []
        else:
            elts, close = self._items("]")
        return ast.List(elts=elts, span=_new_tuple(Span, (self.file, opening[3], opening[4],
                                                          close[5], close[6])))

    # ----------------------------------------------------------------- literals

    def number(self, token: tuple):
        text = token[1]
        # the builder's own test (build.AstBuilder.number)
        if ("." in text or "e" in text or "E" in text) and text[-1] not in "jJlL" \
                and text[1:2] not in _RADIX and "_" not in text:
            value = float(text)
        else:
            value = build.number_value(text)  # looked up there, as the builder does
        return ast.Constant(value=value, text=text, span=_new_tuple(Span, (self.file,)
                                                                    + token[3:]))

    def string(self, token: tuple):
        text = token[1]
        part = build.string_part(text)
        span = _new_tuple(Span, (self.file,) + token[3:])
        if part.is_fstring:
            return ast.FString(text=text, span=span)
        return ast.Constant(value=part.value, text=text, span=span)

    def strings(self, first: tuple):
        parts = [self._token(first)]
        while self.kinds[self.at] == "STRING":
            parts.append(self._token(self.tokens[self.at]))
            self.at += 1
        return self.builder.strings(parts)
