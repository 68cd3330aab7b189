"""The time schemes Ressort integrates, and the kernel module of each: the one registry.

Every module named here has an ``advance`` with the common signature of
``kernel_arrays.py``; the driver (``driver.integrate``), the kernel selector
(``kernel.py``), the ahead-of-time build (``aot_build.py``) and the warm-ups
(``warm_up.py``) all read this table, so a scheme is added here once. Names are
relative to ``ressort.numerics``. Plain data: importing it imports no kernel.
"""

from __future__ import annotations

KERNEL_MODULES = {
    "EULER": "schemes.euler",
    "NEWMARK": "schemes.newmark",
    "ADAPT_ORDRE2": "schemes.adaptive",
    "ADAPT_ORDRE1": "schemes.adaptive",
    "RUNGE_KUTTA_54": "schemes.runge_kutta",
    "RUNGE_KUTTA_32": "schemes.runge_kutta",
    "DEVOGE": "schemes.devoge",
}
SCHEMES = tuple(KERNEL_MODULES)
# the modules whose ``advance`` Python calls, each once
ENTRY_MODULES = tuple(dict.fromkeys(KERNEL_MODULES.values()))
