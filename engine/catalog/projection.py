"""Projection on a modal basis: PROJ_BASE (macro), NUME_DDL_GENE, PROJ_MATR_BASE,
PROJ_VECT_BASE.

Facts from the reference code's version 11 stable catalog (2013, ``cataSTA11``).
TYPE_VECT has no list of allowed values in that catalog; FORC, DEPL, VITE, ACCE are the
values its documentation and Ressort know (a force is projected as Φᵀ F, a kinematic
vector by a least-squares fit). The older MACRO_PROJ_BASE (≤ 2011, storage keyword
PROFIL, default 'DIAG') is not described here: the dialect rule ``macro-proj-base``
rewrites it into PROJ_BASE before validation.
"""

from __future__ import annotations

from ressort.catalog.common import info
from ressort.catalog.schema import (
    AU_MOINS_UN,
    CO,
    INT,
    MANY,
    TEXT,
    UN_PARMI,
    Block,
    ByCondition,
    Command,
    Factor,
    Present,
    Simple,
    TypeIs,
)

BASES = ("mode_meca", "mode_gene")
VECTOR_KINDS = ("FORC", "DEPL", "VITE", "ACCE")


def _vector_kind() -> Simple:
    return Simple("TYPE_VECT", TEXT, default="FORC", into=VECTOR_KINDS,
                  doc="FORC: Φᵀ F; DEPL, VITE, ACCE: least-squares modal coordinates")


PROJ_BASE = Command(
    "PROJ_BASE",
    Simple("BASE", BASES, mandatory=True, doc="the modes Φ"),
    Simple("NB_VECT", INT, default=9999, doc="number of modes used"),
    Simple("STOCKAGE", TEXT, default="PLEIN", into=("PLEIN", "DIAG"),
           doc="DIAG keeps the diagonal only"),
    Simple("NUME_DDL_GENE", ("nume_ddl_gene", CO), produces="nume_ddl_gene",
           doc='an existing generalized numbering, or CO("NAME") to create it'),
    Factor("MATR_ASSE_GENE",
           Simple("MATRICE", CO, mandatory=True, produces="matr_asse_gene_r",
                  doc='CO("NAME") of Φᵀ A Φ'),
           Simple("MATR_ASSE", "matr_asse_depl_r"),
           Simple("MATR_ASSE_GENE", "matr_asse_gene_r",
                  doc="a generalized model's matrix, projected on its modes"),
           max=MANY, rules=(UN_PARMI("MATR_ASSE", "MATR_ASSE_GENE"),),
           doc="matrices to project"),
    Factor("VECT_ASSE_GENE",
           Simple("VECTEUR", CO, mandatory=True, produces="vect_asse_gene",
                  doc='CO("NAME") of the projected vector'),
           _vector_kind(),
           Simple("VECT_ASSE", "cham_no"),
           Simple("VECT_ASSE_GENE", "vect_asse_gene",
                  doc="a generalized model's vector, projected on its modes"),
           max=MANY, rules=(UN_PARMI("VECT_ASSE", "VECT_ASSE_GENE"),),
           doc="vectors to project"),
    Factor("RESU_GENE",
           Simple("RESULTAT", CO, mandatory=True, produces="tran_gene"),
           _vector_kind(),
           Simple("RESU", "dyna_trans", mandatory=True),
           max=MANY, unsupported="projecting a physical transient is not supported"),
    info(),
    kind="macro",
    rules=(AU_MOINS_UN("MATR_ASSE_GENE", "VECT_ASSE_GENE", "RESU_GENE"),),
    doc="Project assembled matrices and vectors on a modal basis; outputs named by CO().")

NUME_DDL_GENE = Command(
    "NUME_DDL_GENE",
    Simple("MODELE_GENE", "modele_gene", doc="a generalized model (substructuring.md §6)"),
    Block(Present("MODELE_GENE"),
          Simple("STOCKAGE", TEXT, default="LIGN_CIEL", into=("LIGN_CIEL", "PLEIN")),
          Simple("METHODE", TEXT, default="CLASSIQUE", into=("INITIAL", "CLASSIQUE", "ELIMINE"))),
    Simple("BASE", BASES),
    Block(Present("BASE"),
          Simple("STOCKAGE", TEXT, default="PLEIN", into=("DIAG", "PLEIN"),
                 doc="DIAG keeps the diagonal only"),
          Simple("NB_VECT", INT, default=9999, doc="number of modes used")),
    result="nume_ddl_gene",
    rules=(UN_PARMI("MODELE_GENE", "BASE"),),
    doc="Numbering of the generalized coordinates of a modal basis.")

PROJ_MATR_BASE = Command(
    "PROJ_MATR_BASE",
    Simple("BASE", BASES, mandatory=True),
    Simple("NUME_DDL_GENE", "nume_ddl_gene", mandatory=True),
    Simple("MATR_ASSE", ("matr_asse_depl_r", "matr_asse_depl_c")),
    Simple("MATR_ASSE_GENE", ("matr_asse_gene_r", "matr_asse_gene_c"),
           doc="a generalized model's matrix, projected on its modes"),
    result=ByCondition((
        (TypeIs("MATR_ASSE", ("matr_asse_depl_r",)), "matr_asse_gene_r"),
        (TypeIs("MATR_ASSE_GENE", ("matr_asse_gene_r",)), "matr_asse_gene_r"),
        (TypeIs("MATR_ASSE", ("matr_asse_depl_c",)), "matr_asse_gene_c"),
        (TypeIs("MATR_ASSE_GENE", ("matr_asse_gene_c",)), "matr_asse_gene_c"),
    )),
    rules=(UN_PARMI("MATR_ASSE", "MATR_ASSE_GENE"),),
    doc="Φᵀ A Φ of one assembled matrix.")

PROJ_VECT_BASE = Command(
    "PROJ_VECT_BASE",
    Simple("BASE", BASES, mandatory=True),
    Simple("NUME_DDL_GENE", "nume_ddl_gene", mandatory=True),
    _vector_kind(),
    Simple("VECT_ASSE", "cham_no"),
    Simple("VECT_ASSE_GENE", "vect_asse_gene"),
    result="vect_asse_gene",
    rules=(UN_PARMI("VECT_ASSE", "VECT_ASSE_GENE"),),
    doc="Projection of one assembled vector.")

COMMANDS = (PROJ_BASE, NUME_DDL_GENE, PROJ_MATR_BASE, PROJ_VECT_BASE)
