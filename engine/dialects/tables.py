"""Rules for the older values of the table filters (TEST_TABLE, IMPR_TABLE, CALC_TABLE,
RECU_FONCTION): CRIT_COMP 'ABS_MAXI' / 'ABS_MINI' became 'MAXI_ABS' / 'MINI_ABS' in
version 11.2.12 (2012-09-12), same meaning (facts: dialects_keywords.md, TEST_TABLE).
"""

from __future__ import annotations

from ressort.dialects.edits import TextEdit
from ressort.dialects.rule import Pass, Rule

_RENAMED = {"ABS_MAXI": "MAXI_ABS", "ABS_MINI": "MINI_ABS"}
_COMMANDS = ("TEST_TABLE", "IMPR_TABLE", "RECU_FONCTION", "CALC_TABLE")


def _crit_comp(step: Pass) -> None:
    for call in step.calls(*_COMMANDS):
        args = step.args(call)
        edits: list[TextEdit] = []
        for factor in ("FILTRE", "ACTION"):
            arg = args.get(factor)
            if arg is None:
                continue
            for occurrence in step.occurrences(arg.value):
                value = occurrence.literal("CRIT_COMP")
                if isinstance(value, str) and value in _RENAMED:
                    edits.append(occurrence.replace_value(occurrence.get("CRIT_COMP"),
                                                          f"'{_RENAMED[value]}'"))
        step.propose(edits, call)


CRIT_COMP_RULE = Rule(
    name="table-crit-comp",
    era="2002–2012 (versions ≤ 11.2.11)",
    summary="table filters: CRIT_COMP='ABS_MAXI' / 'ABS_MINI' become 'MAXI_ABS' / 'MINI_ABS'",
    apply=_crit_comp,
    before="TEST_TABLE(TABLE=T, NOM_PARA='V', FILTRE=_F(NOM_PARA='V', CRIT_COMP='ABS_MAXI'), "
           "VALE_CALC=3.)\n",
    after="TEST_TABLE(TABLE=T, NOM_PARA='V', FILTRE=_F(NOM_PARA='V', CRIT_COMP='MAXI_ABS'), "
          "VALE_CALC=3.)\n",
)
