"""From a ``TransientProblem`` and the scheme's keywords to the arrays its kernel reads.

``SchemeSettings`` gathers what SCHEMA_TEMPS and INCREMENT say beyond the problem itself
(β, γ, tolerances, step bounds, archiving) and how the damping was given: the reduced
damping ξ (modal damping) or the dense MATR_AMOR, and whether the generalized mass is
stored diagonal — the reference picks the diagonal or the full path from that storage
alone (schemes.md §1.2). ``prepare`` returns the ``kernel_arrays.SchemeConstants``
``(coef, mats, rparams, iparams)``; their meaning per scheme:

- EULER: none (empty ``coef`` and ``mats``; ``rparams`` holds INST_FIN only): the
  packed problem says everything it needs (step, PAS_ARCH, the fixed point's keywords).
- NEWMARK: ``coef`` rows m, k, c = 2ξω, ω² (codes.C_*); ``mats`` Ŝ⁻¹, C or P4, P5, P6,
  M⁻¹, K, the start damping (codes.NM_*); ``rparams`` a0..a7.
- RUNGE_KUTTA_*: ``coef`` and ``mats`` are ``modal_diag`` / ``modal_full`` of the
  initial evaluation, with the damping zeroed for modal damping (schemes.md §4.6).
- ADAPT_*: the step bounds, growth/reduction factors, archive grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import ProblemError
from ..kernel_arrays import SchemeConstants
from ..problem import TransientProblem
from . import codes as S
from . import devoge_full

EPS = 2.220446049250313e-16


@dataclass
class SchemeSettings:
    scheme: str
    t_end: float
    diagonal_mass: bool = True
    reduced_damping: np.ndarray | None = None  # ξ per mode (modal damping)
    damping_matrix: np.ndarray | None = None  # dense MATR_AMOR
    beta: float = 0.25
    gamma: float = 0.5
    tolerance: float = 1.0e-3
    dt_max: float | None = None  # PAS_MAXI
    dt_min: float | None = None  # PAS_MINI
    coef_mult: float = 1.1
    coef_divi: float = 1.3333334
    pas_limi_rela: float = 1.0e-6
    points_per_period: int = 50
    max_reductions: int = 16
    vite_min: str = "NORM"
    pas_arch: int = 1
    limit_period: float = math.inf  # T_s (timestep.py)
    driver_2015: bool = False  # the reference's 2015 driver semantics (dialect_modern.md §2)
    extra: dict = field(default_factory=dict)


def euler_settings(problem: TransientProblem) -> SchemeSettings:
    """EULER's settings: its step, steps and archiving are the problem's own."""
    return SchemeSettings(scheme="EULER", t_end=problem.t0 + problem.n_steps * problem.dt)


def diagonal_terms(problem: TransientProblem) -> tuple[np.ndarray, np.ndarray]:
    mass = np.asarray(problem.mass, dtype=np.float64)
    stiffness = np.asarray(problem.stiffness, dtype=np.float64)
    return (np.diag(mass) if mass.ndim == 2 else mass.copy(),
            np.diag(stiffness) if stiffness.ndim == 2 else stiffness.copy())


def modal_rates(problem: TransientProblem, settings: SchemeSettings) -> tuple[np.ndarray, ...]:
    """(m_i, k_i, ω_i², c_i = 2 ξ_i ω_i) from the diagonals, ω_i² = |k_i/m_i| (§0)."""
    m, k = diagonal_terms(problem)
    omega2 = np.abs(k / m)
    xi = settings.reduced_damping
    c = np.zeros_like(m) if xi is None else 2.0 * np.asarray(xi, dtype=np.float64) * np.sqrt(omega2)
    return m, k, omega2, c


def newmark_constants(beta: float, gamma: float, h: float) -> np.ndarray:
    if beta == 0.0:
        raise ProblemError("NEWMARK needs BETA ≠ 0 (its implicit form divides by β)")
    return np.array([1.0 / (beta * h * h), gamma / (beta * h), 1.0 / (beta * h),
                     1.0 / (2.0 * beta) - 1.0, gamma / beta - 1.0,
                     (h / 2.0) * (gamma / beta - 2.0), h * (1.0 - gamma), gamma * h])


def _inverse(matrix: np.ndarray, what: str) -> np.ndarray:
    try:
        inverse = np.linalg.inv(matrix)
    except np.linalg.LinAlgError:
        raise ProblemError(f"{what} is singular") from None
    if not np.all(np.isfinite(inverse)):
        raise ProblemError(f"{what} is singular")
    return inverse


def _newmark(problem: TransientProblem, settings: SchemeSettings, rparams: np.ndarray,
             iparams: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = problem.n_modes
    h = problem.dt
    a = newmark_constants(settings.beta, settings.gamma, h)
    rparams[S.R_A0:S.R_A0 + 8] = a
    a0, a1, a2, a3, a4, a5 = a[:6]
    m, k, omega2, c = modal_rates(problem, settings)
    coef = np.zeros((S.N_COEF, n))
    coef[S.C_MASS], coef[S.C_STIFF], coef[S.C_DAMP], coef[S.C_OMEGA2] = m, k, c, omega2
    mats = np.zeros((S.N_NM_MATS, n, n))
    damping = settings.damping_matrix
    if settings.diagonal_mass:
        if damping is None:
            iparams[S.I_PATH] = S.NEWMARK_DIAG_MODAL
            if np.any(a0 * m + a1 * c * m + k == 0.0):
                raise ProblemError("the NEWMARK effective matrix is singular")
        else:
            iparams[S.I_PATH] = S.NEWMARK_DIAG_MATRIX
            mats[S.NM_C] = damping
            mats[S.NM_S_INV] = _inverse(a1 * damping + np.diag(a0 * m + k),
                                        "the NEWMARK effective matrix")
        return coef, mats
    iparams[S.I_PATH] = S.NEWMARK_FULL
    mass = np.asarray(problem.mass, dtype=np.float64)
    stiffness = np.asarray(problem.stiffness, dtype=np.float64)
    mass = mass if mass.ndim == 2 else np.diag(mass)
    stiffness = stiffness if stiffness.ndim == 2 else np.diag(stiffness)
    _inverse(mass, "the generalized mass matrix")
    if damping is None:
        effective = np.diag(c * np.diag(mass))  # diag(c_i M_ii) in the steps (§2.3)
        start = c[:, None] * mass  # D·(M v) in the initial acceleration (§2.4)
    else:
        effective = damping
        start = damping
    mats[S.NM_S_INV] = _inverse(a0 * mass + stiffness + a1 * effective,
                                "the NEWMARK effective matrix")
    mats[S.NM_C] = a2 * mass + a4 * effective  # P4
    mats[S.NM_P5] = a0 * mass + a1 * effective
    mats[S.NM_P6] = a3 * mass + a5 * effective
    mats[S.NM_M_INV] = np.linalg.inv(mass)
    mats[S.NM_K] = stiffness
    mats[S.NM_C0] = start
    rotor = settings.extra.get("rotor")
    if rotor is not None and damping is not None:  # VITESSE_VARIABLE: full C only (§4.3)
        iparams[S.I_PATH] = S.NEWMARK_FULL_ROTOR
        mats = np.concatenate([mats, np.stack([mass, damping, rotor.gyro, rotor.rigy])])
    return coef, mats


@dataclass(frozen=True)
class RotorSpeeds:
    """VITESSE_VARIABLE='OUI' for NEWMARK: the generalized G and K_G, and (Ω, Ω̇) at t0 then
    at the end of each step, shape (n_steps + 1, 2)."""

    gyro: np.ndarray
    rigy: np.ndarray
    speeds: np.ndarray


def rotor_parameters(rparams: np.ndarray, settings: SchemeSettings) -> np.ndarray:
    """``rparams`` with the rotor speeds appended at R_SPEEDS (codes.py), when there are."""
    rotor = settings.extra.get("rotor")
    if rotor is None:
        return rparams
    return np.concatenate([rparams[:S.R_SPEEDS], np.ascontiguousarray(rotor.speeds).ravel()])


def archive_slots(t0: float, t_end: float, dtarch: float) -> int:
    """ADAPT archive slots (adaptive.md C1): int((tfin − t0)/dtarch) + 1, plus one when
    the last slot falls short of tfin by eps or more."""
    slots = int((t_end - t0) / dtarch) + 1
    if t_end - (t0 + (slots - 1) * dtarch) >= EPS:
        slots += 1
    return slots


def prepare(problem: TransientProblem, settings: SchemeSettings) -> SchemeConstants:
    """The scheme's constants (coef, mats, rparams, iparams), from the problem's packing
    (``problem.arrays``) and the settings."""
    n = problem.n_modes
    rparams = np.zeros(S.N_REAL)
    iparams = np.zeros(S.N_INT, dtype=np.int64)
    rparams[S.R_TFIN] = settings.t_end
    scheme = settings.scheme
    if problem.cracks and scheme != "EULER":
        raise ProblemError(f"{scheme} does not take ROTOR_FISS: EULER only")
    if scheme == "EULER":
        return SchemeConstants(np.zeros((0, n)), np.zeros((0, 0, 0)), rparams, iparams)
    iparams[S.I_DRIVER_2015] = int(settings.driver_2015)
    if scheme == "NEWMARK":
        coef, mats = _newmark(problem, settings, rparams, iparams)
        if iparams[S.I_PATH] == S.NEWMARK_FULL_ROTOR:
            rparams = rotor_parameters(rparams, settings)
        return SchemeConstants(coef, mats, rparams, iparams)
    if scheme.startswith("ADAPT") and settings.driver_2015:
        return _adapt_2015(problem, settings, rparams, iparams)
    if scheme.startswith("ADAPT"):
        dtmax = settings.dt_max if settings.dt_max is not None else settings.limit_period / 20.0
        if not math.isfinite(dtmax):
            dtmax = 1.0e10 / 20.0  # no frequency at all: the reference's start value of T_s
        rparams[S.R_DTMAX] = dtmax
        rparams[S.R_DTMIN] = (settings.dt_min if settings.dt_min is not None
                              else problem.dt * settings.pas_limi_rela)
        rparams[S.R_CMP] = settings.coef_mult
        rparams[S.R_CDP] = settings.coef_divi
        rparams[S.R_NPER] = float(settings.points_per_period)
        rparams[S.R_DTARCH] = dtmax * settings.pas_arch
        iparams[S.I_NRMAX] = settings.max_reductions
        iparams[S.I_VMIN_MAXI] = int(settings.vite_min == "MAXI")
        iparams[S.I_ORDER1] = int(scheme == "ADAPT_ORDRE1")
        iparams[S.I_SLOTS] = archive_slots(problem.t0, settings.t_end, rparams[S.R_DTARCH])
        return SchemeConstants(np.zeros((0, n)), np.zeros((0, 0, 0)), rparams, iparams)
    if scheme.startswith("RUNGE_KUTTA") and settings.driver_2015:
        return _runge_kutta_2015(problem, settings, rparams, iparams)
    if scheme.startswith("RUNGE_KUTTA"):
        rparams[S.R_TOL] = settings.tolerance
        rparams[S.R_DTMAX] = settings.dt_max if settings.dt_max is not None else math.inf
        rparams[S.R_DTMIN] = settings.dt_min if settings.dt_min is not None else 1000.0 * EPS
        iparams[S.I_CAP] = int(settings.dt_max is not None)
        iparams[S.I_RK54] = int(scheme == "RUNGE_KUTTA_54")
        coef = problem.arrays.modal_diag.copy()
        mats = problem.arrays.modal_full.copy()
        if settings.damping_matrix is None:  # modal damping: the start ignores it (§4.6)
            coef[2] = 0.0
            if mats.shape[0]:
                mats[2] = 0.0
        return SchemeConstants(coef, mats, rparams, iparams)
    if scheme == "DEVOGE":
        m, k, omega2, c = modal_rates(problem, settings)
        coef = np.zeros((S.N_COEF, n))
        coef[S.C_MASS], coef[S.C_STIFF], coef[S.C_DAMP], coef[S.C_OMEGA2] = m, k, c, omega2
        if settings.driver_2015:
            return _devoge_2015(problem, settings, coef, rparams, iparams)
        return SchemeConstants(coef, np.zeros((0, 0, 0)), rparams, iparams)
    raise ProblemError(f"unknown scheme {scheme}")


def _devoge_2015(problem: TransientProblem, settings: SchemeSettings, coef: np.ndarray,
                 rparams: np.ndarray, iparams: np.ndarray) -> SchemeConstants:
    """The 2015 driver's DEVOGE (dialect_modern.md §2.3, §2.8, C4): τ (1e-5), α (0), the
    step bounds (1e-10·h0, 1e10·h0 when not given), adaptive unless PAS_MINI = PAS_MAXI
    (tested with the driver's defaults 1e-6·h0, 1e6·h0), the archive instants with
    INST_FIN last at rparams[R_INSTANTS:], the full-matrix operators in ``mats``
    (``devoge_full``)."""
    h0, t0, t_end = problem.dt, problem.t0, settings.t_end
    rparams[S.R_TOL] = settings.tolerance
    rparams[S.R_CMP] = float(settings.extra.get("alpha", 0.0))
    rparams[S.R_DTMIN] = settings.dt_min if settings.dt_min is not None else 1.0e-10 * h0
    rparams[S.R_DTMAX] = settings.dt_max if settings.dt_max is not None else 1.0e10 * h0
    iparams[S.I_CAP] = driver_adaptive(settings, h0)
    rparams = np.concatenate([rparams, archive_instants(settings, t0, t_end)])
    mass = np.asarray(problem.mass, dtype=np.float64)
    stiffness = np.asarray(problem.stiffness, dtype=np.float64)
    damping = settings.damping_matrix
    if damping is not None and settings.extra.get("damping_diagonal", False):
        coef[S.C_DAMP] = np.diag(damping) / coef[S.C_MASS]  # per unit mass (§2.1)
        damping = None
    mass_diagonal = mass.ndim == 1 and stiffness.ndim == 1
    mats, iparams[S.I_PATH] = devoge_full.operators(
        mass if mass.ndim == 2 else np.diag(mass),
        stiffness if stiffness.ndim == 2 else np.diag(stiffness),
        None if damping is None else np.asarray(damping, dtype=np.float64),
        mass_diagonal, h0)
    return SchemeConstants(coef, mats, rparams, iparams)


def _adapt_2015(problem: TransientProblem, settings: SchemeSettings, rparams: np.ndarray,
                iparams: np.ndarray) -> SchemeConstants:
    """The 2015 driver's ADAPT_ORDRE2/1 (dialect_modern.md §2.10, C3, C4): PAS_MAXI 1e6·h0
    and PAS_MINI PAS_LIMI_RELA·h0 when not given (T_s/20 no longer bounds the step), the
    growth and reduction factors, the driver's archive instants at rparams[R_INSTANTS:]."""
    h0 = problem.dt
    rparams[S.R_DTMAX] = settings.dt_max if settings.dt_max is not None else 1.0e6 * h0
    rparams[S.R_DTMIN] = (settings.dt_min if settings.dt_min is not None
                          else settings.pas_limi_rela * h0)
    rparams[S.R_CMP] = settings.coef_mult
    rparams[S.R_CDP] = settings.coef_divi
    rparams[S.R_NPER] = float(settings.points_per_period)
    iparams[S.I_NRMAX] = settings.max_reductions
    iparams[S.I_VMIN_MAXI] = int(settings.vite_min == "MAXI")
    iparams[S.I_ORDER1] = int(settings.scheme == "ADAPT_ORDRE1")
    iparams[S.I_CAP] = driver_adaptive(settings, h0)
    coef = np.zeros((0, problem.n_modes))
    rparams = np.concatenate([rparams, archive_instants(settings, problem.t0,
                                                        settings.t_end)])
    return SchemeConstants(coef, np.zeros((0, 0, 0)), rparams, iparams)


def _runge_kutta_2015(problem: TransientProblem, settings: SchemeSettings,
                      rparams: np.ndarray, iparams: np.ndarray) -> SchemeConstants:
    """The 2015 driver's RUNGE_KUTTA_54/32 (dialect_modern.md §2.9, C4): τ (1e-5 unless
    given, the command's default), α (0), PAS_MINI 1e-10·h0 and PAS_MAXI 1e10·h0 when not
    given, the driver's archive instants at rparams[R_INSTANTS:]. Its stages evaluate
    with the problem's own damping: no start matrices."""
    h0 = problem.dt
    rparams[S.R_TOL] = settings.tolerance
    rparams[S.R_CMP] = float(settings.extra.get("alpha", 0.0))
    rparams[S.R_DTMIN] = settings.dt_min if settings.dt_min is not None else 1.0e-10 * h0
    rparams[S.R_DTMAX] = settings.dt_max if settings.dt_max is not None else 1.0e10 * h0
    iparams[S.I_RK54] = int(settings.scheme == "RUNGE_KUTTA_54")
    iparams[S.I_CAP] = driver_adaptive(settings, h0)
    rparams = np.concatenate([rparams, archive_instants(settings, problem.t0,
                                                        settings.t_end)])
    return SchemeConstants(np.zeros((0, problem.n_modes)), np.zeros((0, 0, 0)), rparams,
                           iparams)


def driver_adaptive(settings: SchemeSettings, h0: float) -> int:
    """The 2015 driver's "adaptive scheme" flag (dialect_modern.md C4): it keeps the
    scheme's proposal after a step cut at an archive instant. Its own defaults (1e-6·h0,
    1e6·h0), not the integrators'."""
    mini = settings.dt_min if settings.dt_min is not None else 1.0e-6 * h0
    maxi = settings.dt_max if settings.dt_max is not None else 1.0e6 * h0
    return int(abs(maxi / mini - 1.0) > 100.0 * EPS)


def archive_instants(settings: SchemeSettings, t0: float, t_end: float) -> np.ndarray:
    """The 2015 driver's archive instants (dialect_modern.md §2.3), appended to rparams at
    R_INSTANTS: those of ARCHIVAGE other than t0, then INST_FIN unless it is the last."""
    wanted = [float(t) for t in settings.extra.get("instants", ())
              if abs(float(t) - t0) > EPS]
    if not wanted or abs(wanted[-1] - t_end) > EPS:
        wanted.append(t_end)
    instants = np.asarray(wanted, dtype=np.float64)
    if np.any(np.diff(instants) <= 0.0) or instants[0] < t0 - EPS \
            or instants[-1] > t_end + EPS:
        raise ProblemError("the archive instants must increase and lie in the computed "
                           "interval")
    return instants
