"""CREA_RESU OPERATION='AFFE', TYPE_RESU='MULT_ELAS': one order per AFFE occurrence, the
orders of a reused result continued, NOM_CAS a parameter (not a key), fields copied."""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np

from ressort.interpreter.pipeline import check_deck, run_deck

MESH = """COOR_3D
N1  0.0  0.0  0.0
N2  1.0  0.0  0.0
FINSF
SEG2
S1  N1  N2
FINSF
FIN
"""

HEAD = """DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
F1 = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH,
                AFFE=_F(NOEUD='N1', NOM_CMP=('DX', 'DY'), VALE=(1.5, -2.)))
F2 = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH,
                AFFE=_F(NOEUD='N2', NOM_CMP='DZ', VALE=7.25))
"""


def run_text(tmp_path: Path, text: str):
    (tmp_path / "deck.mail").write_text(MESH)
    (tmp_path / "deck.comm").write_text(text)
    units = {20: tmp_path / "deck.mail"}
    return run_deck(tmp_path / "deck.comm", units, tmp_path / "deck.h5"), units


def stored(path: Path, name: str) -> tuple[list[str], dict[str, np.ndarray]]:
    with h5py.File(path, "r") as results:
        group = results[f"concepts/{name}"]
        cases = [c.decode() if isinstance(c, bytes) else c for c in group["NOM_CAS"][()]]
        return cases, {key: group[key][()] for key in group if key.startswith("DEPL_")}


def test_each_occurrence_adds_an_order_and_reuse_goes_on_from_the_last(tmp_path):
    deck = HEAD + """R = CREA_RESU(OPERATION='AFFE', TYPE_RESU='MULT_ELAS', NOM_CHAM='DEPL',
               AFFE=(_F(CHAM_GD=F1, NOM_CAS='PUSH'), _F(CHAM_GD=F2, MODELE=MODEL)))
R = CREA_RESU(reuse=R, OPERATION='AFFE', TYPE_RESU='MULT_ELAS', NOM_CHAM='DEPL',
              AFFE=_F(CHAM_GD=F1, NOM_CAS='PUSH'))
NEW = CREA_RESU(OPERATION='AFFE', TYPE_RESU='MULT_ELAS', NOM_CHAM='DEPL',
                AFFE=_F(CHAM_GD=F2, NOM_CAS='ALONE'))
NEW = CREA_RESU(OPERATION='AFFE', TYPE_RESU='MULT_ELAS', NOM_CHAM='DEPL',
                AFFE=_F(CHAM_GD=F2, NOM_CAS='AGAIN'))
F1 = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH,
                AFFE=_F(NOEUD='N1', NOM_CMP='DX', VALE=99.))
FIN()
"""
    result, units = run_text(tmp_path, deck)
    assert check_deck(tmp_path / "deck.comm", units=units).ok
    assert result.status == "ok", result.messages
    cases, fields = stored(result.results_path, "R")
    # orders 1, 2 from the first call, 3 from the reuse; the same NOM_CAS twice is allowed
    assert cases == ["PUSH", "", "PUSH"] and sorted(fields) == ["DEPL_1", "DEPL_2", "DEPL_3"]
    # F1's dofs are N1's DX, DY (the values given), F2's N2's DZ; F1 redefined later does
    # not change what the result holds
    assert fields["DEPL_1"].tolist() == [1.5, -2.0] == fields["DEPL_3"].tolist()
    assert fields["DEPL_2"].tolist() == [7.25]
    cases, fields = stored(result.results_path, "NEW")  # no reuse: a new result each time
    assert cases == ["AGAIN"] and list(fields) == ["DEPL_1"]


def test_what_a_mult_elas_of_ressort_cannot_hold_is_refused_before_running(tmp_path):
    deck = HEAD + """R = CREA_RESU(OPERATION='AFFE', TYPE_RESU='MULT_ELAS', NOM_CHAM='SIEF_ELGA',
               AFFE=_F(CHAM_GD=F1))
E = CREA_RESU(OPERATION='AFFE', TYPE_RESU='EVOL_ELAS', NOM_CHAM='DEPL',
              AFFE=_F(CHAM_GD=F1, INST=0.))
FIN()
"""
    (tmp_path / "deck.mail").write_text(MESH)
    (tmp_path / "deck.comm").write_text(deck)
    found = [(d.code, d.span.line, d.message)
             for d in check_deck(tmp_path / "deck.comm").diagnostics if d.is_error]
    assert found == [("E-NOT-SUPPORTED", 9, "NOM_CHAM='SIEF_ELGA' is not supported by Ressort"),
                     ("E-NOT-SUPPORTED", 11, "TYPE_RESU='EVOL_ELAS' is not supported by Ressort")]


def test_a_model_on_another_mesh_and_reuse_of_another_result_are_errors(tmp_path):
    other = HEAD.replace("MODEL = AFFE_MODELE(MAILLAGE=MESH,", "MESH2 = LIRE_MAILLAGE()\n"
                         "MODEL = AFFE_MODELE(MAILLAGE=MESH2,")
    result, _ = run_text(tmp_path, other + """R = CREA_RESU(OPERATION='AFFE', TYPE_RESU='MULT_ELAS',
               NOM_CHAM='DEPL', AFFE=_F(CHAM_GD=F1, MODELE=MODEL))
FIN()
""")
    [error] = [d for d in result.messages if d.is_error]
    assert error.code == "E-MESH-MISMATCH" and "MESH2" in error.message
    result, _ = run_text(tmp_path, HEAD + """F2 = CREA_RESU(reuse=F2, OPERATION='AFFE',
                TYPE_RESU='MULT_ELAS', NOM_CHAM='DEPL', AFFE=_F(CHAM_GD=F1))
FIN()
""")
    [error] = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert error.code == "E-REUSE"
