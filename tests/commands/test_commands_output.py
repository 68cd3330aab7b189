"""IMPR_RESU / IMPR_FONCTION through a deck: text listings to the attached unit."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"


def test_listings_go_to_the_attached_unit_and_med_without_a_unit_to_fort_80(tmp_path: Path) -> None:
    text = (DECKS / "mass_spring_1dof.comm").read_text().replace("FIN()", """
IMPR_RESU(FORMAT='RESULTAT', UNITE=8, RESU=_F(RESULTAT=MODES))
IMPR_RESU(FORMAT='MED', RESU=_F(RESULTAT=MODES))
F = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 2., 3.))
IMPR_FONCTION(FORMAT='TABLEAU', UNITE=29, COURBE=_F(FONCTION=F))
FIN()""")
    deck = tmp_path / "case.comm"
    deck.write_text(text)
    shutil.copy(DECKS / "mass_spring_1dof.mail", tmp_path / "case.mail")
    units = {20: tmp_path / "case.mail", 8: tmp_path / "case.resu", 29: tmp_path / "f.txt"}
    result = run_deck(deck, units, tmp_path / "case.h5")
    assert result.status == "ok"
    listing = (tmp_path / "case.resu").read_text()
    assert "MODES (mode_meca)" in listing and "3.18309886183791E+00" in listing
    printed = (tmp_path / "f.txt").read_text()
    assert "INST" in printed and " 2.00000E+00  3.00000E+00" in printed
    # no unit attached for the MED file: written on the working file fort.80, as the
    # reference does
    assert any(d.code == "I-IMPR-MED" for d in result.messages)
    assert (tmp_path / "fort.80").is_file()


def test_impr_co_lists_the_values_of_a_list_and_changes_nothing(tmp_path: Path) -> None:
    deck = tmp_path / "case.comm"
    deck.write_text("""DEBUT()
L = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=1., NOMBRE=4))
IMPR_CO(CONCEPT=_F(NOM=L))
IMPR_CO(CONCEPT=_F(NOM=(L, L)), UNITE=8, NIVEAU=-1)
F = DEFI_FONCTION(NOM_PARA='INST', VALE_PARA=L, VALE_FONC=L)
TEST_FONCTION(VALEUR=_F(FONCTION=F, VALE_PARA=0.75, VALE_CALC=0.75, REFERENCE='ANALYTIQUE',
                        VALE_REFE=0.75))
FIN()
""")
    result = run_deck(deck, {8: tmp_path / "case.resu"}, tmp_path / "case.h5")
    assert result.status == "ok", result.messages
    listing = (tmp_path / "case.resu").read_text().splitlines()
    # three dumps of L (the 5 instants 0, 0.25, ..., 1), each with its values in order
    assert listing.count("L (listr8)") == 3
    values = [float(line.split()[1]) for line in listing if line.strip().startswith("3 ")]
    assert values == [0.5, 0.5, 0.5]


def test_impr_co_refuses_the_internal_objects_of_the_reference(tmp_path: Path) -> None:
    deck = tmp_path / "case.comm"
    deck.write_text("DEBUT()\nIMPR_CO(CHAINE='&&OP0017')\nFIN()\n")
    result = run_deck(deck, {}, tmp_path / "case.h5")
    assert result.status != "ok"
    assert any(d.code == "E-NOT-SUPPORTED" for d in result.check.diagnostics)


def test_extr_resu_keeps_its_orders_numbers_and_refuses_what_it_dropped(tmp_path: Path) -> None:
    """EXTR_RESU of deck restitution_part: the dropped field and order are gone."""
    base = (DECKS / "restitution_part.comm").read_text()
    shutil.copy(DECKS / "restitution_part.mail", tmp_path / "case.mail")
    for extra, code in (
            ("TEST_RESU(RESU=_F(RESULTAT=LATE, NUME_ORDRE=3, NOM_CHAM='VITE', NOEUD='N2', "
             "NOM_CMP='DX', VALE_CALC=1.))", "E-TEST-FIELD"),
            ("TEST_RESU(RESU=_F(RESULTAT=LATE, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='N2', "
             "NOM_CMP='DX', VALE_CALC=1.))", "E-TEST-ORDER"),
            ("TEST_RESU(RESU=_F(RESULTAT=TIP, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='N1', "
             "NOM_CMP='DX', VALE_CALC=1.))", "E-TEST-CMP"),
            ("X = EXTR_RESU(RESULTAT=TIP, ARCHIVAGE=_F(INST=0.125))", "E-EXTR-INST"),
            ("X = EXTR_RESU(RESULTAT=TIP, ARCHIVAGE=_F(NUME_ORDRE=7))", "E-EXTR-ORDER")):
        deck = tmp_path / "case.comm"
        deck.write_text(base.replace("\nFIN()\n", f"\n{extra}\nFIN()\n"))
        result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
        assert result.status == "error"
        assert [d.code for d in result.messages if d.is_error] == [code], extra


def read_msh_views(text: str) -> dict[tuple[str, int], dict[int, list[float]]]:
    """A small independent reader of MSH 2.2 $NodeData blocks: (name, step) → node → values."""
    lines = text.splitlines()
    views: dict[tuple[str, int], dict[int, list[float]]] = {}
    k = 0
    while k < len(lines):
        if lines[k] == "$NodeData":
            name = lines[k + 2].strip('"')
            step, _, count = (int(v) for v in lines[k + 6:k + 9])
            rows = [line.split() for line in lines[k + 9:k + 9 + count]]
            views[(name, step)] = {int(r[0]): [float(v) for v in r[1:]] for r in rows}
            k += 9 + count
        k += 1
    return views


def test_impr_resu_gmsh_writes_the_mesh_and_one_view_per_order(tmp_path: Path) -> None:
    """The views of deck restitution_part's BOTH (nodes N1, N2) hold its DEPL values:
    vectors (DX, DY, DZ) for VECT_3D, and the DX alone per node for SCALAIRE."""
    base = (DECKS / "restitution_part.comm").read_text()
    shutil.copy(DECKS / "restitution_part.mail", tmp_path / "case.mail")
    deck = tmp_path / "case.comm"
    deck.write_text(base.replace("\nFIN()\n", """
IMPR_RESU(FORMAT='GMSH', UNITE=37, RESU=_F(RESULTAT=BOTH, TYPE_CHAM='VECT_3D',
                                           NOM_CHAM='DEPL', NOM_CMP=('DX', 'DY', 'DZ')))
IMPR_RESU(FORMAT='GMSH', UNITE=37, RESU=_F(RESULTAT=TIP, NOM_CHAM='DEPL', NOM_CMP='DX',
                                           INST=0.2))
T_U1 = RECU_FONCTION(RESULTAT=BOTH, NOM_CHAM='DEPL', NOEUD='N1', NOM_CMP='DX')
IMPR_FONCTION(FORMAT='TABLEAU', UNITE=29, COURBE=_F(FONCTION=T_U1))
FIN()
"""))
    units = {20: tmp_path / "case.mail", 37: tmp_path / "out.msh", 29: tmp_path / "u1.txt"}
    result = run_deck(deck, units, tmp_path / "case.h5")
    assert result.status == "ok", [d for d in result.messages if d.is_error]
    text = (tmp_path / "out.msh").read_text()
    assert text.startswith("$MeshFormat\n2.2 0 8\n") and text.count("$Nodes") == 1
    nodes = text.split("$Nodes\n")[1].split("\n")
    assert nodes[0] == "2" and [float(v) for v in nodes[2].split()[1:]] == [1.0, 0.0, 0.0]
    elements = text.split("$Elements\n")[1].split("\n")
    assert elements[0] == "3" and elements[3].split()[1] == "1"  # S12 is a Gmsh line (1)
    views = read_msh_views(text)
    # the values of N1 DX printed by IMPR_FONCTION (3 orders, 0.05, 0.1234, 0.2)
    printed = [float(line.split()[1]) for line in (tmp_path / "u1.txt").read_text()
               .splitlines() if line.strip() and line.split()[0][0].isdigit()]
    assert len(printed) == 3
    for step, value in enumerate(printed, start=1):
        vector = views[("BOTH_DEPL", step)][1]
        assert vector[0] == pytest.approx(value, rel=1e-5) and vector[1:] == [0.0, 0.0]
    # TIP holds N2 only; INST=0.2 is its order 3; one scalar per node
    assert set(views[("TIP_DEPL_DX", 3)]) == {2} and len(views) == 4


def test_impr_resu_resultat_prints_the_nodes_a_result_on_part_of_the_mesh_holds(
        tmp_path: Path) -> None:
    base = (DECKS / "restitution_part.comm").read_text()
    shutil.copy(DECKS / "restitution_part.mail", tmp_path / "case.mail")
    deck = tmp_path / "case.comm"
    deck.write_text(base.replace("\nFIN()\n", """
IMPR_RESU(FORMAT='RESULTAT', UNITE=8, RESU=_F(RESULTAT=TIP))
V2 = RECU_FONCTION(RESULTAT=TIP, NOM_CHAM='VITE', NOEUD='N2', NOM_CMP='DX')
IMPR_FONCTION(FORMAT='TABLEAU', UNITE=29, COURBE=_F(FONCTION=V2))
FIN()
"""))
    units = {20: tmp_path / "case.mail", 8: tmp_path / "case.resu", 29: tmp_path / "v2.txt"}
    result = run_deck(deck, units, tmp_path / "case.h5")
    assert result.status == "ok", [d for d in result.messages if d.is_error]
    lines = (tmp_path / "case.resu").read_text().splitlines()
    node_lines = [line.split() for line in lines if line.startswith("    ")]
    assert {fields[0] for fields in node_lines} == {"N2"}  # N1 is not part of TIP
    assert len(node_lines) == 3 * 2  # 3 orders, DEPL and VITE
    printed = [float(line.split()[1]) for line in (tmp_path / "v2.txt").read_text()
               .splitlines() if line.strip() and line.split()[0][0].isdigit()]
    vite = [float(fields[1].split("=")[1]) for fields, line in
            zip(node_lines, [x for x in lines if x.startswith("    ")], strict=True)
            if "VITE" in lines[lines.index(line) - 1]]
    assert vite == pytest.approx(printed, rel=1e-5)


@pytest.mark.parametrize("extra, code", [
    ("X = POST_ELEM(MODELE=MODEL, CARA_ELEM=CARA, RESULTAT=TIP, ENER_CIN=_F(TOUT='OUI'))",
     "E-POST-ELEM-PART"),
    ("X = RECU_TABLE(CO=MODES, NOM_PARA='AMOR_REDUIT')", "E-RECU-TABLE-PARA"),
    ("X = POST_RELEVE_T(ACTION=_F(OPERATION='EXTRACTION', INTITULE='T', RESULTAT=TIP, "
     "NOM_CHAM='ACCE', TOUT='OUI', NOM_CMP='DX'))", "E-RELEVE-FIELD"),
    ("X = CREA_CHAMP(OPERATION='EXTR', TYPE_CHAM='NOEU_DEPL_R', RESULTAT=TIP, "
     "NOM_CHAM='DEPL', INST=0.125)", "E-CHAMP-EXTR"),
    ("X = CREA_CHAMP(OPERATION='ASSE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH, NUME_DDL=NUM, "
     "ASSE=_F(NOEUD='N1', CHAM_GD=CH))", "E-CHAMP-ASSE"),
])
def test_the_new_readers_refuse_what_they_cannot_answer(tmp_path: Path, extra: str,
                                                        code: str) -> None:
    base = (DECKS / "restitution_part.comm").read_text()
    shutil.copy(DECKS / "restitution_part.mail", tmp_path / "case.mail")
    deck = tmp_path / "case.comm"
    deck.write_text(base.replace("\nFIN()\n", f"\n{extra}\nFIN()\n"))
    result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    assert [d.code for d in result.messages if d.is_error] == [code]
