"""Stopping a run: the first Ctrl-C stops any statement, the time limit (``P time_limit``,
``--time-limit``) is honoured by deck loops, the kernel and the eigensolver, and a
stopped run ends with its own exit status and a valid results file."""

from __future__ import annotations

import dataclasses
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.linalg

from ressort.cli import main as cli
from ressort.numerics import stoppable
from ressort.numerics.cases import seed_problem
from ressort.numerics.driver import integrate, run_in_memory

DECKS = Path(__file__).resolve().parents[2] / "decks"
ENDLESS = "DEBUT()\nX = 1.\nfor i in range(10**12):\n    X = X + 1.\nFIN()\n"


def _endless(folder: Path) -> Path:
    deck = folder / "endless.comm"
    deck.write_text(ENDLESS)
    return deck


def test_the_first_ctrl_c_stops_a_deck_loop(tmp_path: Path) -> None:
    deck = _endless(tmp_path)
    process = subprocess.Popen([sys.executable, "-m", "ressort", "run", str(deck)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    results = tmp_path / "endless.h5"
    deadline = time.monotonic() + 60
    while not results.exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(0.5)  # well inside the loop
    process.send_signal(signal.SIGINT)  # once
    _, err = process.communicate(timeout=15)
    assert process.returncode == 130, err.decode()
    assert "E-INTERRUPTED" in err.decode()
    assert f"{deck}:3:1:" in err.decode() or f"{deck}:4:5:" in err.decode()  # where it was
    with h5py.File(results, "r") as f:
        assert f.attrs["status"] == "interrupted"


def test_time_limit_option_stops_a_deck_loop(tmp_path: Path, capsys) -> None:
    deck = _endless(tmp_path)
    started = time.monotonic()
    assert cli.main(["run", str(deck), "--time-limit", "2"]) == 124
    assert time.monotonic() - started < 20
    err = capsys.readouterr().err
    assert "E-TIME-LIMIT" in err and "2 s" in err
    assert f"{deck}:3:1:" in err or f"{deck}:4:5:" in err  # in the loop
    with h5py.File(tmp_path / "endless.h5", "r") as f:
        assert f.attrs["status"] == "time-limit"
        assert "time limit" in f.attrs["error"]


def test_time_limit_of_the_export_file(tmp_path: Path, capsys) -> None:
    _endless(tmp_path)
    export = tmp_path / "endless.export"
    export.write_text("P time_limit 0.5\nF comm endless.comm D 1\n")
    assert cli.main(["run", str(export), "--json"]) == 124
    assert '"status": "time-limit"' in capsys.readouterr().out
    export.write_text("P time_limit soon\nF comm endless.comm D 1\n")
    assert cli.main(["run", str(export)]) == 2
    assert "E-EXPORT-BAD-LINE" in capsys.readouterr().err


def test_a_suite_goes_on_after_a_deck_that_ran_out_of_time(tmp_path: Path, capsys) -> None:
    endless = _endless(tmp_path)
    good = tmp_path / "good.comm"
    good.write_text((DECKS / "mass_spring_1dof.comm").read_text())
    (tmp_path / "good.mail").write_text((DECKS / "mass_spring_1dof.mail").read_text())
    # the limit is per deck: the good one (0.57 s warm, measured at load 10 on 2 cores)
    # must fit in it
    assert cli.main(["run", str(endless), str(good), "--time-limit", "2", "--quiet"]) == 124
    assert "8/8 OK" in capsys.readouterr().out


def test_a_fixed_point_with_billions_of_iterations_honours_the_time_limit(
        tmp_path: Path, capsys) -> None:
    """The seed deck with RESI_RELA = 0, which its forced fixed point never meets: the
    kernel would iterate 2e9 times in one step."""
    text = (DECKS / "sdnd111a.comm").read_text()
    old = "PARA_LAME_FLUI=_F(NMAX_ITER=30, RESI_RELA=1.2E-2)"
    assert old in text
    deck = tmp_path / "stuck.comm"
    deck.write_text(text.replace(old, "PARA_LAME_FLUI=_F(NMAX_ITER=2000000000, RESI_RELA=0.)"))
    (tmp_path / "stuck.mail").write_text((DECKS / "sdnd111a.mail").read_text())
    started = time.monotonic()
    assert cli.main(["run", str(deck), "--time-limit", "3", "--quiet"]) == 124
    assert time.monotonic() - started < 30
    assert "E-TIME-LIMIT" in capsys.readouterr().err
    with h5py.File(tmp_path / "stuck.h5", "r") as f:
        assert f.attrs["status"] == "time-limit"
        transient = f["concepts/TRAN1"]
        assert not transient.attrs["complete"] and transient.attrs["rows"] >= 1


@pytest.mark.parametrize("budget", [1, 3, 1000])
def test_pausing_inside_a_fixed_point_changes_no_bit(budget: int) -> None:
    """Cutting the kernel's calls after any number of evaluations, even in the middle of
    a step's fixed point, gives the very same numbers."""
    problem = seed_problem(1, t_end=0.002)
    whole = run_in_memory(problem, interpreted=True)
    cut = run_in_memory(problem, interpreted=True, evaluations_per_call=budget)
    for name in ("t", "q", "v", "a", "choc"):
        assert np.array_equal(getattr(whole, name), getattr(cut, name)), name
    assert whole.summary.steps_done == cut.summary.steps_done == problem.n_steps


def test_the_kernel_hands_control_back_inside_an_endless_fixed_point() -> None:
    problem = dataclasses.replace(seed_problem(1, t_end=0.01), nmax_iter=2_000_000_000,
                                  resi_rela=0.0)
    calls: list[int] = []

    def on_chunk(chunk) -> bool:
        calls.append(chunk.steps_done)
        return len(calls) < 4

    summary = integrate(problem, on_chunk, evaluations_per_call=10_000)
    assert len(calls) == 4 and not summary.completed
    assert summary.steps_done < problem.n_steps


def _slow(seconds: float) -> str:
    time.sleep(seconds)
    return "done"


def test_a_large_eigenproblem_runs_apart_and_gives_the_same_answer() -> None:
    rng = np.random.default_rng(1)
    n = stoppable.FORK_ABOVE
    a = rng.standard_normal((n, n))
    k, m = a @ a.T + n * np.eye(n), np.eye(n) + np.diag(rng.random(n))
    direct = scipy.linalg.eigh(k, m)
    apart = stoppable.call(scipy.linalg.eigh, k, m, size=n, should_stop=lambda: False)
    assert np.array_equal(direct[0], apart[0]) and np.array_equal(direct[1], apart[1])
    with pytest.raises(np.linalg.LinAlgError):  # the solver's own errors come back
        stoppable.call(scipy.linalg.eigh, k, -m, size=n, should_stop=lambda: False)


def test_a_stop_request_cuts_a_long_solve_short() -> None:
    started = time.monotonic()
    with pytest.raises(stoppable.Stopped):
        stoppable.call(_slow, 60.0, size=stoppable.FORK_ABOVE,
                       should_stop=lambda: time.monotonic() - started > 0.3)
    assert time.monotonic() - started < 5
    with pytest.raises(ChildProcessError):  # the child is gone, reaped
        os.waitpid(-1, os.WNOHANG)


def _many_masses(folder: Path, count: int) -> Path:
    """``count`` independent masses m = 2 on springs k = 800 (3 dofs each): every
    frequency is √(k/m)/2π, and the eigenproblem is large enough to be solved apart."""
    nodes = "\n".join(f"N{i}  {float(i)}  0.0  0.0" for i in range(1, count + 1))
    cells = "\n".join(f"P{i}  N{i}" for i in range(1, count + 1))
    names = "\n".join(f"P{i}" for i in range(1, count + 1))
    (folder / "many.mail").write_text(f"COOR_3D\n{nodes}\nFINSF\nPOI1\n{cells}\nFINSF\n"
                                      f"GROUP_MA NOM = MASS\n{names}\nFINSF\nFIN\n")
    deck = folder / "many.comm"
    deck.write_text("""DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='MASS', CARA='K_T_D_N', VALE=(800., 800., 800.)),
                               _F(GROUP_MA='MASS', CARA='M_T_D_N', VALE=2.)))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=2))
TEST_RESU(RESU=_F(RESULTAT=MODES, NUME_ORDRE=2, PARA='FREQ', VALE_CALC=3.183098861837907,
                  REFERENCE='ANALYTIQUE', VALE_REFE=sqrt(400.) / (2. * pi), PRECISION=1.E-9))
FIN()
""")
    return deck


def test_a_large_eigenproblem_in_a_deck_is_solved_apart(tmp_path: Path) -> None:
    deck = _many_masses(tmp_path, stoppable.FORK_ABOVE // 3 + 1)
    assert cli.main(["run", str(deck), "--quiet"]) == 0


def test_the_time_limit_stops_a_long_eigensolve(tmp_path: Path, capsys, monkeypatch) -> None:
    deck = _many_masses(tmp_path, stoppable.FORK_ABOVE // 3 + 1)
    solve = scipy.linalg.eigh

    def slow_eigh(*args, **kwargs):  # a solve of minutes, as for thousands of dofs
        time.sleep(120)
        return solve(*args, **kwargs)

    monkeypatch.setattr(scipy.linalg, "eigh", slow_eigh)
    started = time.monotonic()
    assert cli.main(["run", str(deck), "--time-limit", "2", "--quiet"]) == 124
    assert time.monotonic() - started < 15
    err = capsys.readouterr().err
    assert "E-TIME-LIMIT" in err and "MODE_ITER_SIMULT" in err
    with h5py.File(tmp_path / "many.h5", "r") as f:
        assert f.attrs["status"] == "time-limit" and "MODES" not in f["concepts"]
