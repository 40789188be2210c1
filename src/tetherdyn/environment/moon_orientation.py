"""The Moon's orientation: the IAU/WGCCRE 2009 rotation model (pole and prime meridian).

Archinal et al. 2011, "Report of the IAU Working Group on Cartographic Coordinates and
Rotational Elements: 2009", Celest. Mech. Dyn. Astr. 109, 101-135, Table 2 (the Moon), with
d = days and T = Julian centuries of TDB from J2000.0 (JD 2451545.0 TDB):

    alpha0 = 269.9949 + 0.0031 T - 3.8787 sin E1 - 0.1204 sin E2 + ...       [deg]
    delta0 =  66.5392 + 0.0130 T + 1.5419 cos E1 + 0.0239 cos E2 + ...       [deg]
    W      =  38.3213 + 13.17635815 d - 1.4e-12 d^2 + 3.5610 sin E1 + ...     [deg]
    E_k    =  E_k0 + Edot_k d                                                  [deg]

(the numbers are in :data:`E_ARGS_DEG`, :data:`ALPHA_SIN_DEG`, ...; checked against Orekit's
``PredefinedIAUPoles`` by tests/models/test_full_model_orekit.py). The body-fixed axes are
``r_body = Rz(W) Rx(90 deg - delta0) Rz(90 deg + alpha0) r_ICRF`` (IAU convention: x at the
prime meridian, the node of the equator on the ICRF equator at alpha0 + 90 deg). This is the
IAU "mean Earth / polar axis" realisation; DE421's numerically integrated librations (the
principal-axis frame of the LP165P coefficients) are not shipped by the ``de421`` package
(its file holds no libration angles), see docs/physics.md.

The functions are plain arithmetic on the time ``t_s`` [s from the epoch] and on the epoch
phases :func:`epoch_phases` (numbers or heyoka parameters), written for any backend
(``sin=np.sin`` or ``heyoka.sin``) like :mod:`tetherdyn.environment.gravity`; the phases carry the large
epoch-dependent parts so that the time-dependent parts stay small and accurate.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

__all__ = [
    "E_ARGS_DEG",
    "N_PHASES",
    "PA_TO_ME421_ARCSEC",
    "pa421_to_pa430",
    "pa_to_me421",
    "angles_rad",
    "epoch_phases",
    "iau_moon_angles_deg",
    "icrf_to_body",
    "model_to_body",
]

J2000_JD = 2451545.0
DAY_S = 86400.0
CENTURY_D = 36525.0

#: (E_k0, Edot_k) [deg, deg/day], k = 1..13
E_ARGS_DEG = (
    (125.045, -0.0529921),
    (250.089, -0.1059842),
    (260.008, 13.0120009),
    (176.625, 13.3407154),
    (357.529, 0.9856003),
    (311.589, 26.4057084),
    (134.963, 13.0649930),
    (276.617, 0.3287146),
    (34.226, 1.7484877),
    (15.134, -0.1589763),
    (119.743, 0.0036096),
    (239.961, 0.1643573),
    (25.053, 12.9590088),
)
#: sine coefficients of alpha0, cosine coefficients of delta0, sine coefficients of W [deg]
ALPHA_SIN_DEG = (
    -3.8787,
    -0.1204,
    0.0700,
    -0.0172,
    0.0,
    0.0072,
    0.0,
    0.0,
    0.0,
    -0.0052,
    0.0,
    0.0,
    0.0043,
)
DELTA_COS_DEG = (
    1.5419,
    0.0239,
    -0.0278,
    0.0068,
    0.0,
    -0.0029,
    0.0009,
    0.0,
    0.0,
    0.0008,
    0.0,
    0.0,
    -0.0009,
)
W_SIN_DEG = (
    3.5610,
    0.1208,
    -0.0642,
    0.0158,
    0.0252,
    -0.0066,
    -0.0047,
    -0.0046,
    0.0028,
    0.0052,
    0.0040,
    0.0019,
    -0.0044,
)
ALPHA0_DEG, ALPHA_DOT_DEG_CY = 269.9949, 0.0031
DELTA0_DEG, DELTA_DOT_DEG_CY = 66.5392, 0.0130
W0_DEG, W_DOT_DEG_D, W_DDOT_DEG_D2 = 38.3213, 13.17635815, -1.4e-12

#: number of epoch phases: alpha, delta, W, W rate, E1..E13
N_PHASES = 4 + len(E_ARGS_DEG)


def epoch_phases(epoch_jd_tdb: float) -> np.ndarray:
    """Epoch-dependent parts of the IAU Moon model, for the time-dependent parts to stay small.

    Secular parts at the epoch reduced modulo 2 pi (W, E_k) in double precision; the rate of W
    includes the d^2 term's 2 Wddot d_e.

    Parameters
    ----------
    epoch_jd_tdb : float
        Julian date of the epoch of t = 0 (days, TDB).

    Returns
    -------
    numpy.ndarray
        Shape (4 + 13,): alpha_e, delta_e, W_e (rad), Wdot_e (rad/s), then E_1..E_13 at the
        epoch (rad).

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135, Table 2 (the Moon).
    """
    d = epoch_jd_tdb - J2000_JD
    T = d / CENTURY_D
    rad = math.radians
    W_e = math.fmod(W0_DEG + W_DOT_DEG_D * d + W_DDOT_DEG_D2 * d * d, 360.0)
    Wdot = (W_DOT_DEG_D + 2.0 * W_DDOT_DEG_D2 * d) / DAY_S
    E = [rad(math.fmod(e0 + ed * d, 360.0)) for e0, ed in E_ARGS_DEG]
    return np.array(
        [
            rad(ALPHA0_DEG + ALPHA_DOT_DEG_CY * T),
            rad(DELTA0_DEG + DELTA_DOT_DEG_CY * T),
            rad(W_e),
            rad(Wdot),
            *E,
        ]
    )


def angles_rad(t_s, phases: Sequence, sin: Callable = np.sin, cos: Callable = np.cos):
    """Pole right ascension, declination and prime meridian of the Moon at ``t_s`` (any backend).

    Parameters
    ----------
    t_s : float, numpy.ndarray or heyoka.expression
        Time since the epoch of ``phases`` (s, TDB).
    phases : Sequence
        :func:`epoch_phases` of the epoch (numbers or heyoka parameters).
    sin : Callable
        Sine of the backend (``numpy.sin`` or ``heyoka.sin``).
    cos : Callable
        Cosine of the backend.

    Returns
    -------
    alpha0 : float, numpy.ndarray or heyoka.expression
        Right ascension of the pole in ICRF (rad).
    delta0 : float, numpy.ndarray or heyoka.expression
        Declination of the pole (rad).
    W : float, numpy.ndarray or heyoka.expression
        Prime-meridian angle (rad), not reduced.

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135, Table 2 (the Moon).
    """
    rad = math.pi / 180.0
    tau = t_s / DAY_S  # days from the epoch
    a = phases[0] + (ALPHA_DOT_DEG_CY * rad / CENTURY_D) * tau
    dl = phases[1] + (DELTA_DOT_DEG_CY * rad / CENTURY_D) * tau
    W = phases[2] + phases[3] * t_s + (W_DDOT_DEG_D2 * rad) * tau * tau
    for k, (_, ed) in enumerate(E_ARGS_DEG):
        Ek = phases[4 + k] + (ed * rad) * tau
        if ALPHA_SIN_DEG[k] != 0.0 or W_SIN_DEG[k] != 0.0:
            sE = sin(Ek)
            if ALPHA_SIN_DEG[k] != 0.0:
                a = a + (ALPHA_SIN_DEG[k] * rad) * sE
            W = W + (W_SIN_DEG[k] * rad) * sE
        if DELTA_COS_DEG[k] != 0.0:
            dl = dl + (DELTA_COS_DEG[k] * rad) * cos(Ek)
    return a, dl, W


def icrf_to_body(alpha, delta, W, sin: Callable = np.sin, cos: Callable = np.cos):
    """Rows of Rz(W) Rx(pi/2 - delta) Rz(pi/2 + alpha), the ICRF -> body (IAU) rotation.

    Parameters
    ----------
    alpha : float, numpy.ndarray or heyoka.expression
        Right ascension of the pole (rad).
    delta : float, numpy.ndarray or heyoka.expression
        Declination of the pole (rad).
    W : float, numpy.ndarray or heyoka.expression
        Prime-meridian angle (rad).
    sin : Callable
        Sine of the backend.
    cos : Callable
        Cosine of the backend.

    Returns
    -------
    list
        Three rows of three entries (-): ``r_body = M r_ICRF``.

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135, sec. 2 (the rotation from ICRF
    to body axes).
    """
    ca, sa = cos(alpha), sin(alpha)
    cd, sd = cos(delta), sin(delta)
    cw, sw = cos(W), sin(W)
    # Rz(pi/2 + alpha) rows: (-sa, ca, 0), (-ca, -sa, 0), (0, 0, 1); Rx(pi/2 - delta): c = sd, s = cd
    m1 = [[-sa, ca, 0.0], [-ca * sd, -sa * sd, cd], [ca * cd, sa * cd, sd]]
    return [
        [cw * m1[0][j] + sw * m1[1][j] for j in range(3)],
        [-sw * m1[0][j] + cw * m1[1][j] for j in range(3)],
        [m1[2][j] for j in range(3)],
    ]


def icrf_to_pa(phi, theta, psi, sin: Callable = np.sin, cos: Callable = np.cos):
    """Rows of Rz(psi) Rx(theta) Rz(phi), the ICRF -> DE421 principal-axis rotation.

    Parameters
    ----------
    phi : float, numpy.ndarray or heyoka.expression
        First Euler angle of the lunar librations (rad).
    theta : float, numpy.ndarray or heyoka.expression
        Second Euler angle (rad).
    psi : float, numpy.ndarray or heyoka.expression
        Third Euler angle (rad).
    sin : Callable
        Sine of the backend.
    cos : Callable
        Cosine of the backend.

    Returns
    -------
    list
        Three rows of three entries (-): ``r_PA = M r_ICRF``.

    References
    ----------
    Williams et al. 2008, "DE421 lunar orbit, physical librations, and surface coordinates",
    JPL IOM 335-JW,DB,WF-20080314-001 (the 3-1-3 Euler angles).
    """
    cf, sf = cos(phi), sin(phi)
    ct, st = cos(theta), sin(theta)
    cp, sp = cos(psi), sin(psi)
    m1 = [[cf, sf, 0.0], [-ct * sf, ct * cf, st], [st * sf, -st * cf, ct]]  # Rx(theta) Rz(phi)
    return [
        [cp * m1[0][j] + sp * m1[1][j] for j in range(3)],
        [-sp * m1[0][j] + cp * m1[1][j] for j in range(3)],
        [m1[2][j] for j in range(3)],
    ]


def times_matrix(B, model_to_icrf: np.ndarray):
    """Rows of ``B @ model_to_icrf`` for rows ``B`` of expressions and a numeric 3x3 matrix.

    Zero entries of the numeric matrix add no term, so heyoka expressions stay short.

    Parameters
    ----------
    B : list
        Three rows of three entries (floats, arrays or heyoka expressions).
    model_to_icrf : numpy.ndarray
        Numeric rotation (-), shape (3, 3).

    Returns
    -------
    list
        Three rows of three entries (-).

    References
    ----------
    Matrix product; :func:`tetherdyn.core.frames.mean_equator_to_icrf` for the numeric factor.
    """
    Mx = np.asarray(model_to_icrf, float)
    return [
        [
            sum_terms([B[i][k] * float(Mx[k, j]) for k in range(3) if Mx[k, j] != 0.0])
            for j in range(3)
        ]
        for i in range(3)
    ]


#: rotation from each ephemeris's principal-axis frame to the DE421 mean-Earth/polar-axis frame,
#: SPICE TKFRAME angles about z, y, x (arcsec): DE421 from Williams et al. 2008 (JPL IOM
#: 335-JW,DB,WF-20080314-001), DE430's PA to ME421 from Williams et al. 2013 (JPL IOM
#: 335-JW,DB,WF-20130722-016, "DE430 Lunar Orbit, Physical Librations, and Surface Coordinates")
PA_TO_ME421_ARCSEC = {"de421": (67.92, 78.56, 0.30), "de430": (67.737, 78.627, 0.295)}


def _frame_rotation(axis: int, angle_rad: float) -> np.ndarray:
    """The frame rotation [angle]_axis of SPICE (r' = R r for axes turned by +angle)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    if axis == 3:
        return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
    if axis == 2:
        return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def pa_to_me421(ephemeris: str) -> np.ndarray:
    """The constant matrix taking PA coordinates of ``ephemeris`` to DE421 ME coordinates.

    Parameters
    ----------
    ephemeris : str
        ``"de421"`` or ``"de430"`` (:data:`PA_TO_ME421_ARCSEC`).

    Returns
    -------
    numpy.ndarray
        M (-), shape (3, 3): ``r_ME421 = M r_PA``, M = [-c]_x [-b]_y [-a]_z for the TKFRAME
        angles (a, b, c) (SPICE's convention: checked against ``spiceypy.pxform``).

    References
    ----------
    Williams et al. 2008 and 2013 (:data:`PA_TO_ME421_ARCSEC`); NAIF frames required reading,
    TK frames defined by angles.
    """
    a, b, c = (math.radians(v / 3600.0) for v in PA_TO_ME421_ARCSEC[ephemeris])
    return _frame_rotation(1, -c) @ _frame_rotation(2, -b) @ _frame_rotation(3, -a)


def pa421_to_pa430() -> np.ndarray:
    """The constant matrix taking DE421 PA coordinates to DE430 PA coordinates (through ME421).

    DE430's principal axes are DE421's turned by 0.19 arcsec (1.6 m on the surface): the two
    ephemerides' libration models differ, their mean-Earth frames agree (Williams et al. 2013).

    Returns
    -------
    numpy.ndarray
        K (-), shape (3, 3): ``r_PA430 = K r_PA421``.

    References
    ----------
    Williams et al. 2013, JPL IOM 335-JW,DB,WF-20130722-016; docs/physics.md section 12.
    """
    return pa_to_me421("de430").T @ pa_to_me421("de421")


def constant_times(K: np.ndarray, B):
    """Rows of ``K @ B`` for a numeric 3x3 ``K`` and rows ``B`` of expressions (any backend).

    Parameters
    ----------
    K : numpy.ndarray
        Numeric matrix (-), shape (3, 3).
    B : list
        Three rows of three entries (floats, arrays or heyoka expressions).

    Returns
    -------
    list
        Three rows of three entries.

    References
    ----------
    Matrix product.
    """
    K = np.asarray(K, float)
    return [
        [
            sum_terms([float(K[i, k]) * B[k][j] for k in range(3) if K[i, k] != 0.0])
            for j in range(3)
        ]
        for i in range(3)
    ]


def model_to_body(
    t_s, phases: Sequence, model_to_icrf: np.ndarray, sin: Callable = np.sin, cos: Callable = np.cos
):
    """Rows of the matrix taking model-frame vectors to body (IAU) axes at ``t_s`` (any backend).

    Parameters
    ----------
    t_s : float, numpy.ndarray or heyoka.expression
        Time since the epoch of ``phases`` (s, TDB).
    phases : Sequence
        :func:`epoch_phases` of the epoch.
    model_to_icrf : numpy.ndarray
        Model axes as columns in ICRF (-), shape (3, 3)
        (:func:`tetherdyn.core.frames.mean_equator_to_icrf`).
    sin : Callable
        Sine of the backend.
    cos : Callable
        Cosine of the backend.

    Returns
    -------
    list
        Three rows of three entries (-): ``r_body = M r_model``.

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135, Table 2; docs/physics.md
    section 12.
    """
    alpha, delta, W = angles_rad(t_s, phases, sin=sin, cos=cos)
    B = icrf_to_body(alpha, delta, W, sin=sin, cos=cos)
    return times_matrix(B, model_to_icrf)


def sum_terms(terms):
    """Left-to-right sum of a non-empty list (floats or heyoka expressions).

    Parameters
    ----------
    terms : list
        The terms.

    Returns
    -------
    float, numpy.ndarray or heyoka.expression
        terms[0] + terms[1] + ...

    References
    ----------
    Plain arithmetic (``sum`` would start from the integer 0).
    """
    out = terms[0]
    for t in terms[1:]:
        out = out + t
    return out


def iau_moon_angles_deg(jd_tdb):
    """Pole and prime meridian of the Moon straight from the published series (the check of
    :func:`angles_rad`).

    Parameters
    ----------
    jd_tdb : float or numpy.ndarray
        Julian date (days, TDB).

    Returns
    -------
    alpha0 : numpy.ndarray
        Right ascension of the pole in ICRF (deg).
    delta0 : numpy.ndarray
        Declination of the pole (deg).
    W : numpy.ndarray
        Prime-meridian angle (deg), not reduced.

    References
    ----------
    Archinal et al. 2011, Celest. Mech. Dyn. Astr. 109, 101-135, Table 2 (the Moon).
    """
    d = np.asarray(jd_tdb, float) - J2000_JD
    T = d / CENTURY_D
    E = [np.radians(e0 + ed * d) for e0, ed in E_ARGS_DEG]
    a = ALPHA0_DEG + ALPHA_DOT_DEG_CY * T + sum(c * np.sin(e) for c, e in zip(ALPHA_SIN_DEG, E))
    dl = DELTA0_DEG + DELTA_DOT_DEG_CY * T + sum(c * np.cos(e) for c, e in zip(DELTA_COS_DEG, E))
    W = (
        W0_DEG
        + W_DOT_DEG_D * d
        + W_DDOT_DEG_D2 * d * d
        + sum(c * np.sin(e) for c, e in zip(W_SIN_DEG, E))
    )
    return a, dl, W
