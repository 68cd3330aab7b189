"""File commands: DEFI_FICHIER (a logical unit attached to a file), TEST_FICHIER (the
numbers of a printed file, summed and counted), PRE_IDEAS (an I-DEAS universal file
converted into a native mesh file), IMPR_GENE (generalized vectors printed as the
reference prints them, for TEST_FICHIER to count).

Facts (keyword names, defaults, allowed values) from the reference code's 2013 catalogs
(defi_fichier, test_fichier and its C_TEST_REFERENCE('FICHIER'), pre_ideas); the
semantics are in longtail_commands.md §5, §7 and §8.1–8.2.
"""

from __future__ import annotations

from ressort.catalog.common import info
from ressort.catalog.schema import (
    AU_MOINS_UN,
    EXCLUS,
    INT,
    MANY,
    REAL,
    TEXT,
    UN_PARMI,
    Block,
    Command,
    Eq,
    Factor,
    Simple,
)

DEFI_FICHIER = Command(
    "DEFI_FICHIER",
    Simple("ACTION", TEXT, default="ASSOCIER", into=("ASSOCIER", "LIBERER", "RESERVER"),
           doc="attach a file to a unit, or release the unit"),
    Block(Eq("ACTION", "ASSOCIER"),
          Simple("UNITE", INT, val_min=1, doc="the logical unit (Ressort needs it given)"),
          Simple("FICHIER", TEXT, doc="the file, relative to the run's folder"),
          Simple("TYPE", TEXT, default="ASCII", into=("ASCII", "BINARY", "LIBRE")),
          Block(Eq("TYPE", "ASCII"),
                Simple("ACCES", TEXT, default="NEW", into=("NEW", "APPEND", "OLD"))),
          rules=(AU_MOINS_UN("FICHIER", "UNITE"),)),
    Block(Eq("ACTION", "LIBERER"),
          Simple("UNITE", INT, val_min=1), Simple("FICHIER", TEXT),
          rules=(UN_PARMI("FICHIER", "UNITE"),)),
    Block(Eq("ACTION", "RESERVER"),
          Simple("UNITE", INT, val_min=1), Simple("FICHIER", TEXT),
          Simple("TYPE", TEXT, default="ASCII", into=("ASCII", "BINARY", "LIBRE")),
          Simple("ACCES", TEXT, default="NEW", into=("NEW", "APPEND", "OLD"))),
    info(),
    kind="procedure",
    doc="Attach a file to a logical unit (ASSOCIER), so that the commands writing on that "
        "unit write to it, or forget the association (LIBERER). Paths stay inside the "
        "run's folder and never name one of the run's inputs.")

TEST_FICHIER = Command(
    "TEST_FICHIER",
    Simple("FICHIER", TEXT, mandatory=True, doc="the file, relative to the run's folder"),
    Simple("NB_VALE", INT, mandatory=True, doc="how many numbers the file holds"),
    Simple("EXPR_IGNORE", TEXT, max=MANY, doc="regular expressions of lines to ignore"),
    Simple("VALE_CALC", REAL, doc="the sum of the numbers (0: not tested, as the "
                                  "reference code does)"),
    Simple("VALE_CALC_K", TEXT, doc="MD5 digest of the text without its numbers"),
    Simple("TYPE_TEST", TEXT, default="SOMM", into=("SOMM_ABS", "SOMM", "MAX", "MIN"),
           unsupported={v: "the reference code's TEST_FICHIER stops on MAX and MIN (its "
                              "macro knows SOMM and SOMM_ABS only)" for v in ("MAX", "MIN")},
           doc="sum of the numbers, or of their absolute values"),
    Simple("TOLE_MACHINE", REAL, default=1.0e-6),
    Simple("CRITERE", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU")),
    Simple("LEGENDE", TEXT),
    info(),
    kind="procedure",
    doc="Test a printed file: the count of the numbers in it (exactly), their sum, the "
        "digest of its words.")

PRE_IDEAS = Command(
    "PRE_IDEAS",
    Simple("UNITE_IDEAS", INT, default=19, doc="unit of the I-DEAS universal file read"),
    Simple("UNITE_MAILLAGE", INT, default=20, doc="unit of the native mesh file written "
                                                 "(a working file when none is attached)"),
    Simple("CREA_GROUP_COUL", TEXT, default="NON", into=("OUI", "NON"),
           unsupported={"OUI": "groups by colour are not supported by Ressort"},
           doc="groups of nodes and cells by colour"),
    kind="procedure",
    doc="Convert an I-DEAS universal file into a native mesh file, that LIRE_MAILLAGE "
        "then reads on UNITE_MAILLAGE (longtail_commands.md §5).")

IMPR_GENE = Command(
    "IMPR_GENE",
    Simple("UNITE", INT, default=8, doc="unit of the file printed to"),
    Simple("FORMAT", TEXT, default="RESULTAT", into=("RESULTAT",)),
    Factor(
        "GENE",
        Simple("RESU_GENE", ("vect_asse_gene", "tran_gene", "mode_gene", "harm_gene"),
               mandatory=True, doc="the generalized vector or result printed"),
        Simple("TOUT_ORDRE", TEXT, into=("OUI",)), Simple("NUME_ORDRE", INT, max=MANY),
        Simple("LIST_ORDRE", "listis"), Simple("INST", REAL, max=MANY),
        Simple("LIST_INST", "listr8"), Simple("TOUT_INST", TEXT, into=("OUI",)),
        Simple("FREQ", REAL, max=MANY, unsupported="IMPR_GENE of a harm_gene is not supported"),
        Simple("LIST_FREQ", "listr8", unsupported="IMPR_GENE of a harm_gene is not supported"),
        Simple("TOUT_MODE", TEXT, into=("OUI",)), Simple("NUME_MODE", INT, max=MANY),
        Simple("CRITERE", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU")),
        Simple("PRECISION", REAL, default=1.0e-6),
        Simple("TOUT_CMP_GENE", TEXT, into=("OUI", "NON")),
        Simple("NUME_CMP_GENE", INT, max=MANY, doc="the components printed (1, 2...)"),
        Simple("TOUT_CHAM", TEXT, into=("OUI", "NON")), Simple("NOM_CHAM", TEXT, max=MANY),
        Simple("TOUT_PARA", TEXT, into=("OUI", "NON")), Simple("NOM_PARA", TEXT, max=MANY),
        Simple("SOUS_TITRE", TEXT, max=MANY),
        Simple("INFO_CMP_GENE", TEXT, into=("OUI", "NON")),
        Simple("INFO_GENE", TEXT, into=("OUI", "NON")),
        rules=(EXCLUS("TOUT_ORDRE", "NUME_ORDRE", "LIST_ORDRE", "INST", "LIST_INST",
                      "TOUT_INST", "FREQ", "LIST_FREQ", "TOUT_MODE", "NUME_MODE"),
               EXCLUS("TOUT_CMP_GENE", "NUME_CMP_GENE"), EXCLUS("TOUT_CHAM", "NOM_CHAM"),
               EXCLUS("TOUT_PARA", "NOM_PARA")),
        min=1, max=MANY, status="o"),
    kind="procedure",
    doc="Print generalized vectors and transients in the reference's layout "
        "(longtail_commands.md §8.4); on a generalized model's numbering, the modal "
        "coordinates only, with their sub-structure's basis as history.")

COMMANDS = (DEFI_FICHIER, TEST_FICHIER, PRE_IDEAS, IMPR_GENE)
