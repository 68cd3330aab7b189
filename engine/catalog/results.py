"""Results as a whole: EXTR_RESU (keep some orders and fields of a result), LIRE_RESU.

Facts from the reference code's 2013 catalog (extr_resu): RESULTAT, the factor
ARCHIVAGE (one occurrence; one way of choosing the orders; CHAM_EXCLU or NOM_CHAM),
RESTREINT (restrict to part of the mesh), reuse allowed. Ressort extracts from the
transients it restores (dyna_trans); the rest is valid and refused. LIRE_RESU (2013
catalog lire_resu, longtail_commands.md §9): Ressort reads modes (TYPE_RESU='MODE_MECA')
from a MED file; the other formats and result types are valid and refused.
"""

from __future__ import annotations

from ressort.catalog.common import criterion, title
from ressort.catalog.schema import (
    EXCLUS,
    INT,
    MANY,
    REAL,
    RESULT_TYPES,
    TEXT,
    UN_PARMI,
    AnyOf,
    Block,
    ByType,
    ByValue,
    Command,
    Factor,
    Present,
    Simple,
)

_NOT_HERE = "Ressort extracts orders of a dyna_trans only"
_FIELDS = ("DEPL", "VITE", "ACCE", "ACCE_ABSOLU", "EFGE_ELNO", "SIPO_ELNO", "SIGM_ELNO",
           "FORC_NODA", "SIEF_ELGA", "SIEF_ELNO", "VARI_ELGA", "EPSI_ELNO", "REAC_NODA")

EXTR_RESU = Command(
    "EXTR_RESU",
    Simple("RESULTAT", RESULT_TYPES, mandatory=True, doc="the result to extract from"),
    Factor("ARCHIVAGE",
           Simple("NUME_ORDRE", INT, max=MANY, doc="order numbers kept"),
           Simple("LIST_ORDRE", "listis", doc="order numbers kept, as a list"),
           Simple("INST", REAL, max=MANY, doc="instants kept"),
           Simple("LIST_INST", "listr8", doc="instants kept, as a list"),
           Simple("LIST_ARCH", "listis", doc="ranks kept (1 is the first stored order)"),
           Simple("PAS_ARCH", INT, doc="the reference replaced the step by 1: every order "
                                       "is kept"),
           Simple("FREQ", REAL, max=MANY, unsupported=_NOT_HERE),
           Simple("LIST_FREQ", "listr8", unsupported=_NOT_HERE),
           Simple("NUME_MODE", INT, max=MANY, unsupported=_NOT_HERE),
           Simple("NOEUD_CMP", TEXT, max=MANY, unsupported=_NOT_HERE),
           Simple("NOM_CAS", TEXT, unsupported=_NOT_HERE),
           Block(AnyOf(Present("INST"), Present("LIST_INST"), Present("FREQ"),
                       Present("LIST_FREQ")),
                 *criterion()),
           Simple("CHAM_EXCLU", TEXT, max=MANY, into=_FIELDS, doc="fields dropped"),
           Simple("NOM_CHAM", TEXT, max=MANY, into=_FIELDS, doc="fields kept"),
           rules=(UN_PARMI("NUME_ORDRE", "INST", "FREQ", "NUME_MODE", "NOEUD_CMP",
                           "LIST_INST", "LIST_FREQ", "LIST_ORDRE", "NOM_CAS", "LIST_ARCH",
                           "PAS_ARCH"),
                  EXCLUS("CHAM_EXCLU", "NOM_CHAM")),
           doc="which orders and fields to keep (absent: all)"),
    Factor("RESTREINT", open=True,
           unsupported="restricting a result to part of the mesh is not supported here; "
                       "REST_GENE_PHYS restores on part of the mesh (NOEUD, GROUP_NO...)"),
    title(),
    result=ByType("RESULTAT", {t: t for t in RESULT_TYPES}),
    reuse="optional",
    doc="A result holding only some of the orders (with their own order numbers) and "
        "fields of another.")

_READ_TYPES = ("EVOL_THER", "EVOL_ELAS", "EVOL_NOLI", "MODE_MECA", "MODE_MECA_C",
               "DYNA_TRANS", "DYNA_HARMO", "EVOL_CHAR", "EVOL_VARC", "MODE_EMPI")
_READ_FORMATS = ("IDEAS", "IDEAS_DS58", "ENSIGHT", "MED")

LIRE_RESU = Command(
    "LIRE_RESU",
    Simple("TYPE_RESU", TEXT, mandatory=True, into=_READ_TYPES,
           unsupported={t: "Ressort reads modes (TYPE_RESU='MODE_MECA') only"
                        for t in _READ_TYPES if t != "MODE_MECA"}),
    Simple("FORMAT", TEXT, mandatory=True, into=_READ_FORMATS,
           unsupported={f: "Ressort reads MED files only" for f in _READ_FORMATS
                        if f != "MED"}),
    Simple("INFO", INT, default=1, into=(1, 2)),
    Simple("TITRE", TEXT, max=MANY),
    Simple("UNITE", INT, default=81, doc="the unit of the MED file"),
    Simple("MAILLAGE", "maillage", doc="the mesh the field lies on"),
    Simple("MODELE", "modele"),
    Simple("MATR_RIGI", ("matr_asse_depl_r",), doc="stiffness: gives the numbering"),
    Simple("MATR_MASS", ("matr_asse_depl_r",), doc="mass"),
    Factor("FORMAT_MED",
           Simple("NOM_CHAM", TEXT, mandatory=True, into=("DEPL",),
                  doc="the field of the result"),
           Simple("NOM_CHAM_MED", TEXT, mandatory=True, doc="its name in the MED file"),
           Simple("NOM_CMP", TEXT, max=MANY, unsupported="renaming components is not "
                                                        "supported"),
           Simple("NOM_CMP_MED", TEXT, max=MANY, unsupported="renaming components is not "
                                                            "supported"),
           max=MANY, doc="which MED field gives which field"),
    Simple("PROL_ZERO", TEXT, default="NON", into=("OUI", "NON")),
    Simple("TOUT_ORDRE", TEXT, into=("OUI",), doc="every step of the file (default)"),
    Simple("NUME_ORDRE", INT, max=MANY, doc="these step numbers"),
    Simple("INST", REAL, max=MANY, unsupported="Ressort selects modes by NUME_ORDRE"),
    Simple("LIST_INST", "listr8", unsupported="Ressort selects modes by NUME_ORDRE"),
    Simple("FREQ", REAL, max=MANY, unsupported="Ressort selects modes by NUME_ORDRE"),
    Simple("LIST_FREQ", "listr8", unsupported="Ressort selects modes by NUME_ORDRE"),
    *criterion(),
    result=ByValue("TYPE_RESU", {t: t.lower() for t in _READ_TYPES}),
    rules=(EXCLUS("TOUT_ORDRE", "NUME_ORDRE", "INST", "LIST_INST", "FREQ", "LIST_FREQ"),),
    doc="Modes read back from a MED file (as IMPR_RESU FORMAT='MED' writes them).")

COMMANDS = (EXTR_RESU, LIRE_RESU)
