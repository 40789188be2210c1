"""Writing results safely: atomic files, output-folder checks (progress: :mod:`tetherdyn.core.progress`).

Every file tetherdyn writes goes through :func:`atomic_write` (temporary file in the same
folder, flushed to the disk, then a rename): an interrupted run never leaves a half-written or
empty output.
The files of one run go through :func:`write_set`: every temporary is written first, then all
are renamed together with SIGINT/SIGTERM held (:mod:`tetherdyn.core.interrupts`), so a run's files
are all new or all old, never a mix (a full disk while writing the CSV keeps the old set).

A write that fails for want of room (:data:`WRITE_FAILURES`: a full disk, the file-size limit,
the disk quota, a read-only file system) is one :class:`OutputWriteError` naming the cause and
the file asked for (never the temporary); the old file is kept and no temporary is left. A
library that writes through C and hides the errno (netCDF/HDF5's "NetCDF: HDF error", SPICE,
which truncates silently) is asked no errno: when it fails, or raises :class:`IncompleteWrite`
after reading its file back, the folder is probed for the room the file needed
(:func:`probe_room`), and a probe that fails names the cause.
"""

from __future__ import annotations

import errno
import os
import tempfile

from ..core.errors import InputError, TetherdynError

__all__ = [
    "WRITE_FAILURES",
    "IncompleteWrite",
    "OutputWriteError",
    "atomic_write",
    "probe_room",
    "require_output_dirs",
    "write_failure_cause",
    "write_set",
]

#: errno of a write that failed for want of room -> the cause, as the one-line error says it
WRITE_FAILURES: dict[int, str] = {
    errno.ENOSPC: "the disk is full",
    errno.EFBIG: "the file would exceed the file-size limit (ulimit -f) or the file system's",
    errno.EDQUOT: "the disk quota is exceeded",
    errno.EROFS: "the file system is read-only",
}

#: room asked of the folder when a library failed without saying how large its file was [bytes]
PROBE_BYTES = 1 << 20


class OutputWriteError(TetherdynError, OSError):
    """A file could not be written for want of room (exit 1): the cause and the file asked for.

    An :class:`OSError` too (``errno``, ``filename``), so code that catches those still does.

    Parameters
    ----------
    path : str
        The file that was to be written (not its temporary).
    errno_ : int
        The errno (a key of :data:`WRITE_FAILURES`).
    """

    def __init__(self, path: str, errno_: int):
        super().__init__(
            f"cannot write {path}: {WRITE_FAILURES[errno_]} ({os.strerror(errno_)}); "
            "the earlier file, if any, is kept"
        )
        self.path, self.errno, self.filename, self.strerror = (
            path,
            errno_,
            path,
            os.strerror(errno_),
        )

    def __str__(self) -> str:  # the message, not OSError's "[Errno N] ..." form
        return str(self.args[0])


class IncompleteWrite(TetherdynError):
    """A writer found its file short or unreadable (a library that hides write errors).

    Parameters
    ----------
    detail : str
        What was found (e.g. "the kernel is 61440 bytes, its header promises 166912").
    expected_bytes : int or None
        How large the file should have been (the room :func:`probe_room` asks for).
    path : str or None
        The file asked for, once known (:func:`atomic_write` sets it).
    """

    def __init__(self, detail: str, expected_bytes: int | None = None, path: str | None = None):
        self.detail, self.expected_bytes, self.path = detail, expected_bytes, path
        super().__init__(f"cannot write {path}: {detail}" if path else detail)


def write_failure_cause(exc: BaseException) -> int | None:
    """The errno of ``exc`` if it is a write failure of :data:`WRITE_FAILURES`, else None.

    Parameters
    ----------
    exc : BaseException
        Any exception.

    Returns
    -------
    int or None
        The errno.
    """
    if isinstance(exc, OutputWriteError):
        return exc.errno
    if isinstance(exc, OSError) and exc.errno in WRITE_FAILURES:
        return exc.errno
    return None


def probe_room(path: str, nbytes: int) -> int | None:
    """Whether ``nbytes`` more bytes fit in the file ``path``: None if so, else the errno.

    Allocates the bytes after the file's end (``posix_fallocate``, or zeros written where the
    file system cannot allocate), then cuts the file back to its size.

    Parameters
    ----------
    path : str
        An existing file (a temporary about to be removed).
    nbytes : int
        The room wanted (bytes).

    Returns
    -------
    int or None
        The errno of the failed allocation (ENOSPC, EFBIG, EDQUOT, EROFS, ...), or None.
    """
    try:
        fd = os.open(path, os.O_WRONLY)
    except OSError as exc:
        return exc.errno
    try:
        size = os.fstat(fd).st_size
    except OSError as exc:
        os.close(fd)
        return exc.errno
    try:
        return _allocate(fd, size, max(int(nbytes), 1))
    finally:
        try:
            os.ftruncate(fd, size)
        except OSError:
            pass
        os.close(fd)


def _allocate(fd: int, size: int, nbytes: int) -> int | None:
    """Allocate ``nbytes`` after ``size``: None, or the errno of the failure."""
    try:
        os.posix_fallocate(fd, size, nbytes)
        return None
    except AttributeError:  # no posix_fallocate here: write zeros
        pass
    except OSError as exc:
        if exc.errno not in (errno.EOPNOTSUPP, errno.EINVAL):
            return exc.errno
    chunk = b"\0" * 65536
    try:
        for off in range(size, size + nbytes, len(chunk)):
            os.pwrite(fd, chunk, off)
        os.fsync(fd)
    except OSError as exc:
        return exc.errno
    return None


def _cause_of(exc: BaseException, tmp: str | None) -> int | None:
    """The errno behind a failed write: its own, or (a library that hid it) the probe's."""
    code = write_failure_cause(exc)
    if code is not None or tmp is None or not os.path.exists(tmp):
        return code
    hidden = isinstance(exc, IncompleteWrite) or (
        isinstance(exc, Exception) and not isinstance(exc, TetherdynError)
    )  # our own errors (bad input, ...) are not about room; an interrupt is not a failure
    if not hidden:
        return None
    want = exc.expected_bytes if isinstance(exc, IncompleteWrite) else None
    need = want - os.path.getsize(tmp) if want else PROBE_BYTES
    found = probe_room(tmp, max(need, PROBE_BYTES // 16))
    return found if found in WRITE_FAILURES else None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path, writer, text: bool = True, pass_path: bool = False) -> None:
    """Write via a temporary file in the same folder, then rename: never a half-written file.

    Parameters
    ----------
    path : str or os.PathLike
        Output file (its folder is created if missing).
    writer : Callable
        ``writer(fh)`` gets an open file, or ``writer(tmp_path)`` with ``pass_path=True``.
    text : bool
        Open the temporary file in text mode (else binary).
    pass_path : bool
        Give ``writer`` the temporary path instead of an open file.

    Raises
    ------
    OutputWriteError
        No room for the file (:data:`WRITE_FAILURES`); ``path`` left as it was.
    BaseException
        Whatever else ``writer`` raised (the temporary file is removed, ``path`` left as it was).
    """
    path = os.fspath(path)
    tmp = _write_temporary(path, writer, text, pass_path)
    try:
        os.replace(tmp, path)
    except BaseException as exc:
        _remove(tmp)
        code = write_failure_cause(exc)
        if code is not None:
            raise OutputWriteError(path, code) from None
        raise


def _remove(tmp: str) -> None:
    try:
        os.unlink(tmp)
    except FileNotFoundError:
        pass


def _fsync(tmp: str) -> None:
    """Flush the temporary to the disk: a file system that allocates late (NFS, quotas) says
    ENOSPC/EDQUOT here, before the rename, rather than never."""
    fd = os.open(tmp, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _write_temporary(path: str, writer, text: bool, pass_path: bool) -> str:
    """Write ``path``'s temporary in its folder (flushed, usual mode); on failure remove it and
    raise, as :class:`OutputWriteError` for ``path`` when the cause is a lack of room."""
    d = os.path.dirname(os.path.abspath(path))
    tmp = None
    try:
        os.makedirs(d, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=os.path.splitext(path)[1], dir=d)
        if pass_path:
            os.close(fd)
            writer(tmp)
        else:
            with os.fdopen(fd, "w" if text else "wb") as fh:
                writer(fh)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files; outputs get the usual mode
        _fsync(tmp)
    except BaseException as exc:
        code = _cause_of(exc, tmp)
        if tmp is not None:
            _remove(tmp)
        if code is not None:
            raise OutputWriteError(path, code) from None
        if isinstance(exc, IncompleteWrite):
            raise IncompleteWrite(exc.detail, exc.expected_bytes, path) from None
        raise
    return tmp


def write_set(items) -> list[str]:
    """Write several files as one set: all temporaries first, then every rename, signals held.

    Parameters
    ----------
    items : Iterable[tuple]
        ``(path, writer, text, pass_path)`` per file, as for :func:`atomic_write`.

    Returns
    -------
    list[str]
        The paths written, in order.

    Raises
    ------
    OutputWriteError
        No room for a file of the set (:data:`WRITE_FAILURES`); none was replaced.
    BaseException
        Whatever a writer raised; then no file of the set was replaced and no temporary is left.
    KeyboardInterrupt
        After the set was committed, if a signal arrived meanwhile and the CLI's handler
        (which records it for the command) is not installed.
    """
    from ..core import interrupts

    items = [(os.fspath(p), w, t, pp) for p, w, t, pp in items]
    temps: list[tuple[str, str]] = []
    with interrupts.deferred():
        try:
            for path, writer, text, pass_path in items:
                temps.append((_write_temporary(path, writer, text, pass_path), path))
            for tmp, path in temps:
                os.replace(tmp, path)
        except BaseException as exc:
            for tmp, _ in temps:
                _remove(tmp)
            code = write_failure_cause(exc)
            if code is not None and not isinstance(exc, OutputWriteError):
                raise OutputWriteError(path, code) from None
            raise
    if not interrupts.cli_installed() and interrupts.take_pending():
        raise KeyboardInterrupt
    return [p for p, *_ in items]


def require_output_dirs(*paths) -> None:
    """Refuse output paths whose folders do not exist.

    Parameters
    ----------
    *paths : str, os.PathLike or None
        Output paths (None skipped).

    Raises
    ------
    InputError
        For the first path whose folder is missing.
    """
    for path in paths:
        if path is None:
            continue
        d = os.path.dirname(os.path.abspath(os.fspath(path)))
        if not os.path.isdir(d):
            raise InputError(f"output folder {d} does not exist")
