"""The pre-2012 expected values of TEST_RESU / TEST_TABLE (VALE, PRECISION, REFERENCE)
and of TEST_FONCTION (VALE_REFE alone).

Before version 11.2 an occurrence made one comparison: the extracted value x against
``VALE=v`` with ``PRECISION=p`` (default 1e-3) and ``CRITERE``; ``REFERENCE`` only
labelled it (ANALYTIQUE, SOURCE_EXTERNE, AUTRE_ASTER, NON_REGRESSION with a VERSION).
Since then ``VALE_CALC`` (tolerance TOLE_MACHINE, default 1e-6) is the non-regression
value and ``VALE_REFE`` + ``REFERENCE`` + ``PRECISION`` the reference one (facts: the
2010 TEST_RESU catalog, test_resu.md).

The modern catalog needs a VALE_CALC in every occurrence, and makes REFERENCE ask
for a VALE_REFE. The rewrite reproduces the old verdict exactly — the same value,
tolerance and criterion:

- REFERENCE absent or NON_REGRESSION: ``VALE`` → ``VALE_CALC`` and ``PRECISION`` →
  ``TOLE_MACHINE`` (written ``1.E-3``, the old default, when absent: the modern default
  is 1e-6); REFERENCE='NON_REGRESSION' goes (VALE_CALC is labelled so). One comparison,
  as before. A second PRECISION value (the tolerance for finding the instant) is the
  second TOLE_MACHINE value, which holds the same thing in the modern syntax.
- REFERENCE ANALYTIQUE, SOURCE_EXTERNE or AUTRE_ASTER: ``VALE`` → ``VALE_REFE`` with its
  REFERENCE and PRECISION, and a ``VALE_CALC`` with the same value and
  ``TOLE_MACHINE`` = the old PRECISION is added in front. The two comparisons make the
  same arithmetic, so the occurrence is OK exactly when the old test was; the report
  shows the reference label as before.
- ``VERSION`` (the version a non-regression value came from) has no modern keyword: it
  becomes ``LEGENDE='VERSION v'`` (or an E-DIALECT-LOSS error if LEGENDE is taken).
"""

from __future__ import annotations

from ressort.dialects.calls import Arg, ArgList
from ressort.dialects.edits import TextEdit
from ressort.dialects.rule import Pass, Rule
from ressort.syntax import ast

FACTORS = ("RESU", "CHAM_NO", "GENE", "OBJET", "CHAM_ELEM", "CARTE")
OLD_VALUES = ("VALE", "VALE_I", "VALE_C")
MODERN_VALUES = ("VALE_CALC", "VALE_CALC_I", "VALE_CALC_C", "VALE_REFE", "VALE_REFE_I",
                 "VALE_REFE_C")


def _test_resu(step: Pass) -> None:
    for call in step.calls("TEST_RESU", "TEST_TABLE"):
        args = step.args(call)
        occurrences = [args] if step.text_of(call.func) == "TEST_TABLE" else []
        for factor in FACTORS:
            arg = args.get(factor)
            if arg is not None:
                occurrences += step.occurrences(arg.value)
        edits: list[TextEdit] = []
        for occurrence in occurrences:
            edits += _occurrence(step, occurrence)
        step.propose(edits, call)


def _occurrence(step: Pass, occurrence: ArgList) -> list[TextEdit]:
    old = next((occurrence.get(n) for n in OLD_VALUES if occurrence.has(n)), None)
    if old is None or occurrence.has(*MODERN_VALUES):
        return []
    return _one_comparison(step, occurrence, old, old.name[len("VALE"):], "VALE_REFE")


def _one_comparison(step: Pass, occurrence: ArgList, old: Arg, suffix: str,
                    reference_name: str) -> list[TextEdit]:
    """Edits making ``old`` (the single old expected value) a modern VALE_CALC test."""
    reference = occurrence.get("REFERENCE")
    label = occurrence.literal("REFERENCE")
    precision = occurrence.get("PRECISION")
    edits: list[TextEdit] = []
    calc = "VALE_CALC" + suffix
    if label is None or label == "NON_REGRESSION":
        edits.append(occurrence.rename(old, calc))
        if reference is not None:
            edits += occurrence.delete([reference])
        if precision is not None:
            edits.append(occurrence.rename(precision, "TOLE_MACHINE"))
        else:
            edits.append(occurrence.insert_after(old, occurrence.keyword("TOLE_MACHINE",
                                                                         "1.E-3")))
    else:
        tolerance = occurrence.value_text(precision) if precision is not None else "1.E-3"
        twin = (occurrence.keyword(calc, occurrence.value_text(old)) + ", "
                + occurrence.keyword("TOLE_MACHINE", tolerance))
        edits.append(occurrence.insert_before(old, twin))
        if old.name != reference_name + suffix:
            edits.append(occurrence.rename(old, reference_name + suffix))
        if precision is not None:
            edits += _first_precision(occurrence, precision)
    version = occurrence.get("VERSION")
    if version is not None:
        legend = _version_legend(step, occurrence, version)
        if legend is None:
            return []
        edits.append(legend)
    return edits


def _version_legend(step: Pass, occurrence: ArgList, version: Arg) -> TextEdit | None:
    """VERSION='v' (no modern keyword) → LEGENDE='VERSION v', unless LEGENDE is taken."""
    if occurrence.has("LEGENDE"):
        step.loss("VERSION has no modern keyword and LEGENDE is already given",
                  version.value, "VERSION", hint="merge the version into LEGENDE and remove "
                  "VERSION")
        return None
    literal = occurrence.literal("VERSION")
    text = f"'VERSION {literal}'" if isinstance(literal, str) and "'" not in literal \
        else occurrence.value_text(version)
    return occurrence.replace(version, occurrence.keyword("LEGENDE", text))


def _first_precision(occurrence: ArgList, precision) -> list[TextEdit]:
    """PRECISION=(test, instant) → PRECISION=test (the instant's went to TOLE_MACHINE)."""
    value = precision.value
    if not isinstance(value, ast.Tuple | ast.List) or len(value.elts) != 2:
        return []
    return [occurrence.replace_value(precision, occurrence.source.text_of(value.elts[0]))]


TEST_RESU_RULE = Rule(
    name="test-resu-vale",
    era="≤ 2012 (versions ≤ 11.1)",
    summary="TEST_RESU/TEST_TABLE: VALE (+PRECISION) becomes VALE_CALC (+TOLE_MACHINE); "
            "with REFERENCE (ANALYTIQUE...) also VALE_REFE (+PRECISION) with the same value: "
            "the single old comparison is reproduced exactly",
    apply=_test_resu,
    before="TEST_RESU(RESU=_F(RESULTAT=R, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='NO1',\n"
           "                  NOM_CMP='DX', VALE=-3.71678E-3, PRECISION=1.E-3))\n",
    after="TEST_RESU(RESU=_F(RESULTAT=R, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='NO1',\n"
          "                  NOM_CMP='DX', VALE_CALC=-3.71678E-3, TOLE_MACHINE=1.E-3))\n",
)


# ----------------------------------------------------------------------------- TEST_FONCTION

_OLD_REPORT_UNIT = 8  # the message file, where the report went by default


def _test_fonction(step: Pass) -> None:
    for call in step.calls("TEST_FONCTION"):
        args = step.args(call)
        edits: list[TextEdit] = []
        unit, file = args.get("UNITE"), args.get("FICHIER")
        own_unit = unit is not None and args.literal("UNITE") != _OLD_REPORT_UNIT
        where = file if file is not None else unit
        if where is not None and (file is not None or own_unit):
            step.loss("TEST_FONCTION printed its report to a unit of its own (UNITE / FICHIER); "
                      "Ressort reports every test in its run report", where.value, where.name,
                      hint="remove UNITE and FICHIER")
            continue
        if unit is not None:
            edits += args.delete([unit])
        values = args.get("VALEUR")
        for occurrence in step.occurrences(values.value) if values else []:
            old = next((occurrence.get(n) for n in ("VALE_REFE", "VALE_REFE_C")
                        if occurrence.has(n)), None)
            if old is None or occurrence.has("VALE_CALC", "VALE_CALC_C"):
                continue
            edits += _one_comparison(step, occurrence, old, old.name[len("VALE_REFE"):],
                                     "VALE_REFE")
        attributes = args.get("ATTRIBUT")
        for occurrence in step.occurrences(attributes.value) if attributes else []:
            reference = occurrence.get("REFERENCE")
            if reference is not None and occurrence.literal("REFERENCE") == "NON_REGRESSION":
                edits += occurrence.delete([reference])
            version = occurrence.get("VERSION")
            if version is not None:
                step.loss("TEST_FONCTION/ATTRIBUT/VERSION has no modern keyword", version.value,
                          "VERSION", hint="remove VERSION (it labelled the reference version)")
        step.propose(edits, call)


TEST_FONCTION_RULE = Rule(
    name="test-fonction-vale-refe",
    era="≤ 2012 (versions ≤ 11.1)",
    summary="TEST_FONCTION/VALEUR with VALE_REFE only (the old form) gets the VALE_CALC the "
            "modern syntax needs, with the old tolerance: the same single comparison; "
            "UNITE=8 (the default report unit) goes",
    apply=_test_fonction,
    before="TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=0.5, VALE_REFE=0.25,\n"
           "                        REFERENCE='ANALYTIQUE'))\n",
    after="TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=0.5, VALE_CALC=0.25, "
          "TOLE_MACHINE=1.E-3, VALE_REFE=0.25,\n"
          "                        REFERENCE='ANALYTIQUE'))\n",
)
