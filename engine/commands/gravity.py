"""AFFE_CHAR_MECA / PESANTEUR: a uniform acceleration field g·d (GRAVITE, DIRECTION), and
the nodal load it gives when a vector is assembled.

The load is M · (g d on every translation dof), with M the consistent mass (MASS_MECA) of
the model's elements, computed from CHAM_MATER and CARA_ELEM where the vector is built
(CALC_VECT_ELEM, ASSEMBLAGE / VECT_ASSE, DYNA_VIBRA / EXCIT / CHARGE). That is the
reference's elementary gravity load ∫ ρ A N g d dx for bars, Euler beams and discrete
masses, because a rigid translation is exactly represented by their shape functions.
DIRECTION is normalised (a zero vector is refused). PESANTEUR on part of the model
(GROUP_MA / MAILLE) is not supported.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ressort.base.concepts import CharMeca, DofNumbering
from ressort.commands.context import RunContext
from ressort.commands.selection import keyword_path

TRANSLATIONS = ("DX", "DY", "DZ")


def read_gravity(args: dict[str, Any], ctx: RunContext) -> tuple[float, float, float] | None:
    """The acceleration vector g d/|d| of PESANTEUR (None without it)."""
    occurrences = args.get("PESANTEUR") or []
    if not occurrences:
        return None
    occ = occurrences[0]
    where = keyword_path("AFFE_CHAR_MECA", "PESANTEUR", 0)
    for keyword in ("GROUP_MA", "MAILLE"):
        if occ.get(keyword) is not None:
            ctx.error("E-NOT-SUPPORTED", "PESANTEUR on part of the model is not supported: "
                      "it acts on every element", path=f"{where} / {keyword}",
                      hint=f"remove {keyword}")
    direction = np.asarray(occ["DIRECTION"], dtype=np.float64)
    norm = float(np.linalg.norm(direction))
    if not math.isfinite(norm) or norm == 0.0:
        ctx.error("E-PESANTEUR-DIRECTION", "PESANTEUR / DIRECTION is a zero vector",
                  path=f"{where} / DIRECTION", hint="give the direction of gravity, "
                  "e.g. DIRECTION=(0., 0., -1.)")
    g = float(occ["GRAVITE"]) * direction / norm
    return float(g[0]), float(g[1]), float(g[2])


def gravity_vector(loads: list[CharMeca], dofs: DofNumbering, ctx: RunContext, command: str,
                   mass: Callable[[], Any]) -> np.ndarray:
    """Σ over the loads with PESANTEUR of M · (g d on the translations); ``mass()`` gives
    the assembled consistent mass (called only when a load has PESANTEUR)."""
    out = np.zeros(len(dofs.dofs))
    with_gravity = [load for load in loads if getattr(load, "gravity", None) is not None]
    if not with_gravity:
        return out
    matrix = mass()
    components = [c for _, c in dofs.dofs]
    for load in with_gravity:
        field = np.zeros(len(dofs.dofs))
        for axis, component in enumerate(TRANSLATIONS):
            field[[i for i, c in enumerate(components) if c == component]] = \
                load.gravity[axis]
        out += matrix @ field
    return out


def missing_mass(ctx: RunContext, command: str) -> None:
    ctx.error("E-PESANTEUR-MASS", "a PESANTEUR load needs the masses of the model: give "
              "CHAM_MATER (and CARA_ELEM) where the load vector is built", path=command,
              hint="CALC_VECT_ELEM(..., CHAM_MATER=..., CARA_ELEM=...)")
