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


def plot_command(args: argparse.Namespace) -> int:
    """Draw (or list) and return the exit status."""
    from ressort.store.hdf5 import open_results

    if not args.results.is_file():
        raise _fail("E-IO", f"results file '{args.results}' does not exist")
    with open_results(args.results) as results:
        if not args.names:
            for name in results.names():
                stored = results.get(name)
                if stored.type_name in ("fonction", "fonction_c", "nappe", "tran_gene",
                                        "dyna_trans"):
                    labels = stored.attrs.get("choc_labels", "")
                    extra = f"  chocs: {labels}" if labels else ""
                    print(f"{name:<16} {stored.type_name}{extra}")
            return 0
        plt = _pyplot()
        figure, axes = plt.subplots(figsize=(7, 4.2), dpi=100)
        x_label = y_label = ""
        for name in args.names:
            if name not in results.names():
                close = [n for n in results.names() if n.lower() == name.lower()]
                raise _fail("E-PLOT-NAME", f"{args.results.name} holds no concept '{name}'",
                            hint=(f"did you mean '{close[0]}'?" if close else
                                  "run 'ressort plot RESULTS.h5' to list them"))
            x_label, y_label = _draw(axes, name, results.get(name), args)
        axes.set_xlabel(x_label)
        axes.set_ylabel(y_label)
        axes.grid(True, alpha=0.3)
        if args.title:
            axes.set_title(args.title)
        if len(axes.get_lines()) > 1:
            axes.legend()
        figure.tight_layout()
        output = args.output or args.results.with_name(
            f"{args.results.stem}_{'_'.join(args.names)}.png")
        figure.savefig(output)
        plt.close(figure)
        print(f"wrote {output}")
    return 0


def _draw(axes: Any, name: str, stored: Any, args: argparse.Namespace) -> tuple[str, str]:
    kind = stored.type_name
    attrs = stored.attrs
    if kind in ("fonction", "fonction_c"):
        x = stored.array("abscissae")
        y = np.asarray(stored.array("ordinates"))
        if kind == "fonction_c":
            y = np.hypot(y, stored.array("ordinates_imag"))
        axes.plot(x, y, label=name)
        return str(attrs.get("NOM_PARA", "")), str(attrs.get("NOM_RESU", ""))
    if kind == "nappe":
        values = stored.array("PARA")
        for k, value in enumerate(np.asarray(values).tolist()):
            axes.plot(stored.array(f"members/{k}/abscissae"),
                      stored.array(f"members/{k}/ordinates"),
                      label=f"{name} {attrs.get('NOM_PARA', '')}={value:g}")
        return str(attrs.get("NOM_PARA_FONC", "")), str(attrs.get("NOM_RESU", ""))
    if kind == "tran_gene":
        return _draw_transient(axes, name, stored, args)
    if kind == "dyna_trans":
        field = stored.array(args.field)
        t = stored.array("INST")
        if args.kind == "phase":
            axes.plot(stored.array("DEPL")[:, args.dof], stored.array("VITE")[:, args.dof],
                      label=name)
            return "DEPL", "VITE"
        axes.plot(t, field[:, args.dof], label=f"{name} {args.field}[{args.dof}]")
        return "INST", args.field
    raise _fail("E-PLOT-NAME", f"'{name}' is a {kind}: ressort plot draws functions, "
                "nappes, tran_gene and dyna_trans results")


def _draw_transient(axes: Any, name: str, stored: Any, args: argparse.Namespace
                    ) -> tuple[str, str]:
    rows = stored.n_rows or 0
    t = stored.rows("INST", 0, rows)
    if args.choc is None:
        if args.kind == "phase":
            q, v = stored.rows("DEPL", 0, rows), stored.rows("VITE", 0, rows)
            for j in range(q.shape[1]):
                axes.plot(q[:, j], v[:, j], label=f"{name} mode {j + 1}")
            return "q (DEPL)", "dq/dt (VITE)"
        values = stored.rows(args.field, 0, rows)
        for j in range(values.shape[1]):
            axes.plot(t, values[:, j], label=f"{name} {args.field} {j + 1}")
        return "INST", args.field
    labels = [s for s in str(stored.attrs.get("choc_labels", "")).split(",") if s]
    if args.choc not in labels:
        raise _fail("E-PLOT-NAME", f"{name} has no choc '{args.choc}'",
                    hint=f"its chocs: {', '.join(labels) or 'none'}")
    c = labels.index(args.choc)
    force = stored.rows("choc/FORCE_NORMALE", 0, rows)[:, c]
    gap = stored.rows("choc/DISTANCE", 0, rows)[:, c]
    if args.kind == "force-gap":
        axes.plot(gap, force, label=f"{name} {args.choc}")
        return "normal distance (m)", "normal force FN (N)"
    if args.kind == "phase":
        axes.plot(gap, stored.rows("choc/VITESSE_NORMALE", 0, rows)[:, c],
                  label=f"{name} {args.choc}")
        return "normal distance (m)", "normal velocity (m/s)"
    axes.plot(t, force, label=f"{name} {args.choc}")
    return "INST (s)", "normal force FN (N)"
