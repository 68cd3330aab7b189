"""The one entry to the time loop: ``integrate`` runs any scheme, in bounded memory.

``integrate(problem, on_chunk, settings)`` chooses the scheme's kernel (``kernel.py``:
ahead of time, JIT or the plain-Python twin; the registry is ``schemes/registry.py``),
computes the scheme's constants (``schemes/setup.prepare``) from the problem's packing
(made once, when the problem was built: ``TransientProblem.arrays``), allocates one
state, workspace and archive (``kernel_arrays.allocate``) and calls the kernel's
``advance`` until the run is done. Each call fills an archive of at most ``chunk_rows``
records (or stops after ``steps_per_call`` steps, or ``evaluations_per_call``
evaluations for EULER, so that progress can be reported even when archiving is rare)
and hands it to ``on_chunk`` before reusing it. Memory therefore depends on
``chunk_rows``, never on the number of steps. Cutting the run into calls does not change
the results: the kernel leaves its full state in the arrays it is given.

Callback contract: ``on_chunk(chunk)`` receives an ``ArchiveChunk`` whose arrays are
*views of reused buffers* — copy or write them out before returning. Return ``False``
to stop the run (interruption); anything else continues. Exceptions raised by the
callback propagate unchanged. With ``evaluations_per_call``, a call that spent its
evaluation budget inside a step hands over a chunk of zero rows, so that the callback
gets its chance to stop the run even while one step's fixed point goes on.

Archived instants of the fixed-step schemes (our decision, and the reference code's: its
archiving routine marks every PAS_ARCH-th step and always the last one): order 0 at
INST_INIT, after the initial acceleration; then every PAS_ARCH steps; and the last step
N even when N is not a multiple of PAS_ARCH. ``TransientProblem.n_archives`` counts them,
so a writer can size its datasets before the run. The adaptive schemes archive on their
own grid (ADAPT) or every accepted step (RUNGE_KUTTA): ``docs/schemes.md``.

Failures: when the kernel stops on an error, the records archived before it are first
delivered through ``on_chunk`` (the partial chunk), then ``FixedPointDivergence``,
``ExcitationOutOfRange``, ``NonFiniteState`` or ``StepTooSmall`` (``errors.py``) is
raised.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import layout as L
from .errors import ExcitationOutOfRange, FixedPointDivergence, NonFiniteState, StepTooSmall
from .kernel import is_compiled, scheme_kernels
from .kernel_arrays import SchemeConstants, allocate
from .problem import TransientProblem, initial_state
from .schemes import codes as S
from .schemes.setup import SchemeSettings, euler_settings, prepare

UNBOUNDED = 2**62  # steps or evaluations per call when the caller sets no bound


@dataclass
class ArchiveChunk:
    """Consecutive archived records. Arrays are views valid during the callback."""

    first_row: int  # index of this chunk's first row in the whole archive
    t: np.ndarray  # (rows,)
    order: np.ndarray  # (rows,) int64: step number of each archived instant
    q: np.ndarray  # (rows, n)
    v: np.ndarray  # (rows, n)
    a: np.ndarray  # (rows, n)
    choc: np.ndarray  # (rows, nc, N_OUT): see layout.O_*
    steps_done: int
    n_steps: int
    dt: np.ndarray | None = None  # (rows,) the step that led to each record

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
    scheme: str
    steps_done: int  # accepted steps
    n_steps: int  # the problem's steps (the fixed-step schemes' N)
    rejected: int  # rejected attempts (adaptive schemes)
    evaluations: int  # evaluations of the accelerations
    forced: int  # ADAPT: steps accepted after NMAX_ITER_PAS reductions
    rows: int  # archived records delivered
    completed: bool  # False when the callback asked to stop
    seconds: float
    compiled: bool
    t_end: float  # the instant reached


def expected_rows(problem: TransientProblem, settings: SchemeSettings,
                  constants: SchemeConstants) -> int | None:
    """Records the run will archive when known in advance (None for RUNGE_KUTTA)."""
    if settings.driver_2015 and (settings.scheme == "DEVOGE"
                                 or settings.scheme.startswith("ADAPT")):
        return None  # adaptive, and cut at the archive instants: not known in advance
    if settings.scheme in ("EULER", "NEWMARK", "DEVOGE"):
        return problem.n_archives
    if settings.scheme.startswith("ADAPT"):
        return int(constants.iparams[S.I_SLOTS])
    return None


def integrate(problem: TransientProblem, on_chunk: ChunkCallback,
              settings: SchemeSettings | None = None, *, chunk_rows: int = 4096,
              steps_per_call: int | None = None, evaluations_per_call: int | None = None,
              interpreted: bool | None = None) -> RunSummary:
    """Integrate ``problem`` with ``settings.scheme`` (EULER without settings),
    streaming archived records to ``on_chunk``.

    ``evaluations_per_call`` bounds the work of one kernel call even inside one step
    (EULER's fixed point with a huge NMAX_ITER): ``on_chunk`` is then called, possibly
    with no rows, at least that often, and can stop the run.
    """
    if chunk_rows < 1:
        raise ValueError("chunk_rows must be at least 1")
    settings = settings or euler_settings(problem)
    module = scheme_kernels(settings.scheme, interpreted)
    constants = prepare(problem, settings)
    known = expected_rows(problem, settings, constants)
    capacity = chunk_rows if known is None else max(1, min(chunk_rows, known))
    state, work, archive = allocate(*initial_state(problem), len(problem.chocs), capacity)
    max_steps = UNBOUNDED if steps_per_call is None else max(1, int(steps_per_call))
    max_evaluations = (UNBOUNDED if evaluations_per_call is None
                       else max(1, int(evaluations_per_call)))
    progress = state.progress
    delivered = 0
    work_before = -1
    started = time.perf_counter()
    while True:
        rows, status, t_err, count, value = module.advance(
            problem.arrays, constants, state, work, archive, max_steps, max_evaluations)
        chunk = ArchiveChunk(delivered, archive.t[:rows], archive.order[:rows],
                             archive.q[:rows], archive.v[:rows], archive.a[:rows],
                             archive.choc[:rows], int(progress[S.P_STEPS]), problem.n_steps,
                             dt=archive.dt[:rows])
        keep_going = True
        if rows or status in (L.STATUS_OK, L.STATUS_PAUSED):
            keep_going = on_chunk(chunk) is not False
        delivered += rows
        raise_for_status(status, t_err, count, value)
        if status == S.STATUS_STEP_TOO_SMALL:
            raise StepTooSmall(float(t_err), float(value),
                               float(constants.rparams[S.R_DTMIN]), settings.scheme)
        if status not in (L.STATUS_OK, L.STATUS_PAUSED):
            # a code this driver does not know: a kernel out of step with codes.py (a
            # compiled kernel cached where its folder is not named after the sources, as
            # under NUMBA_CACHE_DIR, after an edit of codes.py or layout.py): never loop
            raise RuntimeError(f"{settings.scheme} kernel returned the unknown status "
                               f"{status}: a compiled kernel older than these sources?")
        done = progress[S.P_DONE] == 1
        work_done = int(progress[S.P_STEPS] + progress[S.P_REJECTED]
                        + progress[S.P_EVALUATIONS])
        if not done and rows == 0 and work_done == work_before:
            raise RuntimeError(f"{settings.scheme} kernel made no progress")
        work_before = work_done
        if done or not keep_going:
            reached = state.clock[S.T_NOW]
            return RunSummary(settings.scheme, int(progress[S.P_STEPS]), problem.n_steps,
                              int(progress[S.P_REJECTED]), int(progress[S.P_EVALUATIONS]),
                              int(progress[S.P_FORCED]), delivered, bool(done),
                              time.perf_counter() - started, is_compiled(module.advance),
                              float(reached) if reached else
                              problem.t0 + problem.n_steps * problem.dt)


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


@dataclass
class TransientArrays:
    """A whole run held in memory (small runs, tests)."""

    t: np.ndarray
    order: np.ndarray
    dt: np.ndarray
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


def run_in_memory(problem: TransientProblem, settings: SchemeSettings | None = None, *,
                  chunk_rows: int = 4096, steps_per_call: int | None = None,
                  evaluations_per_call: int | None = None,
                  interpreted: bool | None = None) -> TransientArrays:
    """``integrate`` collecting every archived record into arrays."""
    pieces: list[tuple[np.ndarray, ...]] = []

    def keep(chunk: ArchiveChunk) -> None:
        pieces.append(tuple(x.copy() for x in (chunk.t, chunk.order, chunk.dt, chunk.q,
                                               chunk.v, chunk.a, chunk.choc)))

    summary = integrate(problem, keep, settings, chunk_rows=chunk_rows,
                        steps_per_call=steps_per_call,
                        evaluations_per_call=evaluations_per_call, interpreted=interpreted)
    n, nc = problem.n_modes, len(problem.chocs)
    empty = (np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0), np.zeros((0, n)),
             np.zeros((0, n)), np.zeros((0, n)), np.zeros((0, nc, L.N_OUT)))
    joined = [np.concatenate([p[k] for p in pieces]) if pieces else empty[k] for k in range(7)]
    return TransientArrays(*joined, summary=summary)


def initial_distances(problem: TransientProblem) -> np.ndarray:
    """The normal distance of every choc at INST_INIT (< 0: already interpenetrating),
    computed by the kernels' own kinematics and distance functions (their plain-Python
    twin: one evaluation is not worth compiling entry points for) on the problem's
    packing, for the checks made before a run starts."""
    from ._jit import interpreted_module

    forces = interpreted_module("forces")
    local_kinematics, obstacle_distance = forces.local_kinematics, forces.obstacle_distance
    data = problem.arrays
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
