"""CALC_CHAR_SEISME, MULT_APPUI and the seismic restitution keywords on a small deck:
the load vectors against M Δ by hand, and every refusal with its code."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest

from ressort.interpreter.pipeline import run_deck

MESH = (Path(__file__).resolve().parents[2] / "decks" / "seismic_oscillator.mail").read_text()

DECK = """DEBUT()
MESH = LIRE_MAILLAGE(UNITE=20, FORMAT='ASTER')
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='SPRING', CARA='K_T_D_L', VALE=(100., 100., 0.)),
                               _F(GROUP_MA='MASS', CARA='M_T_D_N', VALE=3.)))
BLOCK = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=(_F(NOEUD='S', DX=0., DY=0., DZ=0.),
                                               _F(NOEUD='N1', DZ=0.)))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=BLOCK, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M, CALC_FREQ=_F(OPTION='PLUS_PETITE',
                                                                NMAX_FREQ=2))
STATIC = MODE_STATIQUE(MATR_RIGI=K, MODE_STAT=_F(NOEUD='S', TOUT_CMP='OUI'))
@BODY@
FIN()
"""

TRANSIENT = """
LOAD = CALC_CHAR_SEISME(MATR_MASS=M, DIRECTION=(1., 0., 0.), MODE_STAT=STATIC, NOEUD='S')
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('FGEN'), VECT_ASSE=LOAD))
ACC = FORMULE(NOM_PARA='INST', VALE='sin(INST)')
TRAN = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', SCHEMA_TEMPS=_F(SCHEMA='EULER'),
                  MATR_MASS=MGEN, MATR_RIGI=KGEN, @MODE_STAT@
                  EXCIT=_F(VECT_ASSE_GENE=FGEN, ACCE=ACC, VITE=ACC, DEPL=ACC,
                           MULT_APPUI='OUI', DIRECTION=(1., 0., 0.), NOEUD='S'),
                  INCREMENT=_F(INST_FIN=0.01, PAS=1.E-3))
"""


def run(tmp_path: Path, body: str):
    (tmp_path / "case.mail").write_text(MESH)
    deck = tmp_path / "case.comm"
    deck.write_text(DECK.replace("@BODY@", body))
    return run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")


def errors(result) -> list[str]:
    return [d.code for d in result.check.diagnostics + result.messages if d.is_error]


def vector(result, name: str) -> dict[tuple[str, str], float]:
    with h5py.File(result.results_path, "r") as f:
        nodes = [n.decode() for n in f["concepts/MESH/node_names"][:]]
        keys = [(nodes[n], c.decode()) for n, c in zip(f["concepts/NUM/dof_node"][:],
                                                       f["concepts/NUM/dof_component"][:],
                                                       strict=True)]
        return dict(zip(keys, f[f"concepts/{name}/values"][:].tolist(), strict=True))


def test_mono_and_multi_support_loads_are_minus_m_delta(tmp_path: Path) -> None:
    result = run(tmp_path, """
MONO = CALC_CHAR_SEISME(MATR_MASS=M, DIRECTION=(3., 4., 0.), MONO_APPUI='OUI')
MULTI = CALC_CHAR_SEISME(MATR_MASS=M, DIRECTION=(3., 4., 0.), MODE_STAT=STATIC, NOEUD='S')
""")
    assert result.status == "ok", errors(result)
    mono, multi = vector(result, "MONO"), vector(result, "MULTI")
    # DIRECTION normalised to (0.6, 0.8, 0); the mass 3 kg sits on N1 only
    assert mono[("N1", "DX")] == pytest.approx(-1.8, rel=1e-14)
    assert mono[("N1", "DY")] == pytest.approx(-2.4, rel=1e-14)
    # the static modes of S are rigid translations (the spring carries no other force):
    # the same load on the free dofs, and 0 on the blocked ones (the support S)
    assert multi[("N1", "DX")] == pytest.approx(-1.8, rel=1e-12)
    assert multi[("N1", "DY")] == pytest.approx(-2.4, rel=1e-12)
    assert all(multi[("S", c)] == 0.0 for c in ("DX", "DY", "DZ"))


def test_a_rotation_direction_without_rotation_dofs_gives_no_load(tmp_path: Path) -> None:
    result = run(tmp_path, """
MONO = CALC_CHAR_SEISME(MATR_MASS=M, DIRECTION=(0., 0., 0., 1., 0., 0.), MONO_APPUI='OUI')
""")
    assert result.status == "ok", errors(result)
    assert not any(vector(result, "MONO").values())


@pytest.mark.parametrize("direction", ["(1., 0., 0., 0.)", "(0., 0., 0.)"])
def test_a_bad_direction_is_refused(tmp_path: Path, direction: str) -> None:
    result = run(tmp_path, f"F = CALC_CHAR_SEISME(MATR_MASS=M, DIRECTION={direction}, "
                           "MONO_APPUI='OUI')")
    assert "E-SEISME-DIRECTION" in errors(result)


@pytest.mark.parametrize("modes, node", [("MODES", "S"), ("STATIC", "N1")])
def test_mode_stat_needs_the_static_mode_of_a_blocked_support_dof(tmp_path: Path, modes: str,
                                                                  node: str) -> None:
    result = run(tmp_path, f"F = CALC_CHAR_SEISME(MATR_MASS=M, DIRECTION=(1., 0., 0.), "
                           f"MODE_STAT={modes}, NOEUD='{node}')")
    assert "E-SEISME-MODE-STAT" in errors(result)


def test_mono_appui_and_mode_stat_exclude_each_other(tmp_path: Path) -> None:
    result = run(tmp_path, "F = CALC_CHAR_SEISME(MATR_MASS=M, DIRECTION=(1., 0., 0.), "
                           "MONO_APPUI='OUI', MODE_STAT=STATIC, NOEUD='S')")
    assert result.status != "ok" and errors(result)


def test_mult_appui_needs_mode_stat(tmp_path: Path) -> None:
    result = run(tmp_path, TRANSIENT.replace("@MODE_STAT@", ""))
    assert "E-SEISME-MODE-STAT" in errors(result)


def test_acce_absolu_needs_the_ground_acceleration(tmp_path: Path) -> None:
    result = run(tmp_path, TRANSIENT.replace("@MODE_STAT@", "MODE_STAT=STATIC,")
                 + "R = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM='ACCE_ABSOLU', INST=0.01)\n")
    assert "E-REST-ACCE-ABSOLU" in errors(result)


def test_acce_mono_appui_extracts_accelerations_only(tmp_path: Path) -> None:
    result = run(tmp_path, TRANSIENT.replace("@MODE_STAT@", "MODE_STAT=STATIC,")
                 + "U = RECU_FONCTION(RESU_GENE=TRAN, NOM_CHAM='DEPL', NOEUD='N1', "
                   "NOM_CMP='DX', ACCE_MONO_APPUI=ACC)\n")
    assert "E-RECU-SUPPORT" in errors(result)


def test_the_support_moves_with_its_functions(tmp_path: Path) -> None:
    """Absolute = relative + Ψ DEPL(t); the support node itself moves by DEPL(t)."""
    result = run(tmp_path, TRANSIENT.replace("@MODE_STAT@", "MODE_STAT=STATIC,") + """
ABS = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM='DEPL', TOUT_INST='OUI', MULT_APPUI='OUI')
REL = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM='DEPL', TOUT_INST='OUI')
""")
    assert result.status == "ok", errors(result)
    with h5py.File(result.results_path, "r") as f:
        t = f["concepts/ABS/INST"][:]
        absolute, relative = f["concepts/ABS/DEPL"][:], f["concepts/REL/DEPL"][:]
        components = [c.decode() for c in f["concepts/NUM/dof_component"][:]]
    dx = [i for i, c in enumerate(components) if c == "DX"]  # S then N1
    np.testing.assert_allclose(absolute[:, dx] - relative[:, dx],
                               np.column_stack([np.sin(t), np.sin(t)]), rtol=0, atol=1e-15)
    assert np.all(absolute[:, [i for i, c in enumerate(components) if c != "DX"]]
                  == relative[:, [i for i, c in enumerate(components) if c != "DX"]])


CHAIN = (Path(__file__).resolve().parents[2] / "decks" / "seismic_two_supports.mail").read_text()

CORRECTION = """DEBUT()
k = 400.
MESH = LIRE_MAILLAGE(UNITE=20, FORMAT='ASTER')
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(MAILLE=('S1', 'S2', 'S3'), CARA='K_T_D_L', VALE=(k, 0., 0.)),
                               _F(MAILLE=('M1', 'M2'), CARA='M_T_D_N', VALE=1.)))
BLOCK = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=(_F(NOEUD=('A', 'B'), DX=0., DY=0., DZ=0.),
                                               _F(NOEUD=('P1', 'P2'), DY=0., DZ=0.)))
PUSH = AFFE_CHAR_MECA(MODELE=MODEL, FORCE_NODALE=_F(NOEUD='P2', FX=1.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=BLOCK, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
F_EL = CALC_VECT_ELEM(OPTION='CHAR_MECA', CHARGE=PUSH)
F_AS = ASSE_VECTEUR(VECT_ELEM=F_EL, NUME_DDL=NUM)
FIRST = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M, CALC_FREQ=_F(OPTION='PLUS_PETITE',
                                                                NMAX_FREQ=1))
STATIC = MODE_STATIQUE(MATR_RIGI=K, FORCE_NODALE=_F(NOEUD='P2', AVEC_CMP='DX'))
PROJ_BASE(BASE=FIRST, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('FGEN'), VECT_ASSE=F_AS))
RAMP = FORMULE(NOM_PARA='INST', VALE='3. * INST')
SLOPE = FORMULE(NOM_PARA='INST', VALE='3. + 0. * INST')
NONE = FORMULE(NOM_PARA='INST', VALE='0. * INST')
TRAN = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE', SCHEMA_TEMPS=_F(SCHEMA='NEWMARK'),
                  MATR_MASS=MGEN, MATR_RIGI=KGEN, @CORR@
                  EXCIT=_F(VECT_ASSE_GENE=FGEN, FONC_MULT=RAMP, CORR_STAT='OUI',
                           D_FONC_DT=SLOPE, D_FONC_DT2=NONE),
                  INCREMENT=_F(INST_FIN=0.5, PAS=1.E-3))
PLAIN = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM=('DEPL', 'VITE'), INST=(0.25, 0.5))
FIXED = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM=('DEPL', 'VITE'), INST=(0.25, 0.5),
                       CORR_STAT='OUI')
U_P2 = RECU_FONCTION(RESU_GENE=TRAN, NOM_CHAM='DEPL', NOEUD='P2', NOM_CMP='DX',
                     INST=(0.25, 0.5), CORR_STAT='OUI')
FIN()
"""


def test_static_correction_adds_the_missing_modes_static_response(tmp_path: Path) -> None:
    """One mode of A–k–P1–k–P2–k–B kept, a force 3t on P2: the correction is the static
    response K⁻¹F minus its part on mode 1 — the second mode's, (−1, 1)/(6k) per unit
    force, whatever the normalisation; its velocity takes D_FONC_DT."""
    (tmp_path / "case.mail").write_text(CHAIN)
    deck = tmp_path / "case.comm"
    deck.write_text(CORRECTION.replace("@CORR@", "MODE_CORR=STATIC,"))
    result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    assert result.status == "ok", errors(result)
    with h5py.File(result.results_path, "r") as f:
        names = [n.decode() for n in f["concepts/MESH/node_names"][:]]
        keys = [(names[n], c.decode()) for n, c in zip(f["concepts/NUM/dof_node"][:],
                                                      f["concepts/NUM/dof_component"][:],
                                                      strict=True)]
        columns = [keys.index(("P1", "DX")), keys.index(("P2", "DX"))]
        t = f["concepts/FIXED/INST"][:]
        plain = {c: f[f"concepts/PLAIN/{c}"][:][:, columns] for c in ("DEPL", "VITE")}
        fixed = {c: f[f"concepts/FIXED/{c}"][:][:, columns] for c in ("DEPL", "VITE")}
        extracted = f["concepts/U_P2/ordinates"][:]
    k = 400.0
    shape = np.array([-1.0, 1.0]) / (6.0 * k)
    np.testing.assert_allclose(fixed["DEPL"] - plain["DEPL"], np.outer(3.0 * t, shape),
                               rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(fixed["VITE"] - plain["VITE"], np.outer(np.full(2, 3.0), shape),
                               rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(extracted, fixed["DEPL"][:, 1], rtol=1e-12)


def test_corr_stat_needs_mode_corr(tmp_path: Path) -> None:
    (tmp_path / "case.mail").write_text(CHAIN)
    deck = tmp_path / "case.comm"
    deck.write_text(CORRECTION.replace("@CORR@", ""))
    result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    assert "E-SEISME-MODE-CORR" in errors(result)


def test_a_support_motion_out_of_its_range_is_named(tmp_path: Path) -> None:
    """The chocs read DEPL at every step: a tabulated DEPL that ends before the transient
    stops it with the EXCIT and the function named, not an internal index."""
    body = TRANSIENT.replace("@MODE_STAT@", "MODE_STAT=STATIC,").replace(
        "DEPL=ACC,", "DEPL=SHORT,").replace(
        "INCREMENT=_F(INST_FIN=0.01, PAS=1.E-3))",
        "CHOC=_F(NOEUD_1='N1', OBSTACLE=WALL, NORM_OBST=(0., 0., 1.), JEU=1., "
        "RIGI_NOR=1.E3),\n                  INCREMENT=_F(INST_FIN=0.01, PAS=1.E-3))")
    short = ("WALL = DEFI_OBSTACLE(TYPE='PLAN_Z')\n"
             "SHORT = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 0., 0.005, 0.))\n")
    result = run(tmp_path, short + body)
    problems = [d for d in result.messages if d.code == "E-DYNA-EXCIT-RANGE"]
    assert problems and "DEPL of EXCIT[1]" in problems[0].message
