"""MED mesh reader (LIRE_MAILLAGE FORMAT='MED'), through medcoupling.

Names and numbering follow the reference reader (elements.md §10.3):

- nodes in file order, named by the file's node names (cut to 8 characters) or else
  'N1', 'N2', ...;
- cells numbered by MED geometric type in increasing MED type code (POI1, SEG2, SEG3,
  SEG4, TRIA3, QUAD4, TRIA6, TRIA7, QUAD8, QUAD9, TETRA4, PYRAM5, PENTA6, HEXA8,
  TETRA10, PYRAM13, PENTA15, HEXA20, HEXA27), in file order within a type, whatever
  the numbering arrays of the file say; named by the file's cell names (8 characters)
  or else 'M' + that number; 3D cells get the native local node order back;
- node groups gather the nodes of the node families (number > 0) listing them, cell
  groups the cells of the cell families (number < 0); group names are cut to 24
  characters, and two names that become the same are an error.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ressort.base.concepts import Mesh
from ressort.formats.med_write import CELL_KINDS, hdf5_unlocked

MED_ORDER = ("POI1", "SEG2", "SEG3", "SEG4", "TRIA3", "QUAD4", "TRIA6", "TRIA7", "QUAD8",
             "QUAD9", "TETRA4", "PYRAM5", "PENTA6", "HEXA8", "TETRA10", "PYRAM13", "PENTA15",
             "HEXA20", "HEXA27", "PENTA18")
NODE_NAME, CELL_NAME, GROUP_NAME = 8, 8, 24


class MedReadError(Exception):
    """The file is not a MED mesh file Ressort can read (message says why)."""


def read_med_mesh(path: Path, mesh_name: str | None = None) -> Mesh:
    """The mesh ``mesh_name`` (default: the first) of the MED file at ``path``."""
    import h5py

    if not Path(path).is_file():
        raise MedReadError(f"{path} does not exist")
    if not h5py.is_hdf5(path):
        raise MedReadError(f"{Path(path).name} is not a MED file (not even an HDF5 file)")
    try:
        import medcoupling as mc
    except ImportError as exc:  # pragma: no cover - medcoupling is a dependency
        raise MedReadError(f"medcoupling is not installed ({exc})") from exc
    with hdf5_unlocked():
        return _read_mesh(mc, path, mesh_name)


def _read_mesh(mc, path: Path, mesh_name: str | None) -> Mesh:
    try:
        names = list(mc.GetMeshNames(str(path)))
    except mc.InterpKernelException as exc:
        raise MedReadError(f"{Path(path).name} is not a readable MED file: "
                           f"{str(exc).strip()}") from exc
    if not names:
        raise MedReadError(f"{Path(path).name} holds no mesh")
    if mesh_name is not None and mesh_name not in names:
        raise MedReadError(f"{Path(path).name} has no mesh '{mesh_name}' (it has: "
                           f"{', '.join(names)})")
    try:
        med = mc.MEDFileUMesh.New(str(path), mesh_name or names[0])
        return _build(mc, med)
    except mc.InterpKernelException as exc:
        raise MedReadError(f"{Path(path).name}: {str(exc).strip()}") from exc


def _texts(array) -> list[str] | None:
    if array is None:
        return None
    return [str(v).strip() for v in array]


def _build(mc, med) -> Mesh:
    by_med_type = {getattr(mc, kind.med): native for native, kind in CELL_KINDS.items()}
    coords = med.getCoords().toNumPyArray().reshape(med.getNumberOfNodes(), -1)
    coords = np.pad(coords.astype(np.float64), ((0, 0), (0, 3 - coords.shape[1])))
    nodes = len(coords)
    node_names = _texts(med.getNameFieldAtLevel(1))
    node_names = ([n[:NODE_NAME] for n in node_names] if node_names
                  else [f"N{i + 1}" for i in range(nodes)])
    cells: list[tuple[int, int, int, str, tuple[int, ...], int | None, str | None]] = []
    for level in med.getNonEmptyLevels():
        umesh = med.getMeshAtLevel(level)
        families = med.getFamilyFieldAtLevel(level)
        families = families.toNumPyArray() if families is not None else None
        names = _texts(med.getNameFieldAtLevel(level))
        for i in range(umesh.getNumberOfCells()):
            native = by_med_type.get(umesh.getTypeOfCell(i))
            if native is None:
                raise MedReadError(f"cell type {umesh.getTypeOfCell(i)} (medcoupling code) "
                                   "is not supported")
            med_nodes = list(umesh.getNodeIdsOfCell(i))
            order = CELL_KINDS[native].to_med
            local = med_nodes if order is None else _native_order(med_nodes, order)
            cells.append((MED_ORDER.index(native), level, i, native, tuple(local),
                          int(families[i]) if families is not None else None,
                          names[i] if names else None))
    cells.sort(key=lambda c: (c[0], -c[1], c[2]))  # stable within a type: file order
    cell_names = [c[6][:CELL_NAME] if c[6] else f"M{k + 1}" for k, c in enumerate(cells)]
    groups_ma = _groups(med, [c[5] for c in cells], negative=True)
    node_families = med.getFamilyFieldAtLevel(1)
    node_families = (node_families.toNumPyArray().tolist() if node_families is not None
                     else [None] * nodes)
    groups_no = _groups(med, node_families, negative=False)
    return Mesh(node_names=node_names, coords=coords, cell_names=cell_names,
                cell_types=[c[3] for c in cells], cell_nodes=[c[4] for c in cells],
                groups_no=groups_no, groups_ma=groups_ma, title=med.getName())


def _native_order(med_nodes: list[int], to_med: tuple[int, ...]) -> list[int]:
    native = [0] * len(med_nodes)
    for k, position in enumerate(to_med):
        native[position] = med_nodes[k]
    return native


def _groups(med, families: list[int | None], negative: bool) -> dict[str, list[int]]:
    """Members (indices in ``families`` order) of every group, by the family numbers."""
    out: dict[str, list[int]] = {}
    full: dict[str, str] = {}
    for name in med.getGroupsNames():
        ids = {int(f) for f in med.getFamiliesIdsOnGroup(name) if (f < 0) == negative and f}
        members = [i for i, f in enumerate(families) if f is not None and f in ids]
        if not members:
            continue
        short = name.strip()[:GROUP_NAME]
        if short in full and full[short] != name:
            raise MedReadError(f"the group names '{full[short]}' and '{name}' are the same "
                               f"once cut to {GROUP_NAME} characters")
        full[short] = name
        out[short] = members
    return out


def read_nodal_steps(path: Path, field_name: str, n_nodes: int
                     ) -> list[tuple[int, float, tuple[str, ...], np.ndarray]]:
    """The time steps of the nodal field ``field_name`` of a MED file, in file order:
    (iteration, time, component names, values (n_nodes, n_components)); nodes outside
    a partial profile are 0. MedReadError when the file or the field is not there, or
    its mesh does not have ``n_nodes`` nodes."""
    import h5py

    if not Path(path).is_file() or not h5py.is_hdf5(path):
        raise MedReadError(f"{Path(path).name} is not a MED file")
    import medcoupling as mc

    with hdf5_unlocked():
        return _read_steps(mc, path, field_name, n_nodes)


def _read_steps(mc, path: Path, field_name: str, n_nodes: int
                ) -> list[tuple[int, float, tuple[str, ...], np.ndarray]]:
    try:
        names = list(mc.GetAllFieldNames(str(path)))
        if field_name not in names:
            raise MedReadError(f"{Path(path).name} has no field '{field_name}' (it has: "
                               f"{', '.join(names) or 'none'})")
        mesh = mc.MEDFileUMesh.New(str(path))
        if mesh.getNumberOfNodes() != n_nodes:
            raise MedReadError(f"the mesh of {Path(path).name} has {mesh.getNumberOfNodes()} "
                               f"nodes, MAILLAGE {n_nodes}")
        steps = []
        for one in mc.MEDFileFieldMultiTS.New(str(path), field_name):
            iteration, _, time = one.getTime()
            values, profile = one.getFieldWithProfile(mc.ON_NODES, 0, mesh)
            components = tuple(str(c).strip() for c in values.getInfoOnComponents())
            data = values.toNumPyArray().reshape(-1, len(components))
            nodes = profile.toNumPyArray() if profile is not None else np.zeros(0)
            full = np.zeros((n_nodes, len(components)))
            if len(nodes) == 0 and len(data) == n_nodes:
                full[:] = data
            else:
                full[np.asarray(nodes, dtype=np.int64)] = data
            steps.append((int(iteration), float(time), components, full))
    except mc.InterpKernelException as exc:
        raise MedReadError(f"{Path(path).name}: {str(exc).strip()}") from exc
    return steps
