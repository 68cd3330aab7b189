"""What a suite's fork server loads once before it forks a child per case.

``serve`` is the server process's entry (``ForkServer`` starts ``python -P -c "from
ressort.cli.preload import serve; serve(ADDRESS)"``): it imports and warms up
everything a case needs (``preload``), then hands ``ressort.cli.main.main`` to the
fork server's loop (``ressort.cli.forkserver.serve``) as what each child runs. Apart
from the loop, so that the fork server itself imports nothing of the command line.

What a child would otherwise redo for every case, measured on the shipped decks: the
imports a run makes lazily (the .export reader, the beam sections, the plain-Python
twin of the contact kernels), the first run's set-up of numpy, h5py and HDF5. What is
left is the copy of each page of the server's memory a child writes to (the objects it
uses, whose reference counts change; the heap it allocates from): about 5 000 to 11 000
pages for the shipped decks, some 4 µs each on the project's machine. Growing the C
heap in the server for the children to copy instead of creating was measured slower.
"""

from __future__ import annotations

import contextlib
import gc
import importlib
import io
import pkgutil
from pathlib import Path

from ressort.cli import forkserver
from ressort.cli.main import build_parser, main

#: modules a run imports only when it needs them: imported by the server, once
LAZY_MODULES = ("encodings.utf_8_sig", "ressort.formats.export", "ressort.elements.beam",
                "ressort.elements.sections", "ressort.cli.cases", "ressort.cli.report",
                "ressort.cli.run", "ressort.interpreter.pipeline", "ressort.store.hdf5")


def serve(address: str) -> None:
    """Preload (with a warm-up run in a folder beside the server's socket), then serve."""
    scratch = Path(address).parent / "warm-up"
    scratch.mkdir(exist_ok=True)
    preload(scratch)
    forkserver.serve(address, main, prepare=lambda: prepare_child(scratch))


# A case of our own that goes through what most decks do: an .export, a mesh, a modal
# basis, a transient with a choc, a restitution, tests. Values do not matter (a NOOK
# would do); that each step has run once does.
WARM_UP_EXPORT = """P time_limit 60
F comm warm_up.comm D 1
F mail warm_up.mail D 20
"""
WARM_UP_MESH = """COOR_3D
N1  0.0  0.0  0.0
FINSF
POI1
P1  N1
FINSF
FIN
"""
WARM_UP_DECK = """DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(MAILLE='P1', CARA='K_T_D_N', VALE=(400., 0., 0.)),
                               _F(MAILLE='P1', CARA='M_T_D_N', VALE=4.)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(NOEUD='N1', DY=0., DZ=0.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
MODES = MODE_ITER_SIMULT(MATR_RIGI=K, MATR_MASS=M,
                         CALC_FREQ=_F(OPTION='PLUS_PETITE', NMAX_FREQ=1))
START = CREA_CHAMP(OPERATION='AFFE', TYPE_CHAM='NOEU_DEPL_R', MAILLAGE=MESH,
                   NUME_DDL=NUM, AFFE=_F(NOEUD='N1', NOM_CMP='DX', VALE=2.))
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO('MGEN'), MATR_ASSE=M),
                          _F(MATRICE=CO('KGEN'), MATR_ASSE=K)),
          VECT_ASSE_GENE=_F(VECTEUR=CO('VGEN'), VECT_ASSE=START, TYPE_VECT='VITE'))
WALL = DEFI_OBSTACLE(TYPE='PLAN_Z')
TRAN = DYNA_TRAN_MODAL(SCHEMA_TEMPS=_F(SCHEMA='EULER'), MATR_MASS=MGEN, MATR_RIGI=KGEN,
                       ETAT_INIT=_F(VITE=VGEN),
                       INCREMENT=_F(INST_INIT=0., INST_FIN=0.02, PAS=1.E-5),
                       ARCHIVAGE=_F(PAS_ARCH=10),
                       CHOC=_F(INTITULE='WALL', NOEUD_1='N1', OBSTACLE=WALL,
                               NORM_OBST=(0., 0., 1.), ORIG_OBST=(0., 0., 0.), JEU=0.01,
                               RIGI_NOR=1.E5, AMOR_NOR=0.))
TIMES = DEFI_LIST_REEL(VALE=(0.0, 0.01))
PHYS = REST_GENE_PHYS(RESU_GENE=TRAN, NOM_CHAM=('DEPL', 'VITE'), LIST_INST=TIMES)
LINE = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))
TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA=5., VALE_CALC=11.))
TEST_RESU(RESU=_F(RESULTAT=PHYS, INST=0.0, NOM_CHAM='DEPL', NOEUD='N1', NOM_CMP='DX',
                  VALE_CALC=0.0, CRITERE='ABSOLU'))
FIN()
"""


def preload(scratch: Path | None = None) -> None:
    """Import and load, once, everything a case needs before its deck runs: the run's
    own modules and those it imports lazily, every command family and every module under
    them (and the libraries they import), the grammar, the compiled kernels, the MED
    reader and the command line's parser; with ``scratch`` (a folder), run a small case
    of our own there, so
    that what a first run initialises lazily (numpy's and h5py's caches...) is done
    here, the same for every child. Then freeze the heap so that the children's garbage
    collections do not walk (and so copy) the server's pages."""
    from ressort import commands
    from ressort.commands import load_all
    from ressort.numerics._jit import interpreted_module
    from ressort.numerics.kernel import kernel_module
    from ressort.numerics.schemes.registry import ENTRY_MODULES
    from ressort.syntax import parser

    for name in LAZY_MODULES:
        importlib.import_module(name)
    load_all()
    for module in pkgutil.walk_packages(commands.__path__, "ressort.commands."):
        importlib.import_module(module.name)  # what a family imports only when it needs it
    parser._get_machinery()  # the Lark tables, for decks the fast parser gives up on
    for name in ENTRY_MODULES:
        kernel_module(name)
    interpreted_module("forces")  # the contact checks made before a transient starts
    with contextlib.suppress(ImportError):  # MED meshes only; optional for the server
        import medcoupling  # noqa: F401
    build_parser()
    if scratch is not None:
        _warm_up(scratch)
    gc.collect()
    gc.freeze()


def prepare_child(scratch: Path) -> None:
    """What the fork server's spare child does before its case is known, while the
    previous case runs: parse a command line as every case does (the copies of the
    parser's pages are then made). Creating a results file here too would take some
    2 000 page copies off a case's start, but costs 6 ms of CPU each time, which a
    suite pays in full: measured, not kept."""
    build_parser().parse_args(["run", str(scratch / "case.comm"), "--json"])


def _warm_up(scratch: Path) -> None:
    """Run the warm-up case in ``scratch``, quietly; a failure only leaves it cold."""
    for name, text in (("warm_up.export", WARM_UP_EXPORT), ("warm_up.mail", WARM_UP_MESH),
                       ("warm_up.comm", WARM_UP_DECK)):
        (scratch / name).write_text(text, encoding="utf-8")
    with contextlib.suppress(Exception), contextlib.redirect_stdout(io.StringIO()), \
            contextlib.redirect_stderr(io.StringIO()):
        main(["run", str(scratch / "warm_up.export"), "--json", "--out", str(scratch)])
