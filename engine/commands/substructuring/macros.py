"""CREA_ELEM_SSD and ASSE_ELEM_SSD (substructuring.md §15): the reference's macros,
expanded into the commands they call, with the arguments those commands would get."""

from __future__ import annotations

from typing import Any

import numpy as np

from ressort.commands import IMPLEMENTATIONS, implements
from ressort.commands.context import RunContext
from ressort.commands.selection import as_list, output_name


def _call(name: str, ctx: RunContext, **args: Any) -> Any:
    return IMPLEMENTATIONS[name](args, ctx)


@implements("CREA_ELEM_SSD")
def crea_elem_ssd(args: dict[str, Any], ctx: RunContext) -> dict[str, Any]:
    import ressort.commands.assembly  # noqa: F401  (registers the commands called)
    import ressort.commands.modal  # noqa: F401

    command = "CREA_ELEM_SSD"
    common = dict(MODELE=args["MODELE"], CARA_ELEM=args.get("CARA_ELEM"),
                  CHAM_MATER=args.get("CHAM_MATER"), CHARGE=tuple(as_list(args.get("CHARGE"))))
    common = {k: v for k, v in common.items() if v is not None}
    rigidity = _call("CALC_MATR_ELEM", ctx, OPTION="RIGI_MECA", **common)
    masses = _call("CALC_MATR_ELEM", ctx, OPTION="MASS_MECA", **common)
    numbering = _call("NUME_DDL", ctx, MATR_RIGI=(rigidity,))
    stiffness = _call("ASSE_MATRICE", ctx, MATR_ELEM=rigidity, NUME_DDL=numbering)
    mass = _call("ASSE_MATRICE", ctx, MATR_ELEM=masses, NUME_DDL=numbering)
    frequencies = (args.get("CALC_FREQ") or [{}])[0]
    count = int(frequencies.get("NMAX_FREQ", 10))
    modes = _call("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                  CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": count}],
                  VERI_MODE=[{"STOP_ERREUR": frequencies.get("STOP_ERREUR", "OUI")}])
    interfaces = args["INTERFACE"]
    shifts = [float(i.get("FREQ", 1.0)) for i in interfaces]
    if len(set(shifts)) > 1:
        ctx.warn("W-SSD-FREQ", "the INTERFACE occurrences give different FREQ: the last "
                 "differing one is used", path=f"{command} / INTERFACE")
    interface = _call("DEFI_INTERF_DYNA", ctx, NUME_DDL=numbering, FREQ=shifts[-1],
                      INTERFACE=[{k: v for k, v in i.items() if k != "FREQ"}
                                 for i in interfaces])  # no MASQUE through the macro
    basis = _call("DEFI_BASE_MODALE", ctx, CLASSIQUE=[
        {"INTERF_DYNA": interface, "MODE_MECA": (modes,), "NMAX_MODE": count}])
    macro = _call("MACR_ELEM_DYNA", ctx, BASE_MODALE=basis, MATR_RIGI=stiffness,
                  MATR_MASS=mass)
    produced: dict[str, Any] = {}
    target = ctx.call.target if ctx.call is not None else None
    if target is None:
        ctx.error("E-RESULT-UNNAMED", "CREA_ELEM_SSD produces a macro-element; assign it to "
                  "a name", path=command)
    produced[target] = macro
    if args.get("NUME_DDL") is not None:
        produced[output_name(args["NUME_DDL"], ctx, f"{command} / NUME_DDL")] = numbering
    return produced


@implements("ASSE_ELEM_SSD")
def asse_elem_ssd(args: dict[str, Any], ctx: RunContext) -> dict[str, Any]:
    command = "ASSE_ELEM_SSD"
    outputs = args["RESU_ASSE_SSD"][0]
    liaisons = [dict(occurrence, OPTION="CLASSIQUE") for occurrence in args["LIAISON"]]
    model = _call("DEFI_MODELE_GENE", ctx, SOUS_STRUC=[
        {"NOM": o["NOM"], "MACR_ELEM_DYNA": o["MACR_ELEM_DYNA"],
         "ANGL_NAUT": tuple(np.asarray(o.get("ANGL_NAUT", (0.0, 0.0, 0.0)), dtype=float)),
         "TRANS": tuple(np.asarray(o.get("TRANS", (0.0, 0.0, 0.0)), dtype=float))}
        for o in args["SOUS_STRUC"]], LIAISON=liaisons, VERIF=args.get("VERIF") or [{}])
    import ressort.commands.projection  # noqa: F401  (registers NUME_DDL_GENE)

    numbering = _call("NUME_DDL_GENE", ctx, MODELE_GENE=model,
                      METHODE=args.get("METHODE", "CLASSIQUE"),
                      STOCKAGE=args.get("STOCKAGE", "LIGN_CIEL"))
    stiffness = _call("ASSE_MATR_GENE", ctx, NUME_DDL_GENE=numbering, OPTION="RIGI_GENE")
    mass = _call("ASSE_MATR_GENE", ctx, NUME_DDL_GENE=numbering, OPTION="MASS_GENE")
    where = f"{command} / RESU_ASSE_SSD"
    return {output_name(outputs["MODELE"], ctx, f"{where} / MODELE"): model,
            output_name(outputs["NUME_DDL_GENE"], ctx, f"{where} / NUME_DDL_GENE"): numbering,
            output_name(outputs["RIGI_GENE"], ctx, f"{where} / RIGI_GENE"): stiffness,
            output_name(outputs["MASS_GENE"], ctx, f"{where} / MASS_GENE"): mass}
