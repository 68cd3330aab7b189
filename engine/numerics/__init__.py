"""numerics layer: arrays in, arrays out.

- ``problem.py``  — ``TransientProblem`` (modal matrices, excitations, chocs) and its
  packing into kernel arrays; ``layout.py`` the codes and columns they share;
- ``obstacle_frame.py`` — the obstacle frame P from NORM_OBST / ANGL_VRIL;
- ``forces.py``   — obstacle distance and normal, fluid film, boundary layer, dry
  contact, Coulomb friction (kernel code);
- ``euler.py`` — the EULER loop with the added-mass fixed point (kernel code, the
  algorithm in one readable place); ``kernel.py`` picks the compiled or the
  plain-Python execution of it (``_jit.py`` explains how one source gives both);
- ``driver.py``   — the chunked driver (bounded memory, callback per chunk);
- ``timestep.py`` — VERI_PAS limit period; ``errors.py`` the failures;
- ``cases.py``    — the seed SDND111 and synthetic chains, for tests and benchmarks.

Nothing is imported here, so that importing the package does not import numba.
"""
