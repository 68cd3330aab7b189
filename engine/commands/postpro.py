"""RECU_FONCTION, RECU_GENE, POST_DYNA_MODA_T: functions and tables from a transient
(shared/spec/postpro.md §1.4, §2, §7, §14).

Every value is read from the results file (the transient's stored columns): the
instants from its ``INST`` column — never rebuilt from a step, so a variable-step
transient reads the same way — and the choc quantities from its ``choc/`` columns:

| PARA_X / PARA_Y | stored column |
|---|---|
| INST | ``INST`` |
| FN | ``choc/FORCE_NORMALE`` |
| FT1, FT2 | ``choc/FORCE_TANGENTIELLE`` (friction along t1, t2) |
| VN | ``choc/VITESSE_NORMALE`` while in contact (``choc/CONTACT``), 0 otherwise |
| VT1, VT2 | ``choc/VITESSE_TANGENTIELLE`` while in contact with friction, 0 otherwise |
| DXLOC, DYLOC, DZLOC | ``choc/POSITION_1`` (or ``POSITION_2`` for the choc's NOEUD_2) |

Functions from a transient get INTERPOL='NON' and PROL 'EXCLU' unless the deck says
otherwise (quirk 1 of §15: they can then be evaluated at their own abscissae only);
then the abscissae are checked (§1.4): decreasing ones are reversed and unordered ones
sorted (with a warning), repeated ones are an error.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.base.concepts import (
    IMPACT_COLUMNS,
    USURE_COLUMNS,
    ComplexFunction,
    Function,
    GeneralizedVector,
    PhysicalTransient,
    Table,
)
from ressort.commands import implements, seismic
from ressort.commands.context import RunContext
from ressort.commands.flambage_table import flambage_rows
from ressort.commands.functions import did_you_mean
from ressort.commands.relation_table import relation_table
from ressort.commands.selection import as_tuple
from ressort.commands.tables import apply_filters
from ressort.functions.evaluate import normalise_interpolation
from ressort.numerics import wear

FORTRAN_EPSILON = 1.4901161193847656e-08  # sqrt(machine epsilon), §1.3


# ----------------------------------------------------------------------------- helpers




def _list_values(value: Any) -> np.ndarray:
    return np.asarray(getattr(value, "values", value), dtype=np.float64)


def _match(stored: np.ndarray, wanted: float, criterion: str, precision: float) -> np.ndarray:
    gaps = np.abs(stored - wanted)
    limit = abs(precision * wanted) if criterion == "RELATIF" else precision
    return np.flatnonzero(gaps <= limit)


def _finish(function: Function, args: dict[str, Any], ctx: RunContext) -> Function:
    """User attribute overrides, then the monotonicity treatment of §1.4."""
    if "INTERPOL" in args:
        function.interpolation = normalise_interpolation(args["INTERPOL"])
    for keyword, attribute in (("NOM_PARA", "parameter"), ("NOM_RESU", "result"),
                               ("PROL_GAUCHE", "left"), ("PROL_DROITE", "right")):
        if keyword in args:
            setattr(function, attribute, str(args[keyword]))
    x = np.asarray(function.abscissae, dtype=np.float64)
    if x.size <= 1:
        return function
    steps = np.diff(x)
    if (steps > 0).all():
        return function
    if (steps < 0).all():
        ctx.warn("W-RECU-ORDER", "the abscissae decrease: the points are reversed",
                 path="RECU_FONCTION")
        function.abscissae = x[::-1].copy()
        function.ordinates = np.asarray(function.ordinates)[::-1].copy()
        return function
    if (steps == 0).any() or np.unique(x).size != x.size:
        repeated = float(x[np.flatnonzero(np.diff(np.sort(x)) == 0)[0]]) \
            if np.unique(x).size != x.size else float(x[np.flatnonzero(steps == 0)[0]])
        ctx.error("E-RECU-ORDER", f"the abscissae ({function.parameter}) repeat the value "
                  f"{repeated:.10g}: a function needs distinct abscissae",
                  hint="choose another PARA_X, or select instants (LIST_PARA, LIST_INST)",
                  path="RECU_FONCTION")
    ctx.warn("W-RECU-ORDER", f"the abscissae ({function.parameter}) are not monotonic: "
             "the points are sorted by abscissa", path="RECU_FONCTION")
    order = np.argsort(x, kind="stable")
    function.abscissae = x[order]
    function.ordinates = np.asarray(function.ordinates)[order]
    return function


# ----------------------------------------------------------------------------- instants


def select_rows(instants: np.ndarray, orders: np.ndarray, args: dict[str, Any],
                ctx: RunContext, path: str) -> tuple[np.ndarray, np.ndarray | None]:
    """(rows, requested instants) — rows of the archive, or, with INTERP_NUME='LIN',
    the requested instants to interpolate at (rows then None)."""
    criterion = str(args.get("CRITERE", "RELATIF"))
    precision = float(args.get("PRECISION", 1e-6))
    if "NUME_ORDRE" in args or "LIST_ORDRE" in args:
        wanted = [int(n) for n in (as_tuple(args.get("NUME_ORDRE"))
                                   or np.asarray(args["LIST_ORDRE"].values).tolist())]
        rows = []
        for number in wanted:
            hits = np.flatnonzero(orders == number)
            if hits.size == 0:
                ctx.error("E-RECU-ORDER", f"order number {number} is not archived "
                          f"(orders {int(orders[0])} to {int(orders[-1])})",
                          path=f"{path} / NUME_ORDRE")
            rows.append(int(hits[0]))
        return np.asarray(rows, dtype=np.int64), None
    if "INST" in args or "LIST_INST" in args:
        wanted_t = (np.asarray(as_tuple(args["INST"]), dtype=np.float64) if "INST" in args
                    else _list_values(args["LIST_INST"]))
        if args.get("INTERP_NUME") == "LIN":
            return np.zeros(0, dtype=np.int64), wanted_t
        rows = []
        for tau in wanted_t.tolist():
            hits = _match(instants, tau, criterion, precision)
            if hits.size == 0:
                nearest = instants[np.argmin(np.abs(instants - tau))]
                ctx.error("E-RECU-INST", f"no archived instant matches {tau:.10g} within "
                          f"{'a relative' if criterion == 'RELATIF' else 'an absolute'} "
                          f"{precision:g} (nearest: {nearest:.10g})",
                          hint="archive that instant, widen PRECISION, or give "
                               "INTERP_NUME='LIN'", path=f"{path} / INST")
            if hits.size > 1:
                ctx.error("E-RECU-INST", f"{hits.size} archived instants match {tau:.10g}",
                          hint="narrow PRECISION", path=f"{path} / PRECISION")
            rows.append(int(hits[0]))
        return np.asarray(rows, dtype=np.int64), None
    return np.arange(instants.size, dtype=np.int64), None


def interpolate_rows(instants: np.ndarray, values: np.ndarray, wanted: np.ndarray,
                     criterion: str, precision: float, ctx: RunContext, path: str
                     ) -> np.ndarray:
    """Values at requested instants by linear interpolation in time (extrac, §2.1)."""
    t1, tn = float(instants[0]), float(instants[-1])
    p1 = precision * t1 if criterion == "RELATIF" else precision
    pn = precision * tn if criterion == "RELATIF" else precision
    out = np.empty((wanted.size, *values.shape[1:]))
    for k, tau in enumerate(wanted.tolist()):
        if abs(tau - t1) <= abs(p1):
            out[k] = values[0]
        elif abs(tau - tn) <= abs(pn):
            out[k] = values[-1]
        elif tau < t1 or tau > tn:
            ctx.error("E-RECU-INST", f"instant {tau:.10g} is outside the archived range "
                      f"[{t1:.10g}, {tn:.10g}]", path=f"{path} / INST")
        else:
            i = int(np.searchsorted(instants, tau, side="right")) - 1
            alpha = (tau - instants[i]) / (instants[i + 1] - instants[i])
            out[k] = (1.0 - alpha) * values[i] + alpha * values[i + 1]
    return out


# ----------------------------------------------------------------------------- RECU_FONCTION


@implements("RECU_FONCTION")
def recu_fonction(args: dict[str, Any], ctx: RunContext) -> Function:
    """A function of time (or of a choc quantity) from a result or a table."""
    source = args.get("RESU_GENE", args.get("RESULTAT"))
    if getattr(source, "type_name", "") in ("harm_gene", "dyna_harmo"):
        from ressort.commands.harmonic_results import recu_harmonic

        return _finish(recu_harmonic(args, ctx), args, ctx)
    if "NOEUD_CHOC" in args or "GROUP_NO_CHOC" in args:
        function = _from_chocs(args, ctx)
    elif getattr(args.get("RESU_GENE"), "type_name", "") == "mode_gene":
        function = _from_generalized_modes(args, ctx)
    elif "RESU_GENE" in args:
        function = _from_generalized(args, ctx)
    elif "RESULTAT" in args:
        function = _from_physical(args, ctx)
    elif "TABLE" in args:
        function = _from_table(args, ctx)
    else:
        ctx.error("E-NOT-SUPPORTED", "RECU_FONCTION reads RESU_GENE, RESULTAT or TABLE in "
                  "Ressort")
    return _finish(function, args, ctx)


def _transient(args: dict[str, Any], ctx: RunContext) -> Any:
    source = args["RESU_GENE"]
    if getattr(source, "type_name", "") != "tran_gene":
        ctx.error("E-NOT-SUPPORTED", f"RECU_FONCTION reads tran_gene generalized results; "
                  f"{source.name} is a {source.type_name}", path="RECU_FONCTION / RESU_GENE")
    return source


def _archived_steps(result: Any, count: int) -> np.ndarray:
    """The step that led to each archived instant: the ``PAS`` column a transient
    streams (variable with the adaptive and RUNGE_KUTTA schemes), or the constant
    step of a result held in memory without it."""
    try:
        return np.asarray(result.column("PAS"), dtype=np.float64)
    except KeyError:
        return np.full(count, float(result.step))


def _component_dof(numbering: Any, args: dict[str, Any], ctx: RunContext, path: str,
                   where: str = "") -> int:
    """The dof of NOEUD/GROUP_NO + NOM_CMP in ``numbering`` (E-RECU-CMP when absent)."""
    mesh = numbering.model.mesh
    node = _node_index(mesh, args, ctx, path)
    component = str(args["NOM_CMP"])
    dof = numbering.index(node, component)
    if dof is None:
        ctx.error("E-RECU-CMP", f"component '{component}' does not exist at node "
                  f"{mesh.node_names[node]}{where}", path=f"{path} / NOM_CMP")
    return dof


def _node_index(mesh: Any, args: dict[str, Any], ctx: RunContext, path: str,
                node_key: str = "NOEUD", group_key: str = "GROUP_NO") -> int:
    if node_key in args:
        name = str(args[node_key])
        if name not in mesh.node_names:
            ctx.error("E-RECU-NODE", f"node '{name}' is not in the mesh",
                      hint=did_you_mean(name, list(mesh.node_names)),
                      path=f"{path} / {node_key}")
        return mesh.node_index(name)
    group = str(args[group_key])
    members = mesh.groups_no.get(group)
    if not members:
        ctx.error("E-RECU-NODE", f"node group '{group}' is not in the mesh (or is empty)",
                  hint=did_you_mean(group, list(mesh.groups_no)), path=f"{path} / {group_key}")
    if len(members) > 1:
        ctx.warn("W-RECU-GROUP", f"node group '{group}' holds {len(members)} nodes: its first "
                 f"node {mesh.node_names[members[0]]} is used", path=f"{path} / {group_key}")
    return int(members[0])


def _from_generalized(args: dict[str, Any], ctx: RunContext) -> Function:
    path = "RECU_FONCTION"
    result = _transient(args, ctx)
    field = str(args.get("NOM_CHAM", "DEPL"))
    instants = np.asarray(result.instants, dtype=np.float64)
    orders = np.asarray(result.column("ORDRE"))
    rows, wanted = select_rows(instants, orders, args, ctx, path)
    if field == "PTEM":
        values = _archived_steps(result, instants.size)[:, None]
        weights = np.ones(1)
    else:
        values = None
        if "NUME_CMP_GENE" in args:
            number = int(args["NUME_CMP_GENE"])
            n_modes = result.basis.n_modes
            if not 1 <= number <= n_modes:
                ctx.error("E-RECU-GENE", f"NUME_CMP_GENE={number} does not exist: "
                          f"{result.name} has generalized coordinates 1 to {n_modes}",
                          path=f"{path} / NUME_CMP_GENE")
            weights = np.zeros(n_modes)
            weights[number - 1] = 1.0
        elif "NOM_CMP" in args and ("NOEUD" in args or "GROUP_NO" in args):
            basis = result.basis
            dof = _component_dof(basis.numbering, args, ctx, path, " in the modal basis")
            weights = np.asarray(basis.shapes[dof], dtype=np.float64)
        else:
            ctx.error("E-RECU-GENE", "say what to extract: NUME_CMP_GENE, or NOEUD (or "
                      "GROUP_NO) with NOM_CMP", path=path)
        values = np.asarray(result.column(field), dtype=np.float64)
    series = values @ weights
    if wanted is not None:
        x = wanted
        criterion = str(args.get("CRITERE", "RELATIF"))
        precision = float(args.get("PRECISION", 1e-6))
        if field == "PTEM":
            y = _time_steps_at(instants, series, wanted, criterion, precision, ctx, path)
        else:
            y = interpolate_rows(instants, series, wanted, criterion, precision, ctx, path)
    else:
        x, y = instants[rows], series[rows]
    node = None
    if ("MULT_APPUI" in args or "CORR_STAT" in args or "ACCE_MONO_APPUI" in args) and (
            "NOEUD" in args or "GROUP_NO" in args):
        node = _node_index(result.basis.numbering.model.mesh, args, ctx, path)
    y, label = seismic.extracted_support_motion(args, result, field, np.asarray(x, dtype=float),
                                                np.asarray(y, dtype=float), node, ctx)
    return Function(parameter="INST", result=label or field[:4],
                    abscissae=np.asarray(x, dtype=float),
                    ordinates=np.asarray(y, dtype=float), interpolation=("NON", "NON"))


def _time_steps_at(instants: np.ndarray, steps: np.ndarray, wanted: np.ndarray,
                   criterion: str, precision: float, ctx: RunContext, path: str) -> np.ndarray:
    """PTEM at requested instants, as the reference's rfrgen/extrac give it (postpro.md
    §2.1): interpolated on the first N−2 archived instants only; a requested instant
    past them (but inside the archive) keeps the value of the instant before it (the
    first one: 0), the reference's extrac leaving its output untouched there. An
    instant outside the archive itself is an error, as for the other fields."""
    interpolate_rows(instants, steps, wanted, criterion, precision, ctx, path)  # the range
    kept = max(instants.size - 2, 1)
    last = float(instants[kept - 1])
    tolerance = abs(precision * last) if criterion == "RELATIF" else precision
    out = np.zeros((wanted.size, *steps.shape[1:]))
    held = [k for k, tau in enumerate(wanted.tolist()) if tau > last + tolerance]
    inside = np.setdiff1d(np.arange(wanted.size), held)
    if inside.size:
        out[inside] = interpolate_rows(instants[:kept], steps[:kept], wanted[inside],
                                       criterion, precision, ctx, path)
    for k in held:
        out[k] = out[k - 1] if k > 0 else 0.0
    if held:
        ctx.warn("W-RECU-PTEM-HELD", f"{len(held)} requested instant(s) from "
                 f"{wanted[held[0]]:.10g} lie past the archived instant {last:.10g}, the "
                 "last one PTEM interpolates on (the reference's N−2): each keeps the value "
                 "of the instant before it, as the reference gives", path=f"{path} / INST",
                 hint="request instants up to that one, or read PTEM without INTERP_NUME")
    return out


def _from_generalized_modes(args: dict[str, Any], ctx: RunContext) -> Function:
    """RECU_FONCTION on a mode_gene (the reference's RFMGE1), a function of FREQ:
    NOM_PARA_RESU gives a parameter of each mode (MASS_GENE...) against its frequency,
    NUME_CMP_GENE the k-th modal (non-Lagrange) coordinate of each mode. The reference
    writes both with its ordinates one place off (its ordinate block starts at n − 1, not
    n, and the two branches index it from 0 and from 1), and the decks test those values:
    NOM_PARA_RESU gives the points (f_1, p_2) ... (f_n−1, p_n), (f_n, 0); NUME_CMP_GENE
    the points (0, f_n), (f_1, v_2) ... (f_n−1, v_n)."""
    from ressort.commands.harmonic_results import frequency_rows

    path = "RECU_FONCTION"
    modes = args["RESU_GENE"]
    frequencies = np.asarray(modes.frequencies, dtype=np.float64)
    orders = np.arange(1, modes.n_modes + 1)
    rows = frequency_rows(frequencies, args, ctx, path, orders)
    x = frequencies[rows]
    if "NOM_PARA_RESU" in args:
        name = str(args["NOM_PARA_RESU"])
        if name not in modes.parameter_names():
            ctx.error("E-RECU-PARA", f"{modes.name} has no parameter '{name}'",
                      hint=f"it has {', '.join(modes.parameter_names())}",
                      path=f"{path} / NOM_PARA_RESU")
        y = np.asarray([modes.parameter(name, int(r) + 1) for r in rows], dtype=np.float64)
        return Function(parameter="FREQ", result=name, abscissae=x,
                        ordinates=np.concatenate((y[1:], [0.0])), interpolation=("NON", "NON"))
    if "NUME_CMP_GENE" not in args:
        ctx.error("E-RECU-GENE", "on a mode_gene, give NOM_PARA_RESU or NUME_CMP_GENE",
                  path=path)
    field = str(args.get("NOM_CHAM", "DEPL"))
    if field != "DEPL":
        ctx.error("E-RECU-FIELD", f"{modes.name} holds the field DEPL only",
                  path=f"{path} / NOM_CHAM")
    modal = getattr(modes.numbering, "modal", None)
    equations = (np.flatnonzero(modal) if modal is not None
                 else np.arange(modes.shapes.shape[0]))
    number = int(args["NUME_CMP_GENE"])
    if not 1 <= number <= equations.size:
        ctx.error("E-RECU-GENE", f"NUME_CMP_GENE={number} does not exist: {modes.name} has "
                  f"generalized coordinates 1 to {equations.size}",
                  path=f"{path} / NUME_CMP_GENE")
    values = np.asarray(modes.shapes, dtype=np.float64)[equations[number - 1], rows]
    shifted_x = np.concatenate(([0.0], x[:-1]))
    shifted_y = np.concatenate((x[-1:], values[1:]))
    return Function(parameter="FREQ", result=field, abscissae=shifted_x,
                    ordinates=shifted_y, interpolation=("NON", "NON"))


def choc_index(result: Any, node: str, label: str | None, ctx: RunContext,
               path: str) -> tuple[int, int]:
    """(choc index, 1 or 2: which node of the choc) for NOEUD_CHOC (+ INTITULE), §2.2."""
    chocs = result.chocs
    if label is not None:
        for c, choc in enumerate(chocs):
            if choc.label == label:
                if node == choc.node_1:
                    return c, 1
                if node == choc.node_2:
                    return c, 2
                ctx.error("E-RECU-CHOC", f"choc '{label}' links {choc.node_1}"
                          f"{' and ' + choc.node_2 if choc.node_2 else ''}, not {node}",
                          path=f"{path} / INTITULE")
        ctx.error("E-RECU-CHOC", f"{result.name} has no choc named '{label}'",
                  hint=did_you_mean(label, [c.label for c in chocs])
                  or f"its chocs: {', '.join(c.label for c in chocs) or 'none'}",
                  path=f"{path} / INTITULE")
    for c, choc in enumerate(chocs):
        if choc.node_1 == node:
            return c, 1
    for c, choc in enumerate(chocs):
        if choc.node_2 == node:
            return c, 2
    ctx.error("E-RECU-CHOC", f"no choc of {result.name} has the node {node}",
              hint=f"the chocs' nodes: {', '.join(c.node_1 for c in chocs) or 'none'}",
              path=f"{path} / NOEUD_CHOC")


def choc_quantity(result: Any, name: str, choc: int, node: int, ctx: RunContext,
                  path: str) -> np.ndarray:
    """One choc quantity (PARA_X / PARA_Y names) at every archived instant."""

    def column(key: str) -> np.ndarray:
        try:
            return np.asarray(result.column(f"choc/{key}"), dtype=np.float64)
        except (KeyError, LookupError, TypeError):
            ctx.error("E-RECU-CHOC", f"{result.name} holds no '{key}' column (a results "
                      "file written by an older Ressort)", path=path)

    if name == "INST":
        return np.asarray(result.instants, dtype=np.float64)
    if name == "FN":
        return column("FORCE_NORMALE")[:, choc]
    if name in ("FT1", "FT2"):
        return column("FORCE_TANGENTIELLE")[:, choc, int(name[-1]) - 1]
    if name == "VN":
        return column("VITESSE_NORMALE")[:, choc] * column("CONTACT")[:, choc]
    if name in ("VT1", "VT2"):
        friction = 1.0 if result.chocs[choc].friction else 0.0
        return (column("VITESSE_TANGENTIELLE")[:, choc, int(name[-1]) - 1]
                * column("CONTACT")[:, choc] * friction)
    if name in ("DXLOC", "DYLOC", "DZLOC"):
        key = "POSITION_1" if node == 1 else "POSITION_2"
        return column(key)[:, choc, "XYZ".index(name[1])]
    ctx.error("E-RECU-PARA", f"'{name}' is not a choc quantity",
              hint=did_you_mean(name, ["INST", "FN", "FT1", "FT2", "VN", "VT1", "VT2",
                                       "DXLOC", "DYLOC", "DZLOC"])
              or "use INST, FN, FT1, FT2, VN, VT1, VT2, DXLOC, DYLOC or DZLOC", path=path)


def fortran_value(x: np.ndarray, y: np.ndarray, v: float, ctx: RunContext, path: str) -> float:
    """Linear interpolation of (x, y) at v by the Fortran rule §1.3 (EXCLU both sides)."""
    n = x.size
    if n == 1:
        if abs((x[0] - v) / v) <= FORTRAN_EPSILON if v != 0 else abs(x[0]) <= FORTRAN_EPSILON:
            return float(y[0])
    elif v <= x[0]:
        if abs(x[0] - v) <= FORTRAN_EPSILON * abs(x[0] - x[1]):
            return float(y[0])
    elif v >= x[-1]:
        if abs(x[-1] - v) <= FORTRAN_EPSILON * abs(x[-1] - x[-2]):
            return float(y[-1])
    else:
        k = int(np.searchsorted(x, v, side="right")) - 1
        return float(y[k] + (y[k + 1] - y[k]) * (v - x[k]) / (x[k + 1] - x[k]))
    ctx.error("E-RECU-INST", f"instant {v:.10g} of LIST_PARA is outside the archived range "
              f"[{x[0]:.10g}, {x[-1]:.10g}]", path=f"{path} / LIST_PARA")


def _from_chocs(args: dict[str, Any], ctx: RunContext) -> Function:
    path = "RECU_FONCTION"
    if "RESU_GENE" not in args:
        ctx.error("E-RECU-CHOC", "NOEUD_CHOC reads the chocs of a transient: give RESU_GENE",
                  path=path)
    result = _transient(args, ctx)
    mesh = result.basis.numbering.model.mesh
    if "NOEUD_CHOC" in args:
        node = str(args["NOEUD_CHOC"])
    else:
        node = mesh.node_names[_node_index(mesh, args, ctx, path, "NOEUD_CHOC",
                                           "GROUP_NO_CHOC")]
    c, which = choc_index(result, node, args.get("INTITULE"), ctx, path)
    para_x, para_y = str(args["PARA_X"]), str(args["PARA_Y"])
    x = choc_quantity(result, para_x, c, which, ctx, f"{path} / PARA_X")
    y = choc_quantity(result, para_y, c, which, ctx, f"{path} / PARA_Y")
    if "LIST_PARA" in args:
        instants = np.asarray(result.instants, dtype=np.float64)
        taus = _list_values(args["LIST_PARA"])
        x = np.array([fortran_value(instants, x, t, ctx, path) for t in taus.tolist()])
        y = np.array([fortran_value(instants, y, t, ctx, path) for t in taus.tolist()])
    return Function(parameter=para_x, result=para_y, abscissae=x.copy(), ordinates=y.copy(),
                    interpolation=("LIN", "LIN"))


def _from_physical(args: dict[str, Any], ctx: RunContext) -> Function:
    path = "RECU_FONCTION"
    result = args["RESULTAT"]
    if not isinstance(result, PhysicalTransient):
        ctx.error("E-NOT-SUPPORTED", f"RECU_FONCTION reads transient physical results "
                  f"(dyna_trans); {result.name} is a {result.type_name}",
                  path=f"{path} / RESULTAT")
    from ressort.store.views import read_back

    result = read_back(result, ctx.store)
    field = str(args["NOM_CHAM"])
    if field not in result.fields:
        ctx.error("E-RECU-FIELD", f"{result.name} holds no field '{field}'",
                  hint=f"it holds {', '.join(result.fields)}; REST_GENE_PHYS(NOM_CHAM=...) "
                       "chooses them", path=f"{path} / NOM_CHAM")
    component = str(args["NOM_CMP"])
    dof = _component_dof(result.numbering, args, ctx, path)
    instants = np.asarray(result.instants, dtype=np.float64)
    series = np.asarray(result.field(field))[:, dof]
    written = ~np.isnan(series)  # CHAM_EXCLU: a field absent at some ranks
    if not written.all():
        instants, series = instants[written], series[written]
        orders = result.order_numbers[written]
    else:
        orders = result.order_numbers
    rows, wanted = select_rows(instants, orders, args, ctx, path)
    if wanted is not None:
        order = np.argsort(instants, kind="stable")
        x = wanted
        y = interpolate_rows(instants[order], series[order], wanted, "ABSOLU",
                             1e-10 * float(instants.max() - instants.min()), ctx, path)
    else:
        rows = np.unique(rows)
        x, y = instants[rows], series[rows]
    return Function(parameter="INST", result=component, abscissae=np.asarray(x, dtype=float),
                    ordinates=np.asarray(y, dtype=float), interpolation=("NON", "NON"))


def _from_table(args: dict[str, Any], ctx: RunContext) -> Function:
    path = "RECU_FONCTION"
    table = args["TABLE"]
    if not isinstance(table, Table):
        ctx.error("E-TABLE-COLUMN", f"{table.name} is not a table of values",
                  path=f"{path} / TABLE")
    rows = apply_filters(table, args.get("FILTRE") or [], ctx, path)
    if "NOM_PARA_TABL" in args:
        column = str(args["NOM_PARA_TABL"])
        cells = [r[column] for r in rows if r.get(column) is not None]
        if len(cells) != 1:
            ctx.error("E-TABLE-FILTER", f"the filters leave {len(cells)} functions in column "
                      f"'{column}': one is needed", path=f"{path} / FILTRE")
        source = ctx.call.namespace.get(str(cells[0]).strip())
        if not isinstance(source, Function):
            ctx.error("E-TABLE-COLUMN", f"'{cells[0]}' does not name a function",
                      path=f"{path} / NOM_PARA_TABL")
        cls = ComplexFunction if isinstance(source, ComplexFunction) else Function
        return cls(parameter=source.parameter, result=source.result,
                   abscissae=np.array(source.abscissae), ordinates=np.array(source.ordinates),
                   interpolation=source.interpolation, left=source.left, right=source.right)
    if "PARA_X" not in args or "PARA_Y" not in args:
        ctx.error("E-RECU-PARA", "give PARA_X and PARA_Y (or NOM_PARA_TABL)", path=path)
    para_x, para_y = str(args["PARA_X"]), str(args["PARA_Y"])
    for keyword, name in (("PARA_X", para_x), ("PARA_Y", para_y)):
        if name not in table.types:
            ctx.error("E-TABLE-COLUMN", f"table {table.name} has no column '{name}'",
                      hint=did_you_mean(name, list(table.columns)), path=f"{path} / {keyword}")
        if table.types[name] not in ("I", "R"):
            ctx.error("E-TABLE-TYPE", f"column '{name}' of table {table.name} is not numeric",
                      path=f"{path} / {keyword}")
    points = [(float(r[para_x]), float(r[para_y])) for r in rows
              if r.get(para_x) is not None and r.get(para_y) is not None]
    if not points:
        ctx.error("E-TABLE-FILTER", f"no row of table {table.name} has both '{para_x}' and "
                  f"'{para_y}'", path=path)
    x, y = (np.asarray(v, dtype=np.float64) for v in zip(*points, strict=True))
    return Function(parameter=para_x, result=para_y, abscissae=x, ordinates=y,
                    interpolation=("NON", "NON"))


# ----------------------------------------------------------------------------- RECU_GENE


@implements("RECU_GENE")
def recu_gene(args: dict[str, Any], ctx: RunContext) -> GeneralizedVector:
    """The generalized vector of NOM_CHAM at INST (interpolated with INTERPOL='LIN')."""
    result = args["RESU_GENE"]
    if getattr(result, "type_name", "") == "harm_gene":
        from ressort.commands.harmonic_results import recu_gene_harmonic

        return recu_gene_harmonic(args, ctx)
    if getattr(result, "type_name", "") != "tran_gene":
        ctx.error("E-NOT-SUPPORTED", "RECU_GENE reads tran_gene results in Ressort",
                  path="RECU_GENE / RESU_GENE")
    field = str(args.get("NOM_CHAM", "DEPL"))
    instants = np.asarray(result.instants, dtype=np.float64)
    tau = float(args["INST"])
    criterion = str(args.get("CRITERE", "RELATIF"))
    precision = float(args.get("PRECISION", 1e-6))
    values = np.asarray(result.column(field), dtype=np.float64)
    if args.get("INTERPOL", "NON") == "LIN":
        vector = interpolate_rows(instants, values, np.array([tau]), criterion, precision,
                                  ctx, "RECU_GENE")[0]
    else:
        hits = _match(instants, tau, criterion, precision)
        if hits.size != 1:
            ctx.error("E-RECU-INST", f"{hits.size} archived instants match {tau:.10g}",
                      hint="give INTERPOL='LIN' to interpolate, or adjust PRECISION",
                      path="RECU_GENE / INST")
        vector = values[hits[0]]
    return GeneralizedVector(basis=result.basis, values=np.array(vector), kind=field)


# ----------------------------------------------------------------------------- POST_DYNA_MODA_T

VARIABLE_STEP_SCHEMES = ("ITMI", "ADAPT_ORDRE1", "ADAPT_ORDRE2", "RUNGE_KUTTA_32",
                         "RUNGE_KUTTA_54")


@implements("POST_DYNA_MODA_T")
def post_dyna_moda_t(args: dict[str, Any], ctx: RunContext) -> Table:
    """Wear (USURE) or impact (IMPACT) statistics of every choc of the transient (§7)."""
    result = args["RESU_GENE"]
    occurrences = args.get("CHOC") or []
    if not occurrences and args.get("RELA_EFFO_DEPL"):
        relation = args["RELA_EFFO_DEPL"]
        return relation_table(result, relation[-1] if isinstance(relation, list | tuple)
                              else relation, ctx)
    if not occurrences:
        ctx.error("E-NOT-SUPPORTED", "POST_DYNA_MODA_T computes CHOC statistics only",
                  path="POST_DYNA_MODA_T")
    if not result.chocs:
        ctx.error("E-PDMT-CHOC", f"{result.name} has no choc", path="POST_DYNA_MODA_T")
    occurrence = occurrences[-1]  # each occurrence recreates the table (§7.1)
    path = f"POST_DYNA_MODA_T / CHOC[{len(occurrences)}]"
    instants = np.asarray(result.instants, dtype=np.float64)
    if instants.size < 2:
        ctx.error("E-PDMT-WINDOW", f"{result.name} holds {instants.size} archived instant(s): "
                  "statistics need several", path=path)
    start = max(float(occurrence.get("INST_INIT", -1.0)), float(instants[0]))
    stop = min(float(occurrence.get("INST_FIN", 999.0)), float(instants[-1]))
    if start >= stop:
        ctx.error("E-PDMT-WINDOW", f"the window [{start:.10g}, {stop:.10g}] is empty",
                  hint=f"INST_INIT must be below INST_FIN, inside [{instants[0]:.10g}, "
                       f"{instants[-1]:.10g}]", path=f"{path} / INST_INIT")
    columns = {key: np.asarray(result.column(f"choc/{key}"), dtype=np.float64)
               for key in ("FORCE_NORMALE", "FORCE_TANGENTIELLE", "VITESSE_NORMALE",
                           "VITESSE_TANGENTIELLE", "POSITION_1", "ADHERENCE", "CONTACT")}
    settings = wear.Settings(
        start=start, stop=stop, blocks=int(occurrence.get("NB_BLOC", 1)),
        threshold=float(occurrence.get("SEUIL_FORCE", 0.0)),
        rest=float(occurrence.get("DUREE_REPOS", 0.0)),
        classes=int(occurrence.get("NB_CLASSE", 10)))
    option = str(occurrence.get("OPTION", "USURE"))
    rows: list[dict[str, Any]] = []
    for c, choc in enumerate(result.chocs):
        signals = wear.ChocSignals(
            fn=columns["FORCE_NORMALE"][:, c], ft1=columns["FORCE_TANGENTIELLE"][:, c, 0],
            ft2=columns["FORCE_TANGENTIELLE"][:, c, 1],
            vn=columns["VITESSE_NORMALE"][:, c] * columns["CONTACT"][:, c],
            vt1=columns["VITESSE_TANGENTIELLE"][:, c, 0] * columns["CONTACT"][:, c]
            * (1.0 if choc.friction else 0.0),
            vt2=columns["VITESSE_TANGENTIELLE"][:, c, 1] * columns["CONTACT"][:, c]
            * (1.0 if choc.friction else 0.0),
            position=columns["POSITION_1"][:, c], stick=columns["ADHERENCE"][:, c])
        head = {"INTITULE": choc.label, "NOEUD": choc.node_1}
        try:
            if option == "IMPACT":
                if settings.blocks > 1 and c == 0:
                    ctx.info("OPTION='IMPACT' analyses one block: NB_BLOC is taken as 1")
                found = wear.impacts(instants, signals, settings)
            elif result.scheme in VARIABLE_STEP_SCHEMES:
                found = wear.usure_variable_step(instants, signals, settings)
            else:
                found = wear.usure_constant_step(instants, signals, settings)
        except wear.WindowError as error:
            ctx.error("E-PDMT-WINDOW", f"[{start:.10g}, {stop:.10g}]: {error}",
                      hint="widen INST_INIT / INST_FIN, archive more often, or lower NB_BLOC",
                      path=f"{path} / NB_BLOC")
        rows += [dict(head, **row) for row in found]
        if option == "IMPACT" and choc.law == "FLAMBAGE":
            rows += flambage_rows(instants, np.asarray(result.column("choc/DEFPLA"),
                                                       dtype=np.float64)[:, c],
                                  choc, c, start, stop)
    if option == "IMPACT":
        types = dict(IMPACT_COLUMNS)
    else:
        types = dict(USURE_COLUMNS)
        if result.scheme in VARIABLE_STEP_SCHEMES:
            types = {("INTITU" if k == "INTITULE" else k): v for k, v in types.items()}
            rows = [{("INTITU" if k == "INTITULE" else k): v for k, v in r.items()}
                    for r in rows]
    return Table(columns=list(types), types=types, rows=rows, title="POST_DYNA_MODA_T")
