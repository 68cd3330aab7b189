"""Looking at a transient: RECU_FONCTION, RECU_GENE, POST_DYNA_MODA_T.

Facts from the reference code's 2013 catalogs (recu_fonction, recu_gene,
post_dyna_moda_t) as restated in shared/spec/postpro.md §2, §7, §14. The choc
quantities PARA_X / PARA_Y are those of the reference (INST, FN, FT1, FT2, VN, VT1, VT2,
DXLOC, DYLOC, DZLOC); a name outside that list is refused at validation time.
Multi-support (MULT_APPUI, CORR_STAT, ACCE_MONO_APPUI), harmonic and inter-spectral
sources are valid keywords that Ressort does not compute.
"""

from __future__ import annotations

from ressort.catalog.common import criterion, info, title, yes_no
from ressort.catalog.functions import EXTENSIONS, INTERPOLATIONS
from ressort.catalog.schema import (
    CELL,
    CELL_GROUP,
    EXCLUS,
    INT,
    MANY,
    NODE,
    NODE_GROUP,
    REAL,
    RESULT_TYPES,
    TABLE_TYPES,
    TEXT,
    UN_PARMI,
    AnyOf,
    Block,
    ByCondition,
    Command,
    Factor,
    Present,
    Simple,
    TypeIs,
)

CHOC_PARAMETERS = ("INST", "FN", "FT1", "FT2", "VN", "VT1", "VT2", "DXLOC", "DYLOC", "DZLOC")


def _table_filter() -> Factor:
    """FILTRE of tables (TEST_TABLE, RECU_FONCTION TABLE, CALC_TABLE, IMPR_TABLE)."""
    from ressort.catalog.tables import table_filter

    return table_filter()


def _attributes() -> tuple:
    return (
        Simple("INTERPOL", TEXT, max=2, into=INTERPOLATIONS, doc="interpolation of the result"),
        Simple("PROL_DROITE", TEXT, into=EXTENSIONS, doc="beyond the last point"),
        Simple("PROL_GAUCHE", TEXT, into=EXTENSIONS, doc="before the first point"),
        Simple("NOM_PARA", TEXT, doc="name of the abscissa (overrides)"),
        Simple("NOM_RESU", TEXT, doc="name of the ordinate (overrides)"),
    )


def _orders() -> tuple:
    return (
        Simple("TOUT_ORDRE", TEXT, into=("OUI",), doc="every archived instant (default)"),
        Simple("TOUT_INST", TEXT, into=("OUI",), doc="every archived instant"),
        Simple("NUME_ORDRE", INT, max=MANY, doc="order numbers"),
        Simple("LIST_ORDRE", "listis", doc="order numbers as a list"),
        Simple("INST", REAL, max=MANY, doc="instants"),
        Simple("LIST_INST", "listr8", doc="instants as a list"),
        Simple("FREQ", REAL, max=MANY, doc="frequencies (harmonic results)"),
        Simple("LIST_FREQ", "listr8", doc="frequencies as a list (harmonic results)"),
        *criterion(),
        Simple("INTERP_NUME", TEXT, into=("NON", "LIN"),
               doc="interpolate in time between archived instants"),
    )


RECU_FONCTION = Command(
    "RECU_FONCTION",
    Simple("RESU_GENE", ("tran_gene", "mode_gene", "harm_gene"),
           doc="a generalized result"),
    Simple("RESULTAT", RESULT_TYPES, doc="a physical result (REST_GENE_PHYS)"),
    Simple("TABLE", TABLE_TYPES, doc="a table"),
    Simple("NOEUD_CHOC", NODE, doc="node of a choc (with RESU_GENE)"),
    Simple("GROUP_NO_CHOC", NODE_GROUP, doc="node group of a choc (its first node)"),
    Simple("CHAM_GD", ("cham_no",), unsupported="functions from a field are not supported"),
    Simple("INTE_SPEC", ("interspectre", "table_fonction"),
           unsupported="inter-spectra are not supported"),
    Simple("BASE_ELAS_FLUI", ("melasflu",), unsupported="fluid-elastic bases are not "
                                                        "supported"),
    Simple("NAPPE", ("nappe",), unsupported="extracting from a nappe is not supported"),
    Block(AnyOf(Present("NOEUD_CHOC"), Present("GROUP_NO_CHOC")),
          Simple("PARA_X", TEXT, mandatory=True, into=CHOC_PARAMETERS,
                 doc="abscissa: a choc quantity"),
          Simple("PARA_Y", TEXT, mandatory=True, into=CHOC_PARAMETERS,
                 doc="ordinate: a choc quantity"),
          Simple("LIST_PARA", "listr8", doc="instants at which to interpolate"),
          Simple("INTITULE", TEXT, doc="the choc's INTITULE"),
          Simple("SOUS_STRUC", TEXT, doc="sub-structure of NOEUD_CHOC (generalized model); "
                 "the choc is found by its node name and INTITULE")),
    Block(Present("RESU_GENE"),
          Simple("NOM_CHAM", TEXT, into=("DEPL", "VITE", "ACCE", "PTEM"),
                 doc="generalized field"),
          Simple("NUME_CMP_GENE", INT, doc="generalized coordinate (from 1)"),
          Simple("NOM_PARA_RESU", TEXT,
                 doc="a parameter of each mode of a mode_gene (MASS_GENE...), of FREQ"),
          Simple("NOEUD", NODE, doc="node of the physical projection"),
          Simple("GROUP_NO", NODE_GROUP, doc="node group (its first node)"),
          Simple("NOM_CMP", TEXT, doc="component of the physical projection"),
          yes_no("MULT_APPUI", doc="add the support motion back (absolute motion)"),
          yes_no("CORR_STAT", doc="add the residual static correction (CORR_STAT loads)"),
          Simple("ACCE_MONO_APPUI", ("fonction", "formule"),
                 doc="ground acceleration added as is to NOM_CHAM='ACCE'"),
          *_orders()),
    Block(Present("RESULTAT"),
          Simple("NOM_CHAM", TEXT, mandatory=True, doc="field (DEPL, VITE, ACCE...)"),
          Simple("NOEUD", NODE), Simple("GROUP_NO", NODE_GROUP),
          Simple("MAILLE", CELL, unsupported="element fields are not supported"),
          Simple("GROUP_MA", CELL_GROUP, unsupported="element fields are not supported"),
          Simple("POINT", INT, unsupported="element fields are not supported"),
          Simple("NOM_CMP", TEXT, mandatory=True, doc="component (DX...)"),
          *_orders(),
          rules=(UN_PARMI("NOEUD", "GROUP_NO", "MAILLE", "GROUP_MA"),)),
    Block(Present("TABLE"),
          Simple("PARA_X", TEXT, doc="column of the abscissae"),
          Simple("PARA_Y", TEXT, doc="column of the ordinates"),
          Simple("NOM_PARA_TABL", TEXT, into=("FONCTION", "FONCTION_C"),
                 doc="column holding function names"),
          _table_filter()),
    *_attributes(),
    title(),
    info(),
    result=ByCondition(((TypeIs("RESU_GENE", ("harm_gene",)), "fonction_c"),
                        (TypeIs("RESULTAT", ("dyna_harmo",)), "fonction_c"),
                        (Present("NOM_PARA_TABL"), "fonction")),
                       otherwise="fonction"),
    rules=(UN_PARMI("RESU_GENE", "RESULTAT", "TABLE", "CHAM_GD", "INTE_SPEC",
                    "BASE_ELAS_FLUI", "NAPPE"),
           EXCLUS("NOEUD_CHOC", "GROUP_NO_CHOC")),
    doc="A function of time (or of a choc quantity) extracted from a result or a table.")

RECU_GENE = Command(
    "RECU_GENE",
    Simple("RESU_GENE", ("tran_gene", "harm_gene"), mandatory=True),
    Simple("NOM_CHAM", TEXT, default="DEPL", into=("DEPL", "VITE", "ACCE")),
    Simple("INST", REAL, doc="instant (tran_gene)"),
    Simple("FREQ", REAL, doc="frequency (harm_gene)"),
    Simple("INTERPOL", TEXT, default="NON", into=("NON", "LIN"),
           doc="interpolate between archived instants"),
    *criterion(),
    rules=(UN_PARMI("INST", "FREQ"),),
    result="vect_asse_gene",
    doc="The generalized vector of a transient at one instant.")

POST_DYNA_MODA_T = Command(
    "POST_DYNA_MODA_T",
    Simple("RESU_GENE", ("tran_gene",), mandatory=True),
    Factor("CHOC",
           Simple("INST_INIT", REAL, default=-1.0, doc="start of the analysed window"),
           Simple("INST_FIN", REAL, default=999.0, doc="end of the analysed window"),
           Simple("NB_BLOC", INT, default=1, doc="number of blocks of the statistics"),
           Simple("SEUIL_FORCE", REAL, default=0.0, doc="contact when |FN| exceeds it"),
           Simple("DUREE_REPOS", REAL, default=0.0,
                  doc="a choc ends after this long below the threshold"),
           Simple("OPTION", TEXT, default="USURE", into=("USURE", "IMPACT"),
                  doc="wear statistics or impact list"),
           Simple("NB_CLASSE", INT, default=10, doc="classes of the force histogram"),
           max=MANY, doc="statistics of the chocs"),
    Factor("RELA_EFFO_DEPL", Simple("NOEUD", NODE, mandatory=True),
           Simple("NOM_CMP", TEXT, mandatory=True),
           doc="phases of the RELA_EFFO_DEPL of the transient on (NOEUD, NOM_CMP)"),
    info(),
    title(),
    result="table",
    rules=(UN_PARMI("CHOC", "RELA_EFFO_DEPL"),),
    doc="Statistics of the chocs of a transient: wear (Archard power) or impacts.")

COMMANDS = (RECU_FONCTION, RECU_GENE, POST_DYNA_MODA_T)
