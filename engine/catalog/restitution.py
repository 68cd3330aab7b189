"""Back to physical space: REST_GENE_PHYS.

Facts: the reference code's version 11 stable catalog (2013, ``cataSTA11``). RESU_GENE
is optional in the reference catalog (other inputs existed); it is mandatory here, the
only input Ressort restores from. The older name REST_BASE_PHYS (≤ 2008, PRECISION
default 1e-3 where REST_GENE_PHYS has 1e-6) is not described here: the dialect rule
``rest-base-phys`` rewrites it into REST_GENE_PHYS, its old defaults written out,
before validation.
"""

from __future__ import annotations

from ressort.catalog.common import cells, criterion, nodes, title
from ressort.catalog.schema import (
    EXCLUS,
    FUNCTION_TYPES,
    INT,
    MANY,
    PRESENT_PRESENT,
    REAL,
    TEXT,
    Absent,
    Block,
    ByType,
    Command,
    Simple,
)

_FIELDS = "Ressort restores DEPL, VITE, ACCE and ACCE_ABSOLU"
_FREQ = "harmonic results are not supported"


def _instants() -> tuple:
    return (
        Simple("TOUT_INST", TEXT, into=("OUI",), doc="every archived instant"),
        Simple("INST", REAL, max=MANY, doc="instants (interpolated with INTERPOL='LIN')"),
        Simple("LIST_INST", "listr8", doc="instants, as a list"),
        Simple("TOUT_ORDRE", TEXT, into=("OUI",), doc="every archived instant"),
        Simple("NUME_ORDRE", INT, max=MANY, doc="archive order numbers"),
    )


REST_GENE_PHYS = Command(
    "REST_GENE_PHYS",
    Simple("RESU_GENE", ("tran_gene", "mode_gene", "harm_gene"), mandatory=True,
           doc="the generalized result"),
    Simple("MODE_MECA", "mode_meca", doc="the modal basis (default: the transient's)"),
    Simple("NUME_DDL", "nume_ddl"),
    *_instants(),
    Simple("NUME_MODE", INT, max=MANY, unsupported="generalized modes are not supported"),
    Simple("FREQ", REAL, max=MANY, unsupported=_FREQ),
    Simple("LIST_FREQ", "listr8", unsupported=_FREQ),
    *criterion(),
    Simple("INTERPOL", TEXT, default="NON", into=("NON", "LIN"),
           doc="LIN: interpolate between archived instants; NON: pick archived instants"),
    Simple("MULT_APPUI", TEXT, into=("OUI",),
           doc="add the support motion back: absolute DEPL, VITE, ACCE (seismic.md)"),
    Simple("CORR_STAT", TEXT, into=("OUI",),
           doc="add the residual static correction of the CORR_STAT loads"),
    Simple("TOUT_CHAM", TEXT, into=("OUI",), doc="every field"),
    Block(Absent("TOUT_CHAM"),
          Simple("NOM_CHAM", TEXT, max=8, default="ACCE",
                 into=("DEPL", "VITE", "ACCE", "ACCE_ABSOLU", "EFGE_ELNO", "SIPO_ELNO",
                       "SIGM_ELNO", "FORC_NODA"),
                 unsupported={f: _FIELDS for f in ("EFGE_ELNO", "SIPO_ELNO",
                                                   "SIGM_ELNO", "FORC_NODA")},
                 doc="fields to restore (default ACCE)")),
    *nodes(),
    *cells(),
    Simple("ACCE_MONO_APPUI", FUNCTION_TYPES,
           doc="ground acceleration of a mono-support run, for ACCE_ABSOLU"),
    Simple("DIRECTION", REAL, min=3, max=3),
    title(),
    result=ByType("RESU_GENE", {"tran_gene": "dyna_trans", "mode_gene": "mode_meca",
                                "harm_gene": "dyna_harmo"}),
    rules=(EXCLUS("INST", "LIST_INST", "TOUT_INST", "TOUT_ORDRE", "NUME_ORDRE", "NUME_MODE"),
           EXCLUS("FREQ", "LIST_FREQ"), EXCLUS("MULT_APPUI", "CORR_STAT"),
           EXCLUS("MULT_APPUI", "NOEUD", "GROUP_NO"), EXCLUS("CORR_STAT", "NOEUD", "GROUP_NO"),
           EXCLUS("NOEUD", "GROUP_NO"), EXCLUS("MAILLE", "GROUP_MA"),
           PRESENT_PRESENT("ACCE_MONO_APPUI", "DIRECTION")),
    doc="Physical fields u = Φ q of a modal transient at the requested instants.")

COMMANDS = (REST_GENE_PHYS,)
