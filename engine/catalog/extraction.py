"""Tables drawn from results: RECU_TABLE, POST_RELEVE_T (OPERATION='EXTRACTION').

Facts from the reference code's 2013 catalogs (recu_table, post_releve_t) as restated
in longtail_commands.md §15–16. Ressort reads the parameters of a mode_meca or a
dyna_trans (RECU_TABLE NOM_PARA) and extracts nodal values of a dyna_trans
(POST_RELEVE_T); the other operations are valid and refused.
"""

from __future__ import annotations

from ressort.catalog.common import cells, criterion, info, nodes, title
from ressort.catalog.schema import (
    ANY_CONCEPT,
    EXCLUS,
    INT,
    MANY,
    REAL,
    TEXT,
    UN_PARMI,
    Command,
    Factor,
    Simple,
)

RECU_TABLE = Command(
    "RECU_TABLE",
    Simple("CO", ANY_CONCEPT, mandatory=True, doc="the concept to read"),
    Simple("NOM_TABLE", TEXT, unsupported="Ressort's concepts carry no internal tables"),
    Simple("NOM_PARA", TEXT, max=MANY, doc="parameters of the result, one column each"),
    title(),
    result="table",
    rules=(UN_PARMI("NOM_TABLE", "NOM_PARA"),),
    doc="A table of the parameters of a result (one row per stored order, NUME_ORDRE first).")

_OPERATIONS = ("EXTRACTION", "MOYENNE", "MOYENNE_ARITH", "EXTREMA")

POST_RELEVE_T = Command(
    "POST_RELEVE_T",
    Factor(
        "ACTION",
        Simple("OPERATION", TEXT, mandatory=True, into=_OPERATIONS,
               unsupported={op: "Ressort extracts values (OPERATION='EXTRACTION') only"
                            for op in _OPERATIONS if op != "EXTRACTION"}),
        Simple("INTITULE", TEXT, mandatory=True, doc="a label, the table's first column"),
        Simple("RESULTAT", ("dyna_trans",), doc="the result"),
        Simple("CHAM_GD", "cham_no", doc="or a nodal field"),
        Simple("NOM_CHAM", TEXT, doc="the field of RESULTAT"),
        Simple("TOUT", TEXT, into=("OUI",), doc="every node"),
        *nodes(), *cells(),
        Simple("NOM_CMP", TEXT, max=MANY, doc="components, one column each"),
        Simple("TOUT_CMP", TEXT, into=("OUI",), doc="every component"),
        Simple("TOUT_ORDRE", TEXT, into=("OUI",), doc="every order (default)"),
        Simple("NUME_ORDRE", INT, max=MANY), Simple("LIST_ORDRE", "listis"),
        Simple("INST", REAL, max=MANY), Simple("LIST_INST", "listr8"),
        *criterion(),
        Simple("RESULTANTE", TEXT, max=MANY, unsupported="resultants are not supported"),
        Simple("MOMENT", TEXT, max=MANY, unsupported="moments are not supported"),
        Simple("REPERE", TEXT, default="GLOBAL", into=("GLOBAL", "LOCAL", "POLAIRE",
                                                       "UTILISATEUR", "CYLINDRIQUE"),
               unsupported={r: "values are given in the global frame"
                            for r in ("LOCAL", "POLAIRE", "UTILISATEUR", "CYLINDRIQUE")}),
        Simple("FORMAT_C", TEXT, default="MODULE", into=("MODULE", "REEL", "IMAG")),
        Simple("CHEMIN", ANY_CONCEPT, unsupported="paths are not supported"),
        Simple("INVARIANT", TEXT, into=("OUI",), unsupported="invariants are not supported"),
        Simple("ELEM_PRINCIPAUX", TEXT, into=("OUI",),
               unsupported="principal values are not supported"),
        Simple("TRAC_NOR", TEXT, into=("OUI",), unsupported="tractions are not supported"),
        Simple("TRAC_DIR", TEXT, into=("OUI",), unsupported="tractions are not supported"),
        max=MANY, status="o",
        rules=(UN_PARMI("RESULTAT", "CHAM_GD"),
               UN_PARMI("TOUT", "NOEUD", "GROUP_NO", "MAILLE", "GROUP_MA", "CHEMIN"),
               UN_PARMI("NOM_CMP", "TOUT_CMP", "RESULTANTE", "INVARIANT", "ELEM_PRINCIPAUX",
                        "TRAC_NOR", "TRAC_DIR"),
               EXCLUS("TOUT_ORDRE", "NUME_ORDRE", "LIST_ORDRE", "INST", "LIST_INST")),
        doc="one extraction each; their rows follow one another in the table"),
    title(),
    info(),
    result="table",
    doc="A table of nodal values of a result: per order and node, the components asked for.")

COMMANDS = (RECU_TABLE, POST_RELEVE_T)
