"""Beam and bar section properties (AFFE_CARA_ELEM / POUTRE and BARRE).

Facts (elements.md §2.1, §3, Appendix A), restated:

- CERCLE: R, EP (EP defaults to R: a full disc; EP > R is an error). A = π(Re² − Ri²),
  IY = IZ = π(Re⁴ − Ri⁴)/4, JX = 2 IY. Timoshenko shear coefficient AY = AZ taken by
  linear interpolation of a table in Ri/Re (the full disc gives exactly 1.16667).
- RECTANGLE: H (→ HY = HZ) or HY, HZ; EP (→ EPY = EPZ) or EPY, EPZ, defaulting to a
  full section. Full-section torsion constant of the reference (with a ≥ b the half
  sides): JX = a b³ [16/3 − 3.36 (b/a)(1 − b⁴/(12 a⁴))], AY = AZ = 1.2. Hollow sections:
  the thin-walled JX and the bilinear table of Appendix A for AY, AZ.
- GENERALE: the user's A, IY, IZ, JX (mandatory), AY, AZ, EY, EZ.
- Euler beams (POU_D_E) always get AY = AZ = 0 (no shear, no rotary inertia).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ressort.elements import ElementError

FULL_DISC_TABLE = (
    (0.0, 1.16667), (0.05, 1.17442), (0.1, 1.19877), (0.2, 1.28947), (0.3, 1.41882),
    (0.4, 1.56277), (0.5, 1.69984), (0.6, 1.81536), (0.7, 1.90233), (0.8, 1.95983),
    (0.9, 1.99081), (0.95, 1.99781), (0.99, 1.99992), (1.0, 2.0),
)

_HOLLOW_AXIS = (0.0, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95)
_HOLLOW_TABLE = np.array([
    [1.2] * 12,
    [1.2, 1.2091, 1.22903, 1.29961, 1.41338, 1.57689, 1.80293, 2.11482, 2.56072, 3.26505,
     4.71451, 6.68937],
    [1.2, 1.21234, 1.23638, 1.31674, 1.44242, 1.62077, 1.86614, 2.20702, 2.70395, 3.51953,
     5.35808, 8.19368],
    [1.2, 1.21725, 1.24671, 1.3388, 1.47742, 1.67093, 1.93642, 2.30888, 2.8664, 3.82993,
     6.21611, 10.2937],
    [1.2, 1.22028, 1.25225, 1.34797, 1.48853, 1.6827, 1.9487, 2.32387, 2.89403, 3.90732,
     6.53601, 11.2361],
    [1.2, 1.22125, 1.25299, 1.34528, 1.47872, 1.66196, 1.91269, 2.26723, 2.81021, 3.79004,
     6.40058, 11.1893],
    [1.2, 1.22011, 1.24905, 1.33181, 1.45075, 1.61403, 1.83775, 2.1543, 2.64029, 3.52423,
     5.91643, 10.3749],
    [1.2, 1.21699, 1.24091, 1.30911, 1.40786, 1.54462, 1.73307, 2.00002, 2.40936, 3.15426,
     5.18602, 9.01404],
    [1.2, 1.21234, 1.22963, 1.27969, 1.35418, 1.45982, 1.60759, 1.81808, 2.13953, 2.71977,
     4.29975, 7.29574],
    [1.2, 1.20699, 1.21695, 1.24713, 1.29483, 1.36597, 1.46914, 1.61905, 1.84773, 2.25238,
     3.33064, 5.37206],
    [1.2, 1.20223, 1.20561, 1.21707, 1.23759, 1.27159, 1.3254, 1.40907, 1.54135, 1.77105,
     2.33808, 3.36741],
    [1.2, 1.20064, 1.20171, 1.20582, 1.2142, 1.22956, 1.25619, 1.30111, 1.37761, 1.51661,
     1.84134, 2.37116],
])


@dataclass(frozen=True)
class Section:
    """The characteristics that enter the beam matrices (constant along the element)."""

    A: float
    IY: float
    IZ: float
    JX: float
    AY: float = 0.0
    AZ: float = 0.0
    EY: float = 0.0
    EZ: float = 0.0

    def euler(self) -> Section:
        """The same section for an Euler beam: the reference forces AY = AZ = 0."""
        return Section(self.A, self.IY, self.IZ, self.JX, 0.0, 0.0, self.EY, self.EZ)


def _positive(name: str, value: float) -> float:
    if not value > 0.0:
        raise ElementError(f"{name} = {value!r} must be positive")
    return value


def circle(values: dict[str, float], timoshenko: bool = True) -> Section:
    outer = _positive("R", float(values["R"]))
    thickness = _positive("EP", float(values.get("EP", outer)))
    if thickness > outer:
        raise ElementError(f"EP = {thickness!r} is larger than R = {outer!r}")
    inner = outer - thickness
    pi = math.pi
    area = pi * (outer ** 2 - inner ** 2)
    inertia = pi * (outer ** 4 - inner ** 4) / 4.0
    shear = 0.0
    if timoshenko:
        ratios, coefs = zip(*FULL_DISC_TABLE, strict=True)
        shear = float(np.interp(inner / outer, ratios, coefs))
    return Section(area, inertia, inertia, 2.0 * inertia, shear, shear)


def _sides(values: dict[str, float]) -> tuple[float, float, float, float]:
    hy = float(values.get("HY", values.get("H", 0.0)))
    hz = float(values.get("HZ", values.get("H", 0.0)))
    _positive("HY", hy)
    _positive("HZ", hz)
    epy = float(values.get("EPY", values.get("EP", hy / 2.0)))
    epz = float(values.get("EPZ", values.get("EP", hz / 2.0)))
    _positive("EPY", epy)
    _positive("EPZ", epz)
    if epy > hy / 2.0 or epz > hz / 2.0:
        raise ElementError("a wall thickness EPY (EPZ) is larger than HY/2 (HZ/2)")
    return hy, hz, epy, epz


def _bilinear(first: float, second: float) -> float:
    if not (0.0 <= first <= 0.95 and 0.0 <= second <= 0.95):
        raise ElementError("hollow rectangle too thin for the shear table (inner/outer "
                           "side ratio above 0.95)")
    rows = np.array([np.interp(second, _HOLLOW_AXIS, row) for row in _HOLLOW_TABLE])
    return float(np.interp(first, _HOLLOW_AXIS, rows))


def rectangle(values: dict[str, float], timoshenko: bool = True) -> Section:
    hy, hz, epy, epz = _sides(values)
    hyi, hzi = hy - 2.0 * epy, hz - 2.0 * epz
    area = hy * hz - hyi * hzi
    iy = (hy * hz ** 3 - hyi * hzi ** 3) / 12.0
    iz = (hz * hy ** 3 - hzi * hyi ** 3) / 12.0
    if abs(hyi / hy) <= 1e-3 or abs(hzi / hz) <= 1e-3:
        a = hy / 2.0 if hy / 2.0 >= hz / 2.0 else hz / 2.0
        b = hz / 2.0 if hy / 2.0 >= hz / 2.0 else hy / 2.0
        torsion = a * b ** 3 * (16.0 / 3.0 - 3.36 * (b / a) * (1.0 - b ** 4 / (12.0 * a ** 4)))
        ay = az = 1.2 if timoshenko else 0.0
    else:
        torsion = (2.0 * epy * epz * (hy - epy) ** 2 * (hz - epz) ** 2
                   / (hy * epy + hz * epz - epy ** 2 - epz ** 2))
        ra, rb = hyi / hy, hzi / hz
        ay = _bilinear(ra, rb) if timoshenko else 0.0
        az = _bilinear(rb, ra) if timoshenko else 0.0
    return Section(area, iy, iz, torsion, ay, az)


GENERAL_MANDATORY = ("A", "IY", "IZ", "JX")


def general(values: dict[str, float], timoshenko: bool = True) -> Section:
    missing = [name for name in GENERAL_MANDATORY if name not in values]
    if missing:
        raise ElementError("SECTION='GENERALE' needs " + ", ".join(missing))
    for name in GENERAL_MANDATORY:
        _positive(name, float(values[name]))
    section = Section(float(values["A"]), float(values["IY"]), float(values["IZ"]),
                      float(values["JX"]), float(values.get("AY", 0.0)),
                      float(values.get("AZ", 0.0)), float(values.get("EY", 0.0)),
                      float(values.get("EZ", 0.0)))
    return section if timoshenko else section.euler()


def bar_area(kind: str, values: dict[str, float]) -> float:
    """Cross-section area of a bar (BARRE): GENERALE (A), CERCLE, RECTANGLE."""
    if kind == "GENERALE":
        if "A" not in values:
            raise ElementError("SECTION='GENERALE' needs A")
        return _positive("A", float(values["A"]))
    if kind == "CERCLE":
        return circle(values, timoshenko=False).A
    return rectangle(values, timoshenko=False).A


SECTIONS = {"CERCLE": circle, "RECTANGLE": rectangle, "GENERALE": general}
