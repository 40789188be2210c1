"""The registry of models: one entry per model, carrying what differs between them.

poliastro keeps one list of propagators with a kind flag and runs one published case over all of
them; this is that list for tetherdyn. Scenarios, the runner, sweeps and the CLI name a model by
its key here (the names live in :data:`tetherdyn.core.options.MODELS`, which the core layer
reads; ``tests/models/test_registry.py`` checks they agree), and
``tests/models/test_propagator_contract.py`` runs the same contract over every entry.

An entry (:class:`ModelInfo`) says what the runner needs to know and nothing else: the
propagator class, the start it takes (osculating or mean) and how another start becomes that
one, the environments it accepts, its attitude modes and averaging orders, whether a point mass
flies it on the vanishing rod, and its step-budget estimate. :func:`make_propagator` is the one
door that builds a model (the runner, the CLI through the runner, and
:func:`tetherdyn.make_averaged_propagator` all go through it), checking every option and the
environment against the entry before the class is built. Adding a model is one entry here plus
its class (docs/architecture.md, "A new model").

Every propagator keeps the :class:`Propagator` protocol: built as ``Class(system, tether,
rtol=..., attitude=..., [averaging_order=...,] **options)``, it is immutable between runs (a
run's state lives in a per-run object), and ``propagate(state0, t_grid, progress=False)``
returns a :class:`~tetherdyn.models.trajectory.Trajectory` whose ``termination`` is one of
:data:`tetherdyn.models.terminations.TERMINATIONS`.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Protocol

from ..core.errors import InputError
from ..core.options import (
    ATTITUDES,
    AVERAGING_ORDERS,
    MODELS,
    check_attitude,
    check_averaging_order,
    check_rtol,
)
from .cost import full_model_steps

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from ..core.state import InitialState
    from ..environment.bodies import System
    from ..tether.properties import Tether
    from .trajectory import Trajectory

__all__ = [
    "ENVIRONMENTS",
    "REGISTRY",
    "ModelInfo",
    "Propagator",
    "environment_of",
    "make_propagator",
    "model_info",
    "model_start",
]

#: what a system may hold beyond the primary's zonal field, in the words of the errors
ENVIRONMENTS = {
    "zonal": "the zonal field",
    "circular perturber": "a perturber on a circular orbit",
    "whole field": "the whole field of the primary ([primary] field)",
    "DE421": "the DE421 ephemeris perturber",
}


class Propagator(Protocol):
    """What every registered model is: ``propagate(state0, t_grid) -> Trajectory``."""

    def propagate(
        self, state0: InitialState, t_grid: np.ndarray, progress: bool = False
    ) -> Trajectory:
        """Integrate from ``state0`` and sample on ``t_grid``.

        Parameters
        ----------
        state0 : InitialState
            The start the model takes (:attr:`ModelInfo.start`): osculating for the full
            model, mean for averaged ones.
        t_grid : np.ndarray
            Output times (s): finite, increasing, starting at 0.
        progress : bool
            Show a progress bar on the terminal.

        Returns
        -------
        Trajectory
            The samples, the termination (:data:`tetherdyn.models.terminations.TERMINATIONS`)
            and the run's ``stats``.
        """
        ...


#: a start converter: (model name, system, tether, state0, averaging order, attitude) -> state
StartConverter = Callable[..., "InitialState"]
#: a step estimate: (system, tether or None, a [km], e, duration [s], rtol) -> Taylor steps
#: (:func:`tetherdyn.models.cost.full_model_steps`, the cost model's count)
StepEstimate = Callable[..., float]


@dataclass(frozen=True)
class ModelInfo:
    """One entry of the registry: a model and what differs about it.

    Attributes
    ----------
    name : str
        The key used in scenario files (``[propagation] model``) and on the CLI.
    kind : {"full", "averaged"}
        Whether the model resolves every time scale or averages some away.
    state : str
        What its state vector holds (units).
    averages_over : tuple of str
        The fast angles averaged out (empty for the full model).
    propagator : str
        Its class, ``"module:Class"`` under :mod:`tetherdyn.models` (imported on first use).
    start : {"osculating", "mean"}
        The start ``propagate`` takes.
    environments : tuple of str
        What the system may hold (:data:`ENVIRONMENTS`); anything else is refused.
    default_rtol : float
        Its relative tolerance when none is given.
    attitudes : tuple of str
        Its spin-axis modes (:data:`tetherdyn.core.options.ATTITUDES`), the default first.
    averaging_orders : tuple of int
        The averaging orders it takes (passed to the class); empty: none (the option is
        ignored, as for the full model).
    spin_axis : bool
        It integrates (or holds) a spin axis: a point mass flies it on the vanishing rod of
        :data:`tetherdyn.tether.properties.POINT_MASS_ROD_LENGTH_KM`.
    step_estimate : Callable or None
        Its Taylor-step estimate for the budget check
        (:func:`tetherdyn.core.validation.check_step_budget`), from the one cost model
        (:mod:`tetherdyn.models.cost`, whose table holds every model's wall-time numbers);
        None: no budget, unless the propagator checks its own (``check_step_budget(duration_s)``:
        the elastic model, whose step the fastest segment mode of its line sets).
    start_from : Callable or None
        Turns the other kind of start (mean for an osculating model, osculating for a mean
        one) into the one it takes: ``(name, system, tether, state0, averaging_order,
        attitude) -> InitialState``.
    batch : str or None
        Its batch form, ``"module:function"`` under :mod:`tetherdyn.models`: ``lane(prop,
        state0) -> Lane`` for heyoka's batch mode (:mod:`tetherdyn.models.batch`, used by the
        Monte Carlo); None: many runs go through ``propagate`` one by one.
    """

    name: str
    kind: Literal["full", "averaged"]
    state: str
    averages_over: tuple[str, ...]
    propagator: str
    start: Literal["osculating", "mean"]
    environments: tuple[str, ...]
    default_rtol: float
    attitudes: tuple[str, ...] = ATTITUDES
    averaging_orders: tuple[int, ...] = AVERAGING_ORDERS
    spin_axis: bool = True
    step_estimate: StepEstimate | None = None
    start_from: StartConverter | None = None
    batch: str | None = None

    @property
    def batch_lane(self) -> Callable | None:
        """The batch form's ``lane(prop, state0)`` (imported here), or None."""
        if self.batch is None:
            return None
        module, fn = self.batch.split(":")
        return getattr(importlib.import_module(f"{__package__}.{module}"), fn)

    @property
    def real_environment(self) -> bool:
        """Whether it takes the DE421 ephemeris perturbers."""
        return "DE421" in self.environments

    @property
    def propagator_class(self) -> type:
        """The propagator class (imported here)."""
        module, cls = self.propagator.split(":")
        return getattr(importlib.import_module(f"{__package__}.{module}"), cls)


# ----------------------------------------------------------------------------- start converters
def _osculating_from_mean(name, system, tether, state0, averaging_order, attitude):
    """The full model's start from mean elements: the osculating start whose one-orbit mean
    they are (the orbit-averaged model's map, :mod:`tetherdyn.models.averaged.mean_osculating`)."""
    if tether is None:
        raise InputError(
            '[orbit] kind = "mean" needs a [tether] (the mean <-> osculating conversion of '
            "tetherdyn.models.averaged); give osculating elements for a point mass"
        )
    if "DE421" in environment_of(system):
        raise InputError('[orbit] kind = "mean" is not available with the DE421 perturber')
    if "whole field" in environment_of(system):
        raise InputError('[orbit] kind = "mean" is not available with [primary] field')
    from .averaged.mean_osculating import mean_to_osculating

    return mean_to_osculating(
        "orbit-averaged",
        system,
        tether,
        state0,
        averaging_order=averaging_order,
        attitude=attitude,
    )


def _mean_from_osculating(name, system, tether, state0, averaging_order, attitude):
    """An averaged model's mean start from an osculating one (one window of the full model)."""
    from .averaged.mean_osculating import osculating_to_mean

    return osculating_to_mean(
        name, system, tether, state0, averaging_order=averaging_order, attitude=attitude
    )


_MEAN_ELEMENTS = "mean H [km^2/s], e vector, h, mean anomaly [rad]"


def _held_axis_de421(name: str, averages_over: tuple[str, ...], cls: str) -> ModelInfo:
    """An averaged model of the DE421 Earth and Sun (:mod:`.averaged.real_perturbers`): mean
    (H, e), the spin axis held along z, a point mass without a rod."""
    return ModelInfo(
        name,
        "averaged",
        "mean H [km^2/s], e vector (spin axis held along z)",
        averages_over,
        f"averaged.real_perturbers:{cls}",
        "mean",
        ("zonal", "DE421"),
        1e-10,
        attitudes=("held",),
        spin_axis=False,
        start_from=_mean_from_osculating,
    )


_ZONAL_AND_CIRCULAR = ("zonal", "circular perturber")

#: every model, in the order of :data:`tetherdyn.core.options.MODELS`
REGISTRY: dict[str, ModelInfo] = {
    "full": ModelInfo(
        "full",
        "full",
        "r [km], v [km/s], rod direction u, its rate w [1/s]",
        (),
        "full_propagator:FullPropagator",
        "osculating",
        ("zonal", "circular perturber", "whole field", "DE421"),
        1e-12,
        averaging_orders=(),
        spin_axis=False,
        step_estimate=full_model_steps,
        start_from=_osculating_from_mean,
        batch="batch:full_lane",
    ),
    "spin-averaged": ModelInfo(
        "spin-averaged",
        "averaged",
        "r [km], v [km/s], spin axis h",
        ("spin",),
        "averaged.propagators:SpinAveragedPropagator",
        "mean",
        _ZONAL_AND_CIRCULAR,
        1e-10,
        start_from=_mean_from_osculating,
        batch="batch:averaged_lane",
    ),
    "orbit-averaged": ModelInfo(
        "orbit-averaged",
        "averaged",
        _MEAN_ELEMENTS,
        ("spin", "mean anomaly"),
        "averaged.propagators:OrbitAveragedPropagator",
        "mean",
        _ZONAL_AND_CIRCULAR,
        1e-10,
        start_from=_mean_from_osculating,
        batch="batch:averaged_lane",
    ),
    "perturber-averaged": ModelInfo(
        "perturber-averaged",
        "averaged",
        _MEAN_ELEMENTS,
        ("spin", "mean anomaly", "perturber phase"),
        "averaged.propagators:PerturberAveragedPropagator",
        "mean",
        _ZONAL_AND_CIRCULAR,
        1e-10,
        start_from=_mean_from_osculating,
        batch="batch:averaged_lane",
    ),
    "orbit-averaged-de421": _held_axis_de421(
        "orbit-averaged-de421", ("spin", "mean anomaly"), "OrbitAveragedDE421Propagator"
    ),
    "perturber-averaged-de421": _held_axis_de421(
        "perturber-averaged-de421",
        ("spin", "mean anomaly", "perturber phase"),
        "PerturberAveragedDE421Propagator",
    ),
    # the tether as an elastic line: end masses and beads (docs/physics.md section 13); its
    # tether is a StretchedTether (the line in .elastic); its step budget is its own
    # (ElasticPropagator.check_step_budget: the fastest segment mode sets the step)
    "elastic": ModelInfo(
        "elastic",
        "full",
        "end masses and N beads: x_i [km], v_i [km/s]",
        (),
        "elastic_propagator:ElasticPropagator",
        "osculating",
        ("zonal", "circular perturber", "whole field", "DE421"),
        1e-12,
        attitudes=("free",),
        averaging_orders=(),
        spin_axis=False,
        start_from=_osculating_from_mean,
    ),
}
assert tuple(REGISTRY) == MODELS, "core.options.MODELS names the registry's models, in order"


def model_info(name: str) -> ModelInfo:
    """The registry entry of ``name``.

    Parameters
    ----------
    name : str
        A model name (:data:`tetherdyn.core.options.MODELS`).

    Returns
    -------
    ModelInfo
        Its entry of :data:`REGISTRY`.

    Raises
    ------
    InputError
        For an unknown model.
    """
    try:
        return REGISTRY[name]
    except KeyError:
        raise InputError(f"unknown model {name!r}; choose one of {', '.join(MODELS)}") from None


def environment_of(system: System) -> tuple[str, ...]:
    """What the system holds, in the words of :data:`ENVIRONMENTS`.

    Parameters
    ----------
    system : System
        Primary and perturber.

    Returns
    -------
    tuple of str
        ``"zonal"`` and any of ``"whole field"``, ``"circular perturber"``, ``"DE421"``.
    """
    from ..environment.ephemeris import EphemerisPerturber

    out = ["zonal"]
    if getattr(system.primary, "harmonics", None) is not None:
        out.append("whole field")
    pt = system.perturber
    if pt is not None:
        out.append("DE421" if isinstance(pt, EphemerisPerturber) else "circular perturber")
    return tuple(out)


def _check_environment(info: ModelInfo, system: System) -> None:
    for env in environment_of(system):
        if env in info.environments:
            continue
        takers = [m.name for m in REGISTRY.values() if env in m.environments]
        what = ENVIRONMENTS[env]
        if env == "whole field":
            what = f'[primary] field = "{system.primary.harmonics.name}"'
        models = " and ".join(", ".join(takers).rsplit(", ", 1))
        many = "s" if len(takers) > 1 else ""
        raise InputError(
            f"{what} is available with the {models} model{many} only, not {info.name!r}"
        )


def make_propagator(
    name: str,
    system: System,
    tether: Tether | None,
    *,
    rtol: float | None = None,
    attitude: str | None = None,
    averaging_order: int = 1,
    **options,
) -> Propagator:
    """Build the propagator of model ``name``: the one door of the runner, the CLI and
    :func:`tetherdyn.make_averaged_propagator`.

    Parameters
    ----------
    name : str
        A key of :data:`REGISTRY`.
    system : System
        Primary and perturber.
    tether : Tether | None
        The tether; None: a point mass (a model with a spin axis then needs the vanishing rod
        of :func:`tetherdyn.workflows.runner.with_point_mass_rod`).
    rtol : float | None
        Relative tolerance (-); None: the model's ``default_rtol``.
    attitude : str | None
        Spin-axis mode (:data:`tetherdyn.core.options.ATTITUDES`); None: the model's default
        (its first of ``attitudes``).
    averaging_order : int
        Averaged models: 1 = the paper's, 2 = the spin axis to second order (ignored by a
        model without averaging orders).
    **options
        Model-specific options (``n_cable`` for the full model; ``beads``, ``damping_ratio``,
        ``disturbance_m`` for the elastic one, whose tether is a
        :class:`tetherdyn.tether.elastic.StretchedTether`;
        ``method``, ``frozen_elements``, ``engine`` for the averaged ones; ``source``,
        ``e_max`` for the DE421 ones).

    Returns
    -------
    Propagator
        The model's propagator.

    Raises
    ------
    InputError
        Unknown model, bad option, an attitude or order the model does not take, a model with
        a spin axis without a tether, or an environment the model does not accept.
    """
    info = model_info(name)
    rtol = check_rtol(info.default_rtol if rtol is None else rtol)
    attitude = info.attitudes[0] if attitude is None else check_attitude(attitude)
    if attitude not in info.attitudes:
        raise InputError(
            f"the {name} model takes attitude {' or '.join(repr(a) for a in info.attitudes)}, "
            f"got {attitude!r}"
        )
    check_averaging_order(averaging_order)
    _check_environment(info, system)
    if info.spin_axis and tether is None:
        raise InputError(
            f"{name} integrates a spin axis: give a tether (a point mass runs with the vanishing "
            "rod of tetherdyn.workflows.runner.with_point_mass_rod)"
        )
    if info.averaging_orders:
        options["averaging_order"] = averaging_order
    return info.propagator_class(system, tether, rtol=rtol, attitude=attitude, **options)


def model_start(
    name: str,
    system: System,
    tether: Tether | None,
    state0: InitialState,
    given: Literal["osculating", "mean"],
    *,
    averaging_order: int = 1,
    attitude: str | None = None,
) -> InitialState:
    """The start model ``name`` takes, from a ``given`` osculating or mean start.

    Parameters
    ----------
    name : str
        A key of :data:`REGISTRY`.
    system : System
        Primary and perturber.
    tether : Tether | None
        The tether (None: a point mass).
    state0 : InitialState
        The start as given (e.g. a scenario's ``[orbit]``).
    given : {"osculating", "mean"}
        What ``state0`` is.
    averaging_order : int
        The run's averaging order (the mean <-> osculating maps follow it).
    attitude : str | None
        The run's attitude (None: the model's default).

    Returns
    -------
    InitialState
        ``state0`` itself if the model takes that kind, else the entry's ``start_from`` of it.

    Raises
    ------
    InputError
        If the conversion is not available (e.g. a mean start of the full model with the DE421
        perturber) or the full model stops within the conversion's window.
    """
    info = model_info(name)
    if given == info.start:
        return state0
    if info.start_from is None:
        raise InputError(f"the {name} model takes an {info.start} start only")
    attitude = info.attitudes[0] if attitude is None else attitude
    return info.start_from(name, system, tether, state0, averaging_order, attitude)
