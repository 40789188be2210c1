"""Propagators: initial states and the full-model propagator (Orekit-like interface).

``FullPropagator(system, tether, rtol).propagate(state0, t_grid)`` integrates
the full model (:mod:`tetherdyn.models.full_model`) with heyoka's adaptive Taylor
method (order set by the tolerance) and returns a :class:`Trajectory` sampled
on ``t_grid`` by the integrator's dense output. Terminal events: impact of any
point of the rod, slack cable, end time. Ctrl-C returns what was computed
(``termination = "interrupted"``).
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ..core.errors import InputError, TetherdynError
from ..core.options import check_attitude, check_integrator, check_rtol
from ..core.progress import progress_bar
from ..core.state import InitialState
from ..core.validation import (
    check_grid,
)
from ..environment.bodies import System
from ..tether.properties import Tether, cable_nodes_needed
from .full_model import (
    ParameterLayout,
    compiled_integrator,
    ephemeris_segment_parameters,
    event_names,
    kinematic_parameters,
    kinematic_rod,
    parameter_values,
    structure_of,
)
from .terminations import kept_samples, termination_of
from .trajectory import Trajectory

__all__ = ["DOP853_FROM_DEGREE", "FullPropagator", "resolve_integrator"]

#: ``integrator = "auto"`` takes DOP853 on the compiled right-hand side for the whole field from
#: this degree on (below it heyoka's Taylor method is as fast or faster; measured in
#: benchmarks/bench_real_field.py, docs/decisions.md "GRAIL's Moon and a fast real field")
DOP853_FROM_DEGREE = 10


def resolve_integrator(integrator: str, sh_degree: int) -> str:
    """The integrator a full-model run takes: ``"auto"`` resolved by the field's degree.

    Parameters
    ----------
    integrator : str
        ``"auto"``, ``"taylor"`` or ``"dop853"``.
    sh_degree : int
        Degree of the whole field (0 without one).

    Returns
    -------
    str
        ``"taylor"`` or ``"dop853"``: DOP853 for ``"auto"`` from :data:`DOP853_FROM_DEGREE`.
    """
    if integrator == "auto":
        return "dop853" if sh_degree >= DOP853_FROM_DEGREE else "taylor"
    return integrator


class FullPropagator:
    """Full 6-DOF roto-translational propagator (docs/physics.md section 3).

    Parameters
    ----------
    system : System
        Primary (zonal list or whole field) and perturber (none, circular or DE421).
    tether : Tether | None
        The tether, or None for the point-mass mode (same code path, one node at s = 0).
    rtol : float
        Integrator tolerance (-): heyoka's ``tol``, relative and absolute on the Taylor
        coefficients; 1e-10..1e-15 in practice, :data:`tetherdyn.core.options.RTOL_RANGE` accepted.
    n_cable : int | None
        Gauss-Legendre nodes on a massive cable; None: converged to 1e-17.
    attitude : str
        ``"free"`` (rotational dynamics integrated) or ``"held"`` (``"fixed"`` also read): the
        rod spins at its initial rate in its initial plane (attitude held by control torques;
        the paper's "phi1 = phi2 = 0 forced" strategy of Fig. 7), forces still integrated along
        the rod.
    integrator : str
        ``"taylor"`` (heyoka's adaptive Taylor method: the reference), ``"dop853"`` (the same
        equations on a compiled right-hand side, :mod:`tetherdyn.models.rk_integration`) or
        ``"auto"``: DOP853 for the whole field of degree >= :data:`DOP853_FROM_DEGREE`, Taylor
        otherwise.

    Raises
    ------
    InputError
        For an rtol outside the range, an unknown attitude, or a structure the model cannot
        build (from :func:`tetherdyn.models.full_model.structure_of`).
    """

    model_name = "full"

    def __init__(
        self,
        system: System,
        tether: Tether | None = None,
        rtol: float = 1e-12,
        n_cable: int | None = None,
        attitude: str = "free",
        integrator: str = "auto",
    ):
        rtol = check_rtol(rtol)
        attitude = check_attitude(attitude)
        check_integrator(integrator)
        self.attitude = attitude
        self.system = system
        self.tether = tether
        self.rtol = float(rtol)
        if tether is not None and tether.cable_mass_kg > 0 and n_cable is None:
            n_cable = cable_nodes_needed(tether.length_km, system.primary.radius_km)
        self.n_cable = n_cable
        self.structure = structure_of(
            system, tether, n_cable, kinematic=tether is not None and attitude == "held"
        )
        self.integrator_name = resolve_integrator(integrator, self.structure.sh_degree)
        if self.integrator_name == "dop853" and self.structure.sh_degree > 0:
            # the field summed by order: half the operations (environment.sh_order_sums);
            # Taylor keeps eq. 3.33 term by term (its results unchanged)
            self.structure = dataclasses.replace(self.structure, sh_by_order=True)
        self.pars = parameter_values(self.structure, system, tether, n_cable)

    def integrator(self, state0: InitialState):
        """A fresh compiled integrator set to ``state0`` at t = 0 (state and parameters).

        Parameters
        ----------
        state0 : InitialState
            Osculating initial state (with u, w for a tether).

        Returns
        -------
        heyoka.taylor_adaptive
            An independent copy of the cached template.

        Raises
        ------
        InputError
            A tether propagation without the rod state.
        """
        ta = compiled_integrator(self.structure, self.rtol)
        x0, pars = self.start_vector(state0)
        ta.state[:] = x0
        ta.pars[:] = pars[: len(ta.pars)]
        ta.time = 0.0
        return ta

    def start_vector(self, state0: InitialState) -> tuple[np.ndarray, np.ndarray]:
        """The integrator's initial vector and parameter vector for a run from ``state0``.

        Parameters
        ----------
        state0 : InitialState
            Osculating initial state (with u, w for a tether).

        Returns
        -------
        x0 : numpy.ndarray
            r (km), v (km/s) and, with a free rod, u and w (1/s).
        pars : numpy.ndarray
            The runtime parameters (:func:`tetherdyn.models.full_model.parameter_values`), with
            the held attitude's plane and rate for ``attitude = "held"`` (a new array: the
            propagator keeps no per-run state).

        Raises
        ------
        InputError
            A tether propagation without the rod state.
        """
        x0 = [*state0.r_km, *state0.v_km_s]
        pars = np.array(self.pars, dtype=float)
        if self.tether is not None:
            if state0.u is None:
                raise InputError("a tether propagation needs the rod state (u, w)")
            if self.structure.kinematic:
                kinematic_parameters(self.structure, pars, state0.u, state0.w)
            else:
                x0 += [*state0.u, *state0.w]
        return np.asarray(x0, dtype=float), pars

    def propagate(self, state0: InitialState, t_grid, progress: bool = False) -> Trajectory:
        """Integrate from t = 0 and sample on ``t_grid``.

        Parameters
        ----------
        state0 : InitialState
            Osculating initial state (with u, w for a tether).
        t_grid : numpy.ndarray
            Output times (s): finite, increasing, starting at 0.
        progress : bool
            Show a progress bar on the terminal.

        Returns
        -------
        Trajectory
            Samples on ``t_grid`` up to the termination (``"end"``, ``"impact"``, ``"slack"``,
            ``"escape"`` or ``"interrupted"``), the event state appended; ``stats`` with
            ``nsteps``, ``wall_s`` (s), ``rtol`` and the Taylor ``order``.

        Raises
        ------
        InputError
            A bad grid, or a start with a slack cable, part of the rod below the surface or a rod
            state that is not a unit u with w perpendicular to it.
        TetherdynError
            The state became non-finite, or heyoka failed.
        """
        t_grid = check_grid(t_grid)
        if self.integrator_name == "dop853":
            from .rk_integration import propagate_dop853

            x0, pars = self.start_vector(state0)
            self._check_initial(state0)
            t, X, termination, t_event, stats = propagate_dop853(self, x0, t_grid, progress, pars)
            return self._trajectory(t, X, termination, t_event, stats, pars)
        ta = self.integrator(state0)
        pars = np.array(ta.pars)
        self._check_initial(state0)
        wall0 = time.perf_counter()
        bar = progress_bar(
            progress,
            total=float(t_grid[-1]),
            unit="days",
            scale=1 / 86400.0,
            desc=f"propagating ({self.model_name} model)",
        )
        try:
            out, filled, termination, t_event, event_state, nsteps = self._integrate_taylor(
                ta, t_grid, self._event_names(), bar=bar, check_finite=True, interruptible=True
            )
        finally:
            bar.close()
        wall = time.perf_counter() - wall0
        t, X = kept_samples(t_grid, out, filled, t_event, event_state)
        stats = {
            "nsteps": nsteps,
            "wall_s": wall,
            "rtol": self.rtol,
            "order": ta.order,
            "integrator": "taylor",
        }
        return self._trajectory(t, X, termination, t_event, {**stats, **self._run_stats(ta)}, pars)

    def _event_names(self) -> list[str]:
        """Termination name of each of the model's events, in heyoka's order."""
        return event_names(self.structure)

    def _integrate_taylor(
        self,
        ta,
        t_grid: np.ndarray,
        names: list[str],
        bar=None,
        check_finite: bool = False,
        interruptible: bool = False,
    ) -> tuple:
        """Integrate ``ta`` over ``t_grid`` in :meth:`_pieces` (each ephemeris segment's
        parameters set) up to the end or a terminal event.

        Parameters
        ----------
        ta : heyoka.taylor_adaptive
            The integrator, set to the start.
        t_grid : numpy.ndarray
            Output times (s), from 0.
        names : list[str]
            Termination name of each of its events.
        bar : Progress or None
            Advanced after each piece.
        check_finite : bool
            Raise when the state becomes non-finite.
        interruptible : bool
            A KeyboardInterrupt ends the run as ``"interrupted"`` (else it is raised).

        Returns
        -------
        tuple
            ``(out, filled, termination, t_event, event_state, nsteps)``: the states on the grid
            (its first ``filled`` rows computed), why the run ended, the terminal event's time
            and whole state (None without one), the Taylor steps taken.

        Raises
        ------
        TetherdynError
            A non-finite state (with ``check_finite``), or heyoka failed.
        """
        out = np.empty((len(t_grid), len(ta.state)))
        out[0] = ta.state
        filled, termination, t_event, event_state, nsteps = 1, "end", None, None, 0
        try:
            for t_a, t_b, seg in self._pieces(t_grid):
                if seg is not None:
                    ephemeris_segment_parameters(self.structure, self.system, ta.pars, seg)
                lo = int(np.searchsorted(t_grid, t_a, side="right"))
                hi = int(np.searchsorted(t_grid, t_b, side="right"))
                local = np.concatenate([[t_a], t_grid[lo:hi]])
                if local[-1] != t_b:
                    local = np.append(local, t_b)
                res = ta.propagate_grid(local)
                outcome, nst, states = res[0], res[3], res[5]
                nsteps += int(nst)
                stop = termination_of(outcome, names, float(ta.time))
                if stop is not None:
                    # heyoka returns the grid rows before the terminal event
                    n_ok = min(len(states) - 1, hi - lo)
                    out[lo : lo + n_ok] = states[1 : 1 + n_ok]
                    filled = lo + n_ok
                    termination = stop
                    t_event, event_state = float(ta.time), np.array(ta.state)
                    break
                out[lo:hi] = states[1 : 1 + hi - lo]
                filled = hi
                if check_finite and not np.all(np.isfinite(ta.state)):
                    raise TetherdynError(f"the state became non-finite at t = {ta.time} s")
                if bar is not None:
                    bar.update(float(t_b) - bar.n)
        except KeyboardInterrupt:
            if not interruptible:
                raise
            termination = "interrupted"
        return out, filled, termination, t_event, event_state, nsteps

    def _run_stats(self, ta) -> dict:
        """What the finished integrator ``ta`` adds to the run's ``stats`` (none for the rod)."""
        return {}

    def _pieces(self, t_grid: np.ndarray) -> list[tuple[float, float, int | None]]:
        """Integration pieces (t_a, t_b, ephemeris segment or None): ~200 chunks of the output grid
        (progress and Ctrl-C are handled between them), also cut at ephemeris segment boundaries."""
        n_chunks = min(200, max(1, len(t_grid) - 1))
        idx = np.unique(np.linspace(0, len(t_grid) - 1, n_chunks + 1).astype(int))
        cuts = set(t_grid[idx].tolist())
        eph = self.structure.ephemeris_degree > 0
        if eph:
            step = self.system.perturber.segment_s
            cuts |= set((step * np.arange(1, int(t_grid[-1] // step) + 1)).tolist())
        cuts = sorted(c for c in cuts if 0.0 <= c <= t_grid[-1])
        if len(cuts) == 1:
            return []
        return [
            (a, b, self.system.perturber.segment_index(0.5 * (a + b)) if eph else None)
            for a, b in zip(cuts[:-1], cuts[1:])
        ]

    def _check_initial(self, state0: InitialState) -> None:
        """Refuse a start with a slack cable or with part of the rod below the surface."""
        tr = self._trajectory(
            np.zeros(1),
            np.concatenate(
                [state0.r_km, state0.v_km_s, *(() if self.tether is None else (state0.u, state0.w))]
            )[None],
            "end",
            None,
            {},
        )
        R = self.system.primary.radius_km
        if self.tether is None:
            if np.linalg.norm(state0.r_km) <= R:
                raise InputError(f"the initial position is below the surface (R = {R} km)")
            return
        u = np.asarray(state0.u, float)
        if abs(np.linalg.norm(u) - 1) > 1e-9 or abs(np.dot(u, state0.w)) > 1e-9 * np.linalg.norm(
            state0.w
        ):
            raise InputError("the rod state needs a unit u and w perpendicular to it")
        s1, s2 = self.tether.end_offsets_km
        lowest = min(np.linalg.norm(state0.r_km + s * u) for s in np.linspace(s1, s2, 201))
        if lowest <= R:
            raise InputError(f"part of the tether starts below the surface (R = {R} km)")
        T1, T2 = tr.tensions_n()
        if min(T1[0], T2[0]) <= 0:
            raise InputError(
                f"the cable is slack at t = 0 (tensions {T1[0]:.4g} N, {T2[0]:.4g} N): "
                "spin the tether faster than the tidal gradient (Omega_perp >~ 2 n)"
            )

    def _trajectory(self, t, X, termination, t_event, stats, pars=None) -> Trajectory:
        """The run's :class:`Trajectory` from its states ``X`` (the held attitude's rod from the
        run's parameters ``pars``)."""
        kw = {}
        if self.tether is not None and self.structure.kinematic and X.shape[1] == 6:
            u, w = (
                np.stack(c, axis=-1)
                for c in kinematic_rod(t, pars, ParameterLayout(self.structure))
            )
            X = np.hstack([X, u, w])
        if self.tether is not None:
            u, w = X[:, 6:9], X[:, 9:12]
            hv = np.cross(u, w)
            kw = dict(
                u=u,
                w=w,
                h=hv / np.linalg.norm(hv, axis=1, keepdims=True),
                spin_rate_rad_s=np.linalg.norm(hv, axis=1) / np.sum(u * u, axis=1),
            )
        return Trajectory(
            t_s=t,
            r_km=X[:, 0:3],
            v_km_s=X[:, 3:6],
            model=self.model_name,
            system=self.system,
            tether=self.tether,
            termination=termination,
            t_event_s=t_event,
            stats=stats,
            n_cable=self.n_cable,
            **kw,
        )
