"""Rules for the old form of DYNA_TRAN_MODAL (1990s–2011) and its CHOC occurrences.

Facts: the DYNA_TRAN_MODAL catalogs of 2002, 2010 and 2011 (METHODE with default EULER,
MASS_GENE / RIGI_GENE / AMOR_GENE, top-level AMOR_REDUIT / LIST_AMOR and NMAX_ITER /
RESI_RELA / LAMBDA, EXCIT/VECT_GENE, ETAT_INIT/DEPL_INIT_GENE, CHOC/COULOMB without
FROTTEMENT in 2002), the Eficas converter from version 10 to 11 (what moves where) and
the seed's list of tested keywords (CHOC/NOEU_2 in the 1990s).

The old form is recognised per call, by its own keywords: MASS_GENE is mandatory in it
and unknown to the modern form, so a deck may mix old and modern calls freely.
"""

from __future__ import annotations

from collections.abc import Callable

from ressort.dialects.calls import ArgList
from ressort.dialects.edits import TextEdit
from ressort.dialects.rule import Pass, Rule

ERA_METHODE = "≤ 2011 (versions ≤ 10)"
OLD_FORM_KEYWORDS = ("METHODE", "MASS_GENE", "RIGI_GENE", "AMOR_GENE", "AMOR_REDUIT",
                     "LIST_AMOR", "NMAX_ITER", "RESI_RELA", "LAMBDA")
ITMI_KEYWORDS = ("BASE_ELAS_FLUI", "NUME_VITE_FLUI", "ETAT_STAT", "PREC_DUREE", "CHOC_FLUI",
                 "NB_MODE", "NB_MODE_FLUI", "TS_REG_ETAB")
OLD_SCHEMES = {"ADAPT": "ADAPT_ORDRE2"}
TRANSIENTS = ("DYNA_TRAN_MODAL",)
CHOC_LIKE = ("CHOC", "FLAMBAGE", "ANTI_SISM")


def _old_form(args: ArgList) -> bool:
    return args.has(*OLD_FORM_KEYWORDS)


def _factor_occurrences(step: Pass, args: ArgList, *names: str) -> list[ArgList]:
    """The ``_F`` occurrences of the factor keywords ``names`` of one call, in that order."""
    found: list[ArgList] = []
    for name in names:
        arg = args.get(name)
        if arg is not None:
            found += step.occurrences(arg.value)
    return found


def _rename_in_factors(new_names: dict[str, str], *factors: str) -> Callable[[Pass], None]:
    """A rule body renaming keywords (old → new in ``new_names``) inside every occurrence
    of the factor keywords ``factors`` of each transient call.

    ETAT_INIT and the CHOC-like factors changed only their keyword names over the years:
    one body serves them, the table and the factors say what changed where.
    """
    def apply(step: Pass) -> None:
        for call in step.calls(*TRANSIENTS):
            args = step.args(call)
            edits: list[TextEdit] = []
            for occurrence in _factor_occurrences(step, args, *factors):
                edits += occurrence.rename_all(new_names)
            step.propose(edits, call)
    return apply


# ----------------------------------------------------------------------------- SCHEMA_TEMPS


def _schema(step: Pass) -> None:
    for call in step.calls(*TRANSIENTS):
        args = step.args(call)
        if not _old_form(args):
            continue
        methode = args.get("METHODE")
        if args.has("SCHEMA_TEMPS"):
            if methode is not None:
                step.loss("METHODE and SCHEMA_TEMPS are both given", call, "METHODE",
                          hint="keep SCHEMA_TEMPS=_F(SCHEMA=...) only")
            continue
        if methode is None:  # the old default, EULER, made explicit (modern: NEWMARK)
            step.propose([args.insert_first(args.factor("SCHEMA_TEMPS", "SCHEMA='EULER'"),
                                            origin=step.region(call.func))], call)
            continue
        scheme = args.value_text(methode)
        literal = args.literal("METHODE")
        if isinstance(literal, str) and literal in OLD_SCHEMES:
            scheme = scheme[0] + OLD_SCHEMES[literal] + scheme[-1]
        moved = [a for a in args.args if a.name in ITMI_KEYWORDS]
        inner = ", ".join(["SCHEMA=" + scheme] + [args.text(a) for a in moved])
        edits = [args.replace(methode, args.factor("SCHEMA_TEMPS", inner))]
        edits += args.delete(moved)
        diagonal = args.get("NB_MODE_DIAG")
        if diagonal is not None:  # removed in version 10 (Eficas converter 9 → 10)
            step.loss("NB_MODE_DIAG (ITMI) has no modern equivalent", diagonal.value,
                      "NB_MODE_DIAG", hint="remove NB_MODE_DIAG; the modern ITMI scheme "
                      "chooses the diagonalised modes itself")
            continue
        step.propose(edits, methode.value)


SCHEMA_RULE = Rule(
    name="dtm-schema",
    era=ERA_METHODE,
    summary="DYNA_TRAN_MODAL(METHODE=...) becomes SCHEMA_TEMPS=_F(SCHEMA=...) ('ADAPT' → "
            "'ADAPT_ORDRE2', the ITMI keywords move along); an old-form call without METHODE "
            "gets SCHEMA='EULER', the old default (the modern default is NEWMARK)",
    apply=_schema,
    before="T = DYNA_TRAN_MODAL(MASS_GENE=M, RIGI_GENE=K,\n"
           "                    INCREMENT=_F(INST_FIN=1., PAS=1.E-4))\n",
    after="T = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'), MASS_GENE=M, RIGI_GENE=K,\n"
          "                    INCREMENT=_F(INST_FIN=1., PAS=1.E-4))\n",
)


# ----------------------------------------------------------------------------- matrices

_MATRICES = {"MASS_GENE": "MATR_MASS", "RIGI_GENE": "MATR_RIGI", "AMOR_GENE": "MATR_AMOR"}


def _matrices(step: Pass) -> None:
    for call in step.calls(*TRANSIENTS):
        args = step.args(call)
        step.propose(args.rename_all(_MATRICES), call)


MATRICES_RULE = Rule(
    name="dtm-matrices",
    era=ERA_METHODE,
    summary="DYNA_TRAN_MODAL: MASS_GENE, RIGI_GENE, AMOR_GENE become MATR_MASS, MATR_RIGI, "
            "MATR_AMOR",
    apply=_matrices,
    before="T = DYNA_TRAN_MODAL(METHODE='EULER', MASS_GENE=M, RIGI_GENE=K)\n",
    after="T = DYNA_TRAN_MODAL(METHODE='EULER', MATR_MASS=M, MATR_RIGI=K)\n",
)


# ----------------------------------------------------------------------------- factor moves


def _move_rule(factor: str, keywords: tuple[str, ...]):
    def apply(step: Pass) -> None:
        for call in step.calls(*TRANSIENTS):
            args = step.args(call)
            moved = [a for a in args.args if a.name in keywords]
            if not moved:
                continue
            if args.has(factor):
                step.loss(f"{', '.join(a.name for a in moved)} given at the top level and "
                          f"{factor} too", call, moved[0].name,
                          hint=f"put {', '.join(a.name for a in moved)} inside {factor}")
                continue
            step.propose(args.move_into_factor(moved, factor), moved[0].value)
    return apply


AMOR_MODAL_RULE = Rule(
    name="dtm-amor-modal",
    era=ERA_METHODE,
    summary="DYNA_TRAN_MODAL: top-level AMOR_REDUIT / LIST_AMOR move into AMOR_MODAL=_F(...)",
    apply=_move_rule("AMOR_MODAL", ("AMOR_REDUIT", "LIST_AMOR")),
    before="T = DYNA_TRAN_MODAL(MATR_MASS=M, AMOR_REDUIT=(0.,), MATR_RIGI=K)\n",
    after="T = DYNA_TRAN_MODAL(MATR_MASS=M, AMOR_MODAL=_F(AMOR_REDUIT=(0.,)), MATR_RIGI=K)\n",
)

PARA_LAME_FLUI_RULE = Rule(
    name="dtm-para-lame-flui",
    era=ERA_METHODE,
    summary="DYNA_TRAN_MODAL: top-level NMAX_ITER, RESI_RELA, LAMBDA (fluid-film fixed point) "
            "move into PARA_LAME_FLUI=_F(...)",
    apply=_move_rule("PARA_LAME_FLUI", ("NMAX_ITER", "RESI_RELA", "LAMBDA")),
    before="T = DYNA_TRAN_MODAL(MATR_MASS=M,\n"
           "                    NMAX_ITER=30, RESI_RELA=1.2E-2,\n"
           "                    MATR_RIGI=K)\n",
    after="T = DYNA_TRAN_MODAL(MATR_MASS=M,\n"
          "                    PARA_LAME_FLUI=_F(NMAX_ITER=30, RESI_RELA=1.2E-2),\n"
          "                    MATR_RIGI=K)\n",
)


# ----------------------------------------------------------------------------- EXCIT

_EXCIT_NAMES = {"VECT_GENE": "VECT_ASSE_GENE", "NUME_MODE": "NUME_ORDRE"}
_NO_MEANS_ABSENT = ("MULT_APPUI", "CORR_STAT")  # 2002: 'OUI'/'NON'; modern: 'OUI' or absent


def _excit(step: Pass) -> None:
    for call in step.calls(*TRANSIENTS):
        args = step.args(call)
        edits: list[TextEdit] = []
        for occurrence in _factor_occurrences(step, args, "EXCIT"):
            edits += occurrence.rename_all(_EXCIT_NAMES)
            dropped = [a for a in occurrence.args
                       if a.name in _NO_MEANS_ABSENT and occurrence.literal(a.name) == "NON"]
            if dropped:
                edits += occurrence.delete(dropped)
        step.propose(edits, call)


EXCIT_RULE = Rule(
    name="dtm-excit",
    era=ERA_METHODE,
    summary="DYNA_TRAN_MODAL/EXCIT: VECT_GENE becomes VECT_ASSE_GENE, NUME_MODE becomes "
            "NUME_ORDRE; MULT_APPUI='NON' / CORR_STAT='NON' (the same as absent) go",
    apply=_excit,
    before="T = DYNA_TRAN_MODAL(EXCIT=_F(VECT_GENE=FGEN, FONC_MULT=F))\n",
    after="T = DYNA_TRAN_MODAL(EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=F))\n",
)


# ----------------------------------------------------------------------------- ETAT_INIT

_ETAT_INIT_NAMES = {"RESU_GENE": "RESULTAT", "DEPL_INIT_GENE": "DEPL",
                    "VITE_INIT_GENE": "VITE", "INIT_GENE": "DEPL"}


ETAT_INIT_RULE = Rule(
    name="dtm-etat-init",
    era=ERA_METHODE,
    summary="DYNA_TRAN_MODAL/ETAT_INIT: RESU_GENE, DEPL_INIT_GENE, VITE_INIT_GENE become "
            "RESULTAT, DEPL, VITE",
    apply=_rename_in_factors(_ETAT_INIT_NAMES, "ETAT_INIT"),
    before="T = DYNA_TRAN_MODAL(ETAT_INIT=_F(DEPL_INIT_GENE=Q0, VITE_INIT_GENE=V0))\n",
    after="T = DYNA_TRAN_MODAL(ETAT_INIT=_F(DEPL=Q0, VITE=V0))\n",
)


# ----------------------------------------------------------------------------- ARCHIVAGE


def _archivage(step: Pass) -> None:
    for call in step.calls(*TRANSIENTS):
        args = step.args(call)
        for occurrence in _factor_occurrences(step, args, "ARCHIVAGE"):
            arg = occurrence.get("LIST_ARCH")
            if arg is not None:
                step.loss("ARCHIVAGE/LIST_ARCH (a list of step numbers) has no modern "
                          "equivalent", arg.value, "LIST_ARCH",
                          hint="archive every n steps with ARCHIVAGE=_F(PAS_ARCH=n), or list "
                               "the instants with ARCHIVAGE=_F(LIST_INST=...)")


ARCHIVAGE_RULE = Rule(
    name="dtm-archivage",
    era=ERA_METHODE,
    summary="DYNA_TRAN_MODAL/ARCHIVAGE/LIST_ARCH (step numbers) has no modern equivalent: "
            "an E-DIALECT-LOSS error (PAS_ARCH is unchanged)",
    apply=_archivage,
    before="T = DYNA_TRAN_MODAL(ARCHIVAGE=_F(LIST_ARCH=STEPS))\n",
    after="T = DYNA_TRAN_MODAL(ARCHIVAGE=_F(LIST_ARCH=STEPS))\n",
)


# ----------------------------------------------------------------------------- CHOC


def _choc_friction(step: Pass) -> None:
    for call in step.calls(*TRANSIENTS):
        args = step.args(call)
        edits: list[TextEdit] = []
        for occurrence in _factor_occurrences(step, args, "CHOC"):
            coulomb = occurrence.get("COULOMB")
            if coulomb is None or occurrence.has("FROTTEMENT"):
                continue
            new = occurrence.keyword("FROTTEMENT", "'COULOMB'")
            if not occurrence.has("AMOR_TAN"):  # its old default; the modern one is none
                new += ", " + occurrence.keyword("AMOR_TAN", "0.")
            edits.append(occurrence.insert_before(coulomb, new))
        step.propose(edits, call)


CHOC_FRICTION_RULE = Rule(
    name="choc-frottement",
    era="1990s–2005 (versions ≤ 7)",
    summary="CHOC with COULOMB but no FROTTEMENT (the old form) gets FROTTEMENT='COULOMB' and "
            "the old default AMOR_TAN=0.",
    apply=_choc_friction,
    before="T = DYNA_TRAN_MODAL(CHOC=_F(NOEUD_1='N1', RIGI_TAN=1.E6, COULOMB=0.3))\n",
    after="T = DYNA_TRAN_MODAL(CHOC=_F(NOEUD_1='N1', RIGI_TAN=1.E6, FROTTEMENT='COULOMB', "
          "AMOR_TAN=0., COULOMB=0.3))\n",
)

_NODE_NAMES = {"NOEU_1": "NOEUD_1", "NOEU_2": "NOEUD_2"}


CHOC_NODES_RULE = Rule(
    name="choc-noeu",
    era="1990s (versions ≤ 4)",
    summary="CHOC (and FLAMBAGE, ANTI_SISM): NOEU_1 / NOEU_2 become NOEUD_1 / NOEUD_2",
    apply=_rename_in_factors(_NODE_NAMES, *CHOC_LIKE),
    before="T = DYNA_TRAN_MODAL(CHOC=_F(NOEU_1='NO1', NOEU_2='NO2', OBSTACLE=WALL))\n",
    after="T = DYNA_TRAN_MODAL(CHOC=_F(NOEUD_1='NO1', NOEUD_2='NO2', OBSTACLE=WALL))\n",
)
