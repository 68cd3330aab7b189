"""numerics layer: arrays in, arrays out. One entry: ``driver.integrate``.

- ``problem.py``  — ``TransientProblem`` (modal matrices, excitations, chocs), packed
  once into kernel arrays when it is built; ``layout.py`` the codes and columns they
  share;
- ``kernel_arrays.py`` — the five NamedTuples every kernel takes (problem, scheme
  constants, state, workspace, archive) and their allocation;
- ``obstacle_frame.py`` — the obstacle frame P from NORM_OBST / ANGL_VRIL;
- ``forces.py``   — obstacle distance and normal, fluid film, boundary layer, dry
  contact, Coulomb friction (kernel code);
- ``evaluation.py`` — what every scheme shares: the load, one evaluation of the
  accelerations, the archive record (kernel code);
- ``schemes/``    — one kernel per time scheme, EULER's among them (``schemes/euler.py``:
  the added-mass fixed point, the algorithm in one readable place), the registry, the
  scheme constants (``setup.py``);
- ``driver.py``   — ``integrate``: the chunked driver of any scheme (bounded memory,
  callback per chunk);
- ``kernel.py``   — which execution runs: ahead of time (``_aot.py``, built by
  ``aot_build.py``), numba's JIT or the plain-Python twin (``_jit.py`` explains how one
  source gives all three); ``warm_up.py`` compiles every kernel at install time;
- ``timestep.py`` — VERI_PAS limit period; ``errors.py`` the failures;
- ``cases.py``    — the seed SDND111 and synthetic chains, for tests and benchmarks;
- ``wear.py``     — choc statistics (POST_DYNA_MODA_T); ``stoppable.py`` stoppable
  dense solves.

Nothing is imported here, so that importing the package does not import numba.
"""
