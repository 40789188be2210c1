"""Reading an input file: a regular file, bounded, strictly decoded. The one door of every reader.

Scenario and sweep files, OPM/OEM/AEM states, sweep part files, gravity-field tables and any
file a user names are opened through :func:`open_input_file` (bytes, for readers that stream
a large table line by line) or read through :func:`read_input_text` (the whole text). Before
a byte is read:

* the path must name a **regular file**: a FIFO (which would block forever), a character or
  block device (``/dev/zero`` reads until memory runs out), a socket or a folder is refused; the
  file is opened with ``O_NONBLOCK``, so not even the open waits for a FIFO's writer;
* its size must be at most ``max_bytes`` (:data:`MAX_INPUT_BYTES`, 100 MiB, unless the reader
  states its own), checked on the open file and again while reading (a file that grows);

and the text is **decoded strictly** as UTF-8 (a UTF-8 byte-order mark is dropped): a byte that
is not UTF-8 is refused with its offset, line and column, and so is a NUL byte (a binary file).
Every refusal is one :class:`~tetherdyn.core.errors.InputError` line (exit 2), its message
starting with what was read (``"OPM x.opm"``).
"""

from __future__ import annotations

import os
import stat
from collections.abc import Iterator
from typing import BinaryIO

from .errors import InputError

__all__ = [
    "MAX_INPUT_BYTES",
    "decode_text",
    "iter_input_lines",
    "open_input_file",
    "read_input_bytes",
    "read_input_text",
]

#: largest input file read unless a reader states its own cap (100 MiB) [bytes]
MAX_INPUT_BYTES = 100 * 2**20

_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _size_text(n: int) -> str:
    return f"{n / 2**20:.4g} MiB" if n >= 2**20 else f"{n} bytes"


def open_input_file(path, what: str, max_bytes: int = MAX_INPUT_BYTES) -> BinaryIO:
    """Open an input file for reading bytes, after the regular-file and size checks.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What it is, for the messages (``"OPM lunar.opm"``, ``"scenario s.toml"``).
    max_bytes : int
        Largest size accepted (bytes).

    Returns
    -------
    BinaryIO
        The open file (the caller closes it; reading more than ``max_bytes`` from it is the
        caller's to refuse, :func:`read_input_bytes` does).

    Raises
    ------
    InputError
        A missing or unreadable file, one that is not a regular file, or one larger than
        ``max_bytes``.
    """
    p = os.fspath(path)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise InputError(f"cannot read {what}: {exc.strerror}") from None
    try:
        _check_open(fd, what, max_bytes)
    except InputError:
        os.close(fd)
        raise
    if hasattr(os, "set_blocking"):
        os.set_blocking(fd, True)
    return os.fdopen(fd, "rb")


def _check_open(fd: int, what: str, max_bytes: int) -> None:
    st = os.fstat(fd)
    for test, kind in _KINDS:
        if test(st.st_mode):
            raise InputError(f"{what} is {kind}, not a regular file")
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{what} is not a regular file")
    if st.st_size > max_bytes:
        raise InputError(
            f"{what} is {_size_text(st.st_size)}, larger than the {_size_text(max_bytes)} "
            "such a file may have"
        )


def read_input_bytes(path, what: str, max_bytes: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of an input file (:func:`open_input_file`'s checks; at most ``max_bytes``).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What it is, for the messages.
    max_bytes : int
        Largest size accepted (bytes).

    Returns
    -------
    bytes
        The content.

    Raises
    ------
    InputError
        As :func:`open_input_file`, or the file grew beyond ``max_bytes`` while read.
    """
    with open_input_file(path, what, max_bytes) as fh:
        try:
            data = fh.read(max_bytes + 1)
        except OSError as exc:
            raise InputError(f"cannot read {what}: {exc.strerror}") from None
    if len(data) > max_bytes:
        raise InputError(f"{what} is larger than the {_size_text(max_bytes)} such a file may have")
    return data


def decode_text(data: bytes, what: str) -> str:
    """Strict UTF-8 text of ``data`` (a leading byte-order mark dropped; NUL refused).

    Parameters
    ----------
    data : bytes
        The content.
    what : str
        What it is, for the messages.

    Returns
    -------
    str
        The text.

    Raises
    ------
    InputError
        A byte that is not UTF-8, or a NUL byte, with its offset, line and column.
    """
    start = 3 if data.startswith(b"\xef\xbb\xbf") else 0
    try:
        text = data[start:].decode("utf-8")
    except UnicodeDecodeError as exc:
        at = start + exc.start
        raise InputError(
            f"{what} is not UTF-8 text: byte 0x{data[at]:02X} at offset {at} ({_where(data, at)})"
        ) from None
    nul = text.find("\0")
    if nul >= 0:
        at = start + len(text[:nul].encode("utf-8"))
        raise InputError(
            f"{what} is not a text file: a NUL byte at offset {at} ({_where(data, at)})"
        )
    return text


def _where(data: bytes, at: int) -> str:
    line = data.count(b"\n", 0, at) + 1
    col = at - (data.rfind(b"\n", 0, at) + 1) + 1
    return f"line {line}, column {col}"


def read_input_text(path, what: str, max_bytes: int = MAX_INPUT_BYTES) -> str:
    """The text of an input file: a regular file of at most ``max_bytes``, strict UTF-8.

    The one reader of every text input (scenario and sweep TOML, OPM, OEM, AEM, part files,
    gravity-field tables): module docstring for the rules.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What it is, for the messages (``"OPM lunar.opm"``).
    max_bytes : int
        Largest size accepted (bytes); :data:`MAX_INPUT_BYTES` unless the format states its own.

    Returns
    -------
    str
        The text.

    Raises
    ------
    InputError
        Missing, unreadable, not a regular file, too large, not UTF-8 or holding a NUL byte;
        one line, starting with ``what``.
    """
    return decode_text(read_input_bytes(path, what, max_bytes), what)


def iter_input_lines(path, what: str, max_bytes: int = MAX_INPUT_BYTES) -> Iterator[str]:
    """The lines of an input file, one at a time (the checks of :func:`read_input_text`).

    For readers that may stop early (a start state is the first line of data of a long OEM):
    nothing after the last line taken is read.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What it is, for the messages.
    max_bytes : int
        Largest size accepted (bytes).

    Yields
    ------
    str
        Each line, without its line break (a leading byte-order mark dropped).

    Raises
    ------
    InputError
        As :func:`read_input_text`, the offsets counted from the start of the file.
    """
    with open_input_file(path, what, max_bytes) as fh:
        offset, line_no = 0, 0
        for raw in fh:
            line_no += 1
            if line_no == 1 and raw.startswith(b"\xef\xbb\xbf"):
                raw, offset = raw[3:], 3
            if offset + len(raw) > max_bytes:
                raise InputError(
                    f"{what} is larger than the {_size_text(max_bytes)} such a file may have"
                )
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                at = offset + exc.start
                raise InputError(
                    f"{what} is not UTF-8 text: byte 0x{raw[exc.start]:02X} at offset {at} "
                    f"(line {line_no}, column {exc.start + 1})"
                ) from None
            if "\0" in text:
                col = len(text[: text.index("\0")].encode("utf-8"))
                raise InputError(
                    f"{what} is not a text file: a NUL byte at offset {offset + col} "
                    f"(line {line_no}, column {col + 1})"
                )
            offset += len(raw)
            yield text.rstrip("\r\n")
