"""Fortran edit descriptors, as the decks give them (FORMAT_R of IMPR_TABLE, IMPR_RESU)."""

from __future__ import annotations


def fortran_format(spec: str) -> str:
    """A Fortran real format ([kP]Ew.d, Dw.d, Fw.d, Gw.d) as a Python %-format."""
    text = spec.upper().strip()
    if "P" in text:
        text = text.split("P", 1)[1]
    letter, rest = text[0], text[1:]
    width, _, decimals = rest.partition(".")
    letter = {"D": "E"}.get(letter, letter)
    return f"%{int(width)}.{int(decimals or 0)}{letter}"
