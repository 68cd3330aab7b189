"""Direct (physical-basis) linear transient schemes: NEWMARK, WILSON θ, DIFF_CENTRE and
ADAPT_ORDRE2 on sparse M, K, C (seismic_phys_harm.md §2.6).

Plain readable Python over scipy.sparse: each step is a few sparse products and, for
the implicit schemes, one back-substitution with a factorisation made once per group of
equal steps — the cost per step grows linearly with the number of dofs for a banded
(beam-like) model. The modal kernel is not used: it is dense and small.

Every scheme works on full vectors (blocked dofs included). The implicit ones impose
the blocked dofs at ``t_{n+1}`` through ``ConstrainedSolver`` (what the reference's
Lagrange rows do); the explicit ones keep blocked dofs at their initial value (d_i = 0).

The command layer gives a ``PhysicalSystem`` (matrices, load, imposed motion) and a
``StepSink`` that archives and accumulates energies; no Diagnostic is made here: a
refusal raises ``SchemeRefusal`` with the code and the message the command reports.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse

from ressort.numerics.linear.constrained import ConstrainedSolver, Constraints

EPS = 2.220446049250313e-16  # the reference's r8prem
TINY = 2.2250738585072014e-308  # smallest normal double


class SchemeRefusal(ValueError):
    """A scheme refuses the data (stability, step too small): ``code`` and message."""

    def __init__(self, code: str, message: str, hint: str | None = None):
        super().__init__(message)
        self.code, self.message, self.hint = code, message, hint


@dataclass
class PhysicalSystem:
    """M ü + C u̇ + K u = F(t) on a numbering with ``constraints``.

    ``force(t)``: the load over all dofs; ``imposed(t)``: the values of the blocked dofs
    (over all dofs, only blocked entries read) and the factor of the relations' values,
    or None when every constraint is homogeneous; ``modal_damping(v)``: the explicit
    AMOR_MODAL force (None without it)."""

    mass: scipy.sparse.csr_matrix
    stiffness: scipy.sparse.csr_matrix
    damping: scipy.sparse.csr_matrix | None
    constraints: Constraints
    force: Callable[[float], np.ndarray]
    imposed: Callable[[float], tuple[np.ndarray | None, float]] | None = None
    modal_damping: Callable[[np.ndarray], np.ndarray] | None = None

    def c_times(self, x: np.ndarray) -> np.ndarray:
        return self.damping @ x if self.damping is not None else np.zeros_like(x)

    def imposed_at(self, t: float) -> tuple[np.ndarray | None, float]:
        return self.imposed(t) if self.imposed is not None else (None, 1.0)

    def amortisation(self, v: np.ndarray) -> np.ndarray:
        return self.modal_damping(v) if self.modal_damping is not None else np.zeros_like(v)


@dataclass
class State:
    """u, v, a at instant t (full vectors); ``force`` the load of that instant."""

    t: float
    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    force: np.ndarray
    f_amor: np.ndarray = field(default_factory=lambda: np.zeros(0))


@dataclass
class Group:
    """Consecutive steps of one length: the instants reached (t_1 … t_n) and the step."""

    step: float
    instants: np.ndarray


# the sink: called after each computed step with (step number from 1, the state before,
# the state after); returns nothing
StepSink = Callable[[int, State, State], None]


def newmark_coefficients(beta: float, gamma: float, dt: float) -> tuple[float, ...]:
    """a0 … a7 of seismic_phys_harm.md §1.9 / §2.6."""
    return (1.0 / (beta * dt * dt), gamma / (beta * dt), 1.0 / (beta * dt),
            1.0 / (2.0 * beta) - 1.0, gamma / beta - 1.0, dt / 2.0 * (gamma / beta - 2.0),
            dt * (1.0 - gamma), gamma * dt)


def _operator(system: PhysicalSystem, a0: float, a1: float) -> ConstrainedSolver:
    matrix = system.stiffness + a0 * system.mass
    if system.damping is not None:
        matrix = matrix + a1 * system.damping
    return ConstrainedSolver(matrix, system.constraints)


def newmark(system: PhysicalSystem, start: State, groups: list[Group], beta: float,
            gamma: float, sink: StepSink, stop: Callable[[], None] | None = None) -> State:
    """Implicit Newmark: K* = K + a0 M + a1 C factorised once per group (§2.6)."""
    state, n = start, 0
    for group in groups:
        a0, a1, a2, a3, a4, a5, a6, a7 = newmark_coefficients(beta, gamma, group.step)
        solver = _operator(system, a0, a1)
        for t in group.instants.tolist():
            u, v, a = state.u, state.v, state.a
            f_am = system.amortisation(v)
            force = system.force(t)
            rhs = force - f_am + system.mass @ (a0 * u + a2 * v + a3 * a)
            if system.damping is not None:
                rhs = rhs + system.damping @ (a1 * u + a4 * v + a5 * a)
            imposed, scale = system.imposed_at(t)
            u_new = solver.solve(rhs, imposed, scale)
            a_new = a0 * (u_new - u) - a2 * v - a3 * a
            v_new = v + a6 * a + a7 * a_new
            n += 1
            new = State(t, u_new, v_new, a_new, force, f_am)
            sink(n, state, new)
            state = new
            if stop is not None:
                stop()
    return state


def wilson(system: PhysicalSystem, start: State, groups: list[Group], theta: float,
           sink: StepSink, stop: Callable[[], None] | None = None) -> State:
    """Wilson θ (§2.6): the Newmark-like solve at t + θ dt, then back to t + dt."""
    state, n = start, 0
    previous_force = start.force
    for group in groups:
        dt = group.step
        td = theta * dt
        a0, a1, a2, a3 = 6.0 / td ** 2, 3.0 / td, 6.0 / td, td / 2.0
        a4, a5, a6, a7, a8 = a0 / theta, -a2 / theta, 1.0 - 3.0 / theta, dt / 2.0, dt * dt / 6.0
        solver = _operator(system, a0, a1)
        for t in group.instants.tolist():
            u, v, a = state.u, state.v, state.a
            force = system.force(t)
            f_am = system.amortisation(v)
            f_theta = theta * force + (1.0 - theta) * previous_force - f_am
            rhs = f_theta + system.mass @ (a0 * u + a2 * v + 2.0 * a)
            if system.damping is not None:
                rhs = rhs + system.damping @ (a1 * u + 2.0 * v + a3 * a)
            imposed, scale = system.imposed_at(t)
            u_theta = solver.solve(rhs, imposed, scale)
            a_new = a4 * (u_theta - u) + a5 * v + a6 * a
            v_new = v + a7 * (a + a_new)
            u_new = u + dt * v + a8 * (a_new + 2.0 * a)
            if imposed is not None:  # the blocked dofs hold their value at t_{n+1}
                blocked = system.constraints.blocked
                u_new[blocked] = imposed[blocked]
            n += 1
            new = State(t, u_new, v_new, a_new, force, f_am)
            sink(n, state, new)
            state, previous_force = new, force
            if stop is not None:
                stop()
    return state


def inverse_diagonal(system: PhysicalSystem) -> np.ndarray:
    """d_i = 1/M_ii on free dofs with M_ii ≠ 0, 0 elsewhere (blocked dofs keep their
    value): the explicit schemes' lumped inverse mass (§2.6)."""
    diagonal = np.asarray(system.mass.diagonal(), dtype=np.float64)
    d = np.zeros_like(diagonal)
    active = (~system.constraints.blocked) & (diagonal != 0.0)
    d[active] = 1.0 / diagonal[active]
    return d


def check_explicit_step(system: PhysicalSystem, d: np.ndarray, dt: float,
                        duration: float) -> None:
    """DIFF_CENTRE's stability test: dt ≤ 0.05 · 2π/ω_i, ω_i = sqrt(K_ii d_i)."""
    k_diag = np.asarray(system.stiffness.diagonal(), dtype=np.float64)
    active = d != 0.0
    if not active.any():
        return
    omega = np.sqrt(np.abs(k_diag[active] * d[active]))
    limit = float(np.min(0.05 * 2.0 * math.pi / np.where(omega > 0, omega, np.inf)))
    if dt > limit:
        needed = int(math.ceil(duration / limit))
        raise SchemeRefusal("E-DYNA-DIFF-CENTRE-STEP",
                            f"the step {dt:g} exceeds the stability limit {limit:.6g} of "
                            "DIFF_CENTRE (0.05 × the smallest period 2π/sqrt(K_ii/M_ii))",
                            f"take at least {needed} steps (PAS ≤ {limit:.6g})")


def diff_centre(system: PhysicalSystem, start: State, groups: list[Group], sink: StepSink,
                stop: Callable[[], None] | None = None) -> tuple[State, np.ndarray]:
    """Central differences on a lumped mass (§2.6). Returns the final state and the
    final half-step velocity (written instead of v_{n+1} when VITE is excluded)."""
    d = inverse_diagonal(system)
    total = sum(g.step * len(g.instants) for g in groups)
    for group in groups:
        check_explicit_step(system, d, group.step, total)
    first = groups[0].step if groups else 0.0
    # C4: the half-step shift reaches every dof (no index offset in Ressort's numbering)
    v_half = start.v - 0.5 * first * start.a
    state, n = start, 0
    for group in groups:
        dt = group.step
        for t in group.instants.tolist():
            v_half = v_half + dt * state.a
            u_new = state.u + dt * v_half
            force = system.force(t)
            f_am = system.amortisation(v_half)
            a_new = d * (force - f_am - system.stiffness @ u_new - system.c_times(v_half))
            v_new = v_half + 0.5 * dt * a_new
            n += 1
            new = State(t, u_new, v_new, a_new, force, f_am)
            sink(n, state, new)
            state = new
            if stop is not None:
                stop()
    return state, v_half


@dataclass
class AdaptSettings:
    """ADAPT_ORDRE2's INCREMENT keywords (§2.6)."""

    initial_step: float
    t_end: float
    coef_mult: float = 1.1
    coef_divi: float = 1.3333334
    step_min: float = 0.0
    points_per_period: int = 50
    max_tries: int = 16
    vite_min: str = "NORM"
    archive_every: int = 1


@dataclass
class AdaptOutcome:
    state: State
    steps: int
    warnings: int


def _neighbours(components: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """For each equation, the previous and next equation with the same component code
    (−1 where there is none)."""
    n = len(components)
    prev, nxt = np.full(n, -1), np.full(n, -1)
    last: dict[str, int] = {}
    for i, c in enumerate(components):
        if c in last:
            prev[i] = last[c]
            nxt[last[c]] = i
        last[c] = i
    return prev, nxt


def adapt_ordre2(system: PhysicalSystem, start: State, settings: AdaptSettings,
                 components: list[str], sink: Callable[[float, State], None],
                 stop: Callable[[], None] | None = None) -> AdaptOutcome:
    """Adaptive second-order explicit scheme (§2.6, one deck: sdld22b).

    ``sink(instant, state)`` stores an archived state: when a step reaches the next
    target instant (t0 + j·PAS·PAS_ARCH), the end of the step closer to it (t' on a tie),
    with that end's own instant (what sdld22b's printed values need).
    """
    d = inverse_diagonal(system)
    active = d != 0.0
    dti = settings.initial_step
    dtmin = settings.step_min if settings.step_min > 0 else dti * 1e-6
    prev_eq, next_eq = _neighbours(components)
    u, v, a = start.u, start.v, start.a
    v_half = v - 0.5 * dti * a
    t, t_end = start.t, settings.t_end
    dt_prev, dt, npas = 0.0, dti, 0
    v_min = np.full(u.shape, 1e-15)
    target_step = dti * settings.archive_every
    j = 1
    steps = warnings = 0
    tol_end = 1e-12 * max(1.0, abs(t_end))
    while t < t_end - tol_end:
        if t + dt > t_end:
            dt = t_end - t
        err, tries = 2.0, 0
        while err > 1.0 and tries < settings.max_tries:
            tries += 1
            p1, p2 = 0.5 * (dt_prev + dt), 0.5 * dt
            v_h = v_half + p1 * a
            u_new = u + dt * v_h
            force = system.force(t + dt)
            a_new = d * (force - system.amortisation(v_h) - system.stiffness @ u_new
                         - system.c_times(v_h))
            v_new = v_h + p2 * a_new
            if settings.vite_min == "MAXI":
                v_min = np.maximum(v_min, 0.01 * np.abs(v_half))
                reference = v_min
            else:
                reference = np.full(u.shape, 1e-15)
                # the reference reads the neighbour's signed velocity (no absolute value);
                # where there is no neighbour it reads outside the array: 0 here
                vp = np.where(prev_eq >= 0, v_h[np.maximum(prev_eq, 0)], 0.0)
                vs = np.where(next_eq >= 0, v_h[np.maximum(next_eq, 0)], 0.0)
                reference = np.where(active, np.maximum(np.maximum(1e-15, 0.01 * vp),
                                                        0.01 * vs), reference)
            b = np.maximum(reference * dt, np.abs(u_new - u))
            b = np.where(b <= TINY, EPS, b)
            ratio = float(np.max(np.abs(a_new - a) / b)) if b.size else 0.0
            frequency = math.sqrt(max(EPS, ratio)) / (2.0 * math.pi)
            err = settings.points_per_period * frequency * dt
            if err > 1.0:
                dt = dt / settings.coef_divi
                if dt <= dtmin and abs(t + dt - t_end) > tol_end:
                    raise SchemeRefusal("E-DYNA-PAS-MINI",
                                        f"ADAPT_ORDRE2: the step fell to {dt:.6g}, below "
                                        f"PAS_MINI {dtmin:.6g}, at t = {t:.10g}",
                                        "give a smaller PAS_MINI or a larger "
                                        "NB_POIN_PERIODE")
        if err > 1.0:
            dt = dt * settings.coef_divi  # back to the last step tried
            warnings += 1
        t_new = t + dt
        steps += 1
        new = State(t_new, u_new, v_new, a_new, force)
        old = State(t, u, v, a, start.force)
        target = start.t + j * target_step
        at_end = abs(t_new - t_end) <= tol_end
        if t_new >= target - 1e-12 * max(1.0, abs(target)) or at_end:
            chosen = new if abs(t_new - target) <= abs(t - target) else old
            sink(chosen.t, chosen)
            j += 1
        dt_prev = dt
        u, v, a, v_half, t = u_new, v_new, a_new, v_h, t_new
        if err < 0.75:
            if npas == 5:
                dt = min(settings.coef_mult * dt, dti)
                npas = 4
            npas += 1
        else:
            npas = 0
        if stop is not None:
            stop()
    return AdaptOutcome(State(t, u, v, a, system.force(t)), steps, warnings)
