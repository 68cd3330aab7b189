"""The time schemes through whole decks: the default NEWMARK, the refusals at validation,
variable steps end to end (results file, REST_GENE_PHYS, TEST_RESU, MED), step counters,
and the bad input that stops a run with every step computed so far kept."""

from __future__ import annotations

import shutil
from pathlib import Path

import h5py
import medcoupling as mc
import numpy as np
import pytest

from ressort import catalog
from ressort.cli import main as cli
from ressort.interpreter.pipeline import run_deck
from ressort.syntax.parser import parse

DECKS = Path(__file__).resolve().parents[2] / "decks"
STEP = (DECKS / "oscillator_step.comm").read_text()
SEED = (DECKS / "sdnd111a.comm").read_text()
HEAD = STEP[:STEP.index("# ---- NEWMARK, undamped")]


def deck(tmp_path: Path, body: str, name: str = "case", mesh: str = "oscillator_step") -> Path:
    path = tmp_path / f"{name}.comm"
    path.write_text(HEAD + body + "\nFIN()\n")
    shutil.copy(DECKS / f"{mesh}.mail", tmp_path / f"{name}.mail")
    return path


def run(path: Path):
    return run_deck(path, {20: path.with_suffix(".mail")}, path.with_suffix(".h5"))


def errors_of(result) -> list:
    return [d for d in result.check.diagnostics + result.messages if d.is_error]


def transient(scheme: str, increment: str, extra: str = "", name: str = "TRAN") -> str:
    schema = f"SCHEMA_TEMPS=_F(SCHEMA='{scheme}'{extra})," if scheme else ""
    return f"""
{name} = DYNA_TRAN_MODAL({schema}
                    MATR_MASS=MGEN, MATR_RIGI=KGEN, AMOR_MODAL=_F(AMOR_REDUIT=0.05),
                    EXCIT=_F(VECT_ASSE_GENE=FGEN, COEF_MULT=1.),
                    INCREMENT=_F(INST_FIN=0.75, {increment}))
"""


def test_a_modern_deck_without_schema_temps_runs_newmark(tmp_path: Path) -> None:
    vibra = transient("", "PAS=1.E-3", name="VIBRA").replace(
        "DYNA_TRAN_MODAL(", "DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='GENE',")
    path = deck(tmp_path, transient("", "PAS=1.E-3") +
                transient("NEWMARK", "PAS=1.E-3", name="EXPL") + vibra)
    result = run(path)
    assert result.status == "ok", errors_of(result)
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        default, explicit = f["concepts/TRAN"], f["concepts/EXPL"]
        assert default.attrs["scheme"] == "NEWMARK" == f["concepts/VIBRA"].attrs["scheme"]
        assert np.array_equal(f["concepts/VIBRA"]["DEPL"][:], explicit["DEPL"][:])
        assert np.array_equal(default["DEPL"][:], explicit["DEPL"][:])
        assert len(default["INST"]) == 751
        assert default.attrs["steps"] == 750 and default.attrs["rejected_steps"] == 0


def test_variable_steps_end_to_end(tmp_path: Path) -> None:
    """RUNGE_KUTTA_54 archives every accepted step at its own instant; the results file
    keeps the instants and step sizes; TEST_RESU matches an instant within PRECISION;
    REST_GENE_PHYS interpolates (LIN) or matches (NON); MED gets the instants."""
    first = transient("RUNGE_KUTTA_54", "PAS=1.E-3", ", TOLERANCE=1.E-6")
    path = deck(tmp_path, first)
    result = run(path)
    assert result.status == "ok", errors_of(result)
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        group = f["concepts/TRAN"]
        t, dt, order = group["INST"][:], group["PAS"][:], group["ORDRE"][:]
        depl = group["DEPL"][:, 0]
        counts = {k: int(group.attrs[k]) for k in
                  ("steps", "rejected_steps", "acceleration_evaluations")}
    assert len(set(np.round(np.diff(t[1:-1]), 12))) > 3  # non-uniform instants
    assert np.allclose(np.cumsum(dt[1:]), t[1:], rtol=1e-12)
    assert list(order) == list(range(len(t)))
    assert counts["steps"] == len(t) - 1
    assert counts["acceleration_evaluations"] == 1 + 6 * (counts["steps"] +
                                                          counts["rejected_steps"])
    k = 7
    t_k, t_mid, value = float(t[k]), 0.5 * float(t[k] + t[k + 1]), float(depl[k])
    body = first + f"""
TEST_RESU(GENE=(
    _F(RESU_GENE=TRAN, INST={t_k * (1 + 4e-7)!r}, NOM_CHAM='DEPL', NUME_CMP_GENE=1,
       VALE_CALC={value!r}, TOLE_MACHINE=(1.E-6, 1.E-6), CRITERE=('RELATIF', 'RELATIF')),
    _F(RESU_GENE=TRAN, INST={t_k + 1e-9!r}, NOM_CHAM='DEPL', NUME_CMP_GENE=1,
       VALE_CALC={value!r}, TOLE_MACHINE=(1.E-6, 1.E-8), CRITERE=('RELATIF', 'ABSOLU')),
    _F(RESU_GENE=TRAN, NUME_ORDRE={k + 1}, NOM_CHAM='DEPL', NUME_CMP_GENE=1,
       VALE_CALC={value!r})))
LIN = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM='DEPL', INST={t_mid!r}, INTERPOL='LIN')
ALL = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM='DEPL', TOUT_INST='OUI')
NON = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM='DEPL', INST={t_k!r}, INTERPOL='NON')
IMPR_RESU(FORMAT='MED', UNITE=80, RESU=_F(RESULTAT=ALL))
"""
    path = deck(tmp_path, body, name="variable")
    out = tmp_path / "variable.rmed"
    result = run_deck(path, {20: path.with_suffix(".mail"), 80: out}, path.with_suffix(".h5"))
    assert result.status == "ok", errors_of(result) or [x for x in result.tests if not x.ok]
    assert len(result.tests) == 3
    series = mc.MEDFileFieldMultiTS(str(out), "ALL_____DEPL")
    assert [time for _, _, time in series.getTimeSteps()] == pytest.approx(list(t), abs=0)
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        lin = f["concepts/LIN"]
        (name,) = [key for key in lin.keys() if "DEPL" in key]
        assert lin[name].shape[0] == 1


def check(text: str) -> list:
    return catalog.validate(parse(text, "case.comm"))


@pytest.mark.parametrize("new, code, keyword, hint", [
    ("SCHEMA_TEMPS=_F(SCHEMA='RUNGE_KUTTA_54'),", "E-SCHEME-FLUID", "CHOC", "ADAPT_ORDRE2"),
    ("SCHEMA_TEMPS=_F(SCHEMA='RUNGE_KUTTA_32'),", "E-SCHEME-FLUID", "CHOC", "EULER"),
    ("SCHEMA_TEMPS=_F(SCHEMA='DEVOGE'),", "E-SCHEME-FLUID", "CHOC", "ADAPT_ORDRE2"),
    ("SCHEMA_TEMPS=_F(SCHEMA='NEWMARK'),", "E-SCHEME-CHOC", "CHOC", "DEVOGE"),
    ("", "E-SCHEME-CHOC", "CHOC", "RUNGE_KUTTA_54"),  # the default scheme is NEWMARK
])
def test_seed_with_a_scheme_that_refuses_its_choc(new, code, keyword, hint):
    text = SEED.replace("SCHEMA_TEMPS=_F(SCHEMA='EULER'),", new, 1)
    found = [d for d in check(text) if d.severity == "error"]
    assert [d.code for d in found] == [code]
    (diagnostic,) = found
    assert diagnostic.path.endswith(f"/ {keyword}") and hint in diagnostic.hint
    line = text.splitlines()[diagnostic.span.line - 1]
    assert line[diagnostic.span.col - 1:].startswith(keyword)


@pytest.mark.parametrize("scheme, extra, increment, damping, code, where, hint", [
    ("DEVOGE", "", "PAS=1.E-3", "MATR_AMOR=KGEN,", "E-SCHEME-AMOR", "MATR_AMOR", "NEWMARK"),
    ("ADAPT_ORDRE2", "", "LIST_INST=TIMES", "", "E-SCHEME-PAS", "INCREMENT", "LIST_INST"),
    ("RUNGE_KUTTA_32", "", "LIST_INST=TIMES", "", "E-SCHEME-PAS", "INCREMENT", "NEWMARK"),
    ("NEWMARK", ", BETA=0.", "PAS=1.E-3", "", "E-SCHEME-NEWMARK-BETA", "SCHEMA_TEMPS",
     "DEVOGE"),
    ("ADAPT_ORDRE2", "", "PAS=1.E-3, PAS_MAXI=1.E-4", "", "E-DYNA-PAS-MAXI", "INCREMENT",
     "PAS_MAXI"),
    ("RUNGE_KUTTA_54", "", "PAS=1.E-3, PAS_MAXI=1.E-4", "", "E-DYNA-PAS-MAXI", "INCREMENT",
     "NEWMARK"),
])
def test_refused_combinations_stop_before_anything_runs(tmp_path, scheme, extra, increment,
                                                         damping, code, where, hint):
    body = f"""
TIMES = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=0.75, PAS=1.E-3))
TRAN = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='{scheme}'{extra}),
                    MATR_MASS=MGEN, MATR_RIGI=KGEN, {damping}
                    EXCIT=_F(VECT_ASSE_GENE=FGEN, COEF_MULT=1.),
                    INCREMENT=_F(INST_FIN=0.75, {increment}))
"""
    path = deck(tmp_path, body)
    result = run(path)
    found = errors_of(result)
    assert [d.code for d in found] == [code]
    assert found[0].path.startswith(f"DYNA_TRAN_MODAL / {where}") and hint in found[0].hint
    assert found[0].span.line == HEAD.count("\n") + 3 + (0 if where == "SCHEMA_TEMPS" else
                                                        {"MATR_AMOR": 1}.get(where, 3))
    assert not path.with_suffix(".h5").exists()  # refused before anything ran


def test_step_below_pas_mini_keeps_every_step_before_it(tmp_path: Path, capsys) -> None:
    """ADAPT_ORDRE2 on a mass hitting a very stiff plane: the step needed at the impact
    is below PAS_MINI; the free flight before it is in the results file."""
    text = (DECKS / "choc_bounce.comm").read_text()
    text = text.replace("SCHEMA_TEMPS=_F(SCHEMA='EULER')", "SCHEMA_TEMPS=_F(SCHEMA='ADAPT_ORDRE2')")
    text = text.replace("PAS=1.E-6),", "PAS=1.E-4, PAS_MAXI=1.E-4, PAS_MINI=1.E-6),")
    text = text.replace("ARCHIVAGE=_F(PAS_ARCH=10),", "")
    text = text.replace("k_contact = 1.E6", "k_contact = 1.E14")
    path = tmp_path / "stiff.comm"
    path.write_text(text)
    shutil.copy(DECKS / "choc_bounce.mail", tmp_path / "stiff.mail")
    assert cli.main(["run", str(path)]) == 2
    output = capsys.readouterr()
    shown = output.out + output.err
    assert "stiff.comm:40:" in shown and "E-DYNA-PAS-MINI" in shown  # DYNA_TRAN_MODAL
    assert "Traceback" not in shown
    with h5py.File(tmp_path / "stiff.h5", "r") as f:
        t = f["concepts/TRAN/INST"][:]
        x = f["concepts/TRAN/DEPL"][:]
        assert f.attrs["status"] == "error"
    assert len(t) > 10 and t[-1] <= 0.0101
    assert np.allclose(x[:, 0] * 1.0, t, atol=1e-6)  # free flight x = v0 t (unit mode)


def test_unattainable_runge_kutta_tolerance(tmp_path: Path) -> None:
    """TOLERANCE = 1e-14 needs steps below PAS_MINI = 1e-3 (at 1 Hz the local error of
    a 1 ms step is about 1e-11): the reference's ALGORITH5_23 stop."""
    path = deck(tmp_path, transient("RUNGE_KUTTA_54", "PAS=1.E-2, PAS_MINI=1.E-3",
                                    ", TOLERANCE=1.E-14"))
    result = run(path)
    assert result.status == "error"  # exit status 2
    (error,) = errors_of(result)
    assert error.code == "E-DYNA-PAS-MINI" and "PAS_MINI" in error.message
    assert error.span.line == HEAD.count("\n") + 2  # the DYNA_TRAN_MODAL call
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        assert len(f["concepts/TRAN/INST"]) >= 1  # at least the initial state
        assert f.attrs["status"] == "error"


def test_verbose_run_reports_steps_rejections_and_evaluations(tmp_path: Path,
                                                               capsys) -> None:
    path = deck(tmp_path, transient("ADAPT_ORDRE2", "PAS=1.E-3"))
    assert cli.main(["run", str(path), "--verbose"]) == 0
    output = capsys.readouterr()
    line = next(x for x in (output.out + output.err).splitlines() if "I-DYNA-STEPS" in x)
    assert "ADAPT_ORDRE2:" in line and "rejected" in line and "acceleration evaluations" in line
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        attrs = f["concepts/TRAN"].attrs
        assert f"{int(attrs['steps'])} steps ({int(attrs['rejected_steps'])} rejected), " \
               f"{int(attrs['acceleration_evaluations'])} acceleration evaluations" in line


@pytest.mark.parametrize("scheme", ["NEWMARK", "EULER", "DEVOGE"])
def test_restart_from_a_previous_transient(tmp_path: Path, scheme: str) -> None:
    """ETAT_INIT=_F(RESULTAT=...): the state and instant of the last archived record (or
    of INST_INIT / NUME_ORDRE); the continued run matches one run over the whole span."""
    whole = transient(scheme, "PAS=1.E-3", name="WHOLE")
    first = transient(scheme, "PAS=1.E-3", name="FIRST").replace("INST_FIN=0.75",
                                                                 "INST_FIN=0.375")
    second = transient(scheme, "PAS=1.E-3", name="SECOND").replace(
        "EXCIT=", "ETAT_INIT=_F(RESULTAT=FIRST),\n                    EXCIT=")
    third = transient(scheme, "PAS=1.E-3", name="THIRD").replace(
        "EXCIT=", "ETAT_INIT=_F(RESULTAT=WHOLE, NUME_ORDRE=375),\n                    EXCIT=")
    path = deck(tmp_path, whole + first + second + third)
    result = run(path)
    assert result.status == "ok", errors_of(result)
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        one, two, three = (f[f"concepts/{name}"] for name in ("WHOLE", "SECOND", "THIRD"))
        assert two["INST"][0] == pytest.approx(0.375) and two["INST"][-1] == pytest.approx(0.75)
        assert len(two["INST"]) == 376
        assert np.allclose(two["DEPL"][:], one["DEPL"][375:], rtol=1e-9, atol=1e-15)
        assert np.allclose(three["DEPL"][:], one["DEPL"][375:], rtol=1e-9, atol=1e-15)


def test_newmark_notice_of_conditional_stability(tmp_path: Path) -> None:
    """γ = 0.4 < 0.5: the reference's notice (an information), and the run goes on."""
    path = deck(tmp_path, transient("NEWMARK", "PAS=1.E-3", ", BETA=0.25, GAMMA=0.4") +
                transient("NEWMARK", "PAS=1.E-3", name="PLAIN"))
    result = run(path)
    assert result.status == "ok", errors_of(result)
    notices = [d for d in result.messages if d.code == "I-DYNA-NEWMARK"]
    assert len(notices) == 1 and "GAMMA = 0.4" in notices[0].message


def test_list_inst_with_nume_fin_sets_the_last_instant(tmp_path: Path) -> None:
    """INCREMENT / LIST_INST: only its step, first and last values matter; NUME_FIN
    (counted from 0) picks the last instant (schemes.md §1.4)."""
    body = """
TIMES = DEFI_LIST_REEL(DEBUT=0., INTERVALLE=_F(JUSQU_A=0.75, PAS=1.E-3))
TRAN = DYNA_TRAN_MODAL(MATR_MASS=MGEN, MATR_RIGI=KGEN,
                    EXCIT=_F(VECT_ASSE_GENE=FGEN, COEF_MULT=1.),
                    INCREMENT=_F(LIST_INST=TIMES, NUME_FIN=500))
"""
    path = deck(tmp_path, body)
    result = run(path)
    assert result.status == "ok", errors_of(result)
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        t = f["concepts/TRAN/INST"][:]
        assert f["concepts/TRAN"].attrs["scheme"] == "NEWMARK"
    assert len(t) == 501 and t[-1] == pytest.approx(0.5)


def test_recu_fonction_ptem_reads_each_archived_step(tmp_path: Path) -> None:
    """NOM_CHAM='PTEM' on a variable-step result: the step that led to each archived
    instant, i.e. the difference of consecutive instants (every step archived), not the
    initial PAS."""
    body = transient("RUNGE_KUTTA_54", "PAS=1.E-3", ", TOLERANCE=1.E-6") + """
STEPS = RECU_FONCTION(RESU_GENE=TRAN, NOM_CHAM='PTEM')
"""
    path = deck(tmp_path, body, name="ptem")
    result = run(path)
    assert result.status == "ok", errors_of(result)
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        t = f["concepts/TRAN"]["INST"][:]
        steps = f["concepts/STEPS"]
        x, y = steps["abscissae"][:], steps["ordinates"][:]
    assert np.array_equal(x, t)
    assert len(set(np.round(y[1:], 12))) > 3  # the steps vary
    assert y[1:] == pytest.approx(np.diff(t), rel=1e-9)


def test_recu_fonction_ptem_interpolates_on_the_first_n_minus_2_instants(tmp_path: Path
                                                                        ) -> None:
    """The reference's quirk (postpro.md §2.1): with INTERP_NUME='LIN', PTEM is
    interpolated on the archive without its last two instants; an instant past them
    (still inside the archive) keeps the value of the instant requested before it (0 for
    the first), as the reference's extrac leaves its output there, with a warning; an
    instant outside the archive is an error. DEPL there interpolates."""
    first = transient("RUNGE_KUTTA_54", "PAS=1.E-3", ", TOLERANCE=1.E-6")
    path = deck(tmp_path, first, name="probe")
    assert run(path).status == "ok"
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        t, dt = f["concepts/TRAN"]["INST"][:], f["concepts/TRAN"]["PAS"][:]
    inside = 0.5 * float(t[3] + t[4])
    late = 0.5 * float(t[-2] + t[-1])
    body = first + f"""
STEPS = RECU_FONCTION(RESU_GENE=TRAN, NOM_CHAM='PTEM', INST=({inside!r}, {late!r}),
                      INTERP_NUME='LIN')
ALONE = RECU_FONCTION(RESU_GENE=TRAN, NOM_CHAM='PTEM', INST={late!r}, INTERP_NUME='LIN')
LATE = RECU_FONCTION(RESU_GENE=TRAN, NOM_CHAM='DEPL', NUME_CMP_GENE=1, INST={late!r},
                     INTERP_NUME='LIN')
"""
    path = deck(tmp_path, body, name="inside")
    result = run(path)
    assert result.status == "ok"
    assert [d.code for d in result.messages if d.code.startswith("W-RECU")] == \
        ["W-RECU-PTEM-HELD"] * 2
    with h5py.File(path.with_suffix(".h5"), "r") as f:
        values = f["concepts/STEPS"]["ordinates"][:]
        alone = float(f["concepts/ALONE"]["ordinates"][0])
    assert values[0] == pytest.approx(0.5 * (dt[3] + dt[4]), rel=1e-12)
    assert values[1] == values[0] and alone == 0.0
    body = first + f"""
STEPS = RECU_FONCTION(RESU_GENE=TRAN, NOM_CHAM='PTEM', INST={float(t[-1]) + 1.0!r},
                      INTERP_NUME='LIN')
"""
    path = deck(tmp_path, body, name="late")
    result = run(path)
    (error,) = errors_of(result)
    assert error.code == "E-RECU-INST" and "outside" in error.message
