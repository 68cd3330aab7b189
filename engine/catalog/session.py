"""Session commands: DEBUT, POURSUITE, FIN, DETRUIRE, DEBUG.

Facts (keyword names, defaults, allowed values) from the reference code's catalogs:
DEBUT and POURSUITE from the version 11 stable catalog (2013, as shipped with the Eficas
editor, ``cataSTA11``), where ``CODE`` is a factor in both; ``CODE/NOM`` is the version
10 keyword (dropped in 11), kept because decks of that era use it. FIN from the 2009
catalog (v10). DETRUIRE from the 2006–2010 catalog; ``ALARME`` was dropped in v11 and
is accepted here (no effect). None of these options changes Ressort's results.
"""

from __future__ import annotations

from ressort.catalog.common import info, yes_no
from ressort.catalog.schema import (
    ANY_CONCEPT,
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

_NO_EFFECT = "accepted; no effect on Ressort's results"


def _session_options(code: object) -> tuple:
    return (
        Simple("PAR_LOT", TEXT, default="OUI", into=("OUI", "NON"),
               doc="commands checked all together before running (Ressort always does)"),
        yes_no("IMPR_MACRO", "NON", doc="print the sub-commands of macros"),
        Factor("BASE",
               Simple("FICHIER", TEXT, mandatory=True, into=("GLOBALE", "VOLATILE")),
               Simple("TITRE", TEXT), Simple("CAS", TEXT), Simple("NMAX_ENRE", INT),
               Simple("LONG_ENRE", INT), Simple("LONG_REPE", INT),
               max=2, doc="database sizing of the reference code; " + _NO_EFFECT),
        Factor("CATALOGUE", Simple("FICHIER", TEXT, mandatory=True), Simple("UNITE", INT),
               max=10, doc=_NO_EFFECT),
        code,
        Factor("ERREUR", Simple("ERREUR_F", TEXT, into=("ABORT", "EXCEPTION")),
               doc="behaviour on fatal errors; " + _NO_EFFECT),
        Factor("DEBUG",
               yes_no("JXVERI", "NON"), yes_no("SDVERI"), yes_no("JEVEUX", "NON"),
               Simple("ENVIMA", TEXT, into=("TEST",)), yes_no("HIST_ETAPE", "NON"),
               doc="developer checks of the reference code; " + _NO_EFFECT),
        Factor("MESURE_TEMPS",
               Simple("NIVE_DETAIL", INT, default=1, into=(0, 1, 2, 3)),
               yes_no("MOYENNE", "NON"), status="d", doc=_NO_EFFECT),
        Factor("MEMOIRE", Simple("TAILLE_BLOC", REAL, default=800.0),
               Simple("TAILLE_GROUP_ELEM", INT, default=1000), status="d", doc=_NO_EFFECT),
        Factor("RESERVE_CPU", Simple("VALE", INT, val_min=0),
               Simple("POURCENTAGE", REAL, val_min=0.0, val_max=1.0),
               Simple("BORNE", INT, default=900, val_min=0),
               status="d", rules=(EXCLUS("VALE", "POURCENTAGE"),), doc=_NO_EFFECT),
        Simple("IGNORE_ALARM", TEXT, max=MANY, doc="alarm codes to silence"),
        Simple("LANG", TEXT, doc="language of the messages"),
        info(),
    )


def _code_factor() -> Factor:
    return Factor(
        "CODE",
        Simple("NOM", TEXT, doc="name of the test case (version 10 decks)"),
        Simple("NIV_PUB_WEB", TEXT, into=("INTERNET", "INTRANET"),
               doc="publication level of a test case (mandatory in version 11)"),
        yes_no("VISU_EFICAS", "OUI"),
        doc="test-case identification; " + _NO_EFFECT)


DEBUT = Command(
    "DEBUT",
    *_session_options(_code_factor()),
    kind="procedure",
    doc="Start of a study. Its options tune the reference code's resources and change "
        "nothing in Ressort's results.")

POURSUITE = Command(
    "POURSUITE",
    # CODE is a factor, as DEBUT's, up to the catalog of late 2013; it became a simple
    # 'OUI'/'NON' keyword after (12.0.14, October 2013), a later dialect
    *_session_options(_code_factor()),
    kind="procedure",
    doc="Continue the study: in a case of several command files (an .export's F comm "
        "lines), the file after the first starts with POURSUITE and goes on with the "
        "concepts and Python names the one before left. Alone, it would need the "
        "reference code's saved database, which Ressort does not keep: refused.")

FIN = Command(
    "FIN",
    yes_no("FORMAT_HDF", "NON", doc="save the database as HDF; " + _NO_EFFECT),
    yes_no("RETASSAGE", "NON", doc="compact the database; " + _NO_EFFECT),
    yes_no("INFO_RESU", "OUI", doc="print a summary of the results; " + _NO_EFFECT),
    Simple("UNITE", INT, default=6, doc="unit of that summary"),
    yes_no("PROC0", "OUI", doc="close from the first process only (since 2016-09-08); "
                               + _NO_EFFECT),
    kind="procedure",
    doc="End of the study; anything after FIN() is ignored.")

DETRUIRE = Command(
    "DETRUIRE",
    Factor("CONCEPT", Simple("NOM", ANY_CONCEPT, mandatory=True, max=MANY,
                             doc="concepts to forget"),
           max=MANY),
    Factor("OBJET",
           Simple("CLASSE", TEXT, default="G", into=("G", "V", "L")),
           Simple("CHAINE", TEXT, mandatory=True, max=MANY),
           Simple("POSITION", INT, max=MANY),
           max=MANY, unsupported="internal database objects of the reference code do not "
                                 "exist in Ressort"),
    yes_no("ALARME", "OUI", doc="version 10 keyword (dropped in 11); no effect"),
    Simple("INFO", INT, default=2, into=(1, 2)),
    kind="procedure", rules=(UN_PARMI("CONCEPT", "OBJET"),),
    doc="Forget concepts (their names may then be reused).")

DEBUG = Command(
    "DEBUG",
    yes_no("SDVERI", None, doc="check the data structures after each command"),
    yes_no("JXVERI", None, doc="check the memory segments"),
    yes_no("JEVEUX", None, doc="force the swapping of the memory manager"),
    yes_no("IMPR_MACRO", None, doc="print the sub-commands of macros"),
    kind="procedure",
    doc="Developer checks of the reference code switched on or off between two commands "
        "(2013 catalog, operator 137); " + _NO_EFFECT + ".")

COMMANDS = (DEBUT, POURSUITE, FIN, DETRUIRE, DEBUG)
