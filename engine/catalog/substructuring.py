"""Dynamic sub-structuring: DEFI_INTERF_DYNA, DEFI_BASE_MODALE, MACR_ELEM_DYNA,
IMPR_MACR_ELEM, DEFI_MODELE_GENE, ASSE_MATR_GENE, ASSE_VECT_GENE, DEFI_SQUELETTE,
REST_SOUS_STRUC.

Facts (keywords, defaults, allowed values) from the reference code's 2013 catalogs, as
restated in substructuring.md; NUME_DDL_GENE(MODELE_GENE) stays in the projection family.
"""

from __future__ import annotations

from ressort.catalog.common import cells, criterion, everything, info, nodes, title
from ressort.catalog.schema import (
    EXCLUS,
    INT,
    MANY,
    REAL,
    TEXT,
    UN_PARMI,
    ByType,
    Command,
    Factor,
    Simple,
)

_KINDS = ("MNEAL", "CRAIGB", "CB_HARMO", "AUCUN")
_COMPONENTS = ("DX", "DY", "DZ", "DRX", "DRY", "DRZ", "GRX", "GLIS", "PRES", "PRE1")
_HARM = "harmonic sub-structuring results are not supported"

DEFI_INTERF_DYNA = Command(
    "DEFI_INTERF_DYNA",
    Simple("NUME_DDL", "nume_ddl", mandatory=True, doc="the sub-structure's numbering"),
    Factor("INTERFACE",
           Simple("NOM", TEXT, doc="starts a new interface; occurrences without NOM extend "
                                   "the previous one"),
           Simple("TYPE", TEXT, into=_KINDS, doc="kind of the static modes (with NOM)"),
           *nodes(),
           Simple("MASQUE", TEXT, max=MANY, into=_COMPONENTS,
                  doc="components not coupled (no static mode)"),
           min=1, max=MANY, status="o", rules=(UN_PARMI("NOEUD", "GROUP_NO"),),
           doc="interfaces: nodes and masked components"),
    Simple("FREQ", REAL, default=1.0, doc="shift frequency of CB_HARMO modes (Hz)"),
    info(),
    result="interf_dyna_clas",
    doc="Interfaces of a sub-structure and the static modes they call for (§2).")

DEFI_BASE_MODALE = Command(
    "DEFI_BASE_MODALE",
    Factor("CLASSIQUE",
           Simple("INTERF_DYNA", "interf_dyna_clas", mandatory=True),
           Simple("MODE_MECA", "mode_meca", mandatory=True, max=MANY),
           Simple("NMAX_MODE", INT, max=MANY, default=10, doc="dynamic modes kept"),
           doc="Craig–Bampton / MacNeal basis: eigenmodes + static interface modes"),
    Factor("RITZ",
           Simple("MODE_MECA", "mode_meca", max=MANY),
           Simple("BASE_MODALE", "mode_meca"),
           Simple("MODE_INTF", ("mode_meca", "mult_elas")),
           Simple("NMAX_MODE", INT, max=MANY),
           max=2, rules=(UN_PARMI("MODE_MECA", "BASE_MODALE", "MODE_INTF"),),
           doc="vectors of occurrence 1, then the first NMAX_MODE of MODE_INTF"),
    Simple("NUME_REF", "nume_ddl"),
    Simple("INTERF_DYNA", "interf_dyna_clas"),
    Simple("ORTHO", TEXT, default="NON", into=("OUI", "NON"),
           unsupported={"OUI": "orthonormalisation of a RITZ basis is not supported"}),
    Simple("MATRICE", ("matr_asse_depl_r",)),
    Factor("DIAG_MASS", Simple("MODE_MECA", "mode_meca", max=MANY),
           Simple("MODE_STAT", "mode_meca"), unsupported="DIAG_MASS is not supported"),
    Factor("ORTHO_BASE", Simple("BASE", "mode_meca"), unsupported="ORTHO_BASE is not supported"),
    info(),
    title(),
    result="mode_meca",
    reuse="optional",
    rules=(UN_PARMI("CLASSIQUE", "RITZ", "DIAG_MASS", "ORTHO_BASE"),),
    doc="A reduced basis of a sub-structure (§3).")

MACR_ELEM_DYNA = Command(
    "MACR_ELEM_DYNA",
    Simple("BASE_MODALE", "mode_meca", mandatory=True),
    Simple("MATR_RIGI", "matr_asse_depl_r"),
    Simple("MATR_MASS", "matr_asse_depl_r"),
    Simple("MATR_AMOR", "matr_asse_depl_r"),
    Simple("AMOR_REDUIT", REAL, max=MANY, doc="c_i = 2 ξ_i ω_i m_i on the dynamic modes"),
    Simple("OPTION", TEXT, default="CLASSIQUE", into=("CLASSIQUE", "RITZ", "DIAG_MASS")),
    Simple("SANS_GROUP_NO", TEXT, unsupported="SANS_GROUP_NO is not supported"),
    rules=(EXCLUS("MATR_AMOR", "AMOR_REDUIT"),),
    result="macr_elem_dyna",
    doc="Stiffness, mass (and damping) projected on a reduced basis (§4).")

IMPR_MACR_ELEM = Command(
    "IMPR_MACR_ELEM",
    Simple("MACR_ELEM_DYNA", "macr_elem_dyna", mandatory=True),
    Simple("FORMAT", TEXT, default="IDEAS", into=("IDEAS", "MISS_3D", "PLEXUS")),
    Simple("UNITE", INT, default=30),
    Simple("VERSION", INT, default=5),
    Simple("IMPR_MODE_MECA", TEXT, default="NON", into=("OUI", "NON")),
    Simple("IMPR_MODE_STAT", TEXT, default="NON", into=("OUI", "NON")),
    Simple("SOUS_TITRE", TEXT, max=MANY),
    Simple("AMOR_REDUIT", REAL, max=MANY),
    Simple("GROUP_MA_INTERF", TEXT, max=MANY),
    info(),
    kind="procedure",
    doc="Print a macro-element (no reference deck tests the file; Ressort writes a "
        "summary of its matrices, §14).")

DEFI_MODELE_GENE = Command(
    "DEFI_MODELE_GENE",
    Factor("SOUS_STRUC",
           Simple("NOM", TEXT, mandatory=True),
           Simple("MACR_ELEM_DYNA", "macr_elem_dyna", mandatory=True),
           Simple("ANGL_NAUT", REAL, min=3, max=3, default=(0.0, 0.0, 0.0),
                  doc="nautical angles (degrees)"),
           Simple("TRANS", REAL, min=3, max=3, default=(0.0, 0.0, 0.0)),
           min=2, max=MANY, status="o", doc="sub-structures, in numbering order"),
    Factor("LIAISON",
           Simple("SOUS_STRUC_1", TEXT, mandatory=True),
           Simple("INTERFACE_1", TEXT, mandatory=True),
           Simple("SOUS_STRUC_2", TEXT, mandatory=True),
           Simple("INTERFACE_2", TEXT, mandatory=True),
           Simple("GROUP_MA_MAIT_1", TEXT, max=MANY,
                  unsupported="incompatible interface meshes are not supported"),
           Simple("MAILLE_MAIT_1", TEXT, max=MANY,
                  unsupported="incompatible interface meshes are not supported"),
           Simple("GROUP_MA_MAIT_2", TEXT, max=MANY,
                  unsupported="incompatible interface meshes are not supported"),
           Simple("MAILLE_MAIT_2", TEXT, max=MANY,
                  unsupported="incompatible interface meshes are not supported"),
           Simple("OPTION", TEXT, default="CLASSIQUE", into=("REDUIT", "CLASSIQUE"),
                  unsupported={"REDUIT": "OPTION='REDUIT' liaisons are not supported"}),
           min=1, max=MANY, status="o"),
    Factor("VERIF",
           Simple("STOP_ERREUR", TEXT, default="OUI", into=("OUI", "NON")),
           Simple("PRECISION", REAL, default=1.0e-3),
           Simple("CRITERE", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU")),
           status="d", doc="the pairing check of the interface nodes (§5.3)"),
    result="modele_gene",
    doc="A generalized model: placed sub-structures and their liaisons (§5).")

ASSE_MATR_GENE = Command(
    "ASSE_MATR_GENE",
    Simple("NUME_DDL_GENE", "nume_ddl_gene", mandatory=True),
    Simple("METHODE", TEXT, default="CLASSIQUE", into=("CLASSIQUE", "INITIAL"),
           unsupported={"INITIAL": "cyclic assembly is not supported"}),
    Simple("OPTION", TEXT, mandatory=True,
           into=("RIGI_GENE", "RIGI_GENE_C", "MASS_GENE", "AMOR_GENE"),
           unsupported={"RIGI_GENE_C": "complex generalized stiffness is not supported"}),
    result="matr_asse_gene_r",
    doc="A generalized model's matrix, Lagrange terms included (§7).")

ASSE_VECT_GENE = Command(
    "ASSE_VECT_GENE",
    Simple("NUME_DDL_GENE", "nume_ddl_gene", mandatory=True),
    Simple("METHODE", TEXT, default="CLASSIQUE", into=("CLASSIQUE", "INITIAL")),
    Factor("CHAR_SOUS_STRUC",
           Simple("SOUS_STRUC", TEXT, mandatory=True),
           Simple("VECT_ASSE", "cham_no", mandatory=True,
                  doc="the load on the sub-structure's numbering, in its own frame"),
           min=1, max=MANY, status="o"),
    result="vect_asse_gene",
    doc="A load projected on each loaded sub-structure's basis (§8).")

DEFI_SQUELETTE = Command(
    "DEFI_SQUELETTE",
    Simple("MODELE_GENE", "modele_gene", mandatory=True),
    Factor("SOUS_STRUC",
           Simple("NOM", TEXT, mandatory=True),
           everything(),
           *cells(),
           min=1, max=MANY, status="o",
           rules=(UN_PARMI("TOUT", "MAILLE", "GROUP_MA"),)),
    Simple("CYCLIQUE", TEXT, unsupported="cyclic skeletons are not supported"),
    Simple("RECO_GLOBAL", TEXT, unsupported="RECO_GLOBAL is not supported"),
    Simple("NOM_GROUP_MA", TEXT, unsupported="NOM_GROUP_MA is not supported"),
    Simple("EXCLUSIF", TEXT, unsupported="EXCLUSIF is not supported"),
    info(),
    result="squelette",
    doc="The visualisation mesh of a generalized model (§13).")

REST_SOUS_STRUC = Command(
    "REST_SOUS_STRUC",
    Simple("RESU_GENE", ("tran_gene", "mode_gene", "harm_gene"), mandatory=True),
    Simple("SQUELETTE", "squelette"),
    Simple("SOUS_STRUC", TEXT),
    Simple("SECTEUR", INT, unsupported="cyclic restitution is not supported"),
    Simple("MODE_MECA", "mode_meca"),
    Simple("TOUT_ORDRE", TEXT, into=("OUI",)),
    Simple("NUME_ORDRE", INT, max=MANY),
    Simple("TOUT_INST", TEXT, into=("OUI",)),
    Simple("INST", REAL, max=MANY),
    Simple("LIST_INST", "listr8"),
    Simple("FREQ", REAL, max=MANY, unsupported=_HARM),
    Simple("LIST_FREQ", "listr8", unsupported=_HARM),
    *criterion(),
    Simple("INTERPOL", TEXT, default="NON", into=("NON", "LIN")),
    Simple("TOUT_CHAM", TEXT, into=("OUI",)),
    Simple("NOM_CHAM", TEXT, max=MANY, default="ACCE", into=("DEPL", "VITE", "ACCE")),
    *nodes(),
    *cells(),
    title(),
    result=ByType("RESU_GENE", {"tran_gene": "dyna_trans", "mode_gene": "mode_meca",
                                "harm_gene": "dyna_harmo"}),
    rules=(UN_PARMI("SQUELETTE", "SOUS_STRUC", "SECTEUR"),
           EXCLUS("TOUT_ORDRE", "NUME_ORDRE", "TOUT_INST", "INST", "LIST_INST", "FREQ",
                  "LIST_FREQ"),
           EXCLUS("TOUT_CHAM", "NOM_CHAM")),
    doc="A generalized result restored on one sub-structure or on the skeleton (§12).")

COMMANDS = (DEFI_INTERF_DYNA, DEFI_BASE_MODALE, MACR_ELEM_DYNA, IMPR_MACR_ELEM,
            DEFI_MODELE_GENE, ASSE_MATR_GENE, ASSE_VECT_GENE, DEFI_SQUELETTE,
            REST_SOUS_STRUC)
