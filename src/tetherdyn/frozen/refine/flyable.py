r"""A flyable initial state of a frozen design, and its check in the full model (docs/frozen.md).

Levels, from the design to the full model:

1. perturber period: the periodic orbit of :mod:`.periodic` gives the *doubly-mean* state at
   the start phase (node at the perturber), whose means over the period are the design;
2. orbit: the osculating start whose one-orbit mean, as the project defines it
   (:mod:`tetherdyn.models.averaged.mean_osculating`: the uniform K-sample mean of the Milankovitch
   vectors H, e of the full model over one orbital period W, representing the state at the
   window centre t_c = (K-1) W / (2K); the mean anomaly is the osculating position at t_c in
   the mean orbit), equals the doubly averaged orbit at t_c. It is found by fixed-point
   iteration on the osculating elements at t = 0,

       x_osc <- x_osc + (x_target(t_c) - x_mean(t_c)),                              (I1)

   x = (a, e, i, Omega, omega, M), converging linearly with ratio O(J2 (R/a)^2, tether);
   the full model runs with the attitude of the strategy (held: ``attitude="held"``);
3. spin: held attitude: h = z exactly (phi1 = phi2 = 0), phi3 = 0, spin rate Omega_perp --
   the held rod has no spin-level mean/osculating difference. Orbit-plane strategy: h along
   the osculating orbit normal at t = 0 (phi1, phi2 from
   :func:`tetherdyn.core.attitude.spin_axis_angles`).

:func:`full_model_means` runs the full model and returns the means over one orbit and then
over one perturber period of e, i and omega: the quantities the design is meant to hold.
Units: km, s, rad inside; ``*_deg`` in degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...core.elements import elements_from_milankovitch
from ...core.errors import InputError
from ...core.options import FLOWN_ATTITUDE
from ...core.state import InitialState, initial_state
from ...environment.bodies import System
from ...models.full_propagator import FullPropagator
from ...models.orbit_mean import match_mean_elements, orbit_window, running_mean
from ...tether.properties import Tether
from .periodic import DoublyAveragedFlow, PeriodicFrozenOrbit

__all__ = [
    "FROZEN_ARGP_TOL_DEG",
    "FROZEN_E_TOL",
    "FlyableStart",
    "flyable_start",
    "full_model_means",
]

_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class FlyableStart:
    """Osculating full-model start of a frozen design.

    ``osculating``: a_km, e, i_deg, raan_deg, argp_deg, mean_anomaly_deg, phi1_deg, phi2_deg
    (primary equatorial frame, t = 0); ``state``: the same as an InitialState; ``full_attitude``:
    the full model's attitude mode (``"held"`` for the held strategy, ``"free"`` otherwise);
    ``mismatch``: the last correction of (I1) (max over the six elements, rad or relative).
    """

    osculating: dict
    state: InitialState
    full_attitude: str
    iterations: int
    mismatch: float


#: frozen in the full model: the means of :func:`full_model_means` (one orbit, then one
#: perturber period) stay within these of the design's e and omega
FROZEN_E_TOL, FROZEN_ARGP_TOL_DEG = 5e-4, 0.3


def flyable_start(
    orbit: PeriodicFrozenOrbit,
    system: System,
    tether: Tether,
    *,
    rtol: float = 1e-12,
    max_iterations: int = 8,
    tol: float = 1e-11,
) -> FlyableStart:
    """Osculating full-model start whose orbit mean follows the periodic orbit (module docstring).

    Parameters
    ----------
    orbit : PeriodicFrozenOrbit
        The periodic frozen orbit (:func:`tetherdyn.frozen.refine.periodic.refine_frozen`).
    system : System
        The system it was computed for.
    tether : Tether
        The tether it was computed for.
    rtol : float
        Full-model tolerance (-).
    max_iterations : int
        Fixed-point iterations of (I1).
    tol : float
        Tolerance of the fixed point (-).

    Returns
    -------
    FlyableStart
        The osculating start and how well it converged.

    Raises
    ------
    InputError
        If the full model stops (impact, slack) within the first orbit.
    """
    mu = system.primary.mu_km3_s2
    flow = DoublyAveragedFlow(system, tether, orbit.a_km, attitude=orbit.attitude)
    s = orbit.start
    x0 = (s["e"], math.radians(s["i_deg"]), math.radians(s["argp_deg"]), 0.0)
    W, K = orbit_window(orbit.a_km, mu, tether)
    tc = 0.5 * (K - 1) * W / K
    tr = flow.prop.propagate(flow.state(x0), np.array([0.0, tc]))
    me = tr.mean_elements
    Hc = np.array([me["Hx"][-1], me["Hy"][-1], me["Hz"][-1]])
    ec = np.array([me["ex"][-1], me["ey"][-1], me["ez"][-1]])
    el = elements_from_milankovitch(Hc[None], ec[None], np.atleast_1d(me["M"][-1]), mu)
    target = np.array([el[k][0] for k in ("a", "e", "i", "raan", "argp", "M")])
    full_att = FLOWN_ATTITUDE[orbit.attitude]
    prop = FullPropagator(system, tether, rtol=rtol, attitude=full_att)
    osc0 = np.array(
        [
            orbit.a_km,
            s["e"],
            math.radians(s["i_deg"]),
            math.radians(s["raan_deg"]),
            math.radians(s["argp_deg"]),
            0.0,
        ]
    )
    match = match_mean_elements(
        prop,
        lambda osc: _state_of(system, tether, osc, orbit.attitude)[0],
        osc0,
        target,
        W,
        K,
        max_iterations=max_iterations,
        tol=tol,
    )
    osc, it, mismatch = match.start, match.iterations, match.mismatch
    state, phi = _state_of(system, tether, osc, orbit.attitude)
    oe = {
        "a_km": float(osc[0]),
        "e": float(osc[1]),
        "i_deg": math.degrees(osc[2]),
        "raan_deg": math.degrees(osc[3]) % 360.0,
        "argp_deg": math.degrees(osc[4]) % 360.0,
        "mean_anomaly_deg": math.degrees(osc[5]) % 360.0,
        "phi1_deg": math.degrees(phi[0]),
        "phi2_deg": math.degrees(phi[1]),
    }
    return FlyableStart(
        osculating=oe, state=state, full_attitude=full_att, iterations=it, mismatch=mismatch
    )


def _state_of(system, tether, osc, attitude):
    """InitialState of osculating elements; h = z (held) or the osculating orbit normal."""
    a, e, i, O, w, M = (float(v) for v in osc)
    phi = (0.0, 0.0)
    if attitude == "orbit-plane":
        from ...core.attitude import spin_axis_angles

        k = np.array([math.sin(O) * math.sin(i), -math.cos(O) * math.sin(i), math.cos(i)])
        p1, p2 = spin_axis_angles(k)
        phi = (float(p1), float(p2))
    st = initial_state(
        system,
        a,
        e,
        i,
        O % _TWO_PI,
        w % _TWO_PI,
        M % _TWO_PI,
        tether,
        phi1_rad=phi[0],
        phi2_rad=phi[1],
    )
    return st, phi


def full_model_means(
    system: System,
    tether: Tether,
    state: InitialState,
    duration_days: float,
    *,
    attitude: str = "held",
    samples_per_orbit: int = 64,
    rtol: float = 1e-12,
) -> dict:
    """Full-model means of e, i, omega over one orbit and then over one perturber period.

    The full model runs ``duration_days`` from ``state`` on a uniform grid of
    ``samples_per_orbit`` per osculating period W of the start; the orbit mean is the running
    mean over W (:func:`tetherdyn.models.orbit_mean.window_means`), then the running
    mean over the perturber period 2 pi / n_p (nearest whole number of samples).

    Parameters
    ----------
    system : System
        Primary and perturber.
    tether : Tether
        The tether.
    state : InitialState
        The osculating start.
    duration_days : float
        Length of the run (days).
    attitude : str
        ``"held"`` or ``"free"`` (:data:`tetherdyn.core.options.ATTITUDES`).
    samples_per_orbit : int
        Samples per osculating period.
    rtol : float
        Full-model tolerance (-).

    Returns
    -------
    dict
        ``t_s`` (window centres, s), ``e``, ``i_deg``, ``argp_deg`` (doubly-and-period means),
        the orbit means (``orbit_e``, ``orbit_i_deg``, ``orbit_argp_deg``, ``orbit_t_s``), the
        spin-axis angle to the orbit normal ``h_to_k_deg`` (max over the run, free attitude)
        and the termination.

    Raises
    ------
    InputError
        If the full model stops before the end of the run.
    """
    mu = system.primary.mu_km3_s2
    r0, v0 = np.asarray(state.r_km), np.asarray(state.v_km_s)
    a0 = 1.0 / (2.0 / np.linalg.norm(r0) - v0 @ v0 / mu)
    W = _TWO_PI * math.sqrt(a0**3 / mu)
    dt = W / samples_per_orbit
    n = int(duration_days * 86400.0 / dt)
    grid = dt * np.arange(n + 1)
    tr = FullPropagator(system, tether, rtol=rtol, attitude=attitude).propagate(state, grid)
    if tr.termination != "end":
        raise InputError(
            f"the full model stopped ({tr.termination}) at t = {tr.t_s[-1] / 86400:.1f} d"
        )
    f = tr.window_means(W)
    Kp = round(_TWO_PI / system.perturber.mean_motion_rad_s / dt)
    w_un = np.unwrap(f.argp_rad)
    out = {
        "orbit_t_s": f.t_s,
        "orbit_e": f.e,
        "orbit_i_deg": np.degrees(f.i_rad),
        "orbit_argp_deg": np.degrees(w_un),
        "t_s": running_mean(f.t_s, Kp),
        "e": running_mean(f.e, Kp),
        "i_deg": np.degrees(running_mean(f.i_rad, Kp)),
        "argp_deg": np.degrees(running_mean(w_un, Kp)),
        "termination": tr.termination,
    }
    if tr.h is not None:
        H = tr.milankovitch().H_km2_s
        k = H / np.linalg.norm(H, axis=1, keepdims=True)
        out["h_to_k_deg"] = float(
            np.degrees(np.max(np.arccos(np.clip(np.sum(k * tr.h, axis=1), -1, 1))))
        )
    return out
