"""``tetherdyn frozen refine``: the doubly averaged frozen orbit and its flyable start.

    tetherdyn frozen refine --argp-deg {0,90,180,270} --a-km A --e E --length-km L [--preset P]
        [--zonal-degree N] [--mass1-kg M1 --mass2-kg M2 --cable-mass-kg MC] [--spin-period-s S]
        [--attitude held|orbit-plane] [--json] [--full-model [--full-model-periods N]]
        [--scenario-out FILE --duration-days D --output-step-s DT]
        [--ephemeris de421 --epoch T --duration-days D [--raan-deg O] [--bodies earth,sun]]

The unknown is i (:mod:`tetherdyn.frozen.refine.periodic`); the osculating start comes from
:mod:`tetherdyn.frozen.refine.flyable`, corrected in the full model with ``--full-model``
(:mod:`tetherdyn.frozen.refine.full_refine`). No frozen orbit: one line, exit 2 (InputError).
With ``--ephemeris de421`` the idealised orbit is then refined for the mission window
[T, T + D] with the DE421 Earth and Sun (:mod:`tetherdyn.frozen.real.window`); JSON gets ``window``,
and ``--scenario-out`` writes the window start's scenario with the DE421 bodies from T.
The work is :func:`tetherdyn.workflows.frozen_design.frozen_design`, the Python door with the
same options; this module parses and prints.
"""

from __future__ import annotations

import argparse
import json

from ..core.errors import InputError
from ..io.atomic import require_output_dirs


def register_refine(fs, common) -> None:
    """Add ``refine`` to the ``frozen`` sub-parsers.

    Parameters
    ----------
    fs : argparse._SubParsersAction
        The subparsers of ``tetherdyn frozen``.
    common : Callable
        Adds the options shared by the ``frozen`` subcommands to a parser.
    """
    r = fs.add_parser(
        "refine",
        help="frozen orbit of the doubly averaged problem (periodic orbit) + flyable start",
        description="Refined frozen orbit: a periodic orbit of the doubly averaged model "
        "whose means "
        "over one perturber period are the design; the unknown is i.",
    )
    common(r)
    r.add_argument("--a-km", type=float, required=True, help="mean semi-major axis [km]")
    r.add_argument(
        "--e",
        type=float,
        required=True,
        help="design eccentricity (mean over one perturber period)",
    )
    r.add_argument(
        "--length-km", type=float, required=True, help="tether length L [km] (0: point mass)"
    )
    r.add_argument(
        "--zonal-degree",
        type=int,
        help="keep J2..JN (2: J2 alone, the paper's model; default: the preset's whole field)",
    )
    r.add_argument(
        "--spin-period-s", type=float, default=600.0, help="spin period [s] (default 600)"
    )
    r.add_argument(
        "--attitude",
        choices=["held", "orbit-plane"],
        default="held",
        help="held: spin axis held along z; orbit-plane: spin axis along the orbit normal, free",
    )
    r.add_argument(
        "--scenario-out",
        help="write a `tetherdyn propagate` full-model scenario (TOML) from the start "
        "(with --ephemeris: the window start, DE421 bodies, the window's duration)",
    )
    r.add_argument(
        "--full-model",
        action="store_true",
        help="correct the start in the full model itself (shooting on its one-orbit means "
        "over two perturber periods, tetherdyn.frozen.refine.full_refine): needed where the doubly "
        "averaged model's missing (n_p/n)^2 terms matter (Europa, Ganymede); costs ~12 "
        "full-model runs of two perturber periods (seconds at Europa, ~30 s at the Moon)",
    )
    r.add_argument(
        "--full-model-periods",
        type=int,
        help="with --full-model: perturber periods the shooting closes over (integer >= 2, "
        "default 2); more periods hold a slow libration better (Europa a = 2R: 11, "
        "docs/frozen.md) at a cost growing with the number",
    )
    r.add_argument("--duration-days", type=float, help="scenario duration [days]")
    r.add_argument("--output-step-s", type=float, help="scenario output step [s]")
    r.add_argument(
        "--ephemeris",
        choices=["de421"],
        help="refine for a mission window with the DE421 Earth and Sun "
        "(needs --epoch and --duration-days, the window)",
    )
    r.add_argument("--epoch", help="window start, ISO 8601 TDB (with --ephemeris)")
    r.add_argument(
        "--raan-deg",
        type=float,
        default=0.0,
        help="mean node at the epoch, Moon mean-equator frame [deg] (with --ephemeris)",
    )
    r.add_argument(
        "--bodies",
        default="earth,sun",
        help="DE421 bodies, comma separated (with --ephemeris; default earth,sun)",
    )
    from .lifetime_real_cmd import add_field_option

    add_field_option(r)
    from .tether_cmd import add_cable_options

    add_cable_options(r)
    r.set_defaults(func=run_refine)


def design_of(args: argparse.Namespace):
    """The :class:`~tetherdyn.workflows.frozen_design.FrozenDesign` of ``frozen refine``'s options.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn frozen refine`` (units in the option names).

    Returns
    -------
    FrozenDesign
        From :func:`tetherdyn.workflows.frozen_design.frozen_design`, the door these options
        mirror (same names and units).
    """
    from ..workflows.frozen_design import frozen_design

    window = {}
    if args.ephemeris:  # --duration-days is the window here (and the scenario's length)
        window = dict(
            ephemeris=args.ephemeris, duration_days=args.duration_days, bodies=args.bodies
        )
    return frozen_design(
        a_km=args.a_km,
        e=args.e,
        argp_deg=args.argp_deg,
        length_km=args.length_km,
        preset=args.preset,
        perturber=args.perturber,
        zonal_degree=args.zonal_degree,
        mass1_kg=args.mass1_kg,
        mass2_kg=args.mass2_kg,
        cable_mass_kg=args.cable_mass_kg,
        spin_period_s=args.spin_period_s,
        attitude=args.attitude,
        full_model=args.full_model,
        full_model_periods=args.full_model_periods,
        epoch=args.epoch,
        raan_deg=args.raan_deg,
        material=args.material,
        young_modulus_gpa=args.young_modulus_gpa,
        density_kg_m3=args.density_kg_m3,
        diameter_mm=args.diameter_mm,
        field=args.field,
        **window,
    )


def run_refine(args) -> int:
    """Run ``tetherdyn frozen refine`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn frozen refine``.

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        --scenario-out without --duration-days and --output-step-s, or a bad option
        (:func:`tetherdyn.workflows.frozen_design.frozen_design`).
    """
    if args.scenario_out is not None:
        if args.duration_days is None or args.output_step_s is None:
            raise InputError("--scenario-out needs --duration-days and --output-step-s")
        require_output_dirs(args.scenario_out)
    design = design_of(args)
    out = design.to_json()
    if args.scenario_out is not None:
        design.scenario(args.duration_days, args.output_step_s).save(args.scenario_out)
        out["scenario_out"] = args.scenario_out
    if args.json:
        print(json.dumps(out))
        return 0
    print(design.summary())
    if args.scenario_out is not None:
        print(f"  wrote {args.scenario_out}")
    return 0
