"""CCSDS Attitude Ephemeris Message (AEM 1.0, KVN) of the tether's rod and spin axis.

:func:`write_aem` writes, for every sample of a full-model tether trajectory, the quaternion
of the **tether body frame** relative to the inertial frame of the OEM export (ICRF axes
centred on the primary by default; ``frame="native"`` for the mean-equator frame):

* ``x_B = u``, the rod direction from m1 to m2 (unit);
* ``z_B = h``, the unit spin axis (``h = u x w / |u x w|``, the normal of the rotation plane);
* ``y_B = z_B x x_B``, completing a right-handed triad (the direction of the rod's velocity
  ``w`` for a pure spin).

Convention (CCSDS 504.0-B-1): ``REF_FRAME_A`` = the inertial frame, ``REF_FRAME_B = SC_BODY_1``
(the body frame above), ``ATTITUDE_DIR = A2B``, ``ATTITUDE_TYPE = QUATERNION``,
``QUATERNION_TYPE = LAST``: each data line is ``EPOCH Q1 Q2 Q3 QC`` with QC the scalar part,
``q = (e sin(theta/2), cos(theta/2))``, and the direction cosine matrix of q is the matrix
``C`` whose rows are ``x_B, y_B, z_B`` in frame A (``v_B = C v_A``). Orekit's
``Attitude.getRotation().applyTo(u_A)`` then gives ``(1, 0, 0)``. Consecutive quaternions are
kept in one hemisphere (``q_k . q_(k-1) >= 0``) for interpolation. The spin axis direction
(phi1, phi2) and the spin phase phi3 are both in it: ``h`` is the third row of ``C``, and
the rod's angle in its plane is the rotation about ``z_B``.

Interpolation between samples only makes sense with an output step well below the spin
period (the message carries quaternions, no rates). The conversion DCM -> quaternion is
:class:`scipy.spatial.transform.Rotation`. Numbers are written with ``repr`` (round trip exact).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..core.epochs import epoch_plus, parse_epoch, seconds_between
from ..core.errors import InputError
from ..core.frames import export_rotation
from .atomic import atomic_write
from .ccsds_kvn import check_values, comment_lines, header_lines, kv

if TYPE_CHECKING:
    from ..models.trajectory import Trajectory

__all__ = [
    "body_frame_dcm",
    "dcm_to_quaternion",
    "quaternion_to_dcm",
    "format_aem",
    "write_aem",
    "read_aem",
    "AemSegment",
]


def body_frame_dcm(u, h) -> np.ndarray:
    """Direction cosine matrices of the tether body frame: rows x_B, y_B, z_B.

    Parameters
    ----------
    u : numpy.ndarray
        Rod direction m1 -> m2 (any length; normalised), shape (N, 3).
    h : numpy.ndarray
        Spin axis (made orthogonal to u, normalised), shape (N, 3).

    Returns
    -------
    np.ndarray
        C (-), shape (N, 3, 3), with ``v_B = C @ v_A``: ``C[k, 0] = u_k``, ``C[k, 2] = h_k``,
        ``C[k, 1] = h_k x u_k``.
    """
    u = np.asarray(u, dtype=float)
    h = np.asarray(h, dtype=float)
    x = u / np.linalg.norm(u, axis=-1, keepdims=True)
    z = h - np.sum(h * x, axis=-1, keepdims=True) * x
    z = z / np.linalg.norm(z, axis=-1, keepdims=True)
    y = np.cross(z, x)
    return np.stack([x, y, z], axis=-2)


def dcm_to_quaternion(C) -> np.ndarray:
    """CCSDS A2B quaternions (q1, q2, q3, qc; scalar last) of direction cosine matrices ``C``.

    The passive DCM of ``q`` is the transpose of the active rotation matrix of ``q``, so
    ``q = scipy quaternion of C^T``; the signs are made continuous along the sequence.

    Parameters
    ----------
    C : numpy.ndarray
        DCMs (-), shape (3, 3) or (N, 3, 3).

    Returns
    -------
    np.ndarray
        Unit quaternions (-), shape (N, 4).

    References
    ----------
    Shuster 1993, "A survey of attitude representations", J. Astronaut. Sci. 41, 439-517.
    """
    from scipy.spatial.transform import Rotation

    C = np.asarray(C, dtype=float)
    q = Rotation.from_matrix(np.swapaxes(C, -1, -2)).as_quat()
    q = np.atleast_2d(q)
    for k in range(1, len(q)):
        if np.dot(q[k], q[k - 1]) < 0:
            q[k] = -q[k]
    return q


def quaternion_to_dcm(q) -> np.ndarray:
    """Direction cosine matrices ``C`` (``v_B = C v_A``) of CCSDS quaternions (q1, q2, q3, qc).

    C = (qc^2 - |e|^2) I + 2 e e^T - 2 qc [e x], written out.

    Parameters
    ----------
    q : numpy.ndarray
        Quaternions (-), scalar last, shape (4,) or (N, 4) (normalised here).

    Returns
    -------
    np.ndarray
        C (-), shape (N, 3, 3).

    References
    ----------
    Shuster 1993, J. Astronaut. Sci. 41, 439-517, eq. 159.
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    e, c = q[:, :3], q[:, 3]
    C = (c**2 - np.sum(e * e, axis=1))[:, None, None] * np.eye(3) + 2 * e[:, :, None] * e[
        :, None, :
    ]
    cross = np.zeros_like(C)
    cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = -e[:, 2], e[:, 1], -e[:, 0]
    cross[:, 1, 0], cross[:, 2, 0], cross[:, 2, 1] = e[:, 2], -e[:, 1], e[:, 0]
    return C - 2 * c[:, None, None] * cross


def format_aem(
    traj: Trajectory,
    epoch: str | None = None,
    object_name: str | None = None,
    object_id: str | None = None,
    *,
    time_system: str = "TDB",
    frame: str = "ICRF",
    rotation=None,
    originator: str = "TETHERDYN",
    creation_date: str | None = None,
    interpolation_degree: int = 7,
) -> str:
    """AEM 1.0 KVN text of ``traj``'s body-frame attitude (pure; :func:`write_aem` writes it).

    Parameters
    ----------
    traj : Trajectory
        A full-model tether trajectory (it has the rod direction ``u`` and spin axis ``h``).
    epoch : str | None
        Calendar epoch of t = 0 in ``time_system``; None: the trajectory's (TDB).
    object_name : str | None
        AEM ``OBJECT_NAME``; None: "TETHERDYN TETHER".
    object_id : str | None
        AEM ``OBJECT_ID``; None: "TETHERDYN-1".
    time_system : str
        "TDB" (default), "UTC", "TT" or "TAI".
    frame : str
        "ICRF" (default) or "native", as for :func:`tetherdyn.io.oem.write_oem`.
    rotation : numpy.ndarray or None
        Rotation (-), 3x3, from body mean-equator axes to ICRF axes, as for
        :func:`tetherdyn.io.oem.write_oem`.
    originator : str
        AEM ``ORIGINATOR``.
    creation_date : str | None
        AEM ``CREATION_DATE``; None: now (UTC).
    interpolation_degree : int
        Advertised Lagrange degree (capped by the number of samples).

    Returns
    -------
    str
        The AEM text: quaternions of :func:`body_frame_dcm` at every sample.

    Raises
    ------
    InputError
        A trajectory without rod state (averaged model, point mass), an empty or non-finite
        one, a bad epoch, frame or rotation, or a name, originator or creation date that is not
        one line without '=' (:func:`tetherdyn.io.ccsds_kvn.check_values`).
    """
    from .oem import frame_comment, header_epoch

    if traj.u is None or traj.h is None:
        raise InputError(
            "an AEM needs the rod direction and spin axis: a full-model tether trajectory"
        )
    epoch, time_system = header_epoch(traj, epoch, None, time_system)
    t = np.asarray(traj.t_s, dtype=float)
    keep = np.concatenate([[True], np.diff(t) > 0])
    t, u, h = t[keep], np.asarray(traj.u)[keep], np.asarray(traj.h)[keep]
    if len(t) == 0 or not (np.all(np.isfinite(u)) and np.all(np.isfinite(h))):
        raise InputError("cannot write an AEM of an empty or non-finite trajectory")
    R, ref_frame = export_rotation(traj.system.primary.name, frame, rotation)
    q = dcm_to_quaternion(body_frame_dcm(u @ R.T, h @ R.T))
    object_name = "TETHERDYN TETHER" if object_name is None else object_name
    object_id = "TETHERDYN-1" if object_id is None else object_id
    check_values(object_name=object_name, object_id=object_id)
    body = traj.system.primary.name.upper()
    tags = [epoch_plus(epoch, x) for x in t]
    note = (
        f"Attitude of the tether body frame SC_BODY_1: x = rod direction m1->m2, z = spin axis\n"
        f"(normal of the rotation plane), y = z x x. Quaternion A2B from {ref_frame} to\n"
        "SC_BODY_1,"
        f"scalar last; its direction cosine matrix has rows x, y, z in {ref_frame}.\n"
        + frame_comment(traj, frame, R)
        + f"\nt = 0 of the propagation is {epoch} {time_system}; tetherdyn {traj.model} model, "
        f"{traj.tether.length_km} km tether."
    )
    lines = [
        *header_lines("CCSDS_AEM_VERS", "1.0", originator, creation_date),
        "META_START",
        kv("OBJECT_NAME", object_name),
        kv("OBJECT_ID", object_id),
        kv("CENTER_NAME", body),
        kv("REF_FRAME_A", ref_frame),
        kv("REF_FRAME_B", "SC_BODY_1"),
        kv("ATTITUDE_DIR", "A2B"),
        kv("TIME_SYSTEM", time_system),
        kv("START_TIME", tags[0]),
        kv("STOP_TIME", tags[-1]),
        kv("ATTITUDE_TYPE", "QUATERNION"),
        kv("QUATERNION_TYPE", "LAST"),
    ]
    if len(t) >= 2:
        lines += [
            kv("INTERPOLATION_METHOD", "LAGRANGE"),
            kv("INTERPOLATION_DEGREE", int(min(interpolation_degree, len(t) - 1))),
        ]
    lines += [
        "META_STOP",
        "",
        "DATA_START",
        *comment_lines(note),
    ]
    for tag, qq in zip(tags, q):
        lines.append(" ".join([tag, *(repr(float(c)) for c in qq)]))
    lines.append("DATA_STOP")
    return "\n".join(lines) + "\n"


def write_aem(
    traj: Trajectory,
    path,
    epoch: str | None = None,
    object_name: str | None = None,
    object_id: str | None = None,
    *,
    time_system: str = "TDB",
    frame: str = "ICRF",
    rotation=None,
    originator: str = "TETHERDYN",
    creation_date: str | None = None,
    interpolation_degree: int = 7,
) -> None:
    """Write the tether's attitude as a CCSDS AEM 1.0 (KVN) file, atomically.

    Parameters
    ----------
    traj : Trajectory
        A full-model tether trajectory (it has the rod direction ``u`` and spin axis ``h``).
    path : str or os.PathLike
        Output file.
    epoch : str | None
        Calendar epoch of t = 0 in ``time_system``; None: the trajectory's (TDB).
    object_name : str | None
        AEM ``OBJECT_NAME``; None: "TETHERDYN TETHER".
    object_id : str | None
        AEM ``OBJECT_ID``; None: "TETHERDYN-1".
    time_system : str
        "TDB" (default), "UTC", "TT" or "TAI".
    frame : str
        "ICRF" (default) or "native", as for :func:`tetherdyn.io.oem.write_oem`.
    rotation : numpy.ndarray or None
        Rotation (-), 3x3, from body mean-equator axes to ICRF axes, as for
        :func:`tetherdyn.io.oem.write_oem`.
    originator : str
        AEM ``ORIGINATOR``.
    creation_date : str | None
        AEM ``CREATION_DATE``; None: now (UTC).
    interpolation_degree : int
        Advertised Lagrange degree (capped by the number of samples).

    Raises
    ------
    InputError
        A trajectory without rod state (averaged model, point mass), bad epoch, frame or rotation.

    References
    ----------
    CCSDS 504.0-B-1, Attitude Data Messages (2008): the AEM, KVN form.
    """
    text = format_aem(
        traj,
        epoch,
        object_name,
        object_id,
        time_system=time_system,
        frame=frame,
        rotation=rotation,
        originator=originator,
        creation_date=creation_date,
        interpolation_degree=interpolation_degree,
    )
    atomic_write(path, lambda fh: fh.write(text))


@dataclass
class AemSegment:
    """One AEM segment: metadata, time tags and (N, 4) quaternions (q1, q2, q3, qc)."""

    metadata: dict[str, str]
    epochs: list[str] = field(default_factory=list)
    quaternions: np.ndarray = field(default_factory=lambda: np.empty((0, 4)))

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


def read_aem(path) -> list[AemSegment]:
    """Read the quaternion segments of an AEM KVN file (``ATTITUDE_TYPE = QUATERNION``).

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    list[AemSegment]
        The segments (metadata, epochs, quaternions).

    Raises
    ------
    InputError
        Unreadable file (not a regular file, over 100 MiB, not UTF-8), not an AEM, blocks out of
        order or unclosed, a keyword given twice in a block, or data lines that are not an
        epoch and 4 KVN numbers.
    """
    from .ccsds_kvn import kvn_number, put_keyword, read_kvn_lines

    lines = list(read_kvn_lines(path, f"AEM {path}"))  # a regular file, bounded, strict UTF-8
    if not lines or not lines[0].startswith("CCSDS_AEM_VERS"):
        raise InputError(f"{path} is not an AEM: no CCSDS_AEM_VERS on the first line")
    segs: list[AemSegment] = []
    header: dict[str, str] = {}
    mode, rows = "header", []
    #: which block markers may follow which state (the AEM's block structure, CCSDS 504.0-B)
    allowed = {
        "META_START": ("header", "between"),
        "META_STOP": ("meta",),
        "DATA_START": ("after meta",),
        "DATA_STOP": ("data",),
    }
    for n, raw in enumerate(lines, 1):
        line = raw.strip()
        if not line or line.startswith("COMMENT"):
            continue
        if line in allowed:
            if mode not in allowed[line]:
                raise InputError(f"AEM line {n}: {line} out of place (after the {mode} part)")
            if line == "META_START":
                segs.append(AemSegment({}))
                mode = "meta"
            elif line == "META_STOP":
                mode = "after meta"
            elif line == "DATA_START":
                mode, rows = "data", []
            else:
                if not rows:
                    raise InputError(f"AEM line {n}: a data block without data lines")
                segs[-1].quaternions = np.array(rows, dtype=float).reshape(-1, 4)
                mode = "between"
        elif mode in ("header", "meta"):
            key, eq, val = line.partition("=")
            if not eq:
                raise InputError(f"AEM line {n}: expected KEY = VALUE, got {line[:80]!r}")
            block = header if mode == "header" else segs[-1].metadata
            put_keyword(block, key.strip(), val.strip(), f"AEM line {n}")
        elif mode == "data":
            parts = line.split()
            if len(parts) != 5:
                raise InputError(f"AEM line {n}: expected an epoch and 4 quaternion components")
            parse_epoch(parts[0])
            segs[-1].epochs.append(parts[0])
            rows.append([kvn_number(x, f"AEM line {n}") for x in parts[1:]])
        else:
            raise InputError(f"AEM line {n}: {line[:80]!r} outside a metadata or data block")
    if mode != "between":
        raise InputError(f"AEM {path} ends inside a block (after its {mode} part)")
    return segs
