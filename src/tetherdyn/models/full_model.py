"""Full (unaveraged) roto-translational model as heyoka expressions (docs/physics.md sections 3-4).

State (12 numbers): CoM position r [km], velocity v [km/s], rod direction u
(unit, m1 -> m2) and its rate w = du/dt [rad/s]:

    dr/dt = v
    dv/dt = sum_j f_j g(r + s_j u, t)                      (force / M)
    du/dt = w
    dw/dt = (T / I) x u - |w|^2 u,  T = sum_j m_j s_j u x g  (torque)

g = zonal field of any degree + perturber tide. The point-mass mode is the
same code with a single node at s = 0 and no rotational state (the L -> 0
limit). Every physical constant is a runtime parameter (``heyoka.par``), so
one compiled integrator serves every scenario of the same *structure*
(zonal degree, node count, perturber on/off): see :class:`ModelStructure`.
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass

import heyoka as hy
import numpy as np

from ..environment.bodies import System
from ..environment.gravity import tidal_acceleration, zonal_acceleration
from ..tether.loads import (
    end_tensions_per_mass,
    rod_angular_acceleration,
    tether_acceleration_and_torque,
)
from ..tether.properties import Tether
from .terminations import Event, heyoka_events

__all__ = [
    "ModelStructure",
    "ParameterLayout",
    "build_equations",
    "parameter_values",
    "compact_mode",
    "compiled_integrator",
]


@dataclass(frozen=True)
class ModelStructure:
    """What the compiled code depends on; everything else is a parameter."""

    n_zonal: int  # number of zonal coefficients (J2..J_{n_zonal+1})
    n_nodes: int  # mass nodes along the rod (1 for a point mass)
    perturber: bool
    tether: bool  # False: point-mass mode (6 state variables)
    ephemeris_degree: int = 0  # > 0: perturber position from a Chebyshev series per segment (DE421)
    kinematic: bool = False  # tether attitude prescribed: spin at constant rate in a fixed plane
    n_ephemeris_bodies: int = 1  # DE421 bodies (earth, sun) when ephemeris_degree > 0
    sh_degree: int = (
        0  # > 0: the whole field (tetherdyn.environment.gravity_field) instead of the zonal list
    )
    sh_order: int = 0
    iau_orientation: bool = (
        False  # the field turns with the Moon (tetherdyn.environment.moon_orientation)
    )
    de421_orientation: bool = (
        False  # ... by DE421's libration angles (Chebyshev per ephemeris segment)
    )
    de430_frame: bool = False  # ... then turned to DE430's principal axes (GRGM1200A's frame)
    sh_by_order: bool = False  # the whole field as sums over degree per order (the DOP853 path)

    @property
    def n_state(self) -> int:
        """Number of state variables: 12 (r, v, u, w) with a free rod, 6 (r, v) otherwise."""
        return 12 if self.tether and not self.kinematic else 6


class ParameterLayout:
    """Indices of the runtime parameters (``heyoka.par[k]``) of a structure.

    Attributes hold the index (or list of indices) of each constant: ``mu``, ``radius``,
    ``zonal``, ``inertia``, ``kin``, ``s``, ``f``, ``perturber``, the whole field's
    ``sh_radius``/``sh_C``/``sh_S`` (or ``sh_G`` by order), ``orientation``, ``librations``, ``escape``; ``size`` is the
    length of the parameter vector (:func:`parameter_values` fills it).

    Parameters
    ----------
    st : ModelStructure
        The structure whose parameters are laid out.
    """

    def __init__(self, st: ModelStructure):
        k = 0

        def take(n):
            nonlocal k
            sl = list(range(k, k + n))
            k += n
            return sl

        self.mu, self.radius = take(1)[0], take(1)[0]
        self.zonal = take(st.n_zonal)
        self.inertia = take(1)[0]
        self.kin = take(8) if st.kinematic else []  # Omega, phase, e1(3), e2(3)
        self.s = take(st.n_nodes)
        self.f = take(st.n_nodes)
        if st.perturber and st.ephemeris_degree > 0:
            # per body: mu_p, t_mid, half width, then Chebyshev coefficients x(0..d), y(0..d), z(0..d)
            self.perturber = take(st.n_ephemeris_bodies * (3 + 3 * (st.ephemeris_degree + 1)))
        else:
            self.perturber = (
                take(10) if st.perturber else []
            )  # mu_p, rho_p, n_p, phase, e1(3), e2(3)
        if st.sh_degree > 0:
            from ..environment.gravity_field import coefficient_pairs

            self.sh_radius = take(1)[0]
            if st.sh_by_order:
                from ..environment.sh_order_sums import order_sum_terms

                self.sh_G = take(len(order_sum_terms(st.sh_degree, st.sh_order)))
            else:
                pairs = coefficient_pairs(st.sh_degree, st.sh_order)
                self.sh_C = dict(zip(pairs, take(len(pairs))))
                sp = [q for q in pairs if q[1] > 0]
                self.sh_S = dict(zip(sp, take(len(sp))))
        if st.iau_orientation:
            from ..environment.moon_orientation import N_PHASES

            self.orientation = take(N_PHASES)
        if st.de421_orientation:  # t_mid, half width, Chebyshev coefficients of phi, theta, psi
            self.librations = take(2 + 3 * (st.ephemeris_degree + 1))
        self.escape = take(1)[0]  # 1 / r_esc^2 of the escape event [km^-2] (r_esc: the Hill radius)
        self.size = k


def _ephemeris_degree(system: System) -> int:
    from ..environment.ephemeris import EphemerisPerturber

    return system.perturber.degree if isinstance(system.perturber, EphemerisPerturber) else 0


def structure_of(
    system: System, tether: Tether | None, n_cable: int | None = None, kinematic: bool = False
) -> ModelStructure:
    """The compiled structure of a set-up: what the generated code depends on.

    Parameters
    ----------
    system : System
        Primary (zonal list or whole field and its orientation) and perturber (none, circular or
        DE421).
    tether : Tether | None
        The tether; None: point-mass mode.
    n_cable : int | None
        Gauss-Legendre nodes on a massive cable; None: :func:`tetherdyn.tether.properties.cable_nodes_needed`.
    kinematic : bool
        Attitude prescribed (``attitude = "held"``): the rod spins at a constant rate in a
        fixed plane.

    Returns
    -------
    ModelStructure
        The cache key of the compiled integrator.

    Raises
    ------
    InputError
        ``orientation = "de421"`` without the DE421 perturber.

    References
    ----------
    docs/physics.md section 3 (one compiled integrator per structure).
    """
    nz = len(system.primary.zonal)
    has_p, deg = system.perturber is not None, _ephemeris_degree(system)
    extra = {}
    if deg > 0 and len(system.perturber.bodies) != 1:
        extra["n_ephemeris_bodies"] = len(system.perturber.bodies)
    sh = system.primary.harmonics
    if sh is not None:
        nz = 0
        extra.update(
            sh_degree=sh.degree,
            sh_order=sh.order,
            iau_orientation=system.primary.orientation == "iau",
            de421_orientation=system.primary.orientation in ("de421", "de430"),
        )
        if system.primary.orientation == "de430":
            extra["de430_frame"] = True
        if extra["de421_orientation"] and deg == 0:
            from ..core.errors import InputError

            raise InputError(
                f'orientation = "{system.primary.orientation}" needs the DE421 perturber '
                '([perturber] ephemeris = "de421")'
            )
    if tether is None:
        return ModelStructure(nz, 1, has_p, False, deg, **extra)
    s, _ = tether.mass_nodes(n_cable=n_cable, r_min_km=system.primary.radius_km)
    return ModelStructure(nz, len(s), has_p, True, deg, kinematic, **extra)


def kinematic_parameters(st: ModelStructure, pars: np.ndarray, u0, w0) -> None:
    """Write the prescribed attitude u(t) = cos(Omega t) u0 + sin(Omega t) w0/|w0| into ``pars``.

    Parameters
    ----------
    st : ModelStructure
        A kinematic structure.
    pars : numpy.ndarray
        Parameter vector (:func:`parameter_values`), changed in place.
    u0 : numpy.ndarray
        Rod direction at t = 0 (-), shape (3,).
    w0 : numpy.ndarray
        Its rate at t = 0 (1/s), shape (3,); |w0| = Omega_perp.

    References
    ----------
    docs/physics.md section 3 (``attitude = "held"``: a rod spinning in a held plane).
    """
    lay = ParameterLayout(st)
    u0, w0 = np.asarray(u0, float), np.asarray(w0, float)
    om = float(np.linalg.norm(w0))
    pars[lay.kin] = [om, 0.0, *u0, *(w0 / om)]


def kinematic_rod(t, pars, lay: ParameterLayout, cos=np.cos, sin=np.sin):
    """Rod direction and rate of the prescribed attitude at time t (any backend).

    Parameters
    ----------
    t : float or heyoka.expression
        Time (s).
    pars : Sequence
        Parameter values or ``heyoka.par``.
    lay : ParameterLayout
        Layout of ``pars``.
    cos : Callable
        Cosine of the backend.
    sin : Callable
        Sine of the backend.

    Returns
    -------
    u : list
        Rod direction (-), three components.
    w : list
        du/dt (1/s), three components.

    References
    ----------
    u = cos(Omega t + phase) e1 + sin(Omega t + phase) e2; docs/physics.md section 3.
    """
    om, ph = pars[lay.kin[0]], pars[lay.kin[1]]
    e1 = [pars[k] for k in lay.kin[2:5]]
    e2 = [pars[k] for k in lay.kin[5:8]]
    c, s = cos(om * t + ph), sin(om * t + ph)
    u = [c * e1[q] + s * e2[q] for q in range(3)]
    w = [om * (c * e2[q] - s * e1[q]) for q in range(3)]
    return u, w


def ephemeris_segment_parameters(
    st: ModelStructure, system: System, pars: np.ndarray, k: int
) -> None:
    """Write segment ``k``'s Chebyshev coefficients of the ephemeris perturber into ``pars``.

    Parameters
    ----------
    st : ModelStructure
        A structure with ``ephemeris_degree > 0``.
    system : System
        Its perturber an :class:`tetherdyn.environment.ephemeris.EphemerisPerturber`.
    pars : numpy.ndarray
        Parameter vector, changed in place (perturber bodies, and the librations with the
        DE421 orientation).
    k : int
        Index of the ephemeris segment.

    References
    ----------
    docs/physics.md section 12; docs/decisions.md, "Ephemeris perturber" (Chebyshev segments
    as runtime parameters).
    """
    lay = ParameterLayout(st)
    vals = []
    for body in system.perturber.bodies:
        t_mid, half, c = system.perturber.segment_coefficients(k, body)
        vals += [system.perturber.body_mu_km3_s2(body), t_mid, half, *c.ravel()]
    pars[lay.perturber] = vals
    if st.de421_orientation:
        t_mid, half, c = system.perturber.segment_coefficients(k, "librations")
        pars[lay.librations] = [t_mid, half, *c.ravel()]


def parameter_values(
    st: ModelStructure, system: System, tether: Tether | None, n_cable: int | None = None
) -> np.ndarray:
    """Numerical parameter vector for :func:`build_equations` of structure ``st``.

    Parameters
    ----------
    st : ModelStructure
        The structure (:func:`structure_of`).
    system : System
        Primary and perturber whose constants fill the vector.
    tether : Tether | None
        The tether (mass nodes and I/M); None: one node at s = 0 with fraction 1.
    n_cable : int | None
        Gauss-Legendre nodes on a massive cable; None: the automatic count.

    Returns
    -------
    numpy.ndarray
        The values in :class:`ParameterLayout` order (km, km^3/s^2, s, rad; I/M in km^2, mass
        fractions and coefficients dimensionless).

    References
    ----------
    docs/physics.md section 3 (every constant a runtime parameter).
    """
    lay = ParameterLayout(st)
    p = np.zeros(lay.size)
    pr = system.primary
    p[lay.mu] = pr.mu_km3_s2
    p[lay.radius] = pr.radius_km
    p[lay.zonal] = pr.zonal if st.sh_degree == 0 else ()
    if st.sh_degree > 0:
        sh = pr.harmonics
        p[lay.sh_radius] = sh.radius_km
        if st.sh_by_order:
            from ..environment.sh_order_sums import order_sum_coefficients

            p[lay.sh_G] = order_sum_coefficients(sh.C, sh.S, st.sh_degree, st.sh_order)
        else:
            for (n, m), k in lay.sh_C.items():
                p[k] = sh.C[n, m]
            for (n, m), k in lay.sh_S.items():
                p[k] = sh.S[n, m]
    if st.iau_orientation:
        from ..environment.ephemeris import julian_date_tdb
        from ..environment.moon_orientation import epoch_phases

        p[lay.orientation] = epoch_phases(julian_date_tdb(pr.orientation_epoch))
    if tether is None:
        p[lay.inertia] = 1.0
        p[lay.s] = [0.0]
        p[lay.f] = [1.0]
    else:
        s, f = tether.mass_nodes(n_cable=n_cable, r_min_km=pr.radius_km)
        p[lay.inertia] = tether.inertia_per_mass_km2
        p[lay.s] = s
        p[lay.f] = f
    if st.perturber and st.ephemeris_degree > 0:
        ephemeris_segment_parameters(st, system, p, 0)
    elif st.perturber:
        pt = system.perturber
        e1, e2, _ = pt.basis()
        p[lay.perturber] = [
            pt.mu_km3_s2,
            pt.distance_km,
            pt.mean_motion_rad_s,
            pt.phase_rad,
            *e1,
            *e2,
        ]
    p[lay.escape] = escape_radius_km(system) ** -2
    return p


def escape_radius_km(system: System) -> float:
    """Radius of the escape event: the primary's Hill sphere, or 1e12 km without a perturber.

    Parameters
    ----------
    system : System
        Primary and perturber (circular ``distance_km`` or DE421 ``mean_distance_km``).

    Returns
    -------
    float
        r_H (km).

    References
    ----------
    Murray and Dermott, Solar System Dynamics (1999), eq. 3.75
    (:func:`tetherdyn.core.validation.hill_radius_km`).
    """
    from ..core.validation import hill_radius_km

    pt = system.perturber
    if pt is None:
        return 1e12
    d = getattr(pt, "distance_km", None) or getattr(pt, "mean_distance_km", 384400.0)
    return hill_radius_km(system.primary.mu_km3_s2, pt.mu_km3_s2, d)


def _chebyshev_series(x, c):
    """sum_k c_k T_k(x) by Clenshaw's recurrence (any backend)."""
    b1 = b2 = 0.0
    for ck in c[:0:-1]:
        b1, b2 = 2.0 * x * b1 - b2 + ck, b1
    return x * b1 - b2 + c[0]


def _field(st: ModelStructure, lay: ParameterLayout):
    par = hy.par
    mu, R = par[lay.mu], par[lay.radius]
    J = [par[k] for k in lay.zonal]
    bodies = []  # (mu_p, px, py, pz) of each perturber
    if st.perturber and st.ephemeris_degree > 0:
        d = st.ephemeris_degree
        block = 3 + 3 * (d + 1)
        for b in range(st.n_ephemeris_bodies):
            ks = lay.perturber[b * block : (b + 1) * block]
            mp, t_mid, half = (par[k] for k in ks[:3])
            tau = (hy.time - t_mid) / half
            coef = [par[k] for k in ks[3:]]
            bodies.append(
                (
                    mp,
                    *(
                        _chebyshev_series(tau, coef[j * (d + 1) : (j + 1) * (d + 1)])
                        for j in range(3)
                    ),
                )
            )
    elif st.perturber:
        mp, rp, n_p, ph, e1x, e1y, e1z, e2x, e2y, e2z = (par[k] for k in lay.perturber)
        th = n_p * hy.time + ph
        c, s = hy.cos(th), hy.sin(th)
        bodies.append(
            (mp, rp * (c * e1x + s * e2x), rp * (c * e1y + s * e2y), rp * (c * e1z + s * e2z))
        )
    primary = (
        _primary_field(st, lay)
        if st.sh_degree > 0
        else (lambda x, y, z: zonal_acceleration(x, y, z, mu, R, J, sqrt=hy.sqrt))
    )

    def field(x, y, z):
        g = primary(x, y, z)
        for mp, px, py, pz in bodies:
            gp = tidal_acceleration(x, y, z, px, py, pz, mp, sqrt=hy.sqrt)
            g = (g[0] + gp[0], g[1] + gp[1], g[2] + gp[2])
        return g

    return field


def body_rotation(st: ModelStructure, lay: ParameterLayout):
    """Rows of the model -> body matrix of the whole field as heyoka expressions, or None.

    Parameters
    ----------
    st : ModelStructure
        A structure with the whole field.
    lay : ParameterLayout
        Its parameter layout.

    Returns
    -------
    list or None
        Three rows of three expressions (the IAU rotation, or DE421's librations per ephemeris
        segment, turned to DE430's axes with ``de430_frame``); None when the body axes are the
        model's.

    References
    ----------
    docs/physics.md section 12 (the orientation inside the compiled model).
    """
    from ..core.frames import mean_equator_to_icrf
    from ..environment.moon_orientation import icrf_to_pa, model_to_body, times_matrix

    par = hy.par
    if st.iau_orientation:
        phases = [par[k] for k in lay.orientation]
        return model_to_body(hy.time, phases, mean_equator_to_icrf("moon"), sin=hy.sin, cos=hy.cos)
    if not st.de421_orientation:
        return None
    d = st.ephemeris_degree
    t_mid, half = par[lay.librations[0]], par[lay.librations[1]]
    coef = [par[k] for k in lay.librations[2:]]
    tau = (hy.time - t_mid) / half
    ang = [_chebyshev_series(tau, coef[j * (d + 1) : (j + 1) * (d + 1)]) for j in range(3)]
    B = icrf_to_pa(*ang, sin=hy.sin, cos=hy.cos)
    if st.de430_frame:
        from ..environment.moon_orientation import constant_times, pa421_to_pa430

        B = constant_times(pa421_to_pa430(), B)
    return times_matrix(B, mean_equator_to_icrf("moon"))


def _primary_field(st: ModelStructure, lay: ParameterLayout):
    """The whole field as heyoka expressions, turned with the Moon: eq. 3.33 term by term
    (:func:`tetherdyn.environment.gravity_field.sh_acceleration`) or, with ``st.sh_by_order``,
    the same sums grouped by order (:mod:`tetherdyn.environment.sh_order_sums`)."""
    from ..environment.gravity_field import body_field_in_model_frame, sh_acceleration

    par = hy.par
    mu, R, N, M = par[lay.mu], par[lay.sh_radius], st.sh_degree, st.sh_order
    if st.sh_by_order:
        from ..environment.sh_order_sums import sh_acceleration_by_order

        G = [par[k] for k in lay.sh_G]

        def body(x, y, z):
            return sh_acceleration_by_order(x, y, z, mu, R, G, N, M, sqrt=hy.sqrt, sum_=hy.sum)

    else:
        C = [[0.0] * (N + 1) for _ in range(N + 1)]
        S = [[0.0] * (N + 1) for _ in range(N + 1)]
        for (n, m), k in lay.sh_C.items():
            C[n][m] = par[k]
        for (n, m), k in lay.sh_S.items():
            S[n][m] = par[k]

        def body(x, y, z):
            return sh_acceleration(x, y, z, mu, R, C, S, N, M, sqrt=hy.sqrt, sum_=hy.sum)

    return body_field_in_model_frame(body, matrix=body_rotation(st, lay))


def build_equations(st: ModelStructure):
    """Variables, equations of motion and events of the full model for structure ``st``.

    Events (:class:`tetherdyn.models.terminations.Event`, declared here once, in heyoka's order):
    ``impact`` |r + s_j u|^2 - R^2 at the two ends and |r|^2 - (r.u)^2 - R^2 (the rod's
    closest point, stopping only when it lies inside the segment), ``slack`` the two end
    tensions per unit end mass, ``escape`` |r|^2 - r_H^2 crossed outwards (the Hill sphere).

    Parameters
    ----------
    st : ModelStructure
        The structure; constants are ``heyoka.par`` entries of :class:`ParameterLayout`.

    Returns
    -------
    variables : list
        heyoka variables x, y, z, vx, vy, vz (km, km/s) [, ux, uy, uz, wx, wy, wz (-, 1/s)].
    system : list
        (variable, right-hand side) pairs.
    events : list
        The :class:`tetherdyn.models.terminations.Event` list.

    References
    ----------
    docs/physics.md sections 3 and 4.
    """
    lay = ParameterLayout(st)
    par = hy.par
    names = ["x", "y", "z", "vx", "vy", "vz"] + (
        ["ux", "uy", "uz", "wx", "wy", "wz"] if st.n_state == 12 else []
    )
    V = hy.make_vars(*names)
    r, v = V[0:3], V[3:6]
    field = _field(st, lay)
    R = par[lay.radius]
    if not st.tether:
        g = field(*r)
        rhs = list(v) + list(g)
        r2 = r[0] ** 2 + r[1] ** 2 + r[2] ** 2
        events = [Event("impact", r2 - R * R), _escape_event(r2, lay)]
        return V, list(zip(V, rhs)), events
    s_nodes = [par[k] for k in lay.s]
    f_nodes = [par[k] for k in lay.f]
    if st.kinematic:
        # attitude held by control torques: the rod spins at constant rate in a fixed plane
        u, w = kinematic_rod(hy.time, par, lay, cos=hy.cos, sin=hy.sin)
        a, tq, g_nodes = tether_acceleration_and_torque(r, u, s_nodes, f_nodes, field)
        rhs = list(v) + list(a)
    else:
        u, w = V[6:9], V[9:12]
        a, tq, g_nodes = tether_acceleration_and_torque(r, u, s_nodes, f_nodes, field)
        dw = rod_angular_acceleration(u, w, tq, par[lay.inertia])
        rhs = list(v) + list(a) + list(w) + list(dw)
    # events (nodes 0 and 1 are the end masses m1, m2)
    ends = []
    for j in (0, 1):
        s = s_nodes[j]
        p = [r[k] + s * u[k] for k in range(3)]
        ends.append(p[0] ** 2 + p[1] ** 2 + p[2] ** 2 - R * R)
    ru = r[0] * u[0] + r[1] * u[1] + r[2] * u[2]
    mid = r[0] ** 2 + r[1] ** 2 + r[2] ** 2 - ru * ru - R * R
    t1, t2 = end_tensions_per_mass(u, w, s_nodes[0], s_nodes[1], g_nodes[0], g_nodes[1], a)
    on_rod = _MidImpact(lay.s[0], lay.s[1], lay if st.kinematic else None)
    events = [
        Event("impact", ends[0]),
        Event("impact", ends[1]),
        Event("impact", mid, callback=on_rod),
        Event("slack", t1),
        Event("slack", t2),
        _escape_event(r[0] ** 2 + r[1] ** 2 + r[2] ** 2, lay),
    ]
    return V, list(zip(V, rhs)), events


#: scale of the escape event function: heyoka's step-size control sees the event functions'
#: Taylor coefficients, so a function of order one or larger would change every step of the
#: run (measured: a two-body orbit takes 1693 instead of 2245 steps with g = r^2 - 100, the
#: same 2245 with g scaled by 1e-6); a tiny scale leaves the steps and results unchanged
_ESCAPE_SCALE = 1e-9


def _escape_event(r2, lay: ParameterLayout) -> Event:
    inv_r2 = hy.par[lay.escape]  # 1 / r_H^2 [km^-2]
    return Event("escape", _ESCAPE_SCALE * (r2 * inv_r2 - 1.0), direction="positive")


class _MidImpact:
    """Terminal-event callback: stop only if the closest point lies on the rod."""

    def __init__(self, i_s1: int, i_s2: int, layout: ParameterLayout | None = None):
        self.i_s1, self.i_s2 = i_s1, i_s2
        self.layout = layout  # set for a prescribed (kinematic) attitude

    def __call__(self, ta, d_sgn) -> bool:
        st = ta.state
        r = st[0:3]
        if self.layout is None:
            u = st[6:9]
        else:
            u = np.asarray(kinematic_rod(ta.time, ta.pars, self.layout)[0])
        s_star = -float(np.dot(r, u)) / float(np.dot(u, u))
        s1, s2 = ta.pars[self.i_s1], ta.pars[self.i_s2]
        if min(s1, s2) < s_star < max(s1, s2):
            return False
        return True


@functools.lru_cache(maxsize=64)
def _event_table(st: ModelStructure) -> tuple[Event, ...]:
    return tuple(build_equations(st)[2])


def event_names(st: ModelStructure) -> list[str]:
    """Termination name of each event, in the order they are passed to heyoka.

    Taken from :func:`build_equations`, so the two cannot drift.

    Parameters
    ----------
    st : ModelStructure
        The structure.

    Returns
    -------
    list[str]
        ``"impact"``, ``"slack"`` or ``"escape"`` per event.

    References
    ----------
    docs/physics.md section 4 (terminal events).
    """
    return [ev.name for ev in _event_table(st)]


@functools.lru_cache(maxsize=32)
def _template(st: ModelStructure, tol: float, compact: bool):
    from .jit_cache import ensure_jit_cache

    ensure_jit_cache()  # heyoka's disk cache, or memory only with one note
    V, sys_, ev = build_equations(st)
    t_events = heyoka_events(ev)
    # heyoka sizes the parameter array from the highest index it sees: unused trailing
    # parameters (e.g. the inertia in point-mass mode) are simply not passed
    ta = hy.taylor_adaptive(
        sys_, [0.0] * st.n_state, tol=tol, compact_mode=compact, t_events=t_events
    )
    return ta


def compiled_integrator(st: ModelStructure, tol: float):
    """A fresh heyoka Taylor integrator for ``st`` at tolerance ``tol``.

    The compiled template is cached per (structure, tolerance) in the process; each call
    returns an independent deep copy (no recompilation). Compact mode is used for massive
    cables, more than 12 zonal terms and the whole field.

    Parameters
    ----------
    st : ModelStructure
        The structure.
    tol : float
        heyoka's tolerance (-), the propagator's rtol.

    Returns
    -------
    heyoka.taylor_adaptive
        The integrator, state and parameters to be set by the caller.

    References
    ----------
    Biscani and Izzo 2021, MNRAS 504, 2614-2628 (heyoka's Taylor method); docs/decisions.md
    (compact mode).
    """
    return copy.deepcopy(_template(st, float(tol), compact_mode(st)))


def compact_mode(st: ModelStructure) -> bool:
    """Whether the structure is compiled in heyoka's compact mode.

    Parameters
    ----------
    st : ModelStructure
        The structure.

    Returns
    -------
    bool
        True for massive cables (more than two mass nodes), more than 12 zonal terms and the
        whole field.

    References
    ----------
    docs/decisions.md (compact mode: ~30x faster to compile for many nodes, ~1.5x slower to run).
    """
    return st.n_nodes > 2 or st.n_zonal > 12 or st.sh_degree > 0
