"""Cost of one test comparison (TEST_RESU, TEST_FONCTION), as a deck runs it.

Run: ``python -m bench.test_commands_bench [comparisons]``. Builds a deck (our own: the
one-dof mass-spring of ``decks/mass_spring_1dof.comm`` and a function) with
``comparisons`` TEST_RESU and TEST_FONCTION occurrences in ``for`` loops, runs it in
this process, and divides the commands' time — extraction, reading back from the
results file, comparison, writing /tests — by the number of comparisons. Figures are
the median of a few runs. Not a test: the figure depends on the machine.
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

from ressort.commands import load_all
from ressort.interpreter.pipeline import run_deck

ROOT = Path(__file__).resolve().parent.parent
TARGET_MS = 0.2

DECK = """\
DEBUT()
m = 2.
k = 800.
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='MASS', CARA='K_T_D_N', VALE=(k, k, k)),
                               _F(GROUP_MA='MASS', CARA='M_T_D_N', VALE=m)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(NOEUD='N1', DY=0., DZ=0.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
LINE = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 0., 1., 2.))
for i in range({loops}):
    TEST_RESU(RESU=(
        _F(RESULTAT=MODES, NUME_ORDRE=1, PARA='FREQ', VALE_CALC=3.183098861837907,
           REFERENCE='ANALYTIQUE', VALE_REFE=sqrt(k / m) / (2. * pi), PRECISION=1.E-9),
        _F(RESULTAT=MODES, NUME_ORDRE=1, NOM_CHAM='DEPL', NOEUD='N1', NOM_CMP='DX',
           VALE_CALC=1.),
    ))
    TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA=0.25 + 0.5 * (i % 2), VALE_CALC=0.5 + i % 2))
FIN()
"""


CPU = {"seconds": 0.0}


def _count_cpu(implementation):
    """The test command's implementation, its CPU time added to ``CPU`` (a shared
    machine's other loads do not count; the writes of /tests happen inside it or in
    the store's commit, counted apart below)."""
    def timed(args, ctx):
        started = time.process_time()
        try:
            return implementation(args, ctx)
        finally:
            CPU["seconds"] += time.process_time() - started
    return timed


def _count_commit_cpu(store_class):
    commit = store_class.commit

    def timed(self, **options):
        started = time.process_time()
        try:
            return commit(self, **options)
        finally:
            CPU["seconds"] += time.process_time() - started
    store_class.commit = timed


def one_run(loops: int, folder: Path) -> tuple[float, float, int]:
    """(wall seconds of the test commands, their CPU seconds, comparisons)."""
    deck = folder / "tests.comm"
    deck.write_text(DECK.format(loops=loops))
    CPU["seconds"] = 0.0
    result = run_deck(deck, {20: ROOT / "decks" / "mass_spring_1dof.mail"}, folder / "t.h5")
    if result.status != "ok":
        raise SystemExit(f"the benchmark deck did not pass: {result.status}")
    seconds = sum(e.seconds for e in result.events if e.name.startswith("TEST_"))
    return seconds, CPU["seconds"], len(result.tests)


def main(argv: list[str]) -> int:
    comparisons = int(argv[0]) if argv else 600
    loops = max(1, comparisons // 3)
    from ressort.store.hdf5 import ResultsStore

    registry = load_all()
    for name in [n for n in registry if n.startswith("TEST_")]:
        registry[name] = _count_cpu(registry[name])
    _count_commit_cpu(ResultsStore)
    with tempfile.TemporaryDirectory() as name:
        folder = Path(name)
        one_run(2, folder)  # imports, first reads
        walls, cpus = [], []
        for _ in range(5):
            wall, cpu, count = one_run(loops, folder)
            walls.append(wall / count)
            cpus.append(cpu / count)
    wall_ms, cpu_ms = statistics.median(walls) * 1e3, statistics.median(cpus) * 1e3
    verdict = "meets" if cpu_ms <= TARGET_MS else "does NOT meet"
    print(f"test commands: {count} comparisons per run (TEST_RESU on a mode_meca, "
          f"TEST_FONCTION), per comparison {cpu_ms:.3f} ms CPU ({wall_ms:.3f} ms wall) "
          f"— {verdict} the target (≤ {TARGET_MS} ms)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
