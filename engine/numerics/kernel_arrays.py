"""What a time-scheme kernel takes: five NamedTuples of arrays, grouped by who owns them.

Every scheme's entry kernel has the one signature

    advance(problem, scheme, state, work, archive, max_steps, max_evaluations)
        -> (rows written, status, t, count, value)

- ``ProblemArrays`` — the packed problem (``problem.pack``: matrices, excitations,
  chocs, step, fixed-point parameters), read only; packed once per
  ``TransientProblem``;
- ``SchemeConstants`` — what the scheme computes once from its keywords
  (``schemes/setup.prepare``: effective matrices, coefficients, parameters);
- ``State`` — what one call leaves for the next (step counters, instant, q, v, a,
  committed choc states): the results do not depend on where the calls are cut;
- ``Workspace`` — scratch arrays, written before they are read (the kernels allocate
  nothing: they run without numba's reference counting, see ``_jit.py``);
- ``Archive`` — the buffers the archived records are written to, from row 0 each call.

numba types a NamedTuple by its fields' types and reads ``state.q`` in compiled code
as it reads a local array, so grouping changes no operation: the numbers are those of
the kernels that took 36 to 43 positional arguments, bit for bit. Inlined helpers take
the tuples too; a compiled function of its own receives a NamedTuple field by field, so
``evaluation.evaluate`` hands its body only the arrays it reads. ``_aot.py`` matches a
call against the AOT exports field by field, and numba's ahead-of-time compiler unboxes
the tuples as the JIT does.

``allocate`` makes the state, workspace and archive of one run (the same for every
scheme: one allocation, whichever kernel runs).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import layout as L
from .schemes import codes as S

SCRATCH_ROWS = 5  # the evaluation's vectors: f_ext, r, masses, solve work, new a


class ProblemArrays(NamedTuple):
    """The packed problem (``problem.pack``); the kernels read its fields by name."""

    full: int  # layout.MATRICES_*: diagonal storage, full (PLEIN), full but diagonal
    modal_diag: np.ndarray  # (3, n): mass, stiffness, damping (diagonals)
    modal_full: np.ndarray  # (3, n, n): inverse mass, stiffness, damping; (3, 0, 0) if diag;
    # (3, 1, n): their diagonals when they are diagonal (MATRICES_FULL_DIAGONAL)
    exc_table: np.ndarray  # (ne, N_EXC) int64: kind, start, stop, left, right
    exc_coef: np.ndarray  # (ne,)
    exc_vectors: np.ndarray  # (ne, n)
    exc_x: np.ndarray  # all functions' abscissae, back to back
    exc_y: np.ndarray  # and ordinates
    exc_program: np.ndarray  # int64: all formulas' operation codes, back to back (formula.py)
    exc_constants: np.ndarray  # and their values
    exc_stack: np.ndarray  # the formulas' evaluation stack: the one scratch array of the
    # problem (a program's intermediate values, written before read, at every evaluation)
    choc_flags: np.ndarray  # (nc, N_FLAGS) int64
    choc_params: np.ndarray  # (nc, N_PARAMS)
    choc_modes: np.ndarray  # (nc, 2, 3, n): Φ at node 1, node 2 (global DX, DY, DZ)
    choc_geometry: np.ndarray  # (nc, N_GEOMETRY, 3): frame P, X1, X2, ORIG_OBST, and the
    # support motion at the nodes, rewritten by each load evaluation (layout.G_DRIVE)
    added_mass_shape: np.ndarray  # (nc, n): λ Σ_c (Φ1 − Φ2)², zero for non-fluid chocs
    rel_table: np.ndarray  # (nr, N_REL) int64: RELA_EFFO_DEPL/VITE (links/relations.py)
    rel_shapes: np.ndarray  # (nr, n): ψ_j, mode j at the relation's dof
    rel_x: np.ndarray  # the relations' tabulated functions: abscissae, back to back
    rel_y: np.ndarray  # and ordinates
    rel_program: np.ndarray  # int64: the relations' formulas (formula.py), back to back
    rel_constants: np.ndarray  # and their values (they share exc_stack)
    rotor_table: np.ndarray  # (nk, 2) int64: rel_table rows of each crack's K_PHI, DK_DPHI
    rotor_params: np.ndarray  # (nk, N_ROTOR_PARAMS): α, β, θ(0), Ω (links/rotor_fiss.py)
    rotor_modes: np.ndarray  # (nk, 2, 3, n): rotations DRX..DRZ at NOEUD_D, NOEUD_G
    t0: float
    dt: float
    n_steps: int
    archive_every: int
    nmax_iter: int
    resi_rela: float
    # (nc, 2, 3, 3, ne): weight of excitation e's multiplier in the support motion of choc
    # i, node k, kind (displacement, velocity, acceleration), global component c;
    # last dimension 0 without support motion (MULT_APPUI)
    choc_drive: np.ndarray = np.zeros((0, 2, 3, 3, 0))


class SchemeConstants(NamedTuple):
    """The scheme's own constants (``schemes/setup.prepare``; its docstring says what
    each holds per scheme; EULER reads none of them)."""

    coef: np.ndarray  # (rows, n): per-mode coefficients (codes.C_*)
    mats: np.ndarray  # (k, n, n): effective matrices (codes.NM_*)
    rparams: np.ndarray  # (N_REAL,): real parameters (codes.R_*)
    iparams: np.ndarray  # (N_INT,) int64: integer parameters (codes.I_*)


class State(NamedTuple):
    """The integration state, updated in place, carried from one call to the next."""

    progress: np.ndarray  # (N_PROGRESS,) int64: counters and flags (codes.P_*)
    clock: np.ndarray  # (N_TIME,): instant, steps, next archive instant (codes.T_*)
    q: np.ndarray  # (n,) generalized displacement
    v: np.ndarray  # (n,) velocity
    a: np.ndarray  # (n,) acceleration
    chocs: np.ndarray  # (nc, N_STATE): committed choc states (layout.S_*)


class Workspace(NamedTuple):
    """Scratch arrays: nothing in them survives a call that the next one reads."""

    vectors: np.ndarray  # (N_WORK, n): the scheme's own vectors (codes.W_*, devoge.D_*)
    scratch: np.ndarray  # (SCRATCH_ROWS, n): f_ext, r, masses, solve work, new a
    kin: np.ndarray  # (5, 3): one choc's local kinematics
    trial: np.ndarray  # (nc, N_STATE): the choc states of the last evaluation
    choc_out: np.ndarray  # (nc, N_OUT): the choc columns of the last evaluation
    choc_saved: np.ndarray  # (nc, N_OUT): the choc columns of the current state (ADAPT)
    choc_backup: np.ndarray  # (nc, N_STATE): the choc states of a step's start (DEVOGE
    # of 2015 restores them before a retry)


class Archive(NamedTuple):
    """Archived records, one row each: instant, step number, step size, state, chocs."""

    t: np.ndarray  # (rows,)
    order: np.ndarray  # (rows,) int64
    dt: np.ndarray  # (rows,)
    q: np.ndarray  # (rows, n)
    v: np.ndarray  # (rows, n)
    a: np.ndarray  # (rows, n)
    choc: np.ndarray  # (rows, nc, N_OUT)


def allocate(q0: np.ndarray, v0: np.ndarray, n_chocs: int,
             capacity: int) -> tuple[State, Workspace, Archive]:
    """The state (from q0, v0, which it keeps and updates), workspace and archive of one
    run of ``n_chocs`` chocs with ``capacity`` archive rows."""
    n = q0.shape[0]
    state = State(np.zeros(S.N_PROGRESS, dtype=np.int64), np.zeros(S.N_TIME), q0, v0,
                  np.zeros(n), np.zeros((n_chocs, L.N_STATE)))
    work = Workspace(np.zeros((S.N_WORK, n)), np.zeros((SCRATCH_ROWS, n)), np.zeros((5, 3)),
                     np.zeros((n_chocs, L.N_STATE)), np.zeros((n_chocs, L.N_OUT)),
                     np.zeros((n_chocs, L.N_OUT)), np.zeros((n_chocs, L.N_STATE)))
    archive = Archive(np.zeros(capacity), np.zeros(capacity, dtype=np.int64),
                      np.zeros(capacity), np.zeros((capacity, n)), np.zeros((capacity, n)),
                      np.zeros((capacity, n)), np.zeros((capacity, n_chocs, L.N_OUT)))
    return state, work, archive
