"""LIRE_MAILLAGE FORMAT='MED' on files medcoupling writes: names, numbering, groups,
node order of 3D cells, and files that are not MED meshes."""

from __future__ import annotations

from pathlib import Path

import h5py
import medcoupling as mc
import numpy as np
import pytest

from ressort.base.concepts import Mesh
from ressort.formats.med_read import MedReadError, read_med_mesh
from ressort.formats.med_write import write_med


def _coords(coords: np.ndarray):
    return mc.DataArrayDouble(coords.ravel().tolist(), len(coords), coords.shape[1])


def _umesh(name: str, dimension: int, coords, cells: list[tuple[int, list]]):
    """A medcoupling mesh on shared coordinates (levels of one file must share them)."""
    mesh = mc.MEDCouplingUMesh(name, dimension)
    mesh.setCoords(coords)
    mesh.allocateCells(len(cells))
    for kind, nodes in cells:
        mesh.insertNextCell(kind, nodes)
    mesh.finishInsertingCells()
    return mesh


def _group(name: str, members: list[int]):
    array = mc.DataArrayInt(members)
    array.setName(name)
    return array


def _names(names: list[str]):
    return mc.DataArrayAsciiChar([n.ljust(16) for n in names])


def _beam_file(path: Path, names: bool) -> None:
    """Four nodes along X; segments at level 0, two points at level -1 (points come first
    in the reference numbering although the file stores them last)."""
    coords = _coords(np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0], [3.0, 0, 0]]))
    segments = _umesh("BEAM", 1, coords, [(mc.NORM_SEG2, [0, 1]), (mc.NORM_SEG2, [1, 2]),
                                          (mc.NORM_SEG2, [2, 3])])
    points = _umesh("BEAM", 0, coords, [(mc.NORM_POINT1, [3]), (mc.NORM_POINT1, [1])])
    med = mc.MEDFileUMesh()
    med.setMeshAtLevel(0, segments)
    med.setMeshAtLevel(-1, points)
    med.setGroupsAtLevel(0, [_group("TUBE", [0, 1, 2]), _group("LAST_SEGMENT", [2])])
    med.setGroupsAtLevel(-1, [_group("MASSES", [0, 1])])
    med.setGroupsAtLevel(1, [_group("CLAMP", [0]), _group("ENDS", [0, 3])])
    if names:
        med.setNameFieldAtLevel(1, _names(["NO1", "NO2", "NO3", "NODE_LONG_4"]))
        med.setNameFieldAtLevel(0, _names(["S1", "S2", "S3"]))
        med.setNameFieldAtLevel(-1, _names(["P4", "P2"]))
    med.write(str(path), 2)


def test_unnamed_entities_get_the_reference_names_and_numbers(tmp_path):
    _beam_file(tmp_path / "beam.med", names=False)
    mesh = read_med_mesh(tmp_path / "beam.med")
    assert mesh.node_names == ["N1", "N2", "N3", "N4"]
    assert mesh.cell_types == ["POI1", "POI1", "SEG2", "SEG2", "SEG2"]
    assert mesh.cell_names == ["M1", "M2", "M3", "M4", "M5"]
    assert mesh.cell_nodes == [(3,), (1,), (0, 1), (1, 2), (2, 3)]
    assert mesh.groups_ma == {"TUBE": [2, 3, 4], "LAST_SEGMENT": [4], "MASSES": [0, 1]}
    assert mesh.groups_no == {"CLAMP": [0], "ENDS": [0, 3]}
    np.testing.assert_array_equal(mesh.coords[:, 0], [0, 1, 2, 3])


def test_file_names_are_kept_and_cut_to_eight_characters(tmp_path):
    _beam_file(tmp_path / "named.med", names=True)
    mesh = read_med_mesh(tmp_path / "named.med")
    assert mesh.node_names == ["NO1", "NO2", "NO3", "NODE_LON"]
    assert mesh.cell_names == ["P4", "P2", "S1", "S2", "S3"]


def test_a_mesh_written_by_ressort_reads_back_with_its_3d_node_order(tmp_path):
    coords = np.array([[x, y, z] for z in (0.0, 1.0) for y in (0.0, 1.0) for x in (0.0, 1.0)])
    hexa = (0, 1, 3, 2, 4, 5, 7, 6)
    native = Mesh(node_names=[f"A{i}" for i in range(8)], coords=coords,
                  cell_names=["CUBE", "EDGE"], cell_types=["HEXA8", "SEG2"],
                  cell_nodes=[hexa, (0, 1)], groups_ma={"SOLID": [0]}, groups_no={})
    native.name = "CUBE"
    write_med(tmp_path / "cube.med", native, [])
    back = read_med_mesh(tmp_path / "cube.med")
    by_name = dict(zip(back.cell_names, back.cell_nodes, strict=True))
    assert by_name["CUBE"] == hexa and by_name["EDGE"] == (0, 1)
    assert back.cell_names == ["EDGE", "CUBE"]  # SEG2 before HEXA8 in MED type order
    assert back.node_names == native.node_names and back.groups_ma == {"SOLID": [1]}


def test_files_that_are_not_med_meshes(tmp_path):
    text = tmp_path / "mesh.med"
    text.write_text("COOR_3D\nN1 0 0 0\nFINSF\nFIN\n")
    with pytest.raises(MedReadError, match="not a MED file"):
        read_med_mesh(text)
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as store:
        store["x"] = 1.0
    with pytest.raises(MedReadError):
        read_med_mesh(other)
    with pytest.raises(MedReadError, match="does not exist"):
        read_med_mesh(tmp_path / "missing.med")
    _beam_file(tmp_path / "beam.med", names=False)
    with pytest.raises(MedReadError, match="no mesh 'OTHER'"):
        read_med_mesh(tmp_path / "beam.med", "OTHER")


def test_group_names_equal_after_the_cut_are_refused(tmp_path):
    coords = _coords(np.array([[0.0, 0, 0], [1.0, 0, 0]]))
    med = mc.MEDFileUMesh()
    med.setMeshAtLevel(0, _umesh("M", 1, coords, [(mc.NORM_SEG2, [0, 1])]))
    med.setGroupsAtLevel(1, [_group("GROUP_NAME_LONGER_THAN_24_A", [0]),
                             _group("GROUP_NAME_LONGER_THAN_24_B", [1])])
    med.write(str(tmp_path / "long.med"), 2)
    with pytest.raises(MedReadError, match="24 characters"):
        read_med_mesh(tmp_path / "long.med")


def test_a_deck_given_a_file_that_is_not_med_stops_with_a_located_error(tmp_path):
    from ressort.interpreter.pipeline import run_deck

    decks = Path(__file__).resolve().parents[2] / "decks"
    fake = tmp_path / "fake.med"
    fake.write_text((decks / "beam_euler_cantilever.mail").read_text())
    result = run_deck(decks / "beam_med_tube.comm", {20: fake}, tmp_path / "out.h5")
    errors = [d for d in result.messages if d.is_error]
    assert result.status == "error" and errors[0].code == "E-MED-READ"
    assert errors[0].span.line == 22 and "fake.med" in errors[0].message
