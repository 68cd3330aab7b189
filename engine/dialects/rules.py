"""The ordered list of dialect rules (older syntax → the modern one the catalog describes).

Order matters only inside a pass: an earlier rule's edits win, a later rule whose edits
would touch the same text waits for the next pass. Values come first (they appear
inside everything), then commands, then their keywords, then tests.
"""

from __future__ import annotations

from engine.dialects.commands import (
    AFFE_CHAM_NO_RULE,
    MACRO_MATR_ASSE_RULE,
    MACRO_PROJ_BASE_RULE,
    MODE_ITER_RULE,
    REST_BASE_PHYS_RULE,
)
from engine.dialects.dynamics import (
    AMOR_MODAL_RULE,
    ARCHIVAGE_RULE,
    CHOC_FRICTION_RULE,
    CHOC_NODES_RULE,
    ETAT_INIT_RULE,
    EXCIT_RULE,
    MATRICES_RULE,
    PARA_LAME_FLUI_RULE,
    SCHEMA_RULE,
)
from engine.dialects.rule import Rule
from engine.dialects.tables import CRIT_COMP_RULE
from engine.dialects.testresu import TEST_FONCTION_RULE, TEST_RESU_RULE
from engine.dialects.values import (
    DEFI_VALEUR_RULE,
    EVAL_RULE,
    FORMULE_CASE_RULE,
    FORMULE_REEL_RULE,
)

RULES: tuple[Rule, ...] = (
    EVAL_RULE,
    DEFI_VALEUR_RULE,
    FORMULE_REEL_RULE,
    FORMULE_CASE_RULE,
    AFFE_CHAM_NO_RULE,
    MACRO_PROJ_BASE_RULE,
    MACRO_MATR_ASSE_RULE,
    MODE_ITER_RULE,
    REST_BASE_PHYS_RULE,
    SCHEMA_RULE,
    MATRICES_RULE,
    AMOR_MODAL_RULE,
    PARA_LAME_FLUI_RULE,
    EXCIT_RULE,
    ETAT_INIT_RULE,
    ARCHIVAGE_RULE,
    CHOC_NODES_RULE,
    CHOC_FRICTION_RULE,
    CRIT_COMP_RULE,
    TEST_RESU_RULE,
    TEST_FONCTION_RULE,
)

BY_NAME: dict[str, Rule] = {rule.name: rule for rule in RULES}
