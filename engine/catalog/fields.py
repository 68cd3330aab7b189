"""Fields: CREA_CHAMP (OPERATION='AFFE' of a NOEU_DEPL_R field).

Facts from the reference code's version 11 stable catalog (2013, ``cataSTA11``). The
reference's TYPE_CHAM list is every location (CART_, NOEU_, ELEM_, ELNO_, ELGA_) of
every physical quantity; here it is the locations of the common quantities. Ressort
creates NOEU_DEPL_R fields by OPERATION='AFFE'; the rest is valid and not supported.
"""

from __future__ import annotations

from ressort.catalog.common import cells, everything, info, nodes, title
from ressort.catalog.schema import (
    AU_MOINS_UN,
    COMPLEX,
    EXCLUS,
    FUNCTION_TYPES,
    INT,
    MANY,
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

CREA_CHAMP = Command(
    "CREA_CHAMP",
    Simple("TYPE_CHAM", TEXT, mandatory=True, into=FIELD_KINDS,
           unsupported={kind: "Ressort creates NOEU_DEPL_R fields only"
                        for kind in FIELD_KINDS if kind != "NOEU_DEPL_R"},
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
           unsupported={op: "Ressort creates fields by OPERATION='AFFE' only"
                        for op in OPERATIONS if op != "AFFE"}),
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
    Block(In("OPERATION", tuple(op for op in OPERATIONS if op != "AFFE")), open=True),
    info(),
    title(),
    result=ByPrefix("TYPE_CHAM", {"CART_": "carte", "NOEU_": "cham_no", "EL": "cham_elem"}),
    reuse="optional",
    rules=(EXCLUS("NUME_DDL", "CHAM_NO"),),
    doc="Create a field; here a nodal displacement field (cham_no) by assigning values.")

COMMANDS = (CREA_CHAMP,)
