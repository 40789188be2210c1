"""Initial states from a Cartesian vector, a CCSDS OPM or the first state of a CCSDS OEM.

Scenario ``[orbit]`` kinds (docs/interchange.md, "Inputs"):

* ``kind = "cartesian"``: ``r_km = [x, y, z]``, ``v_km_s = [vx, vy, vz]``, ``frame = "icrf"``
  (default; ICRF axes centred on the primary, the frame of our OEM/SPK exports) or ``"native"``
  (the primary's mean-equator inertial frame we integrate in), optional ``epoch`` (TDB).
* ``kind = "opm"`` / ``kind = "oem"`` with ``file = "state.opm"`` (relative to the scenario's
  folder): the OPM's state vector, or the first state of the OEM's first segment, with its
  ``EPOCH``. The file must be centred on the primary (``CENTER_NAME``), in ``ICRF`` or our
  ``<BODY>_MEAN_EQUATOR_INERTIAL`` frame; an epoch on ``TIME_SYSTEM`` ``UTC``, ``TAI`` or ``TT`` is
  converted to ``TDB``, the model's scale (:func:`tetherdyn.core.epochs.to_tdb`, ERFA's leap
  seconds), other time systems are refused.

States in ICRF are rotated into the integration frame with the transpose of the export rotation
(:func:`tetherdyn.core.frames.to_integration_frame`); the file's epoch becomes the epoch of t = 0.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from ..core.elements import cartesian_to_kepler, validate_elements
from ..core.epochs import format_epoch, parse_epoch
from ..core.errors import InputError
from ..core.frames import native_frame_name, to_integration_frame

__all__ = [
    "StateSpec",
    "read_opm_state",
    "read_oem_first_state",
    "read_state_file",
    "cartesian_initial_state",
    "FRAMES",
]

#: ``frame`` values of a Cartesian ``[orbit]``
FRAMES = ("icrf", "native")


#: the 21 keywords of an OPM's covariance block, row by row of the lower triangle (CCSDS
#: 502.0-B-2 table 3-3: km**2, km**2/s, km**2/s**2)
OPM_COVARIANCE_KEYS = tuple(
    f"C{a}_{b}"
    for i, a in enumerate(("X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT"))
    for b in ("X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT")[: i + 1]
)


@dataclass(frozen=True)
class StateSpec:
    """A Cartesian state as given: position [km], velocity [km/s], its frame and epoch (TDB),
    and the covariance of an OPM start (6x6 rows, km and km/s, in ``covariance_frame``:
    ``"icrf"``, ``"native"`` or ``"rtn"``), if it has one."""

    r_km: tuple[float, float, float]
    v_km_s: tuple[float, float, float]
    frame: str = "icrf"
    epoch: str | None = None
    covariance: tuple[tuple[float, ...], ...] | None = None
    covariance_frame: str | None = None

    def covariance_in_integration_frame(self, body: str) -> tuple[np.ndarray, str] | None:
        """The start's covariance with ICRF axes turned into the integration frame's.

        Parameters
        ----------
        body : str
            Primary name.

        Returns
        -------
        tuple[numpy.ndarray, str] or None
            (P, ``"inertial"`` or ``"rtn"``): P = B P_icrf B^T with B = diag(R^T, R^T), R
            the mean-equator -> ICRF rotation; an RTN or native covariance as given. None
            without a covariance.
        """
        if self.covariance is None:
            return None
        P = np.array(self.covariance, dtype=float)
        if self.covariance_frame == "rtn":
            return P, "rtn"
        if self.covariance_frame == "icrf":
            from ..core.frames import mean_equator_to_icrf

            R = mean_equator_to_icrf(body)
            B = np.zeros((6, 6))
            B[:3, :3] = B[3:, 3:] = R.T
            P = B @ P @ B.T
        return P, "inertial"

    def in_integration_frame(self, body: str) -> tuple[np.ndarray, np.ndarray]:
        """The state in the primary's mean-equator inertial frame.

        Parameters
        ----------
        body : str
            Primary name (``"moon"``, ...).

        Returns
        -------
        r : np.ndarray
            Position (km), shape (3,).
        v : np.ndarray
            Velocity (km/s), shape (3,).
        """
        name = "ICRF" if self.frame == "icrf" else native_frame_name(body)
        return to_integration_frame(body, name, self.r_km, self.v_km_s)


def normal_epoch(epoch: str) -> str:
    """``YYYY-MM-DDThh:mm:ss.fff...`` form of a CCSDS/ISO epoch (day-of-year accepted).

    Parameters
    ----------
    epoch : str
        The epoch (TDB), as :func:`tetherdyn.core.epochs.parse_epoch` reads it.

    Returns
    -------
    str
        The calendar form, exact.
    """
    day, sod = parse_epoch(epoch)
    return format_epoch(day, sod)


def _frame_key(ref_frame: str, body: str, where: str) -> str:
    f = ref_frame.strip().upper()
    if f == "ICRF":
        return "icrf"
    if f == native_frame_name(body):
        return "native"
    raise InputError(
        f"{where}: REF_FRAME {ref_frame!r} is not supported: give ICRF (centred on {body}) "
        f"or {native_frame_name(body)}"
    )


def _check_meta(meta: dict, body: str, where: str) -> tuple[str, str]:
    """(frame key, time system) of a state file's metadata: our primary, a known frame and a
    time system :func:`tetherdyn.core.epochs.to_tdb` converts."""
    from ..core.epochs import TIME_SCALES

    center = meta.get("CENTER_NAME", "").strip().upper()
    if center != body.upper():
        raise InputError(
            f"{where}: CENTER_NAME {center or '(none)'} is not the primary {body.upper()}"
        )
    ts = meta.get("TIME_SYSTEM", "").strip().upper()
    if ts not in TIME_SCALES:
        raise InputError(
            f"{where}: TIME_SYSTEM {ts or '(none)'} cannot be converted to TDB, the model's "
            f"time scale (give one of {', '.join(TIME_SCALES)})"
        )
    return _frame_key(meta.get("REF_FRAME", ""), body, where), ts


def _tdb(epoch: str, scale: str, where: str) -> str:
    from ..core.epochs import to_tdb

    try:  # a CCSDS epoch may end in the time-code terminator Z: the scale is TIME_SYSTEM's
        return normal_epoch(to_tdb(epoch.strip().removesuffix("Z"), scale))
    except InputError as exc:
        raise InputError(f"{where}: EPOCH {epoch!r}: {exc}") from None


def _number(text: str, key: str, where: str) -> float:
    from .ccsds_kvn import kvn_number

    value = text.split("[")[0].strip()  # "1234.5 [km]": units in brackets are optional in KVN
    x = kvn_number(value, f"{where}: {key}")
    unit = text.partition("[")[2].rstrip("]").strip().lower()
    want = "km" if key in ("X", "Y", "Z") else "km/s"
    if unit and unit != want:
        raise InputError(f"{where}: {key} must be in [{want}], got [{unit}]")
    return x


def read_opm_state(path, body: str) -> StateSpec:
    """State vector of a CCSDS OPM (KVN, versions 1.0-3.0) centred on ``body``.

    Reads ``CENTER_NAME``, ``REF_FRAME``, ``TIME_SYSTEM``, ``EPOCH`` and ``X .. Z_DOT``; other
    blocks (Keplerian elements, spacecraft parameters, covariance, manoeuvres) are ignored.

    Parameters
    ----------
    path : str or os.PathLike
        The OPM file.
    body : str
        The primary the state must be centred on.

    Returns
    -------
    StateSpec
        r (km), v (km/s), frame key and epoch (converted to TDB).

    Raises
    ------
    InputError
        Unreadable file (not a regular file, over 100 MiB, not UTF-8), not an OPM, a missing or
        repeated key, another centre, frame or time system, a number outside the KVN grammar
        (underscores, ``inf``, ``nan``) or in other units than km and km/s.
    """
    from .ccsds_kvn import put_keyword, read_kvn_lines

    where = f"OPM {path}"
    lines = read_kvn_lines(path, where)  # a regular file, bounded, strict UTF-8
    kv: dict[str, str] = {}
    for n, raw in enumerate(lines, 1):
        line = raw.strip()
        if not line or line.startswith("COMMENT") or "=" not in line:
            continue
        key, _, val = line.partition("=")
        key = key.strip().upper()
        if key.startswith("MAN_"):  # manoeuvre blocks repeat their keywords; not read here
            continue
        put_keyword(kv, key, val.strip(), f"{where} line {n}")
    if "CCSDS_OPM_VERS" not in kv:
        raise InputError(f"{where} is not an OPM: no CCSDS_OPM_VERS")
    missing = [k for k in ("EPOCH", "X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT") if k not in kv]
    if missing:
        raise InputError(f"{where} lacks {', '.join(missing)}")
    frame, scale = _check_meta(kv, body, where)
    r = tuple(_number(kv[k], k, where) for k in ("X", "Y", "Z"))
    v = tuple(_number(kv[k], k, where) for k in ("X_DOT", "Y_DOT", "Z_DOT"))
    cov, cov_frame = _opm_covariance(kv, frame, body, where)
    return StateSpec(r, v, frame, _tdb(kv["EPOCH"], scale, where), cov, cov_frame)


def _opm_covariance(kv: dict, frame: str, body: str, where: str):
    """(6x6 rows, frame key) of an OPM's covariance block, or (None, None) without one."""
    given = [k for k in OPM_COVARIANCE_KEYS if k in kv]
    if not given:
        if "COV_REF_FRAME" in kv:
            raise InputError(f"{where}: COV_REF_FRAME without a covariance (CX_X ... CZ_DOT_Z_DOT)")
        return None, None
    missing = [k for k in OPM_COVARIANCE_KEYS if k not in kv]
    if missing:
        raise InputError(
            f"{where}: the covariance block needs all 21 of CX_X .. CZ_DOT_Z_DOT, "
            f"missing {', '.join(missing[:3])}{' ...' if len(missing) > 3 else ''}"
        )
    cov_frame = frame
    if "COV_REF_FRAME" in kv:
        f = kv["COV_REF_FRAME"].strip().upper()
        cov_frame = "rtn" if f in ("RTN", "RSW") else _frame_key(f, body, f"{where}: COV_REF_FRAME")
    P = np.zeros((6, 6))
    k = 0
    for i in range(6):
        for j in range(i + 1):
            key = OPM_COVARIANCE_KEYS[k]
            text = kv[key]
            unit = text.partition("[")[2].rstrip("]").strip().lower().replace(" ", "")
            want = ("km**2", "km**2/s", "km**2/s**2")[(i >= 3) + (j >= 3)]
            if unit and unit != want:
                raise InputError(f"{where}: {key} must be in [{want}], got [{unit}]")
            value = text.split("[")[0].strip()
            try:
                x = float(value)
            except ValueError:
                raise InputError(f"{where}: {key} must be a number, got {text!r}") from None
            P[i, j] = P[j, i] = x
            k += 1
    from ..core.covariance import check_covariance

    P = check_covariance(P, f"{where}: the covariance")
    return tuple(tuple(float(x) for x in row) for row in P), cov_frame


def read_oem_first_state(path, body: str) -> StateSpec:
    """First state of the first segment of a CCSDS OEM (KVN) centred on ``body``.

    Parameters
    ----------
    path : str or os.PathLike
        The OEM file.
    body : str
        The primary the state must be centred on.

    Returns
    -------
    StateSpec
        r (km), v (km/s), frame key and epoch (TDB).

    Raises
    ------
    InputError
        Unreadable file, no data line, another centre, frame or time system.
    """
    from .oem import read_oem

    f = read_oem(path, first_state=True)  # stops at the first state: a long file costs nothing
    if not f.segments or len(f.segments[0].epochs) == 0:
        raise InputError(f"OEM {path} has no state")
    seg = f.segments[0]
    frame, scale = _check_meta(seg.metadata, body, f"OEM {path}")
    x = seg.states[0]
    return StateSpec(
        tuple(float(c) for c in x[:3]),
        tuple(float(c) for c in x[3:6]),
        frame,
        _tdb(seg.epochs[0], scale, f"OEM {path}"),
    )


def read_state_file(kind: str, file: str, body: str, base_dir=None) -> StateSpec:
    """:func:`read_opm_state` or :func:`read_oem_first_state` of ``file``.

    Parameters
    ----------
    kind : str
        ``"opm"`` or ``"oem"``.
    file : str
        The file, relative to ``base_dir`` unless absolute.
    body : str
        The primary the state must be centred on.
    base_dir : str or None
        Folder of the scenario that names the file; None: the current folder.

    Returns
    -------
    StateSpec
        The state as given.
    """
    path = file if base_dir is None or os.path.isabs(file) else os.path.join(base_dir, file)
    return read_opm_state(path, body) if kind == "opm" else read_oem_first_state(path, body)


def cartesian_initial_state(
    system,
    r_km,
    v_km_s,
    tether=None,
    phi1_rad: float = 0.0,
    phi2_rad: float = 0.0,
    phi3_rad: float = 0.0,
):
    """:class:`~tetherdyn.core.state.InitialState` from a CoM state in the integration frame.

    The same checks as :func:`tetherdyn.core.state.initial_state` on the state's osculating
    elements (elliptic, periapsis above the surface, the tether's ends too); the state itself is
    used as given, bit for bit.

    Parameters
    ----------
    system : System
        Primary (mu, radius).
    r_km : np.ndarray
        Position (km), 3 components.
    v_km_s : np.ndarray
        Velocity (km/s), 3 components.
    tether : Tether or None
        The tether; None: a point mass.
    phi1_rad : float
        First Tait-Bryan angle of the rotation plane (rad).
    phi2_rad : float
        Second Tait-Bryan angle (rad).
    phi3_rad : float
        Spin phase (rad).

    Returns
    -------
    InitialState
        The state, with u and w (1/s) for a tether.

    Raises
    ------
    InputError
        Non-finite, hyperbolic or sub-surface states, or a tether that may reach below the
        surface at periapsis.
    """
    from ..core.attitude import rod_state
    from ..core.state import InitialState

    r, v = np.asarray(r_km, dtype=float), np.asarray(v_km_s, dtype=float)
    if (
        r.shape != (3,)
        or v.shape != (3,)
        or not (np.all(np.isfinite(r)) and np.all(np.isfinite(v)))
    ):
        raise InputError("a Cartesian state needs finite r_km and v_km_s of 3 components each")
    mu = system.primary.mu_km3_s2
    if 0.5 * v @ v - mu / np.linalg.norm(r) >= 0:
        raise InputError("the Cartesian state is not on an elliptic orbit (energy >= 0)")
    a, e, i, *_ = (float(x) for x in cartesian_to_kepler(r, v, mu))
    validate_elements(a, e, i, system.primary.radius_km)
    if tether is None:
        return InitialState(r, v)
    reach = max(abs(s) for s in tether.end_offsets_km)
    if a * (1 - e) - reach <= system.primary.radius_km:
        raise InputError(
            f"the tether (ends up to {reach:.3f} km from the CoM) may reach below the surface "
            f"at periapsis (a(1-e) = {a * (1 - e):.3f} km, R = {system.primary.radius_km} km)"
        )
    u, w = rod_state(phi1_rad, phi2_rad, phi3_rad, tether.spin_rate_rad_s)
    return InitialState(r, v, u, w)
