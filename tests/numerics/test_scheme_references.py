"""The benchmark's baselines compute what the kernels compute, bit for bit.

``bench/scheme_reference_bench.py`` compares each compiled scheme kernel with a plain C
loop and a plain-Python loop of the same algorithm (``bench/baselines/scheme_references.py``'s
registry). A baseline that computes something else would make its ratio meaningless;
these checks, on small problems that go through every obstacle type, the fluid film's
boundary layer and dry contact, keep them honest whenever a kernel changes.
"""

from __future__ import annotations

import dataclasses
import shutil

import numpy as np
import pytest

from bench.baselines import scheme_references as R
from ressort.numerics import layout as L
from ressort.numerics.cases import chain_problem, mixed_problem
from ressort.numerics.driver import run_in_memory

SCHEMES = [entry.scheme for entry in R.REFERENCES]
WITH_CHOCS = [entry.scheme for entry in R.REFERENCES if entry.variant != R.NO_CHOC]
HAS_COMPILER = any(shutil.which(name) for name in ("cc", "gcc", "clang"))


def mixed(entry: R.Reference, steps: int = 400):
    """Five obstacle types, two excitations, initial motion, sliding friction; the film
    kept only where the scheme takes it."""
    problem = mixed_problem(n_steps=steps)
    if entry.variant == R.NO_CHOC:
        return dataclasses.replace(problem, chocs=[])
    keep_film = entry.variant == R.FLUID
    return dataclasses.replace(problem, chocs=[
        dataclasses.replace(c, fluid=c.fluid and keep_film) for c in problem.chocs])


def chain(entry: R.Reference):
    """A benchmark chain, small: the dry one struck, its chocs sticking."""
    if entry.variant == R.NO_CHOC:
        return chain_problem(4, 0, n_steps=60)
    if entry.variant == R.DRY:
        return R._struck(R._dry(chain_problem(4, 2, n_steps=300)))
    return chain_problem(4, 2, n_steps=60)


def archive(job: R.Job) -> np.ndarray:
    """Every archived choc row of the kernel's run."""
    return run_in_memory(job.problem, job.settings, interpreted=False).choc


@pytest.fixture(scope="module")
def compiled(tmp_path_factory):
    if not HAS_COMPILER:
        pytest.skip("no C compiler (cc, gcc or clang) on this machine: the C baselines "
                    "cannot be built")
    return R.CompiledReferences(tmp_path_factory.mktemp("references"))


@pytest.mark.parametrize("scheme", WITH_CHOCS)
def test_the_test_problems_reach_contact_slip_and_stick(scheme):
    """The mixed problem really goes through contact with every choc, sliding; the dry
    chain sticks (else the comparisons below would not cover those forces)."""
    entry = R.reference(scheme)
    rows = archive(R.Job.of(entry, mixed(entry)))
    contact = rows[:, :, L.O_CONTACT] == 1.0
    assert np.all(contact.any(axis=0))
    sliding = contact & (rows[:, :, L.O_STICK] == 0.0) & (rows[:, :, L.O_FORCE_TANG] != 0.0)
    assert sliding.any()
    if entry.variant == R.DRY:
        assert (archive(R.Job.of(entry, chain(entry)))[:, :, L.O_STICK] == 1.0).any()


@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("build", [mixed, chain], ids=["mixed", "chain"])
def test_c_baseline_reproduces_the_kernel(compiled, scheme, build):
    entry = R.reference(scheme)
    job = R.Job.of(entry, build(entry))
    kernel = R.run_kernel(job)
    outcome = R.run_c(compiled.function(entry), job)
    assert outcome.steps == kernel.steps
    assert outcome.agrees(kernel, exact=True)


@pytest.mark.parametrize("scheme", SCHEMES)
@pytest.mark.parametrize("build", [mixed, chain], ids=["mixed", "chain"])
def test_plain_python_baseline_reproduces_the_kernel(scheme, build):
    entry = R.reference(scheme)
    job = R.Job.of(entry, build(entry))
    assert R.run_plain(job).agrees(R.run_kernel(job), exact=True)


def test_agreement_is_bit_for_bit():
    """One ulp apart is a disagreement; 1e-12 relative tolerates it only when asked."""
    entry = R.reference("EULER")
    kernel = R.run_kernel(R.Job.of(entry, chain(entry)))
    nudged = dataclasses.replace(kernel, q=np.nextafter(kernel.q, np.inf))
    assert not nudged.agrees(kernel)
    assert nudged.agrees(kernel, exact=False)
    assert not dataclasses.replace(kernel, steps=kernel.steps + 1).agrees(kernel)


def test_baselines_refuse_full_matrices(compiled):
    """What the baselines do not write (full generalized matrices) is refused, not
    silently computed otherwise."""
    entry = R.reference("DEVOGE")
    problem = R._dry(chain_problem(3, 1, n_steps=10))
    problem = dataclasses.replace(problem, mass=np.diag(problem.mass))
    job = R.Job.of(entry, problem)
    assert R.run_kernel(job).steps == 10  # the kernel takes it
    with pytest.raises(ValueError, match="diagonal matrices only"):
        R.run_c(compiled.function(entry), job)
    with pytest.raises(ValueError, match="diagonal matrices only"):
        R.run_plain(job)


@pytest.mark.skipif(not HAS_COMPILER, reason="no C compiler (cc, gcc or clang) on this "
                    "machine: the C baselines cannot be built")
def test_the_kernel_bench_s_c_loop_reproduces_the_kernel(tmp_path):
    """``bench/kernel_bench.py`` calls the EULER C loop with archive buffers of its own:
    they must have the kernel's layout (a choc archive one column short had the C loop
    write past its buffer, and the bench abort on a corrupted heap)."""
    from bench import kernel_bench

    assert kernel_bench.archive_buffers(3, 2)[-1].shape == (kernel_bench.CAPACITY, 2, L.N_OUT)
    library, _ = kernel_bench.build_c(tmp_path)
    assert library is not None
    for problem in (chain_problem(4, 2, n_steps=200), chain_problem(3, 5, n_steps=200)):
        assert all(np.array_equal(c, k) for c, k in zip(
            kernel_bench.run_c(library, problem), kernel_bench.run_kernel(problem),
            strict=True))
