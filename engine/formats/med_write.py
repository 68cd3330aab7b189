"""MED output: a mesh, its groups and nodal fields, in the file ParaView and Salome open.

MED is the reference code's HDF5 layout for meshes and results; ``medcoupling`` (the
library of the Salome platform) writes it, so the file follows its conventions exactly
(root groups ``ENS_MAA`` for meshes, ``CHA`` for fields, ``FAS`` for families).

Conventions carried over from the reference code's MED writer, so that a file written
here reads like one written there:

- cells of dimension 0–2 keep the native (.mail) local node order; 3D cells do not:
  MED numbers tetrahedra, pentahedra, pyramids and hexahedra with the opposite
  orientation, and ``_TO_MED`` gives, for each MED local node, the native one;
- cells are written level by level (the mesh dimension first, then one dimension
  lower...), each level sorted by MED type; every cell keeps its native name and its
  native number (1-based) as MED cell number;
- a result's field is named ``RESULT__FIELD`` (the result name padded with '_' to 8
  characters, then the field name), a cham_no by its own name;
- every time step of a result has iteration = order = NUME_ORDRE and, as time, the
  instant (INST) or else the frequency (FREQ); a cham_no has no time step (-1, -1);
- a field on part of the mesh (REST_GENE_PHYS on NOEUD, GROUP_NO..., or IMPR_RESU's
  own NOEUD, GROUP_NO... selection) is written on its nodes only, with a node profile
  named ``PFL_`` + the field's name (the reference's profile naming was not read:
  longtail_commands.md §2.6 leaves it open).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ressort.base.concepts import COMPONENTS, DofNumbering, Mesh

NO_STEP = -1  # MED's "no time step / no iteration" (MED_NO_DT, MED_NO_IT)


@contextlib.contextmanager
def hdf5_unlocked() -> Iterator[None]:
    """Inside the block, medcoupling's HDF5 opens files without its own file lock.

    A run holds an exclusive ``flock`` on each file it writes (host/run_lock.py); HDF5's
    own lock on the same file, taken through a second descriptor, would then fail
    ("error on attempt to write in file"), as it would on a MED file another process
    reads. The run's lock already keeps two writers apart, as for the HDF5 results file
    (opened with ``locking=False``). HDF5 reads the variable at each file opening."""
    previous = os.environ.get(_LOCKING)
    os.environ[_LOCKING] = "FALSE"
    try:
        yield
    finally:
        if previous is None:
            os.environ.pop(_LOCKING, None)
        else:
            os.environ[_LOCKING] = previous


_LOCKING = "HDF5_USE_FILE_LOCKING"


class MedWriteError(Exception):
    """The MED file could not be written (no medcoupling, a file system or MED error)."""


@dataclass(frozen=True)
class CellKind:
    """How a native cell type is written: MED type name, dimension, local node order."""

    med: str  # the medcoupling constant's name, 'NORM_SEG2'
    dimension: int
    to_med: tuple[int, ...] | None = None  # MED local node k = native local node to_med[k]


# Native type → MED. The 3D permutations are the reference code's own (its lrmtyp table).
CELL_KINDS: dict[str, CellKind] = {
    "POI1": CellKind("NORM_POINT1", 0),
    "SEG2": CellKind("NORM_SEG2", 1),
    "SEG3": CellKind("NORM_SEG3", 1),
    "SEG4": CellKind("NORM_SEG4", 1),
    "TRIA3": CellKind("NORM_TRI3", 2),
    "TRIA6": CellKind("NORM_TRI6", 2),
    "TRIA7": CellKind("NORM_TRI7", 2),
    "QUAD4": CellKind("NORM_QUAD4", 2),
    "QUAD8": CellKind("NORM_QUAD8", 2),
    "QUAD9": CellKind("NORM_QUAD9", 2),
    "TETRA4": CellKind("NORM_TETRA4", 3, (0, 2, 1, 3)),
    "TETRA10": CellKind("NORM_TETRA10", 3, (0, 2, 1, 3, 6, 5, 4, 7, 9, 8)),
    "PENTA6": CellKind("NORM_PENTA6", 3, (0, 2, 1, 3, 5, 4)),
    "PENTA15": CellKind("NORM_PENTA15", 3,
                        (0, 2, 1, 3, 5, 4, 8, 7, 6, 14, 13, 12, 9, 11, 10)),
    "PENTA18": CellKind("NORM_PENTA18", 3,
                        (0, 2, 1, 3, 5, 4, 8, 7, 6, 14, 13, 12, 9, 11, 10, 17, 16, 15)),
    "PYRAM5": CellKind("NORM_PYRA5", 3, (0, 3, 2, 1, 4)),
    "PYRAM13": CellKind("NORM_PYRA13", 3, (0, 3, 2, 1, 4, 8, 7, 6, 5, 9, 12, 11, 10)),
    "HEXA8": CellKind("NORM_HEXA8", 3, (0, 3, 2, 1, 4, 7, 6, 5)),
    "HEXA20": CellKind("NORM_HEXA20", 3, (0, 3, 2, 1, 4, 7, 6, 5, 11, 10, 9, 8,
                                          19, 18, 17, 16, 12, 15, 14, 13)),
    "HEXA27": CellKind("NORM_HEXA27", 3, (0, 3, 2, 1, 4, 7, 6, 5, 11, 10, 9, 8,
                                          19, 18, 17, 16, 12, 15, 14, 13,
                                          20, 24, 23, 22, 21, 25, 26)),
}


@dataclass
class TimeStep:
    time: float
    iteration: int  # MED numdt; the order (numit) is the same number, as the reference writes
    values: np.ndarray  # (n_nodes, n_components)


@dataclass
class NodalSeries:
    """One MED field on the nodes: its name, component names and time steps."""

    name: str
    components: tuple[str, ...]
    steps: list[TimeStep] = field(default_factory=list)
    # a field on part of the mesh: its nodes (0-based, mesh order), each step's values
    # holding those rows only, written with a MED node profile; None: every node
    nodes: np.ndarray | None = None


def med_field_name(result: str, nom_cham: str) -> str:
    """The reference code's MED name of a result's field: 'MODES___DEPL'."""
    return result.ljust(8, "_") + nom_cham


def to_med_nodes(cell_type: str, nodes: Sequence[int]) -> list[int]:
    """A cell's node indices in MED local order."""
    order = CELL_KINDS[cell_type].to_med
    return list(nodes) if order is None else [nodes[k] for k in order]


def scatter(numbering: DofNumbering, values: np.ndarray, n_nodes: int,
            components: Sequence[str] | None = None) -> tuple[tuple[str, ...], np.ndarray]:
    """Dof values (..., ndof) laid out per node: (components, array (..., n_nodes, ncmp)).

    Components are those the numbering carries (in ``COMPONENTS`` order), or the given
    ones; a component a node does not carry is 0 there, as is a node without dofs.
    """
    present = {c for _, c in numbering.dofs}
    names = tuple(components) if components else tuple(c for c in COMPONENTS if c in present)
    column = {c: j for j, c in enumerate(names)}
    values = np.asarray(values, dtype=np.float64)
    out = np.zeros(values.shape[:-1] + (n_nodes, len(names)))
    for i, (node, component) in enumerate(numbering.dofs):
        j = column.get(component)
        if j is not None:
            out[..., node, j] = values[..., i]
    return names, out


def write_med(path: Path | str, mesh: Mesh, fields: Sequence[NodalSeries], *,
              append: bool = False) -> None:
    """Write ``mesh`` (named after its concept) and its nodal ``fields`` to ``path``.

    ``append`` adds them to an existing MED file (another mesh); otherwise the file is
    created anew. Failures (medcoupling missing, an unwritable file, a MED error) raise
    MedWriteError, so the command can report them as a diagnostic.
    """
    try:
        import medcoupling as mc
    except ImportError as exc:
        raise MedWriteError(f"medcoupling is not installed ({exc})") from exc
    try:
        with hdf5_unlocked():
            _write(mc, path, mesh, fields, append)
    except (mc.InterpKernelException, OSError) as exc:
        raise MedWriteError(str(exc).strip()) from exc


def _write(mc, path: Path | str, mesh: Mesh, fields: Sequence[NodalSeries],
           append: bool) -> None:
    name = mesh.name or "MAILLAGE"
    coords = mc.DataArrayDouble(np.ascontiguousarray(mesh.coords, dtype=np.float64))
    coords.setInfoOnComponents(["X", "Y", "Z"])
    med_mesh = mc.MEDFileUMesh()
    med_mesh.setName(name)
    med_mesh.setDescription(mesh.title[:200])
    med_mesh.setCoords(coords)
    if mesh.node_names:
        med_mesh.setNameFieldAtLevel(1, _names(mc, mesh.node_names))
    levels = _levels(mesh)
    top = max(levels, default=0)
    where: dict[int, tuple[int, int]] = {}  # native cell → (level, position in level)
    support = None
    for dimension in sorted(levels, reverse=True):
        cells = levels[dimension]
        level = dimension - top
        umesh = mc.MEDCouplingUMesh(name, dimension)
        umesh.setCoords(coords)
        umesh.allocateCells(len(cells))
        for position, cell in enumerate(cells):
            cell_type = mesh.cell_types[cell]
            umesh.insertNextCell(getattr(mc, CELL_KINDS[cell_type].med),
                                 to_med_nodes(cell_type, mesh.cell_nodes[cell]))
            where[cell] = (level, position)
        med_mesh.setMeshAtLevel(level, umesh)
        med_mesh.setNameFieldAtLevel(level, _names(mc, [mesh.cell_names[c] for c in cells]))
        med_mesh.setRenumFieldArr(level, mc.DataArrayInt([c + 1 for c in cells]))
        support = umesh if support is None else support
    _write_groups(mc, med_mesh, mesh, where)
    med_mesh.write(str(path), 0 if append else 2)
    if support is None:  # a mesh of nodes only: fields still need a (cell-less) support
        support = mc.MEDCouplingUMesh(name, 0)
        support.setCoords(coords)
        support.allocateCells(0)
    for series in fields:
        _write_series(mc, path, support, series, med_mesh)


def _levels(mesh: Mesh) -> dict[int, list[int]]:
    """Native cell indices per dimension, each sorted by MED type (stable)."""
    order = {kind: rank for rank, kind in enumerate(CELL_KINDS)}
    levels: dict[int, list[int]] = {}
    for cell, cell_type in enumerate(mesh.cell_types):
        levels.setdefault(CELL_KINDS[cell_type].dimension, []).append(cell)
    return {d: sorted(cells, key=lambda c: order[mesh.cell_types[c]])
            for d, cells in levels.items()}


def _write_groups(mc, med_mesh, mesh: Mesh, where: dict[int, tuple[int, int]]) -> None:
    """Node groups at the node level; a cell group split over the levels its cells are on."""
    node_groups = []
    for group, members in mesh.groups_no.items():
        if members:
            node_groups.append(_ids(mc, group, sorted(set(members))))
    if node_groups:
        med_mesh.setGroupsAtLevel(1, node_groups)
    per_level: dict[int, list] = {}
    for group, members in mesh.groups_ma.items():
        split: dict[int, list[int]] = {}
        for cell in set(members):
            level, position = where[cell]
            split.setdefault(level, []).append(position)
        for level, positions in split.items():
            per_level.setdefault(level, []).append(_ids(mc, group, sorted(positions)))
    for level, groups in per_level.items():
        med_mesh.setGroupsAtLevel(level, groups)


def _write_series(mc, path: Path | str, support, series: NodalSeries,
                  med_mesh=None) -> None:
    multi = mc.MEDFileFieldMultiTS()
    med_field = mc.MEDCouplingFieldDouble(mc.ON_NODES, mc.ONE_TIME)
    med_field.setName(series.name)
    med_field.setMesh(support)
    profile = None
    if series.nodes is not None:
        profile = mc.DataArrayInt([int(n) for n in series.nodes])
        profile.setName(f"PFL_{series.name}"[:64])
    for step in series.steps:
        array = mc.DataArrayDouble(np.ascontiguousarray(step.values, dtype=np.float64))
        array.setInfoOnComponents(list(series.components))
        med_field.setArray(array)
        med_field.setTime(float(step.time), int(step.iteration), int(step.iteration))
        if profile is None:
            multi.appendFieldNoProfileSBT(med_field)
        else:
            one = mc.MEDFileField1TS()
            one.setFieldProfile(med_field, med_mesh, 1, profile)
            multi.pushBackTimeStep(one)
    multi.write(str(path), 0)


def _names(mc, names: Sequence[str]):
    """MED entity names: fixed 16-character records."""
    return mc.DataArrayAsciiChar([n[:16].ljust(16) for n in names])


def _ids(mc, name: str, ids: Sequence[int]):
    array = mc.DataArrayInt(list(ids))
    array.setName(name)
    return array


def dof_series(name: str, numbering: DofNumbering, n_nodes: int,
               steps: Sequence[tuple[float, int, np.ndarray]],
               components: Sequence[str] | None = None) -> NodalSeries:
    """A NodalSeries from per-dof values: ``steps`` are (time, iteration, values (ndof,))."""
    series = NodalSeries(name, ())
    if numbering.part_of is not None:  # on part of the mesh: a node profile
        series.nodes = np.asarray(sorted({n for n, _ in numbering.dofs}), dtype=np.int64)
    for time, iteration, values in steps:
        names, per_node = scatter(numbering, values, n_nodes, components)
        series.components = names
        if series.nodes is not None:
            per_node = per_node[series.nodes]
        series.steps.append(TimeStep(time, iteration, per_node))
    if not series.steps:
        series.components = scatter(numbering, np.zeros(len(numbering.dofs)), n_nodes,
                                    components)[0]
    return series


def merge(older: NodalSeries, newer: NodalSeries) -> NodalSeries:
    """``older`` with the steps of ``newer`` added; a step of the same iteration is replaced."""
    if older.components != newer.components:
        return newer
    if older.nodes is not None or newer.nodes is not None:
        same = older.nodes is not None and newer.nodes is not None and \
            np.array_equal(older.nodes, newer.nodes)
        if not same:
            return newer
    kept = {s.iteration: s for s in older.steps}
    kept.update({s.iteration: s for s in newer.steps})
    return NodalSeries(newer.name, newer.components,
                       [kept[i] for i in sorted(kept)], newer.nodes)
