"""CHOC placed by cells (GROUP_MA / MAILLE) and NOEUD_2 on a one-node obstacle.

Independent expectation: a CHOC by cells is, by definition (longtail_nonlinear.md §2.1),
the same links given node by node — node 1 and node 2 of each SEG2 cell — so the two
decks must give the same numbers bit for bit; a second node on a PLAN_* obstacle takes
no part in the force, so the run equals the run without it.
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest

from ressort.interpreter.pipeline import run_deck

MESH = """TITRE
 two point masses, each facing a wall node, linked by SEG2 cells
FINSF
COOR_3D
NO1   1.0   0.0   0.0
NO2   0.0   0.0   0.0
NO3   1.0   2.0   0.0
NO4   0.0   2.0   0.0
FINSF
POI1
MA1   NO1
MA3   NO3
FINSF
SEG2
S1    NO1   NO2
S2    NO3   NO4
FINSF
GROUP_MA
LINKS S1 S2
FINSF
GROUP_MA
MASSES MA1 MA3
FINSF
FIN
"""

DECK = """DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(GROUP_MA='MASSES', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(MAILLE='MA1', CARA='K_T_D_N', VALE=(24674., 1., 1.)),
                               _F(MAILLE='MA3', CARA='K_T_D_N', VALE=(31000., 1., 1.)),
                               _F(GROUP_MA='MASSES', CARA='M_T_D_N', VALE=25.)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(TOUT='OUI', DY=0., DZ=0.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=2))
V_INIT = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH, NUME_DDL=NUM,
                    PROL_ZERO='OUI', AFFE=(_F(NOEUD='NO1', NOM_CMP='DX', VALE=-1.0),
                                           _F(NOEUD='NO3', NOM_CMP='DX', VALE=-0.5)))
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('VGEN'), VECT_ASSE=V_INIT, TYPE_VECT='VITE'))
WALL = DEFI_OBSTACLE(TYPE='@OBSTACLE@')
TRAN = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'), MATR_MASS=MGEN, MATR_RIGI=KGEN,
                       ETAT_INIT=_F(VITE=VGEN),
                       INCREMENT=_F(INST_INIT=0., INST_FIN=0.2, PAS=1.E-4),
                       CHOC=@CHOC@)
FIN()
"""

COMMON = "OBSTACLE=WALL, NORM_OBST=(0., 0., 1.), DIST_1=0.4975, DIST_2=0.4975, RIGI_NOR=1.E5"


def run(tmp_path: Path, name: str, choc: str, obstacle: str = "BI_PLAN_Z"):
    folder = tmp_path / name
    folder.mkdir()
    (folder / "cells.mail").write_text(MESH)
    deck = folder / "cells.comm"
    deck.write_text(DECK.replace("@CHOC@", choc).replace("@OBSTACLE@", obstacle))
    result = run_deck(deck, {20: folder / "cells.mail"}, folder / "cells.h5")
    return result, folder / "cells.h5"


def arrays(path: Path) -> dict[str, np.ndarray]:
    with h5py.File(path, "r") as f:
        group = f["concepts/TRAN"]
        found = {name: group[name][:] for name in ("DEPL", "VITE", "ACCE")}
        found.update({f"choc/{name}": group["choc"][name][:] for name in group["choc"]})
        found["attrs"] = {k: str(v) for k, v in group.attrs.items()
                          if k.startswith("choc_")}
    return found


def codes(result) -> list[str]:
    return [d.code for d in result.check.diagnostics + result.messages]


@pytest.mark.parametrize("cells", ["GROUP_MA='LINKS'", "MAILLE=('S1', 'S2')"])
def test_a_choc_by_cells_is_the_same_links_given_node_by_node(tmp_path: Path,
                                                               cells: str) -> None:
    by_cells, cells_h5 = run(tmp_path, "cells", f"_F(INTITULE='STOP', {cells}, {COMMON})")
    by_nodes, nodes_h5 = run(tmp_path, "nodes", (
        f"(_F(INTITULE='STOP', NOEUD_1='NO1', NOEUD_2='NO2', {COMMON}), "
        f"_F(INTITULE='STOP', NOEUD_1='NO3', NOEUD_2='NO4', {COMMON}))"))
    assert by_cells.status == by_nodes.status == "ok"
    # the links of one occurrence share its INTITULE on purpose: no repeated-label warning
    assert "W-DYNA-INTITULE" not in codes(by_cells)
    assert "W-DYNA-INTITULE" in codes(by_nodes)
    found, expected = arrays(cells_h5), arrays(nodes_h5)
    assert found["attrs"] == expected["attrs"]
    assert found["attrs"]["choc_nodes_1"] == "NO1,NO3"
    assert found["attrs"]["choc_nodes_2"] == "NO2,NO4"
    for name, values in expected.items():
        if name != "attrs":
            np.testing.assert_array_equal(found[name], values, err_msg=name)
    force = found["choc/FORCE_NORMALE"]
    assert force.shape[1] == 2 and np.all(np.abs(force).max(axis=0) > 100.0)  # both hit


@pytest.mark.parametrize("cells", ["MAILLE=('S1', 'MA3')", "GROUP_MA=('LINKS', 'MASSES')"])
def test_a_choc_on_a_cell_that_is_not_a_seg2_is_refused_by_check(tmp_path: Path,
                                                                 cells: str) -> None:
    """Refused before anything runs (the check against the mesh), at the keyword."""
    result, _ = run(tmp_path, "poi1", f"_F({cells}, {COMMON})")
    (error,) = [d for d in result.check.diagnostics if d.is_error]
    assert error.code == "E-DYNA-CHOC-CELL" and "POI1" in error.message
    assert error.path.endswith("CHOC[1] / " + cells.split("=")[0])
    assert error.span is not None and error.span.line == 26  # the CHOC= line of the deck


def test_the_run_refuses_a_non_seg2_cell_the_check_could_not_see(tmp_path: Path) -> None:
    """The same rule at run time, when the cell's name is computed (the check only reads
    literals): one diagnostic, the same code."""
    choc = f"_F(MAILLE=('S' + '1', 'MA' + '1'), {COMMON})"
    result, _ = run(tmp_path, "computed", choc)
    assert not [d for d in result.check.diagnostics if d.is_error]
    (error,) = [d for d in result.messages if d.is_error]
    assert error.code == "E-DYNA-CHOC-CELL" and "'MA1' is a POI1" in error.message
    assert error.path.endswith("CHOC[1] / MAILLE")


def test_an_unknown_cell_group_is_refused_with_a_suggestion(tmp_path: Path) -> None:
    result, _ = run(tmp_path, "unknown", f"_F(GROUP_MA='LINK', {COMMON})")
    (error,) = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert error.code == "E-MESH-UNKNOWN-GROUP" and "LINKS" in (error.hint or "")


def test_a_second_node_on_a_one_node_obstacle_is_kept_but_not_used(tmp_path: Path) -> None:
    plane = COMMON.replace("DIST_1=0.4975, DIST_2=0.4975", "JEU=0.995")
    without, plain_h5 = run(tmp_path, "plain", f"_F(NOEUD_1='NO1', {plane})", "PLAN_Z")
    same, same_h5 = run(tmp_path, "same", f"_F(NOEUD_1='NO1', NOEUD_2='NO1', {plane})",
                        "PLAN_Z")
    other, other_h5 = run(tmp_path, "other", f"_F(NOEUD_1='NO1', NOEUD_2='NO3', {plane})",
                          "PLAN_Z")
    assert without.status == same.status == other.status == "ok"
    plain = arrays(plain_h5)
    assert np.abs(plain["choc/FORCE_NORMALE"]).max() > 100.0
    for path, node_2 in ((same_h5, "NO1"), (other_h5, "NO3")):
        found = arrays(path)
        assert found["attrs"]["choc_nodes_2"] == node_2
        for name in ("DEPL", "VITE", "ACCE", "choc/FORCE_NORMALE", "choc/DISTANCE"):
            np.testing.assert_array_equal(found[name], plain[name], err_msg=name)
