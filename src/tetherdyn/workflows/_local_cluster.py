"""A local Dask cluster for the length of one run: ``--workers K`` of ``tetherdyn montecarlo``.

``dask.distributed.LocalCluster`` with K worker processes of one thread each (heyoka's batch
mode already fills a core's SIMD lanes), no dashboard, Dask's own logs silenced (below CRITICAL: the workers' heartbeat errors while the cluster closes are no news; a task's error reaches the run itself); its scheduler
address is handed to the same code path as ``--scheduler ADDRESS``
(:func:`tetherdyn.workflows._sweep_dask.run`). The cluster is closed when the block ends, also
by Ctrl-C or an error. The workers start with SIGINT ignored, so a Ctrl-C at the terminal
(sent to the whole process group) stops this process, which closes the cluster, and no worker
prints a traceback (a Ctrl-C in the second or two while the cluster starts is ignored too); they die with this process too (Dask's nanny watches its parent), so a
``kill -9`` leaves none behind.
"""

from __future__ import annotations

import logging
import signal
from collections.abc import Iterator
from contextlib import contextmanager

from ..core import interrupts
from ..core.errors import InputError, TetherdynError

__all__ = ["local_cluster"]


@contextmanager
def local_cluster(workers: int) -> Iterator[str]:
    """Run a local Dask cluster of ``workers`` processes for the block; yield its address.

    Parameters
    ----------
    workers : int
        Worker processes (one thread each).

    Yields
    ------
    str
        The scheduler's address (``tcp://127.0.0.1:port``).

    Raises
    ------
    InputError
        Without dask.distributed.
    TetherdynError
        If the cluster does not start.
    """
    try:
        from dask.distributed import LocalCluster
    except ImportError:
        raise InputError("--workers needs dask.distributed (pip install distributed)") from None
    cluster = None
    try:
        with interrupts.deferred():  # SIGTERM (and a Python-level SIGINT) held while it starts
            # SIGINT blocked too: the workers (forked from the cluster's thread, which inherits
            # this mask) keep it blocked, so a Ctrl-C at the terminal reaches this process alone
            # and the workers leave quietly when the cluster closes; a Ctrl-C meanwhile is
            # delivered at the unblock, into the deferral
            old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
            # and ignored: the workers are spawned (fork + exec) from Dask's threads, whose mask
            # is not always this one, and an exec keeps only an ignored disposition, which
            # Python then keeps (asyncio installs no SIGINT handler of its own in them);
            # measured: without it each worker printed a KeyboardInterrupt traceback at Ctrl-C
            handler = signal.signal(signal.SIGINT, signal.SIG_IGN)
            try:
                cluster = LocalCluster(
                    n_workers=int(workers),
                    threads_per_worker=1,
                    processes=True,
                    host="127.0.0.1",
                    dashboard_address=None,
                    silence_logs=logging.CRITICAL,  # a closing scheduler: heartbeat errors
                )
            except Exception as exc:  # noqa: BLE001 - Dask raises several kinds here
                raise TetherdynError(f"cannot start a local Dask cluster: {exc}") from None
            finally:
                signal.signal(signal.SIGINT, handler)
                signal.pthread_sigmask(signal.SIG_SETMASK, old)
        if interrupts.take_pending():
            raise KeyboardInterrupt
        yield cluster.scheduler_address
    finally:
        if cluster is not None:
            cluster.close()
