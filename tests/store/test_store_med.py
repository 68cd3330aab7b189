"""MED output: what engine/formats/med_write.py and IMPR_RESU(FORMAT='MED') write, read back.

Every file is read back with medcoupling (the reader ParaView's MED plugin and Salome
use) and checked against the concepts; the expected MED connectivities are written out
by hand from the reference code's native→MED node tables, and the 3D ones are also
checked geometrically: a right-handed native cell must have a positive MED volume.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import h5py
import medcoupling as mc
import numpy as np
import pytest
from support.context import context, memory_store

from ressort.base.concepts import (
    DofNumbering,
    GeneralizedTransient,
    ModalBasis,
    Model,
    NodalField,
    PhysicalTransient,
)
from ressort.base.diagnostics import DeckError
from ressort.commands.context import RunContext
from ressort.commands.output import impr_resu
from ressort.formats import med_write as med
from ressort.formats.mail import read_mesh
from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"
GOLDEN = (1 + 5**0.5) / 2

# One cell of each type the brief names; 3D cells right-handed in the native convention
# (nodes 1-2-3 turn counter-clockwise seen from the apex / the top face).
MAIL = """TITRE
 one cell of each kind
FINSF
COOR_3D
A 0 0 0
B 1 0 0
C 1 1 0
D 0 1 0
E 0 0 1
F 1 0 1
G 1 1 1
H 0 1 1
M 0.5 0 0
FINSF
POI1
P1 A
FINSF
SEG2
S1 A B
FINSF
SEG3
S2 A B M
FINSF
TRIA3
T1 A B D
FINSF
QUAD4
Q1 A B C D
FINSF
TETRA4
V1 A B D E
FINSF
HEXA8
V2 A B C D E F G H
FINSF
GROUP_NO NOM = BOTTOM
A B C D
FINSF
GROUP_MA NOM = MIXED
P1 Q1 V2
FINSF
GROUP_MA NOM = EDGES
S1 S2
FINSF
FIN
"""


@pytest.fixture()
def mesh(tmp_path: Path):
    path = tmp_path / "cells.mail"
    path.write_text(MAIL)
    mesh = read_mesh(path)
    mesh.name = "CELLS"
    return mesh


def test_mesh_cells_groups_and_names_read_back(mesh, tmp_path: Path) -> None:
    out = tmp_path / "m.rmed"
    med.write_med(out, mesh, [])
    back = mc.MEDFileUMesh(str(out))
    assert back.getName() == "CELLS"
    assert np.allclose(back.getCoords().toNumPyArray(), mesh.coords)
    assert back.getCoords().getInfoOnComponents() == ["X", "Y", "Z"]
    assert [n.strip() for n in back.getNameFieldAtLevel(1).toStrList()] == mesh.node_names
    assert back.getNonEmptyLevels() == (0, -1, -2, -3)
    index = {name: i for i, name in enumerate(mesh.node_names)}
    expected = {  # level → [(MED type, MED connectivity by node name, cell name)]
        0: [(mc.NORM_TETRA4, "ADBE", "V1"), (mc.NORM_HEXA8, "ADCBEHGF", "V2")],
        -1: [(mc.NORM_TRI3, "ABD", "T1"), (mc.NORM_QUAD4, "ABCD", "Q1")],
        -2: [(mc.NORM_SEG2, "AB", "S1"), (mc.NORM_SEG3, "ABM", "S2")],
        -3: [(mc.NORM_POINT1, "A", "P1")],
    }
    for level, cells in expected.items():
        umesh = back.getMeshAtLevel(level)
        assert umesh.getNumberOfCells() == len(cells)
        for position, (kind, nodes, _) in enumerate(cells):
            assert umesh.getTypeOfCell(position) == kind
            assert umesh.getNodeIdsOfCell(position) == [index[n] for n in nodes]
        names = [n.strip() for n in back.getNameFieldAtLevel(level).toStrList()]
        assert names == [name for _, _, name in cells]
        numbers = back.getNumberFieldAtLevel(level).getValues()
        assert numbers == [mesh.cell_index(name) + 1 for _, _, name in cells]
    # right-handed native 3D cells are positive MED cells: unit tetra 1/6, unit cube 1
    volumes = back.getMeshAtLevel(0).getMeasureField(False).getArray().getValues()
    assert volumes == pytest.approx([1 / 6, 1.0])
    assert back.getNodeGroupArr("BOTTOM").getValues() == [0, 1, 2, 3]
    assert set(back.getGrpNonEmptyLevels("MIXED")) == {0, -1, -3}
    assert back.getGroupArr(0, "MIXED").getValues() == [1]  # V2 is the level's 2nd cell
    assert back.getGroupArr(-1, "MIXED").getValues() == [1]  # Q1
    assert back.getGroupArr(-3, "MIXED").getValues() == [0]  # P1
    assert back.getGroupArr(-2, "EDGES").getValues() == [0, 1]


def test_every_native_cell_type_has_a_med_type_and_a_full_permutation() -> None:
    from ressort.formats.mail import CELL_SHAPES

    assert set(med.CELL_KINDS) == set(CELL_SHAPES)
    for name, kind in med.CELL_KINDS.items():
        med_type = getattr(mc, kind.med)
        assert mc.MEDCouplingUMesh.GetNumberOfNodesOfGeometricType(med_type) == \
            CELL_SHAPES[name].nodes, name
        assert mc.MEDCouplingUMesh.GetDimensionOfGeometricType(med_type) == kind.dimension
        if kind.to_med is not None:
            assert sorted(kind.to_med) == list(range(CELL_SHAPES[name].nodes)), name
        else:
            assert kind.dimension < 3, name  # only 3D cells change order


# ----------------------------------------------------------------------------- fields


def chain(folder: Path):
    """Two nodes; N1 carries DX only, N2 carries DX and DY (DY of N1 is absent → 0)."""
    path = folder / "chain.mail"
    path.write_text("COOR_3D\nN1 0 0 0\nN2 1 0 0\nFINSF\nPOI1\nP1 N1\nP2 N2\nFINSF\n"
                          "SEG2\nS12 N1 N2\nFINSF\nGROUP_NO NOM = TIP\nN2\nFINSF\nFIN\n")
    mail = read_mesh(path)
    mail.name = "CHAIN"
    model = Model(mail, [(0, "DIS_T"), (1, "DIS_T"), (2, "DIS_T")],
                  {0: ("DX",), 1: ("DX", "DY")})
    dofs = [(0, "DX"), (1, "DX"), (1, "DY")]
    numbering = DofNumbering(model, dofs, np.zeros(3, bool), np.zeros(3))
    shapes = np.array([[1 / GOLDEN, 1.0], [1.0, -1 / GOLDEN], [0.25, 0.5]])
    frequencies = np.array([3.1105163707576, 8.1434375812063])
    modes = ModalBasis(numbering, frequencies, (2 * np.pi * frequencies) ** 2, shapes,
                       np.ones(2), np.ones(2))
    modes.name = "MODES"
    instants = np.array([0.0, 0.01, 0.02])
    depl = np.arange(9.0).reshape(3, 3)
    transient = PhysicalTransient(numbering, instants, {"DEPL": depl, "VITE": -depl})
    transient.name = "DYN"
    return mail, modes, transient


def run_impr(args: dict, units: dict[int, Path], ctx: RunContext | None = None) -> RunContext:
    ctx = ctx or context(units=units)
    impr_resu({"FORMAT": "MED", "UNITE": 80, **args}, ctx)
    return ctx


def steps(path: Path, name: str):
    series = mc.MEDFileFieldMultiTS(str(path), name)
    mesh = mc.MEDFileUMesh(str(path))
    arrays = [s.getFieldOnMeshAtLevel(mc.ON_NODES, 0, mesh).getArray() for s in series]
    return series.getTimeSteps(), series.getInfo(), [
        a.toNumPyArray().reshape(a.getNumberOfTuples(), a.getNumberOfComponents())
        for a in arrays]


def test_modes_one_step_per_mode_time_is_frequency(tmp_path: Path) -> None:
    _, modes, _ = chain(tmp_path)
    out = tmp_path / "modes.rmed"
    ctx = run_impr({"RESU": [{"RESULTAT": modes}]}, {80: out})
    assert [d.code for d in ctx.messages] == ["I-IMPR-MED"]
    assert mc.MEDFileFields(str(out)).getFieldsNames() == ("MODES___DEPL",)
    times, components, values = steps(out, "MODES___DEPL")
    assert [(it, order) for it, order, _ in times] == [(1, 1), (2, 2)]
    assert [t for _, _, t in times] == pytest.approx(modes.frequencies.tolist())
    assert components == ("DX", "DY")
    assert values[0] == pytest.approx(np.array([[1 / GOLDEN, 0.0], [1.0, 0.25]]))
    assert values[1] == pytest.approx(np.array([[1.0, 0.0], [-1 / GOLDEN, 0.5]]))
    back = mc.MEDFileUMesh(str(out))
    assert back.getName() == "CHAIN" and back.getNodeGroupArr("TIP").getValues() == [1]


def test_transient_one_step_per_instant_and_selections(tmp_path: Path) -> None:
    _, _, transient = chain(tmp_path)
    out = tmp_path / "dyn.rmed"
    run_impr({"RESU": [{"RESULTAT": transient}]}, {80: out})
    assert set(mc.MEDFileFields(str(out)).getFieldsNames()) == {"DYN_____DEPL", "DYN_____VITE"}
    times, components, values = steps(out, "DYN_____VITE")
    assert times == [(1, 1, 0.0), (2, 2, 0.01), (3, 3, 0.02)]
    assert components == ("DX", "DY")
    assert values[2] == pytest.approx(np.array([[-6.0, 0.0], [-7.0, -8.0]]))
    # one field, chosen instants (INST matched within PRECISION), one component
    run_impr({"RESU": [{"RESULTAT": transient, "NOM_CHAM": ("DEPL",), "INST": (0.02, 0.0),
                        "CRITERE": "RELATIF", "PRECISION": 1e-6, "NOM_CMP": ("DY",),
                        "NOM_RESU_MED": "U"}]}, {80: out})
    times, components, values = steps(out, "U_______DEPL")
    assert [(it, t) for it, _, t in times] == [(1, 0.0), (3, 0.02)]  # sorted by iteration
    assert components == ("DY",)
    assert values[1] == pytest.approx(np.array([[0.0], [8.0]]))


def test_cham_no_has_no_time_step_and_mesh_alone(tmp_path: Path) -> None:
    mesh, modes, _ = chain(tmp_path)
    field = NodalField(modes.numbering, np.array([1.0, 2.0, 3.0]))
    field.name = "V0"
    out = tmp_path / "f.rmed"
    run_impr({"RESU": [{"CHAM_GD": field}, {"MAILLAGE": mesh}]}, {80: out})
    times, components, values = steps(out, "V0")
    assert times == [(-1, -1, 0.0)]
    assert values[0] == pytest.approx(np.array([[1.0, 0.0], [2.0, 3.0]]))


def test_a_run_adds_to_its_file_and_replaces_a_stale_one(tmp_path: Path) -> None:
    _, modes, transient = chain(tmp_path)
    out = tmp_path / "run.rmed"
    out.write_bytes(b"not a MED file from an earlier run")
    ctx = run_impr({"RESU": [{"RESULTAT": modes, "NUME_ORDRE": (2,)}]}, {80: out})
    run_impr({"RESU": [{"RESULTAT": transient, "NOM_CHAM": ("DEPL",)}]}, {}, ctx)
    run_impr({"RESU": [{"RESULTAT": modes, "NUME_MODE": (1,)}]}, {}, ctx)
    assert set(mc.MEDFileFields(str(out)).getFieldsNames()) == {"MODES___DEPL", "DYN_____DEPL"}
    assert [it for it, _, _ in steps(out, "MODES___DEPL")[0]] == [1, 2]
    with h5py.File(out, "r") as raw:  # plain HDF5 with the MED root groups
        assert {"ENS_MAA", "CHA"} <= set(raw)
        assert "CHAIN" in raw["ENS_MAA"] and "MODES___DEPL" in raw["CHA"]


def diagnostic(action) -> tuple[str, str]:
    with pytest.raises(DeckError) as caught:
        action()
    found = caught.value.diagnostics[0]
    return found.code, found.message + " " + (found.hint or "")


def test_bad_selections_and_unwritable_files(tmp_path: Path) -> None:
    _, modes, transient = chain(tmp_path)
    out = {80: tmp_path / "x.rmed"}
    code, text = diagnostic(lambda: run_impr({"RESU": [{"RESULTAT": modes,
                                                         "NUME_ORDRE": (5,)}]}, out))
    assert code == "E-IMPR-MED-ORDRE" and "5" in text and "1 … 2" in text
    code, text = diagnostic(lambda: run_impr({"RESU": [{"RESULTAT": transient,
                                                         "INST": (0.5,)}]}, out))
    assert code == "E-IMPR-MED-ORDRE" and "0 … 0.02" in text
    code, text = diagnostic(lambda: run_impr({"RESU": [{"RESULTAT": modes,
                                                         "NOM_CHAM": ("VITE",)}]}, out))
    assert code == "E-IMPR-MED-FIELD" and "DEPL" in text
    code, text = diagnostic(lambda: run_impr({"RESU": [{"RESULTAT": modes,
                                                         "NOM_CMP": ("DZ",)}]}, out))
    assert code == "E-IMPR-MED-FIELD" and "DX, DY" in text
    code, _ = diagnostic(lambda: run_impr({"RESU": [{"RESULTAT": transient,
                                                      "NOM_CHAM_MED": ("A",)}]}, out))
    assert code == "E-IMPR-MED-FIELD"
    missing = {80: tmp_path / "no" / "such" / "folder" / "x.rmed"}
    code, _ = diagnostic(lambda: run_impr({"RESU": [{"RESULTAT": modes}]}, missing))
    assert code == "E-IMPR-MED-WRITE"


def test_no_unit_writes_fort_80_and_warnings_no_nodal_field_subset(tmp_path: Path) -> None:
    _, modes, _ = chain(tmp_path)
    # no file attached to unit 80: the reference's working file fort.80 of the run's
    # folder (the results file's), attached to the unit from then on
    ctx = context(units={}, store=memory_store(str(tmp_path / "case.h5")))
    run_impr({"RESU": [{"RESULTAT": modes}]}, {}, ctx)
    assert [d.code for d in ctx.messages] == ["I-IMPR-MED"]
    assert ctx.units[80] == tmp_path / "fort.80"
    assert mc.MEDFileFields(str(tmp_path / "fort.80")).getFieldsNames() == ("MODES___DEPL",)
    gene = GeneralizedTransient(modes, [], columns={"INST": np.zeros(1)})
    gene.name = "TRAN"
    out = tmp_path / "w.rmed"
    ctx = run_impr({"RESU": [{"RESULTAT": gene}, {"RESULTAT": modes, "GROUP_NO": ("TIP",)}]},
                   {80: out})
    assert [d.code for d in ctx.messages] == ["W-IMPR-MED-TYPE", "I-IMPR-MED"]
    assert mc.MEDFileFields(str(out)).getFieldsNames() == ("MODES___DEPL",)
    # GROUP_NO='TIP' (node N2) prints the modes on N2 alone: a node profile
    med_mesh = mc.MEDFileUMesh.New(str(out))
    series = mc.MEDFileFieldMultiTS.New(str(out), "MODES___DEPL")
    values, profile = series[1].getFieldWithProfile(mc.ON_NODES, 0, med_mesh)
    assert profile.toNumPyArray().tolist() == [1]
    assert values.toNumPyArray().ravel()[0] == pytest.approx(-1 / GOLDEN, rel=1e-9)
    # SANS_NOEUD alone: every node but N2; a selection of no node of the field: a warning
    ctx = run_impr({"RESU": [{"RESULTAT": modes, "SANS_NOEUD": ("N2",)}]}, {80: out})
    values, profile = mc.MEDFileFieldMultiTS.New(str(out), "MODES___DEPL")[0] \
        .getFieldWithProfile(mc.ON_NODES, 0, med_mesh)
    assert profile.toNumPyArray().tolist() == [0]
    ctx = run_impr({"RESU": [{"RESULTAT": modes, "NOEUD": ("N2",), "SANS_NOEUD": ("N2",)}]},
                   {80: tmp_path / "none.rmed"})
    assert "W-IMPR-MED-SUBSET" in [d.code for d in ctx.messages]


def test_deck_writes_the_modes_to_unit_80(tmp_path: Path) -> None:
    text = (DECKS / "chain_2dof.comm").read_text().replace(
        "FIN()", "IMPR_RESU(FORMAT='MED', UNITE=80, RESU=_F(RESULTAT=MODES))\nFIN()")
    deck = tmp_path / "case.comm"
    deck.write_text(text)
    shutil.copy(DECKS / "chain_2dof.mail", tmp_path / "case.mail")
    out = tmp_path / "case.rmed"
    result = run_deck(deck, {20: tmp_path / "case.mail", 80: out}, tmp_path / "case.h5")
    assert result.status == "ok"
    times, components, values = steps(out, "MODES___DEPL")
    f1 = np.sqrt((3 - 5**0.5) / 2 * 1000.0) / (2 * np.pi)
    f2 = np.sqrt((3 + 5**0.5) / 2 * 1000.0) / (2 * np.pi)
    assert [t for _, _, t in times] == pytest.approx([f1, f2], rel=1e-9)
    assert components == ("DX", "DY", "DZ")
    # mode 1 is (1/phi, 1), mode 2 is (1, -1/phi), along X only (DY = DZ = 0 blocked)
    assert values[0] == pytest.approx(np.array([[1 / GOLDEN, 0, 0], [1, 0, 0]]), abs=1e-9)
    assert values[1] == pytest.approx(np.array([[1, 0, 0], [-1 / GOLDEN, 0, 0]]), abs=1e-9)
    back = mc.MEDFileUMesh(str(out))
    assert back.getName() == "MESH" and set(back.getGroupsNames()) == {"MASSES", "TIP"}


def test_a_result_on_part_of_the_mesh_is_written_with_a_node_profile(tmp_path: Path) -> None:
    """Deck restitution_part's TIP holds node N2 only: its MED field lists N2 alone (a
    profile), with the values RECU_FONCTION reads from the same result."""
    base = (DECKS / "restitution_part.comm").read_text()
    shutil.copy(DECKS / "restitution_part.mail", tmp_path / "case.mail")
    deck = tmp_path / "case.comm"
    deck.write_text(base.replace("\nFIN()\n", """
IMPR_RESU(FORMAT='MED', UNITE=80, RESU=(_F(RESULTAT=TIP, NOM_CHAM='DEPL'),
                                        _F(RESULTAT=BOTH, NOM_CHAM='DEPL')))
T_U2 = RECU_FONCTION(RESULTAT=TIP, NOM_CHAM='DEPL', NOEUD='N2', NOM_CMP='DX')
IMPR_FONCTION(FORMAT='TABLEAU', UNITE=29, COURBE=_F(FONCTION=T_U2))
FIN()
"""))
    units = {20: tmp_path / "case.mail", 80: tmp_path / "out.med", 29: tmp_path / "u2.txt"}
    result = run_deck(deck, units, tmp_path / "case.h5")
    assert result.status == "ok", [d for d in result.messages if d.is_error]
    med_mesh = mc.MEDFileUMesh.New(str(tmp_path / "out.med"))
    printed = [float(line.split()[1]) for line in (tmp_path / "u2.txt").read_text()
               .splitlines() if line.strip() and line.split()[0][0].isdigit()]
    tip = mc.MEDFileFieldMultiTS.New(str(tmp_path / "out.med"), "TIP_____DEPL")
    assert [s[0] for s in tip.getTimeSteps()] == [1, 2, 3]
    for step, expected in enumerate(printed):
        values, profile = tip[step].getFieldWithProfile(mc.ON_NODES, 0, med_mesh)
        assert profile.toNumPyArray().tolist() == [1]  # N2, 0-based
        dx = values.toNumPyArray().reshape(1, -1)[0, 0]
        assert dx == pytest.approx(expected, rel=1e-5)
    both = mc.MEDFileFieldMultiTS.New(str(tmp_path / "out.med"), "BOTH____DEPL")
    values, profile = both[2].getFieldWithProfile(mc.ON_NODES, 0, med_mesh)
    assert profile.toNumPyArray().tolist() == [0, 1]
    assert values.toNumPyArray()[1, 0] == pytest.approx(printed[2], rel=1e-5)


def test_lire_resu_reads_back_the_modes_imprs_resu_wrote(tmp_path: Path) -> None:
    """Modes of deck chain_2dof written to MED and read back with LIRE_RESU: the same
    frequencies (step times), the same shapes and generalized masses (closed forms)."""
    base = (DECKS / "chain_2dof.comm").read_text()
    shutil.copy(DECKS / "chain_2dof.mail", tmp_path / "case.mail")
    deck = tmp_path / "case.comm"
    deck.write_text(base.replace("\nFIN()", """
IMPR_RESU(FORMAT='MED', UNITE=81, RESU=_F(MAILLAGE=MESH, RESULTAT=MODES, NOM_CHAM='DEPL'))
BACK = LIRE_RESU(FORMAT='MED', UNITE=81, TYPE_RESU='MODE_MECA', MAILLAGE=MESH,
                 MATR_RIGI=K, MATR_MASS=M, TOUT_ORDRE='OUI',
                 FORMAT_MED=_F(NOM_CHAM='DEPL', NOM_CHAM_MED='MODES___DEPL'))
SECOND = LIRE_RESU(FORMAT='MED', UNITE=81, TYPE_RESU='MODE_MECA', MATR_RIGI=K,
                   NUME_ORDRE=2, FORMAT_MED=_F(NOM_CHAM='DEPL', NOM_CHAM_MED='MODES___DEPL'))
TEST_RESU(RESU=(
    _F(RESULTAT=BACK, NUME_ORDRE=2, PARA='FREQ', VALE_CALC=8.1434375812063,
       REFERENCE='ANALYTIQUE', VALE_REFE=f2, PRECISION=1.E-9),
    _F(RESULTAT=BACK, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='N1', NOM_CMP='DX',
       VALE_CALC=0.61803398875, REFERENCE='ANALYTIQUE', VALE_REFE=1. / golden,
       PRECISION=1.E-9),
    _F(RESULTAT=BACK, NUME_ORDRE=1, PARA='MASS_GENE', VALE_CALC=1.38196601125,
       REFERENCE='ANALYTIQUE', VALE_REFE=m * (1. + 1. / golden**2), PRECISION=1.E-9),
    _F(RESULTAT=SECOND, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='N2', NOM_CMP='DX',
       VALE_CALC=-0.61803398875, REFERENCE='ANALYTIQUE', VALE_REFE=-1. / golden,
       PRECISION=1.E-9),
))
BAD = LIRE_RESU(FORMAT='MED', UNITE=81, TYPE_RESU='MODE_MECA', MATR_RIGI=K,
                FORMAT_MED=_F(NOM_CHAM='DEPL', NOM_CHAM_MED='MODES___VITE'))
FIN()"""))
    units = {20: tmp_path / "case.mail", 81: tmp_path / "modes.med"}
    result = run_deck(deck, units, tmp_path / "case.h5")
    read_back_tests = [t for t in result.tests if "BACK" in str(t.extracted)
                       or "SECOND" in str(t.extracted)]
    assert len(read_back_tests) == 8 and all(t.ok for t in read_back_tests)
    errors = [d for d in result.messages if d.is_error]
    assert [d.code for d in errors] == ["E-LIRE-RESU"] and "MODES___DEPL" in errors[0].message


ROUND_TRIP = """
IMPR_RESU(FORMAT='MED', UNITE=81, RESU=_F(MAILLAGE=MESH, RESULTAT=MODES, NOM_CHAM='DEPL'))
BACK = LIRE_RESU(FORMAT='MED', UNITE=81, TYPE_RESU='MODE_MECA', MAILLAGE=MESH,
                 MATR_RIGI=K, MATR_MASS=M, TOUT_ORDRE='OUI',
                 FORMAT_MED=_F(NOM_CHAM='DEPL', NOM_CHAM_MED='MODES___DEPL'))
TEST_RESU(RESU=_F(RESULTAT=BACK, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='N1', NOM_CMP='DX',
                  VALE_CALC=0.61803398875, REFERENCE='ANALYTIQUE',
                  VALE_REFE=2. / (1. + 5.**0.5), PRECISION=1.E-9))
FIN()"""


@pytest.mark.parametrize("attached", [False, True], ids=["fort.81", "export-result-file"])
def test_a_med_file_written_on_a_unit_is_read_back_from_it(tmp_path: Path, attached: bool
                                                           ) -> None:
    """IMPR_RESU then LIRE_RESU on one unit (sdll113b): without a file attached, on the
    working file fort.81 of the run's folder, as the reference; listed in the .export as
    a result file, on that file, which the run holds locked while it writes and reads
    it (HDF5's own lock must not refuse it)."""
    from ressort.cli import main as cli

    deck = tmp_path / "case.comm"
    deck.write_text((DECKS / "chain_2dof.comm").read_text().replace("\nFIN()", ROUND_TRIP))
    shutil.copy(DECKS / "chain_2dof.mail", tmp_path / "case.mail")
    export = tmp_path / "case.export"
    export.write_text("F comm case.comm D 1\nF mail case.mail D 20\n"
                      + ("F rmed modes.rmed R 81\n" if attached else ""))
    assert cli.main(["run", str(export), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    written = tmp_path / "modes.rmed" if attached else tmp_path / "out" / "fort.81"
    assert mc.MEDFileFields(str(written)).getFieldsNames() == ("MODES___DEPL",)
