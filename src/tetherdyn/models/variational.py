"""The state transition matrix of the full model's centre of mass, from heyoka's variational
equations.

heyoka differentiates the full model's equations (:func:`tetherdyn.models.full_model.
build_equations`) with respect to the initial position and velocity of the CoM
(``heyoka.var_ode_sys(..., order=1)``): the integrator carries, beside the state, the 6
columns d x(t) / d(r0, v0), and its block of the CoM's own rows is the state transition
matrix Phi(t) = d(r, v)(t) / d(r0, v0) (6x6). The rod's initial direction and rate are held
(they are not part of the injection); its motion enters Phi through the equations. A linear
covariance is then ``P(t) = Phi(t) P0 Phi(t)^T`` (:func:`propagate_covariance`). The
variational integrator is compiled in compact mode (it has up to 84 equations) once per
structure and tolerance, as the full model's own.
"""

from __future__ import annotations

import copy
import functools
import time

import numpy as np

from ..core.state import InitialState
from ..core.validation import check_grid
from .full_model import build_equations, event_names
from .terminations import heyoka_events, kept_samples
from .trajectory import Trajectory

__all__ = ["propagate_covariance", "state_transition"]


@functools.lru_cache(maxsize=8)
def _template(st, tol: float):
    import heyoka as hy

    V, sys_, events = build_equations(st)
    vsys = hy.var_ode_sys(sys_, list(V[0:6]), order=1)
    return hy.taylor_adaptive(
        vsys, [0.0] * st.n_state, tol=tol, compact_mode=True, t_events=heyoka_events(events)
    )


def state_transition(prop, state0: InitialState, t_grid) -> tuple[Trajectory, np.ndarray]:
    """The nominal run and its CoM state transition matrix on ``t_grid``.

    Parameters
    ----------
    prop : FullPropagator
        The full model (its structure, parameters and tolerance).
    state0 : InitialState
        The osculating start (with u, w for a tether).
    t_grid : numpy.ndarray
        Output times (s), starting at 0.

    Returns
    -------
    trajectory : Trajectory
        The nominal run (as ``prop.propagate`` gives it, up to its termination).
    stm : numpy.ndarray
        Phi(t) = d(r, v)(t) / d(r0, v0) on the trajectory's grid rows, shape (n, 6, 6) (the
        event state of a run that stopped excluded).

    Raises
    ------
    InputError
        A bad grid or a start the model refuses.
    TetherdynError
        The integration failed.
    """
    t_grid = check_grid(t_grid)
    prop._check_initial(state0)
    st = prop.structure
    ta = copy.deepcopy(_template(st, float(prop.rtol)))
    x0, pars = prop.start_vector(state0)
    n = st.n_state
    ta.state[:n] = x0
    ta.state[n:] = np.eye(n, 6).ravel()  # d x_i / d x0_j for the CoM's six initial values
    ta.pars[:] = pars[: len(ta.pars)]
    ta.time = 0.0
    wall0 = time.perf_counter()
    out, filled, termination, t_event, event_state, nsteps = prop._integrate_taylor(
        ta, t_grid, event_names(st)
    )
    if event_state is not None:
        event_state = event_state[:n]
    wall = time.perf_counter() - wall0
    stm = out[:filled, n:].reshape(filled, n, 6)[:, 0:6, :]
    t, Xs = kept_samples(t_grid, out[:, :n], filled, t_event, event_state)
    stats = {"nsteps": nsteps, "wall_s": wall, "rtol": prop.rtol, "order": ta.order}
    return prop._trajectory(t, Xs, termination, t_event, stats, pars), stm


def propagate_covariance(stm: np.ndarray, P0: np.ndarray) -> np.ndarray:
    """P(t) = Phi(t) P0 Phi(t)^T for every time.

    Parameters
    ----------
    stm : numpy.ndarray
        Phi, shape (n, 6, 6).
    P0 : numpy.ndarray
        The covariance at t = 0 (km^2, km^2/s, km^2/s^2), 6x6.

    Returns
    -------
    numpy.ndarray
        P(t), shape (n, 6, 6), symmetrised.

    References
    ----------
    Montenbruck and Gill, Satellite Orbits (2000), sec. 7.1 (the state transition matrix) and
    eq. 8.58 (the time update of a covariance without process noise).
    """
    P = np.einsum("tij,jk,tlk->til", stm, P0, stm)
    return 0.5 * (P + np.transpose(P, (0, 2, 1)))
