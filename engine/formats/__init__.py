"""Readers of the user's input files other than decks: meshes and launcher files.

Every reader returns plain objects (``ressort.base.concepts.Mesh``, ``ExportSpec``) and reports
mistakes as ``DeckError`` located in the file it read.
"""

from ressort.formats.export import ExportEntry, ExportSpec, parse_export, read_export
from ressort.formats.mail import CELL_SHAPES, CellShape, parse_mesh, read_mesh

__all__ = [
    "CELL_SHAPES", "CellShape", "ExportEntry", "ExportSpec", "parse_export", "parse_mesh",
    "read_export", "read_mesh",
]
