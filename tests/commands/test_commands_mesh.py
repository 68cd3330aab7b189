"""LIRE_MAILLAGE and DEFI_GROUP called directly with a RunContext."""

from __future__ import annotations

import pytest
from support.context import context

from ressort.base.concepts import Mesh
from ressort.base.diagnostics import DeckError, Span
from ressort.commands.mesh import defi_group, lire_maillage, nodes_of_cells

MESH = """\
COOR_3D
A 0. 0. 0.
B 1. 0. 0.
C 2. 0. 0.
D 3. 0. 0.
M 0.5 0. 0.
FINSF
POI1
PA A
PD D
FINSF
SEG3
S1 A B M
FINSF
SEG2
S2 B C
S3 C D
FINSF
GROUP_MA NOM=SPRINGS
S1 S2
FINSF
GROUP_MA NOM=MASSES
PA PD
FINSF
GROUP_NO NOM=ENDS
A D
FINSF
FIN
"""


@pytest.fixture
def ctx(tmp_path):
    mesh_file = tmp_path / "case.mail"
    mesh_file.write_text(MESH)
    deck = tmp_path / "case.comm"
    return context(deck, command="LIRE_MAILLAGE", span=Span.point(str(deck), 2, 6),
                   units={20: mesh_file})


@pytest.fixture
def mesh(ctx) -> Mesh:
    return lire_maillage({"UNITE": 20, "FORMAT": "ASTER"}, ctx)


def names(mesh: Mesh, indices, kind="node"):
    table = mesh.node_names if kind == "node" else mesh.cell_names
    return [table[i] for i in indices]


def fails(call) -> tuple[str, str | None, str | None, str]:
    with pytest.raises(DeckError) as caught:
        call()
    diagnostic = caught.value.diagnostics[0]
    return diagnostic.code, diagnostic.path, diagnostic.hint, diagnostic.message


# ----------------------------------------------------------------------------- LIRE_MAILLAGE


def test_lire_maillage_reads_unit_20(mesh, ctx):
    assert mesh.node_names == ["A", "B", "C", "D", "M"]
    assert mesh.groups_ma == {"SPRINGS": [2, 3], "MASSES": [0, 1]}
    assert any(m.severity == "info" and "5 nodes, 5 cells" in m.message for m in ctx.messages)


def test_lire_maillage_other_unit_and_defaults(ctx, tmp_path):
    other = tmp_path / "other.mail"
    other.write_text("COOR_1D\nX 1.\nFINSF\nFIN\n")
    ctx.units[21] = other
    assert lire_maillage({"UNITE": 21}, ctx).node_names == ["X"]
    assert lire_maillage({}, ctx).node_names[0] == "A"  # UNITE defaults to 20


def test_lire_maillage_med_refuses_a_native_mesh_file(ctx):
    code, path, hint, message = fails(lambda: lire_maillage({"UNITE": 20, "FORMAT": "MED"},
                                                            ctx))
    assert code == "E-MED-READ" and path == "LIRE_MAILLAGE / UNITE" and "MED" in hint
    assert "not a MED file" in message


def test_lire_maillage_without_a_file_on_the_unit(ctx):
    code, _, hint, message = fails(lambda: lire_maillage({"UNITE": 33}, ctx))
    assert code == "E-UNIT" and "33" in message and "--unit 33" in hint


def test_mesh_errors_point_at_the_mesh_and_name_the_deck_call(ctx, tmp_path):
    bad = tmp_path / "bad.mail"
    bad.write_text("COOR_3D\nA 0. 0. 0.\nFINSF\nSEG2\nS1 A Z\nFINSF\nFIN\n")
    ctx.units[20] = bad
    with pytest.raises(DeckError) as caught:
        lire_maillage({"UNITE": 20}, ctx)
    diagnostic = caught.value.diagnostics[0]
    assert diagnostic.code == "E-MESH-UNDEFINED-NODE"
    assert (diagnostic.span.file, diagnostic.span.line) == (str(bad), 5)
    assert diagnostic.notes == (f"read by LIRE_MAILLAGE at {ctx.current_span}",)


def test_mesh_warnings_reach_the_context(ctx, tmp_path):
    odd = tmp_path / "odd.mail"
    odd.write_text("COOR_1D\nA_VERY_LONG_NAME 0.\nFINSF\nFIN\n")
    ctx.units[20] = odd
    lire_maillage({"UNITE": 20}, ctx)
    warning = next(m for m in ctx.messages if m.severity == "warning")
    assert warning.code == "W-MESH-LONG-NAME" and f"{odd}:2:1" in warning.message


# ----------------------------------------------------------------------------- DEFI_GROUP


def test_crea_group_ma_forms(mesh, ctx):
    result = defi_group({"MAILLAGE": mesh, "CREA_GROUP_MA": [
        {"NOM": "ALL", "TOUT": "OUI"},
        {"NOM": "PICKED", "MAILLE": ("S3", "PA", "S3")},
        {"NOM": "BOTH", "GROUP_MA": ("MASSES", "SPRINGS")},
        {"NOM": "ONE", "GROUP_MA": "SPRINGS"},
        {"NOM": "LINES", "TOUT": "OUI", "TYPE_MAILLE": "1D"},
        {"NOM": "UNI", "UNION": ("PICKED", "SPRINGS")},
        {"NOM": "INTER", "INTERSEC": ("ALL", "PICKED")},
        {"NOM": "DIFF", "DIFFE": ("ALL", "SPRINGS", "MASSES")},
    ]}, ctx)
    assert result is mesh  # reuse: the same object, updated
    groups = {k: names(mesh, v, "cell") for k, v in mesh.groups_ma.items()}
    assert groups["ALL"] == ["PA", "PD", "S1", "S2", "S3"]
    assert groups["PICKED"] == ["S3", "PA"]
    assert groups["BOTH"] == ["PA", "PD", "S1", "S2"]
    assert groups["ONE"] == ["S1", "S2"]
    assert groups["LINES"] == ["S1", "S2", "S3"]
    assert groups["UNI"] == ["S3", "PA", "S1", "S2"]
    assert groups["INTER"] == ["PA", "S3"]
    assert groups["DIFF"] == ["S3"]


def test_crea_group_no_forms(mesh, ctx):
    defi_group({"MAILLAGE": mesh, "CREA_GROUP_NO": [
        {"NOM": "EVERY", "TOUT": "OUI"},
        {"NOM": "PICKED", "NOEUD": ("C", "A")},
        {"NOM": "COPY", "GROUP_NO": "ENDS"},
        {"NOM": "SPRING_NODES", "GROUP_MA": ("SPRINGS",)},
        {"NOM": "CORNERS", "GROUP_MA": "SPRINGS", "CRIT_NOEUD": "SOMMET"},
        {"NOM": "MIDDLES", "GROUP_MA": "SPRINGS", "CRIT_NOEUD": "MILIEU"},
        {"NOM": ("N_SPRINGS", "N_MASSES"), "GROUP_MA": ("SPRINGS", "MASSES")},
        {"GROUP_MA": ("MASSES",)},  # no NOM: named like the cell group
        {"NOM": "SECOND", "GROUP_NO": "PICKED", "NUME_INIT": 2, "NUME_FIN": 2},
    ]}, ctx)
    groups = {k: names(mesh, v) for k, v in mesh.groups_no.items()}
    assert groups["EVERY"] == ["A", "B", "C", "D", "M"]
    assert groups["PICKED"] == ["C", "A"]
    assert groups["COPY"] == ["A", "D"]
    assert groups["SPRING_NODES"] == ["A", "B", "C", "M"]
    assert groups["CORNERS"] == ["A", "B", "C"]
    assert groups["MIDDLES"] == ["M"]
    assert groups["N_SPRINGS"] == ["A", "B", "C", "M"] and groups["N_MASSES"] == ["A", "D"]
    assert groups["MASSES"] == ["A", "D"]
    assert groups["SECOND"] == ["A"]


def test_tout_group_ma_makes_one_node_group_per_cell_group(mesh, ctx):
    mesh.groups_no["MASSES"] = [4]  # an existing node group keeps its content
    defi_group({"MAILLAGE": mesh, "CREA_GROUP_NO": [{"TOUT_GROUP_MA": "OUI"}]}, ctx)
    assert names(mesh, mesh.groups_no["SPRINGS"]) == ["A", "B", "C", "M"]
    assert mesh.groups_no["MASSES"] == [4]
    assert any(m.code == "W-MESH-GROUP-EXISTS" for m in ctx.messages)


def test_destructions_come_before_creations(mesh, ctx):
    defi_group({"MAILLAGE": mesh,
                "CREA_GROUP_MA": [{"NOM": "SPRINGS", "MAILLE": ("S3",)}],
                "DETR_GROUP_MA": [{"NOM": ("SPRINGS", "MASSES")}],
                "DETR_GROUP_NO": [{"NOM": ("ENDS",)}]}, ctx)
    assert names(mesh, mesh.groups_ma["SPRINGS"], "cell") == ["S3"]
    assert "MASSES" not in mesh.groups_ma and mesh.groups_no == {}


def test_cell_groups_made_first_can_feed_node_groups(mesh, ctx):
    defi_group({"MAILLAGE": mesh, "CREA_GROUP_NO": [{"NOM": "LAST", "GROUP_MA": "TAIL"}],
                "CREA_GROUP_MA": [{"NOM": "TAIL", "MAILLE": "S3"}]}, ctx)
    assert names(mesh, mesh.groups_no["LAST"]) == ["C", "D"]


def test_unknown_names_get_a_hint_and_the_keyword_path(mesh, ctx):
    code, path, hint, message = fails(lambda: defi_group({"MAILLAGE": mesh, "CREA_GROUP_MA": [
        {"NOM": "OK", "TOUT": "OUI"}, {"NOM": "G", "MAILLE": ("S1", "S4")}]}, ctx))
    assert code == "E-MESH-UNKNOWN-CELL" and "'S4'" in message
    assert path == "DEFI_GROUP / CREA_GROUP_MA[2] / MAILLE"
    assert "did you mean" in hint and "'S1'" in hint
    assert "OK" not in mesh.groups_ma  # a failed DEFI_GROUP leaves the mesh unchanged

    code, path, hint, _ = fails(lambda: defi_group({"MAILLAGE": mesh, "CREA_GROUP_NO": [
        {"NOM": "G", "GROUP_MA": "SPRING"}]}, ctx))
    assert code == "E-MESH-UNKNOWN-GROUP" and path == "DEFI_GROUP / CREA_GROUP_NO[1] / GROUP_MA"
    assert "'SPRINGS'" in hint

    code, path, hint, _ = fails(lambda: defi_group({"MAILLAGE": mesh, "CREA_GROUP_NO": [
        {"NOM": "G", "NOEUD": ("a",)}]}, ctx))
    assert code == "E-MESH-UNKNOWN-NODE" and path == "DEFI_GROUP / CREA_GROUP_NO[1] / NOEUD"
    assert "case-sensitive" in hint

    code, path, _, _ = fails(lambda: defi_group({"MAILLAGE": mesh, "CREA_GROUP_NO": [
        {"NOM": "G", "GROUP_NO": ("END",)}]}, ctx))
    assert code == "E-MESH-UNKNOWN-GROUP" and path.endswith("CREA_GROUP_NO[1] / GROUP_NO")


def test_existing_group_names_and_bad_counts_are_errors(mesh, ctx):
    code, path, hint, _ = fails(lambda: defi_group({"MAILLAGE": mesh, "CREA_GROUP_MA": [
        {"NOM": "SPRINGS", "TOUT": "OUI"}]}, ctx))
    assert code == "E-MESH-GROUP-EXISTS" and path == "DEFI_GROUP / CREA_GROUP_MA[1] / NOM"
    assert "DETR_GROUP_MA" in hint
    code, _, _, _ = fails(lambda: defi_group({"MAILLAGE": mesh, "CREA_GROUP_NO": [
        {"NOM": ("X", "Y", "Z"), "GROUP_MA": ("SPRINGS", "MASSES")}]}, ctx))
    assert code == "E-MESH-NOM-COUNT"
    code, path, _, _ = fails(lambda: defi_group({"MAILLAGE": mesh, "CREA_GROUP_NO": [
        {"NOM": "R", "GROUP_NO": "ENDS", "NUME_INIT": 2, "NUME_FIN": 5}]}, ctx))
    assert code == "E-MESH-BAD-RANGE" and path.endswith("NUME_INIT")
    code, path, _, _ = fails(lambda: defi_group({"MAILLAGE": mesh, "CREA_GROUP_MA": [
        {"NOM": "GEOM", "OPTION": "SPHERE"}]}, ctx))
    assert code == "E-NOT-SUPPORTED" and path == "DEFI_GROUP / CREA_GROUP_MA[1] / OPTION"


def test_empty_results_and_missing_groups_are_warnings(mesh, ctx):
    defi_group({"MAILLAGE": mesh, "CREA_GROUP_MA": [{"NOM": "NONE", "INTERSEC": ("MASSES",
                                                                                "SPRINGS")}],
                "DETR_GROUP_NO": [{"NOM": "ENDZ"}]}, ctx)
    assert "NONE" not in mesh.groups_ma and "ENDS" in mesh.groups_no
    codes = [m.code for m in ctx.messages if m.severity == "warning"]
    assert codes == ["W-MESH-NO-SUCH-GROUP", "W-MESH-EMPTY-GROUP"]


def test_nodes_of_cells_by_criterion(mesh):
    seg3 = [mesh.cell_index("S1")]
    assert names(mesh, nodes_of_cells(mesh, seg3)) == ["A", "B", "M"]
    assert names(mesh, nodes_of_cells(mesh, seg3, "SOMMET")) == ["A", "B"]
    assert names(mesh, nodes_of_cells(mesh, seg3, "MILIEU")) == ["M"]
    assert nodes_of_cells(mesh, seg3, "CENTRE") == []
