"""Full-model speed: heyoka Taylor (tetherdyn) vs SciPy DOP853 with a plain NumPy RHS, same accuracy.

Run:  python benchmarks/bench_full.py [--days 30] [--skip-fig7]

1. Fig. 7 orbit with Omega_perp / n = 30, 30 days, tetherdyn at rtol 1e-10: wall time, steps,
   and the final-position error against a reference run at rtol 1e-15.
2. SciPy's DOP853 on the same equations (NumPy RHS from the same gravity formulas), tightened
   (rtol = atol/scale = 1e-10, 1e-11, ...) until its final-position error is no larger than
   tetherdyn's: the first such run is the baseline; the ratio is baseline wall / tetherdyn wall.
3. The paper's 38-month Fig. 7 case (10-minute spin period), wall time (must be < 120 s).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.dirname(__file__))
from common import environment_line, fig7_case, numpy_rhs  # noqa: E402
from tetherdyn import FullPropagator, Tether, initial_state, output_grid  # noqa: E402

DAY = 86400.0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--days", type=float, default=30.0)
    ap.add_argument("--skip-fig7", action="store_true")
    args = ap.parse_args()
    print(environment_line())
    T = args.days * DAY
    sysm, tt, s0 = fig7_case(30.0)
    grid = np.array([0.0, T])

    FullPropagator(sysm, tt, rtol=1e-10).propagate(s0, grid[:1])  # compile (warm-up, not timed)
    FullPropagator(sysm, tt, rtol=1e-15).propagate(s0, grid[:1])
    ref = FullPropagator(sysm, tt, rtol=1e-15).propagate(s0, grid)
    t0 = time.perf_counter()
    hy_run = FullPropagator(sysm, tt, rtol=1e-10).propagate(s0, grid)
    hy_wall = time.perf_counter() - t0
    hy_err = np.linalg.norm(hy_run.r_km[-1] - ref.r_km[-1])
    print(
        f"case: Fig. 7 orbit, Omega_perp/n = 30, {args.days:g} days, LP165P J2..J7 + Earth tide, L = 40 km"
    )
    print(
        f"tetherdyn (heyoka Taylor, order {hy_run.stats['order']}) rtol 1e-10: wall {hy_wall:.3f} s, "
        f"steps {hy_run.stats['nsteps']}, final-position error {hy_err:.3e} km"
    )

    rhs = numpy_rhs(sysm, tt)
    y0 = np.concatenate([s0.r_km, s0.v_km_s, s0.u, s0.w])
    scale = np.array([1e3] * 3 + [1.0] * 3 + [1.0] * 3 + [tt.spin_rate_rad_s] * 3)
    base = None
    walls = []
    for tol in (1e-10, 1e-11, 1e-12, 1e-13):
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T), y0, method="DOP853", rtol=tol, atol=tol * scale, t_eval=[T])
        wall = time.perf_counter() - t0
        err = np.linalg.norm(sol.y[:3, -1] - ref.r_km[-1])
        print(
            f"SciPy DOP853 + NumPy RHS rtol {tol:.0e}: wall {wall:.2f} s, RHS evaluations {sol.nfev}, "
            f"final-position error {err:.3e} km"
        )
        walls.append((tol, wall))
        if err <= hy_err:
            base = wall
            break
        base = wall
    same = (
        "same accuracy" if err <= hy_err else "baseline still LESS accurate: ratio is a lower bound"
    )
    print(f"RATIO baseline / tetherdyn = {base / hy_wall:.1f}x ({same}; required >= 30x)")
    if len(walls) > 1 and err <= hy_err:
        # the tolerances step by decades: the run before the baseline was less accurate than
        # tetherdyn, so the ratio at equal accuracy lies between the two
        tol_prev, wall_prev = walls[-2]
        print(
            f"  bracket: {wall_prev / hy_wall:.1f}x against rtol {tol_prev:.0e} (less accurate) "
            f"to {base / hy_wall:.1f}x against rtol {walls[-1][0]:.0e}"
        )

    if not args.skip_fig7:
        sysm_f = sysm
        t10 = Tether.from_period(40.0, 600.0)
        s7 = initial_state(
            sysm_f, 2 * 1738.0, 0.1, math.radians(51.601812), 0.0, math.pi / 2, 0.0, t10
        )
        prop = FullPropagator(sysm_f, t10, rtol=1e-12)
        prop.propagate(s7, np.array([0.0]))
        t0 = time.perf_counter()
        tr = prop.propagate(s7, output_grid(1156 * DAY, 6 * 3600.0))
        wall = time.perf_counter() - t0
        print(
            f"Fig. 7 full model, 38 months (1156 d), spin period 600 s, rtol 1e-12: wall {wall:.1f} s, "
            f"steps {tr.stats['nsteps']} (required < 120 s)"
        )


if __name__ == "__main__":
    main()
