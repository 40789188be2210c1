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
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

from ..core.epochs import ephemeris_time_s
from ..core.errors import InputError
from ..core.frames import export_rotation
from .atomic import atomic_write

if TYPE_CHECKING:
    from ..models.trajectory import Trajectory

__all__ = ["write_spk", "NAIF_IDS", "NAIF_ID_DEFAULT"]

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

    atomic_write(path, write, text=False, pass_path=True)
