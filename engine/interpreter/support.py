"""Static check of the safe subset: what the interpreter will refuse, found before running.

The grammar accepts all of Python 3 so that real decks parse; the interpreter runs only
assignments, expressions, ``for`` over sequences, ``if``, simple ``def``/``return``,
``assert``, ``pass`` and harmless imports. Everything else is reported here, in the same
pass as the catalog validation, so that a deck never fails half-way for this reason.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field

from ressort.base.diagnostics import Diagnostic
from ressort.catalog.static import DECK_BUILTINS, PYTHON_BUILTINS, bound_names
from ressort.expressions import arrays
from ressort.expressions.concept_methods import CONCEPT_METHOD_NAMES
from ressort.expressions.evaluate import BUILTIN_FUNCTIONS, CONSTANT_NAMES, MATH_NAMES
from ressort.expressions.methods import ALL_METHODS
from ressort.expressions.modules import OPAQUE_MODULES, PRELOADED_MODULES
from ressort.syntax import ast

# Imports that real decks carry and that change nothing for us: the reference code's
# own command modules (their names are our catalog) and the math module.
HARMLESS_MODULES = ("Accas", "Cata", "Noyau", "Macro", "code_aster", "Utilitai", "math",
                    *OPAQUE_MODULES)

#: names the interpreter gives a deck besides its own: math, the builtins it runs, _F...
_PROVIDED = set(MATH_NAMES) | set(BUILTIN_FUNCTIONS) | set(CONSTANT_NAMES) | {
    "_F", "CO", "print", "INCLUDE", *PRELOADED_MODULES}
#: Python builtins that the validation lets a deck name (the other ones are undefined
#: names there) but that the interpreter does not give it
_WITHHELD_BUILTINS = PYTHON_BUILTINS - _PROVIDED
#: the deck language's own names that the validation knows (INCLUDE) but that the
#: interpreter does not run yet: refused here, as the run would, so check and run agree
_WITHHELD_DECK_NAMES = DECK_BUILTINS - _PROVIDED

_STATEMENTS_NOT_SUPPORTED = {
    ast.While: "'while' loops are not supported (use 'for' over a range or a list)",
    ast.With: "'with' blocks are not supported",
    ast.Try: "'try' blocks are not supported",
    ast.ClassDef: "class definitions are not supported",
    ast.Raise: "'raise' is not supported",
    ast.Global: "'global'/'nonlocal' is not supported",
    ast.Match: "'match' statements are not supported",
    ast.AnnAssign: "annotated assignments are not supported",
    ast.Break: "'break' is not supported",
    ast.Continue: "'continue' is not supported",
}

_EXPRESSIONS_NOT_SUPPORTED = {
    ast.Lambda: "lambda expressions are not supported",
    ast.FString: "f-strings are not supported",
    ast.DictComp: "dict comprehensions are not supported",
    ast.NamedExpr: "assignment expressions (:=) are not supported",
    ast.Yield: "'yield' is not supported",
    ast.Await: "'await' is not supported",
}

HINT = ("Ressort runs a safe subset of the deck language: assignments, arithmetic, "
        "for-loops over ranges or lists, if/else, simple functions; see README")

#: Python 2 dict methods (sdnl105d): refused with their own reason, the dict order
_PYTHON2_DICT_METHODS = frozenset({"iteritems", "iterkeys", "itervalues", "has_key"})


@dataclass
class ModuleAliases:
    """The names a deck gave its imported modules (``import numpy as NP``): kept from one
    command file of a session to the next, and into the files they INCLUDE."""

    math: set[str] = field(default_factory=set)
    numpy: dict[str, str] = field(default_factory=dict)  # alias → 'numpy' | 'numpy.linalg'
    opaque: dict[str, str] = field(default_factory=lambda: {"aster": "aster"})


def unsupported_constructs(module: ast.Module,
                           aliases: ModuleAliases | None = None) -> list[Diagnostic]:
    """One diagnostic per construct the interpreter cannot run (outermost ones only).
    ``aliases``: the module names the files before this one bound (updated with its own)."""
    found: list[Diagnostic] = []
    walker = _Walker(module, found, aliases if aliases is not None else ModuleAliases())
    for statement in module.body:
        if walker.fin_seen:
            break  # the reference code ignores everything after FIN()
        walker.check(statement)
        walker.fin_seen = _is_fin(statement)
    return found


def import_problem(node: ast.Import | ast.ImportFrom) -> Diagnostic | None:
    """Why the interpreter refuses this import, or None: only math (its public names)
    and the reference code's command modules may be imported."""
    modules = [alias.name for alias in node.names] if isinstance(node, ast.Import) \
        else [node.module or ""]
    for module in modules:
        if module.startswith("numpy"):
            if module not in arrays.MODULES:
                return Diagnostic("E-NUMPY", f"'{module}' is not part of the numpy a deck "
                                  "may use", node.span, hint="import numpy (or numpy.linalg)"
                                  "; the names allowed are listed in docs/language.md")
            if isinstance(node, ast.ImportFrom):
                for alias in node.names:
                    if alias.name != "*" and alias.name not in arrays.MODULES[module].names:
                        return Diagnostic("E-NUMPY", f"'{alias.name}' is not among the "
                                          f"{module} names a deck may use", node.span,
                                          hint="see docs/language.md (numpy)")
            continue
        if module.split(".")[0] in OPAQUE_MODULES:
            if isinstance(node, ast.ImportFrom) or module not in OPAQUE_MODULES:
                return Diagnostic("E-NOT-SUPPORTED", f"nothing of the module '{module}' is "
                                  "available in a deck", node.span,
                                  hint=f"'import {module.split('.')[0]}' alone is accepted "
                                       "(real decks carry it unused); its names are not")
            continue
        if module.startswith("math."):
            return Diagnostic("E-IMPORT", f"there is no module '{module}'", node.span,
                              hint="import math, then write math.sqrt(2.)")
        if not any(module == m or module.startswith(m + ".") for m in HARMLESS_MODULES):
            return Diagnostic("E-NOT-SUPPORTED", f"importing '{module}' is not supported",
                              node.span, hint="decks may import math and the command "
                                              "modules of the reference code only")
    if isinstance(node, ast.ImportFrom) and node.module == "math":
        for alias in node.names:
            if alias.name != "*" and alias.name not in MATH_NAMES:
                return Diagnostic("E-IMPORT", f"cannot import '{alias.name}' from math",
                                  node.span, hint=_math_hint(alias.name))
    return None


def _math_hint(name: str) -> str:
    close = difflib.get_close_matches(name, list(MATH_NAMES), n=1)
    if close and not name.startswith("_"):
        return f"did you mean '{close[0]}'?"
    return "decks may use the public names of math only (pi, sqrt, cos...)"


class _Walker:
    """The walk of ``unsupported_constructs``: knows which names the deck binds (a deck
    may define its own ``type``) and which of them name the math module."""

    def __init__(self, module: ast.Module, found: list[Diagnostic], aliases: ModuleAliases):
        self.found = found
        self.fin_seen = False
        self.deck_names = bound_names(module.body, deep=True)
        imports = [alias for statement in ast.walk(module) if isinstance(statement, ast.Import)
                   for alias in statement.names]
        aliases.math |= {alias.asname or "math" for alias in imports if alias.name == "math"}
        # ``import numpy.linalg`` binds numpy; ``import numpy.linalg as LA`` the linalg
        aliases.numpy.update({alias.asname or "numpy": alias.name if alias.asname
                              else "numpy" for alias in imports
                              if alias.name in arrays.MODULES})
        aliases.opaque.update({alias.asname or alias.name: alias.name for alias in imports
                               if alias.name in OPAQUE_MODULES})
        self.math_aliases = aliases.math
        self.numpy_aliases = aliases.numpy
        self.opaque_aliases = aliases.opaque

    def report(self, message: str, node: ast.Node, code: str = "E-NOT-SUPPORTED",
               hint: str | None = HINT) -> None:
        self.found.append(Diagnostic(code, message, node.span, hint=hint))

    def check(self, node: ast.Node) -> None:
        stack = [node]
        while stack:
            current = stack.pop()
            if not self._refused(current):
                stack.extend(reversed(list(ast.iter_child_nodes(current))))

    def _refused(self, node: ast.Node) -> bool:
        """Report ``node`` if the interpreter cannot run it; True: do not look inside."""
        for kinds in (_STATEMENTS_NOT_SUPPORTED, _EXPRESSIONS_NOT_SUPPORTED):
            message = kinds.get(type(node))
            if message is not None:
                self.report(message, node)
                return True
        if isinstance(node, (ast.For, ast.Comprehension)) and getattr(node, "is_async", False):
            self.report("async loops are not supported", node, hint=None)
            return True
        if isinstance(node, ast.FunctionDef) and (node.decorators or node.is_async):
            self.report("decorated or async functions are not supported", node)
            return True
        if isinstance(node, ast.Import | ast.ImportFrom):
            problem = import_problem(node)
            if problem is not None:
                self.found.append(problem)
            return True
        if isinstance(node, ast.Assign | ast.AugAssign | ast.AnnAssign | ast.Delete):
            targets = node.targets if isinstance(node, ast.Assign | ast.Delete) \
                else [node.target]
            for target in targets:
                for part in _target_parts(target):
                    if isinstance(part, ast.Attribute):
                        self.report("assignment to an attribute is not supported (items of "
                                    "a deck's lists and arrays may be assigned)", part)
                        return True
        if isinstance(node, ast.Attribute):
            return self._attribute(node)
        if isinstance(node, ast.Name) and node.id in _WITHHELD_BUILTINS \
                and node.id not in self.deck_names:
            self.report(f"the Python builtin '{node.id}' is not available in a deck", node)
            return True
        if isinstance(node, ast.Name) and node.id in _WITHHELD_DECK_NAMES \
                and node.id not in self.deck_names:
            self.report(f"{node.id} is not supported by Ressort yet: the run would stop "
                        "there", node, hint="write the included commands into the deck")
            return True
        if isinstance(node, ast.Constant) and isinstance(node.value, str) \
                and _has_surrogate(node.value):
            self.report("a string holds a lone surrogate (\\ud800-\\udfff), which no "
                        "file can store", node, code="E-STRING-SURROGATE",
                        hint="write the character itself, or its \\U escape if it has one")
            return True
        return False

    def _attribute(self, node: ast.Attribute) -> bool:
        base = node.value
        if isinstance(base, ast.Name) and base.id in self.math_aliases:
            if node.attr not in MATH_NAMES:
                self.report(f"math has no public name '{node.attr}'", node, code="E-IMPORT",
                            hint=_math_hint(node.attr))
            return True
        view = self._numpy_view(base)
        if view is not None:
            if node.attr not in view.names:
                self.report(f"'{node.attr}' is not among the {view.name} names a deck may "
                            "use", node, code="E-NUMPY", hint=_numpy_hint(node.attr, view))
            return True
        if isinstance(base, ast.Name) and base.id in self.opaque_aliases:
            if not (self.opaque_aliases[base.id] == "aster" and node.attr == "getvectjev"):
                self.report(f"nothing of the module {self.opaque_aliases[base.id]} is "
                            f"available in a deck ({node.attr})", node,
                            hint="aster.getvectjev('NAME.VALE') of a function is the one "
                                 "such name a deck may use")
            return True
        if node.attr in ALL_METHODS | arrays.ARRAY_ATTRIBUTES | CONCEPT_METHOD_NAMES:
            return False  # a method of the deck's own value: the run checks its type
        if node.attr in _PYTHON2_DICT_METHODS:
            self.report(f"'{node.attr}' is a Python 2 dict method: Python 2 iterated a dict "
                        "in the order of its hash table, which Ressort's dicts (insertion "
                        "order) do not reproduce", node,
                        hint="iterate the keys in an order the deck fixes (a list), or use "
                             "items() / keys() / values() / 'in' where the order does not "
                             "matter")
            return True
        self.report("attribute access (methods of concepts or modules) is not supported",
                    node, hint="decks may call the methods of their own lists, dicts, "
                               "strings and arrays listed in docs/language.md")
        return True

    def _numpy_view(self, node: ast.Expr) -> arrays.NumpyView | None:
        """The numpy view ``node`` names statically (``NP``, ``numpy.linalg``, ``LA``)."""
        if isinstance(node, ast.Name):
            module = self.numpy_aliases.get(node.id)
            return arrays.MODULES[module] if module else None
        if isinstance(node, ast.Attribute):
            outer = self._numpy_view(node.value)
            inner = outer.names.get(node.attr) if outer is not None else None
            return inner if isinstance(inner, arrays.NumpyView) else None
        return None


def _target_parts(target: ast.Expr) -> list[ast.Expr]:
    """The outermost targets of an assignment: unpacked names, items, attributes."""
    if isinstance(target, ast.Tuple | ast.List):
        return [part for element in target.elts for part in _target_parts(element)]
    if isinstance(target, ast.Starred):
        return _target_parts(target.value)
    return [target]


def _numpy_hint(name: str, view: arrays.NumpyView) -> str:
    close = difflib.get_close_matches(name, list(view.names), n=1)
    listed = "the numpy names a deck may use are listed in docs/language.md"
    return f"did you mean '{close[0]}'? ({listed})" if close else listed


def _has_surrogate(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return True
    return False


def _is_fin(statement: ast.Stmt) -> bool:
    return (isinstance(statement, ast.ExprStmt) and isinstance(statement.value, ast.Call)
            and isinstance(statement.value.func, ast.Name) and statement.value.func.id == "FIN")


