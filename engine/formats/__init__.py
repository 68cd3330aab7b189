"""The files around a deck: meshes (.mail, MED) and .export read; MED and Grace written.

Every reader returns plain objects (``ressort.base.concepts.Mesh``, ``ExportSpec``) and reports
mistakes as ``DeckError`` located in the file it read.

The readers are imported when first asked for: reading an .export (the parent process of
a parallel suite does) needs no numpy, the mesh reader does.
"""

from typing import Any

__all__ = ["read_export", "read_mesh"]


def __getattr__(name: str) -> Any:
    if name == "read_export":
        from ressort.formats.export import read_export

        return read_export
    if name == "read_mesh":
        from ressort.formats.mail import read_mesh

        return read_mesh
    raise AttributeError(f"module 'ressort.formats' has no attribute {name!r}")
