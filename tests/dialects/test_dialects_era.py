"""Dating a deck by its own constructs, and the old defaults written only for old decks.

A default that changed (STOCKAGE, AMOR_TAN, the lookup PRECISION) becomes an explicit
keyword only when the deck is recognisably older than the change: dated by the old
forms it uses (each rule's validity dates), bounded below by the modern forms it uses,
or given by ``--era`` / an .export's ``P version``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ressort.cli.main import main
from ressort.dialects import DialectOptions, upgrade_text
from ressort.dialects.era import Era, EraError, era_date
from ressort.dialects.passes import estimate_era
from ressort.dialects.rules import RULES
from ressort.syntax.parser import parse

DECKS = Path(__file__).resolve().parents[2] / "decks"


def test_era_dates_from_dates_and_versions():
    assert era_date("2008") == "2008-01-01"
    assert era_date("2008-06") == "2008-06-01"
    assert era_date("10.3") == "2010-12-01"
    assert era_date("STA10.3") == "2010-12-01"
    assert era_date("11.0.8") == "2011-05-23"
    assert era_date("11.0.10") == "2011-04-13"  # an unlisted tag: its line's first date
    assert era_date("NEW11") == "2011-04-13"
    # the lines after 2013 (dialect_modern.md §0), a stable branch, a version past 2020
    assert era_date("14.2") == "2018-06-21"
    assert era_date("13.4") == "2016-12-14"
    assert era_date("15.2.12") == "2020-06-16"
    assert era_date("16.1") == "2020-11-09"
    for bad in ("stable", "2008-13", "v"):
        with pytest.raises(EraError):
            era_date(bad)


def test_is_before_a_change():
    change = "2011-06-29"
    assert not Era().is_before(change)  # no dated old form: modern
    assert Era(low="2002-11-27", high="2008-10-15", old_forms=["x"]).is_before(change)
    assert not Era(low="2011-08-18", high="2012-02-08", old_forms=["x"]).is_before(change)
    # straddling: the larger part of the interval decides
    assert Era(low="2002-11-27", high="2012-02-08", old_forms=["x"]).is_before(change)
    assert not Era(low="2011-06-01", high="2013-01-01", old_forms=["x"]).is_before(change)
    # contradicting forms: the old ones decide
    assert Era(low="2012-10-17", high="2011-05-23", old_forms=["x"]).is_before(change)
    assert Era(given="2010-01-01").is_before(change)
    assert not Era(given="2012-01-01", low="2002-11-27", high="2008-10-15",
                   old_forms=["x"]).is_before(change)


def _era(text: str) -> Era:
    return estimate_era(parse(text), RULES, DialectOptions())


def test_a_deck_is_dated_by_its_old_and_modern_forms():
    era = _era("T = DYNA_TRAN_MODAL(MASS_GENE=M, RIGI_GENE=K)\n"
               "P = REST_BASE_PHYS(RESU_GENE=T)\n")
    assert era.high == "2008-10-15" and "rest-base-phys" in era.old_forms
    era = _era("T = DYNA_TRAN_MODAL(MATR_MASS=M, EXCIT=_F(VECT_ASSE=F))\n")
    assert (era.low, era.high) == ("2011-06-01", "2012-07-03")
    assert "DYNA_TRAN_MODAL/MATR_MASS" in era.modern_forms
    era = _era("X = 1\n")
    assert not era.old_forms and not era.is_before("2009-05-13")


OLD_CHOC = ("T = DYNA_TRAN_MODAL(MASS_GENE=M, RIGI_GENE=K, METHODE='EULER',\n"
            "                    CHOC=(_F(NOEUD_1='N1', RIGI_TAN=1.E6),\n"
            "                          _F(NOEUD_1='N2', RIGI_TAN=0.),\n"
            "                          _F(NOEUD_1='N3', RIGI_TAN=1.E6, AMOR_TAN=5.)))\n"
            "P = REST_BASE_PHYS(RESU_GENE=T, NOM_CHAM='DEPL')\n")


def test_amor_tan_written_only_for_a_deck_older_than_2009():
    out, notes = upgrade_text(OLD_CHOC, "c.comm")
    assert "_F(NOEUD_1='N1', RIGI_TAN=1.E6, AMOR_TAN=0.)" in out
    assert "_F(NOEUD_1='N2', RIGI_TAN=0.)" in out  # no tangential stiffness: nothing
    assert "RIGI_TAN=1.E6, AMOR_TAN=5.)" in out and out.count("AMOR_TAN") == 2
    era = [n for n in notes if n.code == "I-DIALECT-ERA"]
    assert len(era) == 1 and "2008-10-15" in era[0].message and "default-amor-tan" in \
        era[0].message
    # the same CHOC in a deck of 2010 (FROTTEMENT exists, REST_GENE_PHYS too): untouched
    later = OLD_CHOC.replace("REST_BASE_PHYS", "REST_GENE_PHYS")
    out, _ = upgrade_text(later, "c.comm", options=DialectOptions(era="2010-01-01"))
    assert out.count("AMOR_TAN") == 1
    # a modern deck without any dated construct: untouched
    modern = ("T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', MATR_MASS=M,\n"
              "               CHOC=_F(NOEUD_1='N1', RIGI_TAN=1.E6))\n")
    assert upgrade_text(modern, "c.comm") == (modern, [])
    # unless the user says it is old
    out, _ = upgrade_text(modern, "c.comm", options=DialectOptions(era=era_date("9.3")))
    assert "RIGI_TAN=1.E6, AMOR_TAN=0.)" in out


def test_stockage_diag_for_an_old_nume_ddl_gene():
    text = ("NUMG = NUME_DDL_GENE(BASE=MODES)\n"
            "NUMS = NUME_DDL_GENE(BASE=MODES, STOCKAGE='PLEIN')\n"
            "P = REST_BASE_PHYS(RESU_GENE=T, NOM_CHAM='DEPL')\n")
    out, _ = upgrade_text(text, "n.comm")
    assert "NUME_DDL_GENE(BASE=MODES, STOCKAGE='DIAG')" in out
    assert "STOCKAGE='PLEIN')" in out
    assert upgrade_text(text.split("P =")[0], "n.comm")[0] == text.split("P =")[0]


def test_macro_proj_base_storage_follows_the_era():
    text = ("MACRO_PROJ_BASE(BASE=MODES, MATR_ASSE_GENE=_F(MATRICE=CO('MG'), MATR_ASSE=M))\n")
    assert "STOCKAGE='DIAG'" in upgrade_text(text, "m.comm")[0]  # 2002 → 2012: mostly DIAG
    late = text + "T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', MATR_MASS=MG)\n"
    assert "STOCKAGE='PLEIN'" in upgrade_text(late, "m.comm")[0]  # DYNA_VIBRA: ≥ 2011-08


def test_lookup_precision_for_a_deck_older_than_october_2008():
    text = ("T = DYNA_TRAN_MODAL(MASS_GENE=M, ETAT_INIT=_F(RESU_GENE=T0, INST_INIT=0.5))\n"
            "IMPR_RESU(RESU=(_F(RESULTAT=R, INST=0.5), _F(RESULTAT=R, INST=0.5, "
            "PRECISION=1.E-2)))\n"
            "P = REST_BASE_PHYS(RESU_GENE=T, NOM_CHAM='DEPL')\n")
    out, _ = upgrade_text(text, "p.comm")
    assert "ETAT_INIT=_F(RESULTAT=T0, INST_INIT=0.5, PRECISION=1.E-3)" in out
    assert "_F(RESULTAT=R, INST=0.5, PRECISION=1.E-3)" in out
    assert out.count("PRECISION=1.E-2") == 1
    out, _ = upgrade_text(text, "p.comm", options=DialectOptions(era="2009-01-01"))
    assert "PRECISION=1.E-3" not in out


def test_vect_asse_of_2011_becomes_vect_asse_gene_but_not_a_physical_load():
    text = ("FG = PROJ_VECT_BASE(BASE=MODES, VECT_ASSE=F_AS)\n"
            "F_AS = ASSE_VECTEUR(VECT_ELEM=F_EL, NUME_DDL=NUM)\n"
            "T = DYNA_TRAN_MODAL(MATR_MASS=M, EXCIT=_F(VECT_ASSE=FG, COEF_MULT=1.))\n"
            "U = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN',\n"
            "               EXCIT=(_F(VECT_ASSE=FG), _F(VECT_ASSE=F_AS)))\n"
            "V = DYNA_VIBRA(BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN', EXCIT=_F(VECT_ASSE=F_AS))\n")
    out, _ = upgrade_text(text, "v.comm")
    assert "EXCIT=_F(VECT_ASSE_GENE=FG, COEF_MULT=1.)" in out
    assert "EXCIT=(_F(VECT_ASSE_GENE=FG), _F(VECT_ASSE=F_AS))" in out
    assert out.endswith("EXCIT=_F(VECT_ASSE=F_AS))\n")


# ----------------------------------------------------------------------------- reports


def test_check_json_lists_every_rule_with_its_places_and_the_era(capsys):
    status = main(["check", "--json", str(DECKS / "sdnd111_2008.comm")])
    record = json.loads(capsys.readouterr().out.splitlines()[0])
    assert status == 0 and record["ok"]
    reading = record["reading"]
    assert reading["python"] == 2 and reading["era_given"] is None
    rules = {r["rule"]: r["places"] for r in reading["rules"]}
    assert {"py2-print", "py2-division", "dtm-schema", "test-resu-vale"} <= set(rules)
    assert len(rules["py2-print"]) == 2 and rules["py2-print"][0].endswith(
        "sdnd111_2008.comm:44:1")
    assert len(rules["py2-division"]) == 2
    assert reading["era"] is not None and "macro-proj-base" in reading["era"]["message"]


def test_era_and_python_options(capsys, tmp_path):
    assert main(["check", "--era", "yesterday", str(DECKS / "sdnd111a.comm")]) == 2
    assert "E-CLI" in capsys.readouterr().err
    assert main(["check", "--python", "3", str(DECKS / "sdnd111_2011.comm")]) == 2
    assert "E-PY2" in capsys.readouterr().err
    deck = tmp_path / "choc.comm"
    deck.write_text("T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', MATR_MASS=M,\n"
                    "               CHOC=_F(NOEUD_1='N1', RIGI_TAN=1.E6))\n", encoding="utf-8")
    assert main(["upgrade", "--era", "2008", str(deck)]) == 0
    assert "AMOR_TAN=0." in capsys.readouterr().out


def test_mode_stat_inside_excit_moves_back_to_the_top_level():
    text = ("T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', MATR_MASS=M,\n"
            "               EXCIT=(_F(VECT_ASSE_GENE=F, MODE_STAT=S, MODE_CORR=C),\n"
            "                      _F(VECT_ASSE_GENE=G, MODE_STAT=S)))\n")
    out, notes = upgrade_text(text, "m.comm")
    assert out == ("T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', MATR_MASS=M,\n"
                   "               EXCIT=(_F(VECT_ASSE_GENE=F),\n"
                   "                      _F(VECT_ASSE_GENE=G)),\n"
                   "               MODE_STAT=S, MODE_CORR=C)\n")
    assert [n.code for n in notes] == ["I-DIALECT"]
    different = text.replace("_F(VECT_ASSE_GENE=G, MODE_STAT=S)", "_F(VECT_ASSE_GENE=G, "
                             "MODE_STAT=S2)")
    out, notes = upgrade_text(different, "m.comm")
    loss = [n for n in notes if n.code == "E-DIALECT-LOSS"]
    assert out == different and len(loss) == 1 and loss[0].path == "MODE_STAT"


def test_old_field_names_become_the_short_ones():
    text = ("P = REST_BASE_PHYS(RESU_GENE=T, NOM_CHAM=('DEPL', \"EFGE_ELNO_DEPL\"))\n"
            "TEST_RESU(RESU=_F(RESULTAT=P, NOM_CHAM='SIEF_ELNO_ELGA', VALE=1.))\n")
    out, _ = upgrade_text(text, "f.comm")
    assert "NOM_CHAM=('DEPL', \"EFGE_ELNO\")" in out and "NOM_CHAM='SIEF_ELNO'" in out


def test_the_terminal_report_says_how_the_deck_was_read():
    from ressort.cli.report import format_reading, reading_summary
    from ressort.interpreter.pipeline import check_deck

    checked = check_deck(DECKS / "sdnd111_2008.comm")
    text = format_reading(reading_summary(checked.diagnostics))
    assert "rewrite rule(s) applied" in text
    assert "py2-print" in text and "sdnd111_2008.comm:44:1" in text
    assert "dated: " in text
    assert "1 leniency(ies)" in text and "W-PY2-DIVISION" in text  # its 1/2, kept as 0
    assert format_reading(reading_summary(check_deck(DECKS / "sdnd111a.comm").diagnostics)) == ""
