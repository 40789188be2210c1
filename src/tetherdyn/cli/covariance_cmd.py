"""``tetherdyn covariance SCENARIO --dispersions DISP.toml --out COV.nc``: linear covariance."""

from __future__ import annotations


def register(sub) -> None:
    """Add ``tetherdyn covariance`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    p = sub.add_parser(
        "covariance",
        help="linear covariance of the injection errors (full model, variational equations)",
        description="Propagate the dispersion file's injection covariance (or the OPM start's) "
        "with the state transition matrix of the full model's variational equations; write it "
        "on the output grid in the integration frame and in RTN.",
    )
    p.add_argument("scenario", metavar="SCENARIO", help="scenario TOML file (full model)")
    p.add_argument("--dispersions", required=True, metavar="DISP.toml", help="dispersion TOML file")
    p.add_argument("--out", required=True, metavar="COV.nc", help="netCDF output")
    p.set_defaults(func=run)


def run(args) -> int:
    """Run ``tetherdyn covariance`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn covariance``.

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        A bad scenario, dispersion file or output.
    """
    from ..io.output_paths import check_output_path
    from ..workflows.covariance import linear_covariance, write_covariance
    from ..workflows.dispersions import load_dispersions
    from ..workflows.scenario import load

    out = check_output_path(args.out, "netcdf", "--out")
    spec = load_dispersions(args.dispersions)
    ds = linear_covariance(load(args.scenario), spec)
    write_covariance(ds, out)
    s = ds["sigma_rtn"].values[-1]
    print(
        f"covariance: {ds.sizes['time']} times, termination {ds.attrs['termination']}; at "
        f"t = {ds['time'].values[-1] / 86400:.4g} d 1-sigma R, T, N = {s[0]:.4g}, {s[1]:.4g}, "
        f"{s[2]:.4g} km -> {out}",
        flush=True,
    )
    return 0
