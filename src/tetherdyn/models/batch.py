"""Many runs of one model at once: heyoka's batch mode, one SIMD lane per run.

A Monte Carlo flies one compiled structure many times with other starts and parameters. heyoka's
batch integrator (``taylor_adaptive_batch``) integrates ``B`` such runs in the lanes of one SIMD
register (``B = heyoka.recommended_simd_size()``: 4 doubles with AVX2), each lane with its own
step sizes and terminal events, at about the cost of one scalar run (benchmarks/
bench_montecarlo.py). A lane's states depend on its own inputs only, bit for bit, until a
terminal event in another lane stops the batch; it then resumes from a step heyoka cut short and
differs from its run alone at the integration tolerance (tests/models/test_batch.py: 4e-8 km).
The Monte Carlo fixes which samples share a batch, so a sample computes the same bits on any
number of workers.

:func:`propagate_many` takes propagators built by the registry (one per run: each run may fly
another tether or field) and their starts, groups the runs by compiled structure and returns one
:class:`~tetherdyn.models.trajectory.Trajectory` per run, as ``propagate`` would. What a model
needs for this is one function in the registry entry (``ModelInfo.batch``): ``lane(prop,
state0) -> Lane`` (its structure key, initial vector, parameters, equations and how its states
become a Trajectory); a model without one (the DE421 ones, whose parameters change per ephemeris
segment) is run by its scalar ``propagate``.

Events: terminal events without a callback stop their lane as in scalar mode. A terminal event
with a callback (the full model's rod-interior impact, which stops only when the rod's closest
point lies on the rod) cannot continue a lane in batch mode: it becomes a non-terminal event
whose callback evaluates the scalar rule at the trigger time (heyoka's dense output) and, where
the rule stops, records the lane's termination; the lane's states after it are dropped.
"""

from __future__ import annotations

import copy
import functools
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

import numpy as np

from ..core.errors import TetherdynError
from ..core.validation import check_grid
from .terminations import Event, termination_of
from .trajectory import Trajectory

__all__ = [
    "BATCH_SIZE",
    "Lane",
    "averaged_lane",
    "full_lane",
    "propagate_lanes",
    "propagate_many",
]


def _simd_size() -> int:
    import heyoka as hy

    return int(hy.recommended_simd_size())


#: lanes of one batch integrator (the SIMD width of doubles on this CPU)
BATCH_SIZE = _simd_size()


@dataclass(frozen=True)
class Lane:
    """One run, ready for a batch integrator.

    Attributes
    ----------
    key : tuple
        The compiled structure (runs of equal keys share one batch integrator).
    build : Callable
        ``build() -> (variables, equations, events, compact)``: the heyoka system, the
        :class:`~tetherdyn.models.terminations.Event` list, compact mode.
    x0 : numpy.ndarray
        Initial vector of the run.
    pars : numpy.ndarray
        Its runtime parameters.
    tol : float
        heyoka's tolerance.
    finish : Callable
        ``finish(t, X, termination, t_event, stats) -> Trajectory``: the propagator's own.
    """

    key: tuple
    build: Callable[[], tuple]
    x0: np.ndarray
    pars: np.ndarray
    tol: float
    finish: Callable[..., Trajectory]


# ----------------------------------------------------------------------------- lanes of models
def _full_system(st):
    from .full_model import build_equations, compact_mode

    V, sys_, events = build_equations(st)
    return V, sys_, events, compact_mode(st)


def full_lane(prop, state0) -> Lane | None:
    """The :class:`Lane` of a :class:`~tetherdyn.models.full_propagator.FullPropagator` run.

    Parameters
    ----------
    prop : FullPropagator
        The propagator (its structure, tolerance, tether).
    state0 : InitialState
        The osculating start.

    Returns
    -------
    Lane or None
        None for a structure with the DE421 ephemeris (its parameters change per segment) or a
        propagator on the DOP853 path (a whole field of high degree, no Taylor integrator).

    Raises
    ------
    InputError
        A start the propagator refuses (slack cable, rod below the surface, no rod state).
    """
    st = prop.structure
    if st.ephemeris_degree > 0 or getattr(prop, "integrator_name", "taylor") != "taylor":
        return None
    prop._check_initial(state0)
    x0, pars = prop.start_vector(state0)

    def finish(t, X, termination, t_event, stats):
        return prop._trajectory(t, X, termination, t_event, stats, pars)

    return Lane(("full", st), functools.partial(_full_system, st), x0, pars, prop.rtol, finish)


def _averaged_system(kind, free, frozen, perturber, n_zonal, quad, order):
    from .averaged.equations import mean_equations, spin_equations

    if kind == "spin-averaged":
        V, rhs, ev = spin_equations(n_zonal, free, frozen, perturber, order)
    else:
        V, rhs, ev = mean_equations(kind, free, frozen, perturber, quad, order)
    events = [] if frozen else [Event("impact", ev)]
    return V, list(zip(V, rhs)), events, quad is not None


def averaged_lane(prop, state0) -> Lane | None:
    """The :class:`Lane` of a spin-, orbit- or perturber-averaged run (heyoka's path).

    Parameters
    ----------
    prop : _AveragedBase
        The propagator (:mod:`tetherdyn.models.averaged.propagators`).
    state0 : InitialState
        The mean start.

    Returns
    -------
    Lane or None
        None for the SciPy engine path (``method = "engine"``).

    Raises
    ------
    InputError
        A start the propagator refuses.
    """
    if prop.method not in ("closed", "compiled"):
        return None
    if state0.u is None:
        from ..core.errors import InputError

        raise InputError("an averaged propagation needs the rod state (u, w) for the spin axis")
    run = prop.plan(state0)
    n_zonal = prop._n_zonal()
    quad = None if run.quad is None else tuple(int(x) for x in run.quad)
    args = (
        prop.model_name,
        prop.attitude == "free",
        bool(prop.frozen),
        prop.system.perturber is not None,
        int(n_zonal),
        quad,
        int(prop.order),
    )

    def finish(t, X, termination, t_event, stats):
        stats = {**stats, "method": prop.method, "averaging_order": prop.order}
        return prop._trajectory(run, t, X, termination, t_event, stats)

    return Lane(
        ("averaged", *args),
        functools.partial(_averaged_system, *args),
        np.asarray(run.y0, float),
        np.asarray(run.pars, float),
        prop.rtol,
        finish,
    )


# ----------------------------------------------------------------------------- the integrator
class _StopRule:
    """A batch non-terminal event that applies a scalar terminal event's callback at the trigger
    time and records where it stops (module docstring)."""

    def __init__(self, index: int, rule: Callable):
        self.index, self.rule = index, rule
        self.stops: dict[int, tuple[float, np.ndarray]] = {}

    def __call__(self, ta, t, d_sgn, idx) -> None:
        if idx in self.stops:
            return
        times = np.array(ta.time, dtype=float)
        times[idx] = t
        ta.update_d_output(times, rel_time=False)
        state = np.array(ta.d_output[:, idx])
        view = SimpleNamespace(state=state, time=float(t), pars=np.array(ta.pars[:, idx]))
        if not self.rule(view, d_sgn):
            self.stops[idx] = (float(t), state)


def _outcomes():
    import heyoka as hy

    return hy.taylor_outcome.time_limit, hy.taylor_outcome.success


_TIME_LIMIT, _SUCCESS = _outcomes()
#: compiled batch templates: (structure key, tolerance, batch size) -> (integrator, names, ...)
_TEMPLATES: dict[tuple, tuple] = {}
_MAX_TEMPLATES = 16


def _template_for(lane: Lane, batch_size: int) -> tuple:
    """The compiled batch integrator of the lane's structure (once per process), its terminal
    events' names and the names of its stop rules."""
    import heyoka as hy

    cache_key = (lane.key, float(lane.tol), int(batch_size))
    if cache_key in _TEMPLATES:
        return _TEMPLATES[cache_key]
    V, sys_, events, compact = lane.build()
    t_events, nt_events, names, stop_names = [], [], [], []
    for i, ev in enumerate(events):
        direction = getattr(hy.event_direction, ev.direction)
        if ev.callback is None:
            t_events.append(hy.t_event_batch(ev.expression, direction=direction))
            names.append(ev.name)
        else:
            nt_events.append(
                hy.nt_event_batch(ev.expression, _StopRule(i, ev.callback), direction=direction)
            )
            stop_names.append(ev.name)
    ta = hy.taylor_adaptive_batch(
        sys_,
        np.zeros((len(V), batch_size)),
        tol=float(lane.tol),
        compact_mode=compact,
        t_events=t_events,
        nt_events=nt_events,
    )
    if len(_TEMPLATES) >= _MAX_TEMPLATES:
        _TEMPLATES.pop(next(iter(_TEMPLATES)))
    _TEMPLATES[cache_key] = (ta, tuple(names), tuple(stop_names))
    return _TEMPLATES[cache_key]


def propagate_lanes(
    lanes: Sequence[Lane], t_grid, batch_size: int = BATCH_SIZE
) -> list[dict[str, Any]]:
    """Integrate runs of one structure in batches of ``batch_size`` lanes.

    heyoka's batch ``propagate_grid`` stops every lane when a terminal event fires in one of
    them (the others where their current step was cut, outcome ``success``): the batch is then
    restarted for the lanes still running, each from its own time on its remaining grid
    points, a finished lane's place taken by a copy of a running one.

    Parameters
    ----------
    lanes : Sequence[Lane]
        The runs (equal ``key`` and ``tol``).
    t_grid : numpy.ndarray
        Output times (s), starting at 0.
    batch_size : int
        Lanes per batch integrator (a short last batch is padded with copies of its runs).

    Returns
    -------
    list[dict]
        Per run: ``t`` (s), ``X`` (states), ``termination``, ``t_event`` (s or None),
        ``nsteps`` and ``error`` (a message, or None).
    """
    t_grid = check_grid(t_grid)
    if not lanes:
        return []
    base, names, stop_names = _template_for(lanes[0], batch_size)
    out: list[dict[str, Any]] = []
    for first in range(0, len(lanes), batch_size):
        out += _one_batch(base, list(lanes[first : first + batch_size]), t_grid, names, stop_names)
    return out


class _Run:
    """The state of one lane's run across the restarts of its batch."""

    def __init__(self, n_grid: int, lane: Lane):
        self.X = np.full((n_grid, len(lane.x0)), np.nan)
        self.X[0] = lane.x0
        self.t, self.i = 0.0, 1  # its time, and the index of its next grid point
        self.nsteps = 0
        self.result: dict[str, Any] | None = None

    def finish(self, t_grid, termination, t_stop=None, x_stop=None, error=None) -> None:
        if termination == "end":
            t, X = t_grid, self.X
        else:
            n = int(np.searchsorted(t_grid, t_stop, side="left")) if t_stop is not None else 0
            if termination == "error":
                n = int(np.sum(np.all(np.isfinite(self.X), axis=1)))
            t, X = t_grid[:n], self.X[:n]
            if termination != "error":
                t, X = np.append(t, t_stop), np.vstack([X, x_stop])
        self.result = {
            "t": t,
            "X": X,
            "termination": termination,
            "t_event": t_stop if termination not in ("end", "error") else None,
            "nsteps": self.nsteps,
            "error": error,
        }


def _columns(runs: list[_Run], slots: list[int], t_grid) -> tuple[np.ndarray, list[np.ndarray]]:
    """The batch grid (points x lanes): each slot's run from its time over its remaining grid
    points, shorter columns filled with points between its time and its next grid point (or,
    when that gap is too small to hold them, just after the end); and each column's grid
    index per point (-1: not a grid point)."""
    rem = [t_grid[runs[r].i :] for r in slots]
    m = max(len(x) for x in rem) + 1
    cols, where = [], []
    for r, x in zip(slots, rem):
        k = m - 1 - len(x)
        t0 = runs[r].t
        nxt = x[0] if len(x) else t_grid[-1]
        fill = t0 + (nxt - t0) * np.arange(1, k + 1) / (k + 1)
        idx = np.concatenate([[-1], np.full(k, -1), np.arange(runs[r].i, len(t_grid))])
        col = np.concatenate([[t0], fill, x])
        if k and not np.all(np.diff(col) > 0):  # the gap cannot hold them: after the end
            end = t_grid[-1]
            after = end + np.abs(end) * 1e-12 * np.arange(1, k + 1) + 1e-9 * np.arange(1, k + 1)
            col = np.concatenate([[t0], x, after])
            idx = np.concatenate([[-1], np.arange(runs[r].i, len(t_grid)), np.full(k, -1)])
        cols.append(col)
        where.append(idx.astype(int))
    return np.stack(cols, axis=1), where


def _one_batch(base, group: list[Lane], t_grid, names, stop_names) -> list[dict[str, Any]]:
    B = base.state.shape[1]
    runs = [_Run(len(t_grid), lane) for lane in group]
    ta = copy.deepcopy(base)
    npar = ta.pars.shape[0]
    slots = [j % len(group) for j in range(B)]  # slot -> run (copies pad a short batch)
    ta.state[:] = np.stack([group[r].x0 for r in slots], axis=1)
    ta.pars[:] = np.stack([group[r].pars[:npar] for r in slots], axis=1)
    ta.set_time(np.zeros(B))
    rules = [ev.callback for ev in ta.nt_events]
    while True:
        grid, where = _columns(runs, slots, t_grid)
        for rule in rules:
            rule.stops.clear()
        states = ta.propagate_grid(grid)[1]
        owner = {}  # run -> the slot that computed it this round (the first one)
        for j, r in enumerate(slots):
            owner.setdefault(r, j)
        for r, j in owner.items():
            run = runs[r]
            if run.result is not None:
                continue
            outcome, _, _, nst = ta.propagate_res[j]
            run.nsteps += int(nst)
            rows = where[j] >= 0
            run.X[where[j][rows]] = states[rows, :, j]
            t_now = float(ta.time[j])
            hits = [
                (rule.stops[j], name) for rule, name in zip(rules, stop_names) if j in rule.stops
            ]
            try:
                stop = termination_of(outcome, names, t_now)
            except TetherdynError as exc:
                if int(outcome) != int(_SUCCESS):
                    run.finish(t_grid, "error", error=str(exc))
                    continue
                stop = None  # stopped by another lane's terminal event: resume
            if hits:  # a rod-interior impact a stop rule recorded (before t_now) comes first
                (t_hit, x_hit), name = min(hits, key=lambda h: h[0][0])
                run.finish(t_grid, name, t_hit, x_hit)
                continue
            if outcome == _TIME_LIMIT:
                run.finish(t_grid, "end")
            elif stop is not None:
                run.finish(t_grid, stop, t_now, np.array(ta.state[:, j]))
            else:
                run.t = t_now
                run.i = int(np.searchsorted(t_grid, t_now, side="right"))
                if run.i >= len(t_grid):  # at the end already
                    run.finish(t_grid, "end")
        live = [r for r in range(len(group)) if runs[r].result is None]
        if not live:
            break
        new = [r if runs[r].result is None else live[j % len(live)] for j, r in enumerate(slots)]
        src = {r: owner[r] for r in live}
        state = np.array(ta.state)
        times = np.array(ta.time)
        for j, r in enumerate(new):
            ta.state[:, j] = state[:, src[r]]
            times[j] = times[src[r]]
            ta.pars[:, j] = group[r].pars[:npar]
        ta.set_time(times)
        slots = new
    return [run.result for run in runs]  # type: ignore[misc]


def propagate_many(
    model: str, props: Sequence, states: Sequence, t_grid
) -> list[Trajectory | Exception]:
    """Propagate run ``k`` = (``props[k]``, ``states[k]``) for every k, in batches where the model
    has a batch form (module docstring), else one by one.

    Parameters
    ----------
    model : str
        The registry name of the propagators' model.
    props : Sequence
        One propagator per run (built by :func:`tetherdyn.models.registry.make_propagator`).
    states : Sequence
        The start each propagator takes.
    t_grid : numpy.ndarray
        Output times (s).

    Returns
    -------
    list
        Per run its Trajectory (``stats`` with ``nsteps``, ``wall_s`` (the batch's per lane),
        ``rtol``, ``batch_size``), or the :class:`~tetherdyn.core.errors.TetherdynError` that
        ended it (``InputError`` for a start the model refuses).
    """
    from .registry import model_info

    t_grid = check_grid(t_grid)
    lane_of = model_info(model).batch_lane
    results: list[Trajectory | Exception | None] = [None] * len(props)
    groups: dict[tuple, list[tuple[int, Lane]]] = {}
    for k, (prop, s0) in enumerate(zip(props, states)):
        try:
            lane = None if lane_of is None else lane_of(prop, s0)
            if lane is None:
                results[k] = prop.propagate(s0, t_grid)
                continue
        except TetherdynError as exc:
            results[k] = exc
            continue
        groups.setdefault((lane.key, lane.tol), []).append((k, lane))
    for members in groups.values():
        lanes = [lane for _, lane in members]
        t0 = time.perf_counter()
        runs = propagate_lanes(lanes, t_grid)
        wall = (time.perf_counter() - t0) / len(lanes)
        for (k, lane), run in zip(members, runs):
            if run["error"] is not None:
                results[k] = TetherdynError(f"integration failed: {run['error']}")
                continue
            stats = {
                "nsteps": run["nsteps"],
                "wall_s": wall,
                "rtol": lane.tol,
                "batch_size": BATCH_SIZE,
            }
            results[k] = lane.finish(run["t"], run["X"], run["termination"], run["t_event"], stats)
    return results  # type: ignore[return-value]
