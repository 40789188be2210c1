"""Run a :class:`~tetherdyn.workflows.scenario.Scenario` with the model it names.

The one place where a scenario becomes a propagator call: the CLI, sweeps and
the paper reproduction all go through :func:`run_scenario`.
"""

from __future__ import annotations

import math

from ..core.state import InitialState, initial_state, output_grid
from ..core.validation import check_step_budget
from ..models.registry import make_propagator, model_info, model_start
from ..models.trajectory import Trajectory
from .scenario import Scenario

__all__ = ["run_scenario", "scenario_propagator", "scenario_initial_state", "with_point_mass_rod"]


def scenario_initial_state(sc: Scenario) -> InitialState:
    """Cartesian initial state from the scenario's elements (or given state) and Tait-Bryan angles.

    Parameters
    ----------
    sc : Scenario
        The scenario: ``[orbit]`` elements in km and deg or a Cartesian/OPM/OEM state, and
        ``[tether]`` angles in deg.

    Returns
    -------
    InitialState
        r (km), v (km/s) and, with a tether, u and w (1/s), in the integration frame.

    Raises
    ------
    InputError
        For an orbit or tether start that :func:`tetherdyn.core.state.initial_state` refuses.
    """
    o, t = sc.orbit, sc.tether
    rad = math.radians
    kw = {}
    if t is not None:
        kw = dict(
            tether=sc.make_tether(),
            phi1_rad=rad(t.phi1_deg),
            phi2_rad=rad(t.phi2_deg),
            phi3_rad=rad(t.phi3_deg),
        )
    if o.state is not None:  # kind cartesian / opm / oem: the state as given, in our frame
        from ..io.state_input import cartesian_initial_state

        return cartesian_initial_state(
            sc.system, *o.state.in_integration_frame(sc.primary.name), **kw
        )
    return initial_state(
        sc.system,
        o.a_km,
        o.e,
        rad(o.i_deg),
        rad(o.raan_deg),
        rad(o.argp_deg),
        rad(o.mean_anomaly_deg),
        **kw,
    )


def with_point_mass_rod(sc: Scenario) -> Scenario:
    """The scenario, with a vanishing rod when a model with a spin axis is asked for a point mass.

    For a model whose registry entry integrates a spin axis (``spin_axis``: the spin-, orbit-
    and perturber-averaged models) and a point mass (no ``[tether]``, or ``length_km = 0``) the
    same scenario with a rod of :data:`tetherdyn.tether.properties.POINT_MASS_ROD_LENGTH_KM`;
    the rod's loads vanish to round-off.

    Parameters
    ----------
    sc : Scenario
        The scenario.

    Returns
    -------
    Scenario
        ``sc`` itself, or the copy with the vanishing rod.
    """
    if not model_info(sc.propagation.model).spin_axis or sc.make_tether() is not None:
        return sc
    from dataclasses import replace

    from ..tether.properties import POINT_MASS_ROD_LENGTH_KM
    from .scenario import TetherSpec

    return replace(sc, tether=TetherSpec(length_km=POINT_MASS_ROD_LENGTH_KM))


def scenario_propagator(sc: Scenario):
    """The propagator object for ``sc.propagation.model``, built by the registry's
    :func:`tetherdyn.models.registry.make_propagator`.

    Parameters
    ----------
    sc : Scenario
        The scenario (model, rtol, attitude, averaging order, system and tether).

    Returns
    -------
    Propagator
        The registered model's propagator.

    Raises
    ------
    InputError
        For a model, option or environment the registry refuses.
    """
    sc = with_point_mass_rod(sc)
    p = sc.propagation
    return make_propagator(
        p.model,
        sc.system,
        sc.make_tether(),
        rtol=p.rtol,
        attitude=p.attitude,
        averaging_order=p.averaging_order,
        **({"integrator": p.integrator} if p.model == "full" else {}),
    )


def run_scenario(sc: Scenario, progress: bool = False) -> Trajectory:
    """Propagate ``sc`` on its output grid and return the trajectory.

    What differs between models comes from their registry entry
    (:mod:`tetherdyn.models.registry`): the start is turned into the one the model takes
    (osculating ``[orbit]`` elements or states into mean ones for the averaged models; for the
    full model, ``kind = "mean"`` elements into the osculating start whose orbit average they
    are, :mod:`tetherdyn.models.averaged.mean_osculating`), and a model with a step estimate
    (the full model) is checked against the step budget first
    (:func:`tetherdyn.core.validation.check_step_budget`).

    Parameters
    ----------
    sc : Scenario
        The scenario.
    progress : bool
        Show a progress bar on the terminal.

    Returns
    -------
    Trajectory
        The run, its epoch set from a given state's epoch.

    Raises
    ------
    InputError
        ``kind = "mean"`` with the full model and a point mass, the DE421 perturber or the
        whole field; or any refusal of the start, the budget or the propagator.
    """
    info = model_info(sc.propagation.model)
    sc = with_point_mass_rod(sc)
    p = sc.propagation
    prop = scenario_propagator(sc)
    s0 = scenario_initial_state(sc)
    tether = sc.make_tether()
    if info.step_estimate is not None:
        o = sc.orbit
        check_step_budget(
            info.step_estimate(
                sc.primary.mu_km3_s2,
                o.a_km,
                o.e,
                p.duration_days * 86400.0,
                tether.spin_rate_rad_s if tether else None,
            )
        )
    s0 = model_start(
        p.model,
        sc.system,
        tether,
        s0,
        "mean" if sc.orbit.kind == "mean" else "osculating",  # elements or a state
        averaging_order=p.averaging_order,
        attitude=p.attitude,
    )
    grid = output_grid(p.duration_days * 86400.0, p.output_step_s)
    traj = prop.propagate(s0, grid, progress=progress)
    if sc.orbit.state is not None and sc.orbit.state.epoch is not None:
        traj.epoch_tdb = sc.orbit.state.epoch  # t = 0 is the epoch of the given state
    return traj
