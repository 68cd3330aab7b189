"""Lark's parse errors → diagnostics in words a deck author understands.

Lark reports the token it could not use and the set of terminal names it would have
accepted. This module turns that into "unexpected ')' — expected an expression",
recognises Python 2 constructs (E-PY2), indentation errors (E-INDENT), and consults the
bracket/string scan (``scan.py``) so that a missing quote or bracket is reported where
it opened (E-SYNTAX-STRING, E-SYNTAX-BRACKET).
"""

from __future__ import annotations

from dataclasses import dataclass

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from ressort.base.diagnostics import Diagnostic, Span
from ressort.syntax import ast
from ressort.syntax.scan import ScanProblem, closer_of, first_problem

_EXPRESSION_STARTERS = frozenset((
    "NAME", "NUMBER", "STRING", "LPAR", "LSQB", "LBRACE", "MINUS", "PLUS", "TILDE", "NOT",
    "LAMBDA", "AWAIT", "NONE", "TRUE", "FALSE", "ELLIPSIS", "STAR", "POW", "YIELD",
))
_OPERATORS = frozenset((
    "PLUS", "MINUS", "STAR", "SLASH", "DSLASH", "PERCENT", "AT", "VBAR", "CIRCUMFLEX",
    "AMPERSAND", "LSHIFT", "RSHIFT", "POW", "LESSTHAN", "MORETHAN", "EQEQUAL", "NOTEQUAL",
    "LESSEQUAL", "MOREEQUAL", "IN", "NOT", "IS", "IF", "OR", "AND", "DOT", "LPAR", "LSQB",
    "FOR", "ASYNC", "AUG_OP",
))
_CLOSERS = ("RPAR", "RSQB", "RBRACE")
_ORDER = ("COMMA", "RPAR", "RSQB", "RBRACE", "COLON", "EQUAL", "IN", "AS", "IMPORT",
          "ELSE", "_NEWLINE", "_INDENT", "NAME", "LPAR", "STRING", "NUMBER")
_WORDS = {
    "NAME": "a name", "NUMBER": "a number", "STRING": "a string", "_NEWLINE": "end of line",
    "_INDENT": "an indented block", "AUG_OP": "an augmented assignment",
}
_BLOCK_KEYWORDS = frozenset(("IF", "ELIF", "ELSE", "WHILE", "FOR", "TRY", "EXCEPT",
                             "FINALLY", "WITH", "DEF", "CLASS"))
_CLAUSE_HINTS = {
    "ELSE": "'else' must follow an 'if', 'for', 'while' or 'try' block at the same "
            "indentation",
    "ELIF": "'elif' must follow an 'if' block at the same indentation",
    "EXCEPT": "'except' must follow a 'try' block at the same indentation",
    "FINALLY": "'finally' must follow a 'try' block at the same indentation",
}


@dataclass
class ParseContext:
    """What the translation needs to know about the parse that failed."""

    text: str  # the text given to the parser (before the final newline was added)
    filename: str
    keyword_types: frozenset[str]
    literals: dict[str, str]  # terminal name → literal text, for string terminals
    expression_mode: bool = False


def diagnose(error: UnexpectedInput, ctx: ParseContext) -> Diagnostic:
    """The diagnostic for a Lark parse error, refined by the bracket/string scan."""
    if isinstance(error, UnexpectedToken):
        diagnostic = _unexpected_token(error, ctx)
    elif isinstance(error, UnexpectedCharacters):
        diagnostic = _unexpected_character(error, ctx)
    else:
        line, col = _end_of_text(ctx.text)
        diagnostic = Diagnostic("E-SYNTAX", f"unexpected {_end_word(ctx)}",
                                Span.point(ctx.filename, line, col))
    if diagnostic.code == "E-PY2":
        return diagnostic
    problem = first_problem(ctx.text)
    if problem is None or diagnostic.span is None:
        return diagnostic
    where = (diagnostic.span.line, diagnostic.span.col)
    if problem.kind == "unclosed":
        if problem.position < where:
            return _unclosed(problem, diagnostic, error, ctx)
    elif problem.position <= where:
        return _scan_diagnostic(problem, ctx)
    return diagnostic


# ---------------------------------------------------------------------------- tokens


def _unexpected_token(error: UnexpectedToken, ctx: ParseContext) -> Diagnostic:
    token = error.token
    kind = token.type
    stack = list(getattr(error.state, "value_stack", None) or [])
    expected = _expected_of(error)
    span = _token_span(token, ctx)
    previous = stack[-1] if stack else None

    python2 = _python2(token, previous, stack, ctx)
    if python2 is not None:
        return python2

    if kind == "_INDENT":
        return Diagnostic("E-INDENT", "unexpected indentation", span, hint=(
            "this line is indented more than the one before it, which does not open a "
            "block; to continue a statement on the next line, put it inside brackets"))
    if "_INDENT" in expected:
        opener = next((item for item in reversed(stack) if isinstance(item, Token)
                       and item.type in _BLOCK_KEYWORDS), None)
        after = f" after the '{opener}' on line {opener.line}" if opener is not None else ""
        return Diagnostic("E-INDENT", f"expected an indented block{after}", span, hint=(
            "indent the lines of the block (4 spaces is usual), or write 'pass' for an "
            "empty block"))
    if kind == "_DEDENT":
        return Diagnostic("E-INDENT", "unexpected end of the indented block", span)

    what = _describe_token(token, ctx)
    wanted = _describe_expected(expected, ctx)
    message = f"unexpected {what}" + (f" — expected {wanted}" if wanted else "")
    return Diagnostic("E-SYNTAX", message, span,
                      hint=_hint(token, previous, expected, ctx))


def _expected_of(error: UnexpectedInput) -> set[str]:
    """The terminals that would let the parse go on from where it stopped.

    An LALR table merges the lookaheads of similar states, so the raw table row is an
    over-estimate (it would list ')' after 'if x'); Lark's interactive parser tries
    each candidate on a copy of the parser state, without callbacks, which is exact.
    """
    interactive = getattr(error, "interactive_parser", None)
    if interactive is not None:
        try:
            return set(interactive.accepts())
        except Exception:  # noqa: BLE001 - fall back to the table row below
            pass
    state = getattr(error, "state", None)
    try:
        table = state.parse_conf.states[state.position]
        return {name for name in table if name.isupper()}
    except Exception:  # noqa: BLE001 - fall back to what Lark computed
        return set(getattr(error, "expected", None) or ())


def _token_span(token: Token, ctx: ParseContext) -> Span:
    if token.type == "$END":
        line, col = _end_of_text(ctx.text)
        return Span.point(ctx.filename, line, col)
    line, col = token.line or 1, token.column or 1
    if token.type in ("_NEWLINE", "_INDENT", "_DEDENT"):
        return Span.point(ctx.filename, line, col)
    end_line, end_col = token.end_line or line, token.end_column or col + 1
    if end_line != line:  # a multi-line string: underline its first line only
        end_line, end_col = line, col + max(1, len(str(token).split("\n", 1)[0]))
    return Span(ctx.filename, line, col, end_line, max(end_col, col + 1))


def _end_of_text(text: str) -> tuple[int, int]:
    """Line and column just after the last visible character of ``text``."""
    stripped = text.rstrip()
    line = stripped.count("\n") + 1
    col = len(stripped) - (stripped.rfind("\n") + 1) + 1
    return line, col


def _end_word(ctx: ParseContext) -> str:
    return "end of the expression" if ctx.expression_mode else "end of file"


def _describe_token(token: Token, ctx: ParseContext) -> str:
    kind = token.type
    if kind == "$END":
        return _end_word(ctx)
    if kind == "_NEWLINE":
        return "end of the expression" if ctx.expression_mode else "end of line"
    if kind == "NAME":
        return f"name '{token}'"
    if kind in ctx.keyword_types:
        return f"keyword '{token}'"
    if kind == "NUMBER":
        return f"number {token}"
    if kind == "STRING":
        text = str(token).split("\n", 1)[0]
        return f"string {text[:30]}{'...' if len(text) > 30 else ''}"
    return f"'{token}'"


def _describe_expected(expected: set[str], ctx: ParseContext) -> str | None:
    names = set(expected) - {"SEMICOLON", "$END"}
    if "PASS" in names and "DEF" in names:
        return "a statement"
    words: list[str] = []
    if len(names & {"NAME", "NUMBER", "STRING", "LSQB"}) >= 3:
        words.append("an expression")
        names -= _EXPRESSION_STARTERS
        words += [_word(name, ctx) for name in _CLOSERS if name in names]
        return _join(words)
    if len(names & _OPERATORS) >= 4:  # just after a complete value
        operators = _OPERATORS if "LESSTHAN" in names else _OPERATORS - {"IN"}  # 'for x in'
        names -= operators
        closers = [name for name in _CLOSERS if name in names]
        if closers:
            picks = (["COMMA"] if "COMMA" in names else []) + closers
            if "COLON" in names and "RSQB" in closers:
                picks.append("COLON")
            return _join([_word(name, ctx) for name in picks])
        if "COLON" in names and "_NEWLINE" not in names:
            return _word("COLON", ctx)
        if "_NEWLINE" in names:
            if ctx.expression_mode:
                return "an operator"
            return "an operator or end of line"
    ordered = [name for name in _ORDER if name in names]
    ordered += sorted(name for name in names if name not in _ORDER
                      and not name.startswith("__IGNORE"))
    words = [_word(name, ctx) for name in ordered[:4]]
    return _join(words) if words else None


def _word(name: str, ctx: ParseContext) -> str:
    if name in _WORDS:
        return _WORDS[name]
    literal = ctx.literals.get(name)
    return f"'{literal}'" if literal is not None else name.lower()


def _join(words: list[str]) -> str | None:
    if not words:
        return None
    if len(words) == 1:
        return words[0]
    return ", ".join(words[:-1]) + " or " + words[-1]


def _end_of(item) -> int | None:
    """The line on which a value-stack item ends, if it has a position."""
    if isinstance(item, Token):
        return item.end_line
    if isinstance(item, ast.Node):
        return item.span.end_line
    return None


def _hint(token: Token, previous, expected: set[str], ctx: ParseContext) -> str | None:
    kind = token.type
    starts_value = kind in ("NAME", "NUMBER", "STRING", "LPAR", "LSQB", "LBRACE", "NONE",
                            "TRUE", "FALSE", "MINUS")
    if starts_value and "COMMA" in expected and any(c in expected for c in _CLOSERS):
        line = _end_of(previous)
        if line is not None and line < token.line:
            return f"a ',' is probably missing at the end of line {line}"
        return "a ',' is probably missing before it"
    if kind == "EQUAL" and isinstance(previous, Token) and previous.type in ctx.keyword_types:
        return f"'{previous}' is a reserved word of Python and cannot be used as a name"
    if kind == "EQUAL" and ("COLON" in expected or "EQEQUAL" in expected):
        return "to compare two values, write '=='"
    if kind in _CLAUSE_HINTS and "DEF" in expected:
        return _CLAUSE_HINTS[kind]
    if kind in ctx.keyword_types and "NAME" in expected:
        return f"'{token}' is a reserved word of Python and cannot be used as a name"
    return None


# ---------------------------------------------------------------------------- Python 2


def _python2(token: Token, previous, stack: list, ctx: ParseContext) -> Diagnostic | None:
    kind = token.type
    if (isinstance(previous, Token) and previous.type == "NAME"
            and previous in ("print", "exec") and kind != "LPAR"
            and kind not in ("_NEWLINE", "$END") and _starts_statement(previous, ctx)):
        span = Span(ctx.filename, previous.line, previous.column, token.end_line or token.line,
                    token.end_column or token.column + 1)
        if previous == "print":
            return Diagnostic("E-PY2", "Python 2 print statement", span, hint=(
                "in Python 3, print is a function: write print(...) with parentheses"))
        return Diagnostic("E-PY2", "Python 2 exec statement", span, hint=(
            "in Python 3, exec is a function: exec(code)"))
    if (kind == "MORETHAN" and isinstance(previous, Token) and previous.type == "LESSTHAN"
            and previous.end_pos == token.start_pos):
        span = Span(ctx.filename, previous.line, previous.column, token.line, token.column + 1)
        return Diagnostic("E-PY2", "'<>' is the Python 2 spelling of 'not equal'", span,
                          hint="write '!='")
    if kind == "COMMA":
        statement = _statement_keyword(stack)
        if statement == "EXCEPT":
            return Diagnostic("E-PY2", "Python 2 form 'except X, name:'",
                              _token_span(token, ctx), hint="write 'except X as name:'")
        if statement == "RAISE":
            return Diagnostic("E-PY2", "Python 2 form 'raise X, value'",
                              _token_span(token, ctx), hint="write 'raise X(value)'")
    return None


def _starts_statement(token: Token, ctx: ParseContext) -> bool:
    lines = ctx.text.split("\n", token.line)
    if token.line > len(lines):
        return False
    before = lines[token.line - 1][:token.column - 1].rstrip()
    return before == "" or before.endswith((":", ";"))


def _statement_keyword(stack: list) -> str | None:
    """The keyword that opened the statement being parsed, if it is on the stack."""
    for item in reversed(stack):
        if isinstance(item, Token):
            if item.type in ("EXCEPT", "RAISE"):
                return item.type
            if item.type in ("_NEWLINE", "_INDENT", "_DEDENT", "SEMICOLON", "COLON",
                             "LPAR", "LSQB", "LBRACE"):
                return None
    return None


# ---------------------------------------------------------------------------- characters


def _unexpected_character(error: UnexpectedCharacters, ctx: ParseContext) -> Diagnostic:
    char = error.char
    line, col = error.line, error.column
    span = Span(ctx.filename, line, col, line, col + 1)
    if char == "`":
        return Diagnostic("E-PY2", "backquotes are Python 2 only", span,
                          hint="write repr(x) instead of `x`")
    if char in "'\"":
        return Diagnostic("E-SYNTAX-STRING", "this string is never closed", span)
    hint = None
    if char in "\u2018\u2019\u201c\u201d\u00ab\u00bb":
        hint = "this is a typographic quote; write ' or \" instead"
    elif char == "\u00a0":
        hint = "this is a non-breaking space; replace it by an ordinary space"
    elif char == "\\":
        hint = "a '\\' that continues a line must be the last character of the line"
    elif char == "!":
        hint = "Python writes 'not x' for negation and 'x != y' for 'not equal'"
    elif char == "$" or char == "?":
        hint = "this character has no meaning in a deck outside strings and comments"
    elif not char.isprintable():
        hint = f"an invisible character (U+{ord(char):04X}); delete it"
    shown = char if char.isprintable() and char != "\u00a0" else f"U+{ord(char):04X}"
    return Diagnostic("E-SYNTAX", f"unexpected character '{shown}'", span, hint=hint)


# ---------------------------------------------------------------------------- the scan


def _scan_diagnostic(problem: ScanProblem, ctx: ParseContext) -> Diagnostic:
    span = Span(ctx.filename, problem.line, problem.col, problem.line, problem.end_col)
    if problem.kind == "string":
        quote = problem.char
        return Diagnostic("E-SYNTAX-STRING", f"this string is never closed: no closing {quote} "
                          "on its line", span, hint=(
                              f"close it with {quote} before the end of the line; text that "
                              f"spans lines needs triple quotes ({quote * 3})"))
    if problem.kind == "triple-string":
        return Diagnostic("E-SYNTAX-STRING", f"this triple-quoted string is never closed: no "
                          f"closing {problem.char} before the {_end_word(ctx)}", span)
    if problem.kind == "unmatched":
        return Diagnostic("E-SYNTAX-BRACKET", f"unmatched '{problem.char}': no bracket is open "
                          "here", span, hint="remove it, or add the opening bracket it closes")
    opener, o_line, o_col = problem.opener
    return Diagnostic(
        "E-SYNTAX-BRACKET", f"'{problem.char}' does not match the '{opener}' opened at line "
        f"{o_line}, column {o_col}", span,
        notes=(f"the '{opener}' is at {ctx.filename}:{o_line}:{o_col}",),
        hint=f"close the '{opener}' with '{closer_of(opener)}' first")


def _unclosed(problem: ScanProblem, found: Diagnostic, error: UnexpectedInput,
              ctx: ParseContext) -> Diagnostic:
    opener, o_line, o_col = problem.opener
    span = Span(ctx.filename, o_line, o_col, o_line, o_col + 1)
    closer = closer_of(opener)
    at_end = isinstance(error, UnexpectedToken) and error.token.type == "$END"
    notes = []
    if at_end:
        message = (f"unexpected {_end_word(ctx)} — the '{opener}' opened at line {o_line} "
                   "is never closed")
    else:
        message = f"the '{opener}' opened at line {o_line} is never closed"
        where = found.span
        notes.append(f"the parser stopped at {where}: {found.message}")
    if problem.open_count > 1:
        notes.append(f"{problem.open_count} brackets are still open at the end")
    return Diagnostic("E-SYNTAX-BRACKET", message, span, notes=tuple(notes),
                      hint=f"add the missing '{closer}'")
