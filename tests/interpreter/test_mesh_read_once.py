"""A run reads each mesh file once: the check reads it, the run gets a copy."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
from support.context import context

import ressort.commands.mesh as mesh_commands
from ressort.interpreter.pipeline import run_deck

DECKS = Path(__file__).resolve().parents[2] / "decks"


def _counting(monkeypatch) -> list[Path]:
    reads: list[Path] = []
    real = mesh_commands.read_mesh

    def counted(path, **kwargs):
        reads.append(Path(path))
        return real(path, **kwargs)

    monkeypatch.setattr(mesh_commands, "read_mesh", counted)
    return reads


def test_the_check_and_the_run_read_the_mesh_once(tmp_path, monkeypatch):
    reads = _counting(monkeypatch)
    deck, mesh = DECKS / "sdnd111a.comm", DECKS / "sdnd111a.mail"
    text = deck.read_text(encoding="utf-8")
    short = tmp_path / "case.comm"  # the seed up to its modes: the mesh is what matters
    short.write_text(text[:text.index("PROJ_BASE(")] + "FIN()\n", encoding="utf-8")
    result = run_deck(short, {20: mesh}, tmp_path / "case.h5")
    assert result.status == "ok", result.messages
    assert reads == [mesh]
    assert result.tests and all(t.ok for t in result.tests)  # the frequency: the right mesh


def test_a_file_changed_since_the_check_is_read_again(tmp_path, monkeypatch):
    reads = _counting(monkeypatch)
    mesh = tmp_path / "m.mail"
    shutil.copyfile(DECKS / "sdnd111a.mail", mesh)
    ctx = context(tmp_path / "d.comm", units={20: mesh})
    first = mesh_commands.lire_maillage({"UNITE": 20}, ctx)
    again = mesh_commands.lire_maillage({"UNITE": 20}, ctx)
    assert len(reads) == 1 and again is not first  # a copy: DEFI_GROUP may change it
    assert again.node_names == first.node_names
    assert np.array_equal(again.coords, first.coords)
    again.groups_ma["NEW"] = [0]
    assert "NEW" not in mesh_commands.lire_maillage({"UNITE": 20}, ctx).groups_ma
    mesh.write_text(mesh.read_text(encoding="utf-8") + "\n", encoding="utf-8")
    mesh_commands.lire_maillage({"UNITE": 20}, ctx)
    assert len(reads) == 2
