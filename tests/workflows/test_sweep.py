"""Sweeps: serial = process pool = Dask; kill + resume = uninterrupted without recomputation; bad input."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from tetherdyn import InputError
from tetherdyn.workflows.sweep import load_sweep, loads_sweep, parts_dir_for, run_sweep

POINT_MASS = """
[scenario.orbit]
a_km = 3476.0
e = 0.05
i_deg = 50.0
argp_deg = 90.0
[scenario.propagation]
duration_days = {days}
output_step_s = 3600.0
rtol = {rtol}
"""

SMALL = (
    POINT_MASS.format(days=3.0, rtol=1e-10)
    + """
[grid]
"orbit.i_deg" = [40, 60]
"orbit.e" = {start = 0.02, stop = 0.1, num = 3}
"""
)

TETHER = """
[scenario.orbit]
a_km = 3476.0
e = 0.1
i_deg = 50.0
[scenario.tether]
length_km = 20.0
[scenario.propagation]
duration_days = 0.3
output_step_s = 600.0
rtol = 1e-10
[grid]
"tether.length_km" = [5.0, 30.0]
"tether.phi1_deg" = [0.0, 20.0]
[outputs]
quantities = ["a_km", "phi1_deg", "phi2_deg", "spin_rate_rad_s"]
stats = ["final", "max"]
"""

#: slow enough points (~0.3 s each) that a kill lands half-way
SLOW = (
    POINT_MASS.format(days=1000.0, rtol=1e-13)
    + """
[grid]
"orbit.i_deg" = [30, 40, 50, 60]
"orbit.e" = [0.03, 0.06]
"""
)
N_SLOW = 8


def _write(tmp_path: Path, text: str, name: str = "sweep.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def _strip(ds: xr.Dataset) -> xr.Dataset:
    """Everything but the wall-clock times, which differ from run to run, and the provenance
    attributes that only the written file carries (checked in tests/io/test_netcdf.py)."""
    from tetherdyn.core.provenance import netcdf_attributes

    out = ds.drop_vars("wall_s").load()
    out.attrs = {k: v for k, v in out.attrs.items() if k not in netcdf_attributes()}
    return out


def _open(path) -> xr.Dataset:
    from tetherdyn.io.netcdf import netcdf_engine

    with xr.open_dataset(path, engine=netcdf_engine()) as ds:
        return ds.load()


def _cli(args, **kw) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "tetherdyn", "sweep", *map(str, args), "--no-progress"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        **kw,
    )


def _parts(out) -> list[str]:
    d = parts_dir_for(out)
    return (
        sorted(n for n in os.listdir(d) if n.startswith("p") and n.endswith(".json"))
        if os.path.isdir(d)
        else []
    )


def _wait_for_parts(out, n: int, proc: subprocess.Popen, timeout: float = 60.0) -> None:
    t0 = time.time()
    while len(_parts(out)) < n:
        if proc.poll() is not None:
            pytest.fail(f"the sweep ended before {n} parts existed: {proc.communicate()}")
        if time.time() - t0 > timeout:
            pytest.fail("no parts appeared")
        time.sleep(0.01)


@pytest.fixture(scope="module")
def slow_reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("slowref")
    spec = load_sweep(_write(d, SLOW))
    ds, st = run_sweep(spec, d / "ref.nc", workers=1)
    assert st.n_computed == N_SLOW
    return _strip(ds)


# ----------------------------------------------------------------------------- (a) pool = serial


@pytest.mark.slow
def test_pool_equals_serial_and_layout(tmp_path):
    spec = load_sweep(_write(tmp_path, SMALL))
    ds1, st1 = run_sweep(spec, tmp_path / "serial.nc", workers=1)
    ds2, st2 = run_sweep(spec, tmp_path / "pool.nc", workers=2)
    assert (st1.executor, st2.executor) == ("serial", "process pool (2 workers)")
    assert st1.n_computed == st2.n_computed == 6
    xr.testing.assert_identical(_strip(ds1), _strip(ds2))
    back = _open(tmp_path / "pool.nc")
    xr.testing.assert_identical(_strip(back), _strip(ds2))
    # layout: dims = grid parameters in file order, CF-style attributes everywhere
    assert back["a_km_mean"].dims == ("orbit_i_deg", "orbit_e")
    assert np.array_equal(back["orbit_e"].values, np.linspace(0.02, 0.1, 3))
    assert back["orbit_i_deg"].attrs == {
        "long_name": "scenario parameter orbit.i_deg",
        "parameter_path": "orbit.i_deg",
        "units": "degree",
    }
    assert (
        back.attrs["Conventions"].startswith("CF-")
        and back.attrs["grid_parameters"] == "orbit.i_deg orbit.e"
    )
    for name, v in back.data_vars.items():
        assert v.attrs.get("long_name"), name
        if name != "termination":
            assert "units" in v.attrs, name
    assert set(back["termination"].values.ravel()) == {"end"}
    assert np.all(np.isnan(back["lifetime_days"])) and np.allclose(back["t_end_days"], 3.0)
    assert np.allclose(back["i_deg_final"], back["orbit_i_deg"].values[:, None], atol=0.5)
    assert np.allclose(back["e_mean"], back["orbit_e"].values[None, :], atol=0.01)
    assert np.all(np.isnan(back["phi1_deg_max"]))  # point mass: no attitude


def test_tether_sweep_outputs_and_regrid_reuse(tmp_path):
    f = _write(tmp_path, TETHER)
    out = tmp_path / "t.nc"
    ds, st = run_sweep(load_sweep(f), out, workers=1)
    assert sorted(ds.data_vars) == sorted(
        [
            f"{q}_{s}"
            for q in ("a_km", "phi1_deg", "phi2_deg", "spin_rate_rad_s")
            for s in ("final", "max")
        ]
        + ["termination", "lifetime_days", "t_end_days", "nsteps", "wall_s"]
    )
    assert np.allclose(ds["phi1_deg_final"].sel(tether_phi1_deg=20.0), 20.0, atol=5.0)
    assert np.allclose(ds["spin_rate_rad_s_max"], 2 * np.pi / 600.0, rtol=1e-3)
    # a grid grown by one value reuses the finished points
    f.write_text(TETHER.replace("[5.0, 30.0]", "[5.0, 30.0, 40.0]"))
    ds2, st2 = run_sweep(load_sweep(f), out, workers=1)
    assert (st2.n_reused, st2.n_computed) == (4, 2)
    xr.testing.assert_equal(
        _strip(ds2).sel(tether_length_km=[5.0, 30.0]), _strip(ds)
    )  # attrs: n_points differs


def test_base_file_relative_and_bad_parts_ignored(tmp_path):
    sub = tmp_path / "cases"
    sub.mkdir()
    (sub / "base.toml").write_text(POINT_MASS.format(days=1.0, rtol=1e-10).replace("scenario.", ""))
    f = _write(sub, 'base = "base.toml"\n[grid]\n"orbit.i_deg" = [45.0, 55.0]\n')
    spec = load_sweep(f)
    assert spec.base["orbit"]["a_km"] == 3476.0
    out = tmp_path / "r.nc"
    os.makedirs(parts_dir_for(out))
    Path(parts_dir_for(out), "p0_garbage.json").write_text("{not json")
    Path(parts_dir_for(out), ".tmp-123.json").write_text("half")
    ds, st = run_sweep(spec, out, workers=1)
    assert st.n_computed == 2 and len(_parts(out)) == 3


# ----------------------------------------------------------------------------- (b) kill and resume


@pytest.mark.slow
def test_killed_sweep_resumes_without_recomputing(tmp_path, slow_reference):
    f = _write(tmp_path, SLOW)
    out = tmp_path / "killed.nc"
    proc = _cli([f, "--out", out, "--workers", "1"])
    _wait_for_parts(out, 2, proc)
    os.killpg(proc.pid, signal.SIGKILL)  # no chance to clean up
    proc.communicate()
    before = {
        n: (
            Path(parts_dir_for(out), n).read_bytes(),
            os.stat(Path(parts_dir_for(out), n)).st_mtime_ns,
        )
        for n in _parts(out)
    }
    assert 2 <= len(before) < N_SLOW, len(before)
    assert not out.exists()
    for n in before:  # every part is complete JSON (atomic writes)
        json.loads(before[n][0])
    proc = _cli([f, "--out", out, "--workers", "1"])
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr
    m = re.search(r"(\d+) reused, (\d+) computed", stdout)
    assert m, stdout
    assert (int(m.group(1)), int(m.group(2))) == (len(before), N_SLOW - len(before))
    for n, (data, mtime) in before.items():  # finished parts were neither rewritten nor lost
        p = Path(parts_dir_for(out), n)
        assert p.read_bytes() == data and os.stat(p).st_mtime_ns == mtime
    assert len(_parts(out)) == N_SLOW
    xr.testing.assert_identical(_strip(_open(out)), slow_reference)


@pytest.mark.slow
def test_sigterm_stops_pool_cleanly_then_resume(tmp_path, slow_reference):
    f = _write(tmp_path, SLOW)
    out = tmp_path / "term.nc"
    proc = _cli([f, "--out", out, "--workers", "2"])
    _wait_for_parts(out, 1, proc)
    os.kill(proc.pid, signal.SIGTERM)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr
    t0 = time.time()  # the pool's workers are gone too
    while True:
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        assert time.time() - t0 < 15, "worker processes outlived the sweep"
        time.sleep(0.1)
    n_done = len(_parts(out))
    assert 1 <= n_done < N_SLOW
    ds, st = run_sweep(load_sweep(f), out, workers=1)
    assert (st.n_reused, st.n_computed) == (n_done, N_SLOW - n_done)
    xr.testing.assert_identical(_strip(ds), slow_reference)


# ----------------------------------------------------------------------------- (c) Dask


@pytest.mark.slow
def test_dask_scheduler_matches_serial(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    spec = load_sweep(_write(tmp_path, SMALL))
    ref, _ = run_sweep(spec, tmp_path / "serial.nc", workers=1)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cl:
        from tetherdyn.cli import main

        assert (
            main(
                [
                    "sweep",
                    str(tmp_path / "sweep.toml"),
                    "--out",
                    str(tmp_path / "dask.nc"),
                    "--scheduler",
                    cl.scheduler_address,
                    "--no-progress",
                ]
            )
            == 0
        )
    xr.testing.assert_identical(_strip(_open(tmp_path / "dask.nc")), _strip(ref))


# ----------------------------------------------------------------------------- (d) bad input

BAD = {
    "toml": "[grid\n",
    "no-grid": POINT_MASS.format(days=1, rtol=1e-10),
    "empty-grid": POINT_MASS.format(days=1, rtol=1e-10) + "[grid]\n",
    "no-dot": POINT_MASS.format(days=1, rtol=1e-10) + '[grid]\n"i_deg" = [1.0]\n',
    "unknown-key": POINT_MASS.format(days=1, rtol=1e-10) + '[grid]\n"orbit.inc" = [1.0]\n',
    "bad-value": POINT_MASS.format(days=1, rtol=1e-10) + '[grid]\n"orbit.e" = [0.5, 1.5]\n',
    "mixed": POINT_MASS.format(days=1, rtol=1e-10) + '[grid]\n"orbit.e" = [0.1, "x"]\n',
    "range-keys": POINT_MASS.format(days=1, rtol=1e-10)
    + '[grid]\n"orbit.e" = {start = 0, stop = 0.1}\n',
    "range-num": POINT_MASS.format(days=1, rtol=1e-10)
    + '[grid]\n"orbit.e" = {start = 0, stop = 0.1, num = 0}\n',
    "repeated": POINT_MASS.format(days=1, rtol=1e-10) + '[grid]\n"orbit.e" = [0.1, 0.1]\n',
    "no-tether": POINT_MASS.format(days=1, rtol=1e-10) + '[grid]\n"tether.length_km" = [1.0]\n',
    "no-base": '[grid]\n"orbit.e" = [0.1]\n',
    "two-bases": 'base = "x.toml"\n'
    + POINT_MASS.format(days=1, rtol=1e-10)
    + '[grid]\n"orbit.e" = [0.1]\n',
    "missing-base": 'base = "nowhere.toml"\n[grid]\n"orbit.e" = [0.1]\n',
    "top-key": "grids = 1\n"
    + POINT_MASS.format(days=1, rtol=1e-10)
    + '[grid]\n"orbit.e" = [0.1]\n',
    "outputs": POINT_MASS.format(days=1, rtol=1e-10)
    + '[grid]\n"orbit.e" = [0.1]\n[outputs]\nquantities = ["q"]\n',
    "tether-too-long": TETHER.replace("[5.0, 30.0]", "[5.0, 3000.0]"),
    "base-invalid": POINT_MASS.format(days=-1, rtol=1e-10) + '[grid]\n"orbit.e" = [0.1]\n',
}


@pytest.mark.parametrize("case", list(BAD))
def test_malformed_sweep_one_line_exit_2(case, tmp_path, capsys):
    from tetherdyn.cli import main

    f = _write(tmp_path, BAD[case])
    assert main(["sweep", str(f), "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("tetherdyn: error:") and err.count("\n") == 1, err
    assert not os.path.exists(parts_dir_for(tmp_path / "sweep.nc"))


@pytest.mark.parametrize(
    "args",
    [
        ["--workers", "0"],
        ["--out", "/dev/null/dir/x.nc"],
        ["--workers", "x"],
        ["--out", "."],
        ["--out", "x.png"],
    ],
)
def test_bad_arguments_exit_2(args, tmp_path, capsys):
    from tetherdyn.cli import main

    f = _write(tmp_path, SMALL)
    assert main(["sweep", str(f), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("tetherdyn: error:") and err.count("\n") == 1, err


def test_missing_file_and_library_error(tmp_path, capsys):
    from tetherdyn.cli import main

    assert main(["sweep", str(tmp_path / "none.toml")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    with pytest.raises(InputError):
        loads_sweep(BAD["no-dot"])


class _noop:
    def __enter__(self):
        return self

    def __exit__(self, *a):
        return False


def test_example_sweep_is_valid():
    from tetherdyn.workflows.sweep import expand

    spec = load_sweep(Path(__file__).parents[2] / "examples" / "sweep_inclination_length.toml")
    assert spec.shape == (7, 5) and spec.dims == ("orbit_i_deg", "tether_length_km")
    pts = expand(spec)
    assert len(pts) == 35 and len({p.key for p in pts}) == 35


@pytest.mark.parametrize(
    "termination,kept",
    [("end", True), ("impact", True), ("slack", True), ("escape", True), ("error", True)]
    + [("interrupted", False), ("event", False), ("crashed", False)],
)
def test_a_part_keeps_a_termination_of_the_one_table(termination, kept):
    # what a point may record: the run terminations of models.terminations (but "interrupted",
    # never written: the point is recomputed) and "error"; anything else marks the part malformed
    from tetherdyn.workflows.sweep import PART_FORMAT, _part_problem, expand

    p = expand(loads_sweep(SMALL))[0]
    rec = {
        "format": PART_FORMAT,
        "key": p.key,
        "index": list(p.index),
        "values": p.values,
        "result": {"termination": termination},
    }
    assert (_part_problem(rec, p, ["termination"]) is None) == kept


def test_an_interrupted_sweep_says_what_it_kept(tmp_path, capsys, monkeypatch):
    """The count of finished points kept, or that none had finished (it said they were kept)."""
    from tetherdyn.cli import main
    from tetherdyn.workflows import sweep

    f = _write(tmp_path, SLOW)
    out = tmp_path / "w.nc"

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(sweep, "run_sweep", interrupted)
    assert main(["sweep", str(f), "--out", str(out), "--no-progress"]) == 130
    err = capsys.readouterr().err.splitlines()[0]
    assert err == "tetherdyn: sweep interrupted before any point finished (nothing to resume)"
    parts = Path(parts_dir_for(out))
    parts.mkdir()
    for k in range(2):
        (parts / f"p{k}_x.json").write_text("{}")
    assert main(["sweep", str(f), "--out", str(out), "--no-progress"]) == 130
    err = capsys.readouterr().err
    assert err.startswith("tetherdyn: sweep interrupted; 2 finished point(s) kept in "), err
