"""Builders shared by the tests of the structural commands (meshes by hand, contexts).

The commands are called directly with argument dicts in the form the catalog binder
delivers (factor keywords: lists of dicts; multi-valued keywords: tuples).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

import ressort.commands.assembly
import ressort.commands.fields
import ressort.commands.material
import ressort.commands.modal
import ressort.commands.model
import ressort.commands.projection  # noqa: F401  (the imports register the commands)
from ressort.base.concepts import Mesh
from ressort.commands import IMPLEMENTATIONS as COMMANDS
from ressort.commands.context import RunContext


def run(command: str, ctx: RunContext | None = None, **args: Any) -> Any:
    return COMMANDS[command](args, ctx if ctx is not None else context())


def context() -> RunContext:
    """A context with a results store in memory (``support.context``)."""
    from support.context import context as with_store

    return with_store("t.comm")


@dataclass(frozen=True)
class Output:
    """What the binder hands over for CO('NAME'): only ``name`` is read."""

    name: str
    span: Any = None


def mesh(coords: list[tuple[float, float, float]], segments: tuple[tuple[int, int], ...] = (),
         points: bool = True, groups_ma: dict[str, list[int]] | None = None,
         groups_no: dict[str, list[int]] | None = None) -> Mesh:
    """Nodes N1..Nn; one POI1 cell P<i> per node (if ``points``); SEG2 cells S1.. ."""
    names = [f"N{i + 1}" for i in range(len(coords))]
    cell_names, cell_types, cell_nodes = [], [], []
    if points:
        for i in range(len(coords)):
            cell_names.append(f"P{i + 1}")
            cell_types.append("POI1")
            cell_nodes.append((i,))
    for k, (a, b) in enumerate(segments):
        cell_names.append(f"S{k + 1}")
        cell_types.append("SEG2")
        cell_nodes.append((a, b))
    return Mesh(node_names=names, coords=np.asarray(coords, dtype=np.float64),
                cell_names=cell_names, cell_types=cell_types, cell_nodes=cell_nodes,
                groups_ma=groups_ma or {}, groups_no=groups_no or {})


def dis_t(on: Mesh, ctx: RunContext, modelisation: str = "DIS_T") -> Any:
    return run("AFFE_MODELE", ctx, MAILLAGE=on, AFFE=[
        {"TOUT": "OUI", "PHENOMENE": "MECANIQUE", "MODELISATION": modelisation}])


def assembled(model: Any, cara: Any, loads: tuple[Any, ...], ctx: RunContext
              ) -> tuple[Any, Any, Any]:
    """(numbering, K, M) through CALC_MATR_ELEM / NUME_DDL / ASSE_MATRICE."""
    rigidity = run("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", MODELE=model, CARA_ELEM=cara,
                   CHARGE=loads)
    masses = run("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA", MODELE=model, CARA_ELEM=cara,
                 CHARGE=loads)
    numbering = run("NUME_DDL", ctx, MATR_RIGI=(rigidity,))
    stiffness = run("ASSE_MATRICE", ctx, MATR_ELEM=rigidity, NUME_DDL=numbering)
    mass = run("ASSE_MATRICE", ctx, MATR_ELEM=masses, NUME_DDL=numbering)
    return numbering, stiffness, mass


def chain_structure(ctx: RunContext, damping: bool = False) -> tuple[Any, Any, Any]:
    """(model, cara, load) of ground -3- N1 (mass 2) -1- N2 (mass 1), along X, DY and DZ
    blocked: the two-dof chain whose modes are known in closed form, ω² = (3 ∓ √3)/2.

    ``damping`` adds a dashpot A_T_D_N 0.5 along X at N1 (a non-proportional damping).
    """
    model = dis_t(mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)], segments=((0, 1),)), ctx)
    discret = [
        {"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (3.0, 1.0, 1.0)},
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (1.0, 0.0, 0.0)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (2.0,)},
        {"MAILLE": ("P2",), "CARA": "M_T_D_N", "VALE": (1.0,)}]
    if damping:
        discret.append({"MAILLE": ("P1",), "CARA": "A_T_D_N", "VALE": (0.5, 0.0, 0.0)})
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=discret)
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    return model, cara, load


def seed_structure(ctx: RunContext) -> tuple[Mesh, Any, Any, Any]:
    """(mesh, model, cara, blocked) of the seed SDND111: NO1 at (1, 0, 0) and NO2 at the
    origin, both in cell group TOUT, K_T_D_N (24674, 1, 1) and M_T_D_N 25 on both, and
    the seed's DDL_IMPO, which leaves NO1 DX as the one free dof (one mode at 5 Hz).
    """
    grid = mesh([(1.0, 0.0, 0.0), (0.0, 0.0, 0.0)], groups_ma={"TOUT": [0, 1]})
    grid.node_names[:] = ["NO1", "NO2"]
    model = dis_t(grid, ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"GROUP_MA": ("TOUT",), "CARA": "K_T_D_N", "VALE": (24674.0, 1.0, 1.0)},
        {"GROUP_MA": ("TOUT",), "CARA": "M_T_D_N", "VALE": (25.0,)}])
    blocked = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"TOUT": "OUI", "DZ": 0.0}, {"NOEUD": ("NO2",), "DX": 0.0, "DY": 0.0},
        {"NOEUD": ("NO1",), "DY": 0.0}])
    return grid, model, cara, blocked


def codes(ctx: RunContext) -> list[str]:
    return [m.code for m in ctx.messages]
