"""CALC_FONCTION, INFO_FONCTION, DEFI_NAPPE, LIRE_FONCTION, DEFI_LIST_ENTI
(shared/spec/postpro.md §3, §8, §10, §11).

The arithmetic is ``ressort.functions.operations`` (the reference's Python function model); this
module reads the keywords, applies the attribute overrides of §3.1 (NOM_PARA, NOM_RESU,
INTERPOL, PROL_* — for a nappe INTERPOL/PROL act on its parameter axis) and turns
evaluation errors into located diagnostics.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from ressort.base.concepts import (
    ComplexFunction,
    Formula,
    Function,
    IntegerList,
    ModalBasis,
    Nappe,
    PhysicalTransient,
    Table,
)
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.functions import tabulate
from ressort.commands.selection import as_tuple
from ressort.functions import operations as ops
from ressort.functions.evaluate import (
    FunctionDomainError,
    evaluate_function,
    normalise_interpolation,
)
from ressort.host.inputs import MESH_LIMIT, read_bounded


def _located(ctx: RunContext, path: str):
    """Context manager turning FunctionDomainError into a located E-FUNCTION-DOMAIN."""

    class _Guard:
        def __enter__(self):
            return self

        def __exit__(self, kind, error, trace):
            if isinstance(error, FunctionDomainError):
                ctx.error("E-FUNCTION-DOMAIN", error.message, hint=error.hint, path=path)
            return False

    return _Guard()


# ----------------------------------------------------------------------------- CALC_FONCTION

_OPERATIONS = ("COMB", "COMB_C", "PUISSANCE", "ENVELOPPE", "EXTRACTION", "INTEGRE", "DERIVE", "ABS",
               "SPEC_OSCI", "FFT", "COMPOSE")


@implements("CALC_FONCTION")
def calc_fonction(args: dict[str, Any], ctx: RunContext) -> Function | Nappe:
    """One operation on functions or nappes, then the attribute overrides."""
    operation = next((name for name in _OPERATIONS if args.get(name)), None)
    if operation is None:
        given = next((k for k, v in args.items() if isinstance(v, list) and v), "?")
        ctx.error("E-NOT-SUPPORTED", f"CALC_FONCTION / {given} is not supported by Ressort",
                  hint=f"supported: {', '.join(_OPERATIONS)}", path=f"CALC_FONCTION / {given}")
    path = f"CALC_FONCTION / {operation}"
    occurrences = args[operation]
    with _located(ctx, path):
        result = _OPERATION[operation](occurrences, args, ctx, path)
        if "LIST_PARA" in args and isinstance(result, Function):
            points = np.asarray(args["LIST_PARA"].values, dtype=np.float64)
            result = ops.resample(result, points)
    return _override(result, args)


def _override(result: Function | Nappe, args: dict[str, Any]) -> Function | Nappe:
    if "INTERPOL" in args:
        result.interpolation = normalise_interpolation(args["INTERPOL"])
    for keyword, attribute in (("NOM_PARA", "parameter"), ("NOM_RESU", "result"),
                               ("PROL_GAUCHE", "left"), ("PROL_DROITE", "right")):
        if keyword in args:
            setattr(result, attribute, str(args[keyword]))
    if isinstance(result, Nappe):
        if "NOM_PARA_FONC" in args:
            result.function_parameter = str(args["NOM_PARA_FONC"])
        for member in result.members:
            if "INTERPOL_FONC" in args:
                member.interpolation = normalise_interpolation(args["INTERPOL_FONC"])
            if "PROL_GAUCHE_FONC" in args:
                member.left = str(args["PROL_GAUCHE_FONC"])
            if "PROL_DROITE_FONC" in args:
                member.right = str(args["PROL_DROITE_FONC"])
    result.name = ""
    return result


def _operands(occurrences: list[dict[str, Any]], ctx: RunContext, path: str) -> list[Any]:
    found = [o["FONCTION"] for o in occurrences]
    kinds = {isinstance(f, Nappe) for f in found}
    if len(kinds) > 1:
        ctx.error("E-CALC-FONCTION", "functions and nappes cannot be mixed", path=path)
    return found


def _as_function(source: Any, like: Function | None, ctx: RunContext, path: str) -> Function:
    """A formula tabulated on the abscissae of ``like`` (COMB with a FORMULE)."""
    if isinstance(source, Formula):
        if like is None:
            ctx.error("E-CALC-FONCTION", f"formula {source.name} needs a tabulated function "
                      "before it in COMB (its abscissae are used)", path=path)
        values = tabulate(source, like.abscissae, ctx)
        return dataclasses.replace(like, ordinates=values, result="TOUTRESU")
    return source


def _nappe_members(nappes: list[Nappe], combine) -> Nappe:
    first = nappes[0]
    members = [combine([n.members[k] for n in nappes]) for k in range(len(first.members))]
    return dataclasses.replace(first, members=members)


def _comb(occurrences, args, ctx, path):
    sources = _operands(occurrences, ctx, path)
    coefficients = [float(o["COEF"]) for o in occurrences]
    if isinstance(sources[0], Nappe):
        nappes = ops.homogenise_nappes(sources)
        return _nappe_members(nappes, lambda fs: ops.linear_combination(fs, coefficients))
    functions: list[Function] = []
    for source in sources:
        functions.append(_as_function(source, functions[0] if functions else None, ctx, path))
    return ops.linear_combination(functions, coefficients)


def _comb_c(occurrences, args, ctx, path):
    """Σ c_k f_k with complex coefficients: real functions are taken as complex ones."""
    functions = []
    for occurrence in occurrences:
        source = occurrence["FONCTION"]
        fields = {f.name: getattr(source, f.name) for f in dataclasses.fields(Function)}
        fields["ordinates"] = np.asarray(source.ordinates, dtype=np.complex128)
        functions.append(ComplexFunction(**fields))
    coefficients = [complex(_complex_value(o["COEF_C"])) if "COEF_C" in o
                    else complex(float(o["COEF_R"])) for o in occurrences]
    return ops.linear_combination(functions, coefficients)


def _complex_value(value: Any) -> complex:
    """A complex keyword value: a number, or ('RI', re, im) / ('MP', modulus, degrees)."""
    if isinstance(value, (tuple, list)):
        form, a, b = value
        if form == "MP":
            return complex(float(a) * math.cos(math.radians(float(b))),
                           float(a) * math.sin(math.radians(float(b))))
        return complex(float(a), float(b))
    return complex(value)


def _puissance(occurrences, args, ctx, path):
    occurrence = occurrences[0]
    exponent = int(occurrence.get("EXPOSANT", 1))
    if exponent < 1:
        ctx.error("E-CALC-FONCTION", f"EXPOSANT={exponent}: a positive integer is needed",
                  path=f"{path} / EXPOSANT")
    source = occurrence["FONCTION"]
    if isinstance(source, Nappe):
        return _nappe_members([source], lambda fs: ops.power(fs[0], exponent))
    return ops.power(source, exponent)


def _enveloppe(occurrences, args, ctx, path):
    occurrence = occurrences[0]
    sources = list(as_tuple(occurrence["FONCTION"]))
    criterion = str(occurrence.get("CRITERE", "SUP"))
    if isinstance(sources[0], Nappe):
        return _nappe_members(sources, lambda fs: ops.envelope(fs, criterion))
    return ops.envelope(sources, criterion)


def _extraction(occurrences, args, ctx, path):
    occurrence = occurrences[0]
    source = occurrence["FONCTION"]
    values = np.asarray(source.ordinates, dtype=np.complex128)
    part = str(occurrence["PARTIE"])
    ys = {"REEL": values.real, "IMAG": values.imag, "MODULE": np.abs(values),
          "PHASE": np.degrees(np.arctan2(values.imag, values.real))}[part]
    return _real_copy(source, np.asarray(ys, dtype=np.float64))


def _real_copy(source: Function, ordinates: np.ndarray, **changes) -> Function:
    fields = {f.name: getattr(source, f.name) for f in dataclasses.fields(Function)}
    fields.update(abscissae=np.array(source.abscissae, dtype=np.float64), ordinates=ordinates)
    fields.update(changes)
    return Function(**fields)


def _integre(occurrences, args, ctx, path):
    occurrence = occurrences[0]
    source: Function = occurrence["FONCTION"]
    values = ops.integrate(source, str(occurrence.get("METHODE", "TRAPEZE")),
                           float(occurrence.get("COEF", 0.0)))
    return _real_copy(source, values, left="EXCLU", right="EXCLU",
                      result=ops.renamed_after_integration(source.result))


def _compose(occurrences, args, ctx, path):
    """f∘g as the reference builds it: g's abscissae, f at g's ordinates, f's
    interpolation, extensions and result name, g's parameter; g's result must be f's
    parameter (the reference: FONCT0_28)."""
    outer: Function = occurrences[0]["FONC_RESU"]
    inner: Function = occurrences[0]["FONC_PARA"]
    if inner.result != outer.parameter:
        ctx.error("E-CALC-FONCTION", f"COMPOSE: FONC_PARA's result is {inner.result!r} but "
                  f"FONC_RESU is a function of {outer.parameter!r}: they must be the same "
                  "quantity", hint="give FONC_PARA a NOM_RESU equal to FONC_RESU's NOM_PARA",
                  path=path)
    values = evaluate_function(outer, np.asarray(inner.ordinates, dtype=np.float64))
    return Function(parameter=inner.parameter, result=outer.result,
                    abscissae=np.asarray(inner.abscissae, dtype=np.float64).copy(),
                    ordinates=np.asarray(values, dtype=np.float64),
                    interpolation=outer.interpolation, left=outer.left, right=outer.right)


def _derive(occurrences, args, ctx, path):
    source: Function = occurrences[0]["FONCTION"]
    return _real_copy(source, ops.derive(source), left="EXCLU", right="EXCLU",
                      result=ops.renamed_after_derivation(source.result))


def _abs(occurrences, args, ctx, path):
    source: Function = occurrences[0]["FONCTION"]
    return _real_copy(source, np.abs(np.asarray(source.ordinates, dtype=np.float64)),
                      left="EXCLU" if source.left == "LINEAIRE" else source.left,
                      right="EXCLU" if source.right == "LINEAIRE" else source.right)


def _spec_osci(occurrences, args, ctx, path):
    occurrence = occurrences[0]
    source: Function = occurrence["FONCTION"]
    norm = float(occurrence["NORME"])
    if abs(norm) < 1e-10:
        ctx.error("E-CALC-FONCTION", f"NORME={norm:g} is zero", path=f"{path} / NORME")
    if "AMOR_REDUIT" in occurrence:
        dampings = [float(v) for v in as_tuple(occurrence["AMOR_REDUIT"])]
    elif "LIST_AMOR" in occurrence:
        dampings = np.asarray(occurrence["LIST_AMOR"].values).tolist()
    else:
        ctx.info("SPEC_OSCI: dampings 0.02, 0.05, 0.10 (AMOR_REDUIT not given)")
        dampings = [0.02, 0.05, 0.10]
    if any(d > 1.0 - 1e-6 for d in dampings):
        ctx.error("E-CALC-FONCTION", "AMOR_REDUIT must stay below 1", path=f"{path} / "
                  "AMOR_REDUIT")
    if "LIST_FREQ" in occurrence:
        frequencies = np.asarray(occurrence["LIST_FREQ"].values, dtype=np.float64)
    elif "FREQ" in occurrence:
        frequencies = np.asarray(as_tuple(occurrence["FREQ"]), dtype=np.float64)
    else:
        frequencies = ops.DEFAULT_FREQUENCIES.copy()
    if (frequencies < 1e-10).any():
        ctx.error("E-CALC-FONCTION", "the frequencies must be positive", path=path)
    nature = str(occurrence.get("NATURE", "ACCE"))
    omega = 2.0 * math.pi * frequencies
    factor = {"DEPL": np.ones_like(omega), "VITE": omega, "ACCE": omega * omega}[nature]
    members = []
    t = np.asarray(source.abscissae, dtype=np.float64)
    a = np.asarray(source.ordinates, dtype=np.float64)
    for damping in dampings:
        peaks = ops.nigam_peaks(t, a, frequencies, damping)
        members.append(Function(parameter="FREQ", result=nature, abscissae=frequencies.copy(),
                                ordinates=factor * peaks / norm, interpolation=("LOG", "LOG"),
                                left="EXCLU", right="CONSTANT"))
    return Nappe(parameter="AMOR", function_parameter="FREQ", result=nature,
                 values=np.asarray(dampings, dtype=np.float64), members=members,
                 interpolation=("LIN", "LOG"), left="EXCLU", right="EXCLU")


def _fft(occurrences, args, ctx, path):
    occurrence = occurrences[0]
    source: Function = occurrence["FONCTION"]
    method = str(occurrence.get("METHODE", "PROL_ZERO"))
    x = np.asarray(source.abscissae, dtype=np.float64)
    if x.size < 3:
        ctx.error("E-CALC-FONCTION", "FFT needs at least three points", path=path)
    h = x[1] - x[0]
    complex_input = isinstance(source, ComplexFunction)
    tolerance = 1e-3 if complex_input else 1e-2
    if (np.abs((np.diff(x) - h) / h) > tolerance).any():
        ctx.error("E-CALC-FONCTION", f"FFT needs a constant step (within {tolerance:g} "
                  f"relative); {source.name} has steps from {np.diff(x).min():.6g} to "
                  f"{np.diff(x).max():.6g}", path=path)
    if not complex_input:
        if source.parameter != "INST":
            ctx.error("E-CALC-FONCTION", f"the FFT of a real function needs NOM_PARA='INST', "
                      f"not '{source.parameter}'", path=path)
        frequencies, values = ops.fft_real(x, np.asarray(source.ordinates, dtype=float), method)
        fields = {f.name: getattr(source, f.name) for f in dataclasses.fields(Function)}
        fields.update(abscissae=frequencies, ordinates=values, parameter="FREQ")
        return ComplexFunction(**fields)
    if source.parameter != "FREQ":
        ctx.error("E-CALC-FONCTION", f"the inverse FFT needs NOM_PARA='FREQ', not "
                  f"'{source.parameter}'", path=path)
    instants, signal = ops.fft_complex(x, np.asarray(source.ordinates, dtype=np.complex128),
                                       method, occurrence.get("SYME", "OUI") == "OUI")
    return Function(
        parameter="INST", result=source.result, abscissae=instants, ordinates=signal,
        interpolation=source.interpolation, left=source.left, right=source.right)


_OPERATION = {"COMB": _comb, "COMB_C": _comb_c, "PUISSANCE": _puissance, "ENVELOPPE": _enveloppe,
              "EXTRACTION": _extraction, "INTEGRE": _integre, "DERIVE": _derive, "ABS": _abs,
              "SPEC_OSCI": _spec_osci, "FFT": _fft, "COMPOSE": _compose}


# ----------------------------------------------------------------------------- INFO_FONCTION


def cut(function: Function, a: float, b: float, precision: float, criterion: str
        ) -> Function:
    """The function restricted to [a, b] with f(a), f(b) as end points (§8.1)."""
    x = np.asarray(function.abscissae, dtype=np.float64)
    y = np.asarray(function.ordinates)

    def matches(bound: float) -> np.ndarray:
        limit = precision * bound if criterion == "RELATIF" else precision
        return np.flatnonzero(np.abs(x - bound) <= limit)

    hit_a = matches(a)
    i = int(hit_a[0]) + 1 if hit_a.size else int((x < a).sum())
    hit_b = matches(b)
    j = int(hit_b[0]) if hit_b.size else int((x < b).sum())
    xs = np.concatenate([[a], x[i:j], [b]])
    ys = np.concatenate([[ops.value_at(function, a)], y[i:j], [ops.value_at(function, b)]])
    result = dataclasses.replace(function, abscissae=xs, ordinates=ys, left="EXCLU",
                                 right="EXCLU")
    result.name = function.name
    return result


def _window(function: Function, occurrence: dict[str, Any]) -> tuple[Function, float, float]:
    x = function.abscissae
    start = float(occurrence.get("INST_INIT", x[0]))
    stop = float(occurrence.get("INST_FIN", x[-1]))
    precision = float(occurrence.get("PRECISION", 1e-6))
    criterion = str(occurrence.get("CRITERE", "RELATIF"))
    g = cut(function, start, float(x[-1]), precision, criterion)
    g = cut(g, float(g.abscissae[0]), stop, precision, criterion)
    return g, start, stop


@implements("INFO_FONCTION")
def info_fonction(args: dict[str, Any], ctx: RunContext) -> Table:
    """A table of numbers about functions: MAX, RMS, NORME or ECART_TYPE."""
    if args.get("RMS"):
        rows = []
        for number, occurrence in enumerate(args["RMS"], start=1):
            with _located(ctx, f"INFO_FONCTION / RMS[{number}]"):
                function = occurrence["FONCTION"]
                g, start, stop = _window(function, occurrence)
                squares = dataclasses.replace(g, ordinates=np.asarray(g.ordinates) ** 2)
                method = str(occurrence.get("METHODE", "TRAPEZE"))
                integral = ops.integrate(squares, method)[-1]
                value = math.sqrt(integral / (g.abscissae[-1] - g.abscissae[0]))
            rows.append({"FONCTION": function.name, "METHODE": method, "INST_INIT": start,
                         "INST_FIN": stop, "RMS": value})
        types = {"FONCTION": "K8", "METHODE": "K8", "INST_INIT": "R", "INST_FIN": "R",
                 "RMS": "R"}
        return Table(columns=list(types), types=types, rows=rows)
    if args.get("ECART_TYPE"):
        occurrence = args["ECART_TYPE"][0]
        with _located(ctx, "INFO_FONCTION / ECART_TYPE"):
            function = occurrence["FONCTION"]
            g, start, stop = _window(function, occurrence)
            method = str(occurrence.get("METHODE", "TRAPEZE"))
            length = g.abscissae[-1] - g.abscissae[0]
            mean = ops.integrate(g, method)[-1] / length
            centred = dataclasses.replace(g, ordinates=(np.asarray(g.ordinates) - mean) ** 2)
            deviation = math.sqrt(ops.integrate(centred, method)[-1] / length)
        types = {"FONCTION": "K8", "METHODE": "K8", "MOYENNE": "R", "ECART_TYPE": "R",
                 "INST_INIT": "R", "INST_FIN": "R"}
        return Table(columns=list(types), types=types, rows=[{
            "FONCTION": function.name, "METHODE": method, "MOYENNE": float(mean),
            "ECART_TYPE": deviation, "INST_INIT": start, "INST_FIN": stop}])
    if args.get("NORME"):
        nappe = args["NORME"][0]["FONCTION"]
        rows = []
        for member in nappe.members:
            x, y = np.asarray(member.abscissae), np.asarray(member.ordinates)
            value = math.sqrt(float(np.sum((y[1:] ** 2 + y[:-1] ** 2) / 2.0 * np.diff(x))))
            rows.append({"NORME": value, "FONCTION": nappe.name})
        return Table(columns=["NORME", "FONCTION"], types={"NORME": "R", "FONCTION": "K8"},
                     rows=rows)
    if args.get("MAX"):
        return _maxima(args["MAX"][0], ctx)
    ctx.error("E-NOT-SUPPORTED", "INFO_FONCTION: give MAX, RMS, NORME or ECART_TYPE")


def _maxima(occurrence: dict[str, Any], ctx: RunContext) -> Table:
    functions = list(as_tuple(occurrence["FONCTION"]))
    path = "INFO_FONCTION / MAX"
    first = functions[0]
    for other in functions[1:]:
        if (type(other) is not type(first) or other.parameter != first.parameter
                or other.result != first.result):
            ctx.error("E-CALC-FONCTION", f"{other.name} and {first.name} differ in kind, "
                      "NOM_PARA or NOM_RESU: MAX compares alike functions", path=path)
    bounds = [float(v) for v in as_tuple(occurrence.get("INTERVALLE"))]
    if len(bounds) % 2:
        ctx.error("E-CALC-FONCTION", "INTERVALLE takes pairs of bounds",
                  path=f"{path} / INTERVALLE")
    nappe = isinstance(first, Nappe)
    columns = ["FONCTION", "TYPE"]
    types = {"FONCTION": "K8", "TYPE": "K8"}
    if bounds:
        columns += ["INTERVALLE", f"{first.parameter}_MIN", f"{first.parameter}_MAX"]
        types.update({"INTERVALLE": "I", f"{first.parameter}_MIN": "R",
                      f"{first.parameter}_MAX": "R"})
    names = [first.parameter] + ([first.function_parameter] if nappe else []) + [first.result]
    columns += names
    types.update({n: "R" for n in names})
    rows = []
    for function in functions:
        intervals = list(zip(bounds[0::2], bounds[1::2], strict=True)) or [None]
        for number, interval in enumerate(intervals, start=1):
            if nappe:
                points = [(float(p), float(x), float(y)) for p, m in
                          zip(np.asarray(function.values).tolist(), function.members,
                              strict=True) for x, y in zip(m.abscissae, m.ordinates,
                                                           strict=True)]
            else:
                g = function
                if interval is not None:
                    with _located(ctx, path):
                        g = cut(function, interval[0], interval[1], 1e-6, "RELATIF")
                points = [(float(x), float(y)) for x, y in zip(g.abscissae, g.ordinates,
                                                               strict=True)]
            ordinates = [p[-1] for p in points]
            for kind, target in (("MINI", min(ordinates)), ("MAXI", max(ordinates))):
                chosen = sorted((p for p in points if p[-1] == target),
                                key=lambda p: (p[1], p[0]) if nappe else p[0])
                for point in chosen:
                    row: dict[str, Any] = {"FONCTION": function.name, "TYPE": kind}
                    if interval is not None:
                        row.update({"INTERVALLE": number, f"{first.parameter}_MIN": interval[0],
                                    f"{first.parameter}_MAX": interval[1]})
                    row.update(dict(zip(names, point, strict=True)))
                    rows.append(row)
    return Table(columns=columns, types=types, rows=rows)


# ----------------------------------------------------------------------------- DEFI_NAPPE


@implements("DEFI_NAPPE")
def defi_nappe(args: dict[str, Any], ctx: RunContext) -> Nappe:
    """A nappe: one function per parameter value."""
    values = np.asarray(as_tuple(args["PARA"]), dtype=np.float64)
    if "FONCTION" in args:
        members = [dataclasses.replace(f) for f in as_tuple(args["FONCTION"])]
    else:
        members = []
        for number, occurrence in enumerate(args["DEFI_FONCTION"], start=1):
            pairs = np.asarray(as_tuple(occurrence["VALE"]), dtype=np.float64)
            if pairs.size % 2:
                ctx.error("E-FUNCTION-TABLE", f"VALE holds {pairs.size} numbers: pairs are "
                          "needed", path=f"DEFI_NAPPE / DEFI_FONCTION[{number}] / VALE")
            members.append(Function(
                parameter=str(args.get("NOM_PARA_FONC", "TOUTPARA")),
                result=str(args.get("NOM_RESU", "TOUTRESU")),
                abscissae=pairs[0::2].copy(), ordinates=pairs[1::2].copy(),
                interpolation=normalise_interpolation(occurrence.get("INTERPOL", "LIN")),
                left=str(occurrence.get("PROL_GAUCHE", "EXCLU")),
                right=str(occurrence.get("PROL_DROITE", "EXCLU"))))
    if len(members) != values.size:
        ctx.error("E-FUNCTION-TABLE", f"PARA gives {values.size} values for {len(members)} "
                  "functions", path="DEFI_NAPPE / PARA")
    if (np.diff(values) <= 0).any():
        ctx.error("E-FUNCTION-TABLE", "PARA must be strictly increasing",
                  path="DEFI_NAPPE / PARA")
    for member in members:
        member.name = ""
    function_parameter = str(args.get("NOM_PARA_FONC", members[0].parameter))
    return Nappe(parameter=str(args["NOM_PARA"]), function_parameter=function_parameter,
                 result=str(args.get("NOM_RESU", "TOUTRESU")), values=values, members=members,
                 interpolation=normalise_interpolation(args.get("INTERPOL", "LIN")),
                 left=str(args.get("PROL_GAUCHE", "EXCLU")),
                 right=str(args.get("PROL_DROITE", "EXCLU")))


# ----------------------------------------------------------------------------- LIRE_FONCTION


def read_blocks(text: str, separator: str | None) -> list[list[list[float]]]:
    """Blocks of numeric rows (§11): a blank or non-numeric line closes a block."""
    blocks: list[list[list[float]]] = []
    current: list[list[float]] = []
    for line in text.splitlines():
        fields = line.split(separator) if separator else line.split()
        fields = [f for f in fields if f.strip()]
        try:
            row = [float(f) for f in fields] if fields else None
        except ValueError:
            row = None
        if row is None:
            if current:
                blocks.append(current)
                current = []
            continue
        current.append(row)
    if current:
        blocks.append(current)
    return blocks


@implements("LIRE_FONCTION")
def lire_fonction(args: dict[str, Any], ctx: RunContext) -> Function:
    """A function read from two columns of a free-format text file."""
    unit = int(args["UNITE"])
    path = ctx.unit_path(unit, "text file")
    try:
        text = read_bounded(path, MESH_LIMIT).decode("utf-8", errors="replace")
    except OSError as error:
        ctx.error("E-IO", f"cannot read {path}: {error}")
    separator = args.get("SEPAR")
    blocks = read_blocks(text, None if separator in (None, "None", " ") else str(separator))
    for number, block in enumerate(blocks, start=1):
        widths = {len(r) for r in block}
        if len(widths) > 1:
            ctx.error("E-LIRE-FONCTION", f"{path.name}: block {number} mixes rows of "
                      f"{min(widths)} and {max(widths)} numbers",
                      hint="every row of a block must have the same number of columns",
                      path="LIRE_FONCTION / UNITE")

    def column(keyword: str) -> np.ndarray:
        block_number, column_number = (int(v) for v in args[keyword])
        if not 1 <= block_number <= len(blocks):
            ctx.error("E-LIRE-FONCTION", f"{path.name} holds {len(blocks)} block(s) of "
                      f"numbers; {keyword} asks for block {block_number}",
                      path=f"LIRE_FONCTION / {keyword}")
        block = blocks[block_number - 1]
        if not 1 <= column_number <= len(block[0]):
            ctx.error("E-LIRE-FONCTION", f"block {block_number} of {path.name} has "
                      f"{len(block[0])} columns; {keyword} asks for column {column_number}",
                      path=f"LIRE_FONCTION / {keyword}")
        return np.asarray([r[column_number - 1] for r in block], dtype=np.float64)

    x, y = column("INDIC_PARA"), column("INDIC_RESU")
    if x.size != y.size:
        ctx.error("E-LIRE-FONCTION", f"{x.size} abscissae but {y.size} ordinates",
                  path="LIRE_FONCTION / INDIC_RESU")
    if args.get("VERIF", "CROISSANT") == "CROISSANT" and (np.diff(x) <= 0).any():
        k = int(np.argmax(np.diff(x) <= 0))
        ctx.error("E-LIRE-FONCTION", f"{path.name}: the abscissae must increase, but "
                  f"{x[k + 1]:.10g} follows {x[k]:.10g} (row {k + 2})",
                  path="LIRE_FONCTION / INDIC_PARA")
    return Function(parameter=str(args["NOM_PARA"]), result=str(args.get("NOM_RESU",
                                                                         "TOUTRESU")),
                    abscissae=x, ordinates=y,
                    interpolation=normalise_interpolation(args.get("INTERPOL", "LIN")),
                    left=str(args.get("PROL_GAUCHE", "EXCLU")),
                    right=str(args.get("PROL_DROITE", "EXCLU")))


# ----------------------------------------------------------------------------- DEFI_LIST_ENTI


def _orders_in_interval(args: dict[str, Any], ctx: RunContext) -> IntegerList:
    result = args["RESULTAT"]
    parameter = str(args["PARAMETRE"])
    if "INTERV_R" in args:
        intervals = [tuple(float(v) for v in args["INTERV_R"])]
        where = "DEFI_LIST_ENTI / INTERV_R"
    else:  # the 2015 form: several intervals, an order in any of them (reference dliext)
        intervals = [tuple(float(v) for v in o["VALE"]) for o in args["INTERVALLE"]]
        where = "DEFI_LIST_ENTI / INTERVALLE"
    if isinstance(result, ModalBasis) and parameter == "FREQ":
        values = np.asarray(result.frequencies, dtype=np.float64)
        orders = np.arange(1, values.size + 1)
    elif isinstance(result, PhysicalTransient) and parameter == "INST":
        values = np.asarray(result.instants, dtype=np.float64)
        orders = result.order_numbers
    else:
        ctx.error("E-LIST-EMPTY", f"{result.name} has no access parameter '{parameter}'",
                  hint="INST for a transient, FREQ for modes",
                  path="DEFI_LIST_ENTI / PARAMETRE")
    inside = np.zeros(values.shape, dtype=bool)
    for low, high in intervals:
        inside |= (values >= low) & (values <= high)
    chosen = np.unique(orders[inside])
    if chosen.size == 0:
        spans = ", ".join(f"[{low:.10g}, {high:.10g}]" for low, high in intervals)
        ctx.error("E-LIST-EMPTY", f"no order of {result.name} has {parameter} in {spans}",
                  path=where)
    return IntegerList(values=chosen.astype(np.int64))



#: integers in a DEFI_LIST_ENTI (a list of Python ints: about 36 bytes each while built)
MAX_LIST_ENTI = 10_000_000


@implements("DEFI_LIST_ENTI")
def defi_list_enti(args: dict[str, Any], ctx: RunContext) -> IntegerList:
    """A strictly increasing list of integers (VALE, or DEBUT + INTERVALLE), or the order
    numbers of a result whose INST / FREQ lies in INTERV_R (OPERATION='NUME_ORDRE')."""
    if args.get("OPERATION") == "NUME_ORDRE":
        return _orders_in_interval(args, ctx)
    if "VALE" in args:
        values = [int(v) for v in as_tuple(args["VALE"])]
    elif "DEBUT" in args:
        values = [int(args["DEBUT"])]
        for number, interval in enumerate(args.get("INTERVALLE") or [], start=1):
            path = f"DEFI_LIST_ENTI / INTERVALLE[{number}]"
            start, end = values[-1], int(interval["JUSQU_A"])
            if end <= start:
                ctx.error("E-LIST-ORDER", f"JUSQU_A={end} must exceed {start}", path=path)
            if "PAS" in interval:
                step = int(interval["PAS"])
                if step <= 0 or (end - start) % step:
                    ctx.error("E-LIST-STEP", f"PAS={step} does not divide [{start}, {end}]",
                              path=f"{path} / PAS")
            else:
                count = int(interval["NOMBRE"])
                if count <= 0 or (end - start) % count:
                    ctx.error("E-LIST-STEP", f"NOMBRE={count} does not divide [{start}, "
                              f"{end}]", path=f"{path} / NOMBRE")
                step = (end - start) // count
            if len(values) + (end - start) // step > MAX_LIST_ENTI:
                ctx.error("E-LIST-STEP", f"DEFI_LIST_ENTI would hold {(end - start) // step:,} "
                          f"values in interval {number}; at most {MAX_LIST_ENTI:,} are allowed",
                          hint="check PAS / NOMBRE against JUSQU_A", path=path)
            values += list(range(start + step, end + 1, step))
    else:
        ctx.error("E-LIST-EMPTY", "DEFI_LIST_ENTI needs VALE or DEBUT + INTERVALLE")
    if any(b <= a for a, b in zip(values, values[1:], strict=False)):
        ctx.error("E-LIST-ORDER", "DEFI_LIST_ENTI: the values must be strictly increasing")
    return IntegerList(values=np.asarray(values, dtype=np.int64))
