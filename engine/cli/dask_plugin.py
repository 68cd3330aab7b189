"""The Dask side of ``ressort run --scheduler``: a fork server on every worker.

A worker plugin starts, on each worker, one fork server (``ressort.cli.forkserver``)
that has imported Ressort and loaded the grammar and kernels once; each case's task
then runs in a child of it (``ressort.cli.suite.run_case_on_worker``), as ``--jobs``
runs cases on this machine. A worker whose
server cannot start (no Ressort in its Python) runs each case in a fresh process, which
reports why it cannot run. Imported only with ``--scheduler`` (it needs distributed).
"""

from __future__ import annotations

import asyncio

from distributed import WorkerPlugin

from ressort.cli.forkserver import ForkServer, ForkServerError

PLUGIN_NAME = "ressort-forkserver"


class ForkServerPlugin(WorkerPlugin):
    """Starts the worker's fork server when the worker starts, stops it with the worker."""

    def __init__(self) -> None:
        self.server: ForkServer | None = None

    async def setup(self, worker) -> None:
        # the preload takes a second or so: off the worker's event loop
        try:
            self.server = await asyncio.to_thread(ForkServer().start)
        except (OSError, ForkServerError):
            self.server = None

    def teardown(self, worker) -> None:
        if self.server is not None:
            self.server.close()
            self.server = None
