"""Chunked driver of the transient kernel: bounded memory for any number of steps.

``run_transient(problem, on_chunk)`` calls the kernel repeatedly; each call fills a
buffer of at most ``chunk_rows`` archived instants (or stops after
``steps_per_call`` steps, so that progress can be reported even when archiving is
rare) and hands it to ``on_chunk`` before reusing it. Memory therefore depends on
``chunk_rows``, never on the number of steps. Cutting the run into calls does not
change the results: the kernel leaves its full state in the arrays it is given.

Callback contract: ``on_chunk(chunk)`` receives an ``ArchiveChunk`` whose arrays are
*views of reused buffers* — copy or write them out before returning. Return ``False``
to stop the run (interruption); anything else continues. Exceptions raised by the
callback propagate unchanged. With ``evaluations_per_call``, a call that spent its
evaluation budget inside a step hands over a chunk of zero rows, so that the callback
gets its chance to stop the run even while one step's fixed point goes on.

Archived instants (our decision, and the reference code's: its archiving routine marks
every PAS_ARCH-th step and always the last one): order 0 at INST_INIT, after the
single-pass initial acceleration; then every PAS_ARCH steps; and the last step N even
when N is not a multiple of PAS_ARCH. ``TransientProblem.n_archives`` counts them, so a
writer can size its datasets before the run.

Failures: when the kernel stops on an error, the rows archived before it are first
delivered through ``on_chunk`` (the partial chunk), then ``FixedPointDivergence``,
``ExcitationOutOfRange`` or ``NonFiniteState`` (``errors.py``) is raised.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import layout as L
from ._jit import is_compiled
from .errors import ExcitationOutOfRange, FixedPointDivergence, NonFiniteState
from .kernel import kernels
from .problem import TransientProblem, initial_state, pack


@dataclass
class ArchiveChunk:
    """Consecutive archived instants. Arrays are views valid during the callback."""

    first_row: int  # index of this chunk's first row in the whole archive
    t: np.ndarray  # (rows,)
    order: np.ndarray  # (rows,) int64: step number of each archived instant
    q: np.ndarray  # (rows, n)
    v: np.ndarray  # (rows, n)
    a: np.ndarray  # (rows, n)
    choc: np.ndarray  # (rows, nc, N_OUT): see layout.O_*
    steps_done: int
    n_steps: int

    @property
    def rows(self) -> int:
        return int(self.t.shape[0])

    @property
    def force_normal(self) -> np.ndarray:
        """(rows, nc) fluid + contact normal force."""
        return self.choc[:, :, L.O_FORCE_NORMAL]

    @property
    def distance(self) -> np.ndarray:
        return self.choc[:, :, L.O_DISTANCE]

    @property
    def velocity_normal(self) -> np.ndarray:
        return self.choc[:, :, L.O_VELOCITY_NORMAL]

    @property
    def force_local(self) -> np.ndarray:
        """(rows, nc, 3) local x, y, z components of the force on node 1."""
        return self.choc[:, :, L.O_FORCE_LOCAL:L.O_FORCE_LOCAL + 3]


ChunkCallback = Callable[[ArchiveChunk], "bool | None"]


@dataclass(frozen=True)
class RunSummary:
    steps_done: int
    n_steps: int
    rows: int  # archived instants delivered
    completed: bool  # False when the callback asked to stop
    seconds: float
    compiled: bool


def run_transient(
    problem: TransientProblem,
    on_chunk: ChunkCallback,
    *,
    chunk_rows: int = 4096,
    steps_per_call: int | None = None,
    interpreted: bool | None = None,
    evaluations_per_call: int | None = None,
) -> RunSummary:
    """Integrate ``problem`` with the EULER scheme, streaming archived instants.

    ``evaluations_per_call`` bounds the work of one kernel call even inside one step
    (a fixed point with a huge NMAX_ITER): ``on_chunk`` is then called, possibly with
    no rows, at least that often, and can stop the run.
    """
    if chunk_rows < 1:
        raise ValueError("chunk_rows must be at least 1")
    module = kernels(interpreted)
    data = pack(problem)
    n, nc = problem.n_modes, len(problem.chocs)
    q, v = initial_state(problem)
    a = np.zeros(n)
    state = np.zeros((nc, L.N_STATE))
    progress = np.zeros(3, dtype=np.int64)
    scratch = np.zeros((5, n))
    kin = np.zeros((5, 3))
    trial = np.zeros((nc, L.N_STATE))
    choc_work = np.zeros((nc, L.N_OUT))
    rows_capacity = min(chunk_rows, problem.n_archives)
    out_t = np.zeros(rows_capacity)
    out_order = np.zeros(rows_capacity, dtype=np.int64)
    out_q = np.zeros((rows_capacity, n))
    out_v = np.zeros((rows_capacity, n))
    out_a = np.zeros((rows_capacity, n))
    out_choc = np.zeros((rows_capacity, nc, L.N_OUT))
    max_steps = problem.n_steps + 1 if steps_per_call is None else max(1, int(steps_per_call))
    max_evaluations = (np.iinfo(np.int64).max if evaluations_per_call is None
                       else max(1, int(evaluations_per_call)))
    delivered = 0
    started = time.perf_counter()
    while True:
        rows, status, t_err, count, value = module.advance(
            *data, progress, q, v, a, state, scratch, kin, trial, choc_work, max_steps,
            max_evaluations, out_t, out_order, out_q, out_v, out_a, out_choc)
        chunk = ArchiveChunk(delivered, out_t[:rows], out_order[:rows], out_q[:rows],
                             out_v[:rows], out_a[:rows], out_choc[:rows],
                             int(progress[0]), problem.n_steps)
        keep_going = True
        if rows or status in (L.STATUS_OK, L.STATUS_PAUSED):
            keep_going = on_chunk(chunk) is not False
        delivered += rows
        raise_for_status(status, t_err, count, value)
        done = progress[1] == 1 and progress[0] >= problem.n_steps
        if done or not keep_going:
            return RunSummary(int(progress[0]), problem.n_steps, delivered, bool(done),
                              time.perf_counter() - started,
                              is_compiled(module.advance))


def initial_distances(problem: TransientProblem) -> np.ndarray:
    """The normal distance of every choc at INST_INIT (< 0: already interpenetrating),
    computed by the kernels' own kinematics and distance functions (their plain-Python
    twin: one evaluation is not worth compiling entry points for), for the checks made
    before a run starts."""
    from ._jit import interpreted_module

    forces = interpreted_module("forces")
    local_kinematics, obstacle_distance = forces.local_kinematics, forces.obstacle_distance
    data = pack(problem)
    q, v = initial_state(problem)
    kin = np.zeros((5, 3))
    distances = np.zeros(len(problem.chocs))
    flags, params = data.choc_flags, data.choc_params
    for i in range(len(problem.chocs)):
        local_kinematics(i, q, v, v, False, flags, data.choc_modes, data.choc_geometry, kin)
        distances[i] = obstacle_distance(
            flags[i, L.F_TYPE], kin[0, 1], kin[0, 2], kin[1, 1], kin[1, 2],
            params[i, L.P_JEU], params[i, L.P_DIST1], params[i, L.P_DIST2],
            params[i, L.P_SIGN_Y], params[i, L.P_SIGN_Z])[0]
    return distances


@dataclass
class TransientArrays:
    """A whole run held in memory (small runs, tests)."""

    t: np.ndarray
    order: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    choc: np.ndarray
    summary: RunSummary

    def displacement_at(self, instants, shape: np.ndarray | None = None) -> np.ndarray:
        """Φ q at ``instants`` by linear interpolation between archived instants;
        ``shape`` (n,) selects one physical dof (default: the generalized q)."""
        values = self.q if shape is None else self.q @ np.asarray(shape, dtype=np.float64)
        instants = np.atleast_1d(np.asarray(instants, dtype=np.float64))
        if values.ndim == 1:
            return np.interp(instants, self.t, values)
        return np.stack([np.interp(instants, self.t, values[:, j])
                         for j in range(values.shape[1])], axis=1)


def run_in_memory(problem: TransientProblem, *, chunk_rows: int = 4096,
                  steps_per_call: int | None = None, interpreted: bool | None = None,
                  evaluations_per_call: int | None = None) -> TransientArrays:
    """``run_transient`` collecting every archived row into arrays."""
    pieces: list[tuple[np.ndarray, ...]] = []

    def keep(chunk: ArchiveChunk) -> None:
        pieces.append(tuple(x.copy() for x in (chunk.t, chunk.order, chunk.q, chunk.v,
                                               chunk.a, chunk.choc)))

    summary = run_transient(problem, keep, chunk_rows=chunk_rows,
                            steps_per_call=steps_per_call, interpreted=interpreted,
                            evaluations_per_call=evaluations_per_call)
    n, nc = problem.n_modes, len(problem.chocs)
    empty = (np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros((0, n)), np.zeros((0, n)),
             np.zeros((0, n)), np.zeros((0, nc, L.N_OUT)))
    joined = [np.concatenate([p[k] for p in pieces]) if pieces else empty[k] for k in range(6)]
    return TransientArrays(*joined, summary=summary)


def raise_for_status(status: int, t_err: float, count: int, value: float) -> None:
    """The failures every time loop reports the same way (a fixed point that does not
    converge, an excitation read out of its range, a state that is no longer finite),
    as the exception that carries the instant; any other status returns."""
    if status == L.STATUS_DIVERGED:
        raise FixedPointDivergence(float(t_err), int(count), float(value))
    if status == L.STATUS_OUT_OF_RANGE:
        raise ExcitationOutOfRange(float(t_err), int(count))
    if status == L.STATUS_NON_FINITE:
        raise NonFiniteState(float(t_err))
