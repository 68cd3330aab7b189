"""``ressort plot RESULTS.h5 NAME…``: curves of a results file drawn to PNG.

Reads the results file only (docs/results.md), so it works on the file of any run, even
one still going on or cut short. What it draws, by the stored concept's type:

- ``fonction`` (RECU_FONCTION, CALC_FONCTION…): ordinates against abscissae; a
  ``fonction_c`` its modulus; a ``nappe`` one curve per member;
- ``tran_gene``: the history of the generalized coordinates (``--field DEPL|VITE|ACCE``),
  or, with ``--choc LABEL``, a choc: ``--kind force-gap`` (normal force against the
  normal distance), ``history`` (normal force against time) or ``phase`` (normal velocity
  against distance);
- ``dyna_trans``: one dof (``--dof INDEX``) against time; ``--kind phase`` plots its
  velocity against its displacement.

matplotlib is an optional extra (``pip install 'ressort[plot]'``); without it the command
says how to install it and exits with status 2.
"""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ressort.base.diagnostics import DeckError, Diagnostic

INSTALL_HINT = ("install the plotting extra: pip install 'ressort[plot]' (or pip install "
                "matplotlib)")


def _pyplot():
    try:
        import matplotlib
    except ImportError as error:
        raise DeckError(Diagnostic("E-PLOT-MATPLOTLIB", "ressort plot needs matplotlib, "
                                   "which is not installed", hint=INSTALL_HINT)) from error
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _fail(code: str, message: str, hint: str | None = None) -> DeckError:
    return DeckError(Diagnostic(code, message, hint=hint))


#: the unit of a physical field's component: translations in m, rotations in rad
_UNITS = {"DEPL": ("m", "rad"), "VITE": ("m/s", "rad/s"), "ACCE": ("m/s²", "rad/s²")}


def _unit(field: str, component: str = "DX") -> str:
    translation, rotation = _UNITS.get(field, ("", ""))
    return rotation if component.startswith("DR") else translation


def _open(path: Any):
    """The results file, or a clear E-PLOT-NOT-RESULTS when it is not one of Ressort's."""
    from ressort.store.hdf5 import open_results

    if not path.is_file():
        raise _fail("E-IO", f"results file '{path}' does not exist")
    not_results = _fail("E-PLOT-NOT-RESULTS", f"'{path}' is not a results file (an HDF5 "
                        "file written by ressort run)", hint="give the .h5 file that ressort "
                        "run writes (next to the deck, or in --out)")
    try:
        results = open_results(path)
        results.names()
    except (OSError, KeyError, ValueError):
        raise not_results from None
    return results


def plot_command(args: argparse.Namespace) -> int:
    """Draw (or list) and return the exit status."""
    with _open(args.results) as results:
        if not args.names:
            for name in results.names():
                stored = results.get(name)
                if stored.type_name in ("fonction", "fonction_c", "nappe", "tran_gene",
                                        "dyna_trans"):
                    labels = stored.attrs.get("choc_labels", "")
                    extra = f"  chocs: {labels}" if labels else ""
                    print(f"{name:<16} {stored.type_name}{extra}")
            return 0
        for name in args.names:
            if name not in results.names():
                close = [n for n in results.names() if n.lower() == name.lower()]
                raise _fail("E-PLOT-NAME", f"{args.results.name} holds no concept '{name}'",
                            hint=(f"did you mean '{close[0]}'?" if close else
                                  "run 'ressort plot RESULTS.h5' to list them"))
        stored = {name: results.get(name) for name in args.names}
        if args.choc is not None and not any(s.type_name == "tran_gene"
                                             for s in stored.values()):
            raise _fail("E-PLOT-CHOC", "--choc applies to a modal transient (tran_gene); "
                        f"{', '.join(args.names)} holds none",
                        hint="run 'ressort plot RESULTS.h5' to see which concepts have chocs")
        plt = _pyplot()
        figure, axes = plt.subplots(figsize=(7, 4.2), dpi=100)
        x_label = y_label = ""
        for name in args.names:
            x_label, y_label = _draw(axes, name, stored[name], args, results)
        axes.set_xlabel(x_label)
        axes.set_ylabel(y_label)
        axes.grid(True, alpha=0.3)
        what = f" — choc {args.choc}" if args.choc is not None else ""
        axes.set_title(args.title or f"{', '.join(args.names)}{what} ({args.results.name})")
        axes.legend()
        figure.tight_layout()
        output = args.output or args.results.with_name(
            f"{args.results.stem}_{'_'.join(args.names)}.png")
        figure.savefig(output)
        plt.close(figure)
        print(f"wrote {output}")
    return 0


def _dof_names(stored: Any, results: Any) -> list[str]:
    """``NO2 DX`` for each dof of a dyna_trans, from its numbering and mesh (or ``dof
    N`` when the file does not hold them)."""
    count = int(np.asarray(stored.array("DEPL")).shape[1])
    try:
        numbering = results.get(stored.links["numbering"])
        nodes = np.asarray(numbering.array("dof_node"))
        components = [c.decode() if isinstance(c, bytes) else str(c)
                      for c in np.asarray(numbering.array("dof_component"))]
        model = results.get(numbering.links["model"])
        mesh = results.get(model.links["mesh"])
        names = [n.decode() if isinstance(n, bytes) else str(n)
                 for n in np.asarray(mesh.array("node_names"))]
        found = [f"{names[int(n)]} {c}" for n, c in zip(nodes, components, strict=True)]
        if len(found) == count:
            return found
    except Exception:  # noqa: BLE001 — a file without them: numbered dofs still plot
        pass
    return [f"dof {k} DX" for k in range(count)]


def _draw(axes: Any, name: str, stored: Any, args: argparse.Namespace,
          results: Any) -> tuple[str, str]:
    kind = stored.type_name
    attrs = stored.attrs
    if kind in ("fonction", "fonction_c"):
        x = stored.array("abscissae")
        y = np.asarray(stored.array("ordinates"))
        if kind == "fonction_c":
            y = np.hypot(y, stored.array("ordinates_imag"))
        parameter = str(attrs.get("NOM_PARA", ""))
        axes.plot(x, y, label=name + (" (modulus)" if kind == "fonction_c" else ""))
        return _with_unit(parameter), str(attrs.get("NOM_RESU", ""))
    if kind == "nappe":
        values = stored.array("PARA")
        for k, value in enumerate(np.asarray(values).tolist()):
            axes.plot(stored.array(f"members/{k}/abscissae"),
                      stored.array(f"members/{k}/ordinates"),
                      label=f"{name} {attrs.get('NOM_PARA', '')}={value:g}")
        return _with_unit(str(attrs.get("NOM_PARA_FONC", ""))), str(attrs.get("NOM_RESU", ""))
    if kind == "tran_gene":
        return _draw_transient(axes, name, stored, args)
    if kind == "dyna_trans":
        return _draw_physical(axes, name, stored, args, _dof_names(stored, results))
    raise _fail("E-PLOT-NAME", f"'{name}' is a {kind}: ressort plot draws functions, "
                "nappes, tran_gene and dyna_trans results")


def _with_unit(parameter: str) -> str:
    return f"{parameter} [s]" if parameter == "INST" else parameter


def _draw_physical(axes: Any, name: str, stored: Any, args: argparse.Namespace,
                   dofs: list[str]) -> tuple[str, str]:
    if not 0 <= args.dof < len(dofs):
        raise _fail("E-PLOT-DOF", f"--dof {args.dof} is out of range: {name} has "
                    f"{len(dofs)} dofs, 0 to {len(dofs) - 1}",
                    hint="its dofs: " + ", ".join(f"{k}: {d}" for k, d in
                                                   enumerate(dofs[:12])))
    where = dofs[args.dof]
    component = where.split()[-1]
    fields = [f for f in ("DEPL", "VITE", "ACCE") if f in stored]
    if args.kind == "phase":
        axes.plot(stored.array("DEPL")[:, args.dof], stored.array("VITE")[:, args.dof],
                  label=f"{name} {where}")
        return (f"DEPL {where} [{_unit('DEPL', component)}]",
                f"VITE {where} [{_unit('VITE', component)}]")
    if args.field not in fields:
        raise _fail("E-PLOT-FIELD", f"{name} holds no field {args.field}",
                    hint=f"its fields: {', '.join(fields)}")
    axes.plot(stored.array("INST"), stored.array(args.field)[:, args.dof],
              label=f"{name} {args.field} {where}")
    return "INST [s]", f"{args.field} {where} [{_unit(args.field, component)}]"


def _draw_transient(axes: Any, name: str, stored: Any, args: argparse.Namespace
                    ) -> tuple[str, str]:
    rows = stored.n_rows or 0
    t = stored.rows("INST", 0, rows)
    if args.choc is None:
        if args.kind == "phase":
            q, v = stored.rows("DEPL", 0, rows), stored.rows("VITE", 0, rows)
            for j in range(q.shape[1]):
                axes.plot(q[:, j], v[:, j], label=f"{name} mode {j + 1}")
            return "DEPL, modal coordinate q", "VITE, modal velocity dq/dt"
        values = stored.rows(args.field, 0, rows)
        for j in range(values.shape[1]):
            axes.plot(t, values[:, j], label=f"{name} {args.field} mode {j + 1}")
        return "INST [s]", f"{args.field}, modal coordinate{'s' if values.shape[1] > 1 else ''}"
    labels = [s for s in str(stored.attrs.get("choc_labels", "")).split(",") if s]
    choc = args.choc
    if choc not in labels and choc.isdigit() and 1 <= int(choc) <= len(labels):
        choc = labels[int(choc) - 1]
    if choc not in labels:
        raise _fail("E-PLOT-CHOC", f"{name} has no choc '{args.choc}'",
                    hint=f"its chocs: {', '.join(labels)} (or their numbers, from 1)"
                    if labels else f"{name} has no choc at all")
    c = labels.index(choc)
    force = stored.rows("choc/FORCE_NORMALE", 0, rows)[:, c]
    gap = stored.rows("choc/DISTANCE", 0, rows)[:, c]
    if args.kind == "force-gap":
        axes.plot(gap, force, label=f"{name} choc {choc}")
        return "normal distance DISTANCE [m]", "normal force FORCE_NORMALE [N]"
    if args.kind == "phase":
        axes.plot(gap, stored.rows("choc/VITESSE_NORMALE", 0, rows)[:, c],
                  label=f"{name} choc {choc}")
        return "normal distance DISTANCE [m]", "normal velocity VITESSE_NORMALE [m/s]"
    axes.plot(t, force, label=f"{name} choc {choc}")
    return "INST [s]", "normal force FORCE_NORMALE [N]"
