"""IMPR_RESU, IMPR_FONCTION, IMPR_CO: print results (IMPR_TABLE: engine/commands/tables.py).

Every concept is already in the run's HDF5 file (docs/results.md), so printing never
decides what is kept. These commands write a readable text listing to the file attached
to their logical unit (``--unit N=FILE`` or an ``R`` line of the .export); without one,
they say where the results are. FORMAT='MED' writes a MED file (engine/formats/med_write.py) for
ParaView / Salome; every IMPR_RESU of a run that names the same file adds to it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ressort.base.concepts import (
    COMPONENTS,
    ComplexFunction,
    Concept,
    Formula,
    Function,
    GeneralizedTransient,
    IntegerList,
    ModalBasis,
    Nappe,
    NodalField,
    PhysicalHarmonic,
    PhysicalTransient,
    RealList,
)
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.functions import tabulate
from ressort.commands.selection import (
    NODE_KEYWORDS,
    as_floats,
    as_names,
    has_any,
    keyword_path,
    select_nodes,
    stored_fields,
)
from ressort.formats import grace, ideas_write
from ressort.formats import med_write as med
from ressort.formats.fortran import fortran_format
from ressort.functions import operations as function_ops
from ressort.functions.evaluate import FunctionDomainError


@implements("IMPR_RESU")
def impr_resu(args: dict[str, Any], ctx: RunContext) -> None:
    if args.get("FORMAT") == "MED":
        _impr_med(args, ctx)
        return
    if args.get("FORMAT") == "GMSH":
        from ressort.commands.gmsh_output import impr_gmsh

        impr_gmsh(args, ctx, _orders)
        return
    if args.get("FORMAT") == "IDEAS":
        _impr_ideas(args, ctx)
        return
    lines: list[str] = []
    for index, occurrence in enumerate(args.get("RESU", [])):
        for key in ("RESULTAT", "CHAM_GD", "MAILLAGE"):
            if key not in occurrence:
                continue
            concept = occurrence[key]
            if isinstance(concept, NodalField):
                lines += nodal_field_lines(concept, occurrence, ctx,
                                           keyword_path("IMPR_RESU", "RESU", index))
            else:
                lines += listing(concept)
    write_unit(args.get("UNITE"), lines, ctx)


def nodal_field_lines(field: NodalField, occurrence: dict[str, Any], ctx: RunContext,
                      path: str) -> list[str]:
    """A cham_no printed as the reference's IMPR_RESU FORMAT='RESULTAT' prints it
    (IRTITR, IRECRI, IRCNRL / IRCNC8): its title, the sub-title, then per node its name and
    the values of its components in FORMAT_R (a complex value: the real parts on the
    node's line, the imaginary parts on the next), a header of component names each time
    the node's set of components changes, six values to a line. So the digits of the
    file are those of the values alone (TEST_FICHIER counts them)."""
    spec = str(occurrence.get("FORMAT_R", "1PE21.14"))
    number = fortran_format(spec)
    width = int(number[1:].split(".")[0])
    mesh = field.numbering.model.mesh
    wanted = set(as_names(occurrence.get("NOM_CMP")))
    chosen = _printed_nodes(mesh, occurrence, ctx, path)
    kept = None if chosen is None else set(chosen.tolist())
    per_node: dict[int, list[tuple[str, int]]] = {}
    for dof, (node, component) in enumerate(field.numbering.dofs):
        if (kept is None or node in kept) and (not wanted or component in wanted):
            per_node.setdefault(node, []).append((component, dof))
    values = np.asarray(field.values)
    parts = (values.real, values.imag) if np.iscomplexobj(values) else (values,)

    def rows(first: str, cells: list[str]) -> list[str]:
        return [(first if k == 0 else " " * 9) + "".join(f" {c}" for c in cells[k:k + 6])
                for k in range(0, len(cells), 6)]

    lines = [f" CONCEPT   {field.name or '':<8}  DE TYPE   CHAM_NO_SDASTER", "", " ------>",
             " CHAMP AUX NOEUDS"]
    previous = None
    for node in sorted(per_node):
        entries = sorted(per_node[node], key=lambda e: COMPONENTS.index(e[0])
                         if e[0] in COMPONENTS else len(COMPONENTS))
        names = [c for c, _ in entries]
        if names != previous:
            lines += rows(" NOEUD   ", [f"{c:<{width}}" for c in names])
            previous = names
        label = f" {mesh.node_names[node]:<8}"
        for k, part in enumerate(parts):
            lines += rows(label if k == 0 else " " * 9,
                          [number % float(part[d]) for _, d in entries])
    lines.append(" ")
    return lines


@implements("IMPR_CO")
def impr_co(args: dict[str, Any], ctx: RunContext) -> None:
    """A readable listing of each named concept on UNITE; nothing else changes.

    The reference dumped its memory manager's objects, a layout tied to its internals
    that no test reads; the listing here gives the same information a user looks for
    (a list's values, a result's instants, a basis's frequencies).
    """
    lines: list[str] = []
    for occurrence in args.get("CONCEPT", []):
        for concept in occurrence.get("NOM", ()):
            lines += listing(concept)
    write_unit(args.get("UNITE"), lines, ctx)


@implements("IMPR_FONCTION")
def impr_fonction(args: dict[str, Any], ctx: RunContext) -> None:
    """Curves to a Grace project (XMGRACE) or a text table (TABLEAU), on their unit."""
    curves = [curve for number, occurrence in enumerate(args.get("COURBE") or [], start=1)
              for curve in _curves(occurrence, ctx, f"IMPR_FONCTION / COURBE[{number}]")]
    unit = args.get("UNITE")
    if args.get("FORMAT") == "XMGRACE":
        path = ctx.output_path(unit)
        if path is None:
            ctx.info(f"no file is attached to unit {unit}: the Grace file is not written "
                     f"(attach one with --unit {unit}=FILE.agr)")
            return
        if args.get("PILOTE"):
            ctx.warn("W-IMPR-FONCTION", f"PILOTE='{args['PILOTE']}' asks Grace for a "
                     "hardcopy, which Ressort does not run: the Grace project (.agr) is "
                     "written to the unit instead", hint="ressort plot draws PNG pictures",
                     path="IMPR_FONCTION / PILOTE")
        _write_grace(path, [c for c, _ in curves], args, ctx)
        return
    write_unit(unit, _tableau(curves, args, ctx), ctx)


def _curves(occurrence: dict[str, Any], ctx: RunContext, path: str
            ) -> list[tuple[grace.Curve, Any]]:
    """The curves of one COURBE occurrence, each with the function it came from."""
    style = {"style": occurrence.get("STYLE"), "colour": occurrence.get("COULEUR"),
             "marker": occurrence.get("MARQUEUR"),
             "marker_frequency": int(occurrence.get("FREQ_MARQUEUR", 0))}
    function = occurrence.get("FONCTION")
    points = occurrence.get("LIST_PARA")
    legend = occurrence.get("LEGENDE")
    try:
        if function is None and "LIST_RESU" in occurrence:
            x = np.asarray(points.values, dtype=np.float64)
            y = np.asarray(occurrence["LIST_RESU"].values, dtype=np.float64)
            if x.size != y.size:
                ctx.error("E-FUNCTION-TABLE", f"LIST_PARA has {x.size} values, LIST_RESU "
                          f"{y.size}", path=path)
            return [(grace.Curve(x, y, str(legend or ""), **style), None)]
        if function is None:
            fx, fy = occurrence["FONC_X"], occurrence["FONC_Y"]
            x = _tabulate(fx, points, ctx)
            y = _tabulate(fy, points if points is not None else None, ctx, fx)
            return [(grace.Curve(x, y, str(legend or fy.name), **style), fy)]
        if isinstance(function, Nappe):
            return [(grace.Curve(np.asarray(m.abscissae), np.asarray(m.ordinates).real,
                                 f"{legend or function.name} {function.parameter}={p:g}",
                                 **style), m)
                    for p, m in zip(np.asarray(function.values).tolist(), function.members,
                                    strict=True)]
        if isinstance(function, Formula):
            if points is None:
                ctx.error("E-FUNCTION-TABLE", f"formula {function.name} needs LIST_PARA to be "
                          "printed", path=path)
            x = np.asarray(points.values, dtype=np.float64)
            return [(grace.Curve(x, tabulate(function, x, ctx), str(legend or function.name),
                                 **style), function)]
        x = np.asarray(function.abscissae, dtype=np.float64)
        y = np.asarray(function.ordinates)
        if points is not None:
            x = np.asarray(points.values, dtype=np.float64)
            y = function_ops.values_at(function, x)
        name = str(legend or function.name)
        if np.iscomplexobj(y) or isinstance(function, ComplexFunction):
            part = occurrence.get("PARTIE")
            y = np.asarray(y, dtype=np.complex128)
            if part == "REEL":
                return [(grace.Curve(x, y.real, name, **style), function)]
            if part == "IMAG":
                return [(grace.Curve(x, y.imag, name, **style), function)]
            return [(grace.Curve(x, y.real, name + " (REEL)", **style), function),
                    (grace.Curve(x, y.imag, name + " (IMAG)", **style), function)]
        return [(grace.Curve(x, np.asarray(y, dtype=np.float64), name, **style), function)]
    except FunctionDomainError as error:
        ctx.error("E-FUNCTION-DOMAIN", error.message, hint=error.hint, path=path)


def _tabulate(function: Any, points: Any, ctx: RunContext, like: Any = None) -> np.ndarray:
    if points is not None:
        return tabulate(function, np.asarray(points.values, dtype=np.float64), ctx)
    if isinstance(function, Function):
        if like is not None and isinstance(like, Function):
            return function_ops.values_at(function, like.abscissae).real
        return np.asarray(function.ordinates, dtype=np.float64)
    ctx.error("E-FUNCTION-TABLE", "give LIST_PARA to print a formula")


def _joined(value: Any) -> str:
    if value is None:
        return ""
    return " ".join(str(v) for v in (value if isinstance(value, (list, tuple)) else (value,)))


def _write_grace(path: Path, curves: list[grace.Curve], args: dict[str, Any],
                 ctx: RunContext) -> None:
    first = 1
    existing = ""
    if path.exists() and path.stat().st_size > 0:
        try:
            last, existing = grace.existing_sets(path.read_text(encoding="utf-8",
                                                                errors="replace"))
        except OSError as error:
            ctx.error("E-IO", f"cannot read {path}: {error}")
        first = last + 1
    text = grace.grace_project(
        curves, first_set=first, title=_joined(args.get("TITRE")),
        subtitle=_joined(args.get("SOUS_TITRE")), x_label=_joined(args.get("LEGENDE_X")),
        y_label=_joined(args.get("LEGENDE_Y")), log_x=args.get("ECHELLE_X") == "LOG",
        log_y=args.get("ECHELLE_Y") == "LOG")
    try:
        path.write_text(existing + text, encoding="utf-8")
    except OSError as error:
        ctx.error("E-IO", f"cannot write the Grace file {path}: {error}")


def _tableau(curves: list[tuple[grace.Curve, Any]], args: dict[str, Any],
             ctx: RunContext) -> list[str]:
    """All curves on the abscissae of the first one, one column each (§9.3)."""
    if not curves:
        return []
    separator = str(args.get("SEPARATEUR", " "))
    comment = str(args.get("COMMENTAIRE", "#"))
    lines = [comment]
    if args.get("TITRE"):
        lines.append(f"{comment} {_joined(args.get('TITRE'))}")
    if args.get("SOUS_TITRE"):
        lines.append(f"{comment} {_joined(args.get('SOUS_TITRE'))}")
    x = curves[0][0].x
    columns = [x]
    labels = [_label_x(curves[0][1])]
    for number, (curve, source) in enumerate(curves):
        lines += [f"{comment} Courbe {number}", f"{comment} {curve.legend}"]
        if number > 0 and (curve.x.size != x.size or
                           np.abs(curve.x - x).max(initial=0.0) > 1e-4 * np.abs(x).max()):
            if isinstance(source, Function):
                try:
                    values = function_ops.values_at(source, x).real
                except FunctionDomainError as error:
                    ctx.error("E-FUNCTION-DOMAIN", error.message, hint=error.hint,
                              path="IMPR_FONCTION / COURBE")
            else:
                ctx.warn("W-IMPR-FONCTION", f"curve {number} has other abscissae than the "
                         "first one; it is printed on them as it is",
                         path="IMPR_FONCTION / COURBE")
                values = np.interp(x, curve.x, curve.y)
        else:
            values = curve.y
        columns.append(np.asarray(values, dtype=np.float64))
        labels.append(f"{getattr(source, 'result', 'Y') or 'Y'}_{number}")
    lines.append(separator.join(f"{label:<12}" for label in labels))
    for row in np.column_stack(columns).tolist():
        lines.append(separator.join(f"{value:12.5E}" for value in row))
    return lines


def _label_x(source: Any) -> str:
    return getattr(source, "parameter", "X") or "X"


def listing(concept: Concept) -> list[str]:
    """A short, aligned text description of a concept, with its main numbers."""
    head = f"{concept.name or '?'} ({concept.type_name})"
    if isinstance(concept, ModalBasis):
        rows = [f"  {'NUME_ORDRE':>10} {'FREQ':>22} {'MASS_GENE':>22} {'RIGI_GENE':>22}"]
        rows += [f"  {j + 1:>10} {f:22.14E} {m:22.14E} {k:22.14E}" for j, (f, m, k) in
                 enumerate(zip(concept.frequencies, concept.mass_gene,
                               concept.stiffness_gene, strict=True))]
        return [head, *rows]
    if isinstance(concept, Function):
        rows = [f"  {concept.parameter:>22} {concept.result:>22}"]
        rows += [f"  {x:22.14E} {y:22.14E}" for x, y in
                 zip(concept.abscissae, concept.ordinates, strict=True)]
        return [head, *rows]
    if isinstance(concept, (PhysicalTransient, GeneralizedTransient)):
        instants = np.asarray(concept.instants)
        span = f"{instants[0]:.6g} … {instants[-1]:.6g} s" if len(instants) else "empty"
        lines = [head, f"  {len(instants)} instants, {span}"]
        if isinstance(concept, PhysicalTransient):
            lines += _field_values(concept)
        return lines
    if isinstance(concept, NodalField):
        return [head, *(f"  dof {i:>6} {v:22.14E}" for i, v in enumerate(concept.values))]
    if isinstance(concept, RealList):
        return [head, f"  {len(concept.values)} values",
                *(f"  {k:>6} {v:22.14E}" for k, v in enumerate(concept.values, start=1))]
    if isinstance(concept, IntegerList):
        return [head, f"  {len(concept.values)} values",
                *(f"  {k:>6} {int(v):>12}" for k, v in enumerate(concept.values, start=1))]
    return [head]


def _field_values(concept: PhysicalTransient) -> list[str]:
    """Per order and field, one line per node with the values it holds (its own
    components only: a result on part of the mesh prints its nodes alone)."""
    names = concept.numbering.model.mesh.node_names
    per_node: dict[int, list[tuple[str, int]]] = {}
    for k, (node, component) in enumerate(concept.numbering.dofs):
        per_node.setdefault(node, []).append((component, k))
    lines = []
    orders = concept.order_numbers
    for row, (order, instant) in enumerate(zip(orders.tolist(),
                                               np.asarray(concept.instants).tolist(),
                                               strict=True)):
        for field_name, values in concept.fields.items():
            lines.append(f"  NUME_ORDRE {order:>6}  INST {instant:22.14E}  {field_name}")
            for node in sorted(per_node):
                cells = " ".join(f"{c}={values[row, k]:.14E}" for c, k in per_node[node])
                lines.append(f"    {names[node]:<8} {cells}")
    return lines


def write_unit(unit: int | None, lines: list[str], ctx: RunContext) -> None:
    """Append ``lines`` to the file of logical unit ``unit`` (none attached: say so)."""
    path = ctx.output_path(unit)
    if path is None:
        ctx.info("printed results go to the HDF5 results file (no file attached to unit "
                 f"{unit})" if unit is not None else "results are in the HDF5 results file")
        return
    with path.open("a", encoding="utf-8") as out:
        out.write("\n".join(lines) + "\n")


# ----------------------------------------------------------------------------- IDEAS


def _impr_ideas(args: dict[str, Any], ctx: RunContext) -> None:
    """FORMAT='IDEAS': each field of each selected order as a dataset 55 of UNITE
    (engine/formats/ideas_write.py). The mesh itself is not written."""
    lines: list[str] = []
    for index, occurrence in enumerate(args.get("RESU", [])):
        path = keyword_path("IMPR_RESU", "RESU", index)
        concept = occurrence.get("RESULTAT", occurrence.get("CHAM_GD"))
        if concept is None:
            ctx.warn("W-IMPR-IDEAS-MESH", "a mesh alone is not written in the I-DEAS format",
                     path=path, hint="FORMAT='MED' or 'GMSH' writes meshes")
            continue
        if not isinstance(concept, ModalBasis | PhysicalTransient | PhysicalHarmonic
                          | NodalField):
            ctx.warn("W-IMPR-IDEAS-TYPE", f"{concept.name} ({concept.type_name}) has no nodal "
                     "field to write in the I-DEAS format; skipped", path=path)
            continue
        for data in _ideas_data(concept, occurrence, ctx, path):
            lines += ideas_write.dataset_55(data)
    write_unit(args.get("UNITE", 30), lines, ctx)


def _ideas_data(concept: Any, occurrence: dict[str, Any], ctx: RunContext,
                path: str) -> list[ideas_write.NodalData]:
    numbering = concept.numbering
    mesh = numbering.model.mesh
    carried = {c for _, c in numbering.dofs}
    components = ideas_write.components_of(carried)
    chosen = _printed_nodes(mesh, occurrence, ctx, path)
    nodes = sorted({n for n, _ in numbering.dofs})
    if chosen is not None:
        nodes = [n for n in nodes if n in set(chosen.tolist())]
    place = {n: k for k, n in enumerate(nodes)}
    dofs, at_node, at_component = np.asarray(
        [(dof, place[node], components.index(component))
         for dof, (node, component) in enumerate(numbering.dofs)
         if node in place and component in components], dtype=np.int64).reshape(-1, 3).T
    title = concept.name or "RESU"
    if isinstance(concept, NodalField):
        steps = [("DEPL", ideas_write.STATIC, 1, (0.0,), concept.values)]
    else:
        names, times, orders, available = stored_fields(concept, occurrence, ctx, path,
                                                        "E-IMPR-IDEAS-FIELD")
        analysis = (ideas_write.NORMAL_MODE if isinstance(concept, ModalBasis) else
                    ideas_write.FREQUENCY_RESPONSE if isinstance(concept, PhysicalHarmonic)
                    else ideas_write.TRANSIENT)
        steps = []
        for name in names:
            for r in _orders(occurrence, np.asarray(times), orders, ctx, path):
                reals = ((float(times[r]), float(concept.mass_gene[r]), 0.0, 0.0)
                         if analysis == ideas_write.NORMAL_MODE else (float(times[r]),))
                steps.append((name, analysis, int(orders[r]), reals, available[name][r]))
    out = []
    for name, analysis, order, reals, vector in steps:
        vector = np.asarray(vector)
        values = np.zeros((len(nodes), len(components)), dtype=vector.dtype)
        values[at_node, at_component] = vector[dofs]
        out.append(ideas_write.NodalData(title=title, field=name, analysis=analysis,
                                         step=order, reals=reals, components=components,
                                         nodes=np.asarray(nodes, dtype=np.int64) + 1,
                                         values=values))
    return out


# ----------------------------------------------------------------------------- MED

_SUBSET = (*NODE_KEYWORDS[1:], "SANS_NOEUD", "SANS_GROUP_NO", "SANS_MAILLE", "SANS_GROUP_MA")


def _impr_med(args: dict[str, Any], ctx: RunContext) -> None:
    """Add the occurrences' meshes and fields to the MED file of UNITE, then rewrite it.

    The file is rewritten whole from what the run has printed to it so far, so a second
    IMPR_RESU adds its fields (and replaces a time step printed twice) without leaving a
    stale file from an earlier run behind.
    """
    unit = args.get("UNITE", 80)
    if unit not in ctx.units:
        # as the reference: a unit nothing is attached to is the working file fort.<unit>
        # of the run's folder, which a later LIRE_RESU / LIRE_MAILLAGE of the unit reads
        ctx.units[unit] = ctx.run_folder() / f"fort.{unit}"
    target = ctx.output_path(unit)
    assert target is not None
    content = ctx.med_files.setdefault(Path(target), {})
    for index, occurrence in enumerate(args.get("RESU", []), start=1):
        _collect(occurrence, content, ctx, keyword_path("IMPR_RESU", "RESU", index))
    try:
        for position, (mesh, fields) in enumerate(content.values()):
            med.write_med(target, mesh, list(fields.values()), append=position > 0)
    except med.MedWriteError as exc:
        ctx.error("E-IMPR-MED-WRITE", f"cannot write the MED file '{target}': {exc}",
                  hint="check the folder exists and is writable, and that medcoupling is "
                  "installed (pip install medcoupling)")
    steps = sum(len(s.steps) for _, fields in content.values() for s in fields.values())
    ctx.info(f"MED file {Path(target).name}: {len(content)} mesh(es), "
             f"{sum(len(f) for _, f in content.values())} field(s), {steps} time step(s)",
             code="I-IMPR-MED")


def _collect(occurrence: dict[str, Any], content: dict, ctx: RunContext, path: str) -> None:
    """Put the occurrence's mesh and fields into ``content`` (keyed by mesh name)."""
    if occurrence.get("MAILLAGE") is not None:
        _entry(content, occurrence["MAILLAGE"])
    concept = occurrence.get("RESULTAT", occurrence.get("CHAM_GD"))
    if concept is None:
        return
    if not isinstance(concept, (ModalBasis, PhysicalTransient, NodalField)):
        ctx.warn("W-IMPR-MED-TYPE", f"{concept.name} ({concept.type_name}) has no nodal "
                 "field to write in MED; skipped", path=path,
                 hint="MED output takes mode_meca, dyna_trans and cham_no")
        return
    mesh = concept.numbering.model.mesh
    chosen = _printed_nodes(mesh, occurrence, ctx, path)
    fields = _entry(content, mesh)
    for series in _series(concept, occurrence, len(mesh.node_names), ctx, path):
        if chosen is not None:
            series = _restricted(series, chosen, len(mesh.node_names))
            if series is None:
                ctx.warn("W-IMPR-MED-SUBSET", "the selected nodes carry none of the field's "
                         "values: nothing is written for it", path=path)
                continue
        fields[series.name] = (med.merge(fields[series.name], series)
                               if series.name in fields else series)


def _printed_nodes(mesh: Any, occurrence: dict[str, Any], ctx: RunContext,
                   path: str) -> np.ndarray | None:
    """The nodes NOEUD / GROUP_NO / MAILLE / GROUP_MA (minus SANS_*) select; None: all."""
    if not has_any(occurrence, _SUBSET):
        return None
    positive = has_any(occurrence, ("NOEUD", "GROUP_NO", "MAILLE", "GROUP_MA"))
    selection = occurrence if positive else {**occurrence, "TOUT": "OUI"}
    return np.asarray(select_nodes(mesh, selection, ctx, path).nodes, dtype=np.int64)


def _restricted(series: med.NodalSeries, chosen: np.ndarray, n_nodes: int
                ) -> med.NodalSeries | None:
    """``series`` on the nodes of ``chosen`` it has (a node profile), None if none."""
    present = series.nodes if series.nodes is not None else np.arange(n_nodes)
    keep = np.flatnonzero(np.isin(present, chosen))
    if keep.size == 0:
        return None
    steps = [med.TimeStep(step.time, step.iteration, step.values[keep])
             for step in series.steps]
    return med.NodalSeries(series.name, series.components, steps, present[keep])


def _entry(content: dict, mesh: Any) -> dict:
    name = mesh.name or "MAILLAGE"
    if name not in content:
        content[name] = (mesh, {})
    return content[name][1]


def _series(concept: Concept, occurrence: dict[str, Any], n_nodes: int, ctx: RunContext,
            path: str) -> list[med.NodalSeries]:
    components = as_names(occurrence.get("NOM_CMP")) or None
    known = {c for _, c in concept.numbering.dofs}
    for component in components or ():
        if component not in known:
            ctx.error("E-IMPR-MED-FIELD", f"component {component} is not in "
                      f"{concept.name}", path=f"{path} / NOM_CMP",
                      hint=f"components: {', '.join(c for c in COMPONENTS if c in known)}")
    if isinstance(concept, NodalField):
        names = as_names(occurrence.get("NOM_CHAM_MED")) or (concept.name or "CHAMP",)
        return [med.dof_series(names[0], concept.numbering, n_nodes,
                               [(0.0, med.NO_STEP, concept.values)], components)]
    wanted, times, orders, available = stored_fields(concept, occurrence, ctx, path,
                                                     "E-IMPR-MED-FIELD")
    rows = _orders(occurrence, np.asarray(times), orders, ctx, path)
    label = occurrence.get("NOM_RESU_MED") or concept.name or "RESU"
    med_names = as_names(occurrence.get("NOM_CHAM_MED"))
    if med_names and len(med_names) != len(wanted):
        ctx.error("E-IMPR-MED-FIELD", f"{len(med_names)} NOM_CHAM_MED for {len(wanted)} "
                  "fields", path=f"{path} / NOM_CHAM_MED", hint="give one name per NOM_CHAM")
    return [med.dof_series(med_names[k] if med_names else med.med_field_name(label, nom_cham),
                           concept.numbering, n_nodes,
                           [(float(times[r]), int(orders[r]), available[nom_cham][r])
                            for r in rows], components)
            for k, nom_cham in enumerate(wanted)]


def _orders(occurrence: dict[str, Any], times: np.ndarray, orders: np.ndarray,
            ctx: RunContext, path: str) -> list[int]:
    """Rows of the result to print (by NUME_ORDRE / NUME_MODE, INST / FREQ, or all), sorted."""
    numbers = [*as_floats(occurrence.get("NUME_ORDRE")), *as_floats(occurrence.get("NUME_MODE"))]
    if numbers:
        lookup = {int(o): r for r, o in enumerate(orders)}
        missing = [int(n) for n in numbers if int(n) not in lookup]
        if missing:
            ctx.error("E-IMPR-MED-ORDRE", f"no order number {missing[0]} in the result",
                      path=f"{path} / NUME_ORDRE",
                      hint=f"order numbers: {int(orders[0])} … {int(orders[-1])}"
                      if len(orders) else "the result is empty")
        return sorted({lookup[int(n)] for n in numbers})
    values = [*as_floats(occurrence.get("INST")), *as_floats(occurrence.get("FREQ"))]
    for key in ("LIST_INST", "LIST_FREQ"):
        if occurrence.get(key) is not None:
            values += [float(v) for v in occurrence[key].values]
    if not values:
        return list(range(len(times)))
    precision = float(occurrence.get("PRECISION", 1.0e-6))
    relative = occurrence.get("CRITERE", "RELATIF") == "RELATIF"
    rows = []
    for value in values:
        tolerance = precision * abs(value) if relative else precision
        close = np.flatnonzero(np.abs(times - value) <= tolerance)
        if len(close) == 0:
            ctx.error("E-IMPR-MED-ORDRE", f"no stored instant or frequency {value:g} "
                      "within PRECISION", path=path,
                      hint=f"stored: {times[0]:g} … {times[-1]:g}" if len(times)
                      else "the result is empty")
        rows.append(int(close[np.argmin(np.abs(times[close] - value))]))
    return sorted(set(rows))  # each step once, in increasing order (the viewers' time axis)
