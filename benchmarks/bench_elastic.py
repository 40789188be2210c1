"""Elastic tether speed: cost per simulated day of the bead model against the rigid model.

Run:  python benchmarks/bench_elastic.py [--days 0.5] [--beads 8 16]

The nominal orbit (a = 2R, e = 0.1, i = 51.79 deg, omega = 90 deg; the Moon's J2 and the
circular Earth) with 1.5 mm Dyneema SK78 cut to 40 km between 500 kg end masses, 600 s spin:

* the rigid full model (the stretched line as a rigid rod) and the elastic model with each bead
  count, in the same run, the same rtol (1e-12): compilation (first build, s), integration wall
  time per simulated day, steps per day, and the steps per period of the chain's highest axial
  (segment) mode: the explicit Taylor step is limited by that mode;
* memory: the process's peak resident size after each model (ru_maxrss), and the bytes of one
  output sample (the nodes' positions and velocities).

The machine is shared: the ratios (elastic / rigid in the same run) are the figures to compare,
and the process's CPU time is printed beside the wall time (what the cost model's one core is).
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from common import environment_line  # noqa: E402
from tetherdyn import FullPropagator, initial_state, output_grid  # noqa: E402
from tetherdyn.models.elastic_propagator import ElasticPropagator  # noqa: E402
from tetherdyn.paper.cases import paper_system  # noqa: E402
from tetherdyn.paper.elastic_line import nominal_line  # noqa: E402

DAY = 86400.0


def _rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--days", type=float, default=0.5, help="simulated days per run")
    ap.add_argument("--beads", type=int, nargs="+", default=[8, 16])
    ap.add_argument(
        "--damping-ratio", type=float, nargs="+", default=[0.0], help="of the highest segment mode"
    )
    args = ap.parse_args()
    print(environment_line())
    system = paper_system()
    line = nominal_line()
    rod = line.stretched_tether()
    a = 2 * system.primary.radius_km
    s0 = initial_state(system, a, 0.1, math.radians(51.79), 0.0, math.pi / 2, 0.0, rod)
    grid = output_grid(args.days * DAY, 600.0)
    print(
        f"case: nominal orbit, J2 + circular Earth, 1.5 mm SK78 cut to 40 km "
        f"(stretched {rod.length_km:.4f} km), {args.days:g} days per run, rtol 1e-12"
    )
    print(f"memory at start: peak RSS {_rss_mb():.0f} MB")

    t0 = time.perf_counter()
    rigid = FullPropagator(system, rod, rtol=1e-12)
    rigid.propagate(s0, grid[:2])  # compile
    t_compile = time.perf_counter() - t0
    t0, c0 = time.perf_counter(), time.process_time()
    tr = rigid.propagate(s0, grid)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    base, base_cpu = wall / args.days, cpu / args.days
    print(
        f"rigid full model: compile {t_compile:.1f} s, {base:.2f} s per simulated day "
        f"(CPU {base_cpu:.2f} s), {tr.stats['nsteps'] / args.days:.0f} steps per day, "
        f"{1e6 * cpu / tr.stats['nsteps']:.1f} CPU us per step; peak RSS {_rss_mb():.0f} MB"
    )
    for n, zeta in [(n, z) for n in args.beads for z in args.damping_ratio]:
        t0 = time.perf_counter()
        prop = ElasticPropagator(system, line, beads=n, damping_ratio=zeta, rtol=1e-12)
        prop.propagate(s0, grid[:2])  # compile
        t_compile = time.perf_counter() - t0
        t0, c0 = time.perf_counter(), time.process_time()
        tr = prop.propagate(s0, grid)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        per_day, cpu_day = wall / args.days, cpu / args.days
        w_max = prop.chain.highest_axial_mode_rad_s
        steps_day = tr.stats["nsteps"] / args.days
        per_period = steps_day / (DAY * w_max / (2 * math.pi))
        sample = tr.line.position_km[0].nbytes + tr.line.velocity_km_s[0].nbytes
        print(
            f"elastic, {n} beads, damping ratio {zeta:g}: compile {t_compile:.1f} s, "
            f"{per_day:.2f} s per simulated day ({per_day / base:.1f}x the rigid model; CPU "
            f"{cpu_day:.2f} s, {cpu_day / base_cpu:.1f}x), {steps_day:.0f} steps per day, "
            f"{1e6 * wall / tr.stats['nsteps']:.0f} us per step (CPU "
            f"{1e6 * cpu / tr.stats['nsteps']:.0f}); highest segment mode "
            f"{w_max:.3f} rad/s (period {2 * math.pi / w_max:.2f} s): {per_period:.2f} steps "
            f"per period; peak RSS {_rss_mb():.0f} MB, {sample} bytes of nodes per sample"
        )
        np.testing.assert_array_less(0, tr.length_km())
    print("aim: 8 beads at most 30 s per simulated day on this 2-core machine (shared: see ratios)")


if __name__ == "__main__":
    main()
