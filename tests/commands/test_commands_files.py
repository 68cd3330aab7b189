"""DEFI_FICHIER, TEST_FICHIER, DEBUG: files inside the run's folder, numbers counted as
the reference's macro counts them (longtail_commands.md §8.2), checks that do nothing."""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort.commands.files import file_numbers
from ressort.interpreter.pipeline import run_deck


def run_text(folder: Path, text: str, **units: Path):
    (folder / "deck.comm").write_text(text)
    return run_deck(folder / "deck.comm", {int(k[1:]): v for k, v in units.items()},
                    folder / "out" / "deck.h5")


def errors(result) -> list:
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def test_numbers_are_read_in_three_passes_and_digits_of_names_count() -> None:
    # 1.5E+02 (exponent), -2.25 (decimal), 3 and 7 (integers: the '-' before 7 stays), N12
    numbers, rest = file_numbers("x 1.5E+02 y -2.25\nN12 3 -7\nskip 99\n", ["^skip"])
    assert numbers == [150.0, -2.25, 12.0, 3.0, 7.0]
    assert "99" not in rest and "-" in rest.replace("-2.25", "")


def test_a_file_written_on_an_associated_unit_is_tested(tmp_path: Path) -> None:
    # a table of three rows printed on unit 38, attached to ./REPE_OUT/t.txt, then tested:
    # the count is every number printed (the values, the row numbers of the table print)
    deck = """DEBUT()
DEFI_FICHIER(ACTION='ASSOCIER', UNITE=38, FICHIER='./REPE_OUT/t.txt')
T = CREA_TABLE(LISTE=(_F(PARA='X', LISTE_R=(1.5, 2.5, 4.)),))
IMPR_TABLE(TABLE=T, UNITE=38)
DEFI_FICHIER(ACTION='LIBERER', UNITE=38)
TEST_FICHIER(FICHIER='./REPE_OUT/t.txt', NB_VALE=NB, VALE_CALC=SUM, EXPR_IGNORE='^#')
FIN()
"""
    first = run_text(tmp_path, deck.replace("NB_VALE=NB, VALE_CALC=SUM", "NB_VALE=1"))
    printed = tmp_path / "out" / "REPE_OUT" / "t.txt"
    assert printed.is_file(), errors(first)
    numbers, _ = file_numbers(printed.read_text(), ["^#"])
    assert {1.5, 2.5, 4.0} <= set(numbers)  # the table's values are in the file
    result = run_text(tmp_path, deck.replace("NB_VALE=NB", f"NB_VALE={len(numbers)}")
                      .replace("VALE_CALC=SUM", f"VALE_CALC={sum(numbers)!r}"))
    assert result.status == "ok", errors(result)
    assert [t.ok for t in result.tests] == [True, True]
    wrong = run_text(tmp_path, deck.replace("NB_VALE=NB", f"NB_VALE={len(numbers) + 1}")
                     .replace("VALE_CALC=SUM", f"VALE_CALC={sum(numbers)!r}"))
    assert wrong.status == "nook"


@pytest.mark.parametrize("path", ["/tmp/x.txt", "../x.txt", "./a/../../x.txt"])
def test_a_file_outside_the_run_folder_is_refused(tmp_path: Path, path: str) -> None:
    result = run_text(tmp_path, f"DEBUT()\nDEFI_FICHIER(UNITE=38, FICHIER='{path}')\nFIN()\n")
    (error,) = errors(result)
    assert error.code == "E-FILE-OUTSIDE" and error.span.line == 2


def test_an_input_of_the_run_is_never_a_written_unit(tmp_path: Path) -> None:
    from ressort.commands.context import RunOptions

    (tmp_path / "out").mkdir()
    data = tmp_path / "out" / "data.txt"
    data.write_text("1 2 3\n")
    (tmp_path / "deck.comm").write_text(
        "DEBUT()\nDEFI_FICHIER(UNITE=38, FICHIER='data.txt')\nFIN()\n")
    result = run_deck(tmp_path / "deck.comm", {}, tmp_path / "out" / "deck.h5",
                      options=RunOptions(protected_inputs=(data,)))
    (error,) = errors(result)
    assert error.code == "E-OUTPUT-IS-INPUT" and data.read_text() == "1 2 3\n"


def test_a_file_still_attached_cannot_be_tested(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\nDEFI_FICHIER(UNITE=38, FICHIER='t.txt')\n"
                      "TEST_FICHIER(FICHIER='t.txt', NB_VALE=0)\nFIN()\n")
    (error,) = errors(result)
    assert error.code == "E-FILE-OPEN" and error.span.line == 3


def test_debug_does_nothing(tmp_path: Path) -> None:
    result = run_text(tmp_path, "DEBUT()\nDEBUG(SDVERI='OUI', JXVERI='NON')\nFIN()\n")
    assert result.status == "ok" and errors(result) == []
    assert any(d.code == "I-SESSION" and "DEBUG" in d.message for d in result.messages)
