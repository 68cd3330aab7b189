"""The direct (physical-basis) NEWMARK transient of a large beam model through a whole deck:
its cost per step against the number of dofs, up to 10⁵.

Run: ``python -m bench.physical_transient_bench [dofs ...]`` (default 1 000, 10 000,
30 000, 100 000). Each size is a fresh process running ``ressort run`` on a generated
deck: a straight Timoshenko tube (POU_D_T, CERCLE) of n SEG2 cells clamped at one end,
6 dofs per node, Rayleigh damping (AMOR_MECA), a tip force times a ramp, then
DYNA_VIBRA(BASE_CALCUL='PHYS', SCHEMA='NEWMARK') three times: a warm-up, then over few
steps and over many.
The difference of the two DYNA_VIBRA times (from the run's JSON report) divided by the
difference of their step counts is the cost of one step — the set-up (copying the
matrices, the one sparse factorisation) cancels. A banded model's factor has a fill that
grows like the dofs, so the cost per step (a back-substitution and a few sparse
products) should grow linearly: the last column, microseconds per step and per
thousand dofs, should stay about flat. Not a test: the figures depend on the machine.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

FEW, MANY = 20, 220

DECK = """DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH, AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE',
                                           MODELISATION='POU_D_T'))
STEEL = DEFI_MATERIAU(ELAS=_F(E=2.1E11, NU=0.3, RHO=7800., AMOR_ALPHA=1.E-5, AMOR_BETA=1.))
MATER = AFFE_MATERIAU(MAILLAGE=MESH, AFFE=_F(TOUT='OUI', MATER=STEEL))
CARA = AFFE_CARA_ELEM(MODELE=MODEL, POUTRE=_F(GROUP_MA='BEAM', SECTION='CERCLE',
                                              CARA=('R', 'EP'), VALE=(0.05, 0.005)))
CLAMP = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(GROUP_NO='A', LIAISON='ENCASTRE'))
PUSH = AFFE_CHAR_MECA(MODELE=MODEL, FORCE_NODALE=_F(GROUP_NO='B', FY=1000.))
ASSEMBLAGE(MODELE=MODEL, CHAM_MATER=MATER, CARA_ELEM=CARA, CHARGE=CLAMP, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA'),
                      _F(MATRICE=CO('C'), OPTION='AMOR_MECA')),
           VECT_ASSE=_F(VECTEUR=CO('F'), OPTION='CHAR_MECA', CHARGE=PUSH))
RAMP = DEFI_FONCTION(NOM_PARA='INST', VALE=(0., 0., 1., 1.), PROL_DROITE='CONSTANT')
WARM = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='PHYS', MATR_MASS=M, MATR_RIGI=K,
                  MATR_AMOR=C, EXCIT=_F(VECT_ASSE=F, FONC_MULT=RAMP),
                  INCREMENT=_F(PAS=1.E-4, INST_FIN=2.E-4))
SHORT = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='PHYS', MATR_MASS=M, MATR_RIGI=K,
                   MATR_AMOR=C, EXCIT=_F(VECT_ASSE=F, FONC_MULT=RAMP),
                   INCREMENT=_F(PAS=1.E-4, INST_FIN={few}E-4), ARCHIVAGE=_F(PAS_ARCH=1000))
LONG = DYNA_VIBRA(TYPE_CALCUL='TRAN', BASE_CALCUL='PHYS', MATR_MASS=M, MATR_RIGI=K,
                  MATR_AMOR=C, EXCIT=_F(VECT_ASSE=F, FONC_MULT=RAMP),
                  INCREMENT=_F(PAS=1.E-4, INST_FIN={many}E-4), ARCHIVAGE=_F(PAS_ARCH=1000))
FIN()
"""


def mesh(cells: int, length: float = 100.0) -> str:
    lines = ["COOR_3D"]
    lines += [f"N{i + 1} {length * i / cells:.17g} 0.0 0.0" for i in range(cells + 1)]
    lines += ["FINSF", "SEG2"]
    lines += [f"S{i + 1} N{i + 1} N{i + 2}" for i in range(cells)]
    lines += ["FINSF", "GROUP_MA", "BEAM", *(f"S{i + 1}" for i in range(cells)), "FINSF",
              "GROUP_NO NOM=A", "N1", "FINSF", "GROUP_NO NOM=B", f"N{cells + 1}", "FINSF",
              "FIN"]
    return "\n".join(lines) + "\n"


def command_seconds(report: dict, target: str) -> float:
    for event in report.get("commands", []):
        if event.get("result") == target:
            return float(event["seconds"])
    raise KeyError(target)


def run_size(dofs: int, folder: Path) -> tuple[int, float, float]:
    cells = max(dofs // 6 - 1, 2)
    comm, mail = folder / f"beam{dofs}.comm", folder / f"beam{dofs}.mail"
    comm.write_text(DECK.format(few=FEW, many=MANY), encoding="utf-8")
    mail.write_text(mesh(cells), encoding="utf-8")
    done = subprocess.run([sys.executable, "-m", "ressort", "run", str(comm), "--mesh",
                           str(mail), "--out", str(folder), "--json"],
                          capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"{dofs} dofs: the run failed\n{done.stdout[-2000:]}{done.stderr}")
    report = json.loads(done.stdout)
    short, long = command_seconds(report, "SHORT"), command_seconds(report, "LONG")
    return 6 * (cells + 1), short, long


def main(sizes: list[int]) -> None:
    print(f"{'dofs':>8} {'SHORT s':>9} {'LONG s':>9} {'ms/step':>9} {'µs/step/1000 dofs':>18}")
    with tempfile.TemporaryDirectory() as scratch:
        for dofs in sizes:
            n, short, long = run_size(dofs, Path(scratch))
            per_step = (long - short) / (MANY - FEW)
            print(f"{n:>8} {short:>9.3f} {long:>9.3f} {per_step * 1e3:>9.3f} "
                  f"{per_step * 1e6 / (n / 1000):>18.2f}", flush=True)


if __name__ == "__main__":
    main([int(a) for a in sys.argv[1:]] or [1000, 10000, 30000, 100000])
