"""Build the ahead-of-time kernel module (install time: ``python -m ressort.numerics.aot_build``).

Runs the JIT warm-ups (``warm_up.py``), so that every entry kernel's dispatcher holds the
signatures a deck calls it with, then hands each of those (entry, signature) pairs to
numba's ahead-of-time compiler (``numba.pycc``):
the same Python function, typed the same way, compiled into one CPython extension
module in the folder of the JIT cache, under the name ``_aot.module_name`` gives for
these sources. A JSON manifest beside it records each export's argument types, which
the loader matches calls against (``_aot.py``). The arguments are the NamedTuples of
``kernel_arrays.py``: pycc exports them as they are (its wrapper unboxes a tuple as the
JIT's dispatcher does), so no positional shim stands between Python and the kernels.

pycc compiles with its own default flags; the kernels' options of ``_jit.py`` that
change generated code are applied here: no reference counting (``use_nrt=False``) and
numpy's error model (a division by zero gives inf/NaN, reported as a non-finite state,
exactly as the JIT kernel and the twin), which pycc has no setting for: its compiler's
``Flags`` is replaced by a subclass for the duration of the build only.

Without pycc (numba removed it upstream for a successor) or without a C compiler, the
build says so and exits normally: runs then use the JIT kernels, as before.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import sys
import tempfile
import time
import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from ._aot import ENV_SWITCH, installed_numba_version, jit_module, module_name
from ._jit import KERNEL_OPTIONS, _cache_folder, interpreted_by_environment
from .schemes.registry import ENTRY_MODULES
from .warm_up import warm_up


def describe_type(numba_type: Any) -> list:
    """The recorded form of one argument type (matched by ``_aot._describe``)."""
    from numba.core import types
    from numba.np.numpy_support import as_dtype

    if isinstance(numba_type, types.BaseNamedTuple):
        return ["namedtuple", numba_type.instance_class.__name__,
                [describe_type(field) for field in numba_type.types]]
    if isinstance(numba_type, types.Array):
        return ["array", as_dtype(numba_type.dtype).str, numba_type.ndim, numba_type.layout,
                bool(numba_type.mutable), bool(numba_type.aligned)]
    if isinstance(numba_type, (types.Boolean, types.Integer, types.Float)):
        return ["scalar", as_dtype(numba_type).str]
    raise TypeError(f"argument type {numba_type} is not supported by the AOT loader")


@contextlib.contextmanager
def kernel_flags(pycc_compiler: Any) -> Iterator[None]:
    """pycc's compilation flags with the kernels' error model, restored afterwards."""
    original = pycc_compiler.Flags

    class KernelFlags(original):  # type: ignore[misc, valid-type]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            self.error_model = KERNEL_OPTIONS["error_model"]

    pycc_compiler.Flags = KernelFlags
    try:
        yield
    finally:
        pycc_compiler.Flags = original


def build(say: Any = print) -> Path | None:
    """Build the module; returns its path, or None (with the reason said) when the JIT
    kernels stay in use."""
    os.environ[ENV_SWITCH] = "0"  # the warm-ups must run (and type) the JIT kernels
    if interpreted_by_environment():
        say("AOT kernels not built: plain-Python kernels requested (RESSORT_INTERPRETED)")
        return None
    try:
        import numba
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # pycc's own deprecation notice
            from numba.pycc import CC
            from numba.pycc import compiler as pycc_compiler
    except ImportError as error:
        say(f"AOT kernels not built: numba's ahead-of-time compiler is missing ({error}); "
            "the JIT kernels are used")
        return None
    version = installed_numba_version()
    if version != numba.__version__:
        say(f"AOT kernels not built: numba {numba.__version__}'s installed metadata "
            f"says {version}; the JIT kernels are used")
        return None
    folder = _cache_folder(numba.__version__)
    if not folder:
        say("AOT kernels not built: no writable cache folder; the JIT kernels are used")
        return None
    started = time.perf_counter()
    warm_up()
    warmed = time.perf_counter()
    name = module_name(version)
    manifest: dict[str, list] = {}
    build_dir = Path(tempfile.mkdtemp(prefix="ressort-aot-"))
    try:
        cc = CC(name)
        cc.output_dir = str(build_dir)
        cc.use_nrt = bool(KERNEL_OPTIONS.get("_nrt", True))
        for entry in ENTRY_MODULES:
            dispatcher = jit_module(entry).advance
            manifest[entry] = []
            for i, signature in enumerate(dispatcher.signatures):
                result = dispatcher.overloads[signature]
                symbol = f"{entry.replace('.', '_')}_advance_{i}"
                cc.export(symbol, result.signature)(dispatcher.py_func)
                manifest[entry].append([symbol, [describe_type(t)
                                                 for t in result.signature.args]])
        try:
            with warnings.catch_warnings(), kernel_flags(pycc_compiler):
                warnings.simplefilter("ignore")
                cc.compile()
        except Exception as error:  # distutils' CompileError/LinkError, a missing cc
            say(f"AOT kernels not built: compiling the extension failed "
                f"({type(error).__name__}: {error}); the JIT kernels are used")
            return None
        target = Path(folder) / cc.output_file
        manifest_path = Path(folder) / (name + ".json")
        staged = manifest_path.with_name(f"{manifest_path.name}.{os.getpid()}.tmp")
        staged.write_text(json.dumps({"numba": version, "kernels": manifest}))
        os.replace(staged, manifest_path)
        staged = target.with_name(f"{target.name}.{os.getpid()}.tmp")
        shutil.copyfile(build_dir / cc.output_file, staged)  # /tmp may be another disk
        os.replace(staged, target)  # a loader never sees half a library
    finally:
        shutil.rmtree(build_dir, ignore_errors=True)
    exports = sum(len(v) for v in manifest.values())
    say(f"AOT kernels built: {exports} entry points, {target.stat().st_size // 1024} kB "
        f"(JIT warm-ups {warmed - started:.0f} s, AOT compilation "
        f"{time.perf_counter() - warmed:.0f} s)")
    return target


if __name__ == "__main__":
    build()
    sys.exit(0)
