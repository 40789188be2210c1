"""`tetherdyn propagate`: outputs, one-line errors with exit code 2, interrupted runs keep their data."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from tetherdyn.io.trajectory_csv import CSV_COLUMNS, NUMERIC_COLUMNS

BASE = """
[primary]
preset = "moon"
[perturber]
preset = "earth"
[orbit]
a_km = 3476.0
e = 0.1
i_deg = 51.601812
argp_deg = 90.0
[tether]
length_km = 40.0
mass1_kg = 500.0
mass2_kg = 500.0
spin_period_s = 600.0
phi1_deg = 10.0
[propagation]
model = "full"
duration_days = 0.5
output_step_s = 600.0
rtol = 1e-12
"""


def run_cli(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "tetherdyn", *args],
        capture_output=True,
        text=True,
        timeout=300,
        **kw,
    )


@pytest.mark.slow
def test_propagate_writes_netcdf_and_full_precision_csv(tmp_path):
    sc = tmp_path / "s.toml"
    sc.write_text(BASE)
    r = run_cli(
        "propagate", str(sc), "--out", str(tmp_path / "run.nc"), "--csv", str(tmp_path / "run.csv")
    )
    assert r.returncode == 0, r.stderr
    ds = xr.open_dataset(tmp_path / "run.nc", decode_times=False)
    assert ds.sizes["time"] == 73 and ds.attrs["termination"] == "end"
    lines = (tmp_path / "run.csv").read_text().splitlines()
    assert lines[0].split(",") == CSV_COLUMNS
    rows = [ln.split(",") for ln in lines[1:]]
    dates = [r.pop(1) for r in rows]
    table = np.array([[float(x) for x in r] for r in rows])
    # full double precision: the CSV gives back the netCDF values bit for bit
    assert np.array_equal(table[:, 1:4], ds["r"].values)
    assert np.array_equal(table[:, NUMERIC_COLUMNS.index("e")], ds["e"].values)
    assert table[0, NUMERIC_COLUMNS.index("phi1_deg")] == pytest.approx(10.0, abs=1e-9)
    assert np.all(table[:, NUMERIC_COLUMNS.index("tension1_n")] > 0)
    # the date beside the seconds: epoch 2030-01-01 TDB + t_s (600 s steps over half a day)
    assert dates[0] == "2030-01-01T00:00:00.000" and dates[1] == "2030-01-01T00:10:00.000"
    assert dates[-1] == "2030-01-01T12:00:00.000"
    # the console gives dates beside the seconds
    assert (
        "t = 43200.0 s (2030-01-01T12:00:00.000 TDB; t = 0 is 2030-01-01T00:00:00.000 TDB)"
        in r.stdout
    )


BAD = {
    "e >= 1": BASE.replace("e = 0.1", "e = 1.2"),
    "periapsis below surface": BASE.replace("a_km = 3476.0", "a_km = 1800.0"),
    "non-positive mass": BASE.replace("mass1_kg = 500.0", "mass1_kg = 0.0"),
    "negative length": BASE.replace("length_km = 40.0", "length_km = -4.0"),
    "zero spin": BASE.replace("spin_period_s = 600.0", "spin_period_s = 0.0"),
    "unknown preset": BASE.replace('preset = "moon"', 'preset = "pluto"'),
    "unknown perturber": BASE.replace('preset = "earth"', 'preset = "sun"'),
    "malformed TOML": BASE.replace("[orbit]", "[orbit"),
    "unknown key": BASE.replace("a_km = 3476.0", "a_km = 3476.0\nsma = 3"),
    "unknown section": BASE + "\n[thrust]\nf = 1\n",
    "wrong type": BASE.replace("e = 0.1", 'e = "small"'),
    "unknown model": BASE.replace('model = "full"', 'model = "magic"'),
    "missing orbit key": BASE.replace("i_deg = 51.601812\n", ""),
    "slack at start": BASE.replace("spin_period_s = 600.0", "spin_period_s = 600000.0"),
    "tether below the surface": BASE.replace("a_km = 3476.0", "a_km = 1950.0").replace(
        "length_km = 40.0", "length_km = 900.0"
    ),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_gives_one_line_and_exit_2(tmp_path, case):
    sc = tmp_path / "bad.toml"
    sc.write_text(BAD[case])
    r = run_cli("propagate", str(sc), "--out", str(tmp_path / "x.nc"))
    assert r.returncode == 2, (case, r.stdout, r.stderr)
    assert "Traceback" not in r.stderr
    err = r.stderr.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("tetherdyn: error:"), err
    assert not (tmp_path / "x.nc").exists()


def test_missing_file_and_bad_arguments(tmp_path):
    r = run_cli("propagate", str(tmp_path / "nope.toml"))
    assert (
        r.returncode == 2
        and "Traceback" not in r.stderr
        and len(r.stderr.strip().splitlines()) == 1
    )
    r = run_cli("propagate")
    assert r.returncode == 2 and "Traceback" not in r.stderr


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_interrupted_run_keeps_what_it_computed(tmp_path, sig):
    sc = tmp_path / "long.toml"
    sc.write_text(
        BASE.replace("duration_days = 0.5", "duration_days = 2000.0").replace(
            "output_step_s = 600.0", "output_step_s = 3600.0"
        )
    )
    out = tmp_path / "long.nc"
    # the start-up (imports, the compiled model from the disk cache) of the same model, timed on
    # a short run: the signal must come during the integration however loaded the machine is
    short = tmp_path / "short.toml"
    short.write_text(BASE.replace("duration_days = 0.5", "duration_days = 0.01"))
    t0 = time.monotonic()
    subprocess.run(
        [
            sys.executable,
            "-m",
            "tetherdyn",
            "propagate",
            str(short),
            "--out",
            str(tmp_path / "w.nc"),
        ],
        check=True,
        capture_output=True,
    )
    startup_s = time.monotonic() - t0
    p = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tetherdyn",
            "propagate",
            str(sc),
            "--out",
            str(out),
            "--no-progress",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    time.sleep(startup_s + 8.0)
    assert p.poll() is None, "the run should still be going"
    p.send_signal(sig)
    stdout, stderr = p.communicate(timeout=120)
    assert p.returncode == 130, stderr
    assert "Traceback" not in stderr
    ds = xr.open_dataset(out, decode_times=False)
    assert ds.attrs["termination"] == "interrupted"
    t = ds["time"].values
    assert len(t) > 10 and np.all(np.diff(t) > 0) and t[-1] < 2000 * 86400
    assert np.all(np.isfinite(ds["r"].values))
    assert not [f for f in os.listdir(tmp_path) if f.startswith(".tmp-")]


@pytest.mark.slow
def test_full_model_from_mean_elements_has_the_mean_orbit_average(tmp_path):
    """kind = "mean" with the full model: the one-orbit average of the run starts at the given elements."""
    import math

    from tetherdyn.models.averaged.mean_osculating import filter_trajectory
    from tetherdyn.workflows import scenario as scn
    from tetherdyn.workflows.runner import run_scenario

    sc = scn.loads(
        BASE.replace("argp_deg = 90.0", 'argp_deg = 90.0\nkind = "mean"')
        .replace("duration_days = 0.5", "duration_days = 0.6")
        .replace("output_step_s = 600.0", "output_step_s = 60.0")
    )
    tr = run_scenario(sc)
    T = 2 * math.pi * math.sqrt(3476.0**3 / sc.primary.mu_km3_s2)
    f = filter_trajectory(tr, 60.0 * round(T / 60.0))
    osc_e0 = tr.elements()["e"][0]
    assert abs(f["ecc"][0] - 0.1) < 0.1 * abs(
        osc_e0 - 0.1
    )  # the mean start is much closer than the osculating one
    with pytest.raises(Exception, match="needs a \\[tether\\]"):
        run_scenario(
            scn.loads(BASE.split("[tether]")[0] + '[propagation]\nmodel = "full"\n').with_value(
                "orbit.kind", "mean"
            )
        )


def test_outputs_have_the_usual_file_mode(tmp_path):
    import stat

    from tetherdyn.io.atomic import atomic_write

    old = os.umask(0o022)
    try:
        atomic_write(tmp_path / "x.txt", lambda fh: fh.write("x"))
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "x.txt").st_mode) == 0o644


@pytest.mark.slow
def test_python_api_entry_points(tmp_path):
    """The top-level API runs a scenario file and writes every format."""
    import tetherdyn as td

    sc_path = tmp_path / "s.toml"
    sc_path.write_text(BASE.replace("duration_days = 0.5", "duration_days = 0.1"))
    sc = td.load_scenario(sc_path)
    tr = td.run_scenario(sc)
    tr.to_netcdf(tmp_path / "a.nc")
    tr.to_csv(tmp_path / "a.csv")
    tr.to_oem(tmp_path / "a.oem")
    assert (tmp_path / "a.oem").read_text().split("\n")[0].split() == ["CCSDS_OEM_VERS", "=", "2.0"]
    avg = td.make_averaged_propagator(
        "perturber-averaged", sc.system, sc.make_tether(), attitude="fixed"
    )
    out = avg.propagate(
        td.initial_state(sc.system, 3476.0, 0.1, 0.9, 0.0, 1.5708, 0.0, sc.make_tether()),
        td.output_grid(86400.0 * 365, 86400.0 * 30),
    )
    assert out.termination == "end" and len(out) == 14  # 0, 30, ..., 360 days and the end, 365 days
