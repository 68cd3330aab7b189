"""REST_GENE_PHYS: modal transient → physical fields u = Φ q.

The requested instants come from LIST_INST / INST (interpolated linearly between the
archived instants with INTERPOL='LIN', or matched among them with INTERPOL='NON'
within PRECISION/CRITERE), NUME_ORDRE (the order numbers of the transient, i.e. its
stored ORDRE column: the step number of each archived instant, as the reference code
numbers them) or TOUT_INST / TOUT_ORDRE (every archived instant). Order numbers of
the result follow the requested order from 1, or from 0 when archived instants were
picked (INTERPOL='NON') starting at the first archived one, as the reference numbers
them (seismic_phys_harm.md §1.7). Only the rows needed are read from the store.

NOEUD / GROUP_NO / MAILLE / GROUP_MA restrict the result to part of the mesh
(longtail_commands.md §2): the union of the nodes named and of the named cells' nodes,
in mesh order whatever the deck's order, each with the components the basis's numbering
carries there, in catalogue order. The fields get a numbering of their own (``part_of``
names the whole one); their values are the whole restitution's at those dofs.

The older REST_BASE_PHYS arrives here as REST_GENE_PHYS through the dialect rule
``rest-base-phys``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import (
    COMPONENTS,
    DofNumbering,
    GeneralizedNumbering,
    GeneralizedTransient,
    ModalBasis,
    PhysicalTransient,
)
from ressort.commands import implements, seismic
from ressort.commands.context import RunContext
from ressort.commands.selection import has_any, select_nodes

_PART = ("NOEUD", "GROUP_NO", "MAILLE", "GROUP_MA")


@implements("REST_GENE_PHYS")
def rest_gene_phys(args: dict[str, Any], ctx: RunContext) -> PhysicalTransient | ModalBasis:
    result: GeneralizedTransient = args["RESU_GENE"]
    if getattr(result, "type_name", "") == "harm_gene":
        from ressort.commands.harmonic_results import rest_harmonic

        return rest_harmonic(args, ctx, part_of_numbering)
    if getattr(result, "type_name", "") == "mode_gene":
        return _restored_modes(args, result, ctx)
    basis: ModalBasis = args.get("MODE_MECA") or result.basis
    if basis.n_modes != result.basis.n_modes:
        ctx.error("E-REST-BASIS", f"MODE_MECA has {basis.n_modes} modes, the transient "
                  f"{result.basis.n_modes}", path=f"{ctx.current_command} / MODE_MECA")
    fields = args.get("NOM_CHAM", ("DEPL", "VITE", "ACCE"))  # absent with TOUT_CHAM='OUI'
    fields = (fields,) if isinstance(fields, str) else tuple(fields)
    if "NOM_CHAM" not in args and args.get("ACCE_MONO_APPUI") is not None:
        fields += ("ACCE_ABSOLU",)  # TOUT_CHAM with a ground acceleration
    if "ACCE_ABSOLU" in fields and args.get("ACCE_MONO_APPUI") is None:
        ctx.error("E-REST-ACCE-ABSOLU", "NOM_CHAM='ACCE_ABSOLU' needs the ground acceleration "
                  "ACCE_MONO_APPUI (with DIRECTION)", path=f"{ctx.current_command} / NOM_CHAM",
                  hint="give ACCE_MONO_APPUI=the accelerogram and DIRECTION=(...)")
    archived = SortedColumn(result, "INST")
    if len(archived) == 0:
        ctx.error("E-REST-EMPTY", f"the transient {result.name} holds no archived instant")
    outside: list[float] = []
    instants, lower, weight = _requested(args, result, archived, ctx, outside)
    needed = np.unique(np.concatenate([lower, np.minimum(lower + 1, len(archived) - 1)]))
    numbering, shapes = basis.numbering, basis.shapes
    if has_any(args, _PART):
        numbering, rows = part_of_numbering(basis.numbering, args, ctx)
        shapes = shapes[rows]
    restored: dict[str, np.ndarray] = {}
    for name in fields:
        rows = result.rows("ACCE" if name == "ACCE_ABSOLU" else name, needed)
        position = {int(index): k for k, index in enumerate(needed)}
        below = rows[[position[int(i)] for i in lower]]
        above = rows[[position[int(min(i + 1, len(archived) - 1))] for i in lower]]
        generalized = below + weight[:, None] * (above - below)
        restored[name] = generalized @ shapes.T
        if "OUI" in (args.get("MULT_APPUI"), args.get("CORR_STAT")):
            restored[name] += seismic.support_part(result, name, instants,
                                                               numbering, ctx)
        if name == "ACCE_ABSOLU":
            restored[name] += seismic.ground_part(args, instants, numbering, ctx)
    picked = "NUME_ORDRE" in args or args.get("INTERPOL", "NON") == "NON"
    first_order = 0 if picked and len(lower) and int(lower[0]) == 0 else 1
    return PhysicalTransient(numbering=numbering, instants=instants, fields=restored,
                             outside=tuple(outside), first_order=first_order)


def _restored_modes(args: dict[str, Any], modes: Any, ctx: RunContext) -> ModalBasis:
    """A mode_gene of matrices projected on a modal basis → physical modes φ = Φ q
    (mode_meca), with the frequencies and the generalized masses and stiffnesses of the
    mode_gene; every order (TOUT_ORDRE) or those of NUME_ORDRE; DEPL only."""
    command = ctx.current_command
    if not isinstance(modes.numbering, GeneralizedNumbering):
        ctx.error("E-REST-BASIS", f"{modes.name} holds modes of a generalized model: "
                  "REST_SOUS_STRUC restores them (on a sub-structure or a skeleton)",
                  path=f"{command} / RESU_GENE")
    basis: ModalBasis = args.get("MODE_MECA") or modes.numbering.basis
    if basis.n_modes != modes.shapes.shape[0]:
        ctx.error("E-REST-BASIS", f"MODE_MECA has {basis.n_modes} vectors, the modes "
                  f"{modes.shapes.shape[0]} coordinates", path=f"{command} / MODE_MECA")
    fields = args.get("NOM_CHAM", "DEPL")
    if tuple(np.atleast_1d(fields)) != ("DEPL",):
        ctx.error("E-REST-FIELD", "a mode_gene holds displacements: NOM_CHAM='DEPL'",
                  path=f"{command} / NOM_CHAM")
    orders = args.get("NUME_ORDRE")
    chosen = np.arange(modes.n_modes) if orders is None else \
        np.asarray([int(o) - 1 for o in np.atleast_1d(orders)], dtype=np.int64)
    if chosen.size and (chosen.min() < 0 or chosen.max() >= modes.n_modes):
        ctx.error("E-REST-ORDER", f"{modes.name} has the orders 1 to {modes.n_modes}",
                  path=f"{command} / NUME_ORDRE")
    numbering, shapes = basis.numbering, basis.shapes @ modes.shapes[:, chosen]
    if has_any(args, _PART):
        numbering, rows = part_of_numbering(basis.numbering, args, ctx)
        shapes = shapes[rows]
    return ModalBasis(
        numbering=numbering, frequencies=modes.frequencies[chosen],
        omega2=modes.omega2[chosen], shapes=shapes, mass_gene=modes.mass_gene[chosen],
        stiffness_gene=modes.stiffness_gene[chosen], normalisation=modes.normalisation,
        stiffness=basis.stiffness, mass=basis.mass,
        extra={"NUME_MODE": np.asarray(modes.extra.get(
            "NUME_MODE", np.arange(1, modes.n_modes + 1)), dtype=np.float64)[chosen]})


def part_of_numbering(whole: DofNumbering, args: dict[str, Any], ctx: RunContext
                      ) -> tuple[DofNumbering, np.ndarray]:
    """The profile of the selected nodes, and the rows of ``whole`` it keeps.

    Nodes in increasing mesh number, each with the components ``whole`` carries there
    in catalogue order (longtail_commands.md §2.2–2.3, trap T4): the deck's order of
    names never matters. Blocked dofs stay (their value is 0, as in the whole field).
    """
    mesh = whole.model.mesh
    selected = select_nodes(mesh, args, ctx, ctx.current_command).nodes
    chosen = set(selected)
    rank = {c: k for k, c in enumerate(COMPONENTS)}
    rows = sorted((i for i, (node, _) in enumerate(whole.dofs) if node in chosen),
                  key=lambda i: (whole.dofs[i][0], rank.get(whole.dofs[i][1], len(rank))))
    if not rows:
        names = ", ".join(mesh.node_names[n] for n in selected[:5])
        ctx.error("E-REST-PART", f"the selected node(s) {names or '(none)'} carry no dof "
                  "of the modal basis", hint="select nodes of the model",
                  path=ctx.current_command)
    index = np.asarray(rows, dtype=np.int64)
    part = DofNumbering(model=whole.model, dofs=[whole.dofs[i] for i in rows],
                        blocked=np.asarray(whole.blocked)[index].copy(),
                        imposed_values=np.asarray(whole.imposed_values)[index].copy(),
                        part_of=whole)
    return part, index


def _requested(args: dict[str, Any], result: GeneralizedTransient, archived: SortedColumn,
               ctx: RunContext, outside: list[float]
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Requested instants, index of the archived instant at or below each, and weights."""
    command = ctx.current_command
    count = len(archived)
    if "NUME_ORDRE" in args:
        stored = SortedColumn(result, "ORDRE")
        wanted_orders = np.atleast_1d(np.asarray(args["NUME_ORDRE"], dtype=np.int64))
        rows = np.minimum(stored.searchsorted(wanted_orders, "left"), len(stored) - 1)
        found = stored.at(rows)
        for order, there in zip(wanted_orders.tolist(), found.tolist(), strict=True):
            if int(there) != order:
                ctx.error("E-REST-ORDRE", f"order number {order} was not archived",
                          hint=f"the archived order numbers are {_sample(stored)}",
                          path=f"{command} / NUME_ORDRE")
        lower = np.asarray(rows, dtype=np.int64)
        return archived.at(lower), lower, np.zeros(len(lower))
    if "LIST_INST" in args:
        keyword = "LIST_INST"
        wanted = np.asarray(args["LIST_INST"].values, dtype=np.float64)
    elif "INST" in args:
        keyword = "INST"
        wanted = np.atleast_1d(np.asarray(args["INST"], dtype=np.float64))
    else:  # TOUT_INST / TOUT_ORDRE: every instant (the result holds them all anyway)
        return archived.all(), np.arange(count), np.zeros(count)
    path = f"{command} / {keyword}"
    if args.get("INTERPOL", "NON") == "LIN":
        return _interpolation_points(wanted, archived, args, ctx, path, outside)
    return _matching_points(wanted, archived, args, ctx, path, outside)


def _outside_interval(wanted: np.ndarray, archived: SortedColumn, ctx: RunContext,
                      path: str, outside: list[float], tolerance: np.ndarray) -> np.ndarray:
    """Mask of the instants outside the computed interval, with W-REST-INST-OUTSIDE.

    The reference code's interpolation returned an error flag there that its caller
    ignored, and restored the nearest end of the interval; real decks ask for instants
    a little past the end of their transient. Ressort does the same, with a warning;
    TEST_RESU refuses to test such an instant (the reference never tested one).
    """
    first, last = archived.first, archived.last
    mask = (wanted < first - tolerance) | (wanted > last + tolerance)
    if mask.any():
        shown = ", ".join(repr(float(t)) for t in wanted[mask][:5])
        more = f" and {int(mask.sum()) - 5} more" if mask.sum() > 5 else ""
        ctx.warn("W-REST-INST-OUTSIDE", f"instant(s) {shown}{more} outside the computed "
                 f"interval [{first!r}, {last!r}]: the fields of the nearest end are restored "
                 "there, as the reference code did", path=path,
                 hint="TEST_RESU cannot test these instants; compute the transient up to "
                      "the last instant wanted")
        outside.extend(float(t) for t in wanted[mask])
    return mask


def _sample(column: SortedColumn) -> str:
    count = len(column)
    if count > 5:
        shown = ", ".join(str(int(v)) for v in column.at(np.arange(4)))
        return f"{shown}, …, {int(column.last)}"
    return ", ".join(str(int(v)) for v in column.all())


def _interpolation_points(wanted: np.ndarray, archived: SortedColumn, args: dict[str, Any],
                          ctx: RunContext, path: str, outside: list[float]
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """INTERPOL='LIN', as the reference's extrac: an instant within PRECISION (CRITERE) of
    the first or the last archived instant takes that record (relative: of that
    instant, so 0 needs an exact 0); any other one inside is interpolated linearly."""
    precision = float(args.get("PRECISION", 1.0e-6))
    relative = args.get("CRITERE", "RELATIF") == "RELATIF"
    first, last = archived.first, archived.last
    p_first = precision * abs(first) if relative else precision
    p_last = precision * abs(last) if relative else precision
    at_first, at_last = np.abs(wanted - first) <= p_first, np.abs(wanted - last) <= p_last
    tolerance = np.where(wanted < first, p_first, p_last)
    _outside_interval(wanted, archived, ctx, path, outside, tolerance)
    lower = np.clip(archived.searchsorted(wanted, "right") - 1, 0, len(archived) - 1)
    lower = np.where(at_first, 0, np.where(at_last, len(archived) - 1, lower))
    upper = np.minimum(lower + 1, len(archived) - 1)
    at_lower, at_upper = archived.at(lower), archived.at(upper)
    span = at_upper - at_lower
    with np.errstate(invalid="ignore", divide="ignore"):
        weight = np.where(span > 0, (wanted - at_lower) / span, 0.0)
    weight = np.where(at_first | at_last, 0.0, weight)
    return wanted, lower, np.clip(weight, 0.0, 1.0)


def _matching_points(wanted: np.ndarray, archived: SortedColumn, args: dict[str, Any],
                     ctx: RunContext, path: str, outside: list[float]
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    precision = float(args.get("PRECISION", 1.0e-6))
    relative = args.get("CRITERE", "RELATIF") == "RELATIF"
    tolerances = np.where(relative & (wanted != 0.0), precision * np.abs(wanted), precision)
    beyond = _outside_interval(wanted, archived, ctx, path, outside, tolerances)
    lower = np.empty(len(wanted), dtype=np.int64)
    count = len(archived)
    above = np.minimum(archived.searchsorted(wanted, "left"), count - 1)
    below = np.maximum(above - 1, 0)
    values_above, values_below = archived.at(above), archived.at(below)
    first, last = archived.first, archived.last
    for k, t in enumerate(wanted):
        # the nearest archived instant (the earlier one on a tie, as argmin gives)
        if abs(values_below[k] - t) <= abs(values_above[k] - t):
            nearest, value = int(below[k]), float(values_below[k])
        else:
            nearest, value = int(above[k]), float(values_above[k])
        if beyond[k]:
            lower[k] = nearest  # the nearest end of the interval
            continue
        if abs(value - t) > tolerances[k]:
            inside = first <= t <= last
            ctx.error("E-REST-INST", f"instant {float(t)!r} was not archived (nearest "
                      f"{value!r})",
                      hint="use INTERPOL='LIN' to interpolate between archived instants, "
                           "or widen PRECISION" if inside else
                           f"the transient covers [{first!r}, {last!r}]", path=path)
        lower[k] = nearest
    instants = archived.at(lower)
    instants[beyond] = wanted[beyond]  # labelled with the instant asked for
    return instants, lower, np.zeros(len(wanted))


class SortedColumn:
    """An increasing column of a transient (INST, ORDRE), searched without loading it.

    A stored transient of 10⁷ archived instants has an 80 MB time column; this keeps one
    value every ``STRIDE`` rows in memory and reads one block of ``STRIDE`` rows per
    searched value, so memory does not grow with the run's length.
    """

    STRIDE = 1 << 16

    def __init__(self, result: GeneralizedTransient, name: str):
        self._result, self._name = result, name
        if result.columns is not None:
            self._values: np.ndarray | None = np.asarray(result.columns[name])
            self._count = len(self._values)
        else:
            self._values = None
            self._count = int(result.reader.shape(name)[0])
        starts = np.arange(0, self._count, self.STRIDE)
        self._sparse = self.at(starts) if self._values is None else self._values[starts]

    def __len__(self) -> int:
        return self._count

    @property
    def first(self) -> float:
        return self.at(np.zeros(1, dtype=np.int64))[0].item()

    @property
    def last(self) -> float:
        return self.at(np.array([self._count - 1]))[0].item()

    def all(self) -> np.ndarray:
        if self._values is not None:
            return self._values.copy()
        return np.asarray(self._result.reader.rows(self._name, 0, self._count))

    def at(self, indices: np.ndarray) -> np.ndarray:
        """Values at ``indices`` (any order, repeats allowed)."""
        indices = np.asarray(indices, dtype=np.int64)
        if self._values is not None:
            return self._values[indices]
        unique, back = np.unique(indices, return_inverse=True)
        return self._result.rows(self._name, unique)[back]

    def searchsorted(self, wanted: np.ndarray, side: str) -> np.ndarray:
        """``np.searchsorted(column, wanted, side)``, one block read per value."""
        wanted = np.atleast_1d(np.asarray(wanted))
        if self._values is not None:
            return np.searchsorted(self._values, wanted, side=side)
        blocks = np.maximum(np.searchsorted(self._sparse, wanted, side=side) - 1, 0)
        positions = np.empty(len(wanted), dtype=np.int64)
        for block in np.unique(blocks).tolist():
            start = block * self.STRIDE
            values = self._result.reader.rows(self._name, start,
                                              min(start + self.STRIDE, self._count))
            chosen = blocks == block
            positions[chosen] = start + np.searchsorted(values, wanted[chosen], side=side)
        return positions
