"""Linear sparse solvers of the physical basis (the direct transient and the harmonic
response): plain Python over scipy.sparse, no compiled kernel. The folder is left out of
the kernels' source digest (``_jit.sources_digest``): editing it does not invalidate the
compiled modal kernels."""
