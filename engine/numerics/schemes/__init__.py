"""The time schemes: EULER, NEWMARK, ADAPT_ORDRE2/1, RUNGE_KUTTA_54/32, DEVOGE.

One readable kernel module per scheme (``euler.py``, ``newmark.py``, ``adaptive.py``,
``runge_kutta.py``, ``devoge.py``), all with the one ``advance`` signature of
``kernel_arrays.py`` and named in one registry (``registry.py``), so that one driver
(``driver.integrate``) runs any of them. They share, unchanged, the forces of
``forces.py`` and the evaluation and archive record of ``evaluation.py``; each is
compiled (ahead of time, or by numba's JIT) and runs as its plain-Python twin under
``--interpreted`` (``_jit.py``). ``setup.py`` turns a ``TransientProblem`` and a
``SchemeSettings`` into the scheme's constants (effective matrices, coefficients);
``codes.py`` names the slots they all read.

Nothing is imported here, so that importing the package does not import numba.
"""
