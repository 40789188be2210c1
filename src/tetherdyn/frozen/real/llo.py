r"""Low lunar orbits in the real Moon: frozen (e, omega) and lifetime (docs/physics.md section 12).

Published fact (NASA Science News, "Bizarre lunar orbits", 6 Nov 2006, on the work of Ely and
of Konopliv et al. 2001; Folta & Quinn, AIAA 2006-6749; Ely 2005, J. Astronaut. Sci. 53): low
lunar orbits have "frozen" inclinations near 27, 50, 76 and 86 deg where a spacecraft stays in
orbit indefinitely, while at most other inclinations the mascons drive the eccentricity up until
the orbit hits the surface (the Apollo 16 subsatellite PFS-2, i = 11 deg, crashed after 35 days).

Here, for a 100 km (any altitude) orbit:

* :func:`frozen_llo` — the frozen (mean e, omega) from the triply averaged model of
  :class:`tetherdyn.models.averaged.real_perturbers.RealAveragedModel`, with the zonal part of LP165P
  to degree N and the Earth and the Sun averaged over their DE421-fitted orbits. Why the zonal
  part is the whole field's secular part: averaged over the orbit (2 h), a term of order m >= 1
  depends on the orbit node's longitude in the Moon-fixed frame, which circulates with the
  Moon's rotation (27.3 d, no resonance), so averaged again it vanishes; the tesserals leave
  monthly oscillations, no drift. For zonals the frozen points lie on omega = 90 or 270 deg:
  along the line e = e_s p (p the in-plane unit vector at argument of latitude 90 deg, e_s < 0
  for omega = 270 deg) the frozen condition is F(e_s) = e_s d(omega)/dt = 0, F the rate of the
  eccentricity vector along k x p less the turning of the orbit frame (e_s dOmega/dt cos i).
* :func:`llo_full_model` — the full model (point mass) in LP165P degree x order with the IAU
  Moon and DE421's Earth and Sun from that start; one-orbit means of e, omega, i and the lifetime.

Frame: elements are taken in the Moon's *true* equator of the epoch (IAU/WGCCRE 2009 pole at
the epoch, x along its node on the ICRF equator, :func:`true_equator_to_model`): the model's
mean-equator frame (constant IAU pole) is tilted from it by about 1.5 deg, as much as the
frozen inclinations' widths. Units km, s, rad (``_deg`` where marked).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ...core.elements import elements_from_milankovitch, kepler_to_cartesian, milankovitch
from ...core.epochs import check_epoch, ephemeris_time_s
from ...core.errors import InputError
from ...core.frames import mean_equator_to_icrf, pole_rotation
from ...environment.bodies import Primary, System, moon
from ...environment.gravity_field import named_field, with_field_zonals
from ...environment.moon_orientation import iau_moon_angles_deg
from ...models.averaged.real_perturbers import RealAveragedModel, RealPerturbers
from ...models.orbit_mean import running_mean

__all__ = [
    "DEFAULT_EPOCH",
    "FrozenLLO",
    "true_equator_to_model",
    "zonal_moon",
    "frozen_llo",
    "llo_full_model",
    "FullFieldFrozenLLO",
    "node_month_s",
    "frozen_llo_full",
]

DEFAULT_EPOCH = "2030-01-01T00:00:00"
_J2000_JD = 2451545.0
_DAY_S = 86400.0


def true_equator_to_model(epoch: str) -> np.ndarray:
    """3x3 matrix from the Moon's true equator of ``epoch`` to the model's mean-equator axes.

    Parameters
    ----------
    epoch : str
        ISO 8601 TDB epoch.

    Returns
    -------
    (3, 3) ndarray ``A`` with ``r_model = A @ r_true``: z along the IAU/WGCCRE 2009 pole at the
    epoch (periodic terms included, Archinal et al. 2011), x along its node on the ICRF equator.
    """
    jd = _J2000_JD + float(ephemeris_time_s(check_epoch(epoch))) / _DAY_S
    alpha, delta, _ = iau_moon_angles_deg(jd)
    return mean_equator_to_icrf("moon").T @ pole_rotation(float(alpha), float(delta))


def zonal_moon(degree: int, field: str = "lp165p") -> Primary:
    """The Moon with a field's zonal J2..J_degree (J_n = -sqrt(2n+1) C_n0) and its GM.

    Parameters
    ----------
    degree : int
        Highest zonal degree (2..165 for LP165P, 2..1200 for GRGM1200A).
    field : str
        ``"lp165p"`` or ``"grgm1200a"``.

    Returns
    -------
    :class:`tetherdyn.environment.bodies.Primary` (zonal field about the model's z axis).
    """
    return with_field_zonals(moon(), field, degree)


class _TiltedOrbit:
    """A fitted perturber orbit seen from the true-equator frame (normal turned by ``A.T``)."""

    def __init__(self, orbit, A: np.ndarray):
        self._orbit, self._A = orbit, A
        self.mu_km3_s2 = orbit.mu_km3_s2
        self.tide_strength_s2 = orbit.tide_strength_s2

    def normal(self, t_s) -> np.ndarray:
        return self._A.T @ np.asarray(self._orbit.normal(t_s), float)


@dataclass(frozen=True)
class FrozenLLO:
    """One frozen low lunar orbit of the triply averaged model (mean elements, true equator).

    Attributes
    ----------
    i_deg, a_km : inclination [deg] and semi-major axis [km].
    e : frozen mean eccentricity.
    argp_deg : 90 or 270 [deg].
    degree : zonal degree of the field used.
    field : the field (``"lp165p"`` or ``"grgm1200a"``).
    """

    i_deg: float
    a_km: float
    e: float
    argp_deg: float
    degree: int
    field: str = "lp165p"


def _model(
    degree: int, a_km: float, epoch: str, bodies, field: str = "lp165p"
) -> RealAveragedModel:
    A = true_equator_to_model(epoch)
    orbits = {}
    if bodies:
        base = RealPerturbers(epoch=epoch, bodies=tuple(bodies), source="elements")
        orbits = {b: _TiltedOrbit(base.orbits[b], A) for b in base.bodies}
    pert = RealPerturbers(epoch=epoch, bodies=tuple(bodies), source="elements", orbits=orbits)
    return RealAveragedModel(zonal_moon(degree, field), 0.0, pert, "perturber-averaged", a_km)


def frozen_llo(
    i_deg: float,
    alt_km: float = 100.0,
    degree: int = 30,
    epoch: str = DEFAULT_EPOCH,
    bodies=("earth", "sun"),
    raan_deg: float = 0.0,
    n_scan: int = 200,
    field: str = "lp165p",
) -> list[FrozenLLO]:
    """Frozen (mean e, omega) of a low lunar orbit below the impact eccentricity.

    Parameters
    ----------
    i_deg : float
        Inclination to the Moon's true equator of ``epoch`` [deg].
    alt_km : float
        Altitude of the mean semi-major axis above R = 1738 km [km].
    degree : int
        Zonal degree of LP165P (2..165).
    epoch : str
        ISO 8601 TDB epoch (the perturbers' orbits and the pole).
    bodies : tuple of str
        Perturbers, subset of ``("earth", "sun")`` (may be empty).
    raan_deg : float
        Node in the true-equator frame [deg] (the tilted Earth makes the rates depend on it
        weakly).
    n_scan : int
        Grid points on the e_s line used to bracket the roots.
    field : str
        ``"lp165p"`` or ``"grgm1200a"`` (its zonals and GM).

    Returns
    -------
    list of :class:`FrozenLLO`, by increasing e (empty when no frozen orbit lies above the
    surface, i.e. with a (1 - e) > R).

    Raises
    ------
    InputError
        For an altitude <= 0 or a degree outside the field's range.
    """
    if not (math.isfinite(alt_km) and alt_km > 0):
        raise InputError(f"altitude must be positive, got {alt_km!r} km")
    R = moon().radius_km
    a = R + alt_km
    m = _model(int(degree), a, epoch, bodies, field)
    i, O = math.radians(i_deg), math.radians(raan_deg)
    r0, v0 = kepler_to_cartesian(a, 0.0, i, O, 0.0, 0.0, m.mu)
    H = np.cross(r0, v0)
    k = H / np.linalg.norm(H)
    p = np.array([-math.sin(O) * math.cos(i), math.cos(O) * math.cos(i), math.sin(i)])
    q = np.cross(k, p)

    zk = np.cross([0.0, 0.0, 1.0], k)  # d k / d raan

    def F(es: float) -> float:
        # e * d(omega)/dt on the line: the inertial rate along q minus the turning of the
        # orbit frame (node rate about z: (w x e_s p) . q = e_s raan_dot cos i)
        Hn = math.sqrt(m.mu * a * (1 - es * es))
        dH, de = m.rates(0.0, k * Hn, es * p)
        k_dot = (dH - k * (k @ dH)) / Hn
        raan_dot = float(k_dot @ zk) / math.sin(i) ** 2
        return float(de @ q) - es * raan_dot * math.cos(i)

    e_imp = 1.0 - R / a
    grid = np.linspace(-e_imp, e_imp, n_scan + 1)[1:-1]
    vals = [F(x) for x in grid]
    out = []
    for x0, x1, f0, f1 in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if f0 == 0.0 or f0 * f1 < 0:
            es = x0 if f0 == 0.0 else brentq(F, x0, x1, xtol=1e-12)
            out.append(FrozenLLO(i_deg, a, abs(es), 90.0 if es >= 0 else 270.0, int(degree), field))
    return sorted(out, key=lambda f: f.e)


def llo_full_model(
    i_deg: float,
    e: float,
    argp_deg: float,
    days: float,
    degree: int = 20,
    alt_km: float = 100.0,
    epoch: str = DEFAULT_EPOCH,
    raan_deg: float = 0.0,
    bodies=("earth", "sun"),
    rtol: float = 1e-10,
    samples_per_orbit: int = 16,
    period_s: float | None = None,
    field: str = "lp165p",
    orientation: str = "iau",
    integrator: str = "auto",
) -> dict:
    """A point mass in the full field (degree x degree, IAU Moon, DE421 bodies).

    Parameters
    ----------
    i_deg : float
        Osculating inclination of the start to the true equator of ``epoch`` [deg].
    e : float
        Osculating eccentricity of the start [-].
    argp_deg : float
        Osculating argument of periapsis of the start (mean anomaly 0) [deg].
    days : float
        Duration [d] (the run stops earlier at impact).
    degree : int
        Degree and order of LP165P.
    alt_km : float
        Altitude of the start's semi-major axis [km].
    epoch : str
        ISO 8601 TDB epoch of t = 0.
    raan_deg : float
        Osculating node of the start in the true equator of ``epoch`` [deg].
    bodies : tuple of str
        DE421 perturbers.
    rtol : float
        Integrator tolerance.
    samples_per_orbit : int
        Samples per osculating period of the start (one-orbit means).
    period_s : float or None
        Averaging window instead of the start's Keplerian period [s].
    field : str
        ``"lp165p"`` or ``"grgm1200a"`` (its GM is the Moon's).
    orientation : str
        ``"iau"``, ``"de421"`` or ``"de430"`` (GRGM1200A's own frame).
    integrator : str
        The full model's integrator (``"auto"``: DOP853 for the whole field from degree 10).

    Returns
    -------
    dict: ``t_d`` (orbit centres [d]), one-orbit means ``ex, ey`` (e cos omega, e sin omega),
    ``e``, ``argp_deg`` (of the mean
    eccentricity vector, unwrapped), ``i_deg`` (true equator of the epoch), ``lifetime_d``
    (impact time, inf without impact), ``termination``.
    """
    from ...core.state import InitialState
    from ...environment.ephemeris import EphemerisPerturber
    from ...models.full_propagator import FullPropagator

    f = named_field(field, degree, degree)
    pr = dataclasses.replace(
        moon(),
        mu_km3_s2=f.mu_km3_s2,
        harmonics=f,
        orientation=orientation,
        orientation_epoch=epoch,
    )
    system = System(pr, EphemerisPerturber(epoch=epoch, bodies=tuple(bodies)))
    A = true_equator_to_model(epoch)
    a = pr.radius_km + alt_km
    r, v = kepler_to_cartesian(
        a,
        e,
        math.radians(i_deg),
        math.radians(raan_deg),
        math.radians(argp_deg),
        0.0,
        pr.mu_km3_s2,
    )
    state = InitialState(r_km=A @ np.asarray(r), v_km_s=A @ np.asarray(v))
    period = 2 * math.pi * math.sqrt(a**3 / pr.mu_km3_s2)
    k = int(samples_per_orbit)
    if period_s is not None:
        period = float(period_s)
    t = np.arange(0.0, days * _DAY_S, period / k)
    tr = FullPropagator(system, None, rtol=rtol, integrator=integrator).propagate(state, t)
    n = (len(tr.t_s) // k) * k
    rt, vt = tr.r_km[:n] @ A, tr.v_km_s[:n] @ A  # rows: A.T @ r
    mu = pr.mu_km3_s2
    H, ev = milankovitch(rt, vt, mu)
    Hm, em = running_mean(H, k, stride=k), running_mean(ev, k, stride=k)  # one orbit each
    el = elements_from_milankovitch(Hm, em, np.zeros(len(Hm)), mu)
    e_m, i_m, w_m = el["e"], el["i"], el["argp"]
    return {
        "t_d": running_mean(tr.t_s, k, stride=k) / _DAY_S,
        "ex": e_m * np.cos(w_m),
        "ey": e_m * np.sin(w_m),
        "e": e_m,
        "argp_deg": np.degrees(np.unwrap(w_m)),
        "i_deg": np.degrees(i_m),
        "lifetime_d": tr.t_event_s / _DAY_S if tr.termination == "impact" else math.inf,
        "termination": tr.termination,
    }


@dataclass(frozen=True)
class FullFieldFrozenLLO:
    """A frozen low lunar orbit of the full field: fixed point of the node-month map.

    Attributes
    ----------
    i_deg, a_km : inclination to the true equator of the epoch [deg], start semi-major axis [km].
    e, argp_deg : the one-orbit mean e and omega [deg] at t = 0 on the fixed point.
    e0, argp0_deg : the osculating start (mean anomaly 0) that yields it.
    month_d : the map's period, the node's month in the Moon-fixed frame [d].
    n_orbits : whole orbits in ``month_d`` (the map steps from orbit 0 to orbit n_orbits).
    map_matrix : 2x2 linear part of the mean-to-mean map of (e cos omega, e sin omega).
    residual : |mean e vector after one month - at t = 0| of the correction run.
    degree : degree and order of LP165P.
    """

    i_deg: float
    a_km: float
    e: float
    argp_deg: float
    e0: float
    argp0_deg: float
    month_d: float
    n_orbits: int
    map_matrix: tuple
    residual: float
    degree: int

    @property
    def map_rotation_deg(self) -> float:
        """Rotation angle of the map's eigenvalues [deg] (complex pair: an elliptic fixed
        point about which the month-mean eccentricity vector circles)."""
        lam = np.linalg.eigvals(np.array(self.map_matrix))
        return float(np.degrees(np.max(np.abs(np.angle(lam)))))

    @property
    def map_spectral_radius(self) -> float:
        """Largest |eigenvalue| of the map (> 1: eccentricity vectors leave the fixed point)."""
        return float(np.max(np.abs(np.linalg.eigvals(np.array(self.map_matrix)))))


def node_month_s(i_deg: float, a_km: float, primary: Primary | None = None) -> float:
    """Period of the orbit node's longitude in the Moon-fixed frame [s].

    2 pi / (W_dot - Omega_dot_J2): the Moon's rotation rate (IAU, 13.17635815 deg/d) less the
    J2 node rate -3/2 n J2 (R/a)^2 cos i; the tesseral and the Earth's forcing of a low orbit's
    mean elements repeat with it.

    Parameters
    ----------
    i_deg : float
        Inclination to the Moon's equator [deg].
    a_km : float
        Semi-major axis [km].
    primary : Primary or None
        The body (its mu, radius and J2); None: the Moon preset.

    Returns
    -------
    float
        The node month [s].

    References
    ----------
    Archinal et al. (2011), the IAU/WGCCRE 2009 lunar rotation rate; the J2 node rate of
    docs/physics.md.
    """
    from ...environment.moon_orientation import W_DOT_DEG_D

    p = primary or moon()
    n = math.sqrt(p.mu_km3_s2 / a_km**3)
    node = -1.5 * n * p.zonal[0] * (p.radius_km / a_km) ** 2 * math.cos(math.radians(i_deg))
    return 2 * math.pi / (math.radians(W_DOT_DEG_D) / _DAY_S - node)


def frozen_llo_full(
    i_deg: float,
    degree: int = 20,
    alt_km: float = 100.0,
    epoch: str = DEFAULT_EPOCH,
    bodies=("earth", "sun"),
    delta_e: float = 0.01,
    rtol: float = 1e-10,
) -> FullFieldFrozenLLO:
    """The full field's frozen low orbit: the fixed point of the map that takes the one-orbit
    mean eccentricity vector (e cos omega, e sin omega) through one node month.

    In the full field a low orbit's mean elements are forced with the period of the node's
    longitude in the Moon-fixed frame (the tesserals; the Earth repeats with it too), so no
    start keeps them constant; the frozen orbit is the start whose mean elements return after
    that month (a periodic orbit of the mean elements), about which the month-mean stays put.
    For small e the map is affine in the start; three full-model runs of one month (from
    e = 0 and from e = ``delta_e`` at omega = 0 and 90 deg) fit it, its fixed point is solved
    for, and a fourth run corrects it once (Newton step with the fitted matrix).

    Parameters
    ----------
    i_deg : float
        Inclination to the true equator of ``epoch`` (node 0) [deg].
    degree : int
        Degree and order of LP165P in the full model.
    alt_km : float
        Altitude of the start's semi-major axis [km].
    epoch : str
        ISO 8601 TDB epoch.
    bodies : tuple of str
        DE421 perturbers.
    delta_e : float
        Eccentricity step of the fit.
    rtol : float
        Integrator tolerance.

    Returns
    -------
    :class:`FullFieldFrozenLLO`.
    """
    a = moon().radius_km + alt_km
    period = 2 * math.pi * math.sqrt(a**3 / moon().mu_km3_s2)
    month = node_month_s(i_deg, a)
    N = max(1, round(month / period))
    days = (N + 1) * period / _DAY_S

    def ends(x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        e0 = float(np.hypot(*x0))
        w0 = math.degrees(math.atan2(x0[1], x0[0]))
        r = llo_full_model(
            i_deg, e0, w0, days, degree, alt_km, epoch, 0.0, bodies, rtol, period_s=period
        )
        if r["termination"] != "end" or len(r["ex"]) <= N:
            raise InputError(
                f"the orbit at i = {i_deg} deg did not last one month ({r['termination']})"
            )
        return (np.array([r["ex"][0], r["ey"][0]]), np.array([r["ex"][N], r["ey"][N]]))

    starts = [np.zeros(2), np.array([delta_e, 0.0]), np.array([0.0, delta_e])]
    runs = [ends(x) for x in starts]
    # x_in = C x0 + d, x_out = M x0 + b (osculating start -> first and N-th one-orbit means)
    d, b = runs[0]
    C = np.column_stack([(runs[j][0] - d) / delta_e for j in (1, 2)])
    M = np.column_stack([(runs[j][1] - b) / delta_e for j in (1, 2)])
    J = M - C
    x0 = np.linalg.solve(J, d - b)
    x_in, x_out = ends(x0)
    x0 = x0 - np.linalg.solve(J, x_out - x_in)
    x_in, x_out = ends(x0)
    return FullFieldFrozenLLO(
        i_deg=float(i_deg),
        a_km=a,
        e=float(np.hypot(*x_in)),
        argp_deg=math.degrees(math.atan2(x_in[1], x_in[0])) % 360.0,
        e0=float(np.hypot(*x0)),
        argp0_deg=math.degrees(math.atan2(x0[1], x0[0])) % 360.0,
        month_d=N * period / _DAY_S,
        n_orbits=int(N),
        map_matrix=tuple(map(tuple, M @ np.linalg.inv(C))),
        residual=float(np.hypot(*(x_out - x_in))),
        degree=int(degree),
    )
