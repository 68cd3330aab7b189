"""The tokenizer of the command language, plugged into Lark as a custom lexer.

Python's tokens do not depend on the parser's state (keywords are reserved, operators
are taken longest first), so one regular expression tried at each position finds every
token; Lark's contextual lexer, which keeps one scanner per parser state, brings
nothing here and costs about a third of the parse time on a long deck (see
bench/parse_bench.py). Terminal names are those of grammar/aster.lark: the parser
module passes the map from literal text to terminal name, taken from the compiled
grammar, so the two cannot drift apart.

Newlines and comments come out as ``_NEWLINE`` tokens, which the postlexer turns into
indentation; inside brackets (and everywhere in expression mode) they are skipped like
blanks and backslash continuations, which is how a command call spans many lines.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

from lark import Token
from lark.exceptions import UnexpectedCharacters
from lark.lexer import Lexer

from ressort.base.diagnostics import Span
from ressort.syntax.problems import SyntaxProblem

# The same literal forms as the NUMBER and STRING terminals of the grammar.
_NUMBER = (r"(?:0[xX](?:_?[0-9a-fA-F])+|0[oO](?:_?[0-9])+|0[bB](?:_?[0-9])+"
           r"|(?:\d(?:_?\d)*)?\.\d(?:_?\d)*(?:[eE][-+]?\d(?:_?\d)*)?[jJ]?"
           r"|\d(?:_?\d)*(?:\.(?:\d(?:_?\d)*)?)?(?:[eE][-+]?\d(?:_?\d)*)?[jJ]?)[lL]?")
_STRING = (r"(?:[rR][bBfF]?|[bBfF][rR]?|[uU][rR]?)?"
           r'(?:"""[^"\\]*(?:(?:\\[\s\S]|"(?!""))[^"\\]*)*"""'
           r"|'''[^'\\]*(?:(?:\\[\s\S]|'(?!''))[^'\\]*)*'''"
           r'|"[^"\\\n]*(?:\\[\s\S][^"\\\n]*)*"'
           r"|'[^'\\\n]*(?:\\[\s\S][^'\\\n]*)*')")
_OPENERS = frozenset("([{")
_CLOSERS = frozenset(")]}")
_MAX_DEPTH = 200  # Python's own limit; deeper nesting is never a real deck
_AUGMENTED = ("+=", "-=", "*=", "@=", "/=", "%=", "&=", "|=", "^=", "<<=", ">>=", "**=", "//=")


class DeckToken(Token):
    """A Lark token built without Lark's compatibility layer (tokens are made by the
    hundred thousand; this halves their cost). Behaves exactly as ``lark.Token``."""

    __slots__ = ()

    def __new__(cls, type_: str, value: str, start_pos: int, line: int, column: int,
                end_line: int, end_column: int, end_pos: int):
        token = str.__new__(cls, value)
        token.type = type_
        token.start_pos = start_pos
        token.value = value
        token.line = line
        token.column = column
        token.end_line = end_line
        token.end_column = end_column
        token.end_pos = end_pos
        return token


class DeckLexer(Lexer):
    """Custom Lark lexer; configure once with ``DeckLexer.configure(literals)``."""

    __future_interface__ = 1
    start_depth = 0  # 1 in expression mode: the whole text behaves as if in brackets
    filename = "<deck>"
    _pattern: re.Pattern | None = None
    _operators: dict[str, str] = {}
    _keywords: dict[str, str] = {}

    def __init__(self, lexer_conf) -> None:  # Lark's constructor signature
        self.lexer_conf = lexer_conf

    @classmethod
    def configure(cls, literals: dict[str, str]) -> None:
        """Learn the terminal names from the grammar: {terminal name: literal text}."""
        keywords = {value: name for name, value in literals.items() if value.isidentifier()}
        operators = {value: name for name, value in literals.items()
                     if not value.isidentifier()}
        operators.update({op: "AUG_OP" for op in _AUGMENTED})
        alternatives = "|".join(re.escape(op) for op in sorted(operators, key=len,
                                                                reverse=True))
        cls._keywords = keywords
        cls._operators = operators
        cls._pattern = re.compile(
            r"(?P<WS>[ \t\f]+|\\\n)"
            r"|(?P<NL>(?:\n[ \t\f]*|#[^\n]*)+)"
            rf"|(?P<STRING>{_STRING})"
            r"|(?P<NAME>[^\W\d]\w*)"
            rf"|(?P<NUMBER>{_NUMBER})"
            rf"|(?P<OP>{alternatives})")

    def lex(self, lexer_state, parser_state) -> Iterator[Token]:
        text = lexer_state.text
        text = getattr(text, "text", text)  # a TextSlice in recent Lark versions
        match = self._pattern.match
        keywords, operators = self._keywords, self._operators
        new = DeckToken
        pos, end = 0, len(text)
        line, line_start = 1, 0
        depth = self.start_depth
        while pos < end:
            found = match(text, pos)
            if found is None:
                raise UnexpectedCharacters(text, pos, line, pos - line_start + 1,
                                           state=parser_state)
            kind = found.lastgroup
            stop = found.end()
            if kind == "WS":
                if text[pos] == "\\":
                    line += 1
                    line_start = stop
                pos = stop
                continue
            value = found.group()
            column = pos - line_start + 1
            if kind == "NAME":
                yield new(keywords.get(value, "NAME"), value, pos, line, column, line,
                          column + stop - pos, stop)
            elif kind == "OP":
                if value in _OPENERS:
                    depth += 1
                    if depth > _MAX_DEPTH:
                        raise SyntaxProblem(
                            "E-SYNTAX", f"more than {_MAX_DEPTH} brackets are open at once",
                            Span(self.filename, line, column, line, column + 1))
                elif value in _CLOSERS and depth:
                    depth -= 1
                yield new(operators[value], value, pos, line, column, line,
                          column + stop - pos, stop)
            elif kind == "NUMBER":
                yield new("NUMBER", value, pos, line, column, line, column + stop - pos, stop)
            else:  # NL or STRING: may span lines
                first_line = line
                breaks = value.count("\n")
                if breaks:
                    line += breaks
                    line_start = pos + value.rfind("\n") + 1
                if kind == "NL" and depth:
                    pos = stop
                    continue
                yield new("_NEWLINE" if kind == "NL" else "STRING", value, pos, first_line,
                          column, line, stop - line_start + 1, stop)
            pos = stop
