"""Statistics of the chocs of a transient (POST_DYNA_MODA_T, shared/spec/postpro.md §7).

Three algorithms, each a function of the archived instants and one choc's signals, each
returning the table rows of that choc (dicts: only the cells the reference fills):

- ``usure_constant_step`` (§7.2): block statistics on samples, choc counting with the
  DUREE_REPOS look-ahead, Archard wear power;
- ``usure_variable_step`` (§7.3): the same rows from trapezoidal time integrals;
- ``impacts`` (§7.4): one row per completed impact, a GLOBAL row, NB_CLASSE histogram rows.

The reference's quirks are kept on purpose, because they decide the printed numbers
(§15 item 5): ``int()`` truncation of window indices and of NB_CHOC_S / %_T_CHOC,
integer division for NB_REBON_CHOC, T_CHOC_MINI always 0, tangential MAXI ≥ 0 and
MINI ≤ 0, durations of the constant-step counting read from the global instants at
block-local indices, the variable-step MOYEN_T_CHOC = MOYEN_T_TOTAL / T_c and
RMS_T_CHOC = sqrt(RMS_T_TOTAL / T_c), the impulse's end weights T_1/2 and T_np/2 in
absolute time, and the IMPACT window that reads the first n_p samples from offset i_0.
Indices below are 0-based; the spec's 1-based formulas are evaluated as written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass
class Settings:
    start: float  # INST_INIT, already clipped to the archive
    stop: float  # INST_FIN, likewise
    blocks: int = 1  # NB_BLOC
    threshold: float = 0.0  # SEUIL_FORCE
    rest: float = 0.0  # DUREE_REPOS
    classes: int = 10  # NB_CLASSE


@dataclass
class ChocSignals:
    """One choc's signals at every archived instant."""

    fn: np.ndarray
    ft1: np.ndarray
    ft2: np.ndarray
    vn: np.ndarray
    vt1: np.ndarray
    vt2: np.ndarray
    position: np.ndarray  # (n, 3) local coordinates of NOEUD_1
    stick: np.ndarray  # 1.0 while sticking


CALCULS = ("DEPL_X", "DEPL_Y", "DEPL_Z", "DEPL_RADIAL", "DEPL_ANGULAIRE", "FORCE_NORMALE",
           "FORCE_TANG_1", "FORCE_TANG_2", "STAT_CHOC", "PUIS_USURE")


def _nint(x: float) -> int:
    """Fortran NINT: nearest integer, halves away from zero."""
    return int(math.floor(abs(x) + 0.5)) * (1 if x >= 0 else -1)


class WindowError(ValueError):
    """The analysed window holds too few samples (for its NB_BLOC blocks)."""


def _blocks(first: int, count: int, blocks: int) -> tuple[int, list[slice]]:
    """(samples per block, 0-based slices) of ``count`` samples from ``first``."""
    blocks = blocks if blocks > 0 else 1
    per_block = count // blocks
    if per_block < 2:
        raise WindowError(f"the window holds {count} archived sample(s): {blocks} block(s) "
                          "need at least 2 samples each")
    return per_block, [slice(first + b * per_block, first + (b + 1) * per_block)
                       for b in range(blocks)]


def _signals(s: ChocSignals) -> dict[str, np.ndarray]:
    dy, dz = s.position[:, 1], s.position[:, 2]
    angle = np.where((dy == 0.0) & (dz == 0.0), 0.0, np.degrees(np.arctan2(dz, dy)))
    return {"DEPL_X": s.position[:, 0], "DEPL_Y": dy, "DEPL_Z": dz,
            "DEPL_RADIAL": np.sqrt(dy * dy + dz * dz), "DEPL_ANGULAIRE": angle,
            "FORCE_TANG_1": s.ft1, "FORCE_TANG_2": s.ft2}


def wear_power(t: np.ndarray, s: ChocSignals, block: slice) -> float:
    """P_b: Archard power of one block, intervals whose left sample slides (§7.2)."""
    fn, tb = s.fn[block], t[block]
    vt = np.sqrt(s.vt1[block] ** 2 + s.vt2[block] ** 2)
    if tb.size < 2:
        return 0.0
    power = np.abs(fn * vt)
    sliding = s.stick[block][:-1] == 0.0
    terms = (power[1:] + power[:-1]) * np.diff(tb) / 2.0
    return float(terms[sliding].sum() / (tb[-1] - tb[0]))


# ----------------------------------------------------------------------------- §7.2


def _constant_window(t: np.ndarray, settings: Settings) -> tuple[float, int, int]:
    n = t.size
    dt = (t[n - 3] - t[0]) / (n - 3) if n >= 4 else t[1] - t[0]
    i0 = int((settings.start - t[0]) / dt) + 1
    i1 = min(int((settings.stop - t[0]) / dt) + 1, n)
    return float(dt), i0, i1


def _next_above(above: np.ndarray) -> np.ndarray:
    """For each sample, the index of the next sample above the threshold (after it),
    ``NEVER`` when there is none: the look-aheads in O(1)."""
    n = above.size
    positions = np.where(above, np.arange(n, dtype=np.int64), NEVER)
    following = np.minimum.accumulate(positions[::-1])[::-1]  # first above at or after i
    return np.append(following[1:], NEVER)


NEVER = 2 ** 62  # "no later sample above the threshold"


def _count_chocs(fn: np.ndarray, t: np.ndarray, first: int, n_v: int, threshold: float,
                 n_r: int) -> tuple[int, float, float, int, float]:
    """compt (§7.2) on one block: (chocs, choc time, longest, rebounds, rebound time)."""
    total = fn.size
    above = np.abs(fn) > threshold
    after = _next_above(above).tolist()
    flags = above.tolist()
    times = t.tolist()
    chocs = rebounds = 0
    choc_time = longest = rebound_time = 0.0
    choc_open = rebound_open = False
    choc_start = rebound_start = 0
    for i in range(1, n_v + 1):  # block-local 1-based index; global sample first + i - 1
        g = first + i - 1
        if g < total and flags[g]:
            if not choc_open:
                choc_start, choc_open = i, True
            if not rebound_open:
                rebound_start, rebound_open = i, True
            continue
        if rebound_open:
            rebounds += 1
            rebound_time += times[i - 1] - times[rebound_start - 1]
        last = min(i + n_r, total)
        finished = True
        if last > i + 1 and g < total:
            # some block-local j in i+1 .. last above: global first + j - 1
            finished = after[g] > first + last - 1
        if finished and choc_open:
            chocs += 1
            duration = times[i - 1] - times[choc_start - 1]
            choc_time += duration
            longest = max(longest, duration)
            choc_open = False
        rebound_open = False
    return chocs, float(choc_time), float(longest), rebounds, float(rebound_time)


def usure_constant_step(t: np.ndarray, s: ChocSignals, settings: Settings
                        ) -> list[dict[str, Any]]:
    """The ten rows of one choc, constant-step statistics (§7.2)."""
    dt, i0, i1 = _constant_window(t, settings)
    n_p = i1 - i0 + 1
    n_v, blocks = _blocks(i0 - 1, n_p, settings.blocks)
    count = len(blocks)
    t_acq = dt * count * n_v
    rows: list[dict[str, Any]] = []
    for name, signal in _signals(s).items():
        parts = [signal[b] for b in blocks]
        means = [p.mean() for p in parts]
        row = {"CALCUL": name,
               "MOYEN": float(np.mean(means)),
               "ECART_TYPE": float(math.sqrt(np.mean([((p - m) ** 2).mean()
                                                      for p, m in zip(parts, means,
                                                                      strict=True)]))),
               "RMS": float(math.sqrt(np.mean([(p * p).mean() for p in parts]))),
               "MAXI": float(max(p.max() for p in parts)),
               "MINI": float(min(p.min() for p in parts))}
        if name.startswith("FORCE_TANG"):
            row["MAXI"] = max(0.0, row["MAXI"])
            row["MINI"] = min(0.0, row["MINI"])
        rows.append(row)
    threshold = settings.threshold
    mt, mc, rt, rc, fmax = [], [], [], [], []
    for b in blocks:
        fn = s.fn[b]
        inside = np.abs(fn) > threshold
        n_c = int(inside.sum())
        total, squares = float(fn[inside].sum()), float((fn[inside] ** 2).sum())
        mt.append(total / n_v)
        mc.append(total / n_c if n_c else 0.0)
        rt.append(math.sqrt(squares / n_v))
        rc.append(math.sqrt(squares / n_c) if n_c else 0.0)
        fmax.append(float(fn[inside].max()) if n_c else 0.0)
    rows.insert(5, {"CALCUL": "FORCE_NORMALE", "MOYEN_T_TOTAL": float(np.mean(mt)),
                    "MOYEN_T_CHOC": float(np.mean(mc)),
                    "RMS_T_TOTAL": math.sqrt(float(np.mean(np.square(rt)))),
                    "RMS_T_CHOC": math.sqrt(float(np.mean(np.square(rc)))),
                    "MAXI": max(0.0, max(fmax))})
    n_r = max(1, _nint(settings.rest / (t[3] - t[2]))) if t.size >= 4 else 1
    chocs = rebounds = 0
    choc_time = rebound_time = longest = 0.0
    for b in blocks:
        c, ct, lg, r, rt_ = _count_chocs(s.fn, t, b.start, n_v, threshold, n_r)
        chocs, choc_time, rebounds, rebound_time = (chocs + c, choc_time + ct, rebounds + r,
                                                    rebound_time + rt_)
        longest = max(longest, lg)
    rows.append(_stat_row(chocs, choc_time, longest, rebounds, rebound_time, t_acq))
    rows.append({"CALCUL": "PUIS_USURE",
                 "PUIS_USURE": float(np.mean([wear_power(t, s, b) for b in blocks]))})
    return rows


def _stat_row(chocs: int, choc_time: float, longest: float, rebounds: int,
              rebound_time: float, duration: float) -> dict[str, Any]:
    return {"CALCUL": "STAT_CHOC",
            "NB_CHOC_S": int(chocs / duration) if duration else 0,
            "NB_REBON_CHOC": rebounds // chocs if chocs else 0,
            "T_CHOC_MOYEN": choc_time / chocs if chocs else 0.0,
            "T_CHOC_MAXI": max(0.0, longest),
            "T_CHOC_MINI": 0.0,
            "T_REBON_MOYEN": rebound_time / rebounds if rebounds else 0.0,
            "%_T_CHOC": int(100.0 * choc_time / duration) if duration else 0}


# ----------------------------------------------------------------------------- §7.3


def _trapeze(t: np.ndarray, g: np.ndarray) -> float:
    return float(np.sum(np.diff(t) * (g[1:] + g[:-1]) / 2.0))


def usure_variable_step(t: np.ndarray, s: ChocSignals, settings: Settings
                        ) -> list[dict[str, Any]]:
    """The ten rows of one choc, variable-step statistics (§7.3)."""
    n = t.size
    i0 = int(np.argmax(t >= settings.start))
    i1 = n - 1 if settings.stop >= t[-1] else int(np.argmax(t >= settings.stop))
    n_p = i1 - i0 + 1
    n_v, blocks = _blocks(i0, n_p, settings.blocks)
    t_tot = float(t[i0 + len(blocks) * n_v - 1] - t[i0])
    rows: list[dict[str, Any]] = []
    for name, signal in _signals(s).items():
        mean_sum = var_sum = square_sum = 0.0
        for b in blocks:
            tb, sb = t[b], signal[b]
            integral = _trapeze(tb, sb)
            m = integral / (tb[-1] - tb[0])
            mean_sum += integral
            var_sum += _trapeze(tb, (sb - m) ** 2)
            square_sum += _trapeze(tb, sb * sb)
        selected = np.concatenate([signal[b] for b in blocks])
        row = {"CALCUL": name, "MOYEN": mean_sum / t_tot,
               "ECART_TYPE": math.sqrt(var_sum / t_tot), "RMS": math.sqrt(square_sum / t_tot),
               "MAXI": float(selected.max()), "MINI": float(selected.min())}
        if name.startswith("FORCE_TANG"):
            row["MAXI"] = max(0.0, row["MAXI"])
            row["MINI"] = min(0.0, row["MINI"])
        rows.append(row)
    threshold = settings.threshold
    a = q = t_c = 0.0
    fmax = []
    for b in blocks:
        tb, fn = t[b], s.fn[b]
        chi = (np.abs(fn) > threshold).astype(np.float64)
        a += _trapeze(tb, fn * chi)
        q += _trapeze(tb, fn * fn * chi)
        block_contact = _trapeze(tb, chi)
        t_c += block_contact
        fmax.append(float(fn.max()) if block_contact != 0.0 else 0.0)
    mean_total = a / t_tot
    rms_total = math.sqrt(q / t_tot)
    rows.insert(5, {"CALCUL": "FORCE_NORMALE", "MOYEN_T_TOTAL": mean_total,
                    "MOYEN_T_CHOC": mean_total / t_c if t_c else 0.0,
                    "RMS_T_TOTAL": rms_total,
                    "RMS_T_CHOC": math.sqrt(rms_total / t_c) if t_c else 0.0,
                    "MAXI": max(0.0, max(fmax))})
    chocs = rebounds = 0
    choc_time = rebound_time = longest = 0.0
    for b in blocks:
        c, ct, lg, r, rt_ = _count_variable(s.fn, t, b.start, n_v, threshold)
        chocs, choc_time, rebounds, rebound_time = (chocs + c, choc_time + ct, rebounds + r,
                                                    rebound_time + rt_)
        longest = max(longest, lg)
    rows.append(_stat_row(chocs, choc_time, longest, rebounds, rebound_time, t_tot))
    rows.append({"CALCUL": "PUIS_USURE",
                 "PUIS_USURE": float(np.mean([wear_power(t, s, b) for b in blocks]))})
    return rows


def _count_variable(fn: np.ndarray, t: np.ndarray, first: int, n_v: int,
                    threshold: float) -> tuple[int, float, float, int, float]:
    """comptv (§7.3): a one-sample look-ahead, the block's own instants."""
    flags = (np.abs(fn) > threshold).tolist() + [False]  # beyond the end: below
    times = t.tolist()
    chocs = rebounds = 0
    choc_time = longest = rebound_time = 0.0
    choc_open = rebound_open = False
    choc_start = rebound_start = 0
    for g in range(first, first + n_v):
        if flags[g]:
            if not choc_open:
                choc_start, choc_open = g, True
            if not rebound_open:
                rebound_start, rebound_open = g, True
            continue
        if rebound_open:
            rebounds += 1
            rebound_time += times[g] - times[rebound_start]
        if choc_open and not flags[g + 1]:
            chocs += 1
            duration = times[g] - times[choc_start]
            choc_time += duration
            longest = max(longest, duration)
            choc_open = False
        rebound_open = False
    return chocs, float(choc_time), float(longest), rebounds, float(rebound_time)


# ----------------------------------------------------------------------------- §7.4


def impacts(t: np.ndarray, s: ChocSignals, settings: Settings) -> list[dict[str, Any]]:
    """IMPACT rows, the GLOBAL row and the PROBA histogram of one choc (§7.4)."""
    n = t.size
    dt = (t[-1] - t[0]) / (n - 1)
    i0 = int((settings.start - t[0]) / dt) + 1
    i1 = min(int((settings.stop - t[0]) / dt) + 1, n)
    n_p = i1 - i0 + 1
    if n_p < 2:
        raise WindowError(f"the window holds {n_p} archived sample(s)")
    classes = settings.classes if settings.classes > 0 else 10
    offsets = np.arange(n_p) + (i0 - 1)  # 0-based global index of window sample i
    readable = offsets + 1 <= n_p  # the reference read the first n_p samples only
    force = np.where(readable, s.fn[np.minimum(offsets, n - 1)], 0.0)
    velocity = np.where(readable, s.vn[np.minimum(offsets, n - 1)], 0.0)
    times = t[np.minimum(offsets, n - 1)]
    n_r = _nint(settings.rest / (times[3] - times[2])) if n_p >= 4 else 0
    weights = np.empty(n_p)
    weights[0] = times[0] / 2.0
    weights[-1] = times[-1] / 2.0
    if n_p > 2:
        weights[1:-1] = (times[2:] - times[:-2]) / 2.0
    threshold = settings.threshold
    above = np.abs(force) > threshold
    after = _next_above(above).tolist()
    flags = above.tolist()
    forces, speeds, instants, weight = (force.tolist(), velocity.tolist(), times.tolist(),
                                        weights.tolist())
    rows: list[dict[str, Any]] = []
    maxima: list[float] = []
    open_choc = open_rebound = False
    start = 0
    f_max = t_max = impulse = speed = 0.0
    f_max_abs = 0.0
    rebounds = 0
    for i in range(n_p):
        if flags[i]:
            if not open_choc:
                open_choc, start, speed = True, i, speeds[i]
                f_max = impulse = 0.0
                rebounds = 0
            impulse += forces[i] * weight[i]
            if forces[i] >= f_max:
                f_max, t_max = forces[i], instants[i]
            f_max_abs = max(f_max_abs, f_max)
            open_rebound = True
            continue
        if open_rebound:
            rebounds += 1
        ends = after[i] > i + n_r  # no sample above in i+1 .. i+n_r
        if ends and open_choc:
            maxima.append(f_max)
            rows.append({"CALCUL": "IMPACT", "CHOC": len(maxima), "INSTANT": t_max,
                         "F_MAX": f_max, "IMPULSION": impulse,
                         "T_CHOC": instants[i] - instants[start], "V_IMPACT": speed,
                         "NB_IMPACT": rebounds})
            open_choc = False
        open_rebound = False
    if not maxima:
        rows.append({"CALCUL": "IMPACT", "CHOC": 0, "INSTANT": t_max, "F_MAX": f_max,
                     "IMPULSION": impulse, "T_CHOC": 0.0, "V_IMPACT": speed, "NB_IMPACT": 0})
    values = np.asarray(maxima, dtype=np.float64)
    mean = float(values.mean()) if values.size else 0.0
    spread = math.sqrt(abs(float((values ** 2).mean()) - mean * mean)) if values.size else 0.0
    rows.append({"CALCUL": "GLOBAL", "F_MAX_ABS": f_max_abs, "F_MAX_MOY": mean,
                 "F_MAX_ETYPE": spread})
    low = float(values.min()) if values.size else 0.0
    high = float(values.max()) if values.size else 0.0
    width = (high - low) / classes
    counts = np.zeros(classes, dtype=np.int64)
    for value in values.tolist():
        k = 1 if width == 0.0 else min(int((value - low) / width) + 1, classes)
        counts[k - 1] += 1
    for j in range(1, classes + 1):
        rows.append({"CALCUL": "PROBA", "CLASSE": j,
                     "DEBUT": low if j == 1 else low + (j - 1) * width,
                     "FIN": low + j * width,
                     "PROBA": float(counts[j - 1] / values.size) if values.size else 0.0})
    return rows
