"""Printing: IMPR_RESU, IMPR_FONCTION, IMPR_TABLE, IMPR_CO.

Facts from the reference code's catapy catalogs (IMPR_RESU 2013, IMPR_FONCTION 2004,
IMPR_TABLE, keywords of its version 10–11 era). Ressort writes FORMAT='MED' (HDF5, read
by ParaView and Salome), 'GMSH' (Gmsh's MSH 2.2), 'IDEAS' (the nodal fields of a
universal file) and 'RESULTAT' (text) for IMPR_RESU,
and tables of values for IMPR_FONCTION / IMPR_TABLE (FORMAT='TABLEAU'); the other
formats are valid and reported as not supported.
"""

from __future__ import annotations

from ressort.catalog.common import cells, criterion, everything, info, ne, nodes, yes_no
from ressort.catalog.schema import (
    ANY_CONCEPT,
    AU_MOINS_UN,
    EXCLUS,
    FIELD_TYPES,
    INT,
    MANY,
    REAL,
    RESULT_TYPES,
    TEXT,
    UN_PARMI,
    All,
    AnyOf,
    Block,
    Command,
    Eq,
    Factor,
    In,
    Present,
    Simple,
    TypeIs,
)

_FORMAT = "this file format is not supported by Ressort"
_PILOTS = ("", "POSTSCRIPT", "EPS", "MIF", "SVG", "PNM", "PNG", "JPEG", "PDF", "INTERACTIF")

_FIELD_OR_RESULT = AnyOf(Present("CHAM_GD"), Present("RESULTAT"))

IMPR_RESU = Command(
    "IMPR_RESU",
    Simple("FORMAT", TEXT, default="RESULTAT",
           into=("RESULTAT", "IDEAS", "ASTER", "CASTEM", "MED", "GMSH"),
           unsupported={f: _FORMAT for f in ("ASTER", "CASTEM")},
           doc="MED (HDF5), GMSH (Gmsh MSH 2.2), IDEAS (universal file: nodal fields "
               "as dataset 55) or RESULTAT (text)"),
    Simple("PROC0", TEXT, default="OUI", into=("OUI", "NON"),
           doc="print from the first process only (since 2016-08-29); no effect: "
               "Ressort runs one process"),
    Block(ne("FORMAT", "MED"), Simple("MODELE", "modele")),
    Block(Eq("FORMAT", "RESULTAT"), Simple("UNITE", INT, default=8)),
    Block(Eq("FORMAT", "IDEAS"), Simple("UNITE", INT, default=30),
          Simple("VERSION", INT, default=5, into=(4, 5))),
    Block(Eq("FORMAT", "ASTER"), Simple("UNITE", INT, default=26)),
    Block(Eq("FORMAT", "CASTEM"), Simple("UNITE", INT, default=37),
          Simple("NIVE_GIBI", INT, default=10, into=(3, 10))),
    Block(Eq("FORMAT", "MED"), Simple("UNITE", INT, default=80)),
    Block(Eq("FORMAT", "GMSH"), Simple("UNITE", INT, default=37),
          Simple("VERSION", REAL, default=1.2, into=(1.0, 1.2))),
    Factor("CONCEPT", max=MANY, open=True,
           unsupported="printing input data fields (CONCEPT) is not supported"),
    Factor(
        "RESU",
        Simple("MAILLAGE", ("maillage", "squelette")),
        Simple("CARA_ELEM", "cara_elem"),
        Simple("CHAM_GD", FIELD_TYPES),
        Simple("RESULTAT", RESULT_TYPES),
        Block(Eq("FORMAT", "MED"), yes_no("INFO_MAILLAGE", "NON")),
        Block(Present("RESULTAT"),
              Simple("TOUT_CHAM", TEXT, into=("OUI", "NON")),
              Simple("NOM_CHAM", TEXT, max=MANY),
              Simple("TOUT_ORDRE", TEXT, into=("OUI",)),
              Simple("NUME_ORDRE", INT, max=MANY), Simple("NUME_MODE", INT, max=MANY),
              Simple("LIST_ORDRE", "listis"), Simple("NOEUD_CMP", TEXT, max=MANY),
              Simple("NOM_CAS", TEXT, max=MANY), Simple("ANGLE", REAL, max=MANY),
              Simple("FREQ", REAL, max=MANY), Simple("LIST_FREQ", "listr8"),
              Simple("INST", REAL, max=MANY), Simple("LIST_INST", "listr8"),
              Block(AnyOf(*[Present(k) for k in ("ANGLE", "FREQ", "LIST_FREQ", "INST",
                                                 "LIST_INST")]),
                    *criterion()),
              rules=(EXCLUS("TOUT_CHAM", "NOM_CHAM"),
                     EXCLUS("TOUT_ORDRE", "NUME_ORDRE", "INST", "FREQ", "NUME_MODE",
                            "NOEUD_CMP", "LIST_INST", "LIST_FREQ", "LIST_ORDRE", "NOM_CAS",
                            "ANGLE"))),
        Block(All(Present("RESULTAT"), Eq("FORMAT", "MED")), Simple("NOM_PARA", TEXT)),
        Block(All(Present("RESULTAT"), Eq("FORMAT", "RESULTAT")),
              Simple("TOUT_PARA", TEXT, into=("OUI", "NON")),
              Simple("NOM_PARA", TEXT, max=MANY),
              Simple("FORM_TABL", TEXT, default="NON", into=("OUI", "NON", "EXCEL")),
              rules=(EXCLUS("TOUT_PARA", "NOM_PARA"),)),
        Block(All(_FIELD_OR_RESULT, In("FORMAT", ("CASTEM", "RESULTAT", "IDEAS", "MED",
                                                  "GMSH"))),
              Simple("TOUT_CMP", TEXT, into=("OUI",)), Simple("NOM_CMP", TEXT, max=MANY),
              rules=(EXCLUS("TOUT_CMP", "NOM_CMP"),)),
        Block(All(_FIELD_OR_RESULT, Eq("FORMAT", "MED")),
              Simple("NOM_CHAM_MED", TEXT, max=MANY), Simple("NOM_RESU_MED", TEXT),
              rules=(EXCLUS("NOM_CHAM_MED", "NOM_RESU_MED"),)),
        Block(All(_FIELD_OR_RESULT, In("FORMAT", ("RESULTAT", "IDEAS", "MED"))),
              everything(), *nodes(), *cells()),
        Block(Eq("FORMAT", "RESULTAT"),
              Simple("VALE_MAX", TEXT, into=("OUI",)), Simple("VALE_MIN", TEXT, into=("OUI",)),
              Simple("BORNE_SUP", REAL), Simple("BORNE_INF", REAL),
              yes_no("IMPR_COOR", "NON")),
        Block(In("FORMAT", ("RESULTAT", "ASTER")), Simple("FORMAT_R", TEXT, default="1PE21.14")),
        Block(Eq("FORMAT", "GMSH"),
              Simple("TYPE_CHAM", TEXT, default="SCALAIRE",
                     into=("SCALAIRE", "VECT_2D", "VECT_3D", "TENS_2D", "TENS_3D"),
                     unsupported={t: "tensor views are not supported" for t in
                                  ("TENS_2D", "TENS_3D")},
                     doc="SCALAIRE: a view per component; VECT_2D/VECT_3D: the components "
                         "NOM_CMP (default DX, DY[, DZ]) as one vector")),
        Simple("SOUS_TITRE", TEXT, max=MANY),
        max=MANY,
        rules=(AU_MOINS_UN("CHAM_GD", "RESULTAT", "MAILLAGE"), EXCLUS("CHAM_GD", "RESULTAT")),
        doc="what to print"),
    info(),
    kind="procedure",
    rules=(AU_MOINS_UN("CONCEPT", "RESU"),),
    doc="Write a mesh and/or results to a file (MED for ParaView/Salome, or text).")

IMPR_FONCTION = Command(
    "IMPR_FONCTION",
    Simple("FORMAT", TEXT, default="TABLEAU", into=("TABLEAU", "AGRAF", "XMGRACE"),
           unsupported={"AGRAF": _FORMAT}),
    Block(Eq("FORMAT", "XMGRACE"),
          Simple("PILOTE", TEXT, default="", into=_PILOTS),
          Simple("UNITE", INT, default=29, val_min=10, val_max=90)),
    Block(ne("FORMAT", "XMGRACE"), Simple("UNITE", INT, default=8, val_min=6, val_max=90)),
    Factor("COURBE",
           Simple("FONCTION", ("fonction", "formule", "fonction_c", "nappe")),
           Simple("LIST_RESU", "listr8"),
           Simple("FONC_X", ("fonction", "formule")),
           Block(Present("FONCTION"), Simple("LIST_PARA", "listr8")),
           Block(TypeIs("FONCTION", ("fonction_c",)),
                 Simple("PARTIE", TEXT, into=("REEL", "IMAG"))),
           Block(Present("LIST_RESU"), Simple("LIST_PARA", "listr8", mandatory=True)),
           Block(Present("FONC_X"), Simple("FONC_Y", ("fonction", "formule"), mandatory=True),
                 Simple("LIST_PARA", "listr8")),
           Simple("LEGENDE", TEXT), Simple("STYLE", INT, val_min=0),
           Simple("COULEUR", INT, val_min=0), Simple("MARQUEUR", INT, val_min=0),
           Simple("FREQ_MARQUEUR", INT, default=0),
           status="o", max=MANY, rules=(UN_PARMI("FONCTION", "LIST_RESU", "FONC_X"),),
           doc="the curves to print"),
    Block(Eq("FORMAT", "TABLEAU"),
          Simple("TITRE", TEXT), Simple("SOUS_TITRE", TEXT),
          Simple("SEPARATEUR", TEXT, default=" "), Simple("COMMENTAIRE", TEXT, default="#"),
          Simple("DEBUT_LIGNE", TEXT, default=""), Simple("FIN_LIGNE", TEXT, default="\n")),
    Block(Eq("FORMAT", "AGRAF"), Simple("UNITE_DIGR", INT, mandatory=True, val_min=10,
                                        val_max=90)),
    Block(ne("FORMAT", "TABLEAU"), open=True),
    info(),
    kind="procedure",
    doc="Print functions as tables of values.")

IMPR_CO = Command(
    "IMPR_CO",
    Factor("CONCEPT", Simple("NOM", ANY_CONCEPT, mandatory=True, max=MANY,
                             doc="concepts to print"),
           max=MANY, doc="the concepts to print"),
    Simple("CHAINE", TEXT, unsupported="internal database objects of the reference code "
                                       "do not exist in Ressort"),
    Simple("POSITION", INT, default=1),
    Simple("TOUT", TEXT, into=("OUI",), unsupported="internal database objects of the "
                                                     "reference code do not exist in Ressort"),
    Simple("UNITE", INT, default=8),
    Simple("NIVEAU", INT, default=2, into=(-1, 0, 1, 2)),
    Simple("ATTRIBUT", TEXT, default="NON", into=("NON", "OUI")),
    Simple("CONTENU", TEXT, default="OUI", into=("NON", "OUI")),
    Simple("BASE", TEXT, default="G", into=(" ", "G", "V", "L")),
    kind="procedure",
    rules=(UN_PARMI("CONCEPT", "CHAINE", "TOUT"),),
    doc="Developer dump of concepts. The reference printed its memory manager's objects; "
        "Ressort writes a readable listing of each concept (a list's values, a result's "
        "instants...) to the unit and changes nothing.")

COMMANDS = (IMPR_RESU, IMPR_FONCTION, IMPR_CO)
