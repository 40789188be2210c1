"""Benchmark: heyoka's ensemble API against its batch mode, for the full model's Monte Carlo
samples, in one run.

The same samples (the refined Fig. 7 design with the worked case's dispersions, as in
bench_montecarlo.py) are integrated over the same output grid five ways, the integration alone
(heyoka's ``propagate_grid``; the trajectories are not built):

* scalar: one scalar integrator after another (the baseline);
* ensemble, scalar, 1 and K threads: ``heyoka.ensemble_propagate_grid`` of the scalar integrator;
* batch: the batch integrator of :mod:`tetherdyn.models.batch`, one batch after another;
* ensemble, batch, K threads: ``heyoka.ensemble_propagate_grid_batch`` of that integrator.

Each is timed in wall and CPU time (all threads); "per core" divides the CPU time. The ratio
to the scalar loop is what to compare across machines; the machine may be shared (the load is
printed). The best of ``--repeats`` runs of each is kept.

Run: python benchmarks/bench_ensemble.py [--samples N] [--days D] [--threads K]
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from benchmarks.bench_montecarlo import EXAMPLES, _scenario  # noqa: E402
from benchmarks.common import environment_line  # noqa: E402

from tetherdyn.models.batch import BATCH_SIZE, _template_for, full_lane  # noqa: E402
from tetherdyn.workflows.dispersions import load_dispersions  # noqa: E402
from tetherdyn.workflows.montecarlo import plan_montecarlo, sample_runs  # noqa: E402


def _timed(fn, repeats: int) -> tuple[float, float]:
    """Best (wall, CPU) seconds of ``repeats`` calls."""
    best = (float("inf"), float("inf"))
    for _ in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn()
        best = min(best, (time.perf_counter() - w0, time.process_time() - c0))
    return best


def main() -> None:
    import heyoka as hy

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=32, help="samples (default 32)")
    ap.add_argument("--days", type=float, default=2.0, help="full-model days (default 2)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1, help="ensemble threads")
    ap.add_argument("--repeats", type=int, default=3, help="best of (default 3)")
    a = ap.parse_args()
    n, k, B = a.samples - a.samples % BATCH_SIZE, a.threads, BATCH_SIZE
    print(environment_line())
    spec = load_dispersions(os.path.join(EXAMPLES, "fig7_dispersions.toml"))
    plan = plan_montecarlo(_scenario("full", a.days, 1800.0), spec, n, seed=2012)
    _, props, starts, _, refused = sample_runs(plan, list(range(n)))
    assert not refused, refused
    grid = np.asarray(plan.grid, dtype=float)
    scalars = [p.integrator(s) for p, s in zip(props, starts)]  # each set to its sample
    x0 = np.array([ta.state for ta in scalars])
    pars = np.array([ta.pars for ta in scalars])
    base = scalars[0]

    def gen_scalar(ta, i):
        ta.time = 0.0
        ta.state[:] = x0[i]
        ta.pars[:] = pars[i]
        return ta

    lanes = [full_lane(p, s) for p, s in zip(props, starts)]
    tb = _template_for(lanes[0], B)[0]
    bgrid = np.repeat(grid[:, None], B, axis=1)

    def gen_batch(ta, j):
        ta.set_time(np.zeros(B))
        ta.state[:] = x0[j * B : (j + 1) * B].T
        ta.pars[:] = pars[j * B : (j + 1) * B].T
        return ta

    def batch_loop():
        for j in range(n // B):
            gen_batch(tb, j).propagate_grid(bgrid)

    cases = [
        ("scalar, one after another", lambda: [gen_scalar(base, i).propagate_grid(grid) for i in range(n)]),
        ("ensemble of the scalar, 1 thread", lambda: hy.ensemble_propagate_grid(base, grid, n, gen_scalar, max_workers=1)),
        (f"ensemble of the scalar, {k} threads", lambda: hy.ensemble_propagate_grid(base, grid, n, gen_scalar, max_workers=k)),
        (f"batch ({B} lanes), one after another", batch_loop),
        (f"ensemble of the batch, {k} threads", lambda: hy.ensemble_propagate_grid_batch(tb, grid, n // B, gen_batch, max_workers=k)),
    ]  # fmt: skip
    rows = [(name, *_timed(fn, a.repeats)) for name, fn in cases]
    w_ref, c_ref = rows[0][1], rows[0][2]
    print(f"{n} samples of the full model over {a.days:g} days ({len(grid)} output times)")
    print("| integration | wall [s] | CPU [s] | speed-up in wall | speed-up per core (CPU) |")
    print("|---|---|---|---|---|")
    for name, w, c in rows:
        print(f"| {name} | {w:.3f} | {c:.3f} | {w_ref / w:.2f} | {c_ref / c:.2f} |")


if __name__ == "__main__":
    main()
