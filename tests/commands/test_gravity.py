"""AFFE_CHAR_MECA / PESANTEUR: the nodal load of gravity, M · (g d), on discrete masses
(m g at each mass) and on a bar (ρ A L g / 2 at each end of every cell), through
CALC_VECT_ELEM / ASSE_VECTEUR; a zero direction and a missing material are refused."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.beams import beam_model, line
from support.diagnostics import error_of
from support.structure import chain_structure, context, run


def test_discrete_masses_weigh_m_g_along_the_normalised_direction():
    ctx = context()
    model, cara, blocked = chain_structure(ctx)
    weight = run("AFFE_CHAR_MECA", ctx, MODELE=model,
                 PESANTEUR=[{"GRAVITE": 9.81, "DIRECTION": (2.0, 0.0, 0.0)}])
    assert weight.gravity == pytest.approx((9.81, 0.0, 0.0))
    rigi = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CARA_ELEM=cara,
               CHARGE=(blocked,))
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(rigi,))
    vectors = run("CALC_VECT_ELEM", ctx, CHARGE=(weight,), CARA_ELEM=cara)
    force = run("ASSE_VECTEUR", ctx, VECT_ELEM=(vectors,), NUME_DDL=numbering)
    assert force.values[numbering.index(0, "DX")] == pytest.approx(2.0 * 9.81)
    assert force.values[numbering.index(1, "DX")] == pytest.approx(1.0 * 9.81)
    assert force.values[numbering.index(0, "DY")] == 0.0


def test_a_bar_weighs_half_its_cells_at_each_node():
    radius, rho, g = 0.01, 7800.0, 9.81
    ctx, model, material, cara = beam_model(line(4, length=2.0), "BARRE", {
        "SECTION": "CERCLE", "CARA": ("R",), "VALE": (radius,)},
        {"E": 2.1e11, "NU": 0.3, "RHO": rho})
    clamp = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"GROUP_NO": ("A",), "DX": 0.0, "DY": 0.0, "DZ": 0.0}])
    weight = run("AFFE_CHAR_MECA", ctx, MODELE=model,
                 PESANTEUR=[{"GRAVITE": g, "DIRECTION": (0.0, 0.0, -1.0)}])
    rigi = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CARA_ELEM=cara,
               CHAM_MATER=material, CHARGE=(clamp,))
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(rigi,))
    vectors = run("CALC_VECT_ELEM", ctx, CHARGE=(weight,), CARA_ELEM=cara,
                  CHAM_MATER=material)
    force = run("ASSE_VECTEUR", ctx, VECT_ELEM=(vectors,), NUME_DDL=numbering)
    cell = rho * math.pi * radius ** 2 * 0.5 * g  # one cell of length 0.5
    dz = np.asarray([force.values[numbering.index(n, "DZ")] for n in range(5)])
    np.testing.assert_allclose(dz, -cell * np.asarray([0.5, 1.0, 1.0, 1.0, 0.5]), rtol=1e-12)
    assert sum(dz) == pytest.approx(-rho * math.pi * radius ** 2 * 2.0 * g, rel=1e-12)


def test_refusals():
    ctx = context()
    model, cara, blocked = chain_structure(ctx)
    code, _, hint = error_of(lambda: run("AFFE_CHAR_MECA", ctx, MODELE=model, PESANTEUR=[
        {"GRAVITE": 9.81, "DIRECTION": (0.0, 0.0, 0.0)}]))
    assert code == "E-PESANTEUR-DIRECTION" and "DIRECTION" in hint
    weight = run("AFFE_CHAR_MECA", ctx, MODELE=model,
                 PESANTEUR=[{"GRAVITE": 9.81, "DIRECTION": (1.0, 0.0, 0.0)}])
    rigi = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CARA_ELEM=cara,
               CHARGE=(blocked,))
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(rigi,))
    vectors = run("CALC_VECT_ELEM", ctx, CHARGE=(weight,))
    code, _, _ = error_of(lambda: run("ASSE_VECTEUR", ctx, VECT_ELEM=(vectors,),
                                      NUME_DDL=numbering))
    assert code == "E-PESANTEUR-MASS"
