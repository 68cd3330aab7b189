"""What a suite's fork server loads once before it forks a child per case.

``serve`` is the server process's entry (``ForkServer`` starts ``python -P -c "from
ressort.cli.preload import serve; serve(ADDRESS)"``): it imports and warms up
everything a case needs (``preload``), then hands ``ressort.cli.main.main`` to the
fork server's loop (``ressort.cli.forkserver.serve``) as what each child runs. Apart
from the loop, so that the fork server itself imports nothing of the command line.
"""

from __future__ import annotations

import contextlib
import gc
from pathlib import Path

from ressort.cli import forkserver
from ressort.cli.main import build_parser, main


def serve(address: str) -> None:
    """Preload (with a warm-up run in a folder beside the server's socket), then serve."""
    scratch = Path(address).parent / "warm-up"
    scratch.mkdir(exist_ok=True)
    preload(scratch)
    forkserver.serve(address, main)


WARM_UP_DECK = """DEBUT()
LINE = DEFI_FONCTION(NOM_PARA='X', VALE=(0., 1., 10., 21.))
TEST_FONCTION(VALEUR=_F(FONCTION=LINE, VALE_PARA=5., VALE_CALC=11.))
FIN()
"""


def preload(scratch: Path | None = None) -> None:
    """Import and load, once, everything a case needs before its deck runs: the run's
    own modules, every command family (and the libraries they import), the grammar, the
    compiled kernels, the MED reader and the command line's parser; with ``scratch`` (a
    folder), run a small deck of our own there, so that what a first run initialises
    lazily (numpy's and h5py's caches...) is done here, the same for every child. Then
    freeze the heap so that the children's garbage collections do not copy the server's
    pages."""
    import ressort.cli.cases  # noqa: F401
    import ressort.cli.report  # noqa: F401
    import ressort.cli.run  # noqa: F401
    import ressort.interpreter.pipeline  # noqa: F401
    import ressort.store.hdf5  # noqa: F401
    from ressort.commands import load_all
    from ressort.numerics.kernel import kernel_module
    from ressort.numerics.schemes.registry import ENTRY_MODULES
    from ressort.syntax import parser

    load_all()
    parser._get_machinery()  # the Lark tables, for decks the fast parser gives up on
    for name in ENTRY_MODULES:
        kernel_module(name)
    with contextlib.suppress(ImportError):  # MED meshes only; optional for the server
        import medcoupling  # noqa: F401
    build_parser()
    if scratch is not None:
        _warm_up(scratch)
    gc.collect()
    gc.freeze()


def _warm_up(scratch: Path) -> None:
    """Run ``WARM_UP_DECK`` in ``scratch``, quietly; a failure only leaves it cold."""
    import io

    deck = scratch / "warm_up.comm"
    deck.write_text(WARM_UP_DECK, encoding="utf-8")
    with contextlib.suppress(Exception), contextlib.redirect_stdout(io.StringIO()), \
            contextlib.redirect_stderr(io.StringIO()):
        main(["run", str(deck), "--json", "--out", str(scratch)])
