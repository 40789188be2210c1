"""``tetherdyn propagate``: run a scenario; write netCDF, CSV, CCSDS OEM/AEM and a SPICE SPK.

Usage: ``tetherdyn propagate S.toml --oem F.oem --aem F.aem --spk F.bsp`` (any subset, with
``--out F.nc`` and ``--csv F.csv``). Every output path is checked before the run, and the files of
one run are committed together (:func:`tetherdyn.io.atomic.write_set`): all of them or none."""

from __future__ import annotations

import os
import sys

from ..core.options import MODELS
from ..io.output_paths import check_distinct, check_output_path, default_output


def register(sub) -> None:
    """Add ``tetherdyn propagate`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    p = sub.add_parser(
        "propagate",
        help="propagate a scenario (full or averaged model)",
        description="Propagate the scenario file with the model it names and write the results.",
    )
    p.add_argument("scenario", help="scenario TOML file")
    p.add_argument(
        "--out", help="netCDF output (default: the scenario's name with .nc, in the current folder)"
    )
    p.add_argument("--csv", help="CSV output (full double precision)")
    p.add_argument("--oem", help="CCSDS OEM 2.0 (KVN) ephemeris output")
    p.add_argument(
        "--aem", help="CCSDS AEM 1.0 (KVN) attitude: rod direction and spin axis (full model)"
    )
    p.add_argument(
        "--spk",
        help="SPICE SPK kernel (type 13) of the centre of mass: object -10001, "
        "centre the primary (Moon 301), frame J2000 = ICRF axes",
    )
    p.add_argument(
        "--oem-frame",
        choices=["icrf", "native"],
        default="icrf",
        help="OEM/AEM axes: ICRF centred on the primary (default; Orekit, GMAT, SPICE "
        "resolve it) or the primary's mean-equator frame as integrated (native, "
        "not a CCSDS frame name)",
    )
    p.add_argument(
        "--model", choices=MODELS, help="override [propagation] model (the models of the registry)"
    )
    p.add_argument("--duration-days", type=float, help="override [propagation] duration_days")
    p.add_argument(
        "--averaging-order",
        type=int,
        choices=[1, 2],
        help="override [propagation] averaging_order (averaged models: 1 = the paper's, "
        "2 = spin axis to second order in n/Omega_perp)",
    )
    p.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress on stderr (default: a line every 5 s in logs, a live line on a terminal)",
    )
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="let an interrupted run replace complete earlier outputs (default: it writes "
        "NAME.interrupted.EXT beside them)",
    )
    p.set_defaults(func=run)


def _interrupted_name(path: str) -> str:
    stem, ext = os.path.splitext(path)
    return f"{stem}.interrupted{ext}"


def run(args) -> int:
    """Run ``tetherdyn propagate`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn propagate`` (``tetherdyn propagate --help``; units in the option
        names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        A bad scenario or output path, or an export the run cannot make (e.g. --spk without a NAIF
        id).
    """
    from ..core import interrupts
    from ..workflows import scenario as scn
    from ..workflows.runner import run_scenario

    sc = scn.load(args.scenario)
    if args.model:
        sc = sc.with_value("propagation.model", args.model)
    if args.averaging_order is not None:
        sc = sc.with_value("propagation.averaging_order", args.averaging_order)
    if args.duration_days is not None:
        sc = sc.with_value("propagation.duration_days", args.duration_days)
    targets = {
        "netcdf": check_output_path(
            args.out or default_output(args.scenario, "netcdf"), "netcdf", "--out"
        )
    }
    for fmt in ("csv", "oem", "aem", "spk"):
        if getattr(args, fmt):
            targets[fmt] = check_output_path(getattr(args, fmt), fmt, f"--{fmt}")
    check_distinct(*targets.values())
    _check_exports(args, sc)
    tr = run_scenario(sc, progress=not args.no_progress)
    interrupted = tr.termination == "interrupted"
    if interrupted and not args.overwrite and any(os.path.exists(p) for p in targets.values()):
        # never replace complete earlier results with a partial run
        targets = {k: _interrupted_name(p) for k, p in targets.items()}
    frame = "ICRF" if args.oem_frame == "icrf" else "native"
    from ..io.formats import write_trajectory_files

    written = write_trajectory_files(
        tr, targets, options={"oem": {"frame": frame}, "aem": {"frame": frame}}
    )
    late_signal = interrupts.take_pending()
    slack = ""
    if tr.line is not None:
        slack = (
            f", slack: {tr.stats['slack_switches']} times, {tr.stats['slack_time_s']:.4g} "
            f"segment-s in {tr.stats['slack_segments']} of {tr.line.beads + 1} segments"
        )
    msg = (
        f"{tr.model}: {len(tr)} samples to t = {tr.t_s[-1]:.1f} s "
        f"({tr.date_tdb(tr.t_s[-1])} TDB; t = 0 is {tr.date_tdb(0.0)} TDB), "
        f"termination: {tr.termination}{slack}"
        + (
            f", steps: {tr.stats['nsteps']}"
            if "nsteps" in tr.stats
            else f", RHS evaluations: {tr.stats.get('nfev', '?')}"
        )
        + f", wall: {tr.stats.get('wall_s', float('nan')):.2f} s -> {', '.join(written)}"
    )
    print(msg, flush=True)
    if interrupted or late_signal:
        what = "the samples computed so far" if interrupted else "the complete run"
        print(
            f"tetherdyn: interrupted; {what} were written to {', '.join(written)}", file=sys.stderr
        )
        return 130
    return 0


def _check_exports(args, sc) -> None:
    """Refuse, before the run, an export the scenario cannot give (AEM without a rod phase, SPK of a
    primary without a NAIF id)."""
    from ..core.errors import InputError
    from ..io.spk import NAIF_IDS
    from ..workflows.runner import model_of

    if args.aem and (model_of(sc) not in ("full", "elastic") or sc.make_tether() is None):
        raise InputError(
            "--aem needs the rod's phase: the full model with a [tether] "
            f"(this run: {sc.propagation.model}{'' if sc.make_tether() else ', point mass'})"
        )
    if args.spk and sc.primary.name.lower() not in NAIF_IDS:
        raise InputError(f"--spk: no NAIF id for the primary {sc.primary.name!r}")
