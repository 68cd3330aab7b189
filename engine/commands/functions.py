"""Functions and lists: DEFI_LIST_REEL, DEFI_FONCTION, FORMULE, CALC_FONC_INTERP.

Numbers follow the reference code where it matters for reproducing results:

- DEFI_LIST_REEL builds each interval's points by *accumulated additions* of the step
  from the interval's start (v[k] = v[k-1] + step) and sets the interval's last point to
  the requested bound exactly (``JUSQU_A``), as the reference operator does. With
  ``NOMBRE=n`` the step is (JUSQU_A - start) / n. With ``PAS=p`` the number of steps is
  the nearest integer to (JUSQU_A - start) / p; when the last step would differ from
  ``p`` by more than 1e-3·p (p does not divide the interval), the points
  start + k·p stop at or before JUSQU_A, one shorter final step reaches JUSQU_A, and a
  warning is issued — not an error.
- FORMULE parses its expression once, at FORMULE time; every name in it must be a
  parameter, a deck variable known at that moment, or a math name: unknown names are
  an error there, not at first evaluation. The variables' values are those at the time
  of the FORMULE call.
- Tabulated functions are evaluated by ``ressort.functions.evaluate``.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ressort.base.concepts import ComplexFunction, Formula, Function, RealList
from ressort.base.diagnostics import DeckError, Diagnostic
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.expressions.compile import compile_expression
from ressort.expressions.evaluate import BUILTIN_FUNCTIONS, CONSTANT_NAMES, MATH_NAMES, evaluate
from ressort.expressions.postfix import Defined, Definition, NotKernel, Program, postfix_program
from ressort.functions.evaluate import (
    EXTRAPOLATIONS,
    FunctionDomainError,
    check_function_table,
    evaluate_function,
    normalise_interpolation,
)
from ressort.syntax import ast

# The reference operator's tolerance on a step that does not divide its interval.
STEP_TOLERANCE = 1e-3


# ----------------------------------------------------------------------------- DEFI_LIST_REEL


@implements("DEFI_LIST_REEL")
def defi_list_reel(args: dict[str, Any], ctx: RunContext) -> RealList:
    """A strictly increasing list of reals, given explicitly or by intervals."""
    if "VALE" in args:
        values = np.asarray(_as_tuple(args["VALE"]), dtype=np.float64)
    elif "DEBUT" in args:
        values = _list_from_intervals(float(args["DEBUT"]), args.get("INTERVALLE") or [], ctx)
    else:
        ctx.error("E-LIST-EMPTY", "DEFI_LIST_REEL needs VALE or DEBUT + INTERVALLE")
    _check_increasing(values, ctx, "DEFI_LIST_REEL")
    return RealList(values=values)


def _list_from_intervals(start: float, intervals: list[dict[str, Any]],
                         ctx: RunContext) -> np.ndarray:
    if not intervals:
        ctx.error("E-LIST-EMPTY", "DEFI_LIST_REEL with DEBUT needs at least one INTERVALLE",
                  path="DEFI_LIST_REEL / INTERVALLE")
    first = start
    segments: list[tuple[int, float, float]] = []  # (number of steps, step, exact last point)
    for number, interval in enumerate(intervals, start=1):
        end = float(interval["JUSQU_A"])
        path = f"DEFI_LIST_REEL / INTERVALLE[{number}]"
        if "PAS" in interval:
            segments.extend(_segments_for_step(start, end, float(interval["PAS"]), number,
                                               path, ctx))
        elif "NOMBRE" in interval:
            count = int(interval["NOMBRE"])
            if count <= 0:
                ctx.error("E-LIST-STEP", f"NOMBRE must be a positive number of steps, not "
                          f"{count}", path=path)
            segments.append((count, (end - start) / count, end))
        else:
            ctx.error("E-LIST-STEP", "INTERVALLE needs PAS or NOMBRE", path=path)
        start = end
    total = sum(count for count, _, _ in segments)
    if total > MAX_POINTS:
        ctx.error("E-LIST-STEP", f"the list would hold {total:,} values; at most "
                  f"{MAX_POINTS:,} are allowed", hint="check PAS / NOMBRE against JUSQU_A",
                  path="DEFI_LIST_REEL / INTERVALLE")
    return _accumulate(first, segments)


MAX_POINTS = 100_000_000  # 800 MB of values: beyond any deck's need, well within memory


def _accumulate(first: float, segments: list[tuple[int, float, float]]) -> np.ndarray:
    """Points of consecutive segments: running sums of each step, exact segment ends."""
    values = np.empty(1 + sum(count for count, _, _ in segments), dtype=np.float64)
    values[0] = current = first
    position = 0
    for count, step, last in segments:
        for _ in range(count - 1):
            current = current + step
            position += 1
            values[position] = current
        position += 1
        values[position] = current = last
    return values


def _segments_for_step(start: float, end: float, step: float, number: int, path: str,
                       ctx: RunContext) -> list[tuple[int, float, float]]:
    """Steps of size PAS from start to JUSQU_A, as the reference operator cuts them."""
    if step == 0.0:
        ctx.error("E-LIST-STEP", "PAS must not be zero", path=path)
    ratio = (end - start) / step
    if not math.isfinite(ratio) or ratio > MAX_POINTS:  # PAS=1e-308: beyond any count
        ctx.error("E-LIST-STEP", f"interval {number} ([{start:.10g}, {end:.10g}]) in steps "
                  f"of PAS={step:.10g} would hold more than {MAX_POINTS:,} values",
                  hint="check PAS against JUSQU_A", path=path)
    if ratio <= 1.0 - STEP_TOLERANCE:
        ctx.error("E-LIST-STEP",
                  f"interval {number} goes from {start:.10g} to {end:.10g}: it does not hold "
                  f"one step PAS={step:.10g}",
                  hint="JUSQU_A must be beyond the previous bound (DEBUT or the previous "
                       "JUSQU_A) by at least one PAS", path=path)
    count = math.floor(ratio + 0.5)  # nearest integer, halves away from zero (ratio > 0)
    last_step = end - (start + (count - 1) * step)
    if abs((last_step - step) / step) <= STEP_TOLERANCE:
        return [(count, step, end)]
    if start + count * step > end:
        count -= 1
    reached = start + step * count
    ctx.warn("W-LIST-STEP",
             f"PAS={step:.10g} does not divide interval {number} ([{start:.10g}, {end:.10g}]): "
             f"{count} steps of PAS up to {reached:.10g}, then one step of "
             f"{end - reached:.10g} to reach JUSQU_A",
             hint="choose PAS dividing the interval, or give NOMBRE", path=path)
    return [(count, step, reached), (1, end - reached, end)]


def _check_increasing(values: np.ndarray, ctx: RunContext, command: str) -> None:
    if values.size == 0:
        ctx.error("E-LIST-EMPTY", f"{command}: the list is empty")
    if not np.isfinite(values).all():
        ctx.error("E-LIST-ORDER", f"{command}: the list holds a non-finite value")
    steps = np.diff(values)
    if (steps <= 0).any():
        i = int(np.argmax(steps <= 0))
        ctx.error("E-LIST-ORDER",
                  f"{command}: the values must be strictly increasing, but value {i + 2} "
                  f"({values[i + 1]:.10g}) does not exceed value {i + 1} ({values[i]:.10g})")


# ----------------------------------------------------------------------------- DEFI_FONCTION


@implements("DEFI_FONCTION")
def defi_fonction(args: dict[str, Any], ctx: RunContext) -> Function:
    """A real function of one variable given by a table of points."""
    for unsupported in ("NOEUD_PARA",):
        if unsupported in args:
            ctx.error("E-NOT-SUPPORTED", f"DEFI_FONCTION with {unsupported} is not supported "
                      "by Ressort", hint="give VALE, ABSCISSE + ORDONNEE or VALE_PARA + "
                      "VALE_FONC", path=f"DEFI_FONCTION / {unsupported}")
    if "VALE" in args:
        pairs = np.asarray(_as_tuple(args["VALE"]), dtype=np.float64)
        if pairs.size % 2:
            ctx.error("E-FUNCTION-TABLE",
                      f"VALE holds {pairs.size} numbers: it must list pairs (x1, y1, x2, y2, …)",
                      hint="an abscissa or an ordinate is missing", path="DEFI_FONCTION / VALE")
        abscissae, ordinates = pairs[0::2].copy(), pairs[1::2].copy()
    elif "VALE_C" in args:
        return _complex_function(args, ctx)
    elif "ABSCISSE" in args:
        abscissae = np.asarray(_as_tuple(args["ABSCISSE"]), dtype=np.float64)
        ordinates = np.asarray(_as_tuple(args.get("ORDONNEE", ())), dtype=np.float64)
    elif "VALE_PARA" in args:
        abscissae = _real_list(args["VALE_PARA"], "VALE_PARA", ctx)
        ordinates = _real_list(args.get("VALE_FONC"), "VALE_FONC", ctx)
    else:
        ctx.error("E-FUNCTION-TABLE", "DEFI_FONCTION needs VALE, ABSCISSE + ORDONNEE or "
                  "VALE_PARA + VALE_FONC")
    interpolation = _interpolation(args, ctx, "DEFI_FONCTION")
    if args.get("VERIF", "CROISSANT") == "NON" and abscissae.size == ordinates.size:
        order = np.argsort(abscissae, kind="stable")
        abscissae, ordinates = abscissae[order], ordinates[order]
    problem = check_function_table(abscissae, ordinates, interpolation)
    if problem:
        ctx.error("E-FUNCTION-TABLE", f"DEFI_FONCTION: {problem}")
    return Function(
        parameter=str(args["NOM_PARA"]),
        result=str(args.get("NOM_RESU", "TOUTRESU")),
        abscissae=abscissae,
        ordinates=ordinates,
        interpolation=interpolation,
        left=_extrapolation(args, "PROL_GAUCHE", ctx),
        right=_extrapolation(args, "PROL_DROITE", ctx),
    )


# The parameter name the reference gives a constant function: it accepts any parameter.
CONSTANT_PARAMETER = "TOUTPARA"


@implements("DEFI_CONSTANTE")
def defi_constante(args: dict[str, Any], ctx: RunContext) -> Function:
    """A constant as a one-point table extended constantly on both sides, so every user
    of a tabulated function (FONC_MULT, CALC_FONCTION, TEST_FONCTION) reads it unchanged."""
    value = float(args["VALE"])
    if not math.isfinite(value):
        ctx.error("E-FUNCTION-TABLE", "DEFI_CONSTANTE / VALE must be a finite number",
                  path="DEFI_CONSTANTE / VALE")
    return Function(parameter=CONSTANT_PARAMETER,
                    result=str(args.get("NOM_RESU", "TOUTRESU")),
                    abscissae=np.zeros(1), ordinates=np.array([value]),
                    interpolation=("LIN", "LIN"), left="CONSTANT", right="CONSTANT")


def _complex_function(args: dict[str, Any], ctx: RunContext) -> ComplexFunction:
    """VALE_C = (x1, Re y1, Im y1, x2, ...): a complex function (fonction_c)."""
    triples = np.asarray(_as_tuple(args["VALE_C"]), dtype=np.float64)
    if triples.size % 3:
        ctx.error("E-FUNCTION-TABLE", f"VALE_C holds {triples.size} numbers: it must list "
                  "triples (x, real part, imaginary part)", path="DEFI_FONCTION / VALE_C")
    abscissae = triples[0::3].copy()
    ordinates = triples[1::3] + 1j * triples[2::3]
    interpolation = _interpolation(args, ctx, "DEFI_FONCTION")
    problem = check_function_table(abscissae, ordinates.real, ("LIN", "LIN"))
    if problem:
        ctx.error("E-FUNCTION-TABLE", f"DEFI_FONCTION: {problem}")
    return ComplexFunction(parameter=str(args["NOM_PARA"]),
                           result=str(args.get("NOM_RESU", "TOUTRESU")), abscissae=abscissae,
                           ordinates=ordinates, interpolation=interpolation,
                           left=_extrapolation(args, "PROL_GAUCHE", ctx),
                           right=_extrapolation(args, "PROL_DROITE", ctx))


def _real_list(value: Any, keyword: str, ctx: RunContext) -> np.ndarray:
    if isinstance(value, RealList):
        return np.asarray(value.values, dtype=np.float64).copy()
    ctx.error("E-FUNCTION-TABLE", f"{keyword} must be a list of reals made by DEFI_LIST_REEL",
              path=f"DEFI_FONCTION / {keyword}")


def _interpolation(args: dict[str, Any], ctx: RunContext, command: str) -> tuple[str, str]:
    try:
        interpolation = normalise_interpolation(args.get("INTERPOL", "LIN"))
    except ValueError as exc:
        ctx.error("E-FUNCTION-TABLE", str(exc), path=f"{command} / INTERPOL")
    return interpolation


def _extrapolation(args: dict[str, Any], keyword: str, ctx: RunContext) -> str:
    rule = str(args.get(keyword, "EXCLU"))
    if rule not in EXTRAPOLATIONS:
        ctx.error("E-FUNCTION-TABLE", f"{keyword}='{rule}' is not one of {EXTRAPOLATIONS}",
                  path=keyword)
    return rule


# ----------------------------------------------------------------------------- FORMULE


@implements("FORMULE")
def formule(args: dict[str, Any], ctx: RunContext) -> Formula:
    """A formula of named parameters; its expression is checked now, evaluated later."""
    if "VALE_C" in args and "VALE" not in args:
        ctx.error("E-NOT-SUPPORTED", "complex formulas (VALE_C) are not supported by Ressort",
                  path="FORMULE / VALE_C")
    parameters = tuple(str(p) for p in _as_tuple(args["NOM_PARA"]))
    for parameter in parameters:
        if parameter.strip() != parameter or not parameter.isidentifier():
            ctx.error("E-FORMULA", f"invalid parameter name {parameter!r} in NOM_PARA",
                      hint="a parameter name is one word without blanks, like 'INST'",
                      path="FORMULE / NOM_PARA")
    if len(set(parameters)) != len(parameters):
        ctx.error("E-FORMULA", "NOM_PARA names the same parameter twice",
                  path="FORMULE / NOM_PARA")
    # Like the reference code: the lines of a multi-line expression are joined.
    text = "".join(str(args["VALE"]).splitlines()).strip()
    expression = _parse_formula_text(text, ctx)
    context = args.get("CONTEXTE")
    if isinstance(context, list | tuple):
        context = context[0] if context else None
    if isinstance(context, dict):  # 2018+: only these names, the 2020 rule (§1.8)
        bound = _bind_names(expression, parameters, context, text, ctx, own_context=True)
    else:
        bound = _bind_names(expression, parameters, ctx.call.namespace, text, ctx)
    return Formula(parameters=parameters, expression=text,
                   evaluate=FormulaEvaluator(expression, parameters, bound, text))


def _parse_formula_text(text: str, ctx: RunContext) -> ast.Expr:
    from ressort.syntax.depth import nesting_problem
    from ressort.syntax.parser import parse_expression

    span = ctx.span_of("FORMULE / VALE") or ctx.current_span
    filename = span.file if span else "<formula>"
    line, col = (span.line, span.col) if span else (1, 1)
    if span is not None and span is not ctx.current_span and span.line == span.end_line:
        col += 1  # past the opening quote of a one-line string
    if not text:
        ctx.error("E-FORMULA", "the formula's expression (VALE) is empty",
                  path="FORMULE / VALE")
    try:
        expression = parse_expression(text, filename, line, col)
    except DeckError as error:
        first = error.diagnostics[0]
        ctx.error("E-FORMULA", f"cannot read the formula {text!r}: {first.message}",
                  hint=first.hint, path="FORMULE / VALE")
    too_deep = nesting_problem(expression)
    if too_deep is not None:
        ctx.error(too_deep.code, f"the formula: {too_deep.message}", hint=too_deep.hint,
                  path="FORMULE / VALE")
    return expression


class FormulaEvaluator:
    """``evaluate(**params)`` of a Formula: the parsed expression over frozen names.

    The names the expression uses are resolved once (at FORMULE time) into a small dict.
    The expression is compiled then into closures (``ressort.expressions.compile``: about
    1 µs per call for a typical excitation such as ``AMPL*sin(OMEGA*INST)``, the same
    numbers bit for bit); what does not compile, and every error, goes through the tree
    evaluator, which copies the dict, adds the parameters and walks the tree.
    """

    def __init__(self, expression: ast.Expr, parameters: tuple[str, ...],
                 bound: dict[str, Any], text: str):
        self.expression = expression
        self.parameters = parameters
        self.bound = bound
        self.text = text
        self.names = frozenset(parameters)
        self.compiled = compile_expression(expression, parameters, bound,
                                           pure=lambda value: isinstance(value, TabulatedCall))

    def __call__(self, **params: float) -> Any:
        if params.keys() != self.names:
            missing = sorted(set(self.parameters) - set(params))
            extra = sorted(set(params) - set(self.parameters))
            raise DeckError(_formula_diagnostic(
                f"formula {self.text!r} takes {self.parameters}; "
                + (f"missing {missing}" if missing else f"unexpected {extra}")))
        if self.compiled is not None:
            try:
                return self.compiled(params)
            except Exception:  # noqa: BLE001 — the evaluator says what went wrong, where
                pass
        names = dict(self.bound)
        names.update(params)
        return evaluate(self.expression, names)


def kernel_inline(value: Any) -> tuple[ast.Expr, tuple[str, ...], Any] | Definition | None:
    """What the time loop's formula compiler (expressions/postfix.py) reads of a value a
    formula calls: a FORMULE's tree, parameters and frozen names; a deck ``def``'s tree
    and the names its body would see if called now; None for anything else."""
    if isinstance(value, Formula) and isinstance(value.evaluate, FormulaEvaluator):
        return value.evaluate.expression, value.parameters, value.evaluate.bound
    if isinstance(value, Defined):
        return value.definition()
    return None


def kernel_program(formula: Formula, code: str, label: str, hint: str, path: str,
                   ctx: RunContext) -> Program:
    """The postfix program of ``formula`` that a time loop runs, or the error ``code``
    saying what it cannot run (``label``: the keyword, FONC_MULT or RELATION)."""
    found = kernel_inline(formula)
    if not isinstance(found, tuple):
        ctx.error(code, f"{label}: this formula has no expression the time loop can read",
                  hint=hint, path=path)
    expression, parameters, bound = found
    try:
        return postfix_program(expression, parameters, bound, kernel_inline)
    except NotKernel as error:
        ctx.error(code, f"{label} formula {formula.expression!r}: {error}", hint=hint,
                  path=path)


def _formula_diagnostic(message: str) -> Diagnostic:
    return Diagnostic("E-FORMULA", message)


def _bind_names(expression: ast.Expr, parameters: tuple[str, ...],
                namespace: Mapping[str, Any], text: str, ctx: RunContext,
                own_context: bool = False) -> dict[str, Any]:
    """The deck values the expression uses; an unknown name is an error now.
    ``own_context``: ``namespace`` is the formula's CONTEXTE, not the deck's names."""
    local = _comprehension_targets(expression)
    bound: dict[str, Any] = {}
    for node in ast.walk(expression):
        if not isinstance(node, ast.Name) or node.id in parameters or node.id in local:
            continue
        name = node.id
        if name in namespace:
            bound[name] = _callable_value(namespace[name])
        elif name in MATH_NAMES or name in BUILTIN_FUNCTIONS or name in CONSTANT_NAMES:
            continue
        else:
            known = list(parameters) + [k for k in namespace if isinstance(k, str)] + \
                list(MATH_NAMES)
            if own_context:
                seen = name in ctx.call.namespace
                ctx.error("E-FORMULA-NAME",
                          f"the formula {text!r} uses '{name}', which is neither one of its "
                          f"parameters {parameters} nor one of its context values "
                          f"{tuple(k for k in namespace if isinstance(k, str))}"
                          + (" (a deck variable is not seen by a formula given context "
                             "values: the 2020 rule)" if seen else ""),
                          hint=f"pass it to the formula: FORMULE(..., {name}={name})" if seen
                          else did_you_mean(name, known) or "add it to NOM_PARA",
                          path="FORMULE / VALE")
            ctx.error("E-FORMULA-NAME",
                      f"the formula {text!r} uses '{name}', which is neither one of its "
                      f"parameters {parameters} nor a variable defined before FORMULE",
                      hint=did_you_mean(name, known)
                      or "define the variable before the FORMULE, or add it to NOM_PARA",
                      path="FORMULE / VALE")
    return bound


def _comprehension_targets(expression: ast.Expr) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(expression):
        if isinstance(node, ast.Comprehension):
            for inner in ast.walk(node.target):
                if isinstance(inner, ast.Name):
                    names.add(inner.id)
    return names


def _callable_value(value: Any) -> Any:
    """A tabulated function used inside a formula is called like ``F(INST)``."""
    if isinstance(value, Function):
        return TabulatedCall(value)
    return value


class TabulatedCall:
    """``F(x)`` of a tabulated function inside a formula: its value at ``float(x)``
    (pure: a formula calling it compiles, ressort.expressions.compile)."""

    __slots__ = ("function",)

    def __init__(self, function: Function):
        self.function = function

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        if len(args) + len(kwargs) != 1:
            name = self.function.name or "a tabulated function"
            raise TypeError(f"{name} takes one value, {len(args) + len(kwargs)} given")
        (x,) = (*args, *kwargs.values())
        return evaluate_function(self.function, float(x))


def did_you_mean(name: str, known: list[str]) -> str | None:
    """A hint naming the closest known name (case differences first)."""
    by_case = [k for k in known if k.lower() == name.lower() and k != name]
    if by_case:
        return f"did you mean '{by_case[0]}'? (names are case-sensitive)"
    close = difflib.get_close_matches(name, known, n=1)
    return f"did you mean '{close[0]}'?" if close else None


# ----------------------------------------------------------------------------- CALC_FONC_INTERP


@implements("CALC_FONC_INTERP")
def calc_fonc_interp(args: dict[str, Any], ctx: RunContext) -> Function:
    """A function (or formula) tabulated at a list of parameter values."""
    source = args["FONCTION"]
    if "LIST_PARA" in args:
        points = _real_list_for(args["LIST_PARA"], "LIST_PARA", ctx)
    elif "VALE_PARA" in args:
        points = np.asarray(_as_tuple(args["VALE_PARA"]), dtype=np.float64)
    else:
        ctx.error("E-FUNCTION-TABLE", "CALC_FONC_INTERP needs LIST_PARA or VALE_PARA")
    _check_increasing(points, ctx, "CALC_FONC_INTERP")
    parameter = str(args.get("NOM_PARA", _source_parameter(source)))
    values = tabulate(source, points, ctx)
    interpolation = _interpolation(args, ctx, "CALC_FONC_INTERP")
    problem = check_function_table(points, values, interpolation)
    if problem:
        ctx.error("E-FUNCTION-TABLE", f"CALC_FONC_INTERP: {problem}")
    return Function(parameter=parameter, result=str(args.get("NOM_RESU", "TOUTRESU")),
                    abscissae=points, ordinates=values, interpolation=interpolation,
                    left=_extrapolation(args, "PROL_GAUCHE", ctx),
                    right=_extrapolation(args, "PROL_DROITE", ctx))


def _real_list_for(value: Any, keyword: str, ctx: RunContext) -> np.ndarray:
    if isinstance(value, RealList):
        return np.asarray(value.values, dtype=np.float64).copy()
    ctx.error("E-FUNCTION-TABLE", f"{keyword} must be a list of reals made by DEFI_LIST_REEL",
              path=keyword)


def _source_parameter(source: Any) -> str:
    if isinstance(source, Formula) and source.parameters:
        return source.parameters[0]
    return getattr(source, "parameter", "INST")


def tabulate(source: Any, points: np.ndarray, ctx: RunContext) -> np.ndarray:
    """Values of a one-parameter formula or a tabulated function at ``points``."""
    name = getattr(source, "name", "") or "the function"
    if isinstance(source, Function):
        try:
            return np.asarray(evaluate_function(source, points), dtype=np.float64)
        except FunctionDomainError as error:
            ctx.error("E-FUNCTION-DOMAIN", error.message, hint=error.hint)
    if not isinstance(source, Formula):
        ctx.error("E-FUNCTION-TABLE", f"{name} is a {getattr(source, 'type_name', '?')}, not "
                  "a formula or a function")
    if len(source.parameters) != 1:
        ctx.error("E-NOT-SUPPORTED", f"formula {name} has {len(source.parameters)} parameters "
                  f"{source.parameters}: tabulating functions of several variables (nappes) "
                  "is not supported by Ressort")
    parameter = source.parameters[0]
    values = np.empty(points.size, dtype=np.float64)
    for i, point in enumerate(points.tolist()):
        try:
            value = source.evaluate(**{parameter: point})
        except DeckError as error:
            first = error.diagnostics[0]
            ctx.error("E-FORMULA", f"formula {name} cannot be evaluated at {parameter} = "
                      f"{point:.10g}: {first.message}", hint=first.hint)
        if isinstance(value, complex) or not isinstance(value, (int, float, np.number)):
            ctx.error("E-FORMULA", f"formula {name} gives {value!r} at {parameter} = "
                      f"{point:.10g}, not a real number")
        values[i] = value
    return values


# ----------------------------------------------------------------------------- helpers


def _as_tuple(value: Any) -> tuple:
    if isinstance(value, (tuple, list)):
        return tuple(value)
    if isinstance(value, np.ndarray):
        return tuple(value.tolist())
    return (value,)
