"""Tables: CREA_TABLE, CALC_TABLE, IMPR_TABLE, TEST_TABLE.

Facts from the reference code's 2013 catalogs (crea_table, calc_table, impr_table,
test_table and its C_TEST_REFERENCE group) as restated in shared/spec/postpro.md §4, §5,
§12–§14: FILTRE with CRIT_COMP (default EQ), CRITERE RELATIF / PRECISION 1e-3 on reals;
TEST_TABLE with VALE_CALC / VALE_CALC_I / VALE_CALC_K, TOLE_MACHINE 1e-6, REFERENCE +
VALE_REFE and PRECISION 1e-3. VALE_CALC_K (a text cell) is tested for equality.
"""

from __future__ import annotations

from ressort.catalog.common import info, title
from ressort.catalog.schema import (
    INT,
    MANY,
    REAL,
    TABLE_TYPES,
    TEXT,
    UN_PARMI,
    Block,
    Command,
    Eq,
    Factor,
    In,
    Present,
    Simple,
)
from ressort.catalog.testing import REFERENCES

COMPARISONS = ("EQ", "LT", "GT", "NE", "LE", "GE", "VIDE", "NON_VIDE", "MAXI", "MAXI_ABS",
               "MINI", "MINI_ABS")


def table_filter() -> Factor:
    """FILTRE: keep the rows whose cell of NOM_PARA passes CRIT_COMP (in order)."""
    return Factor(
        "FILTRE",
        Simple("NOM_PARA", TEXT, mandatory=True, doc="the column"),
        Simple("CRIT_COMP", TEXT, default="EQ", into=COMPARISONS, doc="the comparison"),
        Block(In("CRIT_COMP", ("EQ", "NE", "GT", "LT", "GE", "LE")),
              Simple("VALE", REAL, max=MANY), Simple("VALE_I", INT, max=MANY),
              Simple("VALE_C", "C", max=MANY), Simple("VALE_K", TEXT, max=MANY),
              rules=(UN_PARMI("VALE", "VALE_I", "VALE_K", "VALE_C"),)),
        Block(In("CRIT_COMP", ("EQ", "NE")),
              Simple("CRITERE", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU")),
              Simple("PRECISION", REAL, default=1.0e-3)),
        max=MANY, doc="keep the rows that pass")


CREA_TABLE = Command(
    "CREA_TABLE",
    Simple("TYPE_TABLE", TEXT, default="TABLE", into=("TABLE",)),
    Factor("LISTE",
           Simple("PARA", TEXT, mandatory=True, doc="column name"),
           Simple("TYPE_K", TEXT, default="K8", into=("K8", "K16", "K24", "K32", "K80")),
           Simple("NUME_LIGN", INT, max=MANY, doc="rows where the values go (from 1)"),
           Simple("LISTE_I", INT, max=MANY), Simple("LISTE_R", REAL, max=MANY),
           Simple("LISTE_K", TEXT, max=MANY),
           max=MANY, rules=(UN_PARMI("LISTE_I", "LISTE_R", "LISTE_K"),),
           doc="one column per occurrence"),
    Factor("FONCTION",
           Simple("FONCTION", ("fonction", "fonction_c"), mandatory=True),
           Simple("PARA", TEXT, min=2, max=2, doc="names of the two columns"),
           doc="one row per point of a function"),
    title(),
    result="table",
    rules=(UN_PARMI("LISTE", "FONCTION"),),
    doc="A table from lists of values or from a function.")

CALC_TABLE = Command(
    "CALC_TABLE",
    Simple("TABLE", TABLE_TYPES, mandatory=True),
    Factor("ACTION",
           Simple("OPERATION", TEXT, mandatory=True,
                  into=("FILTRE", "COMB", "OPER", "EXTR", "RENOMME", "TRI", "AJOUT",
                        "SUPPRIME", "AJOUT_LIGNE", "AJOUT_COLONNE", "UNIQUE")),
           Block(Eq("OPERATION", "FILTRE"),
                 Simple("NOM_PARA", TEXT, mandatory=True),
                 Simple("CRIT_COMP", TEXT, default="EQ", into=COMPARISONS),
                 Simple("VALE", REAL, max=MANY), Simple("VALE_I", INT, max=MANY),
                 Simple("VALE_K", TEXT, max=MANY), Simple("VALE_C", "C", max=MANY),
                 Simple("CRITERE", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU")),
                 Simple("PRECISION", REAL, default=1.0e-3)),
           Block(Eq("OPERATION", "COMB"),
                 Simple("TABLE", TABLE_TYPES, mandatory=True, doc="the table to merge in"),
                 Simple("NOM_PARA", TEXT, max=MANY, doc="key columns"),
                 Simple("RESTREINT", TEXT, default="NON", into=("OUI", "NON"))),
           Block(Eq("OPERATION", "OPER"),
                 Simple("FORMULE", ("formule",), mandatory=True),
                 Simple("NOM_PARA", TEXT, mandatory=True, doc="the new column")),
           Block(Eq("OPERATION", "EXTR"), Simple("NOM_PARA", TEXT, mandatory=True, max=MANY)),
           Block(Eq("OPERATION", "RENOMME"),
                 Simple("NOM_PARA", TEXT, mandatory=True, min=2, max=2)),
           Block(Eq("OPERATION", "TRI"),
                 Simple("NOM_PARA", TEXT, mandatory=True, max=MANY),
                 Simple("ORDRE", TEXT, default="CROISSANT", into=("CROISSANT", "DECROISSANT"))),
           Block(In("OPERATION", ("AJOUT", "SUPPRIME", "AJOUT_LIGNE", "AJOUT_COLONNE",
                                  "UNIQUE")), open=True),
           status="o", max=MANY, doc="operations applied in order"),
    title(),
    info(),
    result="table",
    reuse="optional",
    doc="Filter, merge or extend a table (a FORMULE of its columns).")

IMPR_TABLE = Command(
    "IMPR_TABLE",
    Simple("TABLE", TABLE_TYPES, mandatory=True),
    Simple("FORMAT", TEXT, default="TABLEAU",
           into=("TABLEAU", "ASTER", "TABLEAU_CROISE", "AGRAF", "XMGRACE"),
           unsupported={f: "only FORMAT='TABLEAU' is written"
                        for f in ("ASTER", "TABLEAU_CROISE", "AGRAF", "XMGRACE")}),
    Block(Eq("FORMAT", "XMGRACE"), Simple("PILOTE", TEXT, default=""),
          Simple("UNITE", INT, default=29, val_min=10, val_max=90)),
    Block(In("FORMAT", ("TABLEAU", "ASTER", "TABLEAU_CROISE", "AGRAF")),
          Simple("UNITE", INT, default=8)),
    table_filter(),
    Factor("TRI",
           Simple("NOM_PARA", TEXT, mandatory=True, max=MANY),
           Simple("ORDRE", TEXT, default="CROISSANT", into=("CROISSANT", "DECROISSANT")),
           doc="sort the rows"),
    Simple("PAGINATION", TEXT, max=MANY),
    Simple("FORMAT_R", TEXT, default="E12.5", doc="Fortran format of the reals"),
    Simple("NOM_PARA", TEXT, max=MANY, doc="columns to print"),
    Simple("IMPR_FONCTION", TEXT, default="NON", into=("OUI", "NON")),
    Block(Eq("FORMAT", "TABLEAU"),
          Simple("SEPARATEUR", TEXT, default=" "), Simple("COMMENTAIRE", TEXT, default="#"),
          Simple("DEBUT_LIGNE", TEXT, default=""), Simple("FIN_LIGNE", TEXT, default="\n")),
    Block(Eq("FORMAT", "XMGRACE"), open=True),
    title(),
    info(),
    kind="procedure",
    doc="Print a table (filtered, sorted, some columns) as text.")

TEST_TABLE = Command(
    "TEST_TABLE",
    Simple("TABLE", TABLE_TYPES, mandatory=True),
    Simple("NOM_PARA", TEXT, mandatory=True, doc="the tested column"),
    table_filter(),
    Simple("TYPE_TEST", TEXT, into=("SOMM_ABS", "SOMM", "MAX", "MIN"),
           doc="test a sum or extremum of the column"),
    Simple("VALE_CALC", REAL, max=MANY, doc="value computed by the reference code"),
    Simple("VALE_CALC_I", INT, max=MANY, doc="integer value computed by the reference code"),
    Simple("VALE_CALC_K", TEXT, doc="text value of the cell"),
    Simple("VALE_CALC_C", "C", max=MANY, unsupported="complex table cells are not tested"),
    Simple("TOLE_MACHINE", REAL, default=1.0e-6, doc="tolerance of VALE_CALC"),
    Simple("ORDRE_GRANDEUR", REAL, val_min=0.0,
           doc="scale of a zero VALE_CALC: the test becomes absolute with TOLE_MACHINE "
               "times this (2014 and later)"),
    Simple("VALE_CALC_ZERO", TEXT, default="TESTE", into=("TESTE", "SKIP"),
           doc="Ressort's own: 'SKIP' reports a zero VALE_CALC SKIP (the test-zero-skip "
               "dialect rule writes it for decks of 2014 and later)"),
    Simple("CRITERE", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU")),
    Simple("VALE_ABS", TEXT, default="NON", into=("OUI", "NON")),
    Simple("LEGENDE", TEXT, doc="free label of the test"),
    Simple("REFERENCE", TEXT, into=REFERENCES, doc="where VALE_REFE comes from"),
    Block(Present("REFERENCE"), Simple("VALE_REFE", REAL, max=MANY),
          Simple("VALE_REFE_I", INT, max=MANY), Simple("VALE_REFE_K", TEXT),
          Simple("PRECISION", REAL, default=1.0e-3, doc="tolerance of VALE_REFE"),
          rules=(UN_PARMI("VALE_REFE", "VALE_REFE_I", "VALE_REFE_K"),)),
    info(),
    kind="procedure",
    rules=(UN_PARMI("VALE_CALC", "VALE_CALC_I", "VALE_CALC_K", "VALE_CALC_C"),),
    doc="Compare one cell (or a sum/extremum of a column) of a table with expected values.")

COMMANDS = (CREA_TABLE, CALC_TABLE, IMPR_TABLE, TEST_TABLE)


# ----------------------------------------------------------------------------- static checks

def columns_made(command: str, bound: dict) -> dict[str, str] | None:
    """The columns a CREA_TABLE call makes, when its arguments tell them."""
    if command != "CREA_TABLE":
        return None
    columns: dict[str, str] = {}
    for occurrence in bound.get("LISTE") or []:
        if not isinstance(occurrence, dict) or not isinstance(occurrence.get("PARA"), str):
            return None
        kind = ("I" if "LISTE_I" in occurrence else "R" if "LISTE_R" in occurrence
                else str(occurrence.get("TYPE_K", "K8")))
        columns[occurrence["PARA"]] = kind
    for occurrence in bound.get("FONCTION") or []:
        names = occurrence.get("PARA") if isinstance(occurrence, dict) else None
        function = occurrence.get("FONCTION") if isinstance(occurrence, dict) else None
        if (not isinstance(names, tuple) or len(names) != 2
                or getattr(function, "type_name", None) != "fonction"):
            return None
        columns.update({str(names[0]): "R", str(names[1]): "R"})
    return columns or None


def _known_columns(origin: str | None, made: dict[str, dict[str, str]]
                   ) -> tuple[dict[str, str], bool] | None:
    """Column types of a table whose producer fixes them, and whether that list is
    complete (None: not known statically)."""
    from ressort.base.concepts import IMPACT_COLUMNS, INFO_FONCTION_COLUMNS, USURE_COLUMNS

    if origin in made:
        return made[origin], True
    producer = (origin or "").split(" at line ")[0]
    if producer == "POST_DYNA_MODA_T":
        return {**USURE_COLUMNS, "INTITU": "K8", **IMPACT_COLUMNS}, True
    if producer == "INFO_FONCTION":  # MAX adds columns named after the function
        return dict(INFO_FONCTION_COLUMNS), False
    return None


_FILTER_KINDS = {"VALE": ("I", "R"), "VALE_I": ("I", "R"), "VALE_K": ("K",), "VALE_C": ("C",)}
_TESTED_KINDS = {"VALE_CALC": ("R",), "VALE_CALC_I": ("I",), "VALE_CALC_K": ("K",)}


def column_problems(command: str, bound: dict, made: dict[str, dict[str, str]] | None = None
                    ) -> list[tuple[str, str, str, str]]:
    """(code, message, keyword, hint) for column names and value types the catalog can
    check before the run: tables made by POST_DYNA_MODA_T and INFO_FONCTION have fixed,
    typed columns, and so do those of a CREA_TABLE whose arguments name them (``made``:
    origin of the CREA_TABLE call → its columns)."""
    if command not in ("TEST_TABLE", "IMPR_TABLE", "RECU_FONCTION"):
        return []
    table = bound.get("TABLE")
    known = _known_columns(getattr(table, "origin", None), made or {})
    if known is None:
        return []
    columns, complete = known
    name = getattr(table, "name", "?")
    problems = []

    def words(kind: str) -> str:
        return {"I": "integers", "R": "reals", "C": "complex numbers"}.get(kind, "texts")

    def check_column(column, keyword) -> str | None:
        if not isinstance(column, str):
            return None
        kind = columns.get(column)
        if kind is None and complete:
            problems.append(("E-TABLE-COLUMN", f"table {name} has no column '{column}'",
                             keyword, f"its columns: {', '.join(columns)}"))
        return kind

    filters = bound.get("FILTRE") or []
    for occurrence in filters if isinstance(filters, list) else []:
        if not isinstance(occurrence, dict):
            continue
        kind = check_column(occurrence.get("NOM_PARA"), "FILTRE")
        if kind is None:
            continue
        for keyword, accepts in _FILTER_KINDS.items():
            if keyword in occurrence and not any(kind.startswith(a) for a in accepts):
                problems.append(("E-TABLE-TYPE", f"FILTRE on '{occurrence['NOM_PARA']}' gives "
                                 f"{keyword}, but the column holds {words(kind)}", "FILTRE",
                                 "use VALE_K for texts, VALE or VALE_I for numbers"))
    if command == "TEST_TABLE":
        kind = check_column(bound.get("NOM_PARA"), "NOM_PARA")
        if kind is not None and bound.get("TYPE_TEST") is None:
            for keyword, accepts in _TESTED_KINDS.items():
                if keyword in bound and not any(kind.startswith(a) for a in accepts):
                    right = {"R": "VALE_CALC", "I": "VALE_CALC_I"}.get(kind, "VALE_CALC_K")
                    problems.append(("E-TABLE-TYPE", f"column '{bound['NOM_PARA']}' of {name} "
                                     f"holds {words(kind)}: {keyword} cannot test it",
                                     keyword, f"use {right}"))
    if command == "RECU_FONCTION":
        for keyword in ("PARA_X", "PARA_Y"):
            kind = check_column(bound.get(keyword), keyword)
            if kind is not None and kind not in ("I", "R"):
                problems.append(("E-TABLE-TYPE", f"column '{bound[keyword]}' holds texts: it "
                                 "cannot be an abscissa or an ordinate", keyword,
                                 "choose a numeric column"))
    return problems
