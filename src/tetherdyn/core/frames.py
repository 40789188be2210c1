"""Body mean-equator frames and their orientation in ICRF (IAU/WGCCRE constant pole terms).

The models integrate in an inertial frame whose z axis is the primary's mean pole. For export
to ICRF-based tools (Orekit, GMAT) its x axis is taken as the IAU node: the ascending node of
the body's mean equator on the ICRF equator, ``Q = z_ICRF x pole``. Poles: constant terms of the
IAU Working Group on Cartographic Coordinates and Rotational Elements (Archinal et al. 2011,
Celest. Mech. Dyn. Astr. 109, 101-135; the periodic terms are dropped: the frame is inertial).
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError

__all__ = [
    "IAU_POLES_DEG",
    "pole_rotation",
    "mean_equator_to_icrf",
    "export_rotation",
    "native_frame_name",
    "rtn_basis",
    "to_integration_frame",
]

#: (right ascension, declination) of the mean pole in ICRF [deg]
IAU_POLES_DEG = {
    "moon": (269.9949, 66.5392),
    "europa": (268.08, 64.51),
    "ganymede": (268.20, 64.57),
    "enceladus": (40.66, 83.52),
    "titan": (39.4827, 83.4279),
}


def pole_rotation(pole_ra_deg: float, pole_dec_deg: float) -> np.ndarray:
    """Rotation from body mean-equator axes to ICRF axes, x along the IAU node.

    Columns are the body axes expressed in ICRF: ``r_icrf = R @ r_body``; x = z_ICRF x pole
    normalised (right ascension alpha + 90 deg on the ICRF equator), z the pole, y = z x x.

    Parameters
    ----------
    pole_ra_deg : float
        Right ascension alpha_0 of the body's mean pole in ICRF (deg).
    pole_dec_deg : float
        Declination delta_0 of the pole (deg).

    Returns
    -------
    numpy.ndarray
        R (-), shape (3, 3), proper orthogonal.

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135 (IAU/WGCCRE pole and node).
    """
    a, d = math.radians(pole_ra_deg), math.radians(pole_dec_deg)
    z = np.array([math.cos(d) * math.cos(a), math.cos(d) * math.sin(a), math.sin(d)])
    x = np.array(
        [-math.sin(a), math.cos(a), 0.0]
    )  # = z_ICRF x pole / |.| (alpha + 90 deg on the equator)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def mean_equator_to_icrf(body: str) -> np.ndarray:
    """:func:`pole_rotation` of a preset body by name (e.g. ``"moon"``).

    Parameters
    ----------
    body : str
        A key of :data:`IAU_POLES_DEG` (case-insensitive).

    Returns
    -------
    numpy.ndarray
        R (-), shape (3, 3): ``r_icrf = R @ r_body``.

    Raises
    ------
    InputError
        For a body without an IAU pole here.

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135 (constant pole terms).
    """
    try:
        return pole_rotation(*IAU_POLES_DEG[body.lower()])
    except KeyError:
        raise InputError(
            f"no IAU pole for {body!r}; known: {sorted(IAU_POLES_DEG)} (give the rotation)"
        ) from None


def native_frame_name(body: str) -> str:
    """Label of the body's mean-equator inertial frame, e.g. ``MOON_MEAN_EQUATOR_INERTIAL``.

    Not a CCSDS/SANA ``REF_FRAME`` value: tetherdyn defines it (files that carry it say so in
    ``COMMENT`` lines); Orekit refuses it ("not valid in this CCSDS file context").

    Parameters
    ----------
    body : str
        Primary name (``"moon"``, ...).

    Returns
    -------
    str
        ``<BODY>_MEAN_EQUATOR_INERTIAL``.

    References
    ----------
    CCSDS 502.0-B-3, Orbit Data Messages (2023), and the SANA registry of ``REF_FRAME``
    values, which does not hold this name.
    """
    return f"{body.upper()}_MEAN_EQUATOR_INERTIAL"


def export_rotation(body: str, frame: str = "ICRF", rotation=None) -> tuple[np.ndarray, str]:
    """Rotation from the integration frame to an export frame, and that frame's name.

    Parameters
    ----------
    body : str
        Primary name (``"moon"``, ...).
    frame : str
        ``"ICRF"`` (ICRF axes, centred on the body) or ``"native"`` (the body mean-equator
        inertial frame we integrate in; the rotation is then the identity).
    rotation : numpy.ndarray or None
        Rotation (-), 3x3, from mean-equator axes to ICRF axes (``frame="ICRF"`` only);
        None: :func:`mean_equator_to_icrf` of the preset body.

    Returns
    -------
    R : numpy.ndarray
        ``r_export = R @ r_model`` (-), shape (3, 3).
    name : str
        ``"ICRF"`` or :func:`native_frame_name`.

    Raises
    ------
    InputError
        Unknown frame, a rotation with the native frame, or a rotation that is not proper.

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135 (IAU node as the x axis).
    """
    f = str(frame).upper()
    if f == "NATIVE":
        if rotation is not None:
            raise InputError("rotation is only used with frame='ICRF'")
        return np.eye(3), native_frame_name(body)
    if f != "ICRF":
        raise InputError(f"frame must be 'ICRF' or 'native', got {frame!r}")
    R = mean_equator_to_icrf(body) if rotation is None else np.asarray(rotation, dtype=float)
    if R.shape != (3, 3) or not np.allclose(R.T @ R, np.eye(3), atol=1e-12) or np.linalg.det(R) < 0:
        raise InputError("rotation must be a proper 3x3 rotation matrix")
    return R, "ICRF"


def to_integration_frame(body: str, ref_frame: str, r_km, v_km_s) -> tuple[np.ndarray, np.ndarray]:
    """A body-centred state given in ``ref_frame`` (``ICRF`` or the native name) in our frame.

    Parameters
    ----------
    body : str
        Primary name (``"moon"``, ...).
    ref_frame : str
        ``"ICRF"`` or :func:`native_frame_name` of the body (case-insensitive).
    r_km : numpy.ndarray
        Position in ``ref_frame`` (km), shape (3,) or (3, N).
    v_km_s : numpy.ndarray
        Velocity in ``ref_frame`` (km/s), same shape.

    Returns
    -------
    r : numpy.ndarray
        Position in the mean-equator integration frame (km).
    v : numpy.ndarray
        Velocity in that frame (km/s).

    Raises
    ------
    InputError
        Any other frame (EME2000, body-fixed frames, ... are not converted).

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135; the inverse of
    :func:`pole_rotation` (R^T).
    """
    r, v = np.asarray(r_km, dtype=float), np.asarray(v_km_s, dtype=float)
    name = str(ref_frame).strip().upper()
    if name == native_frame_name(body):
        return r, v
    if name == "ICRF":
        R = mean_equator_to_icrf(body)
        return R.T @ r, R.T @ v
    raise InputError(
        f"frame {ref_frame!r} is not supported for {body}: give ICRF (centred on the body) "
        f"or {native_frame_name(body)}"
    )


def rtn_basis(r_km, v_km_s) -> np.ndarray:
    """The local radial, transverse (along-track), normal axes of a state, as matrix columns.

    R = r / |r|, N = r x v / |r x v|, T = N x R: the axes of the CCSDS ``RTN`` (``RSW``) local
    orbital frame at the instant, taken as inertial (a vector's components are projected; no
    omega x r term, Orekit's ``LOFType.QSW_INERTIAL``).

    Parameters
    ----------
    r_km : numpy.ndarray
        Position (km), shape (3,) or (N, 3).
    v_km_s : numpy.ndarray
        Velocity (km/s), same shape.

    Returns
    -------
    numpy.ndarray
        C with columns R, T, N, shape (3, 3) or (N, 3, 3): ``C @ x_rtn`` is the inertial vector
        of RTN components ``x_rtn``, ``C.T @ x`` the RTN components of an inertial ``x``.

    Raises
    ------
    InputError
        A state with r parallel to v (no orbital plane).

    References
    ----------
    Vallado, Fundamentals of Astrodynamics and Applications (4th ed., 2013), sec. 3.3 (the RSW
    frame); CCSDS 502.0-B-3, Annex A (local orbital frames of the OPM covariance).
    """
    r, v = np.asarray(r_km, dtype=float), np.asarray(v_km_s, dtype=float)
    h = np.cross(r, v)
    hn = np.linalg.norm(h, axis=-1, keepdims=True)
    if np.any(
        hn
        <= 1e-14
        * np.linalg.norm(r, axis=-1, keepdims=True)
        * np.linalg.norm(v, axis=-1, keepdims=True)
    ):
        raise InputError("the RTN frame needs a position and a velocity that are not parallel")
    R = r / np.linalg.norm(r, axis=-1, keepdims=True)
    N = h / hn
    T = np.cross(N, R)
    return np.stack([R, T, N], axis=-1)
