"""ROTOR_FISS: from validated keywords to ``numerics.problem.Crack`` (longtail_nonlinear.md
§7; the law is ``numerics/links/rotor_fiss.py``). The rotor axis comes from the mesh: the
cells next to each lip node that do not hold the other lip."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ressort.base.concepts import COMPONENTS, ModalBasis
from ressort.commands.context import RunContext
from ressort.commands.links import link_node, modal_rows, relation_program
from ressort.numerics.obstacle_frame import frame_angles


def _lip_neighbour(mesh: Any, lip: int, other: int) -> int | None:
    """The other node of the last cell of 2 or 3 nodes holding ``lip`` but not ``other``
    (§7.2: it gives the rotor axis)."""
    found = None
    for nodes in mesh.cell_nodes:
        if len(nodes) in (2, 3) and lip in nodes and other not in nodes:
            found = next(int(n) for n in nodes if n != lip)
    return found


def _crack_function(function: Any, path: str, ctx: RunContext) -> dict[str, Any]:
    """K_PHI / DK_DPHI as the keywords of a ``Relation``: a function, or a formula of one
    parameter (the opening angle, ABSC)."""
    if function.type_name == "formule":
        if len(tuple(function.parameters)) != 1:
            ctx.error("E-DYNA-ROTOR-FUNCTION", f"{path}: a formula of one parameter (ABSC) "
                      f"is needed, not of {tuple(function.parameters)}", path=path)
        return {"program": relation_program(function, tuple(function.parameters)[0], path,
                                            ctx)}
    if tuple(function.interpolation) != ("LIN", "LIN"):
        ctx.error("E-NOT-SUPPORTED", f"{path}: interpolation {function.interpolation} is not "
                  "supported (LIN only)", path=path)
    return {"abscissae": np.asarray(function.abscissae, dtype=float),
            "ordinates": np.asarray(function.ordinates, dtype=float),
            "left": function.left, "right": function.right}


def cracks(args: dict[str, Any], basis: ModalBasis, ctx: RunContext) -> list[Any]:
    """Every ROTOR_FISS occurrence as a ``numerics.problem.Crack`` (§7)."""
    from ressort.numerics.problem import Crack

    occurrences = args.get("ROTOR_FISS", []) or []
    if not occurrences:  # VITE_ROTA may then be a function of a variable speed rotor
        return []
    mesh = basis.numbering.model.mesh
    speed = float(args.get("VITE_ROTA", 0.0) or 0.0)
    found = []
    for index, occurrence in enumerate(occurrences):
        path = f"{ctx.current_command} / ROTOR_FISS[{index + 1}]"
        right = link_node(occurrence, "D", basis, path, ctx)
        left = link_node(occurrence, "G", basis, path, ctx)
        if left is None:
            ctx.error("E-CATALOG-MISSING", "ROTOR_FISS needs NOEUD_G or GROUP_NO_G", path=path)
        b_right, b_left = _lip_neighbour(mesh, right, left), _lip_neighbour(mesh, left, right)
        if b_right is None or b_left is None:
            ctx.error("E-DYNA-ROTOR-AXIS", "ROTOR_FISS: each lip node needs a cell of 2 or 3 "
                      "nodes without the other lip, which gives the rotor axis",
                      hint="mesh the rotor on both sides of the crack", path=path)
        axis = (mesh.coords[b_right] - mesh.coords[b_left]).astype(np.float64)
        alpha, beta = frame_angles(axis)
        found.append(Crack(
            rotations_d=modal_rows(basis, right, COMPONENTS[3:6]),
            rotations_g=modal_rows(basis, left, COMPONENTS[3:6]),
            alpha=alpha, beta=beta,
            angle0=math.radians(float(occurrence.get("ANGL_INIT", 0.0))), speed=speed,
            stiffness=_crack_function(occurrence["K_PHI"], f"{path} / K_PHI", ctx),
            derivative=_crack_function(occurrence["DK_DPHI"], f"{path} / DK_DPHI", ctx),
            name=mesh.node_names[right]))
    return found

