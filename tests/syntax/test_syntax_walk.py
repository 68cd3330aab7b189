"""``ast.walk`` visits every node of every deck in the order of a plain recursive walk
over all the fields (it skips fields whose declared type cannot hold a node)."""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort.dialects import parse_deck
from ressort.syntax import ast
from ressort.syntax.source import read_source

DECKS = sorted((Path(__file__).resolve().parents[2] / "decks").glob("*.comm"))


def _plain_walk(node: ast.Node) -> list[ast.Node]:
    """Depth first, source order, looking into every field but the span."""
    found = [node]
    for name in node.__dataclass_fields__:
        if name == "span":
            continue
        value = getattr(node, name)
        items = value if isinstance(value, list) else [value]
        for item in items:
            if isinstance(item, ast.Node):
                found += _plain_walk(item)
    return found


@pytest.mark.parametrize("deck", DECKS, ids=lambda p: p.name)
def test_walk_order_is_the_plain_recursive_order(deck):
    source = read_source(deck)
    module, _ = parse_deck(source.text, str(deck))  # Python 2 decks: after the pre-pass
    walked = list(ast.walk(module))
    assert [id(n) for n in walked] == [id(n) for n in _plain_walk(module)]
    assert len(walked) > 50
    children = list(ast.iter_child_nodes(module))
    assert children == module.body


def test_nodes_compare_and_show_themselves_as_dataclasses_do():
    from ressort.base.diagnostics import Span

    span = Span("deck.comm", 1, 1, 1, 2)
    name = ast.Name(id="x", span=span)
    assert repr(name) == f"Name(span={span!r}, id='x')"
    assert name == ast.Name(id="x", span=span) and name != ast.Name(id="y", span=span)
    assert name != ast.Constant(value="x", span=span) and (name == 3) is False
    with pytest.raises(TypeError):
        hash(name)
    call = ast.Call(func=name, args=[], span=span)
    call.args.append(call)  # a cycle is shown as a dataclass shows it
    assert repr(call).endswith("args=[...], keywords=[])")
