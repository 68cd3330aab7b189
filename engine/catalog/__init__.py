"""The command catalog: one declarative schema per command, and the checks built on it.

``CATALOG`` maps each command name to its ``Command`` schema (data: see
``ressort.catalog.schema``), gathered from one module per family — the same family names
as ``engine/commands/``. On top of it:

- ``validate(module)``: the whole deck, statically, in one pass, before anything runs;
- ``bind(command, keywords, span=)``: one call at run time — checked, defaulted and
  converted arguments, or a ``DeckError`` holding every problem;
- ``result_type`` / ``outputs``: the concept type a call produces and the CO() outputs
  of a macro, from its arguments.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ressort.base.diagnostics import Diagnostic, Span
from ressort.catalog import (
    assembly,
    calculus,
    dynamics,
    energies,
    extraction,
    fields,
    files,
    functions,
    load_cases,
    material,
    mesh,
    modal,
    model,
    output,
    postpro,
    projection,
    restitution,
    results,
    seismic,
    session,
    stresses,
    substructuring,
    tables,
    testing,
    transfer,
)
from ressort.catalog import bind as _bind
from ressort.catalog import static as _static
from ressort.catalog.schema import Command
from ressort.catalog.values import Output

FAMILIES = (session, mesh, material, model, assembly, modal, fields, projection, functions,
            dynamics, seismic, restitution, results, testing, output, calculus, postpro, energies,
            extraction, transfer, stresses, tables, files, load_cases, substructuring)


def _build() -> tuple[dict[str, Command], dict[str, str]]:
    catalog: dict[str, Command] = {}
    family_of: dict[str, str] = {}
    for module in FAMILIES:
        family = module.__name__.rsplit(".", 1)[-1]
        for command in module.COMMANDS:
            if command.name in catalog:
                raise RuntimeError(f"command {command.name} described twice")
            catalog[command.name] = command.with_family(family)
            family_of[command.name] = family
    return catalog, family_of


CATALOG, _FAMILY_OF = _build()


def command_family(name: str) -> str:
    """The family module of a command: ``engine/catalog/<family>.py`` describes it and
    ``engine/commands/<family>.py`` implements it. KeyError for an unknown command."""
    return _FAMILY_OF[name]


def bind(command: str, keywords: Mapping[str, Any], *, span: Span | None = None
         ) -> dict[str, Any]:
    """Checked, defaulted, converted arguments of one call (see ressort.commands)."""
    return _bind.bind(CATALOG, command, keywords, span)


def result_type(command: str, keywords: Mapping[str, Any]) -> str | None:
    """Type name of the concept the call produces; None for procedures, or when the
    arguments do not tell (values unknown statically)."""
    return _bind.result_type(CATALOG, command, keywords)


def outputs(command: str, keywords: Mapping[str, Any]) -> list[tuple[str, str | None]]:
    """(CO name, type name) of each CO() output the call creates (type None when the
    arguments do not tell)."""
    return _bind.outputs(CATALOG, command, keywords)


def validate(module, names: _static.Scope | None = None,
             include: _static.IncludeReader | None = None) -> list[Diagnostic]:
    """Every catalog and name problem of a whole deck, in one pass, before it runs.
    ``names``: the names a previous command file of the session left (a ``Scope``,
    updated); ``include``: how INCLUDE(UNITE=n) reads its unit (else it is not read)."""
    return _static.validate(module, CATALOG, names, include)


__all__ = ["CATALOG", "Output", "bind", "command_family", "outputs", "result_type",
           "validate"]
