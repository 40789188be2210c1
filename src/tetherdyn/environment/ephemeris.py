"""The Earth as a perturber from the JPL DE421 ephemeris (jplephem + the ``de421`` package).

The compiled full model needs the perturber's position as an expression of
time, so the ephemeris is cut into segments (1 day by default) and each
segment is fitted with a Chebyshev series (degree 12 by default; the fit error
is checked against jplephem itself, < 1 mm). The propagator swaps the
coefficients (runtime parameters) at segment boundaries.

Frame: the model's inertial frame is the Moon's *mean equator*: z along the
IAU/WGCCRE mean lunar pole (constant terms alpha0 = 269.9949 deg,
delta0 = 66.5392 deg in ICRF; Archinal et al. 2011, Celest. Mech. Dyn. Astr.
109), x along the ascending node of that equator on the ICRF equator. Time:
seconds of TDB from ``epoch``; DE421 covers 1899-12-04 to 2200-02-01.
"""

from __future__ import annotations

import datetime as _dt
import functools
import math
from dataclasses import dataclass

import numpy as np

from ..core.epochs import DEFAULT_EPOCH
from ..core.errors import InputError
from .bodies import EARTH_MU_KM3_S2

__all__ = [
    "EphemerisPerturber",
    "moon_mean_equator_matrix",
    "julian_date_tdb",
    "earth_from_moon_icrf_km",
    "sun_from_moon_icrf_km",
    "moon_libration_angles_rad",
    "EPHEMERIS_BODIES",
    "SUN_MU_KM3_S2",
]

#: bodies the DE421 perturber can carry (``[perturber] bodies``)
EPHEMERIS_BODIES = ("earth", "sun")

J2000_JD = 2451545.0
DE421_SPAN_JD = (2414992.5, 2524624.5)


def moon_mean_equator_matrix() -> np.ndarray:
    """Rotation M with x_moon_equator = M @ x_icrf (rows: the frame's axes in ICRF).

    The transpose of :func:`tetherdyn.core.frames.mean_equator_to_icrf` for the Moon.

    Returns
    -------
    np.ndarray
        M (-), shape (3, 3).
    """
    from ..core.frames import mean_equator_to_icrf

    return mean_equator_to_icrf("moon").T


def julian_date_tdb(epoch: str) -> float:
    """Julian date of an ISO 8601 epoch ``YYYY-MM-DDTHH:MM:SS[.fff]`` read on the TDB scale.

    Parameters
    ----------
    epoch : str
        The epoch (TDB; no time zone: a ``Z``, ISO 8601's UTC, is refused, convert it with
        :func:`tetherdyn.core.epochs.epoch_to_tdb`).

    Returns
    -------
    float
        JD (days, TDB).

    Raises
    ------
    InputError
        Not an ISO 8601 date-time, or one with a time zone or a ``Z``.
    """
    if isinstance(epoch, str) and epoch.strip().endswith("Z"):
        raise InputError(
            f"epoch {epoch!r} is UTC (the Z): convert it to TDB "
            "(tetherdyn.core.epochs.epoch_to_tdb) or drop the Z for a TDB epoch"
        )
    try:
        t = _dt.datetime.fromisoformat(epoch)
    except (ValueError, AttributeError):
        raise InputError(
            f"epoch must be an ISO 8601 date-time like 2030-01-01T00:00:00, got {epoch!r}"
        ) from None
    if t.tzinfo is not None:
        raise InputError("epoch is read on the TDB scale: give it without a time zone")
    j2000 = _dt.datetime(2000, 1, 1, 12, 0, 0)
    return J2000_JD + (t - j2000).total_seconds() / 86400.0


@functools.lru_cache(maxsize=1)
def _ephemeris():
    try:
        import de421
        from jplephem import Ephemeris
    except ImportError as exc:  # pragma: no cover - both are dependencies
        raise InputError(f"the DE421 ephemeris needs jplephem and de421: {exc}") from None
    return Ephemeris(de421)


def earth_from_moon_icrf_km(jd_tdb: float, days=0.0) -> np.ndarray:
    """Earth's position relative to the Moon at JD ``jd_tdb + days`` (TDB), ICRF axes.

    The date is passed to jplephem in two parts so that the fraction keeps full precision.

    Parameters
    ----------
    jd_tdb : float
        Julian date of the epoch (days, TDB).
    days : float or numpy.ndarray
        Days after it.

    Returns
    -------
    np.ndarray
        Position (km), shape (..., 3) for ``days`` of shape (...).

    Raises
    ------
    InputError
        Outside DE421's span (1899-12-04 to 2200-02-01).

    References
    ----------
    Folkner et al. 2008, "The planetary and lunar ephemeris DE 421", JPL IOM 343R-08-003.
    """
    d = np.atleast_1d(np.asarray(days, float))
    if jd_tdb + d.min() < DE421_SPAN_JD[0] or jd_tdb + d.max() > DE421_SPAN_JD[1]:
        raise InputError(
            "the epoch and duration must lie within DE421's span (1899-12-04 to 2200-02-01)"
        )
    moon_geo = _ephemeris().position(
        "moon", np.full_like(d, jd_tdb), d
    )  # (3, N): the Moon from the Earth
    out = -np.asarray(moon_geo).T
    return out.reshape(np.shape(days) + (3,))


def sun_from_moon_icrf_km(jd_tdb: float, days=0.0) -> np.ndarray:
    """The Sun's position relative to the Moon (DE421), ICRF axes.

    Moon = Earth-Moon barycentre + (Moon - Earth) EMRAT / (1 + EMRAT) (DE421's ``moon_share``).

    Parameters
    ----------
    jd_tdb : float
        Julian date of the epoch (days, TDB).
    days : float or numpy.ndarray
        Days after it.

    Returns
    -------
    np.ndarray
        Position (km), shape (..., 3).

    Raises
    ------
    InputError
        Outside DE421's span (1899-12-04 to 2200-02-01).

    References
    ----------
    Folkner et al. 2008, JPL IOM 343R-08-003 (DE421).
    """
    d = np.atleast_1d(np.asarray(days, float))
    if jd_tdb + d.min() < DE421_SPAN_JD[0] or jd_tdb + d.max() > DE421_SPAN_JD[1]:
        raise InputError(
            "the epoch and duration must lie within DE421's span (1899-12-04 to 2200-02-01)"
        )
    e = _ephemeris()
    jd = np.full_like(d, jd_tdb)
    moon = np.asarray(e.position("earthmoon", jd, d)) + e.moon_share * np.asarray(
        e.position("moon", jd, d)
    )
    out = (np.asarray(e.position("sun", jd, d)) - moon).T
    return out.reshape(np.shape(days) + (3,))


def moon_libration_angles_rad(jd_tdb: float, days=0.0) -> np.ndarray:
    """DE421's lunar libration angles (phi, theta, psi).

    The Moon's principal-axis frame is ``r_PA = Rz(psi) Rx(theta) Rz(phi) r_ICRF`` (psi is not
    wrapped).

    Parameters
    ----------
    jd_tdb : float
        Julian date of the epoch (days, TDB).
    days : float or numpy.ndarray
        Days after it.

    Returns
    -------
    np.ndarray
        Angles (rad), shape (..., 3).

    Raises
    ------
    InputError
        Outside DE421's span (1899-12-04 to 2200-02-01).

    References
    ----------
    Williams et al. 2008, "DE421 lunar orbit, physical librations, and surface coordinates",
    JPL IOM 335-JW,DB,WF-20080314-001.
    """
    d = np.atleast_1d(np.asarray(days, float))
    if jd_tdb + d.min() < DE421_SPAN_JD[0] or jd_tdb + d.max() > DE421_SPAN_JD[1]:
        raise InputError(
            "the epoch and duration must lie within DE421's span (1899-12-04 to 2200-02-01)"
        )
    out = np.asarray(_ephemeris().position("librations", np.full_like(d, jd_tdb), d)).T
    return out.reshape(np.shape(days) + (3,))


def _sun_mu() -> float:
    e = _ephemeris()
    return float(e.GMS * e.AU**3 / 86400.0**2)


#: the Sun's GM of DE421 (GMS AU^3/day^2) [km^3/s^2]
SUN_MU_KM3_S2 = 132712440040.9446


@dataclass(frozen=True)
class EphemerisPerturber:
    """The Earth (and optionally the Sun) seen from the Moon, from DE421, in the Moon's mean-equator
    frame.

    The full model takes the positions as Chebyshev series per segment (runtime parameters).

    Attributes
    ----------
    epoch : str
        ISO 8601 date-time (TDB) of t = 0.
    mu_km3_s2 : float
        Earth's gravitational parameter (km^3/s^2).
    name : str
        ``"earth"``, or the bodies joined by ``+``.
    segment_s : float
        Length of a Chebyshev segment (s).
    degree : int
        Chebyshev degree per segment.
    bodies : tuple[str, ...]
        The bodies whose tides act, from ``("earth", "sun")``; the Earth's GM is
        ``mu_km3_s2``, the Sun's :data:`SUN_MU_KM3_S2` (DE421).
    """

    epoch: str = DEFAULT_EPOCH
    mu_km3_s2: float = EARTH_MU_KM3_S2
    name: str = "earth"
    segment_s: float = 86400.0
    degree: int = 12
    bodies: tuple[str, ...] = ("earth",)

    def __post_init__(self) -> None:
        julian_date_tdb(self.epoch)
        if not (self.mu_km3_s2 > 0 and math.isfinite(self.mu_km3_s2)):
            raise InputError(f"perturber mu must be positive, got {self.mu_km3_s2}")
        b = tuple(self.bodies)
        if not b or len(set(b)) != len(b) or any(x not in EPHEMERIS_BODIES for x in b):
            raise InputError(
                f"[perturber] bodies must be distinct names from {list(EPHEMERIS_BODIES)}, "
                f"got {list(b)}"
            )
        object.__setattr__(self, "bodies", b)
        if b != ("earth",):
            object.__setattr__(self, "name", "+".join(b))

    def body_mu_km3_s2(self, body: str) -> float:
        """GM of one of :attr:`bodies`.

        Parameters
        ----------
        body : str
            ``"earth"`` or ``"sun"``.

        Returns
        -------
        float
            GM (km^3/s^2).
        """
        return self.mu_km3_s2 if body == "earth" else SUN_MU_KM3_S2

    def body_position_km(self, body: str, t_s) -> np.ndarray:
        """Exact (jplephem) position of ``body`` after the epoch, Moon mean equator.

        Parameters
        ----------
        body : str
            ``"earth"``, ``"sun"``, or ``"librations"`` (the Moon's principal-axis Euler angles in
            rad, fitted the same way).
        t_s : float or numpy.ndarray
            Time since the epoch (s).

        Returns
        -------
        np.ndarray
            Position (km), shape (..., 3) (angles in rad for ``"librations"``).
        """
        t = np.asarray(t_s, float)
        if body == "librations":  # the Moon's PA Euler angles [rad] (not a position; same fitting)
            return moon_libration_angles_rad(self.epoch_jd_tdb, t / 86400.0)
        fn = earth_from_moon_icrf_km if body == "earth" else sun_from_moon_icrf_km
        return fn(self.epoch_jd_tdb, t / 86400.0) @ moon_mean_equator_matrix().T

    def tide_sources(self, t_s) -> list[tuple[float, np.ndarray]]:
        """GM and position of every body, at ``t_s``.

        Parameters
        ----------
        t_s : float or numpy.ndarray
            Time since the epoch (s).

        Returns
        -------
        list[tuple[float, np.ndarray]]
            (mu (km^3/s^2), position (..., 3) (km)) per body.
        """
        return [(self.body_mu_km3_s2(b), self.body_position_km(b, t_s)) for b in self.bodies]

    @property
    def epoch_jd_tdb(self) -> float:
        """Julian date of the epoch (days, TDB)."""
        return julian_date_tdb(self.epoch)

    def position_km(self, t_s) -> np.ndarray:
        """Exact (jplephem) Earth position after the epoch, Moon mean equator.

        Parameters
        ----------
        t_s : float or numpy.ndarray
            Time since the epoch (s).

        Returns
        -------
        np.ndarray
            Position (km), shape (..., 3).
        """
        t = np.asarray(t_s, float)
        p = earth_from_moon_icrf_km(self.epoch_jd_tdb, t / 86400.0)
        return p @ moon_mean_equator_matrix().T

    def segment_index(self, t_s: float) -> int:
        """Index of the Chebyshev segment holding time ``t_s``.

        Parameters
        ----------
        t_s : float
            Time since the epoch (s).

        Returns
        -------
        int
            floor(t_s / segment_s).
        """
        return int(math.floor(t_s / self.segment_s))

    def segment_coefficients(self, k: int, body: str = "earth") -> tuple[float, float, np.ndarray]:
        """Chebyshev fit of ``body`` on segment ``k``.

        Parameters
        ----------
        k : int
            Segment index.
        body : str
            ``"earth"``, ``"sun"`` or ``"librations"``.

        Returns
        -------
        t_mid : float
            Centre of the segment (s).
        half : float
            Half its width (s).
        coefficients : np.ndarray
            Chebyshev coefficients (km; rad for the librations), shape (3, degree + 1).
        """
        return _segment_fit(self, k, body)

    def fit_error_km(self, k: int, n_check: int = 97, body: str = "earth") -> float:
        """Largest distance between the Chebyshev fit and jplephem on segment ``k``.

        Parameters
        ----------
        k : int
            Segment index.
        n_check : int
            Points compared across the segment.
        body : str
            ``"earth"``, ``"sun"`` or ``"librations"``.

        Returns
        -------
        float
            The error (km; rad for the librations).
        """
        t_mid, half, c = self.segment_coefficients(k, body)
        t = np.linspace(t_mid - half, t_mid + half, n_check)
        fit = np.stack(
            [np.polynomial.chebyshev.chebval((t - t_mid) / half, c[j]) for j in range(3)], axis=-1
        )
        return float(np.max(np.linalg.norm(fit - self.body_position_km(body, t), axis=-1)))


@functools.lru_cache(maxsize=4096)
def _segment_fit(pert: EphemerisPerturber, k: int, body: str = "earth"):
    half = 0.5 * pert.segment_s
    t_mid = (k + 0.5) * pert.segment_s
    n = pert.degree + 1
    x = np.cos(np.pi * (np.arange(n) + 0.5) / n)  # Chebyshev nodes
    P = pert.body_position_km(body, t_mid + half * x)
    c = np.stack([np.polynomial.chebyshev.chebfit(x, P[:, j], pert.degree) for j in range(3)])
    return t_mid, half, c
