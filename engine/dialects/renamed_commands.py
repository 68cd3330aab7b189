"""Rules for renamed commands and their keywords (1990s–2012).

Facts: the reference code's catalogs of the versions concerned (MACRO_PROJ_BASE 2003,
REST_BASE_PHYS 2004, MACRO_MATR_ASSE 2008, MODE_ITER_SIMULT 2011, the AFFE_CHAM_NO
operator shared with CREA_CHAMP), the Eficas converters (version 10 → 11 renames
MATR_A / MATR_B) and language.md. Where a default changed with the name, the rule
writes the old default explicitly, so the modern command computes what the old one did.
"""

from __future__ import annotations

from ressort.dialects.calls import Arg, ArgList
from ressort.dialects.edits import TextEdit
from ressort.dialects.rule import Pass, Rule
from ressort.syntax import ast


def _rename_command(step: Pass, call: ast.Call, new_name: str) -> TextEdit:
    start, end = step.region(call.func)
    return TextEdit(start, end, new_name)


# ----------------------------------------------------------------------------- PROJ_BASE


def _macro_proj_base(step: Pass) -> None:
    for call in step.calls("MACRO_PROJ_BASE"):
        args = step.args(call)
        edits = [_rename_command(step, call, "PROJ_BASE")]
        profil = args.get("PROFIL")
        if profil is not None:
            edits.append(args.rename(profil, "STOCKAGE"))
        elif not args.has("STOCKAGE"):
            storage = _storage_per_matrix(step, args, call, edits)
            if storage is None:
                continue
            text = args.keyword("STOCKAGE", storage)
            base = args.get("BASE")
            edits.append(args.insert_after(base, text) if base else args.insert_first(text))
        step.propose(edits, call)


def _storage_per_matrix(step: Pass, args: ArgList, call: ast.Call,
                        edits: list[TextEdit]) -> str | None:
    """The 2002 form kept PROFIL in each MATR_ASSE_GENE occurrence: one value → STOCKAGE."""
    found: list[tuple[ArgList, Arg]] = []
    matrices = args.get("MATR_ASSE_GENE")
    for occurrence in step.occurrences(matrices.value) if matrices else []:
        profil = occurrence.get("PROFIL")
        if profil is not None:
            found.append((occurrence, profil))
    if not found:  # the default of the deck's version: DIAG until 2011-06-22, then PLEIN
        return "'DIAG'" if step.era.is_before("2011-06-29") else "'PLEIN'"
    texts = {occurrence.value_text(profil) for occurrence, profil in found}
    if len(texts) != 1:
        step.loss("MACRO_PROJ_BASE gives different PROFIL values to its matrices; PROJ_BASE "
                  "has one STOCKAGE for all", call, "PROFIL",
                  hint="split the call into one PROJ_BASE per STOCKAGE value")
        return None
    for occurrence, profil in found:
        edits += occurrence.delete([profil])
    return texts.pop()


MACRO_PROJ_BASE_RULE = Rule(
    name="macro-proj-base",
    era="≤ 2011 (versions ≤ 10)",
    summary="MACRO_PROJ_BASE becomes PROJ_BASE; PROFIL becomes STOCKAGE, written out when "
            "absent: 'DIAG', its default until 2011-06-22, unless the deck is recognisably "
            "later (then 'PLEIN', as PROJ_BASE)",
    apply=_macro_proj_base,
    changed="2011-06-29",
    before="MACRO_PROJ_BASE(BASE=MODES,\n"
           "                MATR_ASSE_GENE=_F(MATRICE=CO('MGEN'), MATR_ASSE=M_AS))\n",
    after="PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',\n"
          "                MATR_ASSE_GENE=_F(MATRICE=CO('MGEN'), MATR_ASSE=M_AS))\n",
)


# ----------------------------------------------------------------------------- REST_GENE_PHYS


def _rest_base_phys(step: Pass) -> None:
    for call in step.calls("REST_BASE_PHYS"):
        args = step.args(call)
        edits = [_rename_command(step, call, "REST_GENE_PHYS")]
        picks_instants = args.has("INST", "LIST_INST", "FREQ", "LIST_FREQ")
        interpolates = args.literal("INTERPOL") not in (None, "NON")
        old_defaults = []
        if picks_instants and not interpolates and not args.has("PRECISION"):
            old_defaults.append(args.keyword("PRECISION", "1.E-3"))
        if not args.has("NOM_CHAM", "TOUT_CHAM"):
            old_defaults.append(args.keyword("NOM_CHAM", "'ACCE'"))
        if old_defaults:  # one insertion: two edits at the same point would block each other
            edits.append(args.append(", ".join(old_defaults)))
        step.propose(edits, call)


REST_BASE_PHYS_RULE = Rule(
    name="rest-base-phys",
    era="≤ 2008 (versions ≤ 9)",
    summary="REST_BASE_PHYS becomes REST_GENE_PHYS; its old defaults PRECISION=1.E-3 (when "
            "instants are matched) and NOM_CHAM='ACCE' are written out",
    apply=_rest_base_phys,
    before="PHYS = REST_BASE_PHYS(RESU_GENE=TRAN, NOM_CHAM='DEPL', INST=0.5)\n",
    after="PHYS = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM='DEPL', INST=0.5, PRECISION=1.E-3)\n",
)


# ----------------------------------------------------------------------------- ASSEMBLAGE


def _macro_matr_asse(step: Pass) -> None:
    for call in step.calls("MACRO_MATR_ASSE"):
        step.propose([_rename_command(step, call, "ASSEMBLAGE")], call)


MACRO_MATR_ASSE_RULE = Rule(
    name="macro-matr-asse",
    era="≤ 2010 (versions ≤ 10)",
    summary="MACRO_MATR_ASSE becomes ASSEMBLAGE (same keywords)",
    apply=_macro_matr_asse,
    before="MACRO_MATR_ASSE(MODELE=MO, NUME_DDL=CO('NUM'),\n"
           "                MATR_ASSE=_F(MATRICE=CO('K'), OPTION='RIGI_MECA'))\n",
    after="ASSEMBLAGE(MODELE=MO, NUME_DDL=CO('NUM'),\n"
          "                MATR_ASSE=_F(MATRICE=CO('K'), OPTION='RIGI_MECA'))\n",
)


# ----------------------------------------------------------------------------- CREA_CHAMP


def _affe_cham_no(step: Pass) -> None:
    for call in step.calls("AFFE_CHAM_NO"):
        args = step.args(call)
        if args.has("CHAM_NO_AFFE"):
            step.loss("AFFE_CHAM_NO(CHAM_NO_AFFE=...) has no CREA_CHAMP equivalent", call,
                      "CHAM_NO_AFFE", hint="build the field with CREA_CHAMP(OPERATION='AFFE', "
                      "...) from its values")
            continue
        quantity = args.get("GRANDEUR")
        if quantity is None or not isinstance(args.literal("GRANDEUR"), str):
            step.loss("AFFE_CHAM_NO needs GRANDEUR='...' (a text) to become CREA_CHAMP", call,
                      "GRANDEUR", hint="write CREA_CHAMP(OPERATION='AFFE', "
                      "TYPE_CHAM='NOEU_DEPL_R', ...)")
            continue
        type_cham = f"'NOEU_{args.literal('GRANDEUR')}'"
        edits = [_rename_command(step, call, "CREA_CHAMP"),
                 args.replace(quantity, args.keyword("OPERATION", "'AFFE'") + ", "
                              + args.keyword("TYPE_CHAM", type_cham))]
        if args.has("NUME_DDL", "CHAM_NO") and not args.has("PROL_ZERO"):
            edits.append(args.append(args.keyword("PROL_ZERO", "'OUI'")))  # AFFE_CHAM_NO zeroed
        affe = args.get("AFFE")
        for occurrence in step.occurrences(affe.value) if affe else []:
            edits += _repeat_last_value(occurrence)
        step.propose(edits, call)


def _literal_items(value: ast.Expr) -> list[ast.Expr] | None:
    if isinstance(value, ast.Tuple | ast.List):
        return list(value.elts)
    if isinstance(value, ast.Constant):
        return [value]
    return None


def _repeat_last_value(occurrence: ArgList) -> list[TextEdit]:
    """AFFE_CHAM_NO gave the last VALE to the remaining NOM_CMP; CREA_CHAMP wants them all."""
    components, values = occurrence.get("NOM_CMP"), occurrence.get("VALE")
    if components is None or values is None:
        return []
    names, numbers = _literal_items(components.value), _literal_items(values.value)
    if names is None or numbers is None or not numbers or len(numbers) >= len(names):
        return []
    texts = [occurrence.source.text_of(n) for n in numbers]
    texts += [texts[-1]] * (len(names) - len(numbers))
    return [occurrence.replace_value(values, "(" + ", ".join(texts) + ")")]


AFFE_CHAM_NO_RULE = Rule(
    name="affe-cham-no",
    era="1990s–2004 (versions ≤ 7)",
    summary="AFFE_CHAM_NO(GRANDEUR='DEPL_R', ...) becomes CREA_CHAMP(OPERATION='AFFE', "
            "TYPE_CHAM='NOEU_DEPL_R', ...); with a layout (NUME_DDL, CHAM_NO) PROL_ZERO='OUI' "
            "keeps unassigned dofs at 0; a short VALE is completed with its last value",
    apply=_affe_cham_no,
    before="F = AFFE_CHAM_NO(MAILLAGE=MA, GRANDEUR='DEPL_R', NUME_DDL=NUM,\n"
           "                 AFFE=_F(NOEUD='NO1', NOM_CMP=('DX', 'DY'), VALE=0.))\n",
    after="F = CREA_CHAMP(MAILLAGE=MA, OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', NUME_DDL=NUM,\n"
          "                 AFFE=_F(NOEUD='NO1', NOM_CMP=('DX', 'DY'), VALE=(0., 0.)),\n"
          "                 PROL_ZERO='OUI')\n",
)


# ----------------------------------------------------------------------------- MODE_ITER_*


def _mode_iter_matrices(step: Pass) -> None:
    for call in step.calls("MODE_ITER_SIMULT", "MODE_ITER_INV"):
        args = step.args(call)
        buckling = args.literal("TYPE_RESU") == "MODE_FLAMB"
        names = {"MATR_A": "MATR_RIGI",
                 "MATR_B": "MATR_RIGI_GEOM" if buckling else "MATR_MASS",
                 "MATR_C": "MATR_AMOR"}
        step.propose(args.rename_all(names), call)


MODE_ITER_RULE = Rule(
    name="mode-iter-matrices",
    era="≤ 2012 (versions ≤ 11)",
    summary="MODE_ITER_SIMULT / MODE_ITER_INV: MATR_A, MATR_B, MATR_C become MATR_RIGI, "
            "MATR_MASS (MATR_RIGI_GEOM for buckling), MATR_AMOR",
    apply=_mode_iter_matrices,
    before="MODES = MODE_ITER_SIMULT(MATR_A=K, MATR_B=M, CALC_FREQ=_F(NMAX_FREQ=1))\n",
    after="MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M, CALC_FREQ=_F(NMAX_FREQ=1))\n",
)
