"""One chunked driver for every scheme of this package (bounded memory, as EULER's).

``run_scheme(problem, settings, on_chunk)`` packs the problem (``problem.pack``, the
same arrays EULER reads), adds the scheme's own (``setup.prepare``), then calls the
scheme's ``advance`` until it is done; each call fills at most ``chunk_rows`` archived
records, handed to ``on_chunk`` as a ``SchemeChunk`` (EULER's ``ArchiveChunk`` plus the
step size of each record) before the buffers are reused. The callback contract, the
failures raised after the partial chunk is delivered, and the interruption protocol are
those of ``numerics/driver.py``.
"""

from __future__ import annotations

import time
import types
from dataclasses import dataclass

import numpy as np

from .. import layout as L
from .._jit import is_compiled
from ..driver import ArchiveChunk, ChunkCallback, raise_for_status
from ..errors import StepTooSmall
from ..kernel import kernel_module
from ..problem import TransientProblem, initial_state, pack
from . import codes as S
from .setup import SchemeSettings, prepare

MODULES = {"NEWMARK": "newmark", "ADAPT_ORDRE2": "adaptive", "ADAPT_ORDRE1": "adaptive",
           "RUNGE_KUTTA_54": "runge_kutta", "RUNGE_KUTTA_32": "runge_kutta",
           "DEVOGE": "devoge"}


@dataclass
class SchemeChunk(ArchiveChunk):
    dt: np.ndarray | None = None  # (rows,) step size of each record


@dataclass(frozen=True)
class SchemeSummary:
    scheme: str
    steps_done: int  # accepted steps
    rejected: int  # rejected attempts
    evaluations: int  # evaluations of the accelerations
    forced: int  # ADAPT: steps accepted after NMAX_ITER_PAS reductions
    rows: int
    completed: bool
    seconds: float
    compiled: bool
    t_end: float  # the instant reached


def scheme_module(scheme: str, interpreted: bool | None = None) -> types.ModuleType:
    """The kernel module of ``scheme``: compiled (ahead of time when built, see
    ``_aot.py``, else by numba's JIT), or its plain-Python twin."""
    return kernel_module(f"schemes.{MODULES[scheme]}", interpreted)


def expected_rows(problem: TransientProblem, settings: SchemeSettings,
                  iparams: np.ndarray) -> int | None:
    """Records the run will archive when known in advance (None for RUNGE_KUTTA)."""
    if settings.scheme in ("NEWMARK", "DEVOGE"):
        return problem.n_archives
    if settings.scheme.startswith("ADAPT"):
        return int(iparams[S.I_SLOTS])
    return None


def run_scheme(problem: TransientProblem, settings: SchemeSettings, on_chunk: ChunkCallback,
               *, chunk_rows: int = 4096, steps_per_call: int | None = None,
               interpreted: bool | None = None) -> SchemeSummary:
    """Integrate ``problem`` with ``settings.scheme``, streaming archived records."""
    if chunk_rows < 1:
        raise ValueError("chunk_rows must be at least 1")
    module = scheme_module(settings.scheme, interpreted)
    data = pack(problem)
    coef, mats, rparams, iparams = prepare(problem, data, settings)
    n, nc = problem.n_modes, len(problem.chocs)
    q, v = initial_state(problem)
    a = np.zeros(n)
    state = np.zeros((nc, L.N_STATE))
    progress = np.zeros(S.N_PROGRESS, dtype=np.int64)
    tstate = np.zeros(S.N_TIME)
    work = np.zeros((S.N_WORK, n))
    scratch = np.zeros((5, n))
    kin = np.zeros((5, 3))
    trial = np.zeros((nc, L.N_STATE))
    choc_work = np.zeros((nc, L.N_OUT))
    choc_saved = np.zeros((nc, L.N_OUT))
    known = expected_rows(problem, settings, iparams)
    capacity = chunk_rows if known is None else max(1, min(chunk_rows, known))
    out_t = np.zeros(capacity)
    out_order = np.zeros(capacity, dtype=np.int64)
    out_dt = np.zeros(capacity)
    out_q = np.zeros((capacity, n))
    out_v = np.zeros((capacity, n))
    out_a = np.zeros((capacity, n))
    out_choc = np.zeros((capacity, nc, L.N_OUT))
    max_steps = 2**62 if steps_per_call is None else max(1, int(steps_per_call))
    delivered = 0
    attempts_before = -1
    started = time.perf_counter()
    while True:
        rows, status, t_err, count, value = module.advance(
            *data, coef, mats, rparams, iparams, progress, tstate, q, v, a, work, state,
            scratch, kin, trial, choc_work, choc_saved, max_steps,
            out_t, out_order, out_dt, out_q, out_v, out_a, out_choc)
        chunk = SchemeChunk(delivered, out_t[:rows], out_order[:rows], out_q[:rows],
                            out_v[:rows], out_a[:rows], out_choc[:rows],
                            int(progress[S.P_STEPS]), problem.n_steps, dt=out_dt[:rows])
        keep_going = True
        if rows or status == L.STATUS_OK:
            keep_going = on_chunk(chunk) is not False
        delivered += rows
        raise_for_status(status, t_err, count, value)
        if status == S.STATUS_STEP_TOO_SMALL:
            raise StepTooSmall(float(t_err), float(value), float(rparams[S.R_DTMIN]),
                               settings.scheme)
        if status != L.STATUS_OK:
            # a code this driver does not know: a kernel out of step with codes.py (e.g. a
            # stale numba cache after an edit of codes.py or layout.py) — never loop on it
            raise RuntimeError(f"{settings.scheme} kernel returned the unknown status "
                               f"{status}; delete engine/numerics/schemes/__pycache__/*.nb*")
        done = progress[S.P_DONE] == 1
        attempts = int(progress[S.P_STEPS] + progress[S.P_REJECTED])
        if not done and rows == 0 and attempts == attempts_before:
            raise RuntimeError(f"{settings.scheme} kernel made no progress")
        attempts_before = attempts
        if done or not keep_going:
            return SchemeSummary(settings.scheme, int(progress[S.P_STEPS]),
                                 int(progress[S.P_REJECTED]), int(progress[S.P_EVALUATIONS]),
                                 int(progress[S.P_FORCED]), delivered, bool(done),
                                 time.perf_counter() - started, is_compiled(module.advance),
                                 float(tstate[S.T_NOW]) if tstate[S.T_NOW] else
                                 problem.t0 + problem.n_steps * problem.dt)


@dataclass
class SchemeArrays:
    """A whole run held in memory (small runs, tests)."""

    t: np.ndarray
    order: np.ndarray
    dt: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    choc: np.ndarray
    summary: SchemeSummary


def run_scheme_in_memory(problem: TransientProblem, settings: SchemeSettings, *,
                         chunk_rows: int = 4096, steps_per_call: int | None = None,
                         interpreted: bool | None = None) -> SchemeArrays:
    pieces: list[tuple[np.ndarray, ...]] = []

    def keep(chunk: SchemeChunk) -> None:
        pieces.append(tuple(x.copy() for x in (chunk.t, chunk.order, chunk.dt, chunk.q,
                                               chunk.v, chunk.a, chunk.choc)))

    summary = run_scheme(problem, settings, keep, chunk_rows=chunk_rows,
                         steps_per_call=steps_per_call, interpreted=interpreted)
    joined = [np.concatenate([p[k] for p in pieces]) for k in range(7)]
    return SchemeArrays(*joined, summary=summary)


def warm_up() -> bool:
    """Compile every scheme's kernel now (or load it from numba's on-disk cache), so that
    the first deck using a scheme does not pay for its compilation. Run at install time
    (``make``) after EULER's ``ressort.numerics.kernel``. Returns whether compiled."""
    import numpy as np

    from ..cases import mixed_problem
    from ..problem import Excitation
    from ..timestep import problem_limit_period

    compiled = True
    linear = TransientProblem(mass=np.array([1.0]), stiffness=np.array([100.0]),
                              damping=np.array([0.1]), t0=0.0, dt=1.0e-3, n_steps=4,
                              excitations=[Excitation(vector=np.array([1.0]))])
    choc = mixed_problem(n_steps=4)
    for scheme in MODULES:
        problem = linear if scheme == "NEWMARK" else choc
        if scheme.startswith(("RUNGE", "DEVOGE")):
            problem = dataclasses_replace_fluid(problem)
        settings = SchemeSettings(scheme=scheme, t_end=problem.n_steps * problem.dt,
                                  limit_period=problem_limit_period(problem))
        summary = run_scheme(problem, settings, lambda chunk: None, interpreted=False)
        compiled = compiled and summary.compiled
    return compiled


def dataclasses_replace_fluid(problem: TransientProblem) -> TransientProblem:
    import dataclasses

    return dataclasses.replace(problem, chocs=[dataclasses.replace(c, fluid=False)
                                               for c in problem.chocs])


if __name__ == "__main__":
    print("time schemes compiled:" if warm_up() else "time schemes run in plain Python:",
          "ready")
