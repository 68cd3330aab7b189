"""Time data of the modal transient for ``ressort.commands.dynamics`` (DYNA_TRAN_MODAL,
DYNA_VIBRA): INCREMENT, the step checks, the scheme keywords, the restart from a
previous transient (schemes.md §1.3, §1.4, §1.7, §6). Not a command family of its
own: no command is implemented here.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ressort.base.concepts import GeneralizedMatrix
from ressort.commands.context import RunContext
from ressort.numerics.problem import TransientProblem
from ressort.numerics.schemes.setup import SchemeSettings
from ressort.numerics.timestep import (
    STEP_FRACTION,
    admissible_step,
    limit_period,
)

ADAPTIVE_SCHEMES = ("ADAPT_ORDRE2", "ADAPT_ORDRE1", "RUNGE_KUTTA_54", "RUNGE_KUTTA_32")
MAX_STEPS = 1e12  # far beyond any real run; keeps step counts exact integers


def first(args: dict[str, Any], factor: str) -> dict[str, Any]:
    occurrences = args.get(factor) or [{}]
    return occurrences[0]


def as_storage(values: np.ndarray, diagonal: bool) -> np.ndarray:
    values = np.asarray(values, dtype=np.float64)
    if diagonal:
        return np.ascontiguousarray(np.diag(values) if values.ndim == 2 else values)
    return np.ascontiguousarray(values if values.ndim == 2 else np.diag(values))


def reduced_damping(args: dict[str, Any], n: int, ctx: RunContext | None) -> np.ndarray | None:
    """ξ per mode from AMOR_MODAL (the last value repeated, extra values dropped), or
    None without modal damping. ``ctx`` None: no messages (second reading)."""
    modal = args.get("AMOR_MODAL") or []
    if not modal or args.get("MATR_AMOR") is not None:
        return None
    occurrence = modal[0]
    if "LIST_AMOR" in occurrence:
        ratios = np.asarray(occurrence["LIST_AMOR"].values, dtype=np.float64)
    else:
        ratios = np.atleast_1d(np.asarray(occurrence.get("AMOR_REDUIT", ()), dtype=np.float64))
    if len(ratios) == 0:
        return None
    if len(ratios) < n:
        if ctx is not None:
            ctx.info(f"{len(ratios)} damping ratios for {n} modes: the last one, "
                     f"{float(ratios[-1])!r}, is used for the remaining modes")
        ratios = np.concatenate([ratios, np.full(n - len(ratios), ratios[-1])])
    elif len(ratios) > n:
        if ctx is not None:
            ctx.warn("W-DYNA-AMOR", f"{len(ratios)} damping ratios for {n} modes: the extra "
                     "values are ignored", path=f"{ctx.current_command} / AMOR_MODAL")
        ratios = ratios[:n]
    return ratios


def time_grid(increment: dict[str, Any], args: dict[str, Any],
               ctx: RunContext) -> tuple[float, float, float]:
    path = f"{ctx.current_command} / INCREMENT"
    if "LIST_INST" in increment:
        instants = np.asarray(increment["LIST_INST"].values, dtype=np.float64)
        steps = np.diff(instants)
        if len(steps) == 0 or np.ptp(steps) > 1e-9 * abs(steps[0]):
            ctx.error("E-NOT-SUPPORTED", "INCREMENT / LIST_INST must be a uniform list of "
                      "instants (the fixed-step schemes use one constant step)",
                      hint="use PAS with INST_FIN, or a list of equal steps", path=path)
        t0 = float(increment.get("INST_INIT", instants[0]))
        t_end = float(instants[-1])
        # mdptem (schemes.md §1.4): NUME_FIN, when smaller than the number of values,
        # names the last instant (counted from 0); otherwise INST_FIN does
        nume_fin = increment.get("NUME_FIN")
        if nume_fin is not None and 0 <= int(nume_fin) < len(instants):
            t_end = float(instants[int(nume_fin)])
        elif "INST_FIN" in increment:
            t_end = float(increment["INST_FIN"])
        return t0, float(steps[0]), t_end
    if "PAS" not in increment:
        ctx.error("E-CATALOG-MISSING", "the time step PAS is required", path=path)
    t0 = float(increment.get("INST_INIT", 0.0))
    dt = float(increment["PAS"])
    if "INST_FIN" not in increment:
        ctx.error("E-CATALOG-MISSING", "INST_FIN is required", path=path)
    t_end = float(increment["INST_FIN"])
    if not all(math.isfinite(x) for x in (t0, dt, t_end)) or dt <= 0.0 or t_end <= t0:
        ctx.error("E-DYNA-TIME", f"need finite values with PAS > 0 and INST_FIN > INST_INIT "
                  f"(PAS={dt!r}, INST_INIT={t0!r}, INST_FIN={t_end!r})", path=path)
    if (t_end - t0) / dt > MAX_STEPS:
        ctx.error("E-DYNA-TIME", f"{(t_end - t0) / dt:.3g} time steps requested; at most "
                  f"{MAX_STEPS:.0e} are allowed", hint="check PAS and INST_FIN", path=path)
    return t0, dt, t_end


def restart(state: dict[str, Any], n: int,
             ctx: RunContext) -> tuple[float, np.ndarray, np.ndarray] | None:
    """ETAT_INIT / RESULTAT (schemes.md §1.4, §1.7): the instant, q and v of a previous
    transient — at NUME_ORDRE, at INST_INIT (matched within PRECISION / CRITERE, no
    interpolation) or at its last archived instant. Its acceleration is not reused.
    The reference's mdinit takes the last instant even with NUME_ORDRE (while its time
    grid starts at NUME_ORDRE's instant); Ressort takes NUME_ORDRE's state and instant."""
    previous = state.get("RESULTAT")
    if previous is None:
        return None
    path = f"{ctx.current_command} / ETAT_INIT / RESULTAT"
    if previous.basis.n_modes != n:
        ctx.error("E-DYNA-SHAPE", f"the initial transient has {previous.basis.n_modes} modes, "
                  f"the basis {n}", path=path)
    instants = np.asarray(previous.instants, dtype=np.float64)
    if len(instants) == 0:
        ctx.error("E-DYNA-ARCHIVE", "the initial transient holds no archived instant",
                  path=path)
    row = len(instants) - 1
    if "NUME_ORDRE" in state:
        orders = np.asarray(previous.column("ORDRE"), dtype=np.int64)
        found = np.flatnonzero(orders == int(state["NUME_ORDRE"]))
        if len(found) == 0:
            ctx.error("E-DYNA-ARCHIVE", f"order number {int(state['NUME_ORDRE'])} was not "
                      "archived in the initial transient",
                      path=f"{ctx.current_command} / ETAT_INIT / NUME_ORDRE")
        row = int(found[0])
    elif "INST_INIT" in state:
        wanted = float(state["INST_INIT"])
        precision = float(state.get("PRECISION", 1.0e-6))
        relative = state.get("CRITERE", "RELATIF") == "RELATIF"
        tolerance = precision * abs(wanted) if relative and wanted != 0.0 else precision
        found = np.flatnonzero(np.abs(instants - wanted) <= tolerance)
        if len(found) != 1:
            ctx.error("E-DYNA-ARCHIVE", f"{len(found)} archived instants of the initial "
                      f"transient match INST_INIT = {wanted!r} within {tolerance:.3g}",
                      hint="exactly one must match: adjust PRECISION / CRITERE",
                      path=f"{ctx.current_command} / ETAT_INIT / INST_INIT")
        row = int(found[0])
    rows = np.array([row])
    return (float(instants[row]), np.asarray(previous.rows("DEPL", rows), float)[0].copy(),
            np.asarray(previous.rows("VITE", rows), float)[0].copy())


# the keyword a generalized model's transient adds to its arguments: the pulsations of
# the sub-structures' dynamic modes, the only ones that limit its step (substructuring.md
# §10.3); absent, the step is limited by diag(K)/diag(M) and the chocs
GENERALIZED_PULSATIONS = "_PULSATIONS"


def _step_limit(problem: TransientProblem, args: dict[str, Any],
                scheme: str) -> tuple[float, float]:
    """(T_s, admissible step) of the problem, or of a generalized model's pulsations."""
    pulsations = args.get(GENERALIZED_PULSATIONS)
    if pulsations is None:
        return admissible_step(problem, scheme=scheme)
    omega = np.asarray(pulsations, dtype=np.float64)
    period = limit_period(omega ** 2, np.ones_like(omega), [])
    return period, period / STEP_FRACTION.get(scheme.upper(), 20.0)


def check_time_step(problem: TransientProblem, args: dict[str, Any], ctx: RunContext,
                     scheme: str = "EULER") -> None:
    """VERI_PAS (fluid_film.md §6b, schemes.md §1.4): PAS above T_s/20 (EULER) or T_s/10
    (DEVOGE, NEWMARK) is an error, or a warning with 'NON'; NEWMARK and the adaptive
    schemes only warn, whatever VERI_PAS says."""
    limit_period, admissible = _step_limit(problem, args, scheme)
    if not math.isfinite(admissible) or problem.dt <= admissible:
        return
    increment = first(args, "INCREMENT")
    fraction = "T_s/10" if scheme in ("NEWMARK", "DEVOGE") else "T_s/20"
    message = (f"the time step PAS = {problem.dt:.6g} s is larger than the admissible step "
               f"{admissible:.6g} s ({fraction}, T_s = {limit_period:.6g} s)")
    path = f"{ctx.current_command} / INCREMENT / PAS"
    if scheme.startswith("RUNGE_KUTTA"):
        return  # RUNGE_KUTTA starts from PAS whatever the limit (schemes.md §1.4.4)
    if scheme == "NEWMARK" or scheme in ADAPTIVE_SCHEMES:
        ctx.warn("W-DYNA-PAS", message + f"; {scheme} keeps it (precision at risk)",
                 path=path)
        return
    if increment.get("VERI_PAS", "OUI") == "OUI":
        ctx.error("E-DYNA-PAS", message, hint=f"use PAS <= {admissible:.6g}, or "
                  "VERI_PAS='NON' to keep your step (at your own risk)", path=path)
    ctx.warn("W-DYNA-PAS", message + "; kept because VERI_PAS='NON'", path=path)


def scheme_settings(scheme: str, problem: TransientProblem, args: dict[str, Any],
                     ctx: RunContext) -> SchemeSettings:
    """SCHEMA_TEMPS and INCREMENT of a scheme other than EULER (schemes.md §1.4, §6)."""
    command = ctx.current_command
    schema = first(args, "SCHEMA_TEMPS")
    increment = first(args, "INCREMENT")
    archive = first(args, "ARCHIVAGE")
    if scheme in ADAPTIVE_SCHEMES and "PAS" not in increment:
        ctx.error("E-SCHEME-PAS", f"{scheme} needs INCREMENT / PAS (its initial step)",
                  hint="give PAS and INST_FIN, or use NEWMARK / EULER with LIST_INST",
                  path=f"{command} / INCREMENT")
    period = _step_limit(problem, args, scheme)[0]
    limit20 = period / 20.0
    dt_max = increment.get("PAS_MAXI")
    path_maxi = f"{command} / INCREMENT / PAS_MAXI"
    if scheme in ADAPTIVE_SCHEMES and dt_max is not None:
        dt_max = float(dt_max)
        if dt_max < problem.dt:
            ctx.error("E-DYNA-PAS-MAXI", f"PAS_MAXI = {dt_max:.6g} s is smaller than PAS = "
                      f"{problem.dt:.6g} s", hint="give PAS <= PAS_MAXI", path=path_maxi)
        if math.isfinite(limit20) and dt_max > limit20:
            ctx.warn("W-DYNA-PAS-MAXI", f"PAS_MAXI = {dt_max:.6g} s is larger than T_s/20 = "
                     f"{limit20:.6g} s (T_s = {period:.6g} s): precision at risk",
                     path=path_maxi)
    elif scheme not in ADAPTIVE_SCHEMES:
        dt_max = None
    elif scheme.startswith("ADAPT") and not math.isfinite(limit20):
        ctx.warn("W-DYNA-PAS-MAXI", "no non-zero frequency limits the step (T_s is "
                 "infinite): PAS_MAXI and the archive interval default to 5e8 s, so only "
                 "the initial and the final states are archived",
                 hint="give INCREMENT / PAS_MAXI", path=f"{command} / INCREMENT")
    dt_min = increment.get("PAS_MINI") if scheme in ADAPTIVE_SCHEMES else None
    beta = float(schema.get("BETA", 0.25))
    if scheme == "NEWMARK" and beta == 0.0:
        ctx.error("E-SCHEME-NEWMARK-BETA", "NEWMARK needs BETA != 0 (its implicit form "
                  "divides by BETA)", hint="use BETA=0.25 (average acceleration), or the "
                  "explicit EULER or DEVOGE scheme", path=f"{command} / SCHEMA_TEMPS / BETA")
    gamma = float(schema.get("GAMMA", 0.5))
    if scheme == "NEWMARK" and (gamma < 0.5 - 1.0e-8 or
                                beta < 0.25 * (0.5 + gamma) * (0.5 * gamma) - 1.0e-8):
        # the reference's test, its bound written as printed there (schemes.md §2.1)
        ctx.info(f"NEWMARK with BETA = {beta!r}, GAMMA = {gamma!r} is only conditionally "
                 "stable", code="I-DYNA-NEWMARK")
    mass: GeneralizedMatrix = args["MATR_MASS"]
    damping = args.get("MATR_AMOR")
    check_time_step(problem, args, ctx, scheme)
    n = problem.n_modes
    return SchemeSettings(
        scheme=scheme,
        t_end=problem.t0 + problem.n_steps * problem.dt if scheme in ("NEWMARK", "DEVOGE")
        else time_grid(increment, args, ctx)[2],
        diagonal_mass=mass.storage == "DIAG" or scheme == "DEVOGE",
        reduced_damping=reduced_damping(args, n, None),
        damping_matrix=None if damping is None else as_storage(damping.values, False),
        beta=beta, gamma=gamma,
        tolerance=float(schema.get("TOLERANCE", 1.0e-3)),
        dt_max=dt_max, dt_min=None if dt_min is None else float(dt_min),
        coef_mult=float(increment.get("COEF_MULT_PAS", 1.1)),
        coef_divi=float(increment.get("COEF_DIVI_PAS", 1.3333334)),
        pas_limi_rela=float(increment.get("PAS_LIMI_RELA", 1.0e-6)),
        points_per_period=int(increment.get("NB_POIN_PERIODE", 50)),
        max_reductions=int(increment.get("NMAX_ITER_PAS", 16)),
        vite_min=str(increment.get("VITE_MIN", "NORM")),
        pas_arch=int(archive.get("PAS_ARCH", 1)),
        limit_period=period)


def warn_archive_ignored(scheme: str, args: dict[str, Any], ctx: RunContext) -> None:
    """RUNGE_KUTTA stores every accepted step; ADAPT archives on its own grid: the
    reference ignores ARCHIVAGE instants (and PAS_ARCH for RUNGE_KUTTA)."""
    archive = first(args, "ARCHIVAGE")
    given = [k for k in ("LIST_INST", "INST", "PAS_ARCH") if k in archive
             and (k != "PAS_ARCH" or scheme.startswith("RUNGE_KUTTA"))]
    if given:
        ctx.warn("W-DYNA-ARCHIVE-IGNORED", f"ARCHIVAGE / {given[0]} is ignored by {scheme}: "
                 + ("every accepted step is stored" if scheme.startswith("RUNGE_KUTTA")
                    else "it archives every PAS_MAXI·PAS_ARCH"),
                 hint="use REST_GENE_PHYS(INTERPOL='LIN') to read chosen instants",
                 path=f"{ctx.current_command} / ARCHIVAGE / {given[0]}")
