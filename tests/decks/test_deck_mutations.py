"""Property: a mutated project deck ends in exit 0, 1 or 2 — never an internal error.

The decks of ``decks/`` are cut into tokens; hypothesis deletes one, duplicates one or
swaps two, and the mutant goes through ``ressort check`` and ``ressort run`` in this
process. Whatever the mutation, the exit status is 0, 1 or 2 and nothing reads
"internal error" or "Traceback". The default suite runs a few dozen mutants; the
``slow`` set runs more than a thousand (``pytest -m slow``).

Decks with a transient mutate only tokens without digits: a duplicated digit in
``PAS=1.E-5`` would ask for 10⁵⁰ steps, which is a time limit's business, not this test's.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ressort.cli import main as cli

DECKS = Path(__file__).resolve().parents[2] / "decks"
_PIECE = re.compile(r"\s+|[A-Za-z_]\w*|\d[\w.]*|'[^'\n]*'|\"[^\"\n]*\"|\S")

#: decks without a transient (every token may change) and with one (tokens with digits kept)
STATIC_DECKS = ["mass_spring_1dof", "chain_2dof"]
TRANSIENT_DECKS = ["choc_bounce", "free_vibration_film", "two_masses_choc", "sdnd111a",
                   "sdnd111_2002", "sdnd111_1995"]


def pieces(name: str) -> list[str]:
    return _PIECE.findall((DECKS / f"{name}.comm").read_text(encoding="latin-1"))


def mutable(name: str, tokens: list[str]) -> list[int]:
    keep_digits = name in TRANSIENT_DECKS
    return [i for i, t in enumerate(tokens)
            if not t.isspace() and not (keep_digits and any(c.isdigit() for c in t))]


@st.composite
def mutants(draw, names: list[str]) -> tuple[str, str]:
    name = draw(st.sampled_from(names))
    tokens = pieces(name)
    where = mutable(name, tokens)
    first = draw(st.sampled_from(where))
    kind = draw(st.sampled_from(["delete", "duplicate", "swap"]))
    if kind == "delete":
        tokens[first] = ""
    elif kind == "duplicate":
        tokens[first] = tokens[first] + " " + tokens[first]
    else:
        second = draw(st.sampled_from(where))
        tokens[first], tokens[second] = tokens[second], tokens[first]
    return name, "".join(tokens)


def run_mutant(folder: Path, name: str, text: str, capsys) -> None:
    deck = folder / f"{name}.comm"
    deck.write_text(text, encoding="latin-1")
    shutil.copy(DECKS / f"{name}.mail", folder / f"{name}.mail")
    for argv in (["check", str(deck)],
                 ["run", str(deck), "--mesh", str(folder / f"{name}.mail"), "--out",
                  str(folder / "out")]):
        status = cli.main(argv)
        captured = capsys.readouterr()
        shown = captured.out + captured.err
        assert status in (0, 1, 2), f"{argv[0]} exit {status}:\n{text}\n{shown[-2000:]}"
        assert "internal error" not in shown and "Traceback" not in shown, shown[-2000:]


_FAST = settings(max_examples=20, deadline=None, database=None,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                        HealthCheck.function_scoped_fixture])
_SLOW = settings(_FAST, max_examples=1200)


@_FAST
@given(mutant=mutants(STATIC_DECKS))
def test_mutated_decks_exit_0_1_or_2(tmp_path_factory, capsys, mutant) -> None:
    run_mutant(tmp_path_factory.mktemp("mutant"), *mutant, capsys)


@pytest.mark.slow
@_SLOW
@given(mutant=mutants(STATIC_DECKS + TRANSIENT_DECKS))
def test_many_mutated_decks_exit_0_1_or_2(tmp_path_factory, capsys, mutant) -> None:
    run_mutant(tmp_path_factory.mktemp("mutant"), *mutant, capsys)
