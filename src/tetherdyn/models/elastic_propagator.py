"""The elastic bead tether's propagator (:mod:`tetherdyn.models.elastic_model`).

``ElasticPropagator(system, line, beads, damping_ratio, rtol).propagate(state0, t_grid)`` starts
the end masses and beads on the steady spinning line (the bead chain's equilibrium at the spin
rate, :meth:`tetherdyn.tether.elastic.ElasticTether.beads`) placed along the rod direction of
``state0``, integrates every node with heyoka and returns a
:class:`~tetherdyn.models.trajectory.Trajectory` whose CoM, equivalent-rod attitude, tensions,
energy and angular momentum are those of the whole line, with the nodes in ``line``. It reuses
the rigid model's run loop (output grid, ephemeris segments, progress, Ctrl-C) of
:class:`~tetherdyn.models.full_propagator.FullPropagator`.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import InputError
from ..core.state import InitialState
from ..environment.bodies import System
from ..tether.elastic import ElasticTether, check_beads
from .elastic_model import (
    ElasticLayout,
    SlackLog,
    compiled_elastic_integrator,
    elastic_event_names,
    elastic_parameter_values,
    elastic_structure,
)
from .full_propagator import FullPropagator
from .trajectory import LineSamples, Trajectory

__all__ = ["ElasticPropagator"]


def _node_segments(X: np.ndarray, chain, damping_n_s: float):
    """Segment length, strain, strain rate and law of node states X (N + 2, 6)."""
    from ..tether.elastic import segment_tension

    d = np.diff(X[:, :3], axis=0).T
    dv = np.diff(X[:, 3:], axis=0).T if damping_n_s > 0 else None
    return segment_tension(
        d, dv, 1e-3 * chain.rest_length_m, 1e-3 * chain.ea_n, 1e-3 * damping_n_s, np.sqrt
    )


def _check_disturbance(disturbance_m, cut_length_km: float) -> tuple[float, float, float]:
    """The three amplitudes (m) as floats, each finite and within a tenth of the cut length."""
    try:
        d = tuple(float(a) for a in disturbance_m)
    except (TypeError, ValueError):
        raise InputError(
            f"the initial disturbance must be three numbers (m), got {disturbance_m!r}"
        ) from None
    limit_m = 100.0 * cut_length_km  # a tenth of the cut length
    for name, a in zip(("out_of_plane", "in_plane", "axial"), d, strict=False):
        if not (np.isfinite(a) and abs(a) <= limit_m):
            raise InputError(
                f"[tether] disturbance_{name}_m must lie within +-{limit_m:g} m (a tenth of the "
                f"cut length: more is not a disturbance of the steady line), got {a!r}"
            )
    if len(d) != 3:
        raise InputError(
            f"the initial disturbance must be three numbers (m), got {disturbance_m!r}"
        )
    return d  # type: ignore[return-value]


class ElasticPropagator(FullPropagator):
    """Full dynamics of an elastic tether: two end masses and N beads (docs/physics.md 13).

    Parameters
    ----------
    system : System
        Primary (zonal list or whole field) and perturber (none, circular or DE421).
    line : ElasticTether or StretchedTether
        The line (cut length, end masses, spin rate, cable), or its stretched rod (the tether of a
        scenario with a line: :class:`tetherdyn.tether.elastic.StretchedTether`, the line in
        ``.elastic``).
    beads : int
        N, 1..:data:`tetherdyn.tether.elastic.MAX_BEADS`.
    damping_ratio : float
        Damping ratio of the highest segment mode (-), >= 0 (stiffness-proportional
        Kelvin-Voigt damping, :meth:`tetherdyn.tether.elastic.ElasticTether.damping_n_s`).
    rtol : float
        heyoka's tolerance (-).
    attitude : str
        ``"free"`` only (a held attitude has no meaning for a flexible line).
    disturbance_m : tuple[float, float, float]
        An initial disturbance of the steady line (m): the amplitudes (out of the spin plane, in
        it, along the line) of the shapes of the first flexible modes, sin(pi p / L0) across
        the line and -cos(pi p / L0) along it (the ends outwards), at rest in the spin frame
        with the CoM kept (:meth:`disturbance_km`); each at most a tenth of the cut length.

    Raises
    ------
    InputError
        Bad bead count, damping ratio, tolerance, attitude or disturbance; a line that breaks or
        has no steady state at its spin rate.
    """

    model_name = "elastic"

    def __init__(
        self,
        system: System,
        line,
        beads: int = 8,
        damping_ratio: float = 0.0,
        rtol: float = 1e-12,
        attitude: str = "free",
        disturbance_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
    ):
        from ..core.options import check_rtol

        line = getattr(line, "elastic", line)
        if not isinstance(line, ElasticTether):
            raise InputError(
                "the elastic model needs the line: [tether] material (or young_modulus_gpa + "
                "density_kg_m3) and diameter_mm"
            )
        if attitude != "free":
            raise InputError(
                f'the elastic model flies its line free: [propagation] attitude = "{attitude}" '
                'needs [tether] model = "rigid"'
            )
        self.rtol = float(check_rtol(rtol))
        self.attitude = attitude
        self.system = system
        self.line = line
        self.beads = check_beads(beads)
        self.damping_ratio = float(damping_ratio)
        self.damping_n_s = line.damping_n_s(damping_ratio, self.beads)
        self.chain = line.beads(self.beads)
        line.check_strain(float(self.chain.tension_n.max()) / self.chain.ea_n)
        line.steady()  # the continuum too: refuses a line that breaks
        self.tether = line.stretched_tether()
        self.disturbance_m = _check_disturbance(disturbance_m, line.cut_length_km)
        self.n_cable = None
        self.integrator_name = "taylor"  # the run loop of FullPropagator: heyoka's Taylor method
        self.structure = elastic_structure(system, self.beads, self.damping_n_s > 0)
        self.pars = elastic_parameter_values(self.structure, system, line, self.damping_n_s)

    def check_step_budget(self, duration_s: float) -> None:
        """Refuse (or warn of) a run whose Taylor steps exceed the budget, before it starts.

        The step is limited by the chain's highest axial (segment) mode
        (:func:`tetherdyn.core.validation.estimate_elastic_steps`).

        Parameters
        ----------
        duration_s : float
            Length of the run (s).

        Raises
        ------
        InputError
            Above the step limit (:func:`tetherdyn.core.validation.check_step_budget`).
        """
        from ..core.validation import (
            SECONDS_PER_NODE_STEP,
            check_step_budget,
            estimate_elastic_steps,
        )

        steps = estimate_elastic_steps(duration_s, self.chain.highest_axial_mode_rad_s)
        wall_s = steps * SECONDS_PER_NODE_STEP * (self.beads + 2)
        check_step_budget(steps, "the elastic model", wall_s=wall_s)

    # ------------------------------------------------------------------ the start
    def node_state(self, state0: InitialState) -> np.ndarray:
        """Node positions and velocities on the steady line along ``state0``'s rod.

        Node i sits at r + x_i u with velocity v + x_i w (x_i: the chain's steady positions from
        the CoM), so the CoM, its velocity and the spin are those of ``state0``; a disturbance
        adds d_i at rest in the spin frame (:meth:`disturbance_km`).

        Parameters
        ----------
        state0 : InitialState
            CoM state and rod direction/rate (w = Omega h x u).

        Returns
        -------
        numpy.ndarray
            (N + 2, 6): x, y, z (km), vx, vy, vz (km/s) per node.

        Raises
        ------
        InputError
            A start without the rod state.
        """
        if state0.u is None or state0.w is None:
            raise InputError("an elastic tether propagation needs the rod state (u, w)")
        x = 1e-3 * self.chain.position_m
        u, w = np.asarray(state0.u, float), np.asarray(state0.w, float)
        d = self.disturbance_km(u, w)  # at rest in the spin frame: Omega h x d more
        spin = np.cross(u, w)  # Omega h, as w = Omega h x u with h perpendicular to u
        pos = np.asarray(state0.r_km, float) + x[:, None] * u + d
        vel = np.asarray(state0.v_km_s, float) + x[:, None] * w + np.cross(spin, d)
        return np.hstack([pos, vel])

    def disturbance_km(self, u: np.ndarray, w: np.ndarray) -> np.ndarray:
        """The nodes' initial displacements from the steady line (km), the CoM kept.

        With p_i = i l0 the node's place on the cut line and h = u x w / |u x w|:
        d_i = A_z sin(pi p_i / L0) h + A_y sin(pi p_i / L0) (h x u) - A_x cos(pi p_i / L0) u,
        less its mass-weighted mean (so the CoM is the start's).

        Parameters
        ----------
        u : numpy.ndarray
            Unit rod direction (from m1 to m2).
        w : numpy.ndarray
            Its rate, Omega h x u (1/s).

        Returns
        -------
        numpy.ndarray
            (N + 2, 3) displacements (zeros without a disturbance).
        """
        n = self.beads + 2
        a_z, a_y, a_x = (1e-3 * a for a in self.disturbance_m)
        if not (a_z or a_y or a_x):
            return np.zeros((n, 3))
        h = np.cross(u, w)
        h = h / np.linalg.norm(h)
        q = np.pi * np.arange(n) / (n - 1)  # pi p_i / L0
        d = (
            np.outer(a_z * np.sin(q), h)
            + np.outer(a_y * np.sin(q), np.cross(h, u))
            - np.outer(a_x * np.cos(q), u)
        )
        m = self.chain.mass_kg
        return d - (m @ d) / m.sum()

    def integrator(self, state0: InitialState, nodes: np.ndarray | None = None):
        """A fresh compiled integrator at t = 0 on the steady line (or on ``nodes``).

        Parameters
        ----------
        state0 : InitialState
            Osculating CoM state and rod state.
        nodes : numpy.ndarray | None
            (N + 2, 6) node states to start from instead (a disturbed line).

        Returns
        -------
        heyoka.taylor_adaptive
            An independent copy of the cached template.
        """
        ta = compiled_elastic_integrator(self.structure, self.rtol)
        if nodes is None:
            nodes = self._nodes0
        X = self.node_state(state0) if nodes is None else np.asarray(nodes, float)
        x0 = list(X.ravel())
        if self.structure.damped:
            x0.append(0.0)
        ta.state[:] = x0
        pars = self.pars.copy()
        lay = ElasticLayout(self.structure)
        _, eps, _, law = _node_segments(X, self.chain, self.damping_n_s)
        pars[lay.stretched] = (eps > 0).astype(float)
        pars[lay.taut] = ((eps > 0) & (law > 0)).astype(float)
        ta.pars[:] = pars[: len(ta.pars)]
        ta.time = 0.0
        return ta

    def propagate_nodes(self, state0: InitialState, nodes: np.ndarray, t_grid, progress=False):
        """Propagate from given node states (an initial disturbance of the line).

        Parameters
        ----------
        state0 : InitialState
            The rod state the run is checked against (the surface, the unit u).
        nodes : numpy.ndarray
            (N + 2, 6) node positions (km) and velocities (km/s).
        t_grid : numpy.ndarray
            Output times (s).
        progress : bool
            Show a progress bar.

        Returns
        -------
        Trajectory
            As :meth:`propagate`.
        """
        self._nodes0 = np.asarray(nodes, float)
        try:
            return self.propagate(state0, t_grid, progress)
        finally:
            self._nodes0 = None

    _nodes0: np.ndarray | None = None

    def _check_initial(self, state0: InitialState) -> None:
        """Refuse a start with a node below the surface or a rod state that is not (unit u, w ⊥ u)."""
        u = np.asarray(state0.u, float)
        w = np.asarray(state0.w, float)
        if abs(np.linalg.norm(u) - 1) > 1e-9 or abs(np.dot(u, w)) > 1e-9 * np.linalg.norm(w):
            raise InputError("the rod state needs a unit u and w perpendicular to it")
        X = self.node_state(state0) if self._nodes0 is None else self._nodes0
        R = self.system.primary.radius_km
        if np.min(np.linalg.norm(X[:, :3], axis=1)) <= R:
            raise InputError(f"part of the tether starts below the surface (R = {R} km)")

    # ------------------------------------------------------------------ the run
    def propagate(self, state0: InitialState, t_grid, progress: bool = False) -> Trajectory:
        """Integrate every node from the steady line at t = 0 and sample on ``t_grid``.

        Parameters
        ----------
        state0 : InitialState
            Osculating CoM state and rod state (the line's spin plane and phase).
        t_grid : numpy.ndarray
            Output times (s): finite, increasing, from 0.
        progress : bool
            Show a progress bar.

        Returns
        -------
        Trajectory
            ``model = "elastic"``; ``line`` holds the nodes; ``stats`` adds ``slack_switches``,
            ``slack_time_s`` (summed over segments) and ``slack_segments``. Terminations:
            ``"end"``, ``"impact"``, ``"escape"``, ``"interrupted"`` (a slack segment never stops
            the run: it carries no tension and is reported).

        Raises
        ------
        InputError
            A bad grid or start.
        TetherdynError
            heyoka failed.
        """
        return super().propagate(state0, t_grid, progress)

    def _event_names(self) -> list[str]:
        return elastic_event_names(self.structure)

    def _run_stats(self, ta) -> dict:
        logs = [ev.callback for ev in ta.t_events if isinstance(ev.callback, SlackLog)]
        n_seg = self.beads + 1
        slack = np.zeros(n_seg)
        switches = 0
        t_end = float(ta.time)
        for log in logs:
            if log.kind != "strain":
                continue
            start = None
            for t, d in sorted(log.events):
                if d < 0:
                    switches += 1
                    start = t
                elif start is not None:
                    slack[log.segment] += t - start
                    start = None
            if start is not None:
                slack[log.segment] += t_end - start
        return {
            "slack_switches": switches,
            "slack_time_s": float(slack.sum()),
            "slack_segments": int(np.count_nonzero(slack)),
            "_slack_time_per_segment": slack,
        }

    def _trajectory(self, t, X, termination, t_event, stats, pars=None) -> Trajectory:
        n = self.beads + 2
        m = self.chain.mass_kg
        f = m / m.sum()
        nodes = X[:, : 6 * n].reshape(len(t), n, 6)
        P, Q = nodes[..., :3], nodes[..., 3:]
        r = np.einsum("j,tjk->tk", f, P)
        v = np.einsum("j,tjk->tk", f, Q)
        rho, drho = P - r[:, None], Q - v[:, None]
        L = np.einsum("j,tjk->tk", m, np.cross(rho, drho))
        h = L / np.linalg.norm(L, axis=1, keepdims=True)
        rh = np.einsum("tjk,tk->tj", rho, h)
        I_h = np.einsum("j,tj->t", m, np.sum(rho * rho, axis=2) - rh * rh)
        spin = np.sum(L * h, axis=1) / I_h
        e2e = rho[:, -1] - rho[:, 0]
        up = e2e - np.sum(e2e * h, axis=1, keepdims=True) * h
        u = up / np.linalg.norm(up, axis=1, keepdims=True)
        w = spin[:, None] * np.cross(h, u)
        stats = dict(stats)
        per_segment = stats.pop("_slack_time_per_segment", np.zeros(self.beads + 1))
        cab = self.line.cable
        line = LineSamples(
            mass_kg=m,
            position_km=rho,
            velocity_km_s=drho,
            rest_length_km=1e-3 * self.chain.rest_length_m,
            ea_n=self.chain.ea_n,
            damping_n_s=self.damping_n_s,
            cut_length_km=self.line.cut_length_km,
            material=cab.material.name,
            diameter_mm=cab.diameter_mm,
            damping_ratio=self.damping_ratio,
            disturbance_m=self.disturbance_m,
            dissipated_km2_s2=X[:, -1].copy() if self.structure.damped else None,
            slack_time_s=per_segment,
            slack_switches=int(stats.get("slack_switches", 0)),
        )
        return Trajectory(
            t_s=t,
            r_km=r,
            v_km_s=v,
            model=self.model_name,
            system=self.system,
            tether=self.tether,
            u=u,
            w=w,
            h=h,
            spin_rate_rad_s=spin,
            termination=termination,
            t_event_s=t_event,
            stats=stats,
            line=line,
        )
