"""Primary (zonal gravity field) and perturber (third body on a circular orbit).

Plain, immutable data; every constant can be overridden with
:func:`dataclasses.replace` or the ``with_*`` helpers. Units: km, s, rad.

Frames (docs/physics.md section 0): inertial, centred on the primary, axes fixed to the
primary's mean equator, z along its spin axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..core.epochs import DEFAULT_EPOCH
from ..core.errors import InputError

#: GM of the Earth [km^3/s^2] (IERS 2010 conventions): the circular preset and the DE421 perturber
EARTH_MU_KM3_S2 = 398600.4418

__all__ = [
    "Primary",
    "Perturber",
    "System",
    "moon",
    "earth",
    "europa",
    "jupiter_for_europa",
    "ganymede",
    "jupiter_for_ganymede",
    "enceladus",
    "saturn_for_enceladus",
    "titan",
    "saturn_for_titan",
    "PRIMARY_PRESETS",
    "PERTURBER_PRESETS",
    "PERTURBER_PRIMARY",
    "system_preset",
]


@dataclass(frozen=True)
class Primary:
    """Central body with an axisymmetric (zonal) gravity field.

    Potential per unit mass (docs/physics.md section 2):
    ``V = -mu/r [1 - sum_n J_n (R/r)^n P_n(z/r)]``.

    Attributes
    ----------
    name : str
    mu_km3_s2 : float
        Gravitational parameter mu [km^3/s^2].
    radius_km : float
        Reference radius R of the harmonic expansion and of the impact test [km].
    zonal : tuple of float
        Unnormalised zonal coefficients (J2, J3, ..., Jn); may be empty.
    harmonics : SphericalHarmonicField or None
        The whole field (normalised Cnm, Snm, :mod:`tetherdyn.environment.gravity_field`); when given, the
        full model uses it instead of ``zonal`` (which then holds its zonal J_n for the rest).
    orientation : str
        Body-fixed axes of ``harmonics``: ``"mean-equator"`` (the model's inertial axes; zonal
        fields only), ``"iau"`` (IAU/WGCCRE 2009 rotation, :mod:`tetherdyn.environment.moon_orientation`),
        ``"de421"`` (DE421's libration angles: the principal-axis frame) or ``"de430"`` (DE430's
        principal axes: DE421's turned by the constant 0.19 arcsec of Williams et al. 2013).
    orientation_epoch : str
        ISO 8601 epoch (TDB) of t = 0 for the ``"iau"`` orientation.
    """

    name: str
    mu_km3_s2: float
    radius_km: float
    zonal: tuple[float, ...] = ()
    harmonics: Any = None
    orientation: str = "mean-equator"
    orientation_epoch: str = DEFAULT_EPOCH

    def __post_init__(self) -> None:
        object.__setattr__(self, "zonal", tuple(float(j) for j in self.zonal))
        if not (math.isfinite(self.mu_km3_s2) and self.mu_km3_s2 > 0):
            raise InputError(
                f"primary mu must be a positive number, got {self.mu_km3_s2!r} km^3/s^2"
            )
        if not (math.isfinite(self.radius_km) and self.radius_km > 0):
            raise InputError(f"primary radius must be a positive number, got {self.radius_km!r} km")
        if not all(math.isfinite(j) for j in self.zonal):
            raise InputError("zonal coefficients must be finite numbers")
        from ..core.validation import check_primary

        check_primary(self.mu_km3_s2, self.radius_km, self.zonal)

    @property
    def degree(self) -> int:
        """Highest zonal degree retained (1 when the field is a point mass)."""
        return len(self.zonal) + 1

    @property
    def J2(self) -> float:
        """Zonal coefficient J2 (-), 0 for a point mass."""
        return self.zonal[0] if self.zonal else 0.0

    def J(self, n: int) -> float:
        """Zonal coefficient J_n (0 when not retained).

        Parameters
        ----------
        n : int
            Degree n (>= 2 for a retained term).

        Returns
        -------
        float
            J_n (-), unnormalised.
        """
        k = n - 2
        return self.zonal[k] if 0 <= k < len(self.zonal) else 0.0

    def with_zonal(self, zonal) -> Primary:
        """The same body with other zonal coefficients.

        Parameters
        ----------
        zonal : Sequence[float]
            Unnormalised (J2, J3, ...) (-).

        Returns
        -------
        Primary
            A new, validated primary.
        """
        return replace(self, zonal=tuple(zonal))

    def point_mass(self) -> Primary:
        """The same body without its zonal harmonics (or its whole field).

        Returns
        -------
        Primary
            mu and radius kept, no zonal terms, no spherical-harmonic field, mean-equator
            orientation.
        """
        return replace(self, zonal=(), harmonics=None, orientation="mean-equator")


@dataclass(frozen=True)
class Perturber:
    """Third body on a circular orbit about the primary (docs/physics.md section 1).

    Position: ``rho_p (cos(theta) e1 + sin(theta) e2)`` with
    ``theta = n_p t + phase_rad``; ``e1, e2, normal`` right-handed, ``e1`` the
    direction at phase 0. Default: orbit in the primary's equatorial plane, on
    +x at t = 0, counter-clockwise about +z.

    Attributes
    ----------
    mu_km3_s2 : float
        Perturber gravitational parameter [km^3/s^2].
    distance_km : float
        Orbit radius rho_p [km].
    normal : 3-tuple
        Unit normal k_p of the perturber's orbit in the primary frame.
    phase_rad : float
        Orbital phase at t = 0 [rad], measured from ``e1``.
    primary_mu_km3_s2 : float
        mu of the primary, used only for the mean motion
        ``n_p = sqrt((mu + mu_p)/rho_p^3)``. Left at 0 (the default), a :class:`System` sets it
        to its primary's mu, so a perturber built by hand gets the two-body mean motion.
    e1 : 3-tuple or None
        Direction of phase 0 (orthogonalised against ``normal``); default: the
        x axis projected on the orbit plane (or y if x is the normal).
    """

    name: str
    mu_km3_s2: float
    distance_km: float
    primary_mu_km3_s2: float = 0.0
    normal: tuple[float, float, float] = (0.0, 0.0, 1.0)
    phase_rad: float = 0.0
    e1: tuple[float, float, float] | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mu_km3_s2) and self.mu_km3_s2 > 0):
            raise InputError(
                f"perturber mu must be a positive number, got {self.mu_km3_s2!r} km^3/s^2"
            )
        if not (math.isfinite(self.distance_km) and self.distance_km > 0):
            raise InputError(
                f"perturber distance must be a positive number, got {self.distance_km!r} km"
            )
        from ..core.validation import check_perturber

        check_perturber(self.mu_km3_s2, self.distance_km)
        n = np.asarray(self.normal, dtype=float)
        if n.shape != (3,) or not np.all(np.isfinite(n)) or np.linalg.norm(n) == 0:
            raise InputError("perturber orbit normal must be a non-zero 3-vector")
        norm = float(np.linalg.norm(n))
        # a vector that is already unit to rounding keeps its bits: normalising it again may move
        # the last bit, and load -> save -> load of a scenario must be exact
        if abs(norm - 1.0) > 4.0 * np.finfo(float).eps:
            n = n / norm
        object.__setattr__(self, "normal", tuple(float(c) for c in n))

    @property
    def mean_motion_rad_s(self) -> float:
        """n_p = sqrt((mu + mu_p) / rho_p^3) [rad/s]."""
        return math.sqrt((self.primary_mu_km3_s2 + self.mu_km3_s2) / self.distance_km**3)

    @property
    def tidal_strength_s2(self) -> float:
        """mu_p / rho_p^3 [1/s^2]."""
        return self.mu_km3_s2 / self.distance_km**3

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Unit vectors (e1, e2, k_p) of the perturber's orbit plane, right-handed.

        Returns
        -------
        e1 : numpy.ndarray
            Direction of phase 0 (-): ``e1`` of the dataclass orthogonalised against the normal, or
            the x axis projected on the plane (y when x is within 0.9 of the normal).
        e2 : numpy.ndarray
            k_p x e1 (-).
        k : numpy.ndarray
            Unit normal of the orbit (-).

        Raises
        ------
        InputError
            If the given ``e1`` is parallel to the normal.
        """
        k = np.asarray(self.normal)
        if self.e1 is not None:
            a = np.asarray(self.e1, dtype=float)
        else:
            a = np.array([1.0, 0.0, 0.0]) if abs(k[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        e1 = a - np.dot(a, k) * k
        if np.linalg.norm(e1) < 1e-12:
            raise InputError("perturber e1 must not be parallel to its orbit normal")
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(k, e1)
        return e1, e2, k

    def position_km(self, t_s) -> np.ndarray:
        """Perturber position rho(t) = rho_p (cos theta e1 + sin theta e2), theta = n_p t + phase.

        Parameters
        ----------
        t_s : float or numpy.ndarray
            Time since the epoch (s).

        Returns
        -------
        numpy.ndarray
            Position from the primary's centre (km), shape (..., 3) for ``t_s`` of shape (...).
        """
        e1, e2, _ = self.basis()
        th = self.mean_motion_rad_s * np.asarray(t_s, dtype=float) + self.phase_rad
        return self.distance_km * (np.cos(th)[..., None] * e1 + np.sin(th)[..., None] * e2)


@dataclass(frozen=True)
class System:
    """A primary and an optional perturber."""

    primary: Primary
    perturber: Perturber | None = None

    def __post_init__(self) -> None:
        pt = self.perturber
        if isinstance(pt, Perturber) and pt.primary_mu_km3_s2 == 0.0:
            # the perturber's mean motion needs the primary's mu: without it n_p would be
            # sqrt(mu_p / rho^3), 0.6 % low for the Earth about the Moon
            object.__setattr__(
                self, "perturber", replace(pt, primary_mu_km3_s2=self.primary.mu_km3_s2)
            )

    def without_perturber(self) -> System:
        """The same primary with no perturber.

        Returns
        -------
        System
            A new system whose ``perturber`` is None.
        """
        return replace(self, perturber=None)


# --------------------------------------------------------------------------- presets


def moon() -> Primary:
    """The Moon with the LP165P field, degrees 2..7.

    mu = 4902.801056 km^3/s^2, R = 1738.0 km; J_n = -sqrt(2n+1) C_n0 from the normalised C_n0
    of LP165P.

    Returns
    -------
    Primary
        The preset ``"moon"``.

    References
    ----------
    Konopliv et al. 2001, "Recent gravity models as a result of the Lunar Prospector
    mission", Icarus 150, 1-18 (LP165P).
    """
    return Primary(
        name="moon",
        mu_km3_s2=4902.801056,
        radius_km=1738.0,
        zonal=(2.032366e-4, 8.475906e-6, -9.591929e-6, 7.154086e-7, -1.357772e-5, -2.177473e-5),
    )


def earth(primary_mu_km3_s2: float = 4902.801056) -> Perturber:
    """The Earth as the Moon's perturber.

    mu = 398600.4418 km^3/s^2, circular orbit of radius 384400 km in the Moon's equatorial plane
    (the paper's simplification), on +x at t = 0, moving counter-clockwise about +z; mean motion
    from mu + mu_Moon.

    Parameters
    ----------
    primary_mu_km3_s2 : float
        GM of the primary it circles (km^3/s^2), for the mean motion.

    Returns
    -------
    Perturber
        The preset ``"earth"``.

    References
    ----------
    IERS Conventions (2010), IERS Technical Note 36, table 1.1 (GM of the Earth); the paper's
    circular Earth, docs/physics.md section 1.
    """
    return Perturber(
        name="earth",
        mu_km3_s2=EARTH_MU_KM3_S2,
        distance_km=384400.0,
        primary_mu_km3_s2=primary_mu_km3_s2,
    )


def europa() -> Primary:
    """Europa: GM = 3202.739 km^3/s^2, R = 1562.6 km, J2 = 435.5e-6.

    Returns
    -------
    Primary
        The preset ``"europa"``.

    References
    ----------
    Jacobson 2003, JUP230 (GM); Anderson et al. 1998, Science 281 (J2, hydrostatic solution).
    """
    return Primary(name="europa", mu_km3_s2=3202.739, radius_km=1562.6, zonal=(435.5e-6,))


def jupiter_for_europa(primary_mu_km3_s2: float = 3202.739) -> Perturber:
    """Jupiter seen from Europa: GM = 126686534 km^3/s^2, circular orbit of radius 671100 km.

    Parameters
    ----------
    primary_mu_km3_s2 : float
        GM of Europa (km^3/s^2), for the mean motion.

    Returns
    -------
    Perturber
        Jupiter on Europa's semi-major axis, in Europa's equatorial plane.

    References
    ----------
    Jacobson 2003, JUP230.
    """
    return Perturber(
        name="jupiter",
        mu_km3_s2=126686534.0,
        distance_km=671100.0,
        primary_mu_km3_s2=primary_mu_km3_s2,
    )


def ganymede() -> Primary:
    """Ganymede: GM = 9887.834 km^3/s^2, R = 2631.2 km, J2 = 127.53e-6.

    Returns
    -------
    Primary
        The preset ``"ganymede"``.

    References
    ----------
    Jacobson 2003, JUP230 (GM); Anderson et al. 1996, Nature 384 (J2).
    """
    return Primary(name="ganymede", mu_km3_s2=9887.834, radius_km=2631.2, zonal=(127.53e-6,))


def jupiter_for_ganymede(primary_mu_km3_s2: float = 9887.834) -> Perturber:
    """Jupiter seen from Ganymede: circular orbit of radius 1070400 km.

    Parameters
    ----------
    primary_mu_km3_s2 : float
        GM of Ganymede (km^3/s^2), for the mean motion.

    Returns
    -------
    Perturber
        Jupiter (GM 126686534 km^3/s^2) on Ganymede's semi-major axis.

    References
    ----------
    Jacobson 2003, JUP230.
    """
    return Perturber(
        name="jupiter",
        mu_km3_s2=126686534.0,
        distance_km=1070400.0,
        primary_mu_km3_s2=primary_mu_km3_s2,
    )


def enceladus() -> Primary:
    """Enceladus: GM = 7.210443 km^3/s^2, R = 254.2 km, J2 = 5435.2e-6, J3 = -115.3e-6.

    Returns
    -------
    Primary
        The preset ``"enceladus"``.

    References
    ----------
    Iess et al. 2014, Science 344.
    """
    return Primary(
        name="enceladus", mu_km3_s2=7.210443, radius_km=254.2, zonal=(5435.2e-6, -115.3e-6)
    )


def saturn_for_enceladus(primary_mu_km3_s2: float = 7.210443) -> Perturber:
    """Saturn seen from Enceladus: GM = 37931207.7 km^3/s^2, circular orbit of radius 238042 km.

    Parameters
    ----------
    primary_mu_km3_s2 : float
        GM of Enceladus (km^3/s^2), for the mean motion.

    Returns
    -------
    Perturber
        Saturn on Enceladus' semi-major axis.

    References
    ----------
    Jacobson et al. 2006 (GM of Saturn).
    """
    return Perturber(
        name="saturn",
        mu_km3_s2=37931207.7,
        distance_km=238042.0,
        primary_mu_km3_s2=primary_mu_km3_s2,
    )


def titan() -> Primary:
    """Titan: GM = 8978.1382 km^3/s^2, R = 2575.0 km, J2 = 31.808e-6.

    Returns
    -------
    Primary
        The preset ``"titan"``.

    References
    ----------
    Iess et al. 2012, Science 337.
    """
    return Primary(name="titan", mu_km3_s2=8978.1382, radius_km=2575.0, zonal=(31.808e-6,))


def saturn_for_titan(primary_mu_km3_s2: float = 8978.1382) -> Perturber:
    """Saturn seen from Titan: circular orbit of radius 1221870 km.

    Parameters
    ----------
    primary_mu_km3_s2 : float
        GM of Titan (km^3/s^2), for the mean motion.

    Returns
    -------
    Perturber
        Saturn (GM 37931207.7 km^3/s^2) on Titan's semi-major axis.

    References
    ----------
    Jacobson et al. 2006 (GM of Saturn).
    """
    return Perturber(
        name="saturn",
        mu_km3_s2=37931207.7,
        distance_km=1221870.0,
        primary_mu_km3_s2=primary_mu_km3_s2,
    )


PRIMARY_PRESETS = {
    "moon": moon,
    "europa": europa,
    "ganymede": ganymede,
    "enceladus": enceladus,
    "titan": titan,
}

#: Default perturber of each primary preset.
PERTURBER_PRESETS = {
    "earth": earth,
    "jupiter-europa": jupiter_for_europa,
    "jupiter-ganymede": jupiter_for_ganymede,
    "saturn-enceladus": saturn_for_enceladus,
    "saturn-titan": saturn_for_titan,
}

DEFAULT_PERTURBER = {
    "moon": "earth",
    "europa": "jupiter-europa",
    "ganymede": "jupiter-ganymede",
    "enceladus": "saturn-enceladus",
    "titan": "saturn-titan",
}

#: The primary each perturber preset is measured around (its distance is that moon's orbit):
#: a preset around another primary would put the body at the wrong distance (Jupiter at the
#: Moon's 671 100 km, Europa's orbit radius).
PERTURBER_PRIMARY = {
    "earth": "moon",
    "jupiter-europa": "europa",
    "jupiter-ganymede": "ganymede",
    "saturn-enceladus": "enceladus",
    "saturn-titan": "titan",
}

#: Aliases accepted for perturber presets (``"jupiter"`` resolves by primary).
_PERTURBER_ALIASES = {
    "jupiter": {"europa": "jupiter-europa", "ganymede": "jupiter-ganymede"},
    "saturn": {"enceladus": "saturn-enceladus", "titan": "saturn-titan"},
}


def primary_preset(name: str) -> Primary:
    """Primary preset by name (case-insensitive): a key of :data:`PRIMARY_PRESETS`.

    Parameters
    ----------
    name : str
        ``"moon"``, ``"europa"``, ``"ganymede"``, ``"enceladus"`` or ``"titan"``.

    Returns
    -------
    Primary
        The preset body.

    Raises
    ------
    InputError
        For an unknown name.

    References
    ----------
    The sources in each preset's docstring.
    """
    try:
        return PRIMARY_PRESETS[name.lower()]()
    except KeyError:
        raise InputError(
            f"unknown primary preset {name!r}; choose one of {sorted(PRIMARY_PRESETS)}"
        ) from None


def perturber_preset(name: str, primary: Primary) -> Perturber | None:
    """Perturber preset by name for ``primary``.

    Parameters
    ----------
    name : str
        A key of :data:`PERTURBER_PRESETS`, ``"jupiter"``/``"saturn"`` (resolved by the
        primary), ``"default"`` (the primary's default perturber) or ``"none"``.
    primary : Primary
        The body it perturbs (its GM sets the mean motion).

    Returns
    -------
    Perturber | None
        The perturber, or None for ``"none"`` or a primary without a default.

    Raises
    ------
    InputError
        For an unknown name, or a preset measured around another primary
        (:data:`PERTURBER_PRIMARY`).

    References
    ----------
    The sources in each preset's docstring.
    """
    key = name.lower()
    if key == "none":
        return None
    if key == "default":
        key = DEFAULT_PERTURBER.get(primary.name, "none")
        if key == "none":
            return None
    if key in _PERTURBER_ALIASES:
        key = _PERTURBER_ALIASES[key].get(primary.name, key)
    if key not in PERTURBER_PRESETS:
        if key in _PERTURBER_ALIASES:
            around = sorted(_PERTURBER_ALIASES[key])
            raise InputError(
                f"perturber preset {name!r} is {key.capitalize()} seen from "
                f"{' or '.join(around)}, not from {primary.name}: choose "
                f"{DEFAULT_PERTURBER.get(primary.name, 'none')!r} (its default) or 'none'"
            )
        raise InputError(
            f"unknown perturber preset {name!r}; choose one of {sorted(PERTURBER_PRESETS) + ['none']}"
        )
    if PERTURBER_PRIMARY[key] != primary.name:
        raise InputError(
            f"perturber preset {name!r} is measured around {PERTURBER_PRIMARY[key]}, not "
            f"{primary.name}: choose {DEFAULT_PERTURBER.get(primary.name, 'none')!r} (its "
            "default) or 'none'"
        )
    return PERTURBER_PRESETS[key](primary.mu_km3_s2)


def system_preset(name: str = "moon", perturber: str = "default") -> System:
    """Primary preset with its default (or a named) perturber.

    Parameters
    ----------
    name : str
        Primary preset (:func:`primary_preset`), e.g. ``"moon"``.
    perturber : str
        Perturber preset (:func:`perturber_preset`), ``"default"`` or ``"none"``.

    Returns
    -------
    System
        E.g. ``system_preset("moon")``: LP165P J2..J7 and the circular Earth.

    References
    ----------
    The sources in each preset's docstring.
    """
    p = primary_preset(name)
    return System(p, perturber_preset(perturber, p))
