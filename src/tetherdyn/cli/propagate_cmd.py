"""``tetherdyn propagate SCENARIO.toml [--out run.nc] [--csv run.csv] [--oem run.oem]``."""

from __future__ import annotations

import sys

from ..outputs import require_output_dirs


def register(sub) -> None:
    p = sub.add_parser("propagate", help="propagate a scenario (full or averaged model)",
                       description="Propagate the scenario file with the model it names and write the results.")
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--out", help="netCDF output (default: SCENARIO with .nc)")
    p.add_argument("--csv", help="CSV output (full double precision)")
    p.add_argument("--oem", help="CCSDS OEM 2.0 (KVN) ephemeris output")
    p.add_argument("--oem-frame", choices=["native", "icrf"], default="native",
                   help="OEM axes: the primary's mean-equator frame as integrated (native, default) or "
                        "rotated to ICRF with the body's IAU mean pole (for Orekit/GMAT)")
    p.add_argument("--model", help="override [propagation] model")
    p.add_argument("--duration-days", type=float, help="override [propagation] duration_days")
    p.add_argument("--averaging-order", type=int, choices=[1, 2],
                   help="override [propagation] averaging_order (averaged models: 1 = the paper's, "
                        "2 = spin axis to second order in n/Omega_perp)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args) -> int:
    import os

    from .. import scenario as scn
    from ..runner import run_scenario

    sc = scn.load(args.scenario)
    if args.model:
        sc = sc.with_value("propagation.model", args.model)
    if args.averaging_order is not None:
        sc = sc.with_value("propagation.averaging_order", args.averaging_order)
    if args.duration_days is not None:
        sc = sc.with_value("propagation.duration_days", args.duration_days)
    out = args.out or os.path.splitext(args.scenario)[0] + ".nc"
    require_output_dirs(out, args.csv, args.oem)
    tr = run_scenario(sc, progress=not args.no_progress and sys.stderr.isatty())
    tr.to_netcdf(out)
    if args.csv:
        tr.to_csv(args.csv)
    if args.oem:
        from ..oem import write_oem

        write_oem(tr, args.oem, frame="ICRF" if args.oem_frame == "icrf" else "native")
    msg = (f"{sc.propagation.model}: {len(tr)} samples to t = {tr.t_s[-1]:.1f} s, termination: {tr.termination}"
           + (f", steps: {tr.stats['nsteps']}" if "nsteps" in tr.stats else
              f", RHS evaluations: {tr.stats.get('nfev', '?')}")
           + f", wall: {tr.stats.get('wall_s', float('nan')):.2f} s -> {out}")
    print(msg)
    if tr.termination == "interrupted":
        print("tetherdyn: interrupted; the samples computed so far were written", file=sys.stderr)
        return 130
    return 0
