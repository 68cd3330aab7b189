"""The ahead-of-time compiled entry kernels (engine/numerics/_aot.py, aot_build.py):
bit for bit the plain-Python twin for EULER and every scheme, the same non-finite status
(numpy's error model), never a module built from other sources, the JIT when disabled
or when a call matches no export, and a seed run that does not import numba."""

from __future__ import annotations

import importlib.util
import json
import os
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from ressort.numerics import _aot, _jit
from ressort.numerics import problem as problem_module
from ressort.numerics.cases import mixed_problem, seed_problem
from ressort.numerics.driver import run_in_memory
from ressort.numerics.errors import NonFiniteState
from ressort.numerics.kernel import is_compiled, scheme_kernels
from ressort.numerics.kernel_arrays import Workspace
from ressort.numerics.problem import Excitation, TransientProblem
from ressort.numerics.schemes.registry import SCHEMES
from ressort.numerics.schemes.setup import SchemeSettings
from ressort.numerics.timestep import problem_limit_period
from ressort.numerics.warm_up import without_film

ROOT = Path(__file__).resolve().parents[2]
EULER_FIELDS = ("t", "order", "q", "v", "a", "choc")


def pycc_usable() -> bool:
    """numba's ahead-of-time compiler and a C compiler are both there."""
    compiler = os.environ.get("CC", "cc").split()[0]
    return importlib.util.find_spec("numba.pycc") is not None and bool(shutil.which(compiler))


@pytest.fixture
def aot(monkeypatch):
    """The AOT module in strict mode: a call that no export takes fails the test."""
    monkeypatch.delenv("RESSORT_INTERPRETED", raising=False)
    monkeypatch.setenv(_aot.ENV_SWITCH, "")
    if _aot.entry_kernels("schemes.euler") is None:
        if not pycc_usable():
            pytest.skip("numba.pycc or a C compiler is missing: runs use the JIT kernels")
        pytest.fail("no AOT module for these sources: run `make` "
                    "(python -m ressort.numerics.aot_build)")
    monkeypatch.setenv(_aot.ENV_SWITCH, "strict")


def assert_identical(first, second, fields):
    for name in fields:
        x, y = getattr(first, name), getattr(second, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y), f"{name}: max difference {np.max(np.abs(x - y))}"


def scheme_case(scheme: str) -> tuple[TransientProblem, SchemeSettings]:
    """A small problem each scheme accepts: chocs (dry for RUNGE_KUTTA and DEVOGE,
    which refuse fluid films), a one-mode oscillator for NEWMARK (no chocs); EULER's
    settings are the problem's own."""
    if scheme == "NEWMARK":
        problem = TransientProblem(mass=np.array([2.0]), stiffness=np.array([80.0]),
                                   damping=np.array([0.3]), t0=0.0, dt=1.0e-3, n_steps=300,
                                   excitations=[Excitation(vector=np.array([1.0]))],
                                   v0=np.array([0.2]))
    else:
        problem = mixed_problem(n_steps=300)
        if scheme.startswith(("RUNGE", "DEVOGE")):
            problem = without_film(problem)
    return problem, SchemeSettings(scheme=scheme, t_end=problem.n_steps * problem.dt,
                                   limit_period=problem_limit_period(problem))


# ----------------------------------------------------------------- bit for bit


def test_euler_aot_equals_the_twin_bit_for_bit(aot):
    euler = scheme_kernels("EULER", False).advance
    assert _aot.is_aot(euler) and is_compiled(euler)
    for problem in (seed_problem(1, t_end=4.0e-3), mixed_problem(n_steps=400)):
        compiled = run_in_memory(problem, interpreted=False)
        chunked = run_in_memory(problem, interpreted=False, chunk_rows=3, steps_per_call=7)
        twin = run_in_memory(problem, interpreted=True)
        assert compiled.summary.compiled and not twin.summary.compiled
        assert_identical(compiled, twin, EULER_FIELDS)
        assert_identical(chunked, twin, EULER_FIELDS)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_every_scheme_aot_equals_the_twin_bit_for_bit(aot, scheme):
    assert _aot.is_aot(scheme_kernels(scheme, False).advance)
    problem, settings = scheme_case(scheme)
    compiled = run_in_memory(problem, settings, interpreted=False)
    twin = run_in_memory(problem, settings, interpreted=True)
    assert compiled.summary.compiled and compiled.summary.steps_done > 5
    assert_identical(compiled, twin, (*EULER_FIELDS, "dt"))
    assert compiled.summary.evaluations == twin.summary.evaluations


# --------------------------------------------------------- numpy's error model


def zero_width_table(monkeypatch) -> TransientProblem:
    """A problem whose excitation table, once packed, has two equal abscissae: the
    first step's extrapolation divides by zero (pack itself refuses such a table, so the
    packed arrays are edited behind it, as the problem is built). numpy's error model
    gives -inf, the loop reports a non-finite state; numba's default model would raise
    ZeroDivisionError."""
    real_pack = problem_module.pack

    def pack_with_zero_width(problem):
        data = real_pack(problem)
        return data._replace(exc_x=np.array([0.5, 0.5]))

    monkeypatch.setattr(problem_module, "pack", pack_with_zero_width)
    function = Excitation(np.ones(1), abscissae=np.array([0.0, 1.0]),
                          ordinates=np.array([1.0, 2.0]), left="LINEAIRE", right="LINEAIRE")
    return TransientProblem(np.ones(1), np.array([4.0]), np.zeros(1), 0.0, 1.0e-3, 20,
                            excitations=[function])


def outcome(run):
    with np.errstate(all="ignore"):
        try:
            run()
        except NonFiniteState as error:
            return "non-finite", error.t
    return "completed", None


def test_division_by_zero_is_a_non_finite_state_under_aot_as_in_the_twin(aot, monkeypatch):
    problem = zero_width_table(monkeypatch)
    compiled = outcome(lambda: run_in_memory(problem, interpreted=False))
    assert compiled == outcome(lambda: run_in_memory(problem, interpreted=True))
    assert compiled == ("non-finite", 0.0)


@pytest.mark.parametrize("scheme", SCHEMES)
def test_every_scheme_reports_the_twins_status_on_a_division_by_zero(aot, monkeypatch,
                                                                       scheme):
    problem = zero_width_table(monkeypatch)
    settings = SchemeSettings(scheme=scheme, t_end=problem.n_steps * problem.dt,
                              limit_period=problem_limit_period(problem))
    compiled = outcome(lambda: run_in_memory(problem, settings, interpreted=False))
    twin = outcome(lambda: run_in_memory(problem, settings, interpreted=True))
    assert compiled == twin and compiled[0] == "non-finite"


# ---------------------------------------------------------------- staleness


def test_the_module_name_follows_every_numerics_source(tmp_path):
    copy = tmp_path / "numerics"
    shutil.copytree(ROOT / "engine" / "numerics", copy,
                    ignore=shutil.ignore_patterns("__pycache__"))
    version = _aot.installed_numba_version()
    assert version is not None
    assert _aot.module_name(version, copy) == _aot.module_name(version)
    layout = copy / "layout.py"
    layout.write_text(layout.read_text() + "\n# an edit\n")
    assert _aot.module_name(version, copy) != _aot.module_name(version)
    assert _aot.module_name("0.0.1") != _aot.module_name(version)


def test_a_module_built_from_other_sources_is_not_loaded(aot, monkeypatch):
    monkeypatch.setattr(_aot, "_loaded", _aot._NOT_LOADED)
    monkeypatch.setattr(_aot, "sources_digest", lambda *args: "edited-since-the-build")
    monkeypatch.setenv(_aot.ENV_SWITCH, "")
    assert _aot.entry_kernels("schemes.euler") is None
    module = scheme_kernels("EULER", False)
    assert module.__name__ == "ressort.numerics.schemes.euler" and hasattr(module.advance,
                                                                      "py_func")
    assert run_in_memory(seed_problem(1, t_end=1.0e-4)).summary.compiled
    monkeypatch.setattr(_aot, "_loaded", _aot._NOT_LOADED)
    monkeypatch.setenv(_aot.ENV_SWITCH, "strict")  # strict: no silent fall-back to the JIT
    with pytest.raises(RuntimeError, match="no ahead-of-time module is built"):
        _aot.entry_kernels("schemes.euler")


def test_a_half_written_module_is_not_loaded(aot, monkeypatch, tmp_path):
    library, manifest = _aot._find_module()
    shutil.copy(manifest, tmp_path / manifest.name)  # the manifest without its library
    monkeypatch.setattr(_aot, "candidate_folders", lambda version, digest=None: [tmp_path])
    assert _aot._find_module() is None
    shutil.copy(library, tmp_path / library.name)
    assert _aot._find_module() == (tmp_path / library.name, tmp_path / manifest.name)


# ------------------------------------------------------- switches and fallback


def test_the_switch_disables_aot_and_interpreted_still_means_plain_python(monkeypatch):
    monkeypatch.setenv(_aot.ENV_SWITCH, "0")
    assert _aot.entry_kernels("schemes.euler") is None
    assert hasattr(scheme_kernels("EULER", False).advance, "py_func")  # numba's JIT dispatcher
    assert hasattr(scheme_kernels("NEWMARK", False).advance, "py_func")
    monkeypatch.setenv(_aot.ENV_SWITCH, "")
    monkeypatch.setenv("RESSORT_INTERPRETED", "1")
    assert _aot.entry_kernels("schemes.euler") is None
    assert not is_compiled(scheme_kernels("EULER").advance)


def test_a_call_no_export_takes_goes_to_the_jit_or_fails_in_strict_mode(monkeypatch):
    bare = _aot.AotKernels("schemes.euler", _aot.AotEntry("schemes.euler", []))
    monkeypatch.setattr(_aot, "_loaded", {"schemes.euler": bare})
    monkeypatch.delenv("RESSORT_INTERPRETED", raising=False)
    monkeypatch.setenv(_aot.ENV_SWITCH, "")
    problem = mixed_problem(n_steps=50)
    through_jit = run_in_memory(problem, interpreted=False)
    assert through_jit.summary.compiled
    assert_identical(through_jit, run_in_memory(problem, interpreted=True), EULER_FIELDS)
    monkeypatch.setenv(_aot.ENV_SWITCH, "strict")
    with pytest.raises(TypeError, match="no AOT signature"):
        run_in_memory(problem, interpreted=False)


def test_argument_descriptions_match_numba_typeof():
    numba = pytest.importorskip("numba")
    from ressort.numerics.aot_build import describe_type

    readonly = np.zeros(4)
    readonly.flags.writeable = False
    values = [np.zeros((2, 3)), np.zeros((2, 3), order="F"), np.zeros((4, 4))[:, ::2],
              np.zeros((3, 0, 0)), np.zeros(3, dtype=np.int64), readonly, 3, 2.5, True,
              np.int64(7), np.float64(1.5), np.int32(2), mixed_problem(n_steps=2).arrays,
              Workspace(*(np.zeros((k, 3)) for k in range(1, 8)))]
    for value in values:
        recorded = json.loads(json.dumps(describe_type(numba.typeof(value))))  # as stored
        assert _aot._describe(value) == _aot._frozen(recorded), value


def test_a_namedtuple_export_takes_its_class_with_every_field_accepted():
    arrays = Workspace(*(np.zeros((k, 3)) for k in range(1, 8)))
    exported = _aot._describe(arrays)
    assert _aot._accepts(exported, _aot._describe(arrays._replace(kin=np.zeros((5, 3)))))
    assert not _aot._accepts(exported, _aot._describe(tuple(arrays)))  # a plain tuple
    assert not _aot._accepts(exported, _aot._describe(arrays._replace(kin=np.zeros(3))))
    assert not _aot._accepts(exported, _aot._describe(
        arrays._replace(kin=np.zeros((5, 3), dtype=np.int64))))


def test_an_any_layout_export_takes_contiguous_arrays_and_not_the_reverse():
    any_layout = ("array", "<f8", 2, "A", True, True)
    contiguous = ("array", "<f8", 2, "C", True, True)
    assert _aot._accepts(any_layout, contiguous)
    assert not _aot._accepts(contiguous, any_layout)
    assert not _aot._accepts(contiguous, ("array", "<f4", 2, "C", True, True))
    assert not _aot._accepts(contiguous, ("array", "<f8", 2, "C", False, True))
    assert not _aot._accepts(("scalar", "<i8"), ("scalar", "<f8"))


# ----------------------------------------------------------------- a real run


def test_a_seed_run_does_not_import_numba(aot, tmp_path):
    code = ("import sys; from ressort.cli.main import main; "
            f"code = main(['run', 'decks/sdnd111a.export', '--out', {str(tmp_path)!r}]); "
            "print('exit', code, 'numba imported:', 'numba' in sys.modules)")
    env = {**os.environ, _aot.ENV_SWITCH: "strict"}
    env.pop("RESSORT_INTERPRETED", None)
    done = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.stdout.strip().splitlines()[-1] == "exit 0 numba imported: False", \
        done.stdout + done.stderr


def test_the_build_flags_carry_the_kernels_error_model_and_are_restored():
    pytest.importorskip("numba")
    if importlib.util.find_spec("numba.pycc") is None:
        pytest.skip("this numba has no ahead-of-time compiler")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pycc's pending-deprecation notice
        from numba.pycc import compiler as pycc_compiler

    from ressort.numerics.aot_build import kernel_flags

    original = pycc_compiler.Flags
    with kernel_flags(pycc_compiler):
        assert pycc_compiler.Flags().error_model == _jit.KERNEL_OPTIONS["error_model"]
    assert pycc_compiler.Flags is original and original().error_model == "python"



def test_without_pycc_the_build_says_so_and_leaves_the_jit(monkeypatch):
    pytest.importorskip("numba")
    from ressort.numerics import aot_build

    monkeypatch.setenv(_aot.ENV_SWITCH, "")  # build() sets it for its warm-ups
    monkeypatch.delenv("RESSORT_INTERPRETED", raising=False)
    monkeypatch.setitem(sys.modules, "numba.pycc", None)  # as in a numba without it
    said = []
    assert aot_build.build(say=said.append) is None
    assert said and "ahead-of-time compiler is missing" in said[0]
    assert "JIT kernels are used" in said[0]
