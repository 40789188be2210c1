"""Run a :class:`~tetherdyn.scenario.Scenario` with the model it names.

The one place where a scenario becomes a propagator call: the CLI, sweeps and
the paper reproduction all go through :func:`run_scenario`.
"""

from __future__ import annotations

import math

from .propagator import FullPropagator, InitialState, initial_state, output_grid
from .errors import InputError
from .scenario import Scenario
from .trajectory import Trajectory

__all__ = ["run_scenario", "make_propagator", "scenario_initial_state"]


def scenario_initial_state(sc: Scenario) -> InitialState:
    """Cartesian initial state from the scenario's elements and Tait-Bryan angles."""
    o, t = sc.orbit, sc.tether
    rad = math.radians
    kw = {}
    if t is not None:
        kw = dict(tether=sc.make_tether(), phi1_rad=rad(t.phi1_deg), phi2_rad=rad(t.phi2_deg),
                  phi3_rad=rad(t.phi3_deg))
    return initial_state(sc.system, o.a_km, o.e, rad(o.i_deg), rad(o.raan_deg), rad(o.argp_deg),
                         rad(o.mean_anomaly_deg), **kw)


def make_propagator(sc: Scenario):
    """The propagator object for ``sc.propagation.model``."""
    model = sc.propagation.model
    if model == "full":
        return FullPropagator(sc.system, sc.make_tether(), rtol=sc.propagation.rtol, attitude=sc.propagation.attitude)
    from .averaged import make_averaged_propagator
    from .ephemeris import EphemerisPerturber

    if isinstance(sc.perturber, EphemerisPerturber):
        raise InputError(f"the DE421 ephemeris perturber is available with the full model only, not {model!r}")

    return make_averaged_propagator(model, sc.system, sc.make_tether(), rtol=sc.propagation.rtol,
                                    attitude=sc.propagation.attitude)


def run_scenario(sc: Scenario, progress: bool = False) -> Trajectory:
    """Propagate ``sc`` on its output grid and return the trajectory.

    For averaged models the ``[orbit]`` elements are converted from osculating
    to mean first unless ``kind = "mean"``; for the full model, ``kind = "mean"``
    elements are converted to the osculating start whose orbit average they are
    (see :mod:`tetherdyn.averaged.mean_osculating`).
    """
    prop = make_propagator(sc)
    s0 = scenario_initial_state(sc)
    if sc.propagation.model == "full":
        from .validation import check_step_budget, estimate_full_model_steps

        o, t = sc.orbit, sc.make_tether()
        check_step_budget(estimate_full_model_steps(sc.primary.mu_km3_s2, o.a_km, o.e,
                                                    sc.propagation.duration_days * 86400.0,
                                                    t.spin_rate_rad_s if t else None))
    if sc.propagation.model == "full" and sc.orbit.kind == "mean":
        if sc.tether is None:
            raise InputError("[orbit] kind = \"mean\" needs a [tether] (the mean <-> osculating conversion of "
                             "tetherdyn.averaged); give osculating elements for a point mass")
        from .ephemeris import EphemerisPerturber

        if isinstance(sc.perturber, EphemerisPerturber):
            raise InputError("[orbit] kind = \"mean\" is not available with the DE421 perturber")
        from .averaged.mean_osculating import mean_to_osculating

        # mean (orbit-averaged) elements -> the osculating start whose one-orbit average they are
        s0 = mean_to_osculating("orbit-averaged", sc.system, sc.make_tether(), s0)
    if sc.propagation.model != "full" and sc.orbit.kind == "osculating":
        from .averaged import osculating_to_mean

        s0 = osculating_to_mean(sc.propagation.model, sc.system, sc.make_tether(), s0)
    grid = output_grid(sc.propagation.duration_days * 86400.0, sc.propagation.output_step_s)
    return prop.propagate(s0, grid, progress=progress)
