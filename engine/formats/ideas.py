"""I-DEAS universal files (``.unv``, ``.msup``) → the native mesh file, as PRE_IDEAS does.

A universal file is a sequence of datasets, each framed by lines whose first six
characters are ``    -1``; the line after the opening one holds the dataset number.
This reader keeps what a mesh needs (longtail_commands.md §5): nodes (15, 781, 2411),
cells (780, 2412), groups (752, 2417, 2429, 2430, 2432, 2435, 2452, 2467, 2477) and the
coordinate systems (18, 2420: only to refuse a node given in a non-cartesian one). Every
other dataset is skipped (151 header, 164 units: no unit conversion is ever applied).
Names: node ``N<label>``, cell ``M<label>``; nodes in file order; cells by internal type
code, then file order; groups in file order. The native text is written with the
reference's section heads (``NBLIGE``), which ``ressort.formats.mail`` reads.
"""

from __future__ import annotations

import datetime
import re
from dataclasses import field

from ressort.base.diagnostics import DeckError, Diagnostic, SourceText, Span
from ressort.base.records import record

_DELIMITER = "    -1"
_NODE_DATASETS = {15, 781, 2411}
_CELL_DATASETS = {780, 2412}
_SYSTEM_DATASETS = {18, 2420}
#: group datasets → (column slice of the entity count, entities per line, ints per entity)
_GROUP_DATASETS = {752: (slice(50, 60), 4, 2), 2417: (slice(60, 70), 4, 2),
                   2429: (slice(70, 80), 4, 2), 2430: (slice(70, 80), 4, 2),
                   2432: (slice(70, 80), 4, 2), 2435: (slice(70, 80), 2, 4),
                   2452: (slice(70, 80), 2, 4), 2467: (slice(70, 80), 2, 4),
                   2477: (slice(70, 80), 2, 4)}
_REFUSED_DATASETS = {71: "old elements (71)", 82: "trace lines (82)",
                     2431: "trace lines (2431)", 735: "curves, mesh areas and volumes (735)",
                     2428: "groups of dataset 2428"}
#: beam descriptors, whose record has one more line (orientation, end releases)
_BEAMS = {11, 21, 22, 23, 24}

#: FE descriptor → (internal type code, cell type, position of the k-th file node)
_DESCRIPTORS: dict[int, tuple[int, str, tuple[int, ...] | None]] = {}


def _describe(descriptors: tuple[int, ...], code: int, cell: str,
              order: tuple[int, ...] | None = None) -> None:
    for descriptor in descriptors:
        _DESCRIPTORS[descriptor] = (code, cell, order)


_describe((171, 11, 21, 23), 1, "SEG2")
_describe((22, 24, 172), 35, "SEG3", (1, 3, 2))
_describe((41, 51, 61, 74, 81, 91), 2, "TRIA3")
_describe((42, 52, 62, 72, 82, 92), 3, "TRIA6", (1, 4, 2, 5, 3, 6))
_describe((44, 54, 64, 71, 84, 94), 5, "QUAD4")
_describe((45, 55, 65, 75, 85, 95), 6, "QUAD8", (1, 5, 2, 6, 3, 7, 4, 8))
_describe((111,), 14, "TETRA4")
_describe((118,), 15, "TETRA10", (1, 5, 2, 6, 3, 7, 8, 9, 10, 4))
_describe((112,), 16, "PENTA6")
_describe((113,), 17, "PENTA15", (1, 7, 2, 8, 3, 9, 10, 11, 12, 4, 13, 5, 14, 6, 15))
_describe((115,), 19, "HEXA8")
_describe((116,), 20, "HEXA20", (1, 9, 2, 10, 3, 11, 4, 12, 13, 14, 15, 16, 5, 17, 6, 18,
                                  7, 19, 8, 20))
_describe((136, 137, 141, 121), 29, "SEG2")
_describe((138, 139, 142, 161), 30, "POI1")
_NOT_TREATED = {43: "TRIA9", 53: "TRIA9", 63: "TRIA9", 73: "TRIA9", 93: "TRIA9",
                46: "QUAD12", 56: "QUAD12", 66: "QUAD12", 76: "QUAD12", 96: "QUAD12",
                101: "PENTAC6", 102: "PENTAC12", 103: "PENTAC18", 104: "HEXACE8",
                105: "HEXACE16", 106: "HEXACE24", 114: "PENTA24", 117: "HEXA32"}
_IDENTIFIER = re.compile(r"[A-Za-z][A-Za-z0-9_]*")


@record
class UniversalMesh:
    """What a universal file gives: nodes, cells (with their type code), groups."""

    nodes: list[tuple[str, float, float, float]] = field(default_factory=list)
    cells: list[tuple[int, str, str, list[str]]] = field(default_factory=list)  # code, type
    groups: list[tuple[str, str, list[str]]] = field(default_factory=list)  # kind, name
    warnings: list[Diagnostic] = field(default_factory=list)


def read_universal(source: SourceText) -> UniversalMesh:
    """The mesh of a universal file. Raises DeckError (codes ``E-IDEAS-*``) at the line."""
    return _Reader(source).read()


class _Reader:
    def __init__(self, source: SourceText):
        self.path = source.path
        self.lines = source.text.splitlines()
        self.mesh = UniversalMesh()
        self.systems: dict[int, int] = {}  # label → type (0 cartesian)
        self.treated = False

    def span(self, line: int) -> Span:
        return Span(self.path, line + 1, 1, line + 1, 2)

    def fail(self, code: str, message: str, line: int, hint: str | None = None) -> DeckError:
        return DeckError(Diagnostic(code, message, self.span(line), hint=hint,
                                    path="PRE_IDEAS"))

    def warn(self, code: str, message: str, line: int) -> None:
        self.mesh.warnings.append(Diagnostic(code, message, self.span(line),
                                             severity="warning", path="PRE_IDEAS"))

    def read(self) -> UniversalMesh:
        index = 0
        while index < len(self.lines):
            if not self.lines[index].startswith(_DELIMITER):
                index += 1
                continue
            start = index + 1  # the dataset number's line
            end = start + 1
            while end < len(self.lines) and not self.lines[end].startswith(_DELIMITER):
                end += 1
            if start < len(self.lines):
                self.dataset(_int(self.lines[start][:6]), start, end)
            index = end + 1
        if not self.treated:
            raise self.fail("E-IDEAS-EMPTY", "the universal file holds no node, element or "
                            "group dataset", 0, hint="PRE_IDEAS reads datasets 15, 781, 2411 "
                            "(nodes), 780, 2412 (elements) and the group datasets")
        return self.mesh

    def dataset(self, number: int, start: int, end: int) -> None:
        body = range(start + 1, end)
        if number in _SYSTEM_DATASETS:
            self.coordinate_systems(number, body)
        elif number in _NODE_DATASETS:
            self.treated = True
            self.nodes(number, body)
        elif number in _CELL_DATASETS:
            self.treated = True
            self.cells(number, body)
        elif number in _GROUP_DATASETS:
            self.treated = True
            self.groups(number, body)
        elif number in _REFUSED_DATASETS:
            raise self.fail("E-NOT-SUPPORTED", f"PRE_IDEAS: dataset {number} "
                            f"({_REFUSED_DATASETS[number]}) is not supported by Ressort", start)

    def text(self, line: int) -> str:
        return self.lines[line] if line < len(self.lines) else ""

    def coordinate_systems(self, number: int, body: range) -> None:
        if self.systems:
            self.warn("W-IDEAS-SYSTEMS", f"a second coordinate-system dataset ({number}) "
                      "replaces the first", body.start - 1)
        self.systems = {}
        lines = list(body)[2:] if number == 2420 else list(body)
        size = 6 if number == 2420 else 4
        for first in range(0, len(lines) - size + 1, size):
            fields = _ints(self.text(lines[first]), 10)
            if len(fields) >= 2:
                self.systems[fields[0]] = fields[1]

    def nodes(self, number: int, body: range) -> None:
        lines = list(body)
        step = 1 if number == 15 else 2
        for first in range(0, len(lines) - step + 1, step):
            line = lines[first]
            head = self.text(line)
            fields = _ints(head[:40], 10)
            if len(fields) < 2:
                raise self.fail("E-IDEAS-SYNTAX", "a node record must start with its label "
                                "and coordinate system (4I10)", line)
            label, system = fields[0], fields[1]
            if self.systems and self.systems.get(system, 0) != 0:
                raise self.fail("E-IDEAS-SYSTEM", f"node {label} is given in coordinate system "
                                f"{system}, which is not cartesian", line,
                                hint="export the nodes in a cartesian system")
            values = head[40:] if number == 15 else self.text(lines[first + 1])
            width = 13 if number == 15 else 25
            coords = _reals(values, width, 3)
            if coords is None:
                raise self.fail("E-IDEAS-SYNTAX", f"node {label}: three coordinates expected",
                                line if number == 15 else lines[first + 1])
            self.mesh.nodes.append((f"N{label}", *coords))

    def cells(self, number: int, body: range) -> None:
        lines = list(body)
        index = 0
        while index < len(lines):
            line = lines[index]
            fields = _ints(self.text(line), 10)
            wanted = 8 if number == 780 else 6
            if len(fields) < wanted:
                raise self.fail("E-IDEAS-SYNTAX", f"an element record of dataset {number} "
                                f"starts with {wanted} integers", line)
            label, descriptor, count = fields[0], fields[1], fields[wanted - 1]
            index += 1
            if descriptor in _BEAMS:
                index += 1  # orientation and end releases: not a mesh's business
            rows = -(-count // 8)
            labels: list[int] = []
            for row in lines[index:index + rows]:
                labels += _ints(self.text(row), 10)
            index += rows
            if descriptor in _NOT_TREATED or descriptor not in _DESCRIPTORS:
                kind = _NOT_TREATED.get(descriptor, "unknown")
                raise self.fail("E-IDEAS-ELEMENT", f"element {label}: I-DEAS descriptor "
                                f"{descriptor} ({kind}) is not a cell type Ressort reads",
                                line, hint="mesh with linear or quadratic lines, triangles, "
                                "quadrangles, tetrahedra, prisms or bricks")
            code, cell, order = _DESCRIPTORS[descriptor]
            if len(labels) != count:
                raise self.fail("E-IDEAS-SYNTAX", f"element {label}: {count} nodes announced, "
                                f"{len(labels)} found", line)
            names = [f"N{n}" for n in labels]
            if order is not None:
                placed = [""] * count
                for position, name in zip(order, names, strict=True):
                    placed[position - 1] = name
                names = placed
            self.mesh.cells.append((code, cell, f"M{label}", names))

    def groups(self, number: int, body: range) -> None:
        columns, per_line, width = _GROUP_DATASETS[number]
        lines = list(body)
        index = 0
        while index + 1 < len(lines):
            header, name_line = self.text(lines[index]), self.text(lines[index + 1])
            group_number = _int(header[:10])
            count = _int(header[columns])
            rows = -(-count // per_line)
            entities: list[int] = []
            for row in lines[index + 2:index + 2 + rows]:
                entities += _ints(self.text(row), 10)
            where = lines[index + 1]
            index += 2 + rows
            name = self.group_name(name_line, group_number, where)
            if name is None or count == 0:
                continue
            nodes, cells = [], []
            for first in range(0, min(len(entities), count * width), width):
                kind, tag = entities[first], entities[first + 1]
                if kind == 7:
                    nodes.append(f"N{tag}")
                elif kind == 8:
                    cells.append(f"M{tag}")
            permanent = name_line.startswith("PERMANENT")
            if nodes:
                self.mesh.groups.append(("GROUP_NO", f"GRNO{group_number}" if permanent
                                         else name, nodes))
            if cells:
                if name.startswith("COUL_"):
                    self.warn("W-IDEAS-GROUP-NAME", f"group {name}: a name starting with COUL_ "
                              "makes no cell group", where)
                else:
                    self.mesh.groups.append(("GROUP_MA", f"GRMA{group_number}" if permanent
                                             else name, cells))

    def group_name(self, line_text: str, number: int, line: int) -> str | None:
        raw = line_text[:20].rstrip()
        if len(raw) > 8:
            self.warn("W-IDEAS-GROUP-NAME", f"group name '{raw}' is cut to 8 characters", line)
        found = _IDENTIFIER.match(raw[:8])
        if found is None:
            self.warn("W-IDEAS-GROUP-NAME", f"group {number}: '{raw}' is not a name; the "
                      "group is skipped", line)
            return None
        if len(found.group()) != len(raw):
            self.warn("W-IDEAS-GROUP-NAME", f"group name '{raw}' is read as "
                      f"'{found.group()}'", line)
        return found.group()


def _int(text: str) -> int:
    try:
        return int(text.strip() or 0)
    except ValueError:
        return 0


def _ints(text: str, width: int) -> list[int]:
    """The integers of a line of fixed fields (``width`` characters each)."""
    values = []
    for start in range(0, len(text.rstrip()), width):
        part = text[start:start + width].strip()
        if part:
            try:
                values.append(int(part))
            except ValueError:
                break
    return values


def _reals(text: str, width: int, count: int) -> tuple[float, ...] | None:
    """``count`` reals in fields of ``width`` (a D exponent is one), else by spaces."""
    parts = [text[i:i + width] for i in range(0, width * count, width)]
    try:
        values = tuple(float(p.strip().replace("D", "E").replace("d", "e")) for p in parts)
    except ValueError:
        tokens = text.replace("D", "E").split()
        try:
            values = tuple(float(t) for t in tokens[:count])
        except ValueError:
            return None
    return values if len(values) == count else None


def native_text(mesh: UniversalMesh, today: datetime.date | None = None) -> str:
    """The native mesh file PRE_IDEAS writes: reference-style section heads (``NBLIGE``),
    nodes in file order, one cell section per type code in increasing code order."""
    date = (today or datetime.date.today()).strftime("%d/%m/%Y")
    out = ["TITRE NOM=INDEFINI", f" AUTEUR=INTERFACE_IDEAS DATE={date}", "FINSF",
           "%"]
    if mesh.nodes:
        out += [f"COOR_3D NOM=INDEFINI NBOBJ={len(mesh.nodes)} NBLIGE=5 "
                f"NBLIGT={len(mesh.nodes) + 6}",
                f" NUMIN=1 NUMAX={len(mesh.nodes)}", f" AUTEUR=INTERFACE_IDEAS DATE={date}",
                "% XMAX YMAX ZMAX", "% XMIN YMIN ZMIN", "%FORMAT=(1*NOMNOE,3*COORD)"]
        out += [f" {name:<8} {x:21.14E} {y:21.14E} {z:21.14E}" for name, x, y, z in mesh.nodes]
        out += ["FINSF", "%"]
    for code in sorted({c[0] for c in mesh.cells}):
        cells = [c for c in mesh.cells if c[0] == code]
        cell_type = cells[0][1]
        out += [f"{cell_type} NOM=INDEFINI NBOBJ={len(cells)} NBLIGE=3 "
                f"NBLIGT={len(cells) + 4}", f" AUTEUR=INTERFACE_IDEAS DATE={date}",
                f"%FORMAT=(1*NOMMAI,{len(cells[0][3])}*NOMNOE)"]
        for _, _, name, nodes in cells:
            rows = [nodes[i:i + 8] for i in range(0, len(nodes), 8)]
            out.append(f" {name:<8} " + " ".join(f"{n:<8}" for n in rows[0]))
            out += ["          " + " ".join(f"{n:<8}" for n in row) for row in rows[1:]]
        out += ["FINSF", "%"]
    for kind, name, members in mesh.groups:
        out += [f"{kind} NOM={name} NBOBJ={len(members)} NBLIGE=3 NBLIGT={len(members) + 4}",
                f" AUTEUR=INTERFACE_IDEAS DATE={date}", "%FORMAT=(8*NOM)"]
        out += [" " + " ".join(f"{m:<8}" for m in members[i:i + 8])
                for i in range(0, len(members), 8)]
        out += ["FINSF", "%"]
    out.append("FIN")
    return "\n".join(out) + "\n"
