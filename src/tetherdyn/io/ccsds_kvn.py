"""The CCSDS keyword = value notation (KVN) shared by our OEM, AEM and OPM writers and readers.

One place for the KVN rules the messages follow (CCSDS 502.0-B-3 section 7 and 504.0-B-2
section 5): the padded ``KEYWORD = value`` line, ``COMMENT`` lines, the header (version line,
comments, ``CREATION_DATE``, ``ORIGINATOR``) and the check that a free-text value is one line
without ``=`` (a newline or an ``=`` in ``OBJECT_NAME`` or ``ORIGINATOR`` would make a reader see
other keywords). Readers take numbers by the KVN grammar (:func:`kvn_number`: digits, an
optional sign, point and exponent; never Python's underscores, ``inf`` or ``nan``), keywords
once per block (:func:`put_keyword`) and files through
:func:`tetherdyn.core.input_files.iter_input_lines` (:func:`read_kvn_lines`).
"""

from __future__ import annotations

import datetime as _dt
import math
import re
from collections.abc import Iterator

from ..core.errors import InputError

__all__ = [
    "KVN_NUMBER",
    "check_values",
    "comment_lines",
    "header_lines",
    "kv",
    "kvn_number",
    "put_keyword",
    "read_kvn_lines",
]

#: a KVN real or integer (CCSDS 502.0-B-3 sec. 7.5.4, 504.0-B-2 sec. 5.3): sign, digits, an
#: optional point and exponent; no blanks, underscores, hexadecimal, ``inf`` or ``nan``
KVN_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def kvn_number(text: str, where: str) -> float:
    """A KVN number as a finite float.

    Parameters
    ----------
    text : str
        The value (no unit: callers split ``[km]`` off).
    where : str
        The keyword or line, for the message.

    Returns
    -------
    float
        The value.

    Raises
    ------
    InputError
        Text outside the grammar of :data:`KVN_NUMBER` (``0_071``, ``inf``, ``nan``, ``1e``)
        or a value that overflows a double (``1e999``).
    """
    t = text.strip()
    if not KVN_NUMBER.fullmatch(t):
        raise InputError(
            f"{where} must be a number (digits, sign, point, exponent), got {t[:40]!r}"
        )
    x = float(t)
    if not math.isfinite(x):
        raise InputError(f"{where} overflows a double: {t[:40]!r}")
    return x


def put_keyword(table: dict, key: str, value: str, where: str) -> None:
    """``table[key] = value``, refusing a keyword given twice in one block.

    Parameters
    ----------
    table : dict
        The block's keywords so far (changed in place).
    key : str
        The keyword.
    value : str
        Its value.
    where : str
        The block, for the message (``"OPM x.opm line 12"``).

    Raises
    ------
    InputError
        ``key`` is in ``table`` already (the first occurrence would otherwise win silently).
    """
    if key in table:
        raise InputError(f"{where}: {key} is given twice in the same block")
    table[key] = value


def read_kvn_lines(path, what: str) -> Iterator[str]:
    """The lines of a KVN file, one at a time (:func:`tetherdyn.core.input_files.iter_input_lines`:
    a regular file of at most 100 MiB, strict UTF-8; a reader that stops reads no further).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What it is (``"OPM x.opm"``), for the messages.

    Returns
    -------
    Iterator[str]
        Its lines.
    """
    from ..core.input_files import iter_input_lines

    return iter_input_lines(path, what)


def kv(key: str, value) -> str:
    """One KVN line, the keyword padded to 20 characters.

    Parameters
    ----------
    key : str
        Keyword.
    value : object
        Value (written with ``str``).

    Returns
    -------
    str
        ``KEYWORD              = value``.
    """
    return f"{key:<20} = {value}"


def comment_lines(text: str) -> list[str]:
    """``COMMENT`` lines, one per line of ``text``.

    Parameters
    ----------
    text : str
        Free text (may hold newlines).

    Returns
    -------
    list of str
        ``COMMENT ...`` lines without trailing blanks.
    """
    return [f"COMMENT {line}".rstrip() for line in text.splitlines()]


def check_values(**values: str) -> None:
    """Refuse a free-text KVN value that is empty, spans lines or holds ``=``.

    Parameters
    ----------
    **values : str
        Option name -> value (e.g. ``object_name="TETHER 1"``).

    Raises
    ------
    InputError
        For the first bad value, naming its option.
    """
    for name, val in values.items():
        if not isinstance(val, str) or not val.strip() or "\n" in val or "\r" in val or "=" in val:
            raise InputError(f"{name} must be a non-empty one-line string without '=', got {val!r}")


def header_lines(
    version_key: str,
    version: str,
    originator: str,
    creation_date: str | None = None,
    comments: str = "",
) -> list[str]:
    """The header of a KVN message, then the blank line before ``META_START``.

    Parameters
    ----------
    version_key : str
        ``CCSDS_OEM_VERS`` or ``CCSDS_AEM_VERS``.
    version : str
        Message version, e.g. "2.0".
    originator : str
        ``ORIGINATOR`` (checked by :func:`check_values`).
    creation_date : str | None
        ``CREATION_DATE`` (checked the same way); None: now (UTC, milliseconds).
    comments : str
        Header comments (after the version line, as the standards allow).

    Returns
    -------
    list of str
        The lines.

    Raises
    ------
    InputError
        A bad originator or creation date.
    """
    if creation_date is None:
        creation_date = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%dT%H:%M:%S.%f")[:-3]
    check_values(originator=originator, creation_date=creation_date)
    return [
        kv(version_key, version),
        *comment_lines(comments),
        kv("CREATION_DATE", creation_date),
        kv("ORIGINATOR", originator),
        "",
    ]
