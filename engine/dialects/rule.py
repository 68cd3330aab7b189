"""What a dialect rule is, and the pass it works in.

A ``Rule`` is data — a name, the versions it comes from, the dates its old form was
valid (``valid``: they date a deck where it fires, see era.py; ``changed``: for a rule
writing out an old default, the date the default changed), a one-line summary, an
example before/after pair (used by its test and by ``docs/dialects.md``) — plus a function that
looks at one parsed pass of the deck and proposes edits. Each proposal is a group of
edits that belong together (renaming a keyword and making an old default explicit, for
example): the pass accepts the whole group or, when it would touch text that an earlier
proposal of the same pass already edits, defers it to the next pass.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import field

from ressort.base.records import record
from ressort.dialects.calls import ArgList, Source, occurrences
from ressort.dialects.edits import TextEdit
from ressort.dialects.era import Era
from ressort.syntax import ast


@record(frozen=True)
class Rule:
    """One rewrite from an older syntax to the modern one."""

    name: str
    era: str
    summary: str
    apply: Callable[[Pass], None]
    before: str
    after: str
    valid: tuple[str, str] = ("2001-01-01", "2013-09-27")  # first and last date of the old form
    marker: bool = True  # a deck where it fires is dated by ``valid`` (see era.py)
    changed: str | None = None  # an old default made explicit: the date the default changed


@record
class Proposal:
    rule: str
    edits: list[TextEdit]
    where: tuple[int, int]


@record
class Loss:
    """A construct with no modern equivalent: reported, never dropped silently."""

    rule: str
    message: str
    where: tuple[int, int]
    keyword: str
    hint: str
    code: str = "E-DIALECT-LOSS"
    severity: str = "error"  # 'warning' for what a rule tells without stopping


@record(frozen=True)
class DialectOptions:
    """How to read a deck: its Python (2, as the reference ran it, or 3) and its era."""

    python: int = 2
    era: str | None = None  # an ISO date (``--era``, an .export's version): overrides the estimate


@record
class Pass:
    """One parse of the deck that every rule looks at in turn."""

    module: ast.Module
    text: str
    source: Source = field(init=False)
    accepted: list[Proposal] = field(default_factory=list)
    deferred: int = 0
    losses: list[Loss] = field(default_factory=list)
    current_rule: str = ""
    options: DialectOptions = field(default_factory=DialectOptions)
    era: Era = field(default_factory=Era)
    _variables: set[str] | None = None
    _calls: dict[str, list[tuple[int, ast.Call]]] | None = None
    _nodes: list[ast.Node] | None = None
    _args: dict[int, ArgList] = field(default_factory=dict)
    # what rules derive from the parse alone (parents, integer names ...), by rule's key
    memo: dict[str, object] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.source = Source(self.text)

    def reading_of(self, other: Pass) -> None:
        """Take over what ``other`` read of the same parse of the same text (the walk,
        the call index, the argument lists, the memo): a second pass over the same tree
        (the era estimate's, then the first real one) does not read it again."""
        assert other.module is self.module and other.text == self.text
        self.source = other.source
        self._variables, self._calls, self._nodes = other._variables, other._calls, \
            other._nodes
        self._args, self.memo = other._args, other.memo

    # ------------------------------------------------------------------- reading

    def calls(self, *names: str) -> list[ast.Call]:
        """Every call of the commands ``names``, in the order of a walk of the deck.

        The deck is walked once per pass (every rule asks), not once per rule.
        """
        if self._calls is None:
            index: dict[str, list[tuple[int, ast.Call]]] = {}
            calls = (node for node in self.nodes()
                     if isinstance(node, ast.Call) and isinstance(node.func, ast.Name))
            for number, node in enumerate(calls):  # the order of command_calls_any
                index.setdefault(node.func.id, []).append((number, node))
            self._calls = index
        if len(names) == 1:
            return [call for _, call in self._calls.get(names[0], ())]
        found = [item for name in set(names) for item in self._calls.get(name, ())]
        return [call for _, call in sorted(found, key=lambda item: item[0])]

    def nodes(self) -> list[ast.Node]:
        """Every node of the deck in the order of ``ast.walk`` (walked once per parse)."""
        if self._nodes is None:
            self._nodes = list(ast.walk(self.module))
        return self._nodes

    def args(self, owner: ast.Call | ast.Dict) -> ArgList:
        """The named arguments of ``owner`` (read once per parse: rules only read them)."""
        found = self._args.get(id(owner))
        if found is None or found.owner is not owner:
            found = self._args[id(owner)] = ArgList(owner, self.source)
        return found

    def occurrences(self, arg_value: ast.Expr) -> list[ArgList]:
        return occurrences(arg_value, self.source)

    def region(self, node: ast.Node) -> tuple[int, int]:
        return self.source.region(node)

    def text_of(self, node: ast.Node) -> str:
        return self.source.text_of(node)

    def variables(self) -> set[str]:
        """Names the deck assigns anywhere (so a rule does not mistake them for old names)."""
        if self._variables is None:
            found: set[str] = set()
            for node in self.nodes():
                targets: list[ast.Expr] = []
                if isinstance(node, ast.Assign):
                    targets = list(node.targets)
                elif isinstance(node, ast.AugAssign | ast.AnnAssign | ast.For):
                    targets = [node.target]
                for target in targets:
                    for part in ast.walk(target):
                        if isinstance(part, ast.Name):
                            found.add(part.id)
            self._variables = found
        return self._variables

    # ------------------------------------------------------------------- writing

    def propose(self, edits: list[TextEdit], where: ast.Node | tuple[int, int]) -> bool:
        """Accept the group ``edits`` unless it conflicts with an accepted edit (then defer)."""
        if not edits:
            return False
        taken = [e for p in self.accepted for e in p.edits]
        for i, edit in enumerate(edits):
            others = taken + edits[:i] + edits[i + 1:]
            if any(edit.conflicts_with(other) for other in others):
                self.deferred += 1
                return False
        region = where if isinstance(where, tuple) else self.region(where)
        self.accepted.append(Proposal(self.current_rule, list(edits), region))
        return True

    def loss(self, message: str, where: ast.Node | tuple[int, int], keyword: str,
             hint: str) -> None:
        region = where if isinstance(where, tuple) else self.region(where)
        self.losses.append(Loss(self.current_rule, message, region, keyword, hint))

    def warn(self, code: str, message: str, where: ast.Node | tuple[int, int],
             hint: str) -> None:
        """A located warning about the rewrite (the deck still runs)."""
        region = where if isinstance(where, tuple) else self.region(where)
        self.losses.append(Loss(self.current_rule, message, region, "", hint, code,
                                "warning"))

    @property
    def edits(self) -> list[TextEdit]:
        return [e for p in self.accepted for e in p.edits]
