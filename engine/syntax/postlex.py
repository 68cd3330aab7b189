"""Indentation: the token stream between the lexer (``lexer.py``) and Lark's parser.

The lexer already drops line ends inside brackets, so every ``_NEWLINE`` that reaches
this postlexer ends a logical line: it is passed on and followed by ``_INDENT`` or
``_DEDENT`` tokens as the next line's indentation requires. Tabs count as Python counts
them (to the next multiple of 8), and an indentation whose meaning would depend on the
tab size is refused, as Python does.
"""

from __future__ import annotations

from collections.abc import Iterator

from lark import Token
from lark.indenter import Indenter

from ressort.base.diagnostics import Span
from ressort.syntax.problems import SyntaxProblem

_OPENERS = ("LPAR", "LSQB", "LBRACE")
_CLOSERS = ("RPAR", "RSQB", "RBRACE")
_TAB = 8
_MAX_BLOCKS = 100  # Python's own limit; deeper nesting is never a real deck


def _indent_width(prefix: str) -> int:
    """Columns of blanks before the first token of the text (a form feed resets them)."""
    width = 0
    for ch in prefix:
        width = 0 if ch == "\f" else width + 1
    return width


class DeckPostLexer(Indenter):
    """Indentation; see the module docstring."""

    NL_type = "_NEWLINE"
    OPEN_PAREN_types = list(_OPENERS)  # required by the Indenter interface; the lexer
    CLOSE_PAREN_types = list(_CLOSERS)  # does the bracket counting itself
    INDENT_type = "_INDENT"
    DEDENT_type = "_DEDENT"
    tab_len = _TAB

    def __init__(self) -> None:
        super().__init__()
        self.expression_mode = False
        self.filename = "<deck>"
        self.text = ""  # the text being parsed (set by the parser module)

    def process(self, stream: Iterator[Token]) -> Iterator[Token]:
        return self._tokens(stream)

    def _tokens(self, stream: Iterator[Token]) -> Iterator[Token]:
        stack = [(0, 0)]  # (column with tabs to 8, column with tabs as 1) per block
        first = not self.expression_mode
        last = None
        for token in stream:
            last = token
            kind = token.type
            if first:
                first = False
                if (kind != "_NEWLINE" and token.column > 1
                        and _indent_width(self.text[token.start_pos - token.column + 1:
                                                    token.start_pos]) > 0):
                    raise SyntaxProblem("E-INDENT", "unexpected indentation on the first line",
                                        self._point(token.line, token.column),
                                        hint="statements at the top of a deck start in "
                                             "column 1")
            yield token
            if kind == "_NEWLINE":
                yield from self._indentation(token, stack)
        if last is not None and len(stack) > 1:
            end = Token("_DEDENT", "", last.end_pos, last.end_line, last.end_column,
                        last.end_line, last.end_column, last.end_pos)
            for _ in range(len(stack) - 1):
                yield end

    def _indentation(self, newline: Token, stack: list[tuple[int, int]]) -> Iterator[Token]:
        cut = newline.rfind("\n")
        if cut < 0:
            return
        col = alt = 0
        for ch in newline[cut + 1:]:
            if ch == " ":
                col += 1
                alt += 1
            elif ch == "\t":
                col = (col // _TAB + 1) * _TAB
                alt += 1
            else:  # form feed resets the count, as in Python
                col = alt = 0
        top_col, top_alt = stack[-1]
        if col == top_col:
            if alt != top_alt:
                raise self._tab_error(newline)
            return
        line, column, pos = newline.end_line, newline.end_column, newline.end_pos
        if col > top_col:
            if alt <= top_alt:
                raise self._tab_error(newline)
            stack.append((col, alt))
            if len(stack) > _MAX_BLOCKS:
                raise SyntaxProblem("E-INDENT", f"more than {_MAX_BLOCKS} nested blocks",
                                    self._point(newline.end_line, newline.end_column))
            yield Token("_INDENT", newline[cut + 1:], pos, line, column, line, column, pos)
            return
        levels = ", ".join(str(c + 1) for c, _ in stack)
        while col < stack[-1][0]:
            stack.pop()
            yield Token("_DEDENT", "", pos, line, column, line, column, pos)
        if col != stack[-1][0]:
            raise SyntaxProblem(
                "E-INDENT", "this line is indented less than the block it is in, but not as "
                "little as any enclosing block", self._point(line, column),
                hint=f"indent it to one of the columns {levels}")
        if alt != stack[-1][1]:
            raise self._tab_error(newline)

    def _tab_error(self, newline: Token) -> SyntaxProblem:
        return SyntaxProblem(
            "E-INDENT", "inconsistent use of tabs and spaces in indentation",
            self._point(newline.end_line, newline.end_column),
            hint="indent with spaces only (4 per level is the usual choice)")

    def _point(self, line: int, column: int) -> Span:
        return Span(self.filename, line, column, line, column + 1)
