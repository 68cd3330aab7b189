"""Fields: CREA_CHAMP (OPERATION 'AFFE', 'ASSE', 'EXTR', 'R2C', 'C2R' of nodal
displacement fields).

Facts from the reference code's version 11 stable catalog (2013, ``cataSTA11``). The
reference's TYPE_CHAM list is every location (CART_, NOEU_, ELEM_, ELNO_, ELGA_) of
every physical quantity; here it is the locations of the common quantities. Ressort
creates NOEU_DEPL_R fields by OPERATION='AFFE', 'ASSE' (pieces of other fields),
'EXTR' (a field of a result) and 'C2R' (a part of a complex field), and NOEU_DEPL_C
fields by 'R2C' (a real field made complex) and 'ASSE' (COEF_C); the rest is valid and
not supported.
"""

from __future__ import annotations

from ressort.catalog.common import cells, criterion, everything, info, nodes, title, yes_no
from ressort.catalog.schema import (
    AU_MOINS_UN,
    COMPLEX,
    EXCLUS,
    FUNCTION_TYPES,
    INT,
    MANY,
    PRESENT_PRESENT,
    REAL,
    TEXT,
    UN_PARMI,
    AnyOf,
    Block,
    ByPrefix,
    Command,
    Eq,
    Factor,
    In,
    Present,
    Simple,
    StartsWith,
)

QUANTITIES = ("DEPL_R", "DEPL_C", "DEPL_F", "TEMP_R", "TEMP_F", "PRES_R", "PRES_C", "SIEF_R",
              "EPSI_R", "FORC_R", "FORC_F", "GEOM_R", "NEUT_R", "NEUT_F", "VARI_R", "VAR2_R",
              "HYDR_R", "SECH_R", "CORR_R", "IRRA_R", "FLUX_R", "ERRE_R", "ENER_R", "CART_R")
LOCATIONS = ("CART_", "NOEU_", "ELEM_", "ELNO_", "ELGA_")
FIELD_KINDS = tuple(location + quantity for location in LOCATIONS for quantity in QUANTITIES
                    if not (quantity == "VARI_R" and location in ("CART_", "NOEU_")))
OPERATIONS = ("AFFE", "ASSE", "EVAL", "EXTR", "DISC", "NORMALE", "R2C", "C2R", "COMB")
_DONE = ("AFFE", "ASSE", "EXTR", "R2C", "C2R")
_KINDS_DONE = ("NOEU_DEPL_R", "NOEU_DEPL_C")

CREA_CHAMP = Command(
    "CREA_CHAMP",
    Simple("TYPE_CHAM", TEXT, mandatory=True, into=FIELD_KINDS,
           unsupported={kind: "Ressort creates NOEU_DEPL_R and NOEU_DEPL_C fields only"
                        for kind in FIELD_KINDS if kind not in _KINDS_DONE},
           doc="location and quantity of the field"),
    Simple("NUME_DDL", "nume_ddl", doc="dof numbering to use"),
    Simple("CHAM_NO", "cham_no", doc="a field whose dof layout to use"),
    Block(AnyOf(Present("NUME_DDL"), Present("CHAM_NO"), StartsWith("TYPE_CHAM", "EL")),
          Simple("PROL_ZERO", TEXT, default="NON", into=("OUI", "NON"),
                 doc="dofs not assigned are 0")),
    Simple("OPTION", TEXT),
    Factor("AFFE_SP", Simple("CARA_ELEM", "cara_elem", mandatory=True),
           unsupported="sub-point fields are not supported"),
    Simple("OPERATION", TEXT, mandatory=True, into=OPERATIONS,
           unsupported={op: "Ressort creates fields by OPERATION='AFFE', 'ASSE', 'EXTR', "
                            "'R2C' or 'C2R'" for op in OPERATIONS if op not in _DONE}),
    Block(
        Eq("OPERATION", "AFFE"),
        Simple("MAILLAGE", "maillage"),
        Simple("MODELE", "modele"),
        Factor("AFFE",
               everything(), *cells(), *nodes(),
               Simple("NOM_CMP", TEXT, mandatory=True, max=MANY, doc="components, e.g. DX"),
               Simple("VALE", REAL, max=MANY, doc="one value per component"),
               Simple("VALE_I", INT, max=MANY, unsupported="integer fields are not supported"),
               Simple("VALE_C", COMPLEX, max=MANY,
                      unsupported="complex fields are not supported"),
               Simple("VALE_F", FUNCTION_TYPES, max=MANY,
                      unsupported="function fields are not supported"),
               status="o", max=MANY,
               rules=(AU_MOINS_UN("TOUT", "GROUP_MA", "MAILLE", "GROUP_NO", "NOEUD"),
                      UN_PARMI("VALE", "VALE_I", "VALE_C", "VALE_F")),
               doc="values per part of the mesh; later occurrences override earlier ones"),
        rules=(UN_PARMI("MAILLAGE", "MODELE"),)),
    Block(
        Eq("OPERATION", "ASSE"),
        Simple("MAILLAGE", "maillage"),
        Simple("MODELE", "modele"),
        Factor("ASSE",
               everything(), *cells(), *nodes(),
               Simple("CHAM_GD", "cham_no", mandatory=True, doc="the field to take values from"),
               Simple("NOM_CMP", TEXT, max=MANY, doc="only these components"),
               Simple("NOM_CMP_RESU", TEXT, max=MANY, doc="renamed to these"),
               yes_no("CUMUL", "NON", doc="add to the values of earlier occurrences"),
               Simple("COEF_R", REAL, default=1.0, doc="factor on the values taken"),
               Simple("COEF_C", COMPLEX, doc="complex factor on the values taken "
                                             "(NOEU_DEPL_C)"),
               status="o", max=MANY,
               rules=(AU_MOINS_UN("TOUT", "GROUP_MA", "GROUP_NO", "MAILLE", "NOEUD"),
                      PRESENT_PRESENT("NOM_CMP_RESU", "NOM_CMP")),
               doc="pieces of fields, in order: a later one overwrites (or adds, CUMUL)"),
        rules=(UN_PARMI("MAILLAGE", "MODELE"),)),
    Block(
        Eq("OPERATION", "EXTR"),
        Simple("RESULTAT", ("dyna_trans", "mode_meca"), doc="the result to take a field of"),
        Simple("NOM_CHAM", TEXT, doc="the field (DEPL, VITE, ACCE)"),
        Simple("NUME_ORDRE", INT), Simple("NUME_MODE", INT), Simple("INST", REAL),
        Simple("FREQ", REAL),
        Simple("TYPE_MAXI", TEXT, unsupported="extremum fields are not supported"),
        Simple("CHAM_GD", "cham_no", unsupported="extracting from a field is not supported"),
        Simple("TABLE", "table", unsupported="extracting from a table is not supported"),
        Simple("MAILLAGE", "maillage",
               unsupported="extracting the geometry of a mesh is not supported"),
        *criterion(),
        Simple("INTERPOL", TEXT, default="NON", into=("NON", "LIN"),
               unsupported={"LIN": "interpolating between orders is not supported"}),
        rules=(PRESENT_PRESENT("RESULTAT", "NOM_CHAM"),
               EXCLUS("NUME_ORDRE", "NUME_MODE", "INST", "FREQ"))),
    Block(Eq("OPERATION", "R2C"),
          Simple("CHAM_GD", "cham_no", mandatory=True, doc="the real field")),
    Block(Eq("OPERATION", "C2R"),
          Simple("CHAM_GD", "cham_no", mandatory=True, doc="the complex field"),
          Simple("PARTIE", TEXT, mandatory=True, into=("REEL", "IMAG", "MODULE", "PHASE"),
                 doc="the part kept (PHASE in degrees)")),
    Block(In("OPERATION", tuple(op for op in OPERATIONS if op not in _DONE)), open=True),
    info(),
    title(),
    result=ByPrefix("TYPE_CHAM", {"CART_": "carte", "NOEU_": "cham_no", "EL": "cham_elem"}),
    reuse="optional",
    rules=(EXCLUS("NUME_DDL", "CHAM_NO"),),
    doc="Create a nodal displacement field (cham_no): by assigning values (AFFE), from "
        "pieces of other fields (ASSE), as a field of a result (EXTR), or by turning a real "
        "field complex (R2C) and a complex one real (C2R).")

COMMANDS = (CREA_CHAMP,)
