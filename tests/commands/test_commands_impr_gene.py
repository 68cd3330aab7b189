"""IMPR_GENE prints a generalized vector in the reference's layout; TEST_FICHIER counts
it: a printed-file test whose count and sum are worked out by hand here."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

from ressort.commands.files import file_numbers
from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"


def test_a_generalized_vector_is_printed_and_counted(tmp_path: Path) -> None:
    # chain_2dof: unit force FX on the tip N2; modes normalised to a unit largest
    # component: mode 1 = (1/phi, 1), mode 2 = (1, -1/phi). FGEN = (1, -1/phi). Each line:
    # its number, the value, the basis name (MODES: no digit), PROPRE, the frequency.
    golden = (1. + math.sqrt(5.)) / 2.
    freqs = [math.sqrt((3. - s * math.sqrt(5.)) / 2. * 1000.) / (2. * math.pi)
             for s in (1., -1.)]
    total = 1 + 2 + (1. - 1. / golden) + sum(freqs)
    text = (DECKS / "chain_2dof.comm").read_text().replace("FIN()", f"""
DEFI_FICHIER(UNITE=38, FICHIER='./REPE_OUT/FGEN.gene')
IMPR_GENE(UNITE=38, GENE=_F(RESU_GENE=FGEN))
DEFI_FICHIER(ACTION='LIBERER', UNITE=38)
TEST_FICHIER(FICHIER='./REPE_OUT/FGEN.gene', NB_VALE=6, VALE_CALC={total!r},
             TOLE_MACHINE=1.E-5)
FIN()""")
    (tmp_path / "case.comm").write_text(text)
    shutil.copy(DECKS / "chain_2dof.mail", tmp_path / "case.mail")
    result = run_deck(tmp_path / "case.comm", {20: tmp_path / "case.mail"},
                      tmp_path / "case.h5")
    problems = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert result.status == "ok", problems or [t for t in result.tests if not t.ok]
    printed = (tmp_path / "REPE_OUT" / "FGEN.gene").read_text()
    assert " 1.00000D+00" in printed and "PROPRE" in printed
    numbers, _ = file_numbers(printed, [])
    # the passes: numbers with an exponent (values, frequencies), then the integers
    printed_values = [1., freqs[0], -1. / golden, freqs[1]]
    assert [float(f"{v:.5E}") for v in printed_values] + [1., 2.] == numbers


def test_a_listed_component_beyond_the_last_prints_nothing(tmp_path: Path) -> None:
    text = (DECKS / "chain_2dof.comm").read_text().replace("FIN()", """
DEFI_FICHIER(UNITE=38, FICHIER='g.txt')
IMPR_GENE(UNITE=38, GENE=_F(RESU_GENE=FGEN, NUME_CMP_GENE=(2, 5), INFO_CMP_GENE='NON'))
DEFI_FICHIER(ACTION='LIBERER', UNITE=38)
TEST_FICHIER(FICHIER='g.txt', NB_VALE=2)
FIN()""")
    (tmp_path / "case.comm").write_text(text)
    shutil.copy(DECKS / "chain_2dof.mail", tmp_path / "case.mail")
    result = run_deck(tmp_path / "case.comm", {20: tmp_path / "case.mail"},
                      tmp_path / "case.h5")
    assert result.status == "ok", [t for t in result.tests if not t.ok] or result.messages


def test_a_transient_prints_the_selected_instant_and_field(tmp_path: Path) -> None:
    # oscillator_step: one mode of unit largest component, so the generalized DEPL at an
    # archived instant is the nodal DX that REST_GENE_PHYS gives (tested by the deck)
    text = (DECKS / "oscillator_step.comm").read_text().replace("FIN()", """
DEFI_FICHIER(UNITE=38, FICHIER='t.gene')
IMPR_GENE(UNITE=38, GENE=_F(RESU_GENE=TNERKU, INST=0.5, NOM_CHAM='DEPL',
                            INFO_CMP_GENE='NON'))
DEFI_FICHIER(ACTION='LIBERER', UNITE=38)
TEST_FICHIER(FICHIER='t.gene', NB_VALE=4)
FIN()""")
    (tmp_path / "case.comm").write_text(text)
    shutil.copy(DECKS / "oscillator_step.mail", tmp_path / "case.mail")
    result = run_deck(tmp_path / "case.comm", {20: tmp_path / "case.mail"},
                      tmp_path / "case.h5")
    assert result.status == "ok", [t for t in result.tests if not t.ok] or result.messages
    printed = (tmp_path / "t.gene").read_text()
    nodal = next(t.value for t in result.tests if t.extracted.get("RESULTAT") == "PNERKU")
    assert "INSTANT:  5.00000D-01" in printed and "SYMBOLIQUE  DEPL" in printed
    assert f"{nodal:12.5E}".replace("E", "D") in printed
