"""The operating system around a run: signals, time limits, pipes, locks, output paths.

``stop`` (signals and the time limit), ``pipe`` (a closed standard output), ``run_lock``
(one writer per results file), ``output_paths`` (no result overwrites an input),
``inputs`` (bounded reads of regular files)."""
