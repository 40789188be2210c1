"""netCDF output of a Trajectory: CF-style attributes present and values round-trip exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from tetherdyn import FullPropagator, Tether, initial_state, output_grid, system_preset
from tetherdyn.ncio import netcdf_engine, write_dataset

#: units we expect on the Trajectory variables (UDUNITS spelling)
EXPECTED_UNITS = {
    "r": "km", "v": "km s-1", "a": "km", "e": "1", "i": "rad", "raan": "rad", "argp": "rad",
    "mean_anomaly": "rad", "phi1": "rad", "phi2": "rad", "phi3": "rad", "spin_rate": "rad s-1",
    "tension1": "N", "tension2": "N", "energy": "km2 s-2", "angular_momentum": "km2 s-1",
    "h": "1", "u": "1", "w": "s-1",
}


def _run(tether: bool):
    sys_ = system_preset("moon")
    T = Tether.from_period(20.0, 600.0) if tether else None
    kw = dict(tether=T, phi1_rad=0.1, phi2_rad=0.2) if tether else {}
    s0 = initial_state(sys_, 3476.0, 0.1, math.radians(50.0), 0.3, 1.0, 0.2, **kw)
    return FullPropagator(sys_, T, rtol=1e-10).propagate(s0, output_grid(0.1 * 86400.0, 600.0))


@pytest.fixture(scope="module", params=[True, False], ids=["tether", "point-mass"])
def traj(request):
    return _run(request.param)


def _engines():
    out = []
    for eng, mod in (("h5netcdf", "h5py"), ("netcdf4", "netCDF4"), ("scipy", "scipy")):
        try:
            __import__(mod)
            out.append(eng)
        except ImportError:
            pass
    return out


def _check_attrs(ds: xr.Dataset, tether: bool) -> None:
    assert ds.attrs["Conventions"].startswith("CF-")
    for key in ("title", "source", "model", "termination", "frame", "primary"):
        assert ds.attrs.get(key), key
    assert ds["time"].attrs["units"].startswith("seconds since ") and ds["time"].attrs["standard_name"] == "time"
    for name, var in ds.data_vars.items():
        assert var.attrs.get("long_name"), f"{name} has no long_name"
        assert var.attrs.get("units") == EXPECTED_UNITS[name], f"{name}: units {var.attrs.get('units')!r}"
    assert ("u" in ds) == tether and ("h" in ds) == tether
    assert ("tether_length_km" in ds.attrs) == tether


@pytest.mark.parametrize("engine", _engines())
def test_dataset_roundtrip_exact(traj, tmp_path, engine):
    ds = traj.to_dataset()
    _check_attrs(ds, traj.tether is not None)
    p = tmp_path / f"run-{engine}.nc"
    write_dataset(ds, p, engine=engine)
    with xr.open_dataset(p, engine=engine, decode_times=False) as back:
        back.load()
    assert back.identical(ds)  # values (NaNs included), dims, coords and variable attributes
    _check_attrs(back, traj.tether is not None)
    assert np.array_equal(back["r"].values, traj.r_km) and np.array_equal(back["time"].values, traj.t_s)
    for key, val in ds.attrs.items():
        assert np.array_equal(np.asarray(back.attrs[key]), np.asarray(val)), key


def test_trajectory_to_netcdf(traj, tmp_path):
    """Trajectory.to_netcdf itself, read back with the default engine and with ours."""
    p = tmp_path / "run.nc"
    traj.to_netcdf(p)
    for engine in (None, netcdf_engine()):
        with xr.open_dataset(p, engine=engine, decode_times=False) as back:
            assert back.load().identical(traj.to_dataset())


def test_csv_full_precision(traj, tmp_path):
    p = tmp_path / "run.csv"
    traj.to_csv(p)
    data = np.genfromtxt(p, delimiter=",", names=True)
    assert np.array_equal(data["x_km"], traj.r_km[:, 0]) and np.array_equal(data["t_s"], traj.t_s)


def test_engine_choice_is_writable():
    assert netcdf_engine() in _engines()


def test_time_units_cf_since(traj, tmp_path):
    """CF time coordinate: 'seconds since <epoch>'; CF readers (xarray's decoder) get calendar dates."""
    assert traj.to_dataset()["time"].attrs["units"] == "seconds since 2030-01-01 00:00:00"
    p = tmp_path / "t.nc"
    write_dataset(traj.to_dataset(), p)
    with xr.open_dataset(p) as back:
        t = back["time"].values
    assert t[0] == np.datetime64("2030-01-01T00:00:00")
    assert np.allclose((t - t[0]) / np.timedelta64(1, "s"), traj.t_s - traj.t_s[0], atol=1e-6)
