"""Modal analysis: MODE_ITER_SIMULT, MODE_ITER_INV, NORM_MODE, EXTR_MODE, INFO_MODE.

Facts from the reference code's version 11 stable catalog (2013, ``cataSTA11``): the
matrices are MATR_RIGI / MATR_MASS (the ≤ 2012 names MATR_A / MATR_B are a dialect rule);
defaults of the 2004 catalog that differ (NMAX_ITER_SHIFT 5, NPREC_SOLVEUR 8,
STOP_FREQ_VIDE) are noted in the keywords' docs. Ressort solves the generalized
symmetric eigenproblem K φ = ω² M φ directly, whatever METHODE says.
"""

from __future__ import annotations

from ressort.catalog.common import info, solver, title, yes_no
from ressort.catalog.schema import (
    EXCLUS,
    INT,
    MANY,
    NODE,
    NODE_GROUP,
    REAL,
    TEXT,
    UN_PARMI,
    All,
    Block,
    ByCondition,
    Command,
    Eq,
    Factor,
    In,
    Present,
    Simple,
    TypeIs,
)

_NO_EFFECT = "the eigensolver parameter of the reference code; no effect in Ressort"
_AJUSTE = ("AJUSTE: read by the re-run of the reference's secant and inverse iteration "
           "(inverse_iteration.py)")

MODE_ITER_SIMULT = Command(
    "MODE_ITER_SIMULT",
    Simple("METHODE", TEXT, default="SORENSEN", into=("TRI_DIAG", "JACOBI", "SORENSEN", "QZ"),
           doc="eigensolver of the reference code; Ressort uses a direct symmetric solver "
               "that gives the same modes"),
    Block(Eq("METHODE", "TRI_DIAG"),
          Simple("PREC_ORTHO", REAL, default=1.0e-12, val_min=0.0, doc=_NO_EFFECT),
          Simple("NMAX_ITER_ORTHO", INT, default=5, val_min=0, doc=_NO_EFFECT),
          Simple("PREC_LANCZOS", REAL, default=1.0e-8, val_min=0.0, doc=_NO_EFFECT),
          Simple("NMAX_ITER_QR", INT, default=30, val_min=0, doc=_NO_EFFECT)),
    Block(Eq("METHODE", "JACOBI"),
          Simple("PREC_BATHE", REAL, default=1.0e-10, val_min=0.0, doc=_NO_EFFECT),
          Simple("NMAX_ITER_BATHE", INT, default=40, val_min=0, doc=_NO_EFFECT),
          Simple("PREC_JACOBI", REAL, default=1.0e-2, val_min=0.0, doc=_NO_EFFECT),
          Simple("NMAX_ITER_JACOBI", INT, default=12, val_min=0, doc=_NO_EFFECT)),
    Block(Eq("METHODE", "SORENSEN"),
          Simple("PREC_SOREN", REAL, default=0.0, val_min=0.0, doc=_NO_EFFECT),
          Simple("NMAX_ITER_SOREN", INT, default=20, val_min=0, doc=_NO_EFFECT),
          Simple("PARA_ORTHO_SOREN", REAL, default=0.717, doc=_NO_EFFECT)),
    Block(Eq("METHODE", "QZ"),
          Simple("TYPE_QZ", TEXT, default="QZ_SIMPLE", into=("QZ_QR", "QZ_SIMPLE", "QZ_EQUI"),
                 doc=_NO_EFFECT)),
    Simple("TYPE_RESU", TEXT, default="DYNAMIQUE", into=("DYNAMIQUE", "MODE_FLAMB", "GENERAL"),
           unsupported={"MODE_FLAMB": "buckling modes are not supported"}),
    Simple("OPTION", TEXT, default="SANS", into=("MODE_RIGIDE", "SANS"),
           doc="MODE_RIGIDE (METHODE='TRI_DIAG' only): the reference seeds its Lanczos "
               "basis with the rigid-body modes; Ressort's solver finds the same modes"),
    Block(
        Eq("TYPE_RESU", "DYNAMIQUE"),
        Simple("MATR_RIGI", ("matr_asse_depl_r", "matr_asse_depl_c", "matr_asse_gene_r",
                             "matr_asse_gene_c", "matr_asse_pres_r"), mandatory=True,
               doc="stiffness matrix K (MATR_A before 2013)"),
        Simple("MATR_MASS", ("matr_asse_depl_r", "matr_asse_gene_r", "matr_asse_pres_r"),
               mandatory=True, doc="mass matrix M (MATR_B before 2013)"),
        Simple("MATR_AMOR", ("matr_asse_depl_r", "matr_asse_gene_r"),
               doc="damping C: the quadratic problem (λ²M + λC + K)φ = 0, complex modes"),
        Factor(
            "CALC_FREQ",
            Simple("OPTION", TEXT, default="PLUS_PETITE",
                   into=("PLUS_PETITE", "PLUS_GRANDE", "BANDE", "CENTRE", "TOUT"),
                   doc="PLUS_PETITE: the lowest; CENTRE: nearest FREQ; BANDE: all in "
                       "[f1, f2]; TOUT: all"),
            Block(Eq("OPTION", "PLUS_PETITE"),
                  Simple("NMAX_FREQ", INT, default=10, val_min=0, doc="number of modes")),
            Block(Eq("OPTION", "PLUS_GRANDE"),
                  Simple("NMAX_FREQ", INT, default=1, val_min=0, doc="number of modes")),
            Block(Eq("OPTION", "CENTRE"),
                  Simple("FREQ", REAL, mandatory=True, doc="centre frequency"),
                  Simple("AMOR_REDUIT", REAL),
                  Simple("NMAX_FREQ", INT, default=10, val_min=0, doc="number of modes")),
            Block(Eq("OPTION", "BANDE"),
                  Simple("FREQ", REAL, mandatory=True, min=2, max=2,
                         doc="the band [f1, f2], increasing"),
                  Simple("TABLE_FREQ", "table", unsupported="band tables are not supported")),
            Simple("APPROCHE", TEXT, default="REEL", into=("REEL", "IMAG", "COMPLEXE")),
            Simple("DIM_SOUS_ESPACE", INT, doc=_NO_EFFECT),
            Simple("COEF_DIM_ESPACE", INT, doc=_NO_EFFECT),
            Simple("NMAX_ITER_SHIFT", INT, default=3, val_min=0,
                   doc="BANDE: moves of a bound whose K − σM is singular (default 5 before "
                       "2013)"),
            Simple("PREC_SHIFT", REAL, default=5.0e-2, val_min=0.0,
                   doc="BANDE: relative move of a singular bound, doubled at each retry"),
            Simple("SEUIL_FREQ", REAL, default=1.0e-2, val_min=0.0,
                   doc="BANDE: a singular bound below this frequency (Hz) becomes ∓SEUIL_FREQ "
                       "(so rigid-body modes are counted)"),
            Simple("NPREC_SOLVEUR", INT, val_min=0, doc="version 10 keyword; " + _NO_EFFECT),
            status="d", rules=(EXCLUS("DIM_SOUS_ESPACE", "COEF_DIM_ESPACE"),),
            doc="which eigenfrequencies")),
    Block(Eq("TYPE_RESU", "GENERAL"),
          Simple("MATR_RIGI", ("matr_asse_depl_r",), mandatory=True,
                 doc="A of A x = λ B x (MATR_A, renamed by the mode-iter-matrices rule)"),
          Simple("MATR_MASS", ("matr_asse_depl_r",), mandatory=True,
                 doc="B of A x = λ B x (MATR_B, renamed likewise)"),
          Factor("CALC_CHAR_CRIT",
                 Simple("OPTION", TEXT, default="PLUS_PETITE",
                        into=("PLUS_PETITE", "CENTRE", "BANDE", "TOUT")),
                 Simple("NMAX_CHAR_CRIT", INT, default=10, val_min=0),
                 Simple("CHAR_CRIT", REAL, max=2),
                 Simple("APPROCHE", TEXT, default="REEL", into=("REEL",)),
                 status="d", open=True, doc="which eigenvalues λ"),
          doc="the generalized eigenproblem (ressort.commands.general_modes)"),
    Block(Eq("TYPE_RESU", "MODE_FLAMB"), open=True),
    solver(methods=("MULT_FRONT", "LDLT", "MUMPS", "GCPC", "PETSC")),
    Factor("VERI_MODE",
           yes_no("STOP_ERREUR", "OUI"), Simple("PREC_SHIFT", REAL, default=5.0e-3, val_min=0.0),
           Simple("SEUIL", REAL, default=1.0e-6, val_min=0.0,
                  doc="accepted a-posteriori error of the modes"),
           yes_no("STURM", "OUI", doc="Sturm count check of the range of the modes found, "
                  "widened by PREC_SHIFT"),
           status="d", doc="checks of the computed modes"),
    yes_no("STOP_BANDE_VIDE", "OUI", doc="error when no mode lies in the band"),
    yes_no("STOP_FREQ_VIDE", doc="version 10 name of STOP_BANDE_VIDE"),
    info(),
    title(),
    result=ByCondition((
        (Eq("TYPE_RESU", "GENERAL"), "mode_flamb"),
        (TypeIs("MATR_AMOR", ("matr_asse_depl_r",)), "mode_meca_c"),
        (All(Present("MATR_RIGI"), TypeIs("MATR_RIGI", ("matr_asse_depl_r",))), "mode_meca"),
        (TypeIs("MATR_RIGI", ("matr_asse_depl_c",)), "mode_meca_c"),
        (TypeIs("MATR_RIGI", ("matr_asse_pres_r",)), "mode_acou"),
        (TypeIs("MATR_RIGI", ("matr_asse_gene_r", "matr_asse_gene_c")), "mode_gene"),
    )),
    doc="Eigenmodes of K φ = ω² M φ on the free dofs, sorted by frequency; per mode FREQ, "
        "OMEGA2, MASS_GENE, RIGI_GENE.")

MODE_ITER_INV = Command(
    "MODE_ITER_INV",
    Simple("MATR_RIGI", ("matr_asse_depl_r", "matr_asse_gene_r", "matr_asse_pres_r"),
           mandatory=True, doc="stiffness matrix K (MATR_A before 2013)"),
    Simple("MATR_MASS", ("matr_asse_depl_r", "matr_asse_gene_r", "matr_asse_pres_r"),
           mandatory=True, doc="mass matrix M (MATR_B before 2013)"),
    Simple("MATR_AMOR", ("matr_asse_depl_r", "matr_asse_gene_r"),
           unsupported="quadratic (damped) eigenproblems are not supported"),
    Simple("TYPE_RESU", TEXT, default="DYNAMIQUE", into=("DYNAMIQUE", "MODE_FLAMB", "GENERAL"),
           unsupported={"MODE_FLAMB": "buckling modes are not supported",
                        "GENERAL": "general eigenproblems are not supported"}),
    Factor(
        "CALC_FREQ",
        Simple("OPTION", TEXT, default="AJUSTE", into=("SEPARE", "AJUSTE", "PROCHE"),
               doc="AJUSTE / SEPARE: every mode between the first and the last FREQ; "
                   "PROCHE: the mode nearest each FREQ"),
        Simple("FREQ", REAL, mandatory=True, max=MANY,
               doc="frequencies (Hz): the band's bounds (AJUSTE, SEPARE) or the shifts "
                   "(PROCHE)"),
        Simple("AMOR_REDUIT", REAL, max=MANY),
        Simple("NMAX_FREQ", INT, default=0, val_min=0,
               doc="AJUSTE / SEPARE: keep the lowest NMAX_FREQ (0: all)"),
        Simple("NMAX_ITER_SEPARE", INT, default=30, val_min=1, doc=_AJUSTE),
        Simple("PREC_SEPARE", REAL, default=1.0e-4, val_min=1.0e-70, doc=_AJUSTE),
        Simple("NMAX_ITER_AJUSTE", INT, default=15, val_min=1, doc=_AJUSTE),
        Simple("PREC_AJUSTE", REAL, default=1.0e-4, val_min=1.0e-70, doc=_AJUSTE),
        Simple("NMAX_ITER_SHIFT", INT, default=3, val_min=0, doc=_NO_EFFECT),
        Simple("PREC_SHIFT", REAL, default=5.0e-2, val_min=0.0, doc=_NO_EFFECT),
        Simple("SEUIL_FREQ", REAL, default=1.0e-2, val_min=0.0, doc=_NO_EFFECT),
        status="o", doc="where the modes are searched"),
    Factor("CALC_MODE",
           Simple("OPTION", TEXT, default="AUTO", into=("DIRECT", "RAYLEIGH", "AUTO"),
                  doc="RAYLEIGH: exact AJUSTE vectors; DIRECT, AUTO: " + _AJUSTE),
           Simple("PREC", REAL, default=1.0e-5, val_min=1.0e-70, doc=_AJUSTE),
           Simple("NMAX_ITER", INT, default=30, val_min=1, doc=_AJUSTE),
           status="d", doc="the inverse iterations (Ressort's SEPARE and PROCHE modes are "
                           "converged to machine precision; AJUSTE's are re-run)"),
    solver(methods=("MULT_FRONT", "LDLT", "MUMPS")),
    Factor("VERI_MODE",
           yes_no("STOP_ERREUR", "OUI"), Simple("SEUIL", REAL, default=1.0e-2, val_min=0.0),
           status="d", doc="checks of the computed modes"),
    info(),
    title(),
    result=ByCondition((
        (TypeIs("MATR_RIGI", ("matr_asse_gene_r",)), "mode_gene"),
        (Present("MATR_RIGI"), "mode_meca"),
    )),
    doc="Eigenmodes by inverse iteration: all modes in a band (AJUSTE, SEPARE) or the mode "
        "nearest each given frequency (PROCHE).")

_NORMS = ("MASS_GENE", "RIGI_GENE", "EUCL", "EUCL_TRAN", "TRAN", "TRAN_ROTA", "ROTA")

NORM_MODE = Command(
    "NORM_MODE",
    Simple("MODE", "mode_meca", mandatory=True, doc="the modes to normalise"),
    Simple("NORME", TEXT, into=_NORMS,
           doc="MASS_GENE: φᵀMφ = 1; RIGI_GENE: φᵀKφ = 1; TRAN / TRAN_ROTA / ROTA: largest "
               "translation / component / rotation = 1; EUCL / EUCL_TRAN: Euclidean norm 1"),
    Simple("NOEUD", NODE, doc="the node whose component NOM_CMP becomes 1"),
    Simple("GROUP_NO", NODE_GROUP, doc="a one-node group, like NOEUD"),
    Block(Present("NOEUD"), Simple("NOM_CMP", TEXT, mandatory=True)),
    Block(Present("GROUP_NO"), Simple("NOM_CMP", TEXT, mandatory=True)),
    Simple("AVEC_CMP", TEXT, max=MANY, doc="largest of these components = 1"),
    Simple("SANS_CMP", TEXT, max=MANY, doc="largest of the other components = 1"),
    Simple("MASSE", "matr_asse_depl_r", doc="mass matrix (default: the modes' own)"),
    Simple("RAIDEUR", "matr_asse_depl_r", doc="stiffness matrix (default: the modes' own)"),
    Simple("AMOR", "matr_asse_depl_r", unsupported="damped modes are not supported"),
    Factor("MODE_SIGNE", Simple("NOEUD", NODE), Simple("GROUP_NO", NODE_GROUP),
           Simple("NOM_CMP", TEXT, mandatory=True),
           Simple("SIGNE", TEXT, default="POSITIF", into=("NEGATIF", "POSITIF")),
           rules=(UN_PARMI("NOEUD", "GROUP_NO"),),
           doc="then flip each mode so that this component has this sign"),
    Simple("MASS_INER", "table", unsupported="MASS_INER tables are not supported"),
    info(),
    title(),
    result="mode_meca",
    reuse="optional",
    rules=(UN_PARMI("NORME", "NOEUD", "GROUP_NO", "AVEC_CMP", "SANS_CMP"),),
    doc="Re-normalise modes; also computes MASS_EFFE_UN_D* (effective mass / total mass).")

EXTR_MODE = Command(
    "EXTR_MODE",
    Factor("FILTRE_MODE",
           Simple("MODE", ("mode_meca", "mode_gene"), mandatory=True),
           Simple("TOUT_ORDRE", TEXT, into=("OUI", "NON")),
           Simple("NUME_ORDRE", INT, max=MANY), Simple("NUME_MODE", INT, max=MANY),
           Simple("NUME_MODE_EXCLU", INT, max=MANY),
           Simple("FREQ_MIN", REAL), Simple("CRIT_EXTR", TEXT, into=("MASS_EFFE_UN",
                                                                      "MASS_GENE")),
           Block(Present("FREQ_MIN"), Simple("FREQ_MAX", REAL, mandatory=True),
                 Simple("PRECISION", REAL, default=1.0e-3, val_min=0.0,
                        doc="absolute tolerance on the band (Hz)")),
           Block(Present("CRIT_EXTR"),
                 Simple("SEUIL", REAL), Simple("SEUIL_X", REAL), Simple("SEUIL_Y", REAL),
                 Simple("SEUIL_Z", REAL),
                 rules=(UN_PARMI("SEUIL", "SEUIL_X", "SEUIL_Y", "SEUIL_Z"),)),
           max=MANY, status="o",
           rules=(UN_PARMI("TOUT_ORDRE", "NUME_ORDRE", "NUME_MODE", "NUME_MODE_EXCLU",
                           "FREQ_MIN", "CRIT_EXTR"),),
           doc="modes to keep from one modal result"),
    Factor("IMPRESSION", Simple("CUMUL", TEXT, default="NON", into=("OUI", "NON")),
           Simple("CRIT_EXTR", TEXT, default="MASS_EFFE_UN", into=("MASS_EFFE_UN",
                                                                    "MASS_GENE")),
           doc="printing of cumulated effective masses; no effect in Ressort"),
    title(),
    result="mode_meca",
    doc="A modal result made of the modes selected from others, in the order given.")

def _dof_selection(name: str, doc: str, **extra) -> Factor:
    return Factor(
        name,
        Simple("TOUT", TEXT, into=("OUI",), doc="every dof (of the kind this factor needs)"),
        Simple("NOEUD", NODE, max=MANY), Simple("GROUP_NO", NODE_GROUP, max=MANY),
        Simple("TOUT_CMP", TEXT, into=("OUI",)),
        Simple("AVEC_CMP", TEXT, max=MANY), Simple("SANS_CMP", TEXT, max=MANY),
        max=MANY,
        rules=(UN_PARMI("TOUT", "NOEUD", "GROUP_NO"),
               UN_PARMI("TOUT_CMP", "AVEC_CMP", "SANS_CMP")),
        doc=doc, **extra)


MODE_STATIQUE = Command(
    "MODE_STATIQUE",
    Simple("MATR_RIGI", "matr_asse_depl_r", mandatory=True, doc="stiffness with its blocked dofs"),
    Simple("MATR_MASS", "matr_asse_depl_r", doc="mass (needed by PSEUDO_MODE)"),
    _dof_selection("MODE_STAT", "one mode per selected blocked dof: that dof 1, the other "
                                "blocked dofs 0, no force"),
    _dof_selection("FORCE_NODALE", "one mode per selected free dof: the response to a unit "
                                   "force on it"),
    Factor("PSEUDO_MODE", Simple("AXE", TEXT, max=3, into=("X", "Y", "Z"),
                                 doc="a unit acceleration along these axes"),
           Simple("DIRECTION", REAL, min=3, max=3,
                  unsupported="PSEUDO_MODE / DIRECTION is not supported; use AXE"),
           Simple("TOUT", TEXT, into=("OUI",), unsupported="use AXE"),
           Simple("NOEUD", NODE, max=MANY, unsupported="use AXE"),
           Simple("GROUP_NO", NODE_GROUP, max=MANY, unsupported="use AXE"),
           Simple("TOUT_CMP", TEXT, into=("OUI",)), Simple("AVEC_CMP", TEXT, max=MANY),
           Simple("SANS_CMP", TEXT, max=MANY), max=MANY,
           doc="static response to a unit acceleration: u = K⁻¹ M e"),
    Factor("MODE_INTERF", max=MANY, open=True,
           unsupported="interface modes (MODE_INTERF) are not supported"),
    solver(methods=("MULT_FRONT", "LDLT", "MUMPS", "GCPC", "PETSC")),
    info(),
    title(),
    result="mode_meca",
    doc="Static modes: imposed unit displacements of blocked dofs (MODE_STAT), unit forces "
        "(FORCE_NODALE), unit accelerations (PSEUDO_MODE).")

INFO_MODE = Command(
    "INFO_MODE",
    Simple("TYPE_MODE", TEXT, default="DYNAMIQUE",
           into=("DYNAMIQUE", "MODE_COMPLEXE", "MODE_FLAMB", "GENERAL"),
           unsupported={"MODE_COMPLEXE": "counting complex modes is not supported",
                        "MODE_FLAMB": "counting buckling modes is not supported",
                        "GENERAL": "counting general eigenproblems is not supported"}),
    Simple("MATR_RIGI", ("matr_asse_depl_r", "matr_asse_gene_r", "matr_asse_pres_r",
                         "matr_asse_depl_c", "matr_asse_gene_c"), mandatory=True,
           doc="stiffness matrix K"),
    Simple("MATR_MASS", ("matr_asse_depl_r", "matr_asse_gene_r", "matr_asse_pres_r"),
           mandatory=True, doc="mass matrix M"),
    Block(Eq("TYPE_MODE", "DYNAMIQUE"),
          Simple("FREQ", REAL, mandatory=True, min=2, max=MANY,
                 doc="increasing frequencies (Hz): one count per interval")),
    Block(In("TYPE_MODE", ("MODE_COMPLEXE", "MODE_FLAMB", "GENERAL")), open=True),
    Factor("COMPTAGE",
           Simple("METHODE", TEXT, default="AUTO", into=("AUTO", "STURM", "APM"),
                  unsupported={"APM": "argument-principle counting is not supported"},
                  doc="AUTO: a Sturm count for real symmetric matrices"),
           Simple("SEUIL_FREQ", REAL, default=1.0e-2, val_min=0.0,
                  doc="a singular bound below this frequency (Hz) becomes ∓SEUIL_FREQ"),
           Simple("PREC_SHIFT", REAL, default=5.0e-2, val_min=0.0,
                  doc="relative move of a singular bound, doubled at each retry"),
           Simple("NMAX_ITER_SHIFT", INT, default=3, val_min=0,
                  doc="moves of a singular bound"),
           status="d", open=True, doc="how the modes are counted"),
    solver(methods=("MULT_FRONT", "LDLT", "MUMPS")),
    Simple("NIVEAU_PARALLELISME", TEXT, default="COMPLET", into=("PARTIEL", "COMPLET"),
           doc=_NO_EFFECT),
    Factor("PARALLELISME_MACRO", open=True, doc=_NO_EFFECT),
    info(),
    title(),
    result="table",
    doc="How many eigenfrequencies each interval of FREQ holds (Sturm count of K − σM, "
        "bounds moved as the reference moves a singular shift); a table with NB_MODE.")

COMMANDS = (MODE_ITER_SIMULT, MODE_ITER_INV, NORM_MODE, EXTR_MODE, MODE_STATIQUE, INFO_MODE)
