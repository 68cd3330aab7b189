"""The engine's layers, read from its source with ``ast``: data flows one way.

Every module under engine/ is parsed and every import it makes — at any depth: inside
functions (the lazy imports that keep start-up short), under ``if TYPE_CHECKING:``,
relative ones resolved — is an edge to the module it names. An import that is lazy
today is still a dependency: moved to the top of its file one day, it would close the
circle or cross the layer it crosses now. Checked:

(a) nothing lives at the top of the package but ``__init__.py`` and ``__main__.py``;
(b) no circle between modules;
(c) a package imports only itself and packages of strictly lower layers (peers of one
    layer never import each other), in the order of ``LAYERS`` — the one the README's
    layout section shows.

Imports spelt as strings (``importlib.import_module(f"ressort.commands.{family}")``) are
not seen; the package's own ``__init__`` keeps them one way by hand.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
ENGINE = ROOT / "engine"  # the source folder of the import package ``ressort``
PACKAGE = "ressort"

#: the layers from the bottom; a package may import only those of lower lines. The root
#: ``ressort/__init__.py`` (the version) is below them all: it imports nothing of ours.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("base",),
    ("host",),
    ("store", "formats"),
    ("syntax",),
    ("expressions", "functions", "numerics", "elements"),
    ("dialects", "catalog", "commands"),
    ("interpreter",),
    ("cli",),
    ("__main__",),
)
_ROOT_PACKAGE = ""  # the layer of ``ressort/__init__.py``
RANK = {_ROOT_PACKAGE: -1, **{package: rank for rank, line in enumerate(LAYERS)
                              for package in line}}


@dataclass(frozen=True)
class Import:
    """One import statement's edge: from module ``source`` (line ``line``) to ``target``."""

    source: str
    target: str
    line: int

    def __str__(self) -> str:
        return f"{self.source} (line {self.line}) imports {self.target}"


def engine_modules() -> dict[str, Path]:
    """Every module of the package by its dotted name (a package by its ``__init__``)."""
    modules = {}
    for path in sorted(ENGINE.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        parts = path.relative_to(ENGINE).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        modules[".".join((PACKAGE, *parts))] = path
    return modules


MODULES = engine_modules()


def package_of(module: str) -> str:
    """The top-level package of a module (``ressort.numerics.schemes.devoge``: numerics);
    ``__main__`` for the entry point, ``""`` for the root ``__init__``."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else _ROOT_PACKAGE


def _importing_package(module: str) -> str:
    """The package a module's relative imports start from."""
    is_package = MODULES[module].name == "__init__.py"
    return module if is_package else module.rpartition(".")[0]


def imports_of(module: str) -> Iterator[Import]:
    """Each import of one of our modules that ``module`` makes, anywhere in its file.

    ``from X import name`` is an edge to the module ``X.name`` when there is one (a
    submodule), else to ``X``; ``import X.Y`` to ``X.Y``. The parent packages that Python
    also initialises on the way are not edges: they are the importer's own package or
    above it, and counting them would make every package a circle with its modules."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"), str(MODULES[module]))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == PACKAGE or alias.name.startswith(PACKAGE + "."):
                    yield Import(module, alias.name, node.lineno)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = _importing_package(module).split(".")
                base = base[:len(base) - node.level + 1]
                origin = ".".join(base + ([node.module] if node.module else []))
            else:
                origin = node.module or ""
            if origin != PACKAGE and not origin.startswith(PACKAGE + "."):
                continue
            for alias in node.names:
                submodule = f"{origin}.{alias.name}"
                yield Import(module, submodule if submodule in MODULES else origin,
                             node.lineno)


IMPORTS = [edge for module in MODULES for edge in imports_of(module)]


def circles() -> list[list[str]]:
    """The strongly connected groups of more than one module (Tarjan, iteratively)."""
    graph: dict[str, set[str]] = {module: set() for module in MODULES}
    for edge in IMPORTS:
        if edge.target != edge.source:
            graph[edge.source].add(edge.target)
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    groups: list[list[str]] = []
    for start in graph:
        if start in index:
            continue
        work = [(start, iter(sorted(graph[start])))]
        index[start] = low[start] = len(index)
        stack.append(start)
        on_stack.add(start)
        while work:
            node, successors = work[-1]
            for successor in successors:
                if successor not in index:
                    index[successor] = low[successor] = len(index)
                    stack.append(successor)
                    on_stack.add(successor)
                    work.append((successor, iter(sorted(graph[successor]))))
                    break
                if successor in on_stack:
                    low[node] = min(low[node], index[successor])
            else:
                work.pop()
                if work:
                    parent = work[-1][0]
                    low[parent] = min(low[parent], low[node])
                if low[node] == index[node]:
                    group = []
                    while True:
                        member = stack.pop()
                        on_stack.discard(member)
                        group.append(member)
                        if member == node:
                            break
                    if len(group) > 1:
                        groups.append(sorted(group))
    return sorted(groups)


def _describe(group: list[str]) -> str:
    """A circle, with the import lines that make it."""
    members = set(group)
    lines = [str(edge) for edge in IMPORTS if edge.source in members
             and edge.target in members and edge.source != edge.target]
    return " <-> ".join(group) + "\n      " + "\n      ".join(sorted(set(lines)))


def layer_violations() -> list[Import]:
    """Every import of a package of the same layer or a higher one (but its own)."""
    wrong = []
    for edge in IMPORTS:
        source, target = package_of(edge.source), package_of(edge.target)
        if source != target and not RANK[target] < RANK[source]:
            wrong.append(edge)
    return wrong


# ----------------------------------------------------------------------------- the tests


def test_only_the_package_files_are_at_the_top() -> None:
    top = sorted(path.name for path in ENGINE.glob("*.py"))
    assert top == ["__init__.py", "__main__.py"], (
        "a module at the top of the package belongs in one of its packages: "
        f"{[name for name in top if name not in ('__init__.py', '__main__.py')]}")


def test_every_package_has_a_layer() -> None:
    packages = {package_of(module) for module in MODULES}
    assert packages - set(RANK) == set(), "add the new package to LAYERS (and the README)"
    assert set(RANK) - packages == set(), "a package of LAYERS is gone: drop it there"


def test_every_import_names_a_module_of_the_package() -> None:
    """An import of a module that does not exist would hide an edge from the checks."""
    unknown = [str(edge) for edge in IMPORTS if edge.target not in MODULES]
    assert unknown == []


def test_no_import_circle() -> None:
    found = circles()
    assert found == [], "import circles:\n  " + "\n  ".join(_describe(g) for g in found)


def test_no_import_from_a_higher_layer_or_a_peer() -> None:
    wrong = layer_violations()
    assert wrong == [], (
        "imports against the layers (from the bottom: "
        + " < ".join(", ".join(line) for line in LAYERS) + "):\n  "
        + "\n  ".join(f"{edge}: {package_of(edge.source)} (layer {RANK[package_of(edge.source)]})"
                      f" -> {package_of(edge.target)} (layer {RANK[package_of(edge.target)]})"
                      for edge in wrong))


# ----------------------------------------------------------------------------- the reader


@pytest.mark.parametrize(("text", "module", "expected"), [
    ("from ressort.base.diagnostics import Span", "ressort.cli.run",
     {"ressort.base.diagnostics"}),
    ("from ressort.catalog import bind, CATALOG", "ressort.cli.run",
     {"ressort.catalog.bind", "ressort.catalog"}),
    ("def f():\n    if True:\n        import ressort.store.hdf5 as h\n", "ressort.cli.run",
     {"ressort.store.hdf5"}),
    ("from . import report\nfrom .options import size\nfrom .. import __version__\n",
     "ressort.cli.run", {"ressort.cli.report", "ressort.cli.options", "ressort"}),
    ("from .schemes import registry\n", "ressort.numerics",
     {"ressort.numerics.schemes.registry"}),
    ("import os\nfrom typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
     "    from ressort.dialects import DialectOptions\n", "ressort.cli.run",
     {"ressort.dialects"}),
], ids=["absolute", "submodule-or-name", "in-a-function", "relative", "relative-package",
        "type-checking"])
def test_the_reader_sees_every_kind_of_import(text, module, expected, tmp_path,
                                              monkeypatch) -> None:
    fake = tmp_path / "module.py"
    if module == "ressort.numerics":
        fake = tmp_path / "__init__.py"
    fake.write_text(text, encoding="utf-8")
    monkeypatch.setitem(MODULES, module, fake)
    assert {edge.target for edge in imports_of(module)} == expected
