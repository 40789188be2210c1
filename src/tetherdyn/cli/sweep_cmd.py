"""``tetherdyn sweep SWEEP.toml [--out sweep.nc] [--workers N] [--scheduler tcp://host:port]``."""

from __future__ import annotations

import os
import sys


def register(sub) -> None:
    """Add ``tetherdyn sweep`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    p = sub.add_parser(
        "sweep",
        help="run a parameter sweep (grid of scenarios) into one netCDF",
        description="Run the cartesian product of the sweep file's [grid] over its base scenario. "
        "Each finished point is saved in OUT.parts/ at once; rerunning the same "
        "command resumes an interrupted sweep without recomputing finished points.",
    )
    p.add_argument("sweep", help="sweep TOML file")
    p.add_argument(
        "--out",
        help="netCDF output (default: the sweep file's name with .nc, in the current folder)",
    )
    p.add_argument(
        "--workers",
        type=int,
        help="local worker processes (default: CPU count; 1 = in this process)",
    )
    p.add_argument(
        "--scheduler",
        help="serial, processes, or a Dask distributed scheduler address such as "
        "tcp://host:8786 (default: serial for --workers 1, else processes)",
    )
    p.add_argument(
        "--averaging-order",
        type=int,
        choices=[1, 2],
        help="override the base scenario's [propagation] averaging_order (averaged models)",
    )
    p.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress on stderr (default: a line every 5 s in logs, a live line on a terminal)",
    )
    p.set_defaults(func=run)


def run(args) -> int:
    """Run ``tetherdyn sweep`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn sweep`` (``tetherdyn sweep --help``; units in the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        A bad sweep file, output, workers or scheduler.
    """
    from ..workflows.sweep import load_sweep, parts_dir_for, run_sweep

    spec = load_sweep(args.sweep)
    if args.averaging_order is not None:
        import dataclasses

        base = {
            **spec.base,
            "propagation": {
                **spec.base.get("propagation", {}),
                "averaging_order": args.averaging_order,
            },
        }
        spec = dataclasses.replace(spec, base=base)
    from ..io.output_paths import check_output_path, default_output

    out = check_output_path(args.out or default_output(args.sweep, "netcdf"), "netcdf", "--out")
    try:  # SIGTERM arrives as KeyboardInterrupt too (tetherdyn.cli.main)
        _, st = run_sweep(
            spec,
            out,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=not args.no_progress,
            log=lambda m: print(m, flush=True),
        )
    except KeyboardInterrupt:
        parts = parts_dir_for(out)
        try:
            n_kept = sum(1 for f in os.listdir(parts) if f.endswith(".json"))
        except OSError:
            n_kept = 0
        print(
            f"tetherdyn: sweep interrupted; {n_kept} finished point(s) kept in {parts} "
            "(run the same command again to resume)"
            if n_kept
            else "tetherdyn: sweep interrupted before any point finished (nothing to resume)",
            file=sys.stderr,
        )
        return 130
    print(
        f"sweep: {st.n_points} points ({st.n_reused} reused, {st.n_computed} computed, {st.n_errors} errors) "
        f"in {st.wall_s:.1f} s with {st.executor} -> {out}",
        flush=True,
    )
    return 0
