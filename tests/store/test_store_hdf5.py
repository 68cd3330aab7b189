"""Results store: every concept class round-trips; plain h5py sees the documented layout."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from datetime import datetime

import h5py
import numpy as np
import pytest

from ressort.base import concepts as c
from ressort.base.diagnostics import Diagnostic, Span
from ressort.base.outcomes import TestOutcome
from ressort.store.hdf5 import ResultsStore, open_results


def build_concepts() -> dict[str, c.Concept]:
    """One small, hand-made instance of every concept class, named as in a deck."""
    mesh = c.Mesh(node_names=["N1", "N2"], coords=np.array([[0.0, 0, 0], [1.0, 0, 0]]),
                  cell_names=["P1", "S1"], cell_types=["POI1", "SEG2"],
                  cell_nodes=[(1,), (0, 1)], groups_no={"MASSES": [0, 1]},
                  groups_ma={"RESSORT": [1]}, title="two nodes")
    model = c.Model(mesh=mesh, elements=[(1, "DIS_T"), (-1, "DIS_T")],
                    node_components={0: c.TRANSLATIONS, 1: c.TRANSLATIONS})
    cara = c.CaraElem(model=model, discrets=[
        c.DiscreteCharacteristic(0, "K_T_D_L", (1e3, 2e3, 3e3)),
        c.DiscreteCharacteristic(1, "M_T_D_N", (5.0,), repere="LOCAL")])
    load = c.CharMeca(model=model, imposed={(0, "DX"): 0.0, (0, "DY"): 0.0},
                      nodal_forces={(1, "DZ"): -9.81})
    dofs = [(n, comp) for n in (0, 1) for comp in c.TRANSLATIONS]
    numbering = c.DofNumbering(model=model, dofs=dofs,
                               blocked=np.array([True, True, False, False, False, False]),
                               imposed_values=np.zeros(6))
    stiffness = c.AssembledMatrix(numbering=numbering, values=np.diag(np.arange(1.0, 7.0)),
                                  option="RIGI_MECA")
    basis = c.ModalBasis(numbering=numbering, frequencies=np.array([1.5, 4.0]),
                         omega2=(2 * np.pi * np.array([1.5, 4.0])) ** 2,
                         shapes=np.arange(12.0).reshape(6, 2), mass_gene=np.array([1.0, 1.0]),
                         stiffness_gene=np.array([88.8, 631.7]), normalisation="MASS_GENE",
                         stiffness=stiffness)
    found: dict[str, c.Concept] = {
        "MA": mesh, "MO": model, "CARA": cara, "CH": load,
        "KEL": c.ElementaryMatrices(option="RIGI_MECA", model=model, cara=cara, loads=[load],
                                    element_dofs=[dofs[:3]], element_matrices=[np.eye(3)]),
        "VEL": c.ElementaryVectors(option="CHAR_MECA", loads=[load], model=model),
        "NU": numbering, "RIGI": stiffness,
        "FORCE": c.NodalField(numbering=numbering, values=np.linspace(0.0, 1.0, 6)),
        "MODES": basis,
        "NUGE": c.GeneralizedNumbering(basis=basis),
        "KGEN": c.GeneralizedMatrix(basis=basis, values=np.diag([88.8, 631.7])),
        "FGEN": c.GeneralizedVector(basis=basis, values=np.array([0.5, -0.5])),
        "LINST": c.RealList(values=np.linspace(0.0, 1.0, 11)),
        "FONC": c.Function(parameter="INST", result="DEPL", abscissae=np.array([0.0, 1.0]),
                           ordinates=np.array([0.0, 2.0]), left="CONSTANT"),
        "FORM": c.Formula(parameters=("X", "Y"), expression="X * Y",
                          evaluate=lambda X, Y: X * Y),
        "OBST": c.Obstacle(kind="BI_PLAN_Z", values=np.array([0.1, -0.1])),
    }
    for name, concept in found.items():
        concept.name = name
    return found


def flatten(arrays: dict, prefix: str = "") -> dict:
    """Stored.arrays as {dataset path: value}, dict values walked as subgroups."""
    flat = {}
    for key, value in arrays.items():
        if isinstance(value, dict):
            flat.update(flatten(value, f"{prefix}{key}/"))
        else:
            flat[prefix + key] = value
    return flat


def assert_same(read, expected) -> None:
    if isinstance(expected, list):
        assert read == expected
    else:
        np.testing.assert_array_equal(np.asarray(read), np.asarray(expected))
        assert np.asarray(read).shape == np.asarray(expected).shape


@pytest.fixture
def results(tmp_path):
    deck = tmp_path / "case.comm"
    deck.write_text("DEBUT()\nFIN()\n")
    path = tmp_path / "case.h5"
    everything = build_concepts()
    with ResultsStore(path, deck_path=deck) as store:
        for line, (name, concept) in enumerate(everything.items(), 1):
            store.put(name, concept, command=f"CMD_{name}", span=Span.point(str(deck), line, 1))
    return path, deck, everything


def test_every_concept_round_trips_through_plain_h5py(results):
    path, deck, everything = results
    with h5py.File(path, "r") as f:
        assert list(f["concepts"]) == list(everything)  # definition order kept
        for line, (name, concept) in enumerate(everything.items(), 1):
            group = f[f"concepts/{name}"]
            assert group.attrs["type"] == concept.type_name
            assert group.attrs["command"] == f"CMD_{name}"
            assert group.attrs["location"] == f"{deck}:{line}:1"
            assert group.attrs["complete"] and not group.attrs["streamed"]
            stored = concept.to_store()
            for key, value in stored.attrs.items():
                assert group.attrs[key] == value, (name, key)
            for key, value in flatten(stored.arrays).items():
                dataset = group[key]
                if isinstance(value, list):
                    assert dataset.dtype == h5py.string_dtype("utf-8")
                    assert [s for s in dataset.asstr()[()]] == value, (name, key)
                else:
                    assert_same(dataset[()], value)


def test_documented_paths_of_the_mesh_and_the_modes(results):
    path, _, _ = results
    with h5py.File(path, "r") as f:
        mesh = f["concepts/MA"]
        np.testing.assert_array_equal(mesh["coords"][:], [[0, 0, 0], [1, 0, 0]])
        assert list(mesh["node_names"].asstr()[:]) == ["N1", "N2"]
        np.testing.assert_array_equal(mesh["cell_nodes/offsets"][:], [0, 1, 3])
        np.testing.assert_array_equal(mesh["cell_nodes/values"][:], [1, 0, 1])
        np.testing.assert_array_equal(mesh["groups_no/MASSES"][:], [0, 1])
        assert mesh.attrs["title"] == "two nodes"
        modes = f["concepts/MODES"]
        np.testing.assert_array_equal(modes["FREQ"][:], [1.5, 4.0])
        assert modes["DEPL"].shape == (2, 6)  # (modes, dofs)
        assert modes.attrs["n_modes"] == 2 and modes.attrs["normalisation"] == "MASS_GENE"
        assert f["concepts/KEL/n_elements"].shape == () and f["concepts/KEL/n_elements"][()] == 1
        # references to other concepts are recorded by name
        assert f["concepts/MO"].attrs["link_mesh"] == "MA"
        assert list(f["concepts/KEL"].attrs["link_loads"]) == ["CH"]
        assert f["concepts/MODES"].attrs["link_stiffness"] == "RIGI"


def test_reader_api_matches_what_was_stored(results):
    path, _, everything = results
    with open_results(path) as reader:
        assert reader.status == "ok"
        assert reader.names() == list(everything)
        for name, concept in everything.items():
            view = reader.get(name)
            assert view.type_name == concept.type_name
            stored = concept.to_store()
            for key, value in stored.attrs.items():
                assert view.attrs[key] == value
            flat = flatten(stored.arrays)
            assert sorted(view.keys()) == sorted(flat)
            for key, value in flat.items():
                assert_same(view.array(key), value)
        modes = reader.get("MODES")
        second_mode = np.arange(12.0).reshape(6, 2)[:, 1]
        np.testing.assert_array_equal(modes.rows("DEPL", 1, 2), [second_mode])
        assert modes.links == {"numbering": "NU", "stiffness": "RIGI"}
        assert reader.get("MA").array("node_names") == ["N1", "N2"]
        with pytest.raises(KeyError):
            reader.get("NOPE")
        with pytest.raises(KeyError):
            modes.array("NOPE")


def test_root_attributes(results):
    path, deck, _ = results
    with h5py.File(path, "r") as f:
        attrs = dict(f.attrs)
    assert attrs["engine"] == "ressort" and attrs["engine_version"]
    assert attrs["deck_path"] == str(deck)
    assert attrs["deck_sha256"] == hashlib.sha256(deck.read_bytes()).hexdigest()
    started = datetime.fromisoformat(attrs["started"].replace("Z", "+00:00"))
    finished = datetime.fromisoformat(attrs["finished"].replace("Z", "+00:00"))
    assert started.tzinfo is not None and finished >= started
    assert attrs["status"] == "ok" and attrs["error"] == ""


def test_a_concept_defined_again_replaces_its_group(tmp_path):
    mesh = build_concepts()["MA"]
    with ResultsStore(tmp_path / "r.h5") as store:
        store.put("MA", mesh, command="LIRE_MAILLAGE")
        store.put("L", c.RealList(values=np.array([1.0])))
        mesh.groups_no["EXTRA"] = [1]
        store.put("MA", mesh, command="DEFI_GROUP")
        view = store.get("MA")
        assert view.command == "DEFI_GROUP"
        assert view.array("groups_no/EXTRA").tolist() == [1]
        assert store.names() == ["L", "MA"]
    with h5py.File(tmp_path / "r.h5", "r") as f:
        assert set(f["concepts/MA/groups_no"]) == {"MASSES", "EXTRA"}


def test_values_of_every_supported_kind(tmp_path):
    class Odd(c.Concept):
        type_name = "odd"

        def to_store(self):
            return c.Stored(attrs={"flag": True, "count": 3, "names": ["A", "B"], "skip": None},
                            arrays={"scalar": 2.5, "text": "hello", "empty_names": [],
                                    "deep/er/path": np.arange(3), "nested": {"a": {"b": [1, 2]}},
                                    "unicode": np.array(["é", "ü"]), "complex": np.array([1j])})

    with ResultsStore(tmp_path / "r.h5") as store:
        store.put("ODD", Odd())
        view = store.get("ODD")
        assert view.attrs["flag"] is True and view.attrs["count"] == 3
        assert view.attrs["names"] == ["A", "B"] and "skip" not in view.attrs
        assert view.array("scalar").shape == () and float(view.array("scalar")) == 2.5
        assert view.array("text") == "hello"
        assert view.array("empty_names") == []
        assert view.array("deep/er/path").tolist() == [0, 1, 2]
        assert view.array("nested/a/b").tolist() == [1, 2]
        assert view.array("unicode") == ["é", "ü"]
        assert view.array("complex")[0] == 1j


def test_reserved_attribute_names_are_refused(tmp_path):
    class Bad(c.Concept):
        def to_store(self):
            return c.Stored(attrs={"type": "mine"})

    with ResultsStore(tmp_path / "r.h5") as store, pytest.raises(ValueError):
        store.put("BAD", Bad())


def outcome(ok: bool, line: int, **changes) -> TestOutcome:
    values = dict(span=Span.point("case.comm", line, 1), command="TEST_RESU",
                  what="RESULTAT=DYNA NOM_CHAM=DEPL NOEUD=N2 NOM_CMP=DX INST=0.5",
                  extracted={"RESULTAT": "DYNA", "INST": np.float64(0.5), "NOEUD": "N2"},
                  reference="ANALYTIQUE", legend="", value=1.0005, expected=1.0,
                  error=5e-4, tolerance=1e-3, criterion="RELATIF", ok=ok)
    values.update(changes)
    return TestOutcome(**values)


def test_tests_and_messages_tables(tmp_path):
    path = tmp_path / "r.h5"
    store = ResultsStore(path)
    store.add_test(outcome(True, 12))
    store.add_test(outcome(False, 13, value=3 + 4j, expected=3 + 0j, legend="complex",
                           reference="NON_REGRESSION", criterion="ABSOLU", span=None))
    store.add_test(outcome(True, 14, value=7, expected=7, error=0.0))
    store.add_message(Diagnostic("W-SOMETHING", "be careful", Span.point("case.comm", 3, 5),
                                 hint="a hint", severity="warning", path="DYNA_VIBRA / CHOC[1]"))
    store.commit(force=True)  # what the interpreter does after a command (every 0.5 s)
    with h5py.File(path, "r", locking=False) as f:  # readable before close
        tests = f["tests"]
        assert tests.attrs["rows"] == 3
        assert list(tests["verdict"].asstr()[:]) == ["OK", "NOOK", "OK"]
        assert tests["line"][:].tolist() == [12, 0, 14]
        assert json.loads(tests["extracted"].asstr()[0]) == {"RESULTAT": "DYNA", "INST": 0.5,
                                                             "NOEUD": "N2"}
        assert tests["value"][1] == 3.0 and tests["value_imag"][1] == 4.0
        assert list(tests["value_type"].asstr()[:]) == ["R", "C", "I"]
        assert f["messages/code"].asstr()[0] == "W-SOMETHING"
        assert f["messages/col"][0] == 5
    store.close("nook")
    with open_results(path) as reader:
        rows = reader.tests()
        assert reader.status == "nook"
        assert [r["verdict"] for r in rows] == ["OK", "NOOK", "OK"]
        first = rows[0]
        assert first["file"] == "case.comm" and first["command"] == "TEST_RESU"
        assert first["value"] == 1.0005 and first["expected"] == 1.0
        assert first["error"] == 5e-4 and first["tolerance"] == 1e-3
        assert first["reference"] == "ANALYTIQUE" and first["criterion"] == "RELATIF"
        assert rows[1]["legend"] == "complex" and rows[1]["criterion"] == "ABSOLU"
        message = reader.messages()[0]
        assert message == {"code": "W-SOMETHING", "severity": "warning",
                           "message": "be careful", "file": "case.comm", "line": 3, "col": 5,
                           "path": "DYNA_VIBRA / CHOC[1]", "hint": "a hint"}


@pytest.mark.parametrize(("raised", "status"), [
    (None, "ok"), (KeyboardInterrupt, "interrupted"), (RuntimeError, "error")])
def test_context_manager_sets_the_final_status(tmp_path, raised, status):
    path = tmp_path / "r.h5"
    try:
        with ResultsStore(path) as store:
            if raised:
                raise raised("stopped here")
    except (KeyboardInterrupt, RuntimeError):
        pass
    assert store.closed
    store.close("ok")  # safe twice: nothing changes
    with open_results(path) as reader:
        assert reader.status == status
        assert reader.attrs["error"] == ("" if raised is None else "stopped here")


def test_nook_tests_make_the_default_status_nook(tmp_path):
    with ResultsStore(tmp_path / "r.h5") as store:
        store.add_test(outcome(False, 3))
    with open_results(tmp_path / "r.h5") as reader:
        assert reader.status == "nook"


def test_close_refuses_an_unknown_status(tmp_path):
    store = ResultsStore(tmp_path / "r.h5")
    with pytest.raises(ValueError):
        store.close("finished")
    store.close("error", "boom")
    with open_results(tmp_path / "r.h5") as reader:
        assert (reader.status, reader.attrs["error"]) == ("error", "boom")


def test_object_arrays_are_refused_with_a_clear_message(tmp_path):
    class Ragged(c.Concept):
        def to_store(self):
            return c.Stored(arrays={"rows": np.array([(1, 2), (3,)], dtype=object)})

    with ResultsStore(tmp_path / "r.h5") as store, pytest.raises(TypeError, match="ragged"):
        store.put("R", Ragged())


def test_a_concept_that_could_not_be_written_says_so(tmp_path):
    """``complete`` is written last, True only when every dataset was written."""
    class Half(c.Concept):
        type_name = "half"

        def to_store(self):
            return c.Stored(attrs={"n": 2}, arrays={"a": np.arange(3.0),
                                                    "b": np.array([(1, 2), (3,)], dtype=object)})

    path = tmp_path / "r.h5"
    with pytest.raises(TypeError), ResultsStore(path) as store:
        store.put("L", c.RealList(values=np.array([1.0])))
        store.put("H", Half())
    with h5py.File(path, "r") as f:
        assert f.attrs["status"] == "error"
        assert bool(f["concepts/L"].attrs["complete"]) is True
        half = f["concepts/H"]
        assert bool(half.attrs["complete"]) is False and half.attrs["n"] == 2
        assert list(half.attrs)[-1] == "complete"  # after the concept's own attributes
        assert half["a"][...].tolist() == [0.0, 1.0, 2.0] and "b" not in half


def test_test_rows_are_written_together_at_commit(tmp_path):
    path = tmp_path / "r.h5"
    store = ResultsStore(path, commit_seconds=0.0)
    for line in range(40):
        store.add_test(outcome(line % 3 != 0, line))
    with h5py.File(path, "r", locking=False) as f:
        assert f["tests"].attrs["rows"] == 0  # queued: the command has not ended yet
    store.commit()
    with h5py.File(path, "r", locking=False) as f:  # on disk while the run goes on
        assert f["tests"].attrs["rows"] == 40
        assert f["tests/line"][:].tolist() == list(range(40))
        assert list(f["tests/verdict"].asstr()[:3]) == ["NOOK", "OK", "OK"]
    store.add_test(outcome(True, 99))
    assert [r["line"] for r in store.tests()][-2:] == [39, 99]  # the live reader sees it
    store.close("nook")
    with open_results(path) as reader:
        assert len(reader.tests()) == 41


def test_test_rows_wait_for_the_commit_interval_but_never_for_the_end(tmp_path):
    path = tmp_path / "r.h5"
    store = ResultsStore(path, commit_seconds=3600.0)
    store.add_test(outcome(True, 1))
    store.commit()
    with h5py.File(path, "r", locking=False) as f:
        assert f["tests"].attrs["rows"] == 0  # within the interval: still queued
    store.add_test(outcome(False, 2))
    store.close("nook")  # the end of the run writes everything
    with open_results(path) as reader:
        assert [r["line"] for r in reader.tests()] == [1, 2]


READ_ON_DISK = """
import sys, h5py
with h5py.File(sys.argv[1], 'r', locking=False) as f:
    group = f['concepts'].get(sys.argv[2])
    print(None if group is None else bool(group.attrs['complete']))
"""


def test_a_command_s_concept_is_on_disk_before_the_next_command_starts(tmp_path):
    """What another process sees of the file when a command has just finished: its
    concept, complete (the store flushes at the end of every command that wrote)."""
    from ressort.interpreter.pipeline import run_deck

    deck = tmp_path / "case.comm"
    deck.write_text("DEBUT()\nL1 = DEFI_LIST_REEL(VALE=(0.0, 1.0, 2.0))\n"
                    "L2 = DEFI_LIST_REEL(VALE=(3.0,))\nFIN()\n")
    path = tmp_path / "case.h5"
    seen = {}

    def on_command(event):
        if event.finished and event.result:
            seen[event.result] = subprocess.run(
                [sys.executable, "-c", READ_ON_DISK, str(path), event.result],
                capture_output=True, text=True, check=True).stdout.strip()

    result = run_deck(deck, {}, path, on_command=on_command)
    assert result.status in ("ok", "nook")
    assert seen == {"L1": "True", "L2": "True"}


def test_an_in_memory_store_writes_nothing_to_disk(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    first = ResultsStore("same.h5", in_memory=True)
    second = ResultsStore("same.h5", in_memory=True)  # one name, two files
    first.put("L", c.RealList(values=np.array([1.0, 2.0])), command="DEFI_LIST_REEL")
    first.commit()
    assert first.get("L").array("values").tolist() == [1.0, 2.0] and "L" not in second
    first.close("ok")
    second.close("ok")
    assert list(tmp_path.iterdir()) == []


def test_the_store_imports_nothing_above_its_layer():
    """base < host < store: the store knows no command, no interpreter, no CLI."""
    code = ("import json, sys, ressort.store, ressort.store.views; print(json.dumps(sorted("
            "{m.split('.')[1] for m in sys.modules if m.startswith('ressort.')})))")
    found = json.loads(subprocess.run([sys.executable, "-c", code], capture_output=True,
                                      text=True, check=True).stdout)
    assert set(found) <= {"base", "host", "store", "formats"}, found
