"""Keyword groups that many commands share (the reference catalogs' ``C_*`` helpers).

Each helper returns fresh catalog entries, so a family module reads as the list of its
keywords: ``title()``, ``info()``, ``criterion()`` (CRITERE + PRECISION with the
RELATIF/ABSOLU blocks), ``solver()``, and the mesh-entity selectors.
"""

from __future__ import annotations

from ressort.catalog.schema import (
    CELL,
    CELL_GROUP,
    INT,
    MANY,
    NODE,
    NODE_GROUP,
    REAL,
    TEXT,
    Block,
    Eq,
    Factor,
    Not,
    Simple,
)

YES_NO = ("OUI", "NON")


def ne(keyword: str, value: object) -> Not:
    """``keyword != value`` (true when the keyword is absent, as in the reference)."""
    return Not(Eq(keyword, value))


def title() -> Simple:
    return Simple("TITRE", TEXT, max=MANY, doc="title lines of the produced concept")


def info(default: int | None = 1) -> Simple:
    if default is None:
        return Simple("INFO", INT, into=(1, 2), doc="level of the messages")
    return Simple("INFO", INT, default=default, into=(1, 2), doc="level of the messages")


def yes_no(name: str, default: str | None = None, doc: str = "", **extra) -> Simple:
    if default is None:
        return Simple(name, TEXT, into=YES_NO, doc=doc, **extra)
    return Simple(name, TEXT, default=default, into=YES_NO, doc=doc, **extra)


def criterion(precision: float = 1.0e-6, doc: str = "") -> tuple:
    """CRITERE (default RELATIF) and PRECISION (default ``precision`` when RELATIF,
    mandatory when ABSOLU): how instants or frequencies are matched."""
    return (
        Simple("CRITERE", TEXT, default="RELATIF", into=("RELATIF", "ABSOLU"),
               doc=doc or "relative or absolute matching tolerance"),
        Block(Eq("CRITERE", "RELATIF"),
              Simple("PRECISION", REAL, default=precision, doc="relative tolerance")),
        Block(Eq("CRITERE", "ABSOLU"),
              Simple("PRECISION", REAL, mandatory=True, doc="absolute tolerance")),
    )


def everything() -> Simple:
    return Simple("TOUT", TEXT, into=("OUI",), doc="the whole mesh")


def nodes(many: bool = True, unsupported: str | None = None) -> tuple[Simple, Simple]:
    limit = MANY if many else 1
    return (Simple("NOEUD", NODE, max=limit, unsupported=unsupported, doc="node names"),
            Simple("GROUP_NO", NODE_GROUP, max=limit, unsupported=unsupported,
                   doc="node group names"))


def cells(many: bool = True, unsupported: str | None = None) -> tuple[Simple, Simple]:
    limit = MANY if many else 1
    return (Simple("MAILLE", CELL, max=limit, unsupported=unsupported, doc="cell names"),
            Simple("GROUP_MA", CELL_GROUP, max=limit, unsupported=unsupported,
                   doc="cell group names"))


def solver(default: str = "MULT_FRONT",
           methods: tuple[str, ...] = ("MULT_FRONT", "LDLT", "MUMPS", "GCPC", "PETSC")) -> Factor:
    """SOLVEUR: linear solver options. Ressort solves its small dense systems directly,
    so these options change nothing; they are accepted (sub-keywords unchecked)."""
    return Factor("SOLVEUR",
                  Simple("METHODE", TEXT, default=default, into=methods,
                         doc="linear solver of the reference code (no effect in Ressort)"),
                  status="d", open=True,
                  doc="linear solver options; accepted, without effect on Ressort's results")


def renumbering(methods: tuple[str, ...] = ("MULT_FRONT", "LDLT", "GCPC", "PETSC", "MUMPS"),
                default: str = "MULT_FRONT") -> tuple:
    """METHODE and RENUM of a dof numbering (no effect on Ressort's results)."""
    return (
        Simple("METHODE", TEXT, default=default, into=methods,
               doc="solver the numbering is prepared for (no effect in Ressort)"),
        Block(Eq("METHODE", "MULT_FRONT"),
              Simple("RENUM", TEXT, default="METIS", into=("MD", "MDA", "METIS"))),
        Block(Eq("METHODE", "LDLT"),
              Simple("RENUM", TEXT, default="RCMK", into=("RCMK", "SANS"))),
        Block(Eq("METHODE", "MUMPS"),
              Simple("RENUM", TEXT, default="AUTO",
                     into=("AMD", "AMF", "PORD", "METIS", "QAMD", "SCOTCH", "AUTO"))),
        Block(Eq("METHODE", "GCPC"),
              Simple("RENUM", TEXT, default="RCMK", into=("RCMK", "SANS"))),
        Block(Eq("METHODE", "PETSC"),
              Simple("RENUM", TEXT, default="RCMK", into=("RCMK", "SANS"))),
    )
