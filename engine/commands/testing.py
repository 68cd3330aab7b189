"""TEST_RESU and TEST_FONCTION: extract one value, compare it with expected values.

Each factor-keyword occurrence gives one extracted value and one to three comparisons
(``ressort.base.outcomes.TestOutcome``), per /spec/test_resu.md:

- ``VALE_CALC`` (or ``_I``/``_C``): non-regression, labelled ``NON_REGRESSION``,
  tolerance ``TOLE_MACHINE`` (first value, default 1e-6);
- ``REFERENCE`` + ``VALE_REFE``: a second, separate comparison, tolerance ``PRECISION``
  (default 1e-3).

Only the modern form arrives here: the pre-2012 ``VALE`` (+ ``PRECISION``) is rewritten
into it, with the same single comparison, by the dialect rules (engine/dialects).

``CRITERE`` (first value, default ``RELATIF``) applies to all comparisons of the
occurrence: relative ``|x - ref| <= eps*|ref|`` (against 0 only x = 0 passes), absolute
``|x - ref| <= eps``. Several expected values: the nearest one is compared (as the
reference code does). The second values of ``TOLE_MACHINE``/``CRITERE`` (default
relative 1e-6) select an instant (``INST``) or a frequency (``FREQ``).

Extraction has one function per concept type (``extract_*``), each reading the concept
through a small protocol, so the same functions can later read a store-backed view.
"""

from __future__ import annotations

import cmath
import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import field
from typing import Any

import numpy as np

from ressort.base.concepts import (
    ComplexFunction,
    DofNumbering,
    Formula,
    Function,
    GeneralizedVector,
    ModalBasis,
    Nappe,
    NodalField,
)
from ressort.base.diagnostics import DeckError
from ressort.base.outcomes import TestOutcome
from ressort.base.records import record
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.functions import did_you_mean
from ressort.commands.selection import as_tuple
from ressort.functions.evaluate import FunctionDomainError
from ressort.store.views import read_back

DEFAULT_TOLE_MACHINE = 1e-6
DEFAULT_PRECISION = 1e-3
DEFAULT_MATCH_TOLERANCE = 1e-6
ZERO_CALC = 1e-16  # below this |VALE_CALC|, ORDRE_GRANDEUR gives the scale of the test
DBL_EPSILON = 2.220446049250313e-16  # |VALE_CALC| at most this: skipped (2014+, no scale)
TYPE_TESTS = ("SOMM_ABS", "SOMM", "MAX", "MIN")


@record
class Extracted:
    """The value taken from a concept and a description of where it came from."""

    value: float | int | complex
    where: dict[str, Any] = field(default_factory=dict)

    def describe(self) -> str:
        """``DYNATRAN NUME_ORDRE=1 INST=0.13 DEPL NO1 DX``: names bare, selectors keyed."""
        bare = ("RESULTAT", "CHAM_GD", "RESU_GENE", "FONCTION", "NOM_CHAM", "NOEUD", "NOM_CMP",
                "PARA")
        return " ".join(str(value) if key in bare else f"{key}={_short(value)}"
                        for key, value in self.where.items())


@record
class Expectation:
    """One comparison to make: label, expected value(s), tolerance, criterion."""

    reference: str
    values: tuple[Any, ...]
    tolerance: float
    criterion: str
    keyword_path: str = ""  # e.g. "TEST_RESU / RESU[1] / VALE_CALC": where it is written
    skipped: bool = False  # a zero VALE_CALC the deck's version does not compare


@record
class Matching:
    """How to recognise an instant (or a frequency) among the stored ones."""

    tolerance: float = DEFAULT_MATCH_TOLERANCE
    criterion: str = "RELATIF"


# ----------------------------------------------------------------------------- commands


@implements("TEST_RESU")
def run_test_resu(args: dict[str, Any], ctx: RunContext) -> None:
    """Compare values of results, fields and generalized results with expected ones."""
    for keyword in ("CHAM_ELEM", "CARTE", "OBJET", "MAILLAGE"):
        if args.get(keyword):
            ctx.error("E-NOT-SUPPORTED", f"TEST_RESU / {keyword} is not supported by Ressort",
                      hint="Ressort tests RESU, CHAM_NO and GENE values",
                      path=f"TEST_RESU / {keyword}")
    extractors: dict[str, Callable[[dict[str, Any], RunContext, str, Matching], Extracted]] = {
        "RESU": extract_resu,
        "CHAM_NO": extract_cham_no,
        "GENE": extract_gene,
    }
    count = 0
    for keyword, extractor in extractors.items():
        for number, occurrence in enumerate(args.get(keyword) or [], start=1):
            path = f"TEST_RESU / {keyword}[{number}]"
            expectations, matching = read_expectations(occurrence, ctx, path)
            extracted = extractor(occurrence, ctx, path, matching)
            record_comparisons(ctx, "TEST_RESU", extracted, expectations, occurrence)
            count += 1
    if count == 0:
        ctx.error("E-TEST-EMPTY", "TEST_RESU has nothing to test",
                  hint="give RESU=_F(...), CHAM_NO=_F(...) or GENE=_F(...)")


@implements("TEST_FONCTION")
def run_test_fonction(args: dict[str, Any], ctx: RunContext) -> None:
    """Compare values of functions and formulas at given parameters."""
    if args.get("ATTRIBUT") or args.get("TABL_INTSP"):
        ctx.error("E-NOT-SUPPORTED", "TEST_FONCTION tests VALEUR only in Ressort",
                  path="TEST_FONCTION")
    occurrences = args.get("VALEUR") or []
    if not occurrences:
        ctx.error("E-TEST-EMPTY", "TEST_FONCTION has nothing to test",
                  hint="give VALEUR=_F(FONCTION=..., VALE_PARA=..., VALE_CALC=...)")
    for number, occurrence in enumerate(occurrences, start=1):
        path = f"TEST_FONCTION / VALEUR[{number}]"
        expectations, _ = read_expectations(occurrence, ctx, path)
        extracted = extract_function_value(occurrence, ctx, path)
        record_comparisons(ctx, "TEST_FONCTION", extracted, expectations, occurrence)


# ----------------------------------------------------------------------------- expectations


def read_expectations(occurrence: dict[str, Any], ctx: RunContext,
                      path: str) -> tuple[list[Expectation], Matching]:
    """The comparisons an occurrence asks for, and how to match instants."""
    tole_machine = _floats(occurrence.get("TOLE_MACHINE"))
    precision = _floats(occurrence.get("PRECISION"))
    criteria = as_tuple(occurrence.get("CRITERE"))
    criterion = str(criteria[0]) if criteria else "RELATIF"
    reference = occurrence.get("REFERENCE")
    expectations: list[Expectation] = []

    calc_keyword, calc = _expected_values(occurrence, "VALE_CALC", ctx, path)
    if calc is not None:
        tolerance = tole_machine[0] if tole_machine else DEFAULT_TOLE_MACHINE
        test_criterion = criterion
        scale = occurrence.get("ORDRE_GRANDEUR")
        if scale is not None and all(abs(v) < ZERO_CALC for v in calc):
            tolerance, test_criterion = tolerance * float(scale), "ABSOLU"
        skipped = (scale is None and occurrence.get("VALE_CALC_ZERO") == "SKIP"
                   and all(abs(v) <= DBL_EPSILON for v in calc))
        expectations.append(Expectation("NON_REGRESSION", calc, tolerance, test_criterion,
                                        f"{path} / {calc_keyword}", skipped=skipped))

    refe_keyword, refe = _expected_values(occurrence, "VALE_REFE", ctx, path)
    if refe is not None:
        expectations.append(Expectation(str(reference or "NON_DEFINI"), refe,
                                        precision[0] if precision else DEFAULT_PRECISION,
                                        criterion, f"{path} / {refe_keyword}"))
    elif reference is not None and calc is not None:
        ctx.error("E-TEST-EXPECTED", f"REFERENCE='{reference}' needs VALE_REFE (the "
                  "independent reference value)", path=path)

    if not expectations:
        ctx.error("E-TEST-EXPECTED", "no expected value to compare with", path=path,
                  hint="give VALE_CALC=... (and REFERENCE=..., VALE_REFE=... for a reference "
                       "value)")
    for expectation in expectations:
        if expectation.criterion not in ("RELATIF", "ABSOLU"):
            ctx.error("E-TEST-EXPECTED", f"CRITERE='{expectation.criterion}' is not RELATIF "
                      "or ABSOLU", path=path)
        if not expectation.tolerance >= 0:
            ctx.error("E-TEST-EXPECTED", f"the tolerance {expectation.tolerance} must be "
                      "positive", path=path)

    matching = Matching()
    if len(tole_machine) >= 2:
        matching.tolerance = tole_machine[1]
    if len(criteria) >= 2:
        matching.criterion = str(criteria[1])
    return expectations, matching


def _expected_values(occurrence: dict[str, Any], stem: str, ctx: RunContext,
                     path: str) -> tuple[str, tuple[Any, ...] | None]:
    """The keyword ``stem``, ``stem_I`` or ``stem_C`` (first present) and its values, as
    numbers (``(stem, None)`` when none is given)."""
    for suffix, convert in (("", float), ("_I", int), ("_C", _complex)):
        keyword = stem + suffix
        if keyword in occurrence and occurrence[keyword] is not None:
            raw = occurrence[keyword]
            items = (raw,) if suffix == "_C" and _is_complex_literal(raw) else as_tuple(raw)
            try:
                values = tuple(convert(item) for item in items)
            except (TypeError, ValueError):
                ctx.error("E-TEST-EXPECTED", f"{keyword}={raw!r} is not a valid value",
                          path=f"{path} / {keyword}")
            if not values:
                ctx.error("E-TEST-EXPECTED", f"{keyword} is empty", path=f"{path} / {keyword}")
            return keyword, values
    return stem, None


def _is_complex_literal(value: Any) -> bool:
    return isinstance(value, (tuple, list)) and bool(value) and isinstance(value[0], str)


def _complex(value: Any) -> complex:
    """A complex given as a number or as ('RI', re, im) / ('MP', modulus, degrees)."""
    if isinstance(value, (tuple, list)):
        form, a, b = value
        if form == "RI":
            return complex(float(a), float(b))
        if form == "MP":
            return cmath.rect(float(a), math.radians(float(b)))
        raise ValueError(form)
    return complex(value)


# ----------------------------------------------------------------------------- comparison


def compare(value: Any, expected_values: Sequence[Any], tolerance: float, criterion: str,
            absolute_value: bool = False) -> tuple[Any, Any, float, bool]:
    """(value, expected, error, ok) against the nearest expected value.

    ``error`` is relative (a fraction) for RELATIF, absolute for ABSOLU; a relative
    error against 0 is 0 when the value is 0 too, infinite otherwise.
    """
    if absolute_value:
        value = abs(value)
        expected_values = [abs(e) if isinstance(e, complex) else e for e in expected_values]
    expected = min(expected_values, key=lambda e: _distance(value, e))
    gap = _distance(value, expected)
    if criterion == "RELATIF":
        scale = abs(expected)
        ok = gap <= tolerance * scale
        if scale > 0:
            error = gap / scale
        else:
            error = 0.0 if gap == 0 else math.inf
    else:
        ok = gap <= tolerance
        error = gap
    return value, expected, float(error), bool(ok)


def _distance(a: Any, b: Any) -> float:
    gap = abs(a - b)
    return math.inf if math.isnan(gap) else float(gap)


def record_comparisons(ctx: RunContext, command: str, extracted: Extracted,
                       expectations: list[Expectation], occurrence: dict[str, Any]) -> None:
    """One TestOutcome per expectation, kept in the context and in the store."""
    legend = str(occurrence.get("LEGENDE") or "")
    absolute_value = occurrence.get("VALE_ABS", "NON") == "OUI"
    for expectation in expectations:
        value, expected, error, ok = compare(extracted.value, expectation.values,
                                             expectation.tolerance, expectation.criterion,
                                             absolute_value)
        if math.isnan(_magnitude(value)):
            ok, error = False, math.nan
        if expectation.skipped:
            ok = True
        outcome = TestOutcome(
            span=ctx.current_span, command=command, what=extracted.describe(),
            extracted=dict(extracted.where), reference=expectation.reference, legend=legend,
            value=_plain(value), expected=_plain(expected), error=error,
            tolerance=expectation.tolerance, criterion=expectation.criterion, ok=ok,
            expected_span=ctx.call.keyword_spans.get(expectation.keyword_path),
            expected_keyword=expectation.keyword_path.rsplit(" / ", 1)[-1] or None,
            skipped=expectation.skipped,
        )
        ctx.tests.append(outcome)
        ctx.store.add_test(outcome)


def _magnitude(value: Any) -> float:
    return float(abs(value))


def _plain(value: Any) -> float | int | complex:
    if isinstance(value, (bool, np.bool_)):
        return int(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, complex):
        return value
    return float(value)


# ----------------------------------------------------------------------------- RESU


def extract_resu(occurrence: dict[str, Any], ctx: RunContext, path: str,
                 matching: Matching) -> Extracted:
    """RESU=_F(RESULTAT=...): dispatch on the result's type."""
    result = read_back(occurrence.get("RESULTAT"), ctx.store)
    type_name = getattr(result, "type_name", type(result).__name__)
    if isinstance(result, ModalBasis) or type_name == "mode_meca":
        return extract_modes(result, occurrence, ctx, path, matching)
    if type_name == "dyna_harmo":
        return _harmonic(result, occurrence, ctx, path, "RESULTAT")
    if type_name == "tran_gene":
        ctx.error("E-TEST-RESULT", "a tran_gene is tested with GENE=_F(RESU_GENE=...)",
                  path=f"{path} / RESULTAT")
    if hasattr(result, "instants") and hasattr(result, "field"):
        return extract_transient(result, occurrence, ctx, path, matching)
    ctx.error("E-TEST-RESULT", f"TEST_RESU cannot read a result of type {type_name}",
              hint="RESU tests mode_meca and dyna_trans results", path=f"{path} / RESULTAT")


def _harmonic(result: Any, occurrence: dict[str, Any], ctx: RunContext, path: str,
              keyword: str) -> Extracted:
    """A dyna_harmo or harm_gene: a complex value at a frequency."""
    from ressort.commands.harmonic_results import harmonic_value

    value, where = harmonic_value(result, occurrence, ctx, path)
    return Extracted(value, {keyword: _name(result), **where})


def extract_modes(basis: ModalBasis, occurrence: dict[str, Any], ctx: RunContext, path: str,
                  matching: Matching) -> Extracted:
    """A mode_meca: a parameter (FREQ, MASS_GENE…) or a mode shape component."""
    where: dict[str, Any] = {"RESULTAT": _name(basis)}
    mode = _select_mode(basis, occurrence, ctx, path, matching, where)
    if "PARA" in occurrence:
        parameter = str(occurrence["PARA"])
        where["PARA"] = parameter
        available = (*basis.parameter_names(), "NUME_MODE")
        if parameter == "NUME_MODE" and "NUME_MODE" not in basis.extra:
            return Extracted(mode, where)
        if parameter not in available:
            ctx.error("E-TEST-PARA", f"a mode_meca has no parameter '{parameter}' in Ressort",
                      hint=did_you_mean(parameter, list(available))
                      or f"available: {', '.join(available)}", path=f"{path} / PARA")
        return Extracted(basis.parameter(parameter, mode), where)
    field_name = _field_name(occurrence, ctx, path)
    where["NOM_CHAM"] = field_name
    if field_name != "DEPL":
        ctx.error("E-TEST-FIELD", f"a mode_meca holds the field DEPL (mode shapes), not "
                  f"'{field_name}'", path=f"{path} / NOM_CHAM")
    return Extracted(_dof_value(basis.shapes[:, mode - 1], basis.numbering, occurrence, ctx,
                                path, where), where)


def _select_mode(basis: ModalBasis, occurrence: dict[str, Any], ctx: RunContext, path: str,
                 matching: Matching, where: dict[str, Any]) -> int:
    count = basis.n_modes
    for keyword in ("NUME_ORDRE", "NUME_MODE"):
        if keyword in occurrence:
            number = int(occurrence[keyword])
            if not 1 <= number <= count:
                ctx.error("E-TEST-ORDER", f"{keyword}={number} does not exist: "
                          f"{_name(basis)} holds modes 1 to {count}",
                          path=f"{path} / {keyword}")
            where[keyword] = number
            return number
    if "FREQ" in occurrence:
        wanted = float(occurrence["FREQ"])
        index = match_value(np.asarray(basis.frequencies), wanted, matching, ctx,
                            f"{path} / FREQ", "frequency", "mode")
        where["FREQ"] = wanted
        where["NUME_MODE"] = index + 1
        return index + 1
    ctx.error("E-TEST-ORDER", "say which mode to test: NUME_ORDRE, NUME_MODE or FREQ",
              path=path)


def extract_transient(result: Any, occurrence: dict[str, Any], ctx: RunContext, path: str,
                      matching: Matching) -> Extracted:
    """A dyna_trans (physical transient): a field component or a parameter at an instant.

    Protocol: ``instants`` (array), ``field(nom_cham) -> (n_instants, ndof)``,
    ``numbering`` (DofNumbering), optional ``parameters`` (name → array per instant).
    """
    instants = np.asarray(result.instants, dtype=np.float64)
    where: dict[str, Any] = {"RESULTAT": _name(result)}
    index = _select_instant(instants, occurrence, ctx, path, matching, where, _name(result),
                            getattr(result, "order_numbers", None))
    if float(instants[index]) in set(getattr(result, "outside", ()) or ()):
        ctx.error("E-TEST-OUTSIDE", f"instant {float(instants[index])!r} of {_name(result)} "
                  "lies outside the computed transient: REST_GENE_PHYS restored the nearest "
                  "end there (W-REST-INST-OUTSIDE), which is no value to test",
                  hint="test an instant inside the transient, or compute it further",
                  path=f"{path} / INST")
    if "PARA" in occurrence:
        parameter = str(occurrence["PARA"])
        where["PARA"] = parameter
        if parameter == "INST":
            return Extracted(float(instants[index]), where)
        parameters = getattr(result, "parameters", None) or {}
        if parameter not in parameters:
            known = ["INST", *parameters]
            ctx.error("E-TEST-PARA", f"{_name(result)} has no parameter '{parameter}'",
                      hint=did_you_mean(parameter, known) or f"available: {', '.join(known)}",
                      path=f"{path} / PARA")
        return Extracted(_plain(np.asarray(parameters[parameter])[index]), where)
    field_name = _field_name(occurrence, ctx, path)
    where["NOM_CHAM"] = field_name
    cell_fields = getattr(result, "elno", None) or {}
    if field_name in cell_fields:
        return Extracted(_cell_node_value(cell_fields[field_name], index, result, occurrence,
                                          ctx, path, where), where)
    try:
        values = np.asarray(result.field(field_name))
    except (KeyError, ValueError, LookupError):
        known = [str(k) for k in (getattr(result, "field_names", None)
                                  or getattr(result, "fields", None) or [])]
        ctx.error("E-TEST-FIELD", f"{_name(result)} holds no field '{field_name}'",
                  hint=(did_you_mean(field_name, known) or f"available: {', '.join(known)}")
                  if known else "REST_GENE_PHYS(NOM_CHAM=...) chooses the fields restituted",
                  path=f"{path} / NOM_CHAM")
    return Extracted(_dof_value(values[index], result.numbering, occurrence, ctx, path, where),
                     where)


def _cell_node_value(cell_field: Any, row: int, result: Any, occurrence: dict[str, Any],
                     ctx: RunContext, path: str, where: dict[str, Any]) -> float:
    """An ELNO value: component NOM_CMP at node NOEUD of cell MAILLE (longtail §13.3)."""
    mesh = result.numbering.model.mesh
    cells = as_tuple(occurrence.get("MAILLE"))
    if len(cells) != 1:
        ctx.error("E-TEST-CMP", "an ELNO field is tested at one cell (MAILLE) and one of its "
                  "nodes (NOEUD)", path=f"{path} / MAILLE")
    cell_name = str(cells[0])
    if cell_name not in mesh.cell_names:
        ctx.error("E-TEST-CMP", f"cell '{cell_name}' does not exist",
                  hint=did_you_mean(cell_name, list(mesh.cell_names)) or None,
                  path=f"{path} / MAILLE")
    cell = mesh.cell_index(cell_name)
    node = _single_node(occurrence, mesh, ctx, path)
    component = str(occurrence.get("NOM_CMP", ""))
    where.update({"MAILLE": cell_name, "NOEUD": mesh.node_names[node], "NOM_CMP": component})
    positions = np.flatnonzero(np.asarray(cell_field.cells) == cell)
    connectivity = list(mesh.cell_nodes[cell])
    if positions.size == 0 or node not in connectivity:
        ctx.error("E-TEST-CMP", f"the field has no value at node {mesh.node_names[node]} of "
                  f"cell {cell_name}", path=f"{path} / NOEUD")
    if component not in cell_field.components:
        ctx.error("E-TEST-CMP", f"the field has no component {component}",
                  hint=f"components: {', '.join(cell_field.components)}",
                  path=f"{path} / NOM_CMP")
    values = np.asarray(cell_field.values)
    return float(values[row, int(positions[0]), connectivity.index(node),
                        cell_field.components.index(component)])


def _select_instant(instants: np.ndarray, occurrence: dict[str, Any], ctx: RunContext,
                    path: str, matching: Matching, where: dict[str, Any], name: str,
                    orders: np.ndarray | None = None) -> int:
    """0-based row of the order asked for by NUME_ORDRE or INST.

    ``orders`` are the result's own order numbers (a tran_gene stores the step number of
    each archived instant); without them the orders are 1, 2, … (a restituted result).
    """
    count = instants.size
    numbers = np.arange(1, count + 1) if orders is None else np.asarray(orders, dtype=np.int64)
    if "NUME_ORDRE" in occurrence:
        number = int(occurrence["NUME_ORDRE"])
        rows = np.flatnonzero(numbers == number)
        if rows.size == 0:
            shown = f"{int(numbers[0])} to {int(numbers[-1])}" if count else "none"
            ctx.error("E-TEST-ORDER", f"NUME_ORDRE={number} does not exist: {name} holds "
                      f"orders {shown}", path=f"{path} / NUME_ORDRE")
        where["NUME_ORDRE"] = number
        where["INST"] = float(instants[rows[0]])
        return int(rows[0])
    if "INST" in occurrence:
        wanted = float(occurrence["INST"])
        index = match_value(instants, wanted, matching, ctx, f"{path} / INST", "instant",
                            "order")
        where["INST"] = wanted
        where["NUME_ORDRE"] = int(numbers[index])
        return index
    for keyword in ("FREQ", "NUME_MODE", "NOEUD_CMP", "NOM_CAS", "ANGL"):
        if keyword in occurrence:
            ctx.error("E-TEST-ORDER", f"{keyword} does not select an order of a transient "
                      "result", hint="use NUME_ORDRE or INST", path=f"{path} / {keyword}")
    ctx.error("E-TEST-ORDER", "say which order to test: NUME_ORDRE or INST", path=path)


def match_value(stored: np.ndarray, wanted: float, matching: Matching, ctx: RunContext,
                path: str, what: str = "instant", order: str = "order") -> int:
    """The one stored value matching ``wanted`` within the matching tolerance."""
    if stored.size == 0:
        ctx.error("E-TEST-ORDER", f"the result holds no {what}", path=path)
    gaps = np.abs(stored - wanted)
    if matching.criterion == "RELATIF":
        limit = matching.tolerance * abs(wanted)
    else:
        limit = matching.tolerance
    hits = np.flatnonzero(gaps <= limit)
    if hits.size == 1:
        return int(hits[0])
    nearest = np.argsort(gaps, kind="stable")[:3]
    listing = ", ".join(f"{stored[i]:.10g} ({order} {i + 1})" for i in sorted(nearest))
    rule = (f"a relative {matching.tolerance:g}" if matching.criterion == "RELATIF"
            else f"an absolute {matching.tolerance:g}")
    if hits.size == 0:
        ctx.error("E-TEST-ORDER", f"no stored {what} matches {wanted:.10g} within {rule}",
                  hint=f"nearest stored {what}s: {listing}; the second value of TOLE_MACHINE "
                       "and CRITERE sets the matching tolerance", path=path)
    ctx.error("E-TEST-ORDER", f"{hits.size} stored {what}s match {wanted:.10g} within {rule}",
              hint=f"candidates: {listing}; narrow the tolerance with the second value of "
                   "TOLE_MACHINE, or use NUME_ORDRE", path=path)


# ----------------------------------------------------------------------------- CHAM_NO


def extract_cham_no(occurrence: dict[str, Any], ctx: RunContext, path: str,
                    matching: Matching) -> Extracted:
    """CHAM_NO=_F(CHAM_GD=<cham_no>, NOEUD|GROUP_NO + NOM_CMP | TYPE_TEST)."""
    del matching
    nodal = read_back(occurrence.get("CHAM_GD"), ctx.store)
    if not isinstance(nodal, NodalField):
        ctx.error("E-TEST-RESULT", f"CHAM_GD must be a nodal field (cham_no), not "
                  f"{getattr(nodal, 'type_name', type(nodal).__name__)}",
                  path=f"{path} / CHAM_GD")
    return extract_nodal_field(nodal, occurrence, ctx, path)


def extract_nodal_field(nodal: NodalField, occurrence: dict[str, Any], ctx: RunContext,
                        path: str) -> Extracted:
    where: dict[str, Any] = {"CHAM_GD": _name(nodal)}
    value = _dof_value(np.asarray(nodal.values), nodal.numbering, occurrence, ctx, path, where)
    return Extracted(value, where)


# ----------------------------------------------------------------------------- GENE


def extract_gene(occurrence: dict[str, Any], ctx: RunContext, path: str,
                 matching: Matching) -> Extracted:
    """GENE=_F(RESU_GENE=<vect_asse_gene | tran_gene>, NUME_CMP_GENE=, ...)."""
    source = read_back(occurrence.get("RESU_GENE"), ctx.store)
    type_name = getattr(source, "type_name", type(source).__name__)
    if isinstance(source, GeneralizedVector) or type_name == "vect_asse_gene":
        return extract_generalized_vector(source, occurrence, ctx, path)
    if type_name == "harm_gene":
        return _harmonic(source, occurrence, ctx, path, "RESU_GENE")
    if type_name == "tran_gene" or hasattr(source, "generalized"):
        return extract_generalized_transient(source, occurrence, ctx, path, matching)
    ctx.error("E-TEST-RESULT", f"TEST_RESU / GENE cannot read a {type_name}",
              hint="GENE tests vect_asse_gene and tran_gene concepts",
              path=f"{path} / RESU_GENE")


def _component_number(occurrence: dict[str, Any], size: int, ctx: RunContext, path: str,
                      name: str) -> int:
    if "NUME_CMP_GENE" not in occurrence:
        ctx.error("E-TEST-GENE", "NUME_CMP_GENE (the generalized coordinate, from 1) is "
                  "needed", path=path)
    number = int(occurrence["NUME_CMP_GENE"])
    if not 1 <= number <= size:
        ctx.error("E-TEST-GENE", f"NUME_CMP_GENE={number} does not exist: {name} has "
                  f"generalized coordinates 1 to {size}", path=f"{path} / NUME_CMP_GENE")
    return number


def extract_generalized_vector(vector: GeneralizedVector, occurrence: dict[str, Any],
                               ctx: RunContext, path: str) -> Extracted:
    values = np.asarray(vector.values)
    number = _component_number(occurrence, values.size, ctx, path, _name(vector))
    where = {"RESU_GENE": _name(vector), "NUME_CMP_GENE": number}
    return Extracted(_plain(values[number - 1]), where)


def extract_generalized_transient(result: Any, occurrence: dict[str, Any], ctx: RunContext,
                                  path: str, matching: Matching) -> Extracted:
    """A tran_gene. Protocol: ``instants``, ``generalized(nom_cham) -> (n_inst, n_modes)``.

    NUME_ORDRE=n is the n-th archived instant (the initial one is the first), not the
    stored order (step) number: the reference's TEST_RESU reads a tran_gene by rank
    (longtail_commands.md trap T5), whereas RECU_FONCTION and REST_GENE_PHYS take
    NUME_ORDRE as the step number.
    """
    instants = np.asarray(result.instants, dtype=np.float64)
    where: dict[str, Any] = {"RESU_GENE": _name(result)}
    index = _select_instant(instants, occurrence, ctx, path, matching, where, _name(result))
    field_name = _field_name(occurrence, ctx, path)
    where["NOM_CHAM"] = field_name
    try:
        values = np.asarray(result.generalized(field_name))
    except (KeyError, ValueError, LookupError):
        ctx.error("E-TEST-FIELD", f"{_name(result)} holds no generalized field '{field_name}'",
                  hint="a tran_gene holds DEPL, VITE and ACCE", path=f"{path} / NOM_CHAM")
    number = _component_number(occurrence, values.shape[1], ctx, path, _name(result))
    where["NUME_CMP_GENE"] = number
    return Extracted(_plain(values[index, number - 1]), where)


# ----------------------------------------------------------------------------- TEST_FONCTION


def extract_function_value(occurrence: dict[str, Any], ctx: RunContext,
                           path: str) -> Extracted:
    """VALEUR=_F(FONCTION=<fonction | formule>, VALE_PARA=, NOM_PARA=)."""
    source = occurrence.get("FONCTION")
    if "INTERVALLE" in occurrence:
        return _mean_over_interval(source, occurrence, ctx, path)
    if "VALE_PARA" not in occurrence:
        ctx.error("E-TEST-FUNCTION", "VALE_PARA (where to evaluate) is needed", path=path)
    points = [float(v) for v in as_tuple(occurrence["VALE_PARA"])]
    given = [str(n) for n in as_tuple(occurrence.get("NOM_PARA"))]
    name = _name(source)
    if isinstance(source, Function):
        parameters: tuple[str, ...] = (source.parameter,)
    elif isinstance(source, Nappe):
        parameters = (source.parameter, source.function_parameter)
    elif isinstance(source, Formula):
        parameters = source.parameters
    else:
        ctx.error("E-TEST-FUNCTION", f"FONCTION must be a function or a formula, not "
                  f"{getattr(source, 'type_name', type(source).__name__)}",
                  path=f"{path} / FONCTION")
    names = given or list(parameters)
    if len(names) != len(points) or sorted(names) != sorted(parameters):
        ctx.error("E-TEST-FUNCTION", f"{name} takes {', '.join(parameters)}; VALE_PARA gives "
                  f"{len(points)} value(s) for {', '.join(names)}",
                  hint="give one VALE_PARA per parameter, in the order of NOM_PARA",
                  path=f"{path} / VALE_PARA")
    by_name = dict(zip(names, points, strict=True))
    where: dict[str, Any] = {"FONCTION": name}
    where.update(by_name)
    if isinstance(source, (Function, Nappe)):
        value = _function_value(source, by_name, ctx, path)
    else:
        value = _evaluate_formula(source, by_name, ctx, path)
    return Extracted(value, where)


def _mean_over_interval(source: Any, occurrence: dict[str, Any], ctx: RunContext,
                        path: str) -> Extracted:
    """(P(b) − P(a)) / (b − a), P the TRAPEZE primitive on the function's own abscissae
    read back with its INTERPOL and PROL (postpro.md C4): between two abscissae P is
    interpolated as the function is, which is not the exact integral."""
    from ressort.functions.operations import integrate, value_at

    a, b = (float(v) for v in occurrence["INTERVALLE"])
    if not isinstance(source, Function) or isinstance(source, ComplexFunction):
        ctx.error("E-TEST-FUNCTION", "INTERVALLE tests a real function", path=path)
    if b == a:
        ctx.error("E-TEST-FUNCTION", f"INTERVALLE=({a:g}, {b:g}) is empty",
                  path=f"{path} / INTERVALLE")
    primitive = dataclasses.replace(source, ordinates=integrate(source, "TRAPEZE", 0.0))
    primitive.name = source.name
    try:
        value = (value_at(primitive, b) - value_at(primitive, a)) / (b - a)
    except FunctionDomainError as error:
        ctx.error("E-FUNCTION-DOMAIN", error.message, hint=error.hint, path=path)
    return Extracted(_plain(float(value)), {"FONCTION": _name(source), source.parameter: a,
                                            "INTERVALLE": (a, b)})


def _function_value(source: Function | Nappe, by_name: dict[str, float], ctx: RunContext,
                    path: str) -> float | complex:
    """A tabulated function or nappe read as the reference's Python layer reads it
    (ressort.functions.operations: 1e-6 relative tolerance at the tabulated points)."""
    from ressort.functions.operations import nappe_value, value_at  # TEST_FONCTION only

    try:
        if isinstance(source, Nappe):
            value = nappe_value(source, by_name[source.parameter],
                                by_name[source.function_parameter])
        else:
            value = value_at(source, by_name[source.parameter])
    except FunctionDomainError as error:
        ctx.error("E-FUNCTION-DOMAIN", error.message, hint=error.hint, path=path)
    return _plain(value.item() if isinstance(value, np.generic) else value)


def _evaluate_formula(formula: Formula, values: dict[str, float], ctx: RunContext,
                      path: str) -> float | complex:
    try:
        value = formula.evaluate(**values)
    except DeckError as error:
        first = error.diagnostics[0]
        ctx.error("E-FORMULA", f"formula {_name(formula)} cannot be evaluated at "
                  f"{values}: {first.message}", hint=first.hint, path=path)
    if not isinstance(value, (int, float, complex, np.number)):
        ctx.error("E-FORMULA", f"formula {_name(formula)} gives {value!r}, not a number",
                  path=path)
    return _plain(value)


# ----------------------------------------------------------------------------- dof access


def _field_name(occurrence: dict[str, Any], ctx: RunContext, path: str) -> str:
    if "NOM_CHAM" not in occurrence:
        ctx.error("E-TEST-FIELD", "say what to test: NOM_CHAM (with NOEUD and NOM_CMP) or "
                  "PARA", path=path)
    return str(occurrence["NOM_CHAM"])


def _dof_value(values: np.ndarray, numbering: DofNumbering, occurrence: dict[str, Any],
               ctx: RunContext, path: str, where: dict[str, Any]) -> float:
    """One component at one node, or a TYPE_TEST summary over the field."""
    components = [str(c) for c in as_tuple(occurrence.get("NOM_CMP"))]
    if "TYPE_TEST" in occurrence:
        kind = str(occurrence["TYPE_TEST"])
        where["TYPE_TEST"] = kind
        selected = values
        if components:
            where["NOM_CMP"] = ",".join(components)
            mask = np.array([c in components for _, c in numbering.dofs], dtype=bool)
            selected = values[mask]
        return _summary(selected, kind, ctx, path)
    mesh = numbering.model.mesh
    node = _single_node(occurrence, mesh, ctx, path)
    if len(components) != 1:
        ctx.error("E-TEST-CMP", "give one component in NOM_CMP (e.g. NOM_CMP='DX')",
                  path=f"{path} / NOM_CMP")
    component = components[0]
    where["NOEUD"] = mesh.node_names[node]
    where["NOM_CMP"] = component
    index = numbering.index(node, component)
    if index is None:
        carried = [c for n, c in numbering.dofs if n == node]
        if carried:
            hint = f"node {mesh.node_names[node]} carries {', '.join(carried)}"
            suggestion = did_you_mean(component, carried)
            hint = f"{suggestion} ({hint})" if suggestion else hint
        else:
            hint = f"node {mesh.node_names[node]} carries no dof in this model"
        ctx.error("E-TEST-CMP", f"component '{component}' does not exist at node "
                  f"{mesh.node_names[node]}", hint=hint, path=f"{path} / NOM_CMP")
    return float(values[index])


def _single_node(occurrence: dict[str, Any], mesh: Any, ctx: RunContext, path: str) -> int:
    if "NOEUD" in occurrence:
        names = [str(n) for n in as_tuple(occurrence["NOEUD"])]
        if len(names) != 1:
            ctx.error("E-TEST-NODE", f"NOEUD must name one node, not {len(names)}",
                      path=f"{path} / NOEUD")
        lookup = {n: i for i, n in enumerate(mesh.node_names)}
        if names[0] not in lookup:
            ctx.error("E-TEST-NODE", f"node '{names[0]}' is not in the mesh",
                      hint=did_you_mean(names[0], list(mesh.node_names)),
                      path=f"{path} / NOEUD")
        return lookup[names[0]]
    if "GROUP_NO" in occurrence:
        groups = [str(g) for g in as_tuple(occurrence["GROUP_NO"])]
        if len(groups) != 1:
            ctx.error("E-TEST-NODE", "GROUP_NO must name one group", path=f"{path} / GROUP_NO")
        members = mesh.groups_no.get(groups[0])
        if members is None:
            ctx.error("E-TEST-NODE", f"node group '{groups[0]}' is not in the mesh",
                      hint=did_you_mean(groups[0], list(mesh.groups_no)),
                      path=f"{path} / GROUP_NO")
        if len(members) != 1:
            ctx.error("E-TEST-NODE", f"node group '{groups[0]}' holds {len(members)} nodes: "
                      "TEST_RESU needs a group of one node", hint="use NOEUD=... or a "
                      "one-node group", path=f"{path} / GROUP_NO")
        return int(members[0])
    ctx.error("E-TEST-NODE", "say where to test: NOEUD or GROUP_NO (with NOM_CMP), or "
              "TYPE_TEST", path=path)


def _summary(values: np.ndarray, kind: str, ctx: RunContext, path: str) -> float:
    if values.size == 0:
        ctx.error("E-TEST-CMP", "TYPE_TEST over no values", path=path)
    if kind == "SOMM_ABS":
        return float(np.abs(values).sum())
    if kind == "SOMM":
        return float(values.sum())
    if kind == "MAX":
        return float(values.max())
    if kind == "MIN":
        return float(values.min())
    ctx.error("E-TEST-CMP", f"TYPE_TEST='{kind}' is not one of {TYPE_TESTS}",
              path=f"{path} / TYPE_TEST")


# ----------------------------------------------------------------------------- helpers


def _name(concept: Any) -> str:
    return getattr(concept, "name", "") or getattr(concept, "type_name", "?")




def _floats(value: Any) -> tuple[float, ...]:
    return tuple(float(v) for v in as_tuple(value))


def _short(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.10g}"
    return str(value)
