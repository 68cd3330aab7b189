"""The seed in the 2002 and 1990s syntaxes gives the modern deck's numbers, bit for bit.

decks/sdnd111_2002.comm and decks/sdnd111_1995.comm describe the same model and runs as
decks/sdnd111a.comm in older syntaxes (each old TEST_RESU occurrence makes one
comparison, so they hold two occurrences where the modern deck has one). Every array
the runs store — modes, generalized matrices and force, both transients with their
choc columns, the restored displacements — must be identical, and every test OK with
the same values. Running the upgraded text of an old deck must give the old deck's
results bit for bit too. Each run integrates 2 × 200 000 steps (compiled kernel: well
under a second).
"""

from __future__ import annotations

from pathlib import Path

import h5py
import numpy as np
import pytest

from ressort.cli import report
from ressort.dialects import upgrade_text
from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"
COMPARED = ("MODES", "MGEN", "KGEN", "FGEN", "TRAN1", "TRAN2", "PHYS1", "PHYS2", "EXCIT")


def _run(deck: Path, mesh: Path, out: Path):
    result = run_deck(deck, {20: mesh}, out / (deck.stem + ".h5"))
    assert result.status == "ok", [m.message for m in result.check.diagnostics + result.messages
                                   if m.is_error]
    return result


def _arrays(path: Path) -> dict[str, np.ndarray]:
    found: dict[str, np.ndarray] = {}
    with h5py.File(path, "r") as store:
        for name in COMPARED:
            group = store["concepts"][name]

            def keep(key: str, item, prefix: str = name) -> None:
                if isinstance(item, h5py.Dataset):
                    found[f"{prefix}/{key}"] = item[()]

            group.visititems(keep)
    return found


def _tested(result) -> list[tuple]:
    return [(t.value, t.expected, t.tolerance, t.criterion, t.ok) for t in result.tests]


@pytest.fixture(scope="module")
def modern(tmp_path_factory):
    out = tmp_path_factory.mktemp("modern")
    result = _run(DECKS / "sdnd111a.comm", DECKS / "sdnd111a.mail", out)
    return result, _arrays(result.results_path)


def _assert_identical(arrays: dict[str, np.ndarray], reference: dict[str, np.ndarray]) -> None:
    assert set(arrays) == set(reference)
    assert any(key.startswith("TRAN1/") and key.endswith("DEPL") for key in arrays)
    for key, value in reference.items():
        assert arrays[key].dtype == value.dtype, key
        assert np.array_equal(arrays[key], value), key


# The rules each old deck must fire: the constructs of its era.
FIRED = {
    "sdnd111_1995": {"affe-cham-no", "choc-noeu", "choc-frottement", "defi-valeur",
                     "eval-expression", "formule-reel", "dtm-schema", "dtm-para-lame-flui",
                     "rest-base-phys", "test-resu-vale"},
    "sdnd111_2002": {"defi-valeur", "eval-expression", "formule-reel", "dtm-schema",
                     "dtm-para-lame-flui", "rest-base-phys", "test-resu-vale",
                     "macro-proj-base"},
    "sdnd111_2008": {"py2-print", "py2-division", "macro-proj-base", "mode-iter-matrices",
                     "dtm-schema", "dtm-matrices", "dtm-amor-modal", "dtm-excit",
                     "dtm-para-lame-flui", "choc-frottement", "rest-base-phys",
                     "test-resu-vale"},
    "sdnd111_2011": {"py2-print", "macro-proj-base", "mode-iter-matrices", "excit-vect-asse",
                     "dtm-para-lame-flui", "test-resu-vale"},
    "sdnd111_2012": {"mode-iter-matrices", "excit-vect-asse", "test-resu-vale"},
}


@pytest.mark.parametrize("deck", sorted(FIRED))
def test_old_deck_gives_the_modern_numbers_bit_for_bit(deck, modern, tmp_path):
    modern_result, modern_arrays = modern
    result = _run(DECKS / f"{deck}.comm", DECKS / f"{deck}.mail", tmp_path)
    _assert_identical(_arrays(result.results_path), modern_arrays)
    assert all(t.ok for t in result.tests)
    # every modern comparison is made by the old deck as well, with the same numbers
    old = _tested(result)
    for comparison in _tested(modern_result):
        assert comparison in old
    # the old deck was really rewritten: its notes name the rules
    fired = {d.message.split("rule '")[1].split("'")[0]
             for d in result.check.diagnostics if d.code == "I-DIALECT"}
    assert FIRED[deck] <= fired, FIRED[deck] - fired
    if deck == "sdnd111_2012":  # the run report lists the leniency it used, located
        record = report.run_to_json(deck, result.status, result.events, result.tests,
                                    result.check.diagnostics + result.messages)
        leniencies = record["reading"]["leniencies"]
        assert [item["code"] for item in leniencies] == ["W-REST-INST-OUTSIDE"]
        assert leniencies[0]["at"].endswith("sdnd111_2012.comm:132:63")
        assert "excit-vect-asse" in {r["rule"] for r in record["reading"]["rules"]}


@pytest.mark.parametrize("deck", ["sdnd111_2011", "sdnd111_2012", "sdnd111_1995"])
def test_upgrade_round_trips(deck):
    """Upgrading the upgraded text is a no-op; the run of the others is checked below."""
    path = DECKS / f"{deck}.comm"
    modern_text, notes = upgrade_text(path.read_text(encoding="utf-8"), str(path))
    assert not any(n.is_error for n in notes) and modern_text != path.read_text("utf-8")
    assert upgrade_text(modern_text, str(path)) == (modern_text, [])


@pytest.mark.parametrize("deck", ["sdnd111_2002", "sdnd111_2008"])
def test_upgraded_text_runs_bit_identically(deck, tmp_path):
    path = DECKS / f"{deck}.comm"
    mesh = DECKS / f"{deck}.mail"
    original = _run(path, mesh, tmp_path / "original")
    modern_text, notes = upgrade_text(path.read_text(encoding="utf-8"), str(path))
    assert not any(n.is_error for n in notes)
    # re-upgrading the upgraded text changes nothing, and says nothing
    assert upgrade_text(modern_text, str(path)) == (modern_text, [])
    upgraded = tmp_path / "upgraded.comm"
    upgraded.write_text(modern_text, encoding="utf-8")
    result = _run(upgraded, mesh, tmp_path / "upgraded")
    assert not any(d.code == "I-DIALECT" for d in result.check.diagnostics)  # modern now
    _assert_identical(_arrays(result.results_path), _arrays(original.results_path))
    assert _tested(result) == _tested(original)
    assert [t.reference for t in result.tests] == [t.reference for t in original.tests]
