"""The elastic line: its cable, its steady stretch when it spins, and the stretched rigid rod.

A cable of a :class:`~tetherdyn.tether.materials.Material` and diameter d has cross-section
A = pi d^2 / 4, line density mu0 = rho A (per unit *unstretched* length) and axial stiffness EA;
the tension of a linear-elastic line is T = EA eps, eps = ds/dp - 1 (p: unstretched arc length
from m1, s: stretched). Spinning at Omega in free space, the line is straight and steady where

    dx/dp = 1 + T/EA,   dT/dp = -mu0 Omega^2 x,   T(0) = -m1 Omega^2 x(0),  T(L0) = m2 Omega^2 x(L0)

(x: distance from the centre of mass along the line). With k^2 = mu0 Omega^2 / EA this is
x = A cos kp + B sin(kp)/k, a closed form (docs/physics.md section 13). The lumped version (two
end masses and N beads on N + 1 Kelvin-Voigt segments, :class:`BeadLine`) is solved by one
tridiagonal system. :class:`StretchedTether` is the rigid rod of the stretched line (its length,
its mass distribution and so its inertia) for the rigid full model, the averaged models and the
frozen tools. SI units inside the solvers, km at the doors.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InputError
from ..core.validation import PHYSICAL_LIMITS, check_limit
from .materials import Material
from .properties import Tether

__all__ = [
    "Cable",
    "ElasticTether",
    "SteadyLine",
    "BeadLine",
    "StretchedTether",
    "MAX_BEADS",
    "CABLE_MASS_RTOL",
    "check_beads",
    "cable_from",
    "segment_tension",
]

#: most beads a line may have (state 6 (N + 2) in the full model; modes of 4 (N + 1) states;
#: the row ``beads`` of tetherdyn.core.validation.PHYSICAL_LIMITS)
MAX_BEADS = int(PHYSICAL_LIMITS["beads"].high)
#: a given ``cable_mass_kg`` may differ from rho A L0 by at most this fraction
CABLE_MASS_RTOL = 0.01


def check_beads(beads, where: str = "beads") -> int:
    """``beads`` as an int, if it is a whole number in 1..:data:`MAX_BEADS`.

    Parameters
    ----------
    beads : int
        Number of cable beads N (-).
    where : str
        Name of the setting in the error message.

    Returns
    -------
    int
        ``int(beads)``.

    Raises
    ------
    InputError
        Not a whole number, below 1 or above :data:`MAX_BEADS`.
    """
    if isinstance(beads, bool) or not isinstance(beads, (int, float)) or beads != int(beads):
        raise InputError(f"{where} must be a whole number, got {beads!r}")
    if not 1 <= beads <= MAX_BEADS:
        raise InputError(
            f"{where} must lie in 1..{MAX_BEADS}, got {int(beads)}: {PHYSICAL_LIMITS['beads'].reason}"
        )
    return int(beads)


@dataclass(frozen=True)
class Cable:
    """A round cable of a material.

    Attributes
    ----------
    material : Material
        Its material.
    diameter_mm : float
        Diameter d (mm), in the row ``diameter_mm`` of :data:`tetherdyn.core.validation.PHYSICAL_LIMITS`.
    """

    material: Material
    diameter_mm: float

    def __post_init__(self) -> None:
        d = self.diameter_mm
        if isinstance(d, bool) or not isinstance(d, (int, float)):
            raise InputError(f"tether diameter_mm must be a number, got {d!r}")
        check_limit("diameter_mm", d, "tether diameter_mm")

    @property
    def area_m2(self) -> float:
        """Cross-section pi d^2 / 4 (m^2)."""
        return math.pi * (1e-3 * self.diameter_mm) ** 2 / 4

    @property
    def linear_density_kg_m(self) -> float:
        """Mass per unit unstretched length mu0 = rho A (kg/m)."""
        return self.material.density_kg_m3 * self.area_m2

    @property
    def axial_stiffness_n(self) -> float:
        """EA (N)."""
        return self.material.young_modulus_gpa * 1e9 * self.area_m2

    def mass_kg(self, cut_length_km: float) -> float:
        """Cable mass mu0 L0 (kg) of a cut length.

        Parameters
        ----------
        cut_length_km : float
            Unstretched length L0 (km).

        Returns
        -------
        float
            The mass (kg).
        """
        return self.linear_density_kg_m * 1e3 * cut_length_km


def cable_from(
    material: str | None = None,
    young_modulus_gpa: float | None = None,
    density_kg_m3: float | None = None,
    diameter_mm: float | None = None,
) -> Cable | None:
    """The cable of a material's name (or a modulus and density) and a diameter; None if none.

    The one rule for the options and keys that give a line (scenario ``[tether]``, the frozen
    tools, ``tether modes``).

    Parameters
    ----------
    material : str | None
        A key of :data:`tetherdyn.tether.materials.MATERIALS`.
    young_modulus_gpa : float | None
        Or the line's Young's modulus (GPa), with ``density_kg_m3``.
    density_kg_m3 : float | None
        Its density (kg/m^3).
    diameter_mm : float | None
        The diameter (mm).

    Returns
    -------
    Cable | None
        None when nothing is given.

    Raises
    ------
    InputError
        A material and a modulus both, a modulus without a density (or the reverse), a
        material without a diameter (or the reverse), an unknown material, numbers outside
        their rows of :data:`tetherdyn.core.validation.PHYSICAL_LIMITS`.
    """
    from .materials import custom_material
    from .materials import material as named

    given_e = (young_modulus_gpa is not None, density_kg_m3 is not None)
    if material is None and not any(given_e) and diameter_mm is None:
        return None
    if material is not None and any(given_e):
        raise InputError("give material or young_modulus_gpa + density_kg_m3, not both")
    if material is None and not all(given_e):
        raise InputError(
            "young_modulus_gpa and density_kg_m3 go together (or a material)"
            if any(given_e)
            else "diameter_mm needs material (or young_modulus_gpa + density_kg_m3)"
        )
    if diameter_mm is None:
        raise InputError("a material needs diameter_mm (the cable's diameter)")
    for key, v in (("young_modulus_gpa", young_modulus_gpa), ("density_kg_m3", density_kg_m3)):
        if v is not None:  # a user's numbers (the classes take the tests' limits too)
            if isinstance(v, bool):
                raise InputError(f"{key} must be a number, got {v!r}")
            check_limit(key, v, key)
    mat = (
        named(material)
        if material is not None
        else custom_material(young_modulus_gpa, density_kg_m3)
    )
    return Cable(mat, diameter_mm)


@dataclass(frozen=True)
class SteadyLine:
    """The steady spinning continuum line (closed form, module docstring; SI inside).

    Attributes
    ----------
    cut_length_m : float
        L0 (m).
    coef_a_m, coef_b : float
        x(p) = A cos kp + B sin(kp)/k (A in m, B dimensionless).
    k_per_m : float
        k = sqrt(mu0 Omega^2 / EA) (1/m).
    ea_n, mu0_kg_m, spin_rate_rad_s, mass1_kg, mass2_kg : float
        The line's constants.
    """

    cut_length_m: float
    coef_a_m: float
    coef_b: float
    k_per_m: float
    ea_n: float
    mu0_kg_m: float
    spin_rate_rad_s: float
    mass1_kg: float
    mass2_kg: float

    def _cs(self, p_m):
        k = self.k_per_m
        p = np.asarray(p_m, float)
        return np.cos(k * p), p * np.sinc(k * p / np.pi)  # cos kp, sin(kp)/k (-> p as k -> 0)

    def position_m(self, p_m):
        """x(p): distance of the material point p from the CoM along the line (m).

        Parameters
        ----------
        p_m : array_like
            Unstretched arc length from m1 (m), in [0, L0].

        Returns
        -------
        numpy.ndarray
            x (m), negative on m1's side.
        """
        c, s = self._cs(p_m)
        return self.coef_a_m * c + self.coef_b * s

    def tension_n(self, p_m):
        """T(p) = EA (dx/dp - 1) (N).

        Parameters
        ----------
        p_m : array_like
            Unstretched arc length from m1 (m).

        Returns
        -------
        numpy.ndarray
            Tension (N).
        """
        c, s = self._cs(p_m)
        dx = -self.coef_a_m * self.k_per_m**2 * s + self.coef_b * c
        return self.ea_n * (dx - 1.0)

    @property
    def end_positions_m(self) -> tuple[float, float]:
        """(x(0), x(L0)): m1 and m2 from the CoM (m)."""
        return float(self.position_m(0.0)), float(self.position_m(self.cut_length_m))

    @property
    def stretched_length_m(self) -> float:
        """End-to-end length x(L0) - x(0) (m)."""
        a, b = self.end_positions_m
        return b - a

    @property
    def max_tension_n(self) -> float:
        """Largest tension (N): at the CoM, where dT/dp = -mu0 Omega^2 x = 0."""
        k, A, B = self.k_per_m, self.coef_a_m, self.coef_b
        p = math.atan2(-A * k, B) / k if k > 0 else -A / B
        p = min(max(p, 0.0), self.cut_length_m)
        return float(self.tension_n(p))

    @property
    def max_strain(self) -> float:
        """Largest strain T_max / EA (-)."""
        return self.max_tension_n / self.ea_n

    def cable_nodes(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """Gauss-Legendre nodes of the cable in p: positions x(p_i) (m) and masses (kg).

        Parameters
        ----------
        n : int
            Number of nodes.

        Returns
        -------
        x_m : numpy.ndarray
            Node positions from the CoM (m).
        mass_kg : numpy.ndarray
            Node masses mu0 w_i L0 / 2 (kg), summing to the cable mass.
        """
        t, w = np.polynomial.legendre.leggauss(n)
        p = 0.5 * self.cut_length_m * (t + 1.0)
        return self.position_m(p), 0.5 * self.cut_length_m * self.mu0_kg_m * w

    @property
    def inertia_kg_m2(self) -> float:
        """Moment of inertia about the CoM, perpendicular to the line (kg m^2)."""
        x1, x2 = self.end_positions_m
        xc, mc = self.cable_nodes(64)  # x(p) is a sinusoid with k L0 < pi: exact to round-off
        return self.mass1_kg * x1**2 + self.mass2_kg * x2**2 + float(np.dot(mc, xc**2))


@dataclass(frozen=True)
class BeadLine:
    """The steady lumped line: end masses and N beads on N + 1 segments (SI).

    Node i = 0 is m1, i = N + 1 is m2; the cable mass is lumped half a segment to each end of
    each segment (beads mu0 l0, end nodes m_j + mu0 l0 / 2 with l0 = L0 / (N + 1)).

    Attributes
    ----------
    mass_kg : numpy.ndarray
        Node masses (kg), (N + 2,).
    position_m : numpy.ndarray
        Steady positions from the CoM along the line (m), (N + 2,).
    tension_n : numpy.ndarray
        Segment tensions (N), (N + 1,).
    rest_length_m : float
        Unstretched segment length l0 (m).
    ea_n : float
        EA (N).
    spin_rate_rad_s : float
        Omega (rad/s).
    """

    mass_kg: np.ndarray
    position_m: np.ndarray
    tension_n: np.ndarray
    rest_length_m: float
    ea_n: float
    spin_rate_rad_s: float

    @property
    def beads(self) -> int:
        """N (-)."""
        return len(self.mass_kg) - 2

    @property
    def segment_length_m(self) -> np.ndarray:
        """Stretched segment lengths (m), (N + 1,)."""
        return np.diff(self.position_m)

    @property
    def stretched_length_m(self) -> float:
        """End-to-end length (m)."""
        return float(self.position_m[-1] - self.position_m[0])

    @property
    def highest_axial_mode_rad_s(self) -> float:
        """Highest axial (segment) mode of the chain, free-free, gravity-free and spin-free (rad/s).

        The square root of the largest eigenvalue of M^-1 K (K: the chain's axial stiffness,
        EA / l0 per segment); sets the damping coefficient (:meth:`ElasticTether.damping_n_s`) and
        the explicit step limit of the full model.
        """
        k = self.ea_n / self.rest_length_m
        n = len(self.mass_kg)
        K = np.zeros((n, n))
        for j in range(n - 1):
            K[j, j] += k
            K[j + 1, j + 1] += k
            K[j, j + 1] -= k
            K[j + 1, j] -= k
        m = 1.0 / np.sqrt(self.mass_kg)
        return float(np.sqrt(np.linalg.eigvalsh(m[:, None] * K * m[None, :])[-1]))


@dataclass(frozen=True)
class ElasticTether:
    """An elastic spinning line: cut length, end masses, spin rate and cable.

    Attributes
    ----------
    cut_length_km : float
        Unstretched (cut) length L0 (km).
    mass1_kg, mass2_kg : float
        End masses (kg), > 0 (0 allowed for the free string of the mode tests).
    spin_rate_rad_s : float
        Spin rate Omega (rad/s), > 0.
    cable : Cable
        The cable.
    """

    cut_length_km: float
    mass1_kg: float
    mass2_kg: float
    spin_rate_rad_s: float
    cable: Cable

    def __post_init__(self) -> None:
        for key in ("cut_length_km", "spin_rate_rad_s"):
            v = getattr(self, key)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise InputError(f"tether {key} must be a positive number, got {v!r}")
        for key in ("mass1_kg", "mass2_kg"):
            v = getattr(self, key)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise InputError(f"tether {key} must be a non-negative number, got {v!r}")

    @classmethod
    def from_tether(
        cls, tether: Tether, cable: Cable, cable_mass_kg: float | None = None
    ) -> ElasticTether:
        """The elastic line of a rigid tether's cut length, masses and spin, with a cable.

        Parameters
        ----------
        tether : Tether
            Its ``length_km`` is the cut length L0; its ``cable_mass_kg`` is ignored (derived).
        cable : Cable
            Material and diameter.
        cable_mass_kg : float | None
            A cable mass given as well (kg): refused if it differs from rho A L0 by more than
            :data:`CABLE_MASS_RTOL`.

        Returns
        -------
        ElasticTether
            The line.

        Raises
        ------
        InputError
            A given cable mass that disagrees with the derived one.
        """
        line = cls(
            tether.length_km, tether.mass1_kg, tether.mass2_kg, tether.spin_rate_rad_s, cable
        )
        if cable_mass_kg is not None and cable_mass_kg > 0:
            derived = line.cable_mass_kg
            if abs(cable_mass_kg - derived) > CABLE_MASS_RTOL * derived:
                raise InputError(
                    f"[tether] cable_mass_kg = {cable_mass_kg:g} kg disagrees with the "
                    f"{derived:.4g} kg of {cable.diameter_mm:g} mm of {cable.material.name} over "
                    f"{tether.length_km:g} km by {100 * (cable_mass_kg / derived - 1):+.2f} % "
                    f"(more than {100 * CABLE_MASS_RTOL:g} %): drop it or fix it"
                )
        return line

    # ------------------------------------------------------------------ derived
    @property
    def cable_mass_kg(self) -> float:
        """mu0 L0 (kg)."""
        return self.cable.mass_kg(self.cut_length_km)

    @property
    def total_mass_kg(self) -> float:
        """m1 + m2 + m_c (kg)."""
        return self.mass1_kg + self.mass2_kg + self.cable_mass_kg

    @property
    def spin_period_s(self) -> float:
        """2 pi / Omega (s)."""
        return 2 * math.pi / self.spin_rate_rad_s

    def with_cut_length(self, cut_length_km: float) -> ElasticTether:
        """The same line cut to another length.

        Parameters
        ----------
        cut_length_km : float
            L0 (km).

        Returns
        -------
        ElasticTether
            The new line.
        """
        return ElasticTether(
            cut_length_km, self.mass1_kg, self.mass2_kg, self.spin_rate_rad_s, self.cable
        )

    def steady(self, check_strength: bool = True) -> SteadyLine:
        """The steady spinning continuum line (module docstring).

        Parameters
        ----------
        check_strength : bool
            Refuse a strain past the material's breaking strain.

        Returns
        -------
        SteadyLine
            The closed-form solution.

        Raises
        ------
        InputError
            No taut steady state (the line's own spin load beats its stiffness), or a strain past
            breaking (the message says by how much).
        """
        line = _steady(self)
        if check_strength:
            self.check_strain(line.max_strain)
        return line

    def check_strain(self, strain: float) -> None:
        """Refuse a strain past the material's breaking strain.

        Parameters
        ----------
        strain : float
            The largest strain of the line (-).

        Raises
        ------
        InputError
            When ``strain`` exceeds the breaking strain (the message says by how much).
        """
        mat = self.cable.material
        eb = mat.breaking_strain
        if strain > eb:
            raise InputError(
                f"the line breaks: strain {100 * strain:.3g} % exceeds the breaking strain "
                f"{100 * eb:.3g} % of {mat.name} by {100 * (strain - eb):.3g} % (a factor "
                f"{strain / eb:.3g}; tension {strain * self.cable.axial_stiffness_n:.4g} N, "
                f"breaking {eb * self.cable.axial_stiffness_n:.4g} N): thicken the line, slow "
                "the spin or lighten the end masses"
            )

    def beads(self, n_beads: int) -> BeadLine:
        """The steady lumped line of ``n_beads`` beads (one tridiagonal solve).

        Parameters
        ----------
        n_beads : int
            N, in 1..:data:`MAX_BEADS` (0 allowed here: the two end masses on one segment).

        Returns
        -------
        BeadLine
            Masses, steady positions and segment tensions.

        Raises
        ------
        InputError
            A bead count out of range, or no taut steady state.
        """
        if n_beads != 0:
            n_beads = check_beads(n_beads)
        return _beads(self, int(n_beads))

    def damping_n_s(self, damping_ratio: float, n_beads: int) -> float:
        """Kelvin-Voigt coefficient eta (N s) of the segment law T = EA eps + eta d(eps)/dt.

        Stiffness-proportional damping: mode i has damping ratio zeta_i = (eta / EA) omega_i / 2,
        so ``damping_ratio`` at the highest axial mode omega_max of the chain gives
        eta = 2 zeta EA / omega_max (docs/decisions.md, "The elastic tether").

        Parameters
        ----------
        damping_ratio : float
            zeta of the highest segment mode (-), >= 0.
        n_beads : int
            N.

        Returns
        -------
        float
            eta (N s).

        Raises
        ------
        InputError
            A negative or non-finite damping ratio.
        """
        if isinstance(damping_ratio, bool):
            raise InputError(f"[tether] damping_ratio must be a number, got {damping_ratio!r}")
        z = check_limit("damping_ratio", damping_ratio, "[tether] damping_ratio")
        if z == 0:
            return 0.0
        w = self.beads(n_beads).highest_axial_mode_rad_s
        return 2.0 * z * self.cable.axial_stiffness_n / w

    def stretched_tether(self) -> StretchedTether:
        """The rigid rod of the stretched line (length, mass distribution, inertia at Omega).

        Returns
        -------
        StretchedTether
            A :class:`~tetherdyn.tether.properties.Tether` whose length is the stretched length.
        """
        st = self.steady()
        return StretchedTether(
            length_km=st.stretched_length_m * 1e-3,
            mass1_kg=self.mass1_kg,
            mass2_kg=self.mass2_kg,
            cable_mass_kg=self.cable_mass_kg,
            spin_rate_rad_s=self.spin_rate_rad_s,
            elastic=self,
        )

    def cut_length_for(self, stretched_length_km: float) -> float:
        """The cut length L0 whose steady stretched length is ``stretched_length_km``.

        Parameters
        ----------
        stretched_length_km : float
            Wanted end-to-end length at the spin rate (km).

        Returns
        -------
        float
            L0 (km).

        Raises
        ------
        InputError
            No cut length gives it (the line would break or has no steady state).
        """
        from scipy.optimize import brentq

        target = float(stretched_length_km)

        def f(L0):
            return _steady(self.with_cut_length(L0)).stretched_length_m * 1e-3 - target

        lo = (
            target / (1 + self.cable.material.breaking_strain)
            if math.isfinite(self.cable.material.breaking_strain)
            else 0.5 * target
        )
        lo = max(lo, 1e-3 * target)  # the line cannot stretch past its breaking strain
        if f(lo) > 0:
            raise InputError(f"no cut length stretches to {target:g} km")
        L0 = brentq(f, lo, target, xtol=1e-13 * target, rtol=1e-15)
        self.with_cut_length(L0).steady()  # refuses a line that breaks
        return float(L0)


@functools.lru_cache(maxsize=512)
def _steady(line: ElasticTether) -> SteadyLine:
    c = line.cable
    EA, mu0 = c.axial_stiffness_n, c.linear_density_kg_m
    W2 = line.spin_rate_rad_s**2
    L0 = 1e3 * line.cut_length_km
    m1, m2 = line.mass1_kg, line.mass2_kg
    k = math.sqrt(mu0 * W2 / EA)
    cL = math.cos(k * L0)
    sL = L0 * float(np.sinc(k * L0 / np.pi))
    # T(0) = -m1 W2 x(0):  m1 W2 A + EA B = EA
    # T(L0) = m2 W2 x(L0): (-EA k^2 sL - m2 W2 cL) A + (EA cL - m2 W2 sL) B = EA
    M = np.array([[m1 * W2, EA], [-EA * k * k * sL - m2 * W2 * cL, EA * cL - m2 * W2 * sL]])
    try:
        A, B = np.linalg.solve(M, [EA, EA])
    except np.linalg.LinAlgError:
        A = B = math.nan
    st = SteadyLine(L0, float(A), float(B), k, EA, mu0, line.spin_rate_rad_s, m1, m2)
    T = st.tension_n(np.linspace(0.0, L0, 257))
    if not (np.all(np.isfinite(T)) and np.all(T >= -1e-9 * EA) and k * L0 < math.pi):
        pull = max(m1, m2) * W2 * 0.5 * L0  # the end masses' pull at the cut length [N]
        eb = c.material.breaking_strain
        if math.isfinite(eb):
            raise InputError(
                f"the line breaks: spinning at {line.spin_period_s:.4g} s it has no taut steady "
                f"state (the end masses alone pull {pull:.4g} N, the line's EA is {EA:.4g} N); "
                f"its breaking tension {eb * EA:.4g} N is exceeded by a factor above "
                f"{pull / (eb * EA):.3g}: thicken the line, slow the spin or lighten the end masses"
            )
        raise InputError(
            f"no taut steady state: a {line.cut_length_km:g} km line of {c.material.name} "
            f"spinning at {line.spin_period_s:.4g} s stretches without bound (k L0 = {k * L0:.3g}); "
            "stiffen it or slow the spin"
        )
    return st


@functools.lru_cache(maxsize=256)
def _beads(line: ElasticTether, n: int) -> BeadLine:
    from scipy.linalg import solve_banded

    c = line.cable
    EA, mu0 = c.axial_stiffness_n, c.linear_density_kg_m
    W2 = line.spin_rate_rad_s**2
    L0 = 1e3 * line.cut_length_km
    l0 = L0 / (n + 1)
    m = np.full(n + 2, mu0 * l0)
    m[0] = line.mass1_kg + 0.5 * mu0 * l0
    m[-1] = line.mass2_kg + 0.5 * mu0 * l0
    kk = EA / l0
    # node i: T_i - T_{i-1} + m_i W2 x_i = 0, T_j = kk (x_{j+1} - x_j) - EA
    diag = m * W2 - 2 * kk
    diag[0] += kk
    diag[-1] += kk
    ab = np.zeros((3, n + 2))
    ab[0, 1:] = kk
    ab[1] = diag
    ab[2, :-1] = kk
    rhs = np.zeros(n + 2)
    rhs[0], rhs[-1] = EA, -EA
    x = solve_banded((1, 1), ab, rhs)
    T = kk * np.diff(x) - EA
    if not (np.all(np.isfinite(x)) and np.all(T > 0) and np.all(np.diff(x) > 0)):
        raise InputError(
            f"no taut steady state of the {n}-bead line (spin {line.spin_period_s:.4g} s): "
            "stiffen it or slow the spin"
        )
    return BeadLine(m, x, T, l0, EA, line.spin_rate_rad_s)


@dataclass(frozen=True)
class StretchedTether(Tether):
    """The rigid rod of a stretched line (:meth:`ElasticTether.stretched_tether`).

    ``length_km`` is the stretched end-to-end length; the cable mass sits where the steady line
    puts it (denser near the ends, where it stretches less), so the CoM, the inertia and the
    mass nodes are those of the line. :meth:`with_length` keeps the material and finds the cut
    length that stretches to the new length.

    Attributes
    ----------
    elastic : ElasticTether
        The line (cut length, cable).
    """

    elastic: ElasticTether | None = field(default=None)

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.elastic is None:
            raise InputError("a StretchedTether needs its elastic line")

    @property
    def cut_length_km(self) -> float:
        """The unstretched (cut) length L0 (km)."""
        return self.elastic.cut_length_km

    @property
    def steady_line(self) -> SteadyLine:
        """The steady line (:class:`SteadyLine`)."""
        return self.elastic.steady(check_strength=False)

    @property
    def com_from_mass1_km(self) -> float:
        """CoM distance from m1 along the rod (km)."""
        return -1e-3 * self.steady_line.end_positions_m[0]

    @property
    def end_offsets_km(self) -> tuple[float, float]:
        """(s1, s2): m1 and m2 from the CoM (km)."""
        a, b = self.steady_line.end_positions_m
        return 1e-3 * a, 1e-3 * b

    @property
    def inertia_kg_km2(self) -> float:
        """I about the CoM of the stretched mass distribution (kg km^2)."""
        return 1e-6 * self.steady_line.inertia_kg_m2

    @property
    def max_tension_n(self) -> float:
        """Largest steady tension (N)."""
        return self.steady_line.max_tension_n

    def with_length(self, length_km: float) -> StretchedTether:
        """The same line cut so that it stretches to ``length_km``.

        Parameters
        ----------
        length_km : float
            Stretched length (km).

        Returns
        -------
        StretchedTether
            The new rod.
        """
        return self.elastic.with_cut_length(
            self.elastic.cut_length_for(length_km)
        ).stretched_tether()

    def mass_nodes(self, n_cable: int | None = None, r_min_km: float | None = None):
        """Mass nodes of the stretched line: end masses, then Gauss-Legendre nodes in p.

        Parameters
        ----------
        n_cable : int | None
            Gauss-Legendre nodes on the cable; None: :func:`tetherdyn.tether.properties.cable_nodes_needed`.
        r_min_km : float | None
            Smallest distance from the primary's centre (km), used when ``n_cable`` is None.

        Returns
        -------
        s_km : numpy.ndarray
            Node positions from the CoM along u (km).
        fraction : numpy.ndarray
            Mass fractions (-), summing to 1.

        Raises
        ------
        ValueError
            Neither ``n_cable`` nor ``r_min_km`` given.
        """
        from .properties import cable_nodes_needed

        if n_cable is None:
            if r_min_km is None:
                raise ValueError("give n_cable or r_min_km")
            n_cable = cable_nodes_needed(self.length_km, r_min_km)
        M = self.total_mass_kg
        s1, s2 = self.end_offsets_km
        xc, mc = self.steady_line.cable_nodes(n_cable)
        s = np.concatenate([[s1, s2], 1e-3 * xc])
        f = np.concatenate([[self.mass1_kg / M, self.mass2_kg / M], mc / M])
        return s, f


def segment_tension(d, dv, rest_length, ea, eta, sqrt):
    """Length, strain, strain rate and Kelvin-Voigt law of a segment (any backend).

    eps = |d| / l0 - 1, deps/dt = d . dv / (|d| l0), law = EA eps + eta deps/dt; the segment
    carries T = law where eps > 0 and law > 0, else nothing (tension only). Plain arithmetic and
    the backend's ``sqrt``: the same call builds NumPy values and the heyoka expressions of
    :mod:`tetherdyn.models.elastic_model` (which switches the law on and off at the events).

    Parameters
    ----------
    d : Sequence
        x_{j+1} - x_j (km), three components.
    dv : Sequence or None
        v_{j+1} - v_j (km/s), three components; None without damping.
    rest_length : float or expression
        l0 (km).
    ea : float or expression
        EA (kg km/s^2, i.e. 1e-3 N units).
    eta : float or expression
        Damping coefficient (kg km/s); unused without ``dv``.
    sqrt : Callable
        The backend's square root.

    Returns
    -------
    length : value
        |d| (km).
    strain : value
        eps (-).
    strain_rate : value or None
        deps/dt (1/s), None without damping.
    law : value
        EA eps + eta deps/dt (kg km/s^2).

    References
    ----------
    docs/physics.md section 13 (the bead model).
    """
    length = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    eps = length / rest_length - 1.0
    if dv is None:
        return length, eps, None, ea * eps
    rate = (d[0] * dv[0] + d[1] * dv[1] + d[2] * dv[2]) / (length * rest_length)
    return length, eps, rate, ea * eps + eta * rate
