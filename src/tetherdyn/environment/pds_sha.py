"""The PDS SHADR spherical-harmonic table (``*_sha.tab``) of the GRAIL gravity fields.

Format (PDS3 label of GGGRX_1200A_SHA.TAB; the same for GRGM900C, GRGM660PRIM and the other
SHADR products): a header record of eight comma-separated fields

    R [km], GM [km^3/s^2], sigma(GM), degree N, order M, normalisation state, ref. lon, ref. lat

then one record per (n, m), degree-major (n = 1.. or 2..N, m = 0..min(n, M)):

    n, m, C_nm, S_nm, sigma(C_nm), sigma(S_nm)

with fully normalised (geodesy 4-pi) coefficients when the normalisation state is 1.

The reader is strict and bounded: a regular file of at most :data:`MAX_FILE_BYTES` (opened through
:func:`tetherdyn.core.input_files.open_input_file`, the door of every input), ASCII text, a header of
eight numbers with 0 <= M <= N and normalisation 1, records in order, finite, complete up to the
degree asked for, and a last record (N, M) (a truncated file fails before any coefficient is
used). Every failure is one :class:`tetherdyn.core.errors.InputError` line. Only the records up
to the requested degree are parsed (degree 50 of GRGM1200A: 1325 of its 721,800 records).
"""

from __future__ import annotations

import io
import math
import os
from dataclasses import dataclass

import numpy as np

from ..core.errors import InputError

__all__ = ["MAX_FILE_BYTES", "ShaHeader", "ShaTable", "read_sha", "read_sha_header"]

#: largest table read (a degree-1800 SHADR file is ~200 MB; GRGM1200A is 88 MB)
MAX_FILE_BYTES = 400 * 1024 * 1024
#: longest header or record line accepted (GRGM1200A: 244 and 122 bytes)
_MAX_LINE = 1024


@dataclass(frozen=True)
class ShaHeader:
    """The header record of a SHADR table.

    Attributes
    ----------
    radius_km : reference radius R (km).
    gm_km3_s2 : GM of the solution (km^3/s^2).
    gm_sigma_km3_s2 : its uncertainty (km^3/s^2).
    degree, order : N and M of the table.
    normalisation : 1 (fully normalised; the only state read).
    """

    radius_km: float
    gm_km3_s2: float
    gm_sigma_km3_s2: float
    degree: int
    order: int
    normalisation: int


@dataclass(frozen=True, eq=False)
class ShaTable:
    """Coefficients and calibrated sigmas of a SHADR table, truncated at (degree, order).

    Attributes
    ----------
    header : the file's :class:`ShaHeader`.
    degree, order : the truncation read (<= the file's).
    C, S, sigma_C, sigma_S : (degree+1, degree+1) arrays (-), zero above the order and for
        n < 2.
    """

    header: ShaHeader
    degree: int
    order: int
    C: np.ndarray
    S: np.ndarray
    sigma_C: np.ndarray
    sigma_S: np.ndarray


def _open_checked(path, what: str):
    """A binary file object and its size, after the regular-file and size checks."""
    if hasattr(path, "open") and not isinstance(path, (str, os.PathLike)):  # a resource
        try:
            fh = path.open("rb")
        except OSError as exc:
            raise InputError(f"cannot read {what}: {exc.strerror or exc}") from None
        try:
            size = fh.seek(0, io.SEEK_END)
            fh.seek(0)
        except OSError:
            fh.close()
            raise InputError(f"{what} is not a seekable file") from None
    else:  # the one door of every input file: a regular file (no FIFO, no device), capped
        from ..core.input_files import open_input_file

        fh = open_input_file(path, what, MAX_FILE_BYTES)
        size = os.fstat(fh.fileno()).st_size
    if size > MAX_FILE_BYTES:
        fh.close()
        raise InputError(f"{what} is larger than {MAX_FILE_BYTES // 2**20} MiB")
    if size == 0:
        fh.close()
        raise InputError(f"{what} is empty")
    return fh, size


def _header(line: bytes, what: str) -> ShaHeader:
    try:
        text = line.decode("ascii")
    except UnicodeDecodeError:
        raise InputError(f"{what}: the header is not ASCII text (not a SHADR table)") from None
    parts = [p.strip() for p in text.strip().split(",")]
    if len(parts) < 6:
        raise InputError(
            f"{what}: the header must hold R, GM, sigma(GM), degree, order, normalisation "
            f"(comma separated), got {len(parts)} field(s)"
        )
    try:
        R, gm, sgm = (float(p) for p in parts[:3])
        N, M, norm = (int(p) for p in parts[3:6])
        refs = [float(p) for p in parts[6:8]]
    except ValueError:
        raise InputError(f"{what}: the header is not R, GM, sigma, N, M, normalisation") from None
    if not all(math.isfinite(v) for v in (R, gm, sgm, *refs)):
        raise InputError(f"{what}: the header holds a non-finite number")
    if not (0.0 < R < 1e6 and 0.0 < gm < 1e12):
        raise InputError(
            f"{what}: reference radius {R!r} km and GM {gm!r} km^3/s^2 must be positive"
        )
    if N < 2 or not 0 <= M <= N:
        raise InputError(f"{what}: the header gives degree {N} and order {M} (need 0 <= M <= N)")
    if norm != 1:
        raise InputError(
            f"{what}: normalisation state {norm}; only fully normalised tables (1) are read"
        )
    if any(v != 0.0 for v in refs):
        raise InputError(f"{what}: reference longitude/latitude must be 0, got {refs}")
    return ShaHeader(R, gm, sgm, N, M, norm)


def read_sha_header(path, what: str = "gravity table") -> ShaHeader:
    """The header of a SHADR table (and the checks of :func:`read_sha` on it and the file).

    Parameters
    ----------
    path : str, os.PathLike or importlib.resources.abc.Traversable
        The table.
    what : str
        Its name in error messages.

    Returns
    -------
    ShaHeader
        R, GM, degree, order of the file.

    Raises
    ------
    InputError
        Not a regular file, too large, empty, a bad header or a truncated table.
    """
    fh, size = _open_checked(path, what)
    with fh:
        head = _header(fh.readline(_MAX_LINE), what)
        _check_last_record(fh, size, head, what)
    return head


def _check_last_record(fh, size: int, head: ShaHeader, what: str) -> None:
    """The file ends with the record (N, min(N, M)): a truncated table fails here."""
    fh.seek(max(0, size - 2 * _MAX_LINE))
    tail = fh.read().rstrip().splitlines()
    last = tail[-1] if tail else b""
    try:
        fields = [float(v) for v in last.split(b",")]
    except ValueError:
        fields = []
    want = (head.degree, min(head.degree, head.order))
    if len(fields) < 6 or (int(fields[0]), int(fields[1])) != want:
        raise InputError(
            f"{what} is truncated or malformed: its last record is not (n, m) = {want} "
            f"of the header's degree {head.degree} and order {head.order}"
        )


def read_sha(path, degree: int, order: int | None = None, what: str = "gravity table") -> ShaTable:
    """Read a SHADR table to ``degree`` and ``order``: coefficients and calibrated sigmas.

    Parameters
    ----------
    path : str, os.PathLike or importlib.resources.abc.Traversable
        The table (``*_sha.tab``).
    degree : int
        Highest degree N wanted, 2..the file's degree.
    order : int | None
        Highest order M, 0..N (and at most the file's order); None: N.
    what : str
        Its name in error messages.

    Returns
    -------
    ShaTable
        Normalised C, S and their sigmas, zero above the order.

    Raises
    ------
    InputError
        A file that is not a regular file, too large, empty, with a bad header, truncated, with
        records out of order or not six finite numbers; a degree or order that is not an integer,
        above the file's, or an order above the degree.

    References
    ----------
    PDS3 label of GGGRX_1200A_SHA.TAB (SHADR_HEADER_TABLE, SHADR_COEFFICIENTS_TABLE).
    """
    order = degree if order is None else order
    for name, v in (("degree", degree), ("order", order)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise InputError(f"[primary] {name} must be an integer, got {v!r}")
    degree, order = int(degree), int(order)
    if degree < 2:
        raise InputError(f"[primary] degree must be >= 2, got {degree}")
    if not 0 <= order <= degree:
        raise InputError(f"[primary] order must lie in [0, degree = {degree}], got {order}")
    fh, size = _open_checked(path, what)
    with fh:
        head = _header(fh.readline(_MAX_LINE), what)
        if degree > head.degree:
            raise InputError(f"[primary] degree {degree} is above {what}'s degree {head.degree}")
        if order > head.order:
            raise InputError(f"[primary] order {order} is above {what}'s order {head.order}")
        start = fh.tell()
        _check_last_record(fh, size, head, what)
        fh.seek(start)
        lines = []
        offset, line_no = start, 1
        for raw in fh:
            line_no += 1
            if len(raw) > _MAX_LINE:
                raise InputError(f"{what}: a record is longer than {_MAX_LINE} bytes")
            if not raw.isascii() or b"\0" in raw:  # a SHADR table is ASCII text
                at = next(i for i, b in enumerate(raw) if b > 127 or b == 0)
                raise InputError(
                    f"{what} is not ASCII text: byte 0x{raw[at]:02X} at offset {offset + at} "
                    f"(line {line_no}, column {at + 1})"
                )
            offset += len(raw)
            if not raw.strip():
                continue
            try:
                n = int(raw.split(b",", 1)[0])
            except ValueError:
                raise InputError(
                    f"{what}: record {len(lines) + 1} does not start with a degree"
                ) from None
            if n > degree:
                break
            lines.append(raw)
    return _table(head, lines, degree, order, what)


def _table(head: ShaHeader, lines: list, degree: int, order: int, what: str) -> ShaTable:
    try:
        rows = np.loadtxt(io.BytesIO(b"".join(lines)), delimiter=",", ndmin=2)
    except ValueError as exc:
        msg = str(exc).splitlines()[0] if str(exc) else "not numbers"
        raise InputError(f"{what}: a record is not six comma-separated numbers ({msg})") from None
    if rows.shape[1] < 6:
        raise InputError(f"{what}: records must hold n, m, C, S, sigma C, sigma S")
    if not np.all(np.isfinite(rows[:, :6])):
        k = int(np.argmax(~np.all(np.isfinite(rows[:, :6]), axis=1)))
        raise InputError(
            f"{what}: record (n, m) = ({rows[k, 0]:.0f}, {rows[k, 1]:.0f}) is not finite"
        )
    n, m = rows[:, 0], rows[:, 1]
    if np.any(n != np.round(n)) or np.any(m != np.round(m)):
        raise InputError(f"{what}: degree and order of a record must be integers")
    n, m = n.astype(int), m.astype(int)
    first = int(n[0]) if len(n) else degree + 1
    M_file = min(head.order, head.degree)
    want_n = np.concatenate(
        [np.full(min(k, M_file) + 1, k) for k in range(first, degree + 1)] or [np.zeros(0, int)]
    )
    want_m = np.concatenate(
        [np.arange(min(k, M_file) + 1) for k in range(first, degree + 1)] or [np.zeros(0, int)]
    )
    if first > 2 or len(n) != len(want_n) or np.any(n != want_n) or np.any(m != want_m):
        bad = np.flatnonzero(
            (n[: len(want_n)] != want_n[: len(n)]) | (m[: len(want_n)] != want_m[: len(n)])
        )
        at = (
            f"record {int(bad[0]) + 2} is (n, m) = ({n[bad[0]]}, {m[bad[0]]})"
            if len(bad)
            else f"{len(n)} records to degree {degree}, expected {len(want_n)}"
        )
        raise InputError(
            f"{what}: records must run n = 2..{degree}, m = 0..min(n, {M_file}) in order; {at}"
        )
    if np.any(m > n):
        raise InputError(f"{what}: a record has an order above its degree")
    keep = (n >= 2) & (m <= order)
    shape = (degree + 1, degree + 1)
    out = []
    for col in (2, 3, 4, 5):
        a = np.zeros(shape)
        a[n[keep], m[keep]] = rows[keep, col]
        out.append(a)
    if np.any(out[2] < 0) or np.any(out[3] < 0):
        raise InputError(f"{what}: an uncertainty is negative")
    return ShaTable(head, degree, order, *out)
