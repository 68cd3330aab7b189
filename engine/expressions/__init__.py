"""Deck expressions: safe evaluation over our syntax tree, and compilation to closures."""
