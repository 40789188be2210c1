"""``tetherdyn plot RUN.nc [--out RUN.png]``: quick-look of a run (elements, spin axis, tension),
or of a Monte Carlo file (percentile bands, histograms, the frozen share)."""

from __future__ import annotations

import os


def register(sub) -> None:
    """Add ``tetherdyn plot`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    p = sub.add_parser(
        "plot",
        help="quick-look PNG of a run file or of a Monte Carlo file",
        description="Draw the osculating (and mean) elements, the spin axis angles phi1, phi2 "
        "and the cable tensions of a netCDF run file written by `tetherdyn propagate`; or, "
        "for a file of `tetherdyn montecarlo`, the 5/50/95 % bands of e, omega, i and the "
        "periapsis altitude against time, histograms of max |<e> - e_design|, "
        "max |<omega> - omega_design| and the lifetime, and the share of samples that stay "
        "frozen.",
    )
    p.add_argument(
        "run",
        metavar="RUN.nc",
        help="netCDF file from `tetherdyn propagate` or `tetherdyn montecarlo`",
    )
    p.add_argument(
        "--out", help="image file, .png/.pdf/.svg (default: RUN.png in the current folder)"
    )
    p.set_defaults(func=run)


def run(args) -> int:
    """Run ``tetherdyn plot`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn plot`` (``tetherdyn plot --help``; units in the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        An image name without .png, .pdf or .svg, a folder as output, or a file that is not a run.
    """
    from ..core.errors import InputError
    from ..io.atomic import require_output_dirs
    from ..plotting.montecarlo import plot_montecarlo
    from ..plotting.run import open_netcdf, plot_run
    from ..workflows.montecarlo_stats import is_montecarlo_file, summarise_montecarlo

    out = args.out or os.path.splitext(os.path.basename(args.run))[0] + ".png"
    if os.path.splitext(out)[1].lower() not in (".png", ".pdf", ".svg"):
        raise InputError(f"--out {out}: the image must end in .png, .pdf or .svg")
    if os.path.isdir(out):
        raise InputError(f"--out {out} is a folder; give a file name")
    require_output_dirs(out)
    with open_netcdf(args.run) as ds:
        summary = summarise_montecarlo(ds) if is_montecarlo_file(ds) else None
    if summary is None:
        plot_run(args.run, out)
        print(f"wrote {out}")
        return 0
    plot_montecarlo(summary, out, os.path.basename(args.run))
    print(
        f"wrote {out}: {summary.n_samples} samples, {100 * summary.frozen_share:.1f} % stay "
        f"frozen (|<e> - {summary.e_design:.6g}| < {summary.e_tol:g} and |<omega> - "
        f"{summary.argp_design_deg:.6g}| < {summary.argp_tol_deg:g} deg)"
    )
    return 0
