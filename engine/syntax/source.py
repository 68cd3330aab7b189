"""Deck bytes → text.

Real decks come in UTF-8 or, when older, in Latin-1 (accents in comments), with or
without a ``# -*- coding: ... -*-`` line. This module decides the encoding the way a
user expects (the declared one first, then UTF-8, then Latin-1 for bytes that look like
text), normalises line ends to ``\\n`` so that every later layer counts lines the same
way, and turns every failure into a Diagnostic instead of a traceback.
"""

from __future__ import annotations

import codecs
import re
from pathlib import Path

from ressort.base.diagnostics import DeckError, Diagnostic, SourceText, Span
from ressort.host.inputs import DECK_LIMIT, read_bounded

# PEP 263: the declaration must be on line 1 or 2, in a comment.
_CODING_LINE = re.compile(rb"^[ \t\f]*#.*?coding[:=][ \t]*([-\w.]+)")
_BLANK_OR_COMMENT = re.compile(rb"^[ \t\f]*(?:#.*)?$")

# Bytes that never occur in a text deck: C0 controls other than tab, line feed,
# vertical tab, form feed, carriage return; plus DEL. (NUL is checked on its own.)
_CONTROL_BYTES = bytes(b for b in range(32) if b not in (9, 10, 11, 12, 13)) + b"\x7f"
_CONTROL_TOLERANCE = 0.01  # a stray control character or two is still a text file

_FRIENDLY_NAMES = {"iso8859-1": "latin-1"}

_BOMS = (
    (codecs.BOM_UTF32_LE, "UTF-32"),
    (codecs.BOM_UTF32_BE, "UTF-32"),
    (codecs.BOM_UTF16_LE, "UTF-16"),
    (codecs.BOM_UTF16_BE, "UTF-16"),
)


def read_source(path: str | Path) -> SourceText:
    """Read a deck file and decode it; raise DeckError (E-IO, E-BINARY, E-ENCODING)."""
    name = str(path)
    try:
        data = read_bounded(path, DECK_LIMIT)
    except IsADirectoryError:
        raise DeckError(Diagnostic("E-IO", f"cannot read '{name}': it is a directory")) from None
    except FileNotFoundError:
        raise DeckError(Diagnostic("E-IO", f"cannot read '{name}': no such file")) from None
    except PermissionError:
        raise DeckError(Diagnostic("E-IO", f"cannot read '{name}': permission denied")) from None
    except OSError as error:
        reason = error.strerror or str(error)
        raise DeckError(Diagnostic("E-IO", f"cannot read '{name}': {reason}")) from None
    text, encoding = decode_deck_bytes(data, name)
    return SourceText(path=name, text=text, encoding=encoding)


def decode_deck_bytes(data: bytes, filename: str = "<deck>") -> tuple[str, str]:
    """Decode deck bytes; return (text with '\\n' line ends, encoding name used)."""
    for bom, family in _BOMS:
        if data.startswith(bom):
            raise DeckError(Diagnostic(
                "E-ENCODING", f"the file is encoded in {family}, which decks cannot use",
                Span.point(filename, 1, 1), hint="save the deck as UTF-8"))
    _reject_binary(data, filename)
    has_bom = data.startswith(codecs.BOM_UTF8)
    if has_bom:
        data = data[len(codecs.BOM_UTF8):]
    declared = _declared_encoding(data, filename)
    if has_bom and declared not in (None, "utf-8"):
        raise DeckError(Diagnostic(
            "E-ENCODING",
            f"the file starts with a UTF-8 byte order mark but declares coding '{declared}'",
            Span.point(filename, 1, 1), hint="remove the coding line or the byte order mark"))
    if declared is not None:
        text = _decode_strictly(data, declared, filename, declared_by_line=True)
        encoding = declared
    else:
        try:
            text = data.decode("utf-8")
            encoding = "utf-8"
        except UnicodeDecodeError:
            # Older decks are Latin-1; every byte decodes, and the binary check above
            # already rejected bytes that are not text.
            text = data.decode("latin-1")
            encoding = "latin-1"
    return normalise_newlines(text), encoding


def normalise_newlines(text: str) -> str:
    """CRLF and lone CR become LF, as Python's universal newlines do."""
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


def _reject_binary(data: bytes, filename: str) -> None:
    """Raise E-BINARY for data that cannot be a text deck (NUL bytes, many controls)."""
    nul = data.find(b"\x00")
    if nul >= 0:
        line, col = _position_of(data, nul)
        raise DeckError(Diagnostic(
            "E-BINARY", "this is a binary file, not a command deck (it contains NUL bytes)",
            Span.point(filename, line, col),
            hint="give the .comm file; meshes and results go through units (--unit N=path)"))
    sample = data[:65536]
    controls = len(sample) - len(sample.translate(None, _CONTROL_BYTES))
    if controls and controls > _CONTROL_TOLERANCE * len(sample):
        raise DeckError(Diagnostic(
            "E-BINARY", f"this is a binary file, not a command deck ({controls} control bytes "
            f"in the first {len(sample)})", Span.point(filename, 1, 1)))


def _declared_encoding(data: bytes, filename: str) -> str | None:
    """The normalised name of a PEP-263 declaration on line 1 or 2, if any."""
    lines = data.split(b"\n", 2)[:2]
    for number, raw in enumerate(lines, start=1):
        match = _CODING_LINE.match(raw)
        if match:
            label = match.group(1).decode("ascii", "replace")
            try:
                name = codecs.lookup(label).name
            except LookupError:
                col = match.start(1) + 1
                raise DeckError(Diagnostic(
                    "E-ENCODING", f"unknown encoding '{label}' in the coding line",
                    Span(filename, number, col, number, col + len(label)),
                    hint="use 'utf-8' or 'latin-1'")) from None
            return _FRIENDLY_NAMES.get(name, name)
        if not _BLANK_OR_COMMENT.match(raw):
            break  # line 2 counts only when line 1 is blank or a comment
    return None


def _decode_strictly(data: bytes, encoding: str, filename: str, declared_by_line: bool) -> str:
    try:
        return data.decode(encoding)
    except UnicodeDecodeError as error:
        line, col = _position_of(data, error.start)
        bad = data[error.start:error.start + 1].hex().upper()
        how = "declared by its coding line" if declared_by_line else "expected"
        other = "latin-1" if encoding == "utf-8" else "utf-8"
        raise DeckError(Diagnostic(
            "E-ENCODING", f"byte 0x{bad} is not valid {encoding} (the encoding {how})",
            Span.point(filename, line, col),
            hint=f"fix the coding line (the file may really be {other}) or re-save the file "
                 f"as {encoding}")) from None
    except LookupError:  # pragma: no cover - codecs.lookup already validated the name
        raise DeckError(Diagnostic("E-ENCODING", f"unknown encoding '{encoding}'")) from None


def _position_of(data: bytes, offset: int) -> tuple[int, int]:
    """1-based line and column (in bytes) of ``offset``."""
    line = data.count(b"\n", 0, offset) + 1
    start = data.rfind(b"\n", 0, offset) + 1
    return line, offset - start + 1
