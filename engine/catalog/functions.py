"""Functions and lists: DEFI_LIST_REEL, DEFI_FONCTION, DEFI_CONSTANTE, FORMULE,
CALC_FONC_INTERP.

Facts from the reference code's catalogs: DEFI_LIST_REEL, DEFI_FONCTION and
CALC_FONC_INTERP from the version 11 stable catalog (2013, ``cataSTA11``); FORMULE from
the 2010 catalog; DEFI_CONSTANTE (VALE, NOM_RESU default TOUTRESU) from the 2020 one,
unchanged since 2002. DEFI_FONCTION's NOM_PARA has a long list of parameter names in the
reference (``C_PARA_FONCTION``); it is free text here. CALC_FONC_INTERP has no
defaults for INTERPOL / PROL_* in the catalog: the implementation chooses them.
The pre-2003 FORMULE(REEL=...) form is a dialect rule, not a keyword.
"""

from __future__ import annotations

from ressort.catalog.common import info, title
from ressort.catalog.schema import (
    ENSEMBLE,
    EXCLUS,
    INT,
    MANY,
    NODE,
    REAL,
    TEXT,
    UN_PARMI,
    All,
    Block,
    ByCondition,
    Command,
    Factor,
    Present,
    Simple,
    TypeIs,
)

INTERPOLATIONS = ("NON", "LIN", "LOG")
EXTENSIONS = ("CONSTANT", "LINEAIRE", "EXCLU")

DEFI_LIST_REEL = Command(
    "DEFI_LIST_REEL",
    Simple("VALE", REAL, max=MANY, doc="the values, strictly increasing"),
    Simple("DEBUT", REAL, doc="first value"),
    Factor("INTERVALLE",
           Simple("JUSQU_A", REAL, mandatory=True, doc="end of the interval"),
           Simple("NOMBRE", INT, doc="number of sub-intervals"),
           Simple("PAS", REAL, doc="step"),
           max=MANY, rules=(UN_PARMI("NOMBRE", "PAS"),),
           doc="intervals chained from DEBUT"),
    info(),
    title(),
    result="listr8",
    rules=(UN_PARMI("VALE", "DEBUT"), EXCLUS("VALE", "INTERVALLE"),
           ENSEMBLE("DEBUT", "INTERVALLE")),
    doc="A strictly increasing list of reals.")

DEFI_FONCTION = Command(
    "DEFI_FONCTION",
    Simple("NOM_PARA", TEXT, mandatory=True, doc="name of the parameter (INST, X, FREQ...)"),
    Simple("NOM_RESU", TEXT, default="TOUTRESU", doc="name of the result"),
    Simple("VALE", REAL, min=2, max=MANY, doc="pairs x1, y1, x2, y2, ..."),
    Simple("ABSCISSE", REAL, min=2, max=MANY, doc="abscissae (with ORDONNEE)"),
    Simple("VALE_C", REAL, min=3, max=MANY, doc="triples x1, Re y1, Im y1, ... (complex)"),
    Simple("VALE_PARA", "listr8", doc="abscissae as a list (with VALE_FONC)"),
    Block(Present("VALE_PARA"), Simple("VALE_FONC", "listr8", mandatory=True)),
    Block(Present("ABSCISSE"), Simple("ORDONNEE", REAL, mandatory=True, min=2, max=MANY)),
    Simple("NOEUD_PARA", NODE, max=MANY,
           unsupported="functions of the nodes of a mesh are not supported"),
    Block(Present("NOEUD_PARA"), Simple("MAILLAGE", "maillage", mandatory=True),
          Simple("VALE_Y", REAL, mandatory=True, max=MANY)),
    Simple("INTERPOL", TEXT, max=2, default="LIN", into=INTERPOLATIONS,
           doc="interpolation on x (and y)"),
    Simple("PROL_DROITE", TEXT, default="EXCLU", into=EXTENSIONS, doc="beyond the last point"),
    Simple("PROL_GAUCHE", TEXT, default="EXCLU", into=EXTENSIONS, doc="before the first point"),
    Simple("VERIF", TEXT, default="CROISSANT", into=("CROISSANT", "NON"),
           doc="check that the abscissae increase"),
    info(),
    title(),
    result=ByCondition(((Present("VALE_C"), "fonction_c"),), otherwise="fonction"),
    rules=(UN_PARMI("VALE", "VALE_C", "VALE_PARA", "NOEUD_PARA", "ABSCISSE"),),
    doc="A tabulated function of one variable.")

DEFI_CONSTANTE = Command(
    "DEFI_CONSTANTE",
    Simple("VALE", REAL, mandatory=True, doc="the constant value"),
    Simple("NOM_RESU", TEXT, default="TOUTRESU", doc="name of the result"),
    title(),
    result="fonction",
    doc="A function that has the same value for any parameter (NOM_PARA 'TOUTPARA', "
        "constant on both sides).")

FORMULE = Command(
    "FORMULE",
    Simple("VALE", TEXT, doc="the expression, e.g. 'AMPL*sin(OMEGA*INST)'"),
    Simple("VALE_C", TEXT, unsupported="complex formulas are not supported"),
    Simple("NOM_PARA", TEXT, mandatory=True, max=MANY, doc="parameter name(s)"),
    Factor("CONTEXTE", open=True,
           doc="the values the formula sees besides its parameters and the math names "
               "(the internal form of the 2018 FORMULE(..., om=om); with it, the deck's "
               "other variables are not seen, the 2020 rule)"),
    result=ByCondition(((Present("VALE_C"), "formule_c"),), otherwise="formule"),
    rules=(UN_PARMI("VALE", "VALE_C"),),
    doc="A formula of named parameters; it sees the deck's variables and the math names.")

CALC_FONC_INTERP = Command(
    "CALC_FONC_INTERP",
    Simple("FONCTION", ("formule", "fonction", "nappe", "fonction_c"), mandatory=True,
           doc="the formula (or function) to tabulate"),
    Simple("VALE_PARA", REAL, max=MANY, doc="abscissae"),
    Simple("LIST_PARA", "listr8", doc="abscissae as a list"),
    Simple("NOM_RESU", TEXT),
    Simple("NOM_PARA", TEXT),
    Simple("INTERPOL", TEXT, max=2, into=INTERPOLATIONS),
    Simple("PROL_DROITE", TEXT, into=("EXCLU", "CONSTANT", "LINEAIRE")),
    Simple("PROL_GAUCHE", TEXT, into=("EXCLU", "CONSTANT", "LINEAIRE")),
    Simple("NOM_PARA_FONC", TEXT,
           unsupported="two-parameter functions (nappes) are not supported"),
    Block(Present("NOM_PARA_FONC"),
          Simple("VALE_PARA_FONC", REAL, max=MANY), Simple("LIST_PARA_FONC", "listr8"),
          Simple("INTERPOL_FONC", TEXT, max=2, into=INTERPOLATIONS),
          Simple("PROL_DROITE_FONC", TEXT, into=("EXCLU", "CONSTANT", "LINEAIRE")),
          Simple("PROL_GAUCHE_FONC", TEXT, into=("EXCLU", "CONSTANT", "LINEAIRE")),
          rules=(UN_PARMI("VALE_PARA_FONC", "LIST_PARA_FONC"),)),
    title(),
    info(),
    result=ByCondition((
        (TypeIs("FONCTION", ("nappe",)), "nappe"),
        (TypeIs("FONCTION", ("fonction",)), "fonction"),
        (TypeIs("FONCTION", ("fonction_c", "formule_c")), "fonction_c"),
        (All(TypeIs("FONCTION", ("formule",)), Present("NOM_PARA_FONC")), "nappe"),
        (TypeIs("FONCTION", ("formule",)), "fonction"),
    )),
    rules=(UN_PARMI("VALE_PARA", "LIST_PARA"),),
    doc="Tabulate a formula at a list of abscissae (then used by linear interpolation).")

COMMANDS = (DEFI_LIST_REEL, DEFI_FONCTION, DEFI_CONSTANTE, FORMULE, CALC_FONC_INTERP)
