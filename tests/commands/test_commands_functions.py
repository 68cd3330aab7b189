"""DEFI_LIST_REEL, DEFI_FONCTION, FORMULE, CALC_FONC_INTERP and tabulated evaluation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.context import context
from support.diagnostics import error_of

from ressort.base.concepts import Formula, Function, RealList
from ressort.base.diagnostics import Span
from ressort.commands import functions
from ressort.commands.context import RunContext
from ressort.functions.evaluate import FunctionDomainError, evaluate_function, evaluate_tabulated


def make_ctx(command: str, namespace: dict | None = None) -> RunContext:
    return context("case.comm", command=command, span=Span("case.comm", 7, 5, 7, 30),
                   namespace=namespace)


def interval_list(start: float, *intervals: dict) -> tuple[np.ndarray, RunContext]:
    ctx = make_ctx("DEFI_LIST_REEL")
    result = functions.defi_list_reel({"DEBUT": start, "INTERVALLE": list(intervals)}, ctx)
    return result.values, ctx


# ----------------------------------------------------------------------------- DEFI_LIST_REEL


def test_nombre_intervals_chain_and_end_exactly_on_each_bound():
    values, ctx = interval_list(0.13, {"JUSQU_A": 0.2684, "NOMBRE": 1},
                                {"JUSQU_A": 0.3902, "NOMBRE": 1},
                                {"JUSQU_A": 0.531, "NOMBRE": 1})
    assert values.tolist() == [0.13, 0.2684, 0.3902, 0.531]
    assert not ctx.messages


def test_points_are_accumulated_sums_of_the_step():
    values, _ = interval_list(0.0, {"JUSQU_A": 1.0, "NOMBRE": 10},
                              {"JUSQU_A": 1.5, "NOMBRE": 2})
    expected = [0.0]
    for _ in range(9):
        expected.append(expected[-1] + 0.1)
    expected += [1.0, 1.0 + 0.25, 1.5]
    assert values.tolist() == expected  # bit for bit
    # accumulation, not start + i*step: the two differ in the last bit here
    assert values[6] == 0.6 and 6 * 0.1 != 0.6


def test_pas_dividing_the_interval_as_in_the_seed_deck():
    values, ctx = interval_list(0.0, {"JUSQU_A": 8.1, "PAS": 0.0025})
    assert values.size == 3241
    assert values[0] == 0.0 and values[1] == 0.0025 and values[-1] == 8.1
    assert np.allclose(np.diff(values), 0.0025, rtol=1e-9, atol=0)
    assert not ctx.messages


def test_pas_not_dividing_adds_a_short_last_step_with_a_warning():
    values, ctx = interval_list(0.0, {"JUSQU_A": 1.0, "PAS": 0.3})
    assert values.tolist() == [0.0, 0.3, 0.6, 0.8999999999999999, 1.0]
    assert [m.code for m in ctx.messages] == ["W-LIST-STEP"]
    assert ctx.messages[0].severity == "warning"
    # (1 - 0)/0.4 = 2.5 rounds to 3 steps, which overshoot: back to 2, then the rest
    values, ctx = interval_list(0.0, {"JUSQU_A": 1.0, "PAS": 0.4})
    assert values.tolist() == [0.0, 0.4, 0.8, 1.0]
    assert len(ctx.messages) == 1


def test_pas_within_the_rounding_tolerance_ends_on_jusqu_a():
    values, ctx = interval_list(1.0, {"JUSQU_A": 2.0, "PAS": 0.33333})
    assert values.size == 4 and values[-1] == 2.0
    assert not ctx.messages


def test_bad_intervals_are_errors():
    ctx = make_ctx("DEFI_LIST_REEL")
    code, message, _ = error_of(lambda: functions.defi_list_reel(
        {"DEBUT": 0.0, "INTERVALLE": [{"JUSQU_A": 1.0, "PAS": 0.0}]}, ctx))
    assert code == "E-LIST-STEP" and "zero" in message
    code, message, hint = error_of(lambda: functions.defi_list_reel(
        {"DEBUT": 1.0, "INTERVALLE": [{"JUSQU_A": 0.5, "PAS": 0.1}]}, ctx))
    assert code == "E-LIST-STEP" and "0.5" in message and hint
    code, _, _ = error_of(lambda: functions.defi_list_reel(
        {"DEBUT": 0.0, "INTERVALLE": [{"JUSQU_A": 1.0, "NOMBRE": 0}]}, ctx))
    assert code == "E-LIST-STEP"
    code, message, _ = error_of(lambda: functions.defi_list_reel(
        {"DEBUT": 0.0, "INTERVALLE": [{"JUSQU_A": 1.0, "NOMBRE": 2},
                                      {"JUSQU_A": 0.5, "NOMBRE": 1}]}, ctx))
    assert code == "E-LIST-ORDER"


def test_explicit_values_must_increase_strictly():
    ctx = make_ctx("DEFI_LIST_REEL")
    result = functions.defi_list_reel({"VALE": (0.0, 0.5, 2.0)}, ctx)
    assert isinstance(result, RealList) and result.values.tolist() == [0.0, 0.5, 2.0]
    code, message, _ = error_of(lambda: functions.defi_list_reel({"VALE": (0.0, 2.0, 2.0)},
                                                                 ctx))
    assert code == "E-LIST-ORDER" and "value 3" in message
    assert functions.defi_list_reel({"VALE": 3.5}, ctx).values.tolist() == [3.5]


# ----------------------------------------------------------------------------- DEFI_FONCTION


def test_defi_fonction_from_pairs_with_catalog_defaults():
    ctx = make_ctx("DEFI_FONCTION")
    f = functions.defi_fonction({"NOM_PARA": "INST", "VALE": (0.0, 1.0, 2.0, 5.0),
                                 "INTERPOL": ("LIN",), "PROL_GAUCHE": "EXCLU",
                                 "PROL_DROITE": "EXCLU"}, ctx)
    assert f.abscissae.tolist() == [0.0, 2.0] and f.ordinates.tolist() == [1.0, 5.0]
    assert f.interpolation == ("LIN", "LIN") and f.result == "TOUTRESU"
    assert evaluate_function(f, 0.5) == pytest.approx(2.0, rel=1e-15)


def test_defi_fonction_other_forms():
    ctx = make_ctx("DEFI_FONCTION")
    f = functions.defi_fonction({"NOM_PARA": "X", "ABSCISSE": (1.0, 2.0, 4.0),
                                 "ORDONNEE": (3.0, 5.0, 9.0)}, ctx)
    assert evaluate_function(f, 3.0) == pytest.approx(7.0, rel=1e-15)
    g = functions.defi_fonction({"NOM_PARA": "X", "VALE_PARA": RealList(np.array([0.0, 1.0])),
                                 "VALE_FONC": RealList(np.array([2.0, 4.0]))}, ctx)
    assert evaluate_function(g, 0.25) == pytest.approx(2.5, rel=1e-15)
    h = functions.defi_fonction({"NOM_PARA": "X", "VALE": (2.0, 20.0, 0.0, 0.0),
                                 "VERIF": "NON"}, ctx)
    assert h.abscissae.tolist() == [0.0, 2.0] and h.ordinates.tolist() == [0.0, 20.0]


def test_defi_fonction_bad_tables_are_errors():
    ctx = make_ctx("DEFI_FONCTION")
    code, message, hint = error_of(lambda: functions.defi_fonction(
        {"NOM_PARA": "INST", "VALE": (0.0, 1.0, 2.0)}, ctx))
    assert code == "E-FUNCTION-TABLE" and "3 numbers" in message and hint
    code, message, _ = error_of(lambda: functions.defi_fonction(
        {"NOM_PARA": "INST", "VALE": (0.0, 1.0, 2.0, 1.0, 1.0, 0.0)}, ctx))
    assert code == "E-FUNCTION-TABLE" and "strictly increasing" in message
    code, message, _ = error_of(lambda: functions.defi_fonction(
        {"NOM_PARA": "INST", "ABSCISSE": (0.0, 1.0), "ORDONNEE": (1.0, 2.0, 3.0)}, ctx))
    assert "2 abscissae but 3 ordinates" in message
    code, message, _ = error_of(lambda: functions.defi_fonction(
        {"NOM_PARA": "INST", "VALE_C": (0.0, 1.0, 1.0, 2.0)}, ctx))
    assert code == "E-FUNCTION-TABLE" and "triples" in message
    complex_function = functions.defi_fonction(
        {"NOM_PARA": "FREQ", "VALE_C": (0.0, 1.0, 2.0, 1.0, 3.0, 4.0)}, ctx)
    assert complex_function.type_name == "fonction_c"
    assert complex_function.ordinates.tolist() == [1 + 2j, 3 + 4j]


# ----------------------------------------------------------------------------- evaluation


def test_interpolation_and_extrapolation_rules_vectorised():
    xs, ys = np.array([0.0, 1.0, 3.0]), np.array([0.0, 2.0, 3.0])
    points = np.array([-1.0, 0.0, 0.5, 2.0, 3.0, 5.0])
    constant = evaluate_tabulated(points, xs, ys, left="CONSTANT", right="CONSTANT")
    assert constant.tolist() == [0.0, 0.0, 1.0, 2.5, 3.0, 3.0]
    linear = evaluate_tabulated(points, xs, ys, left="LINEAIRE", right="LINEAIRE")
    assert linear == pytest.approx([-2.0, 0.0, 1.0, 2.5, 3.0, 4.0], rel=1e-15)
    assert isinstance(evaluate_tabulated(0.5, xs, ys), float)


def test_exclu_outside_names_the_value_and_the_range():
    xs, ys = np.array([0.0, 2.0]), np.array([1.0, 1.0])
    f = Function(parameter="INST", result="TOUTRESU", abscissae=xs, ordinates=ys)
    f.name = "FONC"
    with pytest.raises(FunctionDomainError) as caught:
        evaluate_function(f, np.array([1.0, 2.5]))
    message = caught.value.diagnostics[0].message
    assert "FONC" in message and "INST = 2.5" in message and "[0, 2]" in message
    assert "PROL_DROITE" in message and caught.value.diagnostics[0].hint
    with pytest.raises(FunctionDomainError, match="PROL_GAUCHE"):
        evaluate_function(f, -0.1)
    # rounding noise at an end is not extrapolation
    assert evaluate_function(f, 2.0 + 1e-15) == 1.0


def test_log_and_non_interpolation():
    xs, ys = np.array([1.0, 10.0]), np.array([1.0, 100.0])  # y = x**2 on log-log axes
    value = evaluate_tabulated(math.sqrt(10.0), xs, ys, interpolation=("LOG", "LOG"))
    assert value == pytest.approx(10.0, rel=1e-14)
    assert evaluate_tabulated(10.0, xs, ys, interpolation=("NON", "NON")) == 100.0
    with pytest.raises(FunctionDomainError, match="INTERPOL='NON'"):
        evaluate_tabulated(5.0, xs, ys, interpolation=("NON", "NON"))


# ----------------------------------------------------------------------------- FORMULE


SEED_NAMES = {"FREQ": 3.876, "AMPL": -100.0, "OMEGA": 2.0 * math.pi * 3.876}


def test_formule_sees_deck_variables_and_math_names():
    ctx = make_ctx("FORMULE", SEED_NAMES)
    sinus = functions.formule({"NOM_PARA": "INST", "VALE": "AMPL*sin(OMEGA*INST) "}, ctx)
    assert isinstance(sinus, Formula) and sinus.parameters == ("INST",)
    assert sinus.expression == "AMPL*sin(OMEGA*INST)"
    t = 0.0123
    assert sinus.evaluate(INST=t) == -100.0 * math.sin(2.0 * math.pi * 3.876 * t)
    assert sinus(t) == sinus.evaluate(INST=t)


def test_formule_values_are_frozen_at_formule_time_and_lines_joined():
    names = {"A": 2.0}
    ctx = make_ctx("FORMULE", names)
    f = functions.formule({"NOM_PARA": ("X", "Y"), "VALE": "A*X\n + Y**2"}, ctx)
    names["A"] = 100.0
    assert f.evaluate(X=3.0, Y=0.5) == 2.0 * 3.0 + 0.25


def test_formule_unknown_name_is_an_error_at_formule_time_with_a_suggestion():
    ctx = make_ctx("FORMULE", SEED_NAMES)
    code, message, hint = error_of(lambda: functions.formule(
        {"NOM_PARA": "INST", "VALE": "AMPL*sin(OMEGAA*INST)"}, ctx))
    assert code == "E-FORMULA-NAME" and "OMEGAA" in message
    assert hint and "OMEGA" in hint
    code, _, hint = error_of(lambda: functions.formule(
        {"NOM_PARA": "INST", "VALE": "AMPL*SIN(OMEGA*INST)"}, ctx))
    assert hint and "'sin'" in hint
    code, _, _ = error_of(lambda: functions.formule({"NOM_PARA": "IN ST", "VALE": "1"}, ctx))
    assert code == "E-FORMULA"


def test_formule_syntax_error_is_a_deck_error():
    ctx = make_ctx("FORMULE", SEED_NAMES)
    code, message, _ = error_of(lambda: functions.formule(
        {"NOM_PARA": "INST", "VALE": "AMPL*sin(OMEGA*INST"}, ctx))
    assert code == "E-FORMULA" and "AMPL*sin(OMEGA*INST" in message


def test_formule_may_call_a_tabulated_function():
    ramp = Function(parameter="INST", result="TOUTRESU", abscissae=np.array([0.0, 1.0]),
                    ordinates=np.array([0.0, 10.0]))
    ctx = make_ctx("FORMULE", {"RAMP": ramp})
    f = functions.formule({"NOM_PARA": "INST", "VALE": "2*RAMP(INST)"}, ctx)
    assert f.evaluate(INST=0.25) == pytest.approx(5.0, rel=1e-15)


# ----------------------------------------------------------------------------- CALC_FONC_INTERP


def test_calc_fonc_interp_tabulates_the_seed_excitation():
    ctx = make_ctx("FORMULE", SEED_NAMES)
    sinus = functions.formule({"NOM_PARA": "INST", "VALE": "AMPL*sin(OMEGA*INST) "}, ctx)
    sinus.name = "SINUS"
    times, _ = interval_list(0.0, {"JUSQU_A": 8.1, "PAS": 0.0025})
    ctx = make_ctx("CALC_FONC_INTERP")
    f = functions.calc_fonc_interp({"FONCTION": sinus, "LIST_PARA": RealList(times),
                                    "NOM_PARA": "INST", "NOM_RESU": "TOUT_RESU",
                                    "PROL_GAUCHE": "CONSTANT", "PROL_DROITE": "EXCLU",
                                    "INTERPOL": ("LIN",)}, ctx)
    omega = 2.0 * math.pi * 3.876
    expected = [-100.0 * math.sin(omega * t) for t in times.tolist()]
    assert f.ordinates.tolist() == expected
    assert (f.parameter, f.result, f.left, f.right) == ("INST", "TOUT_RESU", "CONSTANT",
                                                        "EXCLU")
    assert evaluate_function(f, -1.0) == expected[0]
    midpoint = 0.5 * (times[10] + times[11])
    assert evaluate_function(f, midpoint) == pytest.approx(0.5 * (expected[10] + expected[11]),
                                                           rel=1e-12)
    with pytest.raises(FunctionDomainError, match="8.1"):
        evaluate_function(f, 9.0)


def test_calc_fonc_interp_from_values_and_from_a_function():
    ctx = make_ctx("CALC_FONC_INTERP")
    square = Formula(parameters=("X",), expression="X*X", evaluate=lambda X: X * X)
    f = functions.calc_fonc_interp({"FONCTION": square, "VALE_PARA": (0.0, 1.0, 2.0),
                                    "NOM_PARA": "X"}, ctx)
    assert f.ordinates.tolist() == [0.0, 1.0, 4.0] and f.left == "EXCLU"
    g = functions.calc_fonc_interp({"FONCTION": f, "VALE_PARA": (0.5, 1.5),
                                    "NOM_PARA": "X"}, ctx)
    assert g.ordinates.tolist() == [0.5, 2.5]
    code, message, _ = error_of(lambda: functions.calc_fonc_interp(
        {"FONCTION": f, "VALE_PARA": (0.5, 3.0), "NOM_PARA": "X"}, ctx))
    assert code == "E-FUNCTION-DOMAIN" and "X = 3" in message


def test_calc_fonc_interp_reports_the_point_where_a_formula_fails():
    ctx = make_ctx("FORMULE", {})
    inverse = functions.formule({"NOM_PARA": "X", "VALE": "1/X"}, ctx)
    inverse.name = "INV"
    ctx = make_ctx("CALC_FONC_INTERP")
    code, message, _ = error_of(lambda: functions.calc_fonc_interp(
        {"FONCTION": inverse, "VALE_PARA": (-1.0, 0.0, 1.0), "NOM_PARA": "X"}, ctx))
    assert code == "E-FORMULA" and "INV" in message and "X = 0" in message


# ----------------------------------------------------------------------------- DEFI_CONSTANTE


def test_defi_constante_has_its_value_at_any_parameter():
    ctx = make_ctx("DEFI_CONSTANTE")
    constant = functions.defi_constante({"VALE": -7.25}, ctx)
    assert constant.parameter == "TOUTPARA" and constant.result == "TOUTRESU"
    points = np.array([-1.0e6, -3.0, 0.0, 0.4, 2.0e9])
    assert evaluate_function(constant, points).tolist() == [-7.25] * 5
    assert evaluate_function(constant, 11.0) == -7.25
    assert not ctx.messages


def test_defi_constante_keeps_its_result_name_and_refuses_a_non_finite_value():
    named = functions.defi_constante({"VALE": 3.0, "NOM_RESU": "FORC"},
                                     make_ctx("DEFI_CONSTANTE"))
    assert named.result == "FORC"
    code, message, _ = error_of(lambda: functions.defi_constante({"VALE": math.inf},
                                                                make_ctx("DEFI_CONSTANTE")))
    assert code == "E-FUNCTION-TABLE" and "finite" in message


# ----------------------------------------------------------------------------- COMPOSE


def test_compose_evaluates_f_at_the_ordinates_of_g():
    from ressort.commands.calculus import calc_fonction

    # g(t) = 2t on [0, 3] (result X), f(x) = x² tabulated on [0, 6]: (f∘g)(t) = 4t²
    g = Function(parameter="INST", result="X", abscissae=np.array([0.0, 1.0, 2.0, 3.0]),
                 ordinates=np.array([0.0, 2.0, 4.0, 6.0]), interpolation=("LIN", "LIN"))
    xs = np.linspace(0.0, 6.0, 13)
    f = Function(parameter="X", result="E", abscissae=xs, ordinates=xs ** 2,
                 interpolation=("LIN", "LIN"), left="CONSTANT", right="EXCLU")
    h = calc_fonction({"COMPOSE": [{"FONC_RESU": f, "FONC_PARA": g}]},
                      make_ctx("CALC_FONCTION"))
    assert h.parameter == "INST" and h.result == "E"
    assert h.abscissae.tolist() == [0.0, 1.0, 2.0, 3.0]
    assert h.ordinates.tolist() == [0.0, 4.0, 16.0, 36.0]  # on f's points: exact
    assert (h.left, h.right) == ("CONSTANT", "EXCLU")


def test_compose_needs_matching_quantities_and_g_inside_f():
    from ressort.commands.calculus import calc_fonction

    g = Function(parameter="INST", result="X", abscissae=np.array([0.0, 1.0]),
                 ordinates=np.array([0.0, 9.0]), interpolation=("LIN", "LIN"))
    f = Function(parameter="FREQ", result="E", abscissae=np.array([0.0, 5.0]),
                 ordinates=np.array([1.0, 2.0]), interpolation=("LIN", "LIN"))
    code, message, _ = error_of(lambda: calc_fonction(
        {"COMPOSE": [{"FONC_RESU": f, "FONC_PARA": g}]}, make_ctx("CALC_FONCTION")))
    assert code == "E-CALC-FONCTION" and "'X'" in message
    f.parameter = "X"  # now 9 lies beyond f's last point, with EXCLU
    code, _, _ = error_of(lambda: calc_fonction(
        {"COMPOSE": [{"FONC_RESU": f, "FONC_PARA": g}]}, make_ctx("CALC_FONCTION")))
    assert code == "E-FUNCTION-DOMAIN"
