"""Averaged models of the rotating tether (PHYSICS.md 3; paper sections III-IV).

* :mod:`.closed_forms` -- quadrupole closed forms (spin, orbit, perturber averages);
* :mod:`.engine` -- one numerical averaging engine for any force/torque model;
* :mod:`.propagators` -- spin-, orbit- and perturber-averaged propagators;
* :mod:`.mean_osculating` -- mean <-> osculating conversion by numerical filtering;
* :mod:`.equations` -- their heyoka equations and parameter layouts;
* :mod:`.second_order` -- the attitude to second order in n/Omega_perp.

The runner calls :func:`make_averaged_propagator` and :func:`osculating_to_mean`.
"""

from __future__ import annotations

__all__ = ["make_averaged_propagator", "osculating_to_mean"]


def make_averaged_propagator(
    model: str, system, tether, rtol: float = 1e-10, attitude: str = "free", **kw
):
    """Propagator for ``model`` in ``"spin-averaged" | "orbit-averaged" | "perturber-averaged"``
    (extra keywords: ``frozen_elements``, ``method``, ``averaging_order``; see :mod:`.propagators`)."""
    from .propagators import make_averaged_propagator as _make

    return _make(model, system, tether, rtol=rtol, attitude=attitude, **kw)


def osculating_to_mean(model: str, system, tether, state0, averaging_order: int = 1):
    """Mean initial state of ``model`` from an osculating :class:`~tetherdyn.propagator.InitialState`
    (``averaging_order = 2``: second-order mean attitude and spin rate, :mod:`.second_order`)."""
    from .mean_osculating import osculating_to_mean as _o2m

    return _o2m(model, system, tether, state0, averaging_order=averaging_order)
