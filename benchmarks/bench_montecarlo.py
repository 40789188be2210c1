"""Benchmark: Monte Carlo samples per second per core, heyoka's batch mode against the scalar
integrator on the same samples, in one run; and (``--end-to-end``) 1000 doubly averaged samples
over 38 months on 2 workers, wall time and memory.

Cases: the refined Fig. 7 design (examples/fig7_full.toml) with the worked case's dispersions
(examples/fig7_dispersions.toml), (a) the full model over ``--full-days`` days, (b) the doubly
averaged (``orbit-averaged``) model over 38 months. Each case draws the same samples
(:func:`tetherdyn.workflows.montecarlo.sample_runs`) and flies them twice in this process, on
one core: with :func:`tetherdyn.models.batch.propagate_many` (lanes of heyoka's batch mode,
:data:`tetherdyn.models.batch.BATCH_SIZE` per batch) and one by one with each propagator's own
``propagate`` (heyoka's scalar integrator), alternated ``--repeats`` times, the best of each
kept. Besides the whole samples (start, integration, the trajectory's elements), the
integration alone (the runs' ``stats["wall_s"]``) is compared, and its share of a scalar
sample: what the batch mode can speed up. Both integrators are compiled before the clock starts (the compile times are printed
apart). The ratio is what to compare across machines;
the machine may be shared (the load is printed).

Run: python benchmarks/bench_montecarlo.py [--samples N] [--full-days D] [--end-to-end]
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from benchmarks.common import environment_line  # noqa: E402

from tetherdyn.models.batch import BATCH_SIZE, propagate_many  # noqa: E402
from tetherdyn.workflows.dispersions import load_dispersions  # noqa: E402
from tetherdyn.workflows.montecarlo import (  # noqa: E402
    plan_montecarlo,
    run_montecarlo,
    sample_runs,
    with_start_map,
)
from tetherdyn.workflows.scenario import load  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXAMPLES = os.path.join(HERE, "..", "examples")


def _scenario(model: str, days: float, step_s: float):
    from dataclasses import replace

    sc = load(os.path.join(EXAMPLES, "fig7_full.toml"))
    rtol = 1e-12 if model == "full" else 1e-10
    p = replace(sc.propagation, model=model, duration_days=days, output_step_s=step_s, rtol=rtol)
    return replace(sc, propagation=p)


def _case(model: str, days: float, step_s: float, n: int, repeats: int) -> dict:
    spec = load_dispersions(os.path.join(EXAMPLES, "fig7_dispersions.toml"))
    plan = with_start_map(plan_montecarlo(_scenario(model, days, step_s), spec, n, seed=2012))
    _, props, starts, _, refused = sample_runs(plan, list(range(n)))
    assert not refused, refused
    # compile both forms first (cached in the process)
    t0 = time.perf_counter()
    propagate_many(plan.model, props[:1], starts[:1], plan.grid[:2])
    compile_batch = time.perf_counter() - t0
    t0 = time.perf_counter()
    props[0].propagate(starts[0], plan.grid[:2])
    compile_scalar = time.perf_counter() - t0
    wall_batch = wall_scalar = integ_batch = integ_scalar = float("inf")
    for _ in range(repeats):  # alternated, best of each: the machine may be shared
        t0 = time.perf_counter()
        batch = propagate_many(plan.model, props, starts, plan.grid)
        wall_batch = min(wall_batch, time.perf_counter() - t0)
        integ_batch = min(integ_batch, sum(b.stats["wall_s"] for b in batch))
        t0 = time.perf_counter()
        scalar = [p.propagate(s, plan.grid) for p, s in zip(props, starts)]
        wall_scalar = min(wall_scalar, time.perf_counter() - t0)
        integ_scalar = min(integ_scalar, sum(r.stats["wall_s"] for r in scalar))
    dev = max(
        float(np.max(np.abs(b.r_km - s.r_km))) for b, s in zip(batch, scalar) if len(b) == len(s)
    )
    return {
        "model": model,
        "days": days,
        "n": n,
        "batch_sps": n / wall_batch,
        "scalar_sps": n / wall_scalar,
        "ratio": wall_scalar / wall_batch,
        "integration_ratio": integ_scalar / integ_batch,
        "integration_share": integ_scalar / wall_scalar,
        "compile_batch_s": compile_batch,
        "compile_scalar_s": compile_scalar,
        "max_dr_km": dev,
    }


def _end_to_end() -> None:
    spec = load_dispersions(os.path.join(EXAMPLES, "fig7_dispersions.toml"))
    plan = plan_montecarlo(_scenario("orbit-averaged", 1156.0, 86400.0), spec, 1000, seed=2012)
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "mc.nc")
        st = run_montecarlo(plan, out, workers=2)
        size = os.path.getsize(out)
    me = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    kids = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(
        f"end to end: 1000 orbit-averaged samples x 1156 days (1157 output times) on 2 workers: "
        f"{st.wall_s:.1f} s wall ({st.executor}); netCDF {size / 2**20:.1f} MiB; peak RSS "
        f"{me:.0f} MiB (this process), {kids:.0f} MiB (largest worker)"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=16, help="samples per case (default 16)")
    ap.add_argument("--full-days", type=float, default=2.0, help="full-model days (default 2)")
    ap.add_argument("--repeats", type=int, default=3, help="alternated repeats, best of each")
    ap.add_argument("--end-to-end", action="store_true", help="also 1000 DA samples x 38 months")
    a = ap.parse_args()
    print(environment_line())
    print(f"batch size (SIMD lanes of heyoka's batch mode): {BATCH_SIZE}")
    rows = [
        _case("full", a.full_days, 1800.0, a.samples, a.repeats),
        _case("orbit-averaged", 1156.0, 86400.0, a.samples, a.repeats),
    ]
    print(
        "| model | days | samples | batch [samples/s/core] | scalar [samples/s/core] | "
        "batch / scalar | integration only: batch / scalar | integration's share of a scalar "
        "sample | compile batch / scalar [s] | max |r_batch - r_scalar| [km] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['model']} | {r['days']:g} | {r['n']} | {r['batch_sps']:.3g} | "
            f"{r['scalar_sps']:.3g} | {r['ratio']:.2f} | {r['integration_ratio']:.2f} | "
            f"{100 * r['integration_share']:.0f} % | {r['compile_batch_s']:.1f} / "
            f"{r['compile_scalar_s']:.1f} | {r['max_dr_km']:.1e} |"
        )
    if a.end_to_end:
        _end_to_end()


if __name__ == "__main__":
    main()
