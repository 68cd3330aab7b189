"""Beams and bars in the model: sections, frames and element matrices per element.

The numbers come from ``ressort.elements`` (the numerical layer); this module resolves
what a deck gave (AFFE_CARA_ELEM / POUTRE, BARRE, ORIENTATION; AFFE_MATERIAU) to each
element and turns every impossible value into a located diagnostic that names the cell.

Reference semantics kept (elements.md §0.1, §1, §2, §3, §5):

- POUTRE / BARRE occurrences are applied in order; a later one replaces the section of
  an element an earlier one gave. A SEG2 beam without a section, a zero-length beam or
  bar, a zero or negative section value, a material without E/NU (stiffness) or RHO
  (mass) are errors at CALC_MATR_ELEM / ASSEMBLAGE.
- ORIENTATION: ANGL_VRIL and VECT_Y only on segments of non-zero length (they set the
  roll γ); ANGL_NAUT and VECT_X_Y only on points and zero-length segments. Values in
  degrees. Later occurrences overwrite earlier ones (warning when a non-zero angle is
  overwritten).
- Rayleigh damping of a beam or bar: C = AMOR_ALPHA·K + AMOR_BETA·M (AMOR_ALPHA on the
  stiffness).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from ressort.base.concepts import CaraElem, MaterialField, Model, SectionCharacteristic
from ressort.commands.context import RunContext
from ressort.commands.selection import as_floats, as_names, keyword_path, select_cells, select_nodes
from ressort.elements import ElementError, frames

if TYPE_CHECKING:
    from ressort.elements.sections import Section

DISCRETES = ("DIS_T", "DIS_TR")
BEAMS = ("POU_D_E", "POU_D_T")
BARS = ("BARRE", "2D_BARRE")


def element_nodes(model: Model, element: int) -> tuple[int, ...]:
    """Mesh nodes of model element ``element`` (a point element sits on one node)."""
    cell, _ = model.elements[element]
    return (-cell - 1,) if cell < 0 else tuple(model.mesh.cell_nodes[cell])


def element_label(model: Model, element: int) -> str:
    cell = model.elements[element][0]
    if cell < 0:
        return f"point element on node {model.mesh.node_names[-cell - 1]}"
    return f"cell {model.mesh.cell_names[cell]}"


def _axis(model: Model, element: int) -> tuple[float, float, float] | None:
    nodes = element_nodes(model, element)
    if len(nodes) != 2:
        return None
    return frames.axis_angles(model.mesh.coords[nodes[0]], model.mesh.coords[nodes[1]])


def element_angles(model: Model, element: int,
                   angles: dict[int, tuple[float, float, float]]) -> tuple[float, float, float]:
    """(α, β, γ) of an element: ORIENTATION if given, else the default of §1.2."""
    if element in angles:
        return angles[element]
    return _axis(model, element) or (0.0, 0.0, 0.0)


def length(model: Model, element: int) -> float:
    first, second = element_nodes(model, element)
    return float(np.linalg.norm(model.mesh.coords[second] - model.mesh.coords[first]))


# ----------------------------------------------------------------------------- AFFE_CARA_ELEM


def _model_elements(model: Model, occ: dict[str, Any], ctx: RunContext,
                    where: str) -> list[int]:
    by_cell = {cell: i for i, (cell, _) in enumerate(model.elements)}
    found: list[int] = []
    if any(occ.get(k) is not None for k in ("MAILLE", "GROUP_MA")):
        cells = select_cells(model.mesh, {k: occ.get(k) for k in ("MAILLE", "GROUP_MA")},
                             ctx, where)
        found += [by_cell[c] for c in cells if c in by_cell]
    if any(occ.get(k) is not None for k in ("NOEUD", "GROUP_NO")):
        chosen = select_nodes(model.mesh, {k: occ.get(k) for k in ("NOEUD", "GROUP_NO")},
                              ctx, where).nodes
        found += [by_cell[-(n + 1)] for n in chosen if -(n + 1) in by_cell]
    if not found:
        ctx.error("E-CARA-NO-ELEMENT", "this occurrence reaches no element of the model",
                  path=where)
    return list(dict.fromkeys(found))


def _named_values(occ: dict[str, Any], ctx: RunContext, where: str) -> dict[str, float]:
    names, values = as_names(occ.get("CARA")), as_floats(occ.get("VALE"))
    if len(names) != len(values):
        ctx.error("E-CARA-VALUES", f"CARA names {len(names)} value(s), VALE gives "
                  f"{len(values)}", path=f"{where} / VALE", hint="one VALE per CARA name")
    if len(set(names)) != len(names):
        ctx.error("E-CARA-VALUES", "a CARA name is given twice", path=f"{where} / CARA")
    return dict(zip(names, values, strict=True))


def section_of(modelisation: str, item: SectionCharacteristic) -> Section:
    from ressort.elements import sections  # beams and bars only

    timoshenko = modelisation == "POU_D_T"
    section = sections.SECTIONS[item.section](item.values, timoshenko)
    return section if timoshenko else section.euler()


def sections_of(model: Model, family: str, allowed: tuple[str, ...],
                occurrences: list[dict[str, Any]],
                ctx: RunContext) -> dict[int, SectionCharacteristic]:
    """POUTRE or BARRE occurrences resolved to elements (checked values)."""
    from ressort.elements import sections  # beams and bars only

    out: dict[int, SectionCharacteristic] = {}
    for i, occ in enumerate(occurrences):
        where = keyword_path("AFFE_CARA_ELEM", family, i)
        values = _named_values(occ, ctx, where)
        kind = str(occ["SECTION"])
        if kind == "RECTANGLE" and not ({"H", "HY"} & set(values) and {"H", "HZ"} & set(values)):
            ctx.error("E-CARA-SECTION", "SECTION='RECTANGLE' needs H, or HY and HZ",
                      path=f"{where} / CARA")
        if kind == "CERCLE" and "R" not in values:
            ctx.error("E-CARA-SECTION", "SECTION='CERCLE' needs R", path=f"{where} / CARA")
        for element in _model_elements(model, occ, ctx, where):
            modelisation = model.elements[element][1]
            label = element_label(model, element)
            if modelisation not in allowed:
                ctx.error("E-CARA-ELEMENT", f"{family} on the {modelisation} element {label}: "
                          f"{family} is for {' / '.join(allowed)} elements", path=where,
                          hint="check the cells of this occurrence and AFFE_MODELE")
            item = SectionCharacteristic(element, family, kind, values)
            try:
                if family == "POUTRE":
                    section_of(modelisation, item)
                else:
                    sections.bar_area(kind, values)
            except ElementError as problem:
                ctx.error("E-CARA-SECTION", f"{label}: {problem}", path=f"{where} / VALE",
                          hint="section sizes are positive; a wall is at most half the side "
                               "(RECTANGLE) or the radius (CERCLE)")
            out[element] = item
    return out


def orientations(model: Model, occurrences: list[dict[str, Any]],
                 ctx: RunContext) -> dict[int, tuple[float, float, float]]:
    """ORIENTATION occurrences: nautical angles per element (radians)."""
    out: dict[int, tuple[float, float, float]] = {}
    counts = {"ANGL_VRIL": 1, "VECT_Y": 3, "ANGL_NAUT": 3, "VECT_X_Y": 6}
    for i, occ in enumerate(occurrences):
        where = keyword_path("AFFE_CARA_ELEM", "ORIENTATION", i)
        cara = str(occ["CARA"])
        if cara not in counts:
            ctx.error("E-NOT-SUPPORTED", f"ORIENTATION CARA '{cara}' is not supported",
                      path=f"{where} / CARA")
        values = as_floats(occ.get("VALE"))
        if len(values) != counts[cara]:
            ctx.error("E-CARA-VALUES", f"{cara} takes {counts[cara]} value(s), VALE gives "
                      f"{len(values)}", path=f"{where} / VALE")
        for element in _model_elements(model, occ, ctx, where):
            axis = _axis(model, element)
            label = element_label(model, element)
            on_axis = cara in ("ANGL_VRIL", "VECT_Y")
            if on_axis != (axis is not None):
                ctx.error("E-CARA-ORIENTATION", f"{cara} on {label}: " + (
                    "it applies to segments of non-zero length" if on_axis else
                    "it applies to points and zero-length segments (a segment takes its "
                    "axis; use ANGL_VRIL or VECT_Y)"), path=f"{where} / CARA")
            if cara == "ANGL_VRIL":
                angles = (axis[0], axis[1], math.radians(values[0]))
            elif cara == "VECT_Y":
                angles = (axis[0], axis[1], frames.roll_from_vector(axis[0], axis[1], values))
            elif cara == "ANGL_NAUT":
                angles = tuple(math.radians(v) for v in values)
            else:
                x_axis = frames.axis_angles(np.zeros(3), np.asarray(values[:3])) or (0., 0., 0.)
                angles = (x_axis[0], x_axis[1],
                          frames.roll_from_vector(x_axis[0], x_axis[1], values[3:]))
            previous = out.get(element)
            if previous is not None and any(a != 0.0 for a in previous):
                ctx.warn("W-CARA-ORIENTATION", f"the angles of {label} are overwritten",
                         path=where)
            out[element] = angles
    return out


# ----------------------------------------------------------------------------- matrices


def _elas(model: Model, element: int, materials: MaterialField | None, needed: tuple[str, ...],
          ctx: RunContext, where: str) -> dict[str, float]:
    cell = model.elements[element][0]
    label = element_label(model, element)
    material = materials.per_cell.get(cell) if materials is not None else None
    if material is None:
        ctx.error("E-MATER-MISSING", f"{label} ({model.elements[element][1]}) has no material",
                  path=f"{where} / CHAM_MATER",
                  hint="give CHAM_MATER=AFFE_MATERIAU(...) covering the beams and bars")
    for key in needed:
        if key not in material.elas:
            what = "a mass matrix" if key == "RHO" else "a stiffness matrix"
            ctx.error("E-MATER-VALUE", f"material {material.name or '?'} of {label} has no "
                      f"ELAS {key}, needed for {what}", path=f"{where} / CHAM_MATER",
                      hint=f"add {key} to DEFI_MATERIAU(ELAS=_F(...))")
    return material.elas


def structural_matrices(model: Model, elements: list[int], family: str,
                        cara: CaraElem | None, materials: MaterialField | None,
                        ctx: RunContext, where: str,
                        with_stiffness: bool = True) -> dict[int, np.ndarray]:
    """Global-frame matrices of beams and bars. ``family``: K, M, MD (lumped) or A.

    Every element is checked first (section, length, material); then the matrices are
    computed in stacks, one per (modelisation, section, material), so that a model of
    10⁵ dofs builds in seconds.
    """
    groups: dict[tuple[Any, ...], list[int]] = {}
    items: dict[tuple[Any, ...], tuple[SectionCharacteristic, dict[str, float]]] = {}
    sizes = _lengths(model, elements)
    for element, size in zip(elements, sizes, strict=True):
        item, elas = _checked(model, element, float(size), family, cara, materials, ctx, where)
        key = (model.elements[element][1], item.section, tuple(sorted(item.values.items())),
               id(elas))
        groups.setdefault(key, []).append(element)
        items[key] = (item, elas)
    out: dict[int, np.ndarray] = {}
    position = {e: i for i, e in enumerate(elements)}
    for key, members in groups.items():
        modelisation = key[0]
        item, elas = items[key]
        lengths = sizes[[position[e] for e in members]]
        try:
            local = _family_matrix(modelisation, item, family, elas, lengths, with_stiffness)
        except ElementError as problem:
            ctx.error("E-ELEMENT-MATRIX", f"{element_label(model, members[0])}: {problem}",
                      path=where)
        angles = _stack_angles(model, members, cara.angles)
        matrices = frames.stack_to_global(local, frames.rotations(angles))
        if modelisation == "2D_BARRE":
            keep = [0, 1, 3, 4]
            matrices = matrices[:, keep][:, :, keep]
        out.update(zip(members, matrices, strict=True))
    return out


def _stack_angles(model: Model, members: list[int],
                  given: dict[int, tuple[float, float, float]]) -> np.ndarray:
    """(α, β, γ) of each member: ORIENTATION where given, else the segment's axis."""
    nodes = np.array([element_nodes(model, e) for e in members], dtype=np.int64)
    coords = model.mesh.coords
    angles = frames.axis_angles_many(coords[nodes[:, 1]] - coords[nodes[:, 0]])
    for row, element in enumerate(members):
        if element in given:
            angles[row] = given[element]
    return angles


def _lengths(model: Model, elements: list[int]) -> np.ndarray:
    nodes = np.array([element_nodes(model, e) for e in elements], dtype=np.int64)
    if nodes.size == 0:
        return np.zeros(0)
    coords = model.mesh.coords
    return np.linalg.norm(coords[nodes[:, 1]] - coords[nodes[:, 0]], axis=1)


def _checked(model: Model, element: int, size: float, family: str, cara: CaraElem | None,
             materials: MaterialField | None, ctx: RunContext,
             where: str) -> tuple[SectionCharacteristic, dict[str, float]]:
    modelisation = model.elements[element][1]
    label = element_label(model, element)
    item = cara.sections.get(element) if cara is not None else None
    if item is None:
        kind = "POUTRE" if modelisation in BEAMS else "BARRE"
        ctx.error("E-CARA-MISSING", f"{label} ({modelisation}) has no section", path=where,
                  hint=f"give it one with AFFE_CARA_ELEM(CARA_ELEM) / {kind}")
    if size == 0.0:
        first, second = (model.mesh.node_names[n] for n in element_nodes(model, element))
        ctx.error("E-ELEMENT-LENGTH", f"{label} ({modelisation}) has zero length (nodes "
                  f"{first} and {second} coincide)", path=where,
                  hint="a beam or bar needs two distinct nodes")
    needed = {"K": ("E", "NU"), "A": ()}.get(family, ("RHO", "E", "NU"))
    elas = _elas(model, element, materials, needed, ctx, where)
    if family == "A":  # Rayleigh: the mass needs RHO, the stiffness E and NU
        if elas.get("AMOR_BETA", 0.0) != 0.0:
            _elas(model, element, materials, ("RHO", "E", "NU"), ctx, where)
        if elas.get("AMOR_ALPHA", 0.0) != 0.0:
            _elas(model, element, materials, ("E", "NU"), ctx, where)
    return item, elas


def _family_matrix(modelisation: str, item: SectionCharacteristic, family: str,
                   elas: dict[str, float], lengths: np.ndarray,
                   with_stiffness: bool) -> np.ndarray:
    """Local matrices (n, d, d) of one stack; Rayleigh C = AMOR_ALPHA·K + AMOR_BETA·M."""
    if family != "A":
        return _local(modelisation, item, family, elas, lengths)
    dofs = {"2D_BARRE": 6, "BARRE": 6}.get(modelisation, 12)
    damping = np.zeros((len(lengths), dofs, dofs))
    alpha, beta = elas.get("AMOR_ALPHA", 0.0), elas.get("AMOR_BETA", 0.0)
    if beta != 0.0:
        damping = damping + beta * _local(modelisation, item, "M", elas, lengths)
    if with_stiffness and alpha != 0.0:
        damping = damping + alpha * _local(modelisation, item, "K", elas, lengths)
    return damping


def _local(modelisation: str, item: SectionCharacteristic, family: str,
           elas: dict[str, float], size: np.ndarray) -> np.ndarray:
    from ressort.elements import beam, sections  # beams and bars only

    young, poisson = elas["E"], elas["NU"]
    if modelisation in BEAMS and family in ("G", "KG"):  # MECA_GYRO, RIGI_GYRO
        from ressort.elements import gyroscopic

        build = gyroscopic.beam_gyroscopic if family == "G" else gyroscopic.beam_rigi_gyro
        return build(section_of(modelisation, item), elas["RHO"], poisson, size,
                     modelisation == "POU_D_T")
    if family in ("G", "KG"):  # a bar spins nothing
        return np.zeros((len(size), 6, 6))
    if modelisation in BEAMS:
        section = section_of(modelisation, item)
        if family == "K":
            return beam.stiffness(section, young, poisson, size)
        if family == "M":
            return beam.consistent_mass(section, young, poisson, elas["RHO"], size)
        return beam.lumped_mass(section, elas["RHO"], size)
    area = sections.bar_area(item.section, item.values)
    if family == "K":
        return beam.bar_stiffness(area, young, size)
    if family == "M":
        return beam.bar_consistent_mass(area, elas["RHO"], size)
    return beam.bar_lumped_mass(area, elas["RHO"], size)


def total_mass(model: Model, element: int, cara: CaraElem | None,
               materials: MaterialField | None) -> float:
    """ρ A L of a beam or bar (0 when it cannot be computed), for MASS_EFFE_UN."""
    from ressort.elements import sections  # beams and bars only

    item = cara.sections.get(element) if cara is not None else None
    cell = model.elements[element][0]
    material = materials.per_cell.get(cell) if materials is not None else None
    if item is None or material is None or "RHO" not in material.elas:
        return 0.0
    modelisation = model.elements[element][1]
    area = (section_of(modelisation, item).A if modelisation in BEAMS
            else sections.bar_area(item.section, item.values))
    return material.elas["RHO"] * area * length(model, element)
