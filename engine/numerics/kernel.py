"""Which execution of the transient kernels to use: compiled (numba) or plain Python.

``kernels()`` returns a module exposing ``advance`` (and the helpers of
``euler.py``): the compiled one by default — ahead of time when the install step
built it for these sources (``_aot.py``: no numba import at run time), else numba's JIT —
the plain-Python twin when ``interpreted=True`` or when the environment has
``RESSORT_INTERPRETED=1``. All are the same source lines (``euler.py`` and
``forces.py``); see ``_jit.py``.
"""

from __future__ import annotations

import importlib
import types

from ._jit import interpreted_by_environment, interpreted_module, is_compiled


def kernel_module(name: str, interpreted: bool | None = None) -> types.ModuleType:
    """The kernel module ``ressort.numerics.<name>`` (``euler``, ``schemes.newmark``,
    ...) as it runs: its plain-Python twin when ``interpreted`` (or the env), else the
    ahead-of-time build when there is one for these sources, else numba's JIT."""
    if interpreted is None:
        interpreted = interpreted_by_environment()
    if interpreted:
        return interpreted_module(name)
    from ._aot import entry_kernels

    ahead_of_time = entry_kernels(name)
    if ahead_of_time is not None:
        return ahead_of_time
    return importlib.import_module(f"ressort.numerics.{name}")


def kernels(interpreted: bool | None = None) -> types.ModuleType:
    """The module holding EULER's ``advance``: compiled unless ``interpreted`` (or the
    env)."""
    return kernel_module("euler", interpreted)


def compiled_available() -> bool:
    """True when the default kernels are really compiled (AOT module, or numba present;
    env not set)."""
    return is_compiled(kernels(False).advance)


def warm_up() -> bool:
    """Compile the time loop now (or load it from numba's on-disk cache).

    Called once at install time (``make``), so that the first deck a user runs does not
    pay for the compilation. Returns whether the compiled kernel is in use.
    """
    from .cases import seed_problem
    from .driver import run_in_memory

    run_in_memory(seed_problem(1, t_end=2.0e-5), interpreted=False)
    return compiled_available()


if __name__ == "__main__":
    print("time loop compiled:" if warm_up() else "time loop runs in plain Python:",
          "ready")
