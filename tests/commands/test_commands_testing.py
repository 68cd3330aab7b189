"""TEST_RESU / TEST_FONCTION: extraction per concept type, comparisons, tolerances."""

from __future__ import annotations

import numpy as np
import pytest
from support.context import context, memory_store
from support.diagnostics import error_of

from ressort.base.concepts import (
    DofNumbering,
    Formula,
    Function,
    GeneralizedVector,
    Mesh,
    ModalBasis,
    Model,
    NodalField,
)
from ressort.base.diagnostics import DeckError, Span
from ressort.commands import testing
from ressort.commands.context import RunContext

INSTANTS = np.array([0.13, 0.2684, 0.3902, 0.531])
DX_NO1 = np.array([-3.5435e-3, 5.965776e-3, -3.78001303e-3, 5.61641064e-3])


class FakeTransient:
    """The dyna_trans protocol TEST_RESU reads: instants, field(), numbering."""

    type_name = "dyna_trans"

    def __init__(self, numbering, fields, parameters=None):
        self.name = "DYNATRAN"
        self.numbering = numbering
        self.instants = INSTANTS.copy()
        self._fields = fields
        self.parameters = parameters or {}

    def field(self, nom_cham):
        return self._fields[nom_cham]


class FakeGeneralized:
    """The tran_gene protocol: instants and generalized(nom_cham) -> (n_inst, n_modes)."""

    type_name = "tran_gene"

    def __init__(self, values):
        self.name = "DYNAMOD1"
        self.instants = INSTANTS.copy()
        self._values = values

    def generalized(self, nom_cham):
        return {"DEPL": self._values}[nom_cham]


def numbering() -> DofNumbering:
    mesh = Mesh(node_names=["NO1", "NO2"], coords=np.zeros((2, 3)), cell_names=[],
                cell_types=[], cell_nodes=[], groups_no={"TIP": [0], "BOTH": [0, 1]})
    model = Model(mesh=mesh, elements=[], node_components={0: ("DX", "DY", "DZ"),
                                                            1: ("DX", "DY", "DZ")})
    dofs = [(n, c) for n in (0, 1) for c in ("DX", "DY", "DZ")]
    return DofNumbering(model=model, dofs=dofs, blocked=np.zeros(6, dtype=bool),
                        imposed_values=np.zeros(6))


def transient() -> FakeTransient:
    depl = np.zeros((4, 6))
    depl[:, 0] = DX_NO1
    depl[:, 3] = [1.0, 2.0, 3.0, 4.0]  # NO2 DX
    return FakeTransient(numbering(), {"DEPL": depl}, {"PAS": np.full(4, 1e-5)})


def make_ctx(store=None, command: str = "TEST_RESU") -> RunContext:
    return context("sdnd111a.comm", command=command, span=Span("sdnd111a.comm", 212, 1, 220, 10),
                   store=store)


def resu(**keywords) -> dict:
    occurrence = {"RESULTAT": transient(), "NOM_CHAM": "DEPL", "NOEUD": ("NO1",),
                  "NOM_CMP": "DX", "VALE_ABS": "NON"}
    occurrence.update(keywords)
    return occurrence


def run_resu(*occurrences, store=None) -> RunContext:
    ctx = make_ctx(store)
    testing.run_test_resu({"RESU": list(occurrences)}, ctx)
    return ctx


# ----------------------------------------------------------------------------- comparisons


def test_vale_calc_is_one_non_regression_comparison_with_tole_machine():
    store = memory_store()
    ctx = run_resu(resu(NUME_ORDRE=1, VALE_CALC=-3.5435000000000002e-3,
                        TOLE_MACHINE=(1e-3,)), store=store)
    (outcome,) = ctx.tests
    assert outcome.ok and outcome.reference == "NON_REGRESSION"
    assert outcome.value == DX_NO1[0] and outcome.error == 0.0
    assert outcome.tolerance == 1e-3 and outcome.criterion == "RELATIF"
    assert outcome.span == ctx.current_span and outcome.command == "TEST_RESU"
    assert outcome.extracted == {"RESULTAT": "DYNATRAN", "NUME_ORDRE": 1, "INST": 0.13,
                                 "NOM_CHAM": "DEPL", "NOEUD": "NO1", "NOM_CMP": "DX"}
    assert "DYNATRAN" in outcome.what and "NO1" in outcome.what and "DX" in outcome.what
    (row,) = store.tests()
    assert row["value"] == outcome.value and row["verdict"] == "OK"


def test_default_tole_machine_is_one_in_a_million():
    value = DX_NO1[1]
    ctx = run_resu(resu(NUME_ORDRE=2, VALE_CALC=value * (1 + 2e-6)),
                   resu(NUME_ORDRE=2, VALE_CALC=value * (1 + 0.5e-6)))
    failing, passing = ctx.tests
    assert not failing.ok and failing.status == "NOOK"
    assert failing.error == pytest.approx(abs(value * 2e-6) / abs(value * (1 + 2e-6)),
                                          rel=1e-6)
    assert passing.ok and passing.tolerance == 1e-6


def test_reference_value_is_a_second_separate_comparison_with_precision():
    ctx = run_resu(resu(NUME_ORDRE=2, VALE_CALC=5.96577600e-03, VALE_REFE=5.99203e-3,
                        REFERENCE="NON_DEFINI", PRECISION=5e-3, LEGENDE="parabolic"))
    regression, reference = ctx.tests
    assert regression.reference == "NON_REGRESSION" and regression.tolerance == 1e-6
    assert regression.ok and regression.legend == "parabolic"
    assert reference.reference == "NON_DEFINI" and reference.tolerance == 5e-3
    assert reference.expected == 5.99203e-3
    assert reference.error == pytest.approx(abs(5.965776e-3 - 5.99203e-3) / 5.99203e-3,
                                            rel=1e-12)
    assert reference.ok  # 0.438 % < 0.5 %
    ctx = run_resu(resu(NUME_ORDRE=2, VALE_CALC=5.96577600e-03, VALE_REFE=5.99203e-3,
                        REFERENCE="ANALYTIQUE", PRECISION=1e-3))
    assert [t.ok for t in ctx.tests] == [True, False]


def test_absolute_criterion_and_relative_against_zero():
    ctx = run_resu(resu(NUME_ORDRE=3, VALE_CALC=-3.7800e-3, CRITERE=("ABSOLU",),
                        TOLE_MACHINE=(2e-8,)),
                   resu(NUME_ORDRE=3, VALE_CALC=-3.7800e-3, CRITERE=("ABSOLU",),
                        TOLE_MACHINE=(1e-9,)))
    loose, tight = ctx.tests
    assert loose.error == pytest.approx(1.303e-8, rel=1e-6) and loose.criterion == "ABSOLU"
    assert loose.ok and not tight.ok
    zero = testing.compare(0.0, (0.0,), 1e-6, "RELATIF")
    assert zero == (0.0, 0.0, 0.0, True)
    tiny = testing.compare(1e-20, (0.0,), 1e-6, "RELATIF")
    assert tiny[3] is False and tiny[2] == float("inf")
    assert testing.compare(1e-20, (0.0,), 1e-6, "ABSOLU")[3] is True


def test_nearest_of_several_expected_values_and_vale_abs():
    ctx = run_resu(resu(NUME_ORDRE=1, VALE_CALC=(3.5435e-3, -3.5435e-3)),
                   resu(NUME_ORDRE=1, VALE_CALC=3.5435e-3, VALE_ABS="OUI"))
    nearest, absolute = ctx.tests
    assert nearest.ok and nearest.expected == -3.5435e-3
    assert absolute.ok and absolute.value == 3.5435e-3


def test_integer_and_complex_expected_values():
    basis = modes()
    ctx = run_resu({"RESULTAT": basis, "FREQ": 2.0, "PARA": "NUME_MODE", "VALE_CALC_I": 2})
    assert ctx.tests[0].ok and ctx.tests[0].value == 2 and isinstance(ctx.tests[0].value, int)
    ctx = run_resu(resu(NUME_ORDRE=1, VALE_CALC_C=("RI", -3.5435e-3, 0.0)),
                   resu(NUME_ORDRE=1, VALE_CALC_C=complex(-3.5435e-3, 1e-3)))
    exact, off = ctx.tests
    assert exact.ok and exact.expected == complex(-3.5435e-3, 0.0)
    assert not off.ok and off.error == pytest.approx(1e-3 / abs(complex(-3.5435e-3, 1e-3)))


def test_a_nan_value_is_never_ok():
    outcome = testing.compare(float("nan"), (1.0,), 1e-6, "RELATIF")
    assert outcome[3] is False


# ----------------------------------------------------------------------------- instants


def test_inst_is_matched_within_a_relative_millionth_by_default():
    ctx = run_resu(resu(INST=0.2684 * (1 + 5e-7), VALE_CALC=DX_NO1[1]))
    assert ctx.tests[0].ok and ctx.tests[0].extracted["NUME_ORDRE"] == 2
    code, message, hint = error_of(lambda: run_resu(resu(INST=0.27, VALE_CALC=1.0)))
    assert code == "E-TEST-ORDER" and "0.27" in message
    assert hint and "0.2684 (order 2)" in hint and "0.3902 (order 3)" in hint


def test_second_tolerance_and_criterion_select_instants():
    ctx = run_resu(resu(INST=0.3, VALE_CALC=DX_NO1[1], TOLE_MACHINE=(1e-6, 0.05),
                        CRITERE=("RELATIF", "ABSOLU")))
    assert ctx.tests[0].extracted["NUME_ORDRE"] == 2
    code, message, hint = error_of(lambda: run_resu(resu(
        INST=0.3, VALE_CALC=1.0, TOLE_MACHINE=(1e-6, 0.1), CRITERE=("RELATIF", "ABSOLU"))))
    assert code == "E-TEST-ORDER" and "2 stored instants" in message and "NUME_ORDRE" in hint


def test_order_out_of_range_and_parameters():
    code, message, _ = error_of(lambda: run_resu(resu(NUME_ORDRE=5, VALE_CALC=1.0)))
    assert code == "E-TEST-ORDER" and "1 to 4" in message
    ctx = run_resu({"RESULTAT": transient(), "NUME_ORDRE": 3, "PARA": "INST",
                    "VALE_CALC": 0.3902},
                   {"RESULTAT": transient(), "NUME_ORDRE": 3, "PARA": "PAS", "VALE_CALC": 1e-5})
    assert [t.ok for t in ctx.tests] == [True, True]
    code, _, hint = error_of(lambda: run_resu({"RESULTAT": transient(), "NUME_ORDRE": 1,
                                               "PARA": "INSTT", "VALE_CALC": 1.0}))
    assert code == "E-TEST-PARA" and "'INST'" in hint


# ----------------------------------------------------------------------------- places


def test_unknown_node_component_field_get_suggestions():
    code, message, hint = error_of(lambda: run_resu(resu(NUME_ORDRE=1, NOEUD=("N01",),
                                                         VALE_CALC=1.0)))
    assert code == "E-TEST-NODE" and "N01" in message and "'NO1'" in hint
    code, message, hint = error_of(lambda: run_resu(resu(NUME_ORDRE=1, NOM_CMP="dx",
                                                         VALE_CALC=1.0)))
    assert code == "E-TEST-CMP" and "'DX'" in hint
    code, _, hint = error_of(lambda: run_resu(resu(NUME_ORDRE=1, NOM_CMP="DRX",
                                                   VALE_CALC=1.0)))
    assert code == "E-TEST-CMP" and "DX, DY, DZ" in hint
    code, message, _ = error_of(lambda: run_resu(resu(NUME_ORDRE=1, NOM_CHAM="VITE",
                                                      VALE_CALC=1.0)))
    assert code == "E-TEST-FIELD" and "VITE" in message


def test_group_no_must_hold_one_node():
    occurrence = resu(NUME_ORDRE=1, GROUP_NO=("TIP",), VALE_CALC=DX_NO1[0])
    del occurrence["NOEUD"]
    ctx = run_resu(occurrence)
    assert ctx.tests[0].ok and ctx.tests[0].extracted["NOEUD"] == "NO1"
    occurrence = resu(NUME_ORDRE=1, GROUP_NO=("BOTH",), VALE_CALC=1.0)
    del occurrence["NOEUD"]
    code, message, _ = error_of(lambda: run_resu(occurrence))
    assert code == "E-TEST-NODE" and "2 nodes" in message
    occurrence = resu(NUME_ORDRE=1, GROUP_NO=("TOP",), VALE_CALC=1.0)
    del occurrence["NOEUD"]
    code, _, hint = error_of(lambda: run_resu(occurrence))
    assert code == "E-TEST-NODE" and "'TIP'" in hint


def test_type_test_summaries():
    ctx = run_resu(resu(NUME_ORDRE=2, TYPE_TEST="SOMM_ABS", VALE_CALC=5.965776e-3 + 2.0),
                   resu(NUME_ORDRE=2, TYPE_TEST="MAX", NOM_CMP="DX", VALE_CALC=2.0),
                   resu(NUME_ORDRE=1, TYPE_TEST="MIN", VALE_CALC=-3.5435e-3))
    assert all(t.ok for t in ctx.tests)


# ----------------------------------------------------------------------------- other types


def modes() -> ModalBasis:
    shapes = np.zeros((6, 2))
    shapes[0, 0], shapes[3, 1] = 0.2, -0.5
    return ModalBasis(numbering=numbering(), frequencies=np.array([1.0, 2.0]),
                      omega2=(2 * np.pi * np.array([1.0, 2.0])) ** 2, shapes=shapes,
                      mass_gene=np.array([25.0, 4.0]), stiffness_gene=np.array([987.0, 631.0]))


def test_mode_meca_parameters_and_shapes():
    basis = modes()
    basis.name = "MODES"
    ctx = run_resu({"RESULTAT": basis, "NUME_MODE": 2, "PARA": "FREQ", "VALE_CALC": 2.0},
                   {"RESULTAT": basis, "NUME_ORDRE": 1, "PARA": "MASS_GENE", "VALE_CALC": 25.0},
                   {"RESULTAT": basis, "FREQ": 1.0, "NOM_CHAM": "DEPL", "NOEUD": ("NO1",),
                    "NOM_CMP": "DX", "VALE_CALC": 0.2},
                   {"RESULTAT": basis, "NUME_MODE": 2, "NOM_CHAM": "DEPL", "NOEUD": ("NO2",),
                    "NOM_CMP": "DX", "VALE_CALC": -0.5})
    assert all(t.ok for t in ctx.tests)
    assert ctx.tests[2].extracted["NUME_MODE"] == 1
    code, _, hint = error_of(lambda: run_resu({"RESULTAT": basis, "NUME_MODE": 1,
                                               "PARA": "FREQQ", "VALE_CALC": 1.0}))
    assert code == "E-TEST-PARA" and "'FREQ'" in hint
    code, message, _ = error_of(lambda: run_resu({"RESULTAT": basis, "NUME_MODE": 3,
                                                  "PARA": "FREQ", "VALE_CALC": 1.0}))
    assert "1 to 2" in message


def test_cham_no_and_gene_occurrences():
    field = NodalField(numbering=numbering(), values=np.arange(6, dtype=float))
    field.name = "DEPLPHY1"
    vector = GeneralizedVector(basis=modes(), values=np.array([0.5, -2.0]))
    history = FakeGeneralized(np.column_stack([INSTANTS * 10, INSTANTS * 100]))
    ctx = make_ctx()
    testing.run_test_resu({
        "CHAM_NO": [{"CHAM_GD": field, "NOEUD": "NO2", "NOM_CMP": "DY", "VALE_CALC": 4.0,
                     "TOLE_MACHINE": 1e-6, "CRITERE": "RELATIF"}],
        "GENE": [{"RESU_GENE": vector, "NUME_CMP_GENE": 2, "VALE_CALC": -2.0},
                 {"RESU_GENE": history, "NOM_CHAM": "DEPL", "NUME_CMP_GENE": 2, "INST": 0.3902,
                  "VALE_CALC": 39.02}],
    }, ctx)
    assert [t.ok for t in ctx.tests] == [True, True, True]
    assert ctx.tests[0].extracted["CHAM_GD"] == "DEPLPHY1"
    assert ctx.tests[2].extracted["NUME_ORDRE"] == 3
    code, message, _ = error_of(lambda: testing.run_test_resu(
        {"GENE": [{"RESU_GENE": vector, "NUME_CMP_GENE": 3, "VALE_CALC": 1.0}]}, make_ctx()))
    assert code == "E-TEST-GENE" and "1 to 2" in message


def test_no_expected_value_or_nothing_to_test_is_an_error():
    code, _, hint = error_of(lambda: run_resu(resu(NUME_ORDRE=1)))
    assert code == "E-TEST-EXPECTED" and "VALE_CALC" in hint
    code, _, _ = error_of(lambda: testing.run_test_resu({"RESU": []}, make_ctx()))
    assert code == "E-TEST-EMPTY"


# ----------------------------------------------------------------------------- TEST_FONCTION


def test_test_fonction_on_functions_and_formulas():
    ramp = Function(parameter="INST", result="TOUTRESU", abscissae=np.array([0.0, 2.0]),
                    ordinates=np.array([0.0, 10.0]))
    ramp.name = "RAMP"
    surface = Formula(parameters=("X", "Y"), expression="X + 10*Y",
                      evaluate=lambda X, Y: X + 10 * Y)
    surface.name = "SURF"
    ctx = make_ctx(command="TEST_FONCTION")
    testing.run_test_fonction({"VALEUR": [
        {"FONCTION": ramp, "VALE_PARA": 0.5, "VALE_CALC": (2.5,), "TOLE_MACHINE": 1e-6,
         "CRITERE": "RELATIF"},
        {"FONCTION": surface, "NOM_PARA": ("Y", "X"), "VALE_PARA": (1.0, 2.0),
         "VALE_CALC": (12.0,), "REFERENCE": "ANALYTIQUE", "VALE_REFE": (12.01,),
         "PRECISION": 1e-2},
    ]}, ctx)
    first, second, third = ctx.tests
    assert first.ok and first.command == "TEST_FONCTION" and first.extracted["INST"] == 0.5
    assert second.ok and third.reference == "ANALYTIQUE" and third.ok
    code, message, _ = error_of(lambda: testing.run_test_fonction({"VALEUR": [
        {"FONCTION": ramp, "VALE_PARA": 3.0, "VALE_CALC": (1.0,)}]}, ctx))
    assert code == "E-FUNCTION-DOMAIN" and "INST = 3" in message
    code, _, _ = error_of(lambda: testing.run_test_fonction({"VALEUR": [
        {"FONCTION": surface, "VALE_PARA": 1.0, "VALE_CALC": (1.0,)}]}, ctx))
    assert code == "E-TEST-FUNCTION"


def test_the_engines_own_transient_concepts_follow_the_protocol():
    from ressort.base.concepts import GeneralizedTransient, PhysicalTransient

    fake = transient()
    physical = PhysicalTransient(numbering=fake.numbering, instants=INSTANTS.copy(),
                                 fields={"DEPL": fake.field("DEPL")})
    physical.name = "DYNATRAN"
    generalized = GeneralizedTransient(basis=modes(), chocs=[], columns={
        "INST": INSTANTS.copy(), "ORDRE": np.arange(INSTANTS.size) * 10,
        "DEPL": np.column_stack([INSTANTS, -INSTANTS])})
    generalized.name = "DYNAMOD1"
    ctx = make_ctx()
    testing.run_test_resu({
        "RESU": [resu(RESULTAT=physical, INST=0.531, VALE_CALC=5.61641064e-3)],
        "GENE": [{"RESU_GENE": generalized, "NOM_CHAM": "DEPL", "NUME_CMP_GENE": 2,
                  "NUME_ORDRE": 1, "VALE_CALC": -0.13},  # a tran_gene's NUME_ORDRE: a rank
                 {"RESU_GENE": generalized, "NOM_CHAM": "DEPL", "NUME_CMP_GENE": 1,
                  "NUME_ORDRE": 2, "VALE_CALC": float(INSTANTS[1])}],
    }, ctx)
    assert [t.ok for t in ctx.tests] == [True, True, True]
    # the stored order numbers (step numbers 0, 10, 20...) are not what NUME_ORDRE counts:
    # order 10 would be the 10th archived instant, which this short transient lacks
    with pytest.raises(DeckError) as beyond:
        testing.run_test_resu({"GENE": [{"RESU_GENE": generalized, "NOM_CHAM": "DEPL",
                                         "NUME_CMP_GENE": 1, "NUME_ORDRE": INSTANTS.size + 1,
                                         "VALE_CALC": 0.0}]}, make_ctx())
    assert beyond.value.diagnostics[0].code == "E-TEST-ORDER"
    code, _, hint = error_of(lambda: run_resu(resu(RESULTAT=physical, NUME_ORDRE=1,
                                                   NOM_CHAM="DEPLL", VALE_CALC=1.0)))
    assert code == "E-TEST-FIELD" and "'DEPL'" in hint


def test_outcomes_land_in_the_real_results_store(tmp_path):
    from ressort.store.hdf5 import ResultsStore

    with ResultsStore(tmp_path / "run.h5", deck_path="sdnd111a.comm") as store:
        ctx = run_resu(resu(NUME_ORDRE=1, VALE_CALC=-3.5435e-3),
                       resu(NUME_ORDRE=2, VALE_CALC=1.0),
                       {"RESULTAT": modes(), "NUME_MODE": 1, "PARA": "NUME_MODE",
                        "VALE_CALC_I": 1}, store=store)
        rows = store.tests()
    assert len(rows) == len(ctx.tests) == 3
    assert [row["line"] for row in rows] == [212, 212, 212]
    assert rows[0]["value"] == ctx.tests[0].value and rows[1]["expected"] == 1.0


def test_an_instant_restored_outside_the_transient_cannot_be_tested():
    """REST_GENE_PHYS restores the nearest end past the transient (W-REST-INST-OUTSIDE);
    the reference never tested such an instant, and TEST_RESU refuses to (E-TEST-OUTSIDE)."""
    from ressort.base.concepts import PhysicalTransient

    fake = transient()
    physical = PhysicalTransient(numbering=fake.numbering, instants=INSTANTS.copy(),
                                 fields={"DEPL": fake.field("DEPL")},
                                 outside=(float(INSTANTS[-1]),))
    physical.name = "DYNATRAN"
    ctx = run_resu(resu(RESULTAT=physical, INST=float(INSTANTS[0]), VALE_CALC=DX_NO1[0]))
    assert [t.ok for t in ctx.tests] == [True]  # inside: tested as usual
    code, message, _ = error_of(lambda: run_resu(resu(
        RESULTAT=physical, INST=float(INSTANTS[-1]), VALE_CALC=DX_NO1[-1])))
    assert code == "E-TEST-OUTSIDE" and "outside the computed transient" in message
    code, _, _ = error_of(lambda: run_resu(resu(RESULTAT=physical, NUME_ORDRE=4,
                                                VALE_CALC=DX_NO1[-1])))
    assert code == "E-TEST-OUTSIDE"
