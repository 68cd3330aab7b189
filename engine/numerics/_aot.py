"""Ahead-of-time compiled entry kernels: a run that never imports numba.

Importing numba and loading even a cached JIT kernel costs about a second of start-up,
more than the seed case's whole time loop. At install time (``make``, see
``aot_build.py``) every entry kernel that Python calls (each scheme's ``advance``, EULER's
among them: ``schemes/registry.py``) is compiled by numba's ahead-of-time compiler into
one CPython extension module, from the very same source lines and with the JIT's
signatures; at run time ``entry_kernels`` loads it without importing numba. Which
module a run uses (AOT, JIT or twin) is ``kernel.py``'s choice.

Staleness is impossible by construction: the module's file name carries a digest of
every numerics source file, the numba version and the kernel options (``_jit.py``'s
``sources_digest``, the JIT cache's own key), plus the numpy version and the Python ABI;
the loader recomputes that digest from the files on disk and takes only a module of
that exact name. An edited, merged or upgraded tree therefore finds no module and uses
the JIT, as without AOT.

A native entry point reads its arguments as the types it was compiled for, without
checking them (numba's dispatcher does that, and it is what we avoid importing; a
NamedTuple argument is unboxed as any tuple of its length): each call is therefore
matched against the recorded signatures (``_describe``, numba's own typing rules for
the argument kinds the kernels take — arrays, scalars and the NamedTuples of
``kernel_arrays.py``, field by field), and a call that matches none goes to the JIT
kernel. ``RESSORT_AOT=0`` never loads the module (tests of the JIT
path); ``RESSORT_AOT=strict`` makes a call that matches no signature an error, to find
the signatures the install-time warm-up misses, and so is a missing module.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.machinery
import importlib.util
import json
import os
import sys
import sysconfig
import types
from pathlib import Path
from typing import Any

import numpy as np

from ._jit import candidate_folders, interpreted_by_environment, sources_digest

ENV_SWITCH = "RESSORT_AOT"
_NOT_LOADED = object()
_loaded: Any = _NOT_LOADED


def aot_setting() -> str:
    """``""`` (use the module when built), ``"0"`` (never) or ``"strict"``."""
    value = os.environ.get(ENV_SWITCH, "").strip().lower()
    return "0" if value in ("0", "off", "no", "false") else value


def installed_numba_version() -> str | None:
    """numba's version read from its installed metadata (the ``numba-X.dist-info``
    folder next to the package), without importing numba; None when not found."""
    spec = importlib.util.find_spec("numba")
    if spec is None or not spec.submodule_search_locations:
        return None
    site = Path(next(iter(spec.submodule_search_locations))).parent
    try:
        names = [entry.name for entry in os.scandir(site)]
    except OSError:
        return None
    versions = [name[len("numba-"):-len(".dist-info")] for name in names
                if name.startswith("numba-") and name.endswith(".dist-info")]
    return versions[0] if len(versions) == 1 else None


def module_name(numba_version: str, root: Path | None = None,
                digest: str | None = None) -> str:
    """The extension module's name for these sources (``digest``: their
    ``sources_digest``, when already known), numba, numpy and Python."""
    key = "|".join((digest or sources_digest(numba_version, root), np.__version__,
                    sysconfig.get_config_var("EXT_SUFFIX") or "", sys.platform))
    return "ressort_aot_" + hashlib.sha256(key.encode()).hexdigest()[:16]


def _describe(value: Any) -> tuple | None:
    """The numba type of one argument, as the tuple ``aot_build`` records for it."""
    if isinstance(value, tuple) and hasattr(type(value), "_fields"):
        return ("namedtuple", type(value).__name__, tuple(_describe(item) for item in value))
    if type(value) is np.ndarray:
        flags = value.flags
        layout = "C" if flags.c_contiguous else "F" if flags.f_contiguous else "A"
        return ("array", value.dtype.str, value.ndim, layout, bool(flags.writeable),
                bool(flags.aligned))
    if isinstance(value, (bool, np.bool_)):
        return ("scalar", "|b1")
    if isinstance(value, int):
        return ("scalar", "<i8") if -2**63 <= value < 2**63 else None
    if isinstance(value, float):
        return ("scalar", "<f8")
    if isinstance(value, np.generic):
        return ("scalar", value.dtype.str)
    return None


def _accepts(expected: tuple, given: tuple | None) -> bool:
    """Whether an argument of type ``given`` may be passed where ``expected`` was
    compiled: the same type, or a contiguous array where any layout is taken, or a
    writable array where a read-only one is (numba's safe conversions); a NamedTuple of
    the same class whose every field is accepted."""
    if given is None or expected[0] != given[0]:
        return False
    if expected[0] == "namedtuple":
        return (expected[1] == given[1] and len(expected[2]) == len(given[2])
                and all(map(_accepts, expected[2], given[2])))
    if expected[:3] != given[:3]:
        return False
    if expected[0] == "scalar":
        return True
    layout_ok = expected[3] == given[3] or expected[3] == "A"
    mutable_ok = given[4] or not expected[4]
    aligned_ok = given[5] or not expected[5]
    return layout_ok and mutable_ok and aligned_ok


class AotEntry:
    """One entry kernel of the AOT module: its native overloads, and the JIT kernel
    for a call that none of them takes."""

    def __init__(self, module: str, overloads: list[tuple[tuple, Any]]) -> None:
        self.module = module  # e.g. "schemes.newmark"
        self.overloads = overloads  # (argument types, native function)
        self._exact = {signature: function for signature, function in overloads}

    def __call__(self, *args: Any) -> Any:
        given = tuple(_describe(a) for a in args)
        function = self._exact.get(given)
        if function is None:
            function = next((f for signature, f in self.overloads
                             if len(signature) == len(given)
                             and all(map(_accepts, signature, given))), None)
        if function is None:
            if aot_setting() == "strict":
                raise TypeError(f"no AOT signature of {self.module}.advance takes {given}")
            return jit_module(self.module).advance(*args)
        return function(*args)


def jit_module(name: str) -> types.ModuleType:
    """The numba-compiled kernel module ``ressort.numerics.<name>`` (imports numba)."""
    return importlib.import_module(f"ressort.numerics.{name}")


class AotKernels(types.ModuleType):
    """A kernel module's stand-in: ``advance`` is the AOT entry; any other name (a
    helper a test calls) comes from the JIT-compiled module, imported when asked."""

    def __init__(self, name: str, entry: AotEntry) -> None:
        super().__init__(f"ressort.numerics._aot.{name}", "AOT-compiled entry kernel")
        self.advance = entry
        self._jit_name = name
        # compiled from the very same source file as the JIT kernel and the twin
        self.__file__ = str(Path(__file__).resolve().parent / f"{name.replace('.', '/')}.py")

    def __getattr__(self, attribute: str) -> Any:
        if attribute.startswith("__"):
            raise AttributeError(attribute)
        return getattr(jit_module(self._jit_name), attribute)


def _frozen(recorded: Any) -> Any:
    """A recorded argument type (JSON lists) as the nested tuples ``_describe`` gives."""
    return tuple(_frozen(item) for item in recorded) if isinstance(recorded, list) else recorded


def _find_module() -> tuple[Path, Path] | None:
    version = installed_numba_version()
    if version is None:
        return None
    digest = sources_digest(version)  # read every source once per process
    name = module_name(version, digest=digest)
    suffix = sysconfig.get_config_var("EXT_SUFFIX") or ".so"
    for folder in candidate_folders(version, digest):
        library, manifest = folder / (name + suffix), folder / (name + ".json")
        if library.is_file() and manifest.is_file():
            return library, manifest
    return None


def _load() -> dict[str, AotKernels] | None:
    found = _find_module()
    if found is None:
        return None
    library, manifest = found
    try:
        recorded = json.loads(manifest.read_text())
        loader = importlib.machinery.ExtensionFileLoader(library.stem.split(".")[0],
                                                         str(library))
        spec = importlib.util.spec_from_file_location(loader.name, library, loader=loader)
        if spec is None:
            return None
        native = importlib.util.module_from_spec(spec)
        loader.exec_module(native)
        return {name: AotKernels(name, AotEntry(name, [
            (_frozen(signature), getattr(native, symbol))
            for symbol, signature in overloads]))
            for name, overloads in recorded["kernels"].items()}
    except (OSError, ImportError, ValueError, KeyError, AttributeError, TypeError):
        return None  # unreadable or half-written: the JIT does the work


def entry_kernels(name: str) -> AotKernels | None:
    """The AOT stand-in for kernel module ``name`` (``registry.ENTRY_MODULES``), or None when
    there is no up-to-date module for it, under ``RESSORT_AOT=0``, or when the
    environment asks for plain-Python kernels (``RESSORT_INTERPRETED``)."""
    global _loaded
    if aot_setting() == "0" or interpreted_by_environment():
        return None
    if _loaded is _NOT_LOADED:
        _loaded = _load()
    if _loaded is None and aot_setting() == "strict":
        raise RuntimeError(f"{ENV_SWITCH}=strict but no ahead-of-time module is built for "
                           "these sources: run python -m ressort.numerics.aot_build")
    return None if _loaded is None else _loaded.get(name)


def is_aot(function: Any) -> bool:
    """Whether ``function`` is an entry of the ahead-of-time module."""
    return isinstance(function, AotEntry)
