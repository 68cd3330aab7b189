"""The ordered list of dialect rules (older syntax → the modern one the catalog describes).

Order matters only inside a pass: an earlier rule's edits win, a later rule whose edits
would touch the same text waits for the next pass. Values come first (they appear
inside everything), then commands, then their keywords, then tests.
"""

from __future__ import annotations

import dataclasses

from ressort.dialects.defaults import (
    AMOR_TAN_RULE,
    FIELD_NAMES_RULE,
    MODE_STAT_RULE,
    PRECISION_RULE,
    STOCKAGE_RULE,
    VECT_ASSE_RULE,
)
from ressort.dialects.division import DIVISION_RULE
from ressort.dialects.dynamics import (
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
from ressort.dialects.modern import MODERN_RULES
from ressort.dialects.renamed_commands import (
    AFFE_CHAM_NO_RULE,
    MACRO_MATR_ASSE_RULE,
    MACRO_PROJ_BASE_RULE,
    MODE_ITER_RULE,
    REST_BASE_PHYS_RULE,
)
from ressort.dialects.rule import Rule
from ressort.dialects.tables import CRIT_COMP_RULE
from ressort.dialects.testresu import TEST_FONCTION_RULE, TEST_RESU_RULE
from ressort.dialects.values import (
    DEFI_VALEUR_RULE,
    EVAL_RULE,
    FORMULE_CASE_RULE,
    FORMULE_REEL_RULE,
)

# The dates each old form was valid (dialects.md §1–2: first commit → last commit where
# the form was seen; "1990s" forms predate the oldest Python catalog, 2002-11-27).
_VALID: dict[str, tuple[str, str]] = {
    "eval-expression": ("2002-11-27", "2004-12-16"),
    "defi-valeur": ("2002-11-27", "2004-08-12"),
    "formule-reel": ("2002-11-27", "2004-09-15"),
    "formule-math-case": ("2002-11-27", "2004-09-15"),
    "affe-cham-no": ("1990-01-01", "2002-11-26"),
    "macro-proj-base": ("2002-11-27", "2012-02-08"),
    "macro-matr-asse": ("2002-11-27", "2012-10-11"),
    "mode-iter-matrices": ("2002-11-27", "2012-09-26"),
    "rest-base-phys": ("2002-11-27", "2008-10-15"),
    "dtm-schema": ("2002-11-27", "2011-05-23"),
    "dtm-matrices": ("2002-11-27", "2011-05-23"),
    "dtm-amor-modal": ("2002-11-27", "2011-05-23"),
    "dtm-para-lame-flui": ("2002-11-27", "2011-07-27"),
    "dtm-excit": ("2002-11-27", "2011-05-23"),
    "dtm-etat-init": ("2002-11-27", "2011-05-23"),
    "dtm-archivage": ("2002-11-27", "2011-05-23"),
    "choc-noeu": ("1990-01-01", "2002-11-26"),
    "choc-frottement": ("2002-11-27", "2010-01-13"),
    "table-crit-comp": ("2002-11-27", "2012-09-12"),
    "test-resu-vale": ("2002-11-27", "2012-10-11"),
    "test-fonction-vale-refe": ("2002-11-27", "2012-10-11"),
}


def _dated(rule: Rule) -> Rule:
    valid = _VALID.get(rule.name)
    return dataclasses.replace(rule, valid=valid) if valid else rule


RULES: tuple[Rule, ...] = tuple(_dated(rule) for rule in (
    DIVISION_RULE,
    *MODERN_RULES,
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
    VECT_ASSE_RULE,
    MODE_STAT_RULE,
    ETAT_INIT_RULE,
    ARCHIVAGE_RULE,
    CHOC_NODES_RULE,
    CHOC_FRICTION_RULE,
    AMOR_TAN_RULE,
    STOCKAGE_RULE,
    PRECISION_RULE,
    FIELD_NAMES_RULE,
    CRIT_COMP_RULE,
    TEST_RESU_RULE,
    TEST_FONCTION_RULE,
))

BY_NAME: dict[str, Rule] = {rule.name: rule for rule in RULES}
