"""One algorithm, two executions: the plain-Python twin equals the compiled kernel bit
for bit, and cutting a run into chunks changes nothing."""

from __future__ import annotations

import numpy as np
import pytest

from ressort.numerics import layout as L
from ressort.numerics.cases import mixed_problem, seed_problem
from ressort.numerics.driver import integrate, run_in_memory
from ressort.numerics.kernel import is_compiled, scheme_kernels

FIELDS = ("t", "order", "q", "v", "a", "choc")


def assert_identical(first, second):
    for name in FIELDS:
        x, y = getattr(first, name), getattr(second, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y), f"{name}: max difference {np.max(np.abs(x - y))}"


def test_the_twin_is_plain_python_and_the_kernel_compiled():
    compiled, twin = scheme_kernels("EULER", False), scheme_kernels("EULER", True)
    assert is_compiled(compiled.advance) and is_compiled(compiled.evaluate)
    assert not is_compiled(twin.advance)
    # the twin's helpers are the interpreted ones too, not the compiled dispatchers
    assert not is_compiled(twin.evaluate) and not is_compiled(twin.reset_choc_states)
    assert twin.__file__ == compiled.__file__  # the very same source file


@pytest.mark.parametrize("run", [1, 2])
def test_twin_equals_kernel_on_the_seed(run):
    problem = seed_problem(run, t_end=0.02)  # 2 000 steps
    assert_identical(run_in_memory(problem), run_in_memory(problem, interpreted=True))


def test_twin_equals_kernel_on_the_mixed_case():
    problem = mixed_problem(n_steps=2000)
    compiled = run_in_memory(problem)
    twin = run_in_memory(problem, interpreted=True)
    assert_identical(compiled, twin)
    normal = compiled.choc[:, :, L.O_FORCE_NORMAL]
    distance = compiled.choc[:, :, L.O_DISTANCE]
    # every choc touches at some archived instant; the fluid one even penetrates
    assert np.all(normal.max(axis=0) > 0.0)
    assert np.all(distance.min(axis=0) < 0.0)
    # friction acts: the local x force (obstacle axis) is non-zero somewhere
    assert np.any(compiled.choc[:, 1, L.O_FORCE_LOCAL] != 0.0)


@pytest.mark.parametrize("chunk_rows, steps_per_call", [(1, None), (7, 13), (50, 1000), (3, 1)])
def test_chunked_equals_single_pass(chunk_rows, steps_per_call):
    problem = mixed_problem(n_steps=1500, archive_every=4)
    single = run_in_memory(problem, chunk_rows=10_000)
    assert single.t.shape[0] == problem.n_archives
    chunked = run_in_memory(problem, chunk_rows=chunk_rows, steps_per_call=steps_per_call)
    assert_identical(single, chunked)


def test_chunked_seed_equals_single_pass():
    problem = seed_problem(1, t_end=0.05, archive_every=3)
    assert_identical(run_in_memory(problem, chunk_rows=100_000),
                     run_in_memory(problem, chunk_rows=17, steps_per_call=101))


def test_last_step_is_archived_when_not_a_multiple_of_pas_arch():
    problem = seed_problem(1, t_end=0.001, archive_every=30)  # 100 steps
    result = run_in_memory(problem)
    assert list(result.order) == [0, 30, 60, 90, 100]
    assert problem.n_archives == 5
    assert result.t[-1] == pytest.approx(0.001, abs=1e-15)


def test_zero_steps_archives_the_initial_state_only():
    problem = seed_problem(1, t_end=0.0)
    result = run_in_memory(problem)
    assert list(result.order) == [0]
    assert result.summary.completed


def test_callback_chunks_are_consecutive_and_can_stop_the_run():
    problem = seed_problem(2, t_end=0.01, archive_every=1)  # 1 000 steps, 1 001 rows
    seen = []

    def stop_after_three(chunk):
        seen.append((chunk.first_row, chunk.rows, chunk.steps_done))
        return len(seen) < 3

    summary = integrate(problem, stop_after_three, chunk_rows=100)
    assert not summary.completed
    assert [s[0] for s in seen] == [0, 100, 200]
    assert all(rows == 100 for _, rows, _ in seen)
    assert summary.rows == 300 and summary.steps_done == 299
