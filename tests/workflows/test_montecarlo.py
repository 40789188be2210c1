"""tetherdyn montecarlo as a workflow: the file's layout and its drawn inputs (the draws of the
samples' own streams), the nominal run against the scenario runner, resume from parts (fewer or
more samples, a malformed part), impacts and failed samples, the linearised mean start against
the registry's exact conversion, and the same bits from the serial path and local Dask clusters
of one and two workers."""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
import xarray as xr

from tests.support import DISPERSIONS as DISP
from tests.support import design_toml
from tetherdyn.workflows.dispersions import loads_dispersions
from tetherdyn.workflows.montecarlo import (
    SERIES,
    parts_dir_for,
    plan_montecarlo,
    run_montecarlo,
    start_map_check,
)
from tetherdyn.workflows.runner import run_scenario
from tetherdyn.workflows.samples import draw_sample
from tetherdyn.workflows.scenario import loads


def _sc(model="full", days=0.3, step=1800.0, e=0.1, i=51.8, spin=600.0):
    rtol = 1e-12 if model == "full" else 1e-10
    return loads(design_toml(days, step, model, rtol, e, i, spin, "averaging_order = 1\n"))


def _read(path) -> dict:
    with xr.open_dataset(path) as ds:
        return {k: ds[k].values for k in ds.variables} | {"attrs": dict(ds.attrs)}


def test_file_layout_and_drawn_inputs(tmp_path):
    sc = _sc()
    plan = plan_montecarlo(sc, loads_dispersions(DISP), 11, seed=9)
    out = tmp_path / "mc.nc"
    st = run_montecarlo(plan, out, scheduler="serial")
    assert st.n_computed == 11 and st.terminations == {"end": 11}
    with xr.open_dataset(out) as ds:
        assert dict(ds.sizes)["sample"] == 11 and ds.sizes["time"] == len(plan.grid)
        for name in SERIES:
            assert ds[name].dims == ("sample", "time") and "units" in ds[name].attrs
        assert ds["termination"].dims == ("sample",)
        assert ds["initial_state"].dims == ("sample", "component")
        assert list(ds["component"].values) == ["x", "y", "z", "vx", "vy", "vz"]
        assert ds.attrs["seed"] == 9 and ds.attrs["Conventions"] == "CF-1.10"
        assert ds.attrs["model"] == "full" and ds.attrs["source"].startswith("tetherdyn ")
        # the drawn inputs are sample k's own draws
        for k in (0, 7):
            s = draw_sample(plan.dispersions, plan.nominal, plan.scenario, 9, k)
            x = np.concatenate([s.state.r_km, s.state.v_km_s])
            assert np.array_equal(ds["initial_state"].values[k], x)
            assert ds["tether_length_km"].values[k] == s.length_km
            assert ds["spin_period_s"].values[k] == s.spin_period_s
            assert ds["spin_axis"].values[k] == pytest.approx(s.state.h, abs=1e-15)
        assert np.std(ds["tether_length_km"].values) > 0
        # the nominal run is the scenario's own (batch lane against the scalar runner)
        tr = run_scenario(sc)
        assert np.max(np.abs(ds["nominal_a_km"].values - tr.elements()["a"])) < 1e-6
        # orbit means: one orbit of samples (18390 s / 1800 s), NaN where the window runs off
        assert "10 output steps" in ds.attrs["mean_elements"]
        me = ds["nominal_mean_e"].values
        assert np.isnan(me[0]) and np.isfinite(me[len(me) // 2])
        assert abs(me[len(me) // 2] - 0.1) < 2e-3


def test_resume_reuses_parts(tmp_path):
    """A rerun computes nothing; more samples reuse the finished whole chunks (a chunk's key
    does not depend on the number of samples); a malformed part is recomputed; the results are
    the same bits."""
    sc = _sc(days=0.1)
    spec = loads_dispersions(DISP)
    out = tmp_path / "mc.nc"
    plan = plan_montecarlo(sc, spec, 10, seed=1)
    c = plan.chunk  # samples per chunk (2 batches of heyoka's SIMD width)
    n0 = 2 * c
    run_montecarlo(plan_montecarlo(sc, spec, n0, seed=1), out, scheduler="serial")
    first = _read(out)
    st = run_montecarlo(plan_montecarlo(sc, spec, n0, seed=1), out, scheduler="serial")
    assert st.n_computed == 0 and st.n_reused == n0
    parts = parts_dir_for(out)
    chunk = sorted(f for f in os.listdir(parts) if f.startswith("c"))[0]
    assert chunk.startswith(f"c0000000-{c}_")
    with open(os.path.join(parts, chunk), "wb") as fh:
        fh.write(b"not a part")
    logs: list[str] = []
    n1 = n0 + 3
    st = run_montecarlo(
        plan_montecarlo(sc, spec, n1, seed=1), out, scheduler="serial", log=logs.append
    )
    assert any("malformed" in m for m in logs)
    # chunk 0 redone, chunk 1 reused, the 3 new samples computed
    assert st.n_reused == c and st.n_computed == c + 3
    more = _read(out)
    for k in ("a_km", "initial_state", "termination"):
        assert np.array_equal(more[k][:n0], first[k], equal_nan=k != "termination")


def test_impacts_lifetimes_and_failed_samples(tmp_path):
    """Orbits the Earth's tide brings down: lifetime_days of the impacts, NaN after; a sample
    whose drawn tether is refused (a spin period of 12000 +- 3000 s: a slower spin than the tidal
    gradient allows leaves the cable slack at t = 0) is an error, counted."""
    sc = _sc("orbit-averaged", days=400, step=86400.0, e=0.3, i=75.0)
    spec = loads_dispersions("[injection]\nvelocity_sigma_km_s = [0.0, 0.01, 0.0]\n")
    out = tmp_path / "imp.nc"
    st = run_montecarlo(plan_montecarlo(sc, spec, 8, seed=2), out, scheduler="serial")
    with xr.open_dataset(out) as ds:
        life = ds["lifetime_days"].values
        assert st.terminations == {"impact": 8} and np.all((life > 150) & (life < 400))
        for k in range(8):
            n = int(math.floor(life[k])) + 1
            e = ds["e"].values[k]
            assert np.all(np.isfinite(e[:n])) and np.all(np.isnan(e[n:]))
        assert np.nanmin(ds["min_periapsis_altitude_km"].values) < 20.0
    bad = loads_dispersions("[tether]\nspin_period_sigma_s = 3000.0\n")
    sc2 = _sc(days=0.05, spin=12000.0)
    st = run_montecarlo(
        plan_montecarlo(sc2, bad, 16, seed=4), tmp_path / "bad.nc", scheduler="serial"
    )
    assert st.n_errors > 0 and st.n_errors == st.terminations["error"]
    assert all(e.startswith("sample ") and "slack" in e for e in st.errors)


def test_linearised_mean_start_against_the_exact_conversion(tmp_path):
    """The averaged model's mean start of a sample, linearised over +-1 sigma, against the
    registry's own conversion of that sample: within 1e-8 in e and 1e-6 deg in i and omega
    (the worked case's dispersions)."""
    sc = _sc("orbit-averaged", days=30, step=86400.0)
    plan = plan_montecarlo(sc, loads_dispersions(DISP), 4, seed=3)
    st = run_montecarlo(plan, tmp_path / "m.nc", scheduler="serial")
    assert st.terminations == {"end": 4}
    with xr.open_dataset(tmp_path / "m.nc") as ds:
        check = {
            k[len("start_map_check_") :]: v
            for k, v in ds.attrs.items()
            if k.startswith("start_map_check_")
        }
    assert (
        abs(check["de"]) < 1e-8 and abs(check["di_deg"]) < 1e-6 and abs(check["dargp_deg"]) < 1e-6
    )
    assert abs(check["da_km"]) < 1e-4
    from dataclasses import replace

    from tetherdyn.workflows.montecarlo import linear_start_map

    again = start_map_check(replace(plan, start_map=linear_start_map(plan)))
    assert again == pytest.approx(check, rel=0, abs=0)


@pytest.mark.slow  # ~4 s alone, ~30 s in the loaded fast loop (two clusters start)
def test_the_same_bits_on_one_and_two_workers(tmp_path):
    sc = _sc(days=0.2)
    spec = loads_dispersions(DISP)
    runs = {}
    for name, kw in (
        ("serial", {"scheduler": "serial"}),
        ("w1", {"workers": 1}),
        ("w2", {"workers": 2}),
    ):
        out = tmp_path / f"{name}.nc"
        run_montecarlo(plan_montecarlo(sc, spec, 20, seed=12), out, **kw)
        runs[name] = _read(out)
    ref = runs["serial"]
    for name in ("w1", "w2"):
        for k, v in ref.items():
            if k == "attrs":
                continue
            same = np.array_equal(v, runs[name][k], equal_nan=v.dtype.kind == "f")
            assert same, (name, k)


def test_the_elastic_line_is_dispersed_one_sample_at_a_time(tmp_path):
    """The elastic model (no batch form: each sample its own scalar run): the nominal equals
    the scenario runner's run, the drawn length and the injection reach the samples."""
    from dataclasses import replace

    from tetherdyn.workflows.scenario import load

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    sc = load(os.path.join(root, "examples", "elastic_tether.toml"))
    sc = replace(sc, propagation=replace(sc.propagation, duration_days=0.02, output_step_s=600.0))
    spec = loads_dispersions(DISP.replace("length_sigma_km = 0.1", "length_sigma_km = 0.05"))
    plan = plan_montecarlo(sc, spec, 2, seed=3)
    assert plan.model == "elastic"
    out = tmp_path / "el.nc"
    st = run_montecarlo(plan, out, scheduler="serial")
    assert st.terminations == {"end": 2}
    tr = run_scenario(sc)
    with xr.open_dataset(out) as ds:
        assert ds.attrs["model"] == "elastic"
        assert np.max(np.abs(ds["nominal_a_km"].values - tr.elements()["a"])) < 1e-9
        L = ds["tether_length_km"].values
        assert np.all(L != 40.0) and np.all(np.abs(L - 40.0) < 0.5)
        assert not np.array_equal(ds["a_km"].values[0], ds["nominal_a_km"].values)
