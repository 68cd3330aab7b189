"""The files around a deck: meshes (.mail, MED) and .export read; MED and Grace written.

Every reader returns plain objects (``ressort.base.concepts.Mesh``, ``ExportSpec``) and reports
mistakes as ``DeckError`` located in the file it read.
"""

from ressort.formats.export import read_export
from ressort.formats.mail import read_mesh

__all__ = ["read_export", "read_mesh"]
