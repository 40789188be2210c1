"""Reproduce the paper: Figs. 2a, 2b, 3a-c, 5, 6, 7 and ``report.md`` in one call.

The paper: H. Urrutxua, J. Peláez, M. Lara, "Frozen orbits for scientific missions using
rotating tethers", AAS/AIAA Space Flight Mechanics Meeting, 2012.

``reproduce(out_dir, quick=False)`` runs the full-model cases in a process pool
(2 workers by default) while the cheap figures are made, then writes the
figures (PNG), their data (netCDF + CSV) and ``report.md``, which puts each
quantitative claim of the paper beside our number, read back from those data files.
``quick=True`` is a coarse version (short runs, coarse grids) for the tests.
"""

from __future__ import annotations

import json
import os
import time
from concurrent.futures import ProcessPoolExecutor

__all__ = ["reproduce"]


def _wait(future, bar, poll_s: float = 2.0):
    """The future's result; meanwhile ``bar.update(0)`` every ``poll_s`` [s], so that a log
    gets its progress line every few seconds while a long full-model run finishes."""
    from concurrent.futures import TimeoutError as FutureTimeout

    while True:
        try:
            return future.result(timeout=poll_s)
        except FutureTimeout:
            bar.update(0)


def reproduce(
    out_dir: str,
    quick: bool = False,
    workers: int = 2,
    progress: bool = False,
    real_moon_months: float | None = None,
) -> dict:
    """Make every figure and the report in ``out_dir``.

    Parameters
    ----------
    out_dir : str
        Output folder (created).
    quick : bool
        Coarse grids and short runs (seconds instead of a minute).
    workers : int
        Processes for the full-model runs (1: run them here).
    progress : bool
        Report progress on stderr (:mod:`tetherdyn.core.progress`).
    real_moon_months : float or None
        Also make Fig. 8, the nominal orbit in the real environment for this many months
        (:mod:`.real_moon`; ``tetherdyn paper --real-moon``: 38); None: leave it out.

    Returns
    -------
    dict
        ``report`` (the report's numbers), ``figure_info`` (what each PNG shows), ``files``,
        ``wall_s`` (s), ``quick``, ``full_runs``; also written to ``results.json``.
    """
    from ..core.progress import progress_bar
    from ..io.atomic import atomic_write
    from . import elastic_line, figures, report
    from .cases import full_run

    os.makedirs(out_dir, exist_ok=True)
    t0 = time.perf_counter()
    jobs = figures.full_jobs(quick)
    bar = progress_bar(progress, total=len(jobs) + 7, unit="steps", desc="paper")
    parts: dict = {}
    runs: dict = {}
    pool = ProcessPoolExecutor(max_workers=workers) if workers > 1 else None
    try:
        futures = {name: pool.submit(full_run, job) for name, job in jobs.items()} if pool else {}
        elastic = pool.submit(elastic_line.compute, quick) if pool else None
        for step, fn in (
            ("fig3", lambda: figures.fig3(out_dir, quick)),
            ("fig5_6", lambda: figures.fig5_6(out_dir, quick)),
            ("resonance_map", lambda: elastic_line.resonance_map(out_dir, quick)),
        ):
            bar.set_description(f"paper ({step})")
            parts[step] = fn()
            bar.update(1)
        for name, job in jobs.items():
            bar.set_description(f"paper (full model: {name})")
            runs[name] = _wait(futures[name], bar) if pool else full_run(job)
            bar.update(1)
        bar.set_description("paper (the elastic line)")
        elastic_data = _wait(elastic, bar) if pool else elastic_line.compute(quick)
        parts["elastic_line"] = elastic_line.write(out_dir, elastic_data)
        bar.update(1)
    finally:
        if pool:
            pool.shutdown(cancel_futures=True)
    for step, fn in (
        ("fig2a", lambda: figures.fig2a(out_dir, runs, quick)),
        ("fig2b", lambda: figures.fig2b(out_dir, runs, quick)),
        ("fig7", lambda: figures.fig7(out_dir, runs, quick)),
    ):
        bar.set_description(f"paper ({step})")
        parts[step] = fn()
        bar.update(1)
    if real_moon_months is not None:
        from . import real_moon

        bar.set_description("paper (fig8: real environment)")
        parts["fig8"] = real_moon.fig8(out_dir, real_moon_months, workers)
    results = {
        "figure_info": {k: v for p in parts.values() for k, v in p["figure_info"].items()},
        "files": [f for p in parts.values() for f in p["files"]],
        "quick": quick,
        "real_moon_months": real_moon_months,
        "full_runs": {
            k: {
                "days": jobs[k]["days"],
                "steps": runs[k].stats.get("nsteps"),
                "wall_s": runs[k].stats.get("wall_s"),
            }
            for k in jobs
        },
    }
    for m in elastic_line.MODELS:  # the elastic-line runs beside the paper's
        results["full_runs"][f"elastic_line_{m}"] = {
            "days": elastic_data["days"],
            "steps": elastic_data[m]["steps"],
            "wall_s": elastic_data[m]["wall_s"],
        }
    results["wall_s"] = time.perf_counter() - t0
    results["report"] = report.write_report(out_dir, results)
    atomic_write(
        os.path.join(out_dir, "results.json"),
        lambda fh: json.dump(results, fh, indent=1, default=float),
    )
    bar.close()
    return results
