"""Monte Carlo against linear covariance: for small injection errors over two orbits, the Monte
Carlo's sample covariance of the CoM state agrees with the covariance carried by the variational
equations within sampling error (a likelihood-ratio test, Anderson 2003 sec. 10.8), and its mean
is the nominal state; with errors 100 times larger they part (the test rejects). Plus the
covariance file's layout, its RTN rotation and bad input."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from tests.statistics import covariance_p_value, mean_p_value, variance_interval
from tests.support import design_toml
from tetherdyn import InputError
from tetherdyn.core.frames import rtn_basis
from tetherdyn.workflows.covariance import linear_covariance, write_covariance
from tetherdyn.workflows.dispersions import loads_dispersions
from tetherdyn.workflows.montecarlo import plan_montecarlo, run_montecarlo
from tetherdyn.workflows.scenario import loads

TWO_ORBITS_DAYS = 0.4375  # 37800 s: two orbits of 18390 s and a little


def _disp(scale: float) -> str:
    return (
        '[injection]\nframe = "rtn"\n'
        f"position_sigma_km = [{0.1 * scale}, {0.1 * scale}, {0.1 * scale}]\n"
        f"velocity_sigma_km_s = [{1e-4 * scale}, {1e-4 * scale}, {1e-4 * scale}]\n"
    )


def _mc_final(tmp_path, scale: float, n: int):
    sc = loads(design_toml(TWO_ORBITS_DAYS))
    plan = plan_montecarlo(sc, loads_dispersions(_disp(scale)), n, seed=5)
    out = tmp_path / f"mc{scale:g}.nc"
    run_montecarlo(plan, out, scheduler="serial")
    with xr.open_dataset(out) as ds:
        return ds["final_state"].values, ds


@pytest.mark.slow
def test_monte_carlo_matches_linear_covariance_for_small_errors(tmp_path):
    """10 cm and 0.1 mm/s per RTN axis over two orbits: the Monte Carlo's covariance and mean of
    the final CoM state pass the likelihood-ratio and mean tests against the linear covariance
    (p > 1e-3). At 100 m and 0.1 m/s they part: the samples spread on the curved orbit arc, so
    the full covariance test rejects (p < 1e-6) while the along-track sigma alone still agrees
    within its sampling interval (docs/montecarlo.md, the table of where they part)."""
    sc = loads(design_toml(TWO_ORBITS_DAYS))
    cov = linear_covariance(sc, loads_dispersions(_disp(0.001)))
    P, x_nom = cov["covariance_inertial"].values[-1], cov["state"].values[-1]
    x, _ = _mc_final(tmp_path, 0.001, 600)
    assert np.all(np.isfinite(x))
    assert covariance_p_value(x, P) > 1e-3
    assert mean_p_value(x, x_nom, P) > 1e-3
    # the along-track spread has grown ~10x over two orbits: not a trivial comparison
    assert cov["sigma_rtn"].values[-1][1] > 5 * cov["sigma_rtn"].values[0][1]
    cov1 = linear_covariance(sc, loads_dispersions(_disp(1.0)))
    P1, x1_nom = cov1["covariance_inertial"].values[-1], cov1["state"].values[-1]
    x1, _ = _mc_final(tmp_path, 1.0, 600)
    assert covariance_p_value(x1, P1) < 1e-6
    T = rtn_basis(x1_nom[:3], x1_nom[3:])[:, 1]
    lo, hi = variance_interval(len(x1), float(T @ P1[:3, :3] @ T))
    assert lo < np.var((x1[:, :3] - x1_nom[:3]) @ T, ddof=1) < hi


def test_covariance_file_layout_and_rtn(tmp_path):
    sc = loads(design_toml(0.1))
    ds = linear_covariance(sc, loads_dispersions(_disp(1.0)))
    assert ds["covariance_inertial"].dims == ("time", "row", "col")
    P0_rtn = ds["covariance_rtn"].values[0]
    assert np.allclose(np.diag(P0_rtn), [0.01] * 3 + [1e-8] * 3, rtol=1e-12, atol=0)
    # RTN of every time: C^T P C with C the nominal state's axes
    k = -1
    C = rtn_basis(ds["state"].values[k, :3], ds["state"].values[k, 3:])
    P = ds["covariance_inertial"].values[k]
    assert np.allclose(ds["covariance_rtn"].values[k][:3, :3], C.T @ P[:3, :3] @ C, rtol=1e-12)
    write_covariance(ds, tmp_path / "c.nc")
    with xr.open_dataset(tmp_path / "c.nc") as back:
        assert np.array_equal(back["covariance_rtn"].values, ds["covariance_rtn"].values)
        assert back.attrs["injection_frame"] == "rtn"


def test_covariance_bad_input():
    with pytest.raises(InputError, match="flies the full model"):
        linear_covariance(
            loads(design_toml(0.1).replace('"full"', '"orbit-averaged"')),
            loads_dispersions(_disp(1.0)),
        )
    with pytest.raises(InputError, match="needs an injection covariance"):
        linear_covariance(
            loads(design_toml(0.1)), loads_dispersions("[tether]\nlength_sigma_km = 0.1\n")
        )
