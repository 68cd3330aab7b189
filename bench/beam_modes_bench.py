"""A large beam model through a whole deck: build, assemble and solve its first 20 modes.

Run: ``python -m bench.beam_modes_bench [dofs ...]`` (default 10 000, 30 000, 100 000).
Each size is a fresh process running ``ressort run`` on a generated deck: a straight
Timoshenko tube (POU_D_T, CERCLE) of n SEG2 cells, clamped at both ends, 6 dofs per node,
ASSEMBLAGE (RIGI_MECA, MASS_MECA) then MODE_ITER_SIMULT (PLUS_PETITE, NMAX_FREQ=20),
whose sparse shift-invert path runs above 2 500 free dofs. Reported: wall time of the
whole run (start-up included), the time of each command from the run's JSON report,
and the peak resident memory of the process (getrusage), which should grow linearly
with the model. Context baseline: the dense LAPACK solver (the small-model path) at a
size it can still handle. Not a test: the figures depend on the machine.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

DECK = """DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH, AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE',
                                           MODELISATION='POU_D_T'))
STEEL = DEFI_MATERIAU(ELAS=_F(E=2.1E11, NU=0.3, RHO=7800.))
MATER = AFFE_MATERIAU(MAILLAGE=MESH, AFFE=_F(TOUT='OUI', MATER=STEEL))
CARA = AFFE_CARA_ELEM(MODELE=MODEL, POUTRE=_F(GROUP_MA='BEAM', SECTION='CERCLE',
                                              CARA=('R', 'EP'), VALE=(0.05, 0.005)))
ENDS = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(GROUP_NO=('A', 'B'), LIAISON='ENCASTRE'))
ASSEMBLAGE(MODELE=MODEL, CHAM_MATER=MATER, CARA_ELEM=CARA, CHARGE=ENDS, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
# SEUIL: the a-posteriori residual of a low mode of this stiff tube, computed in
# floating point, cannot fall below about eps*|K||phi|/|K phi| (5e-6 at 10^4 dofs; one
# more inverse iteration with Rayleigh-Ritz does not lower it): the default 1e-6 stops.
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=20),
                         VERI_MODE=_F(SEUIL=1.E-4))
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


def run_size(dofs: int, folder: Path) -> None:
    cells = max(dofs // 6 - 1, 2)
    comm, mail = folder / f"beam{dofs}.comm", folder / f"beam{dofs}.mail"
    comm.write_text(DECK, encoding="utf-8")
    mail.write_text(mesh(cells), encoding="utf-8")
    code = ("import resource, subprocess, sys; "
            "p = subprocess.run(sys.argv[1:], capture_output=True, text=True); "
            "print(p.stdout); print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, "
            "file=sys.stderr); sys.exit(p.returncode)")
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code, sys.executable, "-m", "ressort", "run",
                           str(comm), "--mesh", str(mail), "--out", str(folder), "--json"],
                          capture_output=True, text=True)
    wall = time.perf_counter() - started
    if done.returncode != 0:
        raise SystemExit(f"the {dofs}-dof case failed:\n{done.stdout}\n{done.stderr}")
    report = json.loads(done.stdout)
    peak_mib = int(done.stderr.strip().splitlines()[-1]) / 1024.0
    steps = {c["name"]: c["seconds"] for c in report.get("commands", [])
             if c["name"] in ("LIRE_MAILLAGE", "AFFE_CARA_ELEM", "ASSEMBLAGE",
                                 "MODE_ITER_SIMULT")}
    detail = ", ".join(f"{k} {v:.2f} s" for k, v in steps.items())
    print(f"{6 * (cells + 1):>7} dofs: whole run {wall:6.2f} s, peak RSS {peak_mib:7.1f} MiB "
          f"({detail})", flush=True)


def dense_baseline(dofs: int = 2000) -> None:
    """The dense symmetric solver (scipy.linalg.eigh) on a matrix of that size."""
    import numpy as np
    import scipy.linalg

    rng = np.random.default_rng(0)
    a = rng.standard_normal((dofs, dofs))
    k = a @ a.T + dofs * np.eye(dofs)
    m = np.eye(dofs)
    started = time.perf_counter()
    scipy.linalg.eigh(k, m, subset_by_index=(0, 19))
    print(f"context: dense eigh, first 20 of {dofs} dofs: {time.perf_counter() - started:.2f} s,"
          f" {2 * dofs * dofs * 8 / 2 ** 20:.0f} MiB for the two matrices; at 100 000 dofs "
          f"they alone would take {2 * 1e10 * 8 / 2 ** 30:.0f} GiB", flush=True)


def main() -> None:
    sizes = [int(a) for a in sys.argv[1:]] or [10_000, 30_000, 100_000]
    with tempfile.TemporaryDirectory() as folder:
        for dofs in sizes:
            run_size(dofs, Path(folder))
    dense_baseline()


if __name__ == "__main__":
    main()
