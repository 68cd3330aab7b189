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
from collections.abc import Iterator

from ressort.base.diagnostics import Span
from ressort.syntax import ast, build
from ressort.syntax.build import AstBuilder
from ressort.syntax.lexer import _NUMBER, _STRING, DeckToken

__all__ = ["parse_fast"]

_RADIX = frozenset("xXoObB")
_MAX_DEPTH = 200  # brackets open at once; the general path reports more
_MAX_BLOCKS = 100  # nested blocks; idem
_new_tuple = tuple.__new__  # a Span without the call of its constructor


class _GiveUp(Exception):
    """Not a shape this module reads; the general path takes the deck."""


# Binding strength of the binary operators below the power (Python's table, as in
# build.py); '**' and the prefix signs are read by ``_Parser.unary``.
_RANKS = {"|": 5, "^": 6, "&": 7, "<<": 8, ">>": 8, "+": 9, "-": 9, "*": 10, "/": 10,
          "//": 10, "%": 10, "@": 10}
_SIGNS = frozenset(("+", "-", "~"))
# Comparisons and boolean operators: left to the builder's precedence climbing.
_LOGIC = frozenset(("<", ">", "==", "!=", "<=", ">=", "in", "not", "is", "or", "and"))
# Tokens after which a comma-separated list goes on with another item.
_ITEM_START = frozenset(("NAME", "NUMBER", "STRING", "(", "[", "{", "-", "+", "~", "not",
                         "None", "True", "False", "...", "lambda", "await", "*", "yield"))
_CONSTANTS = {"None": None, "True": True, "False": False, "...": Ellipsis}
_POSTFIX = frozenset(("(", ".", "["))
# Tokens that end an expression: a name or literal before one of them stands alone.
_AFTER_OPERAND = frozenset((",", ")", "]", "}", ":", ";", "=", "NEWLINE"))
_DEPTH = {"(": 1, "[": 1, "{": 1, ")": -1, "]": -1, "}": -1}
_CHUNK = 4096  # tokens at least per chunk of top-level statements
# Keywords that go on with the statement before them at the same indentation.
_CONTINUATIONS = frozenset(("else", "elif", "except", "finally"))


class _Tables:
    """What the tokenizer needs from the compiled grammar (``DeckLexer.configure``)."""

    def __init__(self, keywords: dict[str, str], operators: dict[str, str]):
        alternatives = "|".join(re.escape(op) for op in sorted(operators, key=len,
                                                                reverse=True))
        # One match per token, its leading blanks included (they cost no turn of the
        # loop). The alternatives are those of lexer.py, reordered for speed without
        # changing what matches: first the punctuation that starts no longer token, then a name
        # not followed by a quote (possessive: it must not shrink to let one follow;
        # otherwise it may be a string prefix), line ends, strings, names, numbers,
        # the other operators (longest first). The last alternative takes any other
        # character (the general path reports it).
        self.pattern = re.compile(
            r"([ \t\f]*)(?:([(),\[\]{};~]|=(?!=)|:(?!=)|\.(?!\.\.|\d))"
            r"|([^\W\d]\w*+)(?!['\"])"
            r"|((?:\n[ \t\f]*|#[^\n]*)+)"
            rf"|({_STRING})"
            r"|([^\W\d]\w*)"
            rf"|({_NUMBER})"
            rf"|({alternatives})"
            r"|([\s\S]))")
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
        return _Parser(filename, builder).module(_tokenize(text, filename, _tables))
    except Exception:  # noqa: BLE001 - any doubt: the general path decides
        return None


def _tokenize(text: str, filename: str, tables: _Tables) -> Iterator[list[tuple]]:
    """Tokens as tuples (kind, text, start offset, span), with NEWLINE, INDENT and
    DEDENT (span None) where the postlexer makes them; kind is the token's own text for
    keywords and operators, whose span is a plain tuple of the same fields.

    They come in lists of whole top-level statements, each ended by two EOF tokens, so
    that a long deck never has all its tokens in memory at once."""
    tokens: list[tuple] = []
    cut = False  # the tokens so far end a top-level statement and make a chunk
    checked = False  # the first line's indentation
    append = tokens.append
    keywords = tables.keywords
    depths = _DEPTH
    line, line_start = 1, 0
    depth = 0
    indents = [0]
    size = len(text)
    pos = 0
    for found in tables.pattern.finditer(text):
        blanks, punctuation, name, newline, string, prefixed, number, op, _ = found.groups()
        if blanks:
            pos += len(blanks)
        op = punctuation or op
        name = name or prefixed
        if cut:
            cut = False
            if name not in _CONTINUATIONS:
                checked = checked or _check_first(tokens)
                append(("EOF", "", pos, None))
                append(("EOF", "", pos, None))
                yield tokens
                tokens = []
                append = tokens.append
        if op:
            col = pos - line_start + 1
            stop = pos + len(op)
            step = depths.get(op)
            if step is not None:
                depth += step
                if depth < 0 or depth > _MAX_DEPTH:
                    raise _GiveUp
            # a plain tuple, read like a span: an operator's place is never a node's
            append((op, op, pos, (filename, line, col, line, col + stop - pos)))
        elif name:
            col = pos - line_start + 1
            stop = pos + len(name)
            append(("NAME" if name not in keywords else name, name, pos,
                    _new_tuple(Span, (filename, line, col, line, col + stop - pos))))
        elif number:
            col = pos - line_start + 1
            stop = pos + len(number)
            append(("NUMBER", number, pos, _new_tuple(Span, (filename, line, col, line,
                                                            col + stop - pos))))
        elif newline:
            stop = pos + len(newline)
            breaks = newline.count("\n")
            if breaks:
                line += breaks
                line_start = pos + newline.rfind("\n") + 1
            if depth:
                pos = stop
                continue
            append(("NEWLINE", newline, pos, None))
            pos = stop
            if stop == size:
                continue
            if not breaks:
                raise _GiveUp
            indentation = newline[newline.rfind("\n") + 1:]
            if "\t" in indentation or "\f" in indentation:
                raise _GiveUp  # the general path counts tabs (and refuses mixtures)
            width = len(indentation)
            if width > indents[-1]:
                indents.append(width)
                if len(indents) > _MAX_BLOCKS:
                    raise _GiveUp
                append(("INDENT", "", stop, None))
            elif width < indents[-1]:
                while width < indents[-1]:
                    indents.pop()
                    append(("DEDENT", "", stop, None))
                if width != indents[-1]:
                    raise _GiveUp
            cut = width == 0 and len(tokens) >= _CHUNK
            continue
        elif string:
            col = pos - line_start + 1
            stop = pos + len(string)
            first_line = line
            breaks = string.count("\n")
            if breaks:
                line += breaks
                line_start = pos + string.rfind("\n") + 1
            append(("STRING", string, pos, _new_tuple(Span, (filename, first_line, col, line,
                                                            stop - line_start + 1))))
        else:  # a character no token starts with, a backslash continuation...
            raise _GiveUp
        pos = stop
    if pos != size or depth or not (checked or _check_first(tokens)):
        raise _GiveUp
    for _ in range(len(indents) - 1):
        append(("DEDENT", "", size, None))
    append(("EOF", "", size, None))
    append(("EOF", "", size, None))
    yield tokens


def _check_first(tokens: list[tuple]) -> bool:
    """True, or _GiveUp for an indented first line (the general path reports it)."""
    if not tokens or tokens[0][3] is not None and tokens[0][3][2] != 1:
        raise _GiveUp
    return True


class _Parser:
    """Recursive descent over the tuples of ``_tokenize``; see the module docstring.
    Each method reads one rule of grammar/aster.lark, from ``self.at`` on."""

    def __init__(self, filename: str, builder: AstBuilder):
        self.tokens: list[tuple] = []
        self.kinds: list[str] = []
        self.at = 0
        self.file = filename
        self.builder = builder
        self.parenthesized = builder.parenthesized
        self.types = _tables.types

    # ----------------------------------------------------------------- helpers

    def _token(self, token: tuple) -> DeckToken:
        """The Lark token the general lexer would have made (for the builder's methods)."""
        kind, value, start, span = token
        name = kind if kind in ("NAME", "NUMBER", "STRING") else self.types[kind]
        return DeckToken(name, value, start, span[1], span[2], span[3], span[4],
                         start + len(value))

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
        return span[1], span[2]

    def _end(self, node) -> tuple[int, int]:
        outer = self.parenthesized.get(id(node))
        if outer is not None:
            return outer[1].end_line, outer[1].end_column
        span = node.span
        return span[3], span[4]

    # ----------------------------------------------------------------- statements

    def module(self, chunks: Iterator[list[tuple]]) -> list:
        body: list = []
        for tokens in chunks:
            self.tokens = tokens
            self.kinds = kinds = [token[0] for token in tokens]
            self.at = 0
            while True:
                kind = kinds[self.at]
                if kind == "EOF":
                    break
                if kind == "NEWLINE":
                    self.at += 1
                    continue
                statement = self.statement()
                if type(statement) is list:
                    body.extend(statement)
                else:
                    body.append(statement)
        return body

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
            self.at += 1
            return ast.Pass(span=self.tokens[self.at - 1][3])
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
            comma = self.tokens[self.at][3]
            self.at += 1
            if kinds[self.at] not in _ITEM_START:
                end = comma[3], comma[4]
                break
            elts.append(item())
        else:
            end = self._end(elts[-1])
        line, col = self._start(first)
        return ast.Tuple(elts=elts, parenthesized=False,
                         span=_new_tuple(Span, (self.file, line, col, end[0], end[1])))

    def test(self):
        """The grammar's ``test`` without its conditional expression: arithmetic is read
        here (see ``arith``); comparisons, 'not', 'and' and 'or' between arithmetic
        operands go to the builder's precedence climbing, as on the general path."""
        kinds = self.kinds
        at = self.at
        if kinds[at + 1] in _AFTER_OPERAND:  # a lone name or literal, the common case
            kind = kinds[at]
            if kind == "NAME" or kind == "NUMBER" or kind == "STRING":
                self.at = at + 1
                token = self.tokens[at]
                if kind == "NAME":
                    return _name(token[1], token[3])
                if kind == "NUMBER":
                    return _number(token[1], token[3])
                return _string(token[1], token[3])
        if kinds[at] != "not":
            operand = self.arith()
            if kinds[self.at] not in _LOGIC:
                return operand
            flat = [operand]
        else:
            flat = []
            self._logic_operand(flat)
        while kinds[self.at] in _LOGIC:
            token = self.tokens[self.at]
            self.at += 1
            flat.append(self._token(token))
            if token[0] == "not":
                flat.append(self._token(self._expect("in")))
            self._logic_operand(flat)
        return self.builder._operators(flat)

    def _logic_operand(self, flat: list) -> None:
        kinds = self.kinds
        while kinds[self.at] == "not":
            flat.append(self._token(self.tokens[self.at]))
            self.at += 1
        flat.append(self.arith())

    def arith(self, weakest: int = 5):
        """Binary operators binding at least as strongly as ``weakest``, left to right:
        the tree the builder's ``_operators`` makes of them."""
        left = self.unary()
        kinds = self.kinds
        while True:
            op = kinds[self.at]
            rank = _RANKS.get(op)
            if rank is None or rank < weakest:
                return left
            self.at += 1
            right = self.arith(rank + 1)
            line, col = self._start(left)
            end_line, end_col = self._end(right)
            left = _binop(op, left, right, _new_tuple(Span, (self.file, line, col, end_line,
                                                            end_col)))

    def unary(self):
        """A signed operand, or a power: '-a ** -b' is -(a ** (-b)), as in Python."""
        token = self.tokens[self.at]
        kind = token[0]
        if kind in _SIGNS:
            self.at += 1
            operand = self.unary()
            end_line, end_col = self._end(operand)
            start = token[3]
            return _unaryop(kind, operand, _new_tuple(Span, (self.file, start[1], start[2],
                                                            end_line, end_col)))
        base = self.primary()
        if self.kinds[self.at] != "**":
            return base
        self.at += 1
        exponent = self.unary()
        line, col = self._start(base)
        end_line, end_col = self._end(exponent)
        return _binop("**", base, exponent, _new_tuple(Span, (self.file, line, col, end_line,
                                                             end_col)))

    def primary(self):
        token = self.tokens[self.at]
        kind = token[0]
        self.at += 1
        if kind == "NAME":
            node = _name(token[1], token[3])
        elif kind == "NUMBER":
            node = _number(token[1], token[3])
        elif kind == "STRING":
            if self.kinds[self.at] == "STRING":
                node = self.strings(token)
            else:
                node = _string(token[1], token[3])
        elif kind == "(":
            node = self.paren(token)
        elif kind == "[":
            node = self.list_display(token)
        elif kind in _CONSTANTS:
            # a Span made of the place: '...' is an operator, whose place is a plain tuple
            node = _constant(_CONSTANTS[kind], kind, _new_tuple(Span, token[3]))
        else:
            raise _GiveUp
        kinds = self.kinds
        while kinds[self.at] in _POSTFIX:
            kind = kinds[self.at]
            if kind == "(":
                node = self.call(node)
            elif kind == ".":
                self.at += 1
                _, attr, _, end = self._expect("NAME")
                line, col = self._start(node)
                node = ast.Attribute(value=node, attr=attr, span=_new_tuple(
                    Span, (self.file, line, col, end[3], end[4])))
            else:  # '['
                self.at += 1
                if kinds[self.at] == ":":
                    raise _GiveUp
                index = self.test()
                end = self._expect("]")[3]
                line, col = self._start(node)
                node = ast.Subscript(value=node, index=index, span=_new_tuple(
                    Span, (self.file, line, col, end[3], end[4])))
        return node

    def call(self, func):
        kinds, tokens, parenthesized = self.kinds, self.tokens, self.parenthesized
        self.at += 1  # '('
        args: list = []
        keywords: list = []
        names: set[str] = set()
        file = self.file
        while kinds[self.at] != ")":
            kind = kinds[self.at]
            if kind == "NAME" and kinds[self.at + 1] == "=":
                _, word, _, name = tokens[self.at]
                self.at += 2
                value = self.test()
                if word in names:
                    raise _GiveUp  # the builder says it: keyword argument repeated
                names.add(word)
                outer = parenthesized.get(id(value)) if parenthesized else None
                if outer is None:
                    end = value.span
                    end_line, end_col = end[3], end[4]
                else:
                    end_line, end_col = outer[1].end_line, outer[1].end_column
                keywords.append(_keyword(word, value, name, _new_tuple(
                    Span, (file, name[1], name[2], end_line, end_col))))
            elif keywords or kind == "*" or kind == "**":
                raise _GiveUp  # the builder says what is wrong, or reads the unpacking
            else:
                args.append(self.test())
            kind = kinds[self.at]
            if kind == ",":
                self.at += 1
            elif kind != ")":
                raise _GiveUp  # a generator expression, a walrus, an error...
        end = tokens[self.at][3]
        self.at += 1
        line, col = self._start(func)
        return _call(func, args, keywords, _new_tuple(Span, (file, line, col, end[3],
                                                             end[4])))

    def _items(self, closer: str) -> tuple[list, Span]:
        """``a, b, c`` up to ``closer``; returns the items and the closer's span."""
        kinds = self.kinds
        elts = [self.test()]
        while kinds[self.at] == ",":
            self.at += 1
            if kinds[self.at] == closer:
                break
            elts.append(self.test())
        return elts, self._expect(closer)[3]

    def paren(self, opening: tuple):
        kinds = self.kinds
        start = opening[3]
        if kinds[self.at] == ")":
            end = self.tokens[self.at][3]
            self.at += 1
            return _tuple([], _new_tuple(Span, (self.file, start[1], start[2], end[3],
                                                end[4])))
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
            elts, end = [first], self._expect(")")[3]
        else:
            elts, end = self._items(")")
            elts.insert(0, first)
        return _tuple(elts, _new_tuple(Span, (self.file, start[1], start[2], end[3], end[4])))

    def list_display(self, opening: tuple):
        if self.kinds[self.at] == "]":
            end = self.tokens[self.at][3]
            self.at += 1
            elts = []
        else:
            elts, end = self._items("]")
        start = opening[3]
        return ast.List(elts=elts, span=_new_tuple(Span, (self.file, start[1], start[2],
                                                          end[3], end[4])))

    def strings(self, first: tuple):
        parts = [self._token(first)]
        while self.kinds[self.at] == "STRING":
            parts.append(self._token(self.tokens[self.at]))
            self.at += 1
        return self.builder.strings(parts)


# The nodes made by the thousand, made without the keyword call of their dataclass
# constructor (about 2.5 times dearer); every field is set, as the constructor would.
_new = object.__new__


def _name(word: str, span: Span) -> ast.Name:
    node = _new(ast.Name)
    node.span = span
    node.id = word
    return node


def _constant(value, text: str, span: Span) -> ast.Constant:
    node = _new(ast.Constant)
    node.span = span
    node.value = value
    node.text = text
    return node


def _binop(op: str, left, right, span: Span) -> ast.BinOp:
    node = _new(ast.BinOp)
    node.span = span
    node.op = op
    node.left = left
    node.right = right
    return node


def _unaryop(op: str, operand, span: Span) -> ast.UnaryOp:
    node = _new(ast.UnaryOp)
    node.span = span
    node.op = op
    node.operand = operand
    return node


def _keyword(word: str, value, name_span: Span, span: Span) -> ast.Keyword:
    node = _new(ast.Keyword)
    node.span = span
    node.name = word
    node.value = value
    node.name_span = name_span
    return node


def _call(func, args: list, keywords: list, span: Span) -> ast.Call:
    node = _new(ast.Call)
    node.span = span
    node.func = func
    node.args = args
    node.keywords = keywords
    return node


def _tuple(elts: list, span: Span) -> ast.Tuple:
    node = _new(ast.Tuple)
    node.span = span
    node.elts = elts
    node.parenthesized = True
    return node


def _number(text: str, span: Span) -> ast.Constant:
    # the builder's own test (build.AstBuilder.number); number_value and string_part
    # are looked up in build, as the builder does
    if ("." in text or "e" in text or "E" in text) and text[-1] not in "jJlL" \
            and text[1:2] not in _RADIX and "_" not in text:
        return _constant(float(text), text, span)
    return _constant(build.number_value(text), text, span)


def _string(text: str, span: Span):
    part = build.string_part(text)
    if part.is_fstring:
        return ast.FString(text=text, span=span)
    return _constant(part.value, text, span)
