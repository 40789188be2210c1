"""Statistics of a Monte Carlo file against closed forms, on a synthetic file: samples whose
orbit-mean e and omega are the design plus an offset c_k plus a sinusoid of the perturber
window's period (which a window of whole periods of uniform samples averages to zero
exactly), so max |<e> - e_design| = |c_k|, the frozen share is the share of |c_k| within the
tolerance, and the percentiles of evenly spaced offsets are known; a node moving at a known
rate gives the validity ratio; an impact ends a sample (NaN after) and unfreezes it."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from tests.support import design_toml
from tetherdyn.frozen.refine.flyable import FROZEN_ARGP_TOL_DEG, FROZEN_E_TOL
from tetherdyn.workflows.montecarlo_stats import perturber_means, summarise_montecarlo
from tetherdyn.workflows.scenario import dumps, loads

N = 101  # offsets -1e-3 .. 1e-3 in steps of 2e-5


def _dataset():
    sc = loads(design_toml(300, 86400.0, "orbit-averaged"))
    n_p = sc.system.perturber.mean_motion_rad_s
    t = 86400.0 * np.arange(301)
    K = round(2 * math.pi / n_p / 86400.0)
    c = np.linspace(-1e-3, 1e-3, N)
    wave = np.sin(2 * math.pi * np.arange(t.size) / K)
    e = 0.1 + c[:, None] + 2e-3 * wave[None, :]
    w = 90.0 + 300.0 * c[:, None] + 1.0 * wave[None, :]  # omega offset 300 c_k deg
    rate = 1e-8 * (1 + np.arange(N) / N)  # node rates (rad/s)
    raan = np.degrees(rate[:, None] * t[None, :]) % 360.0
    term = np.array(["end"] * N, dtype=object)
    life = np.full(N, np.nan)
    term[N // 2] = "impact"  # the sample with c = 0 impacts at day 150
    life[N // 2] = 150.0
    for a in (e, w, raan):
        a[N // 2, 151:] = np.nan
    series = {"mean_e": e, "mean_argp_deg": w, "mean_i_deg": 51.8 + 0 * e}
    series["mean_periapsis_altitude_km"] = 3476.0 * (1 - e) - 1738.0
    series |= {"e": e, "argp_deg": w, "raan_deg": raan, "i_deg": 51.8 + 0 * e}
    data = {k: (("sample", "time"), v) for k, v in series.items()}
    data |= {f"nominal_{k}": (("time",), v[N // 2 + 1]) for k, v in series.items()}
    data |= {
        "termination": (("sample",), term.astype(str)),
        "lifetime_days": (("sample",), life),
    }
    ds = xr.Dataset(data, coords={"time": t, "sample": np.arange(N)})
    ds.attrs.update(seed=1, model="orbit-averaged", scenario_toml=dumps(sc))
    return ds, c, K, rate, n_p


def test_perturber_means_remove_whole_periods_and_keep_nan_windows_out():
    K = 27
    x = 0.3 + np.sin(2 * np.pi * np.arange(200) / K)
    m = perturber_means(x, K)
    ok = np.isfinite(m)
    assert ok.sum() == 200 - K + 1 and np.max(np.abs(m[ok] - 0.3)) < 1e-13
    x[100] = np.nan
    m = perturber_means(x, K)
    assert np.all(np.isnan(m[100 - K // 2 : 100 + K - K // 2])) and np.isfinite(m[60])


def test_summary_against_closed_forms():
    ds, c, K, rate, n_p = _dataset()
    s = summarise_montecarlo(ds, e_design=0.1, argp_design_deg=90.0)
    assert s.perturber_window == K == 27
    alive = np.arange(N) != N // 2
    assert np.allclose(s.max_de[alive], np.abs(c[alive]), atol=1e-12, rtol=0)
    assert np.allclose(s.max_dargp_deg[alive], 300 * np.abs(c[alive]), atol=1e-9, rtol=0)
    want = alive & (np.abs(c) < FROZEN_E_TOL) & (300 * np.abs(c) < FROZEN_ARGP_TOL_DEG)
    assert np.array_equal(s.frozen, want) and not s.frozen[N // 2]  # the impact is not frozen
    assert s.frozen_share == pytest.approx(want.mean())
    # bands: at day 100 every sample runs; evenly spaced offsets: the 5/50/95 % points
    j = 100
    wave = 2e-3 * np.sin(2 * math.pi * j / K)
    lo, mid, hi = s.bands["e"][:, j]
    assert (lo, mid, hi) == pytest.approx((0.1 + wave - 9e-4, 0.1 + wave, 0.1 + wave + 9e-4))
    # after the impact the percentiles are over the 100 survivors
    assert s.bands["e"][1, 200] == pytest.approx(0.1 + 2e-3 * math.sin(2 * math.pi * 200 / K))
    assert np.allclose(s.validity_ratio[alive], rate[alive] / n_p, rtol=1e-9)
    assert s.banded_from["e"] == "mean_e" and np.isnan(s.lifetime_days[0])


def test_default_design_is_the_nominal_mean():
    ds, c, *_ = _dataset()
    s = summarise_montecarlo(ds)  # the nominal is sample N // 2 + 1 (c = 2e-5)
    assert s.e_design == pytest.approx(0.1 + c[N // 2 + 1], abs=1e-12)
    assert s.argp_design_deg == pytest.approx(90.0 + 300 * c[N // 2 + 1], abs=1e-9)


def test_not_a_montecarlo_file():
    from tetherdyn import InputError

    with pytest.raises(InputError, match="not a tetherdyn montecarlo file"):
        summarise_montecarlo(xr.Dataset({"a": (("time",), np.zeros(3))}))
