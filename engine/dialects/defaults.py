"""Defaults that changed and change the numbers, written out for decks of the old era;
and the 2011–2012 name of the generalized load.

Facts (dialects.md, top findings and §1.2): the generalized storage of NUME_DDL_GENE
defaulted to DIAG until 11.0.12 (2011-06-22), PLEIN from 11.0.13 (2011-06-29); a CHOC
with RIGI_TAN but no AMOR_TAN had AMOR_TAN = 0 until 10.0.2 (2009-05-12), a computed
tangential damping from 10.0.3 (2009-05-13); the instant lookup (ETAT_INIT, IMPR_RESU,
the REST_* commands) had PRECISION 1e-3 until 9.3.13 (2008-10-01), 1e-6 from 9.3.14
(2008-10-06). A default is written out only when the deck is recognisably older than
the change (``Pass.era``, see era.py): a modern deck keeps the modern default.

EXCIT/VECT_ASSE held the generalized load of DYNA_TRAN_MODAL from 11.0.9 (2011-06-01) to
11.2.5 (2012-07-03), and of the early DYNA_VIBRA; since 11.2.6 (2012-07-11) it is
VECT_ASSE_GENE (VECT_ASSE is now DYNA_VIBRA's physical load, a cham_no).
"""

from __future__ import annotations

from ressort.dialects.calls import ArgList
from ressort.dialects.edits import TextEdit
from ressort.dialects.rule import Pass, Rule
from ressort.syntax import ast

STOCKAGE_CHANGED = "2011-06-29"
AMOR_TAN_CHANGED = "2009-05-13"
PRECISION_CHANGED = "2008-10-06"

# commands whose result (or CO() output) is a physical vector, not a generalized one
_PHYSICAL_VECTORS = frozenset({"ASSE_VECTEUR", "CREA_CHAMP", "ASSEMBLAGE", "MACRO_MATR_ASSE",
                               "AFFE_CHAM_NO", "CALC_VECT_ELEM"})


def _occurrences(step: Pass, args: ArgList, name: str) -> list[ArgList]:
    arg = args.get(name)
    return step.occurrences(arg.value) if arg is not None else []


# ----------------------------------------------------------------------------- VECT_ASSE


def _producers(step: Pass) -> dict[str, str]:
    """Name → the command that made it (assignment or CO('NAME') inside a call)."""
    made: dict[str, str] = {}
    for node in step.nodes():
        if isinstance(node, ast.Assign) and isinstance(node.value, ast.Call) \
                and isinstance(node.value.func, ast.Name):
            for target in node.targets:
                if isinstance(target, ast.Name):
                    made[target.id] = node.value.func.id
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            for inner in ast.walk(node):
                if (isinstance(inner, ast.Call) and isinstance(inner.func, ast.Name)
                        and inner.func.id == "CO" and inner.args
                        and isinstance(inner.args[0], ast.Constant)
                        and isinstance(inner.args[0].value, str)):
                    made.setdefault(inner.args[0].value, node.func.id)
    return made


def _vect_asse(step: Pass) -> None:
    producers: dict[str, str] | None = None
    for call in step.calls("DYNA_TRAN_MODAL", "DYNA_VIBRA"):
        args = step.args(call)
        if step.text_of(call.func) == "DYNA_VIBRA" and args.literal("BASE_CALCUL") != "GENE":
            continue
        edits: list[TextEdit] = []
        for occurrence in _occurrences(step, args, "EXCIT"):
            arg = occurrence.get("VECT_ASSE")
            if arg is None or occurrence.has("VECT_ASSE_GENE"):
                continue
            if isinstance(arg.value, ast.Name):
                if producers is None:
                    producers = _producers(step)
                if producers.get(arg.value.id) in _PHYSICAL_VECTORS:
                    continue  # a physical load: DYNA_VIBRA's modern VECT_ASSE
            edits.append(occurrence.rename(arg, "VECT_ASSE_GENE"))
        step.propose(edits, call)


VECT_ASSE_RULE = Rule(
    name="excit-vect-asse",
    era="2011-06 → 2012-07 (versions 11.0.9 → 11.2.5)",
    summary="DYNA_TRAN_MODAL / DYNA_VIBRA(BASE_CALCUL='GENE') EXCIT: VECT_ASSE holding the "
            "generalized load becomes VECT_ASSE_GENE (a physical vector, from ASSE_VECTEUR or "
            "CREA_CHAMP, is left to DYNA_VIBRA's modern VECT_ASSE)",
    apply=_vect_asse,
    before="T = DYNA_TRAN_MODAL(MATR_MASS=M, EXCIT=_F(VECT_ASSE=FGEN, FONC_MULT=F))\n",
    after="T = DYNA_TRAN_MODAL(MATR_MASS=M, EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=F))\n",
    valid=("2011-06-01", "2012-07-03"),
)


# ----------------------------------------------------------------------------- STOCKAGE


def _stockage(step: Pass) -> None:
    if not step.era.is_before(STOCKAGE_CHANGED):
        return
    for call in step.calls("NUME_DDL_GENE"):
        args = step.args(call)
        if args.has("BASE") and not args.has("STOCKAGE"):
            step.propose([args.append(args.keyword("STOCKAGE", "'DIAG'"))], call)


STOCKAGE_RULE = Rule(
    name="default-stockage-diag",
    era="≤ 2011-06-22 (versions ≤ 11.0.12)",
    summary="NUME_DDL_GENE(BASE=...) without STOCKAGE in a deck older than the change gets "
            "STOCKAGE='DIAG', its default then (PLEIN since 2011-06-29)",
    apply=_stockage,
    before="REST_BASE_PHYS(RESU_GENE=T, NOM_CHAM='DEPL')\n"
           "NUMG = NUME_DDL_GENE(BASE=MODES)\n",
    after="REST_BASE_PHYS(RESU_GENE=T, NOM_CHAM='DEPL')\n"
          "NUMG = NUME_DDL_GENE(BASE=MODES, STOCKAGE='DIAG')\n",
    valid=("2002-11-27", "2011-06-22"),
    marker=False,
    changed=STOCKAGE_CHANGED,
)


# ----------------------------------------------------------------------------- AMOR_TAN


def _amor_tan(step: Pass) -> None:
    if not step.era.is_before(AMOR_TAN_CHANGED):
        return
    for call in step.calls("DYNA_TRAN_MODAL", "DYNA_VIBRA"):
        args = step.args(call)
        edits: list[TextEdit] = []
        for occurrence in _occurrences(step, args, "CHOC"):
            rigi = occurrence.get("RIGI_TAN")
            if rigi is None or occurrence.has("AMOR_TAN") or occurrence.literal("RIGI_TAN") == 0:
                continue
            if occurrence.has("COULOMB") and not occurrence.has("FROTTEMENT"):
                continue  # the choc-frottement rule writes AMOR_TAN=0. with FROTTEMENT
            edits.append(occurrence.insert_after(rigi, occurrence.keyword("AMOR_TAN", "0.")))
        step.propose(edits, call)


AMOR_TAN_RULE = Rule(
    name="default-amor-tan",
    era="≤ 2009-05-12 (versions ≤ 10.0.2)",
    summary="CHOC with RIGI_TAN but no AMOR_TAN in a deck older than the change gets "
            "AMOR_TAN=0., its default then (since 2009-05-13 the reference computes one)",
    apply=_amor_tan,
    before="T = DYNA_TRAN_MODAL(MASS_GENE=M, CHOC=_F(NOEUD_1='N1', RIGI_TAN=1.E6))\n",
    after="T = DYNA_TRAN_MODAL(MASS_GENE=M, CHOC=_F(NOEUD_1='N1', RIGI_TAN=1.E6, "
          "AMOR_TAN=0.))\n",
    valid=("2002-11-27", "2009-05-12"),
    marker=False,
    changed=AMOR_TAN_CHANGED,
)


# ----------------------------------------------------------------------------- PRECISION


def _lookups(step: Pass) -> list[tuple[ArgList, ast.Call]]:
    """(occurrence, call) of each instant lookup without PRECISION."""
    found: list[tuple[ArgList, ast.Call]] = []
    for call in step.calls("DYNA_TRAN_MODAL"):
        for occurrence in _occurrences(step, step.args(call), "ETAT_INIT"):
            if occurrence.has("RESU_GENE", "RESULTAT") and occurrence.has("INST_INIT"):
                found.append((occurrence, call))
    for call in step.calls("IMPR_RESU"):
        for occurrence in _occurrences(step, step.args(call), "RESU"):
            if occurrence.has("INST", "LIST_INST"):
                found.append((occurrence, call))
    for call in step.calls("REST_GENE_PHYS"):
        args = step.args(call)
        if args.has("INST", "LIST_INST") and args.literal("INTERPOL") in (None, "NON"):
            found.append((args, call))
    return [(o, c) for o, c in found if not o.has("PRECISION") and o.literal("CRITERE")
            in (None, "RELATIF")]


def _precision(step: Pass) -> None:
    if not step.era.is_before(PRECISION_CHANGED):
        return
    for occurrence, call in _lookups(step):
        step.propose([occurrence.append(occurrence.keyword("PRECISION", "1.E-3"))], call)


PRECISION_RULE = Rule(
    name="default-precision",
    era="≤ 2008-10-01 (versions ≤ 9.3.13)",
    summary="an instant lookup (ETAT_INIT/INST_INIT from a result, IMPR_RESU/RESU/INST, "
            "REST_GENE_PHYS/INST without interpolation) without PRECISION in a deck older "
            "than the change gets PRECISION=1.E-3, its default then (1e-6 since 2008-10-06)",
    apply=_precision,
    before="A = DEFI_VALEUR(R8=1.)\n"
           "IMPR_RESU(RESU=_F(RESULTAT=R, INST=0.5))\n",
    after="A = DEFI_VALEUR(R8=1.)\n"
          "IMPR_RESU(RESU=_F(RESULTAT=R, INST=0.5, PRECISION=1.E-3))\n",
    valid=("2002-11-27", "2008-10-01"),
    marker=False,
    changed=PRECISION_CHANGED,
)


# ----------------------------------------------------------------------------- MODE_STAT

_STATIC_MODES = ("MODE_STAT", "MODE_CORR")


def _excit_mode_stat(step: Pass) -> None:
    for call in step.calls("DYNA_TRAN_MODAL", "DYNA_VIBRA"):
        args = step.args(call)
        found: dict[str, list[tuple[ArgList, object]]] = {}
        for occurrence in _occurrences(step, args, "EXCIT"):
            for name in _STATIC_MODES:
                arg = occurrence.get(name)
                if arg is not None:
                    found.setdefault(name, []).append((occurrence, arg))
        if not found:
            continue
        edits: list[TextEdit] = []
        moved: list[str] = []
        dropped: dict[int, tuple[ArgList, list]] = {}
        lost = False
        for name, places in found.items():
            texts = {occurrence.value_text(arg) for occurrence, arg in places}
            top = args.get(name)
            if len(texts) > 1 or (top is not None and {args.value_text(top)} != texts):
                step.loss(f"EXCIT occurrences give different {name} values; the modern "
                          f"{name} is one keyword of the command", places[0][1].value, name,
                          hint=f"give one {name} at the top level of the command")
                lost = True
                continue
            for occurrence, arg in places:  # one deletion per occurrence: adjacent runs merge
                dropped.setdefault(id(occurrence), (occurrence, []))[1].append(arg)
            if top is None:
                moved.append(args.keyword(name, texts.pop()))
        if lost:
            continue
        for occurrence, chosen in dropped.values():
            edits += occurrence.delete(chosen)
        if moved:
            edits.append(args.append(", ".join(moved)))
        step.propose(edits, call)


MODE_STAT_RULE = Rule(
    name="excit-mode-stat",
    era="2011-06 → 2012-04 (versions 11.0.9 → 11.1.18)",
    summary="DYNA_TRAN_MODAL / DYNA_VIBRA: MODE_STAT and MODE_CORR given inside EXCIT (their "
            "place from 11.0.9 to 11.1.18) move back to the top level of the command",
    apply=_excit_mode_stat,
    before="T = DYNA_TRAN_MODAL(MATR_MASS=M,\n"
           "                    EXCIT=_F(VECT_ASSE=F, ACCE=A, MULT_APPUI='OUI', "
           "MODE_STAT=MSTA))\n",
    after="T = DYNA_TRAN_MODAL(MATR_MASS=M,\n"
          "                    EXCIT=_F(VECT_ASSE=F, ACCE=A, MULT_APPUI='OUI'),\n"
          "                    MODE_STAT=MSTA)\n",
    valid=("2011-06-01", "2012-04-18"),
)


# ----------------------------------------------------------------------------- field names

# The field names shortened between 10.3.6 (2011-01-14) and 11.0 (dialects.md §2.5).
FIELD_NAMES = {
    "SIEF_ELNO_ELGA": "SIEF_ELNO", "SIGM_ELNO_DEPL": "SIGM_ELNO",
    "SIEF_NOEU_ELGA": "SIEF_NOEU", "EPSI_ELNO_DEPL": "EPSI_ELNO",
    "EFGE_ELNO_DEPL": "EFGE_ELNO", "VARI_ELNO_ELGA": "VARI_ELNO",
    "SIEF_ELGA_DEPL": "SIEF_ELGA", "SIPO_ELNO_DEPL": "SIPO_ELNO",
}
_FIELD_COMMANDS = ("REST_GENE_PHYS", "REST_BASE_PHYS", "TEST_RESU", "IMPR_RESU", "CREA_CHAMP")


def _field_names(step: Pass) -> None:
    for call in step.calls(*_FIELD_COMMANDS):
        edits: list[TextEdit] = []
        for keyword in ast.walk(call):
            if not (isinstance(keyword, ast.Keyword) and keyword.name == "NOM_CHAM"):
                continue
            values = keyword.value.elts if isinstance(keyword.value, ast.Tuple | ast.List) \
                else [keyword.value]
            for value in values:
                if isinstance(value, ast.Constant) and value.value in FIELD_NAMES:
                    start, end = step.region(value)
                    quote = step.text[start]
                    edits.append(TextEdit(start, end, quote + FIELD_NAMES[value.value] + quote))
        step.propose(edits, call)


FIELD_NAMES_RULE = Rule(
    name="field-names",
    era="≤ 2011 (versions ≤ 10.3)",
    summary="NOM_CHAM values of the old field names (SIGM_ELNO_DEPL, SIEF_ELNO_ELGA, "
            "EFGE_ELNO_DEPL…) become the short modern ones (SIGM_ELNO, SIEF_ELNO, EFGE_ELNO…) "
            "in REST_GENE_PHYS, TEST_RESU, IMPR_RESU and CREA_CHAMP",
    apply=_field_names,
    before="PHYS = REST_GENE_PHYS(RESU_GENE=T, NOM_CHAM=('DEPL', 'SIGM_ELNO_DEPL'))\n",
    after="PHYS = REST_GENE_PHYS(RESU_GENE=T, NOM_CHAM=('DEPL', 'SIGM_ELNO'))\n",
    valid=("2002-11-27", "2011-02-02"),
)
