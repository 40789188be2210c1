"""One contract over every registered model (poliastro's test over ALL_PROPAGATORS).

For each model of :data:`tetherdyn.models.registry.REGISTRY`:

* a published case: the J2 regression of the node, dOmega/dt = -3/2 n J2 (R/p)^2 cos i (Vallado,
  Fundamentals of Astrodynamics, eq. 9-41), measured by each model on a short tether around a
  J2-only Moon with no perturber;
* grid checks: a grid that does not increase, holds NaN or is empty is refused (InputError);
* the result: sampled exactly on the grid, ``termination == "end"``, finite, the step count and
  wall time in ``stats``;
* reuse: one propagator run on two different orbits gives, on the second, the same arrays as a
  fresh instance, to the last bit (no state kept between runs).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tetherdyn import Tether, initial_state, output_grid
from tetherdyn.core.errors import InputError
from tetherdyn.core.options import MODELS
from tetherdyn.environment.bodies import Primary, System, moon
from tetherdyn.models.registry import REGISTRY, make_propagator, model_start
from tetherdyn.models.terminations import TERMINATIONS

R = 1738.0
J2 = 2.032366e-4
MU = 4902.801056
#: run length by what the model resolves: the spin (2 days), or only the mean elements (20 days)
DAYS = {
    m: 2.0 if "mean anomaly" not in info.averages_over else 20.0 for m, info in REGISTRY.items()
}


#: the elastic model: a soft line (E = 1 GPa) of two beads keeps its segment modes slow
OPTIONS = {"elastic": {"beads": 2}}


def _tether(model, length_km):
    if model != "elastic":
        return Tether.from_period(length_km, 600.0)
    from tetherdyn.tether.elastic import Cable, ElasticTether
    from tetherdyn.tether.materials import custom_material

    cable = Cable(custom_material(1.0, 975.0), 1.0)
    return ElasticTether(length_km, 500.0, 500.0, 2 * math.pi / 600.0, cable).stretched_tether()


def _j2_moon() -> System:
    m = moon()
    return System(Primary(name=m.name, mu_km3_s2=m.mu_km3_s2, radius_km=m.radius_km, zonal=(J2,)))


def _start(model, system, tether, a_km, e, i_deg):
    s0 = initial_state(system, a_km, e, math.radians(i_deg), 0.3, 1.0, 0.0, tether)
    return model_start(model, system, tether, s0, "osculating")  # the start the model takes


def _raan(tr) -> np.ndarray:
    if tr.mean_elements is not None and "raan" in tr.mean_elements:
        return np.unwrap(np.asarray(tr.mean_elements["raan"]))
    return np.unwrap(np.asarray(tr.elements()["raan"]))


def test_registry_is_the_one_list_of_models():
    assert tuple(REGISTRY) == MODELS
    assert {m.kind for m in REGISTRY.values()} == {"full", "averaged"}
    with pytest.raises(InputError, match="unknown model"):
        make_propagator("kepler", _j2_moon(), None)


@pytest.mark.parametrize("model", MODELS)
def test_published_j2_node_regression(model):
    system = _j2_moon()
    tether = _tether(model, 2.0)  # short rod: the tether terms are ~1e-6 of J2's
    a, e, i = 2.0 * R, 0.05, 50.0
    prop = make_propagator(model, system, tether, rtol=1e-11, **OPTIONS.get(model, {}))
    grid = output_grid(DAYS[model] * 86400.0, 600.0)
    tr = prop.propagate(_start(model, system, tether, a, e, i), grid)
    n = math.sqrt(MU / a**3)
    p = a * (1 - e * e)
    expected = -1.5 * n * J2 * (R / p) ** 2 * math.cos(math.radians(i))
    rate = np.polyfit(tr.t_s, _raan(tr), 1)[0]
    # first order in J2 (the mean rate differs at O(J2)); the osculating full model's slope
    # carries its short-period terms over the whole number of orbits fitted
    assert rate == pytest.approx(expected, rel=2e-3 if REGISTRY[model].kind == "averaged" else 1e-2)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize(
    "grid",
    [np.array([0.0, 10.0, 5.0]), np.array([0.0, np.nan, 20.0]), np.array([])],
    ids=["decreasing", "nan", "empty"],
)
def test_bad_grids_are_refused(model, grid):
    system = _j2_moon()
    tether = _tether(model, 2.0)
    prop = make_propagator(model, system, tether, **OPTIONS.get(model, {}))
    with pytest.raises(InputError):
        prop.propagate(_start(model, system, tether, 2.0 * R, 0.05, 50.0), grid)


@pytest.mark.slow
@pytest.mark.parametrize("model", MODELS)
def test_result_contract_and_reuse_equals_fresh(model):
    system = System(_j2_moon().primary, None)
    tether = _tether(model, 20.0)
    days = DAYS[model] / 4
    grid = output_grid(days * 86400.0, 1800.0)
    orbits = [(1.3 * R, 0.05, 40.0), (5.0 * R, 0.75, 70.0)]
    opts = OPTIONS.get(model, {})
    used = make_propagator(model, system, tether, rtol=1e-10, **opts)
    first = used.propagate(_start(model, system, tether, *orbits[0]), grid)
    again = used.propagate(_start(model, system, tether, *orbits[1]), grid)
    fresh = make_propagator(model, system, tether, rtol=1e-10, **opts).propagate(
        _start(model, system, tether, *orbits[1]), grid
    )
    for tr in (first, again):
        assert tr.termination == "end" and tr.t_event_s is None and tr.termination in TERMINATIONS
        np.testing.assert_array_equal(tr.t_s, grid)
        assert np.all(np.isfinite(tr.r_km)) and np.all(np.isfinite(tr.v_km_s))
        assert tr.stats["wall_s"] >= 0 and ("nsteps" in tr.stats or "nfev" in tr.stats)
        assert tr.model == model
    for name in ("r_km", "v_km_s", "h", "u", "w", "spin_rate_rad_s"):
        a, b = getattr(again, name), getattr(fresh, name)
        if a is None:
            assert b is None
        else:
            np.testing.assert_array_equal(a, b, err_msg=f"{model}: {name} after reuse")
    if again.mean_elements is not None:
        for k, v in again.mean_elements.items():
            np.testing.assert_array_equal(v, fresh.mean_elements[k], err_msg=f"{model}: mean {k}")
