"""CALC_CHAMP SIPM_ELNO on a beam along Y, against closed forms, and TEST_RESU on it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support.beams import beam_model, line
from support.context import context as with_store
from support.structure import run

from ressort.base.concepts import PhysicalTransient
from ressort.base.diagnostics import DeckError
from ressort.commands.stresses import calc_champ
from ressort.commands.testing import run_test_resu

E, NU, RHO, R, L = 2.0e11, 0.3, 7800.0, 0.1, 2.0
AREA, INERTIA = math.pi * R**2, math.pi * R**4 / 4


def beam_result():
    """One POU_D_E cell N1 → N2 along Y; order 1: N2 stretched by δ along the axis;
    order 2: no displacement, a uniform transverse acceleration a along X."""
    ctx, model, materials, cara = beam_model(
        line(1, L, direction=(0.0, 1.0, 0.0)), "POU_D_E",
        {"SECTION": "CERCLE", "CARA": ("R",), "VALE": (R,)},
        {"E": E, "NU": NU, "RHO": RHO})
    k_el = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CHAM_MATER=materials,
               CARA_ELEM=cara, CHARGE=())
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(k_el,))
    depl, acce = np.zeros((2, len(numbering.dofs))), np.zeros((2, len(numbering.dofs)))
    delta, a = 1.0e-4, 3.0
    depl[0, numbering.index(1, "DY")] = delta
    for node in (0, 1):
        acce[1, numbering.index(node, "DX")] = a
    result = PhysicalTransient(numbering=numbering, instants=np.array([0.1, 0.2]),
                               fields={"DEPL": depl, "ACCE": acce})
    result.name = "RESU"
    return ctx, model, materials, cara, result, delta, a


def test_sipm_elno_of_a_stretched_and_an_accelerated_beam() -> None:
    ctx, model, materials, cara, result, delta, a = beam_result()
    out = calc_champ({"RESULTAT": result, "MODELE": model, "CHAM_MATER": materials,
                      "CARA_ELEM": cara, "CONTRAINTE": ("SIPM_ELNO",)}, ctx)
    field = out.elno["SIPM_ELNO"]
    assert field.components == ("SIXXMIN", "SIXXMAX") and field.values.shape == (2, 1, 2, 2)
    # order 1: pure traction E δ / L at both nodes, no bending
    np.testing.assert_allclose(field.values[0], E * delta / L, rtol=1e-10)
    # order 2: consistent mass of a rigid translation: end moments ρ A L² a / 12
    bending = R / INERTIA * RHO * AREA * L**2 * a / 12.0
    np.testing.assert_allclose(field.values[1, 0, :, 1], bending, rtol=1e-10)
    np.testing.assert_allclose(field.values[1, 0, :, 0], -bending, rtol=1e-10)
    assert list(out.order_numbers) == [1, 2] and set(out.fields) == {"DEPL", "ACCE"}

    out.name = "STRESS"
    tested = with_store()
    run_test_resu({"RESU": [{"RESULTAT": out, "INST": 0.2, "NOM_CHAM": "SIPM_ELNO",
                             "MAILLE": "S1", "NOEUD": "N2", "NOM_CMP": "SIXXMAX",
                             "VALE_CALC": (bending,)}]}, tested)
    assert [t.ok for t in tested.tests] == [True]
    with pytest.raises(DeckError) as error:
        run_test_resu({"RESU": [{"RESULTAT": out, "INST": 0.2, "NOM_CHAM": "SIPM_ELNO",
                                 "MAILLE": "S1", "NOEUD": "N2", "NOM_CMP": "SIXX",
                                 "VALE_CALC": (1.0,)}]}, with_store())
    assert error.value.diagnostics[0].code == "E-TEST-CMP"


def test_without_acceleration_the_inertia_is_left_out_with_a_warning() -> None:
    ctx, model, materials, cara, result, delta, _ = beam_result()
    result.fields.pop("ACCE")
    out = calc_champ({"RESULTAT": result, "CHAM_MATER": materials, "CARA_ELEM": cara,
                      "CONTRAINTE": ("SIPM_ELNO",)}, ctx)
    np.testing.assert_allclose(out.elno["SIPM_ELNO"].values[1], 0.0, atol=1e-6)
    assert any(d.code == "W-CALC-CHAMP-ACCE" for d in ctx.messages)


def test_the_elno_field_goes_to_the_results_store_and_back() -> None:
    from support.context import memory_store

    from ressort.store.views import read_back

    ctx, model, materials, cara, result, _, _ = beam_result()
    out = calc_champ({"RESULTAT": result, "CHAM_MATER": materials, "CARA_ELEM": cara,
                      "CONTRAINTE": ("SIPM_ELNO",)}, ctx)
    out.name = "STRESS"
    store = memory_store()
    store.put("STRESS", out, command="CALC_CHAMP")
    stored = store.get("STRESS")
    assert list(stored.array("SIPM_ELNO/cells")) == [0]
    view = read_back(out, store)
    np.testing.assert_array_equal(view.elno["SIPM_ELNO"].values, out.elno["SIPM_ELNO"].values)
