"""The registry is the one list of models, and its one door gives the clear errors.

The names of :data:`tetherdyn.core.options.MODELS` (read by the core layer and the scenario
files), the entries of :data:`tetherdyn.models.registry.REGISTRY` and the choices of
``tetherdyn propagate --model`` are the same list; every entry names a class that exists and an
environment, attitude and start the runner knows; an environment a model does not take is an
``InputError`` naming the models that take it, through every door (the registry, the runner,
``tetherdyn.make_averaged_propagator``). The DE421 averaged model, run from a scenario, follows
the full model's one-orbit means (the independent truth).
"""

from __future__ import annotations

import argparse
import math

import numpy as np
import pytest

import tetherdyn
from tetherdyn import Tether, initial_state
from tetherdyn.cli import build_parser
from tetherdyn.core.errors import InputError
from tetherdyn.core.options import ATTITUDES, AVERAGING_ORDERS, MODELS
from tetherdyn.environment.bodies import Primary, System, moon, system_preset
from tetherdyn.environment.ephemeris import EphemerisPerturber
from tetherdyn.models.registry import ENVIRONMENTS, REGISTRY, make_propagator, model_start
from tetherdyn.workflows import scenario as scn
from tetherdyn.workflows.runner import run_scenario

EPOCH = "2030-01-01T00:00:00"
TETHER = Tether(20.0, 500.0, 500.0, 0.0, spin_rate_rad_s=2 * math.pi / 600.0)
DE421_MODELS = ("orbit-averaged-de421", "perturber-averaged-de421")


def _de421_system() -> System:
    return System(moon(), EphemerisPerturber(epoch=EPOCH, bodies=("earth", "sun")))


def _cli_model_choices() -> tuple[str, ...]:
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    opt = next(a for a in sub.choices["propagate"]._actions if "--model" in a.option_strings)
    return tuple(opt.choices)


def test_registry_options_and_cli_name_the_same_models():
    assert tuple(REGISTRY) == MODELS
    assert _cli_model_choices() == MODELS
    assert [m.name for m in REGISTRY.values()] == list(REGISTRY)


@pytest.mark.parametrize("name", MODELS)
def test_every_entry_is_complete(name):
    info = REGISTRY[name]
    cls = info.propagator_class
    assert callable(cls.propagate)
    assert info.start == ("osculating" if info.kind == "full" else "mean")
    assert info.start_from is not None  # the other kind of start can be given
    assert "zonal" in info.environments and set(info.environments) <= set(ENVIRONMENTS)
    assert info.attitudes and set(info.attitudes) <= set(ATTITUDES)
    assert set(info.averaging_orders) <= set(AVERAGING_ORDERS)
    # the budget of the full models: the entry's estimate, or the propagator's own (the elastic
    # line's step is set by its fastest segment mode)
    own = hasattr(cls, "check_step_budget")
    assert (info.step_estimate is not None or own) == (info.kind == "full")


@pytest.mark.parametrize("model", ["spin-averaged", "orbit-averaged", "perturber-averaged"])
def test_make_averaged_propagator_with_de421_gives_the_clear_error(model):
    msg = (
        "the DE421 ephemeris perturber is available with the full, orbit-averaged-de421, "
        f"perturber-averaged-de421 and elastic models only, not '{model}'"
    )
    with pytest.raises(InputError) as exc:
        tetherdyn.make_averaged_propagator(model, _de421_system(), TETHER)
    assert str(exc.value) == msg
    with pytest.raises(InputError, match="DE421 ephemeris perturber"):
        make_propagator(model, _de421_system(), TETHER)


def test_the_doors_refuse_what_a_model_does_not_take():
    with pytest.raises(InputError, match="unknown averaged model 'full'"):
        tetherdyn.make_averaged_propagator("full", system_preset("moon"), TETHER)
    with pytest.raises(InputError, match="unknown model"):
        make_propagator("kepler", system_preset("moon"), TETHER)
    with pytest.raises(InputError, match="integrates a spin axis"):
        make_propagator("orbit-averaged", system_preset("moon"), None)
    for model in DE421_MODELS:
        with pytest.raises(InputError, match="a perturber on a circular orbit is available"):
            make_propagator(model, system_preset("moon"), TETHER)
        with pytest.raises(InputError, match="takes attitude 'held', got 'free'"):
            make_propagator(model, _de421_system(), TETHER, attitude="free")
        prop = make_propagator(model, _de421_system(), None)  # a point mass: no rod needed
        tilted = initial_state(_de421_system(), 3476.0, 0.1, 0.9, 0.0, 1.0, 0.0, TETHER, 0.2)
        with pytest.raises(InputError, match="along the primary's z axis"):
            make_propagator(model, _de421_system(), TETHER).propagate(tilted, [0.0, 60.0])
        with pytest.raises(InputError, match="output grid"):
            prop.propagate(initial_state(_de421_system(), 3476.0, 0.1, 0.9, 0.0, 1.0, 0.0), [])


def test_mean_start_of_the_full_model_keeps_its_clear_errors():
    s0 = initial_state(_de421_system(), 3476.0, 0.1, 0.9, 0.0, 1.0, 0.0, TETHER)
    with pytest.raises(InputError, match='kind = "mean" is not available with the DE421'):
        model_start("full", _de421_system(), TETHER, s0, "mean")
    with pytest.raises(InputError, match='kind = "mean" needs a \\[tether\\]'):
        model_start("full", system_preset("moon"), None, s0, "mean")
    assert model_start("full", _de421_system(), TETHER, s0, "osculating") is s0


SCENARIO = f"""
[primary]
preset = "moon"
[perturber]
ephemeris = "de421"
bodies = ["earth", "sun"]
epoch = "{EPOCH}"
[orbit]
a_km = 3476.0
e = 0.1
i_deg = 51.6
argp_deg = 90.0
[propagation]
model = "MODEL"
duration_days = DURATION
output_step_s = OUTPUT_STEP
rtol = 1e-12
attitude = "held"
"""


def _scenario(model: str, duration_days: float, output_step_s: float):
    text = SCENARIO.replace("MODEL", model).replace("DURATION", repr(duration_days))
    return scn.loads(text.replace("OUTPUT_STEP", repr(output_step_s)))


def test_de421_scenario_follows_the_full_model_orbit_means():
    # point mass, J2..J7, DE421 Earth + Sun, 20 orbits: the mean of the full model over each
    # orbit against the doubly averaged model started from the scenario's osculating elements
    W = 2 * math.pi * math.sqrt(3476.0**3 / moon().mu_km3_s2)
    days = 20 * W / 86400.0
    f = run_scenario(_scenario("full", days, W / 32)).window_means(W)
    avg = run_scenario(_scenario("orbit-averaged-de421", days, 600.0))
    assert avg.model == "orbit-averaged-de421" and avg.termination == "end"
    me = avg.mean_elements
    de = np.interp(f.t_s, avg.t_s, me["e"]) - f.e
    di = np.interp(f.t_s, avg.t_s, me["i"]) - f.i_rad
    dw = np.interp(f.t_s, avg.t_s, np.unwrap(me["argp"])) - np.unwrap(f.argp_rad)
    # measured: e 3.4e-6 (of a 5.2e-4 swing), i 1.1e-6 rad, omega 3.0e-5 rad
    assert np.ptp(f.e) > 4e-4  # the Earth's tide moves e over the four days
    assert np.max(np.abs(de)) < 5e-6 and np.max(np.abs(di)) < 2e-6
    assert np.max(np.abs(dw)) < 1e-4
    # the mean start matters: the osculating elements taken as mean ones (kind = "mean") miss
    # the short-period part (measured e 3.2e-5 off)
    naive = run_scenario(
        scn.loads(
            scn.dumps(_scenario("orbit-averaged-de421", days, 600.0)).replace(
                'kind = "osculating"', 'kind = "mean"'
            )
        )
    )
    de_naive = np.interp(f.t_s, naive.t_s, naive.mean_elements["e"]) - f.e
    print("naive de:", np.max(np.abs(de_naive)))
    assert np.max(np.abs(de_naive)) > 5 * np.max(np.abs(de))


def test_a_point_mass_flies_the_de421_model_without_a_rod():
    tr = run_scenario(_scenario("perturber-averaged-de421", 4.0, 3600.0))
    assert tr.tether is None and tr.h is None and tr.model == "perturber-averaged-de421"
    assert tr.termination == "end" and len(tr) == 97


def test_a_zonal_system_reaches_the_de421_model_without_its_perturbers():
    # no perturber at all: the DE421 model is the J2..Jn doubly averaged model (contract test)
    m = moon()
    system = System(Primary(m.name, m.mu_km3_s2, m.radius_km, zonal=m.zonal))
    prop = make_propagator("orbit-averaged-de421", system, TETHER)
    assert prop.pert.bodies == () and prop.system is system
