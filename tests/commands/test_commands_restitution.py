"""REST_GENE_PHYS on a transient built by hand: every way of choosing instants."""

from __future__ import annotations

import numpy as np
import pytest
from support.context import context
from support.structure import mesh

from ressort.base.concepts import GeneralizedTransient, ModalBasis, RealList
from ressort.base.diagnostics import DeckError
from ressort.catalog import bind
from ressort.commands import load_all
from ressort.commands.context import RunContext
from ressort.commands.restitution import rest_gene_phys


def one_mode() -> ModalBasis:
    """One node moving along X on a spring: a single mode, unit shape on N1 DX."""
    ctx = context()
    commands = load_all()

    def call(name: str, **keywords):
        return commands[name](bind(name, keywords), ctx)

    model = call("AFFE_MODELE", MAILLAGE=mesh([(0.0, 0.0, 0.0)]),
                 AFFE={"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": "DIS_T"})
    cara = call("AFFE_CARA_ELEM", MODELE=model,
                DISCRET=({"MAILLE": "P1", "CARA": "K_T_D_N", "VALE": (100.0, 1.0, 1.0)},
                         {"MAILLE": "P1", "CARA": "M_T_D_N", "VALE": 1.0}))
    fixed = call("AFFE_CHAR_MECA", MODELE=model, DDL_IMPO={"NOEUD": "N1", "DY": 0.0,
                                                           "DZ": 0.0})
    k_el = call("CALC_MATR_ELEM", OPTION="RIGI_MECA", MODELE=model, CARA_ELEM=cara,
                CHARGE=fixed)
    m_el = call("CALC_MATR_ELEM", OPTION="MASS_MECA", MODELE=model, CARA_ELEM=cara,
                CHARGE=fixed)
    numbering = call("NUME_DDL", MATR_RIGI=k_el)
    return call("MODE_ITER_SIMULT",
                MATR_RIGI=call("ASSE_MATRICE", MATR_ELEM=k_el, NUME_DDL=numbering),
                MATR_MASS=call("ASSE_MATRICE", MATR_ELEM=m_el, NUME_DDL=numbering),
                CALC_FREQ={"OPTION": "PLUS_PETITE", "NMAX_FREQ": 1})


BASIS = one_mode()


def transient() -> GeneralizedTransient:
    """q(t) = t² on the single mode, archived every 0.1 s from 0 to 1 s."""
    basis = BASIS
    t = np.round(np.arange(11) * 0.1, 12)
    columns = {"INST": t, "ORDRE": np.arange(11) * 10, "DEPL": (t**2)[:, None],
               "VITE": (2 * t)[:, None], "ACCE": np.full((11, 1), 2.0)}
    return GeneralizedTransient(basis=basis, chocs=[], columns=columns)


def restore(ctx: RunContext | None = None, **args):
    ctx = ctx or context(command="REST_GENE_PHYS")
    return rest_gene_phys({"RESU_GENE": transient(), "NOM_CHAM": ("DEPL", "VITE"), **args}, ctx)


def dx_of_no1(result, field: str = "DEPL") -> np.ndarray:
    dof = result.numbering.index(0, "DX")
    return result.fields[field][:, dof]


def test_linear_interpolation_between_archived_instants() -> None:
    result = restore(LIST_INST=RealList(values=np.array([0.25, 0.1, 0.95])), INTERPOL="LIN")
    scale = 1.0  # the mode is normalised to a unit largest component
    # between 0.2 and 0.3: 0.04 + 0.5·(0.09 − 0.04); exact at 0.1; between 0.9 and 1.0
    assert dx_of_no1(result) / scale == pytest.approx([0.065, 0.01, 0.905])
    assert list(result.order_numbers) == [1, 2, 3]
    assert list(result.instants) == [0.25, 0.1, 0.95]
    assert dx_of_no1(result, "VITE") / scale == pytest.approx([0.5, 0.2, 1.9])


def test_matching_archived_instants_without_interpolation() -> None:
    result = restore(INST=(0.3, 0.7000000001), INTERPOL="NON", CRITERE="RELATIF",
                     PRECISION=1e-6)
    assert list(result.instants) == pytest.approx([0.3, 0.7])
    with pytest.raises(DeckError) as error:
        restore(INST=(0.25,), INTERPOL="NON", CRITERE="RELATIF", PRECISION=1e-6)
    assert "was not archived" in error.value.diagnostics[0].message
    assert "INTERPOL='LIN'" in error.value.diagnostics[0].hint


def test_absolute_criterion() -> None:
    result = restore(INST=(0.31,), INTERPOL="NON", CRITERE="ABSOLU", PRECISION=0.02)
    assert list(result.instants) == pytest.approx([0.3])


def test_order_numbers_and_every_instant() -> None:
    by_order = restore(NUME_ORDRE=(0, 50, 100))  # the step numbers stored in ORDRE
    assert list(by_order.instants) == pytest.approx([0.0, 0.5, 1.0])
    every = restore(TOUT_INST="OUI")
    assert len(every.instants) == 11
    with pytest.raises(DeckError) as error:
        restore(NUME_ORDRE=(11,))
    assert "was not archived" in error.value.diagnostics[0].message
    assert "0, 10, 20, 30, …, 100" in error.value.diagnostics[0].hint


@pytest.mark.parametrize("interpol", ["LIN", "NON"])
def test_instant_outside_the_computed_interval_restores_the_nearest_end(interpol) -> None:
    """The reference's leniency: past the end (or before the start) the fields of the
    nearest end are restored, with a warning; the instant asked for labels them."""
    ctx = context(command="REST_GENE_PHYS")
    result = restore(ctx, INST=(0.5, 1.05, -0.2), INTERPOL=interpol)
    assert dx_of_no1(result) == pytest.approx([0.25, 1.0, 0.0])  # q = t², ends 0 and 1
    assert dx_of_no1(result, "VITE") == pytest.approx([1.0, 2.0, 0.0])
    assert list(result.instants) == pytest.approx([0.5, 1.05, -0.2])
    assert result.outside == (1.05, -0.2)
    warnings = [m for m in ctx.messages if m.code == "W-REST-INST-OUTSIDE"]
    assert len(warnings) == 1 and warnings[0].severity == "warning"
    assert "1.05" in warnings[0].message and "-0.2" in warnings[0].message
    assert "[0.0, 1.0]" in warnings[0].message
    # inside the interval nothing changes: an unarchived instant is still an error
    with pytest.raises(DeckError) as error:
        restore(INST=(0.25, 1.5), INTERPOL="NON")
    assert error.value.diagnostics[0].code == "E-REST-INST"


def test_linear_interpolation_takes_an_end_within_precision_as_the_reference() -> None:
    """extrac (2013): with INTERPOL='LIN', an instant within PRECISION of the last (or the
    first) archived instant takes that record as it is — not interpolated, not outside
    (sdnl105c asks 1.0 of a transient whose summed steps end at 1 - 4e-11)."""
    ctx = context(command="REST_GENE_PHYS")
    result = restore(ctx, INST=(1.0 - 1e-7, 1.0 + 5e-7, 0.5), INTERPOL="LIN")
    assert dx_of_no1(result).tolist() == [1.0, 1.0, 0.25]  # q = t²: the record at 1.0
    assert result.outside == () and not ctx.messages
    ctx = context(command="REST_GENE_PHYS")
    result = restore(ctx, INST=(1.05, -0.03), INTERPOL="LIN", CRITERE="ABSOLU",
                     PRECISION=0.06)
    assert dx_of_no1(result).tolist() == [1.0, 0.0] and not ctx.messages
    ctx = context(command="REST_GENE_PHYS")
    result = restore(ctx, INST=(1.0 + 2e-6,), INTERPOL="LIN")  # beyond 1e-6 relative
    assert result.outside == (1.0 + 2e-6,)
    assert [m.code for m in ctx.messages] == ["W-REST-INST-OUTSIDE"]


def test_a_stored_column_is_searched_block_by_block_as_numpy_would(tmp_path, monkeypatch):
    from ressort.commands import restitution
    from ressort.store.hdf5 import ResultsStore

    rows = 10_000
    instants = np.cumsum(np.random.default_rng(3).uniform(1e-4, 2e-4, rows))
    store = ResultsStore(tmp_path / "r.h5")
    writer = store.open_stream("T", "tran_gene", {}, {"INST": ((), "f8"), "ORDRE": ((), "i8")},
                               expected_rows=rows + 50)  # more expected than written
    for start in range(0, rows, 3000):
        writer.append(INST=instants[start:start + 3000],
                      ORDRE=3 * np.arange(start, min(start + 3000, rows)))
    writer.close()
    monkeypatch.setattr(restitution.SortedColumn, "STRIDE", 700)  # many blocks
    stored = GeneralizedTransient(basis=None, chocs=[], reader=store.get("T"), streamed=True)
    memory = GeneralizedTransient(basis=None, chocs=[], columns={"INST": instants})
    wanted = np.concatenate([instants[[0, 699, 700, 701, 4321, rows - 1]],
                             np.random.default_rng(4).uniform(instants[0], instants[-1], 40),
                             [instants[0] - 1.0, instants[-1] + 1.0]])
    for side in ("left", "right"):
        expected = np.searchsorted(instants, wanted, side=side)
        assert restitution.SortedColumn(stored, "INST").searchsorted(wanted, side).tolist() \
            == expected.tolist()
        assert restitution.SortedColumn(memory, "INST").searchsorted(wanted, side).tolist() \
            == expected.tolist()
    column = restitution.SortedColumn(stored, "INST")
    assert len(column) == rows and column.first == instants[0] and column.last == instants[-1]
    picked = np.array([9000, 3, 3, 5000, 0])
    assert column.at(picked).tolist() == instants[picked].tolist()
    assert store.get("T").shape("INST") == (rows,)  # the extra expected rows were trimmed
    store.close("ok")


# ----------------------------------------------------------------------------- part of the mesh


def three_node_basis() -> ModalBasis:
    """Three nodes: N1, N3 with DX DY DZ (DIS_T), N2 with six dofs; two arbitrary modes.

    The dofs are listed N3 first on purpose: the restricted profile must be in mesh
    order whatever order the whole numbering lists them in.
    """
    from ressort.base.concepts import COMPONENTS, DofNumbering, Model

    on = mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0)], segments=((0, 1), (1, 2)),
              groups_no={"END": [2, 0]}, groups_ma={"LEFT": [3]})
    carried = {0: COMPONENTS[:3], 1: COMPONENTS, 2: COMPONENTS[:3]}
    model = Model(mesh=on, elements=[], node_components=carried)
    dofs = [(n, c) for n in (2, 0, 1) for c in carried[n]]
    blocked = np.array([c == "DZ" for _, c in dofs])
    numbering = DofNumbering(model=model, dofs=dofs, blocked=blocked,
                             imposed_values=np.zeros(len(dofs)))
    shapes = np.random.default_rng(7).normal(size=(len(dofs), 2))
    shapes[blocked] = 0.0
    return ModalBasis(numbering=numbering, frequencies=np.array([1.0, 2.0]),
                      omega2=np.array([1.0, 4.0]) * (2 * np.pi) ** 2, shapes=shapes,
                      mass_gene=np.ones(2), stiffness_gene=np.ones(2))


def two_mode_transient(basis: ModalBasis) -> GeneralizedTransient:
    t = np.arange(5) * 0.25
    q = np.column_stack([np.sin(t), t**2])
    return GeneralizedTransient(basis=basis, chocs=[], columns={
        "INST": t, "ORDRE": np.arange(5), "DEPL": q, "VITE": q + 1.0, "ACCE": q - 1.0})


@pytest.mark.parametrize("selection, expected_nodes", [
    ({"NOEUD": ("N3", "N1")}, [0, 2]),
    ({"GROUP_NO": ("END",)}, [0, 2]),
    ({"MAILLE": ("S2",)}, [1, 2]),
    ({"GROUP_MA": ("LEFT",), "NOEUD": ("N3",)}, [0, 1, 2]),
])
def test_a_part_of_the_mesh_holds_the_whole_values_at_its_dofs_in_mesh_order(
        selection, expected_nodes) -> None:
    basis = three_node_basis()
    result = two_mode_transient(basis)
    args = {"RESU_GENE": result, "NOM_CHAM": ("DEPL", "ACCE"), "TOUT_INST": "OUI"}
    whole = rest_gene_phys(args, context(command="REST_GENE_PHYS"))
    part = rest_gene_phys({**args, **selection}, context(command="REST_GENE_PHYS"))
    dofs = part.numbering.dofs
    assert sorted({n for n, _ in dofs}) == expected_nodes
    assert dofs == sorted(dofs, key=lambda d: (d[0], ("DX", "DY", "DZ", "DRX", "DRY",
                                                       "DRZ").index(d[1])))
    assert part.numbering.part_of is basis.numbering
    for name in ("DEPL", "ACCE"):
        for row, (node, component) in enumerate(dofs):
            column = basis.numbering.index(node, component)
            # the whole restitution, and independently Φ q at that dof
            np.testing.assert_array_equal(part.fields[name][:, row],
                                          whole.fields[name][:, column])
            np.testing.assert_allclose(part.fields[name][:, row],
                                       result.columns[name] @ basis.shapes[column])
    assert part.fields["DEPL"].shape == (5, len(dofs))


def test_orders_count_from_0_when_archived_instants_are_picked_from_the_first() -> None:
    basis = three_node_basis()
    result = two_mode_transient(basis)
    ctx = context(command="REST_GENE_PHYS")
    picked = rest_gene_phys({"RESU_GENE": result, "NOM_CHAM": "DEPL", "INST": (0.0, 0.5),
                             "INTERPOL": "NON"}, ctx)
    assert list(picked.order_numbers) == [0, 1]
    later = rest_gene_phys({"RESU_GENE": result, "NOM_CHAM": "DEPL", "INST": (0.25, 0.5),
                            "INTERPOL": "NON"}, ctx)
    assert list(later.order_numbers) == [1, 2]
    interpolated = rest_gene_phys({"RESU_GENE": result, "NOM_CHAM": "DEPL",
                                   "INST": (0.0, 0.5), "INTERPOL": "LIN"}, ctx)
    assert list(interpolated.order_numbers) == [1, 2]


def test_an_unknown_node_of_the_part_is_refused_with_a_hint() -> None:
    result = two_mode_transient(three_node_basis())
    with pytest.raises(DeckError) as error:
        rest_gene_phys({"RESU_GENE": result, "NOM_CHAM": "DEPL", "TOUT_INST": "OUI",
                        "NOEUD": ("N4",)}, context(command="REST_GENE_PHYS"))
    assert error.value.diagnostics[0].code == "E-UNKNOWN-NODE"
