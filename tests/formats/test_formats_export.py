"""The .export launcher file reader: records, relative paths, units, and its errors."""

from __future__ import annotations

import pytest

from ressort.base.diagnostics import DeckError
from ressort.formats import read_export

EXPORT = """\
# a suite case
P time_limit 60
P testlist verification sequential
A memjeveux 64
F comm case.comm D 1
F mail meshes/case.mail D 20   # mesh on unit 20
F resu case.resu R 8
F rmed out/case.rmed R 80
R repe results_dir R 0
"""


def make_case(tmp_path, text: str = EXPORT):
    (tmp_path / "meshes").mkdir(parents=True)
    (tmp_path / "case.comm").write_text("DEBUT()\nFIN()\n")
    (tmp_path / "meshes" / "case.mail").write_text("FIN\n")
    export = tmp_path / "case.export"
    export.write_text(text)
    return export


def test_records_and_paths_relative_to_the_export_folder(tmp_path):
    spec = read_export(make_case(tmp_path))
    assert spec.parameters == {"time_limit": "60", "testlist": "verification sequential"}
    assert spec.arguments == {"memjeveux": "64"}
    assert spec.comm == tmp_path / "case.comm"
    assert spec.comm_files == [tmp_path / "case.comm"]
    assert spec.units == {20: tmp_path / "meshes" / "case.mail"}
    assert spec.result_units == {8: tmp_path / "case.resu", 80: tmp_path / "out" / "case.rmed"}
    results = spec.results
    assert [(r.kind, r.unit, r.directory) for r in results] == [
        ("resu", 8, False), ("rmed", 80, False), ("repe", 0, True)]
    assert results[0].line == 7 and not results[0].data


def test_absolute_paths_are_kept(tmp_path):
    comm = tmp_path / "elsewhere.comm"
    comm.write_text("FIN()\n")
    export = tmp_path / "sub" / "a.export"
    export.parent.mkdir()
    export.write_text(f"F comm {comm} D 1\n")
    assert read_export(export).comm == comm


def test_the_reader_works_from_another_working_directory(tmp_path, monkeypatch):
    export = make_case(tmp_path)
    monkeypatch.chdir(tmp_path / "meshes")
    spec = read_export("../" + export.name)
    assert spec.units[20].is_absolute()  # still valid if the caller changes directory
    assert spec.units[20].resolve() == (tmp_path / "meshes" / "case.mail").resolve()


def errors_of(tmp_path, text: str, **options):
    export = make_case(tmp_path, text)
    with pytest.raises(DeckError) as caught:
        read_export(export, **options)
    for diagnostic in caught.value.diagnostics:
        assert diagnostic.span.file == str(export)
    return [(d.code, d.span.line, d.span.col) for d in caught.value.diagnostics]


def test_missing_comm(tmp_path):
    assert errors_of(tmp_path, "P time_limit 60\nF mail meshes/case.mail D 20\n") == [
        ("E-EXPORT-NO-COMM", 1, 1)]


def test_bad_lines(tmp_path):
    text = ("F comm case.comm D 1\n"
            "X what is this\n"
            "F mail meshes/case.mail D\n"
            "F mail meshes/case.mail  Q 20\n"
            "F mail meshes/case.mail D twenty\n"
            "P\n")
    assert errors_of(tmp_path, text) == [
        ("E-EXPORT-BAD-LINE", 2, 1), ("E-EXPORT-BAD-LINE", 3, 1), ("E-EXPORT-BAD-LINE", 4, 26),
        ("E-EXPORT-BAD-LINE", 5, 27), ("E-EXPORT-BAD-LINE", 6, 1)]


def test_missing_input_and_duplicate_unit(tmp_path):
    text = ("F comm case.comm D 1\nF mail meshes/case.mail D 20\nF mail other.mail D 21\n"
            "F mmed meshes/case.mail D 20\n")
    assert errors_of(tmp_path, text) == [("E-EXPORT-MISSING-FILE", 3, 8),
                                         ("E-EXPORT-DUPLICATE-UNIT", 4, 27)]
    spec = read_export(make_case(tmp_path / "again", "F comm c.comm D 1\n"), check_inputs=False)
    assert spec.comm == tmp_path / "again" / "c.comm"


def test_unreadable_export(tmp_path):
    with pytest.raises(DeckError) as caught:
        read_export(tmp_path / "none.export")
    assert caught.value.diagnostics[0].code == "E-EXPORT-IO"
