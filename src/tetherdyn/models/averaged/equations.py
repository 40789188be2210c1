"""heyoka equations of the averaged models and their runtime-parameter layouts.

One :class:`ParameterLayout` per model structure names every ``heyoka.par`` entry, so the
equation builders (:func:`mean_equations`, :func:`spin_equations`) and the propagators'
parameter vectors (:meth:`ParameterLayout.vector`) read the same list. The formulas are
those of :mod:`.closed_forms` (paper eqs. 1-4, 9-13; docs/physics.md sections 5-7),
:mod:`.compiled_quadrature` (J3..Jn and the tide beyond the quadrupole) and :mod:`.second_order`
(the attitude at second order in n/Omega_perp, docs/averaged.md).
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass

import heyoka as hy
import numpy as np

from ...environment.gravity import tidal_acceleration, zonal_acceleration
from . import closed_forms as cf
from . import compiled_quadrature as cq
from . import octupole_tide as ot

__all__ = [
    "ParameterLayout",
    "compiled_averaged_integrator",
    "mean_equations",
    "mean_layout",
    "spin_equations",
    "spin_layout",
]

_VEC = ("0", "1", "2")
MEAN_NAMES = (
    "mu",
    "a",
    "J2R2",
    "c_t",
    "omega",
    "tid",
    "kp0",
    "kp1",
    "kp2",
    *(f"e1{q}" for q in _VEC),
    *(f"e2{q}" for q in _VEC),
    "n_p",
    "phase",
    "r_imp",
    "B_oct",
)


@dataclass(frozen=True)
class ParameterLayout:
    """Names of the runtime parameters ``heyoka.par[k]`` of one compiled structure, in order.

    Parameters
    ----------
    names : tuple of str
        Parameter names; ``par[k]`` holds ``names[k]``.
    """

    names: tuple[str, ...]

    @functools.cached_property
    def index(self) -> dict[str, int]:
        """Position of every name in the parameter vector.

        Returns
        -------
        dict[str, int]
            name -> k (cached).
        """
        return {k: i for i, k in enumerate(self.names)}

    @property
    def size(self) -> int:
        """Number of parameters."""
        return len(self.names)

    def pars(self) -> dict[str, hy.expression]:
        """The heyoka parameter of every name.

        Returns
        -------
        dict[str, hy.expression]
            name -> ``heyoka.par[k]``.
        """
        return {k: hy.par[i] for i, k in enumerate(self.names)}

    def vector(self, values: dict[str, float]) -> np.ndarray:
        """Parameter vector from a name -> value mapping; missing names are 0.

        Parameters
        ----------
        values : dict[str, float]
            Values in the units of the model's constants (km, s, rad, km^3/s^2, ...).

        Returns
        -------
        np.ndarray
            The vector, in layout order.

        Raises
        ------
        KeyError
            If ``values`` names a parameter the layout does not have.
        """
        p = np.zeros(self.size)
        for k, v in values.items():
            p[self.index[k]] = v
        return p


SECOND_ORDER_NAMES = ("k_O2", "k_P2", "k_J2q", "k_G3", "ct_omega", "inv_mu_a")


def mean_layout(n_high: int | None, order: int = 1) -> ParameterLayout:
    """Layout of the orbit- and perturber-averaged models.

    The closed-form constants, plus (``n_high`` not None: ``method="compiled"``)
    :func:`.compiled_quadrature.extra_parameter_names`, plus at ``order = 2`` the constants of
    :func:`.second_order.second_order_constants`.

    Parameters
    ----------
    n_high : int | None
        Zonal terms beyond J2 of the compiled quadrature; None: closed forms only.
    order : int
        Averaging order of the attitude, 1 or 2.

    Returns
    -------
    ParameterLayout
        The layout.
    """
    extra = () if n_high is None else tuple(cq.extra_parameter_names(n_high))
    return ParameterLayout(MEAN_NAMES + extra + (SECOND_ORDER_NAMES if order == 2 else ()))


SPIN_SECOND_ORDER_NAMES = ("k_S2", "nup", "k_J2qs")


def spin_layout(n_zonal: int, order: int = 1) -> ParameterLayout:
    """Layout of the spin-averaged model: mu, R, J2..Jn, c_t, Omega, r_imp, then the perturber
    (mu_p, rho_p, n_p, phase, e1, e2 of its circular orbit), then at ``order = 2`` the constants
    of :func:`.second_order.spin_second_order_constants`.

    Parameters
    ----------
    n_zonal : int
        Number of zonal coefficients J2..Jn.
    order : {1, 2}
        Averaging order.

    Returns
    -------
    ParameterLayout
        The names of ``heyoka.par[k]``.
    """
    return ParameterLayout(
        (
            "mu",
            "R",
            *(f"J{n}" for n in range(2, 2 + n_zonal)),
            "c_t",
            "omega",
            "r_imp",
            "mu_p",
            "rp",
            "n_p",
            "phase",
            *(f"e1{q}" for q in _VEC),
            *(f"e2{q}" for q in _VEC),
        )
        + (SPIN_SECOND_ORDER_NAMES if order == 2 else ())
    )


def mean_equations(kind: str, free: bool, frozen: bool, perturber: bool, quad=None, order: int = 1):
    """Variables, right-hand sides and impact event of the mean-element models (heyoka).

    Parameters
    ----------
    kind : str
        ``"orbit-averaged"`` or ``"perturber-averaged"``.
    free : bool
        Attitude integrated (False: h held).
    frozen : bool
        Elements frozen (the attitude alone evolves).
    perturber : bool
        A perturber present.
    quad : tuple or None
        (number of J3..Jn, orbit nodes, perturber phases) of ``method="compiled"``; None: the
        closed forms alone.
    order : int
        Order in n/Omega_perp of the attitude equation, 1 or 2 (:mod:`.second_order`).

    Returns
    -------
    V : list
        heyoka variables y = (H (km^2/s), e (-), h (-), M (rad)).
    rhs : list
        Their right-hand sides (per s).
    event : heyoka.expression
        a (1 - |e|) - r_imp (km), the impact of the periapsis.
    """
    V = hy.make_vars("Hx", "Hy", "Hz", "ex", "ey", "ez", "hx", "hy", "hz", "M")
    H, e, h = tuple(V[0:3]), tuple(V[3:6]), tuple(V[6:9])
    P = mean_layout(None if quad is None else quad[0], order).pars()
    kp = (P["kp0"], P["kp1"], P["kp2"])
    p = cf.QuadParams(P["mu"], P["a"], P["J2R2"], P["c_t"], P["omega"], P["tid"], kp, P["B_oct"])
    # at order 2 the first-order attitude rate joins the second-order one in one h x (X + W)
    first_h = free and order != 2
    if kind == "orbit-averaged":
        th = P["n_p"] * hy.time + P["phase"]
        c, s = hy.cos(th), hy.sin(th)
        rho = tuple(c * P[f"e1{q}"] + s * P[f"e2{q}"] for q in range(3))
        oct3 = quad is None and order >= ot.OCTUPOLE_ORDER  # compiled: the exact tide already
        dH, de, dh, dM = cf.orbit_averaged_rates(
            H, e, h, rho, p, sqrt=hy.sqrt, attitude=first_h, perturber=perturber, octupole=oct3
        )
    else:
        rho = None
        dH, de, dh, dM = cf.perturber_averaged_rates(
            H, e, h, p, sqrt=hy.sqrt, attitude=first_h, perturber=perturber
        )
    if free and order == 2:
        from . import second_order as so

        consts = tuple(P[k] for k in SECOND_ORDER_NAMES)
        X = cf.first_order_attitude_axis(H, h, rho, p, kind, perturber, sqrt=hy.sqrt)
        dH2, de2, dh = so.mean_second_order_rates(H, e, h, p, sqrt=hy.sqrt, consts=consts, axis=X)
        dH = tuple(dH[q] + dH2[q] for q in range(3))
        de = tuple(de[q] + de2[q] for q in range(3))
    if quad is not None:  # (number of J3..Jn, orbit nodes, perturber phases): method="compiled"
        dHq, deq = cq.heyoka_terms(kind, H, e, P, *quad, perturber)
        dH = tuple(dH[i] + dHq[i] for i in range(3))
        de = tuple(de[i] + deq[i] for i in range(3))
    n = hy.sqrt(P["mu"] / (P["a"] * P["a"] * P["a"]))
    zero = hy.expression(0.0)
    if frozen:
        dH, de = (zero,) * 3, (zero,) * 3
    rhs = [*dH, *de, *(dh if free else (zero,) * 3), n + dM]
    rhs = [x if isinstance(x, hy.expression) else hy.expression(float(x)) for x in rhs]
    ev = P["a"] * (1.0 - hy.sqrt(cf.dot(e, e))) - P["r_imp"]
    return V, rhs, ev


def spin_equations(n_zonal: int, free: bool, frozen: bool, perturber: bool, order: int = 1):
    """Variables, right-hand sides and impact event of the spin-averaged model (heyoka).

    Parameters
    ----------
    n_zonal : int
        Number of zonal coefficients J2..Jn.
    free : bool
        Attitude integrated (False: h held).
    frozen : bool
        Orbit frozen (the attitude alone evolves).
    perturber : bool
        A perturber present.
    order : int
        1, or 2 for the second-order spin-average attitude terms of :mod:`.second_order`.

    Returns
    -------
    V : list
        heyoka variables y = (r (km), v (km/s), h (-)).
    rhs : list
        Their right-hand sides (per s).
    event : heyoka.expression
        |r|^2 - r_imp^2 (km^2).
    """
    V = hy.make_vars("x", "y", "z", "vx", "vy", "vz", "hx", "hy", "hz")
    r, v, h = tuple(V[0:3]), tuple(V[3:6]), tuple(V[6:9])
    P = spin_layout(n_zonal, order).pars()
    mu, R = P["mu"], P["R"]
    J = [P[f"J{n}"] for n in range(2, 2 + n_zonal)]
    c_t, omega, r_imp = P["c_t"], P["omega"], P["r_imp"]
    mp, rp, n_p, ph = P["mu_p"], P["rp"], P["n_p"], P["phase"]
    e1 = tuple(P[f"e1{q}"] for q in _VEC)
    e2 = tuple(P[f"e2{q}"] for q in _VEC)
    r2 = cf.dot(r, r)
    r3 = r2 * hy.sqrt(r2)
    if frozen:
        a = tuple(-mu * x / r3 for x in r)
    else:
        a = zonal_acceleration(r[0], r[1], r[2], mu, R, J, sqrt=hy.sqrt)
        at = cf.spin_averaged_tether_acceleration(r, h, mu, c_t, sqrt=hy.sqrt)
        a = tuple(a[q] + at[q] for q in range(3))
    dh = cf.spin_averaged_attitude_rate(r, h, mu, omega, sqrt=hy.sqrt)
    d = None
    if perturber:
        th = n_p * hy.time + ph
        c, s = hy.cos(th), hy.sin(th)
        rho = tuple(rp * (c * e1[q] + s * e2[q]) for q in range(3))
        if not frozen:
            gp = tidal_acceleration(r[0], r[1], r[2], rho[0], rho[1], rho[2], mp, sqrt=hy.sqrt)
            a = tuple(a[q] + gp[q] for q in range(3))
        d = tuple(c * e1[q] + s * e2[q] for q in range(3))
        dt = cf.tidal_attitude_rate(d, h, mp / (rp * rp * rp), omega)
        dh = tuple(dh[q] + dt[q] for q in range(3))
    if free and order == 2:  # eq. (S2) + J2 on the tether's quadrupole (.second_order)
        from . import second_order as so

        consts = tuple(P[k] for k in SPIN_SECOND_ORDER_NAMES)
        d2 = so.spin_model_second_order_rate(r, h, mu, consts, d, bool(n_zonal), sqrt=hy.sqrt)
        dh = tuple(dh[q] + d2[q] for q in range(3))
    zero = hy.expression(0.0)
    rhs = [*v, *a, *(dh if free else (zero,) * 3)]
    return V, rhs, r2 - r_imp * r_imp


@functools.lru_cache(maxsize=32)
def _template(
    kind: str,
    free: bool,
    frozen: bool,
    perturber: bool,
    n_zonal: int,
    tol: float,
    quad=None,
    order: int = 1,
):
    if kind == "spin-averaged":
        V, rhs, ev = spin_equations(n_zonal, free, frozen, perturber, order)
    else:
        V, rhs, ev = mean_equations(kind, free, frozen, perturber, quad, order)
    events = [] if frozen else [hy.t_event(ev, direction=hy.event_direction.negative)]
    # parameters not referenced by the equations (e.g. the impact radius in frozen mode) are
    # dropped by heyoka: the integrator holds the leading ones only (see the propagators).
    # The quadrature templates are large: compact mode compiles them ~10x faster.
    from ..jit_cache import ensure_jit_cache

    ensure_jit_cache()  # heyoka's disk cache, or memory only with one note
    return hy.taylor_adaptive(
        list(zip(V, rhs)), [0.0] * len(V), tol=tol, t_events=events, compact_mode=quad is not None
    )


def compiled_averaged_integrator(
    kind: str,
    free: bool,
    frozen: bool,
    perturber: bool,
    n_zonal: int,
    tol: float,
    quad=None,
    order: int = 1,
):
    """A fresh copy of the cached compiled template of this structure (no recompilation).

    Parameters
    ----------
    kind : str
        Model name (:data:`tetherdyn.models.registry.REGISTRY`).
    free : bool
        Attitude integrated.
    frozen : bool
        Elements frozen.
    perturber : bool
        A perturber present.
    n_zonal : int
        Number of zonal coefficients J2..Jn (spin-averaged model only; 0 otherwise).
    tol : float
        heyoka tolerance (-).
    quad : tuple or None
        Compiled-quadrature structure (:func:`mean_equations`).
    order : int
        Averaging order of the attitude, 1 or 2.

    Returns
    -------
    heyoka.taylor_adaptive
        The integrator, state and parameters to be set by the caller.
    """
    quad = None if quad is None else tuple(int(x) for x in quad)
    return copy.deepcopy(
        _template(
            kind,
            bool(free),
            bool(frozen),
            bool(perturber),
            int(n_zonal),
            float(tol),
            quad,
            int(order),
        )
    )
