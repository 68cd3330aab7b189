"""Modules a deck may name without being given anything from them.

Decks of the reference code start with ``import os`` or ``import aster`` that they
never use, and some read ``aster.getvectjev`` (a function's internal vector) without
importing it, the reference code having imported it for them. Each such name is bound
to an ``OpaqueModule``: naming it is harmless, and reading any attribute of it is
refused — except ``aster.getvectjev``, which the interpreter answers itself.
"""

from __future__ import annotations


class OpaqueModule:
    """A module a deck may import and name, but whose attributes it cannot reach."""

    __slots__ = ("name",)

    def __init__(self, name: str):
        self.name = name

    def __repr__(self) -> str:
        return f"<module '{self.name}' (nothing of it is available in a deck)>"


ASTER_MODULE = OpaqueModule("aster")

#: modules a deck may import to no effect (``aster``: see the interpreter's getvectjev)
OPAQUE_MODULES = {name: OpaqueModule(name) for name in ("os", "sys", "string", "types")}
OPAQUE_MODULES["aster"] = ASTER_MODULE

#: module names a deck sees without importing them, as the reference code gave them
PRELOADED_MODULES = {"aster": ASTER_MODULE}
