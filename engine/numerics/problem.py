"""The nonlinear modal transient as plain data, and its packing into kernel arrays.

``TransientProblem`` is what the command layer builds from a ``DYNA_TRAN_MODAL`` /
``DYNA_VIBRA`` call: generalized matrices, excitations, chocs, scheme parameters,
initial state. It holds numpy arrays and numbers only, so tests can build problems
directly. ``pack`` validates it and turns it into the flat arrays the kernels take
(``kernel_arrays.ProblemArrays``); the codes and column numbers are in ``layout.py``.

A problem is packed once, when it is built (a bad description fails there), and keeps
its packing (``TransientProblem.arrays``): the checks before a run and the run itself
read the same arrays. It is therefore frozen: ``dataclasses.replace`` gives a changed
problem, packed afresh (its chocs and excitations are read when it is built: change them
through a new problem too).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from . import layout as L
from .errors import ProblemError
from .formula_codes import encode
from .kernel_arrays import ProblemArrays


@dataclass
class Excitation:
    """One ``EXCIT`` occurrence: ``g(t) · vector``.

    Without ``abscissae`` the multiplier is the constant ``coef`` (``COEF_MULT``).
    With them it is ``coef`` times the tabulated function (``FONC_MULT``), linearly
    interpolated; ``left``/``right`` are PROL_GAUCHE/PROL_DROITE
    (``CONSTANT``, ``LINEAIRE``, ``EXCLU``). With ``program`` (a FORMULE of INST as the
    symbolic postfix program of ``ressort.expressions.postfix``) it is ``coef`` times
    the formula, evaluated exactly at each instant the scheme reads the load.
    """

    vector: np.ndarray  # (n,) generalized force F_e
    coef: float = 1.0
    abscissae: np.ndarray | None = None
    ordinates: np.ndarray | None = None
    left: str = "EXCLU"
    right: str = "EXCLU"
    program: tuple[tuple[str, float], ...] | None = None

    @property
    def tabulated(self) -> bool:
        return self.abscissae is not None


@dataclass
class SupportDrive:
    """The imposed motion of one support excitation (EXCIT with MULT_APPUI='OUI'): its
    displacement, velocity and acceleration as functions of time (the ``vector`` of
    each is not read). The chocs see the absolute motion: Φ q plus, at each node,
    ``Choc.drive1``/``drive2`` times these functions (seismic_phys_harm.md §1.6)."""

    depl: Excitation
    vite: Excitation
    acce: Excitation


@dataclass
class Choc:
    """One ``CHOC`` occurrence, already resolved to arrays.

    ``phi1``/``phi2`` are the modal displacements (global DX, DY, DZ × modes) at node 1
    and node 2 (``phi2`` only for the ``BI_*`` obstacles). ``frame`` is P of
    ``obstacle_frame.local_frame``. ``sign_y``/``sign_z`` default to the signs of y2 − y1 and
    z2 − z1 in the mesh configuration (fluid_film.md §3).
    """

    obstacle: str
    phi1: np.ndarray  # (3, n)
    frame: np.ndarray  # (3, 3)
    x1: np.ndarray  # (3,) mesh coordinates of node 1
    phi2: np.ndarray | None = None  # (3, n)
    x2: np.ndarray | None = None  # (3,)
    origin: np.ndarray = field(default_factory=lambda: np.zeros(3))  # ORIG_OBST
    jeu: float = 1.0
    dist_1: float = 0.0
    dist_2: float = 0.0
    rigi_nor: float = 0.0
    amor_nor: float = 0.0
    rigi_tan: float = 0.0
    amor_tan: float = 0.0
    coulomb: float = 0.0  # friction acts when this is non-zero (FROTTEMENT='COULOMB')
    fluid: bool = False  # LAME_FLUIDE='OUI'
    alpha: float = 0.0
    beta: float = 0.0
    chi: float = 0.0
    delta: float = 0.0
    sign_y: float | None = None
    sign_z: float | None = None
    name: str = ""
    nodes: tuple[int, int | None] = (0, None)  # mesh node indices, for reports only
    law: str = "CHOC"  # or FLAMBAGE, ANTI_SISM (links/__init__.py)
    coulomb_stat: float | None = None  # COULOMB_STAT_DYNA's static coefficient (None: = coulomb)
    crush_init: float = 0.0  # FLAMBAGE: DEFPLA of the initial state (ETAT_INIT / RESULTAT)
    fnor_crit: float = 0.0  # FLAMBAGE: F_c, F_p, k_p
    fnor_post: float = 0.0
    rigi_nor_post: float = 0.0
    rigi_k1: float = 0.0  # ANTI_SISM: k1, k2, F_y, c, α, x_max
    rigi_k2: float = 0.0
    seuil_fx: float = 0.0
    c: float = 0.0
    puis_alpha: float = 0.0
    dx_max: float = 1.0
    # (3, n_drives): global DX, DY, DZ of each support drive's static vector at node 1 /
    # node 2 (MULT_APPUI); None: the node does not move with the supports
    drive1: np.ndarray | None = None
    drive2: np.ndarray | None = None

    @property
    def two_nodes(self) -> bool:
        return self.obstacle in L.TWO_NODE_OBSTACLES

    @property
    def friction(self) -> bool:
        return self.coulomb != 0.0 or bool(self.coulomb_stat)


@dataclass
class Relation:
    """One RELA_EFFO_DEPL (``kind`` 'DEPL') or RELA_EFFO_VITE ('VITE') occurrence:
    ``shape`` is ψ (mode j at the dof), the RELATION is tabulated (``abscissae``,
    ``ordinates``, prolongations) or a formula of one parameter (``program``)."""

    kind: str
    shape: np.ndarray  # (n,)
    abscissae: np.ndarray | None = None
    ordinates: np.ndarray | None = None
    left: str = "EXCLU"
    right: str = "EXCLU"
    program: tuple[tuple[str, float], ...] | None = None
    name: str = ""


@dataclass
class Crack:
    """One ROTOR_FISS occurrence: the lips' modal rotations (DRX, DRY, DRZ × modes), the
    rotor axis's angles, θ(0) in radians, Ω in rad/s, and K_PHI / DK_DPHI as the keywords
    of a ``Relation`` (abscissae/ordinates/left/right, or program)."""

    rotations_d: np.ndarray  # (3, n)
    rotations_g: np.ndarray  # (3, n)
    alpha: float
    beta: float
    angle0: float
    speed: float
    stiffness: dict
    derivative: dict
    name: str = ""


LAW_CODES = {"CHOC": L.LAW_CHOC, "FLAMBAGE": L.LAW_FLAMBAGE, "ANTI_SISM": L.LAW_ANTI_SISM}


@dataclass(frozen=True)
class TransientProblem:
    """A nonlinear modal transient: what every scheme integrates (EULER needs nothing
    else; the other schemes add their ``SchemeSettings``).

    ``mass``/``stiffness``/``damping`` are (n,) vectors (diagonal storage) or (n, n)
    matrices (``PLEIN``); ``damping`` is the generalized damping itself (for modal
    damping ξ: ``c_j = 2 ξ_j ω_j m_j``). ``n_steps`` = round((INST_FIN − INST_INIT)/PAS),
    ``archive_every`` = PAS_ARCH. ``lam``, ``nmax_iter``, ``resi_rela`` are the fluid
    fixed-point parameters (LAMBDA, NMAX_ITER, RESI_RELA). ``arrays`` is its packing
    (``pack``), made when it is built.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    t0: float
    dt: float
    n_steps: int
    archive_every: int = 1
    excitations: list[Excitation] = field(default_factory=list)
    chocs: list[Choc] = field(default_factory=list)
    relations: list[Relation] = field(default_factory=list)
    cracks: list[Crack] = field(default_factory=list)
    drives: list[SupportDrive] = field(default_factory=list)
    q0: np.ndarray | None = None
    v0: np.ndarray | None = None
    lam: float = 10.0
    nmax_iter: int = 20
    resi_rela: float = 1.0e-3
    arrays: ProblemArrays = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # validate now (a bad description fails where it is built) and keep the packing
        object.__setattr__(self, "arrays", pack(self))

    @property
    def n_modes(self) -> int:
        return int(np.shape(self.mass)[0])

    @property
    def full(self) -> bool:
        """True for full (PLEIN) generalized matrices."""
        return any(np.ndim(m) == 2 for m in (self.mass, self.stiffness, self.damping))

    @property
    def has_fluid(self) -> bool:
        return any(c.fluid for c in self.chocs)

    @property
    def n_archives(self) -> int:
        """Archived instants: order 0, every ``archive_every`` steps, and the last step."""
        if self.n_steps <= 0:
            return 1
        regular = self.n_steps // self.archive_every
        return 1 + regular + (0 if self.n_steps % self.archive_every == 0 else 1)

    @staticmethod
    def steps_between(t_init: float, t_end: float, dt: float) -> int:
        """N = round((INST_FIN − INST_INIT)/PAS), as the reference counts steps."""
        return int(round((t_end - t_init) / dt))


def _all_diagonal(matrices: np.ndarray) -> bool:
    """True when every (n, n) matrix of the stack has only zeros off its diagonal."""
    n = matrices.shape[1]
    off = ~np.eye(n, dtype=bool)
    return not np.any(matrices[:, off])


def _vector(value, n: int, what: str) -> np.ndarray:
    array = np.ascontiguousarray(value, dtype=np.float64)
    if array.shape != (n,):
        raise ProblemError(f"{what} must have shape ({n},), not {array.shape}")
    return array


def _matrix(value, n: int, what: str) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.ndim == 1:
        array = np.diag(_vector(array, n, what))
    if array.shape != (n, n):
        raise ProblemError(f"{what} must have shape ({n}, {n}), not {array.shape}")
    return np.ascontiguousarray(array)


def _sign(value: float) -> float:
    """Sign with sign(0) = +1 (so that a node on the obstacle axis still has a side)."""
    return -1.0 if value < 0.0 else 1.0


def _checked_function(label: str, abscissae: object, ordinates: object, left: str,
                      right: str) -> tuple[np.ndarray, np.ndarray, int, int]:
    """A tabulated function as the kernels read it (abscissae, ordinates, the codes of
    its prolongations), or a ProblemError naming ``label``: excitations and relations
    are interpolated by the same kernel, so they are checked by the same rules."""
    x = np.ascontiguousarray(abscissae, dtype=np.float64)
    y = np.ascontiguousarray(ordinates, dtype=np.float64)
    if x.ndim != 1 or x.shape != y.shape or x.size == 0:
        raise ProblemError(f"{label}: abscissae and ordinates must be non-empty 1-D "
                           "arrays of the same length")
    if np.any(np.diff(x) <= 0.0):
        raise ProblemError(f"{label}: abscissae must increase strictly")
    try:
        return x, y, L.PROLONGATION_CODES[left], L.PROLONGATION_CODES[right]
    except KeyError as missing:
        raise ProblemError(f"{label}: unknown prolongation {missing}") from None


def _pack_excitations(excitations: list[Excitation], n: int):
    ne = len(excitations)
    table = np.zeros((ne, L.N_EXC), dtype=np.int64)
    coef = np.ones(ne)
    vectors = np.zeros((ne, n))
    xs: list[np.ndarray] = []
    ys: list[np.ndarray] = []
    codes: list[np.ndarray] = []
    constants: list[np.ndarray] = []
    position = operations = 0
    depth = 1
    for e, exc in enumerate(excitations):
        vectors[e] = _vector(exc.vector, n, f"excitation {e + 1} vector")
        coef[e] = float(exc.coef)
        table[e, L.E_START] = table[e, L.E_STOP] = position
        if exc.program is not None:
            code, values, needed = encode(exc.program)
            operations += code.size
            table[e] = (L.EXC_FORMULA, operations - code.size, operations, 0, 0)
            codes.append(code)
            constants.append(values)
            depth = max(depth, needed)
            continue
        if not exc.tabulated:
            table[e, L.E_KIND] = L.EXC_CONSTANT
            continue
        x, y, left, right = _checked_function(f"excitation {e + 1}", exc.abscissae,
                                              exc.ordinates, exc.left, exc.right)
        position += x.size
        table[e] = (L.EXC_FUNCTION, position - x.size, position, left, right)
        xs.append(x)
        ys.append(y)
    exc_x = np.concatenate(xs) if xs else np.zeros(0)
    exc_y = np.concatenate(ys) if ys else np.zeros(0)
    program = np.concatenate(codes) if codes else np.zeros(0, dtype=np.int64)
    program_constants = np.concatenate(constants) if constants else np.zeros(0)
    return table, coef, vectors, exc_x, exc_y, program, program_constants, np.zeros(depth)


def _pack_chocs(chocs: list[Choc], n: int, lam: float):
    nc = len(chocs)
    flags = np.zeros((nc, L.N_FLAGS), dtype=np.int64)
    params = np.zeros((nc, L.N_PARAMS))
    modes = np.zeros((nc, 2, 3, n))
    geometry = np.zeros((nc, L.N_GEOMETRY, 3))
    shape = np.zeros((nc, n))
    for i, choc in enumerate(chocs):
        label = choc.name or f"choc {i + 1}"
        if choc.obstacle not in L.OBSTACLE_CODES:
            raise ProblemError(f"{label}: obstacle type {choc.obstacle!r} is not supported")
        flags[i, L.F_TYPE] = L.OBSTACLE_CODES[choc.obstacle]
        flags[i, L.F_TWO_NODES] = int(choc.two_nodes)
        flags[i, L.F_FLUID] = int(choc.fluid)
        flags[i, L.F_FRICTION] = int(choc.friction)
        modes[i, 0] = _array(choc.phi1, (3, n), f"{label}: phi1")
        frame = _array(choc.frame, (3, 3), f"{label}: frame")
        geometry[i, L.G_FRAME:L.G_FRAME + 3] = frame
        geometry[i, L.G_X1] = _array(choc.x1, (3,), f"{label}: x1")
        geometry[i, L.G_ORIGIN] = _array(choc.origin, (3,), f"{label}: origin")
        if choc.two_nodes:
            if choc.phi2 is None or choc.x2 is None:
                raise ProblemError(f"{label}: obstacle {choc.obstacle} needs node 2")
            modes[i, 1] = _array(choc.phi2, (3, n), f"{label}: phi2")
            flags[i, L.F_NODE2_MOVES] = int(np.any(modes[i, 1] != 0.0))
            geometry[i, L.G_X2] = _array(choc.x2, (3,), f"{label}: x2")
        origin = geometry[i, L.G_ORIGIN]
        gap = frame @ (geometry[i, L.G_X2] - origin) - frame @ (geometry[i, L.G_X1] - origin)
        sign_y = _sign(gap[1]) if choc.sign_y is None else float(choc.sign_y)
        sign_z = _sign(gap[2]) if choc.sign_z is None else float(choc.sign_z)
        if choc.law not in LAW_CODES:
            raise ProblemError(f"{label}: unknown link law {choc.law!r}")
        flags[i, L.F_LAW] = LAW_CODES[choc.law]
        if choc.law == "FLAMBAGE" and not (choc.rigi_nor > 0.0 and choc.rigi_nor_post > 0.0):
            raise ProblemError(f"{label}: FLAMBAGE needs RIGI_NOR > 0 and RIGI_NOR_POST_FL > 0")
        if choc.law == "ANTI_SISM" and choc.seuil_fx == 0.0:
            raise ProblemError(f"{label}: ANTI_SISM needs SEUIL_FX ≠ 0 (its law divides by it)")
        params[i] = (
            choc.jeu, choc.dist_1, choc.dist_2, sign_y, sign_z,
            choc.rigi_nor, choc.amor_nor, choc.rigi_tan, choc.amor_tan, choc.coulomb,
            choc.alpha, choc.beta, choc.chi, choc.delta,
            choc.coulomb if choc.coulomb_stat is None else choc.coulomb_stat,
            choc.crush_init, choc.fnor_crit, choc.fnor_post, choc.rigi_nor_post,
            choc.rigi_k1, choc.rigi_k2, choc.seuil_fx, choc.c, choc.puis_alpha, choc.dx_max,
        )
        if choc.fluid:
            relative = modes[i, 0] - modes[i, 1]
            for j in range(n):
                total = 0.0
                for c in range(3):
                    total += lam * (relative[c, j] * relative[c, j])
                shape[i, j] = total
    return flags, params, modes, geometry, shape


def _pack_relations(relations: list[Relation], n: int):
    """The relation table, shapes, function pools and the formulas' stack depth."""
    nr = len(relations)
    table = np.zeros((nr, L.N_REL), dtype=np.int64)
    shapes = np.zeros((nr, n))
    xs: list[np.ndarray] = []
    ys: list[np.ndarray] = []
    codes: list[np.ndarray] = []
    constants: list[np.ndarray] = []
    position = operations = 0
    depth = 1
    for e, relation in enumerate(relations):
        label = relation.name or f"relation {e + 1}"
        kinds = {"DEPL": L.REL_DEPL, "VITE": L.REL_VITE, "ROTOR": L.REL_ROTOR}
        if relation.kind not in kinds:
            raise ProblemError(f"{label}: unknown relation kind {relation.kind!r}")
        kind = kinds[relation.kind]
        shapes[e] = _vector(relation.shape, n, f"{label}: shape")
        if relation.program is not None:
            code, values, needed = encode(relation.program)
            operations += code.size
            table[e] = (kind, L.EXC_FORMULA, operations - code.size, operations, 0, 0)
            codes.append(code)
            constants.append(values)
            depth = max(depth, needed)
            continue
        if relation.abscissae is None or relation.ordinates is None:
            raise ProblemError(f"{label}: a relation needs a function or a formula")
        x, y, left, right = _checked_function(label, relation.abscissae,
                                              relation.ordinates, relation.left,
                                              relation.right)
        position += x.size
        table[e] = (kind, L.EXC_FUNCTION, position - x.size, position, left, right)
        xs.append(x)
        ys.append(y)
    rel_x = np.concatenate(xs) if xs else np.zeros(0)
    rel_y = np.concatenate(ys) if ys else np.zeros(0)
    program = np.concatenate(codes) if codes else np.zeros(0, dtype=np.int64)
    program_constants = np.concatenate(constants) if constants else np.zeros(0)
    return table, shapes, rel_x, rel_y, program, program_constants, depth


def _array(value, shape: tuple[int, ...], what: str) -> np.ndarray:
    array = np.asarray(value, dtype=np.float64)
    if array.shape != shape:
        raise ProblemError(f"{what} must have shape {shape}, not {array.shape}")
    return array


def pack(problem: TransientProblem) -> ProblemArrays:
    """Validate ``problem`` and lay it out as kernel arrays."""
    n = problem.n_modes
    if n <= 0:
        raise ProblemError("the problem has no modes")
    if not problem.dt > 0.0:
        raise ProblemError(f"the time step must be positive, not {problem.dt}")
    if problem.n_steps < 0:
        raise ProblemError(f"the number of steps must be ≥ 0, not {problem.n_steps}")
    if problem.archive_every < 1:
        raise ProblemError(f"PAS_ARCH must be ≥ 1, not {problem.archive_every}")
    if problem.nmax_iter < 1:
        raise ProblemError(f"NMAX_ITER must be ≥ 1, not {problem.nmax_iter}")
    full = problem.full
    if full and problem.has_fluid:
        raise ProblemError("LAME_FLUIDE needs a diagonal generalized mass (PROJ_BASE with "
                           "STOCKAGE='DIAG'); a full (PLEIN) mass matrix is not supported")
    if full:
        mass = _matrix(problem.mass, n, "mass")
        try:
            m_inv = np.linalg.inv(mass)
        except np.linalg.LinAlgError:
            raise ProblemError("the generalized mass matrix is singular") from None
        stiffness = _matrix(problem.stiffness, n, "stiffness")
        damping = _matrix(problem.damping, n, "damping")
        modal_full = np.ascontiguousarray(np.stack([m_inv, stiffness, damping]))
        modal_diag = np.stack([np.diag(mass), np.diag(stiffness), np.diag(damping)])
        if _all_diagonal(modal_full):
            # same numbers, O(n) instead of n² per solve; the diagonals alone, contiguous
            # (read from the (n, n) matrices they cost a cache miss each)
            full = L.MATRICES_FULL_DIAGONAL
            modal_full = np.ascontiguousarray(
                np.stack([np.diag(m) for m in modal_full])[:, np.newaxis, :])
    else:
        modal_diag = np.stack([_vector(problem.mass, n, "mass"),
                               _vector(problem.stiffness, n, "stiffness"),
                               _vector(problem.damping, n, "damping")])
        if np.any(modal_diag[L.M_MASS] <= 0.0):
            raise ProblemError("every generalized mass must be positive")
        modal_full = np.zeros((3, 0, 0))
    loads = list(problem.excitations)
    for drive in problem.drives:  # their multipliers only: zero generalized vectors
        loads += [replace(f, vector=np.zeros(n)) for f in (drive.depl, drive.vite, drive.acce)]
    *excitations, stack = _pack_excitations(loads, n)
    if problem.cracks and problem.chocs:
        raise ProblemError("ROTOR_FISS switches off every CHOC, ANTI_SISM and FLAMBAGE "
                           "force in the reference: give them in separate transients")
    functions = list(problem.relations)
    for crack in problem.cracks:
        for what in (crack.stiffness, crack.derivative):
            functions.append(Relation("ROTOR", np.zeros(n), name=crack.name, **what))
    *relations, depth = _pack_relations(functions, n)
    rotor_table = np.zeros((len(problem.cracks), 2), dtype=np.int64)
    rotor_params = np.zeros((len(problem.cracks), L.N_ROTOR_PARAMS))
    rotor_modes = np.zeros((len(problem.cracks), 2, 3, n))
    for c, crack in enumerate(problem.cracks):
        first = len(problem.relations) + 2 * c
        rotor_table[c] = (first, first + 1)
        rotor_params[c] = (crack.alpha, crack.beta, crack.angle0, crack.speed)
        rotor_modes[c, 0] = _array(crack.rotations_d, (3, n), f"{crack.name}: rotations")
        rotor_modes[c, 1] = _array(crack.rotations_g, (3, n), f"{crack.name}: rotations")
    if depth > stack.size:
        stack = np.zeros(depth)
    return ProblemArrays(
        int(full), np.ascontiguousarray(modal_diag), modal_full,
        *excitations, stack,
        *_pack_chocs(problem.chocs, n, float(problem.lam)),
        *relations, rotor_table, rotor_params, rotor_modes,
        float(problem.t0), float(problem.dt), int(problem.n_steps),
        int(problem.archive_every), int(problem.nmax_iter), float(problem.resi_rela),
        _pack_drives(problem, len(loads)),
    )


def _pack_drives(problem: TransientProblem, n_excitations: int) -> np.ndarray:
    """``ProblemArrays.choc_drive``: the weight of each drive function (excitations
    after the EXCIT ones, three per drive) in the motion of each choc node."""
    drives = len(problem.drives)
    if drives == 0:
        return np.zeros((0, 2, 3, 3, 0))
    first = len(problem.excitations)
    weights = np.zeros((len(problem.chocs), 2, 3, 3, n_excitations))
    for i, choc in enumerate(problem.chocs):
        for k, at_node in enumerate((choc.drive1, choc.drive2 if choc.two_nodes else None)):
            if at_node is None:
                continue
            values = _array(at_node, (3, drives), f"{choc.name or i + 1}: drive{k + 1}")
            for d in range(drives):
                for kind in range(3):
                    weights[i, k, kind, :, first + 3 * d + kind] = values[:, d]
    return weights


def initial_state(problem: TransientProblem) -> tuple[np.ndarray, np.ndarray]:
    """Initial generalized displacement and velocity (zero by default)."""
    n = problem.n_modes
    q = np.zeros(n) if problem.q0 is None else _vector(problem.q0, n, "initial displacement").copy()
    v = np.zeros(n) if problem.v0 is None else _vector(problem.v0, n, "initial velocity").copy()
    return q, v
