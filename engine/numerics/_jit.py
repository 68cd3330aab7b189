"""One algorithm, two executions: compiled with numba, or plain Python.

The numerical kernels (``forces.py``, ``evaluation.py``, ``schemes/*.py``) are written
once, as ordinary Python functions over numpy arrays, scalars and NamedTuples of them
(``kernel_arrays.py``), and decorated with ``@kernel``.

- Imported normally (``ressort.numerics.schemes.euler``) they are compiled by numba
  (``njit(cache=True)``: compiled code is kept on disk next to the sources, so the
  compilation cost is paid once per machine, not once per run).
- Imported a second time under the synthetic package ``ressort.numerics._interpreted``
  (see ``interpreted_module``) the very same source lines run as plain Python: that is
  the readable "twin" used for debugging and for the compiled/interpreted comparisons.
  Because the twin is a second import of the same files, its helper calls resolve to
  the interpreted helpers too (relative imports inside the synthetic package).
- ``RESSORT_INTERPRETED=1`` in the environment makes even the normal import plain
  Python (useful under a debugger, or where numba is unavailable).

Import never fails because of numba: without numba, or when no cache directory is
writable, we fall back to uncached compilation or to plain Python.

Which of these a run uses is chosen in ``kernel.py`` (with the ahead-of-time build of
``_aot.py``, compiled from the same sources); this module only compiles.

Because kernels allocate nothing (work arrays come from the driver), they are compiled
without numba's reference counting of arrays (``_nrt=False``): its atomic operations at
every helper call cost more than the arithmetic of a small time step.
"""

from __future__ import annotations

import hashlib
import importlib
import os
import sys
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

from ressort.host.user_cache import user_cache_folder

F = TypeVar("F", bound=Callable[..., Any])

INTERPRETED_PACKAGE = "ressort.numerics._interpreted"
ENV_SWITCH = "RESSORT_INTERPRETED"


def interpreted_by_environment() -> bool:
    """True when the user asked, through the environment, for plain-Python kernels."""
    return os.environ.get(ENV_SWITCH, "").strip() not in ("", "0")


# Measured: ~11 ns per array argument per helper call with reference counting, which
# made a one-mode step 3 to 4 times slower. ``_nrt`` is numba's switch for it; a numba
# version that refuses it gets the default (correct, slower).
# ``error_model='numpy'``: a division by zero gives inf/NaN (which the time loop
# reports as ``STATUS_NON_FINITE``) instead of raising, exactly as the twin's numpy
# scalars do.
# These options, like every numerics source file, are part of the on-disk cache's
# folder name (``_cache_folder``): changing any of them compiles afresh.
# ``inline='always'``: helpers are inlined into their callers at numba's IR level, so
# a time step is one function instead of a tree of calls that pass a dozen arrays each
# (measured: a seed step 2.6x faster, bit-identical results). A kernel stays callable
# on its own from Python, compiled as usual.
KERNEL_OPTIONS = {"_nrt": False, "error_model": "numpy", "inline": "always"}


_cache_configured = False


#: numerics folders without any compiled kernel (the sparse linear solvers): not part of
#: the digest, so that editing them keeps the compiled kernels valid
KERNEL_FREE_FOLDERS = ("linear",)


def sources_digest(numba_version: str, root: Path | None = None) -> str:
    """A digest of every numerics source file (under ``root``, default this folder), the
    numba version and the kernel options: what a compiled kernel depends on."""
    digest = hashlib.sha256(f"{numba_version}|{sorted(KERNEL_OPTIONS.items())}".encode())
    here = root or Path(__file__).resolve().parent
    for source in sorted(here.rglob("*.py")):
        if source.relative_to(here).parts[0] in KERNEL_FREE_FOLDERS:
            continue
        digest.update(str(source.relative_to(here)).encode())
        digest.update(source.read_bytes())
    return digest.hexdigest()[:20]


def candidate_folders(numba_version: str, digest: str | None = None) -> list[Path]:
    """Where the compiled forms of this version of the sources live (``digest``: their
    ``sources_digest``, when already known), in order of preference: next to the
    sources, else in the user's cache directory."""
    name = f"numba-{digest or sources_digest(numba_version)}"
    here = Path(__file__).resolve().parent
    return [here / "__pycache__" / name, user_cache_folder() / name]


def _cache_folder(numba_version: str) -> str:
    """A cache folder named after ``sources_digest``: every numerics source file, the
    numba version and the kernel options.

    numba keys a cached function on its own file's time stamp and size only: a change in
    a module the kernel reads at compile time (the column numbers of ``layout.py``, a
    helper of ``forces.py``) would otherwise leave a stale compiled kernel that disagrees
    with its plain-Python twin. Under a folder of its own per version of the sources, an
    edited, merged or upgraded tree always compiles afresh. The ahead-of-time module
    (``_aot.py``) lives in the same folder, for the same reason.
    """
    for folder in candidate_folders(numba_version):
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(folder, os.W_OK):
            return str(folder)
    return ""  # nowhere writable: numba's own choice (or no cache, see _compile)


def _configure_cache(numba: Any) -> None:
    global _cache_configured
    if _cache_configured:
        return
    _cache_configured = True
    if not numba.config.CACHE_DIR:  # a user's NUMBA_CACHE_DIR is theirs to manage
        folder = _cache_folder(numba.__version__)
        if folder:
            numba.config.CACHE_DIR = folder


def _compile(function: F, options: dict[str, Any]) -> F:
    try:
        import numba
    except ImportError:  # pragma: no cover - numba is a declared dependency
        return function
    _configure_cache(numba)
    for attempt in (options, {k: v for k, v in options.items() if k != "_nrt"}):
        try:
            return numba.njit(cache=True, **attempt)(function)
        except RuntimeError:
            # numba refuses cache=True when it finds no writable cache location;
            # compile without the on-disk cache rather than failing the import.
            return numba.njit(**attempt)(function)
        except (TypeError, KeyError):
            continue  # option unknown to this numba version
    return numba.njit(function)


def kernel(function: F | None = None, *, inline: bool = True) -> Any:
    """Compile ``function`` with numba unless it belongs to the interpreted twin.

    ``@kernel`` inlines the function into its compiled callers; ``@kernel(inline=False)``
    keeps it a separate compiled function (for a large body called from several places,
    where inlining would only multiply the compilation time).
    """
    def decorate(target: F) -> F:
        if target.__module__.startswith(INTERPRETED_PACKAGE + ".") \
                or interpreted_by_environment():
            return target
        options = dict(KERNEL_OPTIONS)
        if not inline:
            options.pop("inline")
        return _compile(target, options)

    return decorate if function is None else decorate(function)


def interpreted_module(name: str) -> types.ModuleType:
    """Import ``ressort.numerics.<name>`` a second time, as plain Python.

    The synthetic package ``ressort.numerics._interpreted`` has the numerics folder as
    its path, so ``ressort.numerics._interpreted.schemes.euler`` is ``schemes/euler.py``
    again, and its relative imports (``from ..evaluation import ...``) pick the
    interpreted ``evaluation.py``.
    """
    package = sys.modules.get(INTERPRETED_PACKAGE)
    if package is None:
        package = types.ModuleType(INTERPRETED_PACKAGE, "plain-Python twin of the kernels")
        package.__path__ = [str(Path(__file__).resolve().parent)]
        package.__package__ = INTERPRETED_PACKAGE
        sys.modules[INTERPRETED_PACKAGE] = package
    return importlib.import_module(f"{INTERPRETED_PACKAGE}.{name}")
