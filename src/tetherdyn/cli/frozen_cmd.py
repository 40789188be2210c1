"""``tetherdyn frozen {solve,locus,find,design,lifetime,refine}``: frozen orbits with the tether length as a knob.

``solve`` takes exactly three of --a-km, --e, --i-deg, --length-km and prints every
solution of the fourth (``--json``: one JSON object, the unknown's key holds a list).
"""

from __future__ import annotations

import argparse
import json
import math

from ..core.errors import InputError
from ..io.output_paths import check_output_prefix


def _common(p: argparse.ArgumentParser, argp: bool = True) -> None:
    if argp:
        p.add_argument(
            "--argp-deg",
            type=float,
            required=True,
            choices=[0.0, 90.0, 180.0, 270.0],
            help="family: argument of periapsis 0/180 (omega = 0, pi) or 90/270 (omega = pi/2, 3pi/2)",
        )
    p.add_argument(
        "--preset", default="moon", help="primary preset (default moon, with its default perturber)"
    )
    p.add_argument("--perturber", default="default", help="perturber preset or 'none'")
    p.add_argument("--mass1-kg", type=float, default=500.0, help="end mass m1 [kg] (default 500)")
    p.add_argument("--mass2-kg", type=float, default=500.0, help="end mass m2 [kg] (default 500)")
    p.add_argument("--cable-mass-kg", type=float, default=0.0, help="cable mass [kg] (default 0)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def register(sub) -> None:
    """Add ``tetherdyn frozen`` to the subparsers ``sub``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subparsers of the ``tetherdyn`` parser (:func:`tetherdyn.cli.build_parser`).
    """
    p = sub.add_parser(
        "frozen",
        help="frozen orbits (families, loci, finder, design, lifetime)",
        description="Frozen orbits of the triply averaged problem with the tether length as a design parameter.",
    )
    fs = p.add_subparsers(dest="frozen_command", metavar="ACTION")

    s = fs.add_parser("solve", help="solve the family equation for the one of a, e, i, L left out")
    _common(s)
    s.add_argument("--a-km", type=float, help="semi-major axis [km]")
    s.add_argument("--e", type=float, help="eccentricity")
    s.add_argument("--i-deg", type=float, help="inclination [deg]")
    s.add_argument("--length-km", type=float, help="tether length L [km]")
    s.add_argument(
        "--order",
        type=int,
        choices=[1, 2],
        default=1,
        help="1: the paper's first-order model (default); 2: with the perturber's second-order "
        "(Brown) term, unknown i only (tetherdyn.frozen.theory.second_order)",
    )
    _add_line(s)
    s.set_defaults(func=run_solve)

    lo = fs.add_parser(
        "locus", help="locus of a family for a fixed L and a fixed a (CSV, netCDF, PNG)"
    )
    _common(lo)
    lo.add_argument(
        "--length-km", type=float, default=40.0, help="fixed tether length [km] (default 40)"
    )
    lo.add_argument("--a-km", type=float, help="fixed semi-major axis [km] (default 2 R)")
    lo.add_argument(
        "--out",
        default="frozen_locus",
        help="output prefix (PREFIX_fixed_length.{nc,csv}, ..., PREFIX.png)",
    )
    lo.add_argument(
        "--order",
        type=int,
        choices=[1, 2],
        default=1,
        help="1: the paper's first-order maps (default); 2: the maps of the second-order "
        "model (with the perturber's Brown term: L(e, i) exact, a(e, i) by a bracketed root "
        "from the first-order a) plus the first- and second-order families i(e) at the fixed L "
        "for a = 1.5, 2, 3 R and the fixed a (lines over the maps, their shift in a third "
        "panel, PREFIX_second_order.{nc,csv})",
    )
    lo.set_defaults(func=run_locus)

    fd = fs.add_parser(
        "find", help="general finder (non-singular, any zonal degree) at given a, i, L"
    )
    _common(fd, argp=False)
    fd.add_argument("--a-km", type=float, required=True, help="semi-major axis [km]")
    fd.add_argument("--i-deg", type=float, required=True, help="inclination [deg]")
    fd.add_argument("--length-km", type=float, default=0.0, help="tether length L [km]")
    fd.add_argument(
        "--backend",
        choices=["engine", "closed"],
        default="engine",
        help="engine: numerical averaging, full zonal field; closed: J2 + J3 closed forms",
    )
    fd.add_argument("--zonal-degree", type=int, help="truncate the zonal field at this degree")
    _add_line(fd)
    fd.set_defaults(func=run_find)

    dg = fs.add_parser(
        "design", help="tether length for the lowest / a required e, or periapsis above h"
    )
    _common(dg)
    dg.add_argument("--a-km", type=float, required=True, help="semi-major axis [km]")
    dg.add_argument("--i-deg", type=float, required=True, help="inclination [deg]")
    dg.add_argument("--e-target", type=float, help="eccentricity wanted: the lengths that give it")
    dg.add_argument(
        "--min-periapsis-alt-km", type=float, help="lowest periapsis altitude allowed [km]"
    )
    dg.add_argument(
        "--length-max-km", type=float, default=500.0, help="longest tether considered [km]"
    )
    dg.add_argument(
        "--order",
        type=int,
        choices=[1, 2],
        default=1,
        help="1: the paper's first-order model (default); 2: with the perturber's second-order "
        "(Brown) term (tetherdyn.frozen.theory.second_order)",
    )
    dg.add_argument(
        "--attitude",
        choices=["held", "orbit-plane"],
        default="held",
        help="held: spin axis held along z; orbit-plane: spin axis along the orbit normal, free",
    )
    _add_line(dg)
    dg.set_defaults(func=run_design)

    lt = fs.add_parser(
        "lifetime", help="time to impact with the averaged model; --map for a (i, L) map"
    )
    _common(lt, argp=False)
    lt.add_argument("--a-km", type=float, required=True, help="semi-major axis [km]")
    lt.add_argument("--e", type=float, required=True, help="initial eccentricity")
    lt.add_argument(
        "--argp-deg", type=float, default=0.0, help="initial argument of periapsis [deg]"
    )
    lt.add_argument(
        "--i-deg", type=float, nargs="+", required=True, help="one value, or several for --map"
    )
    lt.add_argument(
        "--length-km",
        type=float,
        nargs="+",
        default=[0.0],
        help="tether length(s) L [km]; several for --map",
    )
    lt.add_argument("--max-days", type=float, default=3650.0, help="longest time followed [days]")
    lt.add_argument("--j3", action="store_true", help="include the primary's J3 (secular model)")
    lt.add_argument(
        "--model",
        choices=["secular", "perturber-averaged"],
        default="secular",
        help="secular: J2 (+J3) closed-form secular equations, vectorised maps (default); "
        "perturber-averaged: the averaged propagator with the primary's whole zonal field",
    )
    lt.add_argument("--map", help="write a lifetime map over (i, L) to MAP.nc / MAP.csv / MAP.png")
    lt.add_argument(
        "--order",
        type=int,
        choices=[1, 2],
        default=1,
        help="secular model only: 1, the paper's first-order triply averaged model (default); "
        "2, with the perturber's second-order (Brown) term and its full Lagrange equations "
        "(tetherdyn.frozen.theory.second_order)",
    )
    from .lifetime_real_cmd import add_ephemeris_options

    add_ephemeris_options(lt)
    _add_line(lt)
    lt.set_defaults(func=run_lifetime)

    from .frozen_refine import register_refine

    register_refine(fs, _common)

    p.set_defaults(func=lambda a: (p.print_help(), 2)[1])


def _add_line(p: argparse.ArgumentParser) -> None:
    """An elastic line's options (:func:`tetherdyn.cli.tether_cmd.add_cable_options`) and the
    spin that stretches it: with them ``--length-km`` is the line's cut length and the tool
    flies the line stretched at the spin rate (docs/physics.md section 13)."""
    from .tether_cmd import add_cable_options

    add_cable_options(p)
    p.add_argument(
        "--spin-period-s",
        type=float,
        default=600.0,
        help="spin period [s] (default 600): the spin that stretches a line",
    )


def _line(args):
    """The elastic line of the options (any cut length; None without a line)."""
    from ..tether.elastic import ElasticTether
    from ..tether.properties import Tether
    from .tether_cmd import cable_of

    cable = cable_of(args)
    if cable is None:
        return None
    base = Tether.from_period(
        40.0, args.spin_period_s, mass1_kg=args.mass1_kg, mass2_kg=args.mass2_kg
    )
    return ElasticTether.from_tether(base, cable)


def _stretched(args, line, cut_length_km: float):
    """The rigid rod of ``line`` cut to ``cut_length_km``, stretched at the spin rate; a
    ``--cable-mass-kg`` given too is checked against the line's to 1 %."""
    from ..tether.elastic import ElasticTether
    from ..tether.properties import Tether

    if not cut_length_km > 0:
        raise InputError("a line needs --length-km > 0 (its cut length)")
    base = Tether.from_period(
        cut_length_km, args.spin_period_s, mass1_kg=args.mass1_kg, mass2_kg=args.mass2_kg
    )
    return ElasticTether.from_tether(base, line.cable, args.cable_mass_kg).stretched_tether()


def _line_record(line, rod, stretched_length_km: float | None = None) -> dict:
    """What a frozen tool reports of the line it flew (``rod``: its rigid rod; the stretched
    length is the rod's unless the tool found it to a fixed point of its own)."""
    return {
        "material": line.cable.material.name,
        "diameter_mm": line.cable.diameter_mm,
        "stretched_length_km": rod.length_km
        if stretched_length_km is None
        else stretched_length_km,
        "length_to_cut_km": rod.cut_length_km,
        "cable_mass_kg": rod.cable_mass_kg,
        "max_tension_n": rod.max_tension_n,
        "sigma": rod.sigma,
    }


def _line_text(rec: dict) -> str:
    return (
        f"  line: {rec['diameter_mm']:g} mm of {rec['material']} cut to "
        f"{rec['length_to_cut_km']:.6g} km, flown stretched at the spin rate to "
        f"{rec['stretched_length_km']:.6g} km ({rec['cable_mass_kg']:.4g} kg, "
        f"sigma {rec['sigma']:.6g})"
    )


def _system(args):
    from ..environment.bodies import system_preset

    return system_preset(args.preset, args.perturber)


def _perturber_for_order(args, order: int):
    """The perturber of the parsed options, required at ``order`` 2 (the one place of that rule
    for every ``frozen`` command with ``--order``).

    Parameters
    ----------
    args : argparse.Namespace
        Options with ``preset`` and ``perturber``.
    order : int
        The ``--order`` asked (1 or 2).

    Returns
    -------
    Perturber or None
        The preset's perturber (None: no perturber, allowed at order 1).

    Raises
    ------
    InputError
        Order 2 without a perturber.
    """
    pt = _system(args).perturber
    if order == 2 and pt is None:
        raise InputError("--order 2 needs a perturber (without one the first order is exact)")
    return pt


def _check_orbit(args, a_km, e=0.0) -> None:
    """The orbit inside the primary's Hill sphere (tetherdyn.core.validation), before any work."""
    from ..core.validation import check_orbit_in_hill_sphere

    if a_km is not None:
        check_orbit_in_hill_sphere(_system(args), a_km, e or 0.0)


def _tether(args, length_km: float = 1.0):
    from ..tether.properties import Tether

    return Tether(max(length_km, 1e-9), args.mass1_kg, args.mass2_kg, args.cable_mass_kg)


def _model(args, include_j3: bool = False, tether=None):
    from ..frozen import SecularModel

    return SecularModel.from_system(
        _system(args), tether=tether or _tether(args), include_j3=include_j3
    )


def _check_finite(name, v):
    if v is not None and not math.isfinite(v):
        raise InputError(f"--{name} must be a finite number")


def run_solve(args) -> int:
    """Run ``tetherdyn frozen solve`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn frozen solve`` (units in the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        Not exactly three of a, e, i, L given, --order 2 for another unknown than i, a <= R,
        e outside [0, 1) or a periapsis below the surface.
    """
    from ..frozen import family_for_argp, solve

    fam = family_for_argp(args.argp_deg)
    vals = {"a_km": args.a_km, "e": args.e, "i_deg": args.i_deg, "length_km": args.length_km}
    for k, v in vals.items():
        _check_finite(k.replace("_", "-"), v)
    missing = [k for k, v in vals.items() if v is None]
    if len(missing) != 1:
        raise InputError(
            f"give exactly three of --a-km, --e, --i-deg, --length-km (left out: {', '.join(missing) or 'none'})"
        )
    model = _model(args)
    R = model.radius_km
    _check_orbit(args, args.a_km, args.e)
    if args.a_km is not None and not args.a_km > R:
        raise InputError(f"--a-km must exceed the radius {R} km")
    if args.e is not None and not 0 <= args.e < 1:
        raise InputError("--e must be in [0, 1)")
    if args.a_km is not None and args.e is not None and not args.a_km * (1 - args.e) > R:
        raise InputError("periapsis a (1 - e) is below the surface")
    if args.i_deg is not None and not 0 <= args.i_deg <= 180:
        raise InputError("--i-deg must be in [0, 180]")
    if args.length_km is not None and args.length_km < 0:
        raise InputError("--length-km must be >= 0")
    unknown = missing[0]
    kw = {
        "a_km": args.a_km,
        "e": args.e,
        "length_km": args.length_km,
        "i_rad": None if args.i_deg is None else math.radians(args.i_deg),
    }
    line, flown, models = _line(args), vals, None
    rods: list = []  # the line's rigid rods: the given length's, or one per length found
    if line is not None and unknown == "length_km":
        rods = _solve_line_length(args, line, fam, kw)
        roots = [rod.length_km for rod in rods]
        models = [_model(args, tether=rod) for rod in rods]
    else:
        if line is not None:  # the given length is the cut one: fly the stretched rod
            rods = [_stretched(args, line, args.length_km)]
            model = _model(args, tether=rods[0])
            kw["length_km"] = rods[0].length_km
            flown = dict(vals, length_km=rods[0].length_km)
        if args.order == 2:
            roots = _solve_second_order(args, model, fam, unknown, kw)
        else:
            roots = solve(fam, model, **kw)
    roots = [float(r) for r in roots if math.isfinite(r)]
    if unknown == "i_deg":
        roots = [math.degrees(r) for r in roots]
    pt = _system(args).perturber
    out = {
        "family": fam,
        "argp_deg": args.argp_deg,
        "preset": args.preset,
        "perturber": pt.name if pt is not None else "none",
        "mass1_kg": args.mass1_kg,
        "mass2_kg": args.mass2_kg,
        "cable_mass_kg": args.cable_mass_kg,
        "sigma": model.sigma,
        "J2": model.j2,
        "radius_km": R,
        "unknown": unknown,
        "order": args.order,
    }
    out.update({k: v for k, v in vals.items() if v is not None})
    out[unknown] = roots
    if models is not None:  # the lengths found are stretched ones, each of its own line
        out["line"] = [_line_record(line, rod) for rod in rods]
        out["sigma"] = [m.sigma for m in models]
        out["validity_ratio"] = [
            _validity_ratios(args, m, fam, vals, unknown, [L])[0] for m, L in zip(models, roots)
        ]
    else:
        if rods:
            out["line"] = _line_record(line, rods[0])
        out["validity_ratio"] = _validity_ratios(args, model, fam, flown, unknown, roots)
    if args.json:
        print(json.dumps(out))
    else:
        given = ", ".join(f"{k} = {v:g}" for k, v in vals.items() if v is not None)
        sig = "sigma: each line's" if models is not None else f"sigma = {model.sigma:.6g}"
        print(f"{fam} (argp {args.argp_deg:g} deg), {given}, {sig}:")
        if not roots:
            print(f"  no frozen orbit: no {unknown} in its physical range")
        for r, v in zip(roots, out["validity_ratio"]):
            print(
                f"  {unknown} = {r:.10g}"
                + ("" if v is None else f"  (validity ratio |dOmega/dt| / n_p = {v:.3g})")
            )
        for rod in rods:
            print(_line_text(_line_record(line, rod)))
    return 0


def _solve_line_length(args, line, fam, kw) -> list:
    """The line's rigid rods whose stretched lengths solve the family equation, one per root
    (sigma depends on the cable's mass, hence on the length: a fixed point per root)."""
    from ..frozen import solve

    roots0 = [float(r) for r in solve(fam, _model(args), **kw)]  # a first guess: no line
    rods = []
    for L in (r for r in roots0 if math.isfinite(r) and r > 0):
        for _ in range(20):
            rod = _stretched(args, line, line.cut_length_for(L))
            found = [float(r) for r in solve(fam, _model(args, tether=rod), **kw)]
            found = [r for r in found if math.isfinite(r) and r > 0]
            if not found:
                L = math.nan
                break
            L_new = min(found, key=lambda r: abs(r - L))
            done = abs(L_new - L) < 1e-10 * max(L, 1.0)
            L = L_new
            if done:
                break
        if math.isfinite(L):
            rods.append(_stretched(args, line, line.cut_length_for(L)))
    return rods


def _solve_second_order(args, model, fam, unknown, kw) -> list:
    """Both roots of the second-order model for the unknown i."""
    from ..frozen.theory.second_order import solve_i_second_order

    if unknown != "i_deg":
        raise InputError(
            "--order 2 solves for the inclination only: give --a-km, --e and --length-km"
        )
    pt = _perturber_for_order(args, 2)
    return [
        float(
            solve_i_second_order(
                fam,
                model,
                pt.mean_motion_rad_s,
                a_km=kw["a_km"],
                e=kw["e"],
                length_km=kw["length_km"],
                root=k,
            )
        )
        for k in (0, 1)
    ]


def _validity_ratios(args, model, fam, vals, unknown, roots) -> list:
    """|dOmega/dt| / n_p of each first-order root (the small parameter of the perturber
    averaging; the first-order design neglects terms of this relative size); None without perturber."""
    from ..frozen import secular_rates

    pt = _system(args).perturber
    if pt is None:
        return [None] * len(roots)
    out = []
    for r in roots:
        v = dict(vals, **{unknown: r})
        rates = secular_rates(
            model,
            v["a_km"],
            v["e"],
            math.radians(v["i_deg"]),
            math.radians(args.argp_deg),
            v["length_km"],
        )
        out.append(abs(float(rates[3])) / pt.mean_motion_rad_s)
    return out


def run_locus(args) -> int:
    """Run ``tetherdyn frozen locus`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn frozen locus`` (units in the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        a <= R or a negative length, or --order 2 without a perturber.
    """
    from ..frozen import family_for_argp
    from ..frozen.maps.loci import locus_fixed_a, locus_fixed_length
    from ..io.datasets import save_dataset
    from ..plotting.loci import plot_loci

    fam = family_for_argp(args.argp_deg)
    model = _model(args)
    a = args.a_km if args.a_km is not None else 2 * model.radius_km
    if not a > model.radius_km or args.length_km < 0:
        raise InputError("need --a-km > R and --length-km >= 0")
    pt = _perturber_for_order(args, args.order)
    _check_orbit(args, a)
    check_output_prefix(args.out, "--out")
    okw = {
        "order": args.order,
        "perturber_mean_motion_rad_s": None if pt is None else pt.mean_motion_rad_s,
    }
    A = locus_fixed_length(fam, model, args.length_km, **okw)
    B = locus_fixed_a(fam, model, a, **okw)
    files = save_dataset(
        A, f"{args.out}_fixed_length.nc", f"{args.out}_fixed_length.csv"
    ) + save_dataset(B, f"{args.out}_fixed_a.nc", f"{args.out}_fixed_a.csv")
    so = None
    if args.order == 2:
        from ..frozen.maps.loci import second_order_families

        a_R = sorted({1.5, 2.0, 3.0, round(a / model.radius_km, 6)})
        so = second_order_families(fam, model, pt.mean_motion_rad_s, args.length_km, a_R)
        files += save_dataset(so, f"{args.out}_second_order.nc", f"{args.out}_second_order.csv")
    plot_loci(A, B, args.out + ".png", second_order=so)
    files.append(args.out + ".png")
    if args.json:
        print(json.dumps({"family": fam, "files": files}))
    else:
        print("wrote " + ", ".join(files))
    return 0


def run_find(args) -> int:
    """Run ``tetherdyn frozen find`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn frozen find`` (units in the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        i outside (0, 180) deg, a negative length, a zonal degree < 2 or above the preset's.
    """
    import dataclasses

    from ..frozen.theory.finder import find_frozen

    system = _system(args)
    if args.zonal_degree is not None:
        if args.zonal_degree < 2:
            raise InputError("--zonal-degree must be >= 2")
        if args.zonal_degree > system.primary.degree:
            raise InputError(
                f"--zonal-degree {args.zonal_degree}: the {args.preset} preset has zonal terms up to "
                f"degree {system.primary.degree}"
            )
        system = dataclasses.replace(
            system, primary=system.primary.with_zonal(system.primary.zonal[: args.zonal_degree - 1])
        )
    if not 0 < args.i_deg < 180:
        raise InputError("--i-deg must be strictly between 0 and 180")
    if args.length_km < 0:
        raise InputError("--length-km must be >= 0")
    _check_orbit(args, args.a_km)
    line = _line(args)
    tether = (
        _tether(args, args.length_km) if line is None else _stretched(args, line, args.length_km)
    )
    sols = find_frozen(
        args.a_km,
        math.radians(args.i_deg),
        tether.length_km if line is not None else args.length_km,
        system=system,
        tether=tether,
        backend=args.backend,
    )
    rows = [dataclasses.asdict(s) for s in sols]
    rec = None if line is None else _line_record(line, tether)
    degree = system.primary.degree if args.backend == "engine" else min(system.primary.degree, 3)
    if args.json:
        print(
            json.dumps(
                {
                    "a_km": args.a_km,
                    "i_deg": args.i_deg,
                    "length_km": args.length_km,
                    "zonal_degree": degree,
                    "backend": args.backend,
                    "orbits": rows,
                    **({} if rec is None else {"line": rec}),
                }
            )
        )
    else:
        print(
            f"{len(rows)} frozen orbit(s) at a = {args.a_km:g} km, i = {args.i_deg:g} deg, L = {args.length_km:g} km"
            f" (zonal degree {degree}, {args.backend}):"
        )
        for r in rows:
            print(
                f"  e = {r['e']:.8g}, argp = {r['argp_deg']:.6g} deg (residual {r['residual']:.1e})"
            )
        if rec is not None:
            print(_line_text(rec))
    return 0


def run_design(args) -> int:
    """Run ``tetherdyn frozen design`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn frozen design`` (units in the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        i outside (0, 180) deg, or --order 2 without a perturber.
    """
    from ..frozen import family_for_argp
    from ..frozen.theory.design import design_length

    fam = family_for_argp(args.argp_deg)
    if not 0 < args.i_deg < 180:
        raise InputError("--i-deg must be strictly between 0 and 180")
    pt = _perturber_for_order(args, args.order)
    _check_orbit(args, args.a_km)

    def design(model):
        return design_length(
            fam,
            model,
            args.a_km,
            math.radians(args.i_deg),
            e_target=args.e_target,
            min_periapsis_alt_km=args.min_periapsis_alt_km,
            length_max_km=args.length_max_km,
            order=args.order,
            perturber_mean_motion_rad_s=None if pt is None else pt.mean_motion_rad_s,
            attitude=args.attitude,
        )

    line = _line(args)
    res = design(_model(args))
    if line is not None:
        res = _design_stretched(args, line, design, res)
    if args.json:
        print(json.dumps(res))
    else:
        low = res["lowest"]
        rows = [
            (
                "lowest e",
                f"{low['e']:.6g} at L = {low['length_km']:.6g} km"
                if low
                else "no frozen orbit for L in range",
            )
        ]
        if "for_e_target" in res:
            Ls = res["for_e_target"]["length_km"]
            cut = res["for_e_target"].get("length_to_cut_km")
            rows.append(
                (
                    f"L for e = {args.e_target:g}",
                    ", ".join(
                        f"{x:.6g} km" + ("" if cut is None else f" (cut {c:.6g} km)")
                        for x, c in zip(Ls, cut or Ls)
                    )
                    or "none in range",
                )
            )
        if "line" in res:
            ln = res["line"]
            rows.append(
                (
                    "line",
                    f"{ln['diameter_mm']:g} mm of {ln['material']}: the lengths above are "
                    f"stretched at the spin rate; the design's length to cut is "
                    f"{ln['length_to_cut_km']:.6g} km for {ln['stretched_length_km']:.6g} km "
                    f"(sigma {ln['sigma']:.6g})",
                )
            )
        if "periapsis_ok_km" in res:
            iv = res["periapsis_ok_km"]["length_intervals_km"]
            rows.append(
                (
                    f"L with periapsis alt >= {args.min_periapsis_alt_km:g} km",
                    ", ".join(f"{a:.6g} .. {b:.6g} km" for a, b in iv) or "none",
                )
            )
        print(
            f"{fam}, a = {args.a_km:g} km, i = {args.i_deg:g} deg, L from 0 to {args.length_max_km:g} km"
            f" (order {args.order}"
            + ("" if args.attitude == "held" else f", attitude {args.attitude}")
            + "):"
        )
        width = max(len(k) for k, _ in rows)
        for k, v in rows:
            print(f"  {k:<{width}}  {v}")
    return 0


def _design_stretched(args, line, design, res) -> dict:
    """``frozen design`` with a line (:func:`_line`): sigma of the stretched line at the
    designed length, to a fixed point, and the length to cut of every length found."""
    from ..frozen import SecularModel

    def primary(r):
        if "for_e_target" in r and r["for_e_target"]["length_km"]:
            return r["for_e_target"]["length_km"][0]
        return (r.get("lowest") or {}).get("length_km")

    L = primary(res)
    if not L:
        return res
    for _ in range(12):  # sigma depends weakly on L (the cable's mass and stretch): converges fast
        line = line.with_cut_length(line.cut_length_for(L))
        model = SecularModel.from_system(_system(args), tether=line.stretched_tether())
        res = design(model)
        L_new = primary(res)
        if not L_new:
            return res
        done = abs(L_new - L) < 1e-10 * max(L, 1.0)
        L = L_new
        if done:
            break
    if "for_e_target" in res:
        res["for_e_target"]["length_to_cut_km"] = [
            line.cut_length_for(x) if x > 0 else 0.0 for x in res["for_e_target"]["length_km"]
        ]
    low = res.get("lowest")
    if low and low["length_km"] > 0:
        low["length_to_cut_km"] = line.cut_length_for(low["length_km"])
    rod = line.with_cut_length(line.cut_length_for(L)).stretched_tether()
    res["line"] = _line_record(line, rod, stretched_length_km=L)
    return res


def run_lifetime(args) -> int:
    """Run ``tetherdyn frozen lifetime`` on the parsed ``args``.

    Parameters
    ----------
    args : argparse.Namespace
        Options of ``tetherdyn frozen lifetime`` (units in the option names).

    Returns
    -------
    int
        Exit code (0 on success).

    Raises
    ------
    InputError
        --map with --model, or not one inclination and one length without --map.
    """
    from ..frozen.maps.lifetime import lifetime_days, lifetime_map

    if (args.field or args.zonal_degree is not None) and not args.ephemeris:
        raise InputError("--field and --zonal-degree go with --ephemeris de421 (the real model)")
    line = _line(args)
    if line is not None and (args.map or args.ephemeris):
        raise InputError(
            "a line (--material or --young-modulus-gpa) goes with one --length-km and the "
            "secular or perturber-averaged model: drop --map / --ephemeris, or give the stretched "
            "length and its --cable-mass-kg (tetherdyn tether modes prints them)"
        )
    if args.ephemeris:
        if args.order != 1:
            raise InputError("--ephemeris runs the first-order real model: drop --order 2")
        from .lifetime_real_cmd import run_lifetime_real

        return run_lifetime_real(args, _system(args).primary)
    rod = None
    if line is not None:
        if len(args.length_km) != 1:
            raise InputError("a line goes with one --length-km (its cut length)")
        rod = _stretched(args, line, args.length_km[0])
    model = _model(args, include_j3=args.j3, tether=rod)
    _check_orbit(args, args.a_km, args.e)
    w = math.radians(args.argp_deg)
    if args.map and args.model != "secular":
        raise InputError("--map runs the vectorised secular model: drop --model or --map")
    if args.order == 2 and args.model != "secular":
        raise InputError(
            "--order 2 is for the secular model (the averaged propagator has all orders)"
        )
    pt = _perturber_for_order(args, args.order)
    okw = {
        "order": args.order,
        "perturber_mean_motion_rad_s": None if pt is None else pt.mean_motion_rad_s,
    }
    if args.map:
        from ..io.datasets import save_dataset

        check_output_prefix(args.map, "--map")

        ds = lifetime_map(
            model, args.a_km, args.e, w, args.i_deg, args.length_km, max_days=args.max_days, **okw
        )
        files = save_dataset(ds, args.map + ".nc", args.map + ".csv")
        import numpy as np

        from ..plotting import new_figure, save_figure

        fig = new_figure((7, 4.5))
        ax = fig.subplots()
        v = ds["lifetime_days"].values
        m = ax.pcolormesh(
            ds["length_km"], ds["i_deg"], np.where(np.isfinite(v), v, np.nan), shading="auto"
        )
        fig.colorbar(m, ax=ax, label=f"lifetime [days] (blank: > {args.max_days:g})")
        ax.set_xlabel("tether length L [km]")
        ax.set_ylabel("inclination i [deg]")
        ax.set_title(f"Time to impact, a = {args.a_km:g} km, e0 = {args.e:g} (order {args.order})")
        save_figure(fig, args.map + ".png", dpi=110)
        files.append(args.map + ".png")
        print(json.dumps({"files": files}) if args.json else "wrote " + ", ".join(files))
        return 0
    if len(args.i_deg) != 1 or len(args.length_km) != 1:
        raise InputError("give one --i-deg and one --length-km (or --map)")
    if args.model == "perturber-averaged":
        from ..frozen.maps.lifetime import lifetime_days_averaged

        L = args.length_km[0]
        tether = rod if rod is not None else _tether(args, L) if L > 0 else None
        t = lifetime_days_averaged(
            _system(args),
            tether,
            args.a_km,
            args.e,
            math.radians(args.i_deg[0]),
            w,
            max_days=args.max_days,
        )
    else:
        t = lifetime_days(
            model,
            args.a_km,
            args.e,
            math.radians(args.i_deg[0]),
            w,
            args.length_km[0] if rod is None else rod.length_km,
            max_days=args.max_days,
            **okw,
        )
    rec = None if rod is None else _line_record(line, rod)
    if args.json:
        print(
            json.dumps(
                {
                    "lifetime_days": None if math.isinf(t) else t,
                    "max_days": args.max_days,
                    "order": args.order,
                    **({} if rec is None else {"line": rec}),
                }
            )
        )
    else:
        print(f"lifetime: {f'> {args.max_days:g}' if math.isinf(t) else f'{t:.3f}'} days")
        if rec is not None:
            print(_line_text(rec))
    return 0
