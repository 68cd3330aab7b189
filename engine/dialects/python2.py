"""Python 2 deck text → Python 3 text, token by token, with a map back to the user's text.

The reference code ran its decks with Python 2 until well after 2013, and about one deck
in twenty of its 2013 test suite uses Python 2 syntax (the print statement, ``except X,
e:``, octal-looking literals, ``\\N`` in plain strings). This pre-pass runs before the
parser: it scans the text with a tokenizer that knows both languages, proposes
``TextEdit`` values like any dialect rule, and applies them; the ``OffsetMap`` of the
edits then carries every position of the Python 3 text back to what the user wrote, so
a later diagnostic still points at the Python 2 text. The shared lexer and grammar only
ever see Python 3.

Facts (dialects.md §3): the constructs, their counts per version, and what Python 2
made of them — ``07`` is seven, ``0755`` is 493; a plain (non-``u``) string has no
``\\N``, ``\\u`` or ``\\U`` escapes, so the backslash is a character; ``print a, b``
prints the items separated by blanks.

Division is not a syntax matter: see ``division.py`` (the ``py2-division`` rule) and
the interpreter, which follows ``--python``.
"""

from __future__ import annotations

import re
from dataclasses import field

from ressort.base.records import record
from ressort.dialects.edits import OffsetMap, TextEdit, apply_edits

PYTHON2_ERA = "2001–2013 (all Python versions of the reference code)"
PYTHON2_VALID = ("2001-01-01", "2013-12-31")

_TOKEN = re.compile(
    r"(?P<WS>[ \t\f]+|\\\r?\n)"
    r"|(?P<COMMENT>#[^\n]*)"
    r"|(?P<NL>\n)"
    r"|(?P<STRING>(?:[rRuUbB]{1,2})?"
    r'(?:"""[^"\\]*(?:(?:\\[\s\S]|"(?!""))[^"\\]*)*(?:"""|$)'
    r"|'''[^'\\]*(?:(?:\\[\s\S]|'(?!''))[^'\\]*)*(?:'''|$)"
    r'|"[^"\\\n]*(?:\\[\s\S][^"\\\n]*)*"?'
    r"|'[^'\\\n]*(?:\\[\s\S][^'\\\n]*)*'?))"
    r"|(?P<NAME>[^\W\d]\w*)"
    r"|(?P<NUMBER>(?:0[xX][0-9a-fA-F_]+|(?:\d[\d_]*)?\.?\d[\d_]*(?:[eE][-+]?\d+)?)[jJlL]?)"
    r"|(?P<OP><>|\*\*=?|//=?|>>=?|<<=?|[-+*/%&|^!=<>]=|->|:=|\.\.\.|[^\s\w])"
)
_COMPOUND = frozenset({"if", "elif", "else", "for", "while", "try", "except", "finally",
                       "with", "def", "class"})
_NOT_A_PRINT_ARGUMENT = frozenset({"=", ".", ",", ")", "]", "}", ";", ":", "+=", "-=",
                                   "*=", "/="})
_PY3_NAMES = {"xrange": "range", "unicode": "str", "long": "int"}


@record(frozen=True)
class Token:
    kind: str
    text: str
    start: int
    end: int
    depth: int  # brackets open before the token


@record(frozen=True)
class TextRule:
    """A Python 2 construct rewritten by the pre-pass: data for docs/dialects.md and tests."""

    name: str
    era: str
    summary: str
    before: str
    after: str
    valid: tuple[str, str] = PYTHON2_VALID
    marker: bool = False  # Python 2 syntax says nothing of the version: every one ran it


PRINT = TextRule(
    "py2-print", PYTHON2_ERA,
    "the print statement `print a, b` becomes the call `print(a, b)` (the same output: items "
    "separated by blanks); a bare `print` becomes `print()`, `print >>f, x` becomes "
    "`print(x, file=f)`",
    "print 'frequency', F1\nprint\n", "print('frequency', F1)\nprint()\n")
EXCEPT = TextRule(
    "py2-except", PYTHON2_ERA, "`except X, e:` becomes `except X as e:`",
    "try:\n    pass\nexcept KeyError, err:\n    pass\n",
    "try:\n    pass\nexcept KeyError as err:\n    pass\n")
RAISE = TextRule(
    "py2-raise", PYTHON2_ERA, "`raise E, 'message'` becomes `raise E('message')`",
    "raise ValueError, 'bad step'\n", "raise ValueError('bad step')\n")
OCTAL = TextRule(
    "py2-octal", PYTHON2_ERA,
    "an octal-looking integer literal keeps its Python 2 value: `07` becomes `7` (the same "
    "value), `0755` becomes `0o755` (493); a long literal `10L` becomes `10`",
    "NUM = 07\nMODE = 0755\nBIG = 10L\n", "NUM = 7\nMODE = 0o755\nBIG = 10\n")
NOT_EQUAL = TextRule(
    "py2-not-equal", PYTHON2_ERA, "the operator `<>` becomes `!=`",
    "if N <> 0:\n    pass\n", "if N != 0:\n    pass\n")
BACKQUOTE = TextRule(
    "py2-backquote", PYTHON2_ERA, "`` `x` `` (the repr of x) becomes `repr(x)`",
    "LABEL = 'step' + `I`\n", "LABEL = 'step' + repr(I)\n")
ESCAPES = TextRule(
    "py2-string-escape", PYTHON2_ERA,
    "a plain string's `\\N`, `\\u`, `\\U` were characters in Python 2 (no escape outside "
    "u'' strings): the backslash is doubled so the string keeps its text; the `ur''` "
    "prefix becomes `r''`",
    "LEG = 'f\\S1\\N'\n", "LEG = 'f\\S1\\\\N'\n")
NAMES = TextRule(
    "py2-names", PYTHON2_ERA,
    "the Python 2 built-ins `xrange(`, `unicode(`, `long(` become `range(`, `str(`, `int(` "
    "(unless the deck defines the name)",
    "for I in xrange(3):\n    pass\n", "for I in range(3):\n    pass\n")

TEXT_RULES: tuple[TextRule, ...] = (PRINT, EXCEPT, RAISE, OCTAL, NOT_EQUAL, BACKQUOTE,
                                    ESCAPES, NAMES)


@record
class Prepass:
    """What the pre-pass did to one text."""

    original: str
    text: str
    mapping: OffsetMap | None
    fired: dict[str, list[tuple[int, int]]] = field(default_factory=dict)

    @property
    def changed(self) -> bool:
        return self.text != self.original


def tokens(text: str) -> list[Token]:
    """Every token of ``text`` (blanks dropped), with its bracket depth."""
    found: list[Token] = []
    depth = 0
    position = 0
    match = _TOKEN.match
    while position < len(text):
        piece = match(text, position)
        if piece is None:  # a character neither language knows: the parser reports it
            found.append(Token("OP", text[position], position, position + 1, depth))
            position += 1
            continue
        kind, stop = piece.lastgroup, piece.end()
        if kind != "WS":
            value = piece.group()
            if kind == "NL" and depth:
                kind = "WS"
            else:
                if kind == "OP" and value in ")]}" and depth:
                    depth -= 1
                found.append(Token(kind, value, position, stop, depth))
                if kind == "OP" and value in "([{":
                    depth += 1
        position = stop
    return found


def statements(found: list[Token]) -> list[list[Token]]:
    """The simple statements: split at depth-0 line ends and ``;``, and after the ``:`` of
    a one-line compound statement (``if x: print y``)."""
    result: list[list[Token]] = []
    current: list[Token] = []
    for token in found:
        if token.kind in ("NL", "COMMENT"):
            if current:
                result.append(current)
            current = []
            continue
        if token.depth == 0 and token.text == ";" and token.kind == "OP":
            result.append(current)
            current = []
            continue
        if (token.depth == 0 and token.text == ":" and token.kind == "OP" and current
                and current[0].text in _COMPOUND and not _inside_lambda(current)):
            result.append(current + [token])
            current = []
            continue
        current.append(token)
    if current:
        result.append(current)
    return result


def _inside_lambda(tokens_so_far: list[Token]) -> bool:
    return any(t.kind == "NAME" and t.text == "lambda" and t.depth == 0 for t in tokens_so_far)


# Text without any of these cannot hold a Python 2 construct: the scan is skipped.
_MAYBE_PYTHON2 = re.compile(r"\b(?:print|except|raise|xrange|unicode|long)\b|<>|`"
                            r"|(?<![\w.])(?<![eE][-+])0\d|\d[lL]\b|\\[NuU]|\b[uU][rR]['\"]")


def prepass(text: str) -> Prepass:
    """Rewrite the Python 2 constructs of ``text``; see the module docstring."""
    if _MAYBE_PYTHON2.search(text) is None:
        return Prepass(text, text, None)
    edits, fired = propose(text)
    if not edits:
        return Prepass(text, text, None)
    new, mapping = apply_edits(text, edits)
    return Prepass(text, new, mapping, fired)


def propose(text: str) -> tuple[list[TextEdit], dict[str, list[tuple[int, int]]]]:
    """The edits making ``text`` Python 3, and per rule the regions they stand for."""
    found = tokens(text)
    edits: list[TextEdit] = []
    fired: dict[str, list[tuple[int, int]]] = {}

    def add(rule: TextRule, new_edits: list[TextEdit], where: tuple[int, int]) -> None:
        # two constructs touching the same text (only in broken text): the first one wins,
        # and the parser reports what is left
        if any(new.conflicts_with(old) for new in new_edits for old in edits):
            return
        edits.extend(new_edits)
        fired.setdefault(rule.name, []).append(where)

    defined = _defined_names(found)
    for index, token in enumerate(found):
        if token.kind == "NUMBER":
            replacement = _number(token.text)
            if replacement is not None:
                add(OCTAL, [TextEdit(token.start, token.end, replacement)],
                    (token.start, token.end))
        elif token.kind == "STRING":
            replacement = _string(token.text)
            if replacement is not None:
                add(ESCAPES, [TextEdit(token.start, token.end, replacement)],
                    (token.start, token.end))
        elif token.kind == "OP" and token.text == "<>":
            add(NOT_EQUAL, [TextEdit(token.start, token.end, "!=")], (token.start, token.end))
        elif token.kind == "NAME" and token.text in _PY3_NAMES and token.text not in defined:
            following = found[index + 1] if index + 1 < len(found) else None
            previous = found[index - 1] if index else None
            if (following is not None and following.text == "("
                    and not (previous is not None and previous.text in (".", "def"))):
                add(NAMES, [TextEdit(token.start, token.end, _PY3_NAMES[token.text])],
                    (token.start, token.end))
    _backquotes(found, add)
    for statement in statements(found):
        _statement(statement, text, add)
    return edits, fired


def _defined_names(found: list[Token]) -> set[str]:
    """Names the deck binds (``NAME =`` or ``def NAME``): never taken for built-ins."""
    defined: set[str] = set()
    for index, token in enumerate(found[:-1]):
        following = found[index + 1]
        if token.kind == "NAME" and following.text == "=" and following.kind == "OP":
            defined.add(token.text)
        if token.text in ("def", "class") and following.kind == "NAME":
            defined.add(following.text)
    return defined


def _number(text: str) -> str | None:
    digits = text
    long_suffix = digits[-1] in "lL"
    if long_suffix:
        digits = digits[:-1]
    if (len(digits) > 1 and digits[0] == "0" and digits.isdigit()
            and all(ch in "01234567" for ch in digits) and digits.strip("0")):
        value = int(digits, 8)
        return str(value) if value == int(digits, 10) else "0o" + digits.lstrip("0")
    if long_suffix and (digits.isdigit() or digits[:2].lower() == "0x"):
        return digits
    return None


_PLAIN_UNICODE_ESCAPE = re.compile(r"\\(\\|[NuU])")


def _string(text: str) -> str | None:
    start = 0
    while start < len(text) and text[start] not in "'\"":
        start += 1
    prefix = text[:start].lower()
    if prefix in ("ur", "ru"):
        return None if "\\u" in text or "\\U" in text else "r" + text[start:]
    if "r" in prefix or "u" in prefix or "b" in prefix or "\\" not in text:
        return None

    def double(match: re.Match) -> str:
        return match.group(0) if match.group(1) == "\\" else "\\" + match.group(0)

    new = _PLAIN_UNICODE_ESCAPE.sub(double, text)
    return new if new != text else None


def _backquotes(found: list[Token], add) -> None:
    opened: Token | None = None
    for token in found:
        if token.kind == "OP" and token.text == "`":
            if opened is None:
                opened = token
            else:
                add(BACKQUOTE, [TextEdit(opened.start, opened.end, "repr("),
                                TextEdit(token.start, token.end, ")")],
                    (opened.start, token.end))
                opened = None


def _depth0(statement: list[Token], text: str) -> list[int]:
    base = statement[0].depth
    return [i for i, t in enumerate(statement)
            if t.kind == "OP" and t.text == text and t.depth == base]


def _statement(statement: list[Token], text: str, add) -> None:
    if not statement:
        return
    head = statement[0]
    if head.kind != "NAME":
        return
    if head.text == "print":
        _print(statement, text, add)
    elif head.text == "except":
        commas = _depth0(statement, ",")
        colon = _depth0(statement, ":")
        if commas and colon and commas[0] < colon[0]:
            comma = statement[commas[0]]
            spaced = comma.end < len(text) and text[comma.end] in " \t"
            add(EXCEPT, [TextEdit(comma.start, comma.end, " as" if spaced else " as ")],
                (head.start, comma.end))
    elif head.text == "raise":
        commas = _depth0(statement, ",")
        if len(commas) == 1 and commas[0] > 1:
            comma = statement[commas[0]]
            last = statement[-1]
            space_end = comma.end
            while space_end < len(text) and text[space_end] in " \t":
                space_end += 1
            add(RAISE, [TextEdit(comma.start, space_end, "("),
                        TextEdit(last.end, last.end, ")", (head.start, last.end))],
                (head.start, last.end))


def _print(statement: list[Token], text: str, add) -> None:
    head = statement[0]
    rest = statement[1:]
    if not rest:
        add(PRINT, [TextEdit(head.end, head.end, "()", (head.start, head.end))],
            (head.start, head.end))
        return
    first = rest[0]
    if first.kind == "OP" and first.text in _NOT_A_PRINT_ARGUMENT:
        return  # print = ..., print.x: not the statement
    if first.text == "(":
        closing = next((i for i, t in enumerate(rest) if t.text == ")" and t.depth == first.depth),
                       None)
        if closing == len(rest) - 1:
            return  # print(x): the same in both languages
    last = rest[-1]
    inner_end = last.end
    trailing = last.kind == "OP" and last.text == "," and last.depth == head.depth
    if first.kind == "OP" and first.text == ">>":
        _print_to_file(statement, text, add)
        return
    gap_end = first.start
    edits = [TextEdit(head.end, gap_end, "(", (head.start, gap_end))]
    if trailing:
        edits.append(TextEdit(last.start, last.end, ", end=' ')", (last.start, last.end)))
    else:
        edits.append(TextEdit(inner_end, inner_end, ")", (head.start, inner_end)))
    add(PRINT, edits, (head.start, inner_end))


def _print_to_file(statement: list[Token], text: str, add) -> None:
    """``print >>f, a, b`` → ``print(a, b, file=f)`` (no deck of the 2013 suite has one)."""
    head = statement[0]
    commas = _depth0(statement, ",")
    last = statement[-1]
    if not commas or len(statement) < 3:
        return
    comma = statement[commas[0]]
    target = text[statement[2].start:comma.start].strip()
    if commas[-1] == len(statement) - 1 and len(commas) > 1:
        tail = ", end=' '"
        inner_end = statement[commas[-1]].start
    else:
        tail = ""
        inner_end = last.end
    body_start = statement[commas[0] + 1].start if commas[0] + 1 < len(statement) else None
    if body_start is None:
        return
    body = text[body_start:inner_end]
    add(PRINT, [TextEdit(head.end, last.end, f"({body}{tail}, file={target})",
                         (head.start, last.end))], (head.start, last.end))
