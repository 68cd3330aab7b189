"""Draw docs/figures/obstacle_geometry.svg: where the obstacles of a CHOC sit.

    .venv/bin/python docs/figures/obstacle_geometry.py

Plain SVG text, no plotting package. The distances drawn are those of the engine's
own obstacle formulas (ressort.numerics.forces.obstacle_distance, fluid_film.md §3) and the
axes of the last panel come from ressort.numerics.obstacle_frame.local_frame, so the drawing
shows what the code computes, not what a comment says.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ressort.numerics import layout
from ressort.numerics.forces import obstacle_distance
from ressort.numerics.obstacle_frame import local_frame

HERE = Path(__file__).resolve().parent
PANEL = 300  # px, square panels
SCALE = 90  # px per unit of length in panels 1-5
INK, WALL, NODE, NOTE, BODY = "#222", "#2b6cb0", "#c53030", "#555", "#bee3f8"


class Svg:
    def __init__(self, width: int, height: int):
        self.width, self.height = width, height
        self.items: list[str] = []

    def add(self, text: str) -> None:
        self.items.append(text)

    def line(self, a, b, colour=INK, width=1.5, dash=None, arrow=False) -> None:
        extra = f' stroke-dasharray="{dash}"' if dash else ""
        extra += ' marker-end="url(#arrow)"' if arrow else ""
        self.add(f'<line x1="{a[0]:.1f}" y1="{a[1]:.1f}" x2="{b[0]:.1f}" y2="{b[1]:.1f}" '
                 f'stroke="{colour}" stroke-width="{width}"{extra}/>')

    def both_ways(self, a, b, colour=NOTE) -> None:
        self.add(f'<line x1="{a[0]:.1f}" y1="{a[1]:.1f}" x2="{b[0]:.1f}" y2="{b[1]:.1f}" '
                 f'stroke="{colour}" stroke-width="1.2" marker-start="url(#arrow)" '
                 'marker-end="url(#arrow)"/>')

    def text(self, at, words, size=13, colour=INK, anchor="start", bold=False) -> None:
        weight = ' font-weight="bold"' if bold else ""
        self.add(f'<text x="{at[0]:.1f}" y="{at[1]:.1f}" font-size="{size}" fill="{colour}" '
                 f'text-anchor="{anchor}"{weight}>{words}</text>')

    def dot(self, at, colour=NODE, radius=4) -> None:
        self.add(f'<circle cx="{at[0]:.1f}" cy="{at[1]:.1f}" r="{radius}" fill="{colour}"/>')

    def rect(self, corner, size, fill=BODY) -> None:
        self.add(f'<rect x="{corner[0]:.1f}" y="{corner[1]:.1f}" width="{size[0]:.1f}" '
                 f'height="{size[1]:.1f}" fill="{fill}" stroke="{WALL}"/>')

    def circle(self, at, radius, colour=WALL) -> None:
        self.add(f'<circle cx="{at[0]:.1f}" cy="{at[1]:.1f}" r="{radius:.1f}" fill="none" '
                 f'stroke="{colour}" stroke-width="3"/>')

    def render(self) -> str:
        head = (f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.width}" '
                f'height="{self.height}" viewBox="0 0 {self.width} {self.height}" '
                'font-family="DejaVu Sans, Arial, sans-serif">\n'
                '<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" '
                'markerWidth="7" markerHeight="7" orient="auto-start-reverse">'
                f'<path d="M0,0 L10,5 L0,10 z" fill="{INK}"/></marker></defs>\n'
                f'<rect width="{self.width}" height="{self.height}" fill="white"/>\n')
        return head + "\n".join(self.items) + "\n</svg>\n"


class Panel:
    """One panel: the local (y, z) plane of an obstacle, y to the right, z up."""

    def __init__(self, svg: Svg, column: int, row: int, title: str):
        self.svg = svg
        self.left, self.top = column * PANEL, row * PANEL
        self.centre = (self.left + PANEL / 2, self.top + PANEL / 2 + 10)
        svg.text((self.left + 12, self.top + 22), title, size=15, bold=True)

    def at(self, y: float, z: float) -> tuple[float, float]:
        return self.centre[0] + SCALE * y, self.centre[1] - SCALE * z

    def axes(self, origin_label: str = "ORIG_OBST") -> None:
        o = self.at(0, 0)
        self.svg.line(o, self.at(1.35, 0), NOTE, 1, arrow=True)
        self.svg.line(o, self.at(0, 1.35), NOTE, 1, arrow=True)
        self.svg.text(self.at(1.38, -0.12), "y", colour=NOTE)
        self.svg.text(self.at(0.06, 1.38), "z", colour=NOTE)
        self.svg.dot(o, NOTE, 3)
        self.svg.text(self.at(-0.1, -0.2), origin_label, size=11, colour=NOTE, anchor="end")


def plan(svg: Svg, column: int, axis: str, jeu: float, node: tuple[float, float]) -> None:
    """PLAN_Y / PLAN_Z: two walls at ±JEU across the local y (or z) axis."""
    panel = Panel(svg, column, 0, f"PLAN_{axis.upper()}")
    panel.axes()
    y1, z1 = node
    for side in (1, -1):
        if axis == "y":
            svg.line(panel.at(side * jeu, -1.4), panel.at(side * jeu, 1.3), WALL, 3)
        else:
            svg.line(panel.at(-1.5, side * jeu), panel.at(1.5, side * jeu), WALL, 3)
    coordinate = y1 if axis == "y" else z1
    kind = layout.PLAN_Y if axis == "y" else layout.PLAN_Z
    distance = obstacle_distance(kind, y1, z1, 0.0, 0.0, jeu, 0.0, 0.0, 1.0, 1.0)[0]
    wall = math.copysign(jeu, coordinate)
    end = panel.at(wall, z1) if axis == "y" else panel.at(y1, wall)
    svg.both_ways(panel.at(y1, z1), end)
    svg.dot(panel.at(y1, z1))
    svg.text(panel.at(y1 + 0.08, z1 - 0.18), "N1", colour=NODE)
    label = panel.at(wall - 0.05, z1 + 0.3) if axis == "y" else panel.at(y1 + 0.08,
                                                                           (z1 + wall) / 2)
    svg.text(label, f"d = JEU − |{axis}1| = {distance:.2f}", size=11, colour=NOTE,
             anchor="end" if axis == "y" else "start")
    if axis == "y":
        svg.both_ways(panel.at(0, -1.25), panel.at(jeu, -1.25))
        svg.text(panel.at(jeu / 2, -1.15), "JEU", size=11, anchor="middle")
    else:
        svg.both_ways(panel.at(-1.1, 0), panel.at(-1.1, jeu))
        svg.text(panel.at(-1.05, jeu / 2), "JEU", size=11)


def cercle(svg: Svg, jeu: float, node: tuple[float, float]) -> None:
    panel = Panel(svg, 2, 0, "CERCLE")
    panel.axes()
    svg.circle(panel.at(0, 0), SCALE * jeu)
    y1, z1 = node
    r = math.hypot(y1, z1)
    svg.line(panel.at(0, 0), panel.at(y1, z1), NOTE, 1, dash="4 3")
    svg.both_ways(panel.at(y1, z1), panel.at(y1 * jeu / r, z1 * jeu / r))
    svg.dot(panel.at(y1, z1))
    svg.text(panel.at(y1 + 0.08, z1 - 0.15), "N1", colour=NODE)
    distance = obstacle_distance(layout.CERCLE, y1, z1, 0.0, 0.0, jeu, 0.0, 0.0, 1.0, 1.0)[0]
    svg.text(panel.at(-1.4, -1.35), f"d = JEU − r = {distance:.2f},  r = √(y1² + z1²)", size=11,
             colour=NOTE)
    svg.text(panel.at(-jeu * 0.7, jeu * 0.78), "JEU", size=11, anchor="end")


def bi_plan(svg: Svg, column: int, axis: str, first: float, second: float, dist_1: float,
            dist_2: float) -> None:
    """BI_PLAN_Y / BI_PLAN_Z: two bodies of half-thickness DIST_1, DIST_2 around N1, N2."""
    panel = Panel(svg, column, 1, f"BI_PLAN_{axis.upper()}")
    kind = layout.BI_PLAN_Y if axis == "y" else layout.BI_PLAN_Z
    y1, z1, y2, z2 = (first, 0.0, second, 0.0) if axis == "y" else (0.0, first, 0.0, second)
    gap = obstacle_distance(kind, y1, z1, y2, z2, 0.0, dist_1, dist_2, 1.0, 1.0)[0]

    def point(s: float, t: float = 0.0):
        return panel.at(s, t) if axis == "y" else panel.at(t, s)

    for centre, half, name in ((first, dist_1, "N1"), (second, dist_2, "N2")):
        a, b = point(centre - half, -0.9), point(centre + half, 0.9)
        svg.rect((min(a[0], b[0]), min(a[1], b[1])), (abs(b[0] - a[0]), abs(b[1] - a[1])))
        svg.dot(point(centre))
        svg.text(point(centre, 0.08) if axis == "y" else point(centre - 0.05, 0.08), name,
                 colour=NODE)
    svg.both_ways(point(first, -0.55), point(first + dist_1, -0.55))
    svg.text(point(first + dist_1 / 2, -0.75) if axis == "y" else point(first + dist_1 / 2, -1.3),
             "DIST_1", size=11, anchor="middle")
    svg.both_ways(point(second - dist_2, -0.55), point(second, -0.55))
    svg.text(point(second - dist_2 / 2, -0.75) if axis == "y" else point(second - dist_2 / 2, -1.3),
             "DIST_2", size=11, anchor="middle")
    svg.both_ways(point(first + dist_1, 0.5), point(second - dist_2, 0.5), NODE)
    svg.text(point((first + second) / 2, 0.62) if axis == "y" else point(
        (first + second) / 2, 0.58), f"d = {gap:.2f}", size=11, colour=NODE,
        anchor="middle" if axis == "y" else "start")
    arrow_start, arrow_end = (panel.at(-1.4, -1.2), panel.at(-0.9, -1.2)) if axis == "y" else (
        panel.at(-1.3, -1.3), panel.at(-1.3, -0.8))
    svg.line(arrow_start, arrow_end, NOTE, 1, arrow=True)
    svg.text(panel.at(-1.4, -1.4) if axis == "y" else panel.at(-1.25, -1.45),
             f"local {axis}", size=11, colour=NOTE)


def _axis_name(vector) -> str:
    """``Z``, ``−X``…: a local axis of the seed frame spelled in global axes."""
    index = int(np.argmax(np.abs(vector)))
    return ("−" if vector[index] < 0 else "") + "XYZ"[index]


def seed_frame(svg: Svg) -> None:
    """The seed case in global axes: NORM_OBST=(0,0,1) makes local x = Z, local z = −X."""
    panel = Panel(svg, 2, 1, "the seed: NORM_OBST=(0,0,1)")
    frame = local_frame((0.0, 0.0, 1.0), 0.0)  # rows: local x, y, z in global axes
    origin = panel.at(0.75, -1.1)

    def project(vector) -> tuple[float, float]:  # global X right, global Z up (Y out)
        return origin[0] + 55 * vector[0], origin[1] - 55 * vector[2]

    svg.line(origin, project((1, 0, 0)), NOTE, 1, arrow=True)
    svg.text(project((1.08, 0, -0.08)), "X", colour=NOTE)
    svg.line(origin, project((0, 0, 1)), NOTE, 1, arrow=True)
    svg.text(project((0.08, 0, 1.0)), "Z", colour=NOTE)
    svg.text(project((-0.2, 0, -0.3)), "(global Y towards you)", size=10, colour=NOTE,
             anchor="end")
    for row, name, shift in ((0, "x", (8, 14)), (2, "z", (-4, -8))):
        tip = project(1.0 * frame[row])
        svg.line(origin, tip, WALL, 2.5, arrow=True)
        svg.text((tip[0] + shift[0], tip[1] + shift[1]),
                 f"local {name} = {_axis_name(frame[row])}", size=11, colour=WALL,
                 anchor="end" if name == "z" else "start")
    # bodies of half-thickness DIST around each node, facing each other (gap exaggerated)
    metre = 120.0

    def at_x(x: float, z: float = 0.35) -> tuple[float, float]:
        return panel.at(-1.05, z)[0] + metre * (x + 0.25), panel.at(0, z)[1]

    for centre, half, name in ((0.0, 0.45, "NO2"), (1.0, 0.45, "NO1")):
        a, b = at_x(centre - half, 0.75), at_x(centre + half, -0.05)
        left = max(a[0], panel.left + 4)
        right = min(b[0], panel.left + PANEL - 4)
        svg.rect((left, a[1]), (right - left, b[1] - a[1]))
        svg.dot(at_x(centre))
        svg.text(at_x(centre, 0.15), f"{name} (X={centre:g})", size=11, colour=NODE,
                 anchor="middle")
    svg.both_ways(at_x(0.45, 0.55), at_x(0.55, 0.55), NODE)
    svg.text(at_x(0.5, 0.9), "d = 0.005 + DX(NO1)", size=11, colour=NODE, anchor="middle")
    svg.both_ways(at_x(0.0, 0.0), at_x(0.45, 0.0))
    svg.text(at_x(0.22, -0.2), "DIST_2", size=10, anchor="middle")
    svg.both_ways(at_x(0.55, 0.0), at_x(1.0, 0.0))
    svg.text(at_x(0.78, -0.2), "DIST_1", size=10, anchor="middle")
    for number, words in enumerate(("DIST_1 = DIST_2 = 0.4975 m,", "1 m apart: a 5 mm gap",
                                    "(drawn wider)")):
        svg.text(panel.at(-1.45, -0.32 - 0.15 * number), words, size=10, colour=NOTE)


def draw() -> str:
    svg = Svg(3 * PANEL, 2 * PANEL)
    for k in (1, 2):
        svg.line((k * PANEL, 0), (k * PANEL, 2 * PANEL), "#ddd", 1)
    svg.line((0, PANEL), (3 * PANEL, PANEL), "#ddd", 1)
    plan(svg, 0, "y", jeu=1.0, node=(0.55, 0.35))
    plan(svg, 1, "z", jeu=1.0, node=(0.35, 0.55))
    cercle(svg, jeu=1.1, node=(0.5, 0.45))
    bi_plan(svg, 0, "y", first=-0.9, second=0.9, dist_1=0.45, dist_2=0.6)
    bi_plan(svg, 1, "z", first=-0.9, second=0.9, dist_1=0.45, dist_2=0.6)
    seed_frame(svg)
    assert np.allclose(local_frame((0, 0, 1))[2], (-1, 0, 0))  # the page's claim
    return svg.render()


if __name__ == "__main__":
    target = HERE / "obstacle_geometry.svg"
    target.write_text(draw(), encoding="utf-8")
    print(f"wrote {target}")
