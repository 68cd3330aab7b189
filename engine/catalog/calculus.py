"""Calculus on functions: CALC_FONCTION, INFO_FONCTION, DEFI_NAPPE, LIRE_FONCTION,
DEFI_LIST_ENTI.

Facts from the reference code's 2013 catalogs (calc_fonction, info_fonction,
defi_nappe, lire_fonction, defi_list_enti) as restated in shared/spec/postpro.md §3,
§8, §10, §11: one operation per CALC_FONCTION call; SPEC_OSCI with METHODE NIGAM
(default), NORME mandatory, AMOR_REDUIT default (0.02, 0.05, 0.10), NATURE ACCE; FFT
METHODE PROL_ZERO (default) / TRONCATURE / COMPLET, SYME OUI; INTEGRE METHODE TRAPEZE
(default) / SIMPSON, COEF 0; INFO_FONCTION RMS with METHODE TRAPEZE, CRITERE RELATIF,
PRECISION 1e-6.
"""

from __future__ import annotations

from ressort.base.records import record
from ressort.catalog.common import criterion, info, title
from ressort.catalog.functions import EXTENSIONS, INTERPOLATIONS
from ressort.catalog.schema import (
    INT,
    MANY,
    REAL,
    TEXT,
    UN_PARMI,
    Block,
    Command,
    Eq,
    Factor,
    ResultRule,
    Simple,
    TypeIs,
)
from ressort.catalog.values import ABSENT, UNKNOWN, concept_type, plain


@record(frozen=True)
class CalcFonctionResult(ResultRule):
    """nappe for SPEC_OSCI and for operations on nappes; fonction_c for the FFT of a
    real function; fonction otherwise (the type of the operand inside the factor)."""

    def evaluate(self, lookup):
        if _given(lookup("SPEC_OSCI")):
            return "nappe"
        if _given(lookup("COMB_C")):
            return "fonction_c"
        for factor in ("COMB", "PUISSANCE", "ENVELOPPE", "FFT"):
            value = lookup(factor)
            if not _given(value):
                continue
            operand = _first_operand(value)
            if operand is UNKNOWN:
                return None
            found = concept_type(operand)
            if found is UNKNOWN or found is None:
                return None
            if factor == "FFT":
                return "fonction_c" if found == "fonction" else "fonction"
            return "nappe" if found == "nappe" else "fonction"
        return "fonction"

    def describe(self):
        return ("nappe for SPEC_OSCI and operations on nappes; fonction_c for the FFT of a "
                "real function; fonction otherwise")

    def possible(self):
        return ("fonction", "fonction_c", "nappe")


def _given(value) -> bool:
    return value is not ABSENT and value != () and value != [] and value is not None


def _first_operand(value):
    """FONCTION of the first occurrence of a factor as the validator sees it."""
    occurrence = value[0] if isinstance(value, (list, tuple)) and value else value
    if not isinstance(occurrence, dict):
        return UNKNOWN
    operand = occurrence.get("FONCTION", UNKNOWN)
    operand = getattr(operand, "value", operand)
    operand = plain(operand)
    if isinstance(operand, tuple) and operand:
        operand = operand[0]
    return operand


_FUNCTIONS = ("fonction", "fonction_c", "nappe")
_REAL = ("fonction", "nappe")
_NOT_DONE = "this operation of CALC_FONCTION is not supported by Ressort"

CALC_FONCTION = Command(
    "CALC_FONCTION",
    Factor("COMB",
           Simple("FONCTION", _REAL + ("formule",), mandatory=True),
           Simple("COEF", REAL, mandatory=True),
           max=MANY, doc="Σ COEF·FONCTION"),
    Factor("COMB_C",
           Simple("FONCTION", ("fonction", "fonction_c"), mandatory=True),
           Simple("COEF_R", REAL), Simple("COEF_C", "C"),
           max=MANY, rules=(UN_PARMI("COEF_R", "COEF_C"),),
           doc="Σ COEF·FONCTION with complex coefficients (a complex function)"),
    Factor("PUISSANCE",
           Simple("FONCTION", _REAL, mandatory=True),
           Simple("EXPOSANT", INT, default=1, doc="integer power"),
           doc="a function to an integer power"),
    Factor("ENVELOPPE",
           Simple("FONCTION", _REAL, mandatory=True, max=MANY),
           Simple("CRITERE", TEXT, default="SUP", into=("SUP", "INF")),
           doc="upper or lower envelope"),
    Factor("EXTRACTION",
           Simple("FONCTION", ("fonction_c",), mandatory=True),
           Simple("PARTIE", TEXT, mandatory=True, into=("REEL", "IMAG", "MODULE", "PHASE")),
           doc="a part of a complex function"),
    Factor("INTEGRE",
           Simple("FONCTION", ("fonction",), mandatory=True),
           Simple("METHODE", TEXT, default="TRAPEZE", into=("TRAPEZE", "SIMPSON")),
           Simple("COEF", REAL, default=0.0, doc="value of the primitive at the first point"),
           doc="primitive"),
    Factor("DERIVE",
           Simple("FONCTION", ("fonction",), mandatory=True),
           Simple("METHODE", TEXT, default="DIFF_CENTREE", into=("DIFF_CENTREE",)),
           doc="derivative"),
    Factor("ABS", Simple("FONCTION", ("fonction",), mandatory=True), doc="absolute value"),
    Factor("SPEC_OSCI",
           Simple("FONCTION", ("fonction",), mandatory=True, doc="the accelerogram"),
           Simple("METHODE", TEXT, default="NIGAM", into=("NIGAM", "HARMO", "RICE"),
                  unsupported={"HARMO": "only METHODE='NIGAM' is supported",
                               "RICE": "only METHODE='NIGAM' is supported"}),
           Simple("AMOR_REDUIT", REAL, max=MANY, doc="dampings (default 0.02, 0.05, 0.10)"),
           Simple("LIST_FREQ", "listr8", doc="frequencies"),
           Simple("FREQ", REAL, max=MANY, doc="frequencies"),
           Simple("NORME", REAL, mandatory=True, doc="the spectrum is divided by it"),
           Simple("LIST_AMOR", "listr8", doc="dampings as a list"),
           Simple("NATURE", TEXT, default="ACCE", into=("DEPL", "VITE", "ACCE")),
           Simple("NATURE_FONC", TEXT, default="ACCE", into=("ACCE",)),
           doc="oscillator response spectrum"),
    Factor("FFT",
           Simple("FONCTION", ("fonction", "fonction_c"), mandatory=True),
           Simple("METHODE", TEXT, default="PROL_ZERO",
                  into=("PROL_ZERO", "TRONCATURE", "COMPLET")),
           Block(TypeIs("FONCTION", ("fonction_c",)),
                 Simple("SYME", TEXT, default="OUI", into=("OUI", "NON"))),
           doc="discrete Fourier transform"),
    Factor("COMPOSE",
           Simple("FONC_RESU", ("fonction",), mandatory=True, doc="f, applied second"),
           Simple("FONC_PARA", ("fonction",), mandatory=True, doc="g, applied first"),
           doc="f∘g on the abscissae of g: f evaluated at g's ordinates"),
    *[Factor(name, max=MANY, open=True, unsupported=_NOT_DONE)
      for name in ("INVERSE", "ASSE", "MULT", "FRACTILE", "CORR_ACCE",
                   "LISS_ENVELOP", "REGR_POLYNOMIALE", "DSP", "MOYENNE", "LISS_ENVELOPPE")],
    Simple("LIST_PARA", "listr8", doc="abscissae at which the result is tabulated"),
    Simple("NOM_PARA", TEXT), Simple("NOM_RESU", TEXT), Simple("NOM_PARA_FONC", TEXT),
    Simple("INTERPOL", TEXT, max=2, into=INTERPOLATIONS),
    Simple("PROL_DROITE", TEXT, into=EXTENSIONS),
    Simple("PROL_GAUCHE", TEXT, into=EXTENSIONS),
    Simple("INTERPOL_FONC", TEXT, max=2, into=INTERPOLATIONS),
    Simple("PROL_DROITE_FONC", TEXT, into=EXTENSIONS),
    Simple("PROL_GAUCHE_FONC", TEXT, into=EXTENSIONS),
    title(),
    info(),
    result=CalcFonctionResult(),
    rules=(UN_PARMI("COMB", "COMB_C", "PUISSANCE", "ENVELOPPE", "EXTRACTION", "INTEGRE",
                    "DERIVE", "ABS", "SPEC_OSCI", "FFT", "INVERSE", "COMPOSE", "ASSE",
                    "MULT", "FRACTILE", "CORR_ACCE", "LISS_ENVELOP", "REGR_POLYNOMIALE",
                    "DSP", "MOYENNE", "LISS_ENVELOPPE"),),
    doc="Operations on functions: combination, power, envelope, primitive, derivative, "
        "spectrum, Fourier transform.")

INFO_FONCTION = Command(
    "INFO_FONCTION",
    Factor("MAX",
           Simple("FONCTION", ("fonction", "nappe"), mandatory=True, max=MANY),
           Simple("INTERVALLE", REAL, min=2, max=MANY, doc="pairs of bounds"),
           doc="minima and maxima"),
    Factor("RMS",
           Simple("FONCTION", ("fonction",), mandatory=True),
           Simple("INST_INIT", REAL), Simple("INST_FIN", REAL),
           Simple("METHODE", TEXT, default="TRAPEZE", into=("TRAPEZE", "SIMPSON")),
           *criterion(),
           max=MANY, doc="root mean square over a time window"),
    Factor("NORME", Simple("FONCTION", ("nappe",), mandatory=True),
           doc="trapezoidal L2 norm of each member of a nappe"),
    Factor("ECART_TYPE",
           Simple("FONCTION", ("fonction",), mandatory=True),
           Simple("INST_INIT", REAL), Simple("INST_FIN", REAL),
           Simple("METHODE", TEXT, default="TRAPEZE", into=("TRAPEZE", "SIMPSON")),
           *criterion(),
           doc="mean and standard deviation over a time window"),
    Factor("NOCI_SEISME", open=True, unsupported="seismic indicators are not supported"),
    info(),
    result="table",
    rules=(UN_PARMI("MAX", "RMS", "NORME", "ECART_TYPE", "NOCI_SEISME"),),
    doc="Tables of numbers about functions: extrema, RMS, norms, standard deviation.")

DEFI_NAPPE = Command(
    "DEFI_NAPPE",
    Simple("NOM_PARA", TEXT, mandatory=True, doc="name of the family's parameter"),
    Simple("PARA", REAL, mandatory=True, max=MANY, doc="parameter values, increasing"),
    Simple("FONCTION", ("fonction",), max=MANY, doc="one function per parameter value"),
    Factor("DEFI_FONCTION",
           Simple("VALE", REAL, mandatory=True, min=2, max=MANY, doc="pairs x, y"),
           Simple("INTERPOL", TEXT, max=2, default="LIN", into=INTERPOLATIONS),
           Simple("PROL_DROITE", TEXT, default="EXCLU", into=EXTENSIONS),
           Simple("PROL_GAUCHE", TEXT, default="EXCLU", into=EXTENSIONS),
           max=MANY, doc="one function per parameter value"),
    Simple("NOM_PARA_FONC", TEXT, doc="abscissa of the member functions"),
    Simple("NOM_RESU", TEXT, default="TOUTRESU"),
    Simple("INTERPOL", TEXT, max=2, default="LIN", into=INTERPOLATIONS,
           doc="interpolation between parameter values"),
    Simple("PROL_DROITE", TEXT, default="EXCLU", into=EXTENSIONS),
    Simple("PROL_GAUCHE", TEXT, default="EXCLU", into=EXTENSIONS),
    Simple("VERIF", TEXT, default="CROISSANT", into=("CROISSANT", "NON")),
    title(),
    info(),
    result="nappe",
    rules=(UN_PARMI("FONCTION", "DEFI_FONCTION"),),
    doc="A family of functions indexed by a parameter (a nappe).")

LIRE_FONCTION = Command(
    "LIRE_FONCTION",
    Simple("TYPE", TEXT, default="FONCTION", into=("FONCTION", "FONCTION_C", "NAPPE"),
           unsupported={"FONCTION_C": "complex functions are not read",
                        "NAPPE": "nappes are not read"}),
    Simple("FORMAT", TEXT, default="LIBRE", into=("LIBRE",)),
    Simple("SEPAR", TEXT, doc="column separator (default: blanks)"),
    Simple("UNITE", INT, mandatory=True, doc="logical unit of the text file"),
    Simple("INDIC_PARA", INT, min=2, max=2, default=(1, 1), doc="block, column of x"),
    Simple("INDIC_RESU", INT, min=2, max=2, default=(1, 2), doc="block, column of y"),
    Simple("NOM_PARA", TEXT, mandatory=True),
    Simple("NOM_RESU", TEXT, default="TOUTRESU"),
    Simple("INTERPOL", TEXT, max=2, default="LIN", into=INTERPOLATIONS),
    Simple("PROL_DROITE", TEXT, default="EXCLU", into=EXTENSIONS),
    Simple("PROL_GAUCHE", TEXT, default="EXCLU", into=EXTENSIONS),
    Simple("VERIF", TEXT, default="CROISSANT", into=("CROISSANT", "NON")),
    title(),
    info(),
    result="fonction",
    doc="A function read from columns of numbers in a text file.")

DEFI_LIST_ENTI = Command(
    "DEFI_LIST_ENTI",
    Simple("OPERATION", TEXT, default="DEFI", into=("DEFI", "NUME_ORDRE")),
    Block(Eq("OPERATION", "DEFI"),
          Simple("VALE", INT, max=MANY, doc="the values, strictly increasing"),
          Simple("DEBUT", INT, doc="first value"),
          Factor("INTERVALLE",
                 Simple("JUSQU_A", INT, mandatory=True),
                 Simple("PAS", INT), Simple("NOMBRE", INT),
                 max=MANY, rules=(UN_PARMI("PAS", "NOMBRE"),)),
          rules=(UN_PARMI("VALE", "DEBUT"),)),
    Block(Eq("OPERATION", "NUME_ORDRE"),
          Simple("RESULTAT", ("dyna_trans", "mode_meca"), mandatory=True),
          Simple("PARAMETRE", TEXT, mandatory=True, doc="access parameter: INST or FREQ"),
          Simple("INTERV_R", REAL, min=2, max=2,
                 doc="closed interval of the parameter (until 2015-04-24)"),
          Factor("INTERVALLE",
                 Simple("VALE", REAL, min=2, max=2, mandatory=True,
                        doc="closed interval of the parameter"),
                 max=MANY, doc="the intervals of the parameter (since 2015-04-24, in "
                               "place of INTERV_R): the orders in any of them"),
          rules=(UN_PARMI("INTERV_R", "INTERVALLE"),)),
    title(),
    info(),
    result="listis",
    doc="A strictly increasing list of integers (or the orders of a result in an interval).")

COMMANDS = (CALC_FONCTION, INFO_FONCTION, DEFI_NAPPE, LIRE_FONCTION, DEFI_LIST_ENTI)
