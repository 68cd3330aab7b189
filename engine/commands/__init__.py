"""Command implementations, one module per family (mirrors ``engine/catalog/``).

An implementation receives the validated, defaulted arguments and the run context and
returns the produced concept (or None for procedures; macros return a dict
``{CO name: concept}``). Arguments, as delivered by ``ressort.catalog.bind``:

- every keyword the user gave, plus every keyword with a default (absent optional
  keywords without a default are absent from the dict);
- simple keywords declared with ``max == 1`` are scalars, others are tuples;
- factor keywords are always a list of dicts (one per occurrence; empty if absent);
- real values are float, integers int, texts str, concept references are the
  ``ressort.base.concepts`` objects; ``CO('X')`` outputs arrive as ``ressort.catalog.Output``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from ressort.commands.context import RunContext

Implementation = Callable[[dict[str, Any], RunContext], Any]

IMPLEMENTATIONS: dict[str, Implementation] = {}


def implements(*names: str) -> Callable[[Implementation], Implementation]:
    """Register the decorated function as the implementation of the named command(s)."""

    def register(function: Implementation) -> Implementation:
        for name in names:
            if name in IMPLEMENTATIONS:
                raise RuntimeError(f"command {name} implemented twice")
            IMPLEMENTATIONS[name] = function
        return function

    return register


def implementation_of(name: str, family: str) -> Implementation | None:
    """The implementation of command ``name``, whose catalog family is ``family``: its
    module ``ressort.commands.<family>`` is imported the first time one of its commands
    runs, so a run imports only the families its deck uses (the catalog still validates
    every command beforehand). None when the family does not implement the command."""
    if name not in IMPLEMENTATIONS:
        import importlib

        importlib.import_module(f"ressort.commands.{family}")
    return IMPLEMENTATIONS.get(name)


def load_all() -> dict[str, Implementation]:
    """Import every family module so their ``@implements`` run; return the registry."""
    import importlib
    import pkgutil

    import ressort.commands as package

    for module in pkgutil.iter_modules(package.__path__):
        importlib.import_module(f"ressort.commands.{module.name}")
    return IMPLEMENTATIONS
