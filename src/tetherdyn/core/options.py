"""Option tables of the propagators: the one place for each allowed value and range.

REBOUND keeps its integrator and option names in one table at the top of ``simulation.py``; this
module is that table for tetherdyn. Everything that checks or lists these options (the
propagators, scenario files, the CLI, the registry of :mod:`tetherdyn.models.registry`) imports them.
"""

from __future__ import annotations

import math

from .errors import InputError

__all__ = [
    "MODELS",
    "ATTITUDES",
    "ATTITUDE_SPELLINGS",
    "DESIGN_ATTITUDES",
    "FLOWN_ATTITUDE",
    "AVERAGING_ORDERS",
    "INTEGRATORS",
    "RTOL_RANGE",
    "check_attitude",
    "check_design_attitude",
    "check_averaging_order",
    "check_integrator",
    "check_rtol",
]

#: model names: the full model, the averaged models in the order of increasing averaging, then
#: the averaged models of the DE421 Earth and Sun, then the elastic line's bead model; each is one entry of the registry
#: (:data:`tetherdyn.models.registry.REGISTRY`, which checks that it names these, in this order)
MODELS = (
    "full",
    "spin-averaged",
    "orbit-averaged",
    "perturber-averaged",
    "orbit-averaged-de421",
    "perturber-averaged-de421",
    "elastic",
)
#: spin-axis modes of every propagator and scenario: ``"free"`` (torque-driven) or ``"held"``
#: (held at its initial direction by control torques: the paper's "phi1 = phi2 = 0 forced")
ATTITUDES = ("free", "held")
#: older spellings still read (scenario files, scripts), each meaning its canonical word
ATTITUDE_SPELLINGS = {"fixed": "held"}
#: frozen-design strategies: the spin axis held along z, or started along the orbit normal k
#: and left free (the paper's two strategies)
DESIGN_ATTITUDES = ("held", "orbit-plane")
#: the propagation mode each design strategy flies in
FLOWN_ATTITUDE = {"held": "held", "orbit-plane": "free"}
#: averaging orders of the averaged models: 1 = the paper's, 2 = the spin axis to second order
AVERAGING_ORDERS = (1, 2)
#: relative tolerances the integrators accept (heyoka's Taylor order follows from it)
RTOL_RANGE = (1e-16, 1e-3)
#: integrators of the full model: ``"taylor"`` (heyoka's Taylor method, the whole field in the
#: Taylor jet: the reference), ``"dop853"`` (DOP853 on the compiled right-hand side: the same
#: equations, fast for the whole field), ``"auto"`` (DOP853 for the whole field from degree
#: :data:`tetherdyn.models.full_propagator.DOP853_FROM_DEGREE`, Taylor otherwise)
INTEGRATORS = ("auto", "taylor", "dop853")


def check_rtol(rtol: float, where: str = "rtol") -> float:
    """``rtol`` as a float, if it lies in :data:`RTOL_RANGE`.

    Parameters
    ----------
    rtol : float
        Relative tolerance of an integrator (-).
    where : str
        Name of the setting in the error message (e.g. a scenario key).

    Returns
    -------
    float
        ``float(rtol)``.

    Raises
    ------
    InputError
        Outside the range, or not a finite number.
    """
    lo, hi = RTOL_RANGE
    try:
        x = float(rtol)
    except (TypeError, ValueError):
        raise InputError(f"{where} must be a number, got {rtol!r}") from None
    if not (math.isfinite(x) and lo <= x <= hi):
        raise InputError(f"{where} must lie in [{lo:g}, {hi:g}], got {rtol}")
    return x


def check_attitude(attitude: str, where: str = "attitude") -> str:
    """The canonical spin-axis mode of ``attitude`` (:data:`ATTITUDES`).

    ``"fixed"``, the older word for ``"held"``, is read as ``"held"``
    (:data:`ATTITUDE_SPELLINGS`; docs/decisions.md, "One set of attitude words").

    Parameters
    ----------
    attitude : str
        Spin-axis mode, ``"free"`` or ``"held"`` (or ``"fixed"``).
    where : str
        Name of the setting in the error message.

    Returns
    -------
    str
        ``"free"`` or ``"held"``.

    Raises
    ------
    InputError
        For any other value.
    """
    word = ATTITUDE_SPELLINGS.get(attitude, attitude) if isinstance(attitude, str) else attitude
    if word not in ATTITUDES:
        hint = ' ("orbit-plane" is a design strategy; it flies "free")'
        raise InputError(
            f"{where} must be one of {', '.join(repr(a) for a in ATTITUDES)}, got {attitude!r}"
            + (hint if attitude == "orbit-plane" else "")
        )
    return word


def check_design_attitude(attitude: str, where: str = "attitude") -> str:
    """The frozen-design strategy ``attitude`` if it is one of :data:`DESIGN_ATTITUDES`.

    ``"fixed"`` is read as ``"held"``, as in :func:`check_attitude`.

    Parameters
    ----------
    attitude : str
        ``"held"`` (spin axis held along z) or ``"orbit-plane"`` (along the orbit normal, free).
    where : str
        Name of the setting in the error message.

    Returns
    -------
    str
        ``"held"`` or ``"orbit-plane"``; :data:`FLOWN_ATTITUDE` gives the mode it flies in.

    Raises
    ------
    InputError
        For any other value.
    """
    word = ATTITUDE_SPELLINGS.get(attitude, attitude) if isinstance(attitude, str) else attitude
    if word not in DESIGN_ATTITUDES:
        raise InputError(
            f"{where} must be one of {', '.join(repr(a) for a in DESIGN_ATTITUDES)} "
            f"(a design strategy), got {attitude!r}"
        )
    return word


def check_integrator(integrator: str, where: str = "integrator") -> str:
    """``integrator`` if it is one of :data:`INTEGRATORS`.

    Parameters
    ----------
    integrator : str
        ``"auto"``, ``"taylor"`` or ``"dop853"``.
    where : str
        Name of the setting in the error message.

    Returns
    -------
    str
        ``integrator``.

    Raises
    ------
    InputError
        For any other value.
    """
    if integrator not in INTEGRATORS:
        raise InputError(
            f"{where} must be one of {', '.join(repr(a) for a in INTEGRATORS)}, got {integrator!r}"
        )
    return integrator


def check_averaging_order(order: int, where: str = "averaging_order") -> int:
    """``order`` if it is one of :data:`AVERAGING_ORDERS`.

    Parameters
    ----------
    order : int
        Averaging order of the averaged models, 1 or 2 (booleans refused).
    where : str
        Name of the setting in the error message.

    Returns
    -------
    int
        ``int(order)``.

    Raises
    ------
    InputError
        For any other value.
    """
    if isinstance(order, bool) or order not in AVERAGING_ORDERS:
        raise InputError(f"{where} must be 1 or 2, got {order!r}")
    return int(order)
