"""Which execution of a time scheme's kernel runs: ahead of time, JIT, or plain Python.

``scheme_kernels(scheme)`` returns the module whose ``advance`` integrates ``scheme``
(the registry, ``schemes/registry.py``): by default the ahead-of-time build when the
install step made one for these sources (``_aot.py``: no numba import at run time), else
numba's JIT; the plain-Python twin when ``interpreted=True`` or when the environment has
``RESSORT_INTERPRETED=1``. All are the same source lines (``_jit.py`` explains how).
This is the only module that chooses; ``_aot.py`` and ``_jit.py`` know nothing of it.
"""

from __future__ import annotations

import importlib
import types
from typing import Any

from . import _aot
from ._jit import interpreted_by_environment, interpreted_module
from .schemes.registry import KERNEL_MODULES


def kernel_module(name: str, interpreted: bool | None = None) -> types.ModuleType:
    """The kernel module ``ressort.numerics.<name>`` (``schemes.euler``,
    ``schemes.newmark``, ...) as it runs: its plain-Python twin when ``interpreted`` (or
    the env), else the ahead-of-time build when there is one for these sources, else
    numba's JIT."""
    if interpreted is None:
        interpreted = interpreted_by_environment()
    if interpreted:
        return interpreted_module(name)
    ahead_of_time = _aot.entry_kernels(name)
    if ahead_of_time is not None:
        return ahead_of_time
    return importlib.import_module(f"ressort.numerics.{name}")


def scheme_kernels(scheme: str, interpreted: bool | None = None) -> types.ModuleType:
    """The kernel module integrating ``scheme`` (a key of the registry)."""
    return kernel_module(KERNEL_MODULES[scheme], interpreted)


def is_compiled(function: Any) -> bool:
    """True when ``function`` is a numba dispatcher (has a ``py_func``) or an entry of
    the ahead-of-time module (``_aot.AotEntry``)."""
    return hasattr(function, "py_func") or _aot.is_aot(function)


def compiled_available() -> bool:
    """True when the default kernels are really compiled (AOT module, or numba present;
    env not set)."""
    return is_compiled(scheme_kernels("EULER", False).advance)
