"""A 2020 deck filters INFO_FONCTION tables by the reference's internal name of the
function ('0000002a'): read as the table's one function, refused when it could mean
several, never when the name could be a deck's own."""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort.interpreter.pipeline import run_deck

DECK = """DEBUT()
F = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 1., 1., -4., 2., 3.))
G = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 2., 1., 5.))
M = INFO_FONCTION(MAX=_F(FONCTION={functions}))
TEST_TABLE(TABLE=M, NOM_PARA='INST', VALE_CALC=2., REFERENCE='ANALYTIQUE', VALE_REFE=2.,
           FILTRE=(_F(NOM_PARA='FONCTION', VALE_K={name!r}),
                   _F(NOM_PARA='TYPE', VALE_K='MAXI')))
FIN()
"""


def run(tmp_path: Path, functions: str, name: str):
    deck = tmp_path / "deck.comm"
    deck.write_text(DECK.format(functions=functions, name=name))
    result = run_deck(deck, {}, tmp_path / "deck.h5")
    return result, [d for d in result.check.diagnostics + result.messages]


def test_an_internal_name_means_the_one_function_of_the_table(tmp_path: Path) -> None:
    # the maximum of F is 3 at INST = 2
    result, messages = run(tmp_path, "F", "0000002a")
    assert result.status == "ok", [m.message for m in messages if m.is_error]
    assert [m.code for m in messages if m.code == "W-TABLE-INTERNAL-NAME"] == [
        "W-TABLE-INTERNAL-NAME"]


@pytest.mark.parametrize("functions, name", [("(F, G)", "0000002a"), ("F", "GX"),
                                             ("F", "0000002")])
def test_a_name_that_could_mean_another_keeps_no_row(tmp_path: Path, functions: str,
                                                     name: str) -> None:
    result, messages = run(tmp_path, functions, name)
    assert result.status == "error"
    assert "E-TABLE-FILTER" in [m.code for m in messages if m.is_error]
