"""Speed of POST_DYNA_MODA_T's statistics on a long synthetic choc history.

Run: ``python -m bench.postpro_bench [samples]`` (default 10⁶ archived instants of a
force that is on 10 % of the time, 500 chocs). Prints the best of three runs of each
algorithm (§7.2 USURE constant step, §7.3 variable step, §7.4 IMPACT). Not a test: the
figure depends on the machine.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from ressort.numerics import wear


def main(samples: int = 1_000_000) -> None:
    t = np.arange(samples) * 1e-5
    fn = np.where(np.sin(2 * np.pi * 50 * t) > 0.95, 100.0, 0.0)
    zero = np.zeros(samples)
    signals = wear.ChocSignals(fn=fn, ft1=zero, ft2=zero, vn=zero, vt1=zero, vt2=zero,
                               position=np.zeros((samples, 3)), stick=zero)
    settings = wear.Settings(start=0.0, stop=float(t[-1]), rest=3e-5)
    for algorithm in (wear.usure_constant_step, wear.usure_variable_step, wear.impacts):
        best = min(_timed(algorithm, t, signals, settings) for _ in range(3))
        print(f"{algorithm.__name__:<22} {samples:>9} samples  {best:7.3f} s  "
              f"{samples / best:10.3g} samples/s")


def _timed(algorithm, t, signals, settings) -> float:
    started = time.perf_counter()
    algorithm(t, signals, settings)
    return time.perf_counter() - started


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000)
