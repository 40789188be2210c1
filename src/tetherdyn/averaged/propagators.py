"""Spin-, orbit- and perturber-averaged propagators (PHYSICS.md 3; paper eqs. 1-4, 9-13).

Same interface and result type as :class:`tetherdyn.propagator.FullPropagator`:
``Prop(system, tether, rtol=1e-10, attitude="free"|"fixed").propagate(state0, t_grid)``
returns a :class:`tetherdyn.trajectory.Trajectory`.

State vectors (always the same length; "fixed"/"frozen" parts get zero rates):

* spin-averaged: y = (r [km], v [km/s], h) -- Cartesian CoM orbit under the zonal field
  of any degree, the exact tide and the spin-averaged tether force; h under the
  spin-averaged torque at the instantaneous position (the paper's "averaged
  roto-translational problem with varying elements");
* orbit-averaged: y = (H [km^2/s], e, h, M [rad]) -- mean Milankovitch vectors under
  <J2 + tether + perturber>_M with the perturber still moving on its orbit;
* perturber-averaged: the same variables, perturber averaged over its orbit too.

``attitude="fixed"`` holds h (the paper's "phi1 = phi2 = 0 forced");
``frozen_elements=True`` runs the attitude alone with the elements frozen (Fig. 2a
green curve; for the spin-averaged model the CoM then follows the Kepler orbit).

Quadrupole models (zonal degree <= 2) are compiled with heyoka (``method="closed"``; one
template per structure, cached like :func:`tetherdyn.full_model.compiled_integrator`).
Higher zonal degrees (orbit-/perturber-averaged) run, under ``method="auto"``/``"compiled"``,
the engine's model compiled: the closed forms plus J3..Jn and the tide beyond the quadrupole
averaged by a fixed quadrature written as heyoka expressions (:mod:`.compiled_quadrature`);
``method="engine"`` runs the numerical averaging engine (:mod:`.engine`) with SciPy's DOP853.
The mean anomaly drift is the closed-form J2 + tether + perturber-quadrupole one in every path.
"""

from __future__ import annotations

import copy
import functools
import math
import time

import heyoka as hy
import numpy as np

from ..bodies import System
from ..elements import solve_kepler
from ..errors import InputError, TetherdynError
from ..propagator import InitialState
from ..tether import Tether
from ..terminations import termination_of
from ..trajectory import Trajectory
from ..gravity import tidal_acceleration, zonal_acceleration
from . import closed_forms as cf
from . import compiled_quadrature as cq
from .engine import AveragingEngine, SpinAveragedModel, in_plane_basis

__all__ = ["SpinAveragedPropagator", "OrbitAveragedPropagator", "PerturberAveragedPropagator",
           "make_averaged_propagator", "mean_state_from_initial", "mean_to_cartesian", "MODEL_CLASSES"]

_MEAN_PARS = ["mu", "a", "J2R2", "c_t", "omega", "tid", "kp0", "kp1", "kp2", "e10", "e11", "e12",
              "e20", "e21", "e22", "n_p", "phase", "r_imp"]
_MP = {k: i for i, k in enumerate(_MEAN_PARS)}


# ----------------------------------------------------------------------------- helpers
def impact_radius_km(system: System, tether: Tether | None) -> float:
    """R + the largest end offset from the CoM (L/2 for equal end masses) [km]."""
    s = 0.0 if tether is None else max(abs(x) for x in tether.end_offsets_km)
    return system.primary.radius_km + s


def mean_state_from_initial(state0: InitialState, mu: float) -> np.ndarray:
    """y = (H, e, h, M) of a (mean) Cartesian initial state.

    M is measured from the periapsis (the eccentricity vector); for e < 1e-11 from the
    reference direction of :func:`tetherdyn.averaged.engine.in_plane_basis` -- the same
    conventions as :func:`mean_to_cartesian`, so the round trip is exact.
    """
    r, v = np.asarray(state0.r_km, float), np.asarray(state0.v_km_s, float)
    H = np.cross(r, v)
    rn = float(np.linalg.norm(r))
    ev = np.cross(v, H) / mu - r / rn
    h = state0.h if state0.h is not None else H / np.linalg.norm(H)
    e = float(np.linalg.norm(ev))
    a = 1.0 / (2.0 / rn - float(v @ v) / mu)
    if e > 1e-11:
        E = math.atan2(float(r @ v) / math.sqrt(mu * a), 1.0 - rn / a)
        M = E - e * math.sin(E)
    else:
        P, Q = in_plane_basis(H / np.linalg.norm(H))
        M = math.atan2(float(r @ Q), float(r @ P))
    return np.concatenate([H, ev, h, [M % (2 * math.pi)]])


def elements_from_milankovitch(H, ev, M, mu: float) -> dict[str, np.ndarray]:
    """Keplerian elements (a, e, i, raan, argp, M) [km, rad] of (N, 3) Milankovitch vectors;
    node 0 for equatorial orbits (argp then from +x), argp 0 for e < 1e-11 (elements.py conventions)."""
    Hn = np.linalg.norm(H, axis=1)
    en = np.linalg.norm(ev, axis=1)
    k = H / Hn[:, None]
    i = np.arctan2(np.hypot(k[:, 0], k[:, 1]), k[:, 2])
    Nn = np.hypot(k[:, 0], k[:, 1])
    eq = Nn < 1e-11
    raan = np.where(eq, 0.0, np.arctan2(k[:, 0], -k[:, 1]))
    ref = np.where(eq[:, None], np.array([1.0, 0.0, 0.0]),
                   np.column_stack([-k[:, 1], k[:, 0], np.zeros(len(k))]) / np.where(eq, 1.0, Nn)[:, None])
    perp = np.cross(k, ref)
    argp = np.where(en < 1e-11, 0.0, np.arctan2(np.sum(ev * perp, axis=1), np.sum(ev * ref, axis=1)))
    a = Hn**2 / (mu * (1 - en**2))
    tp = 2 * np.pi
    return {"a": a, "e": en, "i": i, "raan": raan % tp, "argp": argp % tp, "M": np.asarray(M) % tp}


def mean_to_cartesian(H, ev, M, mu: float, a=None):
    """Cartesian (r, v) of mean Milankovitch vectors and mean anomaly; vectorised (N, 3)."""
    H, ev, M = np.atleast_2d(H), np.atleast_2d(ev), np.atleast_1d(M)
    Hn = np.linalg.norm(H, axis=-1, keepdims=True)
    en = np.linalg.norm(ev, axis=-1)
    if a is None:
        a = (Hn[:, 0] ** 2 / (mu * (1 - en**2)))
    a = np.broadcast_to(np.asarray(a, float), en.shape)
    P, Q = in_plane_basis(H / Hn, np.where(en[:, None] > 1e-11, ev, 0.0))
    E = solve_kepler(M, en)
    cE, sE = np.cos(E), np.sin(E)
    b = np.sqrt(1 - en**2)
    fac = np.sqrt(mu / a) / (1 - en * cE)
    r = (a * (cE - en))[:, None] * P + (a * b * sE)[:, None] * Q
    v = (-fac * sE)[:, None] * P + (fac * b * cE)[:, None] * Q
    return r, v


def _check_grid(t_grid) -> np.ndarray:
    t_grid = np.asarray(t_grid, dtype=float)
    if t_grid.ndim != 1 or len(t_grid) < 1 or t_grid[0] != 0.0 or np.any(np.diff(t_grid) <= 0):
        raise InputError("the output grid must be increasing and start at t = 0")
    return t_grid


def _unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


# ----------------------------------------------------------------------------- heyoka templates
def _mean_equations(kind: str, free: bool, frozen: bool, perturber: bool, quad=None):
    par = hy.par
    V = hy.make_vars("Hx", "Hy", "Hz", "ex", "ey", "ez", "hx", "hy", "hz", "M")
    H, e, h = tuple(V[0:3]), tuple(V[3:6]), tuple(V[6:9])
    P = {k: par[i] for k, i in _MP.items()}
    kp = (P["kp0"], P["kp1"], P["kp2"])
    p = cf.QuadParams(P["mu"], P["a"], P["J2R2"], P["c_t"], P["omega"], P["tid"], kp)
    if kind == "orbit-averaged":
        th = P["n_p"] * hy.time + P["phase"]
        c, s = hy.cos(th), hy.sin(th)
        rho = tuple(c * P[f"e1{q}"] + s * P[f"e2{q}"] for q in range(3))
        dH, de, dh, dM = cf.orbit_averaged_rates(H, e, h, rho, p, sqrt=hy.sqrt, attitude=free,
                                                 perturber=perturber)
    else:
        dH, de, dh, dM = cf.perturber_averaged_rates(H, e, h, p, sqrt=hy.sqrt, attitude=free,
                                                     perturber=perturber)
    if quad is not None:  # (number of J3..Jn, orbit nodes, perturber phases): method="compiled"
        dHq, deq = cq.heyoka_terms(kind, H, e, P, len(_MEAN_PARS), *quad, perturber)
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


def _spin_equations(n_zonal: int, free: bool, frozen: bool, perturber: bool):
    par = hy.par
    V = hy.make_vars("x", "y", "z", "vx", "vy", "vz", "hx", "hy", "hz")
    r, v, h = tuple(V[0:3]), tuple(V[3:6]), tuple(V[6:9])
    k = 0
    mu, R = par[0], par[1]
    J = [par[2 + j] for j in range(n_zonal)]
    k = 2 + n_zonal
    c_t, omega, r_imp = par[k], par[k + 1], par[k + 2]
    mp, rp, n_p, ph = par[k + 3], par[k + 4], par[k + 5], par[k + 6]
    e1 = (par[k + 7], par[k + 8], par[k + 9])
    e2 = (par[k + 10], par[k + 11], par[k + 12])
    r2 = cf.dot(r, r)
    r3 = r2 * hy.sqrt(r2)
    if frozen:
        a = tuple(-mu * x / r3 for x in r)
    else:
        a = zonal_acceleration(r[0], r[1], r[2], mu, R, J, sqrt=hy.sqrt)
        at = cf.spin_averaged_tether_acceleration(r, h, mu, c_t, sqrt=hy.sqrt)
        a = tuple(a[q] + at[q] for q in range(3))
    dh = cf.spin_averaged_attitude_rate(r, h, mu, omega, sqrt=hy.sqrt)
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
    zero = hy.expression(0.0)
    rhs = [*v, *a, *(dh if free else (zero,) * 3)]
    return V, rhs, r2 - r_imp * r_imp


@functools.lru_cache(maxsize=32)
def _template(kind: str, free: bool, frozen: bool, perturber: bool, n_zonal: int, tol: float, quad=None):
    if kind == "spin-averaged":
        V, rhs, ev = _spin_equations(n_zonal, free, frozen, perturber)
    else:
        V, rhs, ev = _mean_equations(kind, free, frozen, perturber, quad)
    events = [] if frozen else [hy.t_event(ev, direction=hy.event_direction.negative)]
    # parameters not referenced by the equations (e.g. the impact radius in frozen mode) are
    # dropped by heyoka: the integrator holds the leading ones only (see integrator()).
    # The quadrature templates are large: compact mode compiles them ~10x faster.
    return hy.taylor_adaptive(list(zip(V, rhs)), [0.0] * len(V), tol=tol, t_events=events,
                              compact_mode=quad is not None)


def compiled_averaged_integrator(kind: str, free: bool, frozen: bool, perturber: bool, n_zonal: int, tol: float,
                                 quad=None):
    """A fresh copy of the cached compiled template of this structure (no recompilation)."""
    quad = None if quad is None else tuple(int(x) for x in quad)
    return copy.deepcopy(_template(kind, bool(free), bool(frozen), bool(perturber), int(n_zonal), float(tol), quad))


# ----------------------------------------------------------------------------- base class
class _AveragedBase:
    model_name = "averaged"

    def __init__(self, system: System, tether: Tether, rtol: float = 1e-10, attitude: str = "free",
                 frozen_elements: bool = False, method: str = "auto", engine: AveragingEngine | None = None):
        if tether is None:
            raise InputError(f"the {self.model_name} model needs a tether")
        if attitude not in ("free", "fixed"):
            raise InputError(f"attitude must be 'free' or 'fixed', got {attitude!r}")
        if not (1e-16 <= rtol <= 1e-3):
            raise InputError(f"rtol must lie in [1e-16, 1e-3], got {rtol}")
        if method not in ("auto", "closed", "engine", "compiled"):
            raise InputError(f"method must be 'auto', 'closed', 'compiled' or 'engine', got {method!r}")
        self.system, self.tether, self.rtol = system, tether, float(rtol)
        self.attitude, self.frozen = attitude, bool(frozen_elements)
        pr = system.primary
        if method == "auto":
            method = "closed" if len(pr.zonal) <= 1 or self.model_name == "spin-averaged" else "compiled"
        if self.model_name == "spin-averaged" and method == "compiled":
            method = "closed"  # the spin-averaged template already carries the zonal field of any degree
        self.method = method
        self.mu = pr.mu_km3_s2
        self.r_imp = impact_radius_km(system, tether)
        self._engine = engine

    @property
    def engine(self) -> AveragingEngine:
        if self._engine is None:
            self._engine = AveragingEngine(SpinAveragedModel(self.system, self.tether), self.mu,
                                           self.tether.inertia_per_mass_km2, self.tether.spin_rate_rad_s,
                                           self.system.perturber, degree=self.system.primary.degree)
        return self._engine

    def propagate(self, state0: InitialState, t_grid, progress: bool = False) -> Trajectory:
        """Integrate from t = 0 (``state0`` taken as the *mean* state) and sample on ``t_grid`` [s]."""
        t_grid = _check_grid(t_grid)
        if state0.u is None:
            raise InputError("an averaged propagation needs the rod state (u, w) for the spin axis")
        y0 = self.initial_vector(state0)
        wall0 = time.perf_counter()
        if self.method in ("closed", "compiled"):
            t, Y, term, t_ev, nsteps = self._run_heyoka(y0, t_grid)
        else:
            t, Y, term, t_ev, nsteps = self._run_scipy(y0, t_grid)
        wall = time.perf_counter() - wall0
        # the SciPy path counts right-hand-side evaluations, not steps: report them as such
        count = {"nfev": nsteps} if self.method == "engine" else {"nsteps": nsteps}
        return self._trajectory(t, Y, term, t_ev, {**count, "wall_s": wall, "rtol": self.rtol,
                                                   "method": self.method})

    # -- heyoka path
    def integrator(self, y0):
        """The compiled integrator set to y0 at t = 0 (one private copy per propagator, reused)."""
        ta = getattr(self, "_ta", None)
        if ta is None:
            ta = self._ta = compiled_averaged_integrator(self.model_name, self.attitude == "free", self.frozen,
                                                         self.system.perturber is not None, self._n_zonal(),
                                                         self.rtol, self._quad_structure())
        else:
            ta.reset_cooldowns()
        ta.state[:] = y0
        p = self.parameters(y0)
        ta.pars[:] = p[: len(ta.pars)]
        ta.time = 0.0
        return ta

    def _run_heyoka(self, y0, t_grid):
        ta = self.integrator(y0)
        res = ta.propagate_grid(t_grid)
        outcome, nsteps, states = res[0], int(res[3]), res[5]
        stop = termination_of(outcome, () if self.frozen else ("impact",), float(ta.time))
        if stop is not None:
            n_ok = len(states)
            t = np.append(t_grid[:n_ok], ta.time)
            Y = np.vstack([states[:n_ok], ta.state])
            return t, Y, stop, float(ta.time), nsteps
        return t_grid, np.asarray(states), "end", None, nsteps

    # -- NumPy/SciPy path
    def _run_scipy(self, y0, t_grid):
        from scipy.integrate import solve_ivp

        def ev(t, y):
            return self.impact_function(y)

        ev.terminal, ev.direction = True, -1
        if len(t_grid) == 1:
            return t_grid, y0[None, :], "end", None, 0
        sol = solve_ivp(self.rhs, (0.0, t_grid[-1]), y0, method="DOP853", t_eval=t_grid, rtol=self.rtol,
                        atol=self.rtol * 1e-3, events=None if self.frozen else ev)
        if sol.status < 0:
            raise TetherdynError(f"integration failed: {sol.message}")
        t, Y = sol.t, sol.y.T
        if sol.status == 1:
            t = np.append(t, sol.t_events[0][0])
            Y = np.vstack([Y, sol.y_events[0][0]])
            return t, Y, "impact", float(sol.t_events[0][0]), int(sol.nfev)
        return t, Y, "end", None, int(sol.nfev)

    def _n_zonal(self) -> int:
        return 0

    def _quad_structure(self):
        return None


# ----------------------------------------------------------------------------- mean-element models
class _MeanElementBase(_AveragedBase):
    def initial_vector(self, state0: InitialState) -> np.ndarray:
        y = mean_state_from_initial(state0, self.mu)
        self.a_km = float(np.dot(y[0:3], y[0:3]) / (self.mu * (1 - np.dot(y[3:6], y[3:6]))))
        if self.a_km * (1 - np.linalg.norm(y[3:6])) <= self.r_imp:
            raise InputError("the mean periapsis minus the tether half-length is below the surface")
        return y

    def _quad_structure(self):
        """(number of J3..Jn, orbit nodes K, perturber phases) of the compiled quadrature, or None."""
        if self.method != "compiled" or self.frozen:
            return None
        n_high = max(len(self.system.primary.zonal) - 1, 0)
        K = cq.compiled_orbit_nodes(self.a_km, self.r_imp, self.system.primary.degree)
        return (n_high, K, self.engine.n_perturber)

    def quad_params(self, a_km: float) -> cf.QuadParams:
        pr, pt = self.system.primary, self.system.perturber
        tid = pt.tidal_strength_s2 if pt is not None else 0.0
        kp = tuple(pt.normal) if pt is not None else (0.0, 0.0, 1.0)
        return cf.QuadParams(self.mu, a_km, pr.J2 * pr.radius_km**2, self.tether.inertia_per_mass_km2,
                             self.tether.spin_rate_rad_s, tid, kp)

    def parameters(self, y0) -> np.ndarray:
        p = np.zeros(len(_MEAN_PARS))
        q = self.quad_params(self.a_km)
        p[_MP["mu"]], p[_MP["a"]], p[_MP["J2R2"]], p[_MP["c_t"]], p[_MP["omega"]] = q.mu, q.a, q.J2R2, q.c_t, q.omega
        p[_MP["tid"]] = q.tid
        p[[_MP["kp0"], _MP["kp1"], _MP["kp2"]]] = q.kp
        pt = self.system.perturber
        if pt is not None:
            e1, e2, _ = pt.basis()
            p[[_MP["e10"], _MP["e11"], _MP["e12"]]] = e1
            p[[_MP["e20"], _MP["e21"], _MP["e22"]]] = e2
            p[_MP["n_p"]], p[_MP["phase"]] = pt.mean_motion_rad_s, pt.phase_rad
        p[_MP["r_imp"]] = self.r_imp
        if self._quad_structure() is not None:
            p = np.concatenate([p, cq.extra_parameters(self.system, y0[0:3])])
        return p

    def impact_function(self, y) -> float:
        return self.a_km * (1 - np.linalg.norm(y[3:6])) - self.r_imp

    def _rates(self, t, H, e, h, q):
        raise NotImplementedError

    def rhs(self, t, y):
        """dy/dt of y = (H, e, h, M) in NumPy (closed forms or the engine, per ``method``)."""
        H, e, h = y[0:3], y[3:6], y[6:9]
        q = self.quad_params(self.a_km)
        dH, de, dh, dM = self._rates(t, H, e, h, q)
        n = math.sqrt(self.mu / self.a_km**3)
        if self.frozen:
            dH, de = np.zeros(3), np.zeros(3)
        if self.attitude == "fixed":
            dh = np.zeros(3)
        return np.concatenate([dH, de, dh, [n + dM]])

    def _rho_hat(self, t):
        pt = self.system.perturber
        return None if pt is None else _unit(pt.position_km(t))

    def _trajectory(self, t, Y, term, t_ev, stats) -> Trajectory:
        H, e, h, M = Y[:, 0:3], Y[:, 3:6], _unit(Y[:, 6:9]), Y[:, 9]
        r, v = mean_to_cartesian(H, e, M, self.mu, self.a_km)
        me = elements_from_milankovitch(H, e, M, self.mu)
        me.update({"Hx": H[:, 0], "Hy": H[:, 1], "Hz": H[:, 2], "ex": e[:, 0], "ey": e[:, 1], "ez": e[:, 2]})
        spin = np.full(len(t), self.tether.spin_rate_rad_s)
        stats.setdefault("n_cable", None)
        return Trajectory(t_s=t, r_km=r, v_km_s=v, model=self.model_name, system=self.system, tether=self.tether,
                          h=h, spin_rate_rad_s=spin, termination=term, t_event_s=t_ev, stats=stats,
                          mean_elements=me)


class OrbitAveragedPropagator(_MeanElementBase):
    """Doubly averaged (spin angle and mean anomaly) model; the perturber moves on its orbit."""

    model_name = "orbit-averaged"

    def _rates(self, t, H, e, h, q):
        rh = self._rho_hat(t)
        pert = rh is not None
        rhv = cf.vec(rh) if pert else (1.0, 0.0, 0.0)
        if self.method == "closed":
            out = cf.orbit_averaged_rates(cf.vec(H), cf.vec(e), cf.vec(h), rhv, q, perturber=pert)
            return cf.arr(out[0]), cf.arr(out[1]), cf.arr(out[2]), float(out[3])
        rho = None if not pert else self.system.perturber.position_km(t)
        dH, de, dh = self.engine.orbit_averaged_rates(H, e, h, rho)
        dM = cf.orbit_averaged_rates(cf.vec(H), cf.vec(e), cf.vec(h), rhv, q, perturber=pert)[3]
        return dH, de, dh, float(dM)


class PerturberAveragedPropagator(_MeanElementBase):
    """Triply averaged model (spin angle, mean anomaly, perturber phase): paper eqs. (1)-(4), (9)-(13)."""

    model_name = "perturber-averaged"

    def _rates(self, t, H, e, h, q):
        pert = self.system.perturber is not None
        if self.method == "closed":
            out = cf.perturber_averaged_rates(cf.vec(H), cf.vec(e), cf.vec(h), q, perturber=pert)
            return cf.arr(out[0]), cf.arr(out[1]), cf.arr(out[2]), float(out[3])
        dH, de, dh = self.engine.perturber_averaged_rates(H, e, h)
        dM = cf.perturber_averaged_rates(cf.vec(H), cf.vec(e), cf.vec(h), q, perturber=pert)[3]
        return dH, de, dh, float(dM)


# ----------------------------------------------------------------------------- spin-averaged model
class SpinAveragedPropagator(_AveragedBase):
    """Spin-averaged roto-translational model: Cartesian CoM orbit + spin axis h (9 states)."""

    model_name = "spin-averaged"

    def _n_zonal(self) -> int:
        return len(self.system.primary.zonal)

    def initial_vector(self, state0: InitialState) -> np.ndarray:
        r = np.asarray(state0.r_km, float)
        if np.linalg.norm(r) <= self.r_imp:
            raise InputError("the tether starts below the surface")
        return np.concatenate([r, state0.v_km_s, state0.h])

    def parameters(self, y0) -> np.ndarray:
        pr, pt, tt = self.system.primary, self.system.perturber, self.tether
        p = [pr.mu_km3_s2, pr.radius_km, *pr.zonal, tt.inertia_per_mass_km2, tt.spin_rate_rad_s, self.r_imp]
        if pt is not None:
            e1, e2, _ = pt.basis()
            p += [pt.mu_km3_s2, pt.distance_km, pt.mean_motion_rad_s, pt.phase_rad, *e1, *e2]
        else:
            p += [0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        return np.asarray(p, float)

    def impact_function(self, y) -> float:
        return float(np.dot(y[0:3], y[0:3]) - self.r_imp**2)

    def rhs(self, t, y):
        """dy/dt of y = (r, v, h) in NumPy (the engine's :class:`SpinAveragedModel`)."""
        r, v, h = y[0:3], y[3:6], y[6:9]
        pt = self.system.perturber
        rho = None if pt is None else pt.position_km(t)
        model = self.engine.model
        if self.frozen:
            a = np.zeros(3)
        else:
            a, _ = model(r, h, rho)
        a = a - self.mu * r / np.linalg.norm(r) ** 3
        dh = self.engine.spin_averaged_attitude_rate(r, h, rho) if self.attitude == "free" else np.zeros(3)
        return np.concatenate([v, a, dh])

    def _trajectory(self, t, Y, term, t_ev, stats) -> Trajectory:
        stats.setdefault("n_cable", None)
        spin = np.full(len(t), self.tether.spin_rate_rad_s)
        return Trajectory(t_s=t, r_km=Y[:, 0:3], v_km_s=Y[:, 3:6], model=self.model_name, system=self.system,
                          tether=self.tether, h=_unit(Y[:, 6:9]), spin_rate_rad_s=spin, termination=term,
                          t_event_s=t_ev, stats=stats)


MODEL_CLASSES = {"spin-averaged": SpinAveragedPropagator, "orbit-averaged": OrbitAveragedPropagator,
                 "perturber-averaged": PerturberAveragedPropagator}


def make_averaged_propagator(model: str, system: System, tether: Tether, rtol: float = 1e-10,
                             attitude: str = "free", **kw):
    """Propagator object for ``model`` (one of :data:`MODEL_CLASSES`)."""
    try:
        cls = MODEL_CLASSES[model]
    except KeyError:
        raise InputError(f"unknown averaged model {model!r}; choose one of {sorted(MODEL_CLASSES)}") from None
    return cls(system, tether, rtol=rtol, attitude=attitude, **kw)
