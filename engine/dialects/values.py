"""Rules for values of the old supervisor (≤ 2003): DEFI_VALEUR, EVAL, FORMULE(REEL=...).

Until version 6 a deck's variables were concepts: ``X = DEFI_VALEUR(R8=3.876)``, and
computed values were strings in the old formula language, ``EVAL("2.*PI*X")``.
Formulas declared their parameters inside the string:
``FORMULE(REEL="(REEL:INST) = AMPL*SIN(OMEGA*INST)")``. Python variables,
expressions and ``FORMULE(NOM_PARA=..., VALE=...)`` replaced them (facts: the version 6
catalog kept by Eficas; language.md).
"""

from __future__ import annotations

import re

from ressort.dialects.calls import ArgList
from ressort.dialects.edits import TextEdit
from ressort.dialects.oldexpr import NO_EQUIVALENT, convert, quoted
from ressort.dialects.rule import Pass, Rule
from ressort.syntax import ast

ERA_OLD_SUPERVISOR = "≤ 2003 (versions ≤ 6)"

# Contexts where an expression may stand without parentheses.
_BARE_PARENTS = (ast.Keyword, ast.Tuple, ast.List, ast.Set, ast.DictItem, ast.Call,
                 ast.Assign, ast.Return, ast.ExprStmt)


def _parents(step: Pass) -> dict[int, ast.Node]:
    parents = step.memo.get("parents")
    if parents is None:
        parents = {}
        for node in step.nodes():
            for child in ast.iter_child_nodes(node):
                parents[id(child)] = node
        step.memo["parents"] = parents
    return parents  # type: ignore[return-value]


def _needs_brackets(text: str, parent: ast.Node | None, node: ast.Node) -> bool:
    """Parentheses keep the expression's meaning (and line breaks) where it lands."""
    if "\n" in text.strip() or _top_level_comma(text):
        return True
    if isinstance(parent, ast.Call) and parent.func is node:
        return True
    return not isinstance(parent, _BARE_PARENTS)


def _top_level_comma(text: str) -> bool:
    depth = 0
    for char in text:
        if char in "([{":
            depth += 1
        elif char in ")]}":
            depth -= 1
        elif char == "," and depth == 0:
            return True
    return False


def _missing_names(step: Pass, where: ast.Node, missing: list[str]) -> None:
    for name in dict.fromkeys(missing):
        step.loss(f"the old formula language's {name} ({NO_EQUIVALENT[name]}) has no "
                  "equivalent in modern expressions", where, name,
                  hint=f"rewrite the expression without {name} (for example with a "
                       "conditional expression or a tabulated function)")


# ----------------------------------------------------------------------------- EVAL


def _eval(step: Pass) -> None:
    calls = step.calls("EVAL")
    if not calls:
        return
    parents = _parents(step)
    keep = step.variables()
    for call in calls:
        if len(call.args) != 1 or call.keywords or not isinstance(call.args[0], ast.Constant) \
                or not isinstance(call.args[0].value, str):
            step.loss("EVAL takes one string holding an expression", call, "EVAL",
                      hint='write EVAL("""expression""") or the expression itself')
            continue
        converted = convert(call.args[0].value.strip(), keep)
        if converted.missing:
            _missing_names(step, call, converted.missing)
            continue
        text = converted.text
        if _needs_brackets(text, parents.get(id(call)), call):
            text = f"({text})"
        start, end = step.region(call)
        step.propose([TextEdit(start, end, text)], call)


EVAL_RULE = Rule(
    name="eval-expression",
    era=ERA_OLD_SUPERVISOR,
    summary='EVAL("""expr""") becomes the expression; upper-case PI, SIN, SQRT ... become '
            "pi, sin, sqrt ...",
    apply=_eval,
    before='OMEGA = DEFI_VALEUR(R8=EVAL("""2.*PI*FREQ"""))\n',
    after="OMEGA = DEFI_VALEUR(R8=2.*pi*FREQ)\n",
)


# ----------------------------------------------------------------------------- DEFI_VALEUR

_VALUE_KEYWORDS = ("R8", "IS", "TX")


def _defi_valeur(step: Pass) -> None:
    for call in step.calls("DEFI_VALEUR"):
        args = step.args(call)
        given = [a for a in args.args if a.name in _VALUE_KEYWORDS]
        others = [a for a in args.args if a.name not in _VALUE_KEYWORDS]
        if len(given) != 1 or others or call.args:
            name = others[0].name if others else "DEFI_VALEUR"
            step.loss(f"DEFI_VALEUR with {', '.join(args.names()) or 'no keyword'} has no "
                      "modern equivalent", call, name,
                      hint="write the value itself: X = 3.876 (R8), X = 4 (IS), X = 'text' (TX)")
            continue
        value = given[0]
        start, end = step.region(call)
        value_start, value_end = value.value_region
        step.propose([TextEdit(start, value_start, ""), TextEdit(value_end, end, "")], call)


DEFI_VALEUR_RULE = Rule(
    name="defi-valeur",
    era=ERA_OLD_SUPERVISOR,
    summary="X = DEFI_VALEUR(R8=v) (or IS=, TX=) becomes the variable X = v",
    apply=_defi_valeur,
    before="FREQ = DEFI_VALEUR(R8=3.876)\n",
    after="FREQ = 3.876\n",
)


# ----------------------------------------------------------------------------- FORMULE

_SIGNATURE = re.compile(
    r"^\s*\(\s*(?P<params>[^)]*)\)\s*=(?P<body>.*)$", re.DOTALL)
_PARAMETER = re.compile(r"^\s*(?P<type>[A-Za-z]+)\s*:\s*(?P<name>[A-Za-z_][A-Za-z_0-9]*)\s*$")
_RESULT_KEYWORDS = {"REEL": "VALE", "COMPLEXE": "VALE_C"}


def _formule_reel(step: Pass) -> None:
    keep = step.variables()
    for call in step.calls("FORMULE"):
        args = step.args(call)
        old = [a for a in args.args if a.name in ("REEL", "COMPLEXE", "ENTIER")]
        if not old:
            continue
        arg = old[0]
        if arg.name == "ENTIER" or len(old) > 1:
            step.loss(f"FORMULE({arg.name}=...) (an integer-valued formula) has no modern "
                      "equivalent", call, arg.name,
                      hint="modern formulas are real (VALE=) or complex (VALE_C=); write "
                           "FORMULE(NOM_PARA=..., VALE='int(...)')")
            continue
        if not isinstance(arg.value, ast.Constant) or not isinstance(arg.value.value, str):
            step.loss(f"FORMULE({arg.name}=...) needs a string \"\"\"(REEL:X) = ...\"\"\"",
                      call, arg.name, hint="write FORMULE(NOM_PARA='X', VALE='...')")
            continue
        parsed = _signature(arg.value.value)
        if parsed is None:
            step.loss(f"cannot read the old formula {arg.value.value.strip()!r}: expected "
                      "'(REEL:X, REEL:Y) = expression'", call, arg.name,
                      hint="write FORMULE(NOM_PARA=('X', 'Y'), VALE='expression')")
            continue
        names, body = parsed
        converted = convert(body.strip(), keep | set(names))
        if converted.missing:
            _missing_names(step, call, converted.missing)
            continue
        if len(names) == 1:
            nom_para = f"'{names[0]}'"
        else:
            nom_para = "(" + ", ".join(f"'{n}'" for n in names) + ")"
        # Two edits, so that the new string maps back to the old one, NOM_PARA to 'REEL='.
        head = args.keyword("NOM_PARA", nom_para) + ", " + _RESULT_KEYWORDS[arg.name] + "="
        start, value_start = arg.region[0], arg.value_region[0]
        step.propose([TextEdit(start, value_start, head),
                      args.replace_value(arg, quoted(converted.text))], call)


def _signature(text: str) -> tuple[list[str], str] | None:
    """``(REEL:INST, REEL:Y) = body`` → (['INST', 'Y'], body); None if it is not one."""
    match = _SIGNATURE.match(text)
    if match is None or not match.group("body").strip():
        return None
    names = []
    for part in match.group("params").split(","):
        parameter = _PARAMETER.match(part)
        if parameter is None or parameter.group("type").upper() != "REEL":
            return None
        names.append(parameter.group("name"))
    return (names, match.group("body")) if names else None


FORMULE_REEL_RULE = Rule(
    name="formule-reel",
    era=ERA_OLD_SUPERVISOR,
    summary='FORMULE(REEL="""(REEL:INST) = expr""") becomes FORMULE(NOM_PARA=\'INST\', '
            "VALE='expr') (several parameters, line breaks and old math names included)",
    apply=_formule_reel,
    before='SINE = FORMULE(REEL="""(REEL:INST) = AMPL*SIN(OMEGA*INST) """)\n',
    after="SINE = FORMULE(NOM_PARA='INST', VALE='AMPL*sin(OMEGA*INST)')\n",
)


# ----------------------------------------------------------------------------- FORMULE VALE

_STRING_PREFIX = re.compile(r"^[rRuU]?(\"\"\"|'''|\"|')")


def _formule_case(step: Pass) -> None:
    keep = step.variables()
    for call in step.calls("FORMULE"):
        args = step.args(call)
        vale = args.get("VALE")
        if vale is None or not isinstance(vale.value, ast.Constant) \
                or not isinstance(vale.value.value, str):
            continue
        parameters = _parameter_names(args)
        literal = vale.value.text
        prefix = _STRING_PREFIX.match(literal)
        if prefix is None or "\\" in literal:
            continue
        quote = prefix.group(1)
        head, inner = literal[:prefix.end()], literal[prefix.end():len(literal) - len(quote)]
        converted = convert(inner, keep | parameters)
        if not converted.changed:
            continue
        if converted.missing:
            _missing_names(step, call, converted.missing)
            continue
        step.propose([args.replace_value(vale, head + converted.text + quote)], vale.value)


def _parameter_names(args: ArgList) -> set[str]:
    nom_para = args.get("NOM_PARA")
    if nom_para is None:
        return set()
    value = nom_para.value
    items = value.elts if isinstance(value, ast.Tuple | ast.List) else [value]
    return {i.value for i in items if isinstance(i, ast.Constant) and isinstance(i.value, str)}


FORMULE_CASE_RULE = Rule(
    name="formule-math-case",
    era="2004–2008 (versions 7–9)",
    summary="upper-case names of the old formula language inside FORMULE(VALE='...') "
            "(SIN, PI, ...) become the modern math names",
    apply=_formule_case,
    before="F = FORMULE(NOM_PARA='INST', VALE='AMPL*SIN(OMEGA*INST)')\n",
    after="F = FORMULE(NOM_PARA='INST', VALE='AMPL*sin(OMEGA*INST)')\n",
)
