"""The element matrices of options beyond K, M and C: MECA_GYRO, RIGI_GYRO, RIGI_MECA_HYST.

Reference semantics kept (longtail_nonlinear.md §8.1–8.2, §9; seismic_phys_harm.md §4.1–4.2 and
its correction C8):

- MECA_GYRO / RIGI_GYRO of a DIS_TR point element: Ixx is the (DRX, DRX) term of its mass
  matrix in the element frame (any M_TR_* kind, so a disc given by M_TR_D_N); the local matrix
  (``ressort.elements.gyroscopic``) goes to the global frame as Tᵀ G T with the element's
  orientation (ANGL_NAUT), whatever REPERE says. Two-node discretes and DIS_T have none.
  Beams: ``structure.structural_matrices`` with the families G and KG.
- RIGI_MECA_HYST: (1 + iη)·K_e per element, with η the AMOR_HYST of the discrete's K_*
  occurrence, or the ELAS AMOR_HYST of a beam's or bar's material.
- ASSEMBLAGE builds RIGI_MECA_HYST only when the same call also asks for RIGI_MECA (the
  reference computes RIGI_MECA first and derives the hysteretic matrix from it; without it,
  it stops): ``E-HYST-NO-RIGI``.

The assembled complex stiffness for a harmonic solver: ``assembly.hysteretic_stiffness``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import CaraElem, MaterialField, Model
from ressort.commands import discrete as dis
from ressort.commands import structure
from ressort.commands.context import RunContext
from ressort.elements import frames, gyroscopic

ROTOR_FAMILIES = ("G", "KG")


def discrete_rotor_matrices(model: Model, cara: CaraElem | None,
                            family: str) -> dict[int, np.ndarray]:
    """G (family 'G') or K_G ('KG') of every DIS_TR point element that has a mass."""
    out: dict[int, np.ndarray] = {}
    for item in (cara.discrets if cara is not None else []):
        kind = dis.kind(item.cara)
        if kind is None or kind.family != "M" or not kind.rotations or kind.nodes != 1:
            continue
        symmetric = len(item.values) == kind.value_count(True)
        mass = dis.local_matrix(kind, np.asarray(item.values), symmetric)
        angles = structure.element_angles(model, item.element, cara.angles)
        frame = frames.rotation(*angles)
        if item.repere != "LOCAL" and any(a != 0.0 for a in angles):
            mass = frames.to_global(mass, frame.T)  # global values → element frame
        polar = float(mass[3, 3])
        local = gyroscopic.disc_gyroscopic(polar) if family == "G" else \
            gyroscopic.disc_rigi_gyro(polar)
        out[item.element] = frames.to_global(local, frame)
    return out


def hysteretic_factors(model: Model, elements: list[int],
                       materials: MaterialField | None) -> dict[int, float]:
    """η of each beam or bar: its material's ELAS AMOR_HYST (0 without one)."""
    out: dict[int, float] = {}
    for element in elements:
        cell = model.elements[element][0]
        material = materials.per_cell.get(cell) if materials is not None else None
        out[element] = float(material.elas.get("AMOR_HYST", 0.0)) if material else 0.0
    return out


def require_stiffness_first(occurrences: list[dict[str, Any]], ctx: RunContext,
                            where: str) -> None:
    """ASSEMBLAGE: RIGI_MECA_HYST needs RIGI_MECA in the same call (any order)."""
    options = [occ.get("OPTION") for occ in occurrences]
    if "RIGI_MECA_HYST" in options and "RIGI_MECA" not in options:
        index = options.index("RIGI_MECA_HYST")
        ctx.error("E-HYST-NO-RIGI", "RIGI_MECA_HYST is derived from RIGI_MECA, which this "
                  "ASSEMBLAGE does not compute", path=f"{where} / MATR_ASSE[{index + 1}]",
                  hint="add _F(MATRICE=CO('...'), OPTION='RIGI_MECA') to the same MATR_ASSE")
