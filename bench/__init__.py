"""The benchmarks of ``make bench`` (``python -m bench.run_all``), run as modules from the
repository root (``python -m bench.kernel_bench``), and their baselines (``baselines/``),
which the tests import as ``bench.baselines`` (pytest's ``pythonpath`` is the root)."""
