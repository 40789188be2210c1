"""SPICE SPK export of the centre-of-mass states, through spiceypy (type 13 Hermite segments).

:func:`write_spk` writes one SPK segment of type 13 (Hermite interpolation on unequally spaced
states: position and velocity at each sample) with

* **object** ``NAIF_ID_DEFAULT = -10001`` (negative: a spacecraft-like object; pick your own with
  ``naif_id``; tetherdyn registers no name, so query it by number, e.g.
  ``spkgeo(-10001, et, "J2000", 301)``),
* **centre** the primary's NAIF id (:data:`NAIF_IDS`: Moon 301, Europa 502, Ganymede 503,
  Enceladus 602, Titan 606),
* **frame** ``J2000``: the states rotated to ICRF axes as in the OEM export
  (:func:`tetherdyn.core.frames.export_rotation`). SPICE's J2000 is the frame of the JPL planetary
  ephemerides, which are ICRF-aligned (the ~20 mas frame bias between the dynamical J2000 and
  ICRF is not applied by SPICE either),
* **time** ET = seconds of TDB past J2000 (2000-01-01T12:00:00 TDB):
  ``epoch - J2000`` exactly, plus ``t_s`` in double precision; no leap-second kernel is needed.

At the samples SPICE returns our states (the Hermite polynomial passes through them); between
samples the interpolation error of degree ``2 k - 1`` over ``k`` samples applies (default degree 7,
as the OEM's Hermite degree; measured in tests/io/test_interchange_export.py).

SPICE writes through the C library and does not report a failed write (a full disk leaves a
truncated kernel that claims its whole coverage). So the kernel is written to a temporary in the
target folder and read back before the rename (:func:`verify_spk`): its size against the size
its DAF file record promises, its coverage, and the first and last states through ``spkgeo``. A
kernel that fails is never renamed into place (:mod:`tetherdyn.io.atomic` then names the cause:
a full disk, the file-size limit, the quota).
"""

from __future__ import annotations

import os
import struct
from typing import TYPE_CHECKING

import numpy as np

from ..core.epochs import ephemeris_time_s
from ..core.errors import InputError
from ..core.frames import export_rotation
from .atomic import IncompleteWrite, atomic_write

if TYPE_CHECKING:
    from ..models.trajectory import Trajectory

__all__ = ["write_spk", "verify_spk", "NAIF_IDS", "NAIF_ID_DEFAULT"]

#: NAIF ids of the preset primaries (NAIF Integer ID codes)
NAIF_IDS = {"moon": 301, "europa": 502, "ganymede": 503, "enceladus": 602, "titan": 606}

#: default NAIF id of the tether's centre of mass
NAIF_ID_DEFAULT = -10001


def write_spk(
    traj: Trajectory,
    path,
    naif_id: int = NAIF_ID_DEFAULT,
    *,
    rotation=None,
    degree: int = 7,
    segment_id: str | None = None,
) -> None:
    """Write the CoM states of ``traj`` as a SPICE SPK file (one type 13 segment), atomically.

    Parameters
    ----------
    traj : Trajectory
        Any trajectory (full, averaged or point-mass model).
    path : str or os.PathLike
        Output ``.bsp`` file.
    naif_id : int
        NAIF id of the object.
    rotation : numpy.ndarray or None
        Rotation (-), 3x3, from the body mean-equator axes to ICRF axes; None: the preset body's
        IAU mean pole (:func:`tetherdyn.core.frames.mean_equator_to_icrf`).
    degree : int
        Hermite degree, odd, 1..15 (window of ``(degree + 1) / 2`` samples).
    segment_id : str | None
        SPK segment name (<= 40 characters); None: ``"TETHERDYN <model>"``.

    Raises
    ------
    InputError
        Unknown primary, fewer than 2 samples, non-finite states, bad degree or id.

    References
    ----------
    NAIF, SPK Required Reading (type 13: Hermite interpolation, unequal time steps).
    """
    import spiceypy as sp

    body = traj.system.primary.name.lower()
    if body not in NAIF_IDS:
        raise InputError(f"no NAIF id for {body!r}; known: {sorted(NAIF_IDS)}")
    if not isinstance(degree, int) or degree % 2 == 0 or not 1 <= degree <= 15:
        raise InputError(f"the SPK type 13 degree must be odd and in 1..15, got {degree!r}")
    if not isinstance(naif_id, int) or naif_id == NAIF_IDS[body]:
        raise InputError(f"naif_id must be an integer other than the centre's, got {naif_id!r}")
    t = np.asarray(traj.t_s, dtype=float)
    keep = np.concatenate([[True], np.diff(t) > 0])
    t, r, v = t[keep], np.asarray(traj.r_km)[keep], np.asarray(traj.v_km_s)[keep]
    if len(t) < 2:
        raise InputError("an SPK segment needs at least 2 samples")
    if not (np.all(np.isfinite(r)) and np.all(np.isfinite(v))):
        raise InputError("the trajectory holds non-finite states; an SPK cannot carry them")
    R, _ = export_rotation(body, "ICRF", rotation)
    states = np.hstack([r @ R.T, v @ R.T])
    et = np.asarray(ephemeris_time_s(traj.epoch, t), dtype=float)
    if np.any(np.diff(et) <= 0):
        raise InputError("sample times too close to be distinct in ephemeris time")
    degree = min(degree, 2 * len(t) - 1)
    segid = (segment_id or f"TETHERDYN {traj.model}")[:40]
    comments = [
        f"tetherdyn {traj.model} propagation of a "
        + ("point mass" if traj.tether is None else f"{traj.tether.length_km} km tether")
        + f" about {body}; termination {traj.termination}.",
        f"Object {naif_id} (centre of mass), centre {NAIF_IDS[body]} ({body}), "
        "frame J2000 (ICRF axes).",
        f"t = 0 is {traj.epoch} TDB = ET {float(et[0])!r} s; type 13 Hermite, degree {degree}.",
    ]

    def write(tmp: str) -> None:
        os.unlink(tmp)  # spkopn creates the file itself
        handle = sp.spkopn(tmp, "TETHERDYN", 1024)
        try:
            sp.dafac(handle, comments)
            sp.spkw13(
                handle,
                naif_id,
                NAIF_IDS[body],
                "J2000",
                float(et[0]),
                float(et[-1]),
                segid,
                degree,
                len(et),
                states,
                et,
            )
        finally:
            sp.spkcls(handle)
        verify_spk(tmp, naif_id, NAIF_IDS[body], et, states)

    atomic_write(path, write, text=False, pass_path=True)


#: DAF record length [bytes] (NAIF, DAF Required Reading)
_DAF_RECORD_BYTES = 1024


def _daf_promised_bytes(path: str) -> int | None:
    """Size [bytes] a DAF file's record says the file has (its FREE address), None if unreadable.

    The file record (record 1) holds, after the ID word, ND, NI and the internal name, the
    forward and backward summary record numbers and FREE, the first free double-precision
    address (1-based), in the byte order named by its LOCFMT (``LTL-IEEE`` or ``BIG-IEEE``).
    """
    with open(path, "rb") as fh:
        rec = fh.read(_DAF_RECORD_BYTES)
    if len(rec) < 96 or not rec.startswith(b"DAF/"):
        return None
    order = {b"LTL-IEEE": "<", b"BIG-IEEE": ">"}.get(rec[88:96])
    if order is None:
        return None
    (free,) = struct.unpack(order + "i", rec[84:88])
    words = max(free - 1, 0)
    records = -(-words * 8 // _DAF_RECORD_BYTES)
    return records * _DAF_RECORD_BYTES


def verify_spk(path, naif_id: int, center: int, et, states) -> None:
    """Read an SPK kernel back: size, coverage and the first and last states.

    Parameters
    ----------
    path : str or os.PathLike
        The kernel.
    naif_id : int
        The object written.
    center : int
        Its centre.
    et : numpy.ndarray
        The ephemeris times written (s past J2000 TDB).
    states : numpy.ndarray
        The states written, (N, 6) (km, km/s), J2000 axes.

    Raises
    ------
    IncompleteWrite
        The file is shorter than its DAF file record promises, or its coverage or states do
        not read back (a write that SPICE did not report failed).

    References
    ----------
    NAIF, DAF Required Reading (file record, FREE address); SPK Required Reading (spkcov,
    spkgeo).
    """
    import spiceypy as sp
    from spiceypy.utils.exceptions import SpiceyError

    path = os.fspath(path)
    size = os.path.getsize(path)
    promised = _daf_promised_bytes(path)
    if promised is None:
        raise IncompleteWrite(f"the SPK kernel has no DAF file record ({size} bytes)", 65536)
    if size < promised:
        raise IncompleteWrite(
            f"the SPK kernel is {size} bytes, its DAF file record promises {promised}", promised
        )
    try:
        cover = sp.spkcov(path, naif_id)
        window = [float(x) for x in sp.wnfetd(cover, 0)] if sp.wncard(cover) == 1 else []
        handle = sp.spklef(path)
        try:
            got = [
                np.asarray(sp.spkgeo(naif_id, float(t), "J2000", center)[0]) for t in et[[0, -1]]
            ]
        finally:
            sp.spkuef(handle)
    except SpiceyError as exc:
        short = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise IncompleteWrite(f"the SPK kernel does not read back ({short})", promised) from None
    if window != [float(et[0]), float(et[-1])]:
        raise IncompleteWrite(
            f"the SPK kernel covers {window} s, not [{float(et[0])!r}, {float(et[-1])!r}] s",
            promised,
        )
    want = np.asarray(states)[[0, -1]]
    if not np.allclose(got, want, rtol=1e-12, atol=1e-9):
        raise IncompleteWrite("the SPK kernel's states do not read back as written", promised)
