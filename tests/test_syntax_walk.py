"""``ast.walk`` visits every node of every deck in the order of a plain recursive walk
over all the fields (it skips fields whose declared type cannot hold a node)."""

from __future__ import annotations

from pathlib import Path

import pytest

from engine.dialects import parse_deck
from engine.syntax import ast
from engine.syntax.source import read_source

DECKS = sorted((Path(__file__).resolve().parent.parent / "decks").glob("*.comm"))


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
