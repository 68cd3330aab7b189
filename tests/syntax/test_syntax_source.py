"""Reading deck files: encodings, line ends, binary files, I/O errors."""

from __future__ import annotations

import pytest

from ressort.base.diagnostics import DeckError
from ressort.syntax.parser import parse_file
from ressort.syntax.source import decode_deck_bytes, read_source

DECK = "# commentaire : définition des paramètres\nE = 2.1E11  # module d'Young\nFIN()\n"


def write(tmp_path, data: bytes, name: str = "case.comm"):
    path = tmp_path / name
    path.write_bytes(data)
    return path


def error_of(call):
    with pytest.raises(DeckError) as caught:
        call()
    [diagnostic] = caught.value.diagnostics
    return diagnostic


def test_utf8_without_coding_line(tmp_path):
    source = read_source(write(tmp_path, DECK.encode("utf-8")))
    assert source.text == DECK
    assert source.encoding == "utf-8"


def test_utf8_with_byte_order_mark_is_stripped(tmp_path):
    source = read_source(write(tmp_path, b"\xef\xbb\xbf" + DECK.encode("utf-8")))
    assert source.text == DECK
    assert source.encoding == "utf-8"


def test_latin1_without_coding_line_falls_back(tmp_path):
    source = read_source(write(tmp_path, DECK.encode("latin-1")))
    assert source.text == DECK
    assert source.encoding == "latin-1"


@pytest.mark.parametrize("line", ["# -*- coding: iso-8859-1 -*-", "# coding=latin-1",
                                  "#   vim: set fileencoding=latin1 :"])
def test_latin1_declared_by_a_coding_line(tmp_path, line):
    data = (line + "\n" + DECK).encode("latin-1")
    source = read_source(write(tmp_path, data))
    assert source.text.endswith(DECK)
    assert source.encoding == "latin-1"


def test_coding_line_on_second_line_after_a_comment(tmp_path):
    data = ("#!/usr/bin/env aster\n# -*- coding: latin-1 -*-\n" + DECK).encode("latin-1")
    assert read_source(write(tmp_path, data)).encoding == "latin-1"


def test_coding_line_after_code_is_ignored(tmp_path):
    data = ("x = 1\n# -*- coding: latin-1 -*-\n" + DECK).encode("utf-8")
    assert read_source(write(tmp_path, data)).encoding == "utf-8"


def test_iso8859_15_declared(tmp_path):
    data = "# -*- coding: iso-8859-15 -*-\nx = '€'\n".encode("iso-8859-15")
    source = read_source(write(tmp_path, data))
    assert source.encoding == "iso8859-15"
    assert "€" in source.text


def test_declared_utf8_but_latin1_bytes_is_located(tmp_path):
    data = "# -*- coding: utf-8 -*-\nx = 1\n# réglage\n".encode("latin-1")
    diagnostic = error_of(lambda: read_source(write(tmp_path, data)))
    assert diagnostic.code == "E-ENCODING"
    assert (diagnostic.span.line, diagnostic.span.col) == (3, 4)
    assert "0xE9" in diagnostic.message and "utf-8" in diagnostic.message
    assert "latin-1" in diagnostic.hint


def test_unknown_declared_encoding(tmp_path):
    diagnostic = error_of(lambda: read_source(write(tmp_path, b"# coding: klingon\nx=1\n")))
    assert diagnostic.code == "E-ENCODING"
    assert "klingon" in diagnostic.message
    assert (diagnostic.span.line, diagnostic.span.col) == (1, 11)


def test_utf16_is_refused_with_a_hint(tmp_path):
    diagnostic = error_of(lambda: read_source(write(tmp_path, DECK.encode("utf-16"))))
    assert diagnostic.code == "E-ENCODING"
    assert "UTF-16" in diagnostic.message
    assert "UTF-8" in diagnostic.hint


def test_nul_bytes_mean_binary(tmp_path):
    data = b"DEBUT()\nx = 1\n\x00\x01\x02\x03"
    diagnostic = error_of(lambda: read_source(write(tmp_path, data)))
    assert diagnostic.code == "E-BINARY"
    assert diagnostic.span.line == 3


def test_many_control_bytes_mean_binary(tmp_path):
    data = bytes(range(1, 9)) * 200 + b"x = 1\n"
    assert error_of(lambda: read_source(write(tmp_path, data))).code == "E-BINARY"


def test_an_hdf5_like_header_is_binary(tmp_path):
    data = b"\x89HDF\r\n\x1a\n" + bytes(range(256)) * 4
    assert error_of(lambda: read_source(write(tmp_path, data))).code == "E-BINARY"


def test_a_stray_control_character_is_still_text(tmp_path):
    data = ("x = 1\n" * 200 + "\x1b\n").encode()
    assert read_source(write(tmp_path, data)).text.startswith("x = 1\n")


@pytest.mark.parametrize("ending", [b"\r\n", b"\r"])
def test_line_ends_are_normalised(tmp_path, ending):
    data = b"x = 1" + ending + b"y = (2," + ending + b"     3)" + ending
    source = read_source(write(tmp_path, data))
    assert source.text == "x = 1\ny = (2,\n     3)\n"


def test_missing_file(tmp_path):
    diagnostic = error_of(lambda: read_source(tmp_path / "nothing.comm"))
    assert diagnostic.code == "E-IO"
    assert "no such file" in diagnostic.message


def test_directory_instead_of_file(tmp_path):
    diagnostic = error_of(lambda: read_source(tmp_path))
    assert diagnostic.code == "E-IO"
    assert "directory" in diagnostic.message


def test_empty_file(tmp_path):
    source = read_source(write(tmp_path, b""))
    assert (source.text, source.encoding) == ("", "utf-8")


def test_decode_is_usable_without_a_file():
    text, encoding = decode_deck_bytes("x = 'é'\r\n".encode("latin-1"))
    assert (text, encoding) == ("x = 'é'\n", "latin-1")


def test_parse_file_keeps_path_encoding_and_text(tmp_path):
    path = write(tmp_path, DECK.encode("latin-1"), "old.comm")
    module = parse_file(path)
    assert module.encoding == "latin-1"
    assert module.source == DECK
    assert module.body[0].span.file == str(path)
    assert module.body[0].span.line == 2


def test_parse_file_reports_syntax_errors_with_the_path(tmp_path):
    path = write(tmp_path, b"x = (1,\n", "bad.comm")
    diagnostic = error_of(lambda: parse_file(path))
    assert diagnostic.span.file == str(path)
    assert diagnostic.code == "E-SYNTAX-BRACKET"
