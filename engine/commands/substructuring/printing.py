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


# The parameters of a mode_gene, in the reference's order (utpar1, 2013): (name, access
# variable 'A' or parameter 'P', type). rsnopa lists the access variables first, then the
# parameters, each in this order.
_MODE_GENE_PARAMETERS: tuple[tuple[str, str, str], ...] = (
    ("AMOR_GENE", "P", "R"), ("AMOR_REDUIT", "P", "R"), ("CARAELEM", "P", "K8"),
    ("CHAMPMAT", "P", "K8"), ("COEF_X", "P", "R"), ("COEF_Y", "P", "R"), ("COEF_Z", "P", "R"),
    ("ERREUR_ERRE", "P", "R"), ("ERREUR_ERZ1", "P", "R"), ("ERREUR_ERZ2", "P", "R"),
    ("ERREUR_QIRE", "P", "R"), ("ERREUR_QIZ1", "P", "R"), ("ERREUR_QIZ2", "P", "R"),
    ("EXCIT", "P", "K24"), ("FACT_PARTICI_DX", "P", "R"), ("FACT_PARTICI_DY", "P", "R"),
    ("FACT_PARTICI_DZ", "P", "R"), ("FREQ", "A", "R"), ("MASS_EFFE_DX", "P", "R"),
    ("MASS_EFFE_DY", "P", "R"), ("MASS_EFFE_DZ", "P", "R"), ("MASS_EFFE_UN_DX", "P", "R"),
    ("MASS_EFFE_UN_DY", "P", "R"), ("MASS_EFFE_UN_DZ", "P", "R"), ("MASS_GENE", "P", "R"),
    ("MODELE", "P", "K8"), ("NORME", "P", "K24"), ("NUME_DDL", "P", "I"),
    ("NUME_MODE", "A", "I"), ("NOEUD_CMP", "A", "K16"), ("OMEGA2", "P", "R"),
    ("RIGI_GENE", "P", "R"), ("TYPE_DEFO", "P", "K16"), ("TYPE_MODE", "P", "K16"))
_TYPES = {name: kind for name, _, kind in _MODE_GENE_PARAMETERS}
_ACCESS = tuple(name for name, access, _ in _MODE_GENE_PARAMETERS if access == "A")
_PARAMETERS = tuple(name for name, access, _ in _MODE_GENE_PARAMETERS if access == "P")
#: what the eigen solvers of 2013 store in a mode_gene (vpstor): the participation
#: factors and effective masses are 0 on a generalized numbering (it has no DX, DY, DZ
#: dof), the damping values 0 without a damping matrix; MASS_EFFE_UN_*, COEF_*, ERREUR_*
#: and NUME_DDL stay undefined (None)
_ZERO_UNLESS_KEPT = ("AMOR_GENE", "AMOR_REDUIT", "FACT_PARTICI_DX", "FACT_PARTICI_DY",
                     "FACT_PARTICI_DZ", "MASS_EFFE_DX", "MASS_EFFE_DY", "MASS_EFFE_DZ")


def _model_name(modes: Any) -> str:
    """MODELE of a mode_gene: the model of its first sub-structure's basis."""
    try:
        return modes.numbering.model.substructures[0].macro.basis.numbering.model.name or ""
    except (AttributeError, IndexError):
        return ""


def mode_parameter(modes: Any, name: str, j: int) -> Any:
    """Value of parameter ``name`` of mode j (0-based); None where the reference leaves it
    undefined."""
    arrays = {"FREQ": modes.frequencies, "OMEGA2": modes.omega2,
              "MASS_GENE": modes.mass_gene, "RIGI_GENE": modes.stiffness_gene}
    if name in arrays:
        return float(arrays[name][j])
    if name == "NUME_MODE":
        return int(modes.extra.get("NUME_MODE", np.arange(1, modes.n_modes + 1))[j])
    if name in _ZERO_UNLESS_KEPT:
        return float(modes.extra[name][j]) if name in modes.extra else 0.0
    texts = {"MODELE": _model_name(modes), "NORME": modes.normalisation,
             "TYPE_MODE": "MODE_DYN"}
    if _TYPES[name].startswith("K"):
        return texts.get(name, "")
    return None


def _selected_parameters(occurrence: dict[str, Any]) -> tuple[str, ...]:
    """irparb: TOUT_PARA='NON' none; NOM_PARA the named ones the type has; else every
    access variable, then every parameter."""
    names = occurrence.get("NOM_PARA")
    if occurrence.get("TOUT_PARA") == "NON":
        return ()
    if names is not None:
        return tuple(n for n in (str(v) for v in np.atleast_1d(names)) if n in _TYPES)
    return _ACCESS + _PARAMETERS


def _parameter_lines(modes: Any, order: int, names: tuple[str, ...]) -> list[str]:
    """irpara, list layout: the defined integers, the defined reals, then the texts by
    length (K8, K16, K24), each group in the given order."""
    j = order - 1
    values = {name: mode_parameter(modes, name, j) for name in names}
    lines = ["", "", f" IMPRESSION DES PARAMETRES DU CONCEPT {modes.name}",
             f" POUR LE NUMERO D'ORDRE {order:4d}", ""]
    for kind in ("I", "R", "K8", "K16", "K24"):
        for name in names:
            value = values[name]
            if _TYPES[name] != kind or value is None:
                continue
            if kind == "I":
                lines.append(f"{'':14}{name:<16}{value:12d}")
            elif kind == "R":
                lines.append(f"{'':14}{name:<16}{_e12(value)}")
            else:
                lines.append(f"{'':14}{name:<16} {value}".rstrip())
    return lines


def _subtitle(modes: Any, order: int) -> list[str]:
    """The default sub-title of a generalized vector of a result (titred, set 6): the
    field's name, the order and every access variable with its value."""
    j = order - 1
    access = []
    for name in _ACCESS:
        value = mode_parameter(modes, name, j)
        text = _e12(value).strip() if _TYPES[name] == "R" else str(value)
        access.append(f"{name}: {text}".rstrip())
    return [" VECTEUR GENERALISE DE NOM SYMBOLIQUE DEPL",
            f" NUMERO D'ORDRE: {order} " + " ".join(access)]


def _compressed(orders: list[int], chains: list[str], row: Any, dots: str) -> list[str]:
    """rsinfo's table body: the first and last orders, and the orders around each change
    of the row's content; a run of identical rows between them becomes one '...' row."""
    lines: list[str] = []
    last = 0  # the index (1-based) of the last order printed
    n = len(orders)
    for i in range(1, n + 1):
        chain, previous = chains[i - 1], chains[i - 2] if i > 1 else ""
        if i == 1:
            lines.append(row(orders[0], chain))
            last = 1
        elif previous != chain or i == n:
            if last == i - 1:
                lines.append(row(orders[i - 1], chain))
            elif last == i - 2:
                lines += [row(orders[i - 2], previous), row(orders[i - 1], chain)]
            else:
                if previous != chain:
                    lines.append(row(orders[i - 3], previous) if last == i - 3 else dots)
                    lines.append(row(orders[i - 2], previous))
                else:
                    lines.append(dots)
                lines.append(row(orders[i - 1], chain))
            last = i
    return lines


def _centred(text: str) -> str:
    return (" " * ((16 - len(text)) // 2) + text)[:16].ljust(16)


def _table(title: str, columns: list[str], orders: list[int], cells: list[list[str]]) -> list[str]:
    rule = " ! ---------- !" + "".join("-" * 16 + "!" for _ in columns)
    head = " ! NUME_ORDRE !" + "".join(_centred(c) + "!" for c in columns)
    dots = " !        ... !" + "".join("      ...       !" for _ in columns)
    body = _compressed(orders, ["".join(c + "!" for c in row) for row in cells],
                       lambda order, chain: f" ! {order:10d} !{chain}", dots)
    return ["", f" {title}", rule, head, rule, *body, rule]


_CELLS = {"I": "       I        ", "R": "       R        ", "K8": "       K8       ",
          "K16": "      K16       ", "K24": "      K24       "}


def _information(modes: Any) -> list[str]:
    """rsinfo (INFO_GENE='OUI'): the orders, the stored fields, the access variables and
    the parameters of the result, with their types."""
    orders = list(range(1, modes.n_modes + 1))
    count = len(orders)
    lines = ["", f" STRUCTURE DU CONCEPT {modes.name:<8} CALCULE POUR "
             + ("1 NUMERO D'ORDRE" if count == 1 else f"{count:10d} NUMEROS D'ORDRE")]
    lines += _table("LISTE DES NOMS SYMBOLIQUES:", ["DEPL"], orders,
                    [[_centred("DEPL_R")] for _ in orders])
    lines += ["", " LISTE DES NOMS DE VARIABLES D'ACCES:"]
    for name in _ACCESS:
        if _TYPES[name] == "R" and mode_parameter(modes, name, 0) is None:
            continue
        lines.append(f"{'':38}{name:<16} DE TYPE  {_TYPES[name]}")
    shown = [name for name in _PARAMETERS if _TYPES[name] != "R"
             or any(mode_parameter(modes, name, j) is not None for j in range(count))]
    cells = [[_CELLS[_TYPES[name]] if _TYPES[name] != "R"
              or mode_parameter(modes, name, j) is not None else " " * 16 for name in shown]
             for j in range(count)]
    lines += _table("LISTE DES NOMS DE PARAMETRES:", shown, orders, cells)
    return lines


def modes_lines(modes: Any, occurrence: dict[str, Any]) -> list[str]:
    """A mode_gene (irgene): with INFO_GENE='OUI' the result's structure (rsinfo); per
    selected order ' ======>', its parameters (irpara) and, unless TOUT_CHAM='NON', its
    DEPL vector under the default sub-title."""
    orders = occurrence.get("NUME_ORDRE")
    selected = [int(o) for o in np.atleast_1d(orders)] if orders is not None else \
        list(range(1, modes.n_modes + 1))
    names = _selected_parameters(occurrence)
    fields = occurrence.get("NOM_CHAM")
    vector = "DEPL" in np.atleast_1d(fields) if fields is not None else \
        occurrence.get("TOUT_CHAM") != "NON"
    lines = _information(modes) if occurrence.get("INFO_GENE") == "OUI" else []
    for order in selected:
        lines += ["", " ======>"]
        if names:
            lines += _parameter_lines(modes, order, names)
        if vector:
            lines += ["", " ------>", *_subtitle(modes, order)]
            lines += vector_lines(modes.numbering, modes.shapes[:, order - 1], occurrence)
    return lines
