"""``tetherdyn propagate SCENARIO.toml [--out run.nc] [--csv run.csv] [--oem run.oem]``."""

from __future__ import annotations

import os
import sys

from ..output_paths import check_distinct, check_output_path, default_output


def register(sub) -> None:
    p = sub.add_parser("propagate", help="propagate a scenario (full or averaged model)",
                       description="Propagate the scenario file with the model it names and write the results.")
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument("--out", help="netCDF output (default: the scenario's name with .nc, in the current folder)")
    p.add_argument("--csv", help="CSV output (full double precision)")
    p.add_argument("--oem", help="CCSDS OEM 2.0 (KVN) ephemeris output")
    p.add_argument("--oem-frame", choices=["native", "icrf"], default="native",
                   help="OEM axes: the primary's mean-equator frame as integrated (native, default) or "
                        "rotated to ICRF with the body's IAU mean pole (for Orekit/GMAT)")
    p.add_argument("--model", help="override [propagation] model")
    p.add_argument("--duration-days", type=float, help="override [propagation] duration_days")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--overwrite", action="store_true",
                   help="let an interrupted run replace complete earlier outputs (default: it writes "
                        "NAME.interrupted.EXT beside them)")
    p.set_defaults(func=run)


def _interrupted_name(path: str) -> str:
    stem, ext = os.path.splitext(path)
    return f"{stem}.interrupted{ext}"


def run(args) -> int:
    from .. import interrupts
    from .. import scenario as scn
    from ..outputs import write_set
    from ..runner import run_scenario

    sc = scn.load(args.scenario)
    if args.model:
        sc = sc.with_value("propagation.model", args.model)
    if args.duration_days is not None:
        sc = sc.with_value("propagation.duration_days", args.duration_days)
    targets = {"netcdf": check_output_path(args.out or default_output(args.scenario, "netcdf"), "netcdf", "--out")}
    if args.csv:
        targets["csv"] = check_output_path(args.csv, "csv", "--csv")
    if args.oem:
        targets["oem"] = check_output_path(args.oem, "oem", "--oem")
    check_distinct(*targets.values())
    tr = run_scenario(sc, progress=not args.no_progress and sys.stderr.isatty())
    interrupted = tr.termination == "interrupted"
    if interrupted and not args.overwrite and any(os.path.exists(p) for p in targets.values()):
        # never replace complete earlier results with a partial run
        targets = {k: _interrupted_name(p) for k, p in targets.items()}
    frame = "ICRF" if args.oem_frame == "icrf" else "native"

    def oem_writer(tmp):
        from ..oem import write_oem

        write_oem(tr, tmp, frame=frame)

    writers = {"netcdf": tr.to_netcdf, "csv": tr.to_csv, "oem": oem_writer}
    written = write_set([(p, writers[k], False, True) for k, p in targets.items()])
    late_signal = interrupts.take_pending()
    msg = (f"{sc.propagation.model}: {len(tr)} samples to t = {tr.t_s[-1]:.1f} s, termination: {tr.termination}"
           + (f", steps: {tr.stats['nsteps']}" if "nsteps" in tr.stats else
              f", RHS evaluations: {tr.stats.get('nfev', '?')}")
           + f", wall: {tr.stats.get('wall_s', float('nan')):.2f} s -> {', '.join(written)}")
    print(msg, flush=True)
    if interrupted or late_signal:
        what = ("the samples computed so far" if interrupted else "the complete run")
        print(f"tetherdyn: interrupted; {what} were written to {', '.join(written)}", file=sys.stderr)
        return 130
    return 0
