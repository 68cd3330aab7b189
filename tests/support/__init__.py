"""Helpers the tests share: model builders, independent solutions, diagnostic look-ups."""
