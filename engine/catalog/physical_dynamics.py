"""The DYNA_VIBRA branches other than the generalized transient: BASE_CALCUL='PHYS' with
TYPE_CALCUL='TRAN' (the reference's DYNA_LINE_TRAN) and TYPE_CALCUL='HARM' on either
basis (DYNA_LINE_HARM).

Facts from the 2013 catalogs dyna_vibra, dyna_line_tran and dyna_line_harm
(seismic_phys_harm.md §2.1, §3.1): the schemes of the physical transient (NEWMARK with
BETA 0.25 / GAMMA 0.5, WILSON with THETA 1.4, DIFF_CENTRE, ADAPT_ORDRE2), the INCREMENT
defaults DYNA_VIBRA passes on (COEF_DIVI_PAS 1.3333334...), EXCIT by VECT_ASSE or
CHARGE with one of FONC_MULT / COEF_MULT / ACCE; in harmonic response one of
FONC_MULT, FONC_MULT_C, COEF_MULT, COEF_MULT_C per excitation, PHAS_DEG and PUIS_PULS
(default 0), FREQ or LIST_FREQ, MATR_AMOR or AMOR_MODAL.
"""

from __future__ import annotations

from ressort.catalog.common import criterion, info, title
from ressort.catalog.schema import (
    COMPLEX,
    EXCLUS,
    FUNCTION_TYPES,
    INT,
    MANY,
    NODE,
    NODE_GROUP,
    PRESENT_PRESENT,
    REAL,
    TEXT,
    UN_PARMI,
    Block,
    Eq,
    Factor,
    Present,
    Simple,
)


def increment_instants() -> tuple:
    """INCREMENT's instants, shared by the transients of both bases: a list of instants
    (cut at NUME_FIN or INST_FIN) or a step PAS from INST_INIT to INST_FIN."""
    return (
        Simple("LIST_INST", "listr8", doc="the instants"),
        Block(Present("LIST_INST"),
              Simple("NUME_FIN", INT), Simple("INST_FIN", REAL),
              rules=(EXCLUS("NUME_FIN", "INST_FIN"),)),
        Simple("PAS", REAL, doc="time step"),
        Block(Present("PAS"),
              Simple("INST_INIT", REAL, doc="first instant (0 or the initial state's)"),
              Simple("INST_FIN", REAL, mandatory=True, doc="last instant")),
    )


def adaptive_step_keywords() -> tuple:
    """INCREMENT's step-control keywords of ADAPT_ORDRE2 (both bases), with the 2013
    catalog's defaults."""
    return (
        Simple("VITE_MIN", TEXT, default="NORM", into=("MAXI", "NORM")),
        Simple("COEF_MULT_PAS", REAL, default=1.1),
        Simple("COEF_DIVI_PAS", REAL, default=1.3333334),
        Simple("PAS_LIMI_RELA", REAL, default=1.0e-6),
        Simple("NB_POIN_PERIODE", INT, default=50),
        Simple("NMAX_ITER_PAS", INT, default=16),
    )

PHYS_SCHEMES = ("NEWMARK", "WILSON", "DIFF_CENTRE", "ADAPT_ORDRE2")
_MATRICES = ("matr_asse_depl_r",)
_HARM_MATRICES = ("matr_asse_depl_r", "matr_asse_depl_c", "matr_asse_gene_r",
                  "matr_asse_gene_c", "matr_asse_pres_r", "matr_asse_pres_c")
_COMPLEX_FUNCTIONS = ("fonction_c", "fonction", "formule", "formule_c")


def _common_model_keywords() -> tuple:
    return (
        Simple("MODELE", "modele", doc="the model (needed by EXCIT / CHARGE)"),
        Simple("CHAM_MATER", "cham_mater"),
        Simple("CARA_ELEM", "cara_elem"),
        Factor("SOLVEUR", Simple("METHODE", TEXT, default="MULT_FRONT",
                                 into=("LDLT", "MUMPS", "MULT_FRONT", "GCPC", "PETSC")),
               status="d", open=True, doc="linear solver options: Ressort factorises with "
                                          "scipy's sparse LU whatever is asked"),
        info(), title(),
    )


def physical_transient_keywords() -> tuple:
    """The BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN' keywords (DYNA_LINE_TRAN's)."""
    return (
        Factor("SCHEMA_TEMPS",
               Simple("SCHEMA", TEXT, default="NEWMARK", into=PHYS_SCHEMES,
                      doc="time scheme of the physical transient"),
               Block(Eq("SCHEMA", "NEWMARK"),
                     Simple("BETA", REAL, default=0.25), Simple("GAMMA", REAL, default=0.5)),
               Block(Eq("SCHEMA", "WILSON"), Simple("THETA", REAL, default=1.4)),
               status="d", doc="time integration scheme"),
        Simple("MATR_MASS", _MATRICES, mandatory=True, doc="assembled mass matrix"),
        Simple("MATR_RIGI", _MATRICES, mandatory=True, doc="assembled stiffness matrix"),
        Simple("MATR_AMOR", _MATRICES, doc="assembled damping matrix (e.g. AMOR_MECA)"),
        Factor("AMOR_MODAL",
               Simple("MODE_MECA", "mode_meca", mandatory=True),
               Simple("AMOR_REDUIT", REAL, max=MANY, default=0.0),
               Simple("NB_MODE", INT, default=9999),
               doc="modal damping of a physical transient (explicit, lagged one step)"),
        *_common_model_keywords(),
        Factor("ETAT_INIT",
               Simple("RESULTAT", "dyna_trans", doc="start from a previous transient"),
               Block(Present("RESULTAT"),
                     Simple("NUME_ORDRE", INT), Simple("INST_INIT", REAL), *criterion(),
                     rules=(EXCLUS("NUME_ORDRE", "INST_INIT"),)),
               Simple("DEPL", "cham_no", doc="initial displacement"),
               Simple("VITE", "cham_no", doc="initial velocity"),
               Simple("ACCE", "cham_no", doc="initial acceleration (else computed)"),
               rules=(EXCLUS("RESULTAT", "DEPL"), EXCLUS("RESULTAT", "VITE"),
                      EXCLUS("RESULTAT", "ACCE")),
               doc="initial state (zero by default, with no initial acceleration)"),
        Factor("EXCIT",
               Simple("VECT_ASSE", "cham_no", doc="assembled load vector"),
               Simple("CHARGE", "char_meca", doc="a load, computed at each instant"),
               Simple("FONC_MULT", FUNCTION_TYPES, doc="time multiplier g(t)"),
               Simple("COEF_MULT", REAL, doc="constant multiplier"),
               Simple("ACCE", FUNCTION_TYPES, doc="time multiplier when FONC_MULT is absent"),
               Simple("VITE", FUNCTION_TYPES), Simple("DEPL", FUNCTION_TYPES),
               Simple("MULT_APPUI", TEXT, default="NON", into=("OUI", "NON"),
                      doc="a support's drive (CALC_CHAR_SEISME MODE_STAT vector × ACCE): "
                          "the unknowns are relative to the supports' motion"),
               Block(Eq("MULT_APPUI", "OUI"),
                     Simple("DIRECTION", REAL, max=MANY),
                     Simple("NOEUD", NODE, max=MANY), Simple("GROUP_NO", NODE_GROUP, max=MANY)),
               max=MANY,
               rules=(UN_PARMI("VECT_ASSE", "CHARGE"), EXCLUS("FONC_MULT", "COEF_MULT", "ACCE"),
                      PRESENT_PRESENT("ACCE", "VITE", "DEPL")),
               doc="loads g(t)·F"),
        Simple("MODE_STAT", "mode_meca",
               doc="static modes of the supports (MODE_STATIQUE), needed by MULT_APPUI"),
        Factor("EXCIT_RESU", Simple("RESULTAT", "dyna_trans", mandatory=True),
               Simple("COEF_MULT", REAL, mandatory=True), max=MANY,
               unsupported="excitation by a previous transient is not supported"),
        Factor("INCREMENT",
               *increment_instants(),
               *adaptive_step_keywords(),
               Simple("PAS_MINI", REAL),
               status="o", rules=(UN_PARMI("LIST_INST", "PAS"),),
               doc="time stepping (ADAPT_ORDRE2 uses the COEF_*, PAS_* keywords)"),
        Factor("ARCHIVAGE",
               Simple("PAS_ARCH", INT), Simple("LIST_INST", "listr8"),
               Simple("INST", REAL, max=MANY), *criterion(),
               Simple("CHAM_EXCLU", TEXT, max=2, into=("DEPL", "VITE", "ACCE")),
               rules=(EXCLUS("PAS_ARCH", "LIST_INST", "INST"),),
               doc="which steps are stored (all by default; the last one always)"),
        Factor("ENERGIE", Simple("CALCUL", TEXT, default="OUI", into=("OUI",)),
               doc="energy balance table PARA_CALC"),
    )


def harmonic_keywords() -> tuple:
    """The TYPE_CALCUL='HARM' keywords (DYNA_LINE_HARM's), either basis."""
    return (
        Simple("MATR_MASS", _HARM_MATRICES, mandatory=True),
        Simple("MATR_RIGI", _HARM_MATRICES, mandatory=True,
               doc="stiffness, real or complex (RIGI_MECA_HYST, COMB_MATR_ASSE COMB_C)"),
        Simple("MATR_AMOR", _HARM_MATRICES),
        Simple("MATR_IMPE_PHI", _HARM_MATRICES,
               unsupported="fluid impedance matrices are not supported"),
        Factor("AMOR_MODAL",
               Simple("AMOR_REDUIT", REAL, max=MANY), Simple("LIST_AMOR", "listr8"),
               rules=(UN_PARMI("AMOR_REDUIT", "LIST_AMOR"),),
               doc="modal damping (generalized matrices only)"),
        *_common_model_keywords(),
        Simple("FREQ", REAL, max=MANY, doc="the frequencies (Hz)"),
        Simple("LIST_FREQ", "listr8", doc="the frequencies, as a list"),
        Simple("NOM_CHAM", TEXT, max=3, into=("DEPL", "VITE", "ACCE")),
        Simple("TOUT_CHAM", TEXT, into=("OUI",)),
        Simple("RESULTAT", ("dyna_harmo", "harm_gene"),
               doc="the result reused (reuse=): new frequencies are appended"),
        Factor("EXCIT",
               Simple("VECT_ASSE", "cham_no"), Simple("VECT_ASSE_GENE", "vect_asse_gene"),
               Simple("CHARGE", "char_meca"),
               Simple("FONC_MULT", FUNCTION_TYPES, doc="real function of FREQ"),
               Simple("FONC_MULT_C", _COMPLEX_FUNCTIONS, doc="complex function of FREQ"),
               Simple("COEF_MULT", REAL), Simple("COEF_MULT_C", COMPLEX),
               Simple("PHAS_DEG", REAL, default=0.0, doc="phase, degrees"),
               Simple("PUIS_PULS", INT, default=0, doc="power of ω multiplying the load"),
               max=MANY,
               rules=(UN_PARMI("VECT_ASSE", "VECT_ASSE_GENE", "CHARGE"),
                      UN_PARMI("FONC_MULT", "FONC_MULT_C", "COEF_MULT", "COEF_MULT_C")),
               doc="loads μ(f)·F"),
        Factor("EXCIT_RESU", Simple("RESULTAT", ("dyna_harmo", "harm_gene"), mandatory=True),
               Simple("COEF_MULT_C", COMPLEX, mandatory=True), max=MANY,
               unsupported="excitation by a previous harmonic result is not supported"),
    )


HARMONIC_RULES = (UN_PARMI("FREQ", "LIST_FREQ"), EXCLUS("MATR_AMOR", "AMOR_MODAL"),
                  EXCLUS("NOM_CHAM", "TOUT_CHAM"))
