"""The sub-structured three-mass chain of test_substructuring (its docstring has the hand
values): one 3-node sub-structure n1 -1- n2 -1- n3, two copies tied at the middle."""

from __future__ import annotations

from typing import Any

import ressort.commands.substructuring  # noqa: F401  (registers the commands)
from support.structure import assembled, dis_t, mesh, run


def _substructure(ctx: Any, blocked: tuple[str, ...] = ("N1", "N3")) -> tuple[Any, ...]:
    grid = mesh([(0.0, 0.0, 0.0), (0.1, 0.0, 0.0), (0.2, 0.0, 0.0)],
                segments=((0, 1), (1, 2)), groups_ma={"SPRINGS": [3, 4]})
    model = dis_t(grid, ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"GROUP_MA": ("SPRINGS",), "CARA": "K_T_D_L", "VALE": (1.0, 0.0, 0.0)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (0.0,)},
        {"MAILLE": ("P2", "P3"), "CARA": "M_T_D_N", "VALE": (1.0,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model, DDL_IMPO=[
        {"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}, {"NOEUD": blocked, "DX": 0.0}])
    push = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               FORCE_NODALE=[{"NOEUD": ("N2",), "FX": 1.0}])
    numbering, stiffness, mass = assembled(model, cara, (load,), ctx)
    vectors = run("CALC_VECT_ELEM", ctx, OPTION="CHAR_MECA", CHARGE=(push,))
    force = run("ASSE_VECTEUR", ctx, VECT_ELEM=vectors, NUME_DDL=numbering)
    modes = run("MODE_ITER_SIMULT", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                CALC_FREQ=[{"OPTION": "PLUS_PETITE", "NMAX_FREQ": 1}])
    return numbering, stiffness, mass, force, modes


def _interface(ctx: Any, numbering: Any, name: str, node: str, kind: str = "CRAIGB") -> Any:
    return run("DEFI_INTERF_DYNA", ctx, NUME_DDL=numbering, INTERFACE=[
        {"NOM": name, "TYPE": kind, "NOEUD": (node,), "MASQUE": ("DY", "DZ")}], FREQ=1.0)


def _macro(ctx: Any, interface: Any, modes: Any) -> Any:
    basis = run("DEFI_BASE_MODALE", ctx, CLASSIQUE=[
        {"INTERF_DYNA": interface, "MODE_MECA": (modes,), "NMAX_MODE": 1}])
    return run("MACR_ELEM_DYNA", ctx, BASE_MODALE=basis)


def _model(ctx: Any, translation: float = 0.2, method: str = "CLASSIQUE") -> dict[str, Any]:
    numbering, stiffness, mass, force, modes = _substructure(ctx)
    left = _macro(ctx, _interface(ctx, numbering, "RIGHT", "N3"), modes)
    right = _macro(ctx, _interface(ctx, numbering, "LEFT", "N1"), modes)
    model = run("DEFI_MODELE_GENE", ctx, SOUS_STRUC=[
        {"NOM": "S1", "MACR_ELEM_DYNA": left, "ANGL_NAUT": (0.0, 0.0, 0.0),
         "TRANS": (0.0, 0.0, 0.0)},
        {"NOM": "S2", "MACR_ELEM_DYNA": right, "ANGL_NAUT": (0.0, 0.0, 0.0),
         "TRANS": (translation, 0.0, 0.0)}],
        LIAISON=[{"SOUS_STRUC_1": "S1", "INTERFACE_1": "RIGHT", "SOUS_STRUC_2": "S2",
                  "INTERFACE_2": "LEFT", "OPTION": "CLASSIQUE"}],
        VERIF=[{"STOP_ERREUR": "OUI", "PRECISION": 1e-6, "CRITERE": "RELATIF"}])
    gene = run("NUME_DDL_GENE", ctx, MODELE_GENE=model, METHODE=method, STOCKAGE="LIGN_CIEL")
    k = run("ASSE_MATR_GENE", ctx, NUME_DDL_GENE=gene, OPTION="RIGI_GENE")
    m = run("ASSE_MATR_GENE", ctx, NUME_DDL_GENE=gene, OPTION="MASS_GENE")
    f = run("ASSE_VECT_GENE", ctx, NUME_DDL_GENE=gene,
            CHAR_SOUS_STRUC=[{"SOUS_STRUC": "S1", "VECT_ASSE": force}])
    return dict(numbering=numbering, stiffness=stiffness, mass=mass, force=force, modes=modes,
                left=left, right=right, model=model, gene=gene, k=k, m=m, f=f)
