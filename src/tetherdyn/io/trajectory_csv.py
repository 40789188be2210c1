"""CSV writer of a :class:`~tetherdyn.models.trajectory.Trajectory` (depends on it, not the reverse).

One header row, then one row per sample, every number at full double precision (``repr``).
Angles are in degrees here (as in scenario TOML files; the Python API and netCDF use radians);
the unit is in each column name. ``date_tdb``, beside ``t_s``, is the ISO 8601 date of the
sample on the TDB scale (the epoch of t = 0 plus ``t_s``, to the millisecond).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .atomic import atomic_write

if TYPE_CHECKING:
    from ..models.trajectory import Trajectory

__all__ = ["CSV_COLUMNS", "NUMERIC_COLUMNS", "csv_table", "write_csv"]

#: CSV columns, in order (docs/interchange.md, "CSV"; ``length_km``, the end-to-end length of
#: the line, last).
CSV_COLUMNS = [
    "t_s",
    "date_tdb",
    "x_km",
    "y_km",
    "z_km",
    "vx_km_s",
    "vy_km_s",
    "vz_km_s",
    "a_km",
    "e",
    "i_deg",
    "raan_deg",
    "argp_deg",
    "mean_anomaly_deg",
    "phi1_deg",
    "phi2_deg",
    "phi3_deg",
    "spin_rate_rad_s",
    "tension1_n",
    "tension2_n",
    "energy_km2_s2",
    "hz_km2_s",
    "length_km",
]

#: the numeric columns (all but ``date_tdb``), in order: the columns of :func:`csv_table`
NUMERIC_COLUMNS = [c for c in CSV_COLUMNS if c != "date_tdb"]


def csv_table(traj: Trajectory) -> np.ndarray:
    """Numeric CSV columns of a trajectory (angles in degrees).

    Parameters
    ----------
    traj : Trajectory
        The run.

    Returns
    -------
    np.ndarray
        (N, len(NUMERIC_COLUMNS)) array: t (s), r (km), v (km/s), a (km), e, i, raan, argp,
        M, phi1..3 (deg), spin rate (rad/s), tensions (N), energy per mass (km^2/s^2) and
        H_z per mass (km^2/s), end-to-end length (km; NaN for a point mass).
    """
    el = traj.elements()
    an = traj.angles()
    t1, t2 = traj.tensions_n()
    spin = traj.spin_rate_rad_s if traj.spin_rate_rad_s is not None else np.full(len(traj), np.nan)
    deg = np.degrees
    cols = [
        traj.t_s,
        *traj.r_km.T,
        *traj.v_km_s.T,
        el["a"],
        el["e"],
        deg(el["i"]),
        deg(el["raan"]),
        deg(el["argp"]),
        deg(el["M"]),
        deg(an["phi1"]),
        deg(an["phi2"]),
        deg(an["phi3"]),
        spin,
        t1,
        t2,
        traj.energy_per_mass(),
        traj.angular_momentum_per_mass()[:, 2],
        traj.length_km(),
    ]
    return np.column_stack(cols)


def write_csv(traj: Trajectory, path) -> None:
    """Write the CSV of ``traj`` atomically (header row :data:`CSV_COLUMNS`, ``repr`` numbers).

    Parameters
    ----------
    traj : Trajectory
        The run.
    path : str or os.PathLike
        Output file.
    """
    table = csv_table(traj)
    dates = [traj.date_tdb(t) for t in traj.t_s]

    def write(fh):
        fh.write(",".join(CSV_COLUMNS) + "\n")
        for row, date in zip(table, dates):
            vals = [repr(float(x)) for x in row]
            fh.write(",".join([vals[0], date, *vals[1:]]) + "\n")

    atomic_write(path, write)
