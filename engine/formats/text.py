"""Shared helpers of the file readers: decoding user files and suggesting names.

User files come from many editors and decades: UTF-8 is tried first and Latin-1 (which
accepts any byte) is the fallback, so reading never fails on encoding alone.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterable
from pathlib import Path

from ressort.base.diagnostics import DeckError, Diagnostic, SourceText
from ressort.host.inputs import MESH_LIMIT, read_bounded

_TOKEN = re.compile(r"\S+")

#: above this many candidates, suggestions only consider names of similar length
_SUGGEST_PREFILTER = 2000


def read_source(path: Path | str, io_code: str, what: str,
                limit: int = MESH_LIMIT) -> SourceText:
    """Read and decode ``path`` (at most ``limit`` bytes, a regular file: see
    ``ressort.host.inputs``); an unreadable file becomes a DeckError with ``io_code``."""
    try:
        data = read_bounded(path, limit)
    except OSError as exc:
        message = f"cannot read {what} '{path}': {exc.strerror or exc}"
        raise DeckError(Diagnostic(io_code, message)) from None
    return decode_source(str(path), data)


def decode_source(name: str, data: bytes) -> SourceText:
    """Decode bytes as UTF-8 (a leading BOM is dropped), falling back to Latin-1."""
    try:
        return SourceText(name, data.decode("utf-8-sig"), "utf-8")
    except UnicodeDecodeError:
        return SourceText(name, data.decode("latin-1"), "latin-1")


def token_column(line: str, index: int, comment: str | None = None) -> int:
    """1-based column of the ``index``-th blank-separated token of ``line`` (1 if absent).

    Columns are computed only when an error is reported, so readers can split lines
    with the fast ``str.split`` and still point at the offending token.
    """
    if comment is not None:
        line = line.split(comment, 1)[0]
    for position, match in enumerate(_TOKEN.finditer(line)):
        if position == index:
            return match.start() + 1
    return 1


def find_token_column(line: str, token: str, comment: str | None = None) -> int:
    """1-based column of the first token of ``line`` equal to ``token`` (1 if absent)."""
    if comment is not None:
        line = line.split(comment, 1)[0]
    for match in _TOKEN.finditer(line):
        if match.group() == token:
            return match.start() + 1
    return 1


def suggest(name: str, candidates: Iterable[str]) -> str | None:
    """A "did you mean" hint for a misspelt ``name`` among ``candidates``, or None.

    Large meshes have 1e5 names; comparing against all of them would take seconds, so
    only names of nearly the same length are compared when there are many.
    """
    pool = list(candidates)
    if len(pool) > _SUGGEST_PREFILTER:
        size = len(name)
        pool = [c for c in pool if abs(len(c) - size) <= 1][:_SUGGEST_PREFILTER]
    upper = {c.upper(): c for c in pool}
    if name.upper() in upper and upper[name.upper()] != name:
        return f"did you mean '{upper[name.upper()]}'? (names are case-sensitive)"
    # one changed character in a 2-3 character name ("S1" for "S2") scores only 0.5
    close = difflib.get_close_matches(name, pool, n=3, cutoff=0.6 if len(name) > 3 else 0.5)
    if not close:
        return None
    return "did you mean " + " or ".join(f"'{c}'" for c in close) + "?"
