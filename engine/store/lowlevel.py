"""The store's HDF5 calls, made through h5py's low-level API.

h5py's high-level calls spend most of their time in Python, not in HDF5: building the
type and the property lists of every call, checking arguments, wrapping every handle in
a new object. Measured: about 0.2 ms to set one attribute and 0.4 ms to create a small
dataset, against 0.03-0.06 ms and 0.15 ms here, where the types and property lists are
made once. What lands in the file is the same as h5py writes (the same HDF5 types as
``h5py.h5t.py_create`` picks, the same group and dataset creation properties), so every
reader, plain h5py included, sees no difference.
"""

from __future__ import annotations

from typing import Any

import h5py
import numpy as np
from h5py import h5a, h5d, h5g, h5p, h5s, h5t

STR = h5py.string_dtype("utf-8")

_GROUP_CREATE = h5p.create(h5p.GROUP_CREATE)  # as h5py's create_group(track_order=True)
_ORDER = h5p.CRT_ORDER_TRACKED | h5p.CRT_ORDER_INDEXED
_GROUP_CREATE.set_link_creation_order(_ORDER)
_GROUP_CREATE.set_attr_creation_order(_ORDER)
_GROUP_CREATE.set_obj_track_times(False)
_DATASET_CREATE = h5p.create(h5p.DATASET_CREATE)  # as h5py's create_dataset(data=...)
_DATASET_CREATE.set_obj_track_times(False)
# small arrays live in the dataset's header (HDF5's compact layout): no separate block of
# file space to allocate, about a third of the cost of a small dataset; readers see the
# same dataset. HDF5 caps a header message at 64 KiB.
_COMPACT_CREATE = _DATASET_CREATE.copy()
_COMPACT_CREATE.set_layout(h5d.COMPACT)
COMPACT_BYTES = 16 << 10
_LINKS = {coding: h5p.create(h5p.LINK_CREATE) for coding in (h5t.CSET_ASCII, h5t.CSET_UTF8)}
for _coding, _plist in _LINKS.items():
    _plist.set_char_encoding(_coding)
_SCALAR = h5s.create(h5s.SCALAR)
_TYPES: dict[Any, tuple[h5t.TypeID, h5t.TypeID]] = {}


def _name(name: str) -> tuple[bytes, h5p.PropID]:
    """The encoded name and the link property list naming its encoding (as h5py does)."""
    try:
        return name.encode("ascii"), _LINKS[h5t.CSET_ASCII]
    except UnicodeEncodeError:
        return name.encode("utf-8"), _LINKS[h5t.CSET_UTF8]


def types(dtype: np.dtype) -> tuple[h5t.TypeID, h5t.TypeID]:
    """(file type, memory type) h5py would use for ``dtype``; made once per dtype."""
    is_text = dtype.kind == "O"  # the store's only object arrays are UTF-8 strings
    key = "str" if is_text else dtype.str
    found = _TYPES.get(key)
    if found is None:
        dtype = STR if is_text else dtype
        found = _TYPES[key] = (h5t.py_create(dtype, logical=True), h5t.py_create(dtype))
    return found


def space(shape: tuple[int, ...], maxshape: tuple[int | None, ...] | None = None) -> h5s.SpaceID:
    if not shape and maxshape is None:
        return _SCALAR
    if maxshape is None:
        return h5s.create_simple(shape)
    return h5s.create_simple(shape, tuple(h5s.UNLIMITED if m is None else m for m in maxshape))


def as_array(value: Any) -> np.ndarray:
    """``value`` (str, number, bool, numpy value or array) as the array h5py would store."""
    if isinstance(value, str):
        return np.array(value, dtype=STR)
    array = np.asarray(value)  # (not ascontiguousarray: it makes 0-d arrays 1-d)
    return array if array.flags.c_contiguous else array.copy(order="C")


def set_attr(target: h5py.Group | h5py.Dataset, name: str, value: Any) -> None:
    """Create (or replace) attribute ``name`` of ``target`` (a group, dataset or file)."""
    oid = target.id
    data = as_array(value)
    file_type, memory_type = types(data.dtype)
    encoded = name.encode("utf-8")
    if h5a.exists(oid, encoded):
        h5a.delete(oid, encoded)
    attr = h5a.create(oid, encoded, file_type, space(data.shape))
    attr.write(data, mtype=memory_type)
    attr.close()


def new_group(parent: h5py.Group, name: str) -> h5py.Group:
    """A subgroup that keeps its members' (and attributes') creation order."""
    encoded, links = _name(name)
    return h5py.Group(h5g.create(parent.id, encoded, lcpl=links, gcpl=_GROUP_CREATE))


def escape_name(name: str) -> str:
    """A name from the deck (a group, a table column) as one valid HDF5 link name.

    HDF5 names cannot be empty, ``.``, ``..``, nor hold ``/`` or NUL: such names are
    percent-escaped (``%2F`` for ``/``, ``%2E`` for a lone dot, ``%`` alone for the empty
    name), and ``%`` itself becomes ``%25`` so that ``unescape_name`` gives every name
    back. Ordinary names (``MASSES``, ``INST``) are unchanged.
    """
    if name == "":
        return "%"
    if name in (".", ".."):
        return "%2E" * len(name)
    if "%" in name or "/" in name or "\x00" in name:
        return name.replace("%", "%25").replace("/", "%2F").replace("\x00", "%00")
    return name


def unescape_name(name: str) -> str:
    """The deck's name of an HDF5 link name written by ``escape_name``."""
    if "%" not in name:
        return name
    if name == "%":
        return ""
    return name.replace("%2E", ".").replace("%2F", "/").replace("%00", "\x00") \
        .replace("%25", "%")


def check_path(path: str) -> list[str]:
    """The components of a dataset path inside a concept (``'choc/FORCE_NORMALE'``);
    ValueError for an empty component, ``.`` or ``..``."""
    parts = path.split("/")
    if any(p in ("", ".", "..") for p in parts):
        raise ValueError(f"invalid store path {path!r}")
    return parts


def parent_group(group: h5py.Group, path: str) -> tuple[h5py.Group, str]:
    """The (created if needed) group holding ``path``'s last component, and that component."""
    parts = check_path(path)
    for part in parts[:-1]:
        item = group.get(part)
        group = item if item is not None else new_group(group, part)
    return group, parts[-1]


def new_dataset(parent: h5py.Group, name: str, data: np.ndarray) -> None:
    """A dataset holding ``data`` (a C-contiguous array, str arrays as STR); compact
    up to ``COMPACT_BYTES``, else contiguous."""
    encoded, links = _name(name)
    file_type, memory_type = types(data.dtype)
    small = data.size * file_type.get_size() <= COMPACT_BYTES
    dataset = h5d.create(parent.id, encoded, file_type, space(data.shape),
                         dcpl=_COMPACT_CREATE if small else _DATASET_CREATE, lcpl=links)
    if data.size:
        dataset.write(h5s.ALL, h5s.ALL, data, mtype=memory_type)
    dataset.close()


def new_column(parent: h5py.Group, name: str, rows: int, row_shape: tuple[int, ...],
               dtype: np.dtype, chunk_rows: int, cache_bytes: int | None = None
               ) -> h5d.DatasetID:
    """A chunked dataset of ``rows`` rows growing along its first axis.

    ``cache_bytes=0`` turns HDF5's chunk cache off for this handle: a writer that writes
    whole chunks then has them go from its buffer to the file with no copy in between.
    """
    encoded, links = _name(name)
    file_type, _ = types(dtype)
    create = h5p.create(h5p.DATASET_CREATE)
    create.set_obj_track_times(False)
    create.set_chunk((chunk_rows, *row_shape))
    access = None
    if cache_bytes is not None:
        access = h5p.create(h5p.DATASET_ACCESS)
        slots, _, preemption = access.get_chunk_cache()
        access.set_chunk_cache(slots, cache_bytes, preemption)
    return h5d.create(parent.id, encoded, file_type,
                      space((rows, *row_shape), (None, *row_shape)),
                      dcpl=create, lcpl=links, dapl=access)


def write_rows(dataset: h5d.DatasetID, start: int, data: np.ndarray,
               spaces: tuple[h5s.SpaceID, h5s.SpaceID] | None = None) -> None:
    """Write ``data`` (C-contiguous, k rows) at rows ``start:start+k`` of ``dataset``.

    ``spaces``: (memory space of ``data``'s shape, the dataset's current file space),
    kept by a caller that writes blocks of one shape many times (each new space object
    costs about as much as the HDF5 call itself for a 100 kB chunk).
    """
    if not data.shape[0]:
        return
    memory_space, file_space = spaces or (h5s.create_simple(data.shape), dataset.get_space())
    file_space.select_hyperslab((start, *(0,) * (data.ndim - 1)), data.shape)
    dataset.write(memory_space, file_space, data, mtype=types(data.dtype)[1])
