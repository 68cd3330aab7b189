"""``ressort plot``: titled, labelled pictures, and clear errors for what cannot be drawn."""

from __future__ import annotations

from pathlib import Path

import h5py
import pytest

from ressort.cli import plot
from ressort.cli.main import build_parser, main

DECKS = Path(__file__).resolve().parents[2] / "decks"
pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> Path:
    """The seed case's results file (two tran_gene with a choc FILM, two dyna_trans)."""
    out = tmp_path_factory.mktemp("seed")
    assert main(["run", str(DECKS / "sdnd111a.export"), "--out", str(out), "--quiet"]) == 0
    return out / "sdnd111a.h5"


def _drawn(monkeypatch, argv: list[str]) -> dict:
    """What the picture says: its title, axis labels and legend entries."""
    seen: dict = {}
    real = plot._pyplot

    def spying():
        plt = real()
        original = plt.subplots

        def subplots(*a, **k):
            figure, axes = original(*a, **k)
            seen["axes"] = axes
            return figure, axes

        monkeypatch.setattr(plt, "subplots", subplots)
        return plt

    monkeypatch.setattr(plot, "_pyplot", spying)
    assert main(argv) == 0
    axes = seen["axes"]
    legend = axes.get_legend()
    return {"title": axes.get_title(), "x": axes.get_xlabel(), "y": axes.get_ylabel(),
            "legend": [t.get_text() for t in legend.get_texts()] if legend else []}


def test_a_dof_is_labelled_with_its_node_component_field_and_units(results, tmp_path,
                                                                   monkeypatch):
    seen = _drawn(monkeypatch, ["plot", str(results), "PHYS1", "--dof", "3",
                                "-o", str(tmp_path / "a.png")])
    assert seen["x"] == "INST [s]" and seen["y"] == "DEPL NO2 DX [m]"
    assert seen["legend"] == ["PHYS1 DEPL NO2 DX"]  # a legend even for one curve
    assert "PHYS1" in seen["title"] and "sdnd111a.h5" in seen["title"]
    assert (tmp_path / "a.png").stat().st_size > 0


def test_a_choc_is_labelled_and_found_by_its_number(results, tmp_path, monkeypatch):
    seen = _drawn(monkeypatch, ["plot", str(results), "TRAN1", "--choc", "1", "--kind",
                                "force-gap", "-o", str(tmp_path / "b.png")])
    assert seen["x"] == "normal distance DISTANCE [m]"
    assert seen["y"] == "normal force FORCE_NORMALE [N]"
    assert seen["legend"] == ["TRAN1 choc FILM"] and "choc 1" in seen["title"]


@pytest.mark.parametrize("arguments, code, words", [
    (["PHYS1", "--dof", "6"], "E-PLOT-DOF", "6 dofs, 0 to 5"),
    (["PHYS1", "--dof", "-1"], "E-PLOT-DOF", "out of range"),
    (["TRAN1", "--choc", "FLIM"], "E-PLOT-CHOC", "its chocs: FILM"),
    (["PHYS1", "--choc", "FILM"], "E-PLOT-CHOC", "applies to a modal transient"),
    (["NOPE"], "E-PLOT-NAME", "holds no concept 'NOPE'"),
])
def test_what_cannot_be_drawn_is_a_clear_error(results, capsys, arguments, code, words):
    assert main(["plot", str(results), *arguments]) == 2
    err = capsys.readouterr().err
    assert code in err and words in err and "Traceback" not in err


def test_a_file_that_is_not_a_results_file_is_a_clear_error(tmp_path, capsys):
    other = tmp_path / "other.h5"
    with h5py.File(other, "w") as file:
        file["x"] = [1.0]
    text = tmp_path / "deck.h5"
    text.write_text("DEBUT()\n")
    for path in (other, text):
        assert main(["plot", str(path), "x"]) == 2
        err = capsys.readouterr().err
        assert "E-PLOT-NOT-RESULTS" in err and "Unable to" not in err


def test_plot_help_documents_every_option():
    [action] = [a for a in build_parser()._subparsers._group_actions]
    plot_parser = action.choices["plot"]
    for option in plot_parser._actions:
        assert option.help, f"{option.dest} has no help"
    assert "exit status" in plot_parser.epilog
