"""VITESSE_VARIABLE='OUI' in a GENE transient: the rotor's gyroscopic terms at a varying speed.

Reference semantics kept (seismic_phys_harm.md §4.3, §1.9 (d)):

- VITESSE_VARIABLE='OUI' takes MATR_GYRO (the generalized G), VITE_ROTA (Ω(t), a function or
  a formula of INST), MATR_RIGY (K_G, optional: zero without it) and ACCE_ROTA (Ω̇(t)). NEWMARK
  then integrates with C̃ = C + Ω(t)G and K̃ = K + Ω̇(t)K_G, Ω and Ω̇ at the START of each
  step (sdll144a settles it; the spec reads the end: numerics/schemes/rotor.py); the initial
  acceleration uses the plain C and K.
- The terms act only with MATR_AMOR and a full (PLEIN) generalized mass. With AMOR_MODAL, or a
  diagonal mass, the reference ignores VITESSE_VARIABLE silently; Ressort does the same and
  says so (W-ROTOR-IGNORED).
- The reference evaluates ACCE_ROTA unconditionally in that branch: without it, it fails;
  here E-ROTOR-ACCE.
- Decision: the other schemes (EULER, RUNGE_KUTTA_*, which the reference lets build C̃ and K̃
  without this document saying how they use them, and DEVOGE, ADAPT_*) are refused with
  E-ROTOR-SCHEME rather than integrated on a guess.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import Function, GeneralizedMatrix
from ressort.commands.context import RunContext
from ressort.functions.evaluate import evaluate_function
from ressort.numerics.problem import TransientProblem
from ressort.numerics.schemes.setup import RotorSpeeds, SchemeSettings


def attach(args: dict[str, Any], problem: TransientProblem, settings: SchemeSettings | None,
           scheme: str, ctx: RunContext) -> None:
    """Put the rotor's data into ``settings.extra['rotor']`` when it acts (module doc)."""
    if args.get("VITESSE_VARIABLE", "NON") != "OUI":
        return
    command = ctx.current_command
    if args.get("MATR_AMOR") is None:
        ctx.warn("W-ROTOR-IGNORED", "VITESSE_VARIABLE='OUI' without MATR_AMOR: the gyroscopic "
                 "terms are ignored (modal damping), as the reference does",
                 path=f"{command} / VITESSE_VARIABLE",
                 hint="give MATR_AMOR (a full generalized damping) for the rotor terms to act")
        return
    if scheme != "NEWMARK" or settings is None:
        ctx.error("E-ROTOR-SCHEME", f"VITESSE_VARIABLE='OUI' is integrated by NEWMARK only, "
                  f"not {scheme}", path=f"{command} / SCHEMA_TEMPS / SCHEMA",
                  hint="SCHEMA_TEMPS=_F(SCHEMA='NEWMARK')")
    if settings.diagonal_mass:
        ctx.warn("W-ROTOR-IGNORED", "VITESSE_VARIABLE='OUI' on a diagonal generalized mass: "
                 "the gyroscopic terms are ignored, as the reference does",
                 path=f"{command} / VITESSE_VARIABLE",
                 hint="project the matrices with PROJ_BASE(STOCKAGE='PLEIN')")
        return
    if args.get("ACCE_ROTA") is None:
        ctx.error("E-ROTOR-ACCE", "VITESSE_VARIABLE='OUI' with NEWMARK needs ACCE_ROTA (the "
                  "reference evaluates it at every step)", path=f"{command} / ACCE_ROTA",
                  hint="give ACCE_ROTA, the derivative of VITE_ROTA (a FORMULE of INST)")
    n = problem.n_modes
    gyro = _matrix(args, "MATR_GYRO", n, ctx)
    rigy = _matrix(args, "MATR_RIGY", n, ctx) if args.get("MATR_RIGY") is not None \
        else np.zeros((n, n))
    instants = step_instants(problem)
    speeds = np.stack([_values(args["VITE_ROTA"], instants, "VITE_ROTA", ctx),
                       _values(args["ACCE_ROTA"], instants, "ACCE_ROTA", ctx)], axis=1)
    settings.extra["rotor"] = RotorSpeeds(gyro=gyro, rigy=rigy, speeds=speeds)


def step_instants(problem: TransientProblem) -> np.ndarray:
    """t0, then the end of each NEWMARK step as its kernel computes it: (t0 + h) + n·h."""
    start = problem.t0 + problem.dt
    return np.concatenate([[problem.t0], start + np.arange(problem.n_steps) * problem.dt])


def _matrix(args: dict[str, Any], keyword: str, n: int, ctx: RunContext) -> np.ndarray:
    matrix: GeneralizedMatrix = args[keyword]
    values = np.asarray(matrix.values, dtype=np.float64)
    if values.ndim == 1:
        values = np.diag(values)
    if values.shape != (n, n) or matrix.basis is not args["MATR_MASS"].basis:
        ctx.error("E-DYNA-SHAPE", f"{keyword} is not on the modal basis of MATR_MASS "
                  f"({values.shape[0]} modes, the basis {n})",
                  path=f"{ctx.current_command} / {keyword}",
                  hint="project it with the same PROJ_BASE / NUME_DDL_GENE")
    return np.ascontiguousarray(values)


def _values(function: Any, instants: np.ndarray, keyword: str, ctx: RunContext) -> np.ndarray:
    """The function (or FORMULE of INST) at each instant, exactly there."""
    path = f"{ctx.current_command} / {keyword}"
    if isinstance(function, Function):
        try:
            return np.asarray(evaluate_function(function, instants), dtype=np.float64)
        except ValueError as problem:
            ctx.error("E-ROTOR-FUNCTION", f"{keyword}: {problem}", path=path,
                      hint="the function must cover the whole time interval")
    parameters = tuple(getattr(function, "parameters", ()))
    if parameters != ("INST",):
        ctx.error("E-ROTOR-FUNCTION", f"{keyword} must be a function of INST, not of "
                  f"{parameters}", path=path)
    out = np.empty(instants.size)
    for i, t in enumerate(instants.tolist()):
        out[i] = float(function(t))
    if not np.all(np.isfinite(out)):
        ctx.error("E-ROTOR-FUNCTION", f"{keyword} is not finite on the time interval",
                  path=path)
    return out
