"""Study: where the Monte Carlo and the linear covariance part as the injection errors grow.

The nominal design's orbit (a = 2R, e = 0.1, omega = 90 deg, J2 + the Earth, the 40 km tether
with its plane held), injection errors of (0.1 km, 1e-4 km/s) per RTN axis times a scale, flown
over one and two orbits: for each scale, the likelihood-ratio p-value of the Monte Carlo's
sample covariance of the final CoM state against the linear covariance
(tests/statistics.py), the largest eigenvalue of the sample covariance whitened by the linear
one (1 when they agree; the excess is the variance the linear covariance misses, along the
curved arc the samples spread on), and the ratio of the along-track sigmas.
Run: python benchmarks/mc_vs_linear_covariance.py [--samples N] (default 600; ~10 s a row on
one core).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from tests.statistics import covariance_p_value  # noqa: E402

from tetherdyn.core.frames import rtn_basis  # noqa: E402
from tetherdyn.workflows.covariance import linear_covariance  # noqa: E402
from tetherdyn.workflows.dispersions import loads_dispersions  # noqa: E402
from tetherdyn.workflows.montecarlo import plan_montecarlo, run_montecarlo  # noqa: E402
from tetherdyn.workflows.scenario import loads  # noqa: E402

SC = """
[primary]
preset = "moon"
zonal = [2.032366e-4]
[perturber]
preset = "earth"
[orbit]
a_km = 3476.0
e = 0.1
i_deg = 51.8
argp_deg = 90.0
[tether]
length_km = 40.0
spin_period_s = 600.0
[propagation]
model = "full"
attitude = "held"
duration_days = {days}
output_step_s = {step}
"""
ORBIT_S = 18390.0


def disp(scale: float) -> str:
    p, v = 0.1 * scale, 1e-4 * scale
    return f'[injection]\nframe = "rtn"\nposition_sigma_km = [{p}, {p}, {p}]\nvelocity_sigma_km_s = [{v}, {v}, {v}]\n'


def row(orbits: int, scale: float, n: int, tmp: str) -> tuple:
    days = orbits * ORBIT_S / 86400.0
    sc = loads(SC.format(days=days, step=orbits * ORBIT_S / 8))
    spec = loads_dispersions(disp(scale))
    cov = linear_covariance(sc, spec)
    P, xn = cov["covariance_inertial"].values[-1], cov["state"].values[-1]
    out = os.path.join(tmp, f"mc_{orbits}_{scale:g}.nc")
    run_montecarlo(plan_montecarlo(sc, spec, n, seed=5), out, scheduler="serial")
    import xarray as xr

    with xr.open_dataset(out) as ds:
        x = ds["final_state"].values
    x = x[np.all(np.isfinite(x), axis=1)]
    L = np.linalg.cholesky(P)
    W = np.linalg.solve(L, np.linalg.solve(L, np.cov(x, rowvar=False)).T)
    excess = float(np.max(np.linalg.eigvalsh(0.5 * (W + W.T))))
    bias = float(np.linalg.norm(np.linalg.solve(L, x.mean(axis=0) - xn)))  # in sigmas
    C = rtn_basis(xn[:3], xn[3:])
    t_mc = float(np.std((x[:, :3] - xn[:3]) @ C[:, 1], ddof=1))
    t_lin = float(np.sqrt(C[:, 1] @ P[:3, :3] @ C[:, 1]))
    return orbits, scale, covariance_p_value(x, P), excess, bias, t_mc / t_lin, t_lin


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=600)
    args = ap.parse_args()
    print(
        "| orbits | scale | sigma_r0 [km] | sigma_v0 [km/s] | p-value | max whitened eig | "
        "mean offset [sigmas] | T-sigma MC / lin | T-sigma lin [km] |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for orbits in (1, 2):
            for scale in (0.001, 0.01, 0.1, 1.0, 10.0, 100.0):
                o, s, p, e, b, r, t = row(orbits, scale, args.samples, tmp)
                print(
                    f"| {o} | {s:g} | {0.1 * s:.4g} | {1e-4 * s:.4g} | {p:.3g} | {e:.4g} | "
                    f"{b:.3g} | {r:.4f} | {t:.4g} |",
                    flush=True,
                )


if __name__ == "__main__":
    main()
