"""heyoka's on-disk cache of compiled models: used where its folder can take it, else memory only.

heyoka (from 7.10) keeps compiled LLVM modules in an SQLite file under ``$XDG_CACHE_HOME/heyoka``
(``~/.cache/heyoka``), so a model compiles once per machine. When that folder cannot take a
write (a read-only file system, a full disk, a file-size limit under ``ulimit -f`` smaller
than the cache) heyoka prints raw ``[heyoka-...] [warning] ... on-disk cache`` lines on
stderr at every lookup and insertion. :func:`ensure_jit_cache` runs once per process before the
first compilation (:mod:`tetherdyn.models.full_model`, :mod:`tetherdyn.models.averaged.equations`,
and a sweep's pool before it starts its workers): it probes the folder (made, written and
flushed, its free room and the file-size limit against the cache's size) and, if it cannot
serve, turns heyoka's disk cache off with one :class:`~tetherdyn.core.errors.NoteWarning`
(each run then compiles anew). heyoka's own logger is set to errors only, so none of its
warnings reaches stderr as a raw line; what they would say that matters is this note.
Spawned workers inherit the decision through :data:`ENV` (``TETHERDYN_JIT_DISK_CACHE=0``,
which a user may set too).
"""

from __future__ import annotations

import os
import tempfile
import warnings

from ..core.errors import NoteWarning

__all__ = ["ENV", "MIN_ROOM_BYTES", "ensure_jit_cache", "jit_cache_problem"]

#: environment variable: "0" keeps heyoka's disk cache off (set by the probe for the workers)
ENV = "TETHERDYN_JIT_DISK_CACHE"
#: room the cache needs beyond its present size: one large compiled model (the degree-165
#: field is ~40 MB) and SQLite's journal [bytes]
MIN_ROOM_BYTES = 64 * 2**20

_done = False


def _mib(n: float) -> str:
    return f"{n / 2**20:.0f} MiB"


def jit_cache_problem(folder: str) -> str | None:
    """Why ``folder`` cannot hold heyoka's disk cache (None: it can).

    Parameters
    ----------
    folder : str
        The cache folder (``heyoka.llvm_state.get_diskcache_path()``).

    Returns
    -------
    str or None
        The reason, in the note's words.
    """
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        return f"cannot be made ({exc.strerror})"
    size = 0
    for name in ("cache.db", "cache.db-wal", "cache.db-shm"):
        p = os.path.join(folder, name)
        if os.path.exists(p):
            size += os.path.getsize(p)
            try:
                with open(p, "r+b"):
                    pass
            except OSError as exc:
                return f"cannot be written ({exc.strerror}: {name})"
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_FSIZE)
    except (ImportError, OSError, ValueError):
        soft = -1
    if soft not in (-1, getattr(resource, "RLIM_INFINITY", -1)) and soft < size + MIN_ROOM_BYTES:
        return (
            f"holds {_mib(size)}: the file-size limit (ulimit -f) of {_mib(soft)} leaves it no "
            "room to grow"
        )
    try:
        st = os.statvfs(folder)
        free = st.f_bavail * st.f_frsize
    except (AttributeError, OSError):
        free = MIN_ROOM_BYTES
    if free < MIN_ROOM_BYTES:
        return f"has only {_mib(free)} free on its disk"
    try:  # a real write: permission bits say nothing for root or a read-only mount
        fd, tmp = tempfile.mkstemp(prefix=".tetherdyn-probe-", dir=folder)
        try:
            os.write(fd, b"\0" * 4096)
            os.fsync(fd)
        finally:
            os.close(fd)
            os.unlink(tmp)
    except OSError as exc:
        return f"cannot be written ({exc.strerror})"
    return None


def ensure_jit_cache() -> None:
    """Once per process, before the first compilation: heyoka's disk cache if its folder can
    serve, else memory only with one note; heyoka's logger at errors only.

    Warns
    -----
    NoteWarning
        The cache folder cannot serve (:func:`jit_cache_problem`): compiling in memory only.
    """
    global _done
    if _done:
        return
    _done = True
    import heyoka as hy

    hy.set_logger_level_error()  # no raw [heyoka] [warning] lines: what matters is said below
    state = hy.llvm_state
    if os.environ.get(ENV) == "0":
        state.set_diskcache_enabled(False)
        return
    if not state.get_diskcache_enabled():
        return
    folder = os.fspath(state.get_diskcache_path())
    why = jit_cache_problem(folder)
    if why is None:
        return
    state.set_diskcache_enabled(False)
    os.environ[ENV] = "0"  # spawned workers inherit it: silent, memory only
    warnings.warn(
        f"heyoka's compiled-model cache {folder} {why}: compiling in memory only, so each run "
        f"compiles its model anew (set {ENV}=0 to say so yourself)",
        NoteWarning,
        stacklevel=2,
    )
