"""Whole decks through the rules: upgrade text, spans back to the user's text, the pipeline.

- ``upgrade_text`` keeps comments, blank lines and the layout of everything it does not
  rewrite (exact text comparison), and its output is a fixed point;
- a deck may mix eras, the dialect being recognised construct by construct;
- the rewritten tree that the pipeline validates carries spans into the original text,
  so catalog diagnostics point where the user wrote the keyword;
- information-losing constructs stop the deck with E-DIALECT-LOSS;
- ``ressort upgrade`` writes the same text (keeping encoding and line ends) and
  ``--check`` tells old from modern.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort.base.diagnostics import DeckError
from ressort.cli.upgrade import upgrade_command
from ressort.dialects import rewrite, upgrade_text
from ressort.dialects.docs import rule_table
from ressort.interpreter.pipeline import check_deck
from ressort.syntax import ast
from ressort.syntax.parser import parse

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "decks"

MIXED = '''\
# -*- coding: utf-8 -*-
# A deck mixing eras: 2002 values, a 2011 transient, a 2013 transient.

DEBUT()

FREQ = DEFI_VALEUR(R8=3.876)     # Hz
OMEGA = DEFI_VALEUR(R8=EVAL("""2.*PI*FREQ"""))

SINE = FORMULE(REEL="""(REEL:INST) =
    -100.*SIN(OMEGA*INST)""")

# ---- old form (defaults: EULER)
T1 = DYNA_TRAN_MODAL(MASS_GENE=MGEN,   RIGI_GENE=KGEN,   # generalized matrices
                     AMOR_REDUIT=(0.,),
                     EXCIT=_F(VECT_GENE=FGEN,
                              COEF_MULT=1.),
                     INCREMENT=_F(INST_FIN=1., PAS=1.E-5))

# ---- modern form, untouched
T2 = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'),
                     MATR_MASS=MGEN, MATR_RIGI=KGEN,
                     EXCIT=_F(VECT_ASSE_GENE=FGEN, COEF_MULT=1.),
                     INCREMENT=_F(INST_FIN=1., PAS=1.E-5))

TEST_RESU(RESU=(_F(RESULTAT=P, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='NO1', NOM_CMP='DX',
                   VALE=1.E-3),                       # old
                _F(RESULTAT=P, NUME_ORDRE=2, NOM_CHAM='DEPL', NOEUD='NO1', NOM_CMP='DX',
                   VALE_CALC=2.E-3)))                 # modern

FIN()
'''

MIXED_MODERN = '''\
# -*- coding: utf-8 -*-
# A deck mixing eras: 2002 values, a 2011 transient, a 2013 transient.

DEBUT()

FREQ = 3.876     # Hz
OMEGA = 2.*pi*FREQ

SINE = FORMULE(NOM_PARA='INST', VALE='-100.*sin(OMEGA*INST)')

# ---- old form (defaults: EULER)
T1 = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'), MATR_MASS=MGEN,   MATR_RIGI=KGEN,   \
# generalized matrices
                     AMOR_MODAL=_F(AMOR_REDUIT=(0.,)),
                     EXCIT=_F(VECT_ASSE_GENE=FGEN,
                              COEF_MULT=1.),
                     INCREMENT=_F(INST_FIN=1., PAS=1.E-5))

# ---- modern form, untouched
T2 = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'),
                     MATR_MASS=MGEN, MATR_RIGI=KGEN,
                     EXCIT=_F(VECT_ASSE_GENE=FGEN, COEF_MULT=1.),
                     INCREMENT=_F(INST_FIN=1., PAS=1.E-5))

TEST_RESU(RESU=(_F(RESULTAT=P, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='NO1', NOM_CMP='DX',
                   VALE_CALC=1.E-3, TOLE_MACHINE=1.E-3),                       # old
                _F(RESULTAT=P, NUME_ORDRE=2, NOM_CHAM='DEPL', NOEUD='NO1', NOM_CMP='DX',
                   VALE_CALC=2.E-3)))                 # modern

FIN()
'''


def _where(text: str, needle: str, occurrence: int = 1) -> tuple[int, int]:
    """1-based (line, col) of the n-th ``needle`` in ``text``."""
    position = -1
    for _ in range(occurrence):
        position = text.index(needle, position + 1)
    line = text.count("\n", 0, position) + 1
    return line, position - (text.rfind("\n", 0, position) + 1) + 1


# ----------------------------------------------------------------------------- text


def test_upgrade_keeps_untouched_text_and_mixes_eras():
    modern, notes = upgrade_text(MIXED, "mixed.comm")
    assert modern == MIXED_MODERN
    fired = {n.message.split("rule '")[1].split("'")[0] for n in notes}
    assert fired == {"eval-expression", "defi-valeur", "formule-reel", "dtm-schema",
                     "dtm-matrices", "dtm-amor-modal", "dtm-excit", "test-resu-vale"}
    assert all(n.severity == "info" and n.code == "I-DIALECT" for n in notes)
    # the modern T2 call and the modern TEST_RESU occurrence are not mentioned
    assert all(n.span.line not in range(19, 24) for n in notes)


def test_upgrade_output_is_a_fixed_point():
    modern, _ = upgrade_text(MIXED, "mixed.comm")
    again, notes = upgrade_text(modern, "mixed.comm")
    assert again == modern
    assert notes == []


@pytest.mark.parametrize("deck", ["sdnd111a.comm", "mass_spring_1dof.comm", "chain_2dof.comm"])
def test_modern_decks_are_unchanged(deck):
    text = (DECKS / deck).read_text(encoding="utf-8")
    modern, notes = upgrade_text(text, deck)
    assert modern == text
    assert notes == []


@pytest.mark.parametrize("deck", ["sdnd111_2002.comm", "sdnd111_1995.comm"])
def test_old_decks_upgrade_to_a_fixed_point_without_errors(deck):
    text = (DECKS / deck).read_text(encoding="utf-8")
    modern, notes = upgrade_text(text, deck)
    assert modern != text
    assert not any(n.is_error for n in notes)
    assert upgrade_text(modern, deck) == (modern, [])
    # every comment line survives
    comments = [line for line in text.splitlines() if line.lstrip().startswith("#")]
    assert comments == [line for line in modern.splitlines() if line.lstrip().startswith("#")]


def test_rules_needing_a_second_pass():
    # dtm-schema inserts before AMOR_REDUIT, where dtm-amor-modal wants to open its
    # factor: the second proposal waits for the next pass.
    text = "T = DYNA_TRAN_MODAL(AMOR_REDUIT=(0.,), MASS_GENE=M, RIGI_GENE=K)\n"
    modern, notes = upgrade_text(text, "p.comm")
    assert modern == ("T = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'), "
                      "AMOR_MODAL=_F(AMOR_REDUIT=(0.,)), MATR_MASS=M, MATR_RIGI=K)\n")
    assert len(notes) == 3


def test_upgrade_text_reports_syntax_errors():
    with pytest.raises(DeckError) as caught:
        upgrade_text("X = DEFI_VALEUR(R8=1.\n", "broken.comm")
    assert caught.value.diagnostics[0].code.startswith("E-SYNTAX")


def test_strict_mode_refuses_old_syntax():
    module = parse(MIXED, "mixed.comm")
    _, notes = rewrite(module, strict=True)
    assert notes and all(n.code == "E-DIALECT-OLD" and n.is_error for n in notes)
    _, notes = rewrite(parse(MIXED_MODERN, "m.comm"), strict=True)
    assert notes == []


# ----------------------------------------------------------------------------- spans


def _keywords(module: ast.Module, name: str) -> list[ast.Keyword]:
    return [n for n in ast.walk(module) if isinstance(n, ast.Keyword) and n.name == name]


def test_rewritten_tree_points_into_the_original_text():
    module, notes = rewrite(parse(MIXED, "mixed.comm"))
    assert module.source == MIXED
    # a renamed keyword: its name maps to what the user wrote, its value exactly
    matr_mass = _keywords(module, "MATR_MASS")[0]
    assert (matr_mass.name_span.line, matr_mass.name_span.col) == _where(MIXED, "MASS_GENE")
    assert (matr_mass.name_span.end_col - matr_mass.name_span.col) == len("MASS_GENE")
    assert (matr_mass.value.span.line, matr_mass.value.span.col) == _where(MIXED, "MGEN")
    # a keyword moved into a new factor keyword keeps its own position
    amor = _keywords(module, "AMOR_REDUIT")[0]
    assert (amor.span.line, amor.span.col) == _where(MIXED, "AMOR_REDUIT")
    # an inserted keyword (the old default made explicit) points at the command's name
    schema = _keywords(module, "SCHEMA_TEMPS")[0]
    assert (schema.span.line, schema.span.col) == _where(MIXED, "DYNA_TRAN_MODAL")
    # the modern call is untouched: its spans are exact
    second = _keywords(module, "SCHEMA_TEMPS")[1]
    assert (second.span.line, second.span.col) == _where(MIXED, "SCHEMA_TEMPS")
    # a rewritten value (the formula string) spans the old string it came from
    vale = _keywords(module, "VALE")[0]
    assert (vale.value.span.line, vale.value.span.col) == _where(MIXED, '"""(REEL:INST)')
    assert vale.value.span.end_line == 10
    # every span is inside the original text
    lines = MIXED.split("\n")
    for node in ast.walk(module):
        assert 1 <= node.span.line <= node.span.end_line <= len(lines)


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_catalog_diagnostics_point_at_the_users_text(tmp_path):
    text = ("DEBUT()\n"
            "# an old-form call, a type error on a renamed keyword and a typo in CHOC\n"
            "M = DEFI_LIST_REEL(VALE=(1., 2.))\n"
            "T = DYNA_TRAN_MODAL(MASS_GENE=3.5, RIGI_GENE=M,\n"
            "                    AMOR_REDUIT=0.,\n"
            "                    CHOC=_F(NOEU_1='NO1', OBSTACLE=M, NORM_OBST=(0., 0., 1.),\n"
            "                            DIST_ONE=0.4975),\n"
            "                    INCREMENT=_F(INST_FIN=1., PAS=1.E-5))\n"
            "FIN()\n")
    result = check_deck(_write(tmp_path, "typo.comm", text))
    errors = {d.code: d for d in result.diagnostics if d.is_error}
    unknown = errors["E-CATALOG-UNKNOWN-KEYWORD"]
    assert (unknown.span.line, unknown.span.col) == _where(text, "DIST_ONE")
    typed = [d for d in result.diagnostics if d.code == "E-CATALOG-TYPE"]
    assert any((d.span.line, d.span.col) == _where(text, "3.5") for d in typed)
    assert not any(d.code.startswith("E-DIALECT") for d in result.diagnostics)


def test_check_accepts_the_old_decks_with_notes():
    for deck in ("sdnd111_2002.comm", "sdnd111_1995.comm"):
        result = check_deck(DECKS / deck)
        assert result.ok, [d.message for d in result.diagnostics if d.is_error]
        assert any(d.code == "I-DIALECT" for d in result.diagnostics)


def test_information_losing_construct_stops_the_deck(tmp_path):
    text = ("DEBUT()\n"
            "L = DEFI_LIST_ENTI(VALE=(10, 20))\n"
            "T = DYNA_TRAN_MODAL(METHODE='EULER', MASS_GENE=M, RIGI_GENE=K,\n"
            "                    ARCHIVAGE=_F(LIST_ARCH=L),\n"
            "                    INCREMENT=_F(INST_FIN=1., PAS=1.E-5))\n"
            "FIN()\n")
    result = check_deck(_write(tmp_path, "loss.comm", text))
    assert not result.ok
    loss = [d for d in result.diagnostics if d.code == "E-DIALECT-LOSS"]
    assert len(loss) == 1
    assert (loss[0].span.line, loss[0].span.col) == _where(text, "L)")
    assert loss[0].path == "LIST_ARCH" and "PAS_ARCH" in loss[0].hint


# ----------------------------------------------------------------------------- command


def test_upgrade_command_writes_and_checks(tmp_path, capsys):
    old = _write(tmp_path, "old.comm", MIXED)
    out = tmp_path / "new.comm"
    assert upgrade_command(old, out) == 0
    assert out.read_text(encoding="utf-8") == MIXED_MODERN
    assert "I-DIALECT" not in capsys.readouterr().err  # the rules applied: with --verbose
    assert upgrade_command(old, out, verbose=True) == 0
    assert "I-DIALECT" in capsys.readouterr().err
    assert upgrade_command(old, check=True) == 1
    assert upgrade_command(out, check=True) == 0
    assert upgrade_command(old) == 0
    assert capsys.readouterr().out == MIXED_MODERN


def test_upgrade_command_keeps_encoding_and_line_ends(tmp_path):
    text = "# dépôt\r\nX = DEFI_VALEUR(R8=2.)\r\n"
    old = tmp_path / "latin.comm"
    old.write_bytes(text.encode("latin-1"))
    out = tmp_path / "latin_new.comm"
    assert upgrade_command(old, out) == 0
    assert out.read_bytes() == "# dépôt\r\nX = 2.\r\n".encode("latin-1")


def test_upgrade_command_reports_losses(tmp_path, capsys):
    old = _write(tmp_path, "loss.comm", "X = DEFI_VALEUR(C8=('RI', 1., 0.))\n")
    assert upgrade_command(old, tmp_path / "out.comm") == 2
    assert "E-DIALECT-LOSS" in capsys.readouterr().err


def test_docs_hold_the_generated_rule_table():
    docs = (ROOT / "docs" / "dialects.md").read_text(encoding="utf-8")
    assert rule_table() in docs
