"""Model commands: AFFE_MODELE, AFFE_CARA_ELEM (DISCRET), AFFE_CHAR_MECA (DDL_IMPO,
FORCE_NODALE).

Facts from the reference code's version 11 stable catalog (2013, ``cataSTA11``).
AFFE_MODELE's list of mechanical modelisations is abridged to the common ones (the full
list also holds the many thermo-hydro-mechanical variants); Ressort computes DIS_T and
DIS_TR. AFFE_CARA_ELEM is described for DISCRET, with the number of values each CARA
needs (the other element families are recognised and reported as not supported).
AFFE_CHAR_MECA is described for DDL_IMPO and FORCE_NODALE; its other loads are
recognised and reported as not supported. Note: FORCE_NODALE has no TOUT in the catalog.
"""

from __future__ import annotations

from ressort.catalog.common import cells, everything, info, nodes
from ressort.catalog.schema import (
    AU_MOINS_UN,
    CELL,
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
    In,
    Simple,
)

# ----------------------------------------------------------------------------- AFFE_MODELE

MECHANICAL_MODELISATIONS = (
    "2D_DIS_T", "2D_DIS_TR", "2D_FLUI_ABSO", "2D_FLUI_PESA", "2D_FLUI_STRU", "2D_FLUIDE",
    "3D", "3D_ABSO", "3D_FAISCEAU", "3D_FLUI_ABSO", "3D_FLUIDE", "3D_INCO", "3D_INCO_UP",
    "3D_SI", "3D_GRAD_EPSI", "3D_GRAD_VARI", "3D_GVNO", "3D_JOINT", "3D_INTERFACE",
    "3D_HM", "3D_THM", "3D_HHM", "3D_THHM", "AXIS", "AXIS_FLUI_STRU", "AXIS_FLUIDE",
    "AXIS_FOURIER", "AXIS_INCO", "AXIS_SI", "AXIS_GRAD_VARI", "AXIS_JOINT",
    "AXIS_INTERFACE", "AXIS_HM", "AXIS_THM", "BARRE", "2D_BARRE", "CABLE_GAINE", "C_PLAN",
    "C_PLAN_SI", "C_PLAN_GRAD_EPSI", "CABLE", "CABLE_POULIE", "COQUE_3D", "COQUE_AXIS",
    "COQUE_C_PLAN", "COQUE_D_PLAN", "D_PLAN", "D_PLAN_GRAD_EPSI", "D_PLAN_GRAD_VARI",
    "D_PLAN_ABSO", "D_PLAN_INCO", "D_PLAN_INCO_UP", "D_PLAN_SI", "D_PLAN_HM", "D_PLAN_THM",
    "PLAN_JOINT", "PLAN_INTERFACE", "DIS_T", "DIS_TR", "DKT", "DKTG", "DST", "FLUI_STRU",
    "GRILLE_EXCENTRE", "GRILLE_MEMBRANE", "MEMBRANE", "POU_C_T", "POU_D_E", "POU_D_EM",
    "POU_D_T", "POU_D_T_GD", "POU_D_TG", "POU_D_TGM", "Q4G", "Q4GG", "TUYAU_3M", "TUYAU_6M",
    "SHB",
)
SUPPORTED_MODELISATIONS = ("DIS_T", "DIS_TR", "POU_D_E", "POU_D_T", "BARRE", "2D_BARRE")

AFFE_MODELE = Command(
    "AFFE_MODELE",
    Simple("MAILLAGE", "maillage", doc="the mesh"),
    Simple("GRILLE", "grille", unsupported="XFEM grids are not supported"),
    info(),
    Simple("VERIF", TEXT, max=2, into=("MAILLE", "NOEUD")),
    Factor("GRANDEUR_CARA",
           Simple("LONGUEUR", REAL, val_min=0.0), Simple("PRESSION", REAL, val_min=0.0),
           Simple("TEMPERATURE", REAL, val_min=0.0),
           doc="characteristic sizes for error estimators; no effect in Ressort"),
    Factor("AFFE_SOUS_STRUC", everything(), Simple("SUPER_MAILLE", CELL, max=MANY),
           Simple("PHENOMENE", TEXT, default="MECANIQUE", into=("MECANIQUE",)),
           rules=(UN_PARMI("TOUT", "SUPER_MAILLE"),),
           unsupported="static substructuring (super-cells) is not supported"),
    Factor(
        "AFFE",
        everything(), *cells(), *nodes(),
        Simple("PHENOMENE", TEXT, mandatory=True, into=("MECANIQUE", "THERMIQUE", "ACOUSTIQUE"),
               unsupported={"THERMIQUE": "only mechanics is computed by Ressort",
                            "ACOUSTIQUE": "only mechanics is computed by Ressort"}),
        Block(Eq("PHENOMENE", "MECANIQUE"),
              Simple("MODELISATION", TEXT, mandatory=True, max=MANY,
                     into=MECHANICAL_MODELISATIONS,
                     unsupported={m: "Ressort computes discrete elements (DIS_T, DIS_TR), straight "
                                     "beams (POU_D_E, POU_D_T) and bars (BARRE, 2D_BARRE) only"
                                  for m in MECHANICAL_MODELISATIONS
                                  if m not in SUPPORTED_MODELISATIONS},
                     doc="DIS_T: translations DX DY DZ per node; DIS_TR: plus rotations; "
                         "POU_D_E / POU_D_T: Euler / Timoshenko beams on SEG2 (6 dofs per "
                         "node); BARRE: bars (DX DY DZ); 2D_BARRE: bars in the plane (DX DY)")),
        Block(Eq("PHENOMENE", "THERMIQUE"),
              Simple("MODELISATION", TEXT, mandatory=True, max=MANY,
                     into=("3D", "3D_DIAG", "AXIS", "AXIS_DIAG", "AXIS_FOURIER", "COQUE",
                           "COQUE_AXIS", "COQUE_PLAN", "PLAN", "PLAN_DIAG"))),
        Block(Eq("PHENOMENE", "ACOUSTIQUE"),
              Simple("MODELISATION", TEXT, mandatory=True, max=MANY, into=("3D", "PLAN"))),
        max=MANY, rules=(UN_PARMI("TOUT", "GROUP_MA", "GROUP_NO", "MAILLE", "NOEUD"),),
        doc="finite elements per part of the mesh; on nodes, point elements are created"),
    Factor("PARTITION",
           Simple("PARALLELISME", TEXT, default="GROUP_ELEM",
                  into=("MAIL_CONTIGU", "MAIL_DISPERSE", "CENTRALISE", "GROUP_ELEM")),
           Block(In("PARALLELISME", ("MAIL_DISPERSE", "MAIL_CONTIGU")),
                 Simple("CHARGE_PROC0_MA", INT, default=100, val_min=0, val_max=100)),
           status="d", doc="parallel distribution; no effect in Ressort"),
    Simple("VERI_JACOBIEN", TEXT, default="OUI", into=("OUI", "NON")),
    result="modele",
    rules=(AU_MOINS_UN("AFFE", "AFFE_SOUS_STRUC"), UN_PARMI("MAILLAGE", "GRILLE")),
    doc="Assign finite elements (discrete elements, beams, bars) to a mesh.")

# ----------------------------------------------------------------------------- AFFE_CARA_ELEM

_ONLY_DISCRET = ("only DISCRET, POUTRE, BARRE and ORIENTATION characteristics are supported "
                 "by Ressort")

BEAM_CARAS = {
    "CERCLE": ("R", "EP"),
    "RECTANGLE": ("H", "HY", "HZ", "EP", "EPY", "EPZ"),
    "GENERALE": ("A", "IY", "IZ", "AY", "AZ", "EY", "EZ", "JX", "RY", "RZ", "RT", "JG",
                 "IYR2", "IZR2", "AI"),
}


def _section_blocks() -> tuple[Block, ...]:
    return tuple(
        Block(Eq("SECTION", section),
              Simple("CARA", TEXT, mandatory=True, max=len(names), into=names,
                     doc="names of the section values: " + " ".join(names)),
              Simple("VALE", REAL, mandatory=True, max=len(names),
                     doc="one value per CARA name"))
        for section, names in BEAM_CARAS.items())


def _section_factor(name: str, doc: str) -> Factor:
    return Factor(
        name, *cells(),
        Simple("SECTION", TEXT, mandatory=True, into=tuple(BEAM_CARAS),
               doc="CERCLE (R, EP), RECTANGLE (H or HY HZ, EP...), GENERALE (A, IY, IZ, JX...)"),
        *(() if name == "BARRE" else (
            Simple("VARI_SECT", TEXT, default="CONSTANT",
                   into=("CONSTANT", "HOMOTHETIQUE", "AFFINE"),
                   unsupported={"HOMOTHETIQUE": "variable sections are not supported",
                                "AFFINE": "variable sections are not supported"}),
            Simple("PREC_AIRE", REAL, default=0.01, doc="no effect in Ressort"),
            Simple("PREC_INERTIE", REAL, default=0.1, doc="no effect in Ressort"))),
        *_section_blocks(),
        max=MANY, rules=(UN_PARMI("MAILLE", "GROUP_MA"),), doc=doc)

# (CARA values, number of values, may be given on nodes)
DISCRET_CARAS = (
    (("K_T_D_N", "A_T_D_N"), 3, True),
    (("K_T_D_L", "A_T_D_L"), 3, False),
    (("K_TR_D_N", "A_TR_D_N"), 6, True),
    (("K_TR_D_L", "A_TR_D_L"), 6, False),
    (("K_T_N", "A_T_N", "M_T_N"), 6, True),
    (("K_T_L", "A_T_L", "M_T_L"), 21, False),
    (("K_TR_N", "A_TR_N", "M_TR_N"), 21, True),
    (("K_TR_L", "A_TR_L", "M_TR_L"), 78, False),
    (("M_T_D_N",), 1, True),
    (("M_T_D_L",), 1, True),
    (("M_TR_D_N",), 10, True),
    (("M_TR_D_L",), 4, True),
)
ALL_CARAS = tuple(c for caras, _, _ in DISCRET_CARAS for c in caras)
# SYME='NON': the full matrices, n × n values
FULL_DISCRET_CARAS = (
    (("K_T_N", "A_T_N", "M_T_N"), 9, True),
    (("K_T_L", "A_T_L", "M_T_L"), 36, False),
    (("K_TR_N", "A_TR_N", "M_TR_N"), 36, True),
    (("K_TR_L", "A_TR_L", "M_TR_L"), 144, False),
)
FULL_CARAS = tuple(c for caras, _, _ in FULL_DISCRET_CARAS for c in caras)


def _discret_block(caras: tuple[str, ...], count: int, on_nodes: bool) -> Block:
    where = (*cells(), *nodes()) if on_nodes else cells()
    names = [entry.name for entry in where]
    shape = {1: "1 value", 3: "3 values (diagonal)", 4: "4 values", 6: "6 values",
             10: "10 values", 21: "21 values (upper triangle by columns)",
             78: "78 values (upper triangle by columns)"}.get(
                 count, f"{count} values (the whole matrix by columns)")
    return Block(In("CARA", caras), *where,
                 Simple("VALE", REAL, mandatory=True, min=count, max=count,
                        doc=f"{shape}"),
                 rules=(UN_PARMI(*names),),
                 doc=("on nodes or cells" if on_nodes else "on 2-node cells"))


_OTHER_ELEMENTS = ("COQUE", "CABLE", "DISCRET_2D", "MASSIF", "GRILLE",
                   "MEMBRANE", "MULTIFIBRE", "RIGI_PARASOL", "POUTRE_FLUI",
                   "DEFI_ARC", "ASSE_GRIL", "MASS_AJOU", "MASS_REP")

AFFE_CARA_ELEM = Command(
    "AFFE_CARA_ELEM",
    Simple("MODELE", "modele", mandatory=True),
    info(),
    Simple("VERIF", TEXT, max=MANY, into=("MAILLE", "NOEUD")),
    Factor(
        "DISCRET",
        Simple("REPERE", TEXT, into=("LOCAL", "GLOBAL"),
               doc="frame of the values; LOCAL on a 2-node cell is the element axis frame"),
        Simple("AMOR_HYST", REAL, doc="hysteretic loss factor η of the K_* kinds of this "
               "occurrence (RIGI_MECA_HYST: (1 + iη)K); no effect on M_* and A_*"),
        Simple("SYME", TEXT, default="OUI", into=("OUI", "NON"),
               doc="NON: the whole matrix is given, column by column (it must still be "
                   "symmetric for the modes)"),
        Block(Eq("SYME", "OUI"),
              Simple("CARA", TEXT, mandatory=True, into=ALL_CARAS,
                     doc="K_ stiffness, M_ mass, A_ damping; _T_ translations, _TR_ with "
                         "rotations; _D_ diagonal; _N on a node, _L on a 2-node cell"),
              *(_discret_block(caras, count, on_nodes)
                for caras, count, on_nodes in DISCRET_CARAS)),
        Block(Eq("SYME", "NON"),
              Simple("CARA", TEXT, mandatory=True, into=FULL_CARAS,
                     doc="the non-diagonal kinds (a diagonal one is symmetric)"),
              *(_discret_block(caras, count, on_nodes)
                for caras, count, on_nodes in FULL_DISCRET_CARAS)),
        max=MANY, doc="discrete element matrices (one CARA per occurrence)"),
    _section_factor("POUTRE", "beam sections (POU_D_E, POU_D_T), constant along each cell"),
    _section_factor("BARRE", "bar sections (BARRE, 2D_BARRE): only the area is used"),
    Factor("ORIENTATION", *cells(), *nodes(),
           Simple("CARA", TEXT, mandatory=True,
                  into=("VECT_Y", "ANGL_VRIL", "ANGL_NAUT", "VECT_X_Y", "GENE_TUYAU"),
                  unsupported={"GENE_TUYAU": "pipe elements are not supported"},
                  doc="ANGL_VRIL (roll, degrees) and VECT_Y on segments; ANGL_NAUT (3 angles, "
                      "degrees) and VECT_X_Y on points or zero-length segments"),
           Simple("VALE", REAL, mandatory=True, max=6),
           Simple("PRECISION", REAL), Simple("CRITERE", TEXT, into=("RELATIF", "ABSOLU")),
           max=MANY, rules=(UN_PARMI("MAILLE", "GROUP_MA", "NOEUD", "GROUP_NO"),),
           doc="local frames of elements (nautical angles)"),
    *(Factor(name, max=MANY, open=True, unsupported=_ONLY_DISCRET) for name in _OTHER_ELEMENTS),
    Simple("GEOM_FIBRE", "gfibre", unsupported=_ONLY_DISCRET),
    result="cara_elem",
    rules=(AU_MOINS_UN("POUTRE", "BARRE", "COQUE", "CABLE", "DISCRET", "DISCRET_2D", "MASSIF",
                       "GRILLE", "MEMBRANE", "MULTIFIBRE", "RIGI_PARASOL"),
           EXCLUS("DISCRET", "DISCRET_2D")),
    doc="Element characteristics: DISCRET matrices, POUTRE and BARRE sections, ORIENTATION.")

# ----------------------------------------------------------------------------- AFFE_CHAR_MECA

_ONLY_DDL_FORCE = "only DDL_IMPO, LIAISON_DDL and FORCE_NODALE loads are supported by Ressort"
_OTHER_DOFS = ("GRX", "PRES", "PHI", "TEMP", "PRE1", "PRE2", "GONF", "H1X", "H1Y", "H1Z",
               "E1X", "E1Y", "E1Z", "LAGS_C", "GLIS")
_MECHANICAL_DOFS = ("DX", "DY", "DZ", "DRX", "DRY", "DRZ")
_OTHER_LOADS = ("PESANTEUR", "ROTATION", "DDL_POUTRE", "FACE_IMPO", "CHAMNO_IMPO",
                "ARETE_IMPO", "LIAISON_OBLIQUE", "LIAISON_GROUP",
                "LIAISON_MAIL", "LIAISON_CYCL", "LIAISON_SOLIDE", "LIAISON_ELEM",
                "LIAISON_UNIF", "LIAISON_CHAMNO", "LIAISON_RBE3", "LIAISON_INTERF",
                "FORCE_FACE", "FORCE_ARETE", "FORCE_CONTOUR", "FORCE_INTERNE", "PRE_SIGM",
                "PRES_REP", "EFFE_FOND", "PRE_EPSI", "FORCE_POUTRE", "FORCE_TUYAU",
                "FORCE_COQUE", "LIAISON_COQUE", "RELA_CINE_BP", "FORCE_ELEC", "INTE_ELEC",
                "IMPE_FACE", "VITE_FACE", "ONDE_FLUI", "FLUX_THM_REP", "FORCE_SOL")
_EXCLUSIONS = "SANS_* exclusions are not supported yet"

AFFE_CHAR_MECA = Command(
    "AFFE_CHAR_MECA",
    Simple("VERI_NORM", TEXT, default="OUI", into=("OUI", "NON")),
    Simple("MODELE", "modele", mandatory=True),
    Simple("EVOL_CHAR", "evol_char", unsupported=_ONLY_DDL_FORCE),
    Simple("VECT_ASSE", "cham_no", unsupported=_ONLY_DDL_FORCE),
    Factor(
        "DDL_IMPO",
        everything(), *nodes(), *cells(),
        Simple("SANS_GROUP_MA", "grma", max=MANY, unsupported=_EXCLUSIONS),
        Simple("SANS_MAILLE", "ma", max=MANY, unsupported=_EXCLUSIONS),
        Simple("SANS_GROUP_NO", "grno", max=MANY, unsupported=_EXCLUSIONS),
        Simple("SANS_NOEUD", "no", max=MANY, unsupported=_EXCLUSIONS),
        Simple("LIAISON", TEXT, into=("ENCASTRE",), doc="block every dof of the nodes"),
        *(Simple(dof, REAL, doc="imposed value") for dof in _MECHANICAL_DOFS),
        *(Simple(dof, REAL, unsupported="only DX DY DZ DRX DRY DRZ exist on discrete "
                                        "elements") for dof in _OTHER_DOFS),
        max=MANY,
        rules=(AU_MOINS_UN("TOUT", "GROUP_MA", "MAILLE", "GROUP_NO", "NOEUD"),
               AU_MOINS_UN(*_MECHANICAL_DOFS, *_OTHER_DOFS, "LIAISON")),
        doc="imposed dofs; later occurrences override earlier ones"),
    Factor(
        "FORCE_NODALE",
        *nodes(),
        *(Simple(component, REAL) for component in ("FX", "FY", "FZ", "MX", "MY", "MZ")),
        Simple("ANGL_NAUT", REAL, max=3,
               unsupported="forces given in a rotated frame are not supported yet"),
        max=MANY,
        rules=(AU_MOINS_UN("GROUP_NO", "NOEUD"),
               AU_MOINS_UN("FX", "FY", "FZ", "MX", "MY", "MZ")),
        doc="nodal forces and moments"),
    Factor(
        "LIAISON_DDL",
        Simple("GROUP_NO", "grno", max=MANY, doc="node groups, one node per DDL entry"),
        Simple("NOEUD", "no", max=MANY, doc="nodes, one per DDL entry"),
        Simple("DDL", TEXT, mandatory=True, max=MANY, doc="the component of each node"),
        Simple("COEF_MULT", REAL, mandatory=True, max=MANY, doc="the coefficient of each"),
        Simple("COEF_IMPO", REAL, mandatory=True, doc="the right-hand side"),
        max=MANY, rules=(UN_PARMI("GROUP_NO", "NOEUD"),),
        doc="linear relations Σ COEF_MULT · u(NOEUD, DDL) = COEF_IMPO"),
    *(Factor(name, max=MANY, open=True, unsupported=_ONLY_DDL_FORCE) for name in _OTHER_LOADS),
    info(),
    result="char_meca",
    rules=(AU_MOINS_UN("EVOL_CHAR", "DDL_IMPO", "FORCE_NODALE", "VECT_ASSE", "LIAISON_DDL",
                       *_OTHER_LOADS),),
    doc="Mechanical loads and boundary conditions: imposed dofs and nodal forces.")

COMMANDS = (AFFE_MODELE, AFFE_CARA_ELEM, AFFE_CHAR_MECA)
