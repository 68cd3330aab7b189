"""MODE_ITER_SIMULT(TYPE_RESU='GENERAL'): A x = λ B x on the two-dof chain, whose
eigenvalues with A = K and B = M are ω² = (3 ∓ √3)/2, and the selections."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.diagnostics import error_of
from support.structure import assembled, chain_structure, context, run

import ressort.commands.modal  # noqa: F401


def _chain():
    ctx = context()
    model, cara, load = chain_structure(ctx)
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    return ctx, stiffness, mass


def test_all_eigenvalues_are_the_squared_pulsations():
    ctx, stiffness, mass = _chain()
    modes = run("MODE_ITER_SIMULT", ctx, TYPE_RESU="GENERAL", MATR_RIGI=stiffness, MATR_MASS=mass,
                METHODE="QZ", CALC_CHAR_CRIT=[{"OPTION": "TOUT"}])
    assert modes.type_name == "mode_flamb"
    expected = [(3 - math.sqrt(3)) / 2, (3 + math.sqrt(3)) / 2]
    np.testing.assert_allclose(modes.extra["CHAR_CRIT"], expected, rtol=1e-12)
    assert modes.parameter("CHAR_CRIT", 2) == pytest.approx(expected[1], rel=1e-12)
    k, m = stiffness.values, mass.values
    for j, lam in enumerate(expected):
        x = modes.shapes[:, j]
        np.testing.assert_allclose(k @ x, lam * (m @ x), atol=1e-12)
        assert np.max(np.abs(x)) == pytest.approx(1.0)


def test_selections_and_refusal():
    ctx, stiffness, mass = _chain()
    centre = run("MODE_ITER_SIMULT", ctx, TYPE_RESU="GENERAL", MATR_RIGI=stiffness,
                 MATR_MASS=mass, CALC_CHAR_CRIT=[{"OPTION": "CENTRE", "CHAR_CRIT": 2.0,
                                                  "NMAX_CHAR_CRIT": 1}])
    np.testing.assert_allclose(centre.extra["CHAR_CRIT"], [(3 + math.sqrt(3)) / 2])
    code, _, _ = error_of(lambda: run(
        "MODE_ITER_SIMULT", ctx, TYPE_RESU="GENERAL", MATR_RIGI=stiffness, MATR_MASS=mass,
        CALC_CHAR_CRIT=[{"OPTION": "BANDE", "CHAR_CRIT": (5.0, 6.0)}]))
    assert code == "E-MODES-EMPTY"
