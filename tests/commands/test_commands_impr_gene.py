"""IMPR_GENE prints a generalized vector in the reference's layout; TEST_FICHIER counts
it: a printed-file test whose count and sum are worked out by hand here."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import h5py
import pytest

from ressort.commands.files import file_numbers
from ressort.formats.export import read_export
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


def test_modes_of_a_generalized_model_print_their_parameters_and_structure(tmp_path: Path
                                                                          ) -> None:
    """A mode_gene printed as the reference's irgene/irpara/rsinfo do, counted by hand.

    One order with every parameter and no vector: the order, NUME_MODE, then the twelve
    reals MODE_ITER_SIMULT defines on a generalized numbering (FREQ, AMOR_GENE,
    AMOR_REDUIT, FACT_PARTICI_D*, MASS_EFFE_D* — 0 there: no DX dof —, MASS_GENE,
    OMEGA2, RIGI_GENE) and the 2 of the name OMEGA2: 15 numbers. The structure of the
    result (INFO_GENE) for its five orders: the count 5, the stored-field table (rows 1,
    '...', 5), 16 from 'DE TYPE K16' (NOEUD_CMP), the parameter table (rows 1, '...', 5,
    each with its order, K8 x3, K24 x2, K16 x2) and the 2 of its OMEGA2 column; then
    order 2 with FREQ alone: 23 numbers."""
    case = read_export(DECKS / "substructured_chain.export")
    text = case.comm_files[0].read_text().replace("FIN()", """
DEFI_FICHIER(UNITE=37, FICHIER='./REPE_OUT/MODES.gene')
IMPR_GENE(UNITE=37, GENE=(_F(RESU_GENE=MODES_G, NUME_ORDRE=3, TOUT_CHAM='NON',
                             TOUT_PARA='OUI'),
                          _F(RESU_GENE=MODES_G, NUME_ORDRE=2, TOUT_CHAM='NON',
                             NOM_PARA='FREQ', INFO_GENE='OUI')))
DEFI_FICHIER(ACTION='LIBERER', UNITE=37)
FIN()""")
    comm = tmp_path / "case.comm"
    comm.write_text(text)
    result = run_deck(comm, case.units, tmp_path / "case.h5")
    assert result.status == "ok", [d for d in result.messages if d.is_error]
    with h5py.File(result.results_path, "r") as store:
        modes = store["concepts/MODES_G"]
        f, w2, m, k = (float(modes[name][i]) for name, i in
                       (("FREQ", 2), ("OMEGA2", 2), ("MASS_GENE", 2), ("RIGI_GENE", 2)))
        f2 = float(modes["FREQ"][1])
    omega = [2 * math.sqrt(1000.) * math.sin(j * math.pi / 12) for j in (2, 3)]
    assert (f2, f) == pytest.approx([w / (2 * math.pi) for w in omega], rel=1e-9)
    five_sig = [float(f"{v:.5E}") for v in (f, m, w2, k, f2)]
    first = 3 + 3 + sum(five_sig[:4]) + 2
    tables = 5 + (1 + 5) + 16 + (1 + 104) + (5 + 104) + 2
    second = tables + 2 + five_sig[4]
    printed = (tmp_path / "REPE_OUT" / "MODES.gene").read_text()
    numbers, _ = file_numbers(printed, [])
    assert len(numbers) == 15 + 23
    assert sum(numbers) == pytest.approx(first + second, rel=1e-12)
    assert "STRUCTURE DU CONCEPT MODES_G" in printed and "NORME            SANS_CMP: LAGR" \
        in printed
