"""``ressort check`` with the mesh: unknown groups, cells, nodes and characteristics on
cells of the wrong kind are found before anything runs, at their keyword."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from ressort.cli.main import main
from ressort.interpreter.pipeline import check_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"

MESH = """\
COOR_3D
N1  0.0  0.0  0.0
N2  1.0  0.0  0.0
N3  2.0  0.0  0.0
FINSF
POI1
P1  N1
P3  N3
FINSF
SEG2
S1  N1  N2
FINSF
GROUP_MA NOM = MASS
P1
FINSF
GROUP_MA NOM = SPRING
S1
FINSF
GROUP_NO NOM = BASE
N2
FINSF
FIN
"""

DECK = """\
DEBUT()
MESH = LIRE_MAILLAGE(UNITE=20)
MESH = DEFI_GROUP(reuse=MESH, MAILLAGE=MESH,
                  CREA_GROUP_MA=_F(NOM='TIP', MAILLE='P3'),
                  CREA_GROUP_NO=_F(GROUP_MA='TIP'))
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(GROUP_MA=('MASS', 'SPRING', 'TIP'), PHENOMENE='MECANIQUE',
                            MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='SPRING', CARA='K_T_D_L', VALE=(1., 1., 1.)),
                               _F(GROUP_MA='MASS', CARA='M_T_D_N', VALE=2.)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=(_F(GROUP_NO='BASE', DX=0.),
                                               _F(GROUP_NO='TIP', DY=0.),
                                               _F(NOEUD='N1', DZ=0.)))
FIN()
"""


def _case(tmp_path: Path, deck: str = DECK, mesh: str = MESH) -> Path:
    (tmp_path / "case.mail").write_text(mesh)
    path = tmp_path / "case.comm"
    path.write_text(deck)
    return path


def _codes(path: Path) -> list[tuple[str, int, str]]:
    """(code, line, message and hint) of each error found with the sibling mesh."""
    result = check_deck(path, units={20: path.with_suffix(".mail")})
    return [(d.code, d.span.line if d.span else 0, f"{d.message} {d.hint}")
            for d in result.diagnostics if d.is_error]


def test_a_correct_deck_passes_with_its_mesh(tmp_path):
    assert _codes(_case(tmp_path)) == []


def test_every_deck_of_the_repository_passes_with_its_mesh(tmp_path, capsys):
    exports = sorted(str(p) for p in DECKS.glob("*.export"))
    assert main(["check", *exports]) == 0
    assert capsys.readouterr().out.count(": ok") == len(exports)


@pytest.mark.parametrize(("old", "new", "code", "line", "words"), [
    ("_F(GROUP_NO='BASE', DX=0.)", "_F(GROUP_NO='BASES', DX=0.)", "E-MESH-UNKNOWN-GROUP", 12,
     ("node group 'BASES'", "did you mean 'BASE'")),
    ("_F(NOEUD='N1', DZ=0.)", "_F(NOEUD='N9', DZ=0.)", "E-MESH-UNKNOWN-NODE", 14,
     ("node 'N9'",)),
    ("MAILLE='P3'", "MAILLE='P4'", "E-MESH-UNKNOWN-CELL", 4, ("cell 'P4'",)),
    # a group made by DEFI_GROUP is known after it, a node group only as a node group
    ("_F(GROUP_NO='TIP', DY=0.)", "_F(GROUP_NO='MASS', DY=0.)", "E-MESH-UNKNOWN-GROUP", 13,
     ("node group 'MASS'",)),
    ("GROUP_MA=('MASS', 'SPRING', 'TIP')", "GROUP_MA=('MASS', 'SPRIGN', 'TIP')",
     "E-MESH-UNKNOWN-GROUP", 7, ("cell group 'SPRIGN'", "did you mean 'SPRING'")),
    # a characteristic of one-node elements on a two-node cell, and the converse
    ("CARA='K_T_D_L'", "CARA='K_T_D_N'", "E-CARA-ELEMENT", 10, ("K_T_D_N", "SEG2 cell S1")),
    ("CARA='M_T_D_N'", "CARA='M_T_D_L'", "E-CARA-ELEMENT", 11, ("POI1 cell P1",)),
])
def test_a_wrong_name_is_found_before_anything_runs(tmp_path, old, new, code, line, words):
    assert old in DECK
    found = _codes(_case(tmp_path, DECK.replace(old, new)))
    assert [(c, n) for c, n, _ in found] == [(code, line)]
    assert all(word in found[0][2] for word in words)


def test_an_unknown_choc_node_of_the_seed_case_is_located_at_its_keyword(tmp_path, capsys):
    for suffix in (".comm", ".mail", ".export"):
        shutil.copy(DECKS / f"sdnd111a{suffix}", tmp_path / f"sdnd111a{suffix}")
    deck = tmp_path / "sdnd111a.comm"
    text = deck.read_text()
    deck.write_text(text.replace("NOEUD_2='NO2'", "NOEUD_2='NO3'", 1))
    assert main(["check", str(tmp_path / "sdnd111a.export"), "--json"]) == 2
    record = json.loads(capsys.readouterr().out)
    [diagnostic] = [d for d in record["diagnostics"] if d["severity"] == "error"]
    assert diagnostic["code"] == "E-MESH-UNKNOWN-NODE"
    assert diagnostic["path"] == "DYNA_VIBRA / CHOC[1] / NOEUD_2"
    assert diagnostic["line"] == 77 and "NO3" in diagnostic["message"]
    # `run` stops there too, before the first command runs (no results file is written)
    assert main(["run", str(tmp_path / "sdnd111a.export"), "--json"]) == 2
    assert json.loads(capsys.readouterr().out)["commands"] == []


def test_check_takes_the_mesh_from_mesh_option(tmp_path, capsys):
    deck = _case(tmp_path, DECK.replace("NOEUD='N1'", "NOEUD='N7'"))
    other = tmp_path / "other.mail"
    other.write_text(MESH.replace("N3  2.0", "N7  2.0").replace("P3  N3", "P3  N7"))
    assert main(["check", str(deck)]) == 2  # the sibling case.mail: no N7
    assert "E-MESH-UNKNOWN-NODE" in capsys.readouterr().err
    assert main(["check", str(deck), "--mesh", str(other)]) == 0


def test_computed_group_names_are_not_guessed(tmp_path):
    deck = DECK.replace("CREA_GROUP_MA=_F(NOM='TIP', MAILLE='P3')",
                        "CREA_GROUP_MA=_F(NOM='T' + 'IP', MAILLE='P3')")
    assert _codes(_case(tmp_path, deck)) == []  # TIP is made at run time: not reported
    deck = deck.replace("_F(NOEUD='N1', DZ=0.)", "_F(NOEUD='N9', DZ=0.)")
    assert [c for c, _, _ in _codes(_case(tmp_path, deck))] == ["E-MESH-UNKNOWN-NODE"]


def test_names_on_the_mesh_of_an_unknown_command_are_not_reported(tmp_path):
    """A result restored on a skeleton (made by commands Ressort does not have) lives on another
    mesh: its node names are not the deck's mesh's. The unknown command is the one
    error; a wrong name on the deck's own mesh is still found in the same pass."""
    deck = DECK.replace("FIN()\n", """\
SKEL = MAKE_SKELETON(MODELE_GENE=MODEL)
MAKE_PARTS(SQUELETTE=SKEL, RESULTAT=CO('PART'))
TEST_RESU(RESU=_F(RESULTAT=SKEL, NOEUD='S17', NOM_CHAM='DEPL', NOM_CMP='DX',
                  NUME_ORDRE=1, VALE_CALC=0.))
TEST_RESU(RESU=_F(RESULTAT=PART, NOEUD='S18', NOM_CHAM='DEPL', NOM_CMP='DX',
                  NUME_ORDRE=1, VALE_CALC=0.))
ALSO = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(NOEUD='N8', DX=0.))
FIN()
""")
    found = _codes(_case(tmp_path, deck))
    assert [(c, n) for c, n, _ in found] == [
        ("E-CATALOG-UNKNOWN-COMMAND", 15), ("E-CATALOG-UNKNOWN-COMMAND", 16),
        ("E-MESH-UNKNOWN-NODE", 21)]
    assert "node 'N8'" in found[2][2]


def test_a_rule_s_refusal_comes_before_the_unknown_keyword_it_leaves(tmp_path):
    """A 2018 law the dialect rule does not rewrite stays a COMPORTEMENT keyword the
    catalog does not know: on that line, the rule's reason is said first (it is what a
    one-line summary, a suite's first error, shows)."""
    deck = tmp_path / "law.comm"
    deck.write_text("DEBUT()\nT = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', "
                    "COMPORTEMENT=_F(RELATION='DIS_VISC', K1=1.))\nFIN()\n")
    diagnostics = [d for d in check_deck(deck).diagnostics if d.is_error]
    assert diagnostics[0].code == "E-DIALECT-LOSS" and "DIS_VISC" in diagnostics[0].message
    same_line = [d.code for d in diagnostics if d.span.line == 2]
    assert same_line.index("E-DIALECT-LOSS") < same_line.index("E-CATALOG-UNKNOWN-KEYWORD")
