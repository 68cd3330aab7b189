"""Tests of results: TEST_RESU (CHAM_NO, RESU, GENE, OBJET...) and TEST_FONCTION.

Facts: the expected-value keywords of the version 11 stable catalog (2013,
``cataSTA11``, its ``C_TEST_REFERENCE`` group): VALE_CALC (+ _I, _C) tested with
TOLE_MACHINE, and, when REFERENCE is given, VALE_REFE (+ _I, _C) tested with PRECISION
(default 1e-3); CRITERE RELATIF or ABSOLU; VALE_ABS; LEGENDE. In RESU and GENE,
TOLE_MACHINE and CRITERE take one or two values (test, then instant extraction) and
have no default in the catalog: Ressort fills TOLE_MACHINE=(1e-6,) and
CRITERE=('RELATIF',), the values the reference applies. NOM_CHAM is free text here (the
reference lists every field name).

The older form of the 2010 catalog (version 10: VALE + PRECISION, REFERENCE also
NON_REGRESSION, VERSION; TEST_FONCTION with VALE_REFE alone) is not described here: the
dialect rules ``test-resu-vale`` and ``test-fonction-vale-refe`` rewrite it into this
form, with the same single comparison, before validation.
"""

from __future__ import annotations

from ressort.catalog.schema import (
    AU_MOINS_UN,
    CELL,
    COMPLEX,
    EXCLUS,
    FUNCTION_TYPES,
    INT,
    MANY,
    NODE,
    NODE_GROUP,
    PRESENT_ABSENT,
    PRESENT_PRESENT,
    REAL,
    RESULT_TYPES,
    TEXT,
    UN_PARMI,
    Always,
    Block,
    Command,
    Factor,
    Present,
    Simple,
    TypeIs,
)

REFERENCES = ("ANALYTIQUE", "SOURCE_EXTERNE", "AUTRE_ASTER", "NON_DEFINI")


def expected_values(*, integers: bool, complexes: bool, two_tolerances: bool,
                    type_test: bool, many: int | None = MANY) -> tuple:
    """The expected-value keywords of one test occurrence (``C_TEST_REFERENCE``)."""
    suffixes = [""] + (["_I"] if integers else []) + (["_C"] if complexes else [])
    kinds = {"": REAL, "_I": INT, "_C": COMPLEX}
    calc = [Simple("VALE_CALC" + s, kinds[s], max=many,
                   doc="value computed by the reference code (non-regression)")
            for s in suffixes]
    refe = [Simple("VALE_REFE" + s, kinds[s], max=many, doc="independent reference value")
            for s in suffixes]
    if two_tolerances:
        tolerance = Simple("TOLE_MACHINE", REAL, max=2, default=(1.0e-6,),
                           doc="tolerance of VALE_CALC (then of the instant extraction)")
        criterion = Simple("CRITERE", TEXT, max=2, default=("RELATIF",),
                           into=("RELATIF", "ABSOLU"),
                           doc="relative or absolute tests (then extraction)")
    else:
        tolerance = Simple("TOLE_MACHINE", REAL, default=1.0e-6, doc="tolerance of VALE_CALC")
        criterion = Simple("CRITERE", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU"),
                           doc="relative or absolute tests")
    modern = (
        *calc,
        tolerance,
        Simple("ORDRE_GRANDEUR", REAL, val_min=0.0,
               doc="scale of a zero VALE_CALC: the test becomes absolute with TOLE_MACHINE "
                   "times this (2014 and later)"),
        Simple("VALE_CALC_ZERO", TEXT, default="TESTE", into=("TESTE", "SKIP"),
               doc="Ressort's own: 'SKIP' reports a zero VALE_CALC SKIP instead of "
                   "comparing it (what decks of 2014 and later get without "
                   "ORDRE_GRANDEUR; the test-zero-skip dialect rule writes it)"),
        Simple("REFERENCE", TEXT, into=REFERENCES,
               doc="where VALE_REFE comes from; asks for a second test"),
        Block(Present("REFERENCE"),
              *refe,
              Simple("PRECISION", REAL, default=1.0e-3, doc="tolerance of VALE_REFE"),
              rules=(UN_PARMI(*[f"VALE_REFE{s}" for s in suffixes]),)),
    )
    common = (
        criterion,
        Simple("LEGENDE", TEXT, doc="free label of the test"),
        Simple("VALE_ABS", TEXT, default="NON", into=("OUI", "NON"),
               doc="compare the absolute value"),
    )
    if type_test:
        common += (Simple("TYPE_TEST", TEXT, into=("SOMM_ABS", "SOMM", "MAX", "MIN"),
                          doc="test a sum or extremum of the values instead of one value"),)
    rules = (UN_PARMI(*[f"VALE_CALC{s}" for s in suffixes]),)
    return (*common, *modern, Block(Always(), rules=rules))


_POINTS = "Gauss-point and sub-point values are not supported"

TEST_RESU = Command(
    "TEST_RESU",
    Factor("CHAM_NO",
           Simple("CHAM_GD", "cham_no", mandatory=True),
           Simple("NOEUD", NODE), Simple("GROUP_NO", NODE_GROUP),
           Simple("NOM_CMP", TEXT),
           *expected_values(integers=True, complexes=True, two_tolerances=False,
                            type_test=True),
           max=MANY,
           rules=(EXCLUS("NOEUD", "GROUP_NO"), PRESENT_PRESENT("NOEUD", "NOM_CMP"),
                  PRESENT_PRESENT("GROUP_NO", "NOM_CMP")),
           doc="a value of a nodal field"),
    Factor("CARTE", max=MANY, open=True, unsupported="constant-per-cell fields are not "
                                                     "produced by Ressort"),
    Factor("CHAM_ELEM", max=MANY, open=True, unsupported="element fields are not produced "
                                                         "by Ressort"),
    Factor("RESU",
           Simple("RESULTAT", (*RESULT_TYPES, "mode_gene"), mandatory=True, doc="the result"),
           Simple("NUME_ORDRE", INT, doc="order number (1-based)"),
           Simple("INST", REAL, doc="instant (matched within TOLE_MACHINE)"),
           Simple("FREQ", REAL), Simple("NUME_MODE", INT),
           Simple("NOEUD_CMP", TEXT, min=2, max=2, unsupported="NOEUD_CMP is not supported"),
           Simple("NOM_CAS", TEXT, unsupported="load cases are not supported"),
           Simple("ANGLE", REAL, unsupported="Fourier angles are not supported"),
           Simple("PARA", TEXT, doc="a parameter of the result (FREQ, MASS_GENE...)"),
           Simple("NOM_CHAM", TEXT, doc="a field (DEPL, VITE, ACCE...)"),
           Simple("NOM_CMP", TEXT, doc="a component (DX...)"),
           Simple("MAILLE", CELL, max=MANY), Simple("NOEUD", NODE, max=MANY),
           Simple("GROUP_NO", NODE_GROUP, max=MANY),
           Simple("POINT", INT, unsupported=_POINTS),
           Simple("SOUS_POINT", INT, unsupported=_POINTS),
           *expected_values(integers=True, complexes=True, two_tolerances=True,
                            type_test=True),
           max=MANY,
           rules=(UN_PARMI("NUME_ORDRE", "INST", "FREQ", "NUME_MODE", "NOEUD_CMP", "NOM_CAS",
                           "ANGLE"),
                  UN_PARMI("NOM_CHAM", "PARA"),
                  PRESENT_ABSENT("PARA", "NOEUD", "GROUP_NO", "POINT", "NOM_CMP"),
                  PRESENT_PRESENT("NOM_CMP", "NOM_CHAM"),
                  EXCLUS("NOEUD", "GROUP_NO", "POINT"),
                  PRESENT_PRESENT("NOEUD", "NOM_CMP"),
                  PRESENT_PRESENT("GROUP_NO", "NOM_CMP"),
                  PRESENT_PRESENT("POINT", "NOM_CMP")),
           doc="a value of a result at an order number, instant or frequency"),
    Factor("GENE",
           Simple("RESU_GENE", ("vect_asse_gene", "tran_gene", "mode_gene", "harm_gene"),
                  mandatory=True),
           Block(TypeIs("RESU_GENE", ("vect_asse_gene",)),
                 Simple("NUME_CMP_GENE", INT, mandatory=True, doc="generalized coordinate")),
           Block(TypeIs("RESU_GENE", ("mode_gene",)),
                 Simple("NOM_CHAM", TEXT), Simple("NUME_CMP_GENE", INT), Simple("PARA", TEXT),
                 Simple("NUME_ORDRE", INT), Simple("NUME_MODE", INT), Simple("FREQ", REAL),
                 rules=(UN_PARMI("NUME_ORDRE", "FREQ", "NUME_MODE"), UN_PARMI("NOM_CHAM", "PARA"),
                        PRESENT_PRESENT("NOM_CHAM", "NUME_CMP_GENE"))),
           Block(TypeIs("RESU_GENE", ("harm_gene",)),
                 Simple("NOM_CHAM", TEXT, mandatory=True),
                 Simple("NUME_CMP_GENE", INT, mandatory=True),
                 Simple("NUME_ORDRE", INT), Simple("FREQ", REAL),
                 rules=(UN_PARMI("NUME_ORDRE", "FREQ"),)),
           Block(TypeIs("RESU_GENE", ("tran_gene",)),
                 Simple("NOM_CHAM", TEXT, mandatory=True, doc="DEPL, VITE or ACCE"),
                 Simple("NUME_CMP_GENE", INT, mandatory=True, doc="generalized coordinate"),
                 Simple("NUME_ORDRE", INT), Simple("INST", REAL),
                 rules=(UN_PARMI("NUME_ORDRE", "INST"),)),
           *expected_values(integers=True, complexes=True, two_tolerances=True,
                            type_test=False),
           max=MANY, doc="a value of a generalized result"),
    Factor("OBJET",
           Simple("NOM", TEXT, mandatory=True),
           Simple("S_R", REAL), Simple("S_I", INT),
           max=MANY, open=True,
           unsupported="internal database objects of the reference code do not exist in "
                       "Ressort"),
    Simple("TEST_NAN", TEXT, default="NON", into=("OUI", "NON")),
    kind="procedure",
    rules=(AU_MOINS_UN("CHAM_NO", "CHAM_ELEM", "CARTE", "RESU", "GENE", "OBJET", "TEST_NAN"),),
    doc="Extract values from results and compare them with expected values (OK / NOOK).")

TEST_FONCTION = Command(
    "TEST_FONCTION",
    Simple("TEST_NOOK", TEXT, default="NON", into=("OUI", "NON")),
    Factor("VALEUR",
           Simple("FONCTION", ("fonction", "fonction_c", "nappe", "formule"), mandatory=True),
           Simple("NOM_PARA", TEXT, max=2),
           Simple("VALE_PARA", REAL, max=2, doc="where to evaluate"),
           Simple("INTERVALLE", REAL, min=2, max=2,
                  doc="(a, b): test the mean value over [a, b] (a real function)"),
           *expected_values(integers=False, complexes=True, two_tolerances=False,
                            type_test=True),
           max=MANY, rules=(UN_PARMI("VALE_PARA", "INTERVALLE"),),
           doc="value of a function at given abscissae"),
    Factor("ATTRIBUT",
           Simple("FONCTION", FUNCTION_TYPES + ("fonction_c",), mandatory=True),
           Simple("PARA", REAL),
           Simple("CRIT_PARA", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU")),
           Simple("PREC_PARA", REAL, default=1.0e-3),
           Simple("ATTR", TEXT, mandatory=True,
                  into=("NOM_PARA", "NOM_RESU", "PROL_DROITE", "PROL_GAUCHE", "INTERPOL",
                        "PROL_GAUCHE_FONC", "PROL_DROITE_FONC", "INTERPOL_FONC",
                        "NOM_PARA_FONC")),
           Simple("ATTR_REFE", TEXT, mandatory=True),
           Simple("REFERENCE", TEXT, into=("ANALYTIQUE", "SOURCE_EXTERNE", "AUTRE_ASTER")),
           max=MANY, doc="an attribute of a function"),
    kind="procedure",
    doc="Compare values (or attributes) of functions with expected values.")

COMMANDS = (TEST_RESU, TEST_FONCTION)
