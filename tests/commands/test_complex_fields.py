"""Complex nodal fields through decks: CREA_CHAMP R2C, ASSE with COEF_C and C2R (REEL,
IMAG, MODULE, PHASE), printed by IMPR_RESU as the reference prints a cham_no, counted by
TEST_FICHIER on a unit DEFI_FICHIER names alone (fort.81), and written as I-DEAS datasets.

The field: DRZ = 2 on the three nodes A, B, C and DY = 1 on B. Times 2 + i the values are
4 + 2i and 2 + i, so by hand: the real part 4, 2, 4, 4; the imaginary part 2, 1, 2, 2;
the modulus √20 (three times) and √5; the phase atan(1/2) in degrees on every value.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ressort.commands.files import file_numbers
from ressort.interpreter.pipeline import run_deck

MESH = """TITRE
 three nodes on X
FINSF
COOR_3D
  A        0.   0.  0.
  B        1.   0.  0.
  C        2.   0.  0.
FINSF
SEG2
  K1       A        B
  K2       B        C
FINSF
FIN
"""

FIELDS = """DEBUT()
MA = LIRE_MAILLAGE()
V0 = CREA_CHAMP(MAILLAGE=MA, OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R',
                AFFE=(_F(TOUT='OUI', NOM_CMP='DRZ', VALE=2.0),
                      _F(NOEUD='B', NOM_CMP='DY', VALE=1.0)))
V1 = CREA_CHAMP(OPERATION='R2C', TYPE_CHAM='NOEU_DEPL_C', CHAM_GD=V0)
V2 = CREA_CHAMP(OPERATION='ASSE', MAILLAGE=MA, TYPE_CHAM='NOEU_DEPL_C',
                ASSE=_F(CHAM_GD=V1, TOUT='OUI', CUMUL='NON', COEF_C=('RI', 2.0, 1.0)))
V3 = CREA_CHAMP(OPERATION='C2R', TYPE_CHAM='NOEU_DEPL_R', CHAM_GD=V2, PARTIE='REEL')
V4 = CREA_CHAMP(OPERATION='C2R', TYPE_CHAM='NOEU_DEPL_R', CHAM_GD=V2, PARTIE='IMAG')
V5 = CREA_CHAMP(OPERATION='C2R', TYPE_CHAM='NOEU_DEPL_R', CHAM_GD=V2, PARTIE='MODULE')
V6 = CREA_CHAMP(OPERATION='C2R', TYPE_CHAM='NOEU_DEPL_R', CHAM_GD=V2, PARTIE='PHASE')
DEFI_FICHIER(UNITE=81)
IMPR_RESU(UNITE=81, RESU=_F(CHAM_GD=V0))
IMPR_RESU(UNITE=81, RESU=_F(CHAM_GD=V2))
IMPR_RESU(UNITE=81, RESU=(_F(CHAM_GD=V3), _F(CHAM_GD=V4), _F(CHAM_GD=V5), _F(CHAM_GD=V6)))
DEFI_FICHIER(ACTION='LIBERER', UNITE=81)
TEST_FICHIER(FICHIER='fort.81', EXPR_IGNORE=('ASTER'), NB_VALE=NB, VALE_CALC=SUM)
FIN()
"""


def _run(folder: Path, text: str, **units: Path):
    (folder / "case.comm").write_text(text)
    (folder / "case.mail").write_text(MESH)
    given = {20: folder / "case.mail", **{int(k[1:]): v for k, v in units.items()}}
    return run_deck(folder / "case.comm", given, folder / "out" / "case.h5")


def test_conversions_print_their_values_alone_and_the_file_sums_them(tmp_path: Path) -> None:
    phase = math.degrees(math.atan(0.5))
    # V2 prints per node its real parts on one line, its imaginary parts on the next:
    # A 4 / 2, B 2 4 / 1 2, C 4 / 2
    values = [2, 1, 2, 2, 4, 2, 2, 4, 1, 2, 4, 2, 4, 2, 4, 4, 2, 1, 2, 2,
              math.sqrt(20), math.sqrt(5), math.sqrt(20), math.sqrt(20)] + [phase] * 4
    deck = FIELDS.replace("NB_VALE=NB", f"NB_VALE={len(values)}") \
        .replace("VALE_CALC=SUM", f"VALE_CALC={sum(values)!r}")
    result = _run(tmp_path, deck)
    assert result.status == "ok", [d.message for d in result.messages if d.is_error]
    assert [t.ok for t in result.tests] == [True, True]
    printed = (tmp_path / "out" / "fort.81").read_text()
    numbers, _ = file_numbers(printed, ["ASTER"])
    np.testing.assert_allclose(numbers, values, rtol=1e-14)
    lines = printed.splitlines()
    # the reference's layout: a header of component names when a node's set changes, the
    # node's name then its values in 1PE21.14
    start = lines.index(" CHAMP AUX NOEUDS")
    assert lines[start + 1:start + 6] == [
        " NOEUD    " + f"{'DRZ':<21}",
        " A        " + " 2.00000000000000E+00",
        " NOEUD    " + f"{'DY':<21} {'DRZ':<21}",
        " B        " + " 1.00000000000000E+00  2.00000000000000E+00",
        " NOEUD    " + f"{'DRZ':<21}"]
    assert " B         2.00000000000000E+00  4.00000000000000E+00" in lines
    assert "           1.00000000000000E+00  2.00000000000000E+00" in lines


def test_mismatched_kinds_are_refused(tmp_path: Path) -> None:
    head = FIELDS.split("DEFI_FICHIER")[0]
    for bad, code in (
            ("W = CREA_CHAMP(OPERATION='R2C', TYPE_CHAM='NOEU_DEPL_C', CHAM_GD=V1)",
             "E-CHAMP-TYPE"),
            ("W = CREA_CHAMP(OPERATION='C2R', TYPE_CHAM='NOEU_DEPL_C', CHAM_GD=V2, "
             "PARTIE='REEL')", "E-CHAMP-TYPE"),
            ("W = CREA_CHAMP(OPERATION='ASSE', MAILLAGE=MA, TYPE_CHAM='NOEU_DEPL_R', "
             "ASSE=_F(CHAM_GD=V1, TOUT='OUI'))", "E-CHAMP-TYPE"),
            ("W = CREA_CHAMP(OPERATION='ASSE', MAILLAGE=MA, TYPE_CHAM='NOEU_DEPL_R', "
             "ASSE=_F(CHAM_GD=V0, TOUT='OUI', COEF_C=('RI', 1., 1.)))", "E-CHAMP-TYPE")):
        result = _run(tmp_path, head + bad + "\nFIN()\n")
        assert [d.code for d in result.messages if d.is_error] == [code], bad


def test_ideas_writes_one_dataset_55_per_field_and_frequency(tmp_path: Path) -> None:
    """A harmonic result: dataset 55, analysis type 5, complex data, its frequency; the
    values of node B are the complex DY and DRZ (here the field's 2 + i times 1 and 2)."""
    head = FIELDS.split("DEFI_FICHIER")[0]
    deck = head + """IMPR_RESU(FORMAT='IDEAS', UNITE=38, RESU=_F(CHAM_GD=V2))
IMPR_RESU(FORMAT='IDEAS', UNITE=38, RESU=_F(CHAM_GD=V0, NOEUD='B'))
FIN()
"""
    result = _run(tmp_path, deck, u38=tmp_path / "out.unv")
    assert result.status in ("ok", "no-test"), [d.message for d in result.messages]
    lines = (tmp_path / "out.unv").read_text().splitlines()
    assert lines.count("    -1") == 4 and lines.count("    55") == 2
    first = lines[:lines.index("    -1", 1) + 1]
    # record 6: structural, static, 6 dof, displacement, complex, 6 values per node
    assert [int(first[7][i:i + 10]) for i in range(0, 60, 10)] == [1, 1, 3, 8, 5, 6]
    node_b = first.index(f"{2:10d}")  # node B is the mesh's second node
    values = [float(first[node_b + 1 + k][i:i + 13]) for k in range(2) for i in range(0, 78, 13)]
    # DX DY DZ DRX DRY DRZ as (real, imaginary): DY = 2 + i, DRZ = 4 + 2i
    assert values == [0, 0, 2, 1, 0, 0, 0, 0, 0, 0, 4, 2]
    second = lines[len(first):]
    assert [int(second[7][i:i + 10]) for i in range(0, 60, 10)] == [1, 1, 3, 8, 2, 6]
    assert second[10] == f"{2:10d}" and second[-1] == "    -1"  # only node B
