"""Sweep strategy ``"processes"``: a local pool of spawned worker processes.

:class:`multiprocessing.pool.Pool` (public API only: ``imap_unordered``, ``terminate``,
``join``). SIGINT and SIGTERM are held back while the pool starts (then handled as usual),
so that no worker is left half-started. Workers ignore SIGINT (the parent handles Ctrl-C and terminates the pool) and die
with their parent: on Linux the kernel sends them SIGKILL when the parent dies
(``prctl(PR_SET_PDEATHSIG)`` through ctypes), and on every platform a daemon thread in each
worker polls the parent's pid and exits when it changes, so ``kill -9`` of a sweep leaves no
orphan holding its stdout (and multiprocessing's resource tracker, whose pipe they hold,
exits with them). After a signal the process leaves by ``os._exit``, which skips the finalizers
of the pool's semaphores: :func:`tetherdyn.cli.main` collects the garbage first, or the resource
tracker printed a raw "leaked semaphore objects" warning.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from collections.abc import Callable, Iterator, Sequence

__all__ = ["run", "worker_init"]

_PR_SET_PDEATHSIG = 1
#: seconds between two checks of the parent pid in a worker
POLL_S = 0.5


def _die_with_parent(parent_pid: int) -> None:
    try:  # Linux: the kernel kills this process when its parent thread exits
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(POLL_S)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="tetherdyn-parent-watch", daemon=True).start()


def worker_init(parent_pid: int) -> None:
    """Pool initializer: ignore SIGINT, die with the parent."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with_parent(parent_pid)


def _call(packed):
    func, k, args = packed
    return k, func(*args)


def run(tasks: Sequence[tuple], func: Callable, workers: int) -> Iterator[tuple[int, dict]]:
    """Yield ``(k, func(*args))`` for every task ``(k, *args)`` as the workers finish them."""
    import multiprocessing

    from ..core.interrupts import deferred, take_pending
    from ..models.jit_cache import ensure_jit_cache

    ensure_jit_cache()  # here, once: the workers inherit the decision and stay silent
    ctx = multiprocessing.get_context("spawn")
    # A signal that interrupts Pool() half-way leaves no pool to terminate, and the workers
    # already spawned, still unpickling their start data, print multiprocessing's tracebacks
    # when the parent's pipe and semaphore vanish: hold SIGINT/SIGTERM while the pool starts
    # (Python-level handlers, not a signal mask, which spawned workers would inherit) and act
    # on a held one inside the try, where it terminates every worker.
    pool = None
    try:
        with deferred():
            pool = ctx.Pool(processes=workers, initializer=worker_init, initargs=(os.getpid(),))
        if take_pending():
            raise KeyboardInterrupt
        for k, res in pool.imap_unordered(_call, [(func, k, args) for k, *args in tasks]):  # noqa: UP028 (one tuple at a time: a signal lands between points)
            yield k, res
    except BaseException:
        if pool is not None:
            pool.terminate()  # stop the workers now rather than after their current point
            pool.join()
            pool = None  # its semaphores go with it (tetherdyn.cli.main collects before _exit)
        raise
    pool.close()
    pool.join()
