"""Property: a mutated project case ends in exit 0, 1, 2 or 124 — never an internal error.

Every case of ``decks/`` (its deck, its text mesh, its .export) is mutated the ways a
fuzzer does: a bit flipped in a byte, a token deleted or duplicated, two tokens swapped,
a number made 0, negative, nan, inf, 1e308 or 10**400, two keywords swapped. The mutant
goes through ``ressort check`` and ``ressort run`` in this process, with a time limit
and a memory budget (a mutant may ask for 10³⁰⁸ steps: that is the limits' business,
and they must hold). Whatever the mutation, the exit status is 0, 1, 2 or 124, nothing
reads "internal error" or "Traceback", and the deck itself is never written.

The default suite runs a few dozen mutants; the ``slow`` set runs 2 000
(``pytest -m slow tests/decks/test_deck_mutations.py``). With ``RESSORT_MUTANT_COUNTS``
set to a file name, the counts by exit status are written there (JSON) at the end.
"""

from __future__ import annotations

import collections
import json
import os
import re
import shutil
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from ressort.cli import main as cli

DECKS = Path(__file__).resolve().parents[2] / "decks"
_PIECE = re.compile(r"\s+|[A-Za-z_]\w*|\d[\w.]*(?:[eE][-+]?\d+)?|'[^'\n]*'|\"[^\"\n]*\"|\S")
_NUMBER = re.compile(r"\d[\w.]*(?:[eE][-+]?\d+)?$|\.\d+$")
_KEYWORD = re.compile(r"[A-Z][A-Z0-9_]*$")
CASES = sorted(p.stem for p in DECKS.glob("*.export"))
STATIC = ["mass_spring_1dof", "chain_2dof", "beam_euler_cantilever", "history_functions"]
KINDS = ["flip", "delete", "duplicate", "swap", "number", "keyword"]
#: what a number becomes (``{}``: the number itself, made negative)
NUMBERS = {"comm": ["0", "-{}", "nan", "inf", "1e308", "10**400", "-1e308"],
           "mail": ["0", "-{}", "nan", "inf", "1e308", "1" + "0" * 400, "-1e308"],
           "export": ["0", "-{}", "nan", "inf", "1e308", "1" + "0" * 400]}
COUNTS: collections.Counter[str] = collections.Counter()


def case_files(name: str) -> dict[str, Path]:
    """The text files of a case that may mutate: deck, .mail mesh (a MED file is binary
    HDF5: its corruption is tested by the MED reader's own tests), .export."""
    files = {"comm": DECKS / f"{name}.comm", "export": DECKS / f"{name}.export"}
    if (DECKS / f"{name}.mail").exists():
        files["mail"] = DECKS / f"{name}.mail"
    return files


def mutate_text(draw, which: str, text: str) -> str:
    """``text`` with one mutation of the fuzzer's kinds."""
    kind = draw(st.sampled_from(KINDS))
    if kind == "flip":
        data = bytearray(text.encode("latin-1", "replace"))
        where = draw(st.integers(0, len(data) - 1))
        data[where] ^= 1 << draw(st.integers(0, 7))
        return data.decode("latin-1")
    tokens = _PIECE.findall(text)
    solid = [i for i, t in enumerate(tokens) if not t.isspace()]
    if kind == "number":
        numbers = [i for i in solid if _NUMBER.match(tokens[i])]
        assume(numbers)
        where = draw(st.sampled_from(numbers))
        tokens[where] = draw(st.sampled_from(NUMBERS[which])).format(tokens[where])
    elif kind == "keyword":
        keywords = [i for i in solid if _KEYWORD.match(tokens[i]) and i + 1 < len(tokens)
                    and tokens[i + 1] == "="]
        assume(len(keywords) >= 2)
        first, second = draw(st.sampled_from(keywords)), draw(st.sampled_from(keywords))
        tokens[first], tokens[second] = tokens[second], tokens[first]
    else:
        first = draw(st.sampled_from(solid))
        if kind == "delete":
            tokens[first] = ""
        elif kind == "duplicate":
            tokens[first] = tokens[first] + " " + tokens[first]
        else:
            second = draw(st.sampled_from(solid))
            tokens[first], tokens[second] = tokens[second], tokens[first]
    return "".join(tokens)


@st.composite
def mutants(draw, names: list[str]) -> tuple[str, str, dict[str, str]]:
    """(case, file mutated, text of each file of the case)."""
    name = draw(st.sampled_from(names))
    texts = {which: path.read_text(encoding="latin-1")
             for which, path in case_files(name).items()}
    which = draw(st.sampled_from(sorted(texts)))
    texts[which] = mutate_text(draw, which, texts[which])
    if which == "export":  # its paths stay in the mutant's folder: no '/', no '~'
        assume(not any("/" in line or "~" in line for line in texts["export"].splitlines()
                       if line.lstrip()[:1] in ("F", "R")))
    return name, which, texts


def run_mutant(folder: Path, name: str, which: str, texts: dict[str, str], capsys) -> None:
    for extra in DECKS.glob(f"{name}.*"):  # the case's other files (a .dat, a .med)
        shutil.copy(extra, folder / extra.name)
    for kind, text in texts.items():
        (folder / f"{name}.{kind}").write_text(text, encoding="latin-1")
    deck = folder / f"{name}.comm"
    deck_bytes = deck.read_bytes()
    target = folder / f"{name}.export" if which == "export" or name not in STATIC \
        else deck
    limits = ["--time-limit", "20", "--max-memory", "2G"]
    for argv in (["check", str(target)], ["run", str(target), "--out", str(folder / "out"),
                                          "--quiet", *limits]):
        status = cli.main(argv)
        captured = capsys.readouterr()
        shown = captured.out + captured.err
        COUNTS[f"{argv[0]} {status}"] += 1
        assert status in (0, 1, 2, 124), \
            f"{argv[0]} {which} of {name}: exit {status}\n{shown[-3000:]}"
        assert "internal error" not in shown and "Traceback" not in shown, shown[-3000:]
    assert deck.read_bytes() == deck_bytes  # the deck is an input: never written


@pytest.fixture(scope="module", autouse=True)
def _counts():
    yield
    target = os.environ.get("RESSORT_MUTANT_COUNTS")
    if target and COUNTS:
        Path(target).write_text(json.dumps(dict(sorted(COUNTS.items())), indent=1))


_FAST = settings(max_examples=24, deadline=None, database=None,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                        HealthCheck.function_scoped_fixture,
                                        HealthCheck.filter_too_much])
_SLOW = settings(_FAST, max_examples=2000)


def test_every_case_is_mutated() -> None:
    assert len(CASES) >= 20 and set(STATIC) <= set(CASES)
    assert all(set(case_files(name)) >= {"comm", "export"} for name in CASES)


@_FAST
@given(mutant=mutants(STATIC))
def test_mutated_cases_exit_0_1_2_or_124(tmp_path_factory, capsys, mutant) -> None:
    run_mutant(tmp_path_factory.mktemp("mutant"), *mutant, capsys)


@pytest.mark.slow
@_SLOW
@given(mutant=mutants(CASES))
def test_many_mutated_cases_exit_0_1_2_or_124(tmp_path_factory, capsys, mutant) -> None:
    run_mutant(tmp_path_factory.mktemp("mutant"), *mutant, capsys)
