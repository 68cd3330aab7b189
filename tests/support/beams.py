"""Beam models built through the commands (no deck): a straight line of SEG2 cells."""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import Mesh
from ressort.commands.context import RunContext
from support.structure import context, run


def line(cells: int, length: float = 1.0, direction=(1.0, 0.0, 0.0)) -> Mesh:
    """Nodes N1..N(n+1) from the origin along ``direction``; cells S1..Sn in group BEAM;
    node groups A (first), B (last), MID (middle, n even)."""
    unit = np.asarray(direction, dtype=np.float64)
    unit = unit / np.linalg.norm(unit)
    coords = np.outer(np.linspace(0.0, length, cells + 1), unit)
    return Mesh(node_names=[f"N{i + 1}" for i in range(cells + 1)], coords=coords,
                cell_names=[f"S{i + 1}" for i in range(cells)], cell_types=["SEG2"] * cells,
                cell_nodes=[(i, i + 1) for i in range(cells)],
                groups_ma={"BEAM": list(range(cells))},
                groups_no={"A": [0], "B": [cells], "MID": [cells // 2]})


def beam_model(mesh: Mesh, modelisation: str, section: dict[str, Any],
               elas: dict[str, float], ctx: RunContext | None = None) -> tuple[Any, ...]:
    """(ctx, model, material field, cara) of a beam on every cell of ``mesh``."""
    ctx = ctx or context()
    model = run("AFFE_MODELE", ctx, MAILLAGE=mesh, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": modelisation}])
    material = run("DEFI_MATERIAU", ctx, ELAS=[elas])
    field = run("AFFE_MATERIAU", ctx, MAILLAGE=mesh, AFFE=[{"TOUT": "OUI",
                                                            "MATER": (material,)}])
    family = "POUTRE" if modelisation.startswith("POU") else "BARRE"
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, **{family: [
        {"GROUP_MA": ("BEAM",), "VARI_SECT": "CONSTANT", **section}]})
    return ctx, model, field, cara


def assemble(ctx: RunContext, model: Any, field: Any, cara: Any, loads: tuple[Any, ...],
             options: tuple[str, ...] = ("RIGI_MECA", "MASS_MECA")) -> tuple[Any, ...]:
    """(numbering, matrices...) through CALC_MATR_ELEM / NUME_DDL / ASSE_MATRICE."""
    elementary: list[Any] = []
    for option in options:
        extra = {}
        if option == "AMOR_MECA":  # Rayleigh: the RIGI_MECA and MASS_MECA computed before
            extra = {o: e for o, e in zip(options, elementary, strict=False)
                     if o in ("RIGI_MECA", "MASS_MECA")}
        elementary.append(run("CALC_MATR_ELEM", ctx, OPTION=option, MODELE=model,
                              CHAM_MATER=field, CARA_ELEM=cara, CHARGE=loads, **extra))
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(elementary[0],))
    return (numbering, *(run("ASSE_MATRICE", ctx, MATR_ELEM=e, NUME_DDL=numbering)
                         for e in elementary))


def modes(ctx: RunContext, stiffness: Any, mass: Any, count: int, **calc_freq: Any) -> Any:
    return run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
               CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": count, **calc_freq}])
