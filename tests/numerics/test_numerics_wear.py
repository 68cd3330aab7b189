"""POST_DYNA_MODA_T's statistics on synthetic signals with known answers (§7)."""

from __future__ import annotations

import numpy as np
import pytest

from ressort.numerics import wear


def signals(fn, vt1=None, stick=None, position=None) -> wear.ChocSignals:
    n = len(fn)
    zero = np.zeros(n)
    return wear.ChocSignals(
        fn=np.asarray(fn, dtype=float), ft1=zero, ft2=zero, vn=-np.ones(n),
        vt1=zero if vt1 is None else np.asarray(vt1, dtype=float), vt2=zero,
        position=np.zeros((n, 3)) if position is None else position,
        stick=zero if stick is None else np.asarray(stick, dtype=float))


def square_wave(n: int, on: int, off: int, first_off: int = 2) -> np.ndarray:
    """0 for first_off samples, then on samples at 10, off samples at 0, repeated."""
    values = np.zeros(n)
    i = first_off
    while i < n:
        values[i:i + on] = 10.0
        i += on + off
    return values


def test_impacts_counts_forces_and_histogram() -> None:
    t = np.arange(100) * 0.01
    fn = square_wave(100, on=3, off=7)
    rows = wear.impacts(t, signals(fn), wear.Settings(start=0.0, stop=0.99, classes=2))
    impacts = [r for r in rows if r["CALCUL"] == "IMPACT"]
    assert len(impacts) == 10
    assert impacts[0]["INSTANT"] == pytest.approx(0.04)  # last sample of the maximum wins
    assert impacts[0]["T_CHOC"] == pytest.approx(0.03)
    assert impacts[0]["IMPULSION"] == pytest.approx(3 * 10.0 * 0.01)
    assert impacts[0]["V_IMPACT"] == -1.0
    glob = next(r for r in rows if r["CALCUL"] == "GLOBAL")
    assert glob["F_MAX_MOY"] == 10.0 and glob["F_MAX_ETYPE"] == 0.0
    proba = [r for r in rows if r["CALCUL"] == "PROBA"]
    assert [r["PROBA"] for r in proba] == [1.0, 0.0]  # width 0: every choc in class 1


def test_duree_repos_merges_close_impacts() -> None:
    t = np.arange(100) * 0.01
    fn = square_wave(100, on=2, off=2)
    alone = wear.impacts(t, signals(fn), wear.Settings(start=0.0, stop=0.99))
    merged = wear.impacts(t, signals(fn), wear.Settings(start=0.0, stop=0.99, rest=0.03))
    assert sum(r["CALCUL"] == "IMPACT" for r in alone) > 10
    only = [r for r in merged if r["CALCUL"] == "IMPACT"]
    assert len(only) == 1 and only[0]["CHOC"] == 0  # never closed: the CHOC=0 row


def test_usure_constant_step_counts_and_quirks() -> None:
    t = np.arange(200) * 0.01
    fn = square_wave(200, on=5, off=15)
    rows = wear.usure_constant_step(t, signals(fn), wear.Settings(start=0.0, stop=1.99))
    stat = next(r for r in rows if r["CALCUL"] == "STAT_CHOC")
    assert stat["T_CHOC_MOYEN"] == pytest.approx(0.05)
    assert stat["T_CHOC_MINI"] == 0.0  # always 0 in the reference
    assert stat["NB_CHOC_S"] == int(10 / (200 * (t[197] - t[0]) / 197))
    normal = next(r for r in rows if r["CALCUL"] == "FORCE_NORMALE")
    assert normal["MOYEN_T_CHOC"] == pytest.approx(10.0)
    assert normal["MOYEN_T_TOTAL"] == pytest.approx(10.0 * 50 / 200)
    assert [r["CALCUL"] for r in rows] == list(wear.CALCULS)


def test_wear_power_only_on_sliding_intervals() -> None:
    t = np.linspace(0.0, 1.0, 11)
    fn = np.full(11, 4.0)
    vt = np.full(11, 0.5)
    stick = np.zeros(11)
    sliding = wear.usure_constant_step(t, signals(fn, vt, stick), wear.Settings(0.0, 1.0))
    assert sliding[-1]["PUIS_USURE"] == pytest.approx(2.0)
    stick[:5] = 1.0
    half = wear.usure_constant_step(t, signals(fn, vt, stick), wear.Settings(0.0, 1.0))
    assert half[-1]["PUIS_USURE"] == pytest.approx(1.0)


def test_variable_step_uses_time_integrals() -> None:
    t = np.concatenate([np.linspace(0.0, 0.5, 6), np.linspace(0.6, 1.0, 3)])
    position = np.zeros((t.size, 3))
    position[:, 1] = 2.0
    rows = wear.usure_variable_step(t, signals(np.zeros(t.size), position=position),
                                    wear.Settings(0.0, 1.0))
    dy = next(r for r in rows if r["CALCUL"] == "DEPL_Y")
    assert dy["MOYEN"] == pytest.approx(2.0) and dy["ECART_TYPE"] == pytest.approx(0.0)
    angle = next(r for r in rows if r["CALCUL"] == "DEPL_ANGULAIRE")
    assert angle["MOYEN"] == pytest.approx(0.0)


def test_a_choc_ending_near_the_end_of_the_window_is_counted() -> None:
    t = np.arange(20) * 0.01
    fn = np.zeros(20)
    fn[15:18] = 5.0  # ends two samples before the end, DUREE_REPOS of 5 samples
    rows = wear.impacts(t, signals(fn), wear.Settings(start=0.0, stop=0.19, rest=0.05))
    assert [r["CHOC"] for r in rows if r["CALCUL"] == "IMPACT"] == [1]
    usure = wear.usure_constant_step(t, signals(fn), wear.Settings(0.0, 0.19, rest=0.05))
    stat = next(r for r in usure if r["CALCUL"] == "STAT_CHOC")
    assert stat["T_CHOC_MOYEN"] == pytest.approx(0.03)
