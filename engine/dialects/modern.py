"""Rules for the decks of Code_Aster 12–15 (2014–2020): the modern forms → our internal one.

The catalog Ressort validates against is the 2013 one (the last with LAME_FLUIDE). The
reference's later versions renamed and moved keywords (dialect_modern.md §1); each rule
here rewrites one of those newer forms into the 2013 form, so a 2020 deck runs through
the same validation and executor as a 2013 deck. The direction is new → internal, the
opposite of the older rules, so these rules never *date* a deck as old (``marker`` is
False): the modern forms date it from below instead (``MODERN_MARKERS``, read by the era
estimate), and ``driver-2015`` writes out the one thing that changes numbers — which
transient driver the deck's version ran (dialect_modern.md §2).

Facts (keyword names, values, dates) from dialect_modern.md §1, itself read from the
reference's catalogs 2013–2020.
"""

from __future__ import annotations

from collections.abc import Callable

from ressort.dialects.calls import Arg, ArgList
from ressort.dialects.edits import TextEdit
from ressort.dialects.rule import Pass, Rule
from ressort.syntax import ast

ERA_MODERN = "2014–2020 (versions 12.2–15)"
LAST = "2020-11-09"  # the newest catalog read (HEAD of the 2020 suite)
DRIVER_CHANGE = "2015-10-30"  # DYNA_TRAN_MODAL removed, the DYNA_VIBRA GENE driver rewritten


# ----------------------------------------------------------------------------- helpers


def _pieces(args: ArgList, skip: tuple[str, ...] = ()) -> list[str]:
    """The text of every named argument of ``args`` except ``skip``, as written."""
    return [args.text(arg) for arg in args.args if arg.name not in skip]


def _is_gene_tran(args: ArgList) -> bool:
    return args.literal("BASE_CALCUL") == "GENE" and args.literal("TYPE_CALCUL") == "TRAN"


def _schema_occurrence(step: Pass, args: ArgList) -> ArgList | None:
    arg = args.get("SCHEMA_TEMPS")
    if arg is None:
        return None
    found = step.occurrences(arg.value)
    return found[0] if found else None


def _gene_transients(step: Pass) -> list[tuple[ast.Call, ArgList]]:
    found = []
    for call in step.calls("DYNA_VIBRA"):
        args = step.args(call)
        if _is_gene_tran(args):
            found.append((call, args))
    return found


# ----------------------------------------------------------------------------- CALC_MODES

_SIMULT_OPTIONS = ("PLUS_PETITE", "PLUS_GRANDE", "CENTRE", "BANDE", "TOUT")
_INVERSE_OPTIONS = ("SEPARE", "AJUSTE", "PROCHE")
# SOLVEUR_MODAL keywords that MODE_ITER_SIMULT reads in CALC_FREQ, not at its top level
_SIMULT_IN_CALC_FREQ = ("DIM_SOUS_ESPACE", "COEF_DIM_ESPACE", "APPROCHE")
_INVERSE_CALC_MODE = {"OPTION_INV": "OPTION", "PREC_INV": "PREC", "NMAX_ITER_INV": "NMAX_ITER"}
_INVERSE_IN_CALC_FREQ = ("NMAX_ITER_SEPARE", "PREC_SEPARE", "NMAX_ITER_AJUSTE", "PREC_AJUSTE")
_DROPPED = ("AMELIORATION", "IMPRESSION", "PARALLELISME_MACRO", "FILTRE_MODE", "NORM_MODE")


def _calc_modes(step: Pass) -> None:
    for call in step.calls("CALC_MODES"):
        args = step.args(call)
        option = args.literal("OPTION")
        if args.has("OPTION") and option is None:
            step.loss("CALC_MODES / OPTION must be a literal text here", call, "OPTION",
                      hint="write OPTION='PLUS_PETITE' (or another option) literally")
            continue
        option = option or "PLUS_PETITE"
        if option not in _SIMULT_OPTIONS + _INVERSE_OPTIONS:
            continue  # the catalog of MODE_ITER_* reports the value
        inverse = option in _INVERSE_OPTIONS
        if _lost(step, args, call):
            continue
        calc_freq_name = "CALC_CHAR_CRIT" if args.has("CALC_CHAR_CRIT") else "CALC_FREQ"
        calc_freq = [f"OPTION='{option}'"] if args.has("OPTION") else []
        top: list[str] = []
        calc_mode: list[str] = []
        for name in (calc_freq_name,):
            arg = args.get(name)
            if arg is not None:
                found = step.occurrences(arg.value)
                if not found:
                    step.loss(f"CALC_MODES / {name} must be written _F(...) here", arg.value,
                              name, hint=f"write {name}=_F(...) in the call")
                    break
                calc_freq += _pieces(found[0])
        else:
            solveur = args.get("SOLVEUR_MODAL")
            if solveur is not None:
                for occurrence in step.occurrences(solveur.value):
                    for arg in occurrence.args:
                        text = occurrence.text(arg)
                        if inverse and arg.name in _INVERSE_CALC_MODE:
                            calc_mode.append(f"{_INVERSE_CALC_MODE[arg.name]}="
                                             f"{occurrence.value_text(arg)}")
                        elif inverse and arg.name in _INVERSE_IN_CALC_FREQ:
                            calc_freq.append(text)
                        elif not inverse and arg.name in _SIMULT_IN_CALC_FREQ:
                            calc_freq.append(text)
                        elif not inverse and arg.name == "MODE_RIGIDE":
                            if occurrence.literal("MODE_RIGIDE") == "OUI":
                                top.append("OPTION='MODE_RIGIDE'")
                        elif not inverse:
                            top.append(text)
            for arg in args.args:
                if arg.name in ("OPTION", calc_freq_name, "SOLVEUR_MODAL") + _DROPPED:
                    continue
                if arg.name == "VERI_MODE":
                    top.append(_veri_mode(step, args, arg, inverse))
                elif arg.name == "STOP_BANDE_VIDE" and inverse:
                    continue
                else:
                    top.append(args.text(arg))
            if calc_freq:
                top.append(f"{calc_freq_name}=_F({', '.join(calc_freq)})")
            if calc_mode:
                top.append(f"CALC_MODE=_F({', '.join(calc_mode)})")
            name = "MODE_ITER_INV" if inverse else "MODE_ITER_SIMULT"
            start, end = step.region(call)
            edits = [TextEdit(start, end, f"{name}({', '.join(top)})", (start, end))]
            edits += _norm_mode_after(step, call, args)
            step.propose(edits, call)


def _veri_mode(step: Pass, args: ArgList, arg: Arg, inverse: bool) -> str:
    """VERI_MODE with STURM 'GLOBAL'/'LOCAL'/'OUI' → 'OUI' (what the macro passes on);
    MODE_ITER_INV has no STURM."""
    found = step.occurrences(arg.value)
    if not found:
        return args.text(arg)
    occurrence = found[0]
    inner = []
    for item in occurrence.args:
        if item.name == "STURM":
            if inverse:
                continue
            value = occurrence.literal("STURM")
            inner.append("STURM='OUI'" if value in ("GLOBAL", "LOCAL", "OUI") else
                         "STURM='NON'")
        elif item.name == "PREC_SHIFT" and inverse:
            continue
        else:
            inner.append(occurrence.text(item))
    return f"VERI_MODE=_F({', '.join(inner)})"


def _lost(step: Pass, args: ArgList, call: ast.Call) -> bool:
    """Report what CALC_MODES offers and its internal form cannot say; True if any."""
    lost = False
    if args.literal("AMELIORATION") == "OUI":
        step.loss("CALC_MODES / AMELIORATION='OUI' (a refinement pass) is not supported",
                  args.get("AMELIORATION").value, "AMELIORATION",
                  hint="remove AMELIORATION: Ressort's modes are converged to machine "
                       "precision")
        lost = True
    if args.has("FILTRE_MODE"):
        step.loss("CALC_MODES / FILTRE_MODE is not supported", args.get("FILTRE_MODE").value,
                  "FILTRE_MODE", hint="filter the modes with EXTR_MODE after CALC_MODES")
        lost = True
    if args.has("NORM_MODE") and _assigned_name(step, call) is None:
        step.loss("CALC_MODES / NORM_MODE needs the call to be assigned to a name",
                  args.get("NORM_MODE").value, "NORM_MODE",
                  hint="write MODES = CALC_MODES(...), or normalise with NORM_MODE after")
        lost = True
    return lost


def _assigned_name(step: Pass, call: ast.Call) -> str | None:
    for node in step.module.body:
        if isinstance(node, ast.Assign) and node.value is call and len(node.targets) == 1 \
                and isinstance(node.targets[0], ast.Name):
            return node.targets[0].id
    return None


def _norm_mode_after(step: Pass, call: ast.Call, args: ArgList) -> list[TextEdit]:
    """CALC_MODES(NORM_MODE=_F(NORME=...)) → a NORM_MODE(reuse=...) statement after it."""
    arg = args.get("NORM_MODE")
    if arg is None:
        return []
    name = _assigned_name(step, call)
    found = step.occurrences(arg.value)
    inner = _pieces(found[0], skip=("INFO",)) if found else []
    end = step.region(call)[1]
    text = f"\n{name} = NORM_MODE(reuse={name}, MODE={name}" + \
        "".join(", " + piece for piece in inner) + ")"
    return [TextEdit(end, end, text, step.region(arg.value))]


CALC_MODES_RULE = Rule(
    name="calc-modes",
    era=ERA_MODERN,
    summary="CALC_MODES becomes MODE_ITER_SIMULT (OPTION PLUS_PETITE, PLUS_GRANDE, CENTRE, "
            "BANDE, TOUT) or MODE_ITER_INV (SEPARE, AJUSTE, PROCHE): OPTION moves into "
            "CALC_FREQ, SOLVEUR_MODAL's keywords to where MODE_ITER_* reads them, "
            "VERI_MODE/STURM 'GLOBAL'/'LOCAL' to 'OUI', NORM_MODE to a NORM_MODE command "
            "after (the macro's own expansion; same defaults, same numbers)",
    apply=_calc_modes,
    before="MODES = CALC_MODES(MATR_RIGI=K, MATR_MASS=M, OPTION='CENTRE',\n"
           "                   CALC_FREQ=_F(FREQ=10., NMAX_FREQ=3),\n"
           "                   SOLVEUR_MODAL=_F(METHODE='SORENSEN'))\n",
    after="MODES = MODE_ITER_SIMULT(METHODE='SORENSEN', MATR_RIGI=K, MATR_MASS=M, "
          "CALC_FREQ=_F(OPTION='CENTRE', FREQ=10., NMAX_FREQ=3))\n",
    valid=("2014-06-18", LAST),
    marker=False,
)


# ----------------------------------------------------------------------------- COMPORTEMENT

# RELATION → the 2013 factor keyword it came from (same sub-keywords at the 2016 move)
_RELATIONS = {"DIS_CHOC": "CHOC", "FLAMBAGE": "FLAMBAGE", "ANTI_SISM": "ANTI_SISM",
              "RELA_EFFO_DEPL": "RELA_EFFO_DEPL", "RELA_EFFO_VITE": "RELA_EFFO_VITE",
              "ROTOR_FISS": "ROTOR_FISS", "PALIER_EDYOS": "PALIER_EDYOS",
              "LAME_FLUIDE": "CHOC"}
_NO_2013_FACTOR = ("DIS_VISC", "DIS_ECRO_TRAC", "YACS")
# relations that a 2016+ deck names by a default title when it gives no INTITULE
_DEFAULT_TITLED = ("DIS_CHOC", "FLAMBAGE", "ANTI_SISM")


def default_title(relation: str, number: int) -> str:
    """The title the 2015 driver gives a nonlinearity without INTITULE: its type on 16
    characters, then its number among all COMPORTEMENT occurrences on 8 digits
    (reference routines dtmprep_noli_choc/_flam/_ants (2020)); decks of 2016–2020
    name links so in RECU_FONCTION(INTITULE=...)."""
    return f"{relation:<16}{number:08d}"


# relations whose 2013 law keyword RELATION became FONCTION in 2016
_FUNCTION_RENAMED = ("RELA_EFFO_DEPL", "RELA_EFFO_VITE")


def _comportement(step: Pass) -> None:
    for call in step.calls("DYNA_VIBRA"):
        args = step.args(call)
        arg = args.get("COMPORTEMENT")
        if arg is None:
            continue
        occurrences = step.occurrences(arg.value)
        if not occurrences:
            step.loss("COMPORTEMENT must be written _F(...) (or a tuple of them) here",
                      arg.value, "COMPORTEMENT", hint="write COMPORTEMENT=_F(RELATION=...)")
            continue
        groups: dict[str, list[str]] = {}
        bad = False
        for number, occurrence in enumerate(occurrences, start=1):
            relation = occurrence.literal("RELATION")
            if relation in _NO_2013_FACTOR:
                step.loss(f"COMPORTEMENT / RELATION='{relation}' is not supported by "
                          "Ressort", occurrence.owner, "RELATION",
                          hint="Ressort computes DIS_CHOC (with COULOMB friction) and its "
                               "own LAME_FLUIDE")
                bad = True
                continue
            if relation not in _RELATIONS:
                step.loss("COMPORTEMENT / RELATION must be a literal relation name "
                          f"({', '.join(_RELATIONS)})", occurrence.owner, "RELATION",
                          hint="write RELATION='DIS_CHOC'")
                bad = True
                continue
            if relation == "FLAMBAGE" and not occurrence.has("RIGI_NOR_POST_FL"):
                step.loss("FLAMBAGE without RIGI_NOR_POST_FL is the law of 2018-04-10 "
                          "(ENFO_FL, LARG_PLAT, DEPL_POST_FL / RIGI_POST_FL lists), which "
                          "Ressort does not compute", occurrence.owner, "RELATION",
                          hint="the 2013 law needs RIGI_NOR_POST_FL (its post-buckling "
                               "stiffness)")
                bad = True
                continue
            inner = _pieces(occurrence, skip=("RELATION", "FONCTION"))
            function = occurrence.get("FONCTION")
            if function is not None and relation in _FUNCTION_RENAMED:
                # the 2013 factor named its law RELATION; the 2016 move gave that name
                # to the relation's kind and called the law FONCTION
                inner.append(f"RELATION={occurrence.value_text(function)}")
            elif function is not None:
                inner.append(occurrence.text(function))
            if relation == "LAME_FLUIDE":
                inner.insert(0, "LAME_FLUIDE='OUI'")
            if relation in _DEFAULT_TITLED and not occurrence.has("INTITULE"):
                inner.insert(0, f"INTITULE='{default_title(relation, number)}'")
            groups.setdefault(_RELATIONS[relation], []).append(f"_F({', '.join(inner)})")
        if bad:
            continue
        if any(args.has(factor) for factor in groups):
            step.loss("COMPORTEMENT and the old factor keywords are both given", arg.value,
                      "COMPORTEMENT", hint="give the nonlinearities in COMPORTEMENT only")
            continue
        new = ", ".join(f"{factor}=({', '.join(items)},)" if len(items) > 1 else
                        f"{factor}={items[0]}" for factor, items in groups.items())
        step.propose([args.replace(arg, new)], arg.value)


COMPORTEMENT_RULE = Rule(
    name="comportement",
    era="2016–2020 (versions 13.3–15)",
    summary="DYNA_VIBRA/COMPORTEMENT=_F(RELATION='DIS_CHOC', ...) becomes CHOC=_F(...) "
            "(FLAMBAGE, ANTI_SISM, RELA_EFFO_DEPL/VITE, ROTOR_FISS, PALIER_EDYOS: the factor "
            "of that name), in the order of the occurrences; a DIS_CHOC, FLAMBAGE or "
            "ANTI_SISM without INTITULE gets the 2015 driver's title (its type on 16 "
            "characters, its number on 8); RELA_EFFO_*'s FONCTION is the 2013 RELATION; "
            "RELATION='LAME_FLUIDE' is Ressort's own extension: a CHOC with "
            "LAME_FLUIDE='OUI'",
    apply=_comportement,
    before="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
           "               COMPORTEMENT=_F(RELATION='DIS_CHOC', GROUP_NO_1='P', "
           "OBSTACLE=OBS, NORM_OBST=(0., 0., 1.), RIGI_NOR=1.E6))\n",
    after="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
          "               CHOC=_F(INTITULE='DIS_CHOC        00000001', GROUP_NO_1='P', "
          "OBSTACLE=OBS, NORM_OBST=(0., 0., 1.), RIGI_NOR=1.E6))\n",
    valid=("2016-08-22", LAST),
    marker=False,
)


# ----------------------------------------------------------------------------- SCHEMA_TEMPS

STEP_KEYWORDS = ("PAS_MAXI", "PAS_MINI", "VITE_MIN", "COEF_MULT_PAS", "COEF_DIVI_PAS",
                 "PAS_LIMI_RELA", "NB_POIN_PERIODE", "NMAX_ITER_PAS")


def _step_keywords(step: Pass) -> None:
    for _call, args in _gene_transients(step):
        schema = _schema_occurrence(step, args)
        if schema is None:
            continue
        moved = [a for a in schema.args if a.name in STEP_KEYWORDS]
        if not moved:
            continue
        increment = args.get("INCREMENT")
        targets = step.occurrences(increment.value) if increment is not None else []
        if len(targets) != 1:
            step.loss("the step keywords of SCHEMA_TEMPS need one INCREMENT=_F(...) to go "
                      "into", moved[0].value, moved[0].name,
                      hint="write INCREMENT=_F(PAS=..., INST_FIN=...) in the call")
            continue
        clash = [a.name for a in moved if targets[0].has(a.name)]
        if clash:
            step.loss(f"{', '.join(clash)} given both in SCHEMA_TEMPS and INCREMENT",
                      moved[0].value, moved[0].name, hint="keep them in SCHEMA_TEMPS only")
            continue
        text = ", ".join(schema.text(a) for a in moved)
        edits = schema.delete(moved) + [targets[0].append(text, step.region(moved[0].value))]
        step.propose(edits, moved[0].value)


STEP_KEYWORDS_RULE = Rule(
    name="schema-temps-steps",
    era="2015–2020 (versions 13.1–15)",
    summary="DYNA_VIBRA/SCHEMA_TEMPS: the step-control keywords PAS_MAXI, PAS_MINI, "
            "VITE_MIN, COEF_MULT_PAS, COEF_DIVI_PAS, PAS_LIMI_RELA, NB_POIN_PERIODE, "
            "NMAX_ITER_PAS move back into INCREMENT (same defaults)",
    apply=_step_keywords,
    before="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
           "               SCHEMA_TEMPS=_F(SCHEMA='ADAPT_ORDRE2', PAS_MAXI=1.E-4),\n"
           "               INCREMENT=_F(PAS=1.E-5, INST_FIN=1.))\n",
    after="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
          "               SCHEMA_TEMPS=_F(SCHEMA='ADAPT_ORDRE2'),\n"
          "               INCREMENT=_F(PAS=1.E-5, INST_FIN=1., PAS_MAXI=1.E-4))\n",
    valid=(DRIVER_CHANGE, LAST),
    marker=False,
)


# ----------------------------------------------------------------------------- DIFF_CENTRE


def _diff_centre(step: Pass) -> None:
    for _call, args in _gene_transients(step):
        schema = _schema_occurrence(step, args)
        if schema is not None and schema.literal("SCHEMA") == "DIFF_CENTRE":
            step.propose([schema.replace_value(schema.get("SCHEMA"), "'EULER'")],
                         schema.get("SCHEMA").value)


DIFF_CENTRE_RULE = Rule(
    name="diff-centre-gene",
    era="2015–2020 (versions 13.1–15)",
    summary="DYNA_VIBRA on a generalized basis: SCHEMA='DIFF_CENTRE' is the former EULER "
            "(renamed in 2015, same algorithm and numbers)",
    apply=_diff_centre,
    before="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
           "               SCHEMA_TEMPS=_F(SCHEMA='DIFF_CENTRE'))\n",
    after="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
          "               SCHEMA_TEMPS=_F(SCHEMA='EULER'))\n",
    valid=(DRIVER_CHANGE, LAST),
    marker=False,
)


# ----------------------------------------------------------------------------- TRAITEMENT_NONL


def _traitement_nonl(step: Pass) -> None:
    for _call, args in _gene_transients(step):
        arg = args.get("TRAITEMENT_NONL")
        if arg is None:
            continue
        value = args.literal("TRAITEMENT_NONL")
        if value == "EXPLICITE":
            step.propose(args.delete([arg]), arg.value)
        else:
            step.loss("TRAITEMENT_NONL='IMPLICITE' (a change of modal basis on contact) is "
                      "not supported", arg.value, "TRAITEMENT_NONL",
                      hint="use TRAITEMENT_NONL='EXPLICITE', the 2013 behaviour")


TRAITEMENT_NONL_RULE = Rule(
    name="traitement-nonl",
    era="2015–2020 (versions 13.1–15)",
    summary="DYNA_VIBRA/TRAITEMENT_NONL='EXPLICITE' is the 2013 behaviour and goes; "
            "'IMPLICITE' has no internal form (an E-DIALECT-LOSS error)",
    apply=_traitement_nonl,
    before="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
           "               TRAITEMENT_NONL='EXPLICITE', INFO=1)\n",
    after="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
          "               INFO=1)\n",
    valid=(DRIVER_CHANGE, LAST),
    marker=False,
)


# ----------------------------------------------------------------------------- the driver


def _driver(step: Pass) -> None:
    if not step.era.is_after(DRIVER_CHANGE):
        return
    for call, args in _gene_transients(step):
        if args.has("DRIVER"):
            continue
        edits = [args.append("DRIVER='2015'", step.region(call.func))]
        if not args.has("SCHEMA_TEMPS"):  # the 2015 default scheme, DIFF_CENTRE
            edits.append(args.insert_first("SCHEMA_TEMPS=_F(SCHEMA='EULER')",
                                           step.region(call.func)))
        step.propose(edits, call)


DRIVER_RULE = Rule(
    name="driver-2015",
    era="2015–2020 (versions 13.1–15)",
    summary="a DYNA_VIBRA generalized transient in a deck dated after 2015-10-30 ran the "
            "2015 driver: it gets DRIVER='2015' (NEWMARK with the load of the start of the "
            "step, archive instants combined with PAS_ARCH, ...; dialect_modern.md §2), "
            "and SCHEMA='EULER' (DIFF_CENTRE, the new default) when it names no scheme",
    apply=_driver,
    before="T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', TRAITEMENT_NONL='EXPLICITE',"
           "\n               INCREMENT=_F(PAS=1.E-4, INST_FIN=1.))\n",
    after="T = DYNA_VIBRA(SCHEMA_TEMPS=_F(SCHEMA='EULER'), BASE_CALCUL='GENE', "
          "TYPE_CALCUL='TRAN', TRAITEMENT_NONL='EXPLICITE',\n"
          "               INCREMENT=_F(PAS=1.E-4, INST_FIN=1.),\n"
          "               DRIVER='2015')\n",
    valid=(DRIVER_CHANGE, LAST),
    marker=False,
    changed=DRIVER_CHANGE,
)


def _archive_phys(step: Pass) -> None:
    if not step.era.is_after(DRIVER_CHANGE):
        return
    for call in step.calls("DYNA_VIBRA"):
        args = step.args(call)
        if args.literal("BASE_CALCUL") != "PHYS" or args.literal("TYPE_CALCUL") != "TRAN":
            continue
        arg = args.get("ARCHIVAGE")
        found = step.occurrences(arg.value) if arg is not None else []
        if len(found) != 1:
            continue
        archive = found[0]
        step_arg = archive.get("PAS_ARCH")
        if step_arg is not None and archive.has("INST", "LIST_INST"):
            step.propose(archive.delete([step_arg]), step_arg.value)


ARCHIVE_PHYS_RULE = Rule(
    name="archivage-phys-2015",
    era="2015–2020 (versions 13.1–15)",
    summary="DYNA_VIBRA PHYS TRAN in a deck dated after 2015-10-30: ARCHIVAGE may give "
            "PAS_ARCH with INST or LIST_INST, and the physical driver then archives the "
            "listed instants only (reference routine dyarch: the instants come first, "
            "PAS_ARCH is not read); PAS_ARCH goes",
    apply=_archive_phys,
    before="T = DYNA_VIBRA(BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN',\n"
           "               ARCHIVAGE=_F(PAS_ARCH=10**6, INST=(0.1, 0.2)))\n",
    after="T = DYNA_VIBRA(BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN',\n"
          "               ARCHIVAGE=_F(INST=(0.1, 0.2)))\n",
    valid=(DRIVER_CHANGE, LAST),
    marker=False,
    changed=DRIVER_CHANGE,
)


# ----------------------------------------------------------------------------- POURSUITE


def _poursuite_code(step: Pass) -> None:
    for call in step.calls("POURSUITE"):
        args = step.args(call)
        arg = args.get("CODE")
        if arg is not None and args.literal("CODE") in ("OUI", "NON"):
            step.propose(args.delete([arg]), arg.value)


POURSUITE_CODE_RULE = Rule(
    name="poursuite-code",
    era="2013–2020 (versions 12.0.14–15)",
    summary="POURSUITE(CODE='OUI'): since 2013-10-16 CODE is a simple keyword of "
            "POURSUITE (the run belongs to the test suite; no effect on results) and goes",
    apply=_poursuite_code,
    before="POURSUITE(CODE='OUI')\n",
    after="POURSUITE()\n",
    valid=("2013-10-16", LAST),
    marker=False,
)


# ----------------------------------------------------------------------------- FORMULE

_FORMULE_KEYWORDS = ("VALE", "VALE_C", "NOM_PARA", "CONTEXTE")


def _formule_context(step: Pass) -> None:
    for call in step.calls("FORMULE"):
        args = step.args(call)
        if not args.has("VALE", "VALE_C"):  # the pre-2004 FORMULE(REEL=...) is another rule
            continue
        extra = [a for a in args.args if a.name not in _FORMULE_KEYWORDS]
        if not extra:
            continue
        if args.has("CONTEXTE"):
            step.loss("named context values and CONTEXTE are both given", extra[0].value,
                      extra[0].name, hint="give the context values in one place")
            continue
        inner = ", ".join(args.text(a) for a in extra)
        edits = args.delete(extra) + [args.append(f"CONTEXTE=_F({inner})",
                                                  step.region(extra[0].value))]
        step.propose(edits, extra[0].value)


FORMULE_CONTEXT_RULE = Rule(
    name="formule-context",
    era="2018–2020 (versions 14.2–15)",
    summary="FORMULE(VALE=..., NOM_PARA=..., om=om): the extra named values are the "
            "formula's evaluation context; they go into CONTEXTE=_F(om=om), and the formula "
            "then sees only them, its parameters and the math names (the 2020 rule)",
    apply=_formule_context,
    before="F = FORMULE(VALE='A*sin(om*INST)', NOM_PARA='INST', A=A, om=om)\n",
    after="F = FORMULE(VALE='A*sin(om*INST)', NOM_PARA='INST', CONTEXTE=_F(A=A, om=om))\n",
    valid=("2018-04-02", LAST),
    marker=False,
)


# ----------------------------------------------------------------------------- RECU_FONCTION

# DIS_CHOC internal variables (dialect_modern.md §1.6): 1 normal force, 2–3 tangential forces
_VINT_OF_CHOC = {"VINT1": "FN", "VINT2": "FT1", "VINT3": "FT2"}


def _recu_fonction_vint(step: Pass) -> None:
    for call in step.calls("RECU_FONCTION"):
        args = step.args(call)
        if not args.has("NOEUD_CHOC", "GROUP_NO_CHOC"):
            continue
        edits = []
        for name in ("PARA_X", "PARA_Y"):
            value = args.literal(name)
            if not (isinstance(value, str) and value.startswith("VINT")):
                continue
            if value in _VINT_OF_CHOC:
                edits.append(args.replace_value(args.get(name), f"'{_VINT_OF_CHOC[value]}'"))
            else:
                step.loss(f"RECU_FONCTION / {name}='{value}' (an internal variable of the "
                          "choc beyond its forces) is not supported", args.get(name).value,
                          name, hint="use VINT1 (FN), VINT2 (FT1), VINT3 (FT2), or the "
                                     "2013 names DXLOC, VN, VT1 ...")
        step.propose(edits, call)


RECU_FONCTION_VINT_RULE = Rule(
    name="recu-fonction-vint",
    era="2016–2020 (versions 13.3–15)",
    summary="RECU_FONCTION of a choc: PARA_X/PARA_Y='VINT1', 'VINT2', 'VINT3' (the first "
            "internal variables of DIS_CHOC) are the 2013 FN, FT1, FT2",
    apply=_recu_fonction_vint,
    before="FN = RECU_FONCTION(RESU_GENE=T, GROUP_NO_CHOC='P', PARA_X='INST', "
           "PARA_Y='VINT1')\n",
    after="FN = RECU_FONCTION(RESU_GENE=T, GROUP_NO_CHOC='P', PARA_X='INST', PARA_Y='FN')\n",
    valid=("2016-12-02", LAST),
    marker=False,
)


# ----------------------------------------------------------------------------- TEST_*

ZERO_SKIP_CHANGE = "2014-01-31"
_TEST_FACTORS = {"TEST_RESU": ("RESU", "GENE", "CHAM_NO", "CHAM_ELEM", "CARTE", "OBJET"),
                 "TEST_FONCTION": ("VALEUR", "ATTRIBUT"), "TEST_TABLE": None}


def _is_zero(value: ast.Expr) -> bool:
    if isinstance(value, ast.UnaryOp) and value.op in ("-", "+"):
        value = value.operand
    return isinstance(value, ast.Constant) and isinstance(value.value, int | float) \
        and not isinstance(value.value, bool) and abs(value.value) <= 2.220446049250313e-16


def _test_zero_skip(step: Pass) -> None:
    if not step.era.is_after(ZERO_SKIP_CHANGE):
        return
    for command, factors in _TEST_FACTORS.items():
        for call in step.calls(command):
            args = step.args(call)
            occurrences = [args] if factors is None else [
                o for name in factors if args.get(name) is not None
                for o in step.occurrences(args.get(name).value)]
            edits = []
            for occurrence in occurrences:
                calc = occurrence.get("VALE_CALC")
                if calc is None or occurrence.has("ORDRE_GRANDEUR", "VALE_CALC_ZERO"):
                    continue
                if _is_zero(calc.value):
                    edits.append(occurrence.insert_after(calc, occurrence.keyword(
                        "VALE_CALC_ZERO", "'SKIP'")))
            step.propose(edits, call)


TEST_ZERO_SKIP_RULE = Rule(
    name="test-zero-skip",
    era="2014–2020 (versions 12.1.6–15)",
    summary="TEST_RESU / TEST_FONCTION / TEST_TABLE in a deck dated after 2014-01-31: a "
            "VALE_CALC of 0 without ORDRE_GRANDEUR is not compared but reported SKIP "
            "(VALE_CALC_ZERO='SKIP'), as the reference does since then",
    apply=_test_zero_skip,
    before="M = CALC_MODES(MATR_RIGI=K, MATR_MASS=MA)\n"
           "TEST_RESU(RESU=_F(RESULTAT=R, NUME_ORDRE=2, NOM_CHAM='DEPL', NOEUD='N1', "
           "NOM_CMP='DY', VALE_CALC=0.))\n",
    after="M = CALC_MODES(MATR_RIGI=K, MATR_MASS=MA)\n"
          "TEST_RESU(RESU=_F(RESULTAT=R, NUME_ORDRE=2, NOM_CHAM='DEPL', NOEUD='N1', "
          "NOM_CMP='DY', VALE_CALC=0., VALE_CALC_ZERO='SKIP'))\n",
    valid=(ZERO_SKIP_CHANGE, LAST),
    marker=False,
    changed=ZERO_SKIP_CHANGE,
)


MODERN_RULES: tuple[Rule, ...] = (
    CALC_MODES_RULE,
    FORMULE_CONTEXT_RULE,
    COMPORTEMENT_RULE,
    STEP_KEYWORDS_RULE,
    DIFF_CENTRE_RULE,
    TRAITEMENT_NONL_RULE,
    DRIVER_RULE,
    ARCHIVE_PHYS_RULE,
    POURSUITE_CODE_RULE,
    RECU_FONCTION_VINT_RULE,
    TEST_ZERO_SKIP_RULE,
)


# ----------------------------------------------------------------------------- era markers

def _has_gene_value(keyword: str, values: tuple[str, ...]) -> Callable[[ast.Call], bool]:
    """True for a DYNA_VIBRA GENE/TRAN call whose SCHEMA_TEMPS has ``keyword`` in
    ``values`` (or, with an empty ``values``, has ``keyword`` at all)."""
    def test(call: ast.Call) -> bool:
        if not _literal_keyword(call, "BASE_CALCUL") == "GENE":
            return False
        for node in ast.walk(call):
            if isinstance(node, ast.Keyword) and node.name == "SCHEMA_TEMPS":
                for inner in ast.walk(node.value):
                    if isinstance(inner, ast.Keyword) and inner.name == keyword:
                        if not values:
                            return True
                        if isinstance(inner.value, ast.Constant) and inner.value.value in values:
                            return True
        return False
    return test


def _literal_keyword(call: ast.Call, name: str) -> object | None:
    for keyword in call.keywords:
        if keyword.name == name and isinstance(keyword.value, ast.Constant):
            return keyword.value.value
    return None


def _archive_combined(call: ast.Call) -> bool:
    for keyword in call.keywords:
        if keyword.name == "ARCHIVAGE":
            names = {k.name for k in ast.walk(keyword.value) if isinstance(k, ast.Keyword)}
            if "PAS_ARCH" in names and names & {"INST", "LIST_INST"}:
                return True
    return False


def _formule_extra(call: ast.Call) -> bool:
    if not any(k.name in ("VALE", "VALE_C") for k in call.keywords):
        return False
    return any(k.name is not None and k.name not in _FORMULE_KEYWORDS for k in call.keywords)


# (form, command, test of one call of it, first date of the form): a deck using one was
# written at least then (dialect_modern.md §1.12)
MODERN_MARKERS: tuple[tuple[str, str, Callable[[ast.Call], bool], str], ...] = (
    ("CALC_MODES", "CALC_MODES", lambda call: True, "2014-06-18"),
    ("DYNA_VIBRA/COMPORTEMENT", "DYNA_VIBRA",
     lambda call: any(k.name == "COMPORTEMENT" for k in call.keywords), "2016-08-22"),
    ("DYNA_VIBRA/TRAITEMENT_NONL", "DYNA_VIBRA",
     lambda call: any(k.name == "TRAITEMENT_NONL" for k in call.keywords), DRIVER_CHANGE),
    ("DYNA_VIBRA GENE/DIFF_CENTRE", "DYNA_VIBRA",
     _has_gene_value("SCHEMA", ("DIFF_CENTRE",)), DRIVER_CHANGE),
    *((f"DYNA_VIBRA/SCHEMA_TEMPS/{name}", "DYNA_VIBRA", _has_gene_value(name, ()),
       DRIVER_CHANGE) for name in STEP_KEYWORDS),
    ("DYNA_VIBRA/ARCHIVAGE PAS_ARCH with INST", "DYNA_VIBRA", _archive_combined,
     DRIVER_CHANGE),
    ("FORMULE context values", "FORMULE", _formule_extra, "2018-04-02"),
    ("POURSUITE/CODE='OUI'", "POURSUITE",
     lambda call: _literal_keyword(call, "CODE") in ("OUI", "NON"), "2013-10-16"),
    ("TEST_*/ORDRE_GRANDEUR", "TEST_RESU",
     lambda call: any(isinstance(k, ast.Keyword) and k.name == "ORDRE_GRANDEUR"
                      for k in ast.walk(call)), ZERO_SKIP_CHANGE),
)


def modern_markers(nodes: list[ast.Node]) -> list[tuple[str, str]]:
    """(form, first date) of each modern form of the 2014–2020 catalogs the deck uses."""
    found: list[tuple[str, str]] = []
    wanted = {command for _, command, _, _ in MODERN_MARKERS}
    for node in nodes:
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id in wanted):
            continue
        for form, command, test, first in MODERN_MARKERS:
            if command == node.func.id and test(node):
                found.append((form, first))
    return found
