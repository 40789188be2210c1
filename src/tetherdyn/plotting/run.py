"""Quick-look of a run file (``tetherdyn plot RUN.nc``): elements, spin-axis angles, tension.

Reads any netCDF file written by ``tetherdyn propagate`` (:meth:`tetherdyn.Trajectory.to_netcdf`)
with xarray and draws six panels against time in days: a, e, i, node and argument of
periapsis (osculating; the mean elements too when the model wrote them), the Tait-Bryan
angles phi1, phi2 of the spin axis, and the cable tensions at both end masses. Variables are
converted by their ``units`` attribute (rad -> deg); a variable a run does not have (a point
mass has no attitude or tension) leaves its panel with a note instead of a curve.
"""

from __future__ import annotations

import os

import numpy as np

from ..core.errors import InputError
from . import new_figure, save_figure

__all__ = ["PANELS", "draw_run", "open_netcdf", "plot_run", "trajectory_figure"]

#: the panels: title, y label, [(variable, legend label, line style)]
PANELS = [
    ("semi-major axis", "a [km]", [("a", "osculating", {}), ("mean_a", "mean", {"ls": "--"})]),
    ("eccentricity", "e", [("e", "osculating", {}), ("mean_e", "mean", {"ls": "--"})]),
    ("inclination", "i [deg]", [("i", "osculating", {}), ("mean_i", "mean", {"ls": "--"})]),
    (
        "node and argument of periapsis",
        "angle [deg]",
        [("raan", r"node $\Omega$", {}), ("argp", r"arg. of periapsis $\omega$", {})],
    ),
    (
        "spin axis (Tait-Bryan angles)",
        "angle [deg]",
        [("phi1", r"$\varphi_1$", {}), ("phi2", r"$\varphi_2$", {})],
    ),
    ("cable tension", "tension [N]", [("tension1", "at m1", {}), ("tension2", "at m2", {})]),
]

_ANGLES = {"raan", "argp", "phi1", "phi2"}


def _values(ds, name: str, t_d: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(time [days], values in plot units) of one variable, or None if the run lacks it."""
    if name not in ds.variables:
        return None
    v = ds[name]
    y = np.asarray(v.values, dtype=float)
    if y.ndim != 1 or not np.isfinite(y).any():
        return None
    if v.attrs.get("units") == "rad":
        y = np.degrees(y)
    if name in _ANGLES:  # wrapped (Tait-Bryan: -180..180, node/periapsis: 0..360), no wrap lines
        lo = -180.0 if name.startswith("phi") else 0.0
        y = (y - lo) % 360.0 + lo
        jump = np.flatnonzero(np.abs(np.diff(y)) > 180.0) + 1
        return np.insert(t_d, jump, np.nan), np.insert(y, jump, np.nan)
    return t_d, y


def draw_run(ds, name: str = "run"):
    """The quick-look figure of a run dataset (as :meth:`tetherdyn.Trajectory.to_dataset` makes).

    Parameters
    ----------
    ds : xarray.Dataset
        The run's dataset (coordinate ``time`` in s, elements, angles, tensions).
    name : str
        Shown in the title.

    Returns
    -------
    matplotlib.figure.Figure
        Six panels in :data:`PANELS` order, time in days.
    """
    t_d = np.asarray(ds["time"].values, float) / 86400.0
    fig = new_figure((12, 7.5))
    axs = fig.subplots(3, 2, sharex=True)
    for ax, (title, ylabel, series) in zip(axs.flat, PANELS):
        drawn = 0
        for var, label, style in series:
            ty = _values(ds, var, t_d)
            if ty is not None:
                ax.plot(*ty, lw=1.0, label=label, **style)
                drawn += 1
        ax.ticklabel_format(axis="y", useOffset=False)
        lo, hi = ax.get_ylim()
        if drawn and hi - lo < 1e-9 * max(
            abs(lo), abs(hi), 1e-300
        ):  # constant: no noise-scale axis
            mid = 0.5 * (lo + hi)
            ax.set_ylim(mid - 1e-6 * abs(mid) - 1e-12, mid + 1e-6 * abs(mid) + 1e-12)
        if drawn > 1:
            ax.legend(fontsize=7, loc="best")
        elif not drawn:
            ax.text(
                0.5,
                0.5,
                "not in this run (point mass or averaged model)",
                ha="center",
                va="center",
                transform=ax.transAxes,
                fontsize=8,
                color="0.4",
            )
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    for ax in axs[-1]:
        ax.set_xlabel("time [days]")
    a = ds.attrs
    fig.suptitle(
        f"{name}: {a.get('title', 'tetherdyn run')}, {a.get('primary', '?')} + "
        f"{a.get('perturber', 'none')}, termination: {a.get('termination', '?')}, "
        f"epoch {a.get('epoch_tdb', '?')} TDB",
        fontsize=10,
    )
    return fig


def trajectory_figure(traj):
    """The quick-look figure of a :class:`~tetherdyn.models.trajectory.Trajectory` in memory.

    Parameters
    ----------
    traj : Trajectory
        The run.

    Returns
    -------
    matplotlib.figure.Figure
        As :func:`draw_run` of its dataset (``Trajectory.plot`` is this function).
    """
    return draw_run(traj.to_dataset(), f"{traj.model} model")


def open_netcdf(nc_path: str):
    """Open a netCDF file for a figure (times not decoded).

    Parameters
    ----------
    nc_path : str
        The file.

    Returns
    -------
    xarray.Dataset
        The dataset (lazily loaded; use it as a context manager).

    Raises
    ------
    InputError
        The file is missing or not netCDF.
    """
    import xarray as xr

    if not os.path.isfile(nc_path):
        raise InputError(f"{nc_path}: no such file")
    try:
        return xr.open_dataset(nc_path, decode_times=False)
    except Exception as exc:  # xarray raises many kinds for a file that is not netCDF
        raise InputError(f"{nc_path}: not a netCDF file ({type(exc).__name__})") from None


def plot_run(nc_path: str, png_path: str, dpi: int = 110) -> dict:
    """Draw the quick-look of the run in ``nc_path`` into ``png_path``.

    Parameters
    ----------
    nc_path : str
        netCDF file from ``tetherdyn propagate``.
    png_path : str
        Image to write (PNG, PDF or SVG by extension).
    dpi : int
        Resolution (dots per inch).

    Returns
    -------
    dict
        What the figure shows (:func:`tetherdyn.plotting.figure_info`).

    Raises
    ------
    InputError
        The file is missing, not netCDF, or not a tetherdyn run (no ``time``).
    """
    with open_netcdf(nc_path) as ds:
        if "time" not in ds.coords or "a" not in ds.variables:
            raise InputError(f"{nc_path}: not a tetherdyn run file (no time or elements)")
        return save_figure(draw_run(ds, os.path.basename(nc_path)), png_path, dpi=dpi)
