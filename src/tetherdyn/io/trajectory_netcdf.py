"""CF-1.10 netCDF of a :class:`~tetherdyn.models.trajectory.Trajectory` (depends on it, not the reverse).

Every variable has ``units`` (UDUNITS spelling), ``long_name`` and, where CF defines one, a
``standard_name`` (only ``time``: CF has no standard names for orbital elements or attitude);
every angle says in its ``comment`` that it is in radians here (scenario TOML files and CSV use
degrees). Global attributes: ``Conventions = "CF-1.10"``, the frame, the time scale (TDB), the
epoch of t = 0 as an ISO 8601 TDB date (``epoch_tdb``) and the dates of the first and last
sample, the model, its physical set-up and the integrator statistics.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .netcdf import write_dataset

if TYPE_CHECKING:
    from ..models.trajectory import Trajectory

__all__ = ["trajectory_dataset", "write_netcdf", "ANGLE_COMMENT"]

#: comment of every angle variable
ANGLE_COMMENT = "radians (the Python API and netCDF use radians; scenario TOML and CSV use degrees)"

_MEAN_UNITS = {
    "a": "km",
    "e": "1",
    "i": "rad",
    "raan": "rad",
    "argp": "rad",
    "M": "rad",
    "Hx": "km2 s-1",
    "Hy": "km2 s-1",
    "Hz": "km2 s-1",
    "ex": "1",
    "ey": "1",
    "ez": "1",
}
_MEAN_NAMES = {
    "a": "mean semi-major axis",
    "e": "mean eccentricity",
    "i": "mean inclination",
    "raan": "mean right ascension of the ascending node",
    "argp": "mean argument of periapsis",
    "M": "mean mean anomaly",
    "Hx": "mean orbital angular momentum per unit mass, x",
    "Hy": "mean orbital angular momentum per unit mass, y",
    "Hz": "mean orbital angular momentum per unit mass, z",
    "ex": "mean eccentricity vector, x",
    "ey": "mean eccentricity vector, y",
    "ez": "mean eccentricity vector, z",
}


def _var(dims, data, units: str, long_name: str, **extra):
    attrs = {"units": units, "long_name": long_name, **extra}
    if units == "rad":
        attrs["comment"] = ANGLE_COMMENT
    return dims, data, attrs


def trajectory_dataset(traj: Trajectory):
    """xarray Dataset of ``traj`` with CF-1.10 metadata (netCDF-ready).

    Parameters
    ----------
    traj : Trajectory
        The run.

    Returns
    -------
    xarray.Dataset
        Dimensions ``time`` (seconds since the epoch, TDB) and ``xyz``; units on every variable.
    """
    import xarray as xr

    from .._version import __version__
    from ..core.frames import IAU_POLES_DEG, mean_equator_to_icrf, native_frame_name
    from ..environment.bodies import Perturber
    from ..environment.ephemeris import EphemerisPerturber

    el = traj.elements()
    an = traj.angles()
    t1, t2 = traj.tensions_n()
    H = traj.angular_momentum_per_mass()
    n = len(traj)
    spin = traj.spin_rate_rad_s if traj.spin_rate_rad_s is not None else np.full(n, np.nan)
    pr, pt = traj.system.primary, traj.system.perturber
    frame = native_frame_name(pr.name)
    vec = f"components on the axes of {frame} (see the global attribute frame)"
    vars_ = {
        "r": _var(("time", "xyz"), traj.r_km, "km", "centre-of-mass position", comment=vec),
        "v": _var(("time", "xyz"), traj.v_km_s, "km s-1", "centre-of-mass velocity", comment=vec),
        "a": _var("time", el["a"], "km", "osculating semi-major axis"),
        "e": _var("time", el["e"], "1", "osculating eccentricity"),
        "i": _var("time", el["i"], "rad", "osculating inclination"),
        "raan": _var("time", el["raan"], "rad", "osculating right ascension of the ascending node"),
        "argp": _var("time", el["argp"], "rad", "osculating argument of periapsis"),
        "mean_anomaly": _var("time", el["M"], "rad", "osculating mean anomaly"),
        "phi1": _var("time", an["phi1"], "rad", "Tait-Bryan angle phi1 (about x)"),
        "phi2": _var("time", an["phi2"], "rad", "Tait-Bryan angle phi2 (about y')"),
        "phi3": _var("time", an["phi3"], "rad", "Tait-Bryan angle phi3 (spin phase)"),
        "spin_rate": _var("time", spin, "rad s-1", "spin rate Omega_perp"),
        "tension1": _var("time", t1, "N", "cable tension at m1"),
        "tension2": _var("time", t2, "N", "cable tension at m2"),
        "energy": _var("time", traj.energy_per_mass(), "km2 s-2", "total energy per unit mass"),
        "angular_momentum": _var(
            ("time", "xyz"), H, "km2 s-1", "total angular momentum per unit mass", comment=vec
        ),
    }
    vars_["length_km"] = _var("time", traj.length_km(), "km", "end-to-end length of the line")
    coords_extra = {}
    if traj.line is not None:
        ln = traj.line
        vars_["segment_tension_n"] = _var(
            ("time", "segment"), ln.segment_tension_n(), "N", "tension of each segment (0: slack)"
        )
        vars_["bead_position_km"] = _var(
            ("time", "node", "xyz"),
            ln.position_km,
            "km",
            "position of each node relative to the centre of mass (node 0: m1, last: m2)",
            comment=vec,
        )
        vars_["bead_velocity_km_s"] = _var(
            ("time", "node", "xyz"),
            ln.velocity_km_s,
            "km s-1",
            "velocity of each node relative to the centre of mass",
            comment=vec,
        )
        vars_["node_mass_kg"] = _var("node", ln.mass_kg, "kg", "mass of each node")
        slack = ln.slack_time_s if ln.slack_time_s is not None else np.zeros(ln.beads + 1)
        vars_["segment_slack_time_s"] = _var("segment", slack, "s", "time each segment was slack")
        if ln.dissipated_km2_s2 is not None:
            vars_["dissipated_energy"] = _var(
                "time", ln.dissipated_km2_s2, "km2 s-2", "work dissipated per unit mass"
            )
        coords_extra = {
            "segment": ("segment", np.arange(ln.beads + 1), {"long_name": "segment (0 at m1)"}),
            "node": ("node", np.arange(ln.beads + 2), {"long_name": "node (0: m1, last: m2)"}),
        }
    if traj.h is not None:
        vars_["h"] = _var(("time", "xyz"), traj.h, "1", "unit spin axis", comment=vec)
    if traj.u is not None:
        vars_["u"] = _var(("time", "xyz"), traj.u, "1", "rod direction m1->m2", comment=vec)
        vars_["w"] = _var(("time", "xyz"), traj.w, "s-1", "rod direction rate", comment=vec)
    if traj.mean_elements:
        for k, val in traj.mean_elements.items():
            vars_[f"mean_{k}"] = _var(
                "time", val, _MEAN_UNITS.get(k, "1"), _MEAN_NAMES.get(k, f"mean {k}")
            )
    if isinstance(pt, EphemerisPerturber):
        x_axis = (
            "the ascending node of that equator on the ICRF equator (IAU mean pole; DE421 Earth)"
        )
    else:
        x_axis = "the model reference direction (the perturber's direction at t = 0 for phase 0)"
    attrs = {
        "Conventions": "CF-1.10",
        "title": f"tetherdyn {traj.model} propagation",
        "institution": "tetherdyn",
        "source": f"tetherdyn {__version__}, {traj.model} model",
        "history": f"written by tetherdyn {__version__}",
        "references": "Urrutxua, Pelaez, Lara, Frozen orbits for scientific missions using "
        "rotating "
        "tethers, AAS/AIAA Space Flight Mechanics Meeting, 2012",
        "model": traj.model,
        "termination": traj.termination,
        "frame": f"{frame}: centred on {pr.name}, inertial, z along the mean spin axis of "
        f"{pr.name} "
        f"(normal to its mean equator), x along {x_axis}",
        "frame_name": frame,
        "frame_to_icrf": "r_icrf = R r with R = frame_rotation_to_icrf (row-major; the IAU/WGCCRE "
        "mean "
        "pole, x on the IAU node), as in the OEM, AEM and SPK exports",
        "time_scale": "TDB",
        "epoch_tdb": traj.epoch,
        "primary": pr.name,
        "primary_mu_km3_s2": pr.mu_km3_s2,
        "primary_radius_km": pr.radius_km,
        "primary_zonal": np.asarray(pr.zonal if pr.zonal else [0.0]),
        "perturber": pt.name if pt else "none",
        "angle_units": "rad (every angle variable; scenario TOML and CSV use degrees)",
    }
    if pr.name.lower() in IAU_POLES_DEG:
        attrs["frame_rotation_to_icrf"] = mean_equator_to_icrf(pr.name).ravel()
    if n:
        attrs["time_coverage_start"] = traj.date_tdb(float(traj.t_s[0]))
        attrs["time_coverage_end"] = traj.date_tdb(float(traj.t_s[-1]))
    if (
        pr.harmonics is not None
    ):  # the whole field (tetherdyn.environment.gravity_field) and its orientation
        attrs.update(
            primary_field=pr.harmonics.name,
            primary_field_degree=pr.harmonics.degree,
            primary_field_order=pr.harmonics.order,
            primary_field_frame=pr.harmonics.frame,
            primary_field_source=pr.harmonics.source,
            primary_orientation=pr.orientation,
        )
        if pr.orientation == "iau":
            attrs["primary_orientation_model"] = (
                f"IAU/WGCCRE 2009 (Archinal et al. 2011), epoch {pr.orientation_epoch} TDB"
            )
    if pt is not None:
        attrs["perturber_mu_km3_s2"] = pt.mu_km3_s2
        if getattr(pt, "bodies", None):
            attrs["perturber_bodies"] = ", ".join(pt.bodies)
        if isinstance(pt, EphemerisPerturber):
            attrs["perturber_kind"] = "ephemeris"
            attrs["perturber_ephemeris"] = "JPL DE421"
        elif isinstance(pt, Perturber):
            attrs["perturber_kind"] = "circular"
            attrs["perturber_distance_km"] = pt.distance_km
    if traj.tether is not None:
        tt = traj.tether
        attrs.update(
            tether_length_km=tt.length_km,
            tether_mass1_kg=tt.mass1_kg,
            tether_mass2_kg=tt.mass2_kg,
            tether_cable_mass_kg=tt.cable_mass_kg,
            tether_sigma=tt.sigma,
        )
        if traj.n_cable is not None:
            attrs["tether_cable_nodes"] = int(traj.n_cable)
        line = getattr(tt, "elastic", None)
        if line is not None:  # a stretched (or elastic) line: its cut length and cable
            attrs.update(
                tether_model="elastic" if traj.line is not None else "rigid (stretched line)",
                tether_cut_length_km=line.cut_length_km,
                tether_material=line.cable.material.name,
                tether_young_modulus_gpa=line.cable.material.young_modulus_gpa,
                tether_density_kg_m3=line.cable.material.density_kg_m3,
                tether_diameter_mm=line.cable.diameter_mm,
                tether_axial_stiffness_n=line.cable.axial_stiffness_n,
            )
        if traj.line is not None:
            attrs.update(
                tether_beads=traj.line.beads,
                tether_damping_ratio=traj.line.damping_ratio,
                tether_disturbance_m=np.asarray(traj.line.disturbance_m, float),
                tether_damping_n_s=traj.line.damping_n_s,
            )
    if traj.t_event_s is not None:
        attrs["t_event_s"] = traj.t_event_s
        attrs["t_event_tdb"] = traj.date_tdb(traj.t_event_s)
    for k, val in traj.stats.items():
        if isinstance(val, (int, float, str)) and not isinstance(val, bool):
            attrs[f"stats_{k}"] = val
    since = traj.epoch.replace("T", " ")
    time_attrs = {
        "units": f"seconds since {since}",
        "calendar": "proleptic_gregorian",
        "long_name": "time since the epoch (TDB)",
        "standard_name": "time",
        "comment": "TDB (barycentric dynamical time), a uniform scale without leap seconds",
    }
    return xr.Dataset(
        vars_,
        coords={
            "time": ("time", traj.t_s, time_attrs),
            "xyz": ("xyz", ["x", "y", "z"], {"long_name": "Cartesian component"}),
            **coords_extra,
        },
        attrs=attrs,
    )


def write_netcdf(traj: Trajectory, path) -> None:
    """Write :func:`trajectory_dataset` of ``traj`` to a netCDF-4 file, atomically.

    Parameters
    ----------
    traj : Trajectory
        The run.
    path : str or os.PathLike
        Output file.
    """
    write_dataset(trajectory_dataset(traj), path)
