"""The function model of the post-processing commands against closed forms and the
reference's rules (shared/spec/postpro.md §1.2, §3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ressort.base.concepts import Function, Nappe
from ressort.functions import operations as ops
from ressort.functions.evaluate import FunctionDomainError


def line(xs, ys, **kw) -> Function:
    return Function(parameter="INST", result="DEPL", abscissae=np.asarray(xs, dtype=float),
                    ordinates=np.asarray(ys, dtype=float), **kw)


def test_non_interpolation_matches_abscissae_within_1e_6_relative() -> None:
    f = line([0.1, 0.2, 0.3], [1.0, 2.0, 3.0], interpolation=("NON", "NON"))
    assert ops.value_at(f, 0.2 * (1 + 5e-7)) == 2.0
    assert ops.values_at(f, np.array([0.1, 0.3 * (1 - 9e-7)])).tolist() == [1.0, 3.0]
    with pytest.raises(FunctionDomainError, match="INTERPOL='NON'"):
        ops.value_at(f, 0.25)


def test_extrapolation_rules_and_exclu() -> None:
    f = line([1.0, 2.0], [10.0, 20.0], left="LINEAIRE", right="CONSTANT")
    assert ops.value_at(f, 0.5) == pytest.approx(5.0)
    assert ops.value_at(f, 3.0) == 20.0
    g = line([1.0, 2.0], [10.0, 20.0])
    with pytest.raises(FunctionDomainError, match="PROL_DROITE='EXCLU'"):
        ops.value_at(g, 2.5)
    # just past the end by less than 1e-6 of the last step: the end value
    assert ops.value_at(g, 2.0 + 5e-7) == 20.0


def test_one_point_function_reads_prol_droite_only() -> None:
    f = line([1.0], [7.0], left="CONSTANT", right="EXCLU")
    assert ops.value_at(f, -100.0) == 7.0  # any v below x1 passes the one-sided test
    with pytest.raises(FunctionDomainError):
        ops.value_at(f, 1.5)


def test_log_log_interpolation_is_a_power_law() -> None:
    f = line([1.0, 10.0], [2.0, 200.0], interpolation=("LOG", "LOG"))
    assert ops.value_at(f, math.sqrt(10.0)) == pytest.approx(20.0, rel=1e-12)


def test_comb_support_is_the_clipped_union_and_first_attributes() -> None:
    f = line([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], left="CONSTANT", right="CONSTANT")
    g = line([0.5, 1.5, 3.0], [1.0, 1.0, 1.0])  # EXCLU both sides
    result = ops.linear_combination([f, g], [2.0, 1.0])
    # f extends (CONSTANT) but g is EXCLU: the support is g's range [0.5, 3]
    assert result.abscissae.tolist() == [0.5, 1.0, 1.5, 2.0, 3.0]
    assert result.ordinates.tolist() == pytest.approx([2.0, 3.0, 4.0, 5.0, 5.0])
    assert (result.left, result.right) == ("CONSTANT", "CONSTANT")  # the first function's


def test_trapeze_and_simpson_primitives() -> None:
    x = np.linspace(0.0, 1.0, 101)
    f = line(x, x ** 2)
    # the trapezoidal rule's error on x^2 is exactly h^2 (b - a) / 6
    assert ops.integrate(f, "TRAPEZE")[-1] == pytest.approx(1 / 3 + 0.01 ** 2 / 6, rel=1e-12)
    assert ops.integrate(f, "SIMPSON")[-1] == pytest.approx(1 / 3, rel=1e-12)
    assert ops.integrate(f, "TRAPEZE", 2.0)[0] == 2.0


def test_simpson_non_uniform_weights_are_the_reference_quirk() -> None:
    # steps 1 then 2: e = 1/2, weights (1 - 1, 2 + 0.5, 1 + 0.5) = (0, 2.5, 1.5), sum 4
    f = line([0.0, 1.0, 3.0], [1.0, 1.0, 1.0])
    assert ops.integrate(f, "SIMPSON")[-1] == pytest.approx(3.0 / 6.0 * 4.0)


def test_derivative_is_the_central_difference() -> None:
    x = np.array([0.0, 0.1, 0.3, 0.6, 1.0])
    d = ops.derive(line(x, x ** 2))
    # (y[i+1] - y[i-1]) / (x[i+1] - x[i-1]) = x[i+1] + x[i-1] for x^2; one-sided ends
    assert d[1:-1] == pytest.approx(x[2:] + x[:-2], rel=1e-12)
    assert (d[0], d[-1]) == pytest.approx((0.1, 1.6))


def test_envelope_and_power() -> None:
    x = np.linspace(0, 1, 5)
    up, down = line(x, x), line(x, -x)
    assert ops.envelope([up, down], "INF").ordinates.tolist() == pytest.approx(-x)
    assert ops.power(up, 3).ordinates.tolist() == pytest.approx(x ** 3)


def test_nigam_against_an_ode_solver() -> None:
    t = np.linspace(0.0, 0.5, 101)
    a = np.sin(2 * np.pi * 3 * t) + 0.3 * np.cos(2 * np.pi * 11 * t)
    freq, damping = np.array([2.0, 7.0]), 0.05
    peaks = ops.nigam_peaks(t, a, freq, damping)
    for f, peak in zip(freq, peaks, strict=True):
        w = 2 * np.pi * f

        def rhs(time, state, w=w):
            return [state[1], np.interp(time, t, a) - 2 * damping * w * state[1] - w * w * state[0]]

        solution = solve_ivp(rhs, (0, 0.5), [0, 0], t_eval=t[1:], rtol=1e-11, atol=1e-14,
                             max_step=t[1] - t[0])
        assert peak == pytest.approx(np.abs(solution.y[0]).max(), rel=1e-6)


def test_fft_of_a_pure_tone() -> None:
    x = np.arange(64) / 64.0
    freqs, values = ops.fft_real(x, np.cos(2 * np.pi * 5 * x), "COMPLET")
    assert freqs[5] == pytest.approx(5.0)
    assert abs(values[5]) == pytest.approx(32.0)
    assert ops.padded_length(100, "PROL_ZERO") == 128
    assert ops.padded_length(100, "TRONCATURE") == 64


def test_nappe_interpolates_between_members_and_homogenises() -> None:
    a = line([0.0, 1.0], [1.0, 1.0])
    b = line([0.0, 1.0], [3.0, 3.0])
    nappe = Nappe(parameter="AMOR", function_parameter="INST", result="R",
                  values=np.array([0.0, 1.0]), members=[a, b])
    assert ops.nappe_value(nappe, 0.25, 0.5) == pytest.approx(1.5)
    other = Nappe(parameter="AMOR", function_parameter="INST", result="R",
                  values=np.array([0.5]), members=[line([0.0, 1.0], [0.0, 0.0])],
                  right="CONSTANT")
    first, second = ops.homogenise_nappes([nappe, other])
    assert first.values.tolist() == [0.0, 0.5, 1.0]
    assert ops.value_at(first.members[1], 0.5) == pytest.approx(2.0)
    assert second.values.tolist() == [0.0, 0.5, 1.0]


def test_inverse_fft_gives_the_signal_back() -> None:
    x = np.arange(16) * 0.125
    y = np.sin(2 * np.pi * x) + 0.5
    freqs, values = ops.fft_real(x, y, "COMPLET")
    instants, signal = ops.fft_complex(freqs, values, "COMPLET", symmetric=True)
    assert signal == pytest.approx(y, abs=1e-12)
    assert instants == pytest.approx(x)


def test_commands_on_nappes_tables_and_intervals(tmp_path) -> None:
    from support.context import calling, context

    from ressort.commands.calculus import calc_fonction, info_fonction
    from ressort.commands.postpro import recu_fonction
    from ressort.commands.tables import crea_table

    ctx = context(tmp_path / "x.comm")
    low = line([0.0, 1.0], [1.0, 3.0])
    high = line([0.0, 1.0], [2.0, 2.0])
    nappe = Nappe(parameter="AMOR", function_parameter="INST", result="R",
                  values=np.array([0.0, 1.0]), members=[low, high])
    envelope = calc_fonction({"ENVELOPPE": [{"FONCTION": (nappe, nappe), "CRITERE": "SUP"}]},
                             ctx)
    assert isinstance(envelope, Nappe) and envelope.values.tolist() == [0.0, 1.0]
    low.name = "LOW"
    table = info_fonction({"MAX": [{"FONCTION": (low,), "INTERVALLE": (0.0, 0.5)}]}, ctx)
    maxi = [r for r in table.rows if r["TYPE"] == "MAXI"]
    assert maxi == [{"FONCTION": "LOW", "TYPE": "MAXI", "INTERVALLE": 1, "INST_MIN": 0.0,
                     "INST_MAX": 0.5, "INST": 0.5, "DEPL": 2.0}]
    names = crea_table({"LISTE": [{"PARA": "FONCTION", "LISTE_K": ("LOW",), "TYPE_K": "K8"},
                                  {"PARA": "NUME_ORDRE", "LISTE_I": (1,)}]}, ctx)
    calling(ctx, "RECU_FONCTION", namespace={"LOW": low})
    copy = recu_fonction({"TABLE": names, "NOM_PARA_TABL": "FONCTION",
                          "FILTRE": [{"NOM_PARA": "NUME_ORDRE", "CRIT_COMP": "EQ",
                                      "VALE_I": (1,)}], "PROL_DROITE": "CONSTANT"}, ctx)
    assert copy.ordinates.tolist() == [1.0, 3.0] and copy.right == "CONSTANT"


def test_test_fonction_intervalle_is_the_mean_of_the_trapeze_primitive(tmp_path) -> None:
    from support.context import context

    from ressort.commands.testing import run_test_fonction

    # C4 of the notes: x^2 sampled at 0, 1, 2 has the primitive P = 0, 0.5, 3 read back
    # linearly: (P(1.5) - P(0.5)) / 1 = 1.75 - 0.25 = 1.5 (the exact mean would be 1.25)
    squares = line([0.0, 1.0, 2.0], [0.0, 1.0, 4.0])
    squares.name = "SQUARES"
    ctx = context(tmp_path / "x.comm")
    run_test_fonction({"VALEUR": [{"FONCTION": squares, "INTERVALLE": (0.5, 1.5),
                                   "VALE_CALC": (1.5,)}]}, ctx)
    assert ctx.tests[0].value == pytest.approx(1.5, rel=1e-15) and ctx.tests[0].ok
