"""The result type shared by every propagator, and its derived quantities.

A :class:`Trajectory` holds sampled states (CoM position/velocity, spin axis,
optionally the rod direction and rate) and knows how to turn them into
osculating elements, Tait-Bryan angles, invariants, an :mod:`xarray` Dataset
(netCDF) and CSV. Units: km, s, rad (degrees only in the ``*_deg`` outputs).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .attitude import angles_from_vectors, spin_axis_angles
from .bodies import System
from .elements import cartesian_to_kepler
from .gravity import tidal_acceleration, tidal_potential, zonal_acceleration, zonal_potential
from .tether import Tether
from .outputs import atomic_write
from .tether_loads import end_tensions_per_mass, tether_acceleration_and_torque

__all__ = ["Trajectory", "CSV_COLUMNS", "atomic_write", "DEFAULT_EPOCH"]

#: epoch of t = 0 when the model has none of its own (TDB); the OEM export uses the same
DEFAULT_EPOCH = "2030-01-01T00:00:00"

_MEAN_UNITS = {"a": "km", "e": "1", "i": "rad", "raan": "rad", "argp": "rad", "M": "rad",
               "Hx": "km2 s-1", "Hy": "km2 s-1", "Hz": "km2 s-1", "ex": "1", "ey": "1", "ez": "1"}

#: CSV columns, in order (issue 2).
CSV_COLUMNS = [
    "t_s", "x_km", "y_km", "z_km", "vx_km_s", "vy_km_s", "vz_km_s",
    "a_km", "e", "i_deg", "raan_deg", "argp_deg", "mean_anomaly_deg",
    "phi1_deg", "phi2_deg", "phi3_deg", "spin_rate_rad_s",
    "tension1_n", "tension2_n", "energy_km2_s2", "hz_km2_s",
]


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
        (:mod:`tetherdyn.terminations`).
    t_event_s : time at which a terminal event stopped the run, else None.
    stats : integrator statistics (steps, wall time, ...).
    mean_elements : dict of (N,) mean elements for averaged models, else None.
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

    def __len__(self) -> int:
        return len(self.t_s)

    @property
    def epoch(self) -> str:
        """Calendar epoch of t = 0 (TDB, ISO 8601): the ephemeris perturber's, else the default
        2030-01-01T00:00:00 (the circular-perturber models have no calendar; docs/decisions.md)."""
        return getattr(self.system.perturber, "epoch", DEFAULT_EPOCH)

    # ------------------------------------------------------------------ derived
    def elements(self) -> dict[str, np.ndarray]:
        """Osculating Keplerian elements of the CoM (a [km], e, i, raan, argp, M [rad])."""
        a, e, i, O, w, M = cartesian_to_kepler(self.r_km, self.v_km_s, self.system.primary.mu_km3_s2)
        return {"a": a, "e": e, "i": i, "raan": O, "argp": w, "M": M}

    def angles(self) -> dict[str, np.ndarray]:
        """Tait-Bryan angles phi1, phi2, phi3 [rad] (phi3 NaN where the rod phase is not modelled)."""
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
        P = pt.position_km(self.t_s) if pt is not None else None

        def field(x, y, z):
            g = zonal_acceleration(x, y, z, pr.mu_km3_s2, pr.radius_km, pr.zonal)
            if P is not None:
                gp = tidal_acceleration(x, y, z, P[:, 0], P[:, 1], P[:, 2], pt.mu_km3_s2)
                g = tuple(a + b for a, b in zip(g, gp))
            return g

        def potential(x, y, z):
            V = zonal_potential(x, y, z, pr.mu_km3_s2, pr.radius_km, pr.zonal)
            if P is not None:
                V = V + tidal_potential(x, y, z, P[:, 0], P[:, 1], P[:, 2], pt.mu_km3_s2)
            return V

        return field, potential

    def _nodes(self):
        n_cable = self.stats.get("n_cable")
        if self.tether is None:
            return np.array([0.0]), np.array([1.0])
        return self.tether.mass_nodes(n_cable=n_cable, r_min_km=self.system.primary.radius_km)

    def tensions_n(self) -> tuple[np.ndarray, np.ndarray]:
        """Cable tension at the m1 and m2 attachments [N] (NaN without rod state)."""
        n = len(self.t_s)
        if self.tether is None or self.u is None:
            return np.full(n, np.nan), np.full(n, np.nan)
        field, _ = self._node_fields()
        s, f = self._nodes()
        r, u, w = self.r_km.T, self.u.T, self.w.T
        a, _, g = tether_acceleration_and_torque(r, u, s, f, field)
        t1, t2 = end_tensions_per_mass(u, w, s[0], s[1], g[0], g[1], a)
        return 1e3 * self.tether.mass1_kg * t1, 1e3 * self.tether.mass2_kg * t2

    def energy_per_mass(self) -> np.ndarray:
        """(M v^2/2 + I |w|^2/2 + INT V dm) / M [km^2/s^2] (conserved without perturber)."""
        _, potential = self._node_fields()
        s, f = self._nodes()
        r = self.r_km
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
        """Total (orbital + spin) angular momentum / M: r x v + (I/M) u x w [km^2/s], (N, 3)."""
        H = np.cross(self.r_km, self.v_km_s)
        if self.u is not None:
            H = H + self.tether.inertia_per_mass_km2 * np.cross(self.u, self.w)
        return H

    # ------------------------------------------------------------------ output
    def to_dataset(self):
        """xarray Dataset with CF-style units and long names (netCDF-ready)."""
        import xarray as xr

        el = self.elements()
        an = self.angles()
        t1, t2 = self.tensions_n()
        H = self.angular_momentum_per_mass()
        spin = self.spin_rate_rad_s if self.spin_rate_rad_s is not None else np.full(len(self), np.nan)
        vars_ = {
            "r": (("time", "xyz"), self.r_km, {"units": "km", "long_name": "centre-of-mass position"}),
            "v": (("time", "xyz"), self.v_km_s, {"units": "km s-1", "long_name": "centre-of-mass velocity"}),
            "a": ("time", el["a"], {"units": "km", "long_name": "osculating semi-major axis"}),
            "e": ("time", el["e"], {"units": "1", "long_name": "osculating eccentricity"}),
            "i": ("time", el["i"], {"units": "rad", "long_name": "osculating inclination"}),
            "raan": ("time", el["raan"], {"units": "rad", "long_name": "right ascension of the ascending node"}),
            "argp": ("time", el["argp"], {"units": "rad", "long_name": "argument of periapsis"}),
            "mean_anomaly": ("time", el["M"], {"units": "rad", "long_name": "mean anomaly"}),
            "phi1": ("time", an["phi1"], {"units": "rad", "long_name": "Tait-Bryan angle phi1 (about x)"}),
            "phi2": ("time", an["phi2"], {"units": "rad", "long_name": "Tait-Bryan angle phi2 (about y')"}),
            "phi3": ("time", an["phi3"], {"units": "rad", "long_name": "Tait-Bryan angle phi3 (spin phase)"}),
            "spin_rate": ("time", spin, {"units": "rad s-1", "long_name": "spin rate Omega_perp"}),
            "tension1": ("time", t1, {"units": "N", "long_name": "cable tension at m1"}),
            "tension2": ("time", t2, {"units": "N", "long_name": "cable tension at m2"}),
            "energy": ("time", self.energy_per_mass(), {"units": "km2 s-2", "long_name": "total energy per unit mass"}),
            "angular_momentum": (("time", "xyz"), H, {"units": "km2 s-1",
                                                      "long_name": "total angular momentum per unit mass"}),
        }
        if self.h is not None:
            vars_["h"] = (("time", "xyz"), self.h, {"units": "1", "long_name": "unit spin axis"})
        if self.u is not None:
            vars_["u"] = (("time", "xyz"), self.u, {"units": "1", "long_name": "rod direction m1->m2"})
            vars_["w"] = (("time", "xyz"), self.w, {"units": "s-1", "long_name": "rod direction rate"})
        if self.mean_elements:
            for k, val in self.mean_elements.items():
                vars_[f"mean_{k}"] = ("time", val, {"long_name": f"mean {k}", "units": _MEAN_UNITS.get(k, "1")})
        pr, pt = self.system.primary, self.system.perturber
        attrs = {
            "Conventions": "CF-1.10",
            "epoch_tdb": self.epoch,
            "title": f"tetherdyn {self.model} propagation",
            "source": "tetherdyn",
            "model": self.model,
            "termination": self.termination,
            "frame": f"{pr.name} centred, {pr.name} mean equator (z = spin axis), inertial",
            "primary": pr.name,
            "primary_mu_km3_s2": pr.mu_km3_s2,
            "primary_radius_km": pr.radius_km,
            "primary_zonal": np.asarray(pr.zonal if pr.zonal else [0.0]),
            "perturber": pt.name if pt else "none",
        }
        if pt:
            attrs["perturber_mu_km3_s2"] = pt.mu_km3_s2
            if hasattr(pt, "distance_km"):
                attrs["perturber_distance_km"] = pt.distance_km
            if hasattr(pt, "epoch"):
                attrs["perturber_ephemeris"] = "JPL DE421"
        if self.tether:
            tt = self.tether
            attrs.update(tether_length_km=tt.length_km, tether_mass1_kg=tt.mass1_kg, tether_mass2_kg=tt.mass2_kg,
                         tether_cable_mass_kg=tt.cable_mass_kg, tether_sigma=tt.sigma)
        if self.t_event_s is not None:
            attrs["t_event_s"] = self.t_event_s
        for k, val in self.stats.items():
            if isinstance(val, (int, float, str)):
                attrs[f"stats_{k}"] = val
        since = self.epoch.replace("T", " ")
        ds = xr.Dataset(vars_, coords={"time": ("time", self.t_s, {"units": f"seconds since {since}",
                                                                    "calendar": "proleptic_gregorian",
                                                                    "long_name": "time since epoch (TDB)",
                                                                    "standard_name": "time"}),
                                       "xyz": ["x", "y", "z"]}, attrs=attrs)
        return ds

    def csv_table(self) -> np.ndarray:
        """(N, len(CSV_COLUMNS)) array of the CSV columns."""
        el = self.elements()
        an = self.angles()
        t1, t2 = self.tensions_n()
        spin = self.spin_rate_rad_s if self.spin_rate_rad_s is not None else np.full(len(self), np.nan)
        deg = np.degrees
        cols = [self.t_s, *self.r_km.T, *self.v_km_s.T, el["a"], el["e"], deg(el["i"]), deg(el["raan"]),
                deg(el["argp"]), deg(el["M"]), deg(an["phi1"]), deg(an["phi2"]), deg(an["phi3"]), spin,
                t1, t2, self.energy_per_mass(), self.angular_momentum_per_mass()[:, 2]]
        return np.column_stack(cols)

    def to_csv(self, path) -> None:
        """CSV with a header row, every value at full double precision (repr, 17 digits)."""
        table = self.csv_table()

        def write(fh):
            fh.write(",".join(CSV_COLUMNS) + "\n")
            for row in table:
                fh.write(",".join(repr(float(x)) for x in row) + "\n")

        atomic_write(path, write)

    def to_oem(self, path, **kw) -> None:
        """CCSDS OEM 2.0 (KVN) file of the CoM states (:func:`tetherdyn.oem.write_oem`)."""
        from .oem import write_oem

        write_oem(self, path, **kw)

    def to_netcdf(self, path) -> None:
        """netCDF-4 file of :meth:`to_dataset`, written atomically."""
        from .ncio import write_dataset

        write_dataset(self.to_dataset(), path)
