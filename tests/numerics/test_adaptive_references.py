"""The ADAPT_ORDRE2/1 baselines (``bench/baselines/c/adaptive.c``,
``bench/baselines/adaptive_plain.py``)
follow the kernel's every decision, not only its last state.

``test_scheme_references.py`` checks every scheme's last archived row and accepted
steps. An adaptive scheme also decides which attempts to reject and which records to
keep: here the accepted and rejected steps, the evaluations of the accelerations and
every archived record (instant, order, step, q, predicted v, a, choc columns) must be
the kernel's, bit for bit. The archive is kept in a small ring, so the kernel is called
in several chunks and the C ring wraps. Tiny problems, each starting from rest, so each
goes through the rejections, the forced step and the growth after quiet steps: the
seed over a short span, a chain of 3 modes with 2 fluid chocs (a fixed point at every
attempt), five obstacle types with dry chocs striking (one evaluation per attempt)
and VITE_MIN='MAXI'.
"""

from __future__ import annotations

import ctypes
import dataclasses
import shutil

import numpy as np
import pytest

from bench.baselines import scheme_references as R
from ressort.numerics import layout as L
from ressort.numerics.cases import chain_problem, mixed_problem, seed_problem
from ressort.numerics.driver import run_in_memory
from ressort.numerics.kernel import scheme_kernels
from ressort.numerics.kernel_arrays import allocate
from ressort.numerics.problem import initial_state
from ressort.numerics.schemes import codes as S

SCHEMES = ("ADAPT_ORDRE2", "ADAPT_ORDRE1")
RING = 7  # archived records kept: several kernel calls, a wrapped C ring
HAS_COMPILER = any(shutil.which(name) for name in ("cc", "gcc", "clang"))


@dataclasses.dataclass
class Run:
    """Everything the two loops must agree on."""

    counts: tuple[int, int, int]  # accepted steps, rejected attempts, evaluations
    final: tuple[np.ndarray, ...]  # q, v, a
    records: tuple[np.ndarray, ...]  # the last RING: t, order, dt, q, vp, a, choc


def same(one: Run, other: Run) -> bool:
    return (one.counts == other.counts
            and all(np.array_equal(x, y) for x, y in zip(one.final, other.final, strict=True))
            and all(np.array_equal(x, y) for x, y in zip(one.records, other.records,
                                                         strict=True)))


def kernel_run(job: R.Job) -> Run:
    """The compiled kernel called as its driver calls it, keeping the final state and
    the last RING records (the driver keeps those to itself)."""
    module = scheme_kernels(job.settings.scheme, interpreted=False)
    constants = job.constants()
    state, work, archive = allocate(*initial_state(job.problem), len(job.problem.chocs), RING)
    pieces: list[tuple[np.ndarray, ...]] = []
    while state.progress[S.P_DONE] == 0:
        rows, status, *_ = module.advance(job.problem.arrays, constants, state, work, archive,
                                          2**62, 2**62)
        assert status == L.STATUS_OK
        pieces = pieces[-1:] + [tuple(x[:rows].copy() for x in archive)]
    records = tuple(np.concatenate([p[k] for p in pieces])[-RING:] for k in range(7))
    progress = state.progress
    counts = tuple(int(progress[k]) for k in (S.P_STEPS, S.P_REJECTED, S.P_EVALUATIONS))
    return Run(counts, (state.q, state.v, state.a), records)


def c_run(function, job: R.Job) -> Run:
    """The C loop with a ring of RING records (SCHEME_ARGS of c/forces.h)."""
    data = job.problem.arrays
    extra = [np.ascontiguousarray(x) for x in job.constants()]
    n, nc = job.problem.n_modes, len(job.problem.chocs)
    q, v = initial_state(job.problem)
    a = np.zeros(n)
    out = (np.zeros(RING), np.zeros(RING, dtype=np.int64), np.zeros(RING),
           np.zeros((RING, n)), np.zeros((RING, n)), np.zeros((RING, n)),
           np.zeros((RING, nc, L.N_OUT)))
    counts = np.zeros(R.N_COUNTS, dtype=np.int64)
    arrays = [np.ascontiguousarray(x) for x in (
        data.modal_diag, data.exc_table, data.exc_coef, data.exc_vectors, data.exc_x,
        data.exc_y, data.choc_flags, data.choc_params, data.choc_modes,
        data.choc_geometry[:, :6],  # the C loops know no support motion (rows 6-11)
        data.added_mass_shape)]
    pointer = R._pointer
    status = function(
        ctypes.c_int(n), ctypes.c_int(nc), ctypes.c_int(data.exc_table.shape[0]),
        *[pointer(x) for x in arrays], ctypes.c_double(data.t0), ctypes.c_double(data.dt),
        ctypes.c_int64(data.n_steps), ctypes.c_int64(data.archive_every),
        ctypes.c_int64(data.nmax_iter), ctypes.c_double(data.resi_rela),
        *[pointer(x) for x in extra], pointer(q), pointer(v), pointer(a),
        ctypes.c_int64(RING), *[pointer(x) for x in out], pointer(counts))
    assert status == 0
    rows = int(counts[3])
    order = (np.arange(RING) + rows) % RING if rows > RING else np.arange(rows)
    return Run(tuple(int(x) for x in counts[:3]), (q, v, a), tuple(x[order] for x in out))


def plain_run(job: R.Job) -> Run:
    from bench.baselines import adaptive_plain

    q0, v0 = initial_state(job.problem)
    q, v, _, a, counts, archive = adaptive_plain.run(job.problem.arrays, q0.tolist(),
                                                     v0.tolist(), job.constants())
    kept = archive[-RING:]
    nc = len(job.problem.chocs)
    records = (np.array([r[0] for r in kept]), np.array([r[1] for r in kept], dtype=np.int64),
               np.array([r[6] for r in kept]),
               *(np.array([r[k] for r in kept]).reshape(len(kept), -1) for k in (2, 3, 4)),
               np.array([r[5] for r in kept], dtype=float).reshape(len(kept), nc, L.N_OUT))
    return Run(counts[:3], (np.array(q), np.array(v), np.array(a)), records)


def seed():
    return seed_problem(1, t_end=3.0e-3, abscissae=np.arange(0.0, 1.0, 0.0025))


def fluid_chain():
    return chain_problem(3, 2, n_steps=150)


def dry_mixed():
    """Five obstacle types striking, two excitations, initial motion; no film, no
    friction (the baselines have none)."""
    problem = mixed_problem(n_steps=20, dt=1.0e-3)  # PAS large: rejected at first
    return dataclasses.replace(problem, chocs=[dataclasses.replace(c, coulomb=0.0,
                                                                   fluid=False)
                                               for c in problem.chocs])


CASES = {"seed": (seed, "NORM"), "fluid chain": (fluid_chain, "NORM"),
         "dry chocs, VITE_MIN=MAXI": (dry_mixed, "MAXI")}


def job(scheme: str, case: str) -> R.Job:
    build, vite_min = CASES[case]
    plain = R.Job.of(R.reference(scheme), build())
    return dataclasses.replace(plain, settings=dataclasses.replace(plain.settings,
                                                                   vite_min=vite_min))


@pytest.fixture(scope="module")
def adaptive_c(tmp_path_factory):
    if not HAS_COMPILER:
        pytest.skip("no C compiler (cc, gcc or clang) on this machine: the C baseline "
                    "cannot be built")
    compiled = R.CompiledReferences(tmp_path_factory.mktemp("adaptive"))
    return compiled.function(R.reference("ADAPT_ORDRE2"))


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("scheme", SCHEMES)
def test_c_and_plain_python_take_the_kernels_every_decision(adaptive_c, scheme, case):
    chosen = job(scheme, case)
    kernel = kernel_run(chosen)
    accepted, rejected, evaluations = kernel.counts
    # not a trivial run: rejections, many steps, more than RING records
    assert rejected > 0 and accepted > 20 and evaluations >= accepted + rejected
    assert len(kernel.records[0]) == RING
    assert np.all(np.diff(kernel.records[0]) >= 0.0)  # the last slots may repeat t_end
    assert same(c_run(adaptive_c, chosen), kernel)
    assert same(plain_run(chosen), kernel)


def test_the_dry_chocs_strike_and_the_fluid_chain_iterates():
    """The cases cover what they claim: every dry choc strikes, the fluid chain takes
    more than one evaluation per attempt somewhere."""
    dry = kernel_run(job("ADAPT_ORDRE2", "dry chocs, VITE_MIN=MAXI"))
    fluid = kernel_run(job("ADAPT_ORDRE2", "fluid chain"))
    # attempts: accepted + rejected, less the steps accepted after NMAX_ITER_PAS
    # rejections (counted in both); one evaluation per attempt, and one at the start
    assert dry.counts[2] <= dry.counts[0] + dry.counts[1] + 1
    assert fluid.counts[2] > fluid.counts[0] + fluid.counts[1] + 1
    whole = R.run_kernel(job("ADAPT_ORDRE2", "dry chocs, VITE_MIN=MAXI"))
    assert whole.steps == dry.counts[0]
    chosen = job("ADAPT_ORDRE2", "dry chocs, VITE_MIN=MAXI")
    contact = run_in_memory(chosen.problem, chosen.settings).choc[:, :, L.O_CONTACT]
    assert np.all(contact.max(axis=0) == 1.0)


def test_the_comparison_tells_the_two_orders_apart(adaptive_c):
    """ORDRE1 and ORDRE2 take the same steps here but not the same states: the
    comparison must see it (else it would be comparing nothing)."""
    order2 = kernel_run(job("ADAPT_ORDRE2", "fluid chain"))
    order1 = job("ADAPT_ORDRE1", "fluid chain")
    assert not same(c_run(adaptive_c, order1), order2)
    assert not same(plain_run(order1), order2)
