"""``a / b`` between integers: Python 2 floor-divided (``1/2`` is 0), Python 3 does not.

The reference code's decks ran under Python 2 up to 2013 and its printed values were
computed so (dialects.md §3: a factor written as the integer ratio one over three is 0
in five decks of the 2013 suite, and 32 more divide integers exactly where an integer
keyword then expects an int). A deck read as Python 2 (the default, ``--python 2``)
therefore keeps floor division, and the ``py2-division`` rule writes it as ``//`` where
the deck's text shows both operands to be integers, so that the upgraded deck says what
it computes in any Python.

"Shows": a static inference, sound but not complete — an integer literal; a name every
assignment of which (anywhere in the deck, flow-insensitively) binds an integer; the
loop variable of ``for i in range(...)``; ``len(...)``, ``int(...)``; ``+ - * // %`` and
``**`` with a non-negative literal exponent of integers; ``/`` of integers itself. A
division the inference cannot settle stays ``/``; the interpreter, in Python 2 mode,
still floors it when both values turn out to be integers, with a W-PY2-DIVISION warning
at its location when the two languages would give different values.
"""

from __future__ import annotations

from ressort.dialects.edits import TextEdit
from ressort.dialects.python2 import PYTHON2_ERA, PYTHON2_VALID, tokens
from ressort.dialects.rule import Pass, Rule
from ressort.syntax import ast

_INT_CALLS = frozenset({"len", "int"})
_INT_PRESERVING = frozenset({"+", "-", "*", "//", "%", "/"})


def integer_names(module: ast.Module, nodes: list[ast.Node] | None = None) -> set[str]:
    """Names that only ever hold integers (the greatest fixed point of the inference);
    ``nodes``: the walk of ``module``, when the caller has it."""
    sources: dict[str, list[ast.Expr | None]] = {}

    def bind(target: ast.Expr, value: ast.Expr | None) -> None:
        if isinstance(target, ast.Name):
            sources.setdefault(target.id, []).append(value)
        else:
            for part in ast.walk(target):
                if isinstance(part, ast.Name):
                    sources.setdefault(part.id, []).append(None)

    for node in ast.walk(module) if nodes is None else nodes:
        if isinstance(node, ast.Assign):
            for target in node.targets:
                bind(target, node.value)
        elif isinstance(node, ast.AugAssign):
            combined = ast.BinOp(op=node.op, left=node.target, right=node.value,
                                 span=node.span)
            bind(node.target, combined)
        elif isinstance(node, ast.For):
            ranged = (isinstance(node.iter, ast.Call) and isinstance(node.iter.func, ast.Name)
                      and node.iter.func.id == "range" and not node.iter.keywords)
            if ranged and isinstance(node.target, ast.Name):
                arguments = node.iter.args
                sources.setdefault(node.target.id, []).extend(arguments or [None])
            else:
                bind(node.target, None)
        elif isinstance(node, ast.FunctionDef):
            sources.setdefault(node.name, []).append(None)
            for parameter in node.params.params:  # any value may be passed
                sources.setdefault(parameter.name, []).append(None)
    integers = set(sources)
    changed = True
    while changed:
        changed = False
        for name in list(integers):
            if not all(value is not None and is_integer(value, integers)
                       for value in sources[name]):
                integers.discard(name)
                changed = True
    return integers


def is_integer(node: ast.Expr, integers: set[str]) -> bool:
    """True when ``node`` certainly evaluates to an int (never a bool or a float)."""
    if isinstance(node, ast.Constant):
        return type(node.value) is int
    if isinstance(node, ast.Name):
        return node.id in integers
    if isinstance(node, ast.UnaryOp):
        return node.op in ("-", "+", "~") and is_integer(node.operand, integers)
    if isinstance(node, ast.BinOp):
        if node.op in _INT_PRESERVING:
            return is_integer(node.left, integers) and is_integer(node.right, integers)
        if node.op == "**":
            exponent = node.right
            return (is_integer(node.left, integers) and isinstance(exponent, ast.Constant)
                    and type(exponent.value) is int and exponent.value >= 0)
        return False
    if isinstance(node, ast.Call):
        return (isinstance(node.func, ast.Name) and node.func.id in _INT_CALLS
                and node.func.id not in integers and len(node.args) == 1 and not node.keywords)
    if isinstance(node, ast.IfExp):
        return is_integer(node.body, integers) and is_integer(node.orelse, integers)
    return False


def _operator_position(step: Pass, node: ast.BinOp) -> int | None:
    """The offset of the ``/`` between the two operands (comments and brackets skipped)."""
    left_end = step.region(node.left)[1]
    right_start = step.region(node.right)[0]
    between = step.text[left_end:right_start]
    for token in tokens(between):
        if token.kind == "OP" and token.text == "/":
            return left_end + token.start
    return None


def _division(step: Pass) -> None:
    if step.options.python != 2 or "/" not in step.text:
        return
    divisions = [node for node in step.nodes()
                 if isinstance(node, ast.BinOp) and node.op == "/"]
    if not divisions:
        return
    integers = step.memo.get("integer-names")
    if integers is None:
        integers = step.memo["integer-names"] = integer_names(step.module, step.nodes())
    for node in divisions:
        if not (is_integer(node.left, integers) and is_integer(node.right, integers)):
            continue
        position = _operator_position(step, node)
        if position is None:
            continue
        if step.propose([TextEdit(position, position + 1, "//")], node):
            _warn_if_different(step, node)


def _literal_int(node: ast.Expr) -> int | None:
    """The value of an integer expression made of literals only (``8``, ``-1``, ``2*3``)."""
    if isinstance(node, ast.Constant) and type(node.value) is int:
        return node.value
    if isinstance(node, ast.UnaryOp) and node.op in ("-", "+"):
        value = _literal_int(node.operand)
        return None if value is None else (-value if node.op == "-" else value)
    if isinstance(node, ast.BinOp) and node.op in ("+", "-", "*"):
        left, right = _literal_int(node.left), _literal_int(node.right)
        if left is None or right is None:
            return None
        return left + right if node.op == "+" else left - right if node.op == "-" \
            else left * right
    return None


def _warn_if_different(step: Pass, node: ast.BinOp) -> None:
    """W-PY2-DIVISION where the literal ratio has a different value in Python 3 (``1/3``
    is 0 here, 0.333… there): the rewrite keeps the Python 2 value, visibly."""
    left, right = _literal_int(node.left), _literal_int(node.right)
    if left is None or right is None or right == 0 or left % right == 0:
        return
    step.warn("W-PY2-DIVISION", f"{step.text_of(node)} is {left // right} in Python 2, the "
              f"deck's language ({left / right!r} in Python 3); written //, the Python 2 "
              "value is used", node,
              hint=f"write {left}./{right} for true division, or read the deck as Python 3 "
                   "with --python 3")


DIVISION_RULE = Rule(
    name="py2-division",
    era=PYTHON2_ERA,
    summary="`a / b` between integers floor-divided in Python 2 (`1/3` is 0): written `//` "
            "where the deck shows both operands to be integers (read as Python 3 with "
            "`--python 3`, the deck keeps `/`)",
    apply=_division,
    before="N = 50\nHALF = N/2\nC = 1/3*E\n",
    after="N = 50\nHALF = N//2\nC = 1//3*E\n",
    valid=PYTHON2_VALID,
)
