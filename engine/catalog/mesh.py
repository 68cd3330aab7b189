"""Mesh commands: LIRE_MAILLAGE, DEFI_GROUP, CREA_MAILLAGE.

Facts from the reference code's catalogs: DEFI_GROUP from the version 11 stable catalog
(2013, ``cataSTA11``); LIRE_MAILLAGE from the catapy catalog (its version 10–11
keywords: UNITE, FORMAT, VERI_MAIL, the MED block, INFO); CREA_MAILLAGE from the 2013
catalog (its operations listed, CREA_POI1 only implemented). Geometric group selections
(OPTION='SPHERE', 'PLAN'...) are valid deck syntax that Ressort does not compute yet.
"""

from __future__ import annotations

from ressort.catalog.common import everything, info, yes_no
from ressort.catalog.schema import (
    AU_MOINS_UN,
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
    Absent,
    All,
    Block,
    ByType,
    Command,
    Eq,
    Factor,
    Present,
    Simple,
)

_GEOMETRIC = "geometric group definitions (OPTION=...) are not supported yet; list the " \
             "cells or nodes, or build the groups in the mesh file"

LIRE_MAILLAGE = Command(
    "LIRE_MAILLAGE",
    Simple("UNITE", INT, default=20, doc="logical unit of the mesh file"),
    Simple("FORMAT", TEXT, default="ASTER", into=("ASTER", "MED", "IDEAS"),
           doc="file format: ASTER (native .mail), MED, or IDEAS (an I-DEAS universal "
               "file, read directly since 2018-07-27 as PRE_IDEAS converts it)"),
    Factor("VERI_MAIL", yes_no("VERIF", "OUI"), Simple("APLAT", REAL, default=1.0e-3),
           status="d", doc="mesh checks"),
    Block(Eq("FORMAT", "MED"),
          Simple("NOM_MED", TEXT, doc="mesh name inside the MED file"),
          Simple("INFO_MED", INT, default=1, into=(1, 2, 3))),
    Block(Eq("FORMAT", "IDEAS"),
          Simple("CREA_GROUP_COUL", TEXT, default="NON", into=("OUI", "NON"),
                 unsupported={"OUI": "groups by colour of an I-DEAS file are not "
                                     "supported"},
                 doc="OUI: one group per colour of the cells")),
    info(),
    result="maillage",
    doc="Read a mesh from the file attached to UNITE.")

_POSITION = (
    Simple("NUME_INIT", INT, doc="first element of the range"),
    Simple("POSITION", TEXT, into=("INIT", "FIN", "MILIEU")),
    Block(Present("NUME_INIT"), Simple("NUME_FIN", INT, doc="last element of the range")),
)

DEFI_GROUP = Command(
    "DEFI_GROUP",
    Simple("MAILLAGE", ("maillage", "squelette"), doc="the mesh to extend"),
    Simple("GRILLE", "grille", unsupported="XFEM grids are not supported"),
    Factor("DETR_GROUP_MA", Simple("NOM", CELL_GROUP, mandatory=True, max=MANY), max=MANY,
           doc="cell groups to delete"),
    Factor("DETR_GROUP_NO", Simple("NOM", NODE_GROUP, mandatory=True, max=MANY), max=MANY,
           doc="node groups to delete"),
    Factor(
        "CREA_GROUP_MA",
        Simple("NOM", CELL_GROUP, mandatory=True, doc="name of the new cell group"),
        everything(),
        Simple("GROUP_MA", CELL_GROUP, doc="copy (or a range of) this group"),
        Simple("MAILLE", CELL, max=MANY),
        Simple("INTERSEC", CELL_GROUP, max=MANY), Simple("UNION", CELL_GROUP, max=MANY),
        Simple("DIFFE", CELL_GROUP, max=MANY),
        Simple("TYPE_MAILLE", TEXT, default="TOUT",
               into=("TOUT", "1D", "2D", "3D", "POI1", "SEG2", "SEG3", "SEG4", "TRIA3",
                     "TRIA6", "TRIA7", "QUAD4", "QUAD8", "QUAD9", "TETRA4", "TETRA10",
                     "PENTA6", "PENTA15", "PENTA18", "HEXA8", "HEXA20", "HEXA27", "PYRAM5",
                     "PYRAM13"), doc="keep only cells of this kind"),
        Simple("OPTION", TEXT, into=("FACE_NORMALE", "SPHERE", "CYLINDRE", "BANDE",
                                     "APPUI_LACHE", "APPUI", "FISS_XFEM"),
               unsupported=_GEOMETRIC),
        Block(Present("GROUP_MA"), *_POSITION, rules=(EXCLUS("POSITION", "NUME_INIT"),)),
        Block(Present("OPTION"), open=True),
        max=MANY,
        rules=(UN_PARMI("TOUT", "GROUP_MA", "MAILLE", "INTERSEC", "UNION", "DIFFE",
                        "OPTION"),),
        doc="new cell groups"),
    Factor(
        "CREA_GROUP_NO",
        Simple("OPTION", TEXT, into=("ENV_SPHERE", "ENV_CYLINDRE", "PLAN", "SEGM_DROI_ORDO",
                                     "NOEUD_ORDO", "TUNNEL", "INCLUSION", "FISS_XFEM",
                                     "INTERVALLE_VALE"), unsupported=_GEOMETRIC),
        Block(
            Absent("OPTION"),
            Simple("TOUT_GROUP_MA", TEXT, into=("OUI",),
                   doc="one node group per cell group, same names"),
            Simple("GROUP_MA", CELL_GROUP, max=MANY, doc="nodes of these cell groups"),
            Simple("GROUP_NO", NODE_GROUP, max=MANY),
            Simple("NOEUD", NODE, max=MANY),
            Simple("INTERSEC", NODE_GROUP, max=MANY), Simple("UNION", NODE_GROUP, max=MANY),
            Simple("DIFFE", NODE_GROUP, max=MANY),
            Block(Present("GROUP_MA"),
                  Simple("NOM", NODE_GROUP, max=MANY,
                         doc="names of the new groups (default: the cell group names)"),
                  Simple("CRIT_NOEUD", TEXT, default="TOUS",
                         into=("TOUS", "SOMMET", "MILIEU", "CENTRE"))),
            Block(Present("GROUP_NO"), *_POSITION, rules=(EXCLUS("POSITION", "NUME_INIT"),)),
            Block(All(Absent("GROUP_MA"), Absent("TOUT_GROUP_MA")),
                  Simple("NOM", NODE_GROUP, mandatory=True, doc="name of the new node group")),
            rules=(UN_PARMI("TOUT_GROUP_MA", "GROUP_MA", "GROUP_NO", "NOEUD", "INTERSEC",
                            "UNION", "DIFFE"),)),
        Block(Present("OPTION"), open=True),
        max=MANY, doc="new node groups"),
    yes_no("ALARME", "OUI"),
    Simple("INFO", INT, into=(1, 2)),
    result=ByType("MAILLAGE", {"maillage": "maillage", "squelette": "squelette"}),
    reuse="required",
    rules=(AU_MOINS_UN("CREA_GROUP_MA", "CREA_GROUP_NO", "DETR_GROUP_NO", "DETR_GROUP_MA"),
           UN_PARMI("MAILLAGE", "GRILLE")),
    doc="Add (or delete) groups of cells and nodes in a mesh, in place: "
        "MA = DEFI_GROUP(reuse=MA, MAILLAGE=MA, ...).")

_OTHER_OPERATIONS = ("CREA_MAILLE", "CREA_GROUP_MA", "DETR_GROUP_MA", "COQU_VOLU",
                     "CREA_FISS", "LINE_QUAD", "QUAD_LINE", "MODI_MAILLE", "HEXA20_27",
                     "PENTA15_18", "QUAD_TRIA3", "ECLA_PG", "RESTREINT", "REPERE")

CREA_MAILLAGE = Command(
    "CREA_MAILLAGE",
    Simple("MAILLAGE", "maillage", doc="the mesh the new one starts from (left unchanged)"),
    Factor(
        "CREA_POI1",
        everything(),
        Simple("GROUP_MA", CELL_GROUP, max=MANY, doc="the nodes of these cells"),
        Simple("MAILLE", CELL, max=MANY), Simple("GROUP_NO", NODE_GROUP, max=MANY),
        Simple("NOEUD", NODE, max=MANY),
        Simple("NOM_GROUP_MA", CELL_GROUP, doc="name of the cell group of the new cells"),
        rules=(AU_MOINS_UN("TOUT", "GROUP_MA", "MAILLE", "GROUP_NO", "NOEUD"),),
        max=MANY, doc="one POI1 cell per selected node, named like the node"),
    *(Factor(name, open=True, max=MANY,
             unsupported=f"CREA_MAILLAGE / {name} is not supported by Ressort (CREA_POI1 is)")
      for name in _OTHER_OPERATIONS),
    Simple("TITRE", TEXT, max=MANY),
    Simple("INFO", INT, default=1, into=(1, 2)),
    result="maillage",
    rules=(UN_PARMI("CREA_POI1", *_OTHER_OPERATIONS),),
    doc="A new mesh made from another (2013 catalog, operator 167); Ressort implements "
        "CREA_POI1: point cells on nodes.")

COMMANDS = (LIRE_MAILLAGE, DEFI_GROUP, CREA_MAILLAGE)
