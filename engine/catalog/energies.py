"""Energies of a transient: POST_ELEM (ENER_CIN, ENER_POT).

Facts from the reference code's 2013 catalog (post_elem): one factor keyword per
quantity (any number of occurrences, each TOUT / GROUP_MA / MAILLE), MODELE,
CHAM_MATER, CARA_ELEM, the result and its orders. Ressort computes the kinetic and
potential energies; the other quantities are valid and refused.
"""

from __future__ import annotations

from ressort.catalog.common import criterion, title
from ressort.catalog.schema import (
    CELL,
    CELL_GROUP,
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

_ENERGY_PART = (Simple("TOUT", TEXT, into=("OUI",), doc="the whole model"),
                Simple("GROUP_MA", CELL_GROUP, max=MANY, doc="cell groups"),
                Simple("MAILLE", CELL, max=MANY, doc="cells"))
_POST_ELEM_OTHERS = ("MASS_INER", "TRAV_EXT", "WEIBULL", "RICE_TRACEY", "INDIC_ENER",
                     "INDIC_SEUIL", "CHAR_LIMITE", "CARA_GEOM", "CARA_POUTRE", "AIRE_INTERNE",
                     "ENER_ELAS", "ENER_TOTALE", "INTEGRALE", "NORME", "VOLUMOGRAMME",
                     "MINMAX", "ENER_DISS")

POST_ELEM = Command(
    "POST_ELEM",
    Factor("ENER_CIN", *_ENERGY_PART,
           Simple("OPTION", TEXT, default="MASS_MECA", into=("MASS_MECA", "MASS_MECA_DIAG")),
           max=MANY, rules=(UN_PARMI("TOUT", "GROUP_MA", "MAILLE"),),
           doc="kinetic energy ½ vᵀ M v, per order"),
    Factor("ENER_POT", *_ENERGY_PART, max=MANY, rules=(UN_PARMI("TOUT", "GROUP_MA", "MAILLE"),),
           doc="potential (strain) energy ½ uᵀ K u, per order"),
    *(Factor(name, open=True, unsupported=f"POST_ELEM {name} is not supported: Ressort "
             "computes ENER_CIN and ENER_POT") for name in _POST_ELEM_OTHERS),
    Simple("MODELE", "modele", mandatory=True, doc="the model"),
    Simple("CHAM_MATER", "cham_mater", doc="the materials (beams)"),
    Simple("CARA_ELEM", "cara_elem", doc="the element characteristics"),
    Simple("CHARGE", ("char_meca",), max=MANY, doc="loads (no effect on the energies)"),
    Simple("RESULTAT", ("dyna_trans",), doc="the transient whose energies to compute"),
    Simple("CHAM_GD", "cham_no", unsupported="energies of a single field are not supported"),
    Simple("MODE_FOURIER", INT, default=0),
    Simple("INST", REAL, max=MANY, doc="instants"),
    Simple("LIST_INST", "listr8", doc="instants as a list"),
    Simple("TOUT_ORDRE", TEXT, into=("OUI",), doc="every order (default)"),
    Simple("NUME_ORDRE", INT, max=MANY, doc="order numbers"),
    Simple("LIST_ORDRE", "listis", doc="order numbers as a list"),
    *criterion(),
    title(),
    result="table",
    rules=(UN_PARMI("ENER_CIN", "ENER_POT", *_POST_ELEM_OTHERS),
           EXCLUS("TOUT_ORDRE", "NUME_ORDRE", "LIST_ORDRE", "INST", "LIST_INST")),
    doc="Energies of a transient per order (a table: NUME_ORDRE, INST, LIEU, ENTITE, "
        "TOTALE, POUR_CENT).")

COMMANDS = (POST_ELEM,)
