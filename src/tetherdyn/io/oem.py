"""CCSDS Orbit Ephemeris Message (OEM 2.0, KVN) export and a small reader.

:func:`write_oem` writes the centre-of-mass states of any :class:`~tetherdyn.models.trajectory.Trajectory`
as one OEM segment per CCSDS 502.0-B-2/-B-3 (header, ``META_START``..``META_STOP``,
data lines ``EPOCH X Y Z X_DOT Y_DOT Z_DOT`` in km and km/s, no covariance).
:func:`read_oem` parses such a file back (for round-trip tests, users and OEM input).

Choices (see also docs/interchange.md, "CCSDS OEM 2.0 ephemerides", and docs/decisions.md,
"Interchange and sweeps" and "Interchange, dates and results apart from writers"):

* **Frame.** By default (``frame="ICRF"``) states are rotated from the primary's mean-equator
  inertial frame, in which tetherdyn integrates, to ICRF-aligned axes centred on the primary
  (``REF_FRAME = ICRF``, ``CENTER_NAME = MOON``), a SANA-registered frame that Orekit, GMAT and
  SPICE resolve. The rotation (:func:`tetherdyn.core.frames.export_rotation`) is the preset body's
  IAU/WGCCRE mean pole with our x axis on the IAU node, the same frame as the DE421 perturber;
  pass ``rotation`` for another pole. ``frame="native"`` writes the states unrotated with
  ``REF_FRAME = <BODY>_MEAN_EQUATOR_INERTIAL``: not a CCSDS/SANA frame name (CCSDS 502.0 allows
  an ICD-defined value, which Orekit refuses as "not valid in this CCSDS file context"), defined
  in ``COMMENT`` lines, for readers that take the axes as they are.
* **Time.** ``TIME_SYSTEM = TDB`` by default: model time is a uniform
  dynamical time with no leap seconds, so ``epoch + t_s`` is exact. Time tags
  are ``epoch + repr(t_s)`` in exact decimal arithmetic (:mod:`tetherdyn.core.epochs`), so ``t_s`` is
  recovered bit-exactly. ``time_system="UTC"`` (or the ``epoch_utc`` keyword)
  labels the tags UTC; leap seconds inside the span are then ignored.
* **Precision.** Every state component is printed with ``repr`` (the shortest
  decimal that reads back to the same double, <= 17 significant digits).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..core.epochs import DEFAULT_EPOCH as _EPOCH0
from ..core.epochs import epoch_plus, seconds_between
from ..core.epochs import parse_epoch as _parse_epoch
from ..core.errors import InputError
from ..core.frames import export_rotation, native_frame_name, pole_rotation  # noqa: F401  (re-exported)
from .atomic import atomic_write
from .ccsds_kvn import (
    check_values,
    comment_lines,
    header_lines,
    kv,
    kvn_number,
    put_keyword,
    read_kvn_lines,
)

if TYPE_CHECKING:  # the writer depends on the result type, never the reverse
    from ..models.trajectory import Trajectory

__all__ = [
    "write_oem",
    "format_oem",
    "read_oem",
    "parse_oem",
    "OemSegment",
    "OemFile",
    "pole_rotation",
    "native_frame_name",
    "DEFAULT_EPOCH",
    "epoch_plus",
    "seconds_between",
]

#: Default epoch of t = 0 as written in OEM tags (time system TDB unless stated otherwise).
DEFAULT_EPOCH = _EPOCH0 + ".000"
_TIME_SYSTEMS = ("TDB", "UTC", "TT", "TAI")


# ----------------------------------------------------------------------------- writing


def header_epoch(
    traj: Trajectory, epoch: str | None, epoch_utc: str | None, time_system: str
) -> tuple[str, str]:
    """Epoch of t = 0 and time system for a CCSDS message of ``traj`` (shared by OEM and AEM).

    Parameters
    ----------
    traj : Trajectory
        The run (its :attr:`~tetherdyn.models.trajectory.Trajectory.epoch` is the default).
    epoch : str | None
        Calendar epoch of t = 0 in ``time_system``.
    epoch_utc : str | None
        Alternative to ``epoch`` that also sets the time system to UTC.
    time_system : str
        "TDB", "UTC", "TT" or "TAI" (case-insensitive).

    Returns
    -------
    epoch : str
        The epoch, with decimals of the second.
    time_system : str
        The time system, upper case.

    Raises
    ------
    InputError
        Both epochs given, a bad epoch or an unknown time system.
    """
    if epoch_utc is not None:
        if epoch is not None:
            raise InputError("give either epoch or epoch_utc, not both")
        epoch, time_system = epoch_utc, "UTC"
    if epoch is None:
        epoch = traj.epoch
        if "." not in epoch:
            epoch += ".000"
    _parse_epoch(epoch)
    time_system = time_system.upper()
    if time_system not in _TIME_SYSTEMS:
        raise InputError(f"time_system must be one of {list(_TIME_SYSTEMS)}, got {time_system!r}")
    return epoch, time_system


def frame_comment(traj: Trajectory, frame: str, R: np.ndarray) -> str:
    """COMMENT text defining the axes of a CCSDS message of ``traj`` (OEM and AEM).

    Parameters
    ----------
    traj : Trajectory
        The run (its primary names the frame).
    frame : str
        "ICRF" or "native".
    R : np.ndarray
        Rotation (-), 3x3, model axes -> written axes (listed for ICRF).

    Returns
    -------
    str
        The comment text, lines joined by newlines.
    """
    from ..environment.ephemeris import EphemerisPerturber

    body = traj.system.primary.name.upper()
    if frame.upper() == "NATIVE":
        x_axis = (
            "the ascending node of that equator on the ICRF equator (IAU mean lunar pole; DE421 Earth)."
            if isinstance(traj.system.perturber, EphemerisPerturber)
            else "model reference direction in that equator (the perturber's direction at t = 0 for phase 0)."
        )
        return (
            f"REF_FRAME {native_frame_name(body)} (not a CCSDS/SANA frame name, defined here): inertial,\n"
            f"origin the centre of {body}, z axis along the mean spin axis of {body} (normal to its mean\n"
            f"equator), x axis the {x_axis}"
        )
    return (
        f"States rotated from the mean-equator inertial frame of {body} to ICRF-aligned axes\n"
        f"centred on {body} with the rotation matrix (rows; default: IAU mean pole of {body}):\n"
        + "\n".join("  " + " ".join(repr(float(c)) for c in row) for row in R)
    )


def _unique_times(t: np.ndarray) -> np.ndarray:
    """Mask keeping the first of repeated times (an event on a grid time): CCSDS epochs increase."""
    return np.concatenate([[True], np.diff(t) > 0])


def format_oem(
    traj: Trajectory,
    epoch: str | None = None,
    object_name: str | None = None,
    object_id: str | None = None,
    *,
    epoch_utc: str | None = None,
    time_system: str = "TDB",
    frame: str = "ICRF",
    rotation=None,
    originator: str = "TETHERDYN",
    creation_date: str | None = None,
    interpolation_degree: int = 7,
) -> str:
    """OEM 2.0 KVN text of ``traj`` (pure; :func:`write_oem` writes it).

    Parameters
    ----------
    traj : Trajectory
        Any trajectory (full, averaged or point-mass model).
    epoch : str | None
        Calendar epoch of t = 0 in ``time_system``; None: the trajectory's epoch (the DE421
        perturber's epoch or 2030-01-01T00:00:00.000).
    object_name : str | None
        OEM ``OBJECT_NAME``; None: "TETHERDYN TETHER" or "TETHERDYN POINT MASS".
    object_id : str | None
        OEM ``OBJECT_ID``; None: "TETHERDYN-1".
    epoch_utc : str | None
        Alternative to ``epoch`` that also sets ``time_system = "UTC"``.
    time_system : str
        "TDB" (default), "UTC", "TT" or "TAI".
    frame : str
        "ICRF" (ICRF axes centred on the primary, rotated by ``rotation``) or "native" (the
        body mean-equator inertial frame as integrated, unrotated; not a CCSDS frame name).
    rotation : numpy.ndarray or None
        Rotation (-), 3x3, from body mean-equator axes to ICRF axes (``frame="ICRF"`` only);
        None: the preset body's IAU mean pole (:func:`tetherdyn.core.frames.mean_equator_to_icrf`).
    originator : str
        OEM ``ORIGINATOR``.
    creation_date : str | None
        OEM ``CREATION_DATE``; None: now (UTC).
    interpolation_degree : int
        Advertised Hermite degree (capped by the number of states).

    Returns
    -------
    str
        The OEM text: one segment, epochs from t = 0 (repeated event times dropped), r (km) and
        v (km/s) at full precision.

    Raises
    ------
    InputError
        Bad epoch, time system, frame, rotation or names; empty or non-finite trajectory.
    """
    epoch, time_system = header_epoch(traj, epoch, epoch_utc, time_system)
    body = traj.system.primary.name.upper()
    t = np.asarray(traj.t_s, dtype=float)
    r = np.asarray(traj.r_km, dtype=float)
    v = np.asarray(traj.v_km_s, dtype=float)
    if len(t) == 0:
        raise InputError("cannot write an OEM of an empty trajectory")
    keep = _unique_times(t)
    t, r, v = t[keep], r[keep], v[keep]
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(v)) and np.all(np.isfinite(t))):
        raise InputError("the trajectory holds non-finite states; an OEM cannot carry them")
    R, ref_frame = export_rotation(traj.system.primary.name, frame, rotation)
    if frame.upper() != "NATIVE":
        r, v = r @ R.T, v @ R.T
    frame_note = frame_comment(traj, frame, R)
    tether = traj.tether
    if object_name is None:
        object_name = "TETHERDYN TETHER" if tether is not None else "TETHERDYN POINT MASS"
    if object_id is None:
        object_id = "TETHERDYN-1"
    check_values(object_name=object_name, object_id=object_id)
    tags = [epoch_plus(epoch, x) for x in t]
    desc = f"tetherdyn {traj.model} propagation, termination: {traj.termination}"
    if tether is not None:
        desc += f"; centre of mass of a {tether.length_km} km tether"
    lines = [
        *header_lines("CCSDS_OEM_VERS", "2.0", originator, creation_date, desc),
        "META_START",
        kv("OBJECT_NAME", object_name),
        kv("OBJECT_ID", object_id),
        kv("CENTER_NAME", body),
        kv("REF_FRAME", ref_frame),
        kv("TIME_SYSTEM", time_system),
        kv("START_TIME", tags[0]),
        kv("STOP_TIME", tags[-1]),
    ]
    if len(t) >= 2:
        deg = int(min(interpolation_degree, 2 * len(t) - 1))
        lines += [kv("INTERPOLATION", "HERMITE"), kv("INTERPOLATION_DEGREE", deg)]
    lines += [
        "META_STOP",
        "",
        *comment_lines(frame_note),
        *comment_lines(f"t = 0 of the propagation is {epoch} {time_system}; units km and km/s."),
    ]
    for tag, rr, vv in zip(tags, r, v):
        lines.append(" ".join([tag, *(repr(float(c)) for c in rr), *(repr(float(c)) for c in vv)]))
    return "\n".join(lines) + "\n"


def write_oem(
    traj: Trajectory,
    path,
    epoch: str | None = None,
    object_name: str | None = None,
    object_id: str | None = None,
    *,
    epoch_utc: str | None = None,
    time_system: str = "TDB",
    frame: str = "ICRF",
    rotation=None,
    originator: str = "TETHERDYN",
    creation_date: str | None = None,
    interpolation_degree: int = 7,
) -> None:
    """Write ``traj``'s CoM states as a CCSDS OEM 2.0 (KVN) file, atomically.

    Parameters
    ----------
    traj : Trajectory
        Any trajectory (full, averaged or point-mass model).
    path : str or os.PathLike
        Output file.
    epoch : str | None
        Calendar epoch of t = 0 in ``time_system``; None: the trajectory's epoch (the DE421
        perturber's epoch or 2030-01-01T00:00:00.000).
    object_name : str | None
        OEM ``OBJECT_NAME``; None: "TETHERDYN TETHER" or "TETHERDYN POINT MASS".
    object_id : str | None
        OEM ``OBJECT_ID``; None: "TETHERDYN-1".
    epoch_utc : str | None
        Alternative to ``epoch`` that also sets ``time_system = "UTC"``.
    time_system : str
        "TDB" (default), "UTC", "TT" or "TAI".
    frame : str
        "ICRF" (ICRF axes centred on the primary, rotated by ``rotation``) or "native" (the
        body mean-equator inertial frame as integrated, unrotated; not a CCSDS frame name).
    rotation : numpy.ndarray or None
        Rotation (-), 3x3, from body mean-equator axes to ICRF axes (``frame="ICRF"`` only);
        None: the preset body's IAU mean pole (:func:`tetherdyn.core.frames.mean_equator_to_icrf`).
    originator : str
        OEM ``ORIGINATOR``.
    creation_date : str | None
        OEM ``CREATION_DATE``; None: now (UTC).
    interpolation_degree : int
        Advertised Hermite degree (capped by the number of states).

    Raises
    ------
    InputError
        Bad epoch, time system, frame, rotation or names; empty or non-finite trajectory.

    References
    ----------
    CCSDS 502.0-B-3, Orbit Data Messages (2023): the OEM, KVN form.
    """
    text = format_oem(
        traj,
        epoch,
        object_name,
        object_id,
        epoch_utc=epoch_utc,
        time_system=time_system,
        frame=frame,
        rotation=rotation,
        originator=originator,
        creation_date=creation_date,
        interpolation_degree=interpolation_degree,
    )
    atomic_write(path, lambda fh: fh.write(text))


# ----------------------------------------------------------------------------- reading


@dataclass
class OemSegment:
    """One META/DATA segment: metadata, time tags, t_s from the first tag [s], states [km, km/s]."""

    metadata: dict[str, str]
    epochs: list[str]
    states: np.ndarray  # (N, 6) or (N, 9) [km, km/s, km/s^2]
    comments: list[str] = field(default_factory=list)

    @property
    def t_s(self) -> np.ndarray:
        """Seconds since the first data epoch (uniform time scale) (s)."""
        return self.seconds_since(self.epochs[0])

    def seconds_since(self, epoch: str) -> np.ndarray:
        """Time tags as seconds since ``epoch`` (same time system).

        Parameters
        ----------
        epoch : str
            Reference epoch.

        Returns
        -------
        np.ndarray
            Seconds (s), one per data line.
        """
        return np.array([seconds_between(epoch, e) for e in self.epochs])

    @property
    def r_km(self) -> np.ndarray:
        """Positions (km), (N, 3)."""
        return self.states[:, 0:3]

    @property
    def v_km_s(self) -> np.ndarray:
        """Velocities (km/s), (N, 3)."""
        return self.states[:, 3:6]


@dataclass
class OemFile:
    """A parsed OEM: header keywords and its segments."""

    header: dict[str, str]
    segments: list[OemSegment]


_META_REQUIRED = (
    "OBJECT_NAME",
    "OBJECT_ID",
    "CENTER_NAME",
    "REF_FRAME",
    "TIME_SYSTEM",
    "START_TIME",
    "STOP_TIME",
)


#: tolerance of the data's coverage of START_TIME..STOP_TIME [s]
COVERAGE_TOL_S = 1e-3


def _check_segment(k: int, seg: OemSegment) -> None:
    """What a segment promises: data lines, finite states, increasing epochs inside and
    covering START_TIME..STOP_TIME (a truncated file ends before its STOP_TIME)."""
    where = f"OEM segment {k}"
    if not seg.epochs:
        raise InputError(f"{where} has no data lines")
    if not np.all(np.isfinite(seg.states)):
        raise InputError(f"{where} holds non-finite states (NaN or inf)")
    start, stop = seg.metadata["START_TIME"], seg.metadata["STOP_TIME"]
    t = seg.seconds_since(start)
    if len(t) > 1 and np.any(np.diff(t) <= 0):
        raise InputError(f"{where}: the epochs do not increase")
    span = seconds_between(start, stop)
    if t[0] > COVERAGE_TOL_S or t[0] < -COVERAGE_TOL_S:
        raise InputError(f"{where}: the first epoch {seg.epochs[0]} is not START_TIME {start}")
    if t[-1] < span - COVERAGE_TOL_S:
        raise InputError(
            f"{where} is truncated: its last epoch {seg.epochs[-1]} is {span - t[-1]:.6g} s before "
            f"STOP_TIME {stop}"
        )
    if t[-1] > span + COVERAGE_TOL_S:
        raise InputError(f"{where}: its last epoch {seg.epochs[-1]} is after STOP_TIME {stop}")


def parse_oem(lines: Iterable[str], first_state: bool = False) -> OemFile:
    """Parse OEM KVN text (covariance blocks are skipped).

    Every segment is checked: data lines present, finite states, increasing epochs covering
    START_TIME..STOP_TIME. Numbers follow the KVN grammar
    (:func:`tetherdyn.io.ccsds_kvn.kvn_number`) and a keyword appears once per block.

    Parameters
    ----------
    lines : Iterable[str]
        The text, line by line.
    first_state : bool
        Stop after the first data line of the first segment (a start state: the rest of the
        file is neither read nor checked).

    Returns
    -------
    OemFile
        Header keywords and segments (states in km, km/s[, km/s^2]).

    Raises
    ------
    InputError
        A malformed line or block, missing metadata, or a segment that breaks the checks.
    """
    header: dict[str, str] = {}
    segments: list[OemSegment] = []
    mode = "header"
    meta: dict[str, str] = {}
    rows: list[list[float]] = []

    def close() -> None:
        if segments:
            segments[-1].states = np.array(rows, dtype=float).reshape(len(rows), -1 if rows else 6)

    for n, raw in enumerate(lines, 1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("COMMENT"):
            if segments and mode == "data":
                segments[-1].comments.append(line[7:].strip())
            continue
        if line == "META_START":
            if mode == "meta":
                raise InputError(f"OEM line {n}: META_START inside a metadata block")
            close()
            mode, meta, rows = "meta", {}, []
            continue
        if line == "META_STOP":
            missing = [k for k in _META_REQUIRED if k not in meta]
            if missing:
                raise InputError(f"OEM line {n}: metadata lacks {', '.join(missing)}")
            _parse_epoch(meta["START_TIME"]), _parse_epoch(meta["STOP_TIME"])
            segments.append(OemSegment(meta, [], np.empty((0, 6))))
            mode = "data"
            continue
        if line == "COVARIANCE_START":
            mode = "cov"
            continue
        if line == "COVARIANCE_STOP":
            mode = "data"
            continue
        if mode == "cov":
            continue
        if mode in ("header", "meta"):
            key, eq, val = line.partition("=")
            if not eq:
                raise InputError(f"OEM line {n}: expected KEY = VALUE, got {line!r}")
            block = header if mode == "header" else meta
            put_keyword(block, key.strip(), val.strip(), f"OEM line {n}")
            continue
        parts = line.split()
        if len(parts) not in (7, 10):
            raise InputError(
                f"OEM line {n}: a data line has an epoch and 6 or 9 numbers, got {line[:80]!r}"
            )
        if rows and len(rows[0]) != len(parts) - 1:
            raise InputError(f"OEM line {n}: data lines mix 6 and 9 values")
        if mode != "data":
            raise InputError(f"OEM line {n}: a data line outside a segment: {line[:80]!r}")
        _parse_epoch(parts[0])
        rows.append([kvn_number(x, f"OEM line {n}") for x in parts[1:]])
        segments[-1].epochs.append(parts[0])
        if first_state:
            break
    close()
    if first_state and segments and segments[0].epochs:
        if "CCSDS_OEM_VERS" not in header:
            raise InputError("not an OEM: no CCSDS_OEM_VERS in the header")
        return OemFile(header, segments[:1])
    if "CCSDS_OEM_VERS" not in header:
        raise InputError("not an OEM: no CCSDS_OEM_VERS in the header")
    if mode == "meta":
        raise InputError("OEM ends inside a metadata block (no META_STOP)")
    if not segments:
        raise InputError("OEM has no segments")
    for k, seg in enumerate(segments, 1):
        _check_segment(k, seg)
    return OemFile(header, segments)


def read_oem(path, first_state: bool = False) -> OemFile:
    """Read an OEM KVN file (see :func:`parse_oem`).

    Parameters
    ----------
    path : str or os.PathLike
        The file (a regular file of at most 100 MiB, UTF-8:
        :func:`tetherdyn.core.input_files.read_input_text`).
    first_state : bool
        Only the first state of the first segment (:func:`parse_oem`).

    Returns
    -------
    OemFile
        The parsed file.

    Raises
    ------
    InputError
        Unreadable, not a regular file, too large, not UTF-8 text, or malformed (prefixed with
        the path).
    """
    what = f"OEM {path}"
    try:  # streamed: a start stops reading at its first state
        return parse_oem(read_kvn_lines(path, what), first_state=first_state)
    except InputError as exc:
        msg = str(exc)
        raise InputError(msg if what in msg else f"{path}: {msg}") from None
