"""Grace (xmgrace) project files, as IMPR_FONCTION(FORMAT='XMGRACE') writes them.

A curve is (x, y, legend, style). ``grace_project`` returns the text of a Grace 5.1
project (``@version 50100``) for one graph ``g0``: header, one property block per set,
then the data of each set (``@target g0.s<n>``, ``@type xy``, ``"%.8g %.8g"`` per point,
``&``). Set numbers start at ``first_set`` (1 in a new file: postpro.md §9.2 quirk 7);
an existing file is appended to, after its ``world`` lines are dropped and with set
numbers following its last one (``existing_sets``). World bounds, ticks and the style
cycling (line style in [0, 8], colour in [1, 15], symbol in [0, 10]) follow §9.2.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np


@dataclass
class Curve:
    x: np.ndarray
    y: np.ndarray
    legend: str
    style: int | None = None
    colour: int | None = None
    marker: int | None = None
    marker_frequency: int = 0


def _cycle(value: int | None, default: int, low: int, high: int) -> int:
    v = default if value is None or value < low else value
    span = high - low + 1
    return ((v - low) % span) + low


def _str(value: float) -> str:
    """Python 2 ``str()`` of a float: 12 significant digits, integers without '.0'."""
    text = f"{value:.12g}"
    return text


def _bounds(values: list[np.ndarray]) -> tuple[float, float]:
    joined = np.concatenate(values) if values else np.zeros(1)
    low, high = float(joined.min()), float(joined.max())
    width = max(high - low, 0.01 * high)
    if width == 0.0:
        width = 1e-6
    return low - 0.025 * width, high + 0.025 * width


def _tick(low: float, high: float) -> float:
    tick = (high - low) / 5.0
    if high - low > 4:
        tick = int(round((high - low) / 5.0))
    return tick if tick != 0 else 1e-6


def existing_sets(text: str) -> tuple[int, str]:
    """(last set number found, the text without its world lines) of an existing file."""
    numbers = [int(m) for m in re.findall(r"@target g\d+\.s(\d+)", text)]
    kept = "\n".join(line for line in text.splitlines()
                     if not re.match(r"@\s+world (xmin|xmax|ymin|ymax)", line))
    return (max(numbers) if numbers else 0), kept + ("\n" if kept else "")


def grace_project(curves: list[Curve], first_set: int = 1, title: str = "",
                  subtitle: str = "", x_label: str = "", y_label: str = "",
                  log_x: bool = False, log_y: bool = False) -> str:
    """The text of a Grace project holding ``curves`` in graph g0."""
    x0, x1 = _bounds([c.x for c in curves])
    y0, y1 = _bounds([c.y for c in curves])
    if log_x and x0 <= 0:
        x0 = float(min(v for c in curves for v in c.x if v > 0)) if any(
            (c.x > 0).any() for c in curves) else 1e-6
    if log_y and y0 <= 0:
        y0 = float(min(v for c in curves for v in c.y if v > 0)) if any(
            (c.y > 0).any() for c in curves) else 1e-6
    gx = 10 if log_x else _tick(x0, x1)
    gy = 10 if log_y else _tick(y0, y1)
    lines = [
        "# Grace project file", "#", "@version 50100", "@page size 842, 595",
        "@page scroll 5%", "@page inout 5%", "@link page off",
        '@map font 0 to "Times-Roman", "Times-Roman"',
        '@map font 4 to "Helvetica", "Helvetica"',
        '@map color 0 to (255, 255, 255), "white"', '@map color 1 to (0, 0, 0), "black"',
        '@map color 2 to (255, 0, 0), "red"', '@map color 3 to (0, 255, 0), "green"',
        '@map color 4 to (0, 0, 255), "blue"', '@map color 5 to (255, 255, 0), "yellow"',
        '@map color 6 to (188, 143, 143), "brown"', '@map color 7 to (220, 220, 220), "grey"',
        '@map color 8 to (148, 0, 211), "violet"', '@map color 9 to (0, 255, 255), "cyan"',
        '@map color 10 to (255, 0, 255), "magenta"', '@map color 11 to (255, 165, 0), "orange"',
        '@map color 12 to (114, 33, 188), "indigo"', '@map color 13 to (103, 7, 72), "maroon"',
        '@map color 14 to (64, 224, 208), "turquoise"',
        '@map color 15 to (0, 139, 0), "green4"',
        "@default linewidth 1.0", "@default linestyle 1", "@default color 1",
        "@default pattern 1", "@default font 4", "@default char size 1.000000",
        "@default symbol size 1.000000", '@default sformat "%.8g"',
        "@background color 0", "@page background fill on",
        "@g0 on", "@g0 hidden false", "@g0 type XY", "@g0 stacked false",
        "@g0 bar hgap 0.000000", "@with g0",
        f"@    world xmin {_str(x0)}", f"@    world xmax {_str(x1)}",
        f"@    world ymin {_str(y0)}", f"@    world ymax {_str(y1)}",
        "@    view xmin 0.150000", "@    view xmax 1.150000",
        "@    view ymin 0.150000", "@    view ymax 0.850000",
        f'@    title "{title}"', f'@    subtitle "{subtitle}"',
        f"@    xaxes scale {'Logarithmic' if log_x else 'Normal'}",
        f"@    yaxes scale {'Logarithmic' if log_y else 'Normal'}",
        "@    xaxis  on", f'@    xaxis  label "{x_label}"', f"@    xaxis  tick major {_str(gx)}",
        "@    xaxis  tick major grid on",
        "@    yaxis  on", f'@    yaxis  label "{y_label}"', f"@    yaxis  tick major {_str(gy)}",
        "@    yaxis  tick major grid on",
        "@    legend on", "@    legend loctype view", "@    legend 0.85, 0.8",
    ]
    for k, curve in enumerate(curves):
        s = first_set + k
        line = _cycle(curve.style, 1, 0, 8)
        colour = _cycle(curve.colour, s + 1, 1, 15)
        marker = _cycle(curve.marker, s, 0, 10)
        legend = curve.legend.replace("\n", " ; ")
        lines += [
            f"@    s{s} hidden false", f"@    s{s} type xy", f"@    s{s} symbol {marker}",
            f"@    s{s} symbol size 1.000000", f"@    s{s} symbol color {colour}",
            f"@    s{s} symbol skip {curve.marker_frequency}",
            f"@    s{s} symbol fill color {colour}", f"@    s{s} line type 1",
            f"@    s{s} line linestyle {line}", f"@    s{s} line color {colour}",
            f"@    s{s} fill color {colour}", f"@    s{s} avalue color {colour}",
            f"@    s{s} errorbar color {colour}", f'@    s{s} legend "{legend}"',
        ]
    for k, curve in enumerate(curves):
        lines += [f"@target g0.s{first_set + k}", "@type xy"]
        lines += [f"{x:.8g} {y:.8g}" for x, y in zip(curve.x.tolist(), curve.y.tolist(),
                                                      strict=True)]
        lines.append("&")
    return "\n".join(lines) + "\n\n"
