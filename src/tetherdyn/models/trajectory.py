"""The result type shared by every propagator, and its derived quantities.

A :class:`Trajectory` holds sampled states (CoM position/velocity, spin axis,
optionally the rod direction and rate), the physical set-up and the run's typed settings, and
derives osculating elements, Tait-Bryan angles, tensions and invariants from them. Units: km, s,
rad. It writes and draws nothing itself: the writers depend on it, never the reverse; ``write``,
``to_netcdf``, ``to_csv``, ``to_oem``, ... are one-line doors into the table of output formats
(:mod:`tetherdyn.io.formats`) and ``plot`` into the run quick-look
(:mod:`tetherdyn.plotting.run`), imported when called.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..core.attitude import angles_from_vectors, spin_axis_angles
from ..core.elements import (
    MilankovitchVectors,
    cartesian_from_milankovitch,
    cartesian_to_kepler,
    elements_from_milankovitch,
    milankovitch,
)
from ..core.epochs import DEFAULT_EPOCH, iso_tdb
from ..environment.bodies import System
from ..environment.gravity import (
    tidal_acceleration,
    tidal_potential,
    zonal_acceleration,
    zonal_potential,
)
from ..tether.loads import end_tensions_per_mass, tether_acceleration_and_torque
from ..tether.properties import Tether

__all__ = ["Trajectory", "LineSamples", "DEFAULT_EPOCH", "mean_element_trajectory"]


@dataclass
class LineSamples:
    """The elastic line of a bead-model run at every sample (docs/physics.md section 13).

    Attributes
    ----------
    mass_kg : (n,) node masses, m1 first, m2 last (n = N + 2).
    position_km, velocity_km_s : (N_t, n, 3) node positions and velocities relative to the CoM.
    rest_length_km : unstretched segment length l0.
    ea_n, damping_n_s : EA [N] and the Kelvin-Voigt coefficient eta [N s].
    cut_length_km, material, diameter_mm, damping_ratio : the line as given.
    disturbance_m : the initial disturbance (out of plane, in plane, axial) (m).
    dissipated_km2_s2 : (N_t,) work dissipated by the damping per unit total mass, or None.
    slack_time_s : (N + 1,) time each segment spent slack (strain < 0).
    slack_switches : number of times a segment went slack.
    """

    mass_kg: np.ndarray
    position_km: np.ndarray
    velocity_km_s: np.ndarray
    rest_length_km: float
    ea_n: float
    damping_n_s: float
    cut_length_km: float
    material: str
    diameter_mm: float
    damping_ratio: float = 0.0
    disturbance_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    dissipated_km2_s2: np.ndarray | None = None
    slack_time_s: np.ndarray | None = None
    slack_switches: int = 0

    @property
    def beads(self) -> int:
        """N."""
        return len(self.mass_kg) - 2

    def _segments(self):
        from ..tether.elastic import segment_tension

        d = np.diff(self.position_km, axis=1)
        dv = np.diff(self.velocity_km_s, axis=1) if self.damping_n_s > 0 else None
        return segment_tension(
            [d[..., k] for k in range(3)],
            None if dv is None else [dv[..., k] for k in range(3)],
            self.rest_length_km,
            1e-3 * self.ea_n,
            1e-3 * self.damping_n_s,
            np.sqrt,
        )

    def segment_tension_n(self) -> np.ndarray:
        """Tension of every segment, 0 where slack (tension only).

        Returns
        -------
        np.ndarray
            T (N), (N_t, N + 1).
        """
        _, eps, _, law = self._segments()
        return 1e3 * np.where((eps > 0) & (law > 0), law, 0.0)

    def segment_strain(self) -> np.ndarray:
        """Strain of every segment, negative where slack.

        Returns
        -------
        np.ndarray
            eps (-), (N_t, N + 1).
        """
        return self._segments()[1]

    def length_km(self) -> np.ndarray:
        """End-to-end distance |x_{N+1} - x_0|.

        Returns
        -------
        np.ndarray
            (km), (N_t,).
        """
        return np.linalg.norm(self.position_km[:, -1] - self.position_km[:, 0], axis=-1)

    def elastic_energy_per_mass(self) -> np.ndarray:
        """Elastic energy of the segments per unit total mass, sum_j EA l0 max(eps_j, 0)^2 / 2 / M.

        Returns
        -------
        np.ndarray
            (km^2/s^2), (N_t,).
        """
        eps = np.maximum(self._segments()[1], 0.0)
        ea = 1e-3 * self.ea_n  # kg km/s^2
        return 0.5 * ea * self.rest_length_km * np.sum(eps * eps, axis=1) / self.mass_kg.sum()


@dataclass
class Trajectory:
    """Sampled solution of one propagation.

    Attributes
    ----------
    t_s : (N,) times [s] from the epoch.
    r_km, v_km_s : (N, 3) CoM position and velocity, primary equatorial frame.
    model : name of the model that produced it.
    system, tether : the physical set-up (tether None in point-mass mode).
    u, w : (N, 3) rod direction and its rate [1/s] (full model only) or None.
    h : (N, 3) unit spin axis or None (point mass).
    spin_rate_rad_s : (N,) Omega_perp or None.
    termination : ``"end"``, ``"impact"``, ``"slack"``, ``"escape"`` or ``"interrupted"``
        (:mod:`tetherdyn.models.terminations`).
    t_event_s : time at which a terminal event stopped the run, else None.
    stats : integrator statistics only (steps, wall time, rtol, ...), never physics settings.
    mean_elements : dict of (N,) mean elements for averaged models, else None.
    n_cable : Gauss-Legendre nodes on the massive cable used by the model (None: a massless
        cable, i.e. the two end masses only; the derived loads use the same nodes).
    epoch_tdb : calendar epoch of t = 0 (ISO 8601, TDB) when the run has one of its own (a
        state read from an OPM/OEM), else None (see :attr:`epoch`).
    line : the elastic line's nodes (:class:`LineSamples`) for a bead-model run, else None; then
        ``u`` is the end-to-end direction in the spin plane, ``h`` the direction of the line's
        angular momentum about the CoM and ``spin_rate_rad_s`` that momentum over the inertia
        about h (the equivalent rod), and ``tether`` the rod of the line stretched at t = 0.
    """

    t_s: np.ndarray
    r_km: np.ndarray
    v_km_s: np.ndarray
    model: str
    system: System
    tether: Tether | None = None
    u: np.ndarray | None = None
    w: np.ndarray | None = None
    h: np.ndarray | None = None
    spin_rate_rad_s: np.ndarray | None = None
    termination: str = "end"
    t_event_s: float | None = None
    stats: dict[str, Any] = field(default_factory=dict)
    mean_elements: dict[str, np.ndarray] | None = None
    n_cable: int | None = None
    epoch_tdb: str | None = None
    line: LineSamples | None = None

    def __len__(self) -> int:
        return len(self.t_s)

    @property
    def epoch(self) -> str:
        """Calendar epoch of t = 0 (TDB, ISO 8601): :attr:`epoch_tdb` if set, else the ephemeris
        perturber's, else the default 2030-01-01T00:00:00 (the circular-perturber models have no
        calendar; docs/decisions.md)."""
        from ..environment.ephemeris import EphemerisPerturber

        if self.epoch_tdb is not None:
            return self.epoch_tdb
        if isinstance(self.system.perturber, EphemerisPerturber):
            return self.system.perturber.epoch
        return DEFAULT_EPOCH

    def date_tdb(self, t_s: float, digits: int = 3) -> str:
        """ISO 8601 date (TDB) of a model time, e.g. ``"2030-01-31T00:00:00.000"``.

        Parameters
        ----------
        t_s : float
            Model time since the epoch (s).
        digits : int
            Decimals of the second.

        Returns
        -------
        str
            The date of :attr:`epoch` + ``t_s``.
        """
        return iso_tdb(self.epoch, t_s, digits)

    # ------------------------------------------------------------------ display
    def __repr__(self) -> str:
        n = len(self.t_s)
        span = (
            (
                f"t = 0 .. {self.t_s[-1]:.6g} s ({self.date_tdb(0.0, 0)} .. "
                f"{self.date_tdb(self.t_s[-1], 0)} TDB)"
            )
            if n
            else "empty"
        )
        who = "point mass" if self.tether is None else f"{self.tether.length_km:g} km tether"
        pert = self.system.perturber.name if self.system.perturber is not None else "no perturber"
        return (
            f"<Trajectory {self.model}: {who} about {self.system.primary.name} ({pert}), {n} samples, "
            f"{span}, termination {self.termination}>"
        )

    def summary(self) -> str:
        """Readable multi-line summary of the run.

        Model, set-up, span with dates, samples, termination, and the range of each osculating
        element (degrees for angles, as in TOML/CSV).

        Returns
        -------
        str
            The summary, lines joined by newlines.
        """
        n = len(self.t_s)
        pr, pt = self.system.primary, self.system.perturber
        lines = [
            f"Trajectory: {self.model} model, {pr.name} (mu {pr.mu_km3_s2:g} km3/s2, "
            f"R {pr.radius_km:g} km, zonal degree {pr.degree}), perturber "
            f"{pt.name if pt is not None else 'none'}"
        ]
        if self.tether is None:
            lines.append("  body: point mass")
        else:
            t = self.tether
            lines.append(
                f"  tether: L = {t.length_km:g} km, m1 = {t.mass1_kg:g} kg, m2 = {t.mass2_kg:g} kg, "
                f"cable {t.cable_mass_kg:g} kg"
                + (f" ({self.n_cable} cable nodes)" if self.n_cable is not None else "")
            )
            line = getattr(t, "elastic", None)
            if line is not None:
                c = line.cable
                lines.append(
                    f"  line: cut length {line.cut_length_km:g} km (L above: stretched at the "
                    f"spin rate), {c.diameter_mm:g} mm of {c.material.name} "
                    f"(E = {c.material.young_modulus_gpa:g} GPa, EA = {c.axial_stiffness_n:.4g} N)"
                    + (
                        f"; {self.line.beads} beads, damping ratio {self.line.damping_ratio:g}, "
                        f"slack {self.stats.get('slack_switches', 0)} times"
                        if self.line is not None
                        else "; flown as a rigid rod"
                    )
                )
        if n == 0:
            lines.append("  no samples")
            return "\n".join(lines)
        t0, t1 = float(self.t_s[0]), float(self.t_s[-1])
        lines.append(
            f"  span: {t0:.6g} .. {t1:.6g} s = {t1 / 86400:.6g} days, {self.date_tdb(t0)} .. "
            f"{self.date_tdb(t1)} TDB; {n} samples"
        )
        term = self.termination + (
            f" at t = {self.t_event_s:.6g} s ({self.date_tdb(self.t_event_s)} TDB)"
            if self.t_event_s is not None
            else ""
        )
        lines.append(f"  termination: {term}")
        el = self.elements()
        k = 180 / np.pi
        rows = [
            ("a", "km", el["a"], 1.0),
            ("e", "", el["e"], 1.0),
            ("i", "deg", el["i"], k),
            ("raan", "deg", np.unwrap(el["raan"]), k),
            ("argp", "deg", np.unwrap(el["argp"]), k),
        ]
        an = self.angles()
        if not np.all(np.isnan(an["phi1"])):
            rows += [("phi1", "deg", np.unwrap(an["phi1"]), k), ("phi2", "deg", an["phi2"], k)]
        lines.append("  osculating elements (first, min .. max, last; raan, argp, phi1 unwrapped):")
        for name, unit, x, scale in rows:
            x = x * scale
            lines.append(
                f"    {name:<5} {x[0]:12.6f}  {np.nanmin(x):12.6f} .. {np.nanmax(x):12.6f}  "
                f"{x[-1]:12.6f} {unit}".rstrip()
            )
        return "\n".join(lines)

    # ------------------------------------------------------------------ derived
    def elements(self) -> dict[str, np.ndarray]:
        """Osculating Keplerian elements of the CoM at every sample.

        Returns
        -------
        dict[str, np.ndarray]
            ``"a"`` (km), ``"e"`` (-), ``"i"``, ``"raan"``, ``"argp"``, ``"M"`` (rad), each (N,)
            (:func:`tetherdyn.core.elements.cartesian_to_kepler`).
        """
        a, e, i, O, w, M = cartesian_to_kepler(
            self.r_km, self.v_km_s, self.system.primary.mu_km3_s2
        )
        return {"a": a, "e": e, "i": i, "raan": O, "argp": w, "M": M}

    def milankovitch(self) -> MilankovitchVectors:
        """Milankovitch vectors of the CoM at every sample.

        Returns
        -------
        MilankovitchVectors
            ``H_km2_s`` (km^2/s) and ``e_vec`` (-), each (N, 3)
            (:func:`tetherdyn.core.elements.milankovitch`).
        """
        return milankovitch(self.r_km, self.v_km_s, self.system.primary.mu_km3_s2)

    def window_means(self, window_s: float):
        """Running means over ``window_s`` of the Milankovitch vectors and the spin axis.

        Parameters
        ----------
        window_s : float
            The window (s), e.g. one orbital period; the grid must be uniform with a step that
            divides it.

        Returns
        -------
        WindowMeans
            The means and their elements (:func:`tetherdyn.models.orbit_mean.window_means`).
        """
        from .orbit_mean import window_means

        return window_means(self, window_s)

    def angles(self) -> dict[str, np.ndarray]:
        """Tait-Bryan angles of the rod (or of the spin axis) at every sample.

        Returns
        -------
        dict[str, np.ndarray]
            ``"phi1"``, ``"phi2"``, ``"phi3"`` (rad), each (N,); phi3 is NaN where the rod phase is
            not modelled (averaged models), all NaN for a point mass.
        """
        n = len(self.t_s)
        if self.u is not None and self.w is not None:
            p1, p2, p3, _ = angles_from_vectors(self.u, self.w)
            return {"phi1": p1, "phi2": p2, "phi3": p3}
        if self.h is not None:
            p1, p2 = spin_axis_angles(self.h)
            return {"phi1": p1, "phi2": p2, "phi3": np.full(n, np.nan)}
        nan = np.full(n, np.nan)
        return {"phi1": nan, "phi2": nan.copy(), "phi3": nan.copy()}

    def _node_fields(self):
        pr = self.system.primary
        pt = self.system.perturber
        tides = (
            []
            if pt is None
            else (
                pt.tide_sources(self.t_s)
                if hasattr(pt, "tide_sources")
                else [(pt.mu_km3_s2, pt.position_km(self.t_s))]
            )
        )
        if pr.harmonics is not None:  # the whole field (tetherdyn.environment.gravity_field)
            from ..environment.gravity_field import primary_field_numpy, primary_potential_numpy

            g_primary = primary_field_numpy(pr, self.t_s)
            v_primary = primary_potential_numpy(pr, self.t_s)
        else:

            def g_primary(x, y, z):
                return zonal_acceleration(x, y, z, pr.mu_km3_s2, pr.radius_km, pr.zonal)

            def v_primary(x, y, z):
                return zonal_potential(x, y, z, pr.mu_km3_s2, pr.radius_km, pr.zonal)

        def field(x, y, z):
            g = g_primary(x, y, z)
            for mu_p, P in tides:
                gp = tidal_acceleration(x, y, z, P[:, 0], P[:, 1], P[:, 2], mu_p)
                g = tuple(a + b for a, b in zip(g, gp))
            return g

        def potential(x, y, z):
            V = v_primary(x, y, z)
            for mu_p, P in tides:
                V = V + tidal_potential(x, y, z, P[:, 0], P[:, 1], P[:, 2], mu_p)
            return V

        return field, potential

    def _nodes(self):
        if self.tether is None:
            return np.array([0.0]), np.array([1.0])
        return self.tether.mass_nodes(n_cable=self.n_cable, r_min_km=self.system.primary.radius_km)

    def tensions_n(self) -> tuple[np.ndarray, np.ndarray]:
        """Cable tension at the m1 and m2 attachments at every sample.

        Returns
        -------
        T1 : np.ndarray
            Tension at m1 (N), (N,); NaN without a rod state.
        T2 : np.ndarray
            Tension at m2 (N), (N,).
        """
        n = len(self.t_s)
        if self.line is not None:  # the end segments' pull on the end masses alone: a node moves
            # as one point, so the share of m_j in the node's mass m_j + mu0 l0 / 2
            T, m = self.line.segment_tension_n(), self.line.mass_kg
            return (
                T[:, 0] * self.tether.mass1_kg / m[0],
                T[:, -1] * self.tether.mass2_kg / m[-1],
            )
        if self.tether is None or self.u is None:
            return np.full(n, np.nan), np.full(n, np.nan)
        field, _ = self._node_fields()
        s, f = self._nodes()
        r, u, w = self.r_km.T, self.u.T, self.w.T
        a, _, g = tether_acceleration_and_torque(r, u, s, f, field)
        t1, t2 = end_tensions_per_mass(u, w, s[0], s[1], g[0], g[1], a)
        return 1e3 * self.tether.mass1_kg * t1, 1e3 * self.tether.mass2_kg * t2

    def length_km(self) -> np.ndarray:
        """End-to-end length of the line at every sample (km): constant for a rigid rod.

        Returns
        -------
        np.ndarray
            (N,); the bead model's end-to-end distance, the rod's length, NaN for a point mass.
        """
        if self.line is not None:
            return self.line.length_km()
        n = len(self.t_s)
        return np.full(n, np.nan if self.tether is None else self.tether.length_km)

    def energy_per_mass(self) -> np.ndarray:
        """Energy per unit mass (M v^2/2 + I |w|^2/2 + INT V dm) / M at every sample.

        Conserved without a perturber; with one, its time-dependent tide is included and the
        energy is not conserved.

        Returns
        -------
        np.ndarray
            E (km^2/s^2), (N,).
        """
        _, potential = self._node_fields()
        r = self.r_km
        if self.line is not None:  # every node: kinetic + potential, and the segments' energy
            ln = self.line
            f = ln.mass_kg / ln.mass_kg.sum()
            E = ln.elastic_energy_per_mass()
            for j, fj in enumerate(f):
                p = r + ln.position_km[:, j]
                vj = self.v_km_s + ln.velocity_km_s[:, j]
                E = E + fj * (0.5 * np.sum(vj * vj, axis=1) + potential(p[:, 0], p[:, 1], p[:, 2]))
            return E
        s, f = self._nodes()
        E = 0.5 * np.sum(self.v_km_s**2, axis=1)
        if self.u is not None:
            E = E + 0.5 * self.tether.inertia_per_mass_km2 * np.sum(self.w**2, axis=1)
            for sj, fj in zip(s, f):
                p = r + sj * self.u
                E = E + fj * potential(p[:, 0], p[:, 1], p[:, 2])
        else:
            E = E + potential(r[:, 0], r[:, 1], r[:, 2])
        return E

    def angular_momentum_per_mass(self) -> np.ndarray:
        """Total (orbital + spin) angular momentum per unit mass, r x v + (I/M) u x w.

        Returns
        -------
        np.ndarray
            H (km^2/s), (N, 3); its z component is conserved in a zonal field.
        """
        H = np.cross(self.r_km, self.v_km_s)
        if self.line is not None:
            f = self.line.mass_kg / self.line.mass_kg.sum()
            rho, drho = self.line.position_km, self.line.velocity_km_s
            return H + np.einsum("j,tjk->tk", f, np.cross(rho, drho))
        if self.u is not None:
            H = H + self.tether.inertia_per_mass_km2 * np.cross(self.u, self.w)
        return H

    # ------------------------------------------------------- thin doors to the formats and plots
    # Each is one line into tetherdyn.io.formats (the table of output formats) or
    # tetherdyn.plotting.run, imported when called: the result depends on no writer.
    def to_dataset(self):
        """CF-1.10 xarray Dataset of the run (:func:`tetherdyn.io.formats.trajectory_dataset`).

        Returns
        -------
        xarray.Dataset
            Variables with units and the run's settings as attributes.
        """
        from ..io.formats import trajectory_dataset

        return trajectory_dataset(self)

    def csv_table(self) -> np.ndarray:
        """Numeric CSV columns of the run (:func:`tetherdyn.io.formats.trajectory_csv_table`).

        Returns
        -------
        np.ndarray
            (N, columns) array, in the units of the column names.
        """
        from ..io.formats import trajectory_csv_table

        return trajectory_csv_table(self)

    def write(self, fmt: str, path, **options) -> None:
        """Write the run in any format of :data:`tetherdyn.io.formats.TRAJECTORY_FORMATS`.

        Parameters
        ----------
        fmt : str
            "netcdf", "csv", "oem", "aem" or "spk".
        path : str or os.PathLike
            Output file (written atomically).
        **options
            Options of that format's writer.
        """
        from ..io.formats import write_trajectory

        write_trajectory(self, fmt, path, **options)

    def to_netcdf(self, path) -> None:
        """Write the netCDF-4 file of :meth:`to_dataset`, atomically.

        Parameters
        ----------
        path : str or os.PathLike
            Output file.
        """
        self.write("netcdf", path)

    def to_csv(self, path) -> None:
        """Write the CSV file (:func:`tetherdyn.io.trajectory_csv.write_csv`).

        Parameters
        ----------
        path : str or os.PathLike
            Output file.
        """
        self.write("csv", path)

    def to_oem(self, path, **kw) -> None:
        """Write a CCSDS OEM 2.0 (KVN) file of the CoM states (:func:`tetherdyn.io.oem.write_oem`).

        Parameters
        ----------
        path : str or os.PathLike
            Output file.
        **kw
            Options of :func:`tetherdyn.io.oem.write_oem` (frame, rotation, ...).
        """
        self.write("oem", path, **kw)

    def to_aem(self, path, **kw) -> None:
        """Write a CCSDS AEM 1.0 (KVN) file of the rod attitude (:func:`tetherdyn.io.aem.write_aem`).

        Parameters
        ----------
        path : str or os.PathLike
            Output file.
        **kw
            Options of :func:`tetherdyn.io.aem.write_aem`.
        """
        self.write("aem", path, **kw)

    def to_spk(self, path, **kw) -> None:
        """Write a SPICE SPK (type 13) kernel of the CoM states (:func:`tetherdyn.io.spk.write_spk`).

        Parameters
        ----------
        path : str or os.PathLike
            Output file.
        **kw
            Options of :func:`tetherdyn.io.spk.write_spk`.
        """
        self.write("spk", path, **kw)

    def plot(self):
        """Quick-look figure of the run (:func:`tetherdyn.plotting.run.trajectory_figure`).

        Returns
        -------
        matplotlib.figure.Figure
            The figure (built without pyplot: no global state, nothing shown by itself; a
            notebook cell ending in ``tr.plot()`` shows it inline, ``fig.savefig(path)`` or
            :func:`tetherdyn.plotting.save_figure` writes it).
        """
        from ..plotting.run import trajectory_figure

        return trajectory_figure(self)


def mean_element_trajectory(
    model: str,
    system: System,
    tether: Tether | None,
    t_s,
    H,
    e_vec,
    M,
    a_km: float,
    h,
    spin_rate_rad_s,
    termination: str,
    t_event_s: float | None,
    stats: dict,
) -> Trajectory:
    """The :class:`Trajectory` of a mean-element model: Cartesian states of (H, e, M) at the
    constant mean a, and ``mean_elements`` (a, e, i, raan, argp, M and Hx..ez).

    Parameters
    ----------
    model : str
        The model's registry name.
    system : System
        Primary and perturber.
    tether : Tether | None
        The tether, or None.
    t_s : numpy.ndarray
        Times (s), (N,).
    H : numpy.ndarray
        Mean angular momentum (km^2/s), (N, 3).
    e_vec : numpy.ndarray
        Mean eccentricity vector (-), (N, 3).
    M : numpy.ndarray
        Mean anomaly (rad), (N,).
    a_km : float
        The constant mean semi-major axis (km).
    h : numpy.ndarray or None
        Unit spin axis, (N, 3).
    spin_rate_rad_s : numpy.ndarray or None
        Spin rate (rad/s), (N,).
    termination : str
        How the run ended.
    t_event_s : float | None
        Time of the terminal event (s).
    stats : dict
        The run's statistics.

    Returns
    -------
    Trajectory
        The run.
    """
    r, v = cartesian_from_milankovitch(H, e_vec, M, system.primary.mu_km3_s2, a_km)
    me = elements_from_milankovitch(H, e_vec, M, system.primary.mu_km3_s2)
    me.update({f"H{c}": H[:, j] for j, c in enumerate("xyz")})
    me.update({f"e{c}": e_vec[:, j] for j, c in enumerate("xyz")})
    return Trajectory(
        t_s=t_s,
        r_km=r,
        v_km_s=v,
        model=model,
        system=system,
        tether=tether,
        h=h,
        spin_rate_rad_s=spin_rate_rad_s,
        termination=termination,
        t_event_s=t_event_s,
        stats=stats,
        mean_elements=me,
    )
