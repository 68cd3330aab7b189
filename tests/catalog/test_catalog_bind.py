"""ressort.catalog.bind: run-time checks, defaults and conversions of one command call."""

from __future__ import annotations

import numpy as np
import pytest

from ressort import catalog
from ressort.base.concepts import Obstacle, RealList
from ressort.base.diagnostics import DeckError, Span
from ressort.catalog import Output

SPAN = Span("deck.comm", 12, 1, 12, 10)


def concept(type_name: str, name: str = "X"):
    """A stand-in concept: only ``type_name`` (class attribute) and ``name`` matter here."""
    cls = type(f"Fake_{type_name}", (), {"type_name": type_name})
    obj = cls()
    obj.name = name
    return obj


def errors(command: str, **keywords) -> list:
    with pytest.raises(DeckError) as caught:
        catalog.bind(command, keywords, span=SPAN)
    return caught.value.diagnostics


def codes(command: str, **keywords) -> list[tuple[str, str]]:
    return [(d.code, d.path) for d in errors(command, **keywords)]


def transient(**extra) -> dict:
    keywords = dict(SCHEMA_TEMPS={"SCHEMA": "EULER"},
                    MATR_MASS=concept("matr_asse_gene_r", "MG"),
                    MATR_RIGI=concept("matr_asse_gene_r", "KG"),
                    INCREMENT={"PAS": 1.0e-5, "INST_FIN": 2})
    keywords.update(extra)
    return keywords


def choc(**extra) -> dict:
    occurrence = dict(NOEUD_1="NO1", NOEUD_2="NO2", OBSTACLE=concept("table_fonction"),
                      NORM_OBST=(0, 0, 1), DIST_1=0.4975, DIST_2=0.4975, RIGI_NOR=2.0e10)
    occurrence.update(extra)
    return occurrence


# ----------------------------------------------------------------------------- defaults


def test_defaults_are_filled_and_absent_optional_keywords_stay_absent():
    bound = catalog.bind("DEFI_FONCTION", {"NOM_PARA": "INST", "VALE": (0, 1, 1, 2)})
    assert bound["INTERPOL"] == ("LIN",)  # max=2: always a tuple
    assert bound["PROL_DROITE"] == "EXCLU" and bound["PROL_GAUCHE"] == "EXCLU"
    assert bound["NOM_RESU"] == "TOUTRESU" and bound["VERIF"] == "CROISSANT"
    assert bound["INFO"] == 1
    assert "TITRE" not in bound and "ABSCISSE" not in bound


def test_default_occurrence_of_a_factor_and_nested_defaults():
    bound = catalog.bind("DYNA_TRAN_MODAL", transient(CHOC=choc(LAME_FLUIDE="OUI",
                                                                  ALPHA=-0.08325)))
    assert bound["PARA_LAME_FLUI"] == [{"NMAX_ITER": 20, "RESI_RELA": 1.0e-3, "LAMBDA": 10.0}]
    assert bound["SCHEMA_TEMPS"] == [{"SCHEMA": "EULER"}]
    increment = bound["INCREMENT"][0]
    assert increment["VERI_PAS"] == "OUI" and increment["INST_FIN"] == 2.0
    shock = bound["CHOC"][0]
    assert (shock["ALPHA"], shock["BETA"], shock["CHI"], shock["DELTA"]) == (-0.08325, 0, 0, 0)
    assert shock["JEU"] == 1.0 and shock["AMOR_NOR"] == 0.0 and shock["FROTTEMENT"] == "NON"
    assert "COULOMB" not in shock  # its block (FROTTEMENT='COULOMB') is not active
    assert bound["ETAT_INIT"] == [] and bound["EXCIT"] == []  # absent factors: empty lists


def test_block_defaults_follow_the_active_branch():
    relative = catalog.bind("REST_GENE_PHYS", {"RESU_GENE": concept("tran_gene"),
                                               "NOM_CHAM": "DEPL", "INST": 0.1})
    assert relative["CRITERE"] == "RELATIF" and relative["PRECISION"] == 1.0e-6
    assert relative["INTERPOL"] == "NON" and relative["NOM_CHAM"] == ("DEPL",)


# ----------------------------------------------------------------------------- conversions


def test_integers_become_floats_and_scalars_become_one_tuples():
    bound = catalog.bind("DEFI_LIST_REEL", {"VALE": [0, 1, 2.5]})
    assert bound["VALE"] == (0.0, 1.0, 2.5) and all(type(v) is float for v in bound["VALE"])
    single = catalog.bind("DEFI_LIST_REEL", {"VALE": 3})
    assert single["VALE"] == (3.0,)
    formula = catalog.bind("FORMULE", {"NOM_PARA": "INST", "VALE": "sin(INST)"})
    assert formula["NOM_PARA"] == ("INST",) and formula["VALE"] == "sin(INST)"
    numpy_values = catalog.bind("DEFI_LIST_REEL", {"VALE": np.array([0.0, 0.5])})
    assert numpy_values["VALE"] == (0.0, 0.5)


def test_one_item_sequence_for_a_single_value_keyword_is_unwrapped():
    bound = catalog.bind("DYNA_TRAN_MODAL", transient(CHOC=choc(DIST_1=(0.25,))))
    assert bound["CHOC"][0]["DIST_1"] == 0.25
    assert bound["CHOC"][0]["NORM_OBST"] == (0.0, 0.0, 1.0)


def test_factor_keyword_forms_dict_tuple_and_list():
    one = catalog.bind("DEFI_LIST_REEL", {"DEBUT": 0, "INTERVALLE": {"JUSQU_A": 1, "NOMBRE": 4}})
    assert one["INTERVALLE"] == [{"JUSQU_A": 1.0, "NOMBRE": 4}]
    two = catalog.bind("DEFI_LIST_REEL", {"DEBUT": 0, "INTERVALLE": (
        {"JUSQU_A": 1, "PAS": 0.5}, {"JUSQU_A": 2, "NOMBRE": 1})})
    assert [occ["JUSQU_A"] for occ in two["INTERVALLE"]] == [1.0, 2.0]
    listed = catalog.bind("DEFI_LIST_REEL", {"DEBUT": 0, "INTERVALLE": [{"JUSQU_A": 1,
                                                                          "PAS": 0.5}]})
    assert listed["INTERVALLE"][0]["PAS"] == 0.5


def test_none_means_absent():
    bound = catalog.bind("DEFI_FONCTION", {"NOM_PARA": "X", "VALE": (0, 0, 1, 1),
                                           "PROL_DROITE": None, "TITRE": None})
    assert bound["PROL_DROITE"] == "EXCLU" and "TITRE" not in bound


def test_concepts_are_checked_by_type_name_including_real_concepts():
    table = Obstacle(kind="BI_PLAN_Z")
    bound = catalog.bind("DYNA_TRAN_MODAL", transient(CHOC=choc(OBSTACLE=table)))
    assert bound["CHOC"][0]["OBSTACLE"] is table
    # CALC_FONC_INTERP accepts a formula or a function for FONCTION
    values = RealList(values=np.linspace(0.0, 1.0, 3))
    for kind in ("formule", "fonction"):
        bound = catalog.bind("CALC_FONC_INTERP", {"FONCTION": concept(kind), "LIST_PARA": values})
        assert bound["LIST_PARA"] is values


def test_wrong_concept_type_names_the_concept():
    found = errors("DYNA_TRAN_MODAL", **transient(MATR_MASS=concept("mode_meca", "MODES")))
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-CONCEPT-TYPE", "DYNA_TRAN_MODAL / MATR_MASS")]
    assert "MODES is a mode_meca" in found[0].message
    assert "matr_asse_gene_r" in found[0].hint
    assert found[0].span == SPAN


def test_wrong_scalar_types():
    assert codes("DEFI_LIST_REEL", VALE=("a", 1)) == [("E-CATALOG-TYPE", "DEFI_LIST_REEL / VALE")]
    assert codes("LIRE_MAILLAGE", UNITE=20.5) == [("E-CATALOG-TYPE", "LIRE_MAILLAGE / UNITE")]
    assert codes("LIRE_MAILLAGE", UNITE=True) == [("E-CATALOG-TYPE", "LIRE_MAILLAGE / UNITE")]
    # a plain value where a factor keyword expects _F(...)
    assert codes("DEFI_LIST_REEL", DEBUT=0, INTERVALLE=3.0)[0] == (
        "E-CATALOG-TYPE", "DEFI_LIST_REEL / INTERVALLE")


# ----------------------------------------------------------------------------- outputs


def test_co_outputs_are_accepted_where_declared():
    k, n = Output("K"), Output("NUM")
    bound = catalog.bind("ASSEMBLAGE", {
        "MODELE": concept("modele"), "NUME_DDL": n,
        "MATR_ASSE": {"MATRICE": k, "OPTION": "RIGI_MECA"}})
    assert bound["NUME_DDL"] is n and bound["MATR_ASSE"][0]["MATRICE"] is k
    assert bound["MATR_ASSE"][0]["MODE_FOURIER"] == 0
    # an existing numbering is accepted too
    existing = concept("nume_ddl", "NUM")
    bound = catalog.bind("ASSEMBLAGE", {"MODELE": concept("modele"), "NUME_DDL": existing,
                                        "MATR_ASSE": {"MATRICE": k, "OPTION": "MASS_MECA"}})
    assert bound["NUME_DDL"] is existing


def test_co_output_where_not_allowed():
    found = errors("NUME_DDL", MATR_RIGI=Output("X"))
    assert [(d.code, d.path) for d in found] == [("E-CATALOG-TYPE", "NUME_DDL / MATR_RIGI")]
    assert "CO" in found[0].message


def test_outputs_and_their_types():
    found = catalog.outputs("ASSEMBLAGE", {
        "NUME_DDL": Output("N"),
        "MATR_ASSE": [{"MATRICE": Output("K"), "OPTION": "RIGI_MECA"},
                      {"MATRICE": Output("KH"), "OPTION": "RIGI_MECA_HYST"}],
        "VECT_ASSE": {"VECTEUR": Output("F"), "OPTION": "CHAR_MECA"}})
    assert found == [("N", "nume_ddl"), ("K", "matr_asse_depl_r"), ("KH", "matr_asse_depl_c"),
                     ("F", "cham_no")]
    found = catalog.outputs("PROJ_BASE", {
        "BASE": concept("mode_meca"), "NUME_DDL_GENE": Output("NG"),
        "MATR_ASSE_GENE": ({"MATRICE": Output("MG")}, {"MATRICE": Output("KG")}),
        "VECT_ASSE_GENE": {"VECTEUR": Output("FG")}})
    assert found == [("NG", "nume_ddl_gene"), ("MG", "matr_asse_gene_r"),
                     ("KG", "matr_asse_gene_r"), ("FG", "vect_asse_gene")]
    assert catalog.outputs("PROJ_BASE", {"BASE": concept("mode_meca"),
                                         "NUME_DDL_GENE": concept("nume_ddl_gene")}) == []


# ----------------------------------------------------------------------------- rules, blocks


def test_rules_each_kind():
    assert codes("DEFI_LIST_REEL", VALE=(1, 2), DEBUT=0, INTERVALLE={"JUSQU_A": 1, "PAS": 1})[
        0] == ("E-CATALOG-RULE", "DEFI_LIST_REEL")  # UN_PARMI(VALE, DEBUT)
    found = errors("DEFI_LIST_REEL", DEBUT=0.0)  # ENSEMBLE(DEBUT, INTERVALLE)
    assert [d.code for d in found] == ["E-CATALOG-RULE"] and "ENSEMBLE" in found[0].hint
    found = errors("DYNA_TRAN_MODAL", **transient(
        CHOC=choc(NOEUD_2=None, GROUP_MA="G", NOEUD_1=None, GROUP_NO_2="N2")))
    assert {d.hint for d in found} == {"rule PRESENT_ABSENT(GROUP_MA, NOEUD_2, GROUP_NO_2)"}
    found = errors("DYNA_TRAN_MODAL", **transient(CHOC=choc(NOEUD_1=None)))  # none of UN_PARMI
    assert [(d.code, d.path) for d in found] == [("E-CATALOG-RULE", "DYNA_TRAN_MODAL / CHOC[1]")]


def test_keyword_of_an_inactive_block_is_refused_with_its_condition():
    found = errors("DYNA_TRAN_MODAL", **transient(CHOC=choc(COULOMB=0.3)))
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-UNKNOWN-KEYWORD", "DYNA_TRAN_MODAL / CHOC[1] / COULOMB")]
    assert found[0].hint == "COULOMB is only allowed when FROTTEMENT == 'COULOMB'"


def test_mandatory_keyword_of_an_active_block():
    found = errors("DYNA_TRAN_MODAL", **transient(CHOC=choc(FROTTEMENT="COULOMB")))
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-MISSING", "DYNA_TRAN_MODAL / CHOC[1] / COULOMB")]
    found = errors("REST_GENE_PHYS", RESU_GENE=concept("tran_gene"), INST=0.1, CRITERE="ABSOLU")
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-MISSING", "REST_GENE_PHYS / PRECISION")]


def test_blocks_on_the_type_of_a_concept():
    bound = catalog.bind("TEST_RESU", {"GENE": {"RESU_GENE": concept("tran_gene"),
                                                "NOM_CHAM": "DEPL", "NUME_CMP_GENE": 1,
                                                "INST": 0.5, "VALE_CALC": 1.0}})
    assert bound["GENE"][0]["NUME_CMP_GENE"] == 1
    found = errors("TEST_RESU", GENE={"RESU_GENE": concept("vect_asse_gene"), "VALE_CALC": 1.0})
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-MISSING", "TEST_RESU / GENE[1] / NUME_CMP_GENE")]


def test_conditions_see_the_parent_level():
    bound = catalog.bind("IMPR_RESU", {"FORMAT": "MED", "RESU": {"RESULTAT": concept(
        "dyna_trans"), "NOM_CHAM": "DEPL", "NOM_CHAM_MED": "U"}})
    assert bound["UNITE"] == 80 and bound["RESU"][0]["INFO_MAILLAGE"] == "NON"
    found = errors("IMPR_RESU", RESU={"RESULTAT": concept("dyna_trans"), "NOM_CHAM_MED": "U"})
    assert [d.code for d in found] == ["E-CATALOG-UNKNOWN-KEYWORD"]  # FORMAT='RESULTAT'


# ----------------------------------------------------------------------------- counts, values


def test_counts_of_values_and_occurrences():
    found = errors("DYNA_TRAN_MODAL", **transient(CHOC=[choc(), choc(NORM_OBST=(0, 1))]))
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-COUNT", "DYNA_TRAN_MODAL / CHOC[2] / NORM_OBST")]
    assert "exactly 3" in found[0].message
    found = errors("DYNA_TRAN_MODAL", **transient(AMOR_MODAL=[{"AMOR_REDUIT": 0.0},
                                                              {"AMOR_REDUIT": 0.1}]))
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-COUNT", "DYNA_TRAN_MODAL / AMOR_MODAL")]
    vale = errors("AFFE_CARA_ELEM", MODELE=concept("modele"),
                  DISCRET={"GROUP_MA": "M", "CARA": "K_T_D_N", "VALE": (1, 2)})
    assert [(d.code, d.path) for d in vale] == [
        ("E-CATALOG-COUNT", "AFFE_CARA_ELEM / DISCRET[1] / VALE")]


def test_value_counts_of_each_discrete_characteristic():
    expected = {"K_T_D_N": 3, "K_TR_D_N": 6, "M_T_D_N": 1, "K_T_N": 6, "M_TR_D_N": 10,
                "K_T_D_L": 3, "M_T_L": 21, "K_TR_L": 78, "M_TR_D_L": 4, "A_TR_N": 21}
    for cara, count in expected.items():
        where = "GROUP_MA"
        bound = catalog.bind("AFFE_CARA_ELEM", {
            "MODELE": concept("modele"),
            "DISCRET": {where: "G", "CARA": cara, "VALE": tuple(range(count))}})
        vale = bound["DISCRET"][0]["VALE"]  # max == 1: a scalar (M_T_D_N, M_T_D_L)
        assert (1 if isinstance(vale, float) else len(vale)) == count
        assert codes("AFFE_CARA_ELEM", MODELE=concept("modele"),
                     DISCRET={where: "G", "CARA": cara, "VALE": tuple(range(count + 1))}) == [
            ("E-CATALOG-COUNT", "AFFE_CARA_ELEM / DISCRET[1] / VALE")]
    # a _L characteristic is for 2-node cells: not on nodes
    found = codes("AFFE_CARA_ELEM", MODELE=concept("modele"),
                  DISCRET={"NOEUD": "N1", "CARA": "K_T_D_L", "VALE": (1, 2, 3)})
    assert ("E-CATALOG-UNKNOWN-KEYWORD", "AFFE_CARA_ELEM / DISCRET[1] / NOEUD") in found


def test_values_not_allowed_and_bounds():
    found = errors("DEFI_OBSTACLE", TYPE="BI_PLAN_ZZ")
    assert [(d.code, d.path) for d in found] == [("E-CATALOG-VALUE", "DEFI_OBSTACLE / TYPE")]
    assert "did you mean 'BI_PLAN_Z'" in found[0].hint
    found = errors("DYNA_TRAN_MODAL", **transient(CHOC=choc(DIST_1=-0.1)))
    assert [(d.code, d.path) for d in found] == [
        ("E-CATALOG-VALUE", "DYNA_TRAN_MODAL / CHOC[1] / DIST_1")]


# ----------------------------------------------------------------------------- not supported


def test_unsupported_values_given_or_by_default():
    for scheme in ("NEWMARK", "DEVOGE", "ADAPT_ORDRE1", "ADAPT_ORDRE2", "RUNGE_KUTTA_54",
                   "RUNGE_KUTTA_32", "EULER"):
        catalog.bind("DYNA_TRAN_MODAL", transient(SCHEMA_TEMPS={"SCHEMA": scheme}), span=SPAN)
    keywords = transient()
    del keywords["SCHEMA_TEMPS"]  # the 2011+ default scheme is NEWMARK: it runs
    bound = catalog.bind("DYNA_TRAN_MODAL", keywords, span=SPAN)
    assert bound["SCHEMA_TEMPS"][0]["SCHEMA"] == "NEWMARK"
    found = errors("DYNA_TRAN_MODAL", **transient(SCHEMA_TEMPS={"SCHEMA": "ITMI"}))
    assert [(d.code, d.path) for d in found][0] == (
        "E-NOT-SUPPORTED", "DYNA_TRAN_MODAL / SCHEMA_TEMPS / SCHEMA")
    assert "ADAPT_ORDRE2" in found[0].hint


def test_unsupported_features_of_the_transient():
    relation = {"NOEUD": "N1", "RELATION": concept("fonction")}
    found = codes("DYNA_TRAN_MODAL", **transient(RELA_EFFO_DEPL=relation,
                                                 FLAMBAGE={"NOEUD_1": "N1",
                                                           "OBSTACLE": concept("table_fonction"),
                                                           "NORM_OBST": (1, 0, 0)}))
    assert sorted(found) == [("E-NOT-SUPPORTED", "DYNA_TRAN_MODAL / FLAMBAGE"),
                             ("E-NOT-SUPPORTED", "DYNA_TRAN_MODAL / RELA_EFFO_DEPL")]


def test_dyna_vibra_branches():
    gene = dict(TYPE_CALCUL="TRAN", BASE_CALCUL="GENE", **transient())
    bound = catalog.bind("DYNA_VIBRA", gene)
    assert bound["MATR_MASS"].name == "MG" and bound["PARA_LAME_FLUI"][0]["LAMBDA"] == 10.0
    found = errors("DYNA_VIBRA", TYPE_CALCUL="HARM", BASE_CALCUL="PHYS",
                   MATR_MASS=concept("matr_asse_depl_r"), FREQ=(1.0, 2.0))
    assert sorted((d.code, d.path) for d in found) == [
        ("E-NOT-SUPPORTED", "DYNA_VIBRA / BASE_CALCUL"),
        ("E-NOT-SUPPORTED", "DYNA_VIBRA / TYPE_CALCUL")]


# ----------------------------------------------------------------------------- all at once


def test_every_problem_of_a_call_is_raised_together():
    found = errors("DYNA_TRAN_MODAL", MATR_MASS=concept("mode_meca", "MODES"), MATR_RIGI="K",
                   SCHEMA_TEMPS={"SCHEMA": "EULER", "BETA": 0.3},
                   INCREMENT={"PAS": 1e-5},
                   CHOC=[choc(), choc(DIST_3=1.0)], TITLE="x")
    assert sorted((d.code, d.path) for d in found) == sorted([
        ("E-CATALOG-CONCEPT-TYPE", "DYNA_TRAN_MODAL / MATR_MASS"),
        ("E-CATALOG-TYPE", "DYNA_TRAN_MODAL / MATR_RIGI"),
        ("E-CATALOG-UNKNOWN-KEYWORD", "DYNA_TRAN_MODAL / SCHEMA_TEMPS / BETA"),
        ("E-CATALOG-MISSING", "DYNA_TRAN_MODAL / INCREMENT[1] / INST_FIN"),
        ("E-CATALOG-UNKNOWN-KEYWORD", "DYNA_TRAN_MODAL / CHOC[2] / DIST_3"),
        ("E-CATALOG-UNKNOWN-KEYWORD", "DYNA_TRAN_MODAL / TITLE")])
    hints = {d.path: d.hint for d in found}
    assert hints["DYNA_TRAN_MODAL / TITLE"] == "did you mean TITRE?"
    assert hints["DYNA_TRAN_MODAL / SCHEMA_TEMPS / BETA"] == \
        "BETA is only allowed when SCHEMA == 'NEWMARK'"


def test_unknown_command():
    with pytest.raises(DeckError) as caught:
        catalog.bind("DYNA_TRAN_MODALE", {}, span=SPAN)
    (found,) = caught.value.diagnostics
    assert found.code == "E-CATALOG-UNKNOWN-COMMAND"
    assert found.hint.startswith("did you mean DYNA_TRAN_MODAL")  # the closest first


def test_test_resu_has_the_modern_form_only():
    result = concept("dyna_trans")
    new = catalog.bind("TEST_RESU", {"RESU": {"RESULTAT": result, "INST": 0.5, "NOM_CHAM": "DEPL",
                                              "NOEUD": "NO1", "NOM_CMP": "DX", "VALE_CALC": 1,
                                              "REFERENCE": "ANALYTIQUE", "VALE_REFE": 1.01}})
    occurrence = new["RESU"][0]
    assert occurrence["TOLE_MACHINE"] == (1.0e-6,) and occurrence["CRITERE"] == ("RELATIF",)
    assert occurrence["PRECISION"] == 1.0e-3 and occurrence["VALE_CALC"] == (1.0,)
    assert occurrence["NOEUD"] == ("NO1",) and occurrence["VALE_ABS"] == "NON"
    # the pre-2012 form (VALE, REFERENCE='NON_REGRESSION') reaches the catalog only
    # rewritten by the dialect rule test-resu-vale; as such it is refused
    old = errors("TEST_RESU", RESU={"RESULTAT": result, "NUME_ORDRE": 2, "NOM_CHAM": "DEPL",
                                    "NOEUD": "NO1", "NOM_CMP": "DX", "VALE": 1.0,
                                    "REFERENCE": "NON_REGRESSION"})
    assert sorted((d.code, d.path) for d in old) == [
        ("E-CATALOG-RULE", "TEST_RESU / RESU[1]"),  # no VALE_CALC
        ("E-CATALOG-RULE", "TEST_RESU / RESU[1]"),  # REFERENCE without VALE_REFE
        ("E-CATALOG-UNKNOWN-KEYWORD", "TEST_RESU / RESU[1] / VALE"),
        ("E-CATALOG-VALUE", "TEST_RESU / RESU[1] / REFERENCE")]
    assert sorted(d.message.split()[2] for d in old if d.code == "E-CATALOG-RULE") == [
        "VALE_CALC,", "VALE_REFE,"]
    mixed = errors("TEST_RESU", RESU={"RESULTAT": result, "NUME_ORDRE": 2, "PARA": "FREQ",
                                      "VALE": 1.0, "VALE_CALC": 1.0})
    assert [(d.code, d.path) for d in mixed] == [
        ("E-CATALOG-UNKNOWN-KEYWORD", "TEST_RESU / RESU[1] / VALE")]
    # REFERENCE of the new form asks for VALE_REFE
    missing = errors("TEST_RESU", RESU={"RESULTAT": result, "NUME_ORDRE": 2, "PARA": "FREQ",
                                        "VALE_CALC": 1.0, "REFERENCE": "ANALYTIQUE"})
    assert [(d.code, d.path) for d in missing] == [("E-CATALOG-RULE", "TEST_RESU / RESU[1]")]


# ----------------------------------------------------------------------------- result types


@pytest.mark.parametrize("command, keywords, expected", [
    ("REST_GENE_PHYS", {"RESU_GENE": concept("tran_gene")}, "dyna_trans"),
    ("CREA_CHAMP", {"TYPE_CHAM": "NOEU_DEPL_R", "OPERATION": "AFFE"}, "cham_no"),
    ("CREA_CHAMP", {"TYPE_CHAM": "ELGA_SIEF_R"}, "cham_elem"),
    ("DYNA_VIBRA", {"TYPE_CALCUL": "TRAN", "BASE_CALCUL": "GENE"}, "tran_gene"),
    ("DYNA_VIBRA", {"TYPE_CALCUL": "HARM", "BASE_CALCUL": "PHYS"}, "dyna_harmo"),
    ("DYNA_TRAN_MODAL", {}, "tran_gene"),
    ("DEFI_OBSTACLE", {"TYPE": "PLAN_Y"}, "table_fonction"),
    ("CALC_FONC_INTERP", {"FONCTION": concept("formule")}, "fonction"),
    ("FORMULE", {"VALE": "INST", "NOM_PARA": "INST"}, "formule"),
    ("MODE_ITER_SIMULT", {"MATR_RIGI": concept("matr_asse_depl_r")}, "mode_meca"),
    ("CALC_MATR_ELEM", {"OPTION": "MASS_MECA"}, "matr_elem_depl_r"),
    ("ASSE_MATRICE", {"MATR_ELEM": concept("matr_elem_depl_r")}, "matr_asse_depl_r"),
    ("ASSE_VECTEUR", {}, "cham_no"),
    ("DEFI_GROUP", {"MAILLAGE": concept("maillage")}, "maillage"),
    ("PROJ_MATR_BASE", {"MATR_ASSE": concept("matr_asse_depl_r")}, "matr_asse_gene_r"),
    ("DEFI_FONCTION", {"VALE": (0, 1)}, "fonction"),
    ("TEST_RESU", {}, None),
    ("PROJ_BASE", {}, None),
    ("NO_SUCH_COMMAND", {}, None),
])
def test_result_type(command, keywords, expected):
    assert catalog.result_type(command, keywords) == expected


def test_result_type_is_robust_to_values_unknown_statically():
    from ressort.catalog.values import UNKNOWN, StaticConcept

    assert catalog.result_type("CREA_CHAMP", {"TYPE_CHAM": UNKNOWN}) is None
    assert catalog.result_type("REST_GENE_PHYS", {"RESU_GENE": StaticConcept(None, "T")}) is None
    assert catalog.result_type("REST_GENE_PHYS",
                               {"RESU_GENE": StaticConcept("tran_gene", "T")}) == "dyna_trans"
    assert catalog.result_type("MODE_ITER_SIMULT", {"MATR_RIGI": 3.0}) is None
