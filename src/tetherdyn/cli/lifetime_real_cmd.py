"""``tetherdyn frozen lifetime --ephemeris de421 --epoch T [--raan-deg O]``: time to impact with
the DE421 Earth and Sun (:func:`tetherdyn.frozen.real.lifetime_real.lifetime_map_real`, triply
averaged, the primary's whole zonal field, tether held along z); one point, or ``--map`` (the
map's NetCDF / CSV, no PNG)."""

from __future__ import annotations

import json
import math

from ..core.errors import InputError


def add_field_option(p) -> None:
    """Add ``--field`` (the zonal J_n and GM of a named lunar field) to a ``frozen`` parser.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The parser (``frozen lifetime`` or ``frozen refine``).
    """
    p.add_argument(
        "--field",
        choices=["lp165p", "grgm1200a"],
        help="the Moon's zonal field J2..JN and GM from this field (N: --zonal-degree, default "
        "7); averaged over the orbit and the Moon's rotation only the zonals remain "
        "(docs/physics.md section 12)",
    )


def add_ephemeris_options(lt) -> None:
    """Add the ``--ephemeris`` options of ``frozen lifetime``.

    Parameters
    ----------
    lt : argparse.ArgumentParser
        The ``frozen lifetime`` parser.
    """
    lt.add_argument(
        "--ephemeris",
        choices=["de421"],
        help="the DE421 Earth and Sun for --epoch (triply averaged real model)",
    )
    lt.add_argument("--epoch", help="ISO 8601 TDB epoch of the start (with --ephemeris)")
    add_field_option(lt)
    lt.add_argument(
        "--zonal-degree", type=int, help="with --field: keep J2..JN of the field (default 7)"
    )
    lt.add_argument(
        "--raan-deg",
        type=float,
        default=0.0,
        help="node at the epoch, Moon mean-equator frame [deg] (with --ephemeris)",
    )


def run_lifetime_real(args, primary) -> int:
    """Run ``frozen lifetime`` with the real perturbers (DE421 Earth and Sun).

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn frozen lifetime`` (units in the option names).
    primary : Primary
        The preset's primary.

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        --ephemeris without --epoch, with --j3 or --model, a non-finite --raan-deg, or not one
        inclination and one length (without --map).
    """
    from ..environment.gravity_field import with_field_zonals
    from ..frozen.real.lifetime_real import lifetime_map_real

    primary = with_field_zonals(primary, args.field, args.zonal_degree)
    if args.epoch is None:
        raise InputError("--ephemeris needs --epoch")
    if args.j3 or args.model != "secular":
        raise InputError("--ephemeris runs its own model (whole zonal field): drop --j3 / --model")
    if not math.isfinite(args.raan_deg):
        raise InputError("--raan-deg must be a finite number")
    if not args.map and (len(args.i_deg) != 1 or len(args.length_km) != 1):
        raise InputError("give one --i-deg and one --length-km (or --map)")
    ds = lifetime_map_real(
        primary,
        args.a_km,
        args.e,
        args.argp_deg,
        args.i_deg,
        args.length_km,
        args.epoch,
        raan_deg=args.raan_deg,
        max_days=args.max_days,
        masses_kg=(args.mass1_kg, args.mass2_kg, args.cable_mass_kg),
    )
    if args.map:
        from ..io.datasets import save_dataset

        files = save_dataset(ds, args.map + ".nc", args.map + ".csv")
        print(json.dumps({"files": files}) if args.json else "wrote " + ", ".join(files))
        return 0
    t = float(ds["lifetime_days"].values[0, 0])
    if args.json:
        print(
            json.dumps(
                {
                    "lifetime_days": None if math.isinf(t) else t,
                    "max_days": args.max_days,
                    "epoch": args.epoch,
                    "ephemeris": args.ephemeris,
                    "field": args.field,
                    "zonal_degree": primary.degree,
                }
            )
        )
    else:
        v = f"> {args.max_days:g}" if math.isinf(t) else f"{t:.3f}"
        print(f"lifetime: {v} days (DE421 Earth + Sun from {args.epoch} TDB)")
    return 0
