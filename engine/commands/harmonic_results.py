"""Reading harmonic results (seismic_phys_harm.md §3.5): REST_GENE_PHYS of a harm_gene,
RECU_FONCTION on frequencies (harm_gene and dyna_harmo), RECU_GENE at a frequency, and the
values TEST_RESU compares (complex). The commands' own modules dispatch here when their
input is harmonic, so the transient paths stay as they are.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ressort.base.concepts import (
    ComplexFunction,
    GeneralizedHarmonic,
    GeneralizedVector,
    PhysicalHarmonic,
)
from ressort.commands.context import RunContext
from ressort.commands.selection import as_list, has_any

FIELDS = ("DEPL", "VITE", "ACCE")


def frequency_rows(stored: np.ndarray, args: dict[str, Any], ctx: RunContext,
                    path: str, orders: np.ndarray) -> np.ndarray:
    """Rows of FREQ / LIST_FREQ (CRITERE, PRECISION), NUME_ORDRE, or every row."""
    if "NUME_ORDRE" in args:
        rows = []
        for number in (int(n) for n in as_list(args["NUME_ORDRE"])):
            hits = np.flatnonzero(orders == number)
            if hits.size == 0:
                ctx.error("E-HARM-ORDER", f"order {number} does not exist (orders "
                          f"{int(orders[0])} to {int(orders[-1])})", path=f"{path} / NUME_ORDRE")
            rows.append(int(hits[0]))
        return np.asarray(rows, dtype=np.int64)
    if "FREQ" not in args and "LIST_FREQ" not in args:
        return np.arange(stored.size, dtype=np.int64)
    wanted = (np.asarray(args["LIST_FREQ"].values, dtype=np.float64) if "LIST_FREQ" in args
              else np.atleast_1d(np.asarray(args["FREQ"], dtype=np.float64)))
    criterion = str(args.get("CRITERE", "RELATIF"))
    precision = float(args.get("PRECISION", 1e-6))
    rows = []
    for f in wanted.tolist():
        limit = precision * abs(f) if criterion == "RELATIF" else precision
        if criterion == "RELATIF" and abs(f) <= 1e-12:
            limit = 1e-12
        hits = np.flatnonzero(np.abs(stored - f) <= limit)
        if hits.size == 0:
            nearest = float(stored[np.argmin(np.abs(stored - f))]) if stored.size else np.nan
            ctx.error("E-HARM-FREQ", f"no stored frequency matches {f:.10g} (nearest "
                      f"{nearest:.10g})", hint="give a computed frequency, or widen PRECISION",
                      path=f"{path} / FREQ")
        rows.append(int(hits[0]))
    return np.asarray(rows, dtype=np.int64)


def rest_harmonic(args: dict[str, Any], ctx: RunContext,
                  part_of_numbering: Callable[..., Any]) -> PhysicalHarmonic:
    """REST_GENE_PHYS of a harm_gene: Φ X(f) at the chosen frequencies (INTERPOL='NON');
    ``part_of_numbering`` (restitution's) cuts the profile of NOEUD / GROUP_NO / ..."""
    result: GeneralizedHarmonic = args["RESU_GENE"]
    path = ctx.current_command
    if args.get("INTERPOL", "NON") != "NON":
        ctx.error("E-REST-INTERPOL", "a harmonic result is restored at its own frequencies: "
                  "INTERPOL must be 'NON'", path=f"{path} / INTERPOL")
    basis = args.get("MODE_MECA") or result.basis
    if basis.n_modes != result.basis.n_modes:
        ctx.error("E-REST-BASIS", f"MODE_MECA has {basis.n_modes} modes, the harmonic result "
                  f"{result.basis.n_modes}", path=f"{path} / MODE_MECA")
    names = ("DEPL", "VITE", "ACCE") if args.get("TOUT_CHAM") == "OUI" else \
        tuple(str(n) for n in as_list(args.get("NOM_CHAM", "ACCE")))
    rows = frequency_rows(np.asarray(result.frequencies), args, ctx, path,
                           result.order_numbers)
    numbering, shapes = basis.numbering, np.asarray(basis.shapes)
    if has_any(args, ("NOEUD", "GROUP_NO", "MAILLE", "GROUP_MA")):
        numbering, kept = part_of_numbering(basis.numbering, args, ctx)
        shapes = shapes[kept]
    fields = {}
    for name in names:
        if name not in result.fields:
            ctx.error("E-REST-FIELD", f"{result.name} holds no field {name}",
                      hint=f"it holds {', '.join(result.fields)}", path=f"{path} / NOM_CHAM")
        fields[name] = np.asarray(result.fields[name])[rows] @ shapes.T
    return PhysicalHarmonic(numbering=numbering,
                            frequencies=np.asarray(result.frequencies)[rows], fields=fields)


def _node_dof(numbering: Any, args: dict[str, Any], ctx: RunContext, path: str) -> int:
    """The dof of NOEUD (or the first node of GROUP_NO) and NOM_CMP."""
    mesh = numbering.model.mesh
    if "NOEUD" in args:
        name = str(as_list(args["NOEUD"])[0])
        if name not in mesh.node_names:
            ctx.error("E-RECU-NODE", f"node '{name}' is not in the mesh", path=f"{path} / NOEUD")
        node = mesh.node_index(name)
    elif "GROUP_NO" in args:
        group = str(as_list(args["GROUP_NO"])[0])
        members = mesh.groups_no.get(group)
        if not members:
            ctx.error("E-RECU-NODE", f"node group '{group}' is not in the mesh (or is empty)",
                      path=f"{path} / GROUP_NO")
        node = int(members[0])
    else:
        ctx.error("E-RECU-NODE", "give NOEUD or GROUP_NO with NOM_CMP", path=path)
    if "NOM_CMP" not in args:
        ctx.error("E-RECU-CMP", "give NOM_CMP with the node", path=path)
    component = str(as_list(args["NOM_CMP"])[0])
    index = numbering.index(node, component)
    if index is None:
        ctx.error("E-RECU-CMP", f"component '{component}' does not exist at node "
                  f"{mesh.node_names[node]}", path=f"{path} / NOM_CMP")
    return index


def _function(x: np.ndarray, y: np.ndarray, args: dict[str, Any], result: str
              ) -> ComplexFunction:
    from ressort.functions.evaluate import normalise_interpolation

    interpolation = normalise_interpolation(args["INTERPOL"]) if "INTERPOL" in args \
        else ("NON", "NON")
    return ComplexFunction(parameter="FREQ", result=result, abscissae=np.asarray(x, float),
                           ordinates=np.asarray(y, dtype=np.complex128),
                           interpolation=interpolation, left=str(args.get("PROL_GAUCHE", "EXCLU")),
                           right=str(args.get("PROL_DROITE", "EXCLU")))


def recu_harmonic(args: dict[str, Any], ctx: RunContext) -> ComplexFunction:
    """RECU_FONCTION on a harm_gene (NUME_CMP_GENE, or NOEUD + NOM_CMP through Φ) or on a
    dyna_harmo (NOEUD + NOM_CMP): a complex function of FREQ."""
    path = "RECU_FONCTION"
    source = args.get("RESU_GENE") or args.get("RESULTAT")
    field = str(args.get("NOM_CHAM", "DEPL"))
    if field not in source.fields:
        ctx.error("E-RECU-FIELD", f"{source.name} holds no field '{field}'",
                  hint=f"it holds {', '.join(source.fields)}", path=f"{path} / NOM_CHAM")
    values = np.asarray(source.fields[field])
    freqs = np.asarray(source.frequencies, dtype=np.float64)
    rows = frequency_rows(freqs, args, ctx, path, source.order_numbers)
    if isinstance(source, GeneralizedHarmonic):
        if "NUME_CMP_GENE" in args:
            k = int(args["NUME_CMP_GENE"])
            if not 1 <= k <= values.shape[1]:
                ctx.error("E-RECU-GENE", f"NUME_CMP_GENE={k} does not exist (1 to "
                          f"{values.shape[1]})", path=f"{path} / NUME_CMP_GENE")
            series = values[:, k - 1]
            label = field
        else:
            dof = _node_dof(source.basis.numbering, args, ctx, path)
            series = values @ np.asarray(source.basis.shapes)[dof]
            label = str(args.get("NOM_CMP"))
    else:
        series = values[:, _node_dof(source.numbering, args, ctx, path)]
        label = str(args.get("NOM_CMP"))
    return _function(freqs[rows], series[rows], args, label)


def recu_gene_harmonic(args: dict[str, Any], ctx: RunContext) -> GeneralizedVector:
    """RECU_GENE of a harm_gene at FREQ: the complex generalized vector."""
    result: GeneralizedHarmonic = args["RESU_GENE"]
    field = str(args.get("NOM_CHAM", "DEPL"))
    if field not in result.fields:
        ctx.error("E-RECU-FIELD", f"{result.name} holds no field '{field}'",
                  path="RECU_GENE / NOM_CHAM")
    rows = frequency_rows(np.asarray(result.frequencies), args, ctx, "RECU_GENE",
                           result.order_numbers)
    return GeneralizedVector(basis=result.basis,
                             values=np.asarray(result.fields[field])[rows[0]].copy(), kind=field)


def harmonic_value(result: Any, occurrence: dict[str, Any], ctx: RunContext,
                   path: str) -> tuple[complex | float, dict[str, Any]]:
    """TEST_RESU on a dyna_harmo (RESU: NOM_CHAM + NOEUD + NOM_CMP at FREQ / NUME_ORDRE)
    or a harm_gene (GENE: NOM_CHAM + NUME_CMP_GENE): the complex value and where it is."""
    where: dict[str, Any] = {}
    if "PARA" in occurrence:  # a parameter of an order: FREQ (NUME_ORDRE) only
        parameter = str(occurrence["PARA"])
        if parameter != "FREQ":
            ctx.error("E-TEST-PARA", f"a harmonic result has no parameter '{parameter}'",
                      hint="it has FREQ", path=f"{path} / PARA")
        rows = frequency_rows(np.asarray(result.frequencies), occurrence, ctx, path,
                               result.order_numbers)
        where["PARA"] = parameter
        return float(result.frequencies[int(rows[0])]), where
    field = str(occurrence.get("NOM_CHAM", "DEPL"))
    if field not in result.fields:
        ctx.error("E-TEST-FIELD", f"{result.name} holds no field '{field}'",
                  hint=f"it holds {', '.join(result.fields)}", path=f"{path} / NOM_CHAM")
    rows = frequency_rows(np.asarray(result.frequencies), occurrence, ctx, path,
                           result.order_numbers)
    if "FREQ" not in occurrence and "NUME_ORDRE" not in occurrence:
        ctx.error("E-TEST-ORDER", "say which frequency to test: FREQ or NUME_ORDRE", path=path)
    row = int(rows[0])
    where["NOM_CHAM"] = field
    where["FREQ"] = float(result.frequencies[row])
    values = np.asarray(result.fields[field])[row]
    if isinstance(result, GeneralizedHarmonic):
        k = int(occurrence.get("NUME_CMP_GENE", 0))
        if not 1 <= k <= values.size:
            ctx.error("E-TEST-GENE", f"NUME_CMP_GENE={k} does not exist (1 to {values.size})",
                      path=f"{path} / NUME_CMP_GENE")
        where["NUME_CMP_GENE"] = k
        return complex(values[k - 1]), where
    dof = _node_dof(result.numbering, occurrence, ctx, path)
    node, component = result.numbering.dofs[dof]
    where["NOEUD"] = result.numbering.model.mesh.node_names[node]
    where["NOM_CMP"] = component
    return complex(values[dof]), where
