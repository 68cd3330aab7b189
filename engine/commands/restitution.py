"""REST_GENE_PHYS: modal transient → physical fields u = Φ q.

The requested instants come from LIST_INST / INST (interpolated linearly between the
archived instants with INTERPOL='LIN', or matched among them with INTERPOL='NON'
within PRECISION/CRITERE), NUME_ORDRE (the order numbers of the transient, i.e. its
stored ORDRE column: the step number of each archived instant, as the reference code
numbers them) or TOUT_INST / TOUT_ORDRE (every archived instant). Order numbers of
the result are 1..n in the requested order. Only the rows needed are read from the
store. The older REST_BASE_PHYS arrives here as REST_GENE_PHYS through the dialect
rule ``rest-base-phys``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from engine.commands import implements
from engine.concepts import GeneralizedTransient, ModalBasis, PhysicalTransient
from engine.runtime import RunContext


@implements("REST_GENE_PHYS")
def rest_gene_phys(args: dict[str, Any], ctx: RunContext) -> PhysicalTransient:
    result: GeneralizedTransient = args["RESU_GENE"]
    basis: ModalBasis = args.get("MODE_MECA") or result.basis
    if basis.n_modes != result.basis.n_modes:
        ctx.error("E-REST-BASIS", f"MODE_MECA has {basis.n_modes} modes, the transient "
                  f"{result.basis.n_modes}", path=f"{ctx.current_command} / MODE_MECA")
    fields = args.get("NOM_CHAM", ("DEPL", "VITE", "ACCE"))  # absent with TOUT_CHAM='OUI'
    fields = (fields,) if isinstance(fields, str) else tuple(fields)
    archived = np.asarray(result.instants, dtype=np.float64)
    if len(archived) == 0:
        ctx.error("E-REST-EMPTY", f"the transient {result.name} holds no archived instant")
    outside: list[float] = []
    instants, lower, weight = _requested(args, result, archived, ctx, outside)
    needed = np.unique(np.concatenate([lower, np.minimum(lower + 1, len(archived) - 1)]))
    restored: dict[str, np.ndarray] = {}
    for name in fields:
        rows = result.rows(name, needed)
        position = {int(index): k for k, index in enumerate(needed)}
        below = rows[[position[int(i)] for i in lower]]
        above = rows[[position[int(min(i + 1, len(archived) - 1))] for i in lower]]
        generalized = below + weight[:, None] * (above - below)
        restored[name] = generalized @ basis.shapes.T
    return PhysicalTransient(numbering=basis.numbering, instants=instants, fields=restored,
                             outside=tuple(outside))


def _requested(args: dict[str, Any], result: GeneralizedTransient, archived: np.ndarray,
               ctx: RunContext, outside: list[float]
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Requested instants, index of the archived instant at or below each, and weights."""
    command = ctx.current_command
    count = len(archived)
    if "NUME_ORDRE" in args:
        stored = np.asarray(result.column("ORDRE"), dtype=np.int64)
        row_of = {int(order): row for row, order in enumerate(stored)}
        rows = []
        for order in np.atleast_1d(np.asarray(args["NUME_ORDRE"], dtype=np.int64)):
            if int(order) not in row_of:
                ctx.error("E-REST-ORDRE", f"order number {int(order)} was not archived",
                          hint=f"the archived order numbers are {_sample(stored)}",
                          path=f"{command} / NUME_ORDRE")
            rows.append(row_of[int(order)])
        lower = np.asarray(rows, dtype=np.int64)
        return archived[lower], lower, np.zeros(len(lower))
    if "LIST_INST" in args:
        keyword = "LIST_INST"
        wanted = np.asarray(args["LIST_INST"].values, dtype=np.float64)
    elif "INST" in args:
        keyword = "INST"
        wanted = np.atleast_1d(np.asarray(args["INST"], dtype=np.float64))
    else:  # TOUT_INST / TOUT_ORDRE
        return archived.copy(), np.arange(count), np.zeros(count)
    path = f"{command} / {keyword}"
    if args.get("INTERPOL", "NON") == "LIN":
        return _interpolation_points(wanted, archived, ctx, path, outside)
    return _matching_points(wanted, archived, args, ctx, path, outside)


def _outside_interval(wanted: np.ndarray, archived: np.ndarray, ctx: RunContext, path: str,
                      outside: list[float], tolerance: np.ndarray) -> np.ndarray:
    """Mask of the instants outside the computed interval, with W-REST-INST-OUTSIDE.

    The reference code's interpolation returned an error flag there that its caller
    ignored, and restored the nearest end of the interval; real decks ask for instants
    a little past the end of their transient. Ressort does the same, with a warning;
    TEST_RESU refuses to test such an instant (the reference never tested one).
    """
    first, last = float(archived[0]), float(archived[-1])
    mask = (wanted < first - tolerance) | (wanted > last + tolerance)
    if mask.any():
        shown = ", ".join(repr(float(t)) for t in wanted[mask][:5])
        more = f" and {int(mask.sum()) - 5} more" if mask.sum() > 5 else ""
        ctx.warn("W-REST-INST-OUTSIDE", f"instant(s) {shown}{more} outside the computed "
                 f"interval [{first!r}, {last!r}]: the fields of the nearest end are restored "
                 "there, as the reference code did", path=path,
                 hint="TEST_RESU cannot test these instants; compute the transient up to "
                      "the last instant wanted")
        outside.extend(float(t) for t in wanted[mask])
    return mask


def _sample(values: np.ndarray) -> str:
    shown = ", ".join(str(int(v)) for v in values[:4])
    return f"{shown}, …, {int(values[-1])}" if len(values) > 5 else \
        ", ".join(str(int(v)) for v in values)


def _interpolation_points(wanted: np.ndarray, archived: np.ndarray, ctx: RunContext,
                          path: str, outside: list[float]
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    tolerance = 1e-12 * np.maximum(np.abs(archived[0]), np.abs(archived[-1]))
    _outside_interval(wanted, archived, ctx, path, outside, np.full(len(wanted), tolerance))
    lower = np.clip(np.searchsorted(archived, wanted, side="right") - 1, 0, len(archived) - 1)
    upper = np.minimum(lower + 1, len(archived) - 1)
    span = archived[upper] - archived[lower]
    with np.errstate(invalid="ignore", divide="ignore"):
        weight = np.where(span > 0, (wanted - archived[lower]) / span, 0.0)
    return wanted, lower, np.clip(weight, 0.0, 1.0)


def _matching_points(wanted: np.ndarray, archived: np.ndarray, args: dict[str, Any],
                     ctx: RunContext, path: str, outside: list[float]
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    precision = float(args.get("PRECISION", 1.0e-6))
    relative = args.get("CRITERE", "RELATIF") == "RELATIF"
    tolerances = np.where(relative & (wanted != 0.0), precision * np.abs(wanted), precision)
    beyond = _outside_interval(wanted, archived, ctx, path, outside, tolerances)
    lower = np.empty(len(wanted), dtype=np.int64)
    for k, t in enumerate(wanted):
        tolerance = tolerances[k]
        nearest = int(np.argmin(np.abs(archived - t)))
        if beyond[k]:
            lower[k] = nearest  # the nearest end of the interval
            continue
        if abs(archived[nearest] - t) > tolerance:
            inside = archived[0] <= t <= archived[-1]
            ctx.error("E-REST-INST", f"instant {float(t)!r} was not archived (nearest "
                      f"{float(archived[nearest])!r})",
                      hint="use INTERPOL='LIN' to interpolate between archived instants, "
                           "or widen PRECISION" if inside else
                           f"the transient covers [{float(archived[0])!r}, "
                           f"{float(archived[-1])!r}]", path=path)
        lower[k] = nearest
    instants = archived[lower]
    instants[beyond] = wanted[beyond]  # labelled with the instant asked for
    return instants, lower, np.zeros(len(wanted))
