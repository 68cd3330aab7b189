"""The time schemes other than EULER: NEWMARK, ADAPT_ORDRE2/1, RUNGE_KUTTA_54/32, DEVOGE.

One readable kernel module per scheme (``newmark.py``, ``adaptive.py``,
``runge_kutta.py``, ``devoge.py``), all with the same ``advance`` signature so that one
chunked driver (``driver.py``) runs any of them. They share, unchanged, the force
evaluation of ``forces.py`` / ``euler.py`` and the archive writer of ``archive.py``;
like EULER they are compiled by numba and run as their plain-Python twin under
``--interpreted`` (``_jit.py``). ``setup.py`` turns a ``TransientProblem`` and a
``SchemeSettings`` into the scheme's extra arrays (effective matrices, coefficients).

Nothing is imported here, so that importing the package does not import numba.
"""
