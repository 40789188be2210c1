"""The full model integrated by DOP853 on a compiled right-hand side (the fast real field).

heyoka's Taylor method carries the whole field through its Taylor jet: at order ~15 each step
costs ~270 evaluations of the right-hand side (measured at LP165P 50 x 50 with the tether), which
pays for small right-hand sides (the zonal field, a few hundred operations) and not for the
whole field (2,600 coefficients at 50 x 50, evaluated at every mass node). Here the *same
equations* (:func:`tetherdyn.models.full_model.build_equations`: the exact node sum, the same
orientation, ephemeris segments and events) are compiled once by heyoka as a plain function
(``heyoka.cfunc``: the right-hand side and the event functions, one call) and integrated by the
Dormand-Prince 8(5,3) method (Hairer's DOP853 through :class:`scipy.integrate.ode`), 12
evaluations a step. The whole field enters summed over degree at each order
(:mod:`tetherdyn.environment.sh_order_sums`, ``ModelStructure.sh_by_order``: the same field to
rounding in half the operations).

* Tolerances: DOP853 integrates the state divided by the scale of each block at t = 0 (|r|,
  |v|, 1 for u, |w|), with relative and absolute tolerance the propagator's ``rtol``.
* Output: the integrator stops exactly at every output time (it restarts there: ~20 extra
  evaluations each).
* Events: the event functions are evaluated after every accepted step (DOP853's ``solout``);
  a crossing in the event's direction is located by Brent's method on re-integrations from
  the step's start (to 1e-9 of the step), and the event's callback (the rod's closest point)
  decides whether the run stops, as in the Taylor integrator.

docs/decisions.md, "GRAIL's Moon and a fast real field" (the measured cost and accuracy).
"""

from __future__ import annotations

import functools
import time

import numpy as np

from ..core.errors import TetherdynError
from ..core.progress import progress_bar
from .full_model import ModelStructure, build_equations, ephemeris_segment_parameters
from .terminations import kept_samples

__all__ = ["compiled_rhs", "propagate_dop853"]


@functools.lru_cache(maxsize=16)
def compiled_rhs(st: ModelStructure):
    """The compiled right-hand side and event functions of structure ``st`` (cached).

    One function (the field's recursion shared by the derivatives and the events by heyoka's
    common-subexpression elimination); heyoka's disk cache keeps it across runs.

    Parameters
    ----------
    st : ModelStructure
        The structure (:func:`tetherdyn.models.full_model.structure_of`).

    Returns
    -------
    cfunc : heyoka compiled function
        ``cfunc(y, pars=p, time=t)`` -> the ``st.n_state`` derivatives, then one value per event.
    events : tuple
        The :class:`tetherdyn.models.terminations.Event` rows, in output order.

    References
    ----------
    heyoka's compiled functions (Biscani and Izzo); docs/physics.md section 3.
    """
    import heyoka as hy

    V, sys_, events = build_equations(st)
    fn = [rhs for _, rhs in sys_] + [ev.expression for ev in events]
    return hy.cfunc(fn, vars=V, compact_mode=True), tuple(events)


class _At:
    """What an event callback reads of an integrator: ``state``, ``pars``, ``time``."""

    def __init__(self, y, pars, t):
        self.state, self.pars, self.time = y, pars, t


def _crossed(direction: str, g0: float, g1: float) -> bool:
    if direction == "negative":
        return g0 > 0.0 >= g1
    if direction == "positive":
        return g0 < 0.0 <= g1
    return (g0 > 0.0 >= g1) or (g0 < 0.0 <= g1)


def _scales(y0: np.ndarray, n_state: int) -> np.ndarray:
    """Per-component scale of the absolute tolerance: |r|, |v|, 1 (u), |w| of the start."""
    s = np.empty(n_state)
    s[0:3] = np.linalg.norm(y0[0:3])
    s[3:6] = np.linalg.norm(y0[3:6])
    if n_state == 12:
        s[6:9] = 1.0
        s[9:12] = max(float(np.linalg.norm(y0[9:12])), 1e-12)
    return s


def propagate_dop853(prop, x0: np.ndarray, t_grid: np.ndarray, progress: bool = False, pars=None):
    """Integrate ``prop``'s full model from ``x0`` with DOP853 and sample it on ``t_grid``.

    Parameters
    ----------
    prop : FullPropagator
        Structure, system, parameters, rtol and pieces of the run.
    x0 : numpy.ndarray
        Initial state (n_state,).
    t_grid : numpy.ndarray
        Checked output times (s).
    progress : bool
        Show a progress bar.
    pars : numpy.ndarray or None
        The run's parameters (:meth:`FullPropagator.start_vector`; None: ``prop.pars``).

    Returns
    -------
    t : numpy.ndarray
        Output times reached (s), the event time appended when an event stopped the run.
    X : numpy.ndarray
        States at those times.
    termination : str
        ``"end"``, an event's name, or ``"interrupted"``.
    t_event : float or None
        Time of the terminal event (s).
    stats : dict
        ``nsteps``, ``nfev`` (evaluations of the compiled function), ``wall_s``, ``rtol``,
        ``integrator = "dop853"``.

    Raises
    ------
    TetherdynError
        DOP853 failed (step size underflow, too many steps) or the state became non-finite.

    References
    ----------
    Hairer, Norsett and Wanner, Solving Ordinary Differential Equations I (1993), sec. II.10
    (DOP853); module docstring.
    """
    from scipy.integrate import ode
    from scipy.optimize import brentq

    st = prop.structure
    cf, events = compiled_rhs(st)
    n = st.n_state
    pars = np.array((prop.pars if pars is None else pars)[: cf.nparams], float)
    buf = np.empty(n + len(events))
    counter = {"nfev": 0, "nsteps": 0}
    scale = _scales(x0, n)  # DOP853 integrates y / scale (one absolute tolerance for all)

    at = {"t": None, "q": None}  # where ``buf`` was last evaluated

    def f(t, q):
        counter["nfev"] += 1
        cf(q * scale, buf, pars, t)  # positional: 1 us less a call than keywords
        at["t"], at["q"] = t, q.copy()
        return buf[:n] / scale

    def g_at(t, q):
        # DOP853's last evaluation of an accepted step is at its end (first same as last):
        # the event values at the point solout sees are usually in buf already
        if at["t"] != t or not np.array_equal(at["q"], q):
            cf(q * scale, buf, pars, t)  # positional: 1 us less a call than keywords
            at["t"], at["q"] = t, np.array(q)
        return buf[n:].copy()

    last = {}

    def solout(t, y):
        if "t" in last and t == last["t"]:
            return 0
        counter["nsteps"] += 1
        g = g_at(t, y)
        if "g" in last:
            for k, ev in enumerate(events):
                if _crossed(ev.direction, last["g"][k], g[k]):
                    cb = ev.callback
                    # a callback that lets the run go on at both ends of the step (the rod's
                    # closest point far outside the rod): no stop, no location
                    if cb is not None and all(
                        cb(_At(q * scale, pars, tq), 0)
                        for tq, q in ((last["t"], last["y"]), (t, y))
                    ):
                        continue
                    last["hit"] = (k, last["t"], last["y"].copy(), t, np.array(y))
                    return -1
        last.update(t=t, y=np.array(y), g=g)
        return 0

    def make(t0, y0, watch: bool = True):
        r = ode(f).set_integrator("dop853", rtol=prop.rtol, atol=prop.rtol, nsteps=10**9)
        if watch:
            r.set_solout(solout)
            last.clear()
        r.set_initial_value(y0 / scale, t0)
        return r

    out = np.empty((len(t_grid), n))
    out[0] = x0
    filled = 1
    termination, t_event, event_state = "end", None, None
    wall0 = time.perf_counter()
    bar = progress_bar(
        progress,
        total=float(t_grid[-1]),
        unit="days",
        scale=1 / 86400.0,
        desc=f"propagating ({prop.model_name} model, DOP853)",
    )
    y = np.array(x0, float)
    try:
        for t_a, t_b, seg in prop._pieces(t_grid):
            if seg is not None:
                ephemeris_segment_parameters(st, prop.system, pars, seg)
            r = make(t_a, y)
            lo = int(np.searchsorted(t_grid, t_a, side="right"))
            hi = int(np.searchsorted(t_grid, t_b, side="right"))
            targets = list(t_grid[lo:hi])
            if not targets or targets[-1] != t_b:
                targets.append(t_b)
            k = 0
            while k < len(targets):
                tk = float(targets[k])
                yk = r.integrate(tk) * scale
                code = r.get_return_code()
                if code == 2 and "hit" in last:  # an event crossed within the last step
                    j, ta_, qa, tb_, qb = last.pop("hit")
                    cb = events[j].callback
                    ya, yb = qa * scale, qb * scale
                    te, qe = _locate(make, brentq, ta_, ya, tb_, j, g_at)
                    ye = qe * scale
                    if cb is None or not cb(_At(ye, pars, te), 0):
                        filled = lo + min(k, hi - lo)  # the grid points before the event
                        termination, t_event, event_state = events[j].name, te, ye
                        break
                    if tb_ < tk:
                        r = make(tb_, yb)  # the run goes on past the crossing
                        continue
                    yk = yb  # the crossing step ended at the target
                if code < 0 or not np.all(np.isfinite(yk)):
                    raise TetherdynError(
                        f"integration failed at t = {r.t} s: DOP853 return code {code}"
                    )
                if lo + k < hi:
                    out[lo + k] = yk
                    filled = lo + k + 1
                k += 1
                y = np.array(yk)
            if termination != "end":
                break
            bar.update(float(t_b) - bar.n)
    except KeyboardInterrupt:
        termination = "interrupted"
    finally:
        bar.close()
    wall = time.perf_counter() - wall0
    tt, X = kept_samples(t_grid, out, filled, t_event, event_state)
    stats = {
        "nsteps": counter["nsteps"],
        "nfev": counter["nfev"],
        "wall_s": wall,
        "rtol": prop.rtol,
        "integrator": "dop853",
    }
    return tt, X, termination, t_event, stats


def _locate(make, brentq, ta: float, ya: np.ndarray, tb: float, j: int, g_at):
    """Time and scaled state where event ``j`` crosses zero in (ta, tb]: Brent's method on
    re-integrations from (ta, ya) (``ya`` unscaled)."""

    def state(t):  # the scaled state (what g_at takes)
        r = make(ta, ya, watch=False)
        return r.integrate(t) if t > ta else r.y

    def g(t):
        return float(g_at(t, state(t))[j])

    try:
        te = brentq(g, ta, tb, xtol=1e-9 * max(tb - ta, 1e-9), rtol=1e-15)
    except ValueError:  # no sign change left between the ends (a touch): stop at tb
        te = tb
    return te, state(te)
