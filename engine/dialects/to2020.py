"""``ressort upgrade --to 2020``: our internal (2013) form → the syntax of Code_Aster 15.

The other direction of ``modern.py``, for a user who wants to hand a deck to today's
reference: each rule writes the 2020 form of one construct, as the reference team did
when they converted their own decks (dialect_modern.md §1, the O→N column). What cannot
keep its numbers is said where it is (``W-UPGRADE-NUMBERS``): the 2015 driver integrates
NEWMARK and DEVOGE differently, so a 2013 deck moved to 2020 computes slightly other
values there (§2.7, §2.8) — the text is right, the numbers are the new version's.

These rules run after the usual ones (the deck is first in our internal form) and are
never used to read a deck: ``marker`` is False and no pass of a run sees them.
"""

from __future__ import annotations

from ressort.dialects.calls import ArgList
from ressort.dialects.edits import TextEdit
from ressort.dialects.modern import STEP_KEYWORDS
from ressort.dialects.rule import Pass, Rule

_TRANSIENTS = ("DYNA_TRAN_MODAL", "DYNA_VIBRA")
_ERA = "2013 → 2020 (upgrade --to 2020)"


def _is_generalized(step: Pass, call, args: ArgList) -> bool:
    name = call.func.id
    return name == "DYNA_TRAN_MODAL" or (args.literal("BASE_CALCUL") == "GENE"
                                         and args.literal("TYPE_CALCUL") == "TRAN")


def _first(step: Pass, args: ArgList, name: str) -> ArgList | None:
    arg = args.get(name)
    found = step.occurrences(arg.value) if arg is not None else []
    return found[0] if found else None


def _transient(step: Pass) -> None:
    for call in step.calls(*_TRANSIENTS):
        args = step.args(call)
        if not _is_generalized(step, call, args):
            continue
        edits: list[TextEdit] = []
        if call.func.id == "DYNA_TRAN_MODAL":
            start, end = step.region(call.func)
            edits.append(TextEdit(start, end, "DYNA_VIBRA"))
            edits.append(args.insert_first("BASE_CALCUL='GENE', TYPE_CALCUL='TRAN'",
                                           (start, end)))
        edits += _schema(step, call, args)
        edits += _archive(step, args)
        drop = [a for a in args.args if a.name == "DRIVER"]
        edits += args.delete(drop)
        chocs = [a for a in args.args if a.name == "CHOC"]
        for arg in chocs:
            items = []
            for occurrence in step.occurrences(arg.value):
                fluid = occurrence.literal("LAME_FLUIDE") == "OUI"
                inner = [occurrence.text(a) for a in occurrence.args if a.name != "LAME_FLUIDE"]
                relation = "LAME_FLUIDE" if fluid else "DIS_CHOC"
                items.append(f"_F(RELATION='{relation}', {', '.join(inner)})")
            if items:
                value = f"({', '.join(items)},)" if len(items) > 1 else items[0]
                edits.append(args.replace(arg, f"COMPORTEMENT={value}"))
        step.propose(edits, call)


def _schema(step: Pass, call, args: ArgList) -> list[TextEdit]:
    """SCHEMA explicit (the 2015 default changed), EULER → DIFF_CENTRE, the step keywords
    from INCREMENT into SCHEMA_TEMPS, DEVOGE's fixed step and RK's old tolerance kept."""
    schema = _first(step, args, "SCHEMA_TEMPS")
    increment = _first(step, args, "INCREMENT")
    scheme = schema.literal("SCHEMA") if schema is not None else None
    extra: list[str] = []
    edits: list[TextEdit] = []
    if increment is not None:
        moved = [a for a in increment.args if a.name in STEP_KEYWORDS]
        extra += [increment.text(a) for a in moved]
        edits += increment.delete(moved)
        pas = increment.get("PAS")
        if scheme == "DEVOGE" and pas is not None and not moved \
                and not schema.has("PAS_MINI", "PAS_MAXI"):
            value = increment.value_text(pas)
            extra += [f"PAS_MINI={value}", f"PAS_MAXI={value}"]  # 2013 DEVOGE: fixed step
    if scheme in ("RUNGE_KUTTA_54", "RUNGE_KUTTA_32") and not schema.has("TOLERANCE"):
        extra.append("TOLERANCE=1.E-3")  # the 2013 default (2015: 1e-5)
    if scheme in ("NEWMARK", "DEVOGE"):
        step.warn("W-UPGRADE-NUMBERS", f"{scheme} of the 2015 driver computes other numbers "
                  "than 2013's (NEWMARK: the load of the step start; DEVOGE: its start "
                  "and matrices; dialect_modern.md §2.7–§2.8)", schema.owner,
                  hint="compare the results of both versions before relying on the "
                       "upgraded deck's values")
    if schema is None:
        inner = "".join(", " + e for e in extra)
        return edits + [args.append(f"SCHEMA_TEMPS=_F(SCHEMA='NEWMARK'{inner})",
                                    step.region(call.func))]
    if scheme == "EULER":
        edits.append(schema.replace_value(schema.get("SCHEMA"), "'DIFF_CENTRE'"))
    if extra:
        edits.append(schema.append(", ".join(extra)))
    return edits


def _archive(step: Pass, args: ArgList) -> list[TextEdit]:
    """INST / LIST_INST alone archived only those instants in 2013; in 2020 every step
    too, unless PAS_ARCH is huge (what the reference team wrote: 10**8)."""
    archive = _first(step, args, "ARCHIVAGE")
    if archive is None or archive.has("PAS_ARCH") or not archive.has("INST", "LIST_INST"):
        return []
    return [archive.append("PAS_ARCH=10**8")]


TRANSIENT_RULE = Rule(
    name="to2020-transient",
    era=_ERA,
    summary="DYNA_TRAN_MODAL becomes DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN'); "
            "SCHEMA explicit (NEWMARK when absent), EULER → DIFF_CENTRE, the step keywords "
            "into SCHEMA_TEMPS, DEVOGE with PAS_MINI = PAS_MAXI = PAS, RUNGE_KUTTA with "
            "TOLERANCE=1.E-3, ARCHIVAGE instants with PAS_ARCH=10**8, CHOC → "
            "COMPORTEMENT=_F(RELATION='DIS_CHOC') (LAME_FLUIDE: RELATION='LAME_FLUIDE', ours)",
    apply=_transient,
    before="T = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'),\n"
           "                    INCREMENT=_F(PAS=1.E-4, INST_FIN=1.),\n"
           "                    CHOC=_F(NOEUD_1='A', OBSTACLE=O, NORM_OBST=(1., 0., 0.)))\n",
    after="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', "
          "SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'),\n"
          "                    INCREMENT=_F(PAS=1.E-4, INST_FIN=1.),\n"
          "                    COMPORTEMENT=_F(RELATION='DIS_CHOC', NOEUD_1='A', OBSTACLE=O, "
          "NORM_OBST=(1., 0., 0.)))\n",
    valid=("2015-10-30", "2020-11-09"),
    marker=False,
)


def _modes(step: Pass) -> None:
    for call in step.calls("MODE_ITER_SIMULT", "MODE_ITER_INV"):
        args = step.args(call)
        calc_freq = _first(step, args, "CALC_FREQ")
        top = [args.text(a) for a in args.args
               if a.name not in ("CALC_FREQ", "METHODE", "CALC_MODE", "OPTION")]
        solveur = [args.text(a) for a in args.args if a.name == "METHODE"]
        option = None
        inner: list[str] = []
        if calc_freq is not None:
            option = calc_freq.literal("OPTION")
            inner = [calc_freq.text(a) for a in calc_freq.args if a.name != "OPTION"]
        if option is None and call.func.id == "MODE_ITER_INV":
            option = "AJUSTE"  # MODE_ITER_INV's default (CALC_MODES's is PLUS_PETITE)
        mode = _first(step, args, "CALC_MODE")
        if mode is not None:
            names = {"OPTION": "OPTION_INV", "PREC": "PREC_INV", "NMAX_ITER": "NMAX_ITER_INV"}
            solveur += [f"{names.get(a.name, a.name)}={mode.value_text(a)}" for a in mode.args]
        pieces = top
        if option is not None:
            pieces.append(f"OPTION='{option}'")
        if inner:
            pieces.append(f"CALC_FREQ=_F({', '.join(inner)})")
        if solveur:
            pieces.append(f"SOLVEUR_MODAL=_F({', '.join(solveur)})")
        start, end = step.region(call)
        step.propose([TextEdit(start, end, f"CALC_MODES({', '.join(pieces)})", (start, end))],
                     call)


MODES_RULE = Rule(
    name="to2020-calc-modes",
    era=_ERA,
    summary="MODE_ITER_SIMULT / MODE_ITER_INV become CALC_MODES (OPTION at the top, "
            "METHODE and CALC_MODE's keywords in SOLVEUR_MODAL)",
    apply=_modes,
    before="M = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=MA, METHODE='JACOBI',\n"
           "                     CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=4))\n",
    after="M = CALC_MODES(MATR_RIGI=K, MATR_MASS=MA, OPTION='PLUS_PETITE', "
          "CALC_FREQ=_F(NMAX_FREQ=4), SOLVEUR_MODAL=_F(METHODE='JACOBI'))\n",
    valid=("2014-06-18", "2020-11-09"),
    marker=False,
)


def _type_vect(step: Pass) -> None:
    for call in step.calls("PROJ_BASE"):
        args = step.args(call)
        edits = [occurrence.append("TYPE_VECT='FORC'")
                 for occurrence in _occurrences(step, args, "VECT_ASSE_GENE")
                 if not occurrence.has("TYPE_VECT")]
        step.propose(edits, call)


def _occurrences(step: Pass, args: ArgList, name: str) -> list[ArgList]:
    arg = args.get(name)
    return step.occurrences(arg.value) if arg is not None else []


TYPE_VECT_RULE = Rule(
    name="to2020-type-vect",
    era=_ERA,
    summary="PROJ_BASE/VECT_ASSE_GENE gets TYPE_VECT='FORC', mandatory since 2019",
    apply=_type_vect,
    before="PROJ_BASE(BASE=MODES, VECT_ASSE_GENE=_F(VECTEUR=CO('F'), VECT_ASSE=V))\n",
    after="PROJ_BASE(BASE=MODES, VECT_ASSE_GENE=_F(VECTEUR=CO('F'), VECT_ASSE=V, "
          "TYPE_VECT='FORC'))\n",
    valid=("2019-02-26", "2020-11-09"),
    marker=False,
)

TO_2020_RULES: tuple[Rule, ...] = (MODES_RULE, TRANSIENT_RULE, TYPE_VECT_RULE)
