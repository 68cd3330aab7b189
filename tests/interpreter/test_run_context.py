"""What the interpreter hands a command: the run's options, fixed for the run, and the
record of the command's own call, replaced before each command."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from ressort.commands import IMPLEMENTATIONS, implementation_of
from ressort.commands.context import CommandCall, RunContext, RunOptions
from ressort.interpreter.pipeline import run_deck

DECK = """
DEBUT()
x = 2.
L = DEFI_LIST_REEL(VALE=(0., x))
M = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=1., NOMBRE=2))
FIN()
"""


def test_run_options_are_typed_frozen_and_checked() -> None:
    options = RunOptions(python=3, era="2008-06-01", time_limit=10.0)
    assert options.interpreted is False and options.protected_inputs == ()
    with pytest.raises(dataclasses.FrozenInstanceError):
        options.python = 2  # type: ignore[misc]
    with pytest.raises(ValueError, match="python"):
        RunOptions(python=4)
    assert RunOptions() == RunOptions() and hash(RunOptions()) == hash(RunOptions())


def test_each_command_gets_its_own_call_record(tmp_path: Path, monkeypatch) -> None:
    implementation_of("DEFI_LIST_REEL", "functions")
    real = IMPLEMENTATIONS["DEFI_LIST_REEL"]
    seen: list[tuple[CommandCall, RunContext]] = []

    def spy(args, ctx):
        seen.append((ctx.call, ctx))
        return real(args, ctx)

    monkeypatch.setitem(IMPLEMENTATIONS, "DEFI_LIST_REEL", spy)
    deck = tmp_path / "deck.comm"
    deck.write_text(DECK, encoding="utf-8")
    options = RunOptions(python=3)
    result = run_deck(deck, {}, tmp_path / "deck.h5", options=options)
    assert result.status == "ok", result.messages
    (first, ctx), (second, same) = seen
    assert ctx is same and ctx.options is options  # one context, one options record
    assert first.name == "DEFI_LIST_REEL" and first.target == "L" and second.target == "M"
    assert first.span.line == 4 and second.span.line == 5
    assert first.keyword_spans["DEFI_LIST_REEL / VALE"].line == 4
    assert second.keyword_spans["DEFI_LIST_REEL / INTERVALLE[1] / NOMBRE"].line == 5
    assert first.namespace["x"] == 2.0
    with pytest.raises(TypeError):
        first.namespace["x"] = 3.0  # type: ignore[index]  # a view: read only
    assert ctx.current_command == "FIN"
