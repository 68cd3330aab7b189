"""Every case in decks/ runs end to end and all its TEST_RESU comparisons are OK."""

from __future__ import annotations

from pathlib import Path

import h5py
import pytest
from support.decks import DECKS, copied_case

from ressort.formats.export import read_export
from ressort.interpreter.pipeline import run_deck

EXPORTS = sorted(DECKS.glob("*.export"))

# Comparisons each case must make: a deck that silently skipped a TEST_RESU would fail.
EXPECTED_COMPARISONS = {
    "sdnd111a": 18,
    "sdnd111_2002": None,
    "sdnd111_1995": None,
    "sdnd111_2008": 27,
    "sdnd111_2011": 27,
    "sdnd111_2012": 27,
    "sdnd111_2020": 18,
    "mass_spring_1dof": 8,
    "chain_2dof": 18,
    "damped_modes": 12,  # (cases of the rotors and damping work, apart from the others')
    "rotor_spin_up": 12,
    "choc_bounce": 8,
    "two_masses_choc": 10,
    "free_vibration_film": 8,
    "oscillator_step": 48,
    "oscillator_harmonic": 36,
    "sdnd111_adapt": 26,
    "impact_schemes": 16,
    "two_masses_film": 42,
    "friction_slide": 32,
    "beam_euler_cantilever": 18,
    "beam_timoshenko_pinned": 16,
    "beam_choc_stop": 13,
    "beam_med_tube": 9,
    "periodic_bounce": 20,
    "history_functions": 59,
    "steady_sliding": 14,
    "session_numpy": 6,  # all in its second command file: a skipped .com1 fails here
    "restitution_part": 55,
    "flambage_stop": 8,
    "relation_laws": 12,
    "ritz_modal_damping": 8,
    "friction_stat_dyna": 6,
    "anti_sism_device": 6,
    "cracked_rotor": 6,
    "seismic_oscillator": 34,
    "seismic_two_supports": 12,
    "substructured_chain": 31,
    "ritz_static_shapes": 14,
    "beam_phys_newmark": 8,
}


def run_case(export: Path, out: Path):
    case = read_export(copied_case(export, out / "case"))
    return run_deck(case.comm_files, case.units, out / (export.stem + ".h5"))


@pytest.mark.parametrize("export", EXPORTS, ids=[e.stem for e in EXPORTS])
def test_case_runs_and_every_test_is_ok(export: Path, tmp_path: Path) -> None:
    result = run_case(export, tmp_path)
    problems = [d for d in result.check.diagnostics + result.messages if d.is_error]
    assert result.status == "ok", problems or [t for t in result.tests if not t.ok]
    assert result.tests and all(t.ok for t in result.tests)
    expected = EXPECTED_COMPARISONS.get(export.stem)
    if expected is not None:
        assert len(result.tests) == expected
    with h5py.File(result.results_path, "r") as results:
        assert results.attrs["status"] == "ok"
        assert len(results["tests/verdict"]) == len(result.tests)


def test_every_case_is_listed() -> None:
    assert {e.stem for e in EXPORTS} == set(EXPECTED_COMPARISONS)


def test_seed_reproduces_the_reference_printed_values(tmp_path: Path) -> None:
    """The acceptance of the seed: 8 VALE_CALC and 8 VALE_REFE comparisons on the transients."""
    result = run_case(DECKS / "sdnd111a.export", tmp_path)
    transient = [t for t in result.tests if t.extracted.get("NOM_CHAM") == "DEPL"
                 and "INST" in t.extracted]
    assert len(transient) == 16
    assert sum(t.reference == "NON_REGRESSION" for t in transient) == 8
    assert sum(t.reference == "SOURCE_EXTERNE" for t in transient) == 8
    for test in transient:
        if test.reference == "NON_REGRESSION" and test.tolerance == 1e-6:
            assert test.error <= 1e-6  # the 9-digit printed values at the default tolerance
    assert all(t.ok for t in transient)


def test_bounce_penetration_and_energy_from_the_results_file(tmp_path: Path) -> None:
    """choc_bounce: largest penetration v0·√(m/K) = 1 mm; kinetic energy restored after."""
    result = run_case(DECKS / "choc_bounce.export", tmp_path)
    with h5py.File(result.results_path, "r") as results:
        transient = results["concepts/TRAN"]
        rows = int(transient.attrs["rows"])
        distance = transient["choc/DISTANCE"][:rows, 0]
        force = transient["choc/FORCE_NORMALE"][:rows, 0]
        velocity = transient["VITE"][:rows, 0]
    assert -distance.min() == pytest.approx(1.0e-3, rel=1e-4)
    assert force.max() == pytest.approx(1.0e6 * 1.0e-3, rel=1e-4)  # RIGI_NOR × penetration
    assert abs(velocity[-1]) == pytest.approx(abs(velocity[0]), rel=1e-6)  # no damping
