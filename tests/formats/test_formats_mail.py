"""The native mesh reader: the files.md example, variants, every error kind with its line."""

from __future__ import annotations

import textwrap

import numpy as np
import pytest

from ressort.base.diagnostics import DeckError, Diagnostic
from ressort.formats import read_mesh

FILES_MD_EXAMPLE = """\
TITRE
 two point masses
FINSF
COOR_3D
N1   1.0  0.0  0.0
N2   0.0  0.0  0.0
FINSF
POI1
P1 N1
P2 N2
FINSF
GROUP_NO NOM = MASSES
N1 N2
FINSF
FIN
"""


def write(tmp_path, text: str, name: str = "case.mail", encoding: str = "utf-8"):
    path = tmp_path / name
    path.write_bytes(textwrap.dedent(text).encode(encoding))
    return path


def errors_of(tmp_path, text: str) -> list[Diagnostic]:
    path = write(tmp_path, text)
    with pytest.raises(DeckError) as caught:
        read_mesh(path)
    for diagnostic in caught.value.diagnostics:
        assert diagnostic.span is not None and diagnostic.span.file == str(path)
    return caught.value.diagnostics


def only_error(tmp_path, text: str) -> Diagnostic:
    found = errors_of(tmp_path, text)
    assert len(found) == 1, [d.message for d in found]
    return found[0]


# ----------------------------------------------------------------------------- happy paths


def test_files_md_example(tmp_path):
    mesh = read_mesh(write(tmp_path, FILES_MD_EXAMPLE))
    assert mesh.title == "two point masses"
    assert mesh.node_names == ["N1", "N2"]
    np.testing.assert_array_equal(mesh.coords, [[1.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    assert mesh.coords.shape == (2, 3) and mesh.coords.dtype == np.float64
    assert mesh.cell_names == ["P1", "P2"]
    assert mesh.cell_types == ["POI1", "POI1"]
    assert mesh.cell_nodes == [(0,), (1,)]
    assert mesh.groups_no == {"MASSES": [0, 1]}
    assert mesh.groups_ma == {}
    # the distance between the two masses is 1 m, as the page says
    assert np.linalg.norm(mesh.coords[0] - mesh.coords[1]) == 1.0


def test_1d_and_2d_coordinates_are_padded_with_zeros(tmp_path):
    mesh = read_mesh(write(tmp_path, """\
        COOR_1D
        A 2.5
        B -1.
        FINSF
        COOR_2D
        C 0.100000000E+01 3.
        FINSF
        SEG2
        S1 A B
        S2 B C
        FINSF
        FIN
        """))
    np.testing.assert_array_equal(mesh.coords, [[2.5, 0, 0], [-1.0, 0, 0], [1.0, 3.0, 0]])
    assert mesh.cell_nodes == [(0, 1), (1, 2)]


def test_group_syntaxes_and_comments(tmp_path):
    mesh = read_mesh(write(tmp_path, """\
        % a comment line
        COOR_3D   % trailing comment on the keyword line
          N1 0. 0. 0.   % trailing comment on a data line
          N2 1. 0. 0.
        %  N9 9. 9. 9.  commented-out node
          N3 2. 0. 0.
        FINSF
        SEG2
          S1 N1 N2
          S2 N2 N3
        FINSF
        GROUP_NO NOM=TIGHT
          N1
        FINSF
        GROUP_NO NOM =SPACED_LEFT N2
        FINSF
        GROUP_NO
          FIRST_TOKEN N3 N1
          N2
        FINSF
        GROUP_NO ON_KEYWORD_LINE N1
        FINSF
        GROUP_MA   NOM  =  SPRINGS
          S2 S1
        FINSF
        GROUP_MA
          ALONE S1
        FINSF
        FIN
        this text after FIN is ignored
        """))
    assert "N9" not in mesh.node_names
    assert mesh.groups_no == {"TIGHT": [0], "SPACED_LEFT": [1], "FIRST_TOKEN": [2, 0, 1],
                              "ON_KEYWORD_LINE": [0]}
    assert mesh.groups_ma == {"SPRINGS": [1, 0], "ALONE": [0]}


def test_sections_in_any_order_and_long_cells_over_several_lines(tmp_path):
    names = [f"N{i}" for i in range(1, 21)]
    coords = "\n".join(f"{n} {i}. {i * 2}. {i * 3}." for i, n in enumerate(names))
    mesh = read_mesh(write(tmp_path, "HEXA20\n H1 " + " ".join(names[:8]) + "\n    "
                           + " ".join(names[8:16]) + "\n    " + " ".join(names[16:])
                           + "\nFINSF\nCOOR_3D\n" + coords + "\nFINSF\nFIN\n"))
    assert mesh.cell_types == ["HEXA20"]
    assert mesh.cell_nodes == [tuple(range(20))]
    np.testing.assert_array_equal(mesh.coords[19], [19.0, 38.0, 57.0])


def test_all_listed_cell_types_have_their_node_counts(tmp_path):
    counts = {"POI1": 1, "SEG2": 2, "SEG3": 3, "TRIA3": 3, "TRIA6": 6, "QUAD4": 4, "QUAD8": 8,
              "QUAD9": 9, "TETRA4": 4, "TETRA10": 10, "PENTA6": 6, "PENTA15": 15,
              "HEXA8": 8, "HEXA20": 20, "HEXA27": 27, "PYRAM5": 5, "PYRAM13": 13}
    nodes = "COOR_3D\n" + "\n".join(f"N{i} {i}. 0. 0." for i in range(27)) + "\nFINSF\n"
    sections = "".join(f"{kind}\n C_{kind} " + " ".join(f"N{i}" for i in range(count))
                       + "\nFINSF\n" for kind, count in counts.items())
    mesh = read_mesh(write(tmp_path, nodes + sections + "FIN\n"))
    assert mesh.cell_types == list(counts)
    assert [len(c) for c in mesh.cell_nodes] == list(counts.values())


def test_fortran_exponents_and_latin1_text(tmp_path):
    path = write(tmp_path, "TITRE\n poutre encastrée\nFINSF\nCOOR_2D\nA 1.5D+00 -2.d-1\nFINSF\n"
                 "FIN\n", encoding="latin-1")
    mesh = read_mesh(path)
    assert mesh.title == "poutre encastrée"
    np.testing.assert_allclose(mesh.coords[0], [1.5, -0.2, 0.0])


def test_repeated_group_member_is_kept_once_with_a_warning(tmp_path):
    warnings: list[Diagnostic] = []
    mesh = read_mesh(write(tmp_path, "COOR_1D\nA 0.\nB 1.\nFINSF\nGROUP_NO NOM=G\nA B A\n"
                           "FINSF\nFIN\n"), warnings=warnings)
    assert mesh.groups_no["G"] == [0, 1]
    assert [w.code for w in warnings] == ["W-MESH-GROUP-REPEAT"]
    assert warnings[0].span.line == 5


def test_sources_receive_the_decoded_text(tmp_path):
    sources: dict = {}
    path = write(tmp_path, FILES_MD_EXAMPLE)
    read_mesh(path, sources=sources)
    assert sources[str(path)].line(5) == "N1   1.0  0.0  0.0"


def test_a_1e5_node_mesh_reads_whole(tmp_path):
    n = 100_000
    lines = ["COOR_3D", *(f"N{i} {i * 1e-3:.9E} {-i * 1e-3:.6f} 0." for i in range(n)), "FINSF",
             "SEG2", *(f"S{i} N{i} N{i + 1}" for i in range(n - 1)), "FINSF",
             "GROUP_NO NOM=EVERY_TENTH", *(f"N{i}" for i in range(0, n, 10)), "FINSF", "FIN"]
    path = tmp_path / "big.mail"
    path.write_text("\n".join(lines) + "\n")
    mesh = read_mesh(path)
    assert len(mesh.node_names) == n and len(mesh.cell_names) == n - 1
    assert mesh.cell_nodes[-1] == (n - 2, n - 1)
    assert mesh.coords[12345, 0] == pytest.approx(12.345)
    assert mesh.groups_no["EVERY_TENTH"][-1] == n - 10


# ----------------------------------------------------------------------------- errors


def test_unknown_section_keyword(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nN1 0. 0. 0.\nFINSF\n  SEG22\nS1 N1 N1\nFINSF\nFIN\n")
    assert error.code == "E-MESH-UNKNOWN-SECTION"
    assert (error.span.line, error.span.col) == (4, 3)
    assert "SEG2" in error.hint


def test_lower_case_section_keyword_gets_a_hint(tmp_path):
    error = only_error(tmp_path, "coor_3d\nN1 0. 0. 0.\nFINSF\nFIN\n")
    assert error.code == "E-MESH-UNKNOWN-SECTION" and error.span.line == 1
    assert "COOR_3D" in error.hint and "upper case" in error.hint


def test_node_referenced_but_never_defined(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nN1 0. 0. 0.\nN2 1. 0. 0.\nFINSF\nSEG2\nS1 N1 N2\n"
                                 "S2 N2   N3\nFINSF\nFIN\n")
    assert error.code == "E-MESH-UNDEFINED-NODE"
    assert (error.span.line, error.span.col) == (7, 9)
    assert "S2" in error.message and "N3" in error.message
    assert "N1" in error.hint or "N2" in error.hint  # did you mean


@pytest.mark.parametrize(("text", "line", "first"), [
    ("COOR_3D\nN1 0. 0. 0.\nN1 1. 0. 0.\nFINSF\nFIN\n", 3, 2),
    ("COOR_3D\nN1 0. 0. 0.\nFINSF\nPOI1\nP1 N1\nFINSF\nSEG2\nP1 N1 N1\nFINSF\nFIN\n", 8, 5),
    ("COOR_3D\nN1 0. 0. 0.\nFINSF\nGROUP_NO NOM=G\nN1\nFINSF\nGROUP_NO NOM=G\nN1\nFINSF\nFIN\n",
     7, 4),
])
def test_duplicate_names(tmp_path, text, line, first):
    error = only_error(tmp_path, text)
    assert error.code == "E-MESH-DUPLICATE-NAME"
    assert error.span.line == line and f"line {first}" in error.message


def test_too_many_nodes_for_the_cell_type(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0. 0.\nB 1. 0. 0.\nC 2. 0. 0.\nFINSF\nSEG2\n"
                                 "S1 A B C\nFINSF\nFIN\n")
    assert error.code == "E-MESH-NODE-COUNT"
    assert (error.span.line, error.span.col) == (7, 8)
    assert "SEG2 has 2" in error.message


def test_too_few_nodes_for_the_cell_type(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0. 0.\nB 1. 0. 0.\nFINSF\nSEG2\nS1 A\n"
                                 "S2 A B\nFINSF\nFIN\n")
    assert error.code == "E-MESH-NODE-COUNT"
    assert error.span.line == 6 and "lists 1" in error.message.replace("list(s)", "lists")


def test_missing_finsf_before_the_next_section(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0. 0.\nPOI1\nP1 A\nFINSF\nFIN\n")
    assert error.code == "E-MESH-MISSING-FINSF"
    assert error.span.line == 3 and "line 1" in error.message


def test_missing_finsf_at_the_end_of_the_file(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0. 0.\n\n")
    assert error.code == "E-MESH-MISSING-FINSF" and error.span.line == 3


def test_non_numeric_coordinate(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0. 0.\nB 1.0 2,5 0.\nFINSF\nFIN\n")
    assert error.code == "E-MESH-BAD-COORDINATE"
    assert (error.span.line, error.span.col) == (3, 7)
    assert "'2,5'" in error.message


def test_wrong_number_of_coordinates(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0.\nFINSF\nFIN\n")
    assert error.code == "E-MESH-COORD-COUNT" and error.span.line == 2


def test_empty_group(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0. 0.\nFINSF\nGROUP_NO NOM=NOTHING\nFINSF\nFIN\n")
    assert error.code == "E-MESH-EMPTY-GROUP" and error.span.line == 4
    assert "NOTHING" in error.message


def test_group_without_a_name(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0. 0.\nFINSF\nGROUP_MA\nFINSF\nFIN\n")
    assert error.code == "E-MESH-GROUP-NAME" and error.span.line == 4


def test_missing_fin(tmp_path):
    error = only_error(tmp_path, "COOR_3D\nA 0. 0. 0.\nFINSF\n")
    assert error.code == "E-MESH-MISSING-FIN" and error.span.line == 3


def test_group_referencing_unknown_node_or_cell(tmp_path):
    found = errors_of(tmp_path, "COOR_3D\nA 0. 0. 0.\nB 1. 0. 0.\nFINSF\nSEG2\nS1 A B\nFINSF\n"
                                "GROUP_NO NOM=G\nA  S1\nFINSF\nGROUP_MA NOM=H\nS1 S2\nFINSF\nFIN\n")
    assert [d.code for d in found] == ["E-MESH-GROUP-UNKNOWN-MEMBER"] * 2
    node_error, cell_error = found
    assert (node_error.span.line, node_error.span.col) == (9, 4)
    assert "is a cell" in node_error.hint
    assert (cell_error.span.line, cell_error.span.col) == (12, 4)
    assert "'S1'" in cell_error.hint


def test_stray_finsf_and_data_on_the_keyword_line(tmp_path):
    found = errors_of(tmp_path, "FINSF\nCOOR_3D A 0. 0. 0.\nB 0. 0. 0.\nFINSF\nFIN\n")
    assert [(d.code, d.span.line) for d in found] == [("E-MESH-STRAY-FINSF", 1),
                                                      ("E-MESH-SYNTAX", 2)]


def test_several_errors_are_reported_together(tmp_path):
    found = errors_of(tmp_path, "COOR_3D\nA 0. x 0.\nB 0. 0. 0.\nB 1. 1. 1.\nFINSF\nSEG2\n"
                                "S1 A B\nFINSF\nFIN\n")
    assert [(d.code, d.span.line) for d in found] == [
        ("E-MESH-BAD-COORDINATE", 2), ("E-MESH-DUPLICATE-NAME", 4), ("E-MESH-UNDEFINED-NODE", 7)]


def test_mesh_without_nodes(tmp_path):
    error = only_error(tmp_path, "TITRE\nnothing\nFINSF\nFIN\n")
    assert error.code == "E-MESH-NO-NODES"


def test_unreadable_file(tmp_path):
    with pytest.raises(DeckError) as caught:
        read_mesh(tmp_path / "absent.mail")
    assert caught.value.diagnostics[0].code == "E-MESH-IO"
