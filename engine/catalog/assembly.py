"""Assembly commands: CALC_MATR_ELEM, CALC_VECT_ELEM, NUME_DDL, ASSE_MATRICE,
ASSE_VECTEUR and the ASSEMBLAGE macro (CO outputs NUME_DDL, MATR_ASSE/MATRICE,
VECT_ASSE/VECTEUR).

Facts from the reference code's version 11 stable catalog (2013, ``cataSTA11``). The
options Ressort computes are the mechanical stiffness, mass and damping matrices
(RIGI_MECA, MASS_MECA, AMOR_MECA) and the mechanical load vector (CHAR_MECA); the other
options are valid and reported as not supported.
"""

from __future__ import annotations

from ressort.base.records import record
from ressort.catalog.common import info, renumbering, solver, title
from ressort.catalog.schema import (
    AU_MOINS_UN,
    CO,
    ELEM_MATRIX_TYPES,
    ELEM_VECTOR_TYPES,
    ENSEMBLE,
    INT,
    MANY,
    REAL,
    TEXT,
    UN_PARMI,
    Block,
    ByType,
    ByValue,
    Command,
    Eq,
    Factor,
    In,
    Present,
    ResultRule,
    Simple,
)
from ressort.catalog.values import ABSENT, UNKNOWN, concept_type

MATRIX_OPTIONS = ("RIGI_MECA", "MASS_MECA", "RIGI_GEOM", "AMOR_MECA", "RIGI_THER", "IMPE_MECA",
                  "ONDE_FLUI", "AMOR_MECA_ABSO", "MASS_FLUI_STRU", "RIGI_FLUI_STRU",
                  "RIGI_ROTA", "MECA_GYRO", "RIGI_GYRO", "MASS_MECA_DIAG", "RIGI_ACOU",
                  "MASS_ACOU", "AMOR_ACOU", "RIGI_MECA_HYST")
SUPPORTED_MATRIX_OPTIONS = ("RIGI_MECA", "MASS_MECA", "AMOR_MECA", "MASS_MECA_DIAG",
                            "MECA_GYRO", "RIGI_GYRO", "RIGI_MECA_HYST")
_MATRIX_REASON = ("Ressort computes RIGI_MECA, MASS_MECA, MASS_MECA_DIAG, AMOR_MECA, "
                  "RIGI_MECA_HYST, MECA_GYRO and RIGI_GYRO only")

ELEMENTARY_TYPE = ByValue("OPTION", {
    **{option: "matr_elem_depl_r" for option in MATRIX_OPTIONS},
    "RIGI_MECA_HYST": "matr_elem_depl_c", "RIGI_THER": "matr_elem_temp_r",
    "RIGI_ACOU": "matr_elem_pres_c", "MASS_ACOU": "matr_elem_pres_c",
    "AMOR_ACOU": "matr_elem_pres_c"})

_CHAR_CINE = Simple("CHAR_CINE", ("char_cine_meca", "char_cine_ther", "char_cine_acou"),
                    unsupported="kinematic loads (AFFE_CHAR_CINE) are not supported; use "
                                "DDL_IMPO of AFFE_CHAR_MECA")


def _loads(mandatory: bool = False) -> Simple:
    return Simple("CHARGE", "char_meca", mandatory=mandatory, max=MANY,
                  doc="loads whose blocked dofs (DDL_IMPO) are taken into account")


CALC_MATR_ELEM = Command(
    "CALC_MATR_ELEM",
    Simple("OPTION", TEXT, mandatory=True, into=MATRIX_OPTIONS,
           unsupported={o: _MATRIX_REASON for o in MATRIX_OPTIONS
                        if o not in SUPPORTED_MATRIX_OPTIONS},
           doc="which elementary matrices"),
    Simple("MODELE", "modele", mandatory=True),
    Simple("INST", REAL, default=0.0),
    Block(Eq("OPTION", "RIGI_MECA"),
          Simple("CHAM_MATER", "cham_mater"), Simple("CARA_ELEM", "cara_elem"),
          Simple("MODE_FOURIER", INT, default=0), _loads()),
    Block(In("OPTION", ("MASS_MECA", "MASS_MECA_DIAG")),
          Simple("CHAM_MATER", "cham_mater"), Simple("CARA_ELEM", "cara_elem"), _loads()),
    Block(Eq("OPTION", "AMOR_MECA"),
          Simple("CARA_ELEM", "cara_elem"), Simple("CHAM_MATER", "cham_mater"),
          Simple("RIGI_MECA", "matr_elem_depl_r", doc="for Rayleigh damping"),
          Simple("MASS_MECA", "matr_elem_depl_r", doc="for Rayleigh damping"),
          _loads(),
          rules=(AU_MOINS_UN("CARA_ELEM", "RIGI_MECA"),
                 ENSEMBLE("RIGI_MECA", "MASS_MECA", "CHAM_MATER"))),
    Block(In("OPTION", ("MECA_GYRO", "RIGI_GYRO")),
          Simple("CHAM_MATER", "cham_mater"), Simple("CARA_ELEM", "cara_elem"), _loads()),
    Block(Eq("OPTION", "RIGI_MECA_HYST"),
          Simple("RIGI_MECA", "matr_elem_depl_r", mandatory=True,
                 doc="the elementary stiffness the hysteretic one derives from"),
          Simple("CHAM_MATER", "cham_mater"), Simple("CARA_ELEM", "cara_elem"), _loads()),
    Block(In("OPTION", tuple(o for o in MATRIX_OPTIONS
                             if o not in ("RIGI_MECA", "MASS_MECA", "MASS_MECA_DIAG",
                                          "AMOR_MECA", "MECA_GYRO", "RIGI_GYRO",
                                          "RIGI_MECA_HYST"))), open=True),
    result=ELEMENTARY_TYPE,
    doc="Elementary matrices (stiffness, mass or damping) of every element.")

CALC_VECT_ELEM = Command(
    "CALC_VECT_ELEM",
    Simple("OPTION", TEXT, mandatory=True, into=("CHAR_MECA", "CHAR_THER", "CHAR_ACOU"),
           unsupported={"CHAR_THER": "only mechanical loads are supported",
                        "CHAR_ACOU": "only mechanical loads are supported"}),
    Block(Eq("OPTION", "CHAR_MECA"),
          _loads(),
          Simple("MODELE", "modele"),
          Block(Present("CHARGE"),
                Simple("CHAM_MATER", "cham_mater"), Simple("CARA_ELEM", "cara_elem"),
                Simple("INST", REAL, default=0.0), Simple("MODE_FOURIER", INT, default=0)),
          Block(Present("MODELE"),
                Factor("SOUS_STRUC", Simple("CAS_CHARGE", TEXT, mandatory=True),
                       Simple("TOUT", TEXT, into=("OUI",)),
                       Simple("SUPER_MAILLE", "ma", max=MANY),
                       status="o", rules=(UN_PARMI("TOUT", "SUPER_MAILLE"),),
                       unsupported="static substructuring is not supported")),
          rules=(AU_MOINS_UN("CHARGE", "MODELE"),)),
    Block(In("OPTION", ("CHAR_THER", "CHAR_ACOU")), open=True),
    result=ByValue("OPTION", {"CHAR_MECA": "vect_elem_depl_r", "CHAR_THER": "vect_elem_temp_r",
                              "CHAR_ACOU": "vect_elem_pres_c"}),
    doc="Elementary load vectors (nodal forces of the loads).")

NUME_DDL = Command(
    "NUME_DDL",
    Simple("MATR_RIGI", ELEM_MATRIX_TYPES, max=100,
           doc="elementary matrices whose dofs are numbered"),
    Simple("MODELE", "modele"),
    Block(Present("MODELE"),
          Simple("CHARGE", ("char_meca", "char_ther", "char_acou"), max=MANY)),
    *renumbering(),
    Simple("INFO", INT, into=(1, 2)),
    result="nume_ddl",
    rules=(UN_PARMI("MATR_RIGI", "MODELE"),),
    doc="Dof numbering: which dofs exist and which are blocked.")

ASSE_MATRICE = Command(
    "ASSE_MATRICE",
    Simple("MATR_ELEM", ELEM_MATRIX_TYPES, mandatory=True),
    Simple("NUME_DDL", "nume_ddl", mandatory=True),
    Simple("SYME", TEXT, into=("OUI",)),
    _CHAR_CINE,
    Simple("INFO", INT, into=(1, 2)),
    result=ByType("MATR_ELEM", {"matr_elem_depl_r": "matr_asse_depl_r",
                                "matr_elem_depl_c": "matr_asse_depl_c",
                                "matr_elem_temp_r": "matr_asse_temp_r",
                                "matr_elem_pres_c": "matr_asse_pres_c"}),
    doc="Assemble elementary matrices over a dof numbering.")

ASSE_VECTEUR = Command(
    "ASSE_VECTEUR",
    Simple("VECT_ELEM", ELEM_VECTOR_TYPES, mandatory=True, max=MANY),
    Simple("NUME_DDL", "nume_ddl", mandatory=True),
    Simple("INFO", INT, into=(1, 2)),
    result="cham_no",
    doc="Assemble elementary vectors into a nodal field.")

ASSEMBLED_TYPE = ByValue("OPTION", {
    **{option: "matr_asse_depl_r" for option in (
        "RIGI_MECA", "RIGI_FLUI_STRU", "MASS_MECA", "MASS_FLUI_STRU", "RIGI_GEOM", "RIGI_ROTA",
        "AMOR_MECA", "IMPE_MECA", "ONDE_FLUI", "MASS_MECA_DIAG", "MECA_GYRO", "RIGI_GYRO")},
    "RIGI_ACOU": "matr_asse_pres_c", "MASS_ACOU": "matr_asse_pres_c",
    "AMOR_ACOU": "matr_asse_pres_c", "RIGI_THER": "matr_asse_temp_r",
    "RIGI_MECA_HYST": "matr_asse_depl_c"})
ASSEMBLY_OPTIONS = ("RIGI_MECA", "MASS_MECA", "MASS_MECA_DIAG", "AMOR_MECA", "RIGI_MECA_HYST",
                    "IMPE_MECA", "ONDE_FLUI", "RIGI_FLUI_STRU", "MASS_FLUI_STRU", "RIGI_ROTA",
                    "RIGI_GEOM", "MECA_GYRO", "RIGI_GYRO", "RIGI_THER", "RIGI_ACOU",
                    "MASS_ACOU", "AMOR_ACOU")

ASSEMBLAGE = Command(
    "ASSEMBLAGE",
    Simple("MODELE", "modele", mandatory=True),
    Simple("CHAM_MATER", "cham_mater"),
    Simple("INST", REAL, default=0.0),
    Simple("CARA_ELEM", "cara_elem"),
    Simple("CHARGE", ("char_meca", "char_ther", "char_acou"), max=MANY),
    _CHAR_CINE,
    Simple("NUME_DDL", ("nume_ddl", CO), mandatory=True, produces="nume_ddl",
           doc='an existing numbering, or CO("NAME") to create it'),
    solver(),
    Factor("MATR_ASSE",
           Simple("MATRICE", CO, mandatory=True, produces=ASSEMBLED_TYPE,
                  doc='CO("NAME") of the assembled matrix'),
           Simple("OPTION", TEXT, mandatory=True, into=ASSEMBLY_OPTIONS,
                  unsupported={o: _MATRIX_REASON for o in ASSEMBLY_OPTIONS
                               if o not in SUPPORTED_MATRIX_OPTIONS}),
           Block(Eq("OPTION", "RIGI_MECA"), Simple("MODE_FOURIER", INT, default=0)),
           Block(Eq("OPTION", "RIGI_GEOM"), Simple("SIEF_ELGA", "cham_elem", mandatory=True),
                 Simple("MODE_FOURIER", INT, default=0)),
           Block(Eq("OPTION", "RIGI_THER"), Simple("MODE_FOURIER", INT, default=0)),
           max=MANY, doc="assembled matrices to create"),
    Factor("VECT_ASSE",
           Simple("VECTEUR", CO, mandatory=True, produces="cham_no",
                  doc='CO("NAME") of the assembled vector'),
           Simple("OPTION", TEXT, mandatory=True, into=("CHAR_MECA", "CHAR_ACOU", "CHAR_THER"),
                  unsupported={"CHAR_ACOU": "only mechanical loads are supported",
                               "CHAR_THER": "only mechanical loads are supported"}),
           Block(Eq("OPTION", "CHAR_MECA"), _loads(), Simple("MODE_FOURIER", INT, default=0)),
           Block(Eq("OPTION", "CHAR_THER"), Simple("CHARGE", "char_ther", max=MANY)),
           Block(Eq("OPTION", "CHAR_ACOU"), Simple("CHARGE", "char_acou", max=MANY)),
           max=MANY, doc="assembled load vectors to create"),
    title(),
    info(),
    kind="macro",
    rules=(AU_MOINS_UN("MATR_ASSE", "VECT_ASSE"),),
    doc="CALC_MATR_ELEM + NUME_DDL + ASSE_MATRICE (+ CALC_VECT_ELEM + ASSE_VECTEUR) in one "
        "macro; its outputs are named by CO().")

COMMANDS = (CALC_MATR_ELEM, CALC_VECT_ELEM, NUME_DDL, ASSE_MATRICE, ASSE_VECTEUR, ASSEMBLAGE)

_COMBINED = ("matr_asse_depl_r", "matr_asse_depl_c", "matr_asse_temp_r", "matr_asse_pres_r",
             "matr_asse_gene_r", "matr_asse_gene_c")


@record(frozen=True)
class _ByCombination(ResultRule):
    """COMB_MATR_ASSE's type: generalized when its first MATR_ASSE is, complex with COMB_C."""

    def evaluate(self, lookup):
        for factor, kind in (("COMB_C", "c"), ("COMB_R", "r")):
            value = lookup(factor)
            if value is UNKNOWN:
                return None
            if value is ABSENT:
                continue
            if isinstance(value, tuple) and not value:
                return None  # an empty list of occurrences: the catalog reports it
            first = value[0] if isinstance(value, tuple) else value
            matrix = first.get("MATR_ASSE") if isinstance(first, dict) else \
                getattr(first, "args", {}).get("MATR_ASSE")
            found = concept_type(getattr(matrix, "value", matrix))
            if found is UNKNOWN or found is None:
                return None
            return f"matr_asse_{'gene' if 'gene' in found else 'depl'}_{kind}"
        return "matr_asse_depl_r"

    def describe(self):
        return ("matr_asse_depl_c or matr_asse_gene_c with COMB_C, matr_asse_depl_r or "
                "matr_asse_gene_r with COMB_R, after the first MATR_ASSE")

    def possible(self):
        return ("matr_asse_depl_r", "matr_asse_depl_c", "matr_asse_gene_r", "matr_asse_gene_c")


COMB_MATR_ASSE = Command(
    "COMB_MATR_ASSE",
    Factor("COMB_R",
           Simple("MATR_ASSE", _COMBINED, mandatory=True),
           Simple("COEF_R", REAL, mandatory=True, doc="real coefficient of this matrix"),
           Simple("PARTIE", TEXT, into=("REEL", "IMAG"),
                  doc="the part of a complex matrix that is combined (mandatory for one)"),
           max=MANY, doc="Σ COEF_R · MATR_ASSE: a real matrix"),
    Factor("COMB_C",
           Simple("MATR_ASSE", _COMBINED, mandatory=True),
           Simple("COEF_R", REAL, doc="real coefficient of this matrix"),
           Simple("COEF_C", "C",
                  doc="complex coefficient: ('RI', re, im) or ('MP', modulus, degrees)"),
           max=MANY, rules=(UN_PARMI("COEF_R", "COEF_C"),),
           doc="Σ COEF · MATR_ASSE: a complex matrix"),
    Factor("CALC_AMOR_GENE", open=True,
           unsupported="CALC_AMOR_GENE is not supported"),
    Simple("SANS_CMP", TEXT, into=("LAGR",),
           doc="drop the Lagrange terms; Ressort eliminates blocked dofs instead of "
               "dualising them, so there are none (no effect)"),
    result=_ByCombination(),
    rules=(UN_PARMI("COMB_R", "COMB_C", "CALC_AMOR_GENE"),),
    doc="A linear combination of assembled matrices on the same numbering (COMB_C: "
        "complex coefficients, a complex matrix).")

COMMANDS = (*COMMANDS, COMB_MATR_ASSE)
