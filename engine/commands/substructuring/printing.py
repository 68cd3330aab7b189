"""IMPR_GENE of what lives on a generalized model's numbering (longtail_commands.md §8.4):
a vect_asse_gene and a mode_gene. Lagrange unknowns are not printed; the printed numbers
run 1..n over the modal coordinates, with, as history, the basis of the sub-structure
owning each coordinate, its TYPE_DEFO, FREQ and NOEUD_CMP (quirk T15)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.substructures import SubstructureNumbering


def _d12(value: float) -> str:
    return f"{float(value):12.5E}".replace("E", "D")


def _e12(value: float) -> str:
    return f"{float(value):12.5E}"


def vector_lines(numbering: SubstructureNumbering, values: np.ndarray,
                 occurrence: dict[str, Any]) -> list[str]:
    history = occurrence.get("INFO_CMP_GENE", "OUI") != "NON"
    wanted = occurrence.get("NUME_CMP_GENE")
    chosen = list(np.atleast_1d(wanted)) if wanted is not None else None
    head = " NUME_CMP     VALEUR  " + ("  BASE_MODALE TYPE_MODE   FREQUENCE   APPLICATION"
                                      if history else "")
    lines = ["", head]
    model = numbering.model
    modal = np.flatnonzero(numbering.modal)
    for im, equation in enumerate(modal, 1):
        if chosen is not None and im not in chosen:
            continue
        row = f"{im:5d} {_d12(values[equation])}"
        if history:
            s, j = int(numbering.owner[equation]) - 1, int(numbering.local[equation])
            basis = model.substructures[s].macro.basis
            deformations = getattr(basis, "deformations", ()) or ("PROPRE",) * basis.n_modes
            labels = getattr(basis, "static_labels", ())
            n_dyn = sum(1 for d in deformations if d == "PROPRE")
            node, component = labels[j - n_dyn] if j >= n_dyn and j - n_dyn < len(labels) \
                else ("", "")
            row += (f" {(basis.name or '')[:8]:<8} {deformations[j]:<9} "
                    f"{_d12(basis.frequencies[j])} {node:<8}{component:<8}")
        lines.append(row.rstrip())
    return lines


_REAL_PARAMETERS = ("FREQ", "OMEGA2", "MASS_GENE", "RIGI_GENE")


def modes_lines(modes: Any, occurrence: dict[str, Any]) -> list[str]:
    """A mode_gene: per selected order its parameters (best effort: NUME_MODE, then the
    real parameters Ressort keeps) and, unless TOUT_CHAM='NON', its vector."""
    orders = occurrence.get("NUME_ORDRE")
    selected = list(np.atleast_1d(orders)) if orders is not None else \
        list(range(1, modes.n_modes + 1))
    names = occurrence.get("NOM_PARA")
    if names is not None:
        wanted = tuple(np.atleast_1d(names))
    elif occurrence.get("TOUT_PARA") == "NON":
        wanted = ()
    else:
        wanted = ("NUME_MODE",) + _REAL_PARAMETERS
    lines: list[str] = []
    for order in selected:
        j = int(order) - 1
        lines += ["", " ======>"]
        if wanted:
            lines += ["", f" IMPRESSION DES PARAMETRES DU CONCEPT {modes.name}",
                      f" POUR LE NUMERO D'ORDRE {int(order):4d}", ""]
            for name in wanted:
                if name == "NUME_MODE":
                    number = int(modes.extra.get("NUME_MODE", np.arange(1, 99))[j])
                    lines.append(f" {name:<16} {number:12d}")
                elif name in _REAL_PARAMETERS:
                    lines.append(f" {name:<16} {_e12(modes.parameter(name, j + 1))}")
        if occurrence.get("TOUT_CHAM") != "NON":
            lines += ["", " ------>", " VECTEUR GENERALISE DE NOM SYMBOLIQUE  DEPL",
                      f" NUMERO D'ORDRE: {int(order):8d} FREQUENCE: "
                      f"{_d12(modes.frequencies[j])}"]
            lines += vector_lines(modes.numbering, modes.shapes[:, j], occurrence)
    return lines
