"""netCDF output of a Trajectory: CF-style attributes present and values round-trip exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from tetherdyn import FullPropagator, Tether, initial_state, output_grid, system_preset
from tetherdyn.io.netcdf import netcdf_engine, write_dataset

#: units we expect on the Trajectory variables (UDUNITS spelling)
EXPECTED_UNITS = {
    "r": "km",
    "v": "km s-1",
    "a": "km",
    "e": "1",
    "i": "rad",
    "raan": "rad",
    "argp": "rad",
    "mean_anomaly": "rad",
    "phi1": "rad",
    "phi2": "rad",
    "phi3": "rad",
    "spin_rate": "rad s-1",
    "tension1": "N",
    "tension2": "N",
    "energy": "km2 s-2",
    "angular_momentum": "km2 s-1",
    "h": "1",
    "u": "1",
    "w": "s-1",
    "length_km": "km",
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
    assert (
        ds["time"].attrs["units"].startswith("seconds since ")
        and ds["time"].attrs["standard_name"] == "time"
    )
    for name, var in ds.data_vars.items():
        assert var.attrs.get("long_name"), f"{name} has no long_name"
        assert var.attrs.get("units") == EXPECTED_UNITS[name], (
            f"{name}: units {var.attrs.get('units')!r}"
        )
    assert ("u" in ds) == tether and ("h" in ds) == tether
    assert ("tether_length_km" in ds.attrs) == tether


def _without_provenance(back):
    """The file's dataset less the versions the writer adds, after checking they are there."""
    from tetherdyn.core.provenance import netcdf_attributes

    stamp = netcdf_attributes()
    assert {k: back.attrs[k] for k in stamp} == stamp
    back.attrs = {k: v for k, v in back.attrs.items() if k not in stamp}
    return back


@pytest.mark.parametrize("engine", _engines())
def test_dataset_roundtrip_exact(traj, tmp_path, engine):
    ds = traj.to_dataset()
    _check_attrs(ds, traj.tether is not None)
    p = tmp_path / f"run-{engine}.nc"
    write_dataset(ds, p, engine=engine)
    with xr.open_dataset(p, engine=engine, decode_times=False) as back:
        back.load()
    back = _without_provenance(back)
    assert back.identical(ds)  # values (NaNs included), dims, coords and variable attributes
    _check_attrs(back, traj.tether is not None)
    assert np.array_equal(back["r"].values, traj.r_km) and np.array_equal(
        back["time"].values, traj.t_s
    )
    for key, val in ds.attrs.items():
        assert np.array_equal(np.asarray(back.attrs[key]), np.asarray(val)), key


def test_trajectory_to_netcdf(traj, tmp_path):
    """Trajectory.to_netcdf itself, read back with the default engine and with ours."""
    p = tmp_path / "run.nc"
    traj.to_netcdf(p)
    for engine in (None, netcdf_engine()):
        with xr.open_dataset(p, engine=engine, decode_times=False) as back:
            assert _without_provenance(back.load()).identical(traj.to_dataset())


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


#: variables that are angles (radians in netCDF; degrees in TOML and CSV)
ANGLES = {"i", "raan", "argp", "mean_anomaly", "phi1", "phi2", "phi3"}


def test_cf_complete(traj):
    """CF-1.10: units that UDUNITS parses (cf-units, independent of us) with the right dimension,
    angles stated as radians per variable, the frame, time scale and ISO TDB epoch as globals."""
    cf_units = pytest.importorskip("cf_units")
    ds = traj.to_dataset()
    assert ds.attrs["Conventions"] == "CF-1.10"
    assert ds.attrs["time_scale"] == "TDB" and ds.attrs["epoch_tdb"] == "2030-01-01T00:00:00"
    assert ds.attrs["time_coverage_start"] == "2030-01-01T00:00:00.000"
    assert ds.attrs["time_coverage_end"] == "2030-01-01T02:24:00.000"  # 0.1 day
    assert (
        ds.attrs["frame"].startswith("MOON_MEAN_EQUATOR_INERTIAL")
        and "r_icrf" in ds.attrs["frame_to_icrf"]
    )
    R = ds.attrs["frame_rotation_to_icrf"].reshape(3, 3)
    assert np.allclose(
        R[:, 2],
        [
            np.cos(np.radians(66.5392)) * np.cos(np.radians(269.9949)),
            np.cos(np.radians(66.5392)) * np.sin(np.radians(269.9949)),
            np.sin(np.radians(66.5392)),
        ],
        atol=1e-15,
    )  # z axis = the IAU pole
    for key in ("institution", "history", "references", "source"):
        assert ds.attrs[key]
    si = {
        "km": "m",
        "km s-1": "m s-1",
        "km2 s-2": "m2 s-2",
        "km2 s-1": "m2 s-1",
        "N": "kg m s-2",
        "rad": "degree",
        "rad s-1": "degree s-1",
        "s-1": "Hz",
        "1": "1",
    }
    for name, var in ds.data_vars.items():
        u = cf_units.Unit(var.attrs["units"])
        assert u.is_convertible(cf_units.Unit(si[var.attrs["units"]])), name
        if name in ANGLES:
            assert var.attrs["units"] == "rad" and "radians" in var.attrs["comment"], name
            assert "degrees" in var.attrs["comment"]  # says where degrees are used instead
    t = ds["time"]
    assert t.attrs["standard_name"] == "time" and "TDB" in t.attrs["long_name"]
    assert cf_units.Unit(t.attrs["units"], calendar=t.attrs["calendar"]).is_time_reference()
    assert ("tether_cable_nodes" in ds.attrs) is False  # massless cable: no quadrature nodes
    assert not any(k == "stats_n_cable" for k in ds.attrs)  # physics settings are not statistics


def test_typed_cable_nodes():
    """n_cable is a typed field of the result, written as an attribute when the cable has mass."""
    sys_ = system_preset("moon")
    T = Tether.from_period(20.0, 600.0, cable_mass_kg=50.0)
    s0 = initial_state(sys_, 3476.0, 0.1, math.radians(50.0), 0.3, 1.0, 0.2, tether=T)
    tr = FullPropagator(sys_, T, rtol=1e-10).propagate(s0, output_grid(600.0, 600.0))
    assert isinstance(tr.n_cable, int) and tr.n_cable > 2 and "n_cable" not in tr.stats
    assert tr.to_dataset().attrs["tether_cable_nodes"] == tr.n_cable


def test_repr_and_summary(traj):
    text = repr(traj)
    assert len(text) < 250 and "\n" not in text and "array" not in text
    assert (
        "2030-01-01T00:00:00 .. 2030-01-01T02:24:00 TDB" in text and f"{len(traj)} samples" in text
    )
    s = traj.summary()
    assert "termination: end" in s and "2030-01-01T02:24:00.000 TDB" in s
    el = traj.elements()
    i_deg = np.degrees(el["i"])
    row = next(ln for ln in s.splitlines() if ln.strip().startswith("i "))
    assert f"{i_deg.min():12.6f}".strip() in row and f"{i_deg.max():12.6f}".strip() in row
    a_row = next(ln for ln in s.splitlines() if ln.strip().startswith("a "))
    assert f"{el['a'].max():12.6f}".strip() in a_row and a_row.rstrip().endswith("km")
