"""Fields carried from one mesh to another: PROJ_CHAMP.

Facts from the reference code's 2013 catalog (proj_champ) as restated in
longtail_commands.md §10: RESULTAT or CHAM_GD; MAILLAGE_1/MODELE_1 (source),
MAILLAGE_2/MODELE_2 (target); METHODE AUTO (default), COLLOCATION, NUAGE_DEG_0/1,
ECLA_PG, SOUS_POINT; VIS_A_VIS pairs of source cells and target nodes; the orders of a
result; NUME_DDL (the numbering of the projected fields). Ressort projects nodal fields
by collocation on segment and point cells; the rest is valid and refused.
"""

from __future__ import annotations

from ressort.catalog.common import criterion, info, title
from ressort.catalog.schema import (
    CELL,
    CELL_GROUP,
    EXCLUS,
    INT,
    MANY,
    NODE,
    NODE_GROUP,
    REAL,
    TEXT,
    UN_PARMI,
    ByType,
    Command,
    Factor,
    Simple,
)

_METHODS = ("AUTO", "COLLOCATION", "NUAGE_DEG_0", "NUAGE_DEG_1", "ECLA_PG", "SOUS_POINT")

PROJ_CHAMP = Command(
    "PROJ_CHAMP",
    Simple("METHODE", TEXT, default="AUTO", into=_METHODS,
           unsupported={m: "Ressort projects by collocation (AUTO, COLLOCATION) only"
                        for m in _METHODS if m not in ("AUTO", "COLLOCATION")}),
    Simple("RESULTAT", ("dyna_trans",), doc="the result to project"),
    Simple("CHAM_GD", "cham_no", doc="or one nodal field"),
    Simple("MAILLAGE_1", ("maillage", "squelette"), doc="source mesh (default: the field's)"),
    Simple("MODELE_1", "modele", doc="source model (its mesh)"),
    Simple("MAILLAGE_2", "maillage", doc="target mesh"),
    Simple("MODELE_2", "modele", doc="target model"),
    Simple("NUME_DDL", "nume_ddl", doc="numbering of the projected fields"),
    Simple("CHAM_NO_REFE", "cham_no", doc="a field whose numbering to use"),
    Simple("TOUT_CHAM", TEXT, into=("OUI",), doc="every field (default)"),
    Simple("NOM_CHAM", TEXT, max=MANY, doc="these fields"),
    Simple("TOUT_ORDRE", TEXT, into=("OUI",), doc="every order (default)"),
    Simple("NUME_ORDRE", INT, max=MANY), Simple("LIST_ORDRE", "listis"),
    Simple("INST", REAL, max=MANY), Simple("LIST_INST", "listr8"),
    Simple("FREQ", REAL, max=MANY, unsupported="harmonic results are not supported"),
    *criterion(),
    Simple("DISTANCE_MAX", REAL, doc="farther target nodes get no value"),
    Simple("ALARME", TEXT, default="OUI", into=("OUI", "NON")),
    Simple("TYPE_CHAM", TEXT, into=("NOEU",)),
    Simple("PROL_ZERO", TEXT, default="NON", into=("OUI", "NON")),
    Simple("PROJECTION", TEXT, default="OUI", into=("OUI", "NON")),
    Factor("VIS_A_VIS",
           Simple("TOUT_1", TEXT, into=("OUI",)),
           Simple("GROUP_MA_1", CELL_GROUP, max=MANY), Simple("MAILLE_1", CELL, max=MANY),
           Simple("TOUT_2", TEXT, into=("OUI",)),
           Simple("GROUP_MA_2", CELL_GROUP, max=MANY), Simple("MAILLE_2", CELL, max=MANY),
           Simple("GROUP_NO_2", NODE_GROUP, max=MANY), Simple("NOEUD_2", NODE, max=MANY),
           Simple("CAS_FIGURE", TEXT, into=("2D", "3D", "2.5D", "1.5D")),
           max=MANY,
           rules=(UN_PARMI("TOUT_1", "GROUP_MA_1", "MAILLE_1"),
                  UN_PARMI("TOUT_2", "GROUP_MA_2", "MAILLE_2", "GROUP_NO_2", "NOEUD_2")),
           doc="which source cells give the values of which target nodes (default: all)"),
    title(),
    info(),
    result=ByType("RESULTAT", {"dyna_trans": "dyna_trans"}, otherwise="cham_no"),
    rules=(UN_PARMI("RESULTAT", "CHAM_GD"), UN_PARMI("MAILLAGE_2", "MODELE_2"),
           EXCLUS("MAILLAGE_1", "MODELE_1"), EXCLUS("NUME_DDL", "CHAM_NO_REFE"),
           EXCLUS("TOUT_CHAM", "NOM_CHAM"),
           EXCLUS("TOUT_ORDRE", "NUME_ORDRE", "LIST_ORDRE", "INST", "LIST_INST", "FREQ")),
    doc="Nodal fields of a result (or one field) carried onto another mesh by collocation: "
        "a target node takes the values interpolated in the source cell it lies on.")

COMMANDS = (PROJ_CHAMP,)
