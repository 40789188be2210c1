"""A local Dask cluster for the length of one run: ``--workers K`` of ``tetherdyn montecarlo``.

``dask.distributed.LocalCluster`` with K worker processes of one thread each (heyoka's batch
mode already fills a core's SIMD lanes), no dashboard, Dask's own logs silenced; its scheduler
address is handed to the same code path as ``--scheduler ADDRESS``
(:func:`tetherdyn.workflows._sweep_dask.run`). The cluster is closed when the block ends, also
by Ctrl-C or an error.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager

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
    try:
        cluster = LocalCluster(
            n_workers=int(workers),
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
    except Exception as exc:  # noqa: BLE001 - Dask raises several kinds here
        raise TetherdynError(f"cannot start a local Dask cluster: {exc}") from None
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()
