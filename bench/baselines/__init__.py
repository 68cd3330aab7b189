"""What the benchmarks measure the kernels against, and the tests check bit for bit.

- ``scheme_references.py`` — the registry: per time scheme its plain-C loop (a file of
  ``c/`` and its entry function), its plain-Python loop and the cases it takes; how to
  run each side and compare their outcomes;
- ``plain_forces.py`` — the choc forces written plainly in Python (lists of floats),
  shared by the plain-Python loops ``euler_plain.py``, ``newmark_plain.py``,
  ``devoge_plain.py``, ``runge_kutta_plain.py``, ``adaptive_plain.py``;
- ``c/`` — the plain-C loops (``euler.c``, ``newmark.c``, ...) on the shared
  ``c/forces.h``, compiled by the benchmarks and the tests with the system compiler.

Not part of the engine: the same algorithms written again, plainly, as yardsticks.
"""
