"""``tetherdyn precession rate|field|period ...``: precession of the rotation plane (paper section IV).

* ``rate``: precession rate and period of h about the orbit normal for one case;
* ``field``: direction field dphi2/dphi1 on a (phi1, phi2) grid for an inclination (Fig. 3a-c);
* ``period``: attitude period versus the spin period, i.e. versus Omega/n (Fig. 2b).

Data go to CSV (``--csv``) or netCDF (``--out``); ``--plot`` writes a PNG (:mod:`tetherdyn.plotting`).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..core.errors import InputError


def register(sub) -> None:
    """Add ``tetherdyn precession`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    p = sub.add_parser(
        "precession",
        help="precession of the tether's rotation plane (rates, fields, periods)",
        description="Attitude analysis of the averaged attitude equations (paper section IV).",
    )
    ps = p.add_subparsers(dest="precession_command", metavar="WHAT")

    def common(q):
        q.add_argument("--preset", default="moon", help="primary preset (default moon)")
        q.add_argument(
            "--primary", dest="preset", default=argparse.SUPPRESS, help=argparse.SUPPRESS
        )  # deprecated alias of --preset
        q.add_argument("--a-km", type=float, default=3476.0, help="semi-major axis [km]")
        q.add_argument("--e", type=float, default=0.1, help="eccentricity")
        q.add_argument("--i-deg", type=float, default=51.601812, help="inclination [deg]")
        q.add_argument("--raan-deg", type=float, default=0.0, help="node [deg]")
        q.add_argument("--csv", help="CSV output (.csv)")
        q.add_argument("--out", help="netCDF output (.nc; the figure is --plot)")
        q.add_argument("--plot", help="PNG plot (.png)")

    r = ps.add_parser("rate", help="precession rate and period for one case")
    common(r)
    r.add_argument("--spin-period-s", type=float, default=600.0, help="tether spin period [s]")
    r.add_argument(
        "--phi1-deg", type=float, default=0.0, help="Tait-Bryan angle phi1 of the spin axis [deg]"
    )
    r.add_argument(
        "--phi2-deg", type=float, default=0.0, help="Tait-Bryan angle phi2 of the spin axis [deg]"
    )
    _order_option(r)
    r.set_defaults(func=run_rate)
    f = ps.add_parser("field", help="direction field dphi2/dphi1 (Fig. 3)")
    common(f)
    f.add_argument("--n", type=int, default=41, help="grid points per axis")
    f.set_defaults(func=run_field)
    q = ps.add_parser("period", help="attitude period versus spin period (Fig. 2b)")
    common(q)
    q.add_argument(
        "--phi1-deg", type=float, default=0.0, help="Tait-Bryan angle phi1 of the spin axis [deg]"
    )
    q.add_argument(
        "--phi2-deg", type=float, default=0.0, help="Tait-Bryan angle phi2 of the spin axis [deg]"
    )
    q.add_argument("--spin-period-min-s", type=float, default=60.0, help="shortest spin period [s]")
    q.add_argument(
        "--spin-period-max-s", type=float, default=1200.0, help="longest spin period [s]"
    )
    q.add_argument("--n", type=int, default=20, help="number of spin periods")
    _order_option(q)
    q.set_defaults(func=run_period)
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])


#: most spin periods of ``precession period --averaging-order 2`` (one integration each)
ORDER2_MAX_PERIODS = 2000


def _order_option(q) -> None:
    q.add_argument(
        "--averaging-order",
        type=int,
        choices=(1, 2),
        default=1,
        help="1 (default): the paper's closed form, eqs. 7-8; 2: the second-order attitude "
        "equation integrated on the fixed orbit (tetherdyn.models.averaged.attitude_period)",
    )
    q.add_argument(
        "--argp-deg",
        type=float,
        default=90.0,
        help="argument of periapsis [deg] (order 2 with e > 0 only; default 90)",
    )


def _period_o2(args, pr, spin_period_s: float) -> float:
    """The order-2 attitude period [s] (:func:`tetherdyn.models.averaged.attitude_period.attitude_period_s`)."""
    from ..models.averaged.attitude_period import attitude_period_s

    if not math.isfinite(args.argp_deg):
        raise InputError("--argp-deg must be finite")
    return attitude_period_s(
        pr,
        args.a_km,
        args.e,
        math.radians(args.i_deg),
        math.radians(args.raan_deg),
        math.radians(args.phi1_deg),
        math.radians(args.phi2_deg),
        spin_period_s,
        2,
        math.radians(args.argp_deg),
    )


def _orbit(args):
    from ..environment.bodies import primary_preset

    pr = primary_preset(args.preset)
    for name in ("a_km", "e", "i_deg", "raan_deg"):
        if not math.isfinite(getattr(args, name)):
            raise InputError(f"--{name.replace('_', '-')} must be finite")
    if args.a_km <= pr.radius_km:
        raise InputError(f"--a-km must exceed the radius of {pr.name} ({pr.radius_km} km)")
    if not (0 <= args.e < 1):
        raise InputError("--e must satisfy 0 <= e < 1")
    if not (0 <= args.i_deg <= 180):
        raise InputError("--i-deg must lie in [0, 180]")
    n = math.sqrt(pr.mu_km3_s2 / args.a_km**3)
    return pr, n


def _check_out(args):
    from ..io.output_paths import check_distinct, check_output_path

    for path, fmt, opt in (
        (args.csv, "csv", "--csv"),
        (args.out, "netcdf", "--out"),
        (args.plot, "png", "--plot"),
    ):
        if path is not None:
            check_output_path(path, fmt, opt)
    check_distinct(args.csv, args.out, args.plot)


def _write(args, columns: dict, attrs: dict, dims=None):
    import xarray as xr

    from ..io.datasets import save_dataset

    if dims is None:
        ds = xr.Dataset({k: ("row", np.ravel(v)) for k, v in columns.items()}, attrs=attrs)
    else:
        ds = xr.Dataset(
            {k: (dims, v) for k, v in columns.items() if np.ndim(v) == len(dims)}, attrs=attrs
        )
    save_dataset(ds, args.out, args.csv)


def _axes():
    from ..plotting import new_figure

    fig = new_figure((6.4, 4.8))
    return fig, fig.subplots()


def _save_plot(fig, path) -> None:
    from ..plotting import save_figure

    save_figure(fig, path, dpi=100)


def _spin(period, args, option: str = "--spin-period-s"):
    """Omega_perp of a spin period, by the rules of a scenario's spin (core.validation: the
    period's range, and a cable taut at periapsis, where the averaging holds)."""
    from ..core.validation import check_limit, check_spin_rate
    from ..environment.bodies import primary_preset

    check_limit("spin_period_s", period, option)
    om = 2 * math.pi / period
    check_spin_rate(primary_preset(args.preset).mu_km3_s2, args.a_km, args.e, om, option)
    return om


def run_rate(args) -> int:
    """Run ``tetherdyn precession rate`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn precession rate`` (``tetherdyn precession rate --help``; units in the
        option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        A bad orbit, spin or output.
    """
    from ..models import precession as pc

    pr, n = _orbit(args)
    _check_out(args)
    om = _spin(args.spin_period_s, args)
    i, O = math.radians(args.i_deg), math.radians(args.raan_deg)
    p1, p2 = math.radians(args.phi1_deg), math.radians(args.phi2_deg)
    cphi = float(pc.cos_precession_angle(p1, p2, i, O))
    if args.averaging_order == 2:
        if args.plot:
            raise InputError("--plot draws the paper's first-order angles: use --averaging-order 1")
        per = _period_o2(args, pr, args.spin_period_s)
        cols2 = {
            "n_over_omega": n / om,
            "cos_Phi": cphi,
            # the sense of the first-order rate (eq. 7): the second-order terms do not turn it
            "rate_rad_s": math.copysign(2 * math.pi / per, pc.precession_rate(n, om, cphi, args.e)),
            "period_s": per,
            "period_days": per / 86400,
            "averaging_order": 2,
        }
        print(", ".join(f"{k} = {v:.6g}" for k, v in cols2.items()))
        _write(
            args,
            {k: np.array([v]) for k, v in cols2.items()},
            {"title": "tetherdyn precession rate (averaging order 2: mean rate 2 pi / period)"},
        )
        return 0
    rate = float(pc.precession_rate(n, om, cphi, args.e))
    per = float(pc.precession_period(n, om, cphi, args.e))
    d1, d2, _ = pc.tait_bryan_rates(p1, p2, i, O, args.e, n / om)
    cols = {
        "n_over_omega": n / om,
        "cos_Phi": cphi,
        "rate_rad_s": rate,
        "period_s": per,
        "period_days": per / 86400,
        "dphi1_dtau": float(d1),
        "dphi2_dtau": float(d2),
    }
    print(", ".join(f"{k} = {v:.6g}" for k, v in cols.items()))
    _write(
        args, {k: np.array([v]) for k, v in cols.items()}, {"title": "tetherdyn precession rate"}
    )
    if args.plot:
        tau = np.linspace(0, 2 * abs(per) * n if math.isfinite(per) else 100.0, 400)
        from scipy.integrate import solve_ivp

        sol = solve_ivp(
            lambda t, y: pc.tait_bryan_rates(y[0], y[1], i, O, args.e, n / om)[:2],
            (0, tau[-1]),
            [p1, p2],
            t_eval=tau,
            rtol=1e-10,
            atol=1e-12,
        )
        fig, ax = _axes()
        ax.plot(sol.t / n / 86400, np.degrees(sol.y[0]), label="phi1")
        ax.plot(sol.t / n / 86400, np.degrees(sol.y[1]), label="phi2")
        ax.set_xlabel("time [days]")
        ax.set_ylabel("angle [deg]")
        ax.legend()
        _save_plot(fig, args.plot)
    return 0


def run_field(args) -> int:
    """Run ``tetherdyn precession field`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn precession field`` (``tetherdyn precession field --help``; units in
        the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        A bad orbit, grid or output.
    """
    from ..models import precession as pc

    _orbit(args)
    _check_out(args)
    if args.n < 3 or args.n > 2001:
        raise InputError("--n must lie in [3, 2001]")
    g1 = np.linspace(-math.pi, math.pi, args.n)
    g2 = np.linspace(-0.45 * math.pi, 0.45 * math.pi, args.n)
    P1, P2 = np.meshgrid(g1, g2, indexing="ij")
    i, O = math.radians(args.i_deg), math.radians(args.raan_deg)
    d1, d2, slope = pc.direction_field(i, P1, P2, O, args.e)
    cols = {
        "phi1_rad": P1,
        "phi2_rad": P2,
        "dphi1": d1,
        "dphi2": d2,
        "slope": slope,
        "cos_Phi": pc.cos_precession_angle(P1, P2, i, O),
    }
    _write(
        args,
        cols,
        {"title": "tetherdyn precession direction field", "i_deg": args.i_deg},
        dims=("phi1", "phi2"),
    )
    if args.plot:
        fig, ax = _axes()
        m = np.hypot(d1, d2)
        m = np.where(m > 0, m, 1.0)
        ax.quiver(
            np.degrees(P1), np.degrees(P2), d1 / m, d2 / m, angles="xy", pivot="mid", scale=60
        )
        ax.contour(np.degrees(P1), np.degrees(P2), cols["cos_Phi"], levels=11, linewidths=0.6)
        ax.set_xlabel("phi1 [deg]")
        ax.set_ylabel("phi2 [deg]")
        ax.set_title(f"dphi2/dphi1, i = {args.i_deg:g} deg")
        _save_plot(fig, args.plot)
    print(f"direction field on {args.n} x {args.n} grid, i = {args.i_deg:g} deg")
    return 0


def run_period(args) -> int:
    """Run ``tetherdyn precession period`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn precession period`` (``tetherdyn precession period --help``; units in
        the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        A bad orbit, spin or output.
    """
    from ..models import precession as pc

    _, n = _orbit(args)
    _check_out(args)
    if args.n < 2 or args.n > 100000:
        raise InputError("--n must lie in [2, 100000]")
    lo, hi = args.spin_period_min_s, args.spin_period_max_s
    _spin(lo, args, "--spin-period-min-s"), _spin(hi, args, "--spin-period-max-s")
    if lo >= hi:
        raise InputError("--spin-period-min-s must be below --spin-period-max-s")
    i, O = math.radians(args.i_deg), math.radians(args.raan_deg)
    cphi = float(
        pc.cos_precession_angle(math.radians(args.phi1_deg), math.radians(args.phi2_deg), i, O)
    )
    P = np.linspace(lo, hi, args.n)
    om = 2 * np.pi / P
    if args.averaging_order == 2:
        from ..core.validation import check_count

        # one integration per spin period (~10 ms each): keep a run within ~20 s
        check_count(args.n, ORDER2_MAX_PERIODS, "spin periods at --averaging-order 2", "lower --n")
        pr = _orbit(args)[0]
        per = np.array([_period_o2(args, pr, float(x)) for x in P])
    else:
        per = pc.precession_period(n, om, cphi, args.e)
    cols = {
        "spin_period_s": P,
        "omega_over_n": om / n,
        "attitude_period_days": per / 86400,
        "attitude_period_orbits": per * n / (2 * np.pi),
    }
    _write(
        args,
        cols,
        {
            "title": "tetherdyn attitude period vs spin rate",
            "cos_Phi": cphi,
            "averaging_order": args.averaging_order,
        },
    )
    if args.plot:
        fig, ax = _axes()
        ax.plot(om / n, per / 86400)
        ax.set_xlabel("Omega_perp / n")
        ax.set_ylabel("attitude period [days]")
        _save_plot(fig, args.plot)
    print(
        f"attitude period from {per[-1] / 86400:.3g} to {per[0] / 86400:.3g} days (cos Phi = {cphi:.4g})"
    )
    return 0
