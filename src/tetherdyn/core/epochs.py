"""Calendar epochs on the TDB scale: the one place for the default epoch and time-tag arithmetic.

Model time ``t_s`` is seconds of a uniform dynamical time (TDB) since the epoch of t = 0. This
module turns ``epoch + t_s`` into ISO 8601 / CCSDS calendar tags and back in exact decimal
arithmetic (``t_s`` taken as the decimal ``repr(t_s)``), and gives ephemeris time (seconds of
TDB past J2000 = 2000-01-01T12:00:00 TDB, SPICE's ET) for the SPK export. No leap seconds occur
on a dynamical time scale, so every sum is exact.

An epoch a user writes is TDB unless it says otherwise (:func:`epoch_to_tdb`): a trailing ``Z``
(ISO 8601's UTC) or `` UTC``, `` TT``, `` TAI`` is converted to TDB (:func:`to_tdb`) through
ERFA (pyerfa, the Astropy project's binding of the IAU SOFA routines): TAI - UTC from ERFA's
leap-second table (``eraDat``), TT = TAI + 32.184 s, TDB - TT from ``eraDtdb`` at the
geocentre (Fairhead and Bretagnon, |TDB - TT| < 1.7 ms). A date beyond the table's horizon is
converted with the last leap second and said in a note (leap seconds are announced six months
ahead; none has been since 2017).
"""

from __future__ import annotations

import datetime as _dt
import re
import warnings
from decimal import Decimal

from .errors import InputError, NoteWarning

__all__ = [
    "DEFAULT_EPOCH",
    "J2000_EPOCH",
    "epoch_plus",
    "seconds_between",
    "iso_tdb",
    "ephemeris_time_s",
    "check_epoch",
    "epoch_to_tdb",
    "to_tdb",
    "TIME_SCALES",
]

#: time scales an epoch may be given on (converted to TDB by :func:`to_tdb`)
TIME_SCALES = ("TDB", "TT", "TAI", "UTC")
#: TT - TAI, exact by definition (IAU 1991 Resolution A4) [s]
TT_MINUS_TAI_S = Decimal("32.184")

#: epoch of t = 0 (TDB) when the model has none of its own (the circular-perturber models)
DEFAULT_EPOCH = "2030-01-01T00:00:00"

#: J2000.0 on the TDB scale: ET = 0 in SPICE
J2000_EPOCH = "2000-01-01T12:00:00"

_EPOCH_RE = re.compile(
    r"^(\d{4})-(\d{2})-(\d{2})T(\d{2}):(\d{2}):(\d{2}(?:\.\d*)?)Z?$"
    r"|^(\d{4})-(\d{3})T(\d{2}):(\d{2}):(\d{2}(?:\.\d*)?)Z?$"
)


def parse_epoch(text: str) -> tuple[int, Decimal]:
    """Ordinal day and exact seconds of day of a calendar epoch.

    Parameters
    ----------
    text : str
        ``YYYY-MM-DDThh:mm:ss[.fff]`` or ``YYYY-DDDThh:mm:ss[.fff]`` (CCSDS ASCII time code
        A or B), an optional trailing ``Z``; TDB.

    Returns
    -------
    day : int
        Proleptic Gregorian ordinal of the date (:meth:`datetime.date.toordinal`).
    seconds_of_day : decimal.Decimal
        Seconds since the start of that day (s), exact.

    Raises
    ------
    InputError
        If the text is not such an epoch (bad pattern, date, day of year or time of day).

    References
    ----------
    CCSDS 301.0-B-4, Time Code Formats (2010), sec. 3.5 (ASCII calendar segmented time code).
    """  # noqa: DOC503 (the ValueError of a bad date is caught and raised as InputError)
    m = _EPOCH_RE.match(text.strip()) if isinstance(text, str) else None
    if not m:
        raise InputError(
            "epoch must look like YYYY-MM-DDThh:mm:ss[.fff] or YYYY-DDDThh:mm:ss[.fff], "
            f"got {text!r}"
        )
    try:
        if m.group(1):
            day = _dt.date(int(m.group(1)), int(m.group(2)), int(m.group(3))).toordinal()
            hh, mm, ss = int(m.group(4)), int(m.group(5)), Decimal(m.group(6))
        else:
            day = _dt.date(int(m.group(7)), 1, 1).toordinal() + int(m.group(8)) - 1
            if int(m.group(8)) < 1 or _dt.date.fromordinal(day).year != int(m.group(7)):
                raise ValueError("day of year out of range")
            hh, mm, ss = int(m.group(9)), int(m.group(10)), Decimal(m.group(11))
    except ValueError as exc:
        raise InputError(f"invalid epoch {text!r}: {exc}") from None
    if hh > 23 or mm > 59 or ss >= 60:
        raise InputError(f"invalid time of day in epoch {text!r}")
    return day, hh * 3600 + mm * 60 + ss


def check_epoch(text: str) -> str:
    """A valid calendar epoch, unchanged (see :func:`parse_epoch`).

    Parameters
    ----------
    text : str
        The epoch.

    Returns
    -------
    str
        ``text``.

    References
    ----------
    CCSDS 301.0-B-4, Time Code Formats (2010), sec. 3.5; :func:`parse_epoch` raises the
    InputError.
    """
    parse_epoch(text)
    return text


def format_epoch(day: int, sod: Decimal, min_frac: int = 3) -> str:
    """Calendar epoch ``YYYY-MM-DDThh:mm:ss.fff...`` from an ordinal day and seconds of day.

    Parameters
    ----------
    day : int
        Proleptic Gregorian ordinal of the date.
    sod : decimal.Decimal
        Seconds of day (s), exact; whole days beyond 86400 s (or below 0) carry into the date.
    min_frac : int
        Fewest decimals of the second written (trailing zeros stripped down to this).

    Returns
    -------
    str
        The epoch, every exact decimal of ``sod`` kept.

    References
    ----------
    CCSDS 301.0-B-4, Time Code Formats (2010), sec. 3.5 (ASCII time code A).
    """
    extra, sod = divmod(sod, Decimal(86400))  # Decimal's divmod truncates: floor it
    if sod < 0:
        extra, sod = extra - 1, sod + Decimal(86400)
    d = _dt.date.fromordinal(day + int(extra))
    hh, rem = divmod(sod, 3600)
    mm, ss = divmod(rem, 60)
    whole = int(ss)
    frac = format(ss - whole, "f")[2:] if ss != whole else ""
    frac = frac.rstrip("0").ljust(min_frac, "0")
    return f"{d.isoformat()}T{int(hh):02d}:{int(mm):02d}:{whole:02d}.{frac}"


def epoch_plus(epoch: str, t_s: float) -> str:
    """Calendar tag of ``epoch + t_s``, exact (``t_s`` read as the decimal ``repr(t_s)``).

    Parameters
    ----------
    epoch : str
        Epoch of t = 0 (TDB), as :func:`parse_epoch` reads it.
    t_s : float
        Model time since the epoch (s).

    Returns
    -------
    str
        The calendar epoch, exact to the decimals of ``repr(t_s)``.

    References
    ----------
    TDB is uniform (no leap seconds): the sum is exact decimal arithmetic; CCSDS 301.0-B-4.
    """
    day, sod = parse_epoch(epoch)
    return format_epoch(day, sod + Decimal(repr(float(t_s))))


def iso_tdb(epoch: str, t_s: float = 0.0, digits: int = 3) -> str:
    """Short ISO 8601 date of ``epoch + t_s`` rounded to ``digits`` decimals of a second.

    For display (console, CSV): e.g. ``"2030-01-31T00:00:00.000"``; the time scale is TDB.

    Parameters
    ----------
    epoch : str
        Epoch of t = 0 (TDB).
    t_s : float
        Model time since the epoch (s).
    digits : int
        Decimals of the second (0: none, no decimal point).

    Returns
    -------
    str
        The rounded epoch.

    References
    ----------
    ISO 8601-1:2019 (extended calendar format); CCSDS 301.0-B-4.
    """
    day, sod = parse_epoch(epoch)
    q = Decimal(1).scaleb(-digits)
    sod = (sod + Decimal(repr(float(t_s)))).quantize(q)
    text = format_epoch(day, sod, min_frac=digits)
    return text[: len(text) - (len(text.split(".")[1]) - digits)] if digits else text.split(".")[0]


def seconds_between(epoch0: str, epoch1: str) -> float:
    """Interval ``epoch1 - epoch0`` on a uniform time scale, correctly rounded to a double.

    Parameters
    ----------
    epoch0 : str
        Start epoch (TDB).
    epoch1 : str
        End epoch (TDB).

    Returns
    -------
    float
        epoch1 - epoch0 (s).

    References
    ----------
    TDB is uniform (86400 s a day, no leap seconds): IAU 2006 Resolution B3.
    """
    d0, s0 = parse_epoch(epoch0)
    d1, s1 = parse_epoch(epoch1)
    return float((d1 - d0) * Decimal(86400) + (s1 - s0))


def ephemeris_time_s(epoch: str, t_s=0.0):
    """SPICE ephemeris time of ``epoch + t_s``: seconds of TDB past J2000.

    ``epoch - J2000`` is computed exactly, then ``t_s`` (scalar or array) is added in double
    precision (rounding <= 1.2e-7 s near 2030).

    Parameters
    ----------
    epoch : str
        Epoch of t = 0 (TDB).
    t_s : float or numpy.ndarray
        Model time since the epoch (s).

    Returns
    -------
    numpy.ndarray
        ET (s past 2000-01-01T12:00:00 TDB), shape of ``t_s``.

    References
    ----------
    NAIF, SPICE Time Required Reading (ET = TDB seconds past J2000).
    """
    import numpy as np

    return seconds_between(J2000_EPOCH, epoch) + np.asarray(t_s, dtype=float)


def to_tdb(epoch: str, scale: str) -> str:
    """The TDB calendar epoch of ``epoch`` given on ``scale`` (TDB, TT, TAI or UTC), via ERFA.

    UTC -> TAI by ERFA's leap-second table (``eraDat``, exact seconds), TAI -> TT by 32.184 s,
    TT -> TDB by ``eraDtdb`` at the geocentre, rounded to the nanosecond.

    Parameters
    ----------
    epoch : str
        The calendar epoch on ``scale`` (:func:`parse_epoch`'s forms; no trailing ``Z``).
    scale : str
        Its time scale, one of :data:`TIME_SCALES` (case-insensitive).

    Returns
    -------
    str
        ``YYYY-MM-DDThh:mm:ss.fff...`` on TDB.

    Raises
    ------
    InputError
        An unknown scale, a bad epoch, or a date ERFA cannot convert.

    Warns
    -----
    NoteWarning
        A UTC date beyond the horizon of ERFA's leap-second table ("dubious year"): the last
        leap second known is used.

    References
    ----------
    IERS Conventions (2010), ch. 10; SOFA/ERFA ``eraDat``, ``eraDtdb``; Fairhead and Bretagnon
    1990, A&A 229, 240.
    """
    sc = str(scale).strip().upper()
    if sc not in TIME_SCALES:
        raise InputError(f"time scale must be one of {list(TIME_SCALES)}, got {scale!r}")
    day, sod = parse_epoch(epoch)
    if epoch.strip().endswith("Z"):
        raise InputError(f"epoch {epoch!r}: give the scale once (Z is UTC)")
    if sc == "TDB":
        return format_epoch(day, sod)
    import erfa

    d = _dt.date.fromordinal(day)
    offset = Decimal(0)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        if sc == "UTC":
            tai_utc = float(erfa.dat(d.year, d.month, d.day, float(sod) / 86400.0))
            offset += Decimal(repr(tai_utc))
        if sc in ("UTC", "TAI"):
            offset += TT_MINUS_TAI_S
        tt = format_epoch(day, sod + offset)
        tday, tsod = parse_epoch(tt)
        jd_tt = _dt.date.fromordinal(tday).toordinal() + 1721424.5  # JD of 0h of that day
        dtdb = float(erfa.dtdb(jd_tt, float(tsod) / 86400.0, float(tsod) / 86400.0, 0.0, 0.0, 0.0))
    tdb = format_epoch(day, sod + offset + Decimal(f"{dtdb:.9f}"))
    if sc == "UTC" and any("dubious" in str(w.message) for w in seen):
        last = erfa.leap_seconds.get()[-1]
        warnings.warn(
            f"UTC epoch {epoch} is {tdb} TDB with the last leap second ERFA knows "
            f"({int(last['year'])}-{int(last['month']):02d}, TAI - UTC = "
            f"{float(last['tai_utc']):g} s); its table is not sure of dates this late, and a "
            "leap second announced later (none so far) is not counted",
            NoteWarning,
            stacklevel=2,
        )
    return tdb


_SCALE_SUFFIX = re.compile(r"^(.*?\S)\s+(TDB|TT|TAI|UTC)$", re.IGNORECASE)


def epoch_to_tdb(text: str, where: str = "epoch") -> str:
    """An epoch as a user writes it, on TDB: ``...Z`` and ``... UTC|TT|TAI`` are converted.

    A bare epoch is TDB (the model's scale) and is returned as written; ``Z`` is ISO 8601's UTC
    (it was taken as TDB: 69 s wrong in 2030).

    Parameters
    ----------
    text : str
        ``YYYY-MM-DDThh:mm:ss[.fff]`` (or day of year), optionally ``Z`` or a scale name.
    where : str
        The key, for the message.

    Returns
    -------
    str
        The TDB epoch.

    Raises
    ------
    InputError
        Not a string, not an epoch, or an unknown scale (via :func:`to_tdb`).

    References
    ----------
    ISO 8601-1:2019 (the ``Z`` designator of UTC); :func:`to_tdb` for the conversion.
    """
    if not isinstance(text, str):
        raise InputError(f"{where} must be a string like 2030-01-01T00:00:00, got {text!r}")
    t = text.strip()
    m = _SCALE_SUFFIX.match(t)
    try:
        if m:
            return to_tdb(m.group(1), m.group(2))
        if t.endswith("Z"):
            return to_tdb(t[:-1], "UTC")
        check_epoch(t)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    return t
