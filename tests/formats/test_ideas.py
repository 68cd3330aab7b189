"""I-DEAS universal files read as PRE_IDEAS reads them (longtail_commands.md §5), the
native file it writes read back by LIRE_MAILLAGE (its NBLIGE heads), and a deck on it."""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort.base.diagnostics import DeckError, SourceText
from ressort.formats.ideas import native_text, read_universal
from ressort.formats.mail import parse_mesh
from ressort.interpreter.pipeline import run_deck

D = "    -1"


def i10(*values: int) -> str:
    return "".join(f"{v:10d}" for v in values)


def e25(*values: float) -> str:
    return "".join(f"{v:25.16E}".replace("E", "D") for v in values)


def universal(nodes=((1, 0., 0., 0.), (2, 1.5, 0., 0.), (3, 3., 0., 0.), (4, 1.5, 1., 0.)),
              system_type: int = 0, extra_cells: list[str] | None = None) -> str:
    lines = [D, "   151", "header of our own", D,
             D, "  2420", "         1", "PART", i10(1, system_type, 7), "CS1",
             *(e25(1., 0., 0.),) * 4, D,
             D, "  2411"]
    for label, x, y, z in nodes:
        lines += [i10(label, 1, 1, 11), e25(x, y, z)]
    lines += [D, D, "  2412",
              i10(7, 21, 1, 1, 7, 2), i10(0, 0, 0), i10(3, 1),  # a beam: one more line
              i10(5, 171, 1, 1, 7, 2), i10(2, 3),
              i10(9, 161, 1, 1, 7, 1), i10(4),                  # a lumped mass: POI1
              *(extra_cells or []), D,
              D, "  2467",
              i10(1, 0, 0, 0, 0, 0, 0, 3), "MASSES",
              i10(7, 4, 0, 0) + i10(8, 9, 0, 0), i10(7, 2, 0, 0),
              i10(2, 0, 0, 0, 0, 0, 0, 1), "MY-GROUP",
              i10(8, 7, 0, 0), D]
    return "\n".join(lines) + "\n"


def source(text: str) -> SourceText:
    return SourceText("case.unv", text)


def test_nodes_cells_and_groups_are_named_and_ordered_as_the_reference_writes_them():
    mesh = read_universal(source(universal()))
    assert [n[0] for n in mesh.nodes] == ["N1", "N2", "N3", "N4"]  # file order
    # code 1 (SEG2 beams and rods) before code 30 (POI1), each in file order
    assert [(c[0], c[1], c[2], c[3]) for c in mesh.cells] == [
        (1, "SEG2", "M7", ["N3", "N1"]), (1, "SEG2", "M5", ["N2", "N3"]),
        (30, "POI1", "M9", ["N4"])]
    # one group of nodes and cells gives both kinds; 'MY-GROUP' is read as 'MY'
    assert mesh.groups == [("GROUP_NO", "MASSES", ["N4", "N2"]), ("GROUP_MA", "MASSES", ["M9"]),
                           ("GROUP_MA", "MY", ["M7"])]
    assert [w.code for w in mesh.warnings] == ["W-IDEAS-GROUP-NAME"]


def test_the_native_file_is_read_back_with_its_section_heads() -> None:
    mesh = parse_mesh(SourceText("fort.21", native_text(read_universal(source(universal())))))
    assert mesh.node_names == ["N1", "N2", "N3", "N4"]
    assert mesh.cell_names == ["M7", "M5", "M9"] and mesh.cell_types == ["SEG2", "SEG2", "POI1"]
    assert mesh.coords[1].tolist() == [1.5, 0., 0.]
    assert mesh.groups_no == {"MASSES": [3, 1]} and mesh.groups_ma == {"MASSES": [2], "MY": [0]}


def test_a_quadratic_cell_gets_the_reference_node_order() -> None:
    nodes = [(k, float(k), 0., 0.) for k in range(1, 7)]
    tria6 = [i10(11, 92, 1, 1, 7, 6), i10(1, 2, 3, 4, 5, 6)]  # file: corner, mid, corner...
    mesh = read_universal(source(universal(nodes, extra_cells=tria6)))
    cell = next(c for c in mesh.cells if c[2] == "M11")
    assert cell[1] == "TRIA6" and cell[3] == ["N1", "N3", "N5", "N2", "N4", "N6"]


@pytest.mark.parametrize("text, code", [
    (universal(system_type=1), "E-IDEAS-SYSTEM"),
    (universal(extra_cells=[i10(12, 43, 1, 1, 7, 9), i10(1, 2, 3, 4, 1, 2, 3, 4), i10(1)]),
     "E-IDEAS-ELEMENT"),
    (f"{D}\n   151\nonly a header\n{D}\n", "E-IDEAS-EMPTY"),
])
def test_what_cannot_be_converted_is_refused_at_its_line(text: str, code: str) -> None:
    with pytest.raises(DeckError) as caught:
        read_universal(source(text))
    (error,) = caught.value.diagnostics
    assert error.code == code and error.span.line >= 1


def test_a_deck_reads_its_mesh_through_pre_ideas(tmp_path: Path) -> None:
    # the lumped mass m on N4's POI1 cell, N4 on a spring k to the ground: f = sqrt(k/m)/2pi
    (tmp_path / "case.unv").write_text(universal())
    (tmp_path / "deck.comm").write_text("""DEBUT()
k = 900.
m = 4.
PRE_IDEAS(UNITE_IDEAS=19, UNITE_MAILLAGE=21)
MESH = LIRE_MAILLAGE(UNITE=21)
MODEL = AFFE_MODELE(MAILLAGE=MESH, AFFE=_F(GROUP_MA='MASSES', PHENOMENE='MECANIQUE',
                                           MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='MASSES', CARA='K_T_D_N', VALE=(k, k, k)),
                               _F(GROUP_MA='MASSES', CARA='M_T_D_N', VALE=m)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(GROUP_NO='MASSES', DY=0., DZ=0.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
TEST_RESU(RESU=_F(RESULTAT=MODES, NUME_ORDRE=1, PARA='FREQ', VALE_CALC=2.387324146378430,
                  REFERENCE='ANALYTIQUE', VALE_REFE=sqrt(k / m) / (2. * pi), PRECISION=1.E-9))
FIN()
""")
    result = run_deck(tmp_path / "deck.comm", {19: tmp_path / "case.unv"},
                      tmp_path / "deck.h5")
    problems = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert result.status == "ok" and len(result.tests) == 2, problems
    assert (tmp_path / "fort.21").is_file()  # the working file of unit 21


def test_nblige_heads_skip_their_lines_and_a_bad_one_is_refused() -> None:
    text = """COOR_3D NOM=INDEFINI NBOBJ=1 NBLIGE=3
 NUMIN=1 NUMAX=1 these words are no node
 AUTEUR=SOMEONE
 A1 1.0 2.0 3.0
FINSF
GROUP_NO NOM=G NBLIGE=2
 AUTEUR=SOMEONE
 A1
FINSF
FIN
"""
    mesh = parse_mesh(SourceText("m.mail", text))
    assert mesh.node_names == ["A1"] and mesh.groups_no == {"G": [0]}
    with pytest.raises(DeckError) as caught:
        parse_mesh(SourceText("m.mail", text.replace("NBLIGE=2", "NBLIGE=x")))
    assert any(d.code == "E-MESH-SYNTAX" and d.span.line == 6 for d in caught.value.diagnostics)


def test_the_check_knows_the_names_of_the_mesh_pre_ideas_makes(tmp_path: Path) -> None:
    from ressort.interpreter.pipeline import check_deck

    (tmp_path / "case.unv").write_text(universal())
    (tmp_path / "deck.comm").write_text(
        "DEBUT()\nPRE_IDEAS(UNITE_IDEAS=19, UNITE_MAILLAGE=21)\nMESH = LIRE_MAILLAGE(UNITE=21)\n"
        "MODEL = AFFE_MODELE(MAILLAGE=MESH, AFFE=_F(GROUP_MA='MASSEZ', PHENOMENE='MECANIQUE',"
        " MODELISATION='DIS_T'))\nFIN()\n")
    checked = check_deck(tmp_path / "deck.comm", units={19: tmp_path / "case.unv"})
    [error] = [d for d in checked.diagnostics if d.is_error]
    assert error.code == "E-MESH-UNKNOWN-GROUP" and error.span.line == 4
    assert "MASSES" in (error.hint or "")
    assert not (tmp_path / "fort.21").exists()  # the check writes nothing


def test_lire_maillage_reads_a_universal_file_directly(tmp_path: Path) -> None:
    # the 2018 form: LIRE_MAILLAGE(FORMAT='IDEAS') on the universal file's unit, no native
    # file written; the same spring-mass as through PRE_IDEAS: f = sqrt(k/m)/2pi
    (tmp_path / "case.unv").write_text(universal())
    (tmp_path / "deck.comm").write_text("""DEBUT()
k = 400.
m = 1.
MESH = LIRE_MAILLAGE(FORMAT='IDEAS', UNITE=19)
MODEL = AFFE_MODELE(MAILLAGE=MESH, AFFE=_F(GROUP_MA='MASSES', PHENOMENE='MECANIQUE',
                                           MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='MASSES', CARA='K_T_D_N', VALE=(k, k, k)),
                               _F(GROUP_MA='MASSES', CARA='M_T_D_N', VALE=m)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(GROUP_NO='MASSES', DY=0., DZ=0.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
TEST_RESU(RESU=_F(RESULTAT=MODES, NUME_ORDRE=1, PARA='FREQ', VALE_CALC=3.183098861837907,
                  REFERENCE='ANALYTIQUE', VALE_REFE=sqrt(k / m) / (2. * pi), PRECISION=1.E-9))
FIN()
""")
    result = run_deck(tmp_path / "deck.comm", {19: tmp_path / "case.unv"},
                      tmp_path / "deck.h5")
    problems = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert result.status == "ok" and len(result.tests) == 2, problems
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("fort")) == []


def test_the_check_reads_a_universal_file_for_its_names(tmp_path: Path) -> None:
    from ressort.interpreter.pipeline import check_deck

    (tmp_path / "case.unv").write_text(universal())
    (tmp_path / "deck.comm").write_text(
        "DEBUT()\nMESH = LIRE_MAILLAGE(FORMAT='IDEAS', UNITE=19)\n"
        "MODEL = AFFE_MODELE(MAILLAGE=MESH, AFFE=_F(GROUP_MA='MASSEZ', PHENOMENE='MECANIQUE',"
        " MODELISATION='DIS_T'))\nFIN()\n")
    checked = check_deck(tmp_path / "deck.comm", units={19: tmp_path / "case.unv"})
    [error] = [d for d in checked.diagnostics if d.is_error]
    assert error.code == "E-MESH-UNKNOWN-GROUP" and error.span.line == 3


def test_a_broken_universal_file_is_located_in_it(tmp_path: Path) -> None:
    (tmp_path / "case.unv").write_text(universal().replace("  2411", "  2411\nnot a node"))
    (tmp_path / "deck.comm").write_text(
        "DEBUT()\nMESH = LIRE_MAILLAGE(FORMAT='IDEAS', UNITE=19)\nFIN()\n")
    result = run_deck(tmp_path / "deck.comm", {19: tmp_path / "case.unv"},
                      tmp_path / "deck.h5")
    errors = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert result.status == "error" and errors
    assert errors[0].code.startswith("E-IDEAS") and errors[0].span.file.endswith("case.unv")


def test_groups_by_colour_are_refused() -> None:
    from ressort import catalog
    from ressort.syntax.parser import parse

    found = [d for d in catalog.validate(parse(
        "M = LIRE_MAILLAGE(FORMAT='IDEAS', CREA_GROUP_COUL='OUI')\n", "case.comm"))
        if d.is_error]
    assert [d.code for d in found] == ["E-NOT-SUPPORTED"]
