"""CREA_RESU: a result built from fields given one by one.

Facts from the reference code's 2013 catalog (``crea_resu``) and its routine for
OPERATION='AFFE' (crtype, read for the order of things): OPERATION is mandatory; with
'AFFE', TYPE_RESU and NOM_CHAM are, and each AFFE occurrence gives one field (CHAM_GD)
with, per result type, its access (NOM_CAS for MULT_ELAS, INST for the evolutions,
NUME_MODE/FREQ for modes, FREQ for harmonic results). The concept produced is of the
TYPE_RESU's type; reuse adds to an existing one.

Ressort builds MULT_ELAS results of nodal displacement fields (NOM_CHAM='DEPL'), as
real decks make the interface modes of a Ritz basis (DEFI_BASE_MODALE MODE_INTF). The
other operations and result types are valid and refused.
"""

from __future__ import annotations

from ressort.catalog.common import info, title
from ressort.catalog.schema import (
    FIELD_TYPES,
    INT,
    MANY,
    REAL,
    TEXT,
    UN_PARMI,
    Block,
    ByValue,
    Command,
    Eq,
    Factor,
    In,
    Simple,
)

OPERATIONS = ("AFFE", "ASSE", "ECLA_PG", "PERM_CHAM", "PROL_RTZ", "PREP_VRC1", "PREP_VRC2")
RESULT_KINDS = ("MODE_MECA", "MULT_ELAS", "EVOL_ELAS", "EVOL_NOLI", "DYNA_HARMO",
                "DYNA_TRANS", "FOURIER_ELAS", "EVOL_THER", "EVOL_VARC", "EVOL_CHAR",
                "FOURIER_THER")
_DONE = "Ressort creates MULT_ELAS results of displacement fields (OPERATION='AFFE') only"
_EVOLUTIONS = ("EVOL_ELAS", "EVOL_NOLI", "EVOL_THER", "EVOL_VARC", "EVOL_CHAR", "DYNA_TRANS")
_CRITERIA = ("RELATIF", "ABSOLU")


def field_checks(bound: dict, report) -> None:
    """A MULT_ELAS of Ressort holds displacements: another NOM_CHAM is refused here,
    where the check sees it, as the run would refuse it."""
    name = bound.get("NOM_CHAM")
    if bound.get("TYPE_RESU") == "MULT_ELAS" and isinstance(name, str) and name != "DEPL":
        report("E-NOT-SUPPORTED", f"NOM_CHAM='{name}' is not supported by Ressort",
               ("NOM_CHAM",), "a MULT_ELAS of Ressort holds displacement fields: "
                              "NOM_CHAM='DEPL'")


_AFFE = Factor(
    "AFFE",
    Simple("CHAM_GD", FIELD_TYPES, mandatory=True, doc="the field of this order"),
    Simple("MODELE", "modele", doc="the model the field is on (its mesh must be the field's)"),
    Simple("CHAM_MATER", "cham_mater"),
    Simple("CARA_ELEM", "cara_elem"),
    Block(Eq("TYPE_RESU", "MULT_ELAS"),
          Simple("NOM_CAS", TEXT, doc="the name of the load case (the order's NOM_CAS)"),
          Simple("CHARGE", "char_meca", max=MANY, doc="loads recorded with the order")),
    Block(In("TYPE_RESU", _EVOLUTIONS),
          Simple("INST", REAL, max=MANY), Simple("LIST_INST", "listr8"),
          Simple("NUME_INIT", INT, val_min=1), Simple("NUME_FIN", INT, val_min=1),
          Simple("PRECISION", REAL, default=0.0),
          Simple("CRITERE", TEXT, default="RELATIF", into=_CRITERIA),
          rules=(UN_PARMI("INST", "LIST_INST"),)),
    Block(In("TYPE_RESU", ("FOURIER_ELAS", "FOURIER_THER")),
          Simple("NUME_MODE", INT),
          Simple("TYPE_MODE", TEXT, default="SYME", into=("SYME", "ANTI", "TOUS"))),
    Block(Eq("TYPE_RESU", "FOURIER_ELAS"), Simple("CHARGE", "char_meca", max=MANY)),
    Block(Eq("TYPE_RESU", "MODE_MECA"), Simple("NUME_MODE", INT), Simple("FREQ", REAL)),
    Block(Eq("TYPE_RESU", "DYNA_HARMO"),
          Simple("FREQ", REAL, max=MANY), Simple("LIST_FREQ", "listr8"),
          Simple("CRITERE", TEXT, default="RELATIF", into=_CRITERIA),
          Simple("PRECISION", REAL, default=0.0),
          rules=(UN_PARMI("FREQ", "LIST_FREQ"),)),
    status="o", max=MANY,
    doc="one field per occurrence; each adds an order (MULT_ELAS: numbered after the "
        "orders the result already has)")

CREA_RESU = Command(
    "CREA_RESU",
    Simple("OPERATION", TEXT, mandatory=True, into=OPERATIONS,
           unsupported={op: _DONE for op in OPERATIONS if op != "AFFE"},
           doc="how the result is made"),
    Block(
        Eq("OPERATION", "AFFE"),
        Simple("TYPE_RESU", TEXT, mandatory=True, into=RESULT_KINDS,
               unsupported={kind: _DONE for kind in RESULT_KINDS if kind != "MULT_ELAS"},
               doc="the type of the result"),
        Simple("NOM_CHAM", TEXT, mandatory=True, doc="the field the occurrences give"),
        Block(In("TYPE_RESU", ("MODE_MECA", "DYNA_HARMO", "DYNA_TRANS")),
              Simple("MATR_RIGI", "matr_asse_depl_r"), Simple("MATR_MASS", "matr_asse_depl_r")),
        Factor("COMPORTEMENT", open=True, unsupported="behaviour laws are not supported"),
        Block(In("TYPE_RESU", ("EVOL_ELAS", "EVOL_THER", "EVOL_NOLI")),
              Factor("EXCIT", open=True, max=MANY, unsupported=_DONE)),
        _AFFE),
    Block(In("OPERATION", tuple(op for op in OPERATIONS if op != "AFFE")), open=True),
    info(),
    title(),
    result=ByValue("TYPE_RESU", {kind: kind.lower() for kind in RESULT_KINDS}),
    reuse="optional",
    checks=(field_checks,),
    doc="A result made of fields given one by one (MULT_ELAS: one order per AFFE "
        "occurrence, named by NOM_CAS); with reuse, the orders are added to the result's.")

COMMANDS = (CREA_RESU,)
