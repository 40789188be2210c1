"""What the whole field costs the tether, by degree: heyoka's Taylor method against DOP853 on the
compiled right-hand side (``[propagation] integrator``), with ratios measured in the same run.

Run:  python benchmarks/bench_real_field.py [--degrees 10,20,50,100] [--taylor-days 1,1,1,0.125]
      [--days 1] [--dop-rtols 1e-12,1e-10,1e-9] [--cold]

Case (the issue's): a 40 km tether (500 + 500 kg, massless cable, 10-minute spin) on a 100 km
orbit (a = 1838 km, e = 0.001, i = 60 deg), GRGM1200A N x N in the IAU Moon, DE421 Earth and
Sun, full model, from 2030-01-01 TDB; Taylor at rtol 1e-12 (the reference), DOP853 at each of
``--dop-rtols``. Baselines in the same run: the default zonal
Moon (J2..J7, DE421 Earth and Sun) and GRGM1200A 7 x 0 (degree 7 zonal through the whole-field
path). Per degree: the wall time per simulated day of each integrator, its ratio to both
baselines, the compile time, and DOP853's distance from the Taylor run at the end of the Taylor
run (CoM position, spin axis). Compile times: heyoka's in-memory cache cleared before each
model; ``--cold`` also turns heyoka's disk cache off for this process (a first run on a new
machine), otherwise a model compiled by an earlier run is read from it.

The machine is shared (2 cores, several jobs): absolute times move with the load (printed);
compare the ratios, which are measured in the same run.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import sys
import time

import numpy as np
import scipy.integrate  # noqa: F401 - imported here, not inside the first timed run
import scipy.optimize  # noqa: F401

from tetherdyn import FullPropagator, Tether, initial_state, system_preset
from tetherdyn.environment.bodies import System
from tetherdyn.environment.ephemeris import EphemerisPerturber
from tetherdyn.environment.gravity_field import grgm1200a

DAY = 86400.0
EPOCH = "2030-01-01T00:00:00"


def _system(degree: int | None, order: int | None = None) -> System:
    base = system_preset("moon")
    pr = base.primary
    if degree is not None:
        f = grgm1200a(degree, degree if order is None else order)
        pr = dataclasses.replace(
            pr,
            mu_km3_s2=f.mu_km3_s2,
            zonal=f.zonal_J(),
            harmonics=f,
            orientation="iau",
            orientation_epoch=EPOCH,
        )
    return System(pr, EphemerisPerturber(epoch=EPOCH, bodies=("earth", "sun")))


def run(system, integrator: str, days: float, rtol: float = 1e-12):
    """(compile wall [s], wall per simulated day [s], trajectory)."""
    import heyoka as hy

    from tetherdyn.models import full_model, rk_integration

    tt = Tether(40.0, 500.0, 500.0, 0.0, spin_rate_rad_s=2 * math.pi / 600.0)
    s0 = initial_state(system, 1838.0, 0.001, math.radians(60.0), 0.0, 0.0, 0.0, tt)
    prop = FullPropagator(system, tt, rtol=rtol, integrator=integrator)
    full_model._template.cache_clear()
    rk_integration.compiled_rhs.cache_clear()
    hy.llvm_state.clear_memcache()
    w0 = time.perf_counter()
    if prop.integrator_name == "taylor":
        prop.integrator(s0)
    else:
        rk_integration.compiled_rhs(prop.structure)
    w1 = time.perf_counter()
    tr = prop.propagate(s0, np.linspace(0.0, days * DAY, int(round(days * 144)) + 1))
    w2 = time.perf_counter()
    assert tr.termination == "end", tr.termination
    return w1 - w0, (w2 - w1) / days, tr


def _axis_deg(h1: np.ndarray, h2: np.ndarray) -> float:
    return math.degrees(float(np.linalg.norm(np.cross(h1, h2))))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--degrees", default="10,20,50,100")
    ap.add_argument(
        "--taylor-days", default="1,1,1,0.125", help="Taylor run length per degree (x 600 s)"
    )
    ap.add_argument("--days", type=float, default=1.0, help="DOP853 run length")
    ap.add_argument("--dop-rtols", default="1e-12,1e-10,1e-9", help="DOP853 tolerances")
    ap.add_argument("--cold", action="store_true", help="heyoka's disk cache off (cold compile)")
    a = ap.parse_args(argv)
    import heyoka as hy

    if a.cold:
        hy.llvm_state.set_diskcache_enabled(False)
    degrees = [int(v) for v in a.degrees.split(",")]
    tdays = [float(v) for v in a.taylor_days.split(",")]
    print(
        f"40 km tether, 100 km orbit, i = 60 deg, DE421 Earth + Sun; load average "
        f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs (shared machine: compare ratios); "
        f"heyoka disk cache {'off (cold)' if a.cold else 'on'}"
    )
    cz, z7, _ = run(_system(None), "taylor", 1.0)
    cf7, f7, _ = run(_system(7, 0), "taylor", 1.0)
    print(f"baseline Z (preset J2..J7, Taylor): {z7:7.2f} s/day, compile {cz:6.1f} s")
    print(f"baseline F (GRGM1200A 7x0, Taylor): {f7:7.2f} s/day, compile {cf7:6.1f} s")
    rtols = [float(v) for v in a.dop_rtols.split(",")]
    print(
        "| degree | integrator (rtol) | s per simulated day | / Z | / F | compile [s] | steps/day "
        "| dr vs Taylor [m] | d axis vs Taylor [deg] |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for N, td in zip(degrees, tdays):
        ct, pt, trt = run(_system(N), "taylor", td)
        rows = [("taylor (1e-12)", ct, pt, trt, f"(the reference, {td:g} d) | - |")]
        for rt in rtols:
            cd, pd, trd = run(_system(N), "dop853", a.days, rt)
            k = int(np.searchsorted(trd.t_s, trt.t_s[-1]))  # DOP853 against Taylor, same time
            assert abs(trd.t_s[k] - trt.t_s[-1]) < 1e-6, "--taylor-days: a multiple of 600 s"
            dr = 1e3 * float(np.linalg.norm(trd.r_km[k] - trt.r_km[-1]))
            dh = _axis_deg(trd.h[k], trt.h[-1])
            rows.append((f"dop853 ({rt:g})", cd, pd, trd, f"{dr:.2e} (at {td:g} d) | {dh:.2e} |"))
        for name, c, p, tr, extra in rows:
            nst = tr.stats["nsteps"] / (tr.t_s[-1] / DAY)
            print(
                f"| {N} | {name} | {p:.2f} | {p / z7:.1f} | {p / f7:.1f} | {c:.1f} | {nst:.0f} "
                f"| {extra}",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
