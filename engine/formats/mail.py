"""Reader of the native mesh format of the reference code (``FORMAT='ASTER'``, ``.mail``).

The file is a sequence of sections (``TITRE``, ``COOR_1D/2D/3D``, one section per cell
type, ``GROUP_NO``, ``GROUP_MA``), each closed by ``FINSF``; the file ends with ``FIN``;
``%`` starts a comment. The reader walks the lines once, splitting them into tokens, and
keeps only names, numbers and line numbers, so that a 1e5-node mesh reads in well under
a second. Names are resolved after ``FIN`` because sections may come in any order.

Mistakes are collected (up to ``MAX_ERRORS``) and raised together as one ``DeckError``
whose diagnostics point at the mesh file, line and column; structural mistakes (a
missing ``FINSF``/``FIN``, an unknown section keyword) stop the reading at once, since
everything after them would be misread.
"""

from __future__ import annotations

import re
from array import array
from collections.abc import Iterator
from dataclasses import field
from pathlib import Path
from typing import NoReturn

import numpy as np

from ressort.base.concepts import Mesh
from ressort.base.diagnostics import DeckError, Diagnostic, SourceText, Span
from ressort.base.records import record
from ressort.formats.text import find_token_column, read_source, suggest, token_column


@record(frozen=True)
class CellShape:
    """Node layout of a cell type: corner nodes first, then edge mid-nodes, then centres."""

    nodes: int
    vertices: int
    edge_midpoints: int = 0

    @property
    def centres(self) -> int:
        return self.nodes - self.vertices - self.edge_midpoints


CELL_SHAPES: dict[str, CellShape] = {
    "POI1": CellShape(1, 1),
    "SEG2": CellShape(2, 2),
    "SEG3": CellShape(3, 2, 1),
    "SEG4": CellShape(4, 2, 2),
    "TRIA3": CellShape(3, 3),
    "TRIA6": CellShape(6, 3, 3),
    "TRIA7": CellShape(7, 3, 3),
    "QUAD4": CellShape(4, 4),
    "QUAD8": CellShape(8, 4, 4),
    "QUAD9": CellShape(9, 4, 4),
    "TETRA4": CellShape(4, 4),
    "TETRA10": CellShape(10, 4, 6),
    "PENTA6": CellShape(6, 6),
    "PENTA15": CellShape(15, 6, 9),
    "PENTA18": CellShape(18, 6, 9),
    "HEXA8": CellShape(8, 8),
    "HEXA20": CellShape(20, 8, 12),
    "HEXA27": CellShape(27, 8, 12),
    "PYRAM5": CellShape(5, 5),
    "PYRAM13": CellShape(13, 5, 8),
}
COORDINATE_SECTIONS = {"COOR_1D": 1, "COOR_2D": 2, "COOR_3D": 3}
GROUP_SECTIONS = {"GROUP_NO": "node", "GROUP_MA": "cell"}
SECTION_KEYWORDS = frozenset({"TITRE", *COORDINATE_SECTIONS, *CELL_SHAPES, *GROUP_SECTIONS})

MAX_ERRORS = 50
NAME_LENGTH = 8  # the reference code's limit for node and cell names

_OPTION = re.compile(r"([A-Za-z_]\w*)\s*=\s*([^\s=]+)")


def read_mesh(path: Path | str, *, warnings: list[Diagnostic] | None = None,
              sources: dict[str, SourceText] | None = None) -> Mesh:
    """Read a ``.mail`` file into a Mesh.

    ``warnings`` (if given) receives non-fatal findings; ``sources`` (if given) receives
    the decoded text under the file's name so the caller can quote lines in diagnostics.
    Raises DeckError (codes ``E-MESH-*``) on any mistake in the file.
    """
    source = read_source(path, "E-MESH-IO", "mesh file")
    if sources is not None:
        sources[source.path] = source
    return parse_mesh(source, warnings=warnings)


def parse_mesh(source: SourceText, *, warnings: list[Diagnostic] | None = None) -> Mesh:
    """Parse already decoded mesh text (``source.path`` names the file in diagnostics)."""
    return _MeshReader(source, warnings if warnings is not None else []).read()


@record
class _Group:
    name: str
    line: int
    members: list[str] = field(default_factory=list)
    member_lines: array = field(default_factory=lambda: array("l"))


class _MeshReader:
    """One pass over the lines; names, numbers and line numbers are kept, nothing else."""

    def __init__(self, source: SourceText, warnings: list[Diagnostic]):
        self.source = source
        self.file = source.path
        self.warnings = warnings
        self.errors: list[Diagnostic] = []
        self.last_line = 0
        self._stream = self._lines()
        self._pushed: tuple[int, list[str]] | None = None
        self.title: list[str] = []
        self.node_names: list[str] = []
        self.node_lookup: dict[str, int] = {}
        self.node_lines = array("l")
        self.coords = array("d")
        self.cell_names: list[str] = []
        self.cell_lookup: dict[str, int] = {}
        self.cell_types: list[str] = []
        self.cell_refs: list[list[str]] = []
        self.cell_lines = array("l")
        self.cell_record_lines: dict[int, list[int]] = {}  # cells written over several lines
        self.groups: dict[str, dict[str, _Group]] = {k: {} for k in GROUP_SECTIONS}
        self.long_names: list[tuple[str, int]] = []
        self.head_lines = 0  # raw lines of a section head still to skip (NBLIGE)

    # ------------------------------------------------------------------ lines and errors

    def _lines(self) -> Iterator[tuple[int, list[str]]]:
        for number, raw in enumerate(self.source.text.splitlines(), 1):
            self.last_line = number
            if self.head_lines > 0:  # the rest of a NBLIGE section head: not data
                self.head_lines -= 1
                continue
            cut = raw.find("%")
            tokens = (raw if cut < 0 else raw[:cut]).split()
            if tokens:
                yield number, tokens

    def _next(self) -> tuple[int, list[str]] | None:
        if self._pushed is not None:
            item, self._pushed = self._pushed, None
            return item
        return next(self._stream, None)

    def _span(self, line: int, col: int = 1, width: int = 1) -> Span:
        return Span(self.file, line, col, line, col + max(1, width))

    def _token_span(self, line: int, index: int, token: str) -> Span:
        col = token_column(self.source.line(line), index, "%")
        return self._span(line, col, len(token))

    def _error(self, code: str, message: str, span: Span, hint: str | None = None) -> None:
        self.errors.append(Diagnostic(code, message, span, hint=hint, path="LIRE_MAILLAGE"))
        if len(self.errors) >= MAX_ERRORS:
            self.errors.append(Diagnostic("E-MESH-TOO-MANY", f"more than {MAX_ERRORS} errors "
                                          "in the mesh file; stopped reading", span))
            raise DeckError(self.errors)

    def _fatal(self, code: str, message: str, span: Span, hint: str | None = None) -> NoReturn:
        self.errors.append(Diagnostic(code, message, span, hint=hint, path="LIRE_MAILLAGE"))
        raise DeckError(self.errors)

    def _warn(self, code: str, message: str, span: Span | None, hint: str | None = None) -> None:
        self.warnings.append(Diagnostic(code, message, span, hint=hint, severity="warning",
                                        path="LIRE_MAILLAGE"))

    # ------------------------------------------------------------------ section framing

    def _body_line(self, keyword: str, opened: int) -> tuple[int, list[str]] | None:
        """The next data line of the section, or None once its FINSF has been consumed."""
        item = self._next()
        if item is None:
            self._fatal("E-MESH-MISSING-FINSF",
                        f"section {keyword} opened at line {opened} is not closed by FINSF "
                        "before the end of the file",
                        self._span(max(self.last_line, 1)), hint="end every section with FINSF")
        line, tokens = item
        head = tokens[0]
        if head == "FINSF":
            return None
        if head in SECTION_KEYWORDS or head == "FIN":
            self._fatal("E-MESH-MISSING-FINSF",
                        f"section {keyword} opened at line {opened} is not closed by FINSF "
                        f"before {head}",
                        self._token_span(line, 0, head), hint=f"add FINSF before line {line}")
        return item

    def _peek_body(self) -> tuple[int, list[str]] | None:
        """The next data line if there is one; the caller pushes it back if unused."""
        item = self._next()
        if item is None:
            return None
        head = item[1][0]
        if head == "FINSF" or head == "FIN" or head in SECTION_KEYWORDS:
            self._pushed = item
            return None
        return item

    def _options(self, keyword: str, line: int, header: list[str]) -> tuple[dict, list[str]]:
        """Split the tokens after a section keyword into ``KEY = VALUE`` options and the rest."""
        joined = " ".join(header)
        options = {key.upper(): value for key, value in _OPTION.findall(joined)}
        rest = _OPTION.sub(" ", joined).split()
        for token in rest:
            if "=" in token:
                self._error("E-MESH-SYNTAX", f"'{token}' after {keyword}: '=' needs a name "
                            "on its left and a value on its right",
                            self._span(line, find_token_column(self.source.line(line), token,
                                                               "%"), len(token)),
                            hint=f"write {keyword} NOM = NAME")
        return options, [t for t in rest if "=" not in t]

    def _no_data_on_keyword_line(self, keyword: str, line: int, header: list[str]) -> None:
        _, rest = self._options(keyword, line, header)
        if rest:
            self._error("E-MESH-SYNTAX", f"unexpected '{rest[0]}' on the {keyword} line",
                        self._span(line, find_token_column(self.source.line(line), rest[0],
                                                           "%"), len(rest[0])),
                        hint="the data of a section start on the line after its keyword")

    # ------------------------------------------------------------------ the file

    def read(self) -> Mesh:
        saw_fin = False
        while (item := self._next()) is not None:
            line, tokens = item
            keyword, header = tokens[0], tokens[1:]
            self._section_head(keyword, line, header)
            if keyword == "FIN":
                saw_fin = True
                break
            if keyword == "FINSF":
                self._error("E-MESH-STRAY-FINSF", "FINSF without an open section",
                            self._token_span(line, 0, keyword),
                            hint="remove it, or add the section keyword it should close")
            elif keyword == "TITRE":
                self._read_title(line, header)
            elif keyword in COORDINATE_SECTIONS:
                self._read_nodes(keyword, line, header)
            elif keyword in CELL_SHAPES:
                self._read_cells(keyword, line, header)
            elif keyword in GROUP_SECTIONS:
                self._read_group(keyword, line, header)
            else:
                self._fatal("E-MESH-UNKNOWN-SECTION", f"unknown section keyword '{keyword}'",
                            self._token_span(line, 0, keyword), hint=self._section_hint(keyword))
        if not saw_fin:
            self._fatal("E-MESH-MISSING-FIN", "the mesh file does not end with FIN",
                        self._span(max(self.last_line, 1)), hint="add a last line FIN")
        mesh = self._build()
        if self.errors:
            raise DeckError(self.errors)
        return mesh

    def _section_head(self, keyword: str, line: int, header: list[str]) -> None:
        """``NBLIGE=n`` on a section's keyword line (as PRE_IDEAS and the reference code's
        own tools write): the head is ``n`` lines long with the keyword's, so the next
        ``n - 1`` lines (counters, author, date, comments) are skipped before the data."""
        if keyword not in SECTION_KEYWORDS and keyword != "TITRE":
            return
        value = next((v for k, v in _OPTION.findall(" ".join(header)) if k.upper() == "NBLIGE"),
                     None)
        if value is None:
            return
        if not value.isdigit() or int(value) < 1:
            self._error("E-MESH-SYNTAX", f"NBLIGE={value} after {keyword}: the length of the "
                        "section head must be a positive integer",
                        self._token_span(line, 0, keyword), hint="write NBLIGE=n, n >= 1")
            return
        self.head_lines = int(value) - 1

    def _section_hint(self, keyword: str) -> str:
        if keyword.upper() in SECTION_KEYWORDS or keyword.upper() == "FIN":
            return f"section keywords are upper case: {keyword.upper()}"
        if keyword in self.node_lookup or keyword in self.cell_lookup:
            return (f"'{keyword}' is already a node or cell name: is this data line outside "
                    "its section (a FINSF too early)?")
        close = suggest(keyword, SECTION_KEYWORDS)
        known = "TITRE, COOR_1D/2D/3D, GROUP_NO, GROUP_MA, cell types (POI1, SEG2, ...)"
        return close + f" Known sections: {known}" if close else f"known sections: {known}"

    def _read_title(self, opened: int, header: list[str]) -> None:
        if header:
            self.title.append(" ".join(header))
        while (item := self._body_line("TITRE", opened)) is not None:
            self.title.append(" ".join(item[1]))

    def _read_nodes(self, keyword: str, opened: int, header: list[str]) -> None:
        self._no_data_on_keyword_line(keyword, opened, header)
        dim = COORDINATE_SECTIONS[keyword]
        width = dim + 1
        padding = (0.0,) * (3 - dim)
        axes = " ".join("xyz"[:dim])
        names, lookup, lines, coords = (self.node_names, self.node_lookup, self.node_lines,
                                        self.coords)
        while (item := self._body_line(keyword, opened)) is not None:
            line, tokens = item
            if len(tokens) != width:
                found = len(tokens) - 1
                self._error("E-MESH-COORD-COUNT",
                            f"node {tokens[0]}: {keyword} expects {dim} coordinate(s) ({axes}), "
                            f"found {found}",
                            self._token_span(line, 0, tokens[0]),
                            hint="one node per line: NAME " + axes
                            + ("; use the COOR_nD section matching the data" if found else ""))
                continue
            try:
                values = [float(t) for t in tokens[1:]]
            except ValueError:
                values = self._slow_coordinates(line, tokens)
                if values is None:
                    continue
            name = tokens[0]
            if name in lookup:
                self._duplicate("node", name, line, lines[lookup[name]])
                continue
            if len(name) > NAME_LENGTH:
                self.long_names.append((name, line))
            lookup[name] = len(names)
            names.append(name)
            lines.append(line)
            coords.extend(values)
            coords.extend(padding)

    def _slow_coordinates(self, line: int, tokens: list[str]) -> list[float] | None:
        """Coordinates in Fortran notation (``1.D0``) or a precise error on the bad token."""
        values = []
        for index, token in enumerate(tokens[1:], 1):
            try:
                values.append(float(token.replace("D", "E").replace("d", "e")))
            except ValueError:
                self._error("E-MESH-BAD-COORDINATE",
                            f"node {tokens[0]}: coordinate '{token}' is not a number",
                            self._token_span(line, index, token),
                            hint="numbers look like 0.5, 1., -2.5E-03")
                return None
        return values

    def _read_cells(self, keyword: str, opened: int, header: list[str]) -> None:
        self._no_data_on_keyword_line(keyword, opened, header)
        count = CELL_SHAPES[keyword].nodes
        while (item := self._body_line(keyword, opened)) is not None:
            line, tokens = item
            name, refs = tokens[0], tokens[1:]
            record_lines = None
            if len(refs) > count:
                self._error("E-MESH-NODE-COUNT",
                            f"cell {name}: a {keyword} has {count} node(s), this line lists "
                            f"{len(refs)}",
                            self._token_span(line, count + 1, tokens[count + 1]),
                            hint="one cell per line: NAME node1 node2 ...")
                continue
            if len(refs) < count:
                refs, record_lines = self._continued_record(refs, count, line)
                if len(refs) != count:
                    where = (f"line {line}" if len(record_lines) == 1
                             else f"lines {line}-{record_lines[-1]}")
                    self._error("E-MESH-NODE-COUNT",
                                f"cell {name}: a {keyword} has {count} node(s), {where} "
                                f"list(s) {len(refs)}",
                                self._token_span(line, 0, name),
                                hint="one cell per line: NAME node1 node2 ...")
                    continue
            if name in self.cell_lookup:
                self._duplicate("cell", name, line, self.cell_lines[self.cell_lookup[name]])
                continue
            if len(name) > NAME_LENGTH:
                self.long_names.append((name, line))
            index = len(self.cell_names)
            self.cell_lookup[name] = index
            self.cell_names.append(name)
            self.cell_types.append(keyword)
            self.cell_refs.append(refs)
            self.cell_lines.append(line)
            if record_lines is not None and len(record_lines) > 1:
                self.cell_record_lines[index] = record_lines

    def _continued_record(self, refs: list[str], count: int,
                          line: int) -> tuple[list[str], list[int]]:
        """Cells with many nodes may continue on the next lines, as long as they fit."""
        refs = list(refs)
        record_lines = [line]
        while len(refs) < count:
            following = self._peek_body()
            if following is None:
                break
            if len(refs) + len(following[1]) > count:
                self._pushed = following
                break
            refs.extend(following[1])
            record_lines.append(following[0])
        return refs, record_lines

    def _read_group(self, keyword: str, opened: int, header: list[str]) -> None:
        options, rest = self._options(keyword, opened, header)
        group = _Group(options.get("NOM", ""), opened)
        group.members.extend(rest)
        group.member_lines.extend([opened] * len(rest))
        while (item := self._body_line(keyword, opened)) is not None:
            line, tokens = item
            group.members.extend(tokens)
            group.member_lines.extend([line] * len(tokens))
        span = self._token_span(opened, 0, keyword)
        if not group.name:
            if not group.members:
                self._error("E-MESH-GROUP-NAME", f"{keyword} at line {opened} has no name",
                            span, hint=f"write {keyword} NOM = NAME, or the name first")
                return
            group.name = group.members.pop(0)
            group.member_lines.pop(0)
        if not group.members:
            self._error("E-MESH-EMPTY-GROUP", f"{keyword} {group.name} has no member", span,
                        hint=f"list the {GROUP_SECTIONS[keyword]} names before FINSF")
            return
        table = self.groups[keyword]
        if group.name in table:
            self._duplicate(keyword, group.name, opened, table[group.name].line)
            return
        table[group.name] = group

    def _duplicate(self, what: str, name: str, line: int, first: int) -> None:
        self._error("E-MESH-DUPLICATE-NAME",
                    f"{what} {name} is defined twice (first at line {first})",
                    self._span(line, find_token_column(self.source.line(line), name, "%"),
                               len(name)),
                    hint="names must be unique within the mesh")

    # ------------------------------------------------------------------ names → indices

    def _build(self) -> Mesh:
        if not self.node_names and not self.errors:
            self._error("E-MESH-NO-NODES", "the mesh defines no node", self._span(1),
                        hint="add a COOR_3D (or COOR_2D/COOR_1D) section")
        coords = np.frombuffer(self.coords, dtype=np.float64).reshape(-1, 3).copy()
        bad = np.flatnonzero(~np.isfinite(coords).all(axis=1))
        for index in bad[:MAX_ERRORS]:
            line = self.node_lines[index]
            name = self.node_names[index]
            self._error("E-MESH-BAD-COORDINATE", f"node {name}: coordinates must be finite",
                        self._span(line, find_token_column(self.source.line(line), name, "%")))
        get = self.node_lookup.__getitem__
        cell_nodes: list[tuple[int, ...]] = []
        for index, refs in enumerate(self.cell_refs):
            try:
                cell_nodes.append(tuple(map(get, refs)))
            except KeyError:
                self._undefined_nodes(index, refs)
                cell_nodes.append(())
        groups_no = self._resolve("GROUP_NO", self.node_lookup, self.cell_lookup)
        groups_ma = self._resolve("GROUP_MA", self.cell_lookup, self.node_lookup)
        if self.long_names:
            name, line = self.long_names[0]
            self._warn("W-MESH-LONG-NAME",
                       f"{len(self.long_names)} name(s) longer than {NAME_LENGTH} characters "
                       f"(first: {name})", self._span(line),
                       hint="the reference code rejects them; shorten them for portability")
        return Mesh(node_names=self.node_names, coords=coords, cell_names=self.cell_names,
                    cell_types=self.cell_types, cell_nodes=cell_nodes, groups_no=groups_no,
                    groups_ma=groups_ma, title="\n".join(self.title))

    def _undefined_nodes(self, index: int, refs: list[str]) -> None:
        name, kind = self.cell_names[index], self.cell_types[index]
        lines = self.cell_record_lines.get(index, [self.cell_lines[index]])
        for ref in refs:
            if ref in self.node_lookup:
                continue
            line = next((n for n in lines if ref in self.source.line(n).split("%", 1)[0].split()),
                        lines[0])
            col = find_token_column(self.source.line(line), ref, "%")
            hint = suggest(ref, self.node_lookup)
            if len(lines) > 1:
                hint = (hint + " " if hint else "") + (
                    f"(cell {name} was read over lines {lines[0]}-{lines[-1]}: "
                    f"is a node missing on line {lines[0]}?)")
            self._error("E-MESH-UNDEFINED-NODE",
                        f"cell {name} ({kind}) refers to node {ref}, which no COOR section "
                        "defines", self._span(line, col, len(ref)), hint=hint)

    def _resolve(self, keyword: str, lookup: dict[str, int],
                 other: dict[str, int]) -> dict[str, list[int]]:
        """Member names → indices, with errors for unknown members and a warning for repeats."""
        what = GROUP_SECTIONS[keyword]
        resolved: dict[str, list[int]] = {}
        for group in self.groups[keyword].values():
            indices: list[int] = []
            seen: set[int] = set()
            repeated = 0
            for member, line in zip(group.members, group.member_lines, strict=True):
                index = lookup.get(member)
                if index is None:
                    if member in other:
                        hint = (f"'{member}' is a {'cell' if what == 'node' else 'node'}; "
                                f"{keyword} lists {what}s")
                    else:
                        hint = suggest(member, lookup)
                    self._error("E-MESH-GROUP-UNKNOWN-MEMBER",
                                f"{keyword} {group.name} lists {member}, which is not a {what} "
                                "of the mesh",
                                self._span(line, find_token_column(self.source.line(line),
                                                                   member, "%"), len(member)),
                                hint=hint)
                    continue
                if index in seen:
                    repeated += 1
                    continue
                seen.add(index)
                indices.append(index)
            if repeated:
                self._warn("W-MESH-GROUP-REPEAT",
                           f"{keyword} {group.name} lists {repeated} member(s) more than once; "
                           "kept once", self._span(group.line))
            resolved[group.name] = indices
        return resolved
