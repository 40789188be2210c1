"""Writing results safely: atomic files, output-folder checks (progress: :mod:`tetherdyn.progress`).

Every file tetherdyn writes goes through :func:`atomic_write` (temporary file in the same
folder, then a rename): an interrupted run never leaves a half-written or empty output.
"""

from __future__ import annotations

import os
import tempfile

from .errors import InputError

__all__ = ["atomic_write", "require_output_dirs"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path, writer, text: bool = True, pass_path: bool = False) -> None:
    """Write via a temporary file in the same folder, then rename: never a half-written file.

    ``writer(fh)`` gets an open file, or ``writer(tmp_path)`` with ``pass_path=True``.
    """
    path = os.fspath(path)
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=os.path.splitext(path)[1], dir=d)
    try:
        if pass_path:
            os.close(fd)
            writer(tmp)
        else:
            with os.fdopen(fd, "w" if text else "wb") as fh:
                writer(fh)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600 files; outputs get the usual mode
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def require_output_dirs(*paths) -> None:
    """Raise :class:`InputError` unless the folder of every given output path exists (None skipped)."""
    for path in paths:
        if path is None:
            continue
        d = os.path.dirname(os.path.abspath(os.fspath(path)))
        if not os.path.isdir(d):
            raise InputError(f"output folder {d} does not exist")
