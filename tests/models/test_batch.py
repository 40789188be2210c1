"""heyoka's batch mode for many runs (models.batch): every registered model's batch form gives
what its scalar ``propagate`` gives on the same starts; a lane's numbers do not depend on the
other lanes or its place; a terminal event with a callback stops its lane where the scalar rule
stops (a toy system with a known answer)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tetherdyn.core.state import InitialState, output_grid
from tetherdyn.models.batch import BATCH_SIZE, Lane, propagate_lanes, propagate_many
from tetherdyn.models.registry import REGISTRY, model_start
from tetherdyn.models.terminations import Event
from tetherdyn.workflows.runner import scenario_initial_state, scenario_propagator
from tetherdyn.workflows.scenario import loads

SC = """
[primary]
preset = "moon"
zonal = [2.032366e-4, 8.475906e-6]
[perturber]
preset = "earth"
[orbit]
a_km = 3476.0
e = 0.1
i_deg = 51.8
argp_deg = 90.0
[tether]
length_km = 40.0
spin_period_s = 600.0
phi1_deg = 3.0
[propagation]
model = "{model}"
attitude = "{attitude}"
duration_days = {days}
output_step_s = {step}
rtol = {rtol}
"""


def _setup(model, attitude, days, step):
    rtol = 1e-12 if model == "full" else 1e-10
    sc = loads(SC.format(model=model, attitude=attitude, days=days, step=step, rtol=rtol))
    p = sc.propagation
    s0 = model_start(
        model,
        sc.system,
        sc.make_tether(),
        scenario_initial_state(sc),
        "osculating",
        averaging_order=p.averaging_order,
        attitude=attitude,
    )
    starts = [
        InitialState(s0.r_km + np.array([0.05 * k, -0.03 * k, 0.0]), s0.v_km_s, s0.u, s0.w)
        for k in range(BATCH_SIZE + 1)  # one full batch and a padded one
    ]
    return scenario_propagator(sc), starts, output_grid(days * 86400.0, step)


CASES = [
    ("full", "held", 1.0, 600.0),
    ("full", "free", 1.0, 600.0),
    ("spin-averaged", "free", 1.0, 600.0),
    pytest.param("orbit-averaged", "free", 400.0, 86400.0, marks=pytest.mark.slow),
    pytest.param("perturber-averaged", "held", 400.0, 86400.0, marks=pytest.mark.slow),
]


def test_every_batch_form_is_tested():
    names = {c.values[0] if hasattr(c, "values") else c[0] for c in CASES}
    assert names == {m for m, info in REGISTRY.items() if info.batch}


@pytest.mark.parametrize(("model", "attitude", "days", "step"), CASES)
def test_batch_equals_scalar(model, attitude, days, step):
    """Batch lanes and scalar runs of the same starts: the same terminations, positions within
    2e-7 km (heyoka takes its steps per lane, not the scalar's: both to the tolerance)."""
    prop, starts, grid = _setup(model, attitude, days, step)
    batch = propagate_many(model, [prop] * len(starts), starts, grid)
    for s, tb in zip(starts, batch):
        ts = prop.propagate(s, grid)
        assert tb.termination == ts.termination == "end"
        assert np.array_equal(tb.t_s, ts.t_s)
        assert np.max(np.abs(tb.r_km - ts.r_km)) < 2e-7
        if ts.h is not None:
            assert np.max(np.abs(tb.h - ts.h)) < 1e-9
        assert tb.stats["batch_size"] == BATCH_SIZE


def test_a_lane_does_not_depend_on_its_neighbours():
    """Start 0 flown in a batch of other starts, and in the last place of a padded batch of its
    own: bit-identical states."""
    prop, starts, grid = _setup("full", "free", 0.3, 600.0)
    a = propagate_many("full", [prop] * len(starts), starts, grid)[0]
    others = starts[1:BATCH_SIZE] + [starts[0]]
    b = propagate_many("full", [prop] * len(others), others, grid)[-1]
    c = propagate_many("full", [prop], [starts[0]], grid)[0]
    for x in (b, c):
        assert np.array_equal(a.r_km, x.r_km) and np.array_equal(a.u, x.u)


class _SecondCrossing:
    """A scalar terminal-event rule: continue at the first downward crossing of x = 0.5,
    stop at the second (one per lane, counted by the lane's time)."""

    def __call__(self, ta, d_sgn) -> bool:
        omega = math.sqrt(ta.pars[0])
        t1 = math.acos(0.5) / omega  # the first crossing of x = cos(omega t) = 0.5
        return ta.time < t1 + 1e-6  # True: continue


def _oscillator():
    import heyoka as hy

    x, v = hy.make_vars("x", "v")
    sys_ = [(x, v), (v, -hy.par[0] * x)]
    return [x, v], sys_, [Event("impact", x - 0.5, callback=_SecondCrossing())], False


def test_a_callback_event_stops_its_lane_where_the_scalar_rule_stops():
    """x'' = -omega^2 x from x = 1: the rule lets the first downward crossing of x = 0.5 pass
    (t = acos(0.5) / omega) and stops at the next one, t = (2 pi + acos(0.5)) / omega, each lane
    at its own omega's time, with x = cos(omega t) on the grid before it."""
    omegas = np.array([1.0, 1.3, 0.8, 1.1, 0.9])
    lanes = [
        Lane(("toy",), _oscillator, np.array([1.0, 0.0]), np.array([w**2]), 1e-15, None)
        for w in omegas
    ]
    grid = np.linspace(0.0, 12.0, 121)
    runs = propagate_lanes(lanes, grid)
    for w, run in zip(omegas, runs):
        t_stop = (2 * math.pi + math.acos(0.5)) / w
        assert run["termination"] == "impact"
        assert run["t_event"] == pytest.approx(t_stop, abs=1e-12)
        assert run["X"][-1][0] == pytest.approx(0.5, abs=1e-12)  # the state at the stop
        n = int(np.sum(grid < t_stop))
        assert len(run["t"]) == n + 1 and np.allclose(
            run["X"][:n, 0], np.cos(w * grid[:n]), atol=1e-12
        )


def test_failed_start_and_scalar_fallback():
    """A start the model refuses comes back as its InputError; a model without a batch form
    (the DE421 averaged ones) runs its scalar propagate."""
    prop, starts, grid = _setup("full", "held", 0.1, 600.0)
    bad = replace(starts[0], r_km=np.array([1000.0, 0.0, 0.0]))
    out = propagate_many("full", [prop, prop], [starts[0], bad], grid)
    assert out[0].termination == "end" and "below the surface" in str(out[1])
    assert REGISTRY["orbit-averaged-de421"].batch is None


IMPACT = SC.replace("e = 0.1", "e = 0.3").replace("i_deg = 51.8", "i_deg = 75.0")


@pytest.mark.slow  # 24 s in the fast loop
def test_impacts_at_their_own_times():
    """Orbits that impact at different times (the Earth's tide at i = 75 deg raises e): heyoka
    stops a whole batch at the first lane's event; the others resume and impact when the
    scalar runs do; a lane is bit for bit its own run until the batch's first event, and within
    1e-6 km of it after (resumed from a step heyoka cut short: measured 4e-8 km)."""
    sc = loads(
        IMPACT.format(model="orbit-averaged", attitude="held", days=400, step=86400.0, rtol=1e-10)
    )
    p = sc.propagation
    s0 = model_start(
        "orbit-averaged",
        sc.system,
        sc.make_tether(),
        scenario_initial_state(sc),
        "osculating",
        averaging_order=p.averaging_order,
        attitude="held",
    )
    along = s0.v_km_s / np.linalg.norm(s0.v_km_s)
    dv = [0.004 * k * along for k in (0, 1, -1, 2, -2, 3)]
    starts = [InitialState(s0.r_km, s0.v_km_s + d, s0.u, s0.w) for d in dv]
    prop, grid = scenario_propagator(sc), output_grid(400 * 86400.0, 86400.0)
    batch = propagate_many("orbit-averaged", [prop] * len(starts), starts, grid)
    times = []
    for s, tb in zip(starts, batch):
        ts = prop.propagate(s, grid)
        assert tb.termination == ts.termination == "impact"
        assert tb.t_event_s == pytest.approx(ts.t_event_s, rel=1e-9)
        assert len(tb) == len(ts)
        times.append(tb.t_event_s)
    assert max(times) - min(times) > 86400.0  # different impact days
    first = min(times)  # the batch's first impact: until then every lane is bit for bit its own
    for k in (3, 4):
        alone = propagate_many("orbit-averaged", [prop], [starts[k]], grid)[0]
        n = int(np.searchsorted(grid, first)) - 1  # rows before the step the first event cut
        assert np.array_equal(alone.r_km[:n], batch[k].r_km[:n])
        # resumed from a step heyoka cut short, a lane differs at the integration tolerance
        assert alone.t_event_s == pytest.approx(batch[k].t_event_s, rel=1e-10)
        assert np.max(np.abs(alone.r_km - batch[k].r_km)) < 1e-6
