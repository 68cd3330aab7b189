"""The shipped cases of decks/, copied where a test runs them.

A case's .export names output files beside its deck (an .agr, a .resu: ``R`` lines), so
a run of ``decks/<case>.export`` writes into decks/ itself. Two tests running the same
case at once in two workers would then write one file, and the second run is refused
(E-RESULTS-BUSY, one writer per output file): each test runs a copy of its own."""

from __future__ import annotations

import shutil
from pathlib import Path

from ressort.formats.export import read_export

DECKS = Path(__file__).resolve().parents[2] / "decks"


def copied_case(export: Path, folder: Path) -> Path:
    """The case ``export`` (a decks/ .export) and the files it reads copied into
    ``folder``, beside each other as in decks/; the copy's .export."""
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(export, folder / export.name)
    for entry in read_export(export, check_inputs=False).entries:
        if entry.data and entry.path.is_file():
            shutil.copy(entry.path, folder / entry.path.relative_to(export.parent))
    return folder / export.name
