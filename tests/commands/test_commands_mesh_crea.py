"""CREA_MAILLAGE CREA_POI1: point cells on nodes, named like them, in node order."""

from __future__ import annotations

from pathlib import Path

from ressort.interpreter.pipeline import check_deck, run_deck

MESH = """COOR_3D
N1  0.0  0.0  0.0
N2  1.0  0.0  0.0
N3  2.0  0.0  0.0
FINSF
SEG2
S1  N1  N2
S2  N2  N3
FINSF
GROUP_NO NOM=TIPS
N3 N2
FINSF
FIN
"""


def run_text(tmp_path: Path, text: str):
    (tmp_path / "deck.mail").write_text(MESH)
    (tmp_path / "deck.comm").write_text(text)
    units = {20: tmp_path / "deck.mail"}
    return run_deck(tmp_path / "deck.comm", units, tmp_path / "deck.h5"), units


def test_point_cells_named_like_their_nodes_carry_the_masses(tmp_path: Path) -> None:
    # N1 fixed (DX), springs k on S1, S2, masses m on the new POI1 cells of N2 and N3:
    # the two-dof chain's lowest frequency is sqrt(k/m (3 - sqrt 5)/2) / (2 pi)
    deck = """DEBUT()
k = 100.
m = 0.5
MESH0 = LIRE_MAILLAGE()
MESH = CREA_MAILLAGE(MAILLAGE=MESH0,
                     CREA_POI1=(_F(NOM_GROUP_MA='PTIPS', GROUP_NO='TIPS'),
                                _F(NOM_GROUP_MA='PN1', NOEUD='N1')))
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(MAILLE=('S1', 'S2'), CARA='K_T_D_L', VALE=(k, k, k)),
                               _F(GROUP_MA='PTIPS', CARA='M_T_D_N', VALE=m),
                               _F(GROUP_MA='PN1', CARA='M_T_D_N', VALE=0.)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=(_F(NOEUD='N1', DX=0., DY=0., DZ=0.),
                                               _F(GROUP_NO='TIPS', DY=0., DZ=0.)))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
TEST_RESU(RESU=_F(RESULTAT=MODES, NUME_ORDRE=1, PARA='FREQ', VALE_CALC=1.391065210027969,
                  REFERENCE='ANALYTIQUE', PRECISION=1.E-9,
                  VALE_REFE=sqrt(k / m * (3. - sqrt(5.)) / 2.) / (2. * pi)))
FIN()
"""
    (result, units) = run_text(tmp_path, deck)
    assert check_deck(tmp_path / "deck.comm", units=units).ok
    assert result.status == "ok" and len(result.tests) == 2, result.messages
    import h5py

    with h5py.File(result.results_path, "r") as results:
        mesh = results["concepts/MESH"]
        names = [n.decode() if isinstance(n, bytes) else n for n in mesh["cell_names"][()]]
        types = [n.decode() if isinstance(n, bytes) else n for n in mesh["cell_types"][()]]
        groups = {g: list(mesh["groups_ma"][g][()]) for g in mesh["groups_ma"]}
        before = len(results["concepts/MESH0"]["cell_names"][()])
    # increasing node number (N1, N2, N3), after S1 and S2; groups in node order
    assert names == ["S1", "S2", "N1", "N2", "N3"] and types[2:] == ["POI1"] * 3
    assert groups["PTIPS"] == [3, 4] and groups["PN1"] == [2] and before == 2


def test_an_unknown_node_group_and_an_existing_group_name_are_refused(tmp_path: Path):
    deck = """DEBUT()
MESH0 = LIRE_MAILLAGE()
MESH = CREA_MAILLAGE(MAILLAGE=MESH0, CREA_POI1=_F(NOM_GROUP_MA='P', GROUP_NO='TIPZ'))
FIN()
"""
    (tmp_path / "deck.mail").write_text(MESH)
    (tmp_path / "deck.comm").write_text(deck)
    checked = check_deck(tmp_path / "deck.comm", units={20: tmp_path / "deck.mail"})
    [error] = [d for d in checked.diagnostics if d.is_error]
    assert error.code == "E-MESH-UNKNOWN-GROUP" and error.span.line == 3
    result, _ = run_text(tmp_path, deck.replace("TIPZ", "TIPS").replace(
        "FIN()", "MESH2 = CREA_MAILLAGE(MAILLAGE=MESH, CREA_POI1=_F(NOM_GROUP_MA='P', "
                 "NOEUD='N1'))\nFIN()"))
    [error] = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert error.code == "E-MESH-GROUP-EXISTS" and error.span.line == 4
