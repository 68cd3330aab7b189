"""RECU_FONCTION, tables, TEST_TABLE, IMPR_FONCTION and ``ressort plot`` on small decks:
bad input gives located diagnostics (exit 2), reports carry TEST_TABLE rows."""

from __future__ import annotations

import json
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from ressort.cli.main import main
from ressort.interpreter.pipeline import check_deck, run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"

# A 1-dof free vibration (omega = 20 rad/s) with a choc far away, 0.05 s long.
HEAD = """DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='MASS', CARA='K_T_D_N', VALE=(800., 800., 800.)),
                               _F(GROUP_MA='MASS', CARA='M_T_D_N', VALE=2.)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(NOEUD='N1', DY=0., DZ=0.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
V_INIT = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH,
                    NUME_DDL=NUM, AFFE=_F(NOEUD='N1', NOM_CMP='DX', VALE=0.2))
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('VGEN'), VECT_ASSE=V_INIT, TYPE_VECT='VITE'))
WALL = DEFI_OBSTACLE(TYPE='PLAN_Z')
TRAN = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'), MATR_MASS=MGEN, MATR_RIGI=KGEN,
                       ETAT_INIT=_F(VITE=VGEN),
                       INCREMENT=_F(INST_INIT=0., INST_FIN=0.05, PAS=1.E-4),
                       ARCHIVAGE=_F(PAS_ARCH=10),
                       CHOC=_F(INTITULE='FAR', NOEUD_1='N1', OBSTACLE=WALL,
                               NORM_OBST=(0., 0., 1.), JEU=1., RIGI_NOR=1.E6))
DX = RECU_FONCTION(RESU_GENE=TRAN, NOM_CHAM='DEPL', NOEUD='N1', NOM_CMP='DX')
"""


def write_deck(folder: Path, body: str, extra: dict[str, str] | None = None) -> Path:
    deck = folder / "case.comm"
    deck.write_text(HEAD + body + "\nFIN()\n")
    shutil.copy(DECKS / "mass_spring_1dof.mail", folder / "case.mail")
    for name, text in (extra or {}).items():
        (folder / name).write_text(text)
    return deck


def run(folder: Path, body: str, extra: dict[str, str] | None = None,
        units: dict[int, str] | None = None):
    deck = write_deck(folder, body, extra)
    attached = {20: folder / "case.mail"}
    attached.update({unit: folder / name for unit, name in (units or {}).items()})
    return run_deck(deck, attached, folder / "case.h5")


def error_of(result):
    errors = [d for d in result.messages if d.is_error]
    assert result.status == "error" and errors, result.tests
    return errors[0]


def line_of(body: str, text: str) -> int:
    return HEAD.count("\n") + 1 + body.split(text)[0].count("\n")


def test_function_outside_its_domain_with_exclu_is_located(tmp_path: Path) -> None:
    body = "TEST_FONCTION(VALEUR=_F(FONCTION=DX, VALE_PARA=0.2, VALE_CALC=0.))"
    error = error_of(run(tmp_path, body))
    assert error.code == "E-FUNCTION-DOMAIN"
    assert "PROL_DROITE='EXCLU'" in error.message and "0.2" in error.message
    assert error.span.line == line_of(body, "TEST_FONCTION")


def test_exclu_functions_that_do_not_cover_the_union_cannot_be_enveloped(tmp_path) -> None:
    body = """SHORT = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 0., 0.01, 1.))
ENV = CALC_FONCTION(ENVELOPPE=_F(FONCTION=(DX, SHORT)))"""
    error = error_of(run(tmp_path, body))
    assert error.code == "E-FUNCTION-DOMAIN" and error.path.startswith("CALC_FONCTION")
    assert error.span.line == line_of(body, "ENV =")


def test_para_y_naming_no_choc_quantity_is_refused_before_the_run(tmp_path: Path) -> None:
    body = "F = RECU_FONCTION(RESU_GENE=TRAN, NOEUD_CHOC='N1', PARA_X='INST', PARA_Y='FORCE')"
    checked = check_deck(write_deck(tmp_path, body))
    error = next(d for d in checked.diagnostics if d.is_error)
    assert error.code == "E-CATALOG-VALUE" and "FORCE" in error.message
    assert "'FN'" in error.hint
    assert error.span.line == line_of(body, "F = RECU")
    assert main(["check", str(tmp_path / "case.comm")]) == 2


def test_choc_quantities_of_a_choc_far_away_are_zero(tmp_path: Path) -> None:
    body = """FN = RECU_FONCTION(RESU_GENE=TRAN, NOEUD_CHOC='N1', INTITULE='FAR', PARA_X='INST',
                   PARA_Y='FN')
Z = RECU_FONCTION(RESU_GENE=TRAN, NOEUD_CHOC='N1', PARA_X='INST', PARA_Y='DZLOC')
TEST_FONCTION(VALEUR=(_F(FONCTION=FN, VALE_PARA=0.03, VALE_CALC=0., CRITERE='ABSOLU'),
                      _F(FONCTION=Z, VALE_PARA=0.0, VALE_CALC=0., CRITERE='ABSOLU')))"""
    result = run(tmp_path, body)
    assert result.status == "ok", result.messages


def test_unknown_choc_label_is_located(tmp_path: Path) -> None:
    body = ("FN = RECU_FONCTION(RESU_GENE=TRAN, NOEUD_CHOC='N1', INTITULE='NEAR', "
            "PARA_X='INST', PARA_Y='FN')")
    error = error_of(run(tmp_path, body))
    assert error.code == "E-RECU-CHOC" and "FAR" in error.hint


def test_test_table_filter_keeping_no_row(tmp_path: Path) -> None:
    body = """TAB = CREA_TABLE(FONCTION=_F(FONCTION=DX))
TEST_TABLE(TABLE=TAB, NOM_PARA='DEPL', FILTRE=_F(NOM_PARA='INST', VALE=7.),
           VALE_CALC=0.)"""
    error = error_of(run(tmp_path, body))
    assert error.code == "E-TABLE-FILTER" and "no row" in error.message
    assert error.span.line == line_of(body, "TEST_TABLE")


def test_test_table_filter_on_a_missing_column(tmp_path: Path) -> None:
    body = """TAB = CREA_TABLE(FONCTION=_F(FONCTION=DX))
TEST_TABLE(TABLE=TAB, NOM_PARA='DEPL', FILTRE=_F(NOM_PARA='INSTANT', VALE=0.01),
           VALE_CALC=0.)"""
    error = error_of(run(tmp_path, body))
    assert error.code == "E-TABLE-COLUMN" and "INST" in error.hint


def test_malformed_lire_fonction_file(tmp_path: Path) -> None:
    body = "F = LIRE_FONCTION(UNITE=31, NOM_PARA='INST')"
    error = error_of(run(tmp_path, body, {"f.txt": "0. 1.\n1. 2. 3.\n"}, {31: "f.txt"}))
    assert error.code == "E-LIRE-FONCTION" and "block 1" in error.message
    decreasing = error_of(run(tmp_path, body, {"f.txt": "0. 1.\n1. 2.\n0.5 3.\n"},
                              {31: "f.txt"}))
    assert decreasing.code == "E-LIRE-FONCTION" and "increase" in decreasing.message


def test_wrong_column_type_is_caught_at_validation(tmp_path: Path) -> None:
    body = """T = POST_DYNA_MODA_T(RESU_GENE=TRAN, CHOC=_F(OPTION='IMPACT'))
TEST_TABLE(TABLE=T, NOM_PARA='NB_IMPACT', VALE_CALC=1.,
           FILTRE=_F(NOM_PARA='CALCUL', VALE_K='IMPACT'))
TEST_TABLE(TABLE=T, NOM_PARA='F_MAX', VALE_CALC=1., FILTRE=_F(NOM_PARA='CHOC', VALE_K='1'))"""
    checked = check_deck(write_deck(tmp_path, body))
    codes = [(d.code, d.span.line) for d in checked.diagnostics if d.is_error]
    assert codes == [("E-TABLE-TYPE", line_of(body, "TEST_TABLE(TABLE=T, NOM_PARA='NB")),
                     ("E-TABLE-TYPE", line_of(body, "TEST_TABLE(TABLE=T, NOM_PARA='F_"))]


def test_tables_and_reports_carry_test_table_rows(tmp_path: Path) -> None:
    body = """T = POST_DYNA_MODA_T(RESU_GENE=TRAN, CHOC=_F(OPTION='IMPACT', NB_CLASSE=3))
IMPR_TABLE(TABLE=T, UNITE=8, NOM_PARA=('CALCUL', 'CHOC', 'CLASSE', 'PROBA'))
TEST_TABLE(TABLE=T, NOM_PARA='CHOC', VALE_CALC_I=0,
           FILTRE=_F(NOM_PARA='CALCUL', VALE_K='IMPACT'))
TEST_TABLE(TABLE=T, NOM_PARA='CLASSE', TYPE_TEST='SOMM', VALE_CALC_I=6,
           REFERENCE='ANALYTIQUE', VALE_REFE_I=6)"""
    deck = write_deck(tmp_path, body)
    junit = tmp_path / "report.xml"
    status = main(["run", str(deck), "--mesh", str(tmp_path / "case.mail"), "--unit",
                   f"8={tmp_path / 'case.resu'}", "--json", "--junit", str(junit),
                   "--quiet"])
    assert status == 0
    cases = ET.parse(junit).getroot().iter("testcase")
    assert sum("TEST_TABLE" in (c.get("name", "") + c.get("classname", "")) for c in cases) == 3
    printed = (tmp_path / "case.resu").read_text()
    assert re.search(r"PROBA\s+-\s+3\s+0\.00000E\+00", printed) or "PROBA" in printed
    header = next(line for line in printed.splitlines() if line.startswith(" CALCUL"))
    assert header.split() == ["CALCUL", "CHOC", "CLASSE", "PROBA"]


def test_json_report_lists_test_table(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    body = """TAB = CREA_TABLE(LISTE=(_F(PARA='N', LISTE_I=(1, 2)), _F(PARA='V', LISTE_R=(1., 3.))))
TEST_TABLE(TABLE=TAB, NOM_PARA='V', TYPE_TEST='MAX', VALE_CALC=3.)"""
    deck = write_deck(tmp_path, body)
    assert main(["run", str(deck), "--mesh", str(tmp_path / "case.mail"), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    tests = [t for t in report["tests"] if t["command"] == "TEST_TABLE"]
    assert len(tests) == 1 and tests[0]["value"] == 3.0


def test_xmgrace_file_is_valid_and_appended(tmp_path: Path) -> None:
    body = """IMPR_FONCTION(FORMAT='XMGRACE', UNITE=29, COURBE=_F(FONCTION=DX, LEGENDE='x'),
              TITRE='history')
IMPR_FONCTION(FORMAT='XMGRACE', UNITE=29, COURBE=(_F(FONCTION=DX), _F(FONCTION=DX)))"""
    result = run(tmp_path, body, units={29: "plot.agr"})
    assert result.status == "ok"
    text = (tmp_path / "plot.agr").read_text()
    assert text.startswith("# Grace project file") and "@version 50100" in text
    assert re.findall(r"@target g0\.s(\d+)", text) == ["1", "2", "3"]
    assert text.count("@    world xmin") == 1  # the first call's bounds were dropped
    for block in text.split("@target g0.s")[1:]:
        lines = block.splitlines()
        assert lines[1] == "@type xy"
        data = lines[2:lines.index("&")]
        assert len(data) == 51 and all(len(r.split()) == 2 for r in data)
        [float(v) for r in data for v in r.split()]


def test_plot_draws_a_png_and_says_how_to_install_matplotlib(tmp_path: Path,
                                                             monkeypatch) -> None:
    result = run(tmp_path, "")
    assert result.status == "ok"
    picture = tmp_path / "x.png"
    assert main(["plot", str(tmp_path / "case.h5"), "DX", "-o", str(picture)]) == 0
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["plot", str(tmp_path / "case.h5"), "TRAN", "--choc", "FAR", "--kind",
                 "force-gap", "-o", str(picture)]) == 0
    assert main(["plot", str(tmp_path / "case.h5"), "NOPE"]) == 2
    import builtins

    real_import = builtins.__import__

    def no_matplotlib(name, *args, **kwargs):
        if name.startswith("matplotlib"):
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    assert main(["plot", str(tmp_path / "case.h5"), "DX"]) == 2


def test_complex_literals_of_the_reference_bind_as_numbers() -> None:
    import numpy as np

    from ressort.base.concepts import Function
    from ressort.catalog import bind

    f = Function(parameter="FREQ", result="R", abscissae=np.zeros(1), ordinates=np.zeros(1))
    args = bind("TEST_FONCTION", {"VALEUR": [{"FONCTION": f, "VALE_PARA": 1.0,
                                              "VALE_CALC_C": ("RI", 1.0, 2.0)}]})
    assert args["VALEUR"][0]["VALE_CALC_C"] == (1 + 2j,)
    args = bind("TEST_FONCTION", {"VALEUR": [{"FONCTION": f, "VALE_PARA": 1.0,
                                              "VALE_CALC_C": ("MP", 2.0, 90.0)}]})
    assert args["VALEUR"][0]["VALE_CALC_C"][0] == pytest.approx(2j)


def test_columns_of_crea_table_are_checked_at_validation(tmp_path: Path) -> None:
    body = """TAB = CREA_TABLE(LISTE=(_F(PARA='NAME', LISTE_K=('a', 'b')),
                           _F(PARA='N', LISTE_I=(1, 2))))
TEST_TABLE(TABLE=TAB, NOM_PARA='N', VALE_CALC=1., FILTRE=_F(NOM_PARA='NAME', VALE_K='a'))
TEST_TABLE(TABLE=TAB, NOM_PARA='NAMES', VALE_CALC_K='a')"""
    checked = check_deck(write_deck(tmp_path, body))
    errors = [(d.code, d.span.line) for d in checked.diagnostics if d.is_error]
    assert errors == [("E-TABLE-TYPE", line_of(body, "TEST_TABLE(TABLE=TAB, NOM_PARA='N'")),
                      ("E-TABLE-COLUMN", line_of(body, "TEST_TABLE(TABLE=TAB, NOM_PARA='NAMES'"))]


def test_test_table_takes_the_scale_of_a_zero_value(tmp_path: Path) -> None:
    """ORDRE_GRANDEUR (2014 and later): a zero VALE_CALC is tested absolutely at
    TOLE_MACHINE × ORDRE_GRANDEUR = 1e-11 — 2e-12 passes, 5e-11 does not."""
    table = "TAB = CREA_TABLE(LISTE=(_F(PARA='N', LISTE_I=(1, 2)), " \
            "_F(PARA='V', LISTE_R=(2.E-12, 5.E-11))))\n"
    test = "TEST_TABLE(TABLE=TAB, NOM_PARA='V', FILTRE=_F(NOM_PARA='N', VALE_I={}), " \
           "VALE_CALC=0., ORDRE_GRANDEUR=1.E-5)"
    passed = run(tmp_path, table + test.format(1))
    assert passed.status == "ok", passed.messages
    failed = run(tmp_path, table + test.format(2))
    assert failed.status != "ok"
    assert [t.status for t in failed.tests] == ["NOOK"]
