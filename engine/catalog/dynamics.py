"""Modal transient dynamics: DEFI_OBSTACLE, DYNA_TRAN_MODAL, DYNA_VIBRA.

Facts, and where they come from (the reference code's public catalogs):

- The version 11 stable catalog (2013, ``cataSTA11``) for the structure of
  DYNA_TRAN_MODAL and DYNA_VIBRA: SCHEMA_TEMPS (default NEWMARK), MATR_MASS / MATR_RIGI
  / MATR_AMOR, AMOR_MODAL, ETAT_INIT (RESULTAT, DEPL, VITE), INCREMENT, ARCHIVAGE,
  EXCIT, CHOC, VERI_CHOC, FLAMBAGE, ANTI_SISM, RELA_EFFO_DEPL / _VITE, IMPRESSION.
- The 2010 catalog (version 10) for what that 2013 catalog no longer had: LAME_FLUIDE
  with ALPHA, BETA, CHI, DELTA (default 0) in CHOC, RELA_TRANSIS, and the fluid-film
  parameters NMAX_ITER (20), RESI_RELA (1e-3), LAMBDA (10); the Eficas converter from
  version 10 to 11 moves these three into the factor keyword PARA_LAME_FLUI, renames
  ETAT_INIT's RESU_GENE → RESULTAT and DEPL_INIT_GENE / VITE_INIT_GENE → DEPL / VITE,
  and METHODE → SCHEMA_TEMPS/SCHEMA (inserting 'EULER' when METHODE was absent). A later
  converter removes LAME_FLUIDE and PARA_LAME_FLUI, so versions 11.0–11.x had them.
- The 2010 SOLVEUR of DYNA_TRAN_MODAL (LDLT by default).

Ressort integrates with EULER, NEWMARK (the default), DEVOGE, ADAPT_ORDRE2/1 and
RUNGE_KUTTA_54/32. The combinations the 2013 reference refuses (schemes.md §7) are
refused here before anything runs, each with its own code and a hint naming a scheme
that accepts it (``scheme_checks``). ITMI (it needs CALC_FLUI_STRU's fluid-elastic
basis) is a valid value reported as not supported, and so are the features listed with
a reason below (imposed support motion, static correction, buckling, seismic devices,
nonlinear relations...).
"""

from __future__ import annotations

from typing import Any

from ressort.catalog.common import criterion, info, title, yes_no
from ressort.catalog.physical_dynamics import (
    HARMONIC_RULES,
    adaptive_step_keywords,
    harmonic_keywords,
    increment_instants,
    physical_transient_keywords,
)
from ressort.catalog.schema import (
    ENSEMBLE,
    EXCLUS,
    FUNCTION_TYPES,
    INT,
    MANY,
    NODE,
    NODE_GROUP,
    PRESENT_ABSENT,
    PRESENT_PRESENT,
    REAL,
    TEXT,
    UN_PARMI,
    All,
    Block,
    ByCondition,
    Command,
    Eq,
    Factor,
    In,
    Present,
    Simple,
)

# ----------------------------------------------------------------------------- DEFI_OBSTACLE

OBSTACLE_TYPES = ("CERCLE", "PLAN_Y", "PLAN_Z", "DISCRET", "BI_CERCLE", "BI_PLAN_Y",
                  "BI_PLAN_Z", "BI_CERC_INT")

DEFI_OBSTACLE = Command(
    "DEFI_OBSTACLE",
    Simple("TYPE", TEXT, mandatory=True, default="CERCLE", into=OBSTACLE_TYPES,
           unsupported={"DISCRET": "polygonal (DISCRET) obstacles are not supported yet",
                        "BI_CERC_INT": "BI_CERC_INT obstacles are not supported yet"},
           doc="shape of the obstacle; BI_* obstacles act between two nodes"),
    Simple("VALE", REAL, max=MANY, doc="polygon of a DISCRET obstacle"),
    Simple("VERIF", TEXT, default="FERME"),
    result="table_fonction",
    doc="An obstacle for CHOC (a table describing its shape in the reference code).")

# ----------------------------------------------------------------------------- transients

_NOT_YET = {"ITMI": "ITMI needs a fluid-elastic modal basis (CALC_FLUI_STRU), which "
                    "Ressort does not compute; use ADAPT_ORDRE2 or EULER",
            "WILSON": "WILSON is refused on a generalized basis (BASE_CALCUL='GENE'), as by "
                      "the reference; use NEWMARK",
            "DIFF_CENTRE": "DIFF_CENTRE is refused on a generalized basis "
                           "(BASE_CALCUL='GENE'), as by the reference; use EULER"}
_ROTOR = "rotor dynamics (gyroscopic coupling, cracked rotors, EDYOS bearings) is not " \
         "supported"
_RELATIONS = "nonlinear force relations are not supported"

TRAN_MODAL_SCHEMES = ("NEWMARK", "EULER", "DEVOGE", "ADAPT_ORDRE1", "ADAPT_ORDRE2", "ITMI",
                      "RUNGE_KUTTA_54", "RUNGE_KUTTA_32")
VIBRA_SCHEMES = ("NEWMARK", "WILSON", "ADAPT_ORDRE2", "DIFF_CENTRE", "ADAPT_ORDRE1", "DEVOGE",
                 "EULER", "ITMI", "RUNGE_KUTTA_54", "RUNGE_KUTTA_32")


# DIS_CHOC's 2016 friction along the first tangent only (dialect_modern.md §1.2 row 11);
# a 2013 CHOC may give it too: the internal form of COMPORTEMENT keeps it
_UNIDIRECTIONNEL = Simple(
    "UNIDIRECTIONNEL", TEXT, default="NON", into=("OUI", "NON"),
    doc="OUI: friction acts along the first tangent of the obstacle only (since 2016-10-06)")


def _schemes(schemes: tuple[str, ...]) -> Factor:
    blocks = [
        Block(Eq("SCHEMA", "NEWMARK"),
              Simple("BETA", REAL, default=0.25), Simple("GAMMA", REAL, default=0.5)),
        # the default is the era's (1e-3 in 2013, 1e-5 in the 2015 driver: §2.9), applied
        # by the command; ALPHA is the 2015 driver's only
        Block(In("SCHEMA", ("RUNGE_KUTTA_54", "RUNGE_KUTTA_32")),
              Simple("TOLERANCE", REAL, doc="error tolerance (1e-3; 2015 driver: 1e-5)"),
              Simple("ALPHA", REAL, doc="error-scale shift (2015 driver; 0)")),
        # 2015 driver only (dialect_modern.md §2.8): adaptive DEVOGE; refused otherwise
        Block(Eq("SCHEMA", "DEVOGE"),
              Simple("TOLERANCE", REAL, doc="DEVOGE error tolerance (2015 driver; 1e-5)"),
              Simple("ALPHA", REAL, doc="DEVOGE error-scale shift (2015 driver; 0)")),
        Block(Eq("SCHEMA", "ITMI"),
              Simple("BASE_ELAS_FLUI", "melasflu"), Simple("NUME_VITE_FLUI", INT),
              yes_no("ETAT_STAT", "NON"), Simple("PREC_DUREE", REAL, default=1.0e-2),
              yes_no("CHOC_FLUI", "NON"), Simple("NB_MODE", INT), Simple("NB_MODE_FLUI", INT),
              Simple("TS_REG_ETAB", REAL),
              rules=(ENSEMBLE("BASE_ELAS_FLUI", "NUME_VITE_FLUI"),)),
    ]
    if "WILSON" in schemes:
        blocks.append(Block(Eq("SCHEMA", "WILSON"), Simple("THETA", REAL, default=1.4)))
    return Factor(
        "SCHEMA_TEMPS",
        Simple("SCHEMA", TEXT, default="NEWMARK", into=schemes,
               unsupported={s: _NOT_YET[s] for s in schemes if s in _NOT_YET},
               doc="time integration scheme; the default is NEWMARK since 2011 (the older "
                   "METHODE defaulted to EULER)"),
        *blocks,
        status="d", doc="time integration scheme")


def _choc() -> Factor:
    return Factor(
        "CHOC",
        Simple("INTITULE", TEXT, doc="label of the choc in the results"),
        Simple("GROUP_MA", "grma", max=MANY, doc="SEG2 cells whose nodes are NOEUD_1/2"),
        Simple("MAILLE", "ma", max=MANY),
        Simple("NOEUD_1", NODE, doc="the node that hits the obstacle"),
        Simple("NOEUD_2", NODE, doc="the second node (BI_* obstacles)"),
        Simple("GROUP_NO_1", NODE_GROUP, doc="a group of one node, instead of NOEUD_1"),
        Simple("GROUP_NO_2", NODE_GROUP, doc="a group of one node, instead of NOEUD_2"),
        Simple("OBSTACLE", "table_fonction", mandatory=True, doc="from DEFI_OBSTACLE"),
        Simple("ORIG_OBST", REAL, min=3, max=3, doc="origin of the obstacle frame"),
        Simple("NORM_OBST", REAL, mandatory=True, min=3, max=3,
               doc="normal of the obstacle (local x axis)"),
        Simple("ANGL_VRIL", REAL, doc="twist angle about NORM_OBST, degrees"),
        Simple("JEU", REAL, default=1.0, doc="gap (single-node obstacles)"),
        Simple("DIST_1", REAL, val_min=0.0, doc="half-thickness on the side of node 1"),
        Simple("DIST_2", REAL, val_min=0.0, doc="half-thickness on the side of node 2"),
        Simple("SOUS_STRUC_1", TEXT, doc="sub-structure of node 1 (modes of a generalized "
               "model)"),
        Simple("SOUS_STRUC_2", TEXT, doc="sub-structure of node 2"),
        Simple("REPERE", TEXT, default="GLOBAL"),
        Simple("RIGI_NOR", REAL, doc="normal contact stiffness"),
        Simple("AMOR_NOR", REAL, default=0.0, doc="normal contact damping"),
        Simple("RIGI_TAN", REAL, default=0.0, doc="tangential stiffness (friction)"),
        Simple("AMOR_TAN", REAL, doc="tangential damping (friction)"),
        Simple("FROTTEMENT", TEXT, default="NON", into=("NON", "COULOMB", "COULOMB_STAT_DYNA"),
               doc="COULOMB: one coefficient; COULOMB_STAT_DYNA: the stick threshold "
                   "COULOMB_STAT and the sliding force COULOMB_DYNA"),
        Block(Eq("FROTTEMENT", "COULOMB"),
              Simple("COULOMB", REAL, mandatory=True, doc="friction coefficient"),
              _UNIDIRECTIONNEL),
        Block(Eq("FROTTEMENT", "COULOMB_STAT_DYNA"),
              Simple("COULOMB_STAT", REAL, mandatory=True),
              Simple("COULOMB_DYNA", REAL, mandatory=True), _UNIDIRECTIONNEL),
        Simple("LAME_FLUIDE", TEXT, default="NON", into=("OUI", "NON"),
               doc="fluid-film force while the gap is open (versions 7–11)"),
        Block(Eq("LAME_FLUIDE", "OUI"),
              Simple("ALPHA", REAL, default=0.0, doc="added-mass coefficient"),
              Simple("BETA", REAL, default=0.0, doc="pressure-loss coefficient"),
              Simple("CHI", REAL, default=0.0, doc="viscous coefficient"),
              Simple("DELTA", REAL, default=0.0, doc="pressure-loss coefficient")),
        max=MANY,
        rules=(UN_PARMI("MAILLE", "GROUP_MA", "NOEUD_1", "GROUP_NO_1"),
               EXCLUS("NOEUD_2", "GROUP_NO_2"),
               PRESENT_ABSENT("GROUP_MA", "NOEUD_2", "GROUP_NO_2"),
               PRESENT_ABSENT("MAILLE", "NOEUD_2", "GROUP_NO_2")),
        doc="localised nonlinearities: contact, friction, fluid film")


def _relation(name: str) -> Factor:
    return Factor(name,
                  Simple("NOEUD", NODE), Simple("GROUP_NO", NODE_GROUP,
                                                doc="the node as a group (since 2015-12-01)"),
                  Simple("SOUS_STRUC", TEXT),
                  Simple("NOM_CMP", TEXT),
                  Simple("RELATION", FUNCTION_TYPES, mandatory=True),
                  max=MANY, rules=(UN_PARMI("NOEUD", "GROUP_NO"),),
                  **({"unsupported": _RELATIONS} if name == "RELA_TRANSIS" else {}),
                  doc="a force law of one nodal dof, of its displacement (RELA_EFFO_DEPL) or "
                      "velocity (RELA_EFFO_VITE); NOM_CMP is needed")


def _transient_keywords(schemes: tuple[str, ...], increments: int | None,
                        driver_2015: bool = False) -> tuple:
    """The keywords of a generalized (modal) transient, shared by DYNA_TRAN_MODAL and the
    TYPE_CALCUL='TRAN', BASE_CALCUL='GENE' branch of DYNA_VIBRA (``driver_2015``: the one
    that may run the 2015 driver, where PAS_ARCH combines with archive instants)."""
    return (
        _schemes(schemes),
        Simple("MATR_MASS", "matr_asse_gene_r", mandatory=True, doc="generalized mass"),
        Simple("MATR_RIGI", "matr_asse_gene_r", mandatory=True, doc="generalized stiffness"),
        Simple("MATR_AMOR", "matr_asse_gene_r", doc="generalized damping matrix"),
        Simple("VITESSE_VARIABLE", TEXT, default="NON", into=("OUI", "NON"),
               doc="OUI: gyroscopic terms Ω(t)·MATR_GYRO, Ω̇(t)·MATR_RIGY (NEWMARK, MATR_AMOR)"),
        Block(Eq("VITESSE_VARIABLE", "OUI"),
              Simple("MATR_GYRO", "matr_asse_gene_r", mandatory=True),
              Simple("VITE_ROTA", ("fonction", "formule"), mandatory=True),
              Simple("MATR_RIGY", "matr_asse_gene_r"),
              Simple("ACCE_ROTA", ("fonction", "formule"))),
        Block(Eq("VITESSE_VARIABLE", "NON"),
              Simple("VITE_ROTA", REAL, mandatory=True, default=0.0,
                     doc="rotation speed (gyroscopic terms need MATR_GYRO)"),
              Factor("COUPLAGE_EDYOS", Simple("PAS_TPS_EDYOS", REAL, mandatory=True),
                     unsupported=_ROTOR)),
        Factor("AMOR_MODAL",
               Simple("AMOR_REDUIT", REAL, max=MANY,
                      doc="reduced damping per mode (the last one repeats)"),
               Simple("LIST_AMOR", "listr8", doc="reduced damping per mode, as a list"),
               rules=(EXCLUS("AMOR_REDUIT", "LIST_AMOR"),), doc="modal damping"),
        Factor("ROTOR_FISS",
               Simple("NOEUD_D", NODE), Simple("GROUP_NO_D", NODE_GROUP),
               Simple("NOEUD_G", NODE), Simple("GROUP_NO_G", NODE_GROUP),
               Simple("ANGL_INIT", REAL, default=0.0, doc="crack angle at t = 0, degrees"),
               Simple("ANGL_ROTA", ("fonction", "formule"),
                      unsupported="a variable rotor angle (ANGL_ROTA) is not supported; "
                                  "give ANGL_INIT and VITE_ROTA"),
               Simple("K_PHI", ("fonction", "formule"), mandatory=True,
                      doc="bending stiffness of the crack against its opening angle"),
               Simple("DK_DPHI", ("fonction", "formule"), mandatory=True,
                      doc="its derivative"),
               max=MANY,
               rules=(UN_PARMI("NOEUD_D", "GROUP_NO_D"), EXCLUS("NOEUD_G", "GROUP_NO_G"),
                      PRESENT_PRESENT("NOEUD_D", "NOEUD_G"),
                      PRESENT_PRESENT("GROUP_NO_D", "GROUP_NO_G")),
               doc="a breathing crack between two lip nodes of a rotor (EULER only)"),
        Factor("PALIER_EDYOS", max=MANY, open=True, unsupported=_ROTOR),
        Factor("ETAT_INIT",
               Simple("RESULTAT", "tran_gene",
                      doc="start from a previous transient (RESU_GENE before version 11)"),
               Block(Present("RESULTAT"),
                     Simple("INST_INIT", REAL), Simple("NUME_ORDRE", INT),
                     *criterion(),
                     rules=(EXCLUS("NUME_ORDRE", "INST_INIT"),)),
               Simple("DEPL", "vect_asse_gene",
                      doc="initial generalized displacement (DEPL_INIT_GENE before 11)"),
               Simple("VITE", "vect_asse_gene",
                      doc="initial generalized velocity (VITE_INIT_GENE before 11)"),
               rules=(EXCLUS("RESULTAT", "DEPL"), EXCLUS("RESULTAT", "VITE")),
               doc="initial state (zero by default)"),
        Factor("INCREMENT",
               *increment_instants(),
               Simple("VERI_PAS", TEXT, default="OUI", into=("OUI", "NON"),
                      doc="check PAS against the stability limit (error if too large)"),
               *adaptive_step_keywords(),
               Simple("PAS_MAXI", REAL), Simple("PAS_MINI", REAL),
               status="o", max=increments, rules=(UN_PARMI("LIST_INST", "PAS"),),
               doc="time stepping (adaptive schemes use the COEF_*, PAS_* keywords)"),
        Factor("ARCHIVAGE",
               Simple("LIST_INST", "listr8"),
               Simple("INST", REAL, max=MANY),
               Simple("PAS_ARCH", INT, doc="archive every PAS_ARCH steps"),
               *criterion(),
               rules=(EXCLUS("LIST_INST", "INST") if driver_2015 else
                      EXCLUS("PAS_ARCH", "LIST_INST", "INST"),),
               doc="which instants are stored" + (" (PAS_ARCH with INST or LIST_INST: "
                                                  "2015 driver only)" if driver_2015 else "")),
        Factor("EXCIT",
               Simple("VECT_ASSE_GENE", "vect_asse_gene", doc="projected force F_e"),
               Simple("NUME_ORDRE", INT, unsupported="excitation by mode number is not "
                                                     "supported"),
               Simple("FONC_MULT", FUNCTION_TYPES, doc="time function g_e(t)"),
               Simple("COEF_MULT", REAL, doc="constant factor"),
               Simple("ACCE", FUNCTION_TYPES,
                      doc="support acceleration: the load's multiplier (as FONC_MULT)"),
               Simple("VITE", FUNCTION_TYPES, doc="support velocity (absolute motion)"),
               Simple("DEPL", FUNCTION_TYPES, doc="support displacement (absolute motion)"),
               Simple("MULT_APPUI", TEXT, into=("OUI",),
                      doc="one support of a multi-support excitation (seismic.md)"),
               Block(Eq("MULT_APPUI", "OUI"),
                     Simple("DIRECTION", REAL, max=MANY,
                            doc="direction of this support's motion (3 or 6 values; needed)"),
                     Simple("NOEUD", NODE, max=MANY), Simple("GROUP_NO", NODE_GROUP, max=MANY),
                     rules=(EXCLUS("NOEUD", "GROUP_NO"),)),
               Simple("CORR_STAT", TEXT, into=("OUI",),
                      doc="add the residual static correction of this load (MODE_CORR)"),
               Block(Eq("CORR_STAT", "OUI"),
                     Simple("D_FONC_DT", FUNCTION_TYPES, mandatory=True),
                     Simple("D_FONC_DT2", FUNCTION_TYPES, mandatory=True)),
               max=MANY,
               rules=(UN_PARMI("FONC_MULT", "COEF_MULT", "ACCE"),
                      UN_PARMI("VECT_ASSE_GENE", "NUME_ORDRE"),
                      PRESENT_PRESENT("ACCE", "VITE", "DEPL"),
                      EXCLUS("MULT_APPUI", "CORR_STAT"),
                      PRESENT_PRESENT("MULT_APPUI", "ACCE")),
               doc="external forces g_e(t)·F_e"),
        Simple("MODE_STAT", "mode_meca",
               doc="static modes of the supports (MODE_STATIQUE), for MULT_APPUI"),
        Simple("MODE_CORR", ("mult_elas", "mode_meca"),
               doc="static response to each EXCIT's load, in EXCIT order (CORR_STAT)"),
        Factor("EXCIT_RESU",
               Simple("RESULTAT", "tran_gene", mandatory=True),
               Simple("COEF_MULT", REAL, default=1.0),
               max=MANY, unsupported="excitation by a previous transient is not supported"),
        _choc(),
        Factor("PARA_LAME_FLUI",
               Simple("NMAX_ITER", INT, default=20, doc="fixed-point iterations at most"),
               Simple("RESI_RELA", REAL, default=1.0e-3, doc="fixed-point tolerance"),
               Simple("LAMBDA", REAL, default=10.0, doc="relaxation of the added mass"),
               status="d",
               doc="added-mass fixed point of the fluid-film chocs (versions 11.0–11.x)"),
        Factor("VERI_CHOC",
               yes_no("STOP_CRITERE", "OUI"), Simple("SEUIL", REAL, default=0.5),
               max=MANY, doc="check of the modal basis against the choc forces"),
        Factor("FLAMBAGE",
               Simple("NOEUD_1", NODE), Simple("NOEUD_2", NODE),
               Simple("GROUP_NO_1", NODE_GROUP), Simple("GROUP_NO_2", NODE_GROUP),
               Simple("OBSTACLE", "table_fonction", mandatory=True),
               Simple("ORIG_OBST", REAL, max=MANY),
               Simple("NORM_OBST", REAL, mandatory=True, max=MANY),
               Simple("ANGL_VRIL", REAL), Simple("JEU", REAL, default=1.0),
               Simple("DIST_1", REAL), Simple("DIST_2", REAL),
               Simple("REPERE", TEXT, default="GLOBAL"), Simple("RIGI_NOR", REAL),
               Simple("INTITULE", TEXT, doc="label of the link in the results"),
               Simple("FNOR_CRIT", REAL), Simple("FNOR_POST_FL", REAL),
               Simple("RIGI_NOR_POST_FL", REAL),
               max=MANY, rules=(UN_PARMI("NOEUD_1", "GROUP_NO_1"),
                                EXCLUS("NOEUD_2", "GROUP_NO_2")),
               doc="a contact that buckles at FNOR_CRIT and keeps its crush"),
        Factor("ANTI_SISM",
               Simple("NOEUD_1", NODE), Simple("NOEUD_2", NODE),
               Simple("GROUP_NO_1", NODE_GROUP), Simple("GROUP_NO_2", NODE_GROUP),
               Simple("INTITULE", TEXT, doc="label of the link in the results"),
               Simple("RIGI_K1", REAL, default=0.0), Simple("RIGI_K2", REAL, default=0.0),
               Simple("SEUIL_FX", REAL, default=0.0), Simple("C", REAL, default=0.0),
               Simple("PUIS_ALPHA", REAL, default=0.0), Simple("DX_MAX", REAL, default=1.0),
               max=MANY, rules=(UN_PARMI("NOEUD_1", "GROUP_NO_1"),
                                UN_PARMI("NOEUD_2", "GROUP_NO_2")),
               doc="an anti-seismic device between two nodes, in its own frame"),
        _relation("RELA_EFFO_DEPL"),
        _relation("RELA_TRANSIS"),
        _relation("RELA_EFFO_VITE"),
        info(),
        Factor("IMPRESSION",
               Simple("TOUT", TEXT, into=("OUI",)),
               Simple("NIVEAU", TEXT, into=("DEPL_LOC", "VITE_LOC", "FORC_LOC", "TAUX_CHOC")),
               Simple("INST_INIT", REAL), Simple("INST_FIN", REAL),
               max=MANY, rules=(EXCLUS("TOUT", "NIVEAU"),),
               doc="printed choc diagnostics; no effect on results"),
        Factor("SOLVEUR",
               Simple("METHODE", TEXT, default="LDLT", into=("LDLT", "MUMPS", "MULT_FRONT")),
               status="d", open=True, doc="linear solver options; no effect in Ressort"),
        title(),
    )


_TRANSIENT_RULES = (EXCLUS("AMOR_MODAL", "MATR_AMOR"), PRESENT_ABSENT("MODE_STAT", "MODE_CORR"))
DRIVERS = ("2013", "2015")
ADAPTIVE = ("ADAPT_ORDRE2", "ADAPT_ORDRE1", "RUNGE_KUTTA_54", "RUNGE_KUTTA_32")


def _occurrences(value: Any) -> list[dict]:
    if isinstance(value, dict):
        return [value]
    if isinstance(value, list | tuple):
        return [v for v in value if isinstance(v, dict)]
    return []


def _number(value: Any) -> float | None:
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) \
        else None


def rotor_checks(bound: dict, report) -> None:
    """VITESSE_VARIABLE='OUI' with MATR_AMOR (where it acts, commands/rotor_transient.py):
    NEWMARK only, and NEWMARK needs ACCE_ROTA — said by ``check`` before anything runs."""
    if bound.get("VITESSE_VARIABLE") != "OUI" or bound.get("MATR_AMOR") is None:
        return
    schema = _occurrences(bound.get("SCHEMA_TEMPS"))
    scheme = schema[0].get("SCHEMA") if schema else None
    if isinstance(scheme, str) and scheme != "NEWMARK":
        report("E-ROTOR-SCHEME", f"VITESSE_VARIABLE='OUI' is integrated by NEWMARK only, not "
               f"{scheme}", ("SCHEMA_TEMPS", "SCHEMA"), "SCHEMA_TEMPS=_F(SCHEMA='NEWMARK')")
    elif scheme == "NEWMARK" and "ACCE_ROTA" not in bound:
        report("E-ROTOR-ACCE", "VITESSE_VARIABLE='OUI' with NEWMARK needs ACCE_ROTA (the "
               "reference evaluates it at every step)", ("ACCE_ROTA",),
               "give ACCE_ROTA, the derivative of VITE_ROTA (a FORMULE of INST)")


def scheme_checks(bound: dict, report) -> None:
    """What the 2013 reference refuses per scheme (schemes.md §7.2, §7.3, §7.5).

    ``report(code, message, keyword_path, hint)``; values the static check cannot know
    (UNKNOWN) are skipped — the run-time binding checks them again.
    """
    schema = _occurrences(bound.get("SCHEMA_TEMPS"))
    scheme = schema[0].get("SCHEMA") if schema else None
    if not isinstance(scheme, str):
        return
    if bound.get("DRIVER") == "2015":
        driver_2015_checks(bound, scheme, schema[0], report)
        return
    archive = _occurrences(bound.get("ARCHIVAGE"))
    if "DRIVER" in bound and archive and "PAS_ARCH" in archive[0] \
            and ({"INST", "LIST_INST"} & set(archive[0])):
        report("E-CATALOG-RULE", "PAS_ARCH and INST / LIST_INST exclude each other (before "
               "the 2015 driver)", ("ARCHIVAGE", "PAS_ARCH"),
               "rule EXCLUS(PAS_ARCH, LIST_INST, INST): keep one of them, or run the 2015 "
               "driver (DRIVER='2015'), which archives both")
    if scheme.startswith("RUNGE_KUTTA") and schema[0].get("ALPHA") is not None:
        report("E-CATALOG-UNKNOWN-KEYWORD", f"{scheme} takes ALPHA only in the 2015 driver",
               ("SCHEMA_TEMPS", "ALPHA"),
               "remove ALPHA, or run the 2015 driver (DRIVER='2015')")
    if scheme == "DEVOGE" and schema[0].get("TOLERANCE") is not None:
        report("E-CATALOG-UNKNOWN-KEYWORD", "DEVOGE takes TOLERANCE only in the 2015 driver "
               "(adaptive DEVOGE)", ("SCHEMA_TEMPS", "TOLERANCE"),
               "remove TOLERANCE, or run the 2015 driver (DRIVER='2015')")
    chocs = _occurrences(bound.get("CHOC"))
    increment = _occurrences(bound.get("INCREMENT"))
    if scheme == "NEWMARK" and chocs:
        report("E-SCHEME-CHOC", "NEWMARK does not take CHOC (the reference refuses it: "
               "ALGORITH5_75)", ("CHOC",),
               "use DEVOGE, EULER, ADAPT_ORDRE2 or RUNGE_KUTTA_54, which accept CHOC")
    for keyword, code, what in (("FLAMBAGE", "E-SCHEME-FLAMBAGE", "FLAMBAGE"),
                                ("ANTI_SISM", "E-SCHEME-ANTI-SISM", "ANTI_SISM"),
                                ("RELA_EFFO_DEPL", "E-SCHEME-RELA-EFFO", "RELA_EFFO_DEPL"),
                                ("RELA_EFFO_VITE", "E-SCHEME-RELA-EFFO", "RELA_EFFO_VITE")):
        if scheme == "NEWMARK" and _occurrences(bound.get(keyword)):
            report(code, f"NEWMARK does not take {what} (the reference ignores or refuses "
                   "it: no link data reach its NEWMARK, ALGORITH5_75)", (keyword,),
                   "use EULER, DEVOGE, ADAPT_ORDRE2 or RUNGE_KUTTA_54, which evaluate it")
    if scheme != "EULER" and _occurrences(bound.get("ROTOR_FISS")):
        report("E-SCHEME-ROTOR-FISS", f"{scheme} does not take ROTOR_FISS (the reference: "
               "ALGORITH5_80)", ("ROTOR_FISS",), "use SCHEMA='EULER', the only scheme that "
               "evaluates a cracked rotor")
    if _occurrences(bound.get("ROTOR_FISS")) and any(
            _occurrences(bound.get(k)) for k in ("CHOC", "ANTI_SISM", "FLAMBAGE")):
        report("E-DYNA-ROTOR-LINKS", "ROTOR_FISS with CHOC, ANTI_SISM or FLAMBAGE: the "
               "reference then computes none of those links' forces", ("ROTOR_FISS",),
               "run the cracked rotor and the links in separate transients")
    if scheme in ("RUNGE_KUTTA_54", "RUNGE_KUTTA_32", "DEVOGE") and any(
            c.get("LAME_FLUIDE") == "OUI" for c in chocs):
        report("E-SCHEME-FLUID", f"{scheme} does not take a fluid film (CHOC / "
               "LAME_FLUIDE='OUI'); the reference refuses it with RUNGE_KUTTA (ALGORITH5_21) "
               "and leaves it undefined with DEVOGE", ("CHOC",),
               "use ADAPT_ORDRE2 or EULER, which integrate the fluid film")
    if scheme == "DEVOGE" and bound.get("MATR_AMOR") is not None:
        report("E-SCHEME-AMOR", "DEVOGE does not take MATR_AMOR (the reference refuses it: "
               "ALGORITH5_67); it only knows modal damping", ("MATR_AMOR",),
               "give AMOR_MODAL instead, or use NEWMARK, EULER, ADAPT_ORDRE2 or "
               "RUNGE_KUTTA_54, which accept MATR_AMOR")
    if scheme == "ITMI" and schema[0].get("BASE_ELAS_FLUI") is None:
        report("E-SCHEME-ITMI", "ITMI needs a fluid-elastic basis: SCHEMA_TEMPS / "
               "BASE_ELAS_FLUI with NUME_VITE_FLUI (the reference: ALGORITH5_69)",
               ("SCHEMA_TEMPS", "BASE_ELAS_FLUI"),
               "use ADAPT_ORDRE2 or EULER, which need no fluid-elastic basis")
    if scheme == "NEWMARK" and _number(schema[0].get("BETA")) == 0.0:
        report("E-SCHEME-NEWMARK-BETA", "NEWMARK needs BETA != 0 (its implicit form "
               "divides by BETA; the reference: ALGORITH9_2)", ("SCHEMA_TEMPS", "BETA"),
               "use BETA=0.25 (average acceleration), or the explicit DEVOGE or EULER")
    if scheme in ADAPTIVE and increment:
        first = increment[0]
        if "LIST_INST" in first and "PAS" not in first:
            report("E-SCHEME-PAS", f"{scheme} needs INCREMENT / PAS, its initial step; "
                   "LIST_INST is refused (the reference: ALGORITH3_11)",
                   ("INCREMENT", "LIST_INST"),
                   "give PAS and INST_FIN, or use NEWMARK or EULER, which accept LIST_INST")
        step, maxi = _number(first.get("PAS")), _number(first.get("PAS_MAXI"))
        if step is not None and maxi is not None and maxi < step:
            report("E-DYNA-PAS-MAXI", f"PAS_MAXI = {maxi:g} is smaller than PAS = {step:g} "
                   "(the reference: DYNAMIQUE_15)", ("INCREMENT", "PAS_MAXI"),
                   "give PAS <= PAS_MAXI, or use NEWMARK, whose step is fixed")


def driver_2015_checks(bound: dict, scheme: str, schema: dict, report) -> None:
    """What the 2015 driver refuses (dialect_modern.md §1.2 row 24: the scheme refusals of
    2013 are gone); the schemes it runs differently from 2013 that Ressort lacks."""
    if scheme == "NEWMARK" and _occurrences(bound.get("CHOC")):
        report("E-NOT-SUPPORTED", "NEWMARK with chocs (the 2015 driver's explicit lag) is "
               "not supported yet", ("CHOC",), "use SCHEMA='DIFF_CENTRE'")


DYNA_TRAN_MODAL = Command(
    "DYNA_TRAN_MODAL",
    *_transient_keywords(TRAN_MODAL_SCHEMES, MANY),
    result="tran_gene",
    reuse="optional",
    rules=_TRANSIENT_RULES,
    checks=(scheme_checks, rotor_checks),
    doc="Transient response in generalized (modal) coordinates, with localised "
        "nonlinearities (CHOC, LAME_FLUIDE).")

_GENE_TRAN = All(Eq("TYPE_CALCUL", "TRAN"), Eq("BASE_CALCUL", "GENE"))

DYNA_VIBRA = Command(
    "DYNA_VIBRA",
    Simple("BASE_CALCUL", TEXT, mandatory=True, into=("PHYS", "GENE"),
           doc="GENE: modal coordinates; PHYS: physical dofs"),
    Simple("TYPE_CALCUL", TEXT, mandatory=True, into=("HARM", "TRAN"),
           doc="TRAN: transient; HARM: harmonic"),
    Block(_GENE_TRAN, *_transient_keywords(VIBRA_SCHEMES, 1, driver_2015=True),
          Simple("DRIVER", TEXT, default="2013", into=DRIVERS,
                 doc="Ressort's own: the reference's transient driver of that year "
                     "(2015: NEWMARK load at the step start, archive instants with "
                     "PAS_ARCH, adaptive DEVOGE; dialect_modern.md §2); the driver-2015 "
                     "dialect rule writes it for decks of 2015 and later"),
          rules=_TRANSIENT_RULES, doc="the DYNA_TRAN_MODAL keywords"),
    Block(All(Eq("TYPE_CALCUL", "TRAN"), Eq("BASE_CALCUL", "PHYS")),
          *physical_transient_keywords(), rules=(EXCLUS("AMOR_MODAL", "MATR_AMOR"),),
          doc="the DYNA_LINE_TRAN keywords (ressort.catalog.physical_dynamics)"),
    Block(Eq("TYPE_CALCUL", "HARM"), *harmonic_keywords(), rules=HARMONIC_RULES,
          doc="the DYNA_LINE_HARM keywords (ressort.catalog.physical_dynamics)"),
    kind="macro",
    checks=(scheme_checks, rotor_checks),
    result=ByCondition((
        (All(Eq("BASE_CALCUL", "PHYS"), Eq("TYPE_CALCUL", "TRAN")), "dyna_trans"),
        (All(Eq("BASE_CALCUL", "PHYS"), Eq("TYPE_CALCUL", "HARM")), "dyna_harmo"),
        (All(Eq("BASE_CALCUL", "GENE"), Eq("TYPE_CALCUL", "TRAN")), "tran_gene"),
        (All(Eq("BASE_CALCUL", "GENE"), Eq("TYPE_CALCUL", "HARM")), "harm_gene"),
    )),
    reuse="optional",
    doc="Dynamics (2011–2013): with TYPE_CALCUL='TRAN', BASE_CALCUL='GENE' a macro over "
        "DYNA_TRAN_MODAL with the same keywords.")

COMMANDS = (DEFI_OBSTACLE, DYNA_TRAN_MODAL, DYNA_VIBRA)
