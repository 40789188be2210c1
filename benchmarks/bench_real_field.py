"""What the whole field costs the tether, by degree: DOP853 on the compiled right-hand side (the
field summed by order, ``integrator = "auto"``'s choice from degree 10) against the degree-7
zonal field on heyoka's Taylor method, with ratios measured in the same run.

Run:  python benchmarks/bench_real_field.py [--degrees 10,20,50,100] [--rtols 1e-9,1e-8]
      [--reference-rtol 1e-13] [--term-by-term 10,20,50] [--taylor-days 0.25,0.25,0.125,0]
      [--no-cold] [--repeat 2]

Case (the issue's): a 40 km tether (500 + 500 kg, massless cable, 10-minute spin) on a 100 km
orbit (a = 1838 km, e = 0.001, i = 60 deg), GRGM1200A N x N in the IAU Moon, DE421 Earth and
Sun, full model, one simulated day from 2030-01-01 TDB. Baselines in the same run: the default
zonal Moon (Z: J2..J7, DE421 Earth and Sun, Taylor at rtol 1e-12, the issue's "degree 7
zonal") and GRGM1200A 7 x 0 (F: degree 7 zonal through the whole-field path, Taylor).

Per degree:

* DOP853 with the field summed by order at each of ``--rtols``: CPU and wall time per simulated
  day, the CPU time's ratio to Z and F (the process's CPU time moves far less with the load
  than its wall time), steps per day, and the distance after one day (CoM position, spin axis)
  from the same model at ``--reference-rtol`` (the tolerance's error; the 1 m / 1e-3 deg
  budget of docs/decisions.md);
* with ``--term-by-term``: DOP853 on eq. 3.33 term by term (the field before
  environment/sh_order_sums) at the first rtol, its cost and its distance from the by-order run
  at the same rtol (the two forms are the same field to rounding);
* with ``--taylor-days``: heyoka's Taylor method on eq. 3.33 at rtol 1e-12 (the independent
  reference of the Taylor path) for that many days, and the reference run's distance from it;
* compile time (wall and CPU) of the DOP853 function: cold (heyoka's disk cache off, its memory cache
  cleared: a first run on a new machine; skipped with ``--no-cold``) and from the disk cache
  (memory cache cleared, the disk entry written by an earlier compile).

The machine is shared (2 cores, several jobs): absolute times move with the load (printed at
the start and the end); each timed row is the fastest of ``--repeat`` runs, and the ratios,
measured in the same run, are what to compare.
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
TETHER = Tether(40.0, 500.0, 500.0, 0.0, spin_rate_rad_s=2 * math.pi / 600.0)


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


def _propagator(system, integrator: str, rtol: float, by_order: bool = True) -> FullPropagator:
    prop = FullPropagator(system, TETHER, rtol=rtol, integrator=integrator)
    if integrator == "dop853" and not by_order:
        # the field before environment/sh_order_sums: eq. 3.33 term by term (what Taylor uses)
        from tetherdyn.models.full_model import parameter_values

        prop.structure = dataclasses.replace(prop.structure, sh_by_order=False)
        prop.pars = parameter_values(prop.structure, system, TETHER, prop.n_cable)
    return prop


def _compile(prop: FullPropagator, s0) -> tuple[float, float]:
    """(wall, CPU) time of the compilation [s] (heyoka's memory cache and ours cleared first)."""
    import heyoka as hy

    from tetherdyn.models import full_model, rk_integration

    full_model._template.cache_clear()
    rk_integration.compiled_rhs.cache_clear()
    hy.llvm_state.clear_memcache()
    w0, c0 = time.perf_counter(), time.process_time()
    if prop.integrator_name == "taylor":
        prop.integrator(s0)
    else:
        rk_integration.compiled_rhs(prop.structure)
    return time.perf_counter() - w0, time.process_time() - c0


def compile_times(prop: FullPropagator, s0, cold: bool):
    """(cold compile or None, compile from heyoka's disk cache): each (wall, CPU) [s]."""
    import heyoka as hy

    t_cold = None
    if cold:
        hy.llvm_state.set_diskcache_enabled(False)
        try:
            t_cold = _compile(prop, s0)
        finally:
            hy.llvm_state.set_diskcache_enabled(True)
    _compile(prop, s0)  # writes the disk entry if it is not there yet
    return t_cold, _compile(prop, s0)


REPEAT = [2]  # timed runs per row (the fastest counts: the load only slows a run down)


def run(prop: FullPropagator, s0, days: float):
    """(CPU per simulated day [s], wall per simulated day [s], trajectory), the fastest of
    ``--repeat`` runs; compiled before the clocks start."""
    prop.propagate(s0, np.array([0.0, 1.0]))  # compiles (or takes the cached function)
    cpus, walls = [], []
    for _ in range(REPEAT[0]):
        w0, c0 = time.perf_counter(), time.process_time()
        tr = prop.propagate(s0, np.linspace(0.0, days * DAY, int(round(days * 144)) + 1))
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    assert tr.termination == "end", tr.termination
    return min(cpus) / days, min(walls) / days, tr


def _distance(tr, ref) -> tuple[float, float]:
    """(|dr| [m], spin-axis angle [deg]) at the end of ``ref`` (a multiple of 600 s)."""
    k = int(np.searchsorted(tr.t_s, ref.t_s[-1]))
    assert abs(tr.t_s[k] - ref.t_s[-1]) < 1e-6, "run lengths: multiples of 600 s"
    dr = 1e3 * float(np.linalg.norm(tr.r_km[k] - ref.r_km[-1]))
    dh = math.degrees(float(np.linalg.norm(np.cross(tr.h[k], ref.h[-1]))))
    return dr, dh


def _floats(text: str) -> list[float]:
    return [float(v) for v in text.split(",") if v]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--degrees", default="10,20,50,100")
    ap.add_argument("--rtols", default="1e-9,1e-8", help="DOP853 tolerances timed")
    ap.add_argument("--reference-rtol", type=float, default=1e-13)
    ap.add_argument("--term-by-term", default="10,20,50", help="degrees with the eq. 3.33 row")
    ap.add_argument(
        "--taylor-days", default="0.25,0.25,0.125,0", help="Taylor run per degree (0: none)"
    )
    ap.add_argument("--no-cold", action="store_true", help="skip the cold compilations")
    ap.add_argument("--repeat", type=int, default=2, help="timed runs per row (the fastest)")
    a = ap.parse_args(argv)
    REPEAT[0] = max(1, a.repeat)
    degrees = [int(v) for v in a.degrees.split(",")]
    tdays = _floats(a.taylor_days) + [0.0] * len(degrees)
    tbt = {int(v) for v in a.term_by_term.split(",") if v}
    rtols = _floats(a.rtols)
    cold = not a.no_cold
    print(
        f"40 km tether, 100 km orbit, i = 60 deg, GRGM1200A N x N (IAU Moon), DE421 Earth + Sun, "
        f"1 day; load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs (shared "
        f"machine: compare the ratios, measured in the same run)",
        flush=True,
    )
    s0 = initial_state(_system(None), 1838.0, 0.001, math.radians(60.0), 0.0, 0.0, 0.0, TETHER)

    def secs(c) -> str:
        return f"{c[0]:.1f} ({c[1]:.1f})" if c is not None else "-"

    base = {}
    for key, sysm in (("Z", _system(None)), ("F", _system(7, 0))):
        prop = _propagator(sysm, "taylor", 1e-12)
        c_cold, c_disk = compile_times(prop, s0, cold)
        base[key] = run(prop, s0, 1.0)[:2]
        what = "preset J2..J7" if key == "Z" else "GRGM1200A 7x0"
        print(
            f"baseline {key} ({what}, Taylor 1e-12): CPU {base[key][0]:.2f} s/day (wall "
            f"{base[key][1]:.2f}); compile wall (CPU) cold {secs(c_cold)} s, from the disk cache "
            f"{secs(c_disk)} s",
            flush=True,
        )
    print(
        "\n| degree | model (rtol) | CPU s per simulated day | wall s per day | CPU / Z | CPU / F "
        "| steps/day | compile cold, wall (CPU) [s] | compile from cache, wall (CPU) [s] "
        "| dr after 1 day [m] | d spin axis [deg] | against |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    z7, f7 = base["Z"][0], base["F"][0]

    def row(N, name, res, cc, cd, dist, against):
        cpu, wall, tr = res
        nst = tr.stats["nsteps"] / (tr.t_s[-1] / DAY)
        d = f"{dist[0]:.2e} | {dist[1]:.2e}" if dist is not None else "- | -"
        print(
            f"| {N} | {name} | {cpu:.2f} | {wall:.2f} | {cpu / z7:.1f} | {cpu / f7:.1f} | {nst:.0f} "
            f"| {secs(cc)} | {secs(cd)} | {d} | {against} |",
            flush=True,
        )

    for N, td in zip(degrees, tdays):
        sysm = _system(N)
        ref_prop = _propagator(sysm, "dop853", a.reference_rtol)
        c_cold, c_disk = compile_times(ref_prop, s0, cold)
        res_ref = run(ref_prop, s0, 1.0)
        ref = res_ref[2]
        runs = {}
        for rt in rtols:
            res = run(_propagator(sysm, "dop853", rt), s0, 1.0)
            runs[rt] = res[2]
            first = rt == rtols[0]
            row(
                N,
                f"by order ({rt:g})",
                res,
                c_cold if first else None,
                c_disk if first else None,
                _distance(res[2], ref),
                f"by order {a.reference_rtol:g}",
            )
        row(N, f"by order ({a.reference_rtol:g})", res_ref, None, None, None, "-")
        if N in tbt:
            prop = _propagator(sysm, "dop853", rtols[0], by_order=False)
            t_cold, t_disk = compile_times(prop, s0, cold)
            res = run(prop, s0, 1.0)
            row(
                N,
                f"eq. 3.33 term by term ({rtols[0]:g})",
                res,
                t_cold,
                t_disk,
                _distance(res[2], runs[rtols[0]]),
                f"by order {rtols[0]:g}",
            )
        if td > 0:
            res = run(_propagator(sysm, "taylor", 1e-12), s0, td)
            row(
                N,
                f"Taylor eq. 3.33 (1e-12, {td:g} d)",
                res,
                None,
                None,
                _distance(ref, res[2]),
                f"by order {a.reference_rtol:g} at {td:g} d",
            )
    print(f"\nload average at the end {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
