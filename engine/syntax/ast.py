"""Our own abstract syntax tree for command decks.

Every node carries a ``span`` (file, line, column, end) so that any layer can point
back to the user's text. The tree covers the whole Python-3 statement and expression
language that real decks use; the interpreter runs a safe subset of it and reports the
rest as "not supported" at the node's span. Lark's concrete tree never leaves the parser.
"""

from __future__ import annotations

from dataclasses import field

from ressort.base.diagnostics import Span
from ressort.base.records import record

# Node classes share one __eq__ and __repr__ (ressort.base.records): a dataclass would compile
# both for each of the classes below.
_node = record(kw_only=True)


@_node
class Node:
    span: Span


# ----------------------------------------------------------------------------- expressions


@_node
class Expr(Node):
    pass


@_node
class Name(Expr):
    id: str


@_node
class Constant(Expr):
    """int, float, complex, str, bytes, bool, None or Ellipsis.

    ``text`` keeps the literal as written (``24674.E0``), so a rewrite can reprint it.
    """

    value: object
    text: str = ""


@_node
class FString(Expr):
    """An f-string; kept as raw text (the interpreter does not evaluate it)."""

    text: str


@_node
class UnaryOp(Expr):
    op: str  # '-', '+', '~', 'not'
    operand: Expr


@_node
class BinOp(Expr):
    op: str  # '+', '-', '*', '/', '//', '%', '**', '@', '<<', '>>', '&', '|', '^'
    left: Expr
    right: Expr


@_node
class BoolOp(Expr):
    op: str  # 'and' | 'or'
    values: list[Expr]


@_node
class Compare(Expr):
    """``a < b <= c``: ops[i] compares comparators[i-1] (or left) with comparators[i]."""

    left: Expr
    ops: list[str]  # '<', '>', '==', '!=', '<=', '>=', 'in', 'not in', 'is', 'is not'
    comparators: list[Expr]


@_node
class IfExp(Expr):
    test: Expr
    body: Expr
    orelse: Expr


@_node
class Keyword(Node):
    """``name=value`` in a call; ``name`` is None for ``**value``."""

    name: str | None
    value: Expr
    name_span: Span | None = None


@_node
class Starred(Expr):
    """``*value`` in a call, a literal or an assignment target; ``**`` in a dict uses DictItem."""

    value: Expr


@_node
class Call(Expr):
    func: Expr
    args: list[Expr] = field(default_factory=list)
    keywords: list[Keyword] = field(default_factory=list)


@_node
class Attribute(Expr):
    value: Expr
    attr: str


@_node
class Slice(Expr):
    lower: Expr | None = None
    upper: Expr | None = None
    step: Expr | None = None


@_node
class Subscript(Expr):
    value: Expr
    index: Expr  # a Slice, a Tuple of indices/slices, or any expression


@_node
class Tuple(Expr):
    elts: list[Expr]
    parenthesized: bool = True


@_node
class List(Expr):
    elts: list[Expr]


@_node
class Set(Expr):
    elts: list[Expr]


@_node
class DictItem(Node):
    """``key: value``; ``key`` is None for ``**value``."""

    key: Expr | None
    value: Expr


@_node
class Dict(Expr):
    items: list[DictItem]


@_node
class Comprehension(Node):
    """One ``for target in iter if cond...`` clause."""

    target: Expr
    iter: Expr
    ifs: list[Expr] = field(default_factory=list)
    is_async: bool = False


@_node
class ListComp(Expr):
    elt: Expr
    generators: list[Comprehension]


@_node
class SetComp(Expr):
    elt: Expr
    generators: list[Comprehension]


@_node
class GeneratorExp(Expr):
    elt: Expr
    generators: list[Comprehension]


@_node
class DictComp(Expr):
    key: Expr
    value: Expr
    generators: list[Comprehension]


@_node
class Lambda(Expr):
    params: Parameters
    body: Expr


@_node
class NamedExpr(Expr):
    """``target := value``."""

    target: Name
    value: Expr


@_node
class Yield(Expr):
    value: Expr | None = None
    is_from: bool = False


@_node
class Await(Expr):
    value: Expr


# ----------------------------------------------------------------------------- parameters


@_node
class Param(Node):
    name: str
    default: Expr | None = None
    annotation: Expr | None = None
    kind: str = "normal"  # 'normal' | 'posonly' | 'kwonly' | 'varargs' (*a) | 'varkw' (**k)


@_node
class Parameters(Node):
    params: list[Param] = field(default_factory=list)


# ----------------------------------------------------------------------------- statements


@_node
class Stmt(Node):
    pass


@_node
class ExprStmt(Stmt):
    value: Expr


@_node
class Assign(Stmt):
    """``a = b = value``: one target per ``=``; a target may be a Tuple/List to unpack."""

    targets: list[Expr]
    value: Expr


@_node
class AugAssign(Stmt):
    target: Expr
    op: str  # '+', '-', ... (without the '=')
    value: Expr


@_node
class AnnAssign(Stmt):
    target: Expr
    annotation: Expr
    value: Expr | None = None


@_node
class Pass(Stmt):
    pass


@_node
class Break(Stmt):
    pass


@_node
class Continue(Stmt):
    pass


@_node
class Return(Stmt):
    value: Expr | None = None


@_node
class Delete(Stmt):
    targets: list[Expr]


@_node
class Global(Stmt):
    names: list[str]
    nonlocal_: bool = False


@_node
class Raise(Stmt):
    exc: Expr | None = None
    cause: Expr | None = None


@_node
class Assert(Stmt):
    test: Expr
    msg: Expr | None = None


@_node
class Alias(Node):
    name: str  # dotted name, e.g. 'os.path'; '*' for a star import
    asname: str | None = None


@_node
class Import(Stmt):
    names: list[Alias]


@_node
class ImportFrom(Stmt):
    module: str  # may be '' for 'from . import x'
    names: list[Alias]
    level: int = 0  # number of leading dots


@_node
class If(Stmt):
    """``elif`` chains are nested Ifs in ``orelse``."""

    test: Expr
    body: list[Stmt]
    orelse: list[Stmt] = field(default_factory=list)


@_node
class For(Stmt):
    target: Expr
    iter: Expr
    body: list[Stmt]
    orelse: list[Stmt] = field(default_factory=list)
    is_async: bool = False


@_node
class While(Stmt):
    test: Expr
    body: list[Stmt]
    orelse: list[Stmt] = field(default_factory=list)


@_node
class WithItem(Node):
    context: Expr
    target: Expr | None = None


@_node
class With(Stmt):
    items: list[WithItem]
    body: list[Stmt]
    is_async: bool = False


@_node
class ExceptHandler(Node):
    type: Expr | None = None
    name: str | None = None
    body: list[Stmt] = field(default_factory=list)


@_node
class Try(Stmt):
    body: list[Stmt]
    handlers: list[ExceptHandler] = field(default_factory=list)
    orelse: list[Stmt] = field(default_factory=list)
    finalbody: list[Stmt] = field(default_factory=list)


@_node
class FunctionDef(Stmt):
    name: str
    params: Parameters
    body: list[Stmt]
    decorators: list[Expr] = field(default_factory=list)
    returns: Expr | None = None
    is_async: bool = False


@_node
class ClassDef(Stmt):
    name: str
    bases: list[Expr] = field(default_factory=list)
    keywords: list[Keyword] = field(default_factory=list)
    body: list[Stmt] = field(default_factory=list)
    decorators: list[Expr] = field(default_factory=list)


@_node
class Match(Stmt):
    """``match`` statement: parsed as opaque (rare in decks); the interpreter rejects it."""

    subject: Expr
    text: str = ""


@_node
class Module(Node):
    body: list[Stmt]
    source: str = ""  # the decoded text, for diagnostics and rewriting
    encoding: str = "utf-8"


# Field types that never hold a node: a walk does not look into them.
_LEAF_TYPES = frozenset({"Span", "Span | None", "str", "str | None", "bool", "int",
                         "list[str]"})
_CHILD_FIELDS: dict[type, tuple[str, ...]] = {}


def _child_fields(kind: type) -> tuple[str, ...]:
    """The fields of a node class that may hold nodes (or lists of nodes), in order."""
    fields = _CHILD_FIELDS.get(kind)
    if fields is None:
        fields = tuple(name for name, spec in kind.__dataclass_fields__.items()
                       if name != "span" and spec.type not in _LEAF_TYPES)
        _CHILD_FIELDS[kind] = fields
    return fields


def iter_child_nodes(node: Node):
    """Yield the direct children of ``node`` (fields that are nodes or lists of nodes)."""
    for name in _child_fields(type(node)):
        value = getattr(node, name)
        if isinstance(value, Node):
            yield value
        elif isinstance(value, list):
            for item in value:
                if isinstance(item, Node):
                    yield item


def walk(node: Node):
    """Yield ``node`` and all its descendants, depth first, in source order.

    The decks' passes walk the tree many times (dialect rules, validation): the loop
    is written out, not built on ``iter_child_nodes``, for speed; the order is the same.
    """
    stack = [node]
    pop, extend = stack.pop, stack.extend
    fields_of = _CHILD_FIELDS
    while stack:
        current = pop()
        yield current
        kind = type(current)
        fields = fields_of.get(kind) or _child_fields(kind)
        children: list[Node] = []
        for name in fields:
            value = getattr(current, name)
            if isinstance(value, Node):
                children.append(value)
            elif isinstance(value, list):
                children += [item for item in value if isinstance(item, Node)]
        if children:
            children.reverse()
            extend(children)
