"""The ADAPT_ORDRE2/1 benchmark baselines (plain C, plain Python) compute what the
compiled kernel computes, bit for bit — else their timings would compare nothing.

Tiny problems: the seed (1 mode, 1 fluid choc) over a short span, a chain of 3 modes
with 2 fluid chocs (fixed point at every attempt), the same chain with dry chocs (one
evaluation per attempt) and VITE_MIN='MAXI'. Each run starts from rest, so it goes
through the rejections, the forced step and the growth after quiet steps; the archive
is kept in a small ring so the kernel is called in several chunks.
"""

from __future__ import annotations

import dataclasses
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parent.parent / "bench"
sys.path.insert(0, str(BENCH))

import adaptive_reference_bench as bench  # noqa: E402

from engine.numerics.cases import chain_problem, seed_problem  # noqa: E402

RING = 7  # archive rows kept: several kernel calls, a wrapped C ring


def seed():
    table = np.arange(0.0, 1.0, 0.0025)
    return seed_problem(1, t_end=3.0e-3, abscissae=table)


def fluid_chain():
    return chain_problem(3, 2, n_steps=150)


def dry_chain():
    problem = chain_problem(3, 2, n_steps=150, force=0.05)  # pushes the masses into contact
    return dataclasses.replace(problem, chocs=[dataclasses.replace(c, fluid=False)
                                               for c in problem.chocs])


CASES = {"seed": (seed, "NORM"), "fluid chain": (fluid_chain, "NORM"),
         "dry chain, VITE_MIN=MAXI": (dry_chain, "MAXI")}


def chosen(scheme, problem, vite_min):
    return dataclasses.replace(bench.settings(scheme, problem), vite_min=vite_min)


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    if not (shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")):
        pytest.skip("no C compiler on this machine: the C baseline cannot be built")
    built, how = bench.build_c(tmp_path_factory.mktemp("adaptive_c"))
    assert built is not None, how
    return built


@pytest.fixture(scope="module", params=list(CASES))
def case(request):
    build, vite_min = CASES[request.param]
    return build, vite_min


@pytest.mark.parametrize("scheme", bench.SCHEMES)
def test_both_baselines_reproduce_the_kernel(library, case, scheme):
    build, vite_min = case
    problem = build()
    settings = chosen(scheme, problem, vite_min)
    kernel = bench.run_kernel(problem, settings, capacity=RING)
    accepted, rejected, evaluations, forced = kernel.counts
    # the run is not trivial: rejections, the forced step, steps after it, records
    assert rejected > 0 and forced >= 1 and accepted > 20 and evaluations >= accepted
    assert len(kernel.archive[0]) == RING
    assert np.all(np.diff(kernel.archive[0]) >= 0.0)  # the last slots may repeat t_end
    c_run = bench.run_c(library, build(), settings, capacity=RING)
    assert c_run.counts == kernel.counts
    assert c_run.same_as(kernel)
    python_run = bench.run_python(build(), settings, capacity=RING)
    assert python_run.counts == kernel.counts
    assert python_run.same_as(kernel)


def test_the_comparison_sees_a_different_algorithm(library):
    """ORDRE1 and ORDRE2 take the same steps here but not the same states: the check
    must tell them apart (so it is not comparing nothing)."""
    problem = fluid_chain()
    order2 = bench.run_kernel(problem, chosen("ADAPT_ORDRE2", problem, "NORM"))
    order1 = bench.run_c(library, problem, chosen("ADAPT_ORDRE1", problem, "NORM"))
    assert not order1.same_as(order2)
    assert not bench.run_python(problem, chosen("ADAPT_ORDRE1", problem, "NORM")).same_as(
        order2)


def test_friction_is_refused_by_the_c_baseline(library):
    problem = chain_problem(3, 1, n_steps=10, fluid=False, friction=True)
    with pytest.raises(RuntimeError, match="status -1"):
        bench.run_c(library, problem, chosen("ADAPT_ORDRE2", problem, "NORM"))
