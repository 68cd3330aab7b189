"""Fields computed on the elements of a result: CALC_CHAMP.

Facts from the reference code's 2013 catalog (calc_champ) as restated in
longtail_commands.md §13: RESULTAT, MODELE, CHAM_MATER, CARA_ELEM, the orders, EXCIT,
and one keyword per family of options (CONTRAINTE, DEFORMATION, ENERGIE, CRITERES,
VARI_INTERNE, FORCE...). Ressort computes SIPM_ELNO (extreme axial stresses of beams);
the rest is valid and refused.
"""

from __future__ import annotations

from ressort.catalog.common import criterion, info, title
from ressort.catalog.schema import (
    CELL,
    CELL_GROUP,
    EXCLUS,
    INT,
    MANY,
    REAL,
    TEXT,
    ByType,
    Command,
    Factor,
    Simple,
)

_STRESSES = ("SIPM_ELNO", "EFGE_ELNO", "EFGE_NOEU", "SIPO_ELNO", "SIPO_NOEU", "SIEF_ELNO",
             "SIEF_NOEU", "SIGM_ELNO", "SIGM_NOEU", "SIGM_ELGA", "SIEQ_ELNO", "SIEQ_NOEU")
_OTHER_FAMILIES = ("DEFORMATION", "ENERGIE", "CRITERES", "VARI_INTERNE", "HYDRAULIQUE",
                   "THERMIQUE", "ACOUSTIQUE", "FORCE", "ERREUR", "PROPRIETES")

CALC_CHAMP = Command(
    "CALC_CHAMP",
    Simple("RESULTAT", ("dyna_trans",), mandatory=True, doc="the result"),
    Simple("MODELE", "modele", doc="the model (default: the result's)"),
    Simple("CHAM_MATER", "cham_mater", doc="the materials"),
    Simple("CARA_ELEM", "cara_elem", doc="the element characteristics"),
    Simple("CONTRAINTE", TEXT, max=MANY, into=_STRESSES,
           unsupported={o: "Ressort computes SIPM_ELNO only" for o in _STRESSES
                        if o != "SIPM_ELNO"},
           doc="stress options"),
    *(Simple(name, TEXT, max=MANY, unsupported=f"CALC_CHAMP {name} is not supported: "
             "Ressort computes CONTRAINTE='SIPM_ELNO'") for name in _OTHER_FAMILIES),
    Factor("EXCIT", open=True, unsupported="loads on the elements are not supported "
                                            "(the decks' beams carry none)"),
    Simple("TOUT_ORDRE", TEXT, into=("OUI",), doc="every order (default)"),
    Simple("NUME_ORDRE", INT, max=MANY), Simple("LIST_ORDRE", "listis"),
    Simple("INST", REAL, max=MANY), Simple("LIST_INST", "listr8"),
    *criterion(),
    Simple("TOUT", TEXT, into=("OUI",)),
    Simple("GROUP_MA", CELL_GROUP, max=MANY, unsupported="Ressort computes on every element"),
    Simple("MAILLE", CELL, max=MANY, unsupported="Ressort computes on every element"),
    title(),
    info(),
    result=ByType("RESULTAT", {"dyna_trans": "dyna_trans"}),
    reuse="optional",
    rules=(EXCLUS("TOUT_ORDRE", "NUME_ORDRE", "LIST_ORDRE", "INST", "LIST_INST"),),
    doc="A copy of a result with fields computed on its elements: SIPM_ELNO, the extreme "
        "axial stresses of beams at each cell node, with the inertia of the ACCE field.")

COMMANDS = (CALC_CHAMP,)
