"""A run imports only the command families its deck uses; every command is still found
(ressort.commands.implementation_of) and still validated by the catalog beforehand."""

from __future__ import annotations

import subprocess
import sys

from ressort.catalog import CATALOG, command_family
from ressort.commands import implementation_of, load_all


def test_every_catalog_command_is_found_in_its_family_module():
    registry = dict(load_all())
    assert set(registry) == set(CATALOG)
    for name in CATALOG:
        assert implementation_of(name, command_family(name)) is registry[name]


def test_a_command_imports_its_family_only():
    probe = ("import sys; from ressort.commands import implementation_of; "
             "f = implementation_of('DEFI_LIST_REEL', 'functions'); "
             "print(f.__module__, sorted(m for m in sys.modules "
             "if m.startswith('ressort.commands.')))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                          check=True)
    module, *loaded = done.stdout.split(maxsplit=1)
    assert module == "ressort.commands.functions"
    assert "ressort.commands.structure" not in loaded[0]
    assert "ressort.commands.tables" not in loaded[0]


def test_an_unused_family_with_a_catalog_error_is_still_reported(tmp_path):
    # TABLE commands are never imported by this deck's run; its mistake is caught first
    deck = tmp_path / "bad.comm"
    deck.write_text("DEBUT()\nT = CREA_TABLE(LISTE=_F(PARA='X', LISTR=(1., 2.)), NOPE=1)\n"
                    "FIN()\n")
    done = subprocess.run([sys.executable, "-m", "ressort", "run", str(deck)],
                          capture_output=True, text=True)
    assert done.returncode == 2, done.stderr
    assert "NOPE" in done.stderr
