"""CHOC with RIGI_TAN but no AMOR_TAN: the tangential damping the reference computes
(since 2009-05-13) from the mode of largest generalized mass, checked by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.context import context

from ressort.base.concepts import RealList
from ressort.commands.context import RunContext
from ressort.commands.dynamics import _amor_tan, default_amor_tan


def _ctx() -> RunContext:
    return context("deck.comm", command="DYNA_VIBRA")


def test_heaviest_mode_with_modal_damping() -> None:
    m, k = np.array([2.0, 5.0, 5.0]), np.array([8.0, 20.0, 45.0])
    args = {"AMOR_MODAL": [{"AMOR_REDUIT": (0.1, 0.02, 0.3)}]}
    value = default_amor_tan(1.0e3, args, m, k, np.zeros(3), _ctx())
    # mode 2 (index 1) is the first of the heaviest: ω² = 4, k_j = 20, ξ_j = 0.02
    assert value == pytest.approx(2 * math.sqrt(5 * (20 + 1.0e3)) - 2 * 0.02 * math.sqrt(100),
                                  rel=1e-15)


def test_no_damping_full_storage() -> None:
    m, k = np.diag([3.0, 1.0]), np.diag([27.0, 1.0])
    value = default_amor_tan(6.0, {}, m, k, np.zeros((2, 2)), _ctx())
    assert value == pytest.approx(2 * math.sqrt(3 * (27 + 6.0)), rel=1e-15)


def test_a_damping_matrix_enters_as_a_coefficient() -> None:
    m, k = np.array([4.0, 1.0]), np.array([16.0, 1.0])
    c = np.array([[0.5, 0.1], [0.1, 0.2]])
    value = default_amor_tan(9.0, {"MATR_AMOR": object()}, m, k, c, _ctx())
    assert value == pytest.approx(2 * math.sqrt(4 * (16 + 9.0)) - 2 * 0.5 * math.sqrt(64),
                                  rel=1e-15)


def test_given_or_zero_stiffness_is_left_alone_and_computed_is_said() -> None:
    ctx = _ctx()
    assert _amor_tan({"AMOR_TAN": 0.0, "RIGI_TAN": 5.0}, "P", lambda kt: 99.0, ctx) == 0.0
    assert _amor_tan({"RIGI_TAN": 0.0}, "P", lambda kt: 99.0, ctx) == 0.0
    assert not ctx.messages
    assert _amor_tan({"RIGI_TAN": 5.0}, "P", lambda kt: 2.0 * kt, ctx) == 10.0
    assert [d.code for d in ctx.messages] == ["I-DYNA-AMOR-TAN"]


def test_a_list_of_ratios_gives_the_same() -> None:
    # LIST_AMOR (a DEFI_LIST_REEL) gives the same ratios as AMOR_REDUIT
    m, k = np.array([1.0, 2.0]), np.array([1.0, 8.0])
    listed = default_amor_tan(3.0, {"AMOR_MODAL": [{"LIST_AMOR": RealList(
        np.array([0.0, 0.05]))}]}, m, k, np.zeros(2), _ctx())
    direct = default_amor_tan(3.0, {"AMOR_MODAL": [{"AMOR_REDUIT": (0.0, 0.05)}]}, m, k,
                              np.zeros(2), _ctx())
    assert listed == direct == pytest.approx(2 * math.sqrt(2 * 11) - 2 * 0.05 * 4, rel=1e-15)
