"""The lock of a sweep's output: one sweep at a time writes ``OUT`` and ``OUT.parts/``.

``OUT.parts/.lock`` is held with :func:`fcntl.flock` (released by the kernel when the process
dies, even by ``kill -9``) and holds the owner's pid. A second sweep on the same output is
refused at once with a message naming that pid. On exit the lock file is removed, and the
parts folder too if the sweep left nothing in it (a sweep that failed before its first point
leaves no empty ``.parts/``).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager

from ..core.errors import TetherdynError

__all__ = ["LOCK_NAME", "sweep_lock"]

LOCK_NAME = ".lock"


@contextmanager
def sweep_lock(parts: str, out_path, what: str = "sweep") -> Iterator[None]:
    """Hold the lock of the sweep (or other run, ``what``) writing ``out_path`` (parts folder
    ``parts``) for the block."""
    import fcntl

    created = not os.path.isdir(parts)
    os.makedirs(parts, exist_ok=True)
    path = os.path.join(parts, LOCK_NAME)
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            try:
                owner = os.read(fd, 32).decode("ascii", "replace").strip() or "?"
            finally:
                os.close(fd)
            raise TetherdynError(
                f"another {what} (pid {owner}) is writing {os.fspath(out_path)}: wait for it to "
                "finish (its results are then reused) or choose another --out"
            ) from None
        try:  # the file may have been removed by its previous owner between open and flock
            if os.fstat(fd).st_ino == os.stat(path).st_ino:
                break
        except FileNotFoundError:
            pass
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        try:
            os.unlink(path)
        except OSError:
            pass
        os.close(fd)
        try:
            if created or not os.listdir(parts):
                os.rmdir(parts)  # only when empty
        except OSError:
            pass
