"""The baselines of every time scheme, in one registry, and how to run each side.

One ``Reference`` entry per scheme says where its plain-C loop is (a source file under
``bench/`` and its entry function, every one with the arguments of ``SCHEME_ARGS`` in
``c/forces.h``), which plain-Python loop reproduces it (``run(data, q0, v0,
extra)``), which cases it takes (``variant``: fluid chocs, dry chocs or no choc, after
what the scheme refuses) and its ``SCHEMA_TEMPS`` settings. Adding a scheme is adding
one entry to ``REFERENCES``. Used by ``scheme_reference_bench.py`` (the timings) and
``tests/numerics/test_scheme_references.py`` (the bit-for-bit checks that keep the baselines
honest).

Each side returns an ``Outcome``: the last archived row (instant, q, v, a, choc
columns) and the accepted steps. Two outcomes ``agree`` when every number is the same
bit for bit, or, for an entry marked ``exact=False``, within 1e-12 relative.
"""

from __future__ import annotations

import ctypes
import dataclasses
import shutil
import subprocess
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ressort.numerics.cases import chain_modes, chain_problem, seed_problem
from ressort.numerics.driver import integrate
from ressort.numerics.kernel_arrays import SchemeConstants
from ressort.numerics.problem import TransientProblem, initial_state
from ressort.numerics.schemes.setup import (
    SchemeSettings,
    diagonal_terms,
    euler_settings,
    prepare,
)
from ressort.numerics.timestep import problem_limit_period

from . import adaptive_plain, devoge_plain, euler_plain, newmark_plain, runge_kutta_plain

C_FOLDER = Path(__file__).resolve().parent / "c"

CAPACITY = 4096  # archive rows, as the drivers' default chunk
N_COUNTS = 4  # forces.h: accepted steps, rejected attempts, evaluations, archived rows
N_OUT = 18  # choc archive columns (layout.N_OUT)
C_FLAGS = ["-O2", "-fno-fast-math", "-ffp-contract=off", "-shared", "-fPIC"]

FLUID, DRY, NO_CHOC = "fluid chocs", "dry chocs", "no choc"


@dataclass(frozen=True)
class Reference:
    scheme: str  # SCHEMA_TEMPS name
    c_source: str  # under c/
    c_function: str  # with the SCHEME_ARGS arguments of c/forces.h
    plain: Callable  # run(data, q0, v0, extra) -> (q, v, a, archive rows)
    variant: str  # FLUID, DRY or NO_CHOC: the chocs its cases get
    settings: Callable[[TransientProblem], SchemeSettings] | None  # None: EULER's own
    exact: bool = True  # False: agreement to 1e-12 relative only (say why in the entry)


_LIMIT_PERIODS: dict[int, tuple[list, float]] = {}


def limit_period(problem: TransientProblem) -> float:
    """T_s of the problem, computed once per list of chocs (a case's problems differ by
    their n_steps only; ``problem_limit_period`` is a Python loop over the chocs)."""
    key = id(problem.chocs)
    if key not in _LIMIT_PERIODS:  # the list is kept with its value: its id stays its own
        _LIMIT_PERIODS[key] = (problem.chocs, problem_limit_period(problem))
    return _LIMIT_PERIODS[key][1]


def scheme_settings(scheme: str, problem: TransientProblem, **keywords) -> SchemeSettings:
    """``SCHEMA_TEMPS`` settings over the problem's span; modal damping ξ taken from the
    problem's damping (c = 2ξω), as a deck with AMOR_MODAL gives it."""
    mass, stiffness = diagonal_terms(problem)
    damping = np.asarray(problem.damping, float)
    damping = np.diag(damping).copy() if damping.ndim == 2 else damping
    scale = 2.0 * np.sqrt(np.abs(stiffness * mass))
    xi = np.divide(damping, scale, out=np.zeros_like(damping), where=scale != 0.0)
    return SchemeSettings(scheme=scheme, t_end=problem.t0 + problem.n_steps * problem.dt,
                          reduced_damping=xi if np.any(xi) else None,
                          limit_period=limit_period(problem), **keywords)


def runge_kutta_settings(scheme: str) -> Callable[[TransientProblem], SchemeSettings]:
    """TOLERANCE = 1e-6, PAS_MAXI = PAS (as ``schemes_bench.py``)."""
    return lambda problem: scheme_settings(scheme, problem, tolerance=1.0e-6,
                                           dt_max=problem.dt)


REFERENCES: list[Reference] = [
    Reference("EULER", "euler.c", "euler_scheme", euler_plain.run, FLUID, None),
    Reference("NEWMARK", "newmark.c", "newmark_reference", newmark_plain.run,
              NO_CHOC, lambda problem: scheme_settings("NEWMARK", problem)),
    Reference("DEVOGE", "devoge.c", "devoge_reference", devoge_plain.run, DRY,
              lambda problem: scheme_settings("DEVOGE", problem)),
    Reference("RUNGE_KUTTA_54", "runge_kutta.c", "runge_kutta_reference",
              runge_kutta_plain.run, DRY, runge_kutta_settings("RUNGE_KUTTA_54")),
    Reference("RUNGE_KUTTA_32", "runge_kutta.c", "runge_kutta_reference",
              runge_kutta_plain.run, DRY, runge_kutta_settings("RUNGE_KUTTA_32")),
    Reference("ADAPT_ORDRE2", "adaptive.c", "adaptive_reference",
              adaptive_plain.run, FLUID, lambda problem: scheme_settings("ADAPT_ORDRE2", problem)),
    Reference("ADAPT_ORDRE1", "adaptive.c", "adaptive_reference",
              adaptive_plain.run, FLUID, lambda problem: scheme_settings("ADAPT_ORDRE1", problem)),
]


def reference(scheme: str) -> Reference:
    return next(entry for entry in REFERENCES if entry.scheme == scheme)


# ---------------------------------------------------------------- cases

@dataclass
class Case:
    label: str
    modes: int
    chocs: int
    make: Callable[[int], TransientProblem]  # n_steps -> the problem
    _base: TransientProblem | None = None

    def build(self, n_steps: int) -> TransientProblem:
        """The case over ``n_steps`` steps (made once, then only n_steps changes)."""
        if self._base is None:
            self._base = self.make(n_steps)
        return dataclasses.replace(self._base, n_steps=n_steps)

    @property
    def work(self) -> int:
        """A rough size of one step, to pick step counts."""
        return self.modes * (1 + self.chocs)


COULOMB = 0.3  # the dry chocs' friction coefficient (as schemes_bench.py's)


def _dry(problem: TransientProblem) -> TransientProblem:
    """The chocs without their film, with Coulomb friction."""
    return dataclasses.replace(problem, chocs=[dataclasses.replace(c, fluid=False,
                                                                   coulomb=COULOMB)
                                               for c in problem.chocs])


STRIKE_SPEED = 10.0  # m/s: the dry chains' initial speed toward their walls


def _struck(problem: TransientProblem) -> TransientProblem:
    """The chain with every node moving toward its wall at ``STRIKE_SPEED``: its dry
    chocs strike within the first 70 steps and rattle afterwards (at rest, under the
    chain's drive, they would stay open over any timed span)."""
    shapes = chain_modes(problem.n_modes)[1]  # (nodes, modes), Φᵀ M Φ = I with M = I
    return dataclasses.replace(problem, v0=-STRIKE_SPEED * shapes.sum(axis=0))


def _chain(variant: str, modes: int, chocs: int, steps: int) -> TransientProblem:
    if variant == NO_CHOC:
        return chain_problem(modes, 0, n_steps=steps)
    if variant == DRY:
        return _struck(_dry(chain_problem(modes, chocs, n_steps=steps)))
    return chain_problem(modes, chocs, n_steps=steps)


def _seed(variant: str, steps: int) -> TransientProblem:
    # the seed's table covers 8.1 s
    problem = dataclasses.replace(seed_problem(1, t_end=2.0), n_steps=steps)
    if variant == NO_CHOC:
        return dataclasses.replace(problem, chocs=[])
    return _dry(problem) if variant == DRY else problem


def cases(variant: str) -> Iterator[Case]:
    """The seed (1 mode, 1 choc), then 10 and 100 modes × 1, 10, 50 chocs, all in the
    scheme's variant (dry chains struck, see ``_struck``); without chocs (NEWMARK) the
    seed's mode and 10 and 100 modes."""
    if variant == NO_CHOC:
        yield Case("seed without its choc: 1 mode", 1, 0, lambda s: _seed(variant, s))
        for modes in (10, 100):
            yield Case(f"{modes} modes, no choc", modes, 0,
                       lambda s, m=modes: _chain(variant, m, 0, s))
        return
    kind = "fluid" if variant == FLUID else "dry"
    yield Case(f"seed: 1 mode, 1 {kind} choc", 1, 1, lambda s: _seed(variant, s))
    for modes in (10, 100):
        for chocs in (1, 10, 50):
            plural = "s" if chocs > 1 else ""
            yield Case(f"{modes} modes, {chocs} {kind} choc{plural}", modes, chocs,
                       lambda s, m=modes, c=chocs: _chain(variant, m, c, s))


# ---------------------------------------------------------------- outcomes

@dataclass
class Outcome:
    t: float
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    choc: np.ndarray  # (nc, N_OUT)
    steps: int  # accepted steps (-1: not counted by this side)
    evaluations: int = -1  # evaluations of the accelerations (-1: not counted)

    def agrees(self, other: Outcome, exact: bool = True) -> bool:
        pairs = [(np.array([self.t]), np.array([other.t])), (self.q, other.q),
                 (self.v, other.v), (self.a, other.a), (self.choc, other.choc)]
        if self.steps >= 0 and other.steps >= 0 and self.steps != other.steps:
            return False
        if exact:
            return all(np.array_equal(x, y) for x, y in pairs)
        return all(x.shape == y.shape and np.allclose(x, y, rtol=1.0e-12, atol=0.0)
                   for x, y in pairs)


@dataclass(frozen=True)
class Job:
    """One run to make: a scheme's entry, the problem, its settings (computed once, out
    of the timings: ``problem_limit_period`` alone is a Python loop over the chocs)."""

    entry: Reference
    problem: TransientProblem
    settings: SchemeSettings | None

    @classmethod
    def of(cls, entry: Reference, problem: TransientProblem) -> Job:
        return cls(entry, problem, None if entry.settings is None else entry.settings(problem))

    def constants(self) -> SchemeConstants:
        """``setup.prepare``'s (coef, mats, rparams, iparams); empty ones for EULER."""
        return prepare(self.problem, self.settings or euler_settings(self.problem))


def run_kernel(job: Job) -> Outcome:
    """The production driver with the compiled kernel, a sink keeping the last row."""
    last: dict[str, tuple] = {}

    def sink(chunk) -> None:
        if chunk.rows:
            last["row"] = (float(chunk.t[-1]), chunk.q[-1].copy(), chunk.v[-1].copy(),
                           chunk.a[-1].copy(), chunk.choc[-1].copy())

    summary = integrate(job.problem, sink, job.settings, chunk_rows=CAPACITY,
                        interpreted=False)
    return Outcome(*last["row"], steps=summary.steps_done)


def run_plain(job: Job) -> Outcome:
    """The entry's plain-Python loop (preparing included, as the kernel's; both read the
    problem's packing, made when it was built)."""
    extra = job.constants()
    q0, v0 = initial_state(job.problem)
    *_, archive = job.entry.plain(job.problem.arrays, q0.tolist(), v0.tolist(), extra)
    t, _, q, v, a, outs = archive[-1][:6]
    choc = np.array(outs, dtype=float).reshape(len(job.problem.chocs), N_OUT)
    return Outcome(float(t), np.array(q), np.array(v), np.array(a), choc, steps=-1)


# ---------------------------------------------------------------- the C side

@dataclass
class CompiledReferences:
    """The C libraries, compiled once per source into ``folder``."""

    folder: Path
    compiler: str | None = None
    why_not: str = ""
    libraries: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self) -> None:
        self.compiler = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
        if self.compiler is None:
            self.why_not = "no C compiler on this machine: C column not measured"

    @property
    def description(self) -> str:
        if self.compiler is None:
            return self.why_not
        version = subprocess.run([self.compiler, "--version"], capture_output=True, text=True)
        return f"{version.stdout.splitlines()[0]} {' '.join(C_FLAGS[:3])}"

    def function(self, entry: Reference):
        """The entry's C function, or None (no compiler; a compile error raises)."""
        if self.compiler is None:
            return None
        if entry.c_source not in self.libraries:
            source = C_FOLDER / entry.c_source
            library = self.folder / (source.stem + ".so")
            command = [self.compiler, *C_FLAGS, str(source), "-o", str(library), "-lm"]
            done = subprocess.run(command, capture_output=True, text=True)
            if done.returncode != 0:
                raise RuntimeError(f"{entry.c_source} did not compile: {done.stderr[:400]}")
            self.libraries[entry.c_source] = ctypes.CDLL(str(library))
        function = getattr(self.libraries[entry.c_source], entry.c_function)
        function.restype = ctypes.c_int
        return function


def _pointer(array: np.ndarray) -> ctypes.c_void_p:
    return ctypes.c_void_p(array.ctypes.data)


def run_c(function, job: Job) -> Outcome:
    """The whole transient in the entry's C function (SCHEME_ARGS, forces.h)."""
    problem = job.problem
    data = problem.arrays
    if data.full:
        raise ValueError("the C baselines have diagonal matrices only")
    extra = [np.ascontiguousarray(x) for x in job.constants()]
    q, v = initial_state(problem)
    n, nc = problem.n_modes, len(problem.chocs)
    a = np.zeros(n)
    out = (np.zeros(CAPACITY), np.zeros(CAPACITY, dtype=np.int64), np.zeros(CAPACITY),
           np.zeros((CAPACITY, n)), np.zeros((CAPACITY, n)), np.zeros((CAPACITY, n)),
           np.zeros((CAPACITY, nc, N_OUT)))
    counts = np.zeros(N_COUNTS, dtype=np.int64)
    arrays = [np.ascontiguousarray(x) for x in (
        data.modal_diag, data.exc_table, data.exc_coef, data.exc_vectors, data.exc_x,
        data.exc_y, data.choc_flags, data.choc_params, data.choc_modes,
        data.choc_geometry[:, :6],  # the C loops know no support motion (rows 6-11)
        data.added_mass_shape)]
    status = function(
        ctypes.c_int(n), ctypes.c_int(nc), ctypes.c_int(data.exc_table.shape[0]),
        *[_pointer(x) for x in arrays],
        ctypes.c_double(data.t0), ctypes.c_double(data.dt), ctypes.c_int64(data.n_steps),
        ctypes.c_int64(data.archive_every), ctypes.c_int64(data.nmax_iter),
        ctypes.c_double(data.resi_rela), *[_pointer(x) for x in extra],
        _pointer(q), _pointer(v), _pointer(a), ctypes.c_int64(CAPACITY),
        *[_pointer(x) for x in out], _pointer(counts))
    if status != 0:
        raise RuntimeError(f"the {job.entry.scheme} C baseline stopped with status {status}")
    row = (int(counts[3]) - 1) % CAPACITY
    out_t, _, _, out_q, out_v, out_a, out_choc = out
    return Outcome(float(out_t[row]), out_q[row].copy(), out_v[row].copy(),
                   out_a[row].copy(), out_choc[row].copy(), steps=int(counts[0]),
                   evaluations=int(counts[2]))
