"""What the worker processes of a local Dask cluster do once they start: leave stderr to the sweep.

The sweep says itself what goes wrong on its cluster (a worker that died, episodes it dropped), so the workers'
own log lines are chatter on the user's terminal: the event loop's stalls on a loaded machine, and, as the cluster
closes after Ctrl-C or SIGTERM, a heartbeat that found the scheduler already gone, with its traceback. A cluster
given by ``--address`` is the user's own, and its workers log as their owner set them to.
"""

from __future__ import annotations

import logging
from typing import Any

from distributed import WorkerPlugin

__all__ = ["QuietWorker"]


class QuietWorker(WorkerPlugin):
    """Log only what stops a worker, in each worker process, restarted ones included."""

    def setup(self, worker: Any) -> None:
        logging.getLogger("distributed").setLevel(logging.CRITICAL)
