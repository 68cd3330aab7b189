"""FLAMBAGE, ANTI_SISM, RELA_EFFO_DEPL / RELA_EFFO_VITE and COULOMB_STAT_DYNA at the
command level: the schemes that refuse them (each with its own code, before anything
runs) and the bad inputs the reference refuses (longtail_nonlinear.md §3.3, §4.2, §5.2)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from ressort import catalog
from ressort.interpreter.pipeline import run_deck
from ressort.syntax.parser import parse

DECKS = Path(__file__).resolve().parents[2] / "decks"
FLAMBAGE = (DECKS / "flambage_stop.comm").read_text()
RELATIONS = (DECKS / "relation_laws.comm").read_text()


def check(text: str) -> list:
    return [d for d in catalog.validate(parse(text, "case.comm")) if d.severity == "error"]


def run(tmp_path: Path, text: str, mesh: str):
    path = tmp_path / "case.comm"
    path.write_text(text)
    shutil.copy(DECKS / f"{mesh}.mail", tmp_path / "case.mail")
    result = run_deck(path, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def test_the_decks_pass_the_static_check() -> None:
    assert check(FLAMBAGE) == [] and check(RELATIONS) == []


@pytest.mark.parametrize("scheme", ["NEWMARK", None])
def test_newmark_refuses_flambage(scheme) -> None:
    schema = f"SCHEMA_TEMPS=_F(SCHEMA='{scheme}')," if scheme else ""
    text = FLAMBAGE.replace("SCHEMA_TEMPS=_F(SCHEMA='EULER'),", schema, 1)
    (error,) = check(text)
    assert error.code == "E-SCHEME-FLAMBAGE" and "EULER" in error.hint
    assert error.path.endswith("/ FLAMBAGE")


@pytest.mark.parametrize("keyword", ["RELA_EFFO_VITE", "RELA_EFFO_DEPL"])
def test_newmark_refuses_the_relations(keyword) -> None:
    text = RELATIONS.replace("SCHEMA_TEMPS=_F(SCHEMA='DEVOGE')",
                             "SCHEMA_TEMPS=_F(SCHEMA='NEWMARK')")
    text = text.replace("SCHEMA_TEMPS=_F(SCHEMA='RUNGE_KUTTA_54', TOLERANCE=1.E-8)",
                        "SCHEMA_TEMPS=_F(SCHEMA='NEWMARK')")
    codes = [(e.code, e.path.rsplit("/ ", 1)[-1]) for e in check(text)]
    assert ("E-SCHEME-RELA-EFFO", keyword) in codes


def test_newmark_refuses_anti_sism() -> None:
    device = ("ANTI_SISM=_F(NOEUD_1='N1', NOEUD_2='N2', RIGI_K1=1., SEUIL_FX=1.),")
    text = FLAMBAGE.replace("SCHEMA_TEMPS=_F(SCHEMA='EULER'),",
                            "SCHEMA_TEMPS=_F(SCHEMA='NEWMARK')," + device, 1)
    assert "E-SCHEME-ANTI-SISM" in [e.code for e in check(text)]


@pytest.mark.parametrize("change, code", [
    ("RIGI_NOR_POST_FL=0.)", "E-DYNA-FLAMBAGE-RIGI"),
    ("RIGI_NOR_POST_FL=1.)", "E-DYNA-FLAMBAGE-CRUSH"),
])
def test_bad_buckling_data_are_refused(tmp_path, change, code) -> None:
    text = FLAMBAGE.replace("RIGI_NOR_POST_FL=k_p)", change)
    errors = run(tmp_path, text, "flambage_stop")
    assert [e.code for e in errors] == [code]
    assert "FLAMBAGE" in errors[0].path


def test_a_relation_needs_its_component(tmp_path) -> None:
    text = RELATIONS.replace("RELA_EFFO_VITE=_F(NOEUD='N1', NOM_CMP='DX', RELATION=DASHPOT),",
                             "RELA_EFFO_VITE=_F(NOEUD='N1', RELATION=DASHPOT),", 1)
    errors = run(tmp_path, text, "relation_laws")
    assert [e.code for e in errors] == ["E-DYNA-RELATION-CMP"]


def test_a_relation_formula_takes_the_component_name(tmp_path) -> None:
    text = RELATIONS.replace("DASHPOT = FORMULE(NOM_PARA='DX', VALE='-c*DX')",
                             "DASHPOT = FORMULE(NOM_PARA='V', VALE='-c*V')")
    errors = run(tmp_path, text, "relation_laws")
    assert [e.code for e in errors] == ["E-DYNA-RELATION"] and "NOM_PARA='DX'" in errors[0].hint


def test_a_def_the_time_loop_cannot_run_is_refused_at_its_line(tmp_path) -> None:
    """The play law of decks/relation_laws with a loop in it: refused before the run,
    the message naming the def and the loop's line, the diagnostic at the RELATION."""
    text = RELATIONS.replace("    sign = X / abs(X)\n",
                             "    sign = X / abs(X)\n    for i in range(2):\n        X = X\n", 1)
    assert "for i in range(2)" in text
    def_line = text.splitlines().index("def play_law(X):") + 1
    errors = run(tmp_path, text, "relation_laws")
    assert [e.code for e in errors] == ["E-DYNA-RELATION"]
    (error,) = errors
    assert f"def play_law (line {def_line}), line {def_line + 4}: a 'for' loop" in error.message
    assert error.path.endswith("RELA_EFFO_DEPL[1] / RELATION") and "if/elif/else" in error.hint


def test_a_relation_on_a_missing_dof(tmp_path) -> None:
    text = RELATIONS.replace("RELA_EFFO_VITE=_F(NOEUD='N1', NOM_CMP='DX', RELATION=DASHPOT),",
                             "RELA_EFFO_VITE=_F(NOEUD='N1', NOM_CMP='DRZ', RELATION=DASHPOT),", 1)
    errors = run(tmp_path, text, "relation_laws")
    assert [e.code for e in errors] in (["E-DYNA-RELATION-DOF"], ["E-DYNA-RELATION"])


def test_rotor_fiss_is_euler_only_and_alone() -> None:
    crack = ("ROTOR_FISS=_F(NOEUD_D='N1', NOEUD_G='N1', K_PHI=SPRING, DK_DPHI=SPRING),")
    text = RELATIONS.replace("SCHEMA_TEMPS=_F(SCHEMA='DEVOGE'),",
                             "SCHEMA_TEMPS=_F(SCHEMA='DEVOGE')," + crack, 1)
    assert [e.code for e in check(text)] == ["E-SCHEME-ROTOR-FISS"]
    text = FLAMBAGE.replace("SCHEMA_TEMPS=_F(SCHEMA='EULER'),",
                            "SCHEMA_TEMPS=_F(SCHEMA='EULER'), ROTOR_FISS=_F(NOEUD_D='N1', "
                            "NOEUD_G='N1', K_PHI=PLANE, DK_DPHI=PLANE),", 1)
    assert "E-DYNA-ROTOR-LINKS" in [e.code for e in check(text)]


def test_a_choc_on_the_nodes_of_a_flambage_yields_to_it() -> None:
    from support.context import context

    from ressort.commands.links import yield_to_flambage
    from ressort.numerics.problem import Choc

    def link(law: str, nodes) -> Choc:
        return Choc(obstacle="PLAN_Y", phi1=np.zeros((3, 1)), frame=np.eye(3),
                    x1=np.zeros(3), rigi_nor=5.0, rigi_tan=2.0, law=law, nodes=nodes,
                    name=law)

    ctx = context("deck.comm", command="DYNA_VIBRA")
    done = yield_to_flambage([link("CHOC", (3, 3)), link("CHOC", (4, None)),
                              link("FLAMBAGE", (3, None))], ctx)
    assert [(c.rigi_nor, c.rigi_tan) for c in done] == [(0.0, 0.0), (5.0, 2.0), (5.0, 2.0)]
    assert [d.code for d in ctx.messages] == ["W-DYNA-CHOC-FLAMBAGE"]


def _modern_relation(tmp_path: Path, where: str) -> list:
    """relation_laws.comm with its dashpot written as a 2016 COMPORTEMENT on ``where``
    (NOEUD='N1' or GROUP_NO='...' on a mesh whose group GN holds N1)."""
    head, _, tail = RELATIONS.partition("DEVOGE = DYNA_VIBRA(")
    runs = "DEVOGE = DYNA_VIBRA(" + tail
    # a modern deck runs the 2015 driver: keep the two EULER (DIFF_CENTRE) runs only
    text = (head + "X_MODAL = RECU_FONCTION(RESU_GENE=MODAL, NOM_CHAM='DEPL', NUME_CMP_GENE=1)\n"
            "X_VISC = RECU_FONCTION(RESU_GENE=VISCOUS, NOM_CHAM='DEPL', NUME_CMP_GENE=1)\n"
            + runs[runs.index("TEST_FONCTION"):runs.index("    _F(FONCTION=X_DEVO")]
            + "))\nFIN()\n")
    text = text.replace(
        "RELA_EFFO_VITE=_F(NOEUD='N1', NOM_CMP='DX', RELATION=DASHPOT),",
        f"COMPORTEMENT=_F(RELATION='RELA_EFFO_VITE', {where}, NOM_CMP='DX', FONCTION=DASHPOT),",
        1).replace("SCHEMA='EULER'", "SCHEMA='DIFF_CENTRE'")
    path = tmp_path / "case.comm"
    path.write_text(text)
    mesh = (DECKS / "relation_laws.mail").read_text().replace(
        "FIN\n", "GROUP_NO\nGN N1\nFINSF\nFIN\n")
    (tmp_path / "case.mail").write_text(mesh)
    result = run_deck(path, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    return result


def test_a_modern_relation_on_a_node_group_is_the_2013_one(tmp_path) -> None:
    # the deck's TEST_FONCTION holds the dashpot run to the AMOR_MODAL run (1e-12): the
    # COMPORTEMENT form on a group of N1 must give that run
    result = _modern_relation(tmp_path, "GROUP_NO='GN'")
    assert [d for d in result.check.diagnostics + result.messages if d.is_error] == []
    assert result.status == "ok" and len(result.tests) == 4  # 2 tests: calc and refe


def test_a_modern_relation_on_an_unknown_group_is_refused(tmp_path) -> None:
    result = _modern_relation(tmp_path, "GROUP_NO='GX'")
    errors = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert [e.code for e in errors] == ["E-MESH-UNKNOWN-GROUP"] and "GX" in errors[0].message


def test_unidirectionnel_belongs_to_a_friction() -> None:
    # the catalog offers UNIDIRECTIONNEL under FROTTEMENT COULOMB / COULOMB_STAT_DYNA only
    deck = ("T = DYNA_VIBRA(BASE_CALCUL='GENE', TYPE_CALCUL='TRAN', MATR_MASS=M, MATR_RIGI=K,"
            " INCREMENT=_F(PAS=1.E-4, INST_FIN=1.), CHOC=_F(NOEUD_1='N1', OBSTACLE=O, "
            "NORM_OBST=(0., 1., 0.), RIGI_NOR=1.E4, {friction}UNIDIRECTIONNEL='OUI'))\n")
    assert "E-CATALOG-UNKNOWN-KEYWORD" in [e.code for e in check(deck.format(friction=""))]
    assert [e.code for e in check(deck.format(
        friction="FROTTEMENT='COULOMB', COULOMB=0.1, "))
        if e.code.startswith("E-CATALOG-UNKNOWN")] == []
