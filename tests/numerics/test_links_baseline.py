"""The plain-C baseline of the link laws (``bench/baselines/c/forces.h``: FLAMBAGE, the
static/dynamic Coulomb coefficients, ADAPT's 14-real copy) computes what the compiled
kernels compute, bit for bit — what keeps ``bench/links_bench.py``'s ratio honest."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from bench import links_bench
from bench.baselines import scheme_references as R
from ressort.numerics import layout as L
from ressort.numerics.driver import run_in_memory

HAS_COMPILER = any(shutil.which(name) for name in ("cc", "gcc", "clang"))


@pytest.fixture(scope="module")
def compiled(tmp_path_factory):
    if not HAS_COMPILER:
        pytest.skip("no C compiler (cc, gcc or clang) on this machine: the C baselines "
                    "cannot be built")
    return R.CompiledReferences(tmp_path_factory.mktemp("links"))


@pytest.mark.parametrize("scheme", links_bench.SCHEMES)
def test_the_c_links_reproduce_the_kernel(compiled, scheme) -> None:
    job = links_bench.job(scheme, 4, 4, 400)
    rows = run_in_memory(job.problem, job.settings, interpreted=False).choc
    # the case really buckles its FLAMBAGE stops, and its friction chocs strike and stick
    # (any record: ADAPT's records of its accepted state keep a stale crush with 4 links)
    assert np.all(rows[:, 0::2, L.O_CRUSH].max(axis=0) > 0.0)
    assert np.all((rows[:, 1::2, L.O_STICK] == 1.0).any(axis=0))
    kernel = R.run_kernel(job)
    assert R.run_c(compiled.function(R.reference(scheme)), job).agrees(kernel)
