"""``tetherdyn montecarlo SCENARIO --dispersions DISP.toml --samples N --out MC.nc [--seed S]
[--workers K | --scheduler ADDRESS] [--no-progress]``."""

from __future__ import annotations

import sys


def register(sub) -> None:
    """Add ``tetherdyn montecarlo`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    p = sub.add_parser(
        "montecarlo",
        help="Monte Carlo of a scenario over injection, tether and field dispersions",
        description="Draw N dispersed starts (injection errors, tether length, spin period and "
        "axis, the field's coefficients) from the dispersion file, fly each with the scenario's "
        "model (heyoka's batch mode) on a Dask cluster and write one netCDF (sample x time). "
        "Finished chunks are kept in MC.nc.parts/; rerunning the same command resumes.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="scenario TOML file")
    p.add_argument("--dispersions", required=True, metavar="DISP.toml", help="dispersion TOML file")
    p.add_argument("--samples", type=int, required=True, metavar="N", help="number of samples")
    p.add_argument("--out", required=True, metavar="MC.nc", help="netCDF output")
    p.add_argument(
        "--seed",
        type=int,
        default=0,
        metavar="S",
        help="seed of the samples' random streams (the same seed gives the same samples)",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        type=int,
        metavar="K",
        help="worker processes of a local Dask cluster (default: the CPU count)",
    )
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="address of a running Dask scheduler, e.g. tcp://host:8786",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run)


def run(args) -> int:
    """Run ``tetherdyn montecarlo`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn montecarlo`` (``tetherdyn montecarlo --help``).

    Returns
    -------
    int
        Exit code (0 on success, 130 when interrupted).

    Raises
    ------
    InputError
        A bad scenario, dispersion file, sample count, output, workers or scheduler.
    """
    from ..io.output_paths import check_output_path
    from ..workflows.dispersions import load_dispersions
    from ..workflows.montecarlo import (
        check_samples,
        finished_samples,
        parts_dir_for,
        plan_montecarlo,
        run_montecarlo,
        say_cost,
    )
    from ..workflows.scenario import load

    check_samples(args.samples)
    out = check_output_path(args.out, "netcdf", "--out")
    spec = load_dispersions(args.dispersions)
    sc = load(args.scenario)
    if args.scheduler is not None:
        from ..workflows._sweep_dask import preflight

        preflight(args.scheduler)
    plan = plan_montecarlo(sc, spec, args.samples, seed=args.seed)
    say_cost(plan, args.workers)
    try:  # SIGTERM arrives as KeyboardInterrupt too (tetherdyn.cli.main)
        st = run_montecarlo(
            plan,
            out,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=not args.no_progress,
            log=lambda m: print(m, flush=True),
        )
    except KeyboardInterrupt:
        n_kept = finished_samples(plan, out)
        print(
            f"tetherdyn: montecarlo interrupted; {n_kept} finished sample(s) kept in "
            f"{parts_dir_for(out)} (run the same command again to resume)"
            if n_kept
            else "tetherdyn: montecarlo interrupted before any sample finished (nothing to resume)",
            file=sys.stderr,
        )
        return 130
    ends = ", ".join(f"{n} {t}" for t, n in sorted(st.terminations.items()))
    print(
        f"montecarlo: {st.n_samples} samples ({st.n_reused} reused, {st.n_computed} computed; "
        f"{ends}) in {st.wall_s:.1f} s with {st.executor} -> {out}",
        flush=True,
    )
    for text in st.errors[:5]:
        print(f"montecarlo: {text}", flush=True)
    return 0
