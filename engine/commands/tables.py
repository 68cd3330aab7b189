"""Tables: CREA_TABLE, CALC_TABLE, IMPR_TABLE, TEST_TABLE (shared/spec/postpro.md §4, §5,
§12–§14).

A table (``ressort.base.concepts.Table``) is a list of typed columns and a list of rows; a
row leaves a cell empty by not holding it. The filters keep the rows whose cell passes:
EQ on reals within CRITERE/PRECISION relative to the *cell* (RELATIF: |VALE − cell| ≤
PRECISION·|cell|), exact comparisons otherwise, text compared without trailing blanks;
an empty cell fails every criterion but VIDE.

TEST_TABLE tests the one non-empty cell of NOM_PARA left by the filters (or SOMM,
SOMM_ABS, MAX, MIN of the column with TYPE_TEST) with the comparisons of TEST_RESU; its
rows go to the same report (terminal, JSON, JUnit) and to /tests of the results file.
A text cell (VALE_CALC_K) is tested for equality: value 1 when equal, 0 otherwise, the
two texts shown in the report's description.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from ressort.base.concepts import ComplexFunction, Formula, Table
from ressort.base.diagnostics import DeckError
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.functions import did_you_mean
from ressort.commands.selection import as_tuple
from ressort.commands.testing import (
    Expectation,
    Extracted,
    read_expectations,
    record_comparisons,
)
from ressort.formats.fortran import fortran_format

NUMERIC = ("I", "R")


def column_kind(values: list[Any]) -> str:
    """The type of a column from Python values (I, R, C or K<n>)."""
    present = [v for v in values if v is not None]
    if all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in present):
        return "I" if present else "R"
    if all(isinstance(v, (int, float, np.integer, np.floating)) for v in present):
        return "R"
    if all(isinstance(v, (int, float, complex, np.number)) for v in present):
        return "C"
    width = max((len(str(v)) for v in present), default=8)
    for n in (8, 16, 24, 32):
        if width <= n:
            return f"K{n}"
    return "K80"


# ----------------------------------------------------------------------------- filters


def _same_text(a: Any, b: Any) -> bool:
    return str(a).rstrip() == str(b).rstrip()


def _passes(cell: Any, kind: str, criterion: str, wanted: list[Any], crit: str,
            precision: float) -> bool:
    if criterion == "VIDE":
        return cell is None
    if cell is None:
        return False
    if criterion == "NON_VIDE":
        return True
    if kind.startswith("K"):
        if criterion == "EQ":
            return any(_same_text(cell, w) for w in wanted)
        if criterion == "NE":
            return all(not _same_text(cell, w) for w in wanted)
        text = str(cell).rstrip()
        return any(_compare(text, str(w).rstrip(), criterion) for w in wanted)
    if criterion == "EQ":
        if kind == "R":
            if crit == "RELATIF":
                return any(abs(w - cell) <= precision * abs(cell) for w in wanted)
            return any(abs(w - cell) <= precision for w in wanted)
        return any(cell == w for w in wanted)
    if criterion == "NE":
        if kind == "R":
            if crit == "RELATIF":
                return all(abs(w - cell) > precision * abs(cell) for w in wanted)
            return all(abs(w - cell) > precision for w in wanted)
        return all(cell != w for w in wanted)
    return any(_compare(cell, w, criterion) for w in wanted)


def _compare(a: Any, b: Any, criterion: str) -> bool:
    return {"LT": a < b, "GT": a > b, "LE": a <= b, "GE": a >= b}[criterion]


def apply_filters(table: Table, filters: list[dict[str, Any]], ctx: RunContext,
                  path: str) -> list[dict[str, Any]]:
    """The rows of ``table`` passing every FILTRE occurrence, in order."""
    rows = list(table.rows)
    for number, occurrence in enumerate(filters, start=1):
        where = f"{path} / FILTRE[{number}]"
        name = str(occurrence["NOM_PARA"])
        kind = _column_type(table, name, ctx, f"{where} / NOM_PARA")
        criterion = str(occurrence.get("CRIT_COMP", "EQ"))
        rows = _filter_rows(rows, name, kind, criterion, occurrence, ctx, where)
    return rows


def _filter_rows(rows: list[dict[str, Any]], name: str, kind: str, criterion: str,
                 occurrence: dict[str, Any], ctx: RunContext, where: str
                 ) -> list[dict[str, Any]]:
    if criterion in ("MAXI", "MINI", "MAXI_ABS", "MINI_ABS"):
        if kind not in ("I", "R", "C") or (kind == "C" and not criterion.endswith("_ABS")):
            ctx.error("E-TABLE-TYPE", f"CRIT_COMP='{criterion}' needs a numeric column; "
                      f"'{name}' holds {_kind_words(kind)}", path=f"{where} / CRIT_COMP")
        best: dict[str, Any] | None = None
        for row in rows:
            cell = row.get(name)
            if cell is None:
                continue
            value = abs(cell) if criterion.endswith("_ABS") else cell
            if best is None or (value > best["v"] if criterion.startswith("MAXI")
                                else value < best["v"]):
                best = {"v": value, "row": row}
        return [best["row"]] if best is not None else []
    wanted = _filter_values(occurrence, kind, name, ctx, where)
    crit = str(occurrence.get("CRITERE", "RELATIF"))
    precision = float(occurrence.get("PRECISION", 1e-3))
    kept = [row for row in rows if _passes(row.get(name), kind, criterion, wanted, crit,
                                           precision)]
    if not kept and criterion == "EQ" and kind.startswith("K"):
        return _internal_name_rows(rows, name, wanted, ctx, where)
    return kept


# the 2020 supervisor names every object by an 8-hex-digit counter ('0000002a'); a
# deck's own concept names are identifiers, which never start with a digit
_INTERNAL_NAME = re.compile(r"[0-9a-f]{8}")


def _internal_name_rows(rows: list[dict[str, Any]], name: str, wanted: list[Any],
                        ctx: RunContext, where: str) -> list[dict[str, Any]]:
    """A 2020 deck filters the FONCTION column of an INFO_FONCTION table by the internal
    name the reference gave the function (a counter Ressort does not reproduce); when
    the table holds one function only, the filter can mean nothing but it."""
    names = {row.get(name) for row in rows}
    if name != "FONCTION" or len(names) != 1 or not wanted or not all(
            isinstance(v, str) and _INTERNAL_NAME.fullmatch(v.strip()) for v in wanted):
        return []
    ctx.warn("W-TABLE-INTERNAL-NAME", f"FONCTION = {wanted[0]!r} is the reference's "
             f"internal name of a function; the table holds the one function "
             f"{next(iter(names))!r}: its rows are kept",
             hint="filter on the deck's own name of the function", path=where)
    return rows


def _filter_values(occurrence: dict[str, Any], kind: str, name: str, ctx: RunContext,
                   where: str) -> list[Any]:
    for keyword, accepts in (("VALE", ("R", "I")), ("VALE_I", ("I", "R")),
                             ("VALE_K", ("K",)), ("VALE_C", ("C",))):
        if keyword in occurrence:
            if not any(kind.startswith(a) for a in accepts):
                ctx.error("E-TABLE-TYPE", f"{keyword} filters {_value_words(keyword)}, but "
                          f"column '{name}' holds {_kind_words(kind)}",
                          hint=f"use {_keyword_for(kind)} for this column",
                          path=f"{where} / {keyword}")
            values = occurrence[keyword]
            return list(values) if isinstance(values, (tuple, list)) else [values]
    return []


def _kind_words(kind: str) -> str:
    return {"I": "integers", "R": "reals", "C": "complex numbers"}.get(kind, "texts")


def _value_words(keyword: str) -> str:
    return {"VALE": "reals", "VALE_I": "integers", "VALE_K": "texts",
            "VALE_C": "complex numbers"}[keyword]


def _keyword_for(kind: str) -> str:
    return {"I": "VALE_I", "R": "VALE", "C": "VALE_C"}.get(kind, "VALE_K")


def _column_type(table: Table, name: str, ctx: RunContext, path: str) -> str:
    if name not in table.types:
        ctx.error("E-TABLE-COLUMN", f"table {table.name or '?'} has no column '{name}'",
                  hint=did_you_mean(name, list(table.columns))
                  or f"its columns: {', '.join(table.columns)}", path=path)
    return table.types[name]


# ----------------------------------------------------------------------------- CREA_TABLE


@implements("CREA_TABLE")
def crea_table(args: dict[str, Any], ctx: RunContext) -> Table:
    """A table from columns of values (LISTE) or from the points of a function."""
    title = _title(args)
    if args.get("FONCTION"):
        occurrence = args["FONCTION"][0]
        function = occurrence["FONCTION"]
        names = tuple(occurrence.get("PARA") or (function.parameter, function.result))
        if names[0] == names[1]:
            ctx.error("E-TABLE-COLUMN", f"the two columns must have different names, not "
                      f"'{names[0]}' twice", path="CREA_TABLE / FONCTION / PARA")
        xs = [float(x) for x in function.abscissae]
        if isinstance(function, ComplexFunction):
            ys = np.asarray(function.ordinates, dtype=np.complex128)
            columns = [names[0], f"{names[1]}_R", f"{names[1]}_I"]
            rows = [{columns[0]: x, columns[1]: float(y.real), columns[2]: float(y.imag)}
                    for x, y in zip(xs, ys, strict=True)]
        else:
            columns = list(names)
            rows = [{names[0]: x, names[1]: float(y)}
                    for x, y in zip(xs, function.ordinates, strict=True)]
        return Table(columns=columns, types={c: "R" for c in columns}, rows=rows, title=title)
    columns: list[str] = []
    types: dict[str, str] = {}
    cells: dict[int, dict[str, Any]] = {}
    for number, occurrence in enumerate(args.get("LISTE") or [], start=1):
        path = f"CREA_TABLE / LISTE[{number}]"
        name = str(occurrence["PARA"])
        if name in types:
            ctx.error("E-TABLE-COLUMN", f"column '{name}' is given twice", path=path)
        keyword, kind = next((k, t) for k, t in (
            ("LISTE_I", "I"), ("LISTE_R", "R"),
            ("LISTE_K", str(occurrence.get("TYPE_K", "K8")))) if k in occurrence)
        values = list(as_tuple(occurrence[keyword]))
        lines = [int(n) for n in as_tuple(occurrence.get("NUME_LIGN", ()))] or \
            list(range(1, len(values) + 1))
        if len(lines) != len(values):
            ctx.error("E-TABLE-COLUMN", f"NUME_LIGN gives {len(lines)} rows for "
                      f"{len(values)} values", path=f"{path} / NUME_LIGN")
        columns.append(name)
        types[name] = kind
        for line, value in zip(lines, values, strict=True):
            if line < 1:
                ctx.error("E-TABLE-COLUMN", f"NUME_LIGN={line}: rows are numbered from 1",
                          path=f"{path} / NUME_LIGN")
            cells.setdefault(line, {})[name] = (
                int(value) if kind == "I" else float(value) if kind == "R" else str(value))
    count = max(cells, default=0)
    rows = [cells.get(i, {}) for i in range(1, count + 1)]
    return Table(columns=columns, types=types, rows=rows, title=title)


def _title(args: dict[str, Any]) -> str:
    title = args.get("TITRE")
    if title is None:
        return ""
    return " ".join(str(t) for t in as_tuple(title))


# ----------------------------------------------------------------------------- CALC_TABLE


@implements("CALC_TABLE")
def calc_table(args: dict[str, Any], ctx: RunContext) -> Table:
    """ACTION occurrences applied in order to a copy of TABLE."""
    source: Table = args["TABLE"]
    table = Table(columns=list(source.columns), types=dict(source.types),
                  rows=[dict(r) for r in source.rows], title=source.title)
    for number, action in enumerate(args.get("ACTION") or [], start=1):
        path = f"CALC_TABLE / ACTION[{number}]"
        operation = str(action["OPERATION"])
        if operation == "FILTRE":
            name = str(action["NOM_PARA"])
            kind = _column_type(table, name, ctx, f"{path} / NOM_PARA")
            table.rows = _filter_rows(table.rows, name, kind, str(action.get("CRIT_COMP", "EQ")),
                                      action, ctx, path)
        elif operation == "COMB":
            _combine(table, action, ctx, path)
        elif operation == "OPER":
            _operate(table, action, ctx, path)
        elif operation == "EXTR":
            names = [str(n) for n in as_tuple(action["NOM_PARA"])]
            for name in names:
                _column_type(table, name, ctx, f"{path} / NOM_PARA")
            table.columns = names
            table.types = {n: table.types[n] for n in names}
            table.rows = [{n: r[n] for n in names if n in r} for r in table.rows]
        elif operation == "RENOMME":
            old, new = (str(n) for n in action["NOM_PARA"])
            _column_type(table, old, ctx, f"{path} / NOM_PARA")
            if new in table.types:
                ctx.error("E-TABLE-COLUMN", f"column '{new}' already exists",
                          path=f"{path} / NOM_PARA")
            table.columns = [new if c == old else c for c in table.columns]
            table.types[new] = table.types.pop(old)
            for row in table.rows:
                if old in row:
                    row[new] = row.pop(old)
        elif operation == "TRI":
            names = [str(n) for n in as_tuple(action["NOM_PARA"])]
            table.rows = sort_rows(table, names, str(action.get("ORDRE", "CROISSANT")), ctx,
                                   path)
        else:
            ctx.error("E-NOT-SUPPORTED", f"CALC_TABLE OPERATION='{operation}' is not "
                      "supported by Ressort", hint="FILTRE, COMB, OPER, EXTR, RENOMME and TRI "
                      "are", path=f"{path} / OPERATION")
    return table


def sort_rows(table: Table, names: list[str], order: str, ctx: RunContext,
              path: str) -> list[dict[str, Any]]:
    for name in names:
        _column_type(table, name, ctx, f"{path} / NOM_PARA")

    def key(row: dict[str, Any]) -> tuple:
        return tuple((row.get(n) is None, row.get(n) if row.get(n) is not None else 0)
                     for n in names)

    return sorted(table.rows, key=key, reverse=order == "DECROISSANT")


def _combine(table: Table, action: dict[str, Any], ctx: RunContext, path: str) -> None:
    other: Table = action["TABLE"]
    keys = [str(n) for n in as_tuple(action.get("NOM_PARA", ()))]
    for name in keys:
        _column_type(table, name, ctx, f"{path} / NOM_PARA")
        _column_type(other, name, ctx, f"{path} / NOM_PARA")
    for name in other.columns:
        table.add_column(name, other.types[name])
    restrict = action.get("RESTREINT", "NON") == "OUI"

    def key(row: dict[str, Any]) -> tuple:
        return tuple(row.get(n) for n in keys)

    mine: dict[tuple, list[int]] = {}
    for i, row in enumerate(table.rows):
        mine.setdefault(key(row), []).append(i)
    theirs: dict[tuple, int] = {}
    for row in other.rows:
        theirs[key(row)] = theirs.get(key(row), 0) + 1
    for row in other.rows:
        k = key(row)
        if keys and len(mine.get(k, [])) == 1 and theirs[k] == 1:
            table.rows[mine[k][0]].update(row)
        elif not restrict:
            table.rows.append(dict(row))


def _operate(table: Table, action: dict[str, Any], ctx: RunContext, path: str) -> None:
    formula: Formula = action["FORMULE"]
    new = str(action["NOM_PARA"])
    if new in table.types:
        ctx.error("E-TABLE-COLUMN", f"column '{new}' already exists",
                  path=f"{path} / NOM_PARA")
    for name in formula.parameters:
        _column_type(table, name, ctx, f"{path} / FORMULE")
    values = []
    for row in table.rows:
        if any(row.get(p) is None for p in formula.parameters):
            values.append(None)
            continue
        try:
            value = formula.evaluate(**{p: row[p] for p in formula.parameters})
        except DeckError as error:
            first = error.diagnostics[0]
            ctx.error("E-FORMULA", f"formula {formula.name} fails on a row: {first.message}",
                      hint=first.hint, path=f"{path} / FORMULE")
        values.append(value)
        row[new] = value
    table.add_column(new, column_kind(values))
    if table.types[new] == "I":
        for row in table.rows:
            if new in row:
                row[new] = int(row[new])


# ----------------------------------------------------------------------------- IMPR_TABLE


def table_lines(table: Table, rows: list[dict[str, Any]], columns: list[str],
                titles: list[str], real_format: str = "%12.5E", separator: str = " ",
                start: str = "", comment: str = "#") -> list[str]:
    """The TABLEAU text of a table (§13)."""
    out = [comment, comment + "-" * 80, comment]
    out += [f"{comment}{t}" for t in titles]
    widths = []
    for name in columns:
        kind = table.types[name]
        if kind.startswith("K"):
            widths.append(max(len(name), int(kind[1:])))
        else:
            widths.append(max(len(name), 12))
    out.append(start + "".join(f"{separator}{name:<{w}}" for name, w in zip(columns, widths,
                                                                             strict=True)))
    for row in rows:
        if all(row.get(c) is None for c in columns):
            continue
        cells = []
        for name, width in zip(columns, widths, strict=True):
            value = row.get(name)
            kind = table.types[name]
            if value is None:
                text = "-"
            elif kind == "I":
                text = f"{int(value):12d}"
            elif kind == "R":
                text = real_format % float(value)
            elif kind == "C":
                text = f"{real_format % complex(value).real} {real_format % complex(value).imag}"
            else:  # %-<n>s of K<n>, then right-aligned in the column's width
                text = f"{str(value):<{int(kind[1:])}}"
            cells.append(f"{separator}{text:>{width}}")
        out.append(start + "".join(cells))
    return out


@implements("IMPR_TABLE")
def impr_table(args: dict[str, Any], ctx: RunContext) -> None:
    """Print a table (filtered, sorted, some columns) to the file of its unit."""
    table = args["TABLE"]
    if not isinstance(table, Table):
        from ressort.commands.output import listing, write_unit

        write_unit(args.get("UNITE"), listing(table), ctx)
        return
    rows = apply_filters(table, args.get("FILTRE") or [], ctx, "IMPR_TABLE")
    titles = [table.title] if table.title else []
    for occurrence in args.get("FILTRE") or []:
        value = next((occurrence[k] for k in ("VALE", "VALE_I", "VALE_K", "VALE_C")
                      if k in occurrence), "")
        titles.append(f"FILTRE -> NOM_PARA: {occurrence['NOM_PARA']:<16} CRIT_COMP: "
                      f"{occurrence.get('CRIT_COMP', 'EQ'):<4} VALE: {value}")
    for occurrence in args.get("TRI") or []:
        view = Table(columns=table.columns, types=table.types, rows=rows)
        rows = sort_rows(view, [str(n) for n in as_tuple(occurrence["NOM_PARA"])],
                         str(occurrence.get("ORDRE", "CROISSANT")), ctx, "IMPR_TABLE / TRI")
    columns = list(table.columns)
    if "NOM_PARA" in args:
        wanted = [str(n) for n in as_tuple(args["NOM_PARA"])]
        for name in wanted:
            if name not in table.types:
                ctx.warn("W-TABLE-COLUMN", f"table {table.name} has no column '{name}'",
                         path="IMPR_TABLE / NOM_PARA")
        columns = [n for n in wanted if n in table.types]
    columns = [c for c in columns if any(r.get(c) is not None for r in rows)]
    try:
        real_format = fortran_format(str(args.get("FORMAT_R", "E12.5")))
        real_format % 1.0
    except (ValueError, IndexError, TypeError):
        ctx.error("E-TABLE-FORMAT", f"FORMAT_R='{args.get('FORMAT_R')}' is not a Fortran "
                  "real format", hint="e.g. 'E12.5', '1PE15.8', 'F10.3'",
                  path="IMPR_TABLE / FORMAT_R")
    lines = table_lines(table, rows, columns, titles, real_format,
                        str(args.get("SEPARATEUR", " ")), str(args.get("DEBUT_LIGNE", "")),
                        str(args.get("COMMENTAIRE", "#")))
    from ressort.commands.output import write_unit

    write_unit(args.get("UNITE", 8), lines, ctx)


# ----------------------------------------------------------------------------- TEST_TABLE


@implements("TEST_TABLE")
def test_table(args: dict[str, Any], ctx: RunContext) -> None:
    """Compare one cell (or a sum / extremum of a column) with expected values."""
    table = args["TABLE"]
    path = "TEST_TABLE"
    if not isinstance(table, Table):
        ctx.error("E-TABLE-COLUMN", f"TEST_TABLE reads tables; {table.name} is a "
                  f"{table.type_name}", path=f"{path} / TABLE")
    name = str(args["NOM_PARA"])
    kind = _column_type(table, name, ctx, f"{path} / NOM_PARA")
    rows = apply_filters(table, args.get("FILTRE") or [], ctx, path)
    where: dict[str, Any] = {"TABLE": table.name, "NOM_PARA": name}
    for occurrence in args.get("FILTRE") or []:
        value = next((occurrence[k] for k in ("VALE", "VALE_I", "VALE_K", "VALE_C")
                      if k in occurrence), occurrence.get("CRIT_COMP"))
        if isinstance(value, (tuple, list)) and len(value) == 1:
            value = value[0]
        where[str(occurrence["NOM_PARA"])] = value
    cells = [row[name] for row in rows if row.get(name) is not None]
    if "VALE_CALC_K" in args:
        _test_text(args, ctx, cells, kind, where, name)
        return
    wanted = "I" if "VALE_CALC_I" in args else "R"
    if kind not in NUMERIC:
        ctx.error("E-TABLE-TYPE", f"column '{name}' holds {_kind_words(kind)}: test it with "
                  "VALE_CALC_K", path=f"{path} / NOM_PARA")
    if "TYPE_TEST" in args:
        kind_of_test = str(args["TYPE_TEST"])
        where["TYPE_TEST"] = kind_of_test
        if not cells:
            _no_row(ctx, table, rows, name)
        values = np.asarray(cells, dtype=np.float64 if kind == "R" else np.int64)
        value: Any = {"SOMM": values.sum(), "SOMM_ABS": np.abs(values).sum(),
                      "MAX": values.max(), "MIN": values.min()}[kind_of_test]
        value = int(value) if kind == "I" else float(value)
    else:
        if len(cells) != 1:
            if not cells:
                _no_row(ctx, table, rows, name)
            ctx.error("E-TABLE-FILTER", f"the filters leave {len(cells)} non-empty cells in "
                      f"column '{name}' of table {table.name}: TEST_TABLE tests one",
                      hint="add a FILTRE (e.g. on NOEUD, CALCUL, CHOC, INST) or give "
                           "TYPE_TEST", path=f"{path} / FILTRE")
        value = cells[0]
        if kind != wanted:
            keyword = "VALE_CALC_I" if wanted == "I" else "VALE_CALC"
            ctx.error("E-TABLE-TYPE", f"column '{name}' holds {_kind_words(kind)} but "
                      f"{keyword} expects {_kind_words(wanted)}",
                      hint=f"use {'VALE_CALC_I' if kind == 'I' else 'VALE_CALC'}",
                      path=f"{path} / {keyword}")
    expectations, _ = read_expectations(args, ctx, path)
    record_comparisons(ctx, "TEST_TABLE", Extracted(value, where), expectations, args)


def _no_row(ctx: RunContext, table: Table, rows: list[dict[str, Any]], name: str) -> None:
    left = f"{len(rows)} row(s) pass the filters, none with a value in '{name}'" if rows \
        else "no row passes the filters"
    ctx.error("E-TABLE-FILTER", f"table {table.name}: {left}",
              hint="check the FILTRE values against IMPR_TABLE of the table",
              path="TEST_TABLE / FILTRE")


def _test_text(args: dict[str, Any], ctx: RunContext, cells: list[Any], kind: str,
               where: dict[str, Any], name: str) -> None:
    if not kind.startswith("K"):
        ctx.error("E-TABLE-TYPE", f"column '{name}' holds {_kind_words(kind)}; VALE_CALC_K "
                  "tests texts", path="TEST_TABLE / VALE_CALC_K")
    if len(cells) != 1:
        ctx.error("E-TABLE-FILTER", f"the filters leave {len(cells)} non-empty cells in "
                  f"column '{name}': TEST_TABLE tests one", path="TEST_TABLE / FILTRE")
    for keyword, reference in (("VALE_CALC_K", "NON_REGRESSION"),
                               ("VALE_REFE_K", str(args.get("REFERENCE", "NON_DEFINI")))):
        if keyword not in args:
            continue
        expected = str(args[keyword])
        equal = _same_text(cells[0], expected)
        shown = dict(where, value=str(cells[0]).rstrip(), expected=expected)
        record_comparisons(ctx, "TEST_TABLE", Extracted(int(equal), shown),
                           [Expectation(reference, (1,), 0.0, "ABSOLU",
                                        f"TEST_TABLE / {keyword}")], {})


# ----------------------------------------------------------------------------- helpers


