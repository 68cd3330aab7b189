"""How deeply a deck nests, measured without recursion, and the limit it may reach.

CPython compiles an expression nested up to about 2 990 levels (``1+1+…+1`` with 2 990
terms, as many unary minus, ``not``, ``**``, ``[0]`` or conditional expressions) and
refuses deeper ones. Ressort accepts the same depth — every later pass (dialect rules,
validation, the interpreter) walks the tree recursively, under the interpreter stack
that ``ressort.interpreter.pipeline`` raises for this — and reports deeper decks here,
before any of those passes, as ``E-TOO-DEEP`` at the expression that is too deep.
"""

from __future__ import annotations

from ressort.base.diagnostics import Diagnostic
from ressort.syntax import ast

#: nodes on a path from a statement of the deck down to a leaf (CPython 3.11: about 2 990)
MAX_DEPTH = 2995


def nesting_problem(node: ast.Node, limit: int = MAX_DEPTH) -> Diagnostic | None:
    """``E-TOO-DEEP`` at the outermost expression whose nesting exceeds ``limit``, or None."""
    stack: list[tuple[ast.Node, int, ast.Node | None]] = [(node, 0, None)]
    while stack:
        current, depth, statement_child = stack.pop()
        if depth > limit:
            where = statement_child or current
            return Diagnostic(
                "E-TOO-DEEP", f"this expression is nested more than {limit:,} levels deep",
                where.span, hint="Python itself refuses such a deck; split the expression "
                "with intermediate variables")
        for child in _children(current):
            top = statement_child
            if top is None and isinstance(child, ast.Expr):
                top = child
            elif isinstance(child, ast.Stmt):
                top = None
            stack.append((child, depth + 1, top))
    return None


_FIELDS: dict[type, tuple[str, ...]] = {}


def _children(node: ast.Node) -> list[ast.Node]:
    """The direct children of ``node`` (as ``ast.iter_child_nodes``, field names cached)."""
    kind = type(node)
    names = _FIELDS.get(kind)
    if names is None:
        names = _FIELDS[kind] = tuple(n for n in node.__dataclass_fields__ if n != "span")
    children: list[ast.Node] = []
    for name in names:
        value = getattr(node, name)
        if isinstance(value, ast.Node):
            children.append(value)
        elif isinstance(value, list):
            children.extend(item for item in value if isinstance(item, ast.Node))
    return children
