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

__all__ = [
    "run_scenario",
    "scenario_cost",
    "scenario_propagator",
    "scenario_initial_state",
    "with_point_mass_rod",
    "model_of",
]


def model_of(sc: Scenario) -> str:
    """The registry model a scenario runs: ``[propagation] model``, or ``"elastic"`` when
    ``[tether] model = "elastic"`` asks the full model for the elastic line.

    Parameters
    ----------
    sc : Scenario
        The scenario.

    Returns
    -------
    str
        A key of :data:`tetherdyn.models.registry.REGISTRY`.

    Raises
    ------
    InputError
        An elastic line with another model than the full one (the averaged models fly the
        stretched rod: ``model = "rigid"``), or the elastic model without the line's data.
    """
    from ..core.errors import InputError

    model = sc.propagation.model
    elastic_line = sc.tether is not None and sc.tether.model == "elastic"
    if elastic_line and model == "full":
        return "elastic"
    if elastic_line and model != "elastic":
        raise InputError(
            f'[tether] model = "elastic" is a full-dynamics model; the {model} model flies the '
            'line stretched as a rigid rod: set [tether] model = "rigid"'
        )
    if model == "elastic" and (sc.tether is None or sc.tether.diameter_mm is None):
        raise InputError(
            "the elastic model needs the line: [tether] material (or young_modulus_gpa + "
            "density_kg_m3) and diameter_mm"
        )
    return model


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
    if not model_info(model_of(sc)).spin_axis or sc.make_tether() is not None:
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
    model = model_of(sc)
    options = {}
    if model == "elastic":  # the line is the scenario's tether (a StretchedTether)
        if p.integrator not in ("auto", "taylor"):
            from ..core.errors import InputError

            raise InputError(
                f'[propagation] integrator = "{p.integrator}": the elastic model integrates '
                'with heyoka\'s Taylor method only (integrator = "taylor" or "auto")'
            )
        options = dict(
            beads=sc.tether.beads,
            damping_ratio=sc.tether.damping_ratio,
            disturbance_m=sc.tether.disturbance_m,
        )
    return make_propagator(
        model,
        sc.system,
        sc.make_tether(),
        rtol=p.rtol,
        attitude=p.attitude,
        averaging_order=p.averaging_order,
        **({"integrator": p.integrator} if model == "full" else {}),
        **options,
    )


def scenario_cost(sc: Scenario):
    """The cost model's estimate of running ``sc`` (:func:`tetherdyn.models.cost.estimate_run`).

    Parameters
    ----------
    sc : Scenario
        The scenario (model, bodies, tether, orbit, duration, tolerance, averaging order).

    Returns
    -------
    tetherdyn.models.cost.Cost
        The estimate.
    """
    from ..models.cost import estimate_run

    p = sc.propagation
    model = model_of(sc)
    tether = sc.make_tether()
    integrator = "taylor"
    if model == "full":  # "auto" resolved as the propagator resolves it
        from ..models.full_propagator import resolve_integrator

        sh = getattr(sc.system.primary, "harmonics", None)
        integrator = resolve_integrator(p.integrator, sh.degree if sh is not None else 0)
    n_nodes = fastest_s = None
    if model == "elastic" and tether is not None:  # the beads, and the step their modes set
        chain = tether.elastic.beads(sc.tether.beads)
        n_nodes = sc.tether.beads + 2
        fastest_s = 2 * math.pi / chain.highest_axial_mode_rad_s
    return estimate_run(
        model,
        sc.system,
        tether,
        sc.orbit.a_km,
        sc.orbit.e,
        p.duration_days * 86400.0,
        rtol=p.rtol,
        averaging_order=p.averaging_order,
        n_nodes=n_nodes,
        fastest_period_s=fastest_s,
        integrator=integrator,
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
    model = model_of(sc)
    info = model_info(model)
    given = sc
    sc = with_point_mass_rod(sc)
    p = sc.propagation
    prop = scenario_propagator(sc)
    s0 = scenario_initial_state(sc)
    tether = sc.make_tether()
    cost = scenario_cost(given)  # of the scenario as given (a point mass, not the vanishing rod)
    if hasattr(prop, "check_step_budget"):  # a model that knows its own steps (the elastic line)
        prop.check_step_budget(p.duration_days * 86400.0)
    elif info.step_estimate is not None:  # the registry's hook: held to the step budget
        o = given.orbit
        steps = info.step_estimate(
            given.system, given.make_tether(), o.a_km, o.e, p.duration_days * 86400.0, p.rtol
        )
        check_step_budget(steps, wall_s=cost.wall_s)
    from ..models.cost import say

    say(cost)  # a long run is said before it starts
    s0 = model_start(
        model,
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
