"""Static check of the safe subset: what the interpreter will refuse, found before running.

The grammar accepts all of Python 3 so that real decks parse; the interpreter runs only
assignments, expressions, ``for`` over sequences, ``if``, simple ``def``/``return``,
``assert``, ``pass`` and harmless imports. Everything else is reported here, in the same
pass as the catalog validation, so that a deck never fails half-way for this reason.
"""

from __future__ import annotations

import difflib

from ressort.base.diagnostics import Diagnostic
from ressort.catalog.static import DECK_BUILTINS, PYTHON_BUILTINS, bound_names
from ressort.expressions.evaluate import BUILTIN_FUNCTIONS, CONSTANT_NAMES, MATH_NAMES
from ressort.syntax import ast

# Imports that real decks carry and that change nothing for us: the reference code's
# own command modules (their names are our catalog) and the math module.
HARMLESS_MODULES = ("Accas", "Cata", "Noyau", "Macro", "code_aster", "Utilitai", "math")

#: names the interpreter gives a deck besides its own: math, the builtins it runs, _F...
_PROVIDED = set(MATH_NAMES) | set(BUILTIN_FUNCTIONS) | set(CONSTANT_NAMES) | {
    "_F", "CO", "print"}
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
    ast.Delete: "'del' is not supported (use DETRUIRE for concepts)",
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


def unsupported_constructs(module: ast.Module) -> list[Diagnostic]:
    """One diagnostic per construct the interpreter cannot run (outermost ones only)."""
    found: list[Diagnostic] = []
    walker = _Walker(module, found)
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

    def __init__(self, module: ast.Module, found: list[Diagnostic]):
        self.found = found
        self.fin_seen = False
        self.deck_names = bound_names(module.body, deep=True)
        self.math_aliases = {alias.asname or "math" for statement in ast.walk(module)
                             if isinstance(statement, ast.Import)
                             for alias in statement.names if alias.name == "math"}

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
        if isinstance(node, ast.Assign | ast.AugAssign | ast.AnnAssign):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for target in targets:
                for part in ast.walk(target):
                    if isinstance(part, ast.Attribute | ast.Subscript):
                        self.report("assignment to an attribute or an item is not supported",
                                    part)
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
        self.report("attribute access (methods of concepts or modules) is not supported",
                    node)
        return True


def _has_surrogate(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return True
    return False


def _is_fin(statement: ast.Stmt) -> bool:
    return (isinstance(statement, ast.ExprStmt) and isinstance(statement.value, ast.Call)
            and isinstance(statement.value.func, ast.Name) and statement.value.func.id == "FIN")


