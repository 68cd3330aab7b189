"""Static validation with the mesh: names of groups, cells and nodes, before anything runs.

The catalog validation knows keywords and types, not the mesh: a CHOC on a node group
that does not exist used to pass ``check`` and stop the run only when DYNA_VIBRA came,
after every earlier command had run. With the mesh file at hand (the ``.export``'s unit
20, ``--mesh``, or the deck's sibling ``.mail``) this pass follows the deck's mesh
commands — the real LIRE_MAILLAGE, DEFI_GROUP and CREA_MAILLAGE implementations, fed
with the literal arguments of the deck — and checks every ``GROUP_MA``, ``GROUP_NO``, ``MAILLE``,
``NOEUD`` (and their ``_1``/``_2`` forms) that the commands name, wherever they are
(AFFE_MODELE, AFFE_CARA_ELEM, AFFE_CHAR_MECA / DDL_IMPO, DYNA_VIBRA / CHOC, TEST_RESU…),
and that a discrete characteristic (``K_T_D_N``…) goes on cells of its kind (``_N``: one
node, POI1; ``_L``: two nodes, SEG2). The diagnostics are those the run would give, at
the same keyword.

Only what the text tells for sure is checked: the top-level statements in order, names
and values written as literals (or top-level variables holding literals). A DEFI_GROUP
whose arguments are computed, or one inside a loop or a condition, makes the groups of
its mesh uncertain, and unknown group names are then no longer reported.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, cast

from ressort.base.diagnostics import DeckError, Diagnostic
from ressort.base.records import record
from ressort.commands.context import CommandCall, MeshCache, RunContext
from ressort.syntax import ast

if TYPE_CHECKING:
    from ressort.store.hdf5 import ResultsStore

_UNKNOWN = object()
MESH_KEYWORDS = {
    "GROUP_MA": ("cell group", "E-MESH-UNKNOWN-GROUP"),
    "GROUP_NO": ("node group", "E-MESH-UNKNOWN-GROUP"),
    "MAILLE": ("cell", "E-MESH-UNKNOWN-CELL"),
    "NOEUD": ("node", "E-MESH-UNKNOWN-NODE"),
}
SKIPPED_COMMANDS = frozenset({"DEFI_GROUP", "LIRE_MAILLAGE", "DETRUIRE", "CREA_MAILLAGE",
                              "PRE_IDEAS"})


@dataclass
class _MeshState:
    mesh: Any  # ressort.base.concepts.Mesh
    groups_certain: bool = True


def check_with_mesh(module: ast.Module, units: dict[int, Path],
                    mesh_cache: MeshCache | None = None,
                    faulty: Iterable[Diagnostic] = ()) -> list[Diagnostic]:
    """The mesh diagnostics of a (modern) deck: names the mesh does not have, and a
    LIRE_MAILLAGE whose unit has no file attached or names a file that does not exist
    (E-UNIT, as the run would say). ``mesh_cache``: where the meshes read are kept for
    the run that follows. ``faulty``: the errors the catalog found — a command call
    holding one is left unchecked (its arguments are not what its implementation
    expects), so that mesh errors elsewhere are reported in the same pass."""
    return _MeshCheck(module, units, mesh_cache, faulty).run()


class _NoResults:
    """The results store of the check's context. The check runs LIRE_MAILLAGE and
    DEFI_GROUP for real, and they keep no results: any use of this store is a bug, and
    fails loudly. Not an in-memory ``ResultsStore``: ``ressort check`` would then load
    HDF5, a tenth of its time."""

    def __getattr__(self, name: str) -> NoReturn:
        raise AssertionError(f"the check against the mesh keeps no results (store.{name})")


class _MeshCheck:
    def __init__(self, module: ast.Module, units: dict[int, Path],
                 mesh_cache: MeshCache | None = None, faulty: Iterable[Diagnostic] = ()):
        self.module = module
        self.faulty = [d.span for d in faulty if d.is_error and d.span is not None]
        self.ctx = RunContext(deck_path=Path(module.span.file if module.span else "<deck>"),
                              store=cast("ResultsStore", _NoResults()), units=dict(units),
                              mesh_cache={} if mesh_cache is None else mesh_cache)
        self.meshes: dict[str, _MeshState] = {}
        self.models: dict[str, str] = {}  # model name → mesh name
        self.literals: dict[str, Any] = {}
        self.diagnostics: list[Diagnostic] = []
        self.nested_defi_group = self._nested()
        self.skeletons = any(isinstance(node, ast.Call) and _name(node.func) in
                             ("DEFI_SQUELETTE", "CREA_ELEM_SSD")
                             for node in ast.walk(module))
        self.converted: dict[int, str] = {}  # unit → native mesh text PRE_IDEAS would write
        # concepts on a mesh this pass cannot know: made by a command Ressort does not have
        # (a skeleton, a restitution on it), or by a command that takes one of them
        self.elsewhere: set[str] = set()
        self.produced: set[int] = set()  # units an earlier command writes (PRE_IDEAS)

    def _nested(self) -> bool:
        """A DEFI_GROUP inside a loop, a condition or a function (groups then uncertain)."""
        for statement in self.module.body:
            if isinstance(statement, (ast.ExprStmt, ast.Assign)):
                continue
            for node in ast.walk(statement):
                if isinstance(node, ast.Call) and _name(node.func) == "DEFI_GROUP":
                    return True
        return False

    def run(self) -> list[Diagnostic]:
        for statement in self.module.body:
            call, target = _command_of(statement)
            if call is None:
                if isinstance(statement, ast.Assign) and len(statement.targets) == 1 \
                        and isinstance(statement.targets[0], ast.Name):
                    self.literals[statement.targets[0].id] = self.literal(statement.value)
                continue
            name = _name(call.func)
            if name == "FIN":
                break
            if self._on_unknown_mesh(name, call, target):
                continue
            try:
                self.command(name, call, target, faulty=self._holds_an_error(call))
            except DeckError as error:
                self.diagnostics.extend(error.diagnostics)
        return self.diagnostics

    def _on_unknown_mesh(self, name: str, call: ast.Call, target: str | None) -> bool:
        """Whether a command's names refer to a mesh this pass does not know: a command
        the catalog does not have (its outputs, the assigned one and its ``CO("NAME")``
        ones, go on a mesh of its own, such as DEFI_SQUELETTE's), or one that takes a
        concept made so. Its outputs are then on that unknown mesh too, and its names
        are not checked: the unknown command is the one diagnostic, not every node name
        of the results restored on its skeleton."""
        from ressort import catalog

        if name in catalog.CATALOG and not (_concepts_in(call) & self.elsewhere):
            return False
        self.elsewhere |= _outputs_of(call) | ({target} if target else set())
        return True

    def _holds_an_error(self, call: ast.Call) -> bool:
        span = call.span
        if span is None:
            return False
        start, end = (span.line, span.col), (span.end_line, span.end_col)
        return any(start <= (e.line, e.col) < end and e.file == span.file
                   for e in self.faulty)

    # ------------------------------------------------------------------ commands

    def command(self, name: str, call: ast.Call, target: str | None,
                faulty: bool = False) -> None:
        """Check one command call; of a ``faulty`` one (the catalog found an error in
        it) only which mesh a model is on is noted: nothing of it is run or checked."""
        from ressort.interpreter.execution import keyword_spans

        self.ctx.call = CommandCall(name, call.span, target, keyword_spans(name, call))
        args = {k.name: self.literal(k.value) for k in call.keywords if k.name}
        if faulty:
            if name == "AFFE_MODELE":
                self._note_model(args, target)
            return
        if name == "LIRE_MAILLAGE":
            self.read_mesh(args, target)
        elif name == "DEFI_GROUP":
            self.define_groups(args, target)
        elif name == "CREA_MAILLAGE":
            self.create_mesh(args, target)
        elif name == "PRE_IDEAS":
            self.convert(args)
        elif name == "AFFE_MODELE":
            self._note_model(args, target)
        if name in SKIPPED_COMMANDS:
            return
        state = self.mesh_for(args)
        if state is None:
            return
        for path, keyword, value_node, occurrence in _keywords(name, call):
            self.check_names(state, path, keyword, value_node)
            if name == "AFFE_CARA_ELEM" and keyword == "CARA" and occurrence is not None:
                self.check_cara(state, path, value_node, occurrence)
            if keyword in ("GROUP_MA", "MAILLE") and "/ CHOC[" in path:
                self.check_choc_cells(state, path, keyword, value_node)

    def _note_model(self, args: dict[str, Any], target: str | None) -> None:
        mesh = args.get("MAILLAGE")
        if target is not None and isinstance(mesh, _Concept) and mesh.name in self.meshes:
            self.models[target] = mesh.name

    def convert(self, args: dict[str, Any]) -> None:
        """PRE_IDEAS: its universal file converted in memory (nothing written), so that
        the LIRE_MAILLAGE of its output unit is checked against the mesh it gives."""
        from ressort.formats.ideas import native_text, read_universal
        from ressort.syntax.source import read_source

        source, target = args.get("UNITE_IDEAS", 19), args.get("UNITE_MAILLAGE", 20)
        if not isinstance(source, int) or not isinstance(target, int):
            return
        self.produced.add(target)  # written by the run: not an input to find now
        path = self.ctx.units.get(source)
        if path is None or not Path(path).exists():
            return  # the run says what is missing
        self.converted[target] = native_text(read_universal(read_source(path)))

    def read_mesh(self, args: dict[str, Any], target: str | None) -> None:
        from ressort.base.diagnostics import SourceText
        from ressort.commands.mesh import lire_maillage
        from ressort.formats.mail import parse_mesh

        unit = args.get("UNITE", 20)
        if isinstance(unit, int) and not isinstance(unit, bool) and unit not in self.produced:
            self.ctx.unit_path(unit, "mesh file")  # E-UNIT: no file attached, or none there
        if target is None or any(v is _UNKNOWN for v in args.values()):
            return
        if isinstance(unit, int) and unit in self.converted:
            mesh = parse_mesh(SourceText(f"<PRE_IDEAS unit {unit}>", self.converted[unit]))
            mesh.name = target
            self.meshes[target] = _MeshState(mesh, groups_certain=not self.nested_defi_group)
            return
        if args.get("FORMAT", "ASTER") not in ("ASTER", "IDEAS") \
                or not isinstance(unit, int) or unit in self.produced:
            return  # a MED mesh is read by the run; nothing to check names against
        self.meshes[target] = _MeshState(lire_maillage(args, self.ctx),
                                         groups_certain=not self.nested_defi_group)

    def define_groups(self, args: dict[str, Any], target: str | None) -> None:
        from ressort.commands.mesh import defi_group

        mesh = args.get("MAILLAGE")
        state = self.meshes.get(mesh.name) if isinstance(mesh, _Concept) else None
        if state is None:
            return
        if _has_unknown(args):
            state.groups_certain = False  # computed names: the groups are no longer known
            return
        factors = {key: _occurrences(value) for key, value in args.items()
                   if key.startswith(("CREA_GROUP", "DETR_GROUP"))}
        before = (dict(state.mesh.groups_ma), dict(state.mesh.groups_no))
        try:
            defi_group({**args, **factors, "MAILLAGE": state.mesh}, self.ctx)
        except DeckError:  # reported; the groups it would make are unknown from here on
            state.mesh.groups_ma, state.mesh.groups_no = before
            state.groups_certain = False
            raise
        if target is not None and target != mesh.name:
            self.meshes[target] = state

    def create_mesh(self, args: dict[str, Any], target: str | None) -> None:
        """CREA_MAILLAGE run for real on the literal arguments: the new mesh's names
        (its POI1 cells and their groups) are checked in the commands after it."""
        from ressort.commands.mesh import crea_maillage

        mesh = args.get("MAILLAGE")
        state = self.meshes.get(mesh.name) if isinstance(mesh, _Concept) else None
        if state is None or target is None:
            return
        if _has_unknown(args) or not state.groups_certain:
            self.meshes[target] = _MeshState(state.mesh, groups_certain=False)
            return
        factors = {key: _occurrences(value) for key, value in args.items()
                   if key == "CREA_POI1"}
        try:
            made = crea_maillage({**args, **factors, "MAILLAGE": state.mesh}, self.ctx)
        except DeckError:
            self.meshes[target] = _MeshState(state.mesh, groups_certain=False)
            raise
        self.meshes[target] = _MeshState(made)

    def mesh_for(self, args: dict[str, Any]) -> _MeshState | None:
        """The mesh a command's names refer to: its MAILLAGE, its MODELE's, or the only one."""
        for key in ("MAILLAGE", "MODELE"):
            value = args.get(key)
            if isinstance(value, _Concept):
                name = self.models.get(value.name, value.name)
                return self.meshes.get(name)
        states = {id(s): s for s in self.meshes.values()}
        if self.skeletons:  # results on a skeleton (DEFI_SQUELETTE) name its own nodes
            return None
        return next(iter(states.values())) if len(states) == 1 else None

    # ------------------------------------------------------------------ checks

    def check_names(self, state: _MeshState, path: str, keyword: str,
                    value_node: ast.Expr) -> None:
        from ressort.commands.selection import suggestion

        stem = _stem(keyword)
        if stem is None:
            return
        what, code = MESH_KEYWORDS[stem]
        if what.endswith("group") and not state.groups_certain:
            return
        known = self.known(state.mesh, stem)
        for name in _names(self.literal(value_node)):
            if name not in known:
                close = suggestion(name, known)
                hint = (f"did you mean '{close}'?" if close else
                        f"the mesh has: {', '.join(sorted(known)[:12])}" if known else
                        f"the mesh has no {what}s" if what.endswith("group") else None)
                self.diagnostics.append(Diagnostic(
                    code, f"{what} '{name}' does not exist in the mesh", value_node.span,
                    hint=hint, path=path))

    @staticmethod
    def known(mesh: Any, stem: str) -> set[str]:
        if stem == "GROUP_MA":
            return set(mesh.groups_ma)
        if stem == "GROUP_NO":
            return set(mesh.groups_no)
        return set(mesh.cell_names if stem == "MAILLE" else mesh.node_names)

    def check_cara(self, state: _MeshState, path: str, value_node: ast.Expr,
                   occurrence: ast.Call) -> None:
        """A discrete characteristic on cells of another kind (K_T_D_N on a SEG2...)."""
        from ressort.commands import discrete

        cara = discrete.kind(str(self.literal(value_node)))
        if cara is None:
            return
        mesh = state.mesh
        cells: list[int] = []
        for keyword in occurrence.keywords:
            values = _names(self.literal(keyword.value))
            if keyword.name == "GROUP_MA" and state.groups_certain:
                cells += [c for g in values if g in mesh.groups_ma for c in mesh.groups_ma[g]]
            elif keyword.name == "MAILLE":
                lookup = {n: i for i, n in enumerate(mesh.cell_names)}
                cells += [lookup[c] for c in values if c in lookup]
        wrong = [c for c in cells if len(mesh.cell_nodes[c]) != cara.nodes]
        if wrong:
            first = wrong[0]
            self.diagnostics.append(Diagnostic(
                "E-CARA-ELEMENT", f"{cara.name} is for {cara.nodes}-node elements; "
                f"{len(wrong)} of the cells given are not (first: {mesh.cell_types[first]} "
                f"cell {mesh.cell_names[first]})", value_node.span,
                hint="_N kinds go on POI1 cells or nodes, _L kinds on SEG2 cells", path=path))

    def check_choc_cells(self, state: _MeshState, path: str, keyword: str,
                         value_node: ast.Expr) -> None:
        """A CHOC placed by cells: each must be a SEG2 (its two nodes are the link's),
        the rule the run applies (commands/dynamics.py ``cell_links``). Unknown names
        are reported by ``check_names``; only the cells that exist are looked at here."""
        from ressort.commands.dynamics import cell_links

        if keyword == "GROUP_MA" and not state.groups_certain:
            return
        known = self.known(state.mesh, keyword)
        names = tuple(n for n in _names(self.literal(value_node)) if n in known)
        _, problem = cell_links({keyword: names}, state.mesh)
        if problem is not None:
            _, message, hint = problem
            self.diagnostics.append(Diagnostic("E-DYNA-CHOC-CELL", message, value_node.span,
                                               hint=hint, path=path))

    # ------------------------------------------------------------------ literals

    def literal(self, node: ast.Expr) -> Any:
        """The value a literal spells (strings, numbers, tuples, _F(...) as a dict, a
        concept name as _Concept); _UNKNOWN for anything the run alone can tell."""
        if isinstance(node, ast.Constant):
            return node.value
        if isinstance(node, ast.UnaryOp) and node.op == "-":
            inner = self.literal(node.operand)
            return -inner if isinstance(inner, (int, float)) else _UNKNOWN
        if isinstance(node, (ast.Tuple, ast.List)):
            return tuple(self.literal(e) for e in node.elts)
        if isinstance(node, ast.Call) and _name(node.func) == "_F":
            return {k.name: self.literal(k.value) for k in node.keywords if k.name}
        if isinstance(node, ast.Name):
            if node.id in self.literals:
                return self.literals[node.id]
            return _Concept(node.id)
        return _UNKNOWN


@record(frozen=True)
class _Concept:
    """A name the deck passes (a concept, or a variable this pass does not know)."""

    name: str


def _name(func: ast.Expr) -> str:
    return func.id if isinstance(func, ast.Name) else ""


def _command_of(statement: ast.Stmt) -> tuple[ast.Call | None, str | None]:
    """The command call of a top-level statement and the name it binds, if any."""
    if isinstance(statement, ast.ExprStmt) and isinstance(statement.value, ast.Call):
        return statement.value, None
    if isinstance(statement, ast.Assign) and isinstance(statement.value, ast.Call) \
            and _name(statement.value.func).isupper():
        target = statement.targets[0] if len(statement.targets) == 1 else None
        return statement.value, target.id if isinstance(target, ast.Name) else None
    return None, None


def _keywords(command: str, call: ast.Call,
              ) -> Iterator[tuple[str, str, ast.Expr, ast.Call | None]]:
    """(path, keyword, value node, enclosing _F occurrence) of every keyword of a call."""
    def visit(prefix: str, keywords: list[ast.Keyword], occurrence: ast.Call | None):
        for keyword in keywords:
            if keyword.name is None:
                continue
            path = f"{prefix} / {keyword.name}"
            items = (keyword.value.elts if isinstance(keyword.value, (ast.Tuple, ast.List))
                     else [keyword.value])
            factors = [i for i in items if isinstance(i, ast.Call) and _name(i.func) == "_F"]
            if factors:
                for number, factor in enumerate(factors, start=1):
                    yield from visit(f"{path}[{number}]", factor.keywords, factor)
            else:
                yield path, keyword.name, keyword.value, occurrence

    yield from visit(command, call.keywords, None)


def _concepts_in(call: ast.Call) -> set[str]:
    """The names a call's keywords pass (concepts or variables), at any depth."""
    return {node.id for keyword in call.keywords for node in ast.walk(keyword.value)
            if isinstance(node, ast.Name)}


def _outputs_of(call: ast.Call) -> set[str]:
    """The ``CO("NAME")`` outputs written in a call."""
    return {node.args[0].value for node in ast.walk(call)
            if isinstance(node, ast.Call) and _name(node.func) == "CO" and len(node.args) == 1
            and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)}


def _stem(keyword: str) -> str | None:
    """GROUP_MA, GROUP_NO, MAILLE or NOEUD for those keywords and their _1/_2 forms."""
    for stem in MESH_KEYWORDS:
        if keyword == stem or keyword in (f"{stem}_1", f"{stem}_2"):
            return stem
    return None


def _names(value: Any) -> list[str]:
    """The literal names of a keyword value (nothing when it is computed)."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, tuple):
        return [v for v in value if isinstance(v, str)]
    return []


def _occurrences(value: Any) -> list[dict[str, Any]]:
    if isinstance(value, dict):
        return [value]
    if isinstance(value, tuple):
        return [v for v in value if isinstance(v, dict)]
    return []


def _has_unknown(value: Any) -> bool:
    if value is _UNKNOWN:
        return True
    if isinstance(value, dict):
        return any(_has_unknown(v) for k, v in value.items() if k != "MAILLAGE"
                   and k != "reuse")
    if isinstance(value, tuple):
        return any(_has_unknown(v) for v in value)
    return isinstance(value, _Concept)
