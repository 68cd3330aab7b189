"""``check``'s view of a FORMULE given as ``EXCIT / FONC_MULT``: can the time loop run it?

The time schemes evaluate such a formula inside their compiled loop, as a postfix
program (``ressort.expressions.postfix``); a formula outside that numeric subset is
refused by the run with E-DYNA-FORMULA. This module gives ``check`` the same answer
before anything runs: the static validator records each FORMULE (its text, parameters
and the deck values it uses, as far as the text tells them) and asks here, at each
DYNA_VIBRA / DYNA_TRAN_MODAL, about the formulas its excitations name.

Only what the text tells for sure is reported: a formula using a value the static pass
cannot know (computed by a command, a loop variable...) is left to the run.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ressort.base.diagnostics import DeckError
from ressort.catalog.values import UNKNOWN, StaticConcept
from ressort.expressions.evaluate import MATH_MODULE
from ressort.expressions.postfix import NotKernel, postfix_program
from ressort.syntax import ast

TRANSIENT_COMMANDS = ("DYNA_VIBRA", "DYNA_TRAN_MODAL")


@dataclass(frozen=True)
class StaticFormula:
    """A FORMULE as the static pass knows it: None ``tree`` when its text is unknown;
    ``bound`` None when a name it uses has a value only the run can tell."""

    tree: ast.Expr | None
    parameters: tuple[str, ...]
    bound: Mapping[str, Any] | None


def record_formula(bound_args: Mapping[str, Any],
                   resolve: Callable[[str], Any]) -> StaticFormula:
    """What a FORMULE call tells statically; ``resolve(name)`` is the static value of a
    deck name at this line (a number, a StaticConcept, a StaticFormula, MATH_MODULE, or
    UNKNOWN)."""
    from ressort.syntax.parser import parse_expression

    text, names = bound_args.get("VALE"), bound_args.get("NOM_PARA")
    parameters = (names,) if isinstance(names, str) else tuple(names or ())
    if not isinstance(text, str) or not all(isinstance(p, str) for p in parameters):
        return StaticFormula(None, parameters, None)
    try:
        tree = parse_expression("".join(text.splitlines()).strip())
    except DeckError:
        return StaticFormula(None, parameters, None)  # the run says what is wrong
    frozen: dict[str, Any] = {}
    for node in ast.walk(tree):
        if isinstance(node, ast.Name) and node.id not in parameters:
            value = resolve(node.id)
            if value is UNKNOWN:
                return StaticFormula(tree, parameters, None)
            if value is not None:
                frozen[node.id] = value
    return StaticFormula(tree, parameters, frozen)


def excitation_problems(bound_args: Mapping[str, Any],
                        formulas: Mapping[str, StaticFormula]) -> list[tuple[int, str]]:
    """(EXCIT occurrence index, reason) for each FONC_MULT formula the time loop could
    not evaluate."""
    occurrences = bound_args.get("EXCIT") or []
    if isinstance(occurrences, dict):
        occurrences = [occurrences]
    if not isinstance(occurrences, list | tuple):
        return []  # not validated (the catalog reported why): nothing sure to say
    problems: list[tuple[int, str]] = []
    for index, occurrence in enumerate(occurrences):
        if not isinstance(occurrence, dict):
            continue
        concept = occurrence.get("FONC_MULT")
        if not isinstance(concept, StaticConcept) or concept.type_name != "formule":
            continue
        formula = formulas.get(concept.name)
        reason = None if formula is None else kernel_problem(formula)
        if reason is not None:
            problems.append((index, f"FONC_MULT formula {concept.name}: {reason}"))
    return problems


def kernel_problem(formula: StaticFormula) -> str | None:
    """Why the time loop cannot run ``formula`` of INST, or None (also when unknown)."""
    if formula.tree is None or formula.bound is None:
        return None
    if formula.parameters != ("INST",):
        return (f"its parameters are {formula.parameters}; a load multiplier is a "
                "formula of INST alone")
    unknown: list[bool] = []

    def inline(value: Any) -> tuple[ast.Expr, tuple[str, ...], Mapping[str, Any]] | None:
        if isinstance(value, StaticFormula):
            if value.tree is None or value.bound is None:
                unknown.append(True)
                return None
            return value.tree, value.parameters, value.bound
        return None

    bound = {name: (object() if isinstance(value, StaticConcept) else value)
             for name, value in formula.bound.items()}
    try:
        postfix_program(formula.tree, formula.parameters, bound, inline)
    except NotKernel as error:
        return None if unknown else str(error)
    return None


def static_value(symbol_kind: str, name: str, value: Any) -> Any:
    """The value a FORMULE freezes for a name of the static pass: ``math`` for the
    module, numbers, concepts, the recorded formulas; UNKNOWN otherwise."""
    if symbol_kind == "module":
        return MATH_MODULE if name == "math" else UNKNOWN
    if isinstance(value, StaticFormula | StaticConcept):
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        return UNKNOWN
    return value
