"""Inputs that once ended in an internal error (exit 3): each is now a located E-
diagnostic, exit 2, and the results file's ``error`` attribute says what happened."""

from __future__ import annotations

import shutil
from pathlib import Path

import h5py
import pytest

from ressort.cli import main as cli

DECKS = Path(__file__).resolve().parents[2] / "decks"
TABLE = "T = CREA_TABLE(LISTE=(_F(PARA={name}, LISTE_R=(1., 2.)), _F(PARA='A', LISTE_R=(3., 4.))))"

CASES = {  # name: (deck body after DEBUT(), the code, a word of the error attribute)
    "surrogate_print": ("print('%c' % 55296)", "E-EVAL", "surrogate"),
    "surrogate_title": ("T = CREA_TABLE(LISTE=_F(PARA='N', LISTE_R=(1.,)), TITRE='%c' % 55296)",
                        "E-EVAL", "surrogate"),
    "surrogate_group": ("M = LIRE_MAILLAGE()\nM = DEFI_GROUP(reuse=M, MAILLAGE=M, "
                        "CREA_GROUP_NO=_F(NOM='%c' % 56000, NOEUD='N1'))", "E-EVAL", "surrogate"),
    "for_over_int": ("for i in 5:\n    pass", "E-EVAL", "loop over"),
    "unpack_int": ("a, b = 1", "E-EVAL", "unpack"),
    "for_over_mesh": ("M = LIRE_MAILLAGE()\nfor x in M:\n    pass", "E-EVAL", "Mesh"),
    "comprehension_over_float": ("X = [i for i in 2.5]", "E-EVAL", "loop over"),
    "star_star_int_key": ("M = LIRE_MAILLAGE(**{1: 2})", "E-EVAL", "keyword names"),
    "huge_int_in_a_real": ("F = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 10**400, 1., 2.))",
                           "E-CATALOG-VALUE", "real number"),
    "step_overflows": ("L = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=100., PAS=1e-308))",
                       "E-LIST-STEP", "100,000,000"),
    "integers_to_1e15": ("L = DEFI_LIST_ENTI(DEBUT=0, INTERVALLE=_F(JUSQU_A=10**15, PAS=1))",
                         "E-LIST-STEP", "10,000,000"),
    "long_format": ("s = 'x' * 10**7\nt = '%s%s' % (s, s)", "E-EVAL", "20,000,000"),
}


def _run(tmp_path: Path, body: str, *extra: str) -> int:
    shutil.copy(DECKS / "mass_spring_1dof.mail", tmp_path / "case.mail")
    deck = tmp_path / "case.comm"
    deck.write_text(f"DEBUT()\n{body}\nFIN()\n", encoding="utf-8")
    return cli.main(["run", str(deck), "--quiet", *extra])


@pytest.mark.parametrize("name", sorted(CASES))
def test_input_gives_a_located_error_not_an_internal_one(tmp_path: Path, capsys,
                                                         name: str) -> None:
    body, code, word = CASES[name]
    assert _run(tmp_path, body) == 2
    err = capsys.readouterr().err
    assert code in err and f"{tmp_path / 'case.comm'}:" in err, err
    assert "internal error" not in err
    with h5py.File(tmp_path / "case.h5", "r") as results:
        assert results.attrs["status"] == "error"
        assert word in results.attrs["error"]


def test_a_401_digit_literal_in_a_real_keyword_is_refused_by_check(tmp_path: Path,
                                                                   capsys) -> None:
    deck = tmp_path / "case.comm"
    deck.write_text("DEBUT()\nF = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1" + "0" * 400 +
                    ", 1., 2.))\nFIN()\n")
    assert cli.main(["check", str(deck)]) == 2
    err = capsys.readouterr().err
    assert "E-CATALOG-VALUE" in err and f"{deck}:2:" in err


@pytest.mark.parametrize("name", ["", ".", "..", "/", "A/B"])
def test_names_that_are_not_hdf5_paths_are_stored(tmp_path: Path, name: str) -> None:
    """A column and a group named '.', '', '..', '/' or 'A/B' beside 'A': escaped."""
    body = (TABLE.format(name=repr(name)) + "\n"
            f"TEST_TABLE(TABLE=T, NOM_PARA={name!r}, TYPE_TEST='SOMM', VALE_CALC=3.)\n"
            "M = LIRE_MAILLAGE()\n"
            f"M = DEFI_GROUP(reuse=M, MAILLAGE=M, CREA_GROUP_NO=(_F(NOM={name!r}, "
            "NOEUD='N1'), _F(NOM='A', NOEUD='N1')))")
    assert _run(tmp_path, body) == 0
    with h5py.File(tmp_path / "case.h5", "r") as results:
        table = results["concepts/T"]
        assert [str(c) for c in table["columns"].asstr()[...]] == [name, "A"]
        assert len(results["concepts/M/groups_no"]) == 2


def _long_beam(folder: Path, cells: int) -> Path:
    """A clamped-free beam of ``cells`` SEG2 along X (group BEAM, node groups A and B)."""
    nodes = "\n".join(f"N{i + 1}  {i / cells!r}  0.0  0.0" for i in range(cells + 1))
    segments = "\n".join(f"S{i + 1}  N{i + 1}  N{i + 2}" for i in range(cells))
    group = "\n".join(f"S{i + 1}" for i in range(cells))
    mesh = folder / "long.mail"
    mesh.write_text(f"TITRE\n long beam\nFINSF\nCOOR_3D\n{nodes}\nFINSF\nSEG2\n{segments}\n"
                    f"FINSF\nGROUP_MA NOM=BEAM\n{group}\nFINSF\nGROUP_NO NOM=A\nN1\nFINSF\n"
                    f"GROUP_NO NOM=B\nN{cells + 1}\nFINSF\nFIN\n")
    return mesh


def _beam_deck(folder: Path, modes: int) -> Path:
    text = (DECKS / "beam_euler_cantilever.comm").read_text()
    start, end = text.index("DEBUT()"), text.index("TEST_RESU(")
    body = text[start:end].replace("NMAX_FREQ=4", f"NMAX_FREQ={modes}")
    deck = folder / "long.comm"
    deck.write_text(body + "FIN()\n")
    return deck


def test_too_many_modes_for_the_memory_budget_are_refused_at_nmax_freq(tmp_path: Path,
                                                                       capsys) -> None:
    mesh = _long_beam(tmp_path, 600)  # 3 600 dofs: the sparse (Lanczos) solver
    deck = _beam_deck(tmp_path, 1700)
    assert cli.main(["run", str(deck), "--mesh", str(mesh), "--max-memory", "200M",
                     "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "E-MODES-TOO-MANY" in err and "NMAX_FREQ" in err


def test_a_coordinate_that_overflows_stops_before_the_eigensolver(tmp_path: Path,
                                                                  capsys) -> None:
    text = (DECKS / "beam_euler_cantilever.mail").read_text()
    (tmp_path / "far.mail").write_text(text.replace("\nN2  0.050000000000000003 ",
                                                    "\nN2  1e200 "))
    deck = _beam_deck(tmp_path, 4)
    assert cli.main(["run", str(deck), "--mesh", str(tmp_path / "far.mail"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "E-MATRIX-NOT-FINITE" in err and f"{deck}:" in err


def test_a_memory_error_is_e_memory_with_a_valid_results_file(tmp_path: Path, capsys) -> None:
    body = "T = CREA_TABLE(LISTE=_F(PARA='A', LISTE_R=[0.] * 10**7))"
    assert _run(tmp_path, body, "--max-memory", "300M") == 2
    assert "E-MEMORY" in capsys.readouterr().err
    with h5py.File(tmp_path / "case.h5", "r") as results:
        assert results.attrs["status"] == "error" and "memory" in results.attrs["error"]


def test_max_output_empty_is_a_usage_error(tmp_path: Path, capsys) -> None:
    with pytest.raises(SystemExit) as stop:
        _run(tmp_path, "pass", "--max-output", "")
    assert stop.value.code == 2
    assert "expected a size" in capsys.readouterr().err


def test_a_file_that_is_no_mesh_is_not_echoed(tmp_path: Path, capsys) -> None:
    """The reader names at most the start of the token it stopped at: never the rest of
    the line, nor a whole line without blanks (the file may be anything)."""
    (tmp_path / "case.mail").write_text("user:" + "x" * 300 + ":hidden-part rest of line\n"
                                        "second line also private\n")
    deck = tmp_path / "case.comm"
    deck.write_text("DEBUT()\nM = LIRE_MAILLAGE()\nFIN()\n")
    for action in (["run", "--quiet"], ["check"], ["run", "--json"]):
        assert cli.main([action[0], str(deck), "--mesh", str(tmp_path / "case.mail"),
                         *action[1:]]) == 2
        shown = "".join(capsys.readouterr())
        assert "E-MESH-UNKNOWN-SECTION" in shown
        assert "hidden-part" not in shown and "rest of line" not in shown
        assert "private" not in shown and "x" * 60 not in shown
