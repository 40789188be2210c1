"""The dumbbell tether: end masses, a uniform cable, its inertia and its mass nodes.

Conventions (docs/physics.md sections 0-1): the rod runs from end mass m1 to end mass m2 along
the unit vector u; ``xi`` is the distance from m1 along the rod, the centre of
mass (CoM) sits at ``xi_c``; ``s = xi - xi_c`` is the signed distance from the
CoM. Lengths in km, masses in kg, spin rate in rad/s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..core.errors import InputError

__all__ = ["Tether", "cable_nodes_needed"]


@dataclass(frozen=True)
class Tether:
    """Rigid dumbbell tether (two end masses on a uniform cable).

    Attributes
    ----------
    length_km : float
        Cable length L [km] (> 0).
    mass1_kg, mass2_kg : float
        End masses m1, m2 [kg] (> 0).
    cable_mass_kg : float
        Cable mass m_c [kg] (>= 0), spread uniformly along the cable.
    spin_rate_rad_s : float
        Spin rate Omega_perp [rad/s] (> 0) about the rotation-plane normal h.
    """

    length_km: float
    mass1_kg: float = 500.0
    mass2_kg: float = 500.0
    cable_mass_kg: float = 0.0
    spin_rate_rad_s: float = 2 * math.pi / 600.0

    def __post_init__(self) -> None:
        for name in ("length_km", "mass1_kg", "mass2_kg", "spin_rate_rad_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f"tether {name} must be a positive number, got {v!r}")
        v = self.cable_mass_kg
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            raise InputError(f"tether cable_mass_kg must be a non-negative number, got {v!r}")
        from ..core.validation import check_limit, check_tether

        check_limit("end_mass_kg", self.mass1_kg, "tether mass1_kg")
        check_limit("end_mass_kg", self.mass2_kg, "tether mass2_kg")
        check_limit("cable_mass_kg", self.cable_mass_kg, "tether cable_mass_kg")
        check_tether(self.length_km, self.spin_rate_rad_s, max(abs(s) for s in self.end_offsets_km))

    # ---------------------------------------------------------------- constructors
    @classmethod
    def from_period(cls, length_km: float, spin_period_s: float, **kw) -> Tether:
        """Tether spinning with a given period (Omega_perp = 2 pi / period).

        Parameters
        ----------
        length_km : float
            Cable length L (km).
        spin_period_s : float
            Spin period 2 pi / Omega_perp (s), > 0.
        **kw
            The other fields of :class:`Tether` (``mass1_kg``, ``mass2_kg``, ``cable_mass_kg``).

        Returns
        -------
        Tether
            The tether, validated as by its constructor.

        Raises
        ------
        InputError
            For a non-finite or non-positive period (and, from the constructor, bad fields).
        """
        if not (math.isfinite(spin_period_s) and spin_period_s > 0):
            raise InputError(
                f"tether spin period must be a positive number, got {spin_period_s!r} s"
            )
        return cls(length_km=length_km, spin_rate_rad_s=2 * math.pi / spin_period_s, **kw)

    def with_length(self, length_km: float) -> Tether:
        """The same tether with another cable length (masses and spin rate kept).

        Parameters
        ----------
        length_km : float
            New cable length L (km).

        Returns
        -------
        Tether
            A new, validated tether.
        """
        return replace(self, length_km=length_km)

    # ---------------------------------------------------------------- mass properties
    @property
    def spin_period_s(self) -> float:
        """Spin period 2 pi / Omega_perp (s)."""
        return 2 * math.pi / self.spin_rate_rad_s

    @property
    def total_mass_kg(self) -> float:
        """M = m1 + m2 + m_c [kg]."""
        return self.mass1_kg + self.mass2_kg + self.cable_mass_kg

    @property
    def com_from_mass1_km(self) -> float:
        """xi_c = (m2 L + m_c L/2) / M: CoM distance from m1 along the rod [km]."""
        L = self.length_km
        return (self.mass2_kg * L + 0.5 * self.cable_mass_kg * L) / self.total_mass_kg

    @property
    def end_offsets_km(self) -> tuple[float, float]:
        """(s1, s2): signed distances of m1 and m2 from the CoM along u [km]."""
        xc = self.com_from_mass1_km
        return -xc, self.length_km - xc

    @property
    def inertia_kg_km2(self) -> float:
        """I about the CoM, perpendicular to the rod [kg km^2].

        I = m1 s1^2 + m2 s2^2 + m_c (L^2/3 - L xi_c + xi_c^2) (uniform cable).
        """
        L, xc = self.length_km, self.com_from_mass1_km
        s1, s2 = self.end_offsets_km
        return (
            self.mass1_kg * s1**2
            + self.mass2_kg * s2**2
            + self.cable_mass_kg * (L**2 / 3 - L * xc + xc**2)
        )

    @property
    def sigma(self) -> float:
        """sigma = I / (M L^2) (1/4 for equal end masses on a massless cable)."""
        return self.inertia_kg_km2 / (self.total_mass_kg * self.length_km**2)

    @property
    def inertia_per_mass_km2(self) -> float:
        """I / M = sigma L^2 [km^2]: the tether's 'extra oblateness' 2 J2 R^2 -> 2 J2 R^2 + sigma L^2."""
        return self.inertia_kg_km2 / self.total_mass_kg

    @property
    def reduced_mass_kg(self) -> float:
        """m* = m1 m2 / (m1 + m2) of the end masses [kg]."""
        return self.mass1_kg * self.mass2_kg / (self.mass1_kg + self.mass2_kg)

    @property
    def spin_angular_momentum_per_mass_km2_s(self) -> float:
        """I Omega_perp / M [km^2/s]."""
        return self.inertia_per_mass_km2 * self.spin_rate_rad_s

    def centrifugal_tension_n(self) -> tuple[float, float]:
        """Cable tension at the two attachment points from the spin alone.

        T_j = m_j |s_j| Omega_perp^2, with the factor 1e3 from kg km/s^2 to N.

        Returns
        -------
        tuple[float, float]
            Tension at m1 and at m2 (N).
        """
        s1, s2 = self.end_offsets_km
        w2 = self.spin_rate_rad_s**2
        return (1e3 * self.mass1_kg * abs(s1) * w2, 1e3 * self.mass2_kg * abs(s2) * w2)

    # ---------------------------------------------------------------- quadrature
    def mass_nodes(
        self, n_cable: int | None = None, r_min_km: float | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Mass nodes along the rod for the force and torque integrals (docs/physics.md section 3).

        The end masses are point nodes; the cable integral uses ``n_cable`` Gauss-Legendre nodes
        (chosen by :func:`cable_nodes_needed` when None, which needs ``r_min_km``). A massless
        cable gives only the two end nodes.

        Parameters
        ----------
        n_cable : int | None
            Gauss-Legendre nodes on the cable; None: the smallest count that reaches round-off
            at distance ``r_min_km``.
        r_min_km : float | None
            Smallest distance from the primary's centre the rod comes to (km), used when
            ``n_cable`` is None (typically the primary's radius).

        Returns
        -------
        s_km : numpy.ndarray
            Signed positions of the nodes from the CoM along u (km).
        fraction : numpy.ndarray
            Mass fraction m_j / M of each node (-), summing to 1.

        Raises
        ------
        ValueError
            If the cable has mass and neither ``n_cable`` nor ``r_min_km`` is given.
        """
        s1, s2 = self.end_offsets_km
        M = self.total_mass_kg
        s = [s1, s2]
        f = [self.mass1_kg / M, self.mass2_kg / M]
        if self.cable_mass_kg > 0:
            if n_cable is None:
                if r_min_km is None:
                    raise ValueError("give n_cable or r_min_km")
                n_cable = cable_nodes_needed(self.length_km, r_min_km)
            x, w = np.polynomial.legendre.leggauss(n_cable)
            s += list(0.5 * (s1 + s2) + 0.5 * (s2 - s1) * x)
            f += list(0.5 * w * self.cable_mass_kg / M)
        return np.asarray(s, dtype=float), np.asarray(f, dtype=float)


def cable_nodes_needed(length_km: float, r_min_km: float, rtol: float = 1e-17) -> int:
    """Gauss-Legendre nodes for the cable integral of g(r + s u).

    g is analytic in s with radius of convergence ~ r; an n-node rule is exact to degree
    2n - 1, so its relative error is of order (L / (2 r))^(2n). The smallest n (>= 2, at most
    64) with that bound below ``rtol`` is returned; the convergence is verified in the tests.

    Parameters
    ----------
    length_km : float
        Cable length L (km).
    r_min_km : float
        Smallest distance of the rod's centre from the primary's centre (km).
    rtol : float
        Relative error bound wanted (-).

    Returns
    -------
    int
        Number of nodes n.

    Raises
    ------
    InputError
        If L >= 2 r_min (the field is not analytic along the rod).

    References
    ----------
    Gauss-Legendre error for analytic integrands: Trefethen, SIAM Review 50 (2008), 67-87;
    docs/physics.md section 3.
    """
    q = length_km / (2.0 * r_min_km)
    if q >= 1:
        raise InputError(
            f"tether length {length_km} km is not small against the distance {r_min_km} km"
        )
    n = 2
    while q ** (2 * n) > rtol and n < 64:
        n += 1
    return n


#: rod length standing for a point mass in the models that integrate a spin axis (the averaged
#: models, the frozen tools): sigma L^2 ~ 1e-19 km^2, so its loads vanish to round-off [km]
POINT_MASS_ROD_LENGTH_KM = 1e-9
