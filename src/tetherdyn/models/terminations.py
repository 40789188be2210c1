"""How a propagation ends: the events of a model and heyoka's outcomes, decoded in one place.

A model declares its events once, as :class:`Event` rows (name, expression, direction, what
happens), in the order they are handed to heyoka; the termination names and that order then
cannot drift apart. :func:`termination_of` maps an outcome of heyoka's ``propagate_*`` to a
termination:

* ``taylor_outcome.time_limit``: the requested time was reached (``None``: keep going);
* ``taylor_outcome(-(i + 1))``: terminal event ``i`` stopped the integration (heyoka's
  encoding of a terminal event whose callback, if any, did not ask to continue; checked by
  tests/models/test_terminations.py against heyoka itself): the event's name, e.g. ``"impact"``;
* anything else (``err_nf_state``: the state became non-finite; ``step_limit``; ``cb_stop``):
  :class:`~tetherdyn.core.errors.TetherdynError`, a failure of the computation (CLI exit 1).

Terminations: ``"end"``, ``"impact"`` (a point of the rod or the point mass reaches the
reference sphere), ``"slack"`` (an end tension reaches zero), ``"escape"`` (the centre of
mass leaves the primary's Hill sphere, :func:`tetherdyn.core.validation.hill_radius_km`), and
``"interrupted"`` (SIGINT/SIGTERM).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.errors import TetherdynError

__all__ = [
    "Event",
    "TERMINATIONS",
    "POINT_TERMINATIONS",
    "termination_of",
    "heyoka_events",
    "kept_samples",
]

#: how a run ends (the ``termination`` of a :class:`~tetherdyn.models.trajectory.Trajectory`)
TERMINATIONS = ("end", "impact", "slack", "escape", "interrupted")
#: what a sweep point records: a run's termination, or ``"error"`` for a run that failed
#: (:class:`~tetherdyn.core.errors.TetherdynError`); an interrupted point is not recorded
POINT_TERMINATIONS = (*(t for t in TERMINATIONS if t != "interrupted"), "error")


@dataclass(frozen=True)
class Event:
    """One terminal event: ``expression = 0`` crossed in ``direction`` stops the run as ``name``.

    Attributes
    ----------
    name : str
        The termination it causes (one of :data:`TERMINATIONS`).
    expression : heyoka expression
        The event function of the state and time.
    direction : str
        ``"negative"``, ``"positive"`` or ``"any"`` crossing.
    callback : callable or None
        ``callback(ta, d_sgn) -> bool``: False stops, True lets the run go on (e.g. the rod's
        closest point lies outside the rod).
    cooldown_s : float or None
        Time after a trigger during which the event is not looked for again (s); None:
        heyoka's automatic choice.
    """

    name: str
    expression: Any
    direction: str = "negative"
    callback: Callable | None = None
    cooldown_s: float | None = None


def heyoka_events(events: Sequence[Event]) -> list:
    """The ``heyoka.t_event`` objects of ``events``, in order.

    Parameters
    ----------
    events : Sequence[Event]
        The model's events, as declared.

    Returns
    -------
    list
        ``heyoka.t_event`` objects (direction and callback carried over), for
        ``heyoka.taylor_adaptive(..., t_events=...)``.
    """
    import heyoka as hy

    out = []
    for ev in events:
        kw = {"direction": getattr(hy.event_direction, ev.direction)}
        if ev.callback is not None:
            kw["callback"] = ev.callback
        if ev.cooldown_s is not None:
            kw["cooldown"] = ev.cooldown_s
        out.append(hy.t_event(ev.expression, **kw))
    return out


def termination_of(outcome, names: Sequence[str], t_s: float | None = None) -> str | None:
    """Termination for a heyoka outcome (module docstring).

    Parameters
    ----------
    outcome : heyoka.taylor_outcome
        The outcome returned by heyoka's ``propagate_*``.
    names : Sequence[str]
        Termination name of each event, in event order.
    t_s : float | None
        Time of the outcome (s), for the error message.

    Returns
    -------
    str | None
        None at the time limit (keep going), else the name of the terminal event that fired.

    Raises
    ------
    TetherdynError
        For an outcome that is neither the time limit nor a terminal event.
    """
    import heyoka as hy

    if outcome == hy.taylor_outcome.time_limit:
        return None
    code = int(outcome)
    if -len(names) <= code <= -1:
        return names[-code - 1]
    where = f" at t = {t_s} s" if t_s is not None else ""
    what = {
        int(hy.taylor_outcome.err_nf_state): "the state became non-finite",
        int(hy.taylor_outcome.step_limit): "the step limit was reached",
        int(hy.taylor_outcome.cb_stop): "a callback stopped it",
    }.get(code, str(outcome))
    raise TetherdynError(f"integration failed{where}: {what}")


def kept_samples(
    t_grid: np.ndarray,
    out: np.ndarray,
    filled: int,
    t_event: float | None,
    event_state: np.ndarray | None,
) -> tuple[np.ndarray, np.ndarray]:
    """What a run keeps: the output grid's first ``filled`` samples, then the state at a
    terminal event (every integrator of the full model ends this way).

    Parameters
    ----------
    t_grid : numpy.ndarray
        The output grid (s).
    out : numpy.ndarray
        States on the grid (grid, state), the first ``filled`` rows computed.
    filled : int
        Rows computed.
    t_event : float or None
        Time of the terminal event (s), None without one.
    event_state : numpy.ndarray or None
        The state at the event, None without one.

    Returns
    -------
    tuple[numpy.ndarray, numpy.ndarray]
        Times (s) and states.
    """
    t = t_grid[:filled]
    X = out[:filled]
    if event_state is not None:
        t = np.append(t, t_event)
        X = np.vstack([X, event_state])
    return t, X
